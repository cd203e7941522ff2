//! The time integrator against what the structure does without it: free vibrations
//! keep every mode's energy at every step the plant accepts and every resolution, the
//! low modes stay as accurate as with RK4, and RK4 (still an option) shows what these
//! tests catch.

use fmi_export::fmi2::types::Fmi2Status;
use fmi_export::fmi2::xml::{guid, index_of};
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use rigid_flex_manipulator::fmu::{default_params, DEFAULT_MAX_STEP, MAX_COMMUNICATION_STEP};
use rigid_flex_manipulator::physics::arm::{Arm, Coordinates, Params, MAX_MODES};
use rigid_flex_manipulator::physics::gauss::{GaussLegendre, MAX_STAGES};
use rigid_flex_manipulator::physics::plant::{Integrator, Plan, Simulation, AUTOMATIC};
use rigid_flex_manipulator::Plant;
use std::ffi::CString;
use testkit::{built_library, Fmu, Instance};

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
/// a displacement along that mode alone, in communication steps of `h`, by the
/// integrator's own plan or by `plan`. About the stretched-out arm the mass matrix varies only to second order in
/// the motion, so at this amplitude the vibration is linear to about 1e-12 and what
/// changes the energy is the integrator.
fn modal_energy_change_per_second(
    integrator: Integrator,
    n_modes: usize,
    k: usize,
    h: f64,
    duration: f64,
    plan: Option<Plan>,
) -> f64 {
    let params = Params { n_modes, ..default_params() };
    let q0 = [0.0; 3];
    let mut sim = Simulation::with_integrator(params, q0, AUTOMATIC, integrator);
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
        match plan {
            Some(plan) => sim.advance_as([0.0; 3], h, plan),
            None => sim.advance([0.0; 3], h),
        }
        .expect("integration succeeds");
        worst = worst.max((modes.energy(k, sim.q(), sim.qd()) - e0).abs() / e0);
    }
    worst / duration
}

