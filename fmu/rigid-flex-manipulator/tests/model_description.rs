//! The shipped modelDescription.xml is what the code generates and carries every name
//! of the public interface (`docs/interface.md`).

use fmi_export::variables::Causality;
use rigid_flex_manipulator::Plant;
use testkit::description::*;

const SHIPPED: &str = include_str!("../../../modelDescription/RigidFlexManipulator3D.xml");
const SHIPPED_FMI3: &str = include_str!("../../../modelDescription/fmi3/RigidFlexManipulator3D.xml");

#[test]
fn shipped_xml_matches_the_variable_table() {
    assert_shipped_matches::<Plant>(SHIPPED);
    assert_shipped_matches_fmi3::<Plant>(SHIPPED_FMI3);
    assert_well_formed::<Plant>();
}

#[test]
fn every_interface_name_is_present_with_its_causality() {
    let parameters = [
        "J1",
        "J2",
        "J3",
        "l1",
        "l2",
        "m",
        "rho",
        "EI",
        "g",
        "zeta",
        "n_modes",
        "saturation",
        "tau0_bar",
        "theta1_0",
        "theta2_0",
        "theta3_0",
    ];
    assert_interface::<Plant>(SHIPPED, &parameters, Causality::Parameter);
    assert_interface::<Plant>(SHIPPED, &["tau1", "tau2", "tau3", "d1", "d2", "d3"], Causality::Input);
    let mut outputs: Vec<String> =
        ["theta1", "theta2", "theta3", "dtheta1", "dtheta2", "dtheta3", "tau_sat1", "tau_sat2"]
            .iter()
            .chain(&["tau_sat3", "w_tip", "tip_x", "tip_y", "tip_z", "energy"])
            .map(|s| s.to_string())
            .collect();
    outputs.extend((1..=10).map(|i| format!("w_{i:02}")));
    let outputs: Vec<&str> = outputs.iter().map(String::as_str).collect();
    assert_interface::<Plant>(SHIPPED, &outputs, Causality::Output);
}

#[test]
fn only_the_saturated_torques_feed_through() {
    assert_eq!(feedthrough_lines::<Plant>(SHIPPED).len(), 3, "{:?}", feedthrough_lines::<Plant>(SHIPPED));
}
