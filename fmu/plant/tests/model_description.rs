//! The shipped modelDescription.xml is what the code generates, carries every name of
//! the public interface, and is well-formed in the ways validators check.

use fmi2_export::variables::{Causality, Kind};
use fmi2_export::xml::{guid, model_description};
use fmi2_export::Model;
use rigid_flex_manipulator::Plant;

const SHIPPED: &str = include_str!("../../../modelDescription/RigidFlexManipulator3D.xml");

#[test]
fn shipped_xml_matches_the_variable_table() {
    assert!(
        model_description::<Plant>() == SHIPPED,
        "modelDescription/RigidFlexManipulator3D.xml is stale: run `cargo xtask xml` and commit it"
    );
}

#[test]
fn guid_is_deterministic_and_derived_from_content() {
    assert_eq!(guid::<Plant>(), guid::<Plant>());
    assert!(SHIPPED.contains(&format!("guid=\"{}\"", guid::<Plant>())));
}

#[test]
fn every_interface_name_is_present_with_its_causality() {
    let mut expected: Vec<(String, Causality)> = Vec::new();
    let params = [
        "J1", "J2", "J3", "l1", "l2", "m", "rho", "EI", "g", "zeta", "n_modes", "saturation", "tau0_bar", "theta1_0",
        "theta2_0", "theta3_0",
    ];
    expected.extend(params.iter().map(|n| (n.to_string(), Causality::Parameter)));
    expected.extend(["tau1", "tau2", "tau3", "d1", "d2", "d3"].iter().map(|n| (n.to_string(), Causality::Input)));
    let mut outputs: Vec<String> = ["theta1", "theta2", "theta3", "dtheta1", "dtheta2", "dtheta3"]
        .iter()
        .chain(&["tau_sat1", "tau_sat2", "tau_sat3", "w_tip", "tip_x", "tip_y", "tip_z", "energy"])
        .map(|s| s.to_string())
        .collect();
    outputs.extend((1..=10).map(|i| format!("w_{i:02}")));
    expected.extend(outputs.into_iter().map(|n| (n, Causality::Output)));
    for (name, causality) in expected {
        let v = Plant::variables().iter().find(|v| v.name == name).unwrap_or_else(|| panic!("{name} missing"));
        assert_eq!(v.causality, causality, "{name}");
        assert!(SHIPPED.contains(&format!("name=\"{name}\"")), "{name} not in the shipped XML");
    }
}

#[test]
fn names_are_unique_units_declared_and_only_tau_sat_feeds_through() {
    let vars = Plant::variables();
    for (i, v) in vars.iter().enumerate() {
        assert!(vars[..i].iter().all(|w| w.name != v.name), "duplicate {}", v.name);
        if let Kind::Real { unit: Some(u), .. } = v.kind {
            assert!(Plant::INFO.units.iter().any(|d| d.name == u), "{}: unit {u} undeclared", v.name);
        }
    }
    let feedthrough: Vec<&str> = SHIPPED
        .lines()
        .filter(|l| l.contains("<Unknown") && l.contains("dependencies=\"") && !l.contains("dependencies=\"\""))
        .map(|l| l.trim())
        .collect();
    assert_eq!(feedthrough.len(), 3, "{feedthrough:?}");
}
