//! A minimal FMI 2.0 host for tests: dlopen a built FMU binary, bind its functions,
//! and collect what it logs. It exercises the exported C symbols exactly as a
//! foreign master would.
//!
//! The logger is declared non-variadic with one trailing `const char*`: our FMUs
//! always log with format "%s" and one argument, and on x86-64 System V and AArch64
//! Linux a variadic call with that argument list reads the same registers.

pub mod conformance;

use fmi2_export::types::*;
use std::ffi::{c_void, CStr, CString};
use std::os::raw::c_char;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

#[derive(Debug, Clone)]
pub struct LogRecord {
    pub instance: String,
    pub status: Fmi2Status,
    pub category: String,
    pub message: String,
}

/// The bound fmi2 functions of one loaded library.
#[allow(non_snake_case)]
pub struct Fmu {
    handle: *mut c_void,
    pub fmi2GetTypesPlatform: unsafe extern "C" fn() -> *const c_char,
    pub fmi2GetVersion: unsafe extern "C" fn() -> *const c_char,
    pub fmi2SetDebugLogging: unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> Fmi2Status,
    pub fmi2Instantiate: unsafe extern "C" fn(
        Fmi2String,
        Fmi2Type,
        Fmi2String,
        Fmi2String,
        *const Fmi2CallbackFunctions,
        Fmi2Boolean,
        Fmi2Boolean,
    ) -> Fmi2Component,
    pub fmi2FreeInstance: unsafe extern "C" fn(Fmi2Component),
    pub fmi2SetupExperiment: unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, f64, f64, Fmi2Boolean, f64) -> Fmi2Status,
    pub fmi2EnterInitializationMode: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    pub fmi2ExitInitializationMode: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    pub fmi2Terminate: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    pub fmi2Reset: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    pub fmi2GetReal: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut f64) -> Fmi2Status,
    pub fmi2GetInteger: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut i32) -> Fmi2Status,
    pub fmi2GetBoolean: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut Fmi2Boolean) -> Fmi2Status,
    pub fmi2GetString: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut Fmi2String) -> Fmi2Status,
    pub fmi2SetReal: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const f64) -> Fmi2Status,
    pub fmi2SetInteger: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const i32) -> Fmi2Status,
    pub fmi2SetBoolean: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const Fmi2Boolean) -> Fmi2Status,
    pub fmi2SetString: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const Fmi2String) -> Fmi2Status,
    pub fmi2GetFMUstate: unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status,
    pub fmi2SetFMUstate: unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> Fmi2Status,
    pub fmi2FreeFMUstate: unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status,
    pub fmi2SerializedFMUstateSize: unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> Fmi2Status,
    pub fmi2SerializeFMUstate: unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut Fmi2Byte, usize) -> Fmi2Status,
    pub fmi2DeSerializeFMUstate:
        unsafe extern "C" fn(Fmi2Component, *const Fmi2Byte, usize, *mut Fmi2FmuState) -> Fmi2Status,
    pub fmi2GetDirectionalDerivative:
        unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const u32, usize, *const f64, *mut f64) -> Fmi2Status,
    pub fmi2SetRealInputDerivatives:
        unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const i32, *const f64) -> Fmi2Status,
    pub fmi2GetRealOutputDerivatives:
        unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const i32, *mut f64) -> Fmi2Status,
    pub fmi2DoStep: unsafe extern "C" fn(Fmi2Component, f64, f64, Fmi2Boolean) -> Fmi2Status,
    pub fmi2CancelStep: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    pub fmi2GetStatus: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Status) -> Fmi2Status,
    pub fmi2GetRealStatus: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut f64) -> Fmi2Status,
    pub fmi2GetIntegerStatus: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut i32) -> Fmi2Status,
    pub fmi2GetBooleanStatus: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Boolean) -> Fmi2Status,
    pub fmi2GetStringStatus: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2String) -> Fmi2Status,
}

// The library handle and function pointers may be used from any thread.
unsafe impl Send for Fmu {}
unsafe impl Sync for Fmu {}

macro_rules! bind {
    ($handle:expr, $($name:ident),+ $(,)?) => {
        Fmu {
            handle: $handle,
            $($name: {
                let symbol = dlsym($handle, stringify!($name))?;
                // SAFETY: the symbol is the FMI function of that name, whose C
                // signature is the field's type.
                unsafe { std::mem::transmute::<*mut c_void, _>(symbol) }
            },)+
        }
    };
}

