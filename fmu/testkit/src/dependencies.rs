//! The true dependencies of a model's outputs, found by perturbation through the C
//! ABI, to hold the ModelStructure the variable table declares to account:
//! - at initialization, every known (input or parameter) is perturbed in turn before
//!   initialization, and the initial unknowns (outputs) that change depend on it;
//! - while stepping, after a few steps every input is perturbed and the outputs that
//!   change at once depend on it directly;
//! - while integrating (Model Exchange), at a given state every continuous state and
//!   every input is perturbed in turn, and the outputs and state derivatives that
//!   change depend on it.
//!
//! A result is the union over several operating points, since a dependency can be
//! dormant at one (a saturated torque does not move with its command; gravity's share
//! of the energy vanishes at g = 0).

use crate::{Fmu, Instance};
use fmi_export::fmi2::types::Fmi2Status;
use fmi_export::fmi2::xml::{guid, index_of};
use fmi_export::variables::{Causality, Dependencies, Kind};
use fmi_export::Model;
use std::collections::{BTreeMap, BTreeSet};
use std::ffi::CString;

/// A value set before initialization.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// Knowns set before initialization, and the continuous state to perturb around.
pub type StatePoint<'a> = (Vec<(&'a str, Value)>, Vec<f64>);

/// Unknown name → the names of the knowns it depends on.
pub type Map = BTreeMap<String, BTreeSet<String>>;

/// Asserts that the observed dependencies are the declared ones, listing only the
/// unknowns where they differ.
pub fn assert_agree(observed: &Map, declared: &Map) {
    let differences: Vec<String> = declared
        .keys()
        .chain(observed.keys())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .filter(|k| observed.get(*k) != declared.get(*k))
        .map(|k| format!("{k}: observed {:?}, declared {:?}", observed.get(k), declared.get(k)))
        .collect();
    assert!(differences.is_empty(), "dependencies differ:\n{}", differences.join("\n"));
}

/// The dependencies the table declares: at initialization (`initial`) or of the
/// Outputs on the inputs while stepping.
pub fn declared<M: Model>(initial: bool) -> Map {
    if initial {
        return initial_unknowns::<M>().map(|(_, v)| (v.name.to_string(), names(v.initial_dependencies))).collect();
    }
    let inputs = knowns::<M>(false);
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| {
            let on_inputs = names(v.dependencies).into_iter().filter(|n| inputs.contains(&n.as_str())).collect();
            (v.name.to_string(), on_inputs)
        })
        .collect()
}

/// The initial unknowns of ModelStructure (§2.2.8): outputs, calculated parameters,
/// continuous states and state derivatives (all calculated in our tables).
fn initial_unknowns<M: Model>() -> impl Iterator<Item = (usize, &'static fmi_export::Variable<M>)> {
    let states: Vec<&str> = fmi_export::state_vector::states::<M>().map(|v| v.name).collect();
    M::variables().iter().enumerate().filter(move |(_, v)| {
        matches!(v.causality, Causality::Output | Causality::CalculatedParameter)
            || v.derivative_of().is_some()
            || states.contains(&v.name)
    })
}

fn names(dependencies: Dependencies) -> BTreeSet<String> {
    match dependencies {
        Dependencies::None => BTreeSet::new(),
        Dependencies::On(names) => names.iter().map(|n| n.to_string()).collect(),
    }
}

/// The unknowns while integrating: the outputs and the state derivatives.
fn integrated_unknowns<M: Model>() -> impl Iterator<Item = (usize, &'static fmi_export::Variable<M>)> {
    M::variables().iter().enumerate().filter(|(_, v)| v.causality == Causality::Output || v.derivative_of().is_some())
}

/// The dependencies the table declares on the continuous states and inputs
/// (ModelStructure/Outputs and /Derivatives as a Model Exchange master reads them).
pub fn declared_integrating<M: Model>() -> Map {
    integrated_unknowns::<M>().map(|(_, v)| (v.name.to_string(), names(v.dependencies))).collect()
}

fn set<M: Model>(inst: &Instance, name: &str, value: &Value) {
    let vr = [index_of::<M>(name) as u32];
    let status = match value {
        Value::Real(x) => inst.set_real(&vr, &[*x]),
        Value::Integer(i) => inst.set_integer(&vr, &[*i]),
        Value::Boolean(b) => inst.set_boolean(&vr, &[*b]),
        Value::String(s) => inst.set_string(&vr, &[CString::new(s.as_str()).unwrap()]),
    };
    assert_eq!(status, Fmi2Status::Ok, "setting {name} = {value:?}: {:?}", inst.callbacks.messages());
}

