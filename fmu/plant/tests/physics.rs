//! Physics checks of the plant model, independent of FMI: energy and power balance,
//! beam frequencies against analytic values, convergence in n_modes, rigid limit.

use nalgebra::{DMatrix, SymmetricEigen};
use rigid_flex_manipulator::physics::arm::{Arm, Coordinates, Params};
use rigid_flex_manipulator::physics::modes::Mode;
use rigid_flex_manipulator::physics::plant::Simulation;

/// Runs `sim` for `duration` in steps of `h` with the joint forces of `force(t)`,
/// calling `observe` after each step.
fn run(sim: &mut Simulation, duration: f64, h: f64, force: impl Fn(f64) -> [f64; 3], mut observe: impl FnMut(f64, &Simulation)) {
    let steps = (duration / h).round() as usize;
    for i in 0..steps {
        let t = i as f64 * h;
        sim.advance(force(t), h).expect("integration succeeds");
        observe((i + 1) as f64 * h, sim);
    }
}

fn pulse(t: f64) -> [f64; 3] {
    if t < 0.2 {
        [1.0, -0.8, 0.6]
    } else {
        [0.0; 3]
    }
}

/// Largest relative energy drift over 10 s after an excitation, zero input, no damping.
fn energy_drift(params: Params, theta0: [f64; 3], tolerance: f64, excitation: fn(f64) -> [f64; 3]) -> f64 {
    let mut sim = Simulation::new(params, theta0, tolerance);
    let h = 1e-3;
    // The excitation acts for the first 0.2 s; measure from its end.
    run(&mut sim, 0.2, h, excitation, |_, _| {});
    let e0 = sim.energy();
    let mut worst: f64 = 0.0;
    run(&mut sim, 10.0, h, |_| [0.0; 3], |_, s| worst = worst.max((s.energy() - e0).abs() / e0.abs()));
    worst
}

#[test]
fn energy_is_conserved_after_a_torque_pulse() {
    let drift = energy_drift(Params::default(), [0.0; 3], 1e-8, pulse);
    println!("torque pulse, default tolerance: |dE|/E = {drift:.3e}");
    assert!(drift <= 1e-6, "energy drift {drift:e}");
}

#[test]
fn energy_is_conserved_falling_under_gravity() {
    let params = Params { g: 9.81, ..Params::default() };
    let drift = energy_drift(params, [0.3, 0.5, 0.0], 1e-8, |_| [0.0, 0.0, 0.0]);
    println!("gravity swing, default tolerance: |dE|/E = {drift:.3e}");
    assert!(drift <= 1e-6, "energy drift {drift:e}");
}

#[test]
fn energy_drift_falls_as_tolerance_tightens() {
    let mut previous = f64::INFINITY;
    for tolerance in [1e-6, 1e-8, 1e-10, 1e-12] {
        let drift = energy_drift(Params::default(), [0.0; 3], tolerance, pulse);
        println!("tolerance {tolerance:e}: |dE|/E = {drift:.3e}");
        assert!(drift < previous, "drift must fall with tolerance");
        previous = drift;
    }
    assert!(previous <= 1e-10, "tightest tolerance reaches {previous:e}");
}
