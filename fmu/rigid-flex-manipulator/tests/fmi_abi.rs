//! The plant through its exported C functions, loaded with dlopen as a host would:
//! the shared conformance checks (calling sequences, bad arguments, reset, FMU state
//! round trips across instances and processes, independence of instances and
//! threads, instantiate/free and dlopen/dlclose cycles) and the plant's own.

use fmi_export::fmi2::types::*;
use fmi_export::fmi2::xml::{guid, index_of};
use rigid_flex_manipulator::Plant;
use std::ffi::CString;
use std::ptr;
use testkit::conformance::Subject;
use testkit::status;
use testkit::{built_library, Fmu, Instance};

fn fmu() -> Fmu {
    Fmu::load(&built_library("rigid-flex-manipulator")).expect("plant library loads")
}

fn vr(name: &str) -> u32 {
    index_of::<Plant>(name) as u32
}

fn instance<'a>(fmu: &'a Fmu, name: &str) -> Instance<'a> {
    Instance::new(fmu, name, &guid::<Plant>()).expect("instantiates")
}

const H: f64 = 1e-3;

fn outputs() -> Vec<u32> {
    ["theta1", "theta2", "theta3", "dtheta1", "w_tip", "energy"].iter().map(|n| vr(n)).collect()
}

/// Torques that change every step, so every output depends on the whole history.
fn drive(i: usize, inst: &Instance) {
    let t = i as f64 * H;
    let tau = [2.0 * (5.0 * t).sin(), (3.0 * t).cos(), 0.5];
    assert_eq!(inst.set_real(&[vr("tau1"), vr("tau2"), vr("tau3")], &tau), Fmi2Status::Ok);
}

fn run(inst: &Instance, steps: usize) -> Vec<Vec<f64>> {
    inst.trajectory(0, H, steps, &outputs(), &drive)
}

fn subject() -> Subject {
    Subject {
        crate_name: "rigid-flex-manipulator",
        guid: guid::<Plant>(),
        outputs: outputs(),
        drive,
        fixed_parameter: (vr("EI"), 12.0, -1.0),
        step: H,
    }
}

testkit::conformance_tests!(subject);

#[test]
fn a_normal_run_moves_the_arm_and_reports_start_values() {
    let fmu = fmu();
    let inst = instance(&fmu, "plant");
    assert_eq!(inst.set_real(&[vr("theta1_0")], &[0.25]), Fmi2Status::Ok);
    inst.setup(0.0, Some(1.0));
    inst.enter_init();
    assert_eq!(inst.get_real(&[vr("theta1"), vr("J1")]).unwrap(), vec![0.25, 0.15]);
    assert_eq!(inst.get_integer(&[vr("n_modes")]).unwrap(), vec![4]);
    assert_eq!(inst.exit_init(), Fmi2Status::Ok);
    let rows = run(&inst, 500);
    let last = rows.last().unwrap();
    assert!(last.iter().all(|x| x.is_finite()));
    assert!((last[0] - 0.25).abs() > 1e-3, "the shoulder moved under torque");
    assert_eq!(inst.terminate(), Fmi2Status::Ok);
    // SAFETY: checked non-NULL above; FMI returns NUL-terminated strings.
    let version = unsafe { std::ffi::CStr::from_ptr((fmu.functions().fmi2GetVersion)()) };
    assert_eq!(version.to_str().unwrap(), "2.0");
}

