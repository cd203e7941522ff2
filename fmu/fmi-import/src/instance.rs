//! A safe wrapper around one FMU instance: every call checks its status and turns a
//! failure into an [`Error`] naming the instance, the function and what the FMU
//! logged. The callbacks (logger, environment) live as long as the instance.

use crate::binary::{
    Binary, Boolean, CallbackFunctions, Component, Environment, FmuState as RawState, Status, ValueReference,
};
use crate::binary3::Binary3;
pub use crate::binary3::Bool3;
use crate::Interface;
use crate::{trace, Call, Error, Result};
use std::ffi::{c_void, CStr, CString};
use std::os::raw::{c_char, c_int};
use std::ptr;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, Weak};

#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    pub instance: String,
    /// The status code the FMU logged with (any int: the logger is the FMU's to call).
    pub status: c_int,
    pub category: String,
    pub message: String,
    /// Logged through FMI 3.0's callback (its status names are fmi3's).
    pub fmi3: bool,
}

impl std::fmt::Display for LogRecord {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let status = if self.fmi3 { fmi3::Fmi3Status::describe(self.status) } else { Status::describe(self.status) };
        write!(f, "[{}] {status} {}: {}", self.instance, self.category, self.message)
    }
}

/// Where an instance's log messages go: kept for error reports, and printed to
/// stderr when `echo` is on.
#[derive(Debug, Default)]
pub struct Log {
    records: Mutex<Vec<LogRecord>>,
    /// records.len(), readable without the lock: every FMI call notes it to report what
    /// the call logged, and a lock per call was a measurable share of a step.
    count: AtomicUsize,
    pub echo: bool,
}

impl Log {
    pub fn messages(&self) -> Vec<LogRecord> {
        self.records.lock().map(|r| r.clone()).unwrap_or_default()
    }

    pub fn clear(&self) {
        if let Ok(mut r) = self.records.lock() {
            r.clear();
            self.count.store(0, Ordering::Release);
        }
    }

    /// True when one logged message contains every needle.
    pub fn contains(&self, needles: &[&str]) -> bool {
        self.messages().iter().any(|r| needles.iter().all(|n| r.message.contains(n)))
    }

    /// The messages since `from`, for an error report.
    fn since(&self, from: usize) -> Vec<String> {
        let records = self.messages();
        records.get(from..).unwrap_or_default().iter().map(|r| r.message.clone()).collect()
    }

    fn len(&self) -> usize {
        self.count.load(Ordering::Acquire)
    }

    fn push(&self, record: LogRecord) {
        if self.echo {
            eprintln!("{record}");
        }
        if let Ok(mut records) = self.records.lock() {
            records.push(record);
            self.count.store(records.len(), Ordering::Release);
        }
    }
}

extern "C" {
    // Declared with the standard's status type to fit fmi2CallbackLogger; the C
    // definition takes an int, the same ABI, and Rust never calls it.
    fn fmi_import_logger(
        environment: Environment,
        instance: *const c_char,
        status: Status,
        category: *const c_char,
        format: *const c_char,
        ...
    );
    fn fmi_import_set_sink(sink: unsafe extern "C" fn(Environment, *const c_char, c_int, *const c_char, *const c_char));
}

/// The logs of the live instances, by the token passed as their componentEnvironment
/// and by instance name. The token is compared, never dereferenced: an FMU may hand
/// back any pointer (some pass `(void*)1`); a message whose token is unknown goes to
/// the log of the instance it names, or else to stderr.
struct Registered {
    token: usize,
    name: String,
    log: Weak<Log>,
}

static REGISTRY: Mutex<Vec<Registered>> = Mutex::new(Vec::new());

unsafe extern "C" fn sink(
    environment: Environment,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the C shim passes NUL-terminated strings or NULL.
    unsafe { record(environment, instance, status, category, message, false) }
}

/// Files one logged message with the instance its environment token (else its
/// instance name) says.
///
/// # Safety
/// The strings are NUL-terminated or NULL.
unsafe fn record(
    environment: Environment,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
    fmi3: bool,
) {
    // SAFETY: the C shim passes NUL-terminated strings or NULL.
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the C shim passes NUL-terminated strings or NULL (checked above).
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let mut record =
        LogRecord { instance: text(instance), status, category: text(category), message: text(message), fmi3 };
    let log = REGISTRY.lock().ok().and_then(|registry| {
        let by_token = registry.iter().find(|r| r.token == environment as usize);
        let found = by_token.or_else(|| registry.iter().find(|r| r.name == record.instance))?;
        // FMI 3.0's logger names no instance: the environment says which.
        if fmi3 {
            record.instance = found.name.clone();
        }
        found.log.upgrade()
    });
    match log {
        Some(log) => log.push(record),
        None => eprintln!("{record} (logged with an environment pointer this master did not pass)"),
    }
}

/// fmi3LogMessageCallback: FMI 3.0's logger takes the message as it is.
unsafe extern "C" fn fmi3_log_message(
    environment: Environment,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes NUL-terminated strings or NULL, as the standard requires.
    unsafe { record(environment, ptr::null(), status, category, message, true) }
}

/// Callbacks for fmi2Instantiate whose logger formats messages and records them in
/// `log`. Keep it alive as long as the instance: the FMU holds a pointer to them.
pub struct Callbacks {
    log: Arc<Log>,
    functions: Box<CallbackFunctions>,
}

impl Callbacks {
    /// Callbacks for the instance `name`.
    pub fn new(name: &str, echo: bool) -> Callbacks {
        static SINK: std::sync::Once = std::sync::Once::new();
        // SAFETY: `sink` has the signature the shim calls.
        SINK.call_once(|| unsafe { fmi_import_set_sink(sink) });
        let log = Arc::new(Log { echo, ..Log::default() });
        let token = Arc::as_ptr(&log) as usize;
        if let Ok(mut registry) = REGISTRY.lock() {
            registry.push(Registered { token, name: name.to_string(), log: Arc::downgrade(&log) });
        }
        let functions = Box::new(CallbackFunctions {
            logger: Some(fmi_import_logger),
            allocate_memory: Some(libc_calloc),
            free_memory: Some(libc_free),
            step_finished: None,
            component_environment: token as Environment,
        });
        Callbacks { log, functions }
    }

    /// The structure fmi2Instantiate takes; it lives as long as these callbacks.
    pub fn functions(&self) -> &CallbackFunctions {
        &self.functions
    }

    pub fn log(&self) -> &Log {
        &self.log
    }

    pub fn environment(&self) -> Environment {
        self.functions.component_environment
    }
}

impl Drop for Callbacks {
    fn drop(&mut self) {
        let token = Arc::as_ptr(&self.log) as usize;
        if let Ok(mut registry) = REGISTRY.lock() {
            registry.retain(|r| r.token != token);
        }
    }
}

