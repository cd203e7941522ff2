//! One instance: everything an FMU instance owns, nothing global.

use crate::types::*;
use crate::variables::LogCategory;
use crate::{Experiment, Model};
use std::collections::HashSet;
use std::ffi::CString;

pub use fmi2::State;

/// The standard's tables of allowed states per function (FMI 2.0, §4.2.4 for
/// Co-Simulation, §3.2.3 for Model Exchange), as masks over [`State`]. An instance
/// lives in the states of one interface, so a function of both has one mask: the
/// union of its two columns.
pub mod allowed {
    use super::State::*;
    const fn m(states: &[super::State]) -> u32 {
        let mut mask = 0;
        let mut i = 0;
        while i < states.len() {
            mask |= states[i] as u32;
            i += 1;
        }
        mask
    }
    pub const SET_DEBUG_LOGGING: u32 = m(&[
        Instantiated,
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
        StepInProgress,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
    ]);
    pub const FREE_INSTANCE: u32 = m(&[
        Instantiated,
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
    ]);
    pub const SETUP_EXPERIMENT: u32 = m(&[Instantiated]);
    pub const ENTER_INITIALIZATION_MODE: u32 = m(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: u32 = m(&[InitializationMode]);
    pub const TERMINATE: u32 = m(&[EventMode, ContinuousTimeMode, StepComplete, StepFailed]);
    pub const RESET: u32 = FREE_INSTANCE;
    pub const GET_VALUE: u32 = m(&[
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
        StepFailed,
        StepCanceled,
        Terminated,
        Error,
    ]);
    /// Which variables may be set in each of these states is checked per variable.
    pub const SET_VALUE: u32 = m(&[Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete]);
    pub const FMU_STATE: u32 = FREE_INSTANCE;
    pub const DIRECTIONAL_DERIVATIVE: u32 = GET_VALUE;
    pub const SET_REAL_INPUT_DERIVATIVES: u32 = m(&[Instantiated, InitializationMode, StepComplete]);
    pub const GET_REAL_OUTPUT_DERIVATIVES: u32 = m(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]);
    pub const DO_STEP: u32 = m(&[StepComplete]);
    pub const CANCEL_STEP: u32 = m(&[StepInProgress]);
    pub const GET_STATUS: u32 = m(&[StepComplete, StepInProgress, StepFailed, Terminated]);
    pub const ENTER_EVENT_MODE: u32 = m(&[EventMode, ContinuousTimeMode]);
    pub const NEW_DISCRETE_STATES: u32 = m(&[EventMode]);
    pub const ENTER_CONTINUOUS_TIME_MODE: u32 = m(&[EventMode]);
    pub const COMPLETED_INTEGRATOR_STEP: u32 = m(&[ContinuousTimeMode]);
    pub const SET_TIME: u32 = m(&[EventMode, ContinuousTimeMode]);
    pub const SET_CONTINUOUS_STATES: u32 = m(&[ContinuousTimeMode]);
    pub const GET_EVENT_INDICATORS: u32 = m(&[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]);
    pub const GET_CONTINUOUS_STATES: u32 = GET_EVENT_INDICATORS;
    pub const GET_DERIVATIVES: u32 = m(&[EventMode, ContinuousTimeMode, Terminated, Error]);
    pub const GET_NOMINALS: u32 = m(&[Instantiated, EventMode, ContinuousTimeMode, Terminated, Error]);
}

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

/// The host's logger with the instance name and the enabled categories, copied at
/// instantiation so nothing points into the caller's memory.
pub struct Logger {
    callback: Fmi2CallbackLogger,
    environment: Fmi2ComponentEnvironment,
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
        callback: Fmi2CallbackLogger,
        environment: Fmi2ComponentEnvironment,
        instance_name: CString,
        categories: &'static [LogCategory],
        logging_on: bool,
    ) -> Logger {
        let calls = categories.iter().position(|c| c.name == crate::variables::LOG_CALLS);
        let mut logger = Logger { callback, environment, instance_name, categories, enabled: Vec::new(), calls };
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

    /// Calls the host's logger with "%s" as the format, so a '%' in a message is
    /// printed, not interpreted.
    pub fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        if !self.is_enabled(category) {
            return;
        }
        let category = c_string(category);
        let message = c_string(message);
        // SAFETY: the callback was non-NULL at instantiation and the host guarantees
        // it stays callable for the instance's life; every pointer is a valid C string.
        unsafe {
            (self.callback)(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }

    pub fn error(&self, message: &str) {
        self.log(Fmi2Status::Error, crate::variables::LOG_ERROR, message);
    }

    pub fn warning(&self, message: &str) {
        self.log(Fmi2Status::Warning, crate::variables::LOG_WARNING, message);
    }
}

/// Marks memory that really is one of our instances (a cheap check against a foreign
/// or freed pointer; it cannot make every bad pointer safe).
pub(crate) const INSTANCE_MAGIC: u64 = 0x464d_4932_494e_5354; // "FMI2INST"

pub struct Instance<M: Model> {
    pub(crate) magic: u64,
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
    pub(crate) fn new(logger: Logger, logging_on: bool, guid: String, interface: Interface) -> Self {
        Instance {
            magic: INSTANCE_MAGIC,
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