#[test]
fn bad_values_are_rejected_by_name_and_change_nothing() {
    let fmu = fmu();
    let inst = instance(&fmu, "bad");
    let cb = &inst.callbacks;
    assert_eq!(inst.set_real(&[vr("EI")], &[-1.0]), Fmi2Status::Error);
    assert!(cb.logged(&["'EI'", "-1", "outside"]));
    assert_eq!(inst.set_real(&[vr("rho")], &[0.0]), Fmi2Status::Error);
    assert_eq!(inst.set_integer(&[vr("n_modes")], &[0]), Fmi2Status::Error);
    assert_eq!(inst.set_integer(&[vr("n_modes")], &[99]), Fmi2Status::Error);
    assert!(cb.logged(&["'n_modes'", "99"]));
    assert_eq!(inst.set_real(&[999], &[1.0]), Fmi2Status::Error);
    assert!(cb.logged(&["unknown value reference 999"]));
    assert_eq!(inst.set_real(&[vr("n_modes")], &[3.0]), Fmi2Status::Error);
    assert!(cb.logged(&["'n_modes' of type Integer, not Real"]));
    assert_eq!(inst.set_real(&[vr("theta1")], &[1.0]), Fmi2Status::Error);
    assert!(cb.logged(&["'theta1'", "output"]));
    // A batch with one bad value sets none of them.
    assert_eq!(inst.set_real(&[vr("J1"), vr("l2")], &[0.5, f64::NAN]), Fmi2Status::Error);
    assert!(cb.logged(&["'l2'", "NaN"]));
    inst.initialize(0.0, Some(0.01));
    assert_eq!(inst.get_real(&[vr("J1")]).unwrap(), vec![0.15]);
    // After initialization: fixed parameters are frozen, tunable ones and inputs are not.
    assert_eq!(inst.set_real(&[vr("l1")], &[0.2]), Fmi2Status::Error);
    assert!(cb.logged(&["'l1' is a fixed parameter"]));
    assert_eq!(inst.set_real(&[vr("g")], &[9.81]), Fmi2Status::Ok);
    assert_eq!(inst.set_real(&[vr("tau1")], &[f64::INFINITY]), Fmi2Status::Error);
    assert_eq!(inst.set_real(&[vr("d2")], &[f64::NAN]), Fmi2Status::Error);
    assert!(cb.logged(&["'d2'", "NaN"]));
    // Steps: size, continuity, stop time.
    assert_eq!(inst.do_step(0.0, 0.0), Fmi2Status::Error);
    assert_eq!(inst.do_step(0.0, -H), Fmi2Status::Error);
    assert_eq!(inst.do_step(0.5, H), Fmi2Status::Error);
    assert!(cb.logged(&["currentCommunicationPoint = 0.5 does not continue"]));
    assert_eq!(inst.do_step(0.0, 0.02), Fmi2Status::Error);
    assert!(cb.logged(&["passes the stopTime"]));
    assert_eq!(inst.do_step(0.0, H), Fmi2Status::Ok, "rejected calls left the instance usable");
    // fmpy-style accumulated time, off by rounding, is accepted; steps may vary.
    let mut t = H;
    for h in [1e-5, 3e-3, 1e-4, 5.9e-3 - 1e-5] {
        assert_eq!(inst.do_step(t + 1e-15, h), Fmi2Status::Ok);
        t += h;
    }
    let names = [CString::new("nonsense").unwrap()];
    let ptrs: Vec<_> = names.iter().map(|n| n.as_ptr()).collect();
    assert_eq!(
        // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
        // must check every pointer it is given, which is what these tests hold it to.
        unsafe { status((fmu.functions().fmi2SetDebugLogging)(inst.c(), 1, 1, ptrs.as_ptr())) },
        Fmi2Status::Error
    );
    assert!(cb.logged(&["unknown log category 'nonsense'"]));
}

#[test]
fn debug_logging_follows_the_declared_categories() {
    let fmu = fmu();
    let inst = instance(&fmu, "log");
    let calls = [CString::new("logFmiCalls").unwrap()];
    let ptrs: Vec<_> = calls.iter().map(|n| n.as_ptr()).collect();
    inst.setup(0.0, None);
    assert!(inst.callbacks.messages().is_empty(), "logging starts off");
    // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
    // must check every pointer it is given, which is what these tests hold it to.
    assert_eq!(unsafe { status((fmu.functions().fmi2SetDebugLogging)(inst.c(), 1, 1, ptrs.as_ptr())) }, Fmi2Status::Ok);
    inst.enter_init();
    assert!(inst.callbacks.messages().iter().any(|r| r.category == "logFmiCalls"
        && r.message.contains("fmi2EnterInitializationMode")
        && r.instance == "log"));
    // Errors can be switched off explicitly.
    let errors = [CString::new("logStatusError").unwrap()];
    let ptrs: Vec<_> = errors.iter().map(|n| n.as_ptr()).collect();
    // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
    // must check every pointer it is given, which is what these tests hold it to.
    assert_eq!(unsafe { status((fmu.functions().fmi2SetDebugLogging)(inst.c(), 0, 0, ptrs.as_ptr())) }, Fmi2Status::Ok);
    inst.callbacks.clear();
    assert_eq!(inst.do_step(0.0, H), Fmi2Status::Error);
    assert!(inst.callbacks.messages().is_empty());
    // A '%' in a message must reach the logger verbatim (the format is "%s").
    // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
    // must check every pointer it is given, which is what these tests hold it to.
    assert_eq!(unsafe { status((fmu.functions().fmi2SetDebugLogging)(inst.c(), 1, 0, ptr::null())) }, Fmi2Status::Ok);
    let weird = [CString::new("100%s%n").unwrap()];
    let ptrs: Vec<_> = weird.iter().map(|n| n.as_ptr()).collect();
    // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
    // must check every pointer it is given, which is what these tests hold it to.
    unsafe { status((fmu.functions().fmi2SetDebugLogging)(inst.c(), 1, 1, ptrs.as_ptr())) };
    assert!(inst.callbacks.logged(&["'100%s%n'"]));
}

#[test]
fn steps_beyond_the_documented_range_are_refused_and_change_nothing() {
    let fmu = fmu();
    let inst = instance(&fmu, "long-step");
    inst.initialize(0.0, None);
    // A 1e4 s step was 2.8 s of work that no master could cancel.
    assert_eq!(inst.do_step(0.0, 1e4), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["communication steps up to 0.05 s"]));
    assert_eq!(inst.do_step(0.0, 0.05), Fmi2Status::Ok, "the largest documented step, from the same point");
    assert_eq!(inst.get_real(&[vr("theta1")]).unwrap(), vec![0.0]);
}
