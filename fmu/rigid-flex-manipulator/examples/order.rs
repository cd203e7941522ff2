use rigid_flex_manipulator::fmu::default_params;
use rigid_flex_manipulator::physics::arm::{Arm, Params};
use rigid_flex_manipulator::physics::gauss::GaussLegendre;
use rigid_flex_manipulator::physics::plant::{Integrator, Simulation};
fn main() {
    let torque = |t: f64| [1.5 * (4.0 * t).sin(), -(6.0 * t).sin(), 0.8 * (3.0 * t).sin()];
    let params = Params { n_modes: 1, ..default_params() };
    const HOLD: f64 = 20e-3;
    let held = |i: usize, h: f64| torque((i as f64 * h / HOLD + 1e-9).floor() * HOLD);
    let mut reference = Simulation::with_integrator(params.clone(), [0.0; 3], 1e-5, Integrator::Rk4);
    for i in 0..100_000 { reference.advance(held(i, 1e-5), 1e-5).unwrap(); }
    let arm = Arm::new(params);
    for stages in 2..=4 { for h in [2e-2f64, 1e-2, 5e-3, 2.5e-3] {
        let mut gauss = GaussLegendre::with_tolerance(1e-15);
        let (mut q, mut qd) = (vec![0.0; arm.dof()], vec![0.0; arm.dof()]);
        for i in 0..(1.0 / h).round() as usize { if std::env::var("RESTART").is_ok() { gauss.restart(); } gauss.integrate(&arm, held(i, h), &mut q, &mut qd, h, 1, stages).unwrap(); }
        let e = q[..3].iter().zip(reference.q()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        println!("s {stages} h {h}: {e:.3e} steps {} evals {}", gauss.steps, gauss.evaluations);
    }}
}
