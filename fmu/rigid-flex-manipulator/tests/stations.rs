//! The station outputs (the arm's points in the fixed frame, for the 3D view) against
//! what they must agree with: the tip outputs, the deflection outputs and the link
//! lengths.

use fmi_export::fmi2::xml::{guid, index_of};
use rigid_flex_manipulator::Plant;
use testkit::{built_library, Fmu, Instance};

fn vr(name: &str) -> u32 {
    index_of::<Plant>(name) as u32
}

fn read(inst: &Instance, names: &[String]) -> Vec<f64> {
    let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
    let mut out = vec![0.0; vrs.len()];
    inst.get_real_into(&vrs, &mut out).expect("outputs read");
    out
}

/// x_NN, y_NN, z_NN of every station, station by station.
fn station_names() -> Vec<String> {
    (1..=10).flat_map(|k| ["x", "y", "z"].map(|axis| format!("{axis}_{k:02}"))).collect()
}

#[test]
fn stations_lie_on_the_links_at_rest_and_end_at_the_tip_in_motion() {
    let fmu = Fmu::load(&built_library("rigid-flex-manipulator")).expect("plant library loads");
    let inst = Instance::new(&fmu, "stations", &guid::<Plant>()).expect("instantiates");
    let (theta1, theta2, theta3) = (0.3, 0.5, 0.2);
    inst.set_real(&[vr("theta1_0"), vr("theta2_0"), vr("theta3_0")], &[theta1, theta2, theta3]);
    inst.initialize(0.0, None);
    let (l1, l2) = (0.1, 0.6);
    // At rest the beam is straight: station k sits at l1 along the rigid link plus
    // k/10 · l2 along the flexible one, the elbow at l1.
    let at_rest = read(&inst, &station_names());
    let elbow = read(&inst, &["elbow_x".into(), "elbow_y".into(), "elbow_z".into()]);
    let point = |x: f64| {
        let r = l1 * f64::cos(theta1) + x * f64::cos(theta1 + theta2);
        [r * f64::cos(theta3), r * f64::sin(theta3), l1 * f64::sin(theta1) + x * f64::sin(theta1 + theta2)]
    };
    for axis in 0..3 {
        assert!((elbow[axis] - point(0.0)[axis]).abs() < 1e-15, "elbow axis {axis}: {elbow:?}");
    }
    for k in 0..10 {
        let expected = point((k + 1) as f64 / 10.0 * l2);
        for axis in 0..3 {
            let got = at_rest[3 * k + axis];
            assert!(
                (got - expected[axis]).abs() < 1e-15,
                "station {} axis {axis}: {got} against {}",
                k + 1,
                expected[axis]
            );
        }
        let from_elbow: f64 = (0..3).map(|a| (at_rest[3 * k + a] - elbow[a]).powi(2)).sum::<f64>().sqrt();
        assert!(
            (from_elbow - (k + 1) as f64 / 10.0 * l2).abs() < 1e-15,
            "station {} is {from_elbow} m from the elbow",
            k + 1
        );
    }
    // In motion the beam bends: the last station is the tip, and each station's offset
    // from the straight line is its deflection w_NN, normal to the link in its plane.
    inst.set_real(&[vr("tau1"), vr("tau2"), vr("tau3")], &[2.0, -1.5, 1.0]);
    let mut t = 0.0;
    for _ in 0..200 {
        assert_eq!(inst.do_step(t, 1e-3), fmi_export::fmi2::types::Fmi2Status::Ok);
        t += 1e-3;
    }
    let stations = read(&inst, &station_names());
    let tip = read(&inst, &["tip_x".into(), "tip_y".into(), "tip_z".into()]);
    for axis in 0..3 {
        assert!((stations[27 + axis] - tip[axis]).abs() < 1e-15, "station 10 against the tip: {stations:?} {tip:?}");
    }
    let angles = read(&inst, &["theta1".into(), "theta2".into(), "theta3".into()]);
    let deflections = read(&inst, &(1..=10).map(|k| format!("w_{k:02}")).collect::<Vec<_>>());
    assert!(deflections[9].abs() > 1e-4, "the torques must bend the beam ({} m)", deflections[9]);
    let elbow = read(&inst, &["elbow_x".into(), "elbow_y".into(), "elbow_z".into()]);
    let (phi, base) = (angles[0] + angles[1], angles[2]);
    let along = [phi.cos() * base.cos(), phi.cos() * base.sin(), phi.sin()];
    let normal = [-phi.sin() * base.cos(), -phi.sin() * base.sin(), phi.cos()];
    for k in 0..10 {
        let offset: Vec<f64> = (0..3).map(|a| stations[3 * k + a] - elbow[a]).collect();
        let dot = |u: &[f64; 3]| (0..3).map(|a| u[a] * offset[a]).sum::<f64>();
        assert!((dot(&along) - (k + 1) as f64 / 10.0 * l2).abs() < 1e-14, "station {} along the link", k + 1);
        assert!((dot(&normal) - deflections[k]).abs() < 1e-14, "station {} off the link by w_{:02}", k + 1, k + 1);
    }
}
