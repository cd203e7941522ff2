//! The controller's ModelStructure against the truth: every known (input, parameter)
//! perturbed alone before initialization, and every input while stepping; an output
//! may change only with what its `dependencies` list, and must change with each of them
//! at one of the operating points (testkit::dependencies). The points learn from a
//! recorded trial, so what the memory feeds into the outputs shows.

use ailc_controller::Controller;
use fmi_export::fmi2::types::Fmi2Status;
use fmi_export::fmi2::xml::{guid, index_of};
use std::ffi::CString;
use testkit::dependencies::{assert_agree, declared, observed_initial, observed_stepping, Value};
use testkit::{built_library, Fmu, Instance};

fn fmu() -> Fmu {
    Fmu::load(&built_library("ailc-controller")).expect("controller library loads")
}

fn vr(name: &str) -> u32 {
    index_of::<Controller>(name) as u32
}

/// A trial of 0.2 s with moving inputs, recorded into `file`.
fn record_a_trial(fmu: &Fmu, file: &str) {
    let inst = Instance::new(fmu, "recorder", &guid::<Controller>()).unwrap();
    let name = CString::new(file).unwrap();
    assert_eq!(inst.set_string(&[vr("memory_file")], &[name]), Fmi2Status::Ok);
    inst.initialize(0.0, Some(0.2));
    let h = 1e-3;
    for k in 0..200 {
        let t = k as f64 * h;
        let inputs = [0.05 * t.sin(), 0.1 * t, -0.02, 0.3 * (3.0 * t).cos(), -0.2, 0.1 * t - 0.2];
        let names = ["theta1", "theta2", "theta3", "dtheta1", "dtheta2", "dtheta3"];
        assert_eq!(inst.set_real(&names.map(vr), &inputs), Fmi2Status::Ok);
        assert_eq!(inst.do_step(t, h), Fmi2Status::Ok);
    }
    assert_eq!(inst.terminate(), Fmi2Status::Ok, "{:?}", inst.callbacks.messages());
}

fn points(memory: &str) -> Vec<Vec<(&'static str, Value)>> {
    let moving = vec![
        ("theta1", Value::Real(0.05)),
        ("theta2", Value::Real(0.1)),
        ("theta3", Value::Real(0.02)),
        ("dtheta1", Value::Real(0.1)),
        ("dtheta2", Value::Real(-0.2)),
        ("dtheta3", Value::Real(0.3)),
        ("dtheta_d1", Value::Real(0.05)),
        ("dtheta_d2", Value::Real(0.1)),
        ("dtheta_d3", Value::Real(-0.1)),
        ("memory_file", Value::String(memory.to_string())),
        // Gains may differ from the recorded ones, so each can be perturbed.
        ("allow_other_gains", Value::Boolean(true)),
    ];
    // The same with reference shaping: the reference starts at the measured angles.
    let mut shaped = moving.clone();
    shaped.push(("reference_rise_time", Value::Real(2.0)));
    // And with PD-type learning (from no memory: the recorded one is of the D-type law,
    // which allow_other_gains, perturbed, would turn into an error): the learned term
    // then sees the error itself.
    let mut pd_type: Vec<_> = moving.iter().filter(|(n, _)| *n != "memory_file").cloned().collect();
    pd_type.extend([("gamma_p1", Value::Real(5.0)), ("gamma_p2", Value::Real(5.0)), ("gamma_p3", Value::Real(5.0))]);
    vec![moving, shaped, pd_type]
}

/// Runs `body` with the library and the operating points, a recorded trial in a
/// scratch folder of its own.
fn with_points(test: &str, body: impl FnOnce(&Fmu, &[Vec<(&'static str, Value)>])) {
    let fmu = fmu();
    let dir = std::env::temp_dir().join(format!("ailc-dependencies-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let memory = dir.join("memory.csv");
    record_a_trial(&fmu, memory.to_str().unwrap());
    body(&fmu, &points(memory.to_str().unwrap()));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn initial_unknowns_depend_on_exactly_the_knowns_they_declare() {
    with_points("initial", |fmu, points| {
        let observed = observed_initial::<Controller>(fmu, points, &[("memory_file", Value::String(String::new()))]);
        assert_agree(&observed, &declared::<Controller>(true));
    });
}

#[test]
fn outputs_depend_directly_on_exactly_the_inputs_they_declare() {
    with_points("stepping", |fmu, points| {
        // At the first communication point (the shaped reference's start still follows
        // the measured angles) and after 20 steps.
        let mut observed = observed_stepping::<Controller>(fmu, points, 0, 1e-3);
        for (output, inputs) in observed_stepping::<Controller>(fmu, points, 20, 1e-3) {
            observed.entry(output).or_default().extend(inputs);
        }
        assert_agree(&observed, &declared::<Controller>(false));
    });
}
