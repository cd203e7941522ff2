//! The FMI 2.0 front end: the generic bodies of every exported fmi2 function, which
//! [`crate::export_fmi2!`] binds to C symbols for one model type.
//!
//! Every function opens the same way: reject a NULL or foreign instance, check the
//! call against the standard's table of allowed states, then run the body with
//! panics caught. Rejected calls change nothing (values and state stay as they were),
//! so nothing is lost; a failed computation moves the instance to the Error state.

mod export;
pub mod model_exchange;
pub mod xml;
/// The standard's C types and enumerations, shared with the importer.
pub use ::fmi2 as types;

pub use crate::common::time_tolerance;
use crate::common::{self, Boolean};
pub(crate) use crate::common::{c_slice, c_slice_mut, err, non_null};
use crate::instance::{c_string, Instance, Interface, Logger, Sink, State, Version};
use crate::{Model, ModelError, Stepped};
use masks as allowed;
use std::os::raw::c_char;
use std::panic::catch_unwind;
use std::ptr;
use types::*;

/// The standard's tables of allowed states per function (FMI 2.0, §4.2.4 for
/// Co-Simulation, §3.2.3 for Model Exchange), as masks over [`State`]. An instance
/// lives in the states of one interface, so a function of both has one mask: the
/// union of its two columns.
pub mod masks {
    use crate::instance::State::*;
    const fn m(states: &[crate::instance::State]) -> u32 {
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

/// Runs a body on an FMI 2.0 instance (see [`common::with_instance`]).
///
/// # Safety
/// `c` is NULL or a pointer fmi2Instantiate of this model returned and not yet freed.
pub(crate) unsafe fn with_instance<M: Model>(
    c: Fmi2Component,
    function: &str,
    mask: u32,
    body: impl FnOnce(&mut Instance<M>) -> Result<Fmi2Status, ModelError>,
) -> Fmi2Status {
    common::with_instance(c, Version::Fmi2, function, mask, state_name, body)
}

/// A state as the FMI 2.0 state machines name it.
fn state_name(state: State) -> &'static str {
    state.name()
}

fn boolean(b: Fmi2Boolean) -> bool {
    b != FMI2_FALSE
}

// ---------------------------------------------------------------------------------
// Instantiation and life cycle
// ---------------------------------------------------------------------------------

/// # Safety
/// Pointer arguments are NULL or valid as the standard defines them.
pub unsafe fn instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    fmu_guid: Fmi2String,
    _resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let created = catch_unwind(|| {
        // Without callbacks or a logger there is no one to tell why: just refuse.
        let callbacks = functions.as_ref()?;
        let logger_fn = callbacks.logger?;
        let name = common::instance_name(instance_name);
        let logging_on = boolean(logging_on);
        let logger = Logger::new(
            Sink::Fmi2 { callback: logger_fn, environment: callbacks.component_environment },
            c_string(if name.is_empty() { "?" } else { &name }),
            M::INFO.log_categories,
            logging_on,
        );
        if name.is_empty() {
            logger.error("fmi2Instantiate: instanceName must be a non-empty string");
            return None;
        }
        let interface = match fmu_type {
            FMI2_CO_SIMULATION => Interface::CoSimulation,
            FMI2_MODEL_EXCHANGE if M::INFO.model_exchange => Interface::ModelExchange,
            _ => {
                let offered = if M::INFO.model_exchange {
                    "Model Exchange (fmi2ModelExchange = 0) and Co-Simulation (fmi2CoSimulation = 1)"
                } else {
                    "Co-Simulation only (fmi2CoSimulation = 1)"
                };
                logger.error(&format!(
                    "fmi2Instantiate: fmuType {fmu_type} is not supported; {} implements {offered}",
                    M::INFO.model_identifier
                ));
                return None;
            }
        };
        let guid = common::check_token::<M>(fmu_guid, "fmi2Instantiate", "GUID").map_err(|e| logger.error(&e)).ok()?;
        let inst = Box::new(Instance::<M>::new(Version::Fmi2, logger, logging_on, guid, interface));
        Some(Box::into_raw(inst) as Fmi2Component)
    });
    created.ok().flatten().unwrap_or(ptr::null_mut())
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    common::free_instance::<M>(c, Version::Fmi2)
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetupExperiment", allowed::SETUP_EXPERIMENT, move |inst| {
        inst.experiment = common::experiment(
            boolean(tolerance_defined).then_some(tolerance),
            start_time,
            boolean(stop_time_defined).then_some(stop_time),
        )?;
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2EnterInitializationMode",
        allowed::ENTER_INITIALIZATION_MODE,
        common::enter_initialization_mode,
    )
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2ExitInitializationMode",
        allowed::EXIT_INITIALIZATION_MODE,
        common::exit_initialization_mode,
    )
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2Terminate", allowed::TERMINATE, common::terminate)
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2Reset", allowed::RESET, common::reset)
}

/// # Safety
/// As for [`with_instance`]; `categories` holds `n` C strings when n > 0.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetDebugLogging", allowed::SET_DEBUG_LOGGING, move |inst| {
        common::set_debug_logging(inst, boolean(logging_on), n, categories)
    })
}

// ---------------------------------------------------------------------------------
// Getting and setting values
// ---------------------------------------------------------------------------------

pub use common::ScalarType;
/// fmi2Boolean's value type in the table's terms.
pub type Fmi2BooleanValue = Boolean<Fmi2Boolean>;

