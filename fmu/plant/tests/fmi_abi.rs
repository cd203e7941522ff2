//! The plant through its exported C functions, loaded with dlopen as a host would:
//! calling sequences, bad input, reset, FMU state round trips, independence of
//! instances and threads, instantiate/free and dlopen/dlclose cycles.

use fmi2_export::types::*;
use fmi2_export::xml::{guid, index_of};
use fmu_testkit::{built_library, resident_bytes, Callbacks, Fmu, Instance};
use rigid_flex_manipulator::Plant;
use std::ffi::CString;
use std::ptr;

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
    inst.trajectory(0.0, H, steps, &outputs(), &drive)
}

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
    let version = unsafe { std::ffi::CStr::from_ptr((fmu.fmi2GetVersion)()) };
    assert_eq!(version.to_str().unwrap(), "2.0");
}

#[test]
fn calls_in_the_wrong_state_are_rejected_and_logged() {
    let fmu = fmu();
    let inst = instance(&fmu, "seq");
    let mut x = [0.0];
    // Instantiated: no get, no step, no exit, no terminate.
    assert_eq!(unsafe { (fmu.fmi2GetReal)(inst.c, &vr("theta1"), 1, x.as_mut_ptr()) }, Fmi2Status::Error);
    assert_eq!(inst.do_step(0.0, H), Fmi2Status::Error);
    assert_eq!(inst.exit_init(), Fmi2Status::Error);
    assert_eq!(inst.terminate(), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["fmi2DoStep", "illegal call sequence", "Instantiated"]));
    inst.initialize(0.0, None);
    // Step Complete: no setup, no enter, no cancel.
    assert_eq!(inst.setup(0.0, None), Fmi2Status::Error);
    assert_eq!(inst.enter_init(), Fmi2Status::Error);
    assert_eq!(unsafe { (fmu.fmi2CancelStep)(inst.c) }, Fmi2Status::Error);
    assert_eq!(inst.terminate(), Fmi2Status::Ok);
    // Terminated: no step, no set.
    assert_eq!(inst.do_step(0.0, H), Fmi2Status::Error);
    assert_eq!(inst.set_real(&[vr("tau1")], &[1.0]), Fmi2Status::Error);
    assert!(inst.get_real(&[vr("theta1")]).is_ok(), "outputs stay readable after terminate");
    // Unsupported functions exist and say why.
    assert_eq!(
        unsafe { (fmu.fmi2GetDirectionalDerivative)(inst.c, ptr::null(), 0, ptr::null(), 0, ptr::null(), ptr::null_mut()) },
        Fmi2Status::Error
    );
}

#[test]
fn null_instances_and_null_arrays_are_errors_not_crashes() {
    let fmu = fmu();
    let null = ptr::null_mut();
    unsafe {
        assert_eq!((fmu.fmi2DoStep)(null, 0.0, H, 1), Fmi2Status::Error);
        assert_eq!((fmu.fmi2GetReal)(null, ptr::null(), 1, ptr::null_mut()), Fmi2Status::Error);
        assert_eq!((fmu.fmi2Reset)(null), Fmi2Status::Error);
        (fmu.fmi2FreeInstance)(null);
    }
    let inst = instance(&fmu, "nulls");
    inst.initialize(0.0, None);
    unsafe {
        assert_eq!((fmu.fmi2GetReal)(inst.c, ptr::null(), 2, ptr::null_mut()), Fmi2Status::Error);
        assert_eq!((fmu.fmi2SetReal)(inst.c, &vr("tau1"), 1, ptr::null()), Fmi2Status::Error);
        assert_eq!((fmu.fmi2GetReal)(inst.c, ptr::null(), 0, ptr::null_mut()), Fmi2Status::Ok, "empty arrays may be NULL");
        assert_eq!((fmu.fmi2GetFMUstate)(inst.c, ptr::null_mut()), Fmi2Status::Error);
        assert_eq!((fmu.fmi2SetFMUstate)(inst.c, 0x1234 as Fmi2FmuState), Fmi2Status::Error);
    }
    assert!(inst.callbacks.logged(&["value[]", "NULL"]));
}