/// Every output, read as f64 (Integers converted).
fn outputs<M: Model>(inst: &Instance) -> Vec<(String, f64)> {
    values(inst, M::variables().iter().enumerate().filter(|(_, v)| v.causality == Causality::Output))
}

/// The variables' values, read as f64 (Integers converted).
fn values<'v, M: 'v>(
    inst: &Instance,
    variables: impl Iterator<Item = (usize, &'v fmi_export::Variable<M>)>,
) -> Vec<(String, f64)> {
    variables
        .map(|(vr, v)| {
            let value = match v.kind {
                Kind::Integer { .. } => inst.get_integer(&[vr as u32]).map(|x| x[0] as f64),
                _ => inst.get_real(&[vr as u32]).map(|x| x[0]),
            };
            (v.name.to_string(), value.unwrap_or_else(|s| panic!("reading {}: {s:?}", v.name)))
        })
        .collect()
}

/// The value of a known at a point: the point's setting, or the table's start.
fn value_at<M: Model>(point: &[(&str, Value)], name: &str) -> Value {
    if let Some((_, v)) = point.iter().find(|(n, _)| *n == name) {
        return v.clone();
    }
    match &M::variables()[index_of::<M>(name)].kind {
        Kind::Real { start, .. } => Value::Real(start.expect("a known has a start")),
        Kind::Integer { start, .. } => Value::Integer(start.expect("a known has a start")),
        Kind::Boolean { start, .. } => Value::Boolean(start.expect("a known has a start")),
        Kind::String { start, .. } => Value::String(start.expect("a known has a start").to_string()),
    }
}

/// A nearby value inside the variable's range: Reals by 1 % (at least 0.01), Integers
/// by one, Booleans flipped, Strings to the alternative the caller gives.
fn perturbed<M: Model>(name: &str, value: &Value, alternatives: &[(&str, Value)]) -> Option<Value> {
    if let Some((_, v)) = alternatives.iter().find(|(n, _)| *n == name) {
        return Some(v.clone());
    }
    match (&M::variables()[index_of::<M>(name)].kind, value) {
        (Kind::Real { min, max, .. }, Value::Real(x)) => {
            let step = (0.01 * x.abs()).max(0.01);
            let up = x + step;
            Some(Value::Real(if max.is_some_and(|m| up > m) || min.is_some_and(|m| up < m) { x - step } else { up }))
        }
        (Kind::Integer { max, .. }, Value::Integer(i)) => {
            Some(Value::Integer(if max.is_some_and(|m| i + 1 > m) { i - 1 } else { i + 1 }))
        }
        (Kind::Boolean { .. }, Value::Boolean(b)) => Some(Value::Boolean(!b)),
        _ => None,
    }
}

/// An instance with the point's values set, initialized, its initial unknowns read
/// in initialization mode and after it (they must agree).
fn initialized<'a, M: Model>(fmu: &'a Fmu, point: &[(&str, Value)]) -> (Instance<'a>, Vec<(String, f64)>) {
    let inst = Instance::new(fmu, "dependencies", &guid::<M>()).expect("instantiates");
    for (name, value) in point {
        set::<M>(&inst, name, value);
    }
    assert_eq!(inst.setup(0.0, Some(1.0)), Fmi2Status::Ok);
    assert_eq!(inst.enter_init(), Fmi2Status::Ok);
    let during = values(&inst, initial_unknowns::<M>());
    assert_eq!(inst.exit_init(), Fmi2Status::Ok, "{point:?}: {:?}", inst.callbacks.messages());
    let after = values(&inst, initial_unknowns::<M>());
    for ((name, a), (_, b)) in during.iter().zip(&after) {
        assert!(a.to_bits() == b.to_bits(), "{name}: {a} in initialization mode, {b} after it ({point:?})");
    }
    (inst, after)
}

fn changed(reference: &[(String, f64)], now: &[(String, f64)]) -> Vec<String> {
    reference
        .iter()
        .zip(now)
        .filter(|((_, a), (_, b))| a.to_bits() != b.to_bits())
        .map(|((n, _), _)| n.clone())
        .collect()
}

fn knowns<M: Model>(initial: bool) -> Vec<&'static str> {
    M::variables()
        .iter()
        .filter(|v| v.causality == Causality::Input || (initial && v.causality == Causality::Parameter))
        .map(|v| v.name)
        .collect()
}