fn dlsym(handle: *mut c_void, name: &str) -> Result<*mut c_void, String> {
    let c_name = CString::new(name).unwrap();
    let symbol = unsafe { libc::dlsym(handle, c_name.as_ptr()) };
    if symbol.is_null() {
        Err(format!("symbol {name} is not exported"))
    } else {
        Ok(symbol)
    }
}

impl Fmu {
    pub fn load(path: &Path) -> Result<Fmu, String> {
        let c_path = CString::new(path.as_os_str().as_encoded_bytes()).unwrap();
        // RTLD_LOCAL: the plant and the controller export the same symbol names.
        let handle = unsafe { libc::dlopen(c_path.as_ptr(), libc::RTLD_NOW | libc::RTLD_LOCAL) };
        if handle.is_null() {
            let why = unsafe { CStr::from_ptr(libc::dlerror()) }.to_string_lossy().into_owned();
            return Err(format!("dlopen {}: {why}", path.display()));
        }
        Ok(bind!(
            handle,
            fmi2GetTypesPlatform,
            fmi2GetVersion,
            fmi2SetDebugLogging,
            fmi2Instantiate,
            fmi2FreeInstance,
            fmi2SetupExperiment,
            fmi2EnterInitializationMode,
            fmi2ExitInitializationMode,
            fmi2Terminate,
            fmi2Reset,
            fmi2GetReal,
            fmi2GetInteger,
            fmi2GetBoolean,
            fmi2GetString,
            fmi2SetReal,
            fmi2SetInteger,
            fmi2SetBoolean,
            fmi2SetString,
            fmi2GetFMUstate,
            fmi2SetFMUstate,
            fmi2FreeFMUstate,
            fmi2SerializedFMUstateSize,
            fmi2SerializeFMUstate,
            fmi2DeSerializeFMUstate,
            fmi2GetDirectionalDerivative,
            fmi2SetRealInputDerivatives,
            fmi2GetRealOutputDerivatives,
            fmi2DoStep,
            fmi2CancelStep,
            fmi2GetStatus,
            fmi2GetRealStatus,
            fmi2GetIntegerStatus,
            fmi2GetBooleanStatus,
            fmi2GetStringStatus,
        ))
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        unsafe { libc::dlclose(self.handle) };
    }
}

/// The cdylib cargo built next to the running test executable
/// (target/<profile>/lib<crate>.so, the test itself lives in target/<profile>/deps).
pub fn built_library(crate_name: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    let file = format!("lib{}.so", crate_name.replace('-', "_"));
    let deps = exe.parent().expect("deps folder");
    [deps.join(&file), deps.parent().expect("profile folder").join(&file)]
        .into_iter()
        .find(|p| p.exists())
        .unwrap_or_else(|| panic!("{file} not built next to {}", exe.display()))
}

unsafe extern "C" fn collect_log(
    env: Fmi2ComponentEnvironment,
    instance: Fmi2String,
    status: Fmi2Status,
    category: Fmi2String,
    format: Fmi2String,
    argument: Fmi2String,
) {
    let text =
        |p: *const c_char| if p.is_null() { String::new() } else { CStr::from_ptr(p).to_string_lossy().into_owned() };
    let format = text(format);
    let message = if format == "%s" { text(argument) } else { format };
    let log = &*(env as *const Mutex<Vec<LogRecord>>);
    log.lock().unwrap().push(LogRecord { instance: text(instance), status, category: text(category), message });
}

/// Callbacks whose logger appends to `log`; the box must outlive the instance.
pub struct Callbacks {
    pub log: Box<Mutex<Vec<LogRecord>>>,
    pub functions: Box<Fmi2CallbackFunctions>,
}

impl Default for Callbacks {
    fn default() -> Self {
        Self::new()
    }
}

impl Callbacks {
    pub fn new() -> Callbacks {
        let log = Box::new(Mutex::new(Vec::new()));
        // SAFETY: collect_log has the logger's fixed arguments plus the one "%s" argument.
        let logger: Fmi2CallbackLogger = unsafe {
            std::mem::transmute::<
                unsafe extern "C" fn(
                    Fmi2ComponentEnvironment,
                    Fmi2String,
                    Fmi2Status,
                    Fmi2String,
                    Fmi2String,
                    Fmi2String,
                ),
                Fmi2CallbackLogger,
            >(collect_log)
        };
        let functions = Box::new(Fmi2CallbackFunctions {
            logger: Some(logger),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: &*log as *const Mutex<Vec<LogRecord>> as *mut c_void,
        });
        Callbacks { log, functions }
    }