#[test]
fn instantiate_refuses_wrong_guid_type_and_missing_callbacks() {
    let fmu = fmu();
    let name = CString::new("x").unwrap();
    let guid = CString::new(guid::<Plant>()).unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let callbacks = Callbacks::new();
    let instantiate = |name: &CString, kind, guid: &CString, functions: *const Fmi2CallbackFunctions| unsafe {
        (fmu.fmi2Instantiate)(name.as_ptr(), kind, guid.as_ptr(), ptr::null(), functions, 0, 0)
    };
    assert!(instantiate(&name, FMI2_CO_SIMULATION, &wrong, &*callbacks.functions).is_null());
    assert!(callbacks.logged(&["GUID", "does not match"]));
    assert!(instantiate(&name, FMI2_MODEL_EXCHANGE, &guid, &*callbacks.functions).is_null());
    assert!(callbacks.logged(&["fmuType 0 is not supported"]));
    assert!(instantiate(&CString::new("").unwrap(), FMI2_CO_SIMULATION, &guid, &*callbacks.functions).is_null());
    assert!(instantiate(&name, FMI2_CO_SIMULATION, &guid, ptr::null()).is_null());
    let no_logger = Fmi2CallbackFunctions { logger: None, ..*callbacks.functions };
    assert!(instantiate(&name, FMI2_CO_SIMULATION, &guid, &no_logger).is_null());
    // NULL allocateMemory/freeMemory are legal: canNotUseMemoryManagementFunctions.
    let c = instantiate(&name, FMI2_CO_SIMULATION, &guid, &*callbacks.functions);
    assert!(!c.is_null());
    unsafe { (fmu.fmi2FreeInstance)(c) };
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
    assert_eq!(unsafe { (fmu.fmi2SetDebugLogging)(inst.c, 1, 1, ptrs.as_ptr()) }, Fmi2Status::Error);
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
    assert_eq!(unsafe { (fmu.fmi2SetDebugLogging)(inst.c, 1, 1, ptrs.as_ptr()) }, Fmi2Status::Ok);
    inst.enter_init();
    assert!(inst.callbacks.messages().iter().any(|r| r.category == "logFmiCalls"
        && r.message.contains("fmi2EnterInitializationMode")
        && r.instance == "log"));
    // Errors can be switched off explicitly.
    let errors = [CString::new("logStatusError").unwrap()];
    let ptrs: Vec<_> = errors.iter().map(|n| n.as_ptr()).collect();
    assert_eq!(unsafe { (fmu.fmi2SetDebugLogging)(inst.c, 0, 0, ptrs.as_ptr()) }, Fmi2Status::Ok);
    inst.callbacks.clear();
    assert_eq!(inst.do_step(0.0, H), Fmi2Status::Error);
    assert!(inst.callbacks.messages().is_empty());
    // A '%' in a message must reach the logger verbatim (the format is "%s").
    assert_eq!(unsafe { (fmu.fmi2SetDebugLogging)(inst.c, 1, 0, ptr::null()) }, Fmi2Status::Ok);
    let weird = [CString::new("100%s%n").unwrap()];
    let ptrs: Vec<_> = weird.iter().map(|n| n.as_ptr()).collect();
    unsafe { (fmu.fmi2SetDebugLogging)(inst.c, 1, 1, ptrs.as_ptr()) };
    assert!(inst.callbacks.logged(&["'100%s%n'"]));
}

#[test]
fn reset_behaves_like_a_fresh_instance() {
    let fmu = fmu();
    let fresh = instance(&fmu, "fresh");
    fresh.initialize(0.0, None);
    let reference = run(&fresh, 300);

    let inst = instance(&fmu, "reused");
    assert_eq!(inst.set_real(&[vr("theta2_0"), vr("zeta")], &[0.7, 0.1]), Fmi2Status::Ok);
    assert_eq!(inst.set_integer(&[vr("n_modes")], &[2]), Fmi2Status::Ok);
    inst.initialize(0.0, None);
    run(&inst, 100);
    assert_eq!(inst.reset(), Fmi2Status::Ok);
    inst.enter_init();
    assert_eq!(inst.get_real(&[vr("theta2_0"), vr("zeta")]).unwrap(), vec![0.0, 0.0], "reset restores start values");
    assert_eq!(inst.get_integer(&[vr("n_modes")]).unwrap(), vec![4]);
    assert_eq!(inst.reset(), Fmi2Status::Ok);
    inst.initialize(0.0, None);
    assert_eq!(run(&inst, 300), reference, "bit-identical to a fresh instance");
}

#[test]
fn fmu_states_restore_and_serialize_bit_for_bit() {
    let fmu = fmu();
    let inst = instance(&fmu, "a");
    inst.initialize(0.0, None);
    run(&inst, 100);
    let saved = inst.get_state();
    let continue_from = |i: &Instance| i.trajectory(100.0 * H, H, 200, &outputs(), &|k, i| drive(k + 100, i));
    let first = continue_from(&inst);
    assert_eq!(inst.set_state(saved), Fmi2Status::Ok);
    assert_eq!(continue_from(&inst), first, "set state repeats the trajectory");

    // Serialized into a fresh instance (another instance; the bytes hold no pointers).
    let bytes = inst.serialize(saved);
    let other = instance(&fmu, "b");
    let restored = other.deserialize(&bytes).expect("deserializes");
    assert_eq!(other.set_state(restored), Fmi2Status::Ok);
    assert_eq!(continue_from(&other), first, "deserialized state repeats the trajectory");
    assert_eq!(other.free_state(restored), Fmi2Status::Ok);

    // Corrupt, truncated and foreign bytes are errors.
    let mut corrupt = bytes.clone();
    corrupt[bytes.len() / 2] ^= 0x40;
    assert_eq!(other.deserialize(&corrupt).err(), Some(Fmi2Status::Error));
    assert_eq!(other.deserialize(&bytes[..bytes.len() - 9]).err(), Some(Fmi2Status::Error));
    assert_eq!(other.deserialize(b"not a state").err(), Some(Fmi2Status::Error));
    assert!(other.callbacks.logged(&["corrupt"]));
    assert_eq!(inst.free_state(saved), Fmi2Status::Ok);
    assert_eq!(inst.set_state(saved), Fmi2Status::Error, "a freed state is rejected");
}

