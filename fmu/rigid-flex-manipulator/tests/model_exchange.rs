//! The plant as Model Exchange through its exported C functions: the state machine
//! of FMI 2.0 §3.2.3, the state vector the table declares, derivatives that are the
//! physics the Co-Simulation step integrates, and a solver of the test's own that,
//! integrating them, reproduces the Co-Simulation run.

use fmi_export::fmi2::types::*;
use fmi_export::fmi2::xml::{guid, index_of};
use fmi_export::state_vector::states;
use rigid_flex_manipulator::fmu::default_params;
use rigid_flex_manipulator::physics::arm::{Arm, Coordinates};
use rigid_flex_manipulator::Plant;
use testkit::{built_library, test_input, torque_table, Fmu, Instance};

/// (θ1..3, η_1..12, θ̇1..3, η̇_1..12).
const NX: usize = 30;
const RATES: usize = 15;

fn fmu() -> Fmu {
    Fmu::load(&built_library("rigid-flex-manipulator")).expect("plant library loads")
}

fn vr(name: &str) -> u32 {
    index_of::<Plant>(name) as u32
}

fn model_exchange<'a>(fmu: &'a Fmu, settings: &[(&str, f64)]) -> Instance<'a> {
    let inst = Instance::new_model_exchange(fmu, "plant", &guid::<Plant>()).expect("instantiates as ME");
    for (name, value) in settings {
        let status = match *name {
            "n_modes" => inst.set_integer(&[vr(name)], &[*value as i32]),
            _ => inst.set_real(&[vr(name)], &[*value]),
        };
        assert_eq!(status, Fmi2Status::Ok, "{name}: {:?}", inst.callbacks.messages());
    }
    inst.initialize(0.0, None);
    inst
}

/// A generic state: the arm turning, every mode deflected and moving.
fn generic_state() -> Vec<f64> {
    let mut x = vec![0.3, 0.5, 0.2];
    x.extend((1..=12).map(|j| 1e-3 / (j * j) as f64));
    x.extend([0.4, -0.6, 0.7]);
    x.extend((1..=12).map(|j| 0.05 / j as f64));
    x
}

#[test]
fn the_state_vector_is_the_tables_with_its_nominals() {
    let names: Vec<&str> = states::<Plant>().map(|v| v.name).collect();
    let mut expected: Vec<String> = ["theta1", "theta2", "theta3"].map(String::from).to_vec();
    expected.extend((1..=12).map(|j| format!("eta_{j:02}")));
    expected.extend(["dtheta1", "dtheta2", "dtheta3"].map(String::from));
    expected.extend((1..=12).map(|j| format!("deta_{j:02}")));
    assert_eq!(names, expected);

    let fmu = fmu();
    let inst = Instance::new_model_exchange(&fmu, "plant", &guid::<Plant>()).unwrap();
    // Nominals are known from instantiation on (a solver sizes its tolerances first).
    let nominals = inst.nominals(NX).unwrap();
    for (k, name) in names.iter().enumerate() {
        let expected = match name {
            n if n.starts_with("eta_") => 1e-5,
            n if n.starts_with("deta_") => 1e-3,
            _ => 1.0,
        };
        assert_eq!(nominals[k], expected, "{name}");
    }
    assert_eq!(inst.nominals(NX - 1), Err(Fmi2Status::Error), "a wrong nx is refused");
    assert!(inst.callbacks.logged(&["nx = 29", "30 continuous states"]));
}