unsafe extern "C" fn libc_calloc(n: usize, size: usize) -> *mut c_void {
    // SAFETY: calloc accepts any sizes.
    unsafe { libc::calloc(n, size) }
}

unsafe extern "C" fn libc_free(p: *mut c_void) {
    // SAFETY: the FMU frees only what libc_calloc gave it (FMI 2.0 §2.1.5).
    unsafe { libc::free(p) }
}

/// The optional modes of FMI 3.0 Co-Simulation a master may ask for when it
/// instantiates (eventModeUsed, earlyReturnAllowed); none by default, as fmpy.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CoSimulationModes {
    pub event_mode: bool,
    pub early_return: bool,
}

/// What the last fmi3DoStep said through its out-arguments.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Step3 {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// How an event iteration ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Iteration {
    /// No more discrete states to update, after this many rounds.
    Converged { rounds: usize },
    /// The FMU asked to end the run, in this round.
    TerminationRequested { round: usize },
    /// Still asking for more rounds after the most allowed.
    NotConverged { rounds: usize },
}

/// What fmi2NewDiscreteStates reports.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventInfo {
    pub new_discrete_states_needed: bool,
    pub terminate_simulation: bool,
    pub nominals_changed: bool,
    pub values_changed: bool,
    pub next_event_time: Option<f64>,
}

/// An FMU state (fmi2GetFMUstate, fmi2DeSerializeFMUstate), owned by the instance
/// that made it: only that instance takes it back, frees it, or serializes it, and it
/// frees the states left when it goes. So no call through this crate can hand an FMU a
/// state pointer it did not give, or one it has freed.
#[derive(Debug, PartialEq, Eq)]
pub struct FmuState {
    instance: u64,
    slot: usize,
}

/// The library an instance calls, by FMI version.
enum Api {
    Fmi2(Arc<Binary>),
    Fmi3 {
        binary: Arc<Binary3>,
        /// fmi3EnterInitializationMode takes the experiment fmi2SetupExperiment set.
        experiment: (Option<f64>, f64, Option<f64>),
        /// What the last fmi3DoStep said.
        step: Step3,
    },
}

/// One instantiated FMU, FMI 2.0 or 3.0 behind the same calls. Its fields are private:
/// the component, the library and the callbacks the FMU was given must stay together
/// and alive as long as it does.
pub struct Instance {
    api: Api,
    component: Component,
    pub name: String,
    callbacks: Callbacks,
    /// Unique in the process, so a state is only ever taken back by its own instance.
    id: u64,
    /// The FMU's state pointers by the slot an [`FmuState`] names; None once freed.
    states: Vec<Option<RawState>>,
}

// An FMI instance may be used from one thread at a time; `&mut self` enforces that,
// and its pointers are only passed back to the FMU that made them.
// SAFETY: an FMI instance may move between threads if used from one at a time, which `&mut self` (or the test) ensures.
unsafe impl Send for Instance {}

