//! FMI behaviour every FMU of this project must show, whatever its model: run by
//! each FMU crate's tests against its own built library.

use crate::{status, Callbacks, Fmu, Instance};
use fmi_export::fmi2::types::*;
use fmi_import::binary::CallbackFunctions;
use std::ffi::CString;
use std::ptr;

/// What the checks need to know about one FMU.
pub struct Subject {
    pub crate_name: &'static str,
    pub guid: String,
    /// Real outputs to compare between runs.
    pub outputs: Vec<u32>,
    /// Sets inputs before step `i` so that outputs depend on the whole history.
    pub drive: fn(usize, &Instance),
    /// A fixed Real parameter, a value it accepts, and one outside its range.
    pub fixed_parameter: (u32, f64, f64),
    pub step: f64,
}

impl Subject {
    pub fn fmu(&self) -> Fmu {
        Fmu::load(&crate::built_library(self.crate_name)).expect("library loads")
    }

    pub fn instance<'a>(&self, fmu: &'a Fmu, name: &str) -> Instance<'a> {
        Instance::new(fmu, name, &self.guid).expect("instantiates")
    }

    pub fn run(&self, inst: &Instance, first_step: usize, steps: usize) -> Vec<Vec<f64>> {
        inst.trajectory(first_step, self.step, steps, &self.outputs, &self.drive)
    }

    /// A fresh, initialized instance's first `steps` rows.
    pub fn reference(&self, fmu: &Fmu, steps: usize) -> Vec<Vec<f64>> {
        let inst = self.instance(fmu, "reference");
        inst.initialize(0.0, None);
        self.run(&inst, 0, steps)
    }
}

pub fn calling_sequence(s: &Subject) {
    let fmu = s.fmu();
    let inst = s.instance(&fmu, "sequence");
    let mut x = [0.0];
    assert_eq!(
        // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
        // must check every pointer it is given, which is what these tests hold it to.
        unsafe { status((fmu.functions().fmi2GetReal)(inst.c(), &s.outputs[0], 1, x.as_mut_ptr())) },
        Fmi2Status::Error
    );
    assert_eq!(inst.do_step(0.0, s.step), Fmi2Status::Error);
    assert_eq!(inst.exit_init(), Fmi2Status::Error);
    assert_eq!(inst.terminate(), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["fmi2DoStep", "illegal call sequence", "Instantiated"]));
    inst.initialize(0.0, None);
    assert_eq!(inst.setup(0.0, None), Fmi2Status::Error);
    assert_eq!(inst.enter_init(), Fmi2Status::Error);
    // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
    // must check every pointer it is given, which is what these tests hold it to.
    assert_eq!(unsafe { status((fmu.co_simulation().unwrap().fmi2CancelStep)(inst.c())) }, Fmi2Status::Error);
    let (p, ok, _) = s.fixed_parameter;
    assert_eq!(inst.set_real(&[p], &[ok]), Fmi2Status::Error, "fixed parameters freeze at initialization");
    assert!(inst.callbacks.logged(&["fixed parameter"]));
    assert_eq!(inst.terminate(), Fmi2Status::Ok);
    assert_eq!(inst.do_step(0.0, s.step), Fmi2Status::Error);
    assert!(inst.get_real(&s.outputs).is_ok(), "outputs stay readable after terminate");
    // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
    // must check every pointer it is given, which is what these tests hold it to.
    let unsupported = unsafe {
        status((fmu.functions().fmi2GetDirectionalDerivative)(
            inst.c(),
            ptr::null(),
            0,
            ptr::null(),
            0,
            ptr::null(),
            ptr::null_mut(),
        ))
    };
    assert_eq!(unsupported, Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["not supported"]));
}