#[test]
fn the_calling_sequence_is_model_exchanges() {
    let fmu = fmu();
    let inst = Instance::new_model_exchange(&fmu, "plant", &guid::<Plant>()).unwrap();
    assert_eq!(inst.set_real(&[vr("theta1_0")], &[0.4]), Fmi2Status::Ok);
    assert_eq!(inst.set_integer(&[vr("n_modes")], &[2]), Fmi2Status::Ok);
    assert_eq!(inst.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(inst.enter_init(), Fmi2Status::Ok);
    // The initial state is readable in Initialization Mode, the derivatives are not yet.
    let x0 = inst.continuous_states(NX).unwrap();
    assert_eq!(x0[0], 0.4);
    assert!(x0[1..].iter().all(|&v| v == 0.0), "{x0:?}");
    assert_eq!(inst.derivatives(NX), Err(Fmi2Status::Error));
    assert_eq!(inst.exit_init(), Fmi2Status::Ok);

    // Event Mode: no step, no state set; the event iteration converges at once.
    assert_eq!(inst.do_step(0.0, 1e-3), Fmi2Status::Error);
    assert_eq!(inst.set_continuous_states(&generic_state()), Fmi2Status::Error);
    let (status, info) = inst.new_discrete_states();
    assert_eq!(status, Fmi2Status::Ok);
    assert_eq!(info, Fmi2EventInfo::default(), "no event, no next event time");
    // A tunable parameter changes in Event Mode ...
    assert_eq!(inst.set_real(&[vr("g")], &[9.81]), Fmi2Status::Ok);
    assert_eq!(inst.set_real(&[vr("EI")], &[10.0]), Fmi2Status::Error, "a fixed one does not");
    assert_eq!(inst.enter_continuous_time_mode(), Fmi2Status::Ok);
    // ... but not in Continuous-Time Mode, where only the continuous inputs do.
    assert_eq!(inst.set_real(&[vr("g")], &[1.0]), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["'g'", "Continuous-Time Mode", "fmi2EnterEventMode"]));
    assert_eq!(inst.set_real(&[vr("tau1")], &[1.0]), Fmi2Status::Ok);
    assert_eq!(inst.set_boolean(&[vr("saturation")], &[false]), Fmi2Status::Error);

    assert_eq!(inst.set_time(0.01), Fmi2Status::Ok);
    assert_eq!(inst.set_time(f64::NAN), Fmi2Status::Error);
    let x = generic_state();
    assert_eq!(inst.set_continuous_states(&x), Fmi2Status::Ok);
    let dx = inst.derivatives(NX).unwrap();
    assert!(dx.iter().all(|v| v.is_finite()));
    assert_eq!(inst.completed_integrator_step(), (Fmi2Status::Ok, (FMI2_FALSE, FMI2_FALSE)));
    assert_eq!(inst.event_indicators(0), Ok(vec![]));
    assert_eq!(inst.event_indicators(1), Err(Fmi2Status::Error), "there are none");
    assert_eq!(inst.new_discrete_states().0, Fmi2Status::Error, "not in Continuous-Time Mode");

    // A NaN state is refused and changes nothing.
    let mut bad = x.clone();
    bad[4] = f64::NAN;
    assert_eq!(inst.set_continuous_states(&bad), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["x[4] (eta_02) = NaN"]));
    assert_eq!(inst.derivatives(NX).unwrap(), dx);
    assert_eq!(inst.set_continuous_states(&x[..NX - 1]), Fmi2Status::Error);

    assert_eq!(inst.enter_event_mode(), Fmi2Status::Ok);
    assert_eq!(inst.enter_continuous_time_mode(), Fmi2Status::Ok);
    assert_eq!(inst.terminate(), Fmi2Status::Ok);
    assert_eq!(inst.derivatives(NX).unwrap(), dx, "readable after termination");
    assert_eq!(inst.reset(), Fmi2Status::Ok);
    assert_eq!(inst.continuous_states(NX), Err(Fmi2Status::Error), "Instantiated again");
}

