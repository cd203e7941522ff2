//! The time integrator against what the structure does without it: free vibrations
//! keep every mode's energy at every step the plant accepts and every resolution, the
//! low modes stay as accurate as with RK4, and RK4 (still an option) shows what these
//! tests catch.

use fmi2_export::types::Fmi2Status;
use fmi2_export::xml::{guid, index_of};
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rigid_flex_manipulator::fmu::{default_params, DEFAULT_MAX_STEP, MAX_COMMUNICATION_STEP};
use rigid_flex_manipulator::Plant;
use std::ffi::CString;
use testkit::{built_library, Fmu, Instance};
use rigid_flex_manipulator::physics::arm::{Arm, Params, MAX_MODES};
use rigid_flex_manipulator::physics::plant::{Integrator, Simulation};

/// The free vibration modes of the arm linearized about a configuration at rest: the
/// flexible solutions of K φ = ω² M φ (joints free, so each mixes the joints and the
/// beam), mass-normalized, with ω ascending.
struct LinearModes {
    mass: DMatrix<f64>,
    at: DVector<f64>,
    omega: Vec<f64>,
    shapes: Vec<DVector<f64>>,
}

impl LinearModes {
    fn new(arm: &Arm, q0: &[f64]) -> LinearModes {
        let d = arm.dof();
        let mass = DMatrix::from_row_slice(d, d, &arm.mass_matrix(q0));
        let stiffness = DMatrix::from_fn(d, d, |i, j| if i == j && i >= 3 { arm.stiffness()[i - 3] } else { 0.0 });
        let l = mass.clone().cholesky().expect("mass matrix is positive definite").l();
        let l_inv = l.try_inverse().unwrap();
        let eigen = SymmetricEigen::new(&l_inv * stiffness * l_inv.transpose());
        let mut modes: Vec<(f64, DVector<f64>)> = (0..d)
            .filter(|&k| eigen.eigenvalues[k] > 1e-6)
            .map(|k| (eigen.eigenvalues[k].sqrt(), l_inv.transpose() * eigen.eigenvectors.column(k)))
            .collect();
        modes.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (omega, shapes) = modes.into_iter().unzip();
        LinearModes { mass, at: DVector::from_column_slice(q0), omega, shapes }
    }

    /// ½ξ̇² + ½ω²ξ² of mode k, ξ = φᵀM(q − q0).
    fn energy(&self, k: usize, q: &[f64], qd: &[f64]) -> f64 {
        let weights = &self.mass * &self.shapes[k];
        let xi = weights.dot(&(DVector::from_column_slice(q) - &self.at));
        let xi_dot = weights.dot(&DVector::from_column_slice(qd));
        0.5 * xi_dot * xi_dot + 0.5 * self.omega[k] * self.omega[k] * xi * xi
    }
}

/// The largest relative change of mode k's energy per second of free vibration, from
/// a displacement along that mode alone, in communication steps of `h` with max_step
/// = h. About the stretched-out arm the mass matrix varies only to second order in
/// the motion, so at this amplitude the vibration is linear to about 1e-12 and what
/// changes the energy is the integrator.
fn modal_energy_change_per_second(integrator: Integrator, n_modes: usize, k: usize, h: f64, duration: f64) -> f64 {
    let params = Params { n_modes, ..default_params() };
    let q0 = [0.0; 3];
    let mut sim = Simulation::with_integrator(params, q0, h, integrator);
    let mut at = vec![0.0; sim.arm.dof()];
    at[..3].copy_from_slice(&q0);
    let modes = LinearModes::new(&sim.arm, &at);
    // A tip deflection of about 1e-6 m.
    let amplitude = 1e-6 / modes.shapes[k].rows(3, n_modes).amax();
    let q: Vec<f64> = at.iter().zip(modes.shapes[k].iter()).map(|(a, s)| a + amplitude * s).collect();
    sim.set_state(&q, &vec![0.0; q.len()]);
    let e0 = modes.energy(k, sim.q(), sim.qd());
    let mut worst: f64 = 0.0;
    for _ in 0..(duration / h).round() as usize {
        sim.advance([0.0; 3], h).expect("integration succeeds");
        worst = worst.max((modes.energy(k, sim.q(), sim.qd()) - e0).abs() / e0);
    }
    worst / duration
}

#[test]
fn no_mode_loses_energy_to_the_integrator_at_any_step_or_resolution() {
    let steps = [1e-5, 1e-4, 1e-3, 1e-2, MAX_COMMUNICATION_STEP];
    let mut worst: (f64, String) = (0.0, String::new());
    for n_modes in 1..=MAX_MODES {
        // The lowest and the highest mode everywhere; all of them at 12 modes.
        let modes: Vec<usize> = if n_modes == MAX_MODES { (0..n_modes).collect() } else { vec![0, n_modes - 1] };
        for &k in &modes {
            for h in steps {
                // At least a second, or 5000 steps at the finest step.
                let duration = if h < 1e-4 { 5000.0 * h } else { 1.0 };
                let change = modal_energy_change_per_second(Integrator::Gauss, n_modes, k, h, duration);
                if change > worst.0 {
                    worst = (change, format!("n_modes {n_modes}, mode {}, h {h:e} s", k + 1));
                }
                assert!(change <= 1e-9, "n_modes {n_modes}, mode {}, h {h:e} s: {change:e} per second", k + 1);
            }
        }
    }
    println!("largest relative change of a mode's energy: {:.2e} per second ({})", worst.0, worst.1);
}