pub fn bad_arguments(s: &Subject) {
    let fmu = s.fmu();
    let null = ptr::null_mut();
    // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
    // must check every pointer it is given, which is what these tests hold it to.
    unsafe {
        assert_eq!(status((fmu.co_simulation().unwrap().fmi2DoStep)(null, 0.0, s.step, 1)), Fmi2Status::Error);
        assert_eq!(status((fmu.functions().fmi2GetReal)(null, ptr::null(), 1, ptr::null_mut())), Fmi2Status::Error);
        (fmu.functions().fmi2FreeInstance)(null);
    }
    let inst = s.instance(&fmu, "arguments");
    let (p, _, outside) = s.fixed_parameter;
    assert_eq!(inst.set_real(&[p], &[outside]), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["outside"]));
    assert_eq!(inst.set_real(&[p], &[f64::NAN]), Fmi2Status::Error);
    assert_eq!(inst.set_real(&[9999], &[1.0]), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["unknown value reference 9999"]));
    inst.initialize(0.0, Some(10.0 * s.step));
    // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
    // must check every pointer it is given, which is what these tests hold it to.
    unsafe {
        assert_eq!(status((fmu.functions().fmi2GetReal)(inst.c(), ptr::null(), 2, ptr::null_mut())), Fmi2Status::Error);
        assert_eq!(status((fmu.functions().fmi2GetFMUstate)(inst.c(), ptr::null_mut())), Fmi2Status::Error);
        assert_eq!(status((fmu.functions().fmi2SetFMUstate)(inst.c(), 0x1234 as Fmi2FmuState)), Fmi2Status::Error);
    }
    assert_eq!(inst.do_step(0.0, 0.0), Fmi2Status::Error);
    assert_eq!(inst.do_step(0.0, -s.step), Fmi2Status::Error);
    assert_eq!(inst.do_step(3.0 * s.step, s.step), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["does not continue"]));
    assert_eq!(inst.do_step(0.0, 20.0 * s.step), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["passes the stopTime"]));
    assert_eq!(inst.do_step(1e-16, s.step), Fmi2Status::Ok, "rounding-sized offsets are accepted");
    let names = [CString::new("nonsense").unwrap()];
    let ptrs: Vec<_> = names.iter().map(|n| n.as_ptr()).collect();
    assert_eq!(
        // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
        // must check every pointer it is given, which is what these tests hold it to.
        unsafe { status((fmu.functions().fmi2SetDebugLogging)(inst.c(), 1, 1, ptrs.as_ptr())) },
        Fmi2Status::Error
    );
    assert!(inst.callbacks.logged(&["unknown log category 'nonsense'"]));
}

pub fn instantiation_refusals(s: &Subject) {
    let fmu = s.fmu();
    let name = CString::new("x").unwrap();
    let guid = CString::new(s.guid.as_str()).unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let callbacks = Callbacks::new();
    // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
    // must check every pointer it is given, which is what these tests hold it to.
    let instantiate = |name: &CString, kind, guid: &CString, functions: *const CallbackFunctions| unsafe {
        (fmu.functions().fmi2Instantiate)(name.as_ptr(), kind, guid.as_ptr(), ptr::null(), functions, 0, 0)
    };
    assert!(instantiate(&name, FMI2_CO_SIMULATION, &wrong, callbacks.functions()).is_null());
    assert!(callbacks.logged(&["GUID", "does not match"]));
    // An fmuType outside the enumeration (Model Exchange is each FMU's own test).
    assert!(instantiate(&name, 7, &guid, callbacks.functions()).is_null());
    assert!(callbacks.logged(&["fmuType 7 is not supported"]));
    assert!(instantiate(&CString::new("").unwrap(), FMI2_CO_SIMULATION, &guid, callbacks.functions()).is_null());
    assert!(instantiate(&name, FMI2_CO_SIMULATION, &guid, ptr::null()).is_null());
    let no_logger = CallbackFunctions { logger: None, ..*callbacks.functions() };
    assert!(instantiate(&name, FMI2_CO_SIMULATION, &guid, &no_logger).is_null());
    let no_memory = CallbackFunctions { allocate_memory: None, free_memory: None, ..*callbacks.functions() };
    let c = instantiate(&name, FMI2_CO_SIMULATION, &guid, &no_memory);
    assert!(!c.is_null(), "NULL allocateMemory/freeMemory are legal");
    // SAFETY: raw calls of our FMU under test; NULL and bogus arguments are deliberate: it
    // must check every pointer it is given, which is what these tests hold it to.
    unsafe { (fmu.functions().fmi2FreeInstance)(c) };
}

