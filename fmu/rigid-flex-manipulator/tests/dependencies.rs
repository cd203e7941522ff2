//! The plant's ModelStructure against the truth: every known (input, parameter)
//! perturbed alone before initialization, every input while stepping, and every
//! continuous state and input while integrating as Model Exchange; an unknown may
//! change only with what its `dependencies` list, and must change with each of them
//! at one of the operating points (testkit::dependencies).

use rigid_flex_manipulator::Plant;
use testkit::dependencies::{
    assert_agree, declared, declared_integrating, observed_initial, observed_integrating, observed_stepping,
    StatePoint, Value,
};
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
    let points = [posed(1.0, true), posed(10.0, true), posed(10.0, false)];
    // A mode's derivative depends on anything only where n_modes reaches it.
    let finest = points.clone().map(|mut point| {
        point.push(("n_modes", Value::Integer(12)));
        point
    });
    points.into_iter().chain(finest).collect()
}

#[test]
fn initial_unknowns_depend_on_exactly_the_knowns_they_declare() {
    // The integrator changes no initial value.
    let observed = observed_initial::<Plant>(&fmu(), &points(), &[("integrator", Value::String("rk4".into()))]);
    assert_agree(&observed, &declared::<Plant>(true));
}

#[test]
fn outputs_depend_directly_on_exactly_the_inputs_they_declare() {
    let observed = observed_stepping::<Plant>(&fmu(), &points(), 20, 1e-3);
    assert_agree(&observed, &declared::<Plant>(false));
}

/// A state off every degenerate point: the arm turning, the beam deflected in every
/// mode and moving (zero rates would hide the velocity terms), 12 modes, gravity and
/// damping on (they hide the angle and the rate terms otherwise).
fn integrating_points() -> Vec<StatePoint<'static>> {
    let mut x = vec![0.3, 0.5, 0.2];
    x.extend((1..=12).map(|j| 1e-3 / (j * j) as f64));
    x.extend([0.4, -0.6, 0.7]);
    x.extend((1..=12).map(|j| 0.05 / j as f64));
    points()
        .into_iter()
        .map(|mut point| {
            if !point.iter().any(|(name, _)| *name == "n_modes") {
                point.push(("n_modes", Value::Integer(12)));
            }
            point.push(("zeta", Value::Real(0.02)));
            (point, x.clone())
        })
        .collect()
}

#[test]
fn outputs_and_derivatives_depend_on_exactly_the_states_and_inputs_they_declare() {
    let observed = observed_integrating::<Plant>(&fmu(), &integrating_points());
    assert_agree(&observed, &declared_integrating::<Plant>());
}