#[test]
fn co_simulation_instances_refuse_model_exchange_calls_and_states() {
    let fmu = fmu();
    let cs = Instance::new(&fmu, "cs", &guid::<Plant>()).unwrap();
    cs.initialize(0.0, None);
    assert_eq!(cs.enter_event_mode(), Fmi2Status::Error);
    assert_eq!(cs.enter_continuous_time_mode(), Fmi2Status::Error);
    assert_eq!(cs.set_time(0.0), Fmi2Status::Error);

    // An FMU state carries its interface's state machine: a Model Exchange one is not
    // restored into a Co-Simulation instance.
    let me = model_exchange(&fmu, &[]);
    let bytes = me.serialize(me.get_state());
    let foreign = cs.deserialize(&bytes).expect("the bytes are ours");
    assert_eq!(cs.set_state(foreign), Fmi2Status::Error);
    assert!(cs.callbacks.logged(&["Event Mode", "another interface"]));
    assert_eq!(cs.do_step(0.0, 1e-3), Fmi2Status::Ok, "the instance is unchanged");
}

#[test]
fn the_derivatives_are_the_physics_of_the_co_simulation_step() {
    let fmu = fmu();
    let settings = [("g", 9.81), ("zeta", 0.02), ("n_modes", 12.0), ("tau1", 7.5), ("tau2", -0.5), ("d3", 0.2)];
    let inst = model_exchange(&fmu, &settings);
    assert_eq!(inst.enter_continuous_time_mode(), Fmi2Status::Ok);
    let x = generic_state();
    assert_eq!(inst.set_continuous_states(&x), Fmi2Status::Ok);
    assert_eq!(inst.continuous_states(NX).unwrap(), x);
    let dx = inst.derivatives(NX).unwrap();

    // The same numbers through the der(...) variables and through the states' own.
    let derivative_vrs: Vec<u32> = states::<Plant>().map(|s| vr(&format!("der({})", s.name))).collect();
    assert_eq!(inst.get_real(&derivative_vrs).unwrap(), dx);
    let state_vrs: Vec<u32> = states::<Plant>().map(|s| vr(s.name)).collect();
    assert_eq!(inst.get_real(&state_vrs).unwrap(), x);

    // The position rows are the rates; the rate rows are Arm::accelerations with the
    // torques saturated (7.5 N m to the bound of 6) and the disturbances added.
    assert_eq!(&dx[..RATES], &x[RATES..]);
    let mut params = default_params();
    (params.g, params.zeta, params.n_modes) = (9.81, 0.02, 12);
    let arm = Arm::new(params);
    let (mut q, mut qd) = (x[..RATES].to_vec(), x[RATES..].to_vec());
    let mut qdd = vec![0.0; RATES];
    arm.accelerations(&Coordinates { q: &q, qd: &qd }, [6.0, -0.5, 0.2], &mut qdd);
    assert_eq!(&dx[RATES..], &qdd[..]);

    // With fewer modes the unused ones are zero, stay zero, and whatever a solver
    // sets them to changes nothing.
    let inst = model_exchange(&fmu, &[("n_modes", 4.0), ("g", 9.81)]);
    assert_eq!(inst.enter_continuous_time_mode(), Fmi2Status::Ok);
    assert_eq!(inst.set_continuous_states(&x), Fmi2Status::Ok);
    let read = inst.continuous_states(NX).unwrap();
    let dx = inst.derivatives(NX).unwrap();
    for k in (7..RATES).chain(RATES + 7..NX) {
        assert_eq!((read[k], dx[k]), (0.0, 0.0), "state {k}");
    }
    (q, qd) = (x[..7].to_vec(), x[RATES..RATES + 7].to_vec());
    let mut params = default_params();
    params.g = 9.81;
    let mut qdd = vec![0.0; 7];
    Arm::new(params).accelerations(&Coordinates { q: &q, qd: &qd }, [0.0; 3], &mut qdd);
    assert_eq!(&dx[RATES..RATES + 7], &qdd[..]);
}

