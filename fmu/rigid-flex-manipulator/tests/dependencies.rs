//! The plant's ModelStructure against the truth: every known (input, parameter)
//! perturbed alone before initialization, and every input while stepping; an output
//! may change only with what its `dependencies` list, and must change with each of them
//! at one of the operating points (testkit::dependencies).

use rigid_flex_manipulator::Plant;
use testkit::dependencies::{declared, observed_initial, observed_stepping, Value};
use testkit::{built_library, Fmu};

fn fmu() -> Fmu {
    Fmu::load(&built_library("rigid-flex-manipulator")).expect("plant library loads")
}

/// Off the degenerate defaults (g = 0 and θ(0) = 0 hide gravity's share of the energy),
/// torques inside and beyond the saturation bound, saturation on and off.
fn points() -> Vec<Vec<(&'static str, Value)>> {
    let posed = |tau: f64, saturation: bool| {
        vec![
            ("g", Value::Real(9.81)),
            ("theta1_0", Value::Real(0.3)),
            ("theta2_0", Value::Real(0.5)),
            ("theta3_0", Value::Real(0.2)),
            ("tau1", Value::Real(tau)),
            ("tau2", Value::Real(-tau)),
            ("tau3", Value::Real(0.8 * tau)),
            ("d1", Value::Real(0.1)),
            ("d2", Value::Real(-0.2)),
            ("d3", Value::Real(0.3)),
            ("saturation", Value::Boolean(saturation)),
        ]
    };
    vec![posed(1.0, true), posed(10.0, true), posed(10.0, false)]
}

#[test]
fn initial_unknowns_depend_on_exactly_the_knowns_they_declare() {
    // The integrator changes no initial value.
    let observed = observed_initial::<Plant>(&fmu(), &points(), &[("integrator", Value::String("rk4".into()))]);
    assert_eq!(observed, declared::<Plant>(true));
}

#[test]
fn outputs_depend_directly_on_exactly_the_inputs_they_declare() {
    let observed = observed_stepping::<Plant>(&fmu(), &points(), 20, 1e-3);
    assert_eq!(observed, declared::<Plant>(false));
}
