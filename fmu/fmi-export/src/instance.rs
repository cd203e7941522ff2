//! One instance: everything an FMU instance owns, nothing global.

use crate::variables::LogCategory;
use crate::{Experiment, Model};
use fmi2::{Fmi2CallbackLogger, Fmi2ComponentEnvironment, Fmi2Status};
use fmi3::{Fmi3InstanceEnvironment, Fmi3LogMessageCallback, Fmi3Status};
use std::collections::HashSet;
use std::ffi::CString;

pub use fmi2::State;

/// The interface an instance was instantiated for (fmi2Instantiate's fmuType).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

impl Interface {
    /// The states of the interface's state machine an FMU state may hold.
    pub fn holds(self, state: State) -> bool {
        use State::*;
        match self {
            Interface::ModelExchange => !matches!(state, StepComplete | StepInProgress | StepFailed | StepCanceled),
            Interface::CoSimulation => !matches!(state, EventMode | ContinuousTimeMode),
        }
    }
}

/// Where messages go: the host's callback in the signature of the version it
/// instantiated.
pub(crate) enum Sink {
    /// fmi2CallbackLogger: printf-like, with the instance name.
    Fmi2 { callback: Fmi2CallbackLogger, environment: Fmi2ComponentEnvironment },
    /// fmi3LogMessageCallback: the message as it is.
    Fmi3 { callback: Fmi3LogMessageCallback, environment: Fmi3InstanceEnvironment },
}

/// The host's logger with the instance name and the enabled categories, copied at
/// instantiation so nothing points into the caller's memory.
pub struct Logger {
    sink: Sink,
    instance_name: CString,
    categories: &'static [LogCategory],
    enabled: Vec<bool>,
    /// Index of the per-call trace category, checked on every call.
    calls: Option<usize>,
}

/// Makes a C string of any message: an interior NUL would truncate it, so it is shown.
pub(crate) fn c_string(text: &str) -> CString {
    CString::new(text.replace('\0', "\\0")).expect("NULs were replaced")
}

impl Logger {
    pub(crate) fn new(
        sink: Sink,
        instance_name: CString,
        categories: &'static [LogCategory],
        logging_on: bool,
    ) -> Logger {
        let calls = categories.iter().position(|c| c.name == crate::variables::LOG_CALLS);
        let mut logger = Logger { sink, instance_name, categories, enabled: Vec::new(), calls };
        logger.reset_categories(logging_on);
        logger
    }

    /// Errors are reported even with logging off (a rejected call without a reason
    /// helps nobody); fmi2SetDebugLogging can still switch them off explicitly.
    pub(crate) fn reset_categories(&mut self, logging_on: bool) {
        self.enabled = self.categories.iter().map(|c| logging_on || c.name == crate::variables::LOG_ERROR).collect();
    }

    pub(crate) fn category_index(&self, name: &str) -> Option<usize> {
        self.categories.iter().position(|c| c.name == name)
    }

    pub(crate) fn set_enabled(&mut self, index: usize, on: bool) {
        self.enabled[index] = on;
    }

    pub(crate) fn set_all(&mut self, on: bool) {
        self.enabled.iter_mut().for_each(|e| *e = on);
    }

    pub fn is_enabled(&self, category: &str) -> bool {
        self.category_index(category).is_some_and(|i| self.enabled[i])
    }

    /// Whether every FMI call is traced (cheap: checked on every call).
    pub fn traces_calls(&self) -> bool {
        self.calls.is_some_and(|i| self.enabled[i])
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// Calls the host's logger; FMI 2.0's with "%s" as the format, so a '%' in a
    /// message is printed, not interpreted.
    pub fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let category = c_string(category);
        let message = c_string(message);
        match self.sink {
            // SAFETY: the callback was non-NULL at instantiation and the host guarantees
            // it stays callable for the instance's life; every pointer is a valid C string.
            Sink::Fmi2 { callback, environment } => unsafe {
                callback(
                    environment,
                    self.instance_name.as_ptr(),
                    status,
                    category.as_ptr(),
                    c"%s".as_ptr(),
                    message.as_ptr(),
                );
            },
            // SAFETY: as above.
            Sink::Fmi3 { callback, environment } => unsafe {
                callback(environment, fmi3_status(status) as i32, category.as_ptr(), message.as_ptr());
            },
        }
    }

    pub fn error(&self, message: &str) {
        self.log(Fmi2Status::Error, crate::variables::LOG_ERROR, message);
    }

    pub fn warning(&self, message: &str) {
        self.log(Fmi2Status::Warning, crate::variables::LOG_WARNING, message);
    }
}

/// The layer reports in FMI 2.0's status, whose codes FMI 3.0 keeps; fmi2Pending is
/// never produced (steps are synchronous).
pub(crate) fn fmi3_status(status: Fmi2Status) -> Fmi3Status {
    Fmi3Status::from_code(status as i32).unwrap_or(Fmi3Status::Error)
}

/// The FMI version whose functions created an instance, and so the only ones that
/// accept it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Version {
    Fmi2,
    Fmi3,
}

impl Version {
    /// Marks memory that really is one of our instances of this version (a cheap check
    /// against a foreign or freed pointer, or an instance passed to the other version's
    /// functions; it cannot make every bad pointer safe).
    pub(crate) const fn magic(self) -> u64 {
        match self {
            Version::Fmi2 => 0x464d_4932_494e_5354, // "FMI2INST"
            Version::Fmi3 => 0x464d_4933_494e_5354, // "FMI3INST"
        }
    }

    /// The function of this version that a message tells the host to call.
    pub(crate) fn function(self, fmi2: &'static str, fmi3: &'static str) -> &'static str {
        match self {
            Version::Fmi2 => fmi2,
            Version::Fmi3 => fmi3,
        }
    }
}

pub struct Instance<M: Model> {
    pub(crate) magic: u64,
    pub(crate) version: Version,
    pub(crate) logger: Logger,
    pub(crate) logging_on_at_instantiation: bool,
    pub(crate) guid: String,
    pub(crate) interface: Interface,
    pub(crate) state: State,
    pub(crate) model: M,
    pub(crate) experiment: Experiment,
    pub(crate) time: f64,
    /// Strings handed out by fmi2GetString stay valid until the next call.
    pub(crate) returned_strings: Vec<CString>,
    /// Addresses of the FMU states this instance allocated and has not freed.
    pub(crate) live_states: HashSet<usize>,
}

impl<M: Model> Instance<M> {
    pub(crate) fn new(version: Version, logger: Logger, logging_on: bool, guid: String, interface: Interface) -> Self {
        Instance {
            magic: version.magic(),
            version,
            logger,
            logging_on_at_instantiation: logging_on,
            guid,
            interface,
            state: State::Instantiated,
            model: fresh_model::<M>(),
            experiment: Experiment { start_time: 0.0, stop_time: None, tolerance: None },
            time: 0.0,
            returned_strings: Vec::new(),
            live_states: HashSet::new(),
        }
    }
}

/// A model with every start value of its table applied: what fmi2Instantiate and
/// fmi2Reset begin from, and the one source of a model's defaults.
pub fn fresh_model<M: Model>() -> M {
    let mut model = M::new();
    for variable in M::variables() {
        variable.apply_start(&mut model);
    }
    model
}