/// The classical RK4 over the FMU's derivatives, step `h`, the inputs held over each
/// millisecond of the test input: a solver the plant's code never saw.
fn integrate_model_exchange(inst: &Instance, seconds: f64, h: f64) -> Vec<[f64; 3]> {
    let table = torque_table();
    let per_input = (1e-3 / h).round() as usize;
    let rows = (seconds / 1e-3).round() as usize;
    let mut x = inst.continuous_states(NX).unwrap();
    let mut out = Vec::with_capacity(rows);
    let rhs = |t: f64, x: &[f64]| {
        assert_eq!(inst.set_time(t), Fmi2Status::Ok);
        assert_eq!(inst.set_continuous_states(x), Fmi2Status::Ok);
        inst.derivatives(NX).unwrap()
    };
    let stage = |x: &[f64], k: &[f64], c: f64| -> Vec<f64> { x.iter().zip(k).map(|(x, k)| x + c * k).collect() };
    for i in 0..rows {
        let (tau, d) = test_input(&table, i, 1e-3);
        // Inputs change in Event Mode in a solver that stops at their changes.
        assert_eq!(inst.enter_event_mode(), Fmi2Status::Ok);
        let inputs = ["tau1", "tau2", "tau3", "d1", "d2", "d3"].map(vr);
        assert_eq!(inst.set_real(&inputs, &[tau[0], tau[1], tau[2], d[0], d[1], d[2]]), Fmi2Status::Ok);
        assert_eq!(inst.new_discrete_states().0, Fmi2Status::Ok);
        assert_eq!(inst.enter_continuous_time_mode(), Fmi2Status::Ok);
        for s in 0..per_input {
            let t = i as f64 * 1e-3 + s as f64 * h;
            let k1 = rhs(t, &x);
            let k2 = rhs(t + h / 2.0, &stage(&x, &k1, h / 2.0));
            let k3 = rhs(t + h / 2.0, &stage(&x, &k2, h / 2.0));
            let k4 = rhs(t + h, &stage(&x, &k3, h));
            for k in 0..NX {
                x[k] += h / 6.0 * (k1[k] + 2.0 * (k2[k] + k3[k]) + k4[k]);
            }
        }
        assert_eq!(inst.set_continuous_states(&x), Fmi2Status::Ok);
        assert_eq!(inst.completed_integrator_step().0, Fmi2Status::Ok);
        out.push(inst.get_real(&["theta1", "theta2", "w_tip"].map(vr)).unwrap().try_into().unwrap());
    }
    out
}

#[test]
fn a_solver_integrating_the_derivatives_reproduces_the_co_simulation_run() {
    let fmu = fmu();
    let table = torque_table();
    for n_modes in [1.0, 4.0] {
        let settings = [("g", 9.81), ("n_modes", n_modes), ("theta1_0", 0.3)];
        let me = integrate_model_exchange(&model_exchange(&fmu, &settings), 1.0, 2e-5);

        let cs = Instance::new(&fmu, "cs", &guid::<Plant>()).unwrap();
        assert_eq!(cs.set_real(&[vr("g"), vr("theta1_0")], &[9.81, 0.3]), Fmi2Status::Ok);
        assert_eq!(cs.set_integer(&[vr("n_modes")], &[n_modes as i32]), Fmi2Status::Ok);
        cs.initialize(0.0, None);
        let (mut angle, mut deflection) = (0.0f64, 0.0f64);
        for (i, row) in me.iter().enumerate() {
            let (tau, d) = test_input(&table, i, 1e-3);
            let inputs = ["tau1", "tau2", "tau3", "d1", "d2", "d3"].map(vr);
            assert_eq!(cs.set_real(&inputs, &[tau[0], tau[1], tau[2], d[0], d[1], d[2]]), Fmi2Status::Ok);
            assert_eq!(cs.do_step(i as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
            let cs_row = cs.get_real(&["theta1", "theta2", "w_tip"].map(vr)).unwrap();
            angle = angle.max((row[0] - cs_row[0]).abs()).max((row[1] - cs_row[1]).abs());
            deflection = deflection.max((row[2] - cs_row[2]).abs());
        }
        // The Co-Simulation default is within 1.6e-7 m and 1e-7 rad of the converged
        // run (tests/integrator.rs); RK4 at 20 µs is closer still.
        assert!(angle < 2e-7 && deflection < 3e-7, "{n_modes} modes: {angle:e} rad, {deflection:e} m");
    }
}