#[test]
fn no_mode_loses_energy_to_the_integrator_at_any_step_or_resolution() {
    let steps = [1e-5, 1e-4, 1e-3, 1e-2, MAX_COMMUNICATION_STEP];
    let mut worst: (f64, String) = (0.0, String::new());
    // The plan the plant makes, and at 4 and 12 modes every number of stages in one
    // step per communication step.
    let single_steps = (2..=MAX_STAGES).map(|stages| Some(Plan { steps: 1, stages }));
    for n_modes in 1..=MAX_MODES {
        // The lowest and the highest mode everywhere; all of them at 12 modes.
        let modes: Vec<usize> = if n_modes == MAX_MODES { (0..n_modes).collect() } else { vec![0, n_modes - 1] };
        let plans: Vec<Option<Plan>> = match n_modes {
            4 | MAX_MODES => std::iter::once(None).chain(single_steps.clone()).collect(),
            _ => vec![None],
        };
        for &k in &modes {
            for h in steps {
                for &plan in &plans {
                    // At least a second, or 5000 steps at the finest step.
                    let duration = if h < 1e-4 { 5000.0 * h } else { 1.0 };
                    let change = modal_energy_change_per_second(Integrator::Gauss, n_modes, k, h, duration, plan);
                    let case = format!("n_modes {n_modes}, mode {}, h {h:e} s, plan {plan:?}", k + 1);
                    if change > worst.0 {
                        worst = (change, case.clone());
                    }
                    assert!(change <= 1e-9, "{case}: {change:e} per second");
                }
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
    let loss = modal_energy_change_per_second(Integrator::Rk4, 4, 3, 1e-3, 0.01, None);
    println!("RK4, 1 ms steps: mode 4 changes its energy by {loss:.3e} (relative) per second");
    assert!(loss > 10.0, "RK4 should damp mode 4 at 1 ms steps ({loss:e} per second)");
}

/// The s-stage Gauss collocation tableau from its definition alone: the nodes in
/// closed form (roots of the shifted Legendre polynomial), A and b from the collocation
/// conditions Σ_j a_ij c_j^(k−1) = c_i^k/k and Σ_j b_j c_j^(k−1) = 1/k, k = 1..s.
fn gauss_tableau(stages: usize) -> (Vec<f64>, DMatrix<f64>, DVector<f64>) {
    let half = |offsets: &[f64]| offsets.iter().map(|x| 0.5 + 0.5 * x).collect::<Vec<f64>>();
    let c = match stages {
        2 => half(&[-1.0 / 3f64.sqrt(), 1.0 / 3f64.sqrt()]),
        3 => half(&[-(0.6f64).sqrt(), 0.0, (0.6f64).sqrt()]),
        4 => {
            let (inner, outer) =
                ((3.0 / 7.0 - 2.0 / 7.0 * 1.2f64.sqrt()).sqrt(), (3.0 / 7.0 + 2.0 / 7.0 * 1.2f64.sqrt()).sqrt());
            half(&[-outer, -inner, inner, outer])
        }
        _ => panic!("no closed form for {stages} stages here"),
    };
    let vandermonde = DMatrix::from_fn(stages, stages, |k, j| c[j].powi(k as i32));
    let lu = vandermonde.lu();
    let a = DMatrix::from_fn(stages, stages, |i, j| {
        let rhs = DVector::from_fn(stages, |k, _| c[i].powi(k as i32 + 1) / (k + 1) as f64);
        lu.solve(&rhs).expect("distinct nodes")[j]
    });
    let b = lu.solve(&DVector::from_fn(stages, |k, _| 1.0 / (k + 1) as f64)).expect("distinct nodes");
    (c, a, b)
}

/// One step of s-stage Gauss collocation for q̈ = accel(q, q̇), written from the
/// method's tableau alone and solved by Newton's method on all s(3+n) stage
/// accelerations with a finite-difference Jacobian: nothing of the integrator's
/// structured iteration.
fn collocation_step_by_newton(
    arm: &Arm,
    torque: [f64; 3],
    q: &[f64],
    qd: &[f64],
    h: f64,
    stages: usize,
) -> (Vec<f64>, Vec<f64>) {
    let (c, a, b) = gauss_tableau(stages);
    let a_bar = &a * &a;
    let b_bar = a.transpose() * &b;
    let d = q.len();
    let stage = |x: &DVector<f64>, i: usize| {
        let xq: Vec<f64> = (0..d)
            .map(|k| q[k] + c[i] * h * qd[k] + h * h * (0..stages).map(|j| a_bar[(i, j)] * x[j * d + k]).sum::<f64>())
            .collect();
        let xv: Vec<f64> =
            (0..d).map(|k| qd[k] + h * (0..stages).map(|j| a[(i, j)] * x[j * d + k]).sum::<f64>()).collect();
        (xq, xv)
    };
    let residual = |x: &DVector<f64>| {
        let mut out = DVector::zeros(stages * d);
        for i in 0..stages {
            let (sq, sv) = stage(x, i);
            let mut acc = vec![0.0; d];
            arm.accelerations(&Coordinates { q: &sq, qd: &sv }, torque, &mut acc);
            for k in 0..d {
                out[i * d + k] = x[i * d + k] - acc[k];
            }
        }
        out
    };
    let mut start = vec![0.0; d];
    arm.accelerations(&Coordinates { q, qd }, torque, &mut start);
    let mut x = DVector::from_iterator(stages * d, (0..stages).flat_map(|_| start.iter().copied()));
    for _ in 0..50 {
        let f = residual(&x);
        let jacobian = DMatrix::from_fn(stages * d, stages * d, |row, col| {
            let e = 1e-6 * x[col].abs().max(1.0);
            let (mut plus, mut minus) = (x.clone(), x.clone());
            plus[col] += e;
            minus[col] -= e;
            (residual(&plus)[row] - residual(&minus)[row]) / (2.0 * e)
        });
        let dx = jacobian.lu().solve(&(-f)).expect("the collocation Jacobian is regular");
        x += &dx;
        if dx.amax() <= 1e-15 * x.amax() {
            break;
        }
    }
    let q1 =
        (0..d).map(|k| q[k] + h * qd[k] + h * h * (0..stages).map(|j| b_bar[j] * x[j * d + k]).sum::<f64>()).collect();
    let qd1 = (0..d).map(|k| qd[k] + h * (0..stages).map(|j| b[j] * x[j * d + k]).sum::<f64>()).collect();
    (q1, qd1)
}

#[test]
fn each_step_solves_the_collocation_equations() {
    // A bent, moving, deflected arm under gravity, torques and damping; every step
    // from the state the integrator reached, against the dense solve from the same
    // state, so the predictor's history is exercised too. The iteration is run to
    // rounding here: what is tested is the equations it solves (its default tolerance
    // is the energy tests' business).
    for n_modes in [1, 4, 12] {
        let arm = Arm::new(Params { n_modes, g: 9.81, zeta: 0.05, ..default_params() });
        let mut q = vec![0.3, 0.9, 0.2];
        let mut qd = vec![1.2, -2.0, 0.8];
        // Each mode with about the same energy, as a torque's response would share it.
        for (j, omega) in Arm::new(Params { n_modes, ..default_params() }).natural_frequencies().iter().enumerate() {
            q.push(0.2 / omega * if j % 2 == 0 { 1.0 } else { -1.0 });
            qd.push(0.2 / (1.0 + j as f64));
        }
        let relative =
            |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| (x - y).abs() / y.abs().max(1e-3)).fold(0.0, f64::max);
        for (h, stages) in [1e-4, 1e-3, 1e-2].into_iter().flat_map(|h| (2..=MAX_STAGES).map(move |s| (h, s))) {
            let mut gauss = GaussLegendre::with_tolerance(1e-15);
            let (mut gq, mut gqd) = (q.clone(), qd.clone());
            let mut worst: f64 = 0.0;
            for i in 0..20 {
                let torque = [1.0 + (10.0 * i as f64 * h).sin(), -0.5, 0.3];
                let (rq, rqd) = collocation_step_by_newton(&arm, torque, &gq, &gqd, h, stages);
                gauss.integrate(&arm, torque, &mut gq, &mut gqd, h, 1, stages).expect("integration succeeds");
                worst = worst.max(relative(&gq, &rq)).max(relative(&gqd, &rqd));
            }
            println!(
                "n_modes {n_modes}, h {h:e} s, {stages} stages: largest relative difference from the dense solve \
                 {worst:.2e} ({} steps)",
                gauss.steps
            );
            assert!(
                worst <= 1e-11,
                "n_modes {n_modes}, h {h:e}, {stages} stages: {worst:e} from the collocation solution"
            );
        }
    }
}

#[test]
fn the_error_falls_as_the_order_of_each_stage_count() {
    // One mode and smooth torques, so that every frequency is resolved; the angles
    // after 1 s against RK4 in 1e-5 s steps, the iteration solved to rounding. s
    // stages have order 2s: halving the step divides the error by 2^(2s).
    let torque = |t: f64| [1.5 * (4.0 * t).sin(), -(6.0 * t).sin(), 0.8 * (3.0 * t).sin()];
    let params = Params { n_modes: 1, ..default_params() };
    // The torque is held over 20 ms whatever the step, so every run sees the same input.
    const HOLD: f64 = 20e-3;
    let held = |i: usize, h: f64| torque((i as f64 * h / HOLD + 1e-9).floor() * HOLD);
    let mut reference = Simulation::with_integrator(params.clone(), [0.0; 3], 1e-5, Integrator::Rk4);
    for i in 0..100_000 {
        reference.advance(held(i, 1e-5), 1e-5).expect("integration succeeds");
    }
    let arm = Arm::new(params);
    for (stages, coarse_step) in [(2, 4e-3), (3, 1e-2), (4, 2e-2)] {
        let error = |h: f64| {
            let mut gauss = GaussLegendre::with_tolerance(1e-15);
            let (mut q, mut qd) = (vec![0.0; arm.dof()], vec![0.0; arm.dof()]);
            for i in 0..(1.0 / h).round() as usize {
                gauss.integrate(&arm, held(i, h), &mut q, &mut qd, h, 1, stages).expect("integration succeeds");
            }
            q[..3].iter().zip(reference.q()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
        };
        let (coarse, fine) = (error(coarse_step), error(coarse_step / 2.0));
        let (ratio, expected) = (coarse / fine, 2f64.powi(2 * stages as i32));
        println!(
            "{stages} stages: max |θ error| after 1 s: {coarse:.3e} at {coarse_step:e} s, {fine:.3e} at half, \
             ratio {ratio:.1} (order {}: {expected})",
            2 * stages
        );
        assert!(
            ratio > 0.75 * expected && ratio < 1.25 * expected,
            "{stages} stages: ratio {ratio} is not 2^{}",
            2 * stages
        );
    }
}

#[test]
fn coarse_steps_that_strain_the_iteration_are_halved_not_failed() {
    // 0.05 s steps of 0.05 s each on a fast-moving arm: steps whose iteration stops
    // contracting (or meets a NaN) are taken in halves.
    let mut sim = Simulation::new(default_params(), [0.1, 0.2, 0.0], 0.05);
    let h = 0.05;
    for i in 0..200 {
        let t = i as f64 * h;
        let torque = [0.8 * (4.0 * t).sin(), -0.5, 0.3 * (3.0 * t).cos()];
        sim.advance(torque, h).unwrap_or_else(|e| panic!("t = {t}: {e}"));
    }
    assert!(sim.q().iter().chain(sim.qd()).all(|v| v.is_finite()));
}

/// The angles and the tip deflection after every communication step of `h` under the
/// test input (the committed torque table and the paper's disturbances), 5 s.
fn test_input_response(integrator: Integrator, n_modes: usize, max_step: f64, h: f64) -> Vec<[f64; 4]> {
    let table = testkit::torque_table();
    let mut sim = Simulation::with_integrator(Params { n_modes, ..default_params() }, [0.0; 3], max_step, integrator);
    let saturated = |tau: f64| tau.clamp(-6.0, 6.0);
    (0..(5.0 / h).round() as usize)
        .map(|i| {
            let (tau, d) = testkit::test_input(&table, i, h);
            sim.advance([0, 1, 2].map(|k| saturated(tau[k]) + d[k]), h).expect("integration succeeds");
            let q = sim.q();
            [q[0], q[1], q[2], sim.arm.deflection_at_station(q, 9)]
        })
        .collect()
}

/// The largest tip and angle differences between two responses, m and rad.
fn largest_differences(a: &[[f64; 4]], b: &[[f64; 4]]) -> (f64, f64) {
    a.iter().zip(b).fold((0.0, 0.0), |(tip, angle): (f64, f64), (x, y)| {
        let angles = (0..3).map(|k| (x[k] - y[k]).abs()).fold(0.0, f64::max);
        (tip.max((x[3] - y[3]).abs()), angle.max(angles))
    })
}

#[test]
fn the_default_is_within_a_micrometre_and_a_microradian_on_the_test_input() {
    // Against the same model by RK4 in 1e-5 s steps, at the communication steps of the
    // benchmark and every resolution it shows. RK4 at its own defaults misses the bar
    // at 4 modes and 1 ms, which is what the bar is for.
    let mut worst: (f64, f64) = (0.0, 0.0);
    for h in [1e-3, 2.5e-4] {
        for n_modes in [1, 4, 8, 12] {
            let reference = test_input_response(Integrator::Rk4, n_modes, 1e-5, h);
            let peak = reference.iter().map(|r| r[3].abs()).fold(0.0, f64::max);
            let (tip, angle) =
                largest_differences(&test_input_response(Integrator::Gauss, n_modes, DEFAULT_MAX_STEP, h), &reference);
            let plan =
                Simulation::new(Params { n_modes, ..default_params() }, [0.0; 3], DEFAULT_MAX_STEP).plan(h).unwrap();
            println!(
                "h {h:e} s, {n_modes:2} modes ({plan:?}): tip {tip:.2e} m, angles {angle:.2e} rad (peak tip {peak:.1e} m)"
            );
            assert!(peak > 0.01, "the test input must bend the beam (peak {peak:e} m)");
            assert!(tip <= 1e-6 && angle <= 1e-6, "h {h:e}, {n_modes} modes: tip {tip:e} m, angles {angle:e} rad");
            worst = (worst.0.max(tip), worst.1.max(angle));
        }
    }
    let reference = test_input_response(Integrator::Rk4, 4, 1e-5, 1e-3);
    let (tip, _) = largest_differences(&test_input_response(Integrator::Rk4, 4, DEFAULT_MAX_STEP, 1e-3), &reference);
    println!(
        "worst: tip {:.2e} m, angles {:.2e} rad; RK4 at its defaults, 4 modes, 1 ms: tip {tip:.2e} m",
        worst.0, worst.1
    );
    assert!(tip > 1e-6, "RK4 at 1 ms should miss the bar at 4 modes ({tip:e} m)");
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
        let through_the_abi: Vec<f64> =
            inst.trajectory(0, H, steps, &[vr("w_tip")], &drive).iter().map(|row| row[0]).collect();
        // The same torques straight into the physics, by that integrator, over the
        // spans the export layer passes: from where the last step ended to t + h, as the
        // trajectory's master gives t = i·h.
        let mut sim = Simulation::with_integrator(default_params(), [0.0; 3], DEFAULT_MAX_STEP, integrator);
        let mut ended = 0.0;
        let direct: Vec<f64> = (0..steps)
            .map(|i| {
                let t = i as f64 * H;
                let end = t + H;
                sim.advance([2.0 * (5.0 * t).sin(), (3.0 * t).cos(), 0.5], end - ended).unwrap();
                ended = end;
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

    // max_step is 0 (automatic) or at least 1e-7 s; between them, refused by name.
    let inst = instance("tiny-max-step");
    assert_eq!(inst.set_real(&[vr("max_step")], &[1e-9]), Fmi2Status::Ok);
    inst.setup(0.0, None);
    inst.enter_init();
    assert_eq!(inst.exit_init(), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["max_step = 0.000000001 s", "0 (automatic)"]));

    let inst = instance("unknown-integrator");
    assert_eq!(inst.set_string(&[vr("integrator")], &name("rk5")), Fmi2Status::Ok);
    inst.setup(0.0, None);
    inst.enter_init();
    assert_eq!(inst.exit_init(), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["integrator \"rk5\" is unknown", "\"gauss\"", "\"rk4\""]));
}

#[test]
fn the_plan_is_the_one_documented_and_an_explicit_max_step_caps_its_sub_steps() {
    let plan = |n_modes: usize, max_step: f64, h: f64| {
        Simulation::new(Params { n_modes, ..default_params() }, [0.0; 3], max_step).plan(h).expect("a plan")
    };
    let stages_and_steps = |p: Plan| (p.stages, p.steps);
    // The table of docs/model.md, "The automatic plan".
    for (n_modes, at_1ms, at_quarter) in
        [(1, (2, 1), (2, 1)), (4, (4, 1), (3, 1)), (8, (4, 2), (3, 1)), (12, (4, 2), (3, 1))]
    {
        let got = (
            stages_and_steps(plan(n_modes, DEFAULT_MAX_STEP, 1e-3)),
            stages_and_steps(plan(n_modes, DEFAULT_MAX_STEP, 2.5e-4)),
        );
        assert_eq!(got, (at_1ms, at_quarter), "{n_modes} modes: (stages, sub-steps) at 1 ms and 0.25 ms");
    }
    // An explicit max_step: sub-steps no longer than it, by the fewest stages that meet
    // the estimate there (4 modes: 2 stages fall short at 0.25 ms sub-steps), 4 if none do.
    assert_eq!(stages_and_steps(plan(4, 2.5e-4, 1e-3)), (3, 4));
    assert_eq!(stages_and_steps(plan(4, 1e-5, 1e-3)), (2, 100));
    assert_eq!(stages_and_steps(plan(12, 0.05, 0.05)), (MAX_STAGES, 1));
    // A step of a communication step's size but for its last bits has the same plan.
    assert_eq!(plan(4, DEFAULT_MAX_STEP, (5.0 + 1e-3) - 5.0), plan(4, DEFAULT_MAX_STEP, 1e-3));
    // RK4 when automatic: 1 ms sub-steps within its stability limit.
    let rk4 = |n_modes: usize, h: f64| {
        Simulation::with_integrator(Params { n_modes, ..default_params() }, [0.0; 3], DEFAULT_MAX_STEP, Integrator::Rk4)
            .plan(h)
            .expect("a plan")
            .steps
    };
    assert_eq!((rk4(4, 1e-3), rk4(4, 2e-3), rk4(12, 1e-3)), (1, 2, 10));
}
