//! The shipped modelDescription.xml is what the code generates and carries every name
//! of the public interface (`docs/interface.md`).

use ailc_controller::Controller;
use fmi_export::variables::Causality;
use testkit::description::*;

const SHIPPED: &str = include_str!("../../../modelDescription/AILCController.xml");
const SHIPPED_FMI3: &str = include_str!("../../../modelDescription/fmi3/AILCController.xml");

#[test]
fn shipped_xml_matches_the_variable_table() {
    assert_shipped_matches::<Controller>(SHIPPED);
    assert_shipped_matches_fmi3::<Controller>(SHIPPED_FMI3);
    assert_well_formed::<Controller>();
}

#[test]
fn every_interface_name_is_present_with_its_causality() {
    let parameters = [
        "kp1",
        "kp2",
        "kp3",
        "kd1",
        "kd2",
        "kd3",
        "gamma1",
        "gamma2",
        "gamma3",
        "tau_bar1",
        "tau_bar2",
        "tau_bar3",
        "learning",
        "memory_file",
        "reference_rise_time",
        "gamma_p1",
        "gamma_p2",
        "gamma_p3",
    ];
    assert_interface::<Controller>(SHIPPED, &parameters, Causality::Parameter);
    let inputs = [
        "theta1",
        "theta2",
        "theta3",
        "dtheta1",
        "dtheta2",
        "dtheta3",
        "theta_d1",
        "theta_d2",
        "theta_d3",
        "dtheta_d1",
        "dtheta_d2",
        "dtheta_d3",
    ];
    assert_interface::<Controller>(SHIPPED, &inputs, Causality::Input);
    let outputs = [
        "tau1",
        "tau2",
        "tau3",
        "tau_ilc1",
        "tau_ilc2",
        "tau_ilc3",
        "delta_hat1",
        "delta_hat2",
        "delta_hat3",
        "e1",
        "e2",
        "e3",
        "trial",
        "theta_ref1",
        "theta_ref2",
        "theta_ref3",
    ];
    assert_interface::<Controller>(SHIPPED, &outputs, Causality::Output);
}

#[test]
fn commands_and_errors_feed_through_from_the_measurements() {
    // tau, tau_ilc, delta_hat, e and theta_ref of each joint: 15 outputs with direct
    // dependencies.
    assert_eq!(feedthrough_lines::<Controller>(SHIPPED).len(), 15);
}