/// Writes serialized state bytes for another process (the test re-runs itself).
#[test]
fn serialized_states_work_in_another_process() {
    const CHILD: &str = "PLANT_STATE_CHILD";
    let fmu = fmu();
    if let Ok(path) = std::env::var(CHILD) {
        let bytes = std::fs::read(&path).unwrap();
        let inst = instance(&fmu, "child");
        let s = inst.deserialize(&bytes).expect("child deserializes");
        assert_eq!(inst.set_state(s), Fmi2Status::Ok);
        let rows = inst.trajectory(100.0 * H, H, 50, &outputs(), &|k, i| drive(k + 100, i));
        std::fs::write(format!("{path}.out"), format!("{:?}", rows.last().unwrap())).unwrap();
        return;
    }
    let inst = instance(&fmu, "parent");
    inst.initialize(0.0, None);
    run(&inst, 100);
    let s = inst.get_state();
    let path = std::env::temp_dir().join(format!("plant-state-{}.bin", std::process::id()));
    std::fs::write(&path, inst.serialize(s)).unwrap();
    let expected = inst.trajectory(100.0 * H, H, 50, &outputs(), &|k, i| drive(k + 100, i));
    let status = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "serialized_states_work_in_another_process", "--nocapture"])
        .env(CHILD, &path)
        .status()
        .unwrap();
    assert!(status.success());
    let child = std::fs::read_to_string(format!("{}.out", path.display())).unwrap();
    assert_eq!(child, format!("{:?}", expected.last().unwrap()));
    let _ = std::fs::remove_file(&path);
    let _ = std::fs::remove_file(format!("{}.out", path.display()));
}

#[test]
fn interleaved_instances_and_threads_are_independent() {
    let fmu = fmu();
    let alone = instance(&fmu, "alone");
    alone.initialize(0.0, None);
    let reference = run(&alone, 200);

    let (a, b) = (instance(&fmu, "a"), instance(&fmu, "b"));
    a.initialize(0.0, None);
    b.initialize(0.0, None);
    assert_eq!(b.set_real(&[vr("g")], &[9.81]), Fmi2Status::Ok);
    let mut rows_a = Vec::new();
    for i in 0..200 {
        drive(i, &a);
        assert_eq!(b.set_real(&[vr("tau1")], &[-5.0]), Fmi2Status::Ok);
        a.do_step(i as f64 * H, H);
        b.do_step(i as f64 * H, H);
        rows_a.push(a.get_real(&outputs()).unwrap());
    }
    assert_eq!(rows_a, reference, "a second, different instance does not disturb the first");

    let results: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|k| {
                let fmu = &fmu;
                scope.spawn(move || {
                    let inst = instance(fmu, &format!("thread{k}"));
                    inst.initialize(0.0, None);
                    run(&inst, 200)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(results.iter().all(|r| *r == reference));
}

#[test]
fn thousands_of_instantiate_free_cycles_do_not_leak() {
    let fmu = fmu();
    let cycle = || {
        let inst = instance(&fmu, "cycle");
        inst.initialize(0.0, None);
        inst.do_step(0.0, H);
        let s = inst.get_state();
        let _ = inst.serialize(s);
        // States left unfreed are released with the instance.
    };
    for _ in 0..500 {
        cycle();
    }
    let before = resident_bytes();
    for _ in 0..5000 {
        cycle();
    }
    let growth = resident_bytes().saturating_sub(before);
    println!("resident memory growth over 5000 cycles: {growth} bytes");
    assert!(growth < 2 << 20, "grew by {growth} bytes");
}

#[test]
fn the_library_can_be_loaded_and_unloaded_repeatedly() {
    let path = built_library("rigid-flex-manipulator");
    for _ in 0..20 {
        let fmu = Fmu::load(&path).unwrap();
        let inst = instance(&fmu, "dl");
        inst.initialize(0.0, None);
        run(&inst, 10);
        drop(inst);
        drop(fmu);
    }
}
