//! A safe wrapper around one FMU instance: every call checks its status and turns a
//! failure into an [`Error`] naming the instance, the function and what the FMU
//! logged. The callbacks (logger, environment) live as long as the instance.

use crate::binary::{
    Binary, Boolean, CallbackFunctions, Component, Environment, FmuState as RawState, Status, ValueReference,
};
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
}

impl std::fmt::Display for LogRecord {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{}] {} {}: {}", self.instance, Status::describe(self.status), self.category, self.message)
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
    fn fmi_import_set_sink(
        sink: unsafe extern "C" fn(Environment, *const c_char, c_int, *const c_char, *const c_char),
    );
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
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the C shim passes NUL-terminated strings or NULL (checked above).
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let record = LogRecord { instance: text(instance), status, category: text(category), message: text(message) };
    let log = REGISTRY.lock().ok().and_then(|registry| {
        let by_token = registry.iter().find(|r| r.token == environment as usize);
        by_token.or_else(|| registry.iter().find(|r| r.name == record.instance)).and_then(|r| r.log.upgrade())
    });
    match log {
        Some(log) => log.push(record),
        None => eprintln!("{record} (logged with an environment pointer this master did not pass)"),
    }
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

/// One instantiated FMU. Its fields are private: the component, the library and the
/// callbacks the FMU was given must stay together and alive as long as it does.
pub struct Instance {
    binary: Arc<Binary>,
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

impl Instance {
    /// A Co-Simulation instance.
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
        if component.is_null() {
            return Err(Error::new(format!(
                "{name}: fmi2Instantiate returned NULL{}",
                match callbacks.log.since(0) {
                    m if m.is_empty() => String::new(),
                    m => format!(": {}", m.join("; ")),
                }
            )));
        }
        static IDS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
        let id = IDS.fetch_add(1, Ordering::Relaxed);
        Ok(Instance { binary, component, name: name.to_string(), callbacks, id, states: Vec::new() })
    }

    pub fn log(&self) -> &Log {
        &self.callbacks.log
    }

    /// The library the instance came from.
    pub fn binary(&self) -> &Binary {
        &self.binary
    }