    pub fn messages(&self) -> Vec<LogRecord> {
        self.log.lock().unwrap().clone()
    }

    pub fn clear(&self) {
        self.log.lock().unwrap().clear();
    }

    /// True when some logged message contains every one of `needles`.
    pub fn logged(&self, needles: &[&str]) -> bool {
        self.messages().iter().any(|r| needles.iter().all(|n| r.message.contains(n)))
    }
}

/// An instance with its own callbacks; freed on drop.
pub struct Instance<'a> {
    pub fmu: &'a Fmu,
    pub c: Fmi2Component,
    pub callbacks: Callbacks,
}

unsafe impl Send for Instance<'_> {}

impl<'a> Instance<'a> {
    pub fn new(fmu: &'a Fmu, name: &str, guid: &str) -> Option<Instance<'a>> {
        let callbacks = Callbacks::new();
        let (name, guid) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
        let c = unsafe {
            (fmu.fmi2Instantiate)(
                name.as_ptr(),
                FMI2_CO_SIMULATION,
                guid.as_ptr(),
                std::ptr::null(),
                &*callbacks.functions,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        (!c.is_null()).then_some(Instance { fmu, c, callbacks })
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> Fmi2Status {
        unsafe {
            (self.fmu.fmi2SetupExperiment)(self.c, FMI2_FALSE, 0.0, start, stop.is_some() as i32, stop.unwrap_or(0.0))
        }
    }

    pub fn enter_init(&self) -> Fmi2Status {
        unsafe { (self.fmu.fmi2EnterInitializationMode)(self.c) }
    }

    pub fn exit_init(&self) -> Fmi2Status {
        unsafe { (self.fmu.fmi2ExitInitializationMode)(self.c) }
    }

    /// SetupExperiment, enter and exit initialization: every status must be OK.
    pub fn initialize(&self, start: f64, stop: Option<f64>) {
        assert_eq!(self.setup(start, stop), Fmi2Status::Ok);
        assert_eq!(self.enter_init(), Fmi2Status::Ok);
        assert_eq!(self.exit_init(), Fmi2Status::Ok, "{:?}", self.callbacks.messages());
    }

    pub fn do_step(&self, t: f64, h: f64) -> Fmi2Status {
        unsafe { (self.fmu.fmi2DoStep)(self.c, t, h, FMI2_TRUE) }
    }

    pub fn set_real(&self, vr: &[u32], values: &[f64]) -> Fmi2Status {
        unsafe { (self.fmu.fmi2SetReal)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    pub fn get_real(&self, vr: &[u32]) -> Result<Vec<f64>, Fmi2Status> {
        let mut out = vec![0.0; vr.len()];
        match unsafe { (self.fmu.fmi2GetReal)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) } {
            Fmi2Status::Ok => Ok(out),
            s => Err(s),
        }
    }

    pub fn set_integer(&self, vr: &[u32], values: &[i32]) -> Fmi2Status {
        unsafe { (self.fmu.fmi2SetInteger)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    pub fn get_integer(&self, vr: &[u32]) -> Result<Vec<i32>, Fmi2Status> {
        let mut out = vec![0; vr.len()];
        match unsafe { (self.fmu.fmi2GetInteger)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) } {
            Fmi2Status::Ok => Ok(out),
            s => Err(s),
        }
    }

    pub fn set_boolean(&self, vr: &[u32], values: &[bool]) -> Fmi2Status {
        let values: Vec<i32> = values.iter().map(|&b| b as i32).collect();
        unsafe { (self.fmu.fmi2SetBoolean)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    pub fn terminate(&self) -> Fmi2Status {
        unsafe { (self.fmu.fmi2Terminate)(self.c) }
    }

    pub fn reset(&self) -> Fmi2Status {
        unsafe { (self.fmu.fmi2Reset)(self.c) }
    }

    pub fn get_state(&self) -> Fmi2FmuState {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        assert_eq!(unsafe { (self.fmu.fmi2GetFMUstate)(self.c, &mut s) }, Fmi2Status::Ok);
        s
    }

    pub fn set_state(&self, s: Fmi2FmuState) -> Fmi2Status {
        unsafe { (self.fmu.fmi2SetFMUstate)(self.c, s) }
    }

    pub fn free_state(&self, mut s: Fmi2FmuState) -> Fmi2Status {
        unsafe { (self.fmu.fmi2FreeFMUstate)(self.c, &mut s) }
    }

    pub fn serialize(&self, s: Fmi2FmuState) -> Vec<u8> {
        let mut size = 0usize;
        assert_eq!(unsafe { (self.fmu.fmi2SerializedFMUstateSize)(self.c, s, &mut size) }, Fmi2Status::Ok);
        let mut bytes = vec![0u8; size];
        assert_eq!(
            unsafe { (self.fmu.fmi2SerializeFMUstate)(self.c, s, bytes.as_mut_ptr() as *mut c_char, size) },
            Fmi2Status::Ok
        );
        bytes
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Result<Fmi2FmuState, Fmi2Status> {
        let mut s: Fmi2FmuState = std::ptr::null_mut();
        match unsafe {
            (self.fmu.fmi2DeSerializeFMUstate)(self.c, bytes.as_ptr() as *const c_char, bytes.len(), &mut s)
        } {
            Fmi2Status::Ok => Ok(s),
            status => Err(status),
        }
    }

    /// Steps from `t0` with step `h`, calling `drive(i, self)` before each step and
    /// recording `outputs` after it.
    pub fn trajectory(
        &self,
        t0: f64,
        h: f64,
        steps: usize,
        outputs: &[u32],
        drive: &dyn Fn(usize, &Instance),
    ) -> Vec<Vec<f64>> {
        let mut rows = Vec::with_capacity(steps);
        for i in 0..steps {
            drive(i, self);
            let status = self.do_step(t0 + i as f64 * h, h);
            assert_eq!(status, Fmi2Status::Ok, "step {i}: {:?}", self.callbacks.messages());
            rows.push(self.get_real(outputs).unwrap());
        }
        rows
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        unsafe { (self.fmu.fmi2FreeInstance)(self.c) };
    }
}

/// Resident memory of this process, bytes (from /proc/self/statm).
pub fn resident_bytes() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: usize = statm.split_whitespace().nth(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    pages * unsafe { libc::sysconf(libc::_SC_PAGESIZE) } as usize
}

/// Checks of a model's shipped modelDescription.xml against its variable table.
pub mod description {
    use fmi2_export::variables::{Causality, Kind};
    use fmi2_export::xml::{guid, model_description};
    use fmi2_export::Model;

    /// The shipped copy is exactly what the code generates, with a content GUID.
    pub fn assert_shipped_matches<M: Model>(shipped: &str) {
        assert!(
            model_description::<M>() == shipped,
            "modelDescription/{}.xml is stale: run `cargo xtask xml` and commit it",
            M::INFO.model_identifier
        );
        assert!(shipped.contains(&format!("guid=\"{}\"", guid::<M>())));
    }

    /// Every public name is present with its causality.
    pub fn assert_interface<M: Model>(shipped: &str, names: &[&str], causality: Causality) {
        for name in names {
            let v = M::variables().iter().find(|v| v.name == *name).unwrap_or_else(|| panic!("{name} missing"));
            assert_eq!(v.causality, causality, "{name}");
            assert!(shipped.contains(&format!("name=\"{name}\"")), "{name} not in the shipped XML");
        }
    }

    /// Names are unique and every unit used is declared.
    pub fn assert_well_formed<M: Model>() {
        let vars = M::variables();
        for (i, v) in vars.iter().enumerate() {
            assert!(vars[..i].iter().all(|w| w.name != v.name), "duplicate {}", v.name);
            if let Kind::Real { unit: Some(u), .. } = v.kind {
                assert!(M::INFO.units.iter().any(|d| d.name == u), "{}: unit {u} undeclared", v.name);
            }
        }
    }

    /// The ModelStructure output lines that declare a direct dependency on inputs.
    pub fn feedthrough_lines(shipped: &str) -> Vec<&str> {
        shipped
            .lines()
            .filter(|l| l.contains("<Unknown") && l.contains("dependencies=\"") && !l.contains("dependencies=\"\""))
            .map(str::trim)
            .collect()
    }
}