/// What each output's value after initialization depends on, over the points: each
/// known perturbed alone before initialization (Strings to their `alternatives`).
pub fn observed_initial<M: Model>(fmu: &Fmu, points: &[Vec<(&str, Value)>], alternatives: &[(&str, Value)]) -> Map {
    let mut found: Map = declared::<M>(true).into_keys().map(|k| (k, BTreeSet::new())).collect();
    for point in points {
        let (_, reference) = initialized::<M>(fmu, point);
        for known in knowns::<M>(true) {
            let Some(value) = perturbed::<M>(known, &value_at::<M>(point, known), alternatives) else {
                panic!("{known}: give an alternative value to perturb it with")
            };
            let mut moved: Vec<(&str, Value)> = point.iter().filter(|(n, _)| *n != known).cloned().collect();
            moved.push((known, value));
            let (_, now) = initialized::<M>(fmu, &moved);
            for unknown in changed(&reference, &now) {
                found.get_mut(&unknown).expect("an output").insert(known.to_string());
            }
        }
    }
    found
}

/// Which continuous states and inputs each output and state derivative depends on
/// while integrating, over the points: a Model Exchange instance initialized at the
/// point, put in Continuous-Time Mode at the point's state `x`, then each state
/// element (by 1e-3 of its magnitude or nominal) and each input perturbed alone.
pub fn observed_integrating<M: Model>(fmu: &Fmu, points: &[StatePoint]) -> Map {
    let mut found: Map = declared_integrating::<M>().into_keys().map(|k| (k, BTreeSet::new())).collect();
    let states: Vec<&str> = fmi_export::state_vector::states::<M>().map(|v| v.name).collect();
    let read = |inst: &Instance| values(inst, integrated_unknowns::<M>());
    for (point, x) in points {
        let inst = Instance::new_model_exchange(fmu, "dependencies", &guid::<M>()).expect("instantiates");
        for (name, value) in point {
            set::<M>(&inst, name, value);
        }
        inst.initialize(0.0, Some(1.0));
        assert_eq!(inst.enter_continuous_time_mode(), Fmi2Status::Ok);
        assert_eq!(inst.set_continuous_states(x), Fmi2Status::Ok, "{:?}", inst.callbacks.messages());
        let reference = read(&inst);
        let nominals = inst.nominals(x.len()).expect("nominals");
        for (i, state) in states.iter().enumerate() {
            let mut moved = x.clone();
            moved[i] += 1e-3 * x[i].abs().max(nominals[i]);
            assert_eq!(inst.set_continuous_states(&moved), Fmi2Status::Ok);
            // A state that is an output is a known itself (its `dependencies` are empty).
            for unknown in changed(&reference, &read(&inst)).into_iter().filter(|u| u != state) {
                found.get_mut(&unknown).expect("an unknown").insert(state.to_string());
            }
        }
        assert_eq!(inst.set_continuous_states(x), Fmi2Status::Ok);
        for input in knowns::<M>(false) {
            let original = value_at::<M>(point, input);
            set::<M>(&inst, input, &perturbed::<M>(input, &original, &[]).expect("a numeric input"));
            for unknown in changed(&reference, &read(&inst)) {
                found.get_mut(&unknown).expect("an unknown").insert(input.to_string());
            }
            set::<M>(&inst, input, &original);
        }
        assert!(changed(&reference, &read(&inst)).is_empty(), "the state and inputs set back: the unknowns return");
    }
    found
}

/// Which inputs each output depends on directly while stepping, over the points: after
/// `steps` steps of `h` from the point, each input perturbed alone and the outputs read
/// at once (then the input is set back, and the outputs must return).
pub fn observed_stepping<M: Model>(fmu: &Fmu, points: &[Vec<(&str, Value)>], steps: usize, h: f64) -> Map {
    let mut found: Map = declared::<M>(false).into_keys().map(|k| (k, BTreeSet::new())).collect();
    for point in points {
        let (inst, _) = initialized::<M>(fmu, point);
        for k in 0..steps {
            assert_eq!(inst.do_step(k as f64 * h, h), Fmi2Status::Ok, "{:?}", inst.callbacks.messages());
        }
        let reference = outputs::<M>(&inst);
        for input in knowns::<M>(false) {
            let original = value_at::<M>(point, input);
            set::<M>(&inst, input, &perturbed::<M>(input, &original, &[]).expect("a numeric input"));
            for unknown in changed(&reference, &outputs::<M>(&inst)) {
                found.get_mut(&unknown).expect("an output").insert(input.to_string());
            }
            set::<M>(&inst, input, &original);
            assert!(changed(&reference, &outputs::<M>(&inst)).is_empty(), "{input} set back: the outputs return");
        }
    }
    found
}