    /// Checks a status: OK and Warning pass, anything else is an error with the
    /// messages the call logged.
    fn check(&self, function: &'static str, mark: usize, code: c_int) -> Result<Status> {
        match Status::from_code(code) {
            Some(s @ (Status::Ok | Status::Warning)) => Ok(s),
            status => Err(Error::of_call(
                format!("{function} returned {}", Status::describe(code)),
                Call { instance: self.name.clone(), function, status, code, logged: self.log().since(mark) },
            )),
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
    /// traced like every other, its raw code returned.
    pub fn call_raw(&self, function: &'static str, f: impl FnOnce(&Binary, Component) -> c_int) -> c_int {
        self.binary.call(function, |binary| f(binary, self.component))
    }

    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Result<()> {
        let f = self.binary.functions().fmi2SetupExperiment;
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
        let f = self.binary.functions().fmi2EnterInitializationMode;
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call("fmi2EnterInitializationMode", format_args!(""), || unsafe { f(self.component) }).map(drop)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<()> {
        let f = self.binary.functions().fmi2ExitInitializationMode;
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call("fmi2ExitInitializationMode", format_args!(""), || unsafe { f(self.component) }).map(drop)
    }

    pub fn terminate(&mut self) -> Result<()> {
        let f = self.binary.functions().fmi2Terminate;
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call("fmi2Terminate", format_args!(""), || unsafe { f(self.component) }).map(drop)
    }

    pub fn reset(&mut self) -> Result<()> {
        let f = self.binary.functions().fmi2Reset;
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call("fmi2Reset", format_args!(""), || unsafe { f(self.component) }).map(drop)
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status> {
        let f = self.binary.co_simulation()?.fmi2DoStep;
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call("fmi2DoStep", format_args!("t = {t}, h = {h}"), || unsafe { f(self.component, t, h, 1) })
    }

    pub fn enter_event_mode(&mut self) -> Result<()> {
        let f = self.binary.model_exchange()?.fmi2EnterEventMode;
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call("fmi2EnterEventMode", format_args!(""), || unsafe { f(self.component) }).map(drop)
    }

    pub fn enter_continuous_time_mode(&mut self) -> Result<()> {
        let f = self.binary.model_exchange()?.fmi2EnterContinuousTimeMode;
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call("fmi2EnterContinuousTimeMode", format_args!(""), || unsafe { f(self.component) }).map(drop)
    }

    /// One round of the event iteration.
    pub fn new_discrete_states(&mut self) -> Result<EventInfo> {
        let f = self.binary.model_exchange()?.fmi2NewDiscreteStates;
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

    /// fmi2CompletedIntegratorStep: (enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&mut self) -> Result<(bool, bool)> {
        let f = self.binary.model_exchange()?.fmi2CompletedIntegratorStep;
        let (mut enter, mut terminate): (Boolean, Boolean) = (0, 0);
        // SAFETY: a live component; the out-arguments are locals the FMU writes.
        self.call("fmi2CompletedIntegratorStep", format_args!(""), || unsafe {
            f(self.component, 1, &mut enter, &mut terminate)
        })?;
        Ok((enter != 0, terminate != 0))
    }

    pub fn set_time(&mut self, t: f64) -> Result<()> {
        let f = self.binary.model_exchange()?.fmi2SetTime;
        // SAFETY: the component is live (owned by this instance, from this binary).
        self.call("fmi2SetTime", format_args!("t = {t}"), || unsafe { f(self.component, t) }).map(drop)
    }

    pub fn set_continuous_states(&mut self, x: &[f64]) -> Result<()> {
        let f = self.binary.model_exchange()?.fmi2SetContinuousStates;
        // SAFETY: a live component; the pointer and length are the slice's.
        self.call("fmi2SetContinuousStates", format_args!("nx = {}", x.len()), || unsafe {
            f(self.component, x.as_ptr(), x.len())
        })
        .map(drop)
    }

    /// One of the getters of a vector (states, derivatives, event indicators,
    /// nominals) into `out`.
    fn get_vector(
        &mut self,
        function: &'static str,
        f: unsafe extern "C" fn(Component, *mut f64, usize) -> c_int,
        out: &mut [f64],
    ) -> Result<()> {
        // SAFETY: a live component; the pointer and length are the slice's.
        self.call(function, format_args!("n = {}", out.len()), || unsafe {
            f(self.component, out.as_mut_ptr(), out.len())
        })
        .map(drop)
    }

    pub fn get_continuous_states(&mut self, out: &mut [f64]) -> Result<()> {
        let f = self.binary.model_exchange()?.fmi2GetContinuousStates;
        self.get_vector("fmi2GetContinuousStates", f, out)
    }

    pub fn get_derivatives(&mut self, out: &mut [f64]) -> Result<()> {
        let f = self.binary.model_exchange()?.fmi2GetDerivatives;
        self.get_vector("fmi2GetDerivatives", f, out)
    }

    pub fn get_event_indicators(&mut self, out: &mut [f64]) -> Result<()> {
        let f = self.binary.model_exchange()?.fmi2GetEventIndicators;
        self.get_vector("fmi2GetEventIndicators", f, out)
    }

    pub fn get_nominals_of_continuous_states(&mut self, out: &mut [f64]) -> Result<()> {
        let f = self.binary.model_exchange()?.fmi2GetNominalsOfContinuousStates;
        self.get_vector("fmi2GetNominalsOfContinuousStates", f, out)
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): whether the FMU asks to end the run
    /// (after a doStep that returned fmi2Discard).
    pub fn terminate_requested(&mut self) -> Result<bool> {
        let f = self.binary.co_simulation()?.fmi2GetBooleanStatus;
        let mut value: Boolean = 0;
        // SAFETY: a live component; `value` is a local the FMU writes.
        self.call("fmi2GetBooleanStatus", format_args!("fmi2Terminated"), || unsafe {
            f(self.component, fmi2::FMI2_TERMINATED, &mut value)
        })?;
        Ok(value != 0)
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime): how far the FMU got in a step it
    /// did not complete.
    pub fn last_successful_time(&mut self) -> Result<f64> {
        let f = self.binary.co_simulation()?.fmi2GetRealStatus;
        let mut value = f64::NAN;
        // SAFETY: a live component; `value` is a local the FMU writes.
        self.call("fmi2GetRealStatus", format_args!("fmi2LastSuccessfulTime"), || unsafe {
            f(self.component, fmi2::FMI2_LAST_SUCCESSFUL_TIME, &mut value)
        })?;
        Ok(value)
    }

    pub fn get_real(&mut self, vr: &[ValueReference], out: &mut [f64]) -> Result<()> {
        assert_eq!(vr.len(), out.len());
        let f = self.binary.functions().fmi2GetReal;
        // SAFETY: a live component; `vr` and `out` have the same length (asserted).
        self.call("fmi2GetReal", format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), out.as_mut_ptr())
        })
        .map(drop)
    }

    pub fn set_real(&mut self, vr: &[ValueReference], values: &[f64]) -> Result<()> {
        assert_eq!(vr.len(), values.len());
        let f = self.binary.functions().fmi2SetReal;
        // SAFETY: a live component; `vr` and `values` have the same length (asserted).
        self.call("fmi2SetReal", format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), values.as_ptr())
        })
        .map(drop)
    }

    pub fn get_integer(&mut self, vr: &[ValueReference], out: &mut [i32]) -> Result<()> {
        assert_eq!(vr.len(), out.len());
        let f = self.binary.functions().fmi2GetInteger;
        // SAFETY: a live component; `vr` and `out` have the same length (asserted).
        self.call("fmi2GetInteger", format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), out.as_mut_ptr())
        })
        .map(drop)
    }

    pub fn set_integer(&mut self, vr: &[ValueReference], values: &[i32]) -> Result<()> {
        assert_eq!(vr.len(), values.len());
        let f = self.binary.functions().fmi2SetInteger;
        // SAFETY: a live component; `vr` and `values` have the same length (asserted).
        self.call("fmi2SetInteger", format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), values.as_ptr())
        })
        .map(drop)
    }

    pub fn get_boolean(&mut self, vr: &[ValueReference], out: &mut [bool]) -> Result<()> {
        assert_eq!(vr.len(), out.len());
        let mut raw = vec![0; vr.len()];
        let f = self.binary.functions().fmi2GetBoolean;
        // SAFETY: a live component; `raw` has one entry per value reference.
        self.call("fmi2GetBoolean", format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), raw.as_mut_ptr())
        })?;
        out.iter_mut().zip(raw).for_each(|(o, r)| *o = r != 0);
        Ok(())
    }

    pub fn set_boolean(&mut self, vr: &[ValueReference], values: &[bool]) -> Result<()> {
        assert_eq!(vr.len(), values.len());
        let raw: Vec<c_int> = values.iter().map(|&b| b as c_int).collect();
        let f = self.binary.functions().fmi2SetBoolean;
        // SAFETY: a live component; `raw` has one entry per value reference.
        self.call("fmi2SetBoolean", format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), raw.as_ptr())
        })
        .map(drop)
    }

    pub fn get_string(&mut self, vr: &[ValueReference]) -> Result<Vec<String>> {
        let mut raw = vec![ptr::null(); vr.len()];
        let f = self.binary.functions().fmi2GetString;
        // SAFETY: a live component; `raw` has one entry per value reference.
        self.call("fmi2GetString", format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), raw.as_mut_ptr())
        })?;
        Ok(raw
            .into_iter()
            .map(|p| {
                if p.is_null() {
                    String::new()
                } else {
                    // SAFETY: a non-NULL fmi2String is NUL-terminated, valid until the next call.
                    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
                }
            })
            .collect())
    }

    pub fn set_string(&mut self, vr: &[ValueReference], values: &[&str]) -> Result<()> {
        assert_eq!(vr.len(), values.len());
        let owned: Vec<CString> = values
            .iter()
            .map(|s| CString::new(*s).map_err(|_| Error::new(format!("{}: a string value contains NUL", self.name))))
            .collect::<Result<_>>()?;
        let raw: Vec<*const c_char> = owned.iter().map(|s| s.as_ptr()).collect();
        let f = self.binary.functions().fmi2SetString;
        // SAFETY: a live component; `raw` holds one NUL-terminated string per value reference, alive during the call.
        self.call("fmi2SetString", format_args!("{}", trace::References(vr)), || unsafe {
            f(self.component, vr.as_ptr(), vr.len(), raw.as_ptr())
        })
        .map(drop)
    }

    pub fn get_state(&mut self) -> Result<FmuState> {
        let mut state: RawState = ptr::null_mut();
        let f = self.binary.functions().fmi2GetFMUstate;
        // SAFETY: a NULL *state asks the FMU for a new state, which it writes there.
        self.call("fmi2GetFMUstate", format_args!(""), || unsafe { f(self.component, &mut state) })?;
        Ok(self.own(state))
    }

    pub fn set_state(&mut self, state: &FmuState) -> Result<()> {
        let raw = self.raw(state)?;
        let f = self.binary.functions().fmi2SetFMUstate;
        // SAFETY: `raw` is a live state this instance's FMU made (self.raw checked it).
        self.call("fmi2SetFMUstate", format_args!(""), || unsafe { f(self.component, raw) }).map(drop)
    }

    pub fn free_state(&mut self, state: FmuState) -> Result<()> {
        let mut raw = self.raw(&state)?;
        self.states[state.slot] = None;
        let f = self.binary.functions().fmi2FreeFMUstate;
        // SAFETY: `raw` is a live state this instance's FMU made, freed once (its slot
        // is emptied above).
        self.call("fmi2FreeFMUstate", format_args!(""), || unsafe { f(self.component, &mut raw) }).map(drop)
    }

    pub fn serialize_state(&mut self, state: &FmuState) -> Result<Vec<u8>> {
        let raw = self.raw(state)?;
        let mut size = 0usize;
        let f = self.binary.functions().fmi2SerializedFMUstateSize;
        // SAFETY: `raw` is a live state of this instance's FMU; `size` is a local.
        self.call("fmi2SerializedFMUstateSize", format_args!(""), || unsafe { f(self.component, raw, &mut size) })?;
        let mut bytes = vec![0u8; size];
        let f = self.binary.functions().fmi2SerializeFMUstate;
        // SAFETY: as above; the buffer holds the `size` bytes the FMU asked for.
        self.call("fmi2SerializeFMUstate", format_args!(""), || unsafe {
            f(self.component, raw, bytes.as_mut_ptr() as *mut c_char, size)
        })?;
        Ok(bytes)
    }

    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<FmuState> {
        let mut state: RawState = ptr::null_mut();
        let f = self.binary.functions().fmi2DeSerializeFMUstate;
        // SAFETY: the FMU reads bytes.len() bytes and writes a new state to `state`.
        self.call("fmi2DeSerializeFMUstate", format_args!("{} bytes", bytes.len()), || unsafe {
            f(self.component, bytes.as_ptr() as *const c_char, bytes.len(), &mut state)
        })?;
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
        trace::calling("fmi2FreeInstance", format_args!(""));
        // SAFETY: the component came from this binary's fmi2Instantiate and is freed
        // once, here; nothing uses it after.
        unsafe { (self.binary.functions().fmi2FreeInstance)(self.component) };
    }
}