pub fn reset_is_like_fresh(s: &Subject) {
    let fmu = s.fmu();
    let reference = s.reference(&fmu, 300);
    let inst = s.instance(&fmu, "reused");
    let (p, ok, _) = s.fixed_parameter;
    assert_eq!(inst.set_real(&[p], &[ok]), Fmi2Status::Ok);
    inst.initialize(0.0, None);
    s.run(&inst, 0, 100);
    assert_eq!(inst.reset(), Fmi2Status::Ok);
    inst.initialize(0.0, None);
    assert_eq!(s.run(&inst, 0, 300), reference, "bit-identical to a fresh instance");
}

pub fn states_round_trip(s: &Subject) {
    let fmu = s.fmu();
    let inst = s.instance(&fmu, "a");
    inst.initialize(0.0, None);
    s.run(&inst, 0, 100);
    let saved = inst.get_state();
    let first = s.run(&inst, 100, 200);
    assert_eq!(inst.set_state(saved), Fmi2Status::Ok);
    assert_eq!(s.run(&inst, 100, 200), first, "set state repeats the trajectory");
    let bytes = inst.serialize(saved);
    let other = s.instance(&fmu, "b");
    let restored = other.deserialize(&bytes).expect("deserializes");
    assert_eq!(other.set_state(restored), Fmi2Status::Ok);
    assert_eq!(s.run(&other, 100, 200), first, "a deserialized state repeats the trajectory in another instance");
    assert_eq!(other.free_state(restored), Fmi2Status::Ok);
    let mut corrupt = bytes.clone();
    corrupt[bytes.len() / 2] ^= 0x40;
    assert_eq!(other.deserialize(&corrupt).err(), Some(Fmi2Status::Error));
    assert_eq!(other.deserialize(&bytes[..bytes.len() - 9]).err(), Some(Fmi2Status::Error));
    assert_eq!(other.deserialize(b"not a state").err(), Some(Fmi2Status::Error));
    assert!(other.callbacks.logged(&["corrupt"]));
    assert_eq!(inst.free_state(saved), Fmi2Status::Ok);
    assert_eq!(inst.set_state(saved), Fmi2Status::Error, "a freed state is rejected");
}

/// Serialized bytes continue identically in another process: the test binary
/// re-runs itself with `child_env` set, filtered to `test_name`.
pub fn state_in_another_process(s: &Subject, test_name: &str) {
    let child_env = format!("{}_STATE_CHILD", s.crate_name.replace('-', "_").to_uppercase());
    let fmu = s.fmu();
    if let Ok(path) = std::env::var(&child_env) {
        let inst = s.instance(&fmu, "child");
        let state = inst.deserialize(&std::fs::read(&path).unwrap()).expect("child deserializes");
        assert_eq!(inst.set_state(state), Fmi2Status::Ok);
        let rows = s.run(&inst, 100, 50);
        std::fs::write(format!("{path}.out"), format!("{:?}", rows)).unwrap();
        return;
    }
    let inst = s.instance(&fmu, "parent");
    inst.initialize(0.0, None);
    s.run(&inst, 0, 100);
    let state = inst.get_state();
    let path = std::env::temp_dir().join(format!("{}-state-{}.bin", s.crate_name, std::process::id()));
    std::fs::write(&path, inst.serialize(state)).unwrap();
    let expected = s.run(&inst, 100, 50);
    let status = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--exact", test_name, "--nocapture", "--test-threads", "1"])
        .env(&child_env, &path)
        .status()
        .unwrap();
    assert!(status.success());
    let out = format!("{}.out", path.display());
    assert_eq!(std::fs::read_to_string(&out).unwrap(), format!("{:?}", expected));
    let _ = std::fs::remove_file(&path);
    let _ = std::fs::remove_file(out);
}