#[test]
fn rk4_damps_the_modes_near_its_stability_limit() {
    // What the test above catches: at the default step of 1 ms, RK4 takes the 4th of 4
    // modes (ωh ≈ 2.3) down by far more than the bar.
    let modes = LinearModes::new(&Arm::new(default_params()), &[0.0; 7]);
    println!("modes with joints free: ω = {:.1?} rad/s", modes.omega);
    let loss = modal_energy_change_per_second(Integrator::Rk4, 4, 3, 1e-3, 0.01);
    println!("RK4, 1 ms steps: mode 4 changes its energy by {loss:.3e} (relative) per second");
    assert!(loss > 10.0, "RK4 should damp mode 4 at 1 ms steps ({loss:e} per second)");
}

/// The benchmark's smooth torque profile (xtask bench plant).
fn torques(t: f64) -> [f64; 3] {
    [1.5 * (4.0 * t).sin(), -1.0 * (6.0 * t).sin(), 0.8 * (3.0 * t).sin()]
}

fn tip_history(integrator: Integrator, n_modes: usize, max_step: f64, h: f64) -> Vec<f64> {
    let mut sim = Simulation::with_integrator(Params { n_modes, ..default_params() }, [0.0; 3], max_step, integrator);
    (0..(10.0 / h).round() as usize)
        .map(|i| {
            sim.advance(torques(i as f64 * h), h).expect("integration succeeds");
            sim.arm.deflection_at_station(sim.q(), 9)
        })
        .collect()
}

#[test]
fn low_modes_are_as_accurate_as_with_rk4() {
    // Against a converged run (12 modes, 1e-5 s steps), 10 s of the benchmark's
    // torques, default n_modes and max_step.
    for (h, bar) in [(1e-3, 4e-7), (2.5e-4, 7e-8)] {
        let reference = tip_history(Integrator::Gauss, 12, 1e-5, h);
        let error = |integrator| {
            let run = tip_history(integrator, 4, DEFAULT_MAX_STEP, h);
            run.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
        };
        let (gauss, rk4) = (error(Integrator::Gauss), error(Integrator::Rk4));
        println!("h {h:e} s: max tip error Gauss–Legendre {gauss:.3e} m, RK4 {rk4:.3e} m");
        assert!(gauss <= bar, "tip error {gauss:e} m above {bar:e}");
        assert!(gauss <= rk4 * 1.01, "Gauss–Legendre {gauss:e} m less accurate than RK4 {rk4:e} m");
    }
}

#[test]
fn the_integrator_is_chosen_by_name_and_an_unknown_one_is_refused_at_initialization() {
    // In its own test binary: the conformance tests beside fmi_abi's measure the
    // process's memory, which a test running alongside would disturb.
    let fmu = Fmu::load(&built_library("rigid-flex-manipulator")).expect("plant library loads");
    let vr = |name: &str| index_of::<Plant>(name) as u32;
    let instance = |name: &str| Instance::new(&fmu, name, &guid::<Plant>()).expect("instantiates");
    const H: f64 = 1e-3;
    let name = |s: &str| [CString::new(s).unwrap()];
    let steps = 300;
    let mut tips = Vec::new();
    for integrator in Integrator::ALL {
        let inst = instance(integrator.name());
        assert_eq!(inst.set_string(&[vr("integrator")], &name(integrator.name())), Fmi2Status::Ok);
        inst.initialize(0.0, None);
        let drive = |i: usize, inst: &Instance| {
            let t = i as f64 * H;
            inst.set_real(&[vr("tau1"), vr("tau2"), vr("tau3")], &[2.0 * (5.0 * t).sin(), (3.0 * t).cos(), 0.5]);
        };
        let through_the_abi: Vec<f64> = inst.trajectory(0, H, steps, &[vr("w_tip")], &drive).iter().map(|row| row[0]).collect();
        // The same torques straight into the physics, by that integrator.
        let mut sim = Simulation::with_integrator(default_params(), [0.0; 3], DEFAULT_MAX_STEP, integrator);
        let direct: Vec<f64> = (0..steps)
            .map(|i| {
                let t = i as f64 * H;
                sim.advance([2.0 * (5.0 * t).sin(), (3.0 * t).cos(), 0.5], H).unwrap();
                sim.arm.deflection_at_station(sim.q(), 9)
            })
            .collect();
        // The library and this test are compiled apart: equal up to rounding.
        let apart = through_the_abi.iter().zip(&direct).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(apart < 1e-15, "{integrator:?} through the C ABI is {apart:e} m from the physics");
        tips.push(direct);
    }
    let difference = tips[0].iter().zip(&tips[1]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(difference > 1e-9, "the two integrators gave the same tip deflection ({difference:e} m apart)");

    let inst = instance("unknown-integrator");
    assert_eq!(inst.set_string(&[vr("integrator")], &name("rk5")), Fmi2Status::Ok);
    inst.setup(0.0, None);
    inst.enter_init();
    assert_eq!(inst.exit_init(), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["integrator \"rk5\" is unknown", "\"gauss\"", "\"rk4\""]));
}