type Plain = unsafe extern "C" fn(Component) -> c_int;
type VectorCall = unsafe extern "C" fn(Component, *mut f64, usize) -> c_int;
type Typed2<P> = unsafe extern "C" fn(Component, *const ValueReference, usize, P) -> c_int;
type Typed3<P> = unsafe extern "C" fn(Component, *const ValueReference, usize, P, usize) -> c_int;
/// A function's name in one version and where that version's library holds it.
type Lookup2<F> = (&'static str, fn(&Binary) -> Result<F>);
type Lookup3<F> = (&'static str, fn(&Binary3) -> Option<F>);

/// Only the C types below are FMI 3.0's: the trait cannot be implemented elsewhere.
mod sealed {
    pub trait Sealed {}
}

/// A C type of FMI 3.0's typed get and set functions, with the pair that takes it.
pub trait Native3: sealed::Sealed + Copy + Default {
    const GET: Lookup3<Typed3<*mut Self>>;
    const SET: Lookup3<Typed3<*const Self>>;
}

macro_rules! native3 {
    ($($t:ty => $get:ident, $set:ident;)+) => {
        $(impl sealed::Sealed for $t {}
        impl Native3 for $t {
            const GET: Lookup3<Typed3<*mut $t>> = (stringify!($get), |b| b.functions().$get);
            const SET: Lookup3<Typed3<*const $t>> = (stringify!($set), |b| b.functions().$set);
        })+
    };
}

native3! {
    f32 => fmi3GetFloat32, fmi3SetFloat32;
    f64 => fmi3GetFloat64, fmi3SetFloat64;
    i8 => fmi3GetInt8, fmi3SetInt8;
    u8 => fmi3GetUInt8, fmi3SetUInt8;
    i16 => fmi3GetInt16, fmi3SetInt16;
    u16 => fmi3GetUInt16, fmi3SetUInt16;
    i32 => fmi3GetInt32, fmi3SetInt32;
    u32 => fmi3GetUInt32, fmi3SetUInt32;
    i64 => fmi3GetInt64, fmi3SetInt64;
    u64 => fmi3GetUInt64, fmi3SetUInt64;
    Bool3 => fmi3GetBoolean, fmi3SetBoolean;
}

/// An FMI 3.0 function the library may lack: the function, or an error naming it.
fn bound<F>(f: Option<F>, name: &'static str, binary: &Binary3) -> Result<F> {
    f.ok_or_else(|| Error::new(format!("{}: does not export {name}, which this call needs", binary.path.display())))
}

/// Strings as C strings for a set call.
fn c_strings(name: &str, values: &[&str]) -> Result<Vec<CString>> {
    values
        .iter()
        .map(|s| CString::new(*s).map_err(|_| Error::new(format!("{name}: a string value contains NUL"))))
        .collect()
}

/// Strings an FMU returned: NUL-terminated, valid until its next call.
fn read_strings(raw: Vec<*const c_char>) -> Vec<String> {
    raw.into_iter()
        .map(|p| {
            if p.is_null() {
                String::new()
            } else {
                // SAFETY: a non-NULL FMI string is NUL-terminated, valid until the next call.
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        })
        .collect()
}

impl Instance {
    /// A Co-Simulation instance of an FMI 2.0 library.
    pub fn instantiate(
        binary: Arc<Binary>,
        name: &str,
        guid: &str,
        resource_uri: Option<&str>,
        logging_on: bool,
        echo: bool,
    ) -> Result<Instance> {
        Self::instantiate_as(binary, fmi2::FMI2_CO_SIMULATION, name, guid, resource_uri, logging_on, echo)
    }

    /// An instance of an FMU as it was opened (its version, its interface).
    pub fn of_fmu(fmu: &crate::Fmu, name: &str, logging_on: bool, echo: bool) -> Result<Instance> {
        Self::of_fmu_with(fmu, name, logging_on, echo, CoSimulationModes::default())
    }

    /// As [`Self::of_fmu`], an FMI 3.0 Co-Simulation instance in the modes asked for.
    pub fn of_fmu_with(
        fmu: &crate::Fmu,
        name: &str,
        logging_on: bool,
        echo: bool,
        modes: CoSimulationModes,
    ) -> Result<Instance> {
        let resources = fmu.archive.root().join("resources");
        let token = &fmu.description.guid;
        Self::of_library(&fmu.library, fmu.interface, name, token, &resources, (logging_on, echo), modes)
    }

    /// An instance of either version's library, with the extracted `resources` folder
    /// passed where the version says: FMI 2.0 as a file URI, FMI 3.0 as a path ending
    /// in a slash. `token` is the GUID or instantiationToken.
    /// `logging` is (loggingOn, echo the FMU's messages); `modes` apply to FMI 3.0
    /// Co-Simulation only (FMI 2.0 has none).
    pub fn of_library(
        library: &crate::Library,
        interface: Interface,
        name: &str,
        token: &str,
        resources: &std::path::Path,
        (logging_on, echo): (bool, bool),
        modes: CoSimulationModes,
    ) -> Result<Instance> {
        match library {
            crate::Library::Fmi2(_) if modes != CoSimulationModes::default() => Err(Error::new(format!(
                "{name}: Event Mode and early return in Co-Simulation are FMI 3.0's; this is an FMI 2.0 FMU"
            ))),
            crate::Library::Fmi2(binary) => Self::instantiate_as(
                Arc::clone(binary),
                interface.fmu_type(),
                name,
                token,
                Some(&format!("file://{}", resources.display())),
                logging_on,
                echo,
            ),
            crate::Library::Fmi3(binary) => Self::instantiate3(
                Arc::clone(binary),
                interface,
                name,
                token,
                &format!("{}/", resources.display()),
                (logging_on, echo),
                modes,
            ),
        }
    }

    /// An instance of the given fmuType (fmi2ModelExchange or fmi2CoSimulation).
    pub fn instantiate_as(
        binary: Arc<Binary>,
        fmu_type: fmi2::Fmi2Type,
        name: &str,
        guid: &str,
        resource_uri: Option<&str>,
        logging_on: bool,
        echo: bool,
    ) -> Result<Instance> {
        let callbacks = Callbacks::new(name, echo);
        let c_name = CString::new(name).map_err(|_| Error::new("instance names cannot contain NUL"))?;
        let c_guid = CString::new(guid).map_err(|_| Error::new("a GUID cannot contain NUL"))?;
        let c_uri = resource_uri.map(|u| CString::new(u).unwrap_or_default());
        trace::calling("fmi2Instantiate", format_args!("{name:?}, fmuType {fmu_type}, {guid:?}, {resource_uri:?}"));
        // SAFETY: every string is NUL-terminated and outlives the call; the callbacks
        // structure lives in the Instance as long as the component does.
        let component = unsafe {
            (binary.functions().fmi2Instantiate)(
                c_name.as_ptr(),
                fmu_type,
                c_guid.as_ptr(),
                c_uri.as_ref().map_or(ptr::null(), |u| u.as_ptr()),
                &*callbacks.functions,
                0,
                logging_on as c_int,
            )
        };
        Self::made(Api::Fmi2(binary), component, name, callbacks, "fmi2Instantiate")
    }

    /// An FMI 3.0 instance for `interface`; a Co-Simulation one in the `modes` asked for
    /// (intermediate update is never used: this importer does nothing inside a step).
    pub fn instantiate3(
        binary: Arc<Binary3>,
        interface: Interface,
        name: &str,
        token: &str,
        resource_path: &str,
        (logging_on, echo): (bool, bool),
        modes: CoSimulationModes,
    ) -> Result<Instance> {
        let callbacks = Callbacks::new(name, echo);
        let c_name = CString::new(name).map_err(|_| Error::new("instance names cannot contain NUL"))?;
        let c_token = CString::new(token).map_err(|_| Error::new("an instantiationToken cannot contain NUL"))?;
        let c_path = CString::new(resource_path).map_err(|_| Error::new("a resource path cannot contain NUL"))?;
        let f = binary.functions();
        let (function, component) = match interface {
            Interface::CoSimulation => {
                let instantiate = bound(f.fmi3InstantiateCoSimulation, "fmi3InstantiateCoSimulation", &binary)?;
                trace::calling(
                    "fmi3InstantiateCoSimulation",
                    format_args!(
                        "{name:?}, {token:?}, {resource_path:?}, eventModeUsed {}, earlyReturnAllowed {}",
                        modes.event_mode, modes.early_return
                    ),
                );
                // SAFETY: every string is NUL-terminated and outlives the call; the
                // environment token lives in the Instance as long as the component does.
                let component = unsafe {
                    instantiate(
                        c_name.as_ptr(),
                        c_token.as_ptr(),
                        c_path.as_ptr(),
                        0,
                        logging_on as u8,
                        modes.event_mode as u8,
                        modes.early_return as u8,
                        ptr::null(),
                        0,
                        callbacks.environment(),
                        Some(fmi3_log_message),
                        None,
                    )
                };
                ("fmi3InstantiateCoSimulation", component)
            }
            Interface::ModelExchange => {
                let instantiate = bound(f.fmi3InstantiateModelExchange, "fmi3InstantiateModelExchange", &binary)?;
                trace::calling("fmi3InstantiateModelExchange", format_args!("{name:?}, {token:?}, {resource_path:?}"));
                // SAFETY: as above.
                let component = unsafe {
                    instantiate(
                        c_name.as_ptr(),
                        c_token.as_ptr(),
                        c_path.as_ptr(),
                        0,
                        logging_on as u8,
                        callbacks.environment(),
                        Some(fmi3_log_message),
                    )
                };
                ("fmi3InstantiateModelExchange", component)
            }
        };
        let api = Api::Fmi3 { binary, experiment: (None, 0.0, None), step: Step3::default() };
        Self::made(api, component, name, callbacks, function)
    }

    /// The instance an instantiate function returned, or the error of its NULL.
    fn made(api: Api, component: Component, name: &str, callbacks: Callbacks, function: &str) -> Result<Instance> {
        if component.is_null() {
            return Err(Error::new(format!(
                "{name}: {function} returned NULL{}",
                match callbacks.log.since(0) {
                    m if m.is_empty() => String::new(),
                    m => format!(": {}", m.join("; ")),
                }
            )));
        }
        static IDS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let id = IDS.fetch_add(1, Ordering::Relaxed);
        Ok(Instance { api, component, name: name.to_string(), callbacks, id, states: Vec::new() })
    }

    pub fn log(&self) -> &Log {
        &self.callbacks.log
    }

    /// The FMI 2.0 library the instance came from; None for an FMI 3.0 instance.
    pub fn binary(&self) -> Option<&Binary> {
        match &self.api {
            Api::Fmi2(binary) => Some(binary),
            Api::Fmi3 { .. } => None,
        }
    }

    /// Whether the instance is of an FMI 3.0 FMU.
    pub fn is_fmi3(&self) -> bool {
        matches!(self.api, Api::Fmi3 { .. })
    }

    /// Checks a status: OK and Warning pass, anything else is an error with the
    /// messages the call logged.
    fn check(&self, function: &'static str, mark: usize, code: c_int) -> Result<Status> {
        match Status::from_code(code) {
            Some(s @ (Status::Ok | Status::Warning)) => Ok(s),
            status => Err(Error::of_call(
                format!("{function} returned {}", self.describe(code)),
                Call { instance: self.name.clone(), function, status, code, logged: self.log().since(mark) },
            )),
        }
    }

    /// A status code in the instance's version's words.
    fn describe(&self, code: c_int) -> String {
        match self.api {
            Api::Fmi2(_) => Status::describe(code),
            Api::Fmi3 { .. } => fmi3::Fmi3Status::describe(code),
        }
    }

    /// Makes one FMI call: the tracer hears its name first, then the status is
    /// checked against what the call logged.
    fn call(
        &self,
        function: &'static str,
        arguments: std::fmt::Arguments,
        f: impl FnOnce() -> c_int,
    ) -> Result<Status> {
        trace::calling(function, arguments);
        let mark = self.log().len();
        let code = f();
        self.check(function, mark, code)
    }

    /// A call whose status the caller judges itself (a probe of what an FMU refuses):
    /// traced like every other, its raw code returned. FMI 2.0 instances only; an FMI
    /// 3.0 instance answers fmi2Error without a call (its probes use [`Self::call_raw3`]).
    pub fn call_raw(&self, function: &'static str, f: impl FnOnce(&Binary, Component) -> c_int) -> c_int {
        match &self.api {
            Api::Fmi2(binary) => binary.call(function, |binary| f(binary, self.component)),
            Api::Fmi3 { .. } => Status::Error as c_int,
        }
    }

    /// [`Self::call_raw`] for an FMI 3.0 instance; an FMI 2.0 one answers Error.
    pub fn call_raw3(&self, function: &'static str, f: impl FnOnce(&Binary3, Component) -> c_int) -> c_int {
        match &self.api {
            Api::Fmi3 { binary, .. } => binary.call(function, |binary| f(binary, self.component)),
            Api::Fmi2(_) => Status::Error as c_int,
        }
    }

    /// Debug logging on or off for the given categories (all when empty).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<()> {
        let owned = c_strings(&self.name, categories)?;
        let raw: Vec<*const c_char> = owned.iter().map(|s| s.as_ptr()).collect();
        let arguments = format_args!("{on}, {categories:?}");
        match &self.api {
            Api::Fmi2(binary) => {
                let f = binary.functions().fmi2SetDebugLogging;
                // SAFETY: a live component; the category strings outlive the call.
                self.call("fmi2SetDebugLogging", arguments, || unsafe {
                    f(self.component, on as c_int, raw.len(), raw.as_ptr())
                })
            }
            Api::Fmi3 { binary, .. } => {
                let f = bound(binary.functions().fmi3SetDebugLogging, "fmi3SetDebugLogging", binary)?;
                // SAFETY: as above.
                self.call("fmi3SetDebugLogging", arguments, || unsafe {
                    f(self.component, on as u8, raw.len(), raw.as_ptr())
                })
            }
        }
        .map(drop)
    }

    /// FMI 3.0's fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators:
    /// (nx, nz) as the FMU counts them.
    pub fn sizes3(&mut self) -> Result<(usize, usize)> {
        let binary = self.fmi3_only("fmi3GetNumberOfContinuousStates")?;
        let f = binary.functions();
        let states = bound(f.fmi3GetNumberOfContinuousStates, "fmi3GetNumberOfContinuousStates", binary)?;
        let indicators = bound(f.fmi3GetNumberOfEventIndicators, "fmi3GetNumberOfEventIndicators", binary)?;
        let (mut nx, mut nz) = (0usize, 0usize);
        // SAFETY: a live component; the counts are locals the FMU writes.
        self.call("fmi3GetNumberOfContinuousStates", format_args!(""), || unsafe { states(self.component, &mut nx) })?;
        // SAFETY: as above.
        self.call("fmi3GetNumberOfEventIndicators", format_args!(""), || unsafe {
            indicators(self.component, &mut nz)
        })?;
        Ok((nx, nz))
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<()> {
        let f = match &mut self.api {
            Api::Fmi2(binary) => binary.functions().fmi2SetupExperiment,
            Api::Fmi3 { experiment, .. } => {
                *experiment = (tolerance, start, stop);
                return Ok(());
            }
        };
        self.call(
            "fmi2SetupExperiment",
            format_args!("tolerance {tolerance:?}, start {start}, stop {stop:?}"),
            // SAFETY: the component is live (owned by this instance, from this binary).
            || unsafe {
                f(
                    self.component,
                    tolerance.is_some() as c_int,
                    tolerance.unwrap_or(0.0),
                    start,
                    stop.is_some() as c_int,
                    stop.unwrap_or(0.0),
                )
            },
        )
        .map(drop)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<()> {
        match &self.api {
            Api::Fmi2(binary) => {
                let f = binary.functions().fmi2EnterInitializationMode;
                // SAFETY: the component is live (owned by this instance, from this binary).
                self.call("fmi2EnterInitializationMode", format_args!(""), || unsafe { f(self.component) })
            }
            Api::Fmi3 { binary, experiment: (tolerance, start, stop), .. } => {
                let f = bound(binary.functions().fmi3EnterInitializationMode, "fmi3EnterInitializationMode", binary)?;
                let (tolerance, start, stop) = (*tolerance, *start, *stop);
                self.call(
                    "fmi3EnterInitializationMode",
                    format_args!("tolerance {tolerance:?}, start {start}, stop {stop:?}"),
                    // SAFETY: the component is live (owned by this instance, from this binary).
                    || unsafe {
                        f(
                            self.component,
                            tolerance.is_some() as u8,
                            tolerance.unwrap_or(0.0),
                            start,
                            stop.is_some() as u8,
                            stop.unwrap_or(0.0),
                        )
                    },
                )
            }
        }
        .map(drop)
    }

    /// A call without arguments but the instance, in either version.
    fn plain(&self, fmi2: Lookup2<Plain>, fmi3: Lookup3<Plain>) -> Result<()> {
        let (name, f) = match &self.api {
            Api::Fmi2(binary) => (fmi2.0, (fmi2.1)(binary)?),
            Api::Fmi3 { binary, .. } => (fmi3.0, bound((fmi3.1)(binary), fmi3.0, binary)?),
        };
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call(name, format_args!(""), || unsafe { f(self.component) }).map(drop)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        self.plain(
            ("fmi2ExitInitializationMode", |b| Ok(b.functions().fmi2ExitInitializationMode)),
            ("fmi3ExitInitializationMode", |b| b.functions().fmi3ExitInitializationMode),
        )
    }

    pub fn terminate(&mut self) -> Result<()> {
        self.plain(
            ("fmi2Terminate", |b| Ok(b.functions().fmi2Terminate)),
            ("fmi3Terminate", |b| b.functions().fmi3Terminate),
        )
    }

    pub fn reset(&mut self) -> Result<()> {
        self.plain(("fmi2Reset", |b| Ok(b.functions().fmi2Reset)), ("fmi3Reset", |b| b.functions().fmi3Reset))
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status> {
        let binary = match &self.api {
            Api::Fmi2(binary) => {
                let f = binary.co_simulation()?.fmi2DoStep;
                // SAFETY: the component is live (owned by this instance, from this binary).
                return self
                    .call("fmi2DoStep", format_args!("t = {t}, h = {h}"), || unsafe { f(self.component, t, h, 1) });
            }
            Api::Fmi3 { binary, .. } => binary,
        };
        let f = bound(binary.functions().fmi3DoStep, "fmi3DoStep", binary)?;
        let (mut event, mut terminate, mut early, mut reached) = (0u8, 0u8, 0u8, f64::NAN);
        // SAFETY: a live component; the out-arguments are locals the FMU writes.
        let status = self.call("fmi3DoStep", format_args!("t = {t}, h = {h}"), || unsafe {
            f(self.component, t, h, 1, &mut event, &mut terminate, &mut early, &mut reached)
        });
        if let Api::Fmi3 { step, .. } = &mut self.api {
            *step = Step3 {
                event_handling_needed: event != 0,
                terminate_simulation: terminate != 0,
                early_return: early != 0,
                last_successful_time: reached,
            };
        }
        status
    }

    pub fn enter_event_mode(&mut self) -> Result<()> {
        self.plain(
            ("fmi2EnterEventMode", |b| Ok(b.model_exchange()?.fmi2EnterEventMode)),
            ("fmi3EnterEventMode", |b| b.functions().fmi3EnterEventMode),
        )
    }

    pub fn enter_continuous_time_mode(&mut self) -> Result<()> {
        self.plain(
            ("fmi2EnterContinuousTimeMode", |b| Ok(b.model_exchange()?.fmi2EnterContinuousTimeMode)),
            ("fmi3EnterContinuousTimeMode", |b| b.functions().fmi3EnterContinuousTimeMode),
        )
    }

    /// FMI 3.0 Co-Simulation's fmi3EnterStepMode (from Event Mode).
    pub fn enter_step_mode(&mut self) -> Result<()> {
        let binary = self.fmi3_only("fmi3EnterStepMode")?;
        let f = bound(binary.functions().fmi3EnterStepMode, "fmi3EnterStepMode", binary)?;
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call("fmi3EnterStepMode", format_args!(""), || unsafe { f(self.component) }).map(drop)
    }

    /// What the last fmi3DoStep said; None for an FMI 2.0 instance.
    pub fn last_step3(&self) -> Option<Step3> {
        match &self.api {
            Api::Fmi3 { step, .. } => Some(*step),
            Api::Fmi2(_) => None,
        }
    }

    /// The event iteration: rounds of fmi2NewDiscreteStates or fmi3UpdateDiscreteStates
    /// (each one's report to `each`) until no more are needed, the FMU asks to end the
    /// run, or `max_rounds` have passed (an FMU that never settles cannot hang a master).
    pub fn event_iteration(&mut self, max_rounds: usize, mut each: impl FnMut(&EventInfo)) -> Result<Iteration> {
        for round in 1..=max_rounds {
            let info = self.new_discrete_states()?;
            each(&info);
            if info.terminate_simulation {
                return Ok(Iteration::TerminationRequested { round });
            }
            if !info.new_discrete_states_needed {
                return Ok(Iteration::Converged { rounds: round });
            }
        }
        Ok(Iteration::NotConverged { rounds: max_rounds })
    }

    /// One round of the event iteration (fmi2NewDiscreteStates, fmi3UpdateDiscreteStates).
    pub fn new_discrete_states(&mut self) -> Result<EventInfo> {
        match &self.api {
            Api::Fmi2(binary) => {
                let f = binary.model_exchange()?.fmi2NewDiscreteStates;
                let mut info = fmi2::Fmi2EventInfo::default();
                // SAFETY: a live component; `info` is a local the FMU writes.
                self.call("fmi2NewDiscreteStates", format_args!(""), || unsafe { f(self.component, &mut info) })?;
                Ok(EventInfo {
                    new_discrete_states_needed: info.new_discrete_states_needed != 0,
                    terminate_simulation: info.terminate_simulation != 0,
                    nominals_changed: info.nominals_of_continuous_states_changed != 0,
                    values_changed: info.values_of_continuous_states_changed != 0,
                    next_event_time: (info.next_event_time_defined != 0).then_some(info.next_event_time),
                })
            }
            Api::Fmi3 { binary, .. } => {
                let f = bound(binary.functions().fmi3UpdateDiscreteStates, "fmi3UpdateDiscreteStates", binary)?;
                let mut flags = [0u8; 5];
                let mut next = 0.0;
                let [a, b, c, d, e] = &mut flags;
                // SAFETY: a live component; the out-arguments are locals the FMU writes.
                self.call("fmi3UpdateDiscreteStates", format_args!(""), || unsafe {
                    f(self.component, a, b, c, d, e, &mut next)
                })?;
                Ok(EventInfo {
                    new_discrete_states_needed: flags[0] != 0,
                    terminate_simulation: flags[1] != 0,
                    nominals_changed: flags[2] != 0,
                    values_changed: flags[3] != 0,
                    next_event_time: (flags[4] != 0).then_some(next),
                })
            }
        }
    }

    /// CompletedIntegratorStep: (enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&mut self) -> Result<(bool, bool)> {
        match &self.api {
            Api::Fmi2(binary) => {
                let f = binary.model_exchange()?.fmi2CompletedIntegratorStep;
                let (mut enter, mut terminate): (Boolean, Boolean) = (0, 0);
                // SAFETY: a live component; the out-arguments are locals the FMU writes.
                self.call("fmi2CompletedIntegratorStep", format_args!(""), || unsafe {
                    f(self.component, 1, &mut enter, &mut terminate)
                })?;
                Ok((enter != 0, terminate != 0))
            }
            Api::Fmi3 { binary, .. } => {
                let f = bound(binary.functions().fmi3CompletedIntegratorStep, "fmi3CompletedIntegratorStep", binary)?;
                let (mut enter, mut terminate) = (0u8, 0u8);
                // SAFETY: a live component; the out-arguments are locals the FMU writes.
                self.call("fmi3CompletedIntegratorStep", format_args!(""), || unsafe {
                    f(self.component, 1, &mut enter, &mut terminate)
                })?;
                Ok((enter != 0, terminate != 0))
            }
        }
    }

    pub fn set_time(&mut self, t: f64) -> Result<()> {
        let (name, f) = match &self.api {
            Api::Fmi2(binary) => ("fmi2SetTime", binary.model_exchange()?.fmi2SetTime),
            Api::Fmi3 { binary, .. } => ("fmi3SetTime", bound(binary.functions().fmi3SetTime, "fmi3SetTime", binary)?),
        };
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call(name, format_args!("t = {t}"), || unsafe { f(self.component, t) }).map(drop)
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<()> {
        let (name, f) = match &self.api {
            Api::Fmi2(binary) => ("fmi2SetContinuousStates", binary.model_exchange()?.fmi2SetContinuousStates),
            Api::Fmi3 { binary, .. } => (
                "fmi3SetContinuousStates",
                bound(binary.functions().fmi3SetContinuousStates, "fmi3SetContinuousStates", binary)?,
            ),
        };
        // SAFETY: a live component; the pointer and length are the slice's.
        self.call(name, format_args!("nx = {}", x.len()), || unsafe { f(self.component, x.as_ptr(), x.len()) })
            .map(drop)
    }

    /// One of the getters of a vector (states, derivatives, event indicators,
    /// nominals) into `out`, by its name in each version.
    fn get_vector(&mut self, fmi2: Lookup2<VectorCall>, fmi3: Lookup3<VectorCall>, out: &mut [f64]) -> Result<()> {
        let (name, f) = match &self.api {
            Api::Fmi2(binary) => (fmi2.0, (fmi2.1)(binary)?),
            Api::Fmi3 { binary, .. } => (fmi3.0, bound((fmi3.1)(binary), fmi3.0, binary)?),
        };
        // SAFETY: a live component; the pointer and length are the slice's.
        self.call(name, format_args!("n = {}", out.len()), || unsafe { f(self.component, out.as_mut_ptr(), out.len()) })
            .map(drop)
    }

    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Result<()> {
        self.get_vector(
            ("fmi2GetContinuousStates", |b| Ok(b.model_exchange()?.fmi2GetContinuousStates)),
            ("fmi3GetContinuousStates", |b| b.functions().fmi3GetContinuousStates),
            out,
        )
    }

    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Result<()> {
        self.get_vector(
            ("fmi2GetDerivatives", |b| Ok(b.model_exchange()?.fmi2GetDerivatives)),
            ("fmi3GetContinuousStateDerivatives", |b| b.functions().fmi3GetContinuousStateDerivatives),
            out,
        )
    }

    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Result<()> {
        self.get_vector(
            ("fmi2GetEventIndicators", |b| Ok(b.model_exchange()?.fmi2GetEventIndicators)),
            ("fmi3GetEventIndicators", |b| b.functions().fmi3GetEventIndicators),
            out,
        )
    }

    pub fn get_nominals_of_continuous_states(&mut self, out: &mut [f64]) -> Result<()> {
        self.get_vector(
            ("fmi2GetNominalsOfContinuousStates", |b| Ok(b.model_exchange()?.fmi2GetNominalsOfContinuousStates)),
            ("fmi3GetNominalsOfContinuousStates", |b| b.functions().fmi3GetNominalsOfContinuousStates),
            out,
        )
    }

    /// Whether the FMU asks to end the run: FMI 2.0 fmi2GetBooleanStatus(fmi2Terminated)
    /// (after a doStep that returned fmi2Discard), FMI 3.0 the last fmi3DoStep's
    /// terminateSimulation.
    pub fn terminate_requested(&mut self) -> Result<bool> {
        let binary = match &self.api {
            Api::Fmi2(binary) => binary,
            Api::Fmi3 { step, .. } => return Ok(step.terminate_simulation),
        };
        let f = binary.co_simulation()?.fmi2GetBooleanStatus;
        let mut value: Boolean = 0;
        // SAFETY: a live component; `value` is a local the FMU writes.
        self.call("fmi2GetBooleanStatus", format_args!("fmi2Terminated"), || unsafe {
            f(self.component, fmi2::FMI2_TERMINATED, &mut value)
        })?;
        Ok(value != 0)
    }

    /// How far the FMU got in a step it did not complete: FMI 2.0
    /// fmi2GetRealStatus(fmi2LastSuccessfulTime), FMI 3.0 the last fmi3DoStep's
    /// lastSuccessfulTime.
    pub fn last_successful_time(&mut self) -> Result<f64> {
        let binary = match &self.api {
            Api::Fmi2(binary) => binary,
            Api::Fmi3 { step, .. } => return Ok(step.last_successful_time),
        };
        let f = binary.co_simulation()?.fmi2GetRealStatus;
        let mut value = f64::NAN;
        // SAFETY: a live component; `value` is a local the FMU writes.
        self.call("fmi2GetRealStatus", format_args!("fmi2LastSuccessfulTime"), || unsafe {
            f(self.component, fmi2::FMI2_LAST_SUCCESSFUL_TIME, &mut value)
        })?;
        Ok(value)
    }

    /// A typed get or set: FMI 2.0's function, or FMI 3.0's with nValues.
    fn typed<P: Copy>(
        &self,
        vr: &[ValueReference],
        values: P,
        fmi2: Lookup2<Typed2<P>>,
        fmi3: Lookup3<Typed3<P>>,
    ) -> Result<()> {
        match &self.api {
            Api::Fmi2(binary) => self.typed2(binary, vr, values, fmi2),
            Api::Fmi3 { binary, .. } => self.typed3(binary, vr, values, vr.len(), fmi3),
        }
    }

    /// An FMI 2.0 typed get or set.
    fn typed2<P: Copy>(
        &self,
        binary: &Binary,
        vr: &[ValueReference],
        values: P,
        fmi2: Lookup2<Typed2<P>>,
    ) -> Result<()> {
        let f = (fmi2.1)(binary)?;
        // SAFETY: a live component; the caller passes `values` with one element per value reference.
        self.call(fmi2.0, format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), values)
        })
        .map(drop)
    }

    /// An FMI 3.0 typed get or set of `n_values` values: the count of value references
    /// for scalars, the elements of the variables named for arrays.
    fn typed3<P: Copy>(
        &self,
        binary: &Binary3,
        vr: &[ValueReference],
        values: P,
        n_values: usize,
        fmi3: Lookup3<Typed3<P>>,
    ) -> Result<()> {
        let f = bound((fmi3.1)(binary), fmi3.0, binary)?;
        // SAFETY: a live component; the caller passes `values` with n_values elements.
        self.call(fmi3.0, format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), values, n_values)
        })
        .map(drop)
    }

    /// FMI 3.0's get of any numeric or Boolean C type, scalars and whole arrays alike:
    /// `out` holds every element of the variables named, in order (nValues = its length).
    pub fn get3<T: Native3>(&mut self, vr: &[ValueReference], out: &mut [T]) -> Result<()> {
        let binary = self.fmi3_only(T::GET.0)?;
        self.typed3(binary, vr, out.as_mut_ptr(), out.len(), T::GET)
    }

    /// FMI 3.0's set of any numeric or Boolean C type, as [`Self::get3`].
    pub fn set3<T: Native3>(&mut self, vr: &[ValueReference], values: &[T]) -> Result<()> {
        let binary = self.fmi3_only(T::SET.0)?;
        self.typed3(binary, vr, values.as_ptr(), values.len(), T::SET)
    }

    /// fmi3GetBinary of `n_values` values (one per scalar, an array's elements): each
    /// value's bytes, copied (the FMU's buffers live only until its next call).
    pub fn get_binary(&mut self, vr: &[ValueReference], n_values: usize) -> Result<Vec<Vec<u8>>> {
        let binary = self.fmi3_only("fmi3GetBinary")?;
        let f = bound(binary.functions().fmi3GetBinary, "fmi3GetBinary", binary)?;
        let (mut sizes, mut values) = (vec![0usize; n_values], vec![ptr::null::<u8>(); n_values]);
        // SAFETY: a live component; both buffers hold n_values elements the FMU writes.
        self.call("fmi3GetBinary", format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), sizes.as_mut_ptr(), values.as_mut_ptr(), n_values)
        })?;
        values
            .into_iter()
            .zip(sizes)
            .map(|(p, size)| match (p.is_null() || size == 0, size > isize::MAX as usize) {
                (true, _) => Ok(Vec::new()),
                (false, true) => Err(Error::new(format!("{}: fmi3GetBinary gave a size of {size} bytes", self.name))),
                // SAFETY: the FMU returned `size` readable bytes at `p` (at most isize::MAX),
                // valid until its next call.
                (false, false) => Ok(unsafe { std::slice::from_raw_parts(p, size) }.to_vec()),
            })
            .collect()
    }

    /// fmi3SetBinary, one byte string per value.
    pub fn set_binary(&mut self, vr: &[ValueReference], values: &[&[u8]]) -> Result<()> {
        let binary = self.fmi3_only("fmi3SetBinary")?;
        let f = bound(binary.functions().fmi3SetBinary, "fmi3SetBinary", binary)?;
        let sizes: Vec<usize> = values.iter().map(|v| v.len()).collect();
        let pointers: Vec<*const u8> = values.iter().map(|v| v.as_ptr()).collect();
        // SAFETY: a live component; sizes and pointers describe the caller's slices, alive for the call.
        self.call("fmi3SetBinary", format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), sizes.as_ptr(), pointers.as_ptr(), values.len())
        })
        .map(drop)
    }

    /// The FMI 3.0 library, or the error that `what` is FMI 3.0's only.
    fn fmi3_only(&self, what: &str) -> Result<&Binary3> {
        match &self.api {
            Api::Fmi3 { binary, .. } => Ok(binary),
            Api::Fmi2(_) => Err(Error::new(format!("{}: {what} is FMI 3.0's", self.name))),
        }
    }

    pub fn get_real(&mut self, vr: &[ValueReference], out: &mut [f64]) -> Result<()> {
        assert_eq!(vr.len(), out.len());
        self.typed(
            vr,
            out.as_mut_ptr(),
            ("fmi2GetReal", |b| Ok(b.functions().fmi2GetReal)),
            ("fmi3GetFloat64", |b| b.functions().fmi3GetFloat64),
        )
    }

    pub fn set_real(&mut self, vr: &[ValueReference], values: &[f64]) -> Result<()> {
        assert_eq!(vr.len(), values.len());
        self.typed(
            vr,
            values.as_ptr(),
            ("fmi2SetReal", |b| Ok(b.functions().fmi2SetReal)),
            ("fmi3SetFloat64", |b| b.functions().fmi3SetFloat64),
        )
    }

    pub fn get_integer(&mut self, vr: &[ValueReference], out: &mut [i32]) -> Result<()> {
        assert_eq!(vr.len(), out.len());
        self.typed(
            vr,
            out.as_mut_ptr(),
            ("fmi2GetInteger", |b| Ok(b.functions().fmi2GetInteger)),
            ("fmi3GetInt32", |b| b.functions().fmi3GetInt32),
        )
    }

    pub fn set_integer(&mut self, vr: &[ValueReference], values: &[i32]) -> Result<()> {
        assert_eq!(vr.len(), values.len());
        self.typed(
            vr,
            values.as_ptr(),
            ("fmi2SetInteger", |b| Ok(b.functions().fmi2SetInteger)),
            ("fmi3SetInt32", |b| b.functions().fmi3SetInt32),
        )
    }

    /// Booleans are C ints in FMI 2.0 and C bools (bytes) in FMI 3.0.
    pub fn get_boolean(&mut self, vr: &[ValueReference], out: &mut [bool]) -> Result<()> {
        assert_eq!(vr.len(), out.len());
        let raw: Vec<c_int> = match &self.api {
            Api::Fmi2(binary) => {
                let mut raw = vec![0; vr.len()];
                self.typed2(binary, vr, raw.as_mut_ptr(), ("fmi2GetBoolean", |b| Ok(b.functions().fmi2GetBoolean)))?;
                raw
            }
            Api::Fmi3 { binary, .. } => {
                let mut raw = vec![Bool3(0); vr.len()];
                self.typed3(binary, vr, raw.as_mut_ptr(), vr.len(), Bool3::GET)?;
                raw.into_iter().map(|b| c_int::from(b.0)).collect()
            }
        };
        out.iter_mut().zip(raw).for_each(|(o, r)| *o = r != 0);
        Ok(())
    }

    pub fn set_boolean(&mut self, vr: &[ValueReference], values: &[bool]) -> Result<()> {
        assert_eq!(vr.len(), values.len());
        match &self.api {
            Api::Fmi2(binary) => {
                let raw: Vec<c_int> = values.iter().map(|&b| b as c_int).collect();
                self.typed2(binary, vr, raw.as_ptr(), ("fmi2SetBoolean", |b| Ok(b.functions().fmi2SetBoolean)))
            }
            Api::Fmi3 { binary, .. } => {
                let raw: Vec<Bool3> = values.iter().map(|&b| Bool3(b as u8)).collect();
                self.typed3(binary, vr, raw.as_ptr(), vr.len(), Bool3::SET)
            }
        }
    }

    pub fn get_string(&mut self, vr: &[ValueReference]) -> Result<Vec<String>> {
        let mut raw = vec![ptr::null(); vr.len()];
        self.typed(
            vr,
            raw.as_mut_ptr(),
            ("fmi2GetString", |b| Ok(b.functions().fmi2GetString)),
            ("fmi3GetString", |b| b.functions().fmi3GetString),
        )?;
        Ok(read_strings(raw))
    }

    pub fn set_string(&mut self, vr: &[ValueReference], values: &[&str]) -> Result<()> {
        assert_eq!(vr.len(), values.len());
        let owned = c_strings(&self.name, values)?;
        let raw: Vec<*const c_char> = owned.iter().map(|s| s.as_ptr()).collect();
        self.typed(
            vr,
            raw.as_ptr(),
            ("fmi2SetString", |b| Ok(b.functions().fmi2SetString)),
            ("fmi3SetString", |b| b.functions().fmi3SetString),
        )
    }

    pub fn get_state(&mut self) -> Result<FmuState> {
        let mut state: RawState = ptr::null_mut();
        let (name, f) = match &self.api {
            Api::Fmi2(binary) => ("fmi2GetFMUstate", binary.functions().fmi2GetFMUstate),
            Api::Fmi3 { binary, .. } => {
                ("fmi3GetFMUState", bound(binary.functions().fmi3GetFMUState, "fmi3GetFMUState", binary)?)
            }
        };
        // SAFETY: a NULL *state asks the FMU for a new state, which it writes there.
        self.call(name, format_args!(""), || unsafe { f(self.component, &mut state) })?;
        Ok(self.own(state))
    }

    pub fn set_state(&mut self, state: &FmuState) -> Result<()> {
        let raw = self.raw(state)?;
        let (name, f) = match &self.api {
            Api::Fmi2(binary) => ("fmi2SetFMUstate", binary.functions().fmi2SetFMUstate),
            Api::Fmi3 { binary, .. } => {
                ("fmi3SetFMUState", bound(binary.functions().fmi3SetFMUState, "fmi3SetFMUState", binary)?)
            }
        };
        // SAFETY: `raw` is a live state this instance's FMU made (self.raw checked it).
        self.call(name, format_args!(""), || unsafe { f(self.component, raw) }).map(drop)
    }

    pub fn free_state(&mut self, state: FmuState) -> Result<()> {
        let mut raw = self.raw(&state)?;
        self.states[state.slot] = None;
        let (name, f) = match &self.api {
            Api::Fmi2(binary) => ("fmi2FreeFMUstate", binary.functions().fmi2FreeFMUstate),
            Api::Fmi3 { binary, .. } => {
                ("fmi3FreeFMUState", bound(binary.functions().fmi3FreeFMUState, "fmi3FreeFMUState", binary)?)
            }
        };
        // SAFETY: `raw` is a live state this instance's FMU made, freed once (its slot
        // is emptied above).
        self.call(name, format_args!(""), || unsafe { f(self.component, &mut raw) }).map(drop)
    }

    pub fn serialize_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
        let raw = self.raw(state)?;
        let mut size = 0usize;
        let mut bytes = Vec::new();
        match &self.api {
            Api::Fmi2(binary) => {
                let f = binary.functions();
                // SAFETY: `raw` is a live state of this instance's FMU; `size` is a local.
                self.call("fmi2SerializedFMUstateSize", format_args!(""), || unsafe {
                    (f.fmi2SerializedFMUstateSize)(self.component, raw, &mut size)
                })?;
                bytes.resize(size, 0u8);
                // SAFETY: as above; the buffer holds the `size` bytes the FMU asked for.
                self.call("fmi2SerializeFMUstate", format_args!(""), || unsafe {
                    (f.fmi2SerializeFMUstate)(self.component, raw, bytes.as_mut_ptr() as *mut c_char, size)
                })?;
            }
            Api::Fmi3 { binary, .. } => {
                let f = binary.functions();
                let size_of = bound(f.fmi3SerializedFMUStateSize, "fmi3SerializedFMUStateSize", binary)?;
                let write = bound(f.fmi3SerializeFMUState, "fmi3SerializeFMUState", binary)?;
                // SAFETY: `raw` is a live state of this instance's FMU; `size` is a local.
                self.call("fmi3SerializedFMUStateSize", format_args!(""), || unsafe {
                    size_of(self.component, raw, &mut size)
                })?;
                bytes.resize(size, 0u8);
                // SAFETY: as above; the buffer holds the `size` bytes the FMU asked for.
                self.call("fmi3SerializeFMUState", format_args!(""), || unsafe {
                    write(self.component, raw, bytes.as_mut_ptr(), size)
                })?;
            }
        }
        Ok(bytes)
    }

    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
        let mut state: RawState = ptr::null_mut();
        let arguments = format_args!("{} bytes", bytes.len());
        match &self.api {
            Api::Fmi2(binary) => {
                let f = binary.functions().fmi2DeSerializeFMUstate;
                // SAFETY: the FMU reads bytes.len() bytes and writes a new state to `state`.
                self.call("fmi2DeSerializeFMUstate", arguments, || unsafe {
                    f(self.component, bytes.as_ptr() as *const c_char, bytes.len(), &mut state)
                })?
            }
            Api::Fmi3 { binary, .. } => {
                let f = bound(binary.functions().fmi3DeserializeFMUState, "fmi3DeserializeFMUState", binary)?;
                // SAFETY: as above.
                self.call("fmi3DeserializeFMUState", arguments, || unsafe {
                    f(self.component, bytes.as_ptr(), bytes.len(), &mut state)
                })?
            }
        };
        Ok(self.own(state))
    }

    /// Takes a state the FMU just made into this instance's keeping.
    fn own(&mut self, raw: RawState) -> FmuState {
        self.states.push(Some(raw));
        FmuState { instance: self.id, slot: self.states.len() - 1 }
    }

    /// The FMU's pointer behind a state of this instance's, if it is still live.
    fn raw(&self, state: &FmuState) -> Result<RawState> {
        if state.instance != self.id {
            return Err(Error::new(format!("{}: the FMU state belongs to another instance", self.name)));
        }
        self.states
            .get(state.slot)
            .copied()
            .flatten()
            .ok_or_else(|| Error::new(format!("{}: the FMU state was freed", self.name)))
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        for slot in 0..self.states.len() {
            if self.states[slot].is_some() {
                let _ = self.free_state(FmuState { instance: self.id, slot });
            }
        }
        match &self.api {
            Api::Fmi2(binary) => {
                trace::calling("fmi2FreeInstance", format_args!(""));
                // SAFETY: the component came from this binary's fmi2Instantiate and is freed
                // once, here; nothing uses it after.
                unsafe { (binary.functions().fmi2FreeInstance)(self.component) };
            }
            Api::Fmi3 { binary, .. } => {
                trace::calling("fmi3FreeInstance", format_args!(""));
                if let Some(free) = binary.functions().fmi3FreeInstance {
                    // SAFETY: as above, for fmi3Instantiate*.
                    unsafe { free(self.component) };
                }
            }
        }
    }
}