pub fn instances_and_threads_are_independent(s: &Subject) {
    let fmu = s.fmu();
    let reference = s.reference(&fmu, 200);
    let (a, b) = (s.instance(&fmu, "a"), s.instance(&fmu, "b"));
    a.initialize(0.0, None);
    b.initialize(0.0, None);
    let mut rows = Vec::new();
    for i in 0..200 {
        (s.drive)(i, &a);
        (s.drive)(i + 1000, &b);
        assert_eq!(a.do_step(i as f64 * s.step, s.step), Fmi2Status::Ok);
        assert_eq!(b.do_step(i as f64 * s.step, s.step), Fmi2Status::Ok);
        rows.push(a.get_real(&s.outputs).unwrap());
    }
    assert_eq!(rows, reference, "a second, differently driven instance does not disturb the first");
    let results: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|k| {
                let fmu = &fmu;
                scope.spawn(move || {
                    let inst = s.instance(fmu, &format!("thread{k}"));
                    inst.initialize(0.0, None);
                    s.run(&inst, 0, 200)
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert!(results.iter().all(|r| *r == reference), "threads give identical results");
}

pub fn no_leak_over_instantiate_free_cycles(s: &Subject) {
    let fmu = s.fmu();
    let cycle = || {
        let inst = s.instance(&fmu, "cycle");
        inst.initialize(0.0, None);
        (s.drive)(0, &inst);
        inst.do_step(0.0, s.step);
        let state = inst.get_state();
        let _ = inst.serialize(state);
        // The state is left unfreed on purpose: freeing the instance releases it.
    };
    for _ in 0..500 {
        cycle();
    }
    let before = crate::resident_bytes();
    for _ in 0..5000 {
        cycle();
    }
    let growth = crate::resident_bytes().saturating_sub(before);
    println!("{}: resident memory growth over 5000 cycles: {growth} bytes", s.crate_name);
    assert!(growth < 2 << 20, "grew by {growth} bytes");
}

pub fn library_loads_and_unloads_repeatedly(s: &Subject) {
    for _ in 0..20 {
        let fmu = s.fmu();
        let inst = s.instance(&fmu, "dl");
        inst.initialize(0.0, None);
        s.run(&inst, 0, 10);
    }
}

/// Declares one #[test] per check for a subject built by `$subject()`.
#[macro_export]
macro_rules! conformance_tests {
    ($subject:ident) => {
        mod conformance {
            use $crate::conformance as c;
            #[test]
            fn calling_sequence() {
                c::calling_sequence(&super::$subject());
            }
            #[test]
            fn bad_arguments() {
                c::bad_arguments(&super::$subject());
            }
            #[test]
            fn instantiation_refusals() {
                c::instantiation_refusals(&super::$subject());
            }
            #[test]
            fn reset_is_like_fresh() {
                c::reset_is_like_fresh(&super::$subject());
            }
            #[test]
            fn states_round_trip() {
                c::states_round_trip(&super::$subject());
            }
            #[test]
            fn state_in_another_process() {
                c::state_in_another_process(&super::$subject(), "conformance::state_in_another_process");
            }
            #[test]
            fn instances_and_threads_are_independent() {
                c::instances_and_threads_are_independent(&super::$subject());
            }
            #[test]
            fn no_leak_over_instantiate_free_cycles() {
                c::no_leak_over_instantiate_free_cycles(&super::$subject());
            }
            #[test]
            fn library_loads_and_unloads_repeatedly() {
                c::library_loads_and_unloads_repeatedly(&super::$subject());
            }
        }
    };
}