/// # Safety
/// As for [`with_instance`]; `vr` and `value` hold `nvr` elements.
pub unsafe fn get_values<M: Model, T: ScalarType>(
    c: Fmi2Component,
    function: &'static str,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut T::C,
    convert: fn(T, &mut Instance<M>) -> T::C,
) -> Fmi2Status {
    with_instance::<M>(c, function, allowed::GET_VALUE, move |inst| {
        let vrs = c_slice(vr, nvr, "vr[]")?;
        let out = c_slice_mut(value, nvr, "value[]")?;
        common::get_values(inst, vrs, out, convert)
    })
}

/// # Safety
/// As for [`with_instance`]; `vr` and `value` hold `nvr` elements.
pub unsafe fn set_values<M: Model, T: ScalarType>(
    c: Fmi2Component,
    function: &'static str,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const T::C,
) -> Fmi2Status {
    with_instance::<M>(c, function, allowed::SET_VALUE, move |inst| {
        let vrs = c_slice(vr, nvr, "vr[]")?;
        let values = c_slice(value, nvr, "value[]")?;
        common::set_values::<M, T>(inst, vrs, values)
    })
}

pub fn real_out<M: Model>(x: f64, _: &mut Instance<M>) -> f64 {
    x
}
pub fn integer_out<M: Model>(x: i32, _: &mut Instance<M>) -> i32 {
    x
}
pub fn boolean_out<M: Model>(x: Fmi2BooleanValue, _: &mut Instance<M>) -> Fmi2Boolean {
    x.to_c()
}

/// # Safety
/// As for [`get_values`].
pub unsafe fn get_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    if let Some(inst) = common::instance::<M>(c, Version::Fmi2) {
        inst.returned_strings.clear();
    }
    get_values::<M, String>(c, "fmi2GetString", vr, nvr, value, common::string_out::<M>)
}

// ---------------------------------------------------------------------------------
// Co-Simulation stepping and status
// ---------------------------------------------------------------------------------

/// # Safety
/// As for [`with_instance`].
pub unsafe fn do_step<M: Stepped>(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2DoStep", allowed::DO_STEP, move |inst| {
        common::do_step(inst, current_communication_point, communication_step_size)
    })
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn cancel_step<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // doStep is synchronous, so no step is ever in progress: the state check rejects it.
    with_instance::<M>(c, "fmi2CancelStep", allowed::CANCEL_STEP, |_| Ok(Fmi2Status::Ok))
}

/// # Safety
/// As for [`with_instance`]; `value` is NULL or points to one writable element.
pub unsafe fn get_status<M: Model, T: Copy + 'static>(
    c: Fmi2Component,
    function: &'static str,
    kind: Fmi2StatusKind,
    value: *mut T,
    answer: fn(Fmi2StatusKind, &Instance<M>) -> Option<T>,
) -> Fmi2Status {
    with_instance::<M>(c, function, allowed::GET_STATUS, move |inst| {
        non_null(value, function, "value")?;
        match answer(kind, inst) {
            Some(v) => {
                *value = v;
                Ok(Fmi2Status::Ok)
            }
            None => Err(ModelError::discard(format!("status kind {kind} is not available from this function"))),
        }
    })
}

pub fn status_answer<M: Model>(_kind: Fmi2StatusKind, _: &Instance<M>) -> Option<Fmi2Status> {
    None
}
pub fn real_status_answer<M: Model>(kind: Fmi2StatusKind, inst: &Instance<M>) -> Option<Fmi2Real> {
    (kind == FMI2_LAST_SUCCESSFUL_TIME).then_some(inst.time)
}
pub fn integer_status_answer<M: Model>(_kind: Fmi2StatusKind, _: &Instance<M>) -> Option<Fmi2Integer> {
    None
}
pub fn boolean_status_answer<M: Model>(kind: Fmi2StatusKind, _: &Instance<M>) -> Option<Fmi2Boolean> {
    (kind == FMI2_TERMINATED).then_some(FMI2_FALSE)
}
pub fn string_status_answer<M: Model>(_kind: Fmi2StatusKind, _: &Instance<M>) -> Option<Fmi2String> {
    None
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn unsupported<M: Model>(
    c: Fmi2Component,
    function: &'static str,
    mask: u32,
    why: &'static str,
) -> Fmi2Status {
    with_instance::<M>(c, function, mask, move |_| err(format!("not supported: {why}")))
}

// ---------------------------------------------------------------------------------
// FMU states
// ---------------------------------------------------------------------------------

/// # Safety
/// As for [`with_instance`]; `state` points to an fmi2FMUstate.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetFMUstate", allowed::FMU_STATE, move |inst| common::get_fmu_state(inst, state))
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetFMUstate", allowed::FMU_STATE, move |inst| common::set_fmu_state(inst, state))
}

/// # Safety
/// As for [`with_instance`]; `state` points to an fmi2FMUstate.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2FreeFMUstate", allowed::FMU_STATE, move |inst| common::free_fmu_state(inst, state))
}

/// # Safety
/// As for [`with_instance`]; `size` points to a writable size_t.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SerializedFMUstateSize", allowed::FMU_STATE, move |inst| {
        common::serialized_fmu_state_size(inst, state, size)
    })
}

/// # Safety
/// As for [`with_instance`]; `bytes` holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SerializeFMUstate", allowed::FMU_STATE, move |inst| {
        common::serialize_fmu_state(inst, state, bytes as *mut u8, size)
    })
}

/// # Safety
/// As for [`with_instance`]; `bytes` holds `size` readable bytes; `state` points to an fmi2FMUstate.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2DeSerializeFMUstate", allowed::FMU_STATE, move |inst| {
        common::deserialize_fmu_state(inst, bytes as *const u8, size, state)
    })
}

pub fn types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

pub fn version() -> *const c_char {
    VERSION.as_ptr()
}
