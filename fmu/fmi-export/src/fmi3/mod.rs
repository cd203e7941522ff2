//! The FMI 3.0 front end: the generic bodies of every exported fmi3 function, which
//! [`crate::export_fmi3!`] binds to C symbols for one model type. The model, its
//! table and the version-neutral bodies in `common` are the FMI 2.0 front end's;
//! what is FMI 3.0's own is here: the signatures, the state tables, instantiation per
//! interface, typed access with `nValues`, `fmi3DoStep`'s out-arguments, the
//! independent variable `time`, and the refusals of what the FMU does not offer
//! (Event Mode in Co-Simulation, clocks, Scheduled Execution, structural parameters,
//! directional and adjoint derivatives, per-element dependencies, output derivatives).
//!
//! The FMI 3.0 states map onto the shared [`State`]: Step Mode is Step Complete, Step
//! Discarded is Step Failed; the messages use FMI 3.0's names.

mod export;
pub mod model_exchange;
pub mod xml;
/// The standard's C types, shared with the importer.
pub use ::fmi3 as types;

use crate::common::{self, c_slice, c_slice_mut, err, non_null, Boolean, ScalarType};
use crate::instance::{c_string, fmi3_status, Instance, Interface, Logger, Sink, State, Version};
use crate::{Model, ModelError, Stepped};
use fmi2::Fmi2Status;
use masks as allowed;
use std::os::raw::c_char;
use std::panic::catch_unwind;
use std::ptr;
use types::*;

/// The value reference of the independent variable `time`, which every FMI 3.0
/// modelDescription declares. Far above the table's value references (its positions),
/// so that appending variables never moves it.
pub const TIME_VALUE_REFERENCE: u32 = 1_000_000;

/// The standard's tables of allowed states per function (FMI 3.0 §3.2 for Model
/// Exchange, §4.2 for Co-Simulation, as the Reference FMUs encode them), as masks
/// over [`State`]; the union of an interface's column where a function has two.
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
    /// Every state but Fatal.
    pub const ANY: u32 = m(&[
        Instantiated,
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    pub const ENTER_INITIALIZATION_MODE: u32 = m(&[Instantiated]);
    pub const EXIT_INITIALIZATION_MODE: u32 = m(&[InitializationMode]);
    pub const ENTER_EVENT_MODE: u32 = m(&[ContinuousTimeMode, StepComplete]);
    pub const TERMINATE: u32 = m(&[ContinuousTimeMode, StepComplete, StepFailed, EventMode]);
    /// In Instantiated only variables with a start value (what was set is read back).
    pub const GET_VALUE: u32 = m(&[
        Instantiated,
        InitializationMode,
        EventMode,
        ContinuousTimeMode,
        StepComplete,
        StepFailed,
        Terminated,
        Error,
    ]);
    /// Which variables may be set in each of these states is checked per variable.
    pub const SET_VALUE: u32 = m(&[Instantiated, InitializationMode, EventMode, ContinuousTimeMode, StepComplete]);
    pub const DIRECTIONAL_DERIVATIVE: u32 =
        m(&[InitializationMode, StepComplete, EventMode, ContinuousTimeMode, Terminated]);
    pub const ENTER_CONFIGURATION_MODE: u32 = m(&[Instantiated, StepComplete, EventMode]);
    pub const UPDATE_DISCRETE_STATES: u32 = m(&[EventMode]);
    pub const ENTER_CONTINUOUS_TIME_MODE: u32 = m(&[EventMode]);
    pub const COMPLETED_INTEGRATOR_STEP: u32 = m(&[ContinuousTimeMode]);
    pub const SET_TIME: u32 = m(&[EventMode, ContinuousTimeMode]);
    pub const SET_CONTINUOUS_STATES: u32 = m(&[ContinuousTimeMode]);
    pub const GET_CONTINUOUS_STATES: u32 = m(&[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]);
    // Event Mode only (FMI 3.0 lists it there; the Reference FMUs also take it in
    // Initialization Mode).
    pub const ENTER_STEP_MODE: u32 = m(&[EventMode]);
    pub const GET_OUTPUT_DERIVATIVES: u32 = m(&[StepComplete, StepFailed, Terminated]);
    pub const DO_STEP: u32 = m(&[StepComplete]);
}

/// Runs a body on an FMI 3.0 instance (see [`common::with_instance`]).
///
/// # Safety
/// `c` is NULL or a pointer an fmi3Instantiate function of this model returned and not yet freed.
pub(crate) unsafe fn with_instance<M: Model>(
    c: Fmi3Instance,
    function: &str,
    mask: u32,
    body: impl FnOnce(&mut Instance<M>) -> Result<Fmi2Status, ModelError>,
) -> Fmi3Status {
    fmi3_status(common::with_instance(c, Version::Fmi3, function, mask, state_name, body))
}

/// A state as the FMI 3.0 state machines name it.
fn state_name(state: State) -> &'static str {
    match state {
        State::StepComplete => "Step Mode",
        State::StepFailed => "Step Discarded",
        other => other.name(),
    }
}

/// A Boolean argument passed by value: C's `bool` holds only 0 or 1.
fn boolean(b: Fmi3Boolean) -> bool {
    b != FMI3_FALSE
}

/// Writes an out-argument the host passed (checked non-NULL before).
unsafe fn put<T>(slot: *mut T, value: T) {
    *slot = value;
}

// ---------------------------------------------------------------------------------
// Instantiation and life cycle
// ---------------------------------------------------------------------------------

/// Instantiates for `interface` once `refusal` (the interface's own arguments) has
/// found nothing to refuse.
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate<M: Model>(
    function: &str,
    interface: Interface,
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    refusal: impl FnOnce() -> Option<String>,
) -> Fmi3Instance {
    let created = catch_unwind(std::panic::AssertUnwindSafe(|| {
        // Without a logger there is no one to tell why: just refuse.
        let callback = log_message?;
        let name = common::instance_name(instance_name);
        let logging_on = boolean(logging_on);
        let logger = Logger::new(
            Sink::Fmi3 { callback, environment },
            c_string(if name.is_empty() { "?" } else { &name }),
            M::INFO.log_categories,
            logging_on,
        );
        if name.is_empty() {
            logger.error(&format!("{function}: instanceName must be a non-empty string"));
            return None;
        }
        if interface == Interface::ModelExchange && !M::INFO.model_exchange {
            logger.error(&format!("{function}: {} implements Co-Simulation only", M::INFO.model_identifier));
            return None;
        }
        if let Some(why) = refusal() {
            logger.error(&format!("{function}: {why}"));
            return None;
        }
        let token = common::check_token::<M>(instantiation_token, function, "instantiationToken")
            .map_err(|e| logger.error(&e))
            .ok()?;
        let inst = Box::new(Instance::<M>::new(Version::Fmi3, logger, logging_on, token, interface));
        Some(Box::into_raw(inst) as Fmi3Instance)
    }));
    created.ok().flatten().unwrap_or(ptr::null_mut())
}

/// # Safety
/// Pointer arguments are NULL or valid as the standard defines them.
pub unsafe fn instantiate_model_exchange<M: Model>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
) -> Fmi3Instance {
    instantiate::<M>(
        "fmi3InstantiateModelExchange",
        Interface::ModelExchange,
        instance_name,
        instantiation_token,
        logging_on,
        environment,
        log_message,
        || None,
    )
}

/// # Safety
/// Pointer arguments are NULL or valid as the standard defines them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: Model>(
    instance_name: Fmi3String,
    instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required_intermediate_variables: *const Fmi3ValueReference,
    n_required_intermediate_variables: usize,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
) -> Fmi3Instance {
    // An early return is allowed, never taken (mightReturnEarlyFromDoStep is false).
    instantiate::<M>(
        "fmi3InstantiateCoSimulation",
        Interface::CoSimulation,
        instance_name,
        instantiation_token,
        logging_on,
        environment,
        log_message,
        || {
            if boolean(event_mode_used) {
                Some(
                    "eventModeUsed is true, but hasEventMode is false: this FMU has no Event Mode in Co-Simulation"
                        .into(),
                )
            } else if n_required_intermediate_variables != 0 {
                Some(format!(
                    "{n_required_intermediate_variables} intermediate variables required, but providesIntermediateUpdate is false"
                ))
            } else {
                None
            }
        },
    )
}

/// Scheduled Execution is not offered: logs why (if it can) and returns NULL.
///
/// # Safety
/// Pointer arguments are NULL or valid as the standard defines them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_scheduled_execution<M: Model>(
    instance_name: Fmi3String,
    _instantiation_token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    environment: Fmi3InstanceEnvironment,
    log_message: Option<Fmi3LogMessageCallback>,
    _clock_update: Option<Fmi3ClockUpdateCallback>,
    _lock_preemption: Option<Fmi3LockPreemptionCallback>,
    _unlock_preemption: Option<Fmi3UnlockPreemptionCallback>,
) -> Fmi3Instance {
    instantiate::<M>(
        "fmi3InstantiateScheduledExecution",
        Interface::CoSimulation,
        instance_name,
        ptr::null(),
        logging_on,
        environment,
        log_message,
        || Some(format!("{} does not offer Scheduled Execution", M::INFO.model_identifier)),
    )
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn free_instance<M: Model>(c: Fmi3Instance) {
    common::free_instance::<M>(c, Version::Fmi3)
}

/// fmi3EnterInitializationMode takes the experiment (FMI 2.0's fmi2SetupExperiment).
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn enter_initialization_mode<M: Model>(
    c: Fmi3Instance,
    tolerance_defined: Fmi3Boolean,
    tolerance: Fmi3Float64,
    start_time: Fmi3Float64,
    stop_time_defined: Fmi3Boolean,
    stop_time: Fmi3Float64,
) -> Fmi3Status {
    with_instance::<M>(c, "fmi3EnterInitializationMode", allowed::ENTER_INITIALIZATION_MODE, move |inst| {
        inst.experiment = common::experiment(
            boolean(tolerance_defined).then_some(tolerance),
            start_time,
            boolean(stop_time_defined).then_some(stop_time),
        )?;
        common::enter_initialization_mode(inst)
    })
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    with_instance::<M>(
        c,
        "fmi3ExitInitializationMode",
        allowed::EXIT_INITIALIZATION_MODE,
        common::exit_initialization_mode,
    )
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn terminate<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    with_instance::<M>(c, "fmi3Terminate", allowed::TERMINATE, common::terminate)
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn reset<M: Model>(c: Fmi3Instance) -> Fmi3Status {
    with_instance::<M>(c, "fmi3Reset", allowed::ANY, common::reset)
}

/// # Safety
/// As for [`with_instance`]; `categories` holds `n` C strings when n > 0.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi3Instance,
    logging_on: Fmi3Boolean,
    n: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    with_instance::<M>(c, "fmi3SetDebugLogging", allowed::ANY, move |inst| {
        common::set_debug_logging(inst, boolean(logging_on), n, categories)
    })
}

// ---------------------------------------------------------------------------------
// Getting and setting values
// ---------------------------------------------------------------------------------

/// fmi3Boolean's value type in the table's terms.
pub type Fmi3BooleanValue = Boolean<Fmi3Boolean>;

/// Every variable is a scalar, so `nValues` must equal the number of value references.
fn check_n_values(nvr: usize, n_values: usize) -> Result<(), ModelError> {
    if n_values == nvr {
        return Ok(());
    }
    err(format!("nValues = {n_values}, but the {nvr} value references are scalars: nValues must be {nvr}"))
}

/// In Instantiated a master reads back only what has a start value; the rest is
/// computed at initialization.
fn check_readable_now<M: Model>(inst: &Instance<M>, vrs: &[u32]) -> Result<(), ModelError> {
    if inst.state != State::Instantiated {
        return Ok(());
    }
    for &r in vrs {
        if let Some(v) = M::variables().get(r as usize) {
            if !v.has_start() {
                return err(format!(
                    "'{}' has no start value; it is computed from fmi3EnterInitializationMode on",
                    v.name
                ));
            }
        }
    }
    Ok(())
}

/// # Safety
/// As for [`with_instance`]; `vr` holds `nvr` and `value` `n_values` elements.
pub unsafe fn get_values<M: Model, T: ScalarType>(
    c: Fmi3Instance,
    function: &'static str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut T::C,
    n_values: usize,
    convert: fn(T, &mut Instance<M>) -> T::C,
) -> Fmi3Status {
    with_instance::<M>(c, function, allowed::GET_VALUE, move |inst| {
        check_n_values(nvr, n_values)?;
        let vrs = c_slice(vr, nvr, "valueReferences[]")?;
        let out = c_slice_mut(value, nvr, "values[]")?;
        check_readable_now(inst, vrs)?;
        common::get_values(inst, vrs, out, convert)
    })
}

/// fmi3GetFloat64, which also reads the independent variable `time`.
///
/// # Safety
/// As for [`get_values`].
pub unsafe fn get_float64<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut Fmi3Float64,
    n_values: usize,
) -> Fmi3Status {
    let name = "fmi3GetFloat64";
    let with_time = !vr.is_null() && c_slice(vr, nvr, "").is_ok_and(|vrs| vrs.contains(&TIME_VALUE_REFERENCE));
    if !with_time {
        return get_values::<M, f64>(c, name, vr, nvr, value, n_values, |x, _| x);
    }
    with_instance::<M>(c, name, allowed::GET_VALUE, move |inst| {
        check_n_values(nvr, n_values)?;
        let vrs = c_slice(vr, nvr, "valueReferences[]")?;
        let out = c_slice_mut(value, nvr, "values[]")?;
        check_readable_now(inst, vrs)?;
        for (i, &r) in vrs.iter().enumerate() {
            if r == TIME_VALUE_REFERENCE {
                out[i] = inst.time;
            } else {
                common::get_values::<M, f64, f64>(inst, &vrs[i..=i], &mut out[i..=i], |x, _| x)?;
            }
        }
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`with_instance`]; `vr` holds `nvr` and `value` `n_values` elements.
pub unsafe fn set_values<M: Model, T: ScalarType>(
    c: Fmi3Instance,
    function: &'static str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *const T::C,
    n_values: usize,
) -> Fmi3Status {
    with_instance::<M>(c, function, allowed::SET_VALUE, move |inst| {
        check_n_values(nvr, n_values)?;
        let vrs = c_slice(vr, nvr, "valueReferences[]")?;
        let values = c_slice(value, nvr, "values[]")?;
        if vrs.contains(&TIME_VALUE_REFERENCE) {
            return err("'time' is the independent variable and cannot be set");
        }
        common::set_values::<M, T>(inst, vrs, values)
    })
}

pub fn boolean_out<M: Model>(x: Fmi3BooleanValue, _: &mut Instance<M>) -> Fmi3Boolean {
    x.to_c()
}

/// # Safety
/// As for [`get_values`].
pub unsafe fn get_string<M: Model>(
    c: Fmi3Instance,
    vr: *const Fmi3ValueReference,
    nvr: usize,
    value: *mut Fmi3String,
    n_values: usize,
) -> Fmi3Status {
    if let Some(inst) = common::instance::<M>(c, Version::Fmi3) {
        inst.returned_strings.clear();
    }
    get_values::<M, String>(c, "fmi3GetString", vr, nvr, value, n_values, common::string_out::<M>)
}

/// The get and set functions of a type the table has no variable of (Float32, the
/// sized integers but Int32, Binary, Clock): an empty call succeeds, any value
/// reference is refused with what it is.
///
/// # Safety
/// As for [`with_instance`]; `vr` holds `nvr` elements.
pub unsafe fn absent_type<M: Model>(
    c: Fmi3Instance,
    function: &'static str,
    mask: u32,
    type_name: &'static str,
    vr: *const Fmi3ValueReference,
    nvr: usize,
) -> Fmi3Status {
    with_instance::<M>(c, function, mask, move |inst| {
        let vrs = c_slice(vr, nvr, "valueReferences[]")?;
        match vrs.first() {
            None => Ok(Fmi2Status::Ok),
            Some(&TIME_VALUE_REFERENCE) => {
                err(format!("value reference {TIME_VALUE_REFERENCE} is 'time' of type Float64, not {type_name}"))
            }
            Some(&r) => Err(common::bad_reference::<M>(r, M::variables().get(r as usize), type_name, inst.version)),
        }
    })
}

// ---------------------------------------------------------------------------------
// Co-Simulation stepping
// ---------------------------------------------------------------------------------

/// # Safety
/// As for [`with_instance`]; the out-arguments point to writable values.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: Stepped>(
    c: Fmi3Instance,
    current_communication_point: Fmi3Float64,
    communication_step_size: Fmi3Float64,
    _no_set_fmu_state_prior: Fmi3Boolean,
    event_handling_needed: *mut Fmi3Boolean,
    terminate_simulation: *mut Fmi3Boolean,
    early_return: *mut Fmi3Boolean,
    last_successful_time: *mut Fmi3Float64,
) -> Fmi3Status {
    with_instance::<M>(c, "fmi3DoStep", allowed::DO_STEP, move |inst| {
        for (p, name) in [
            (event_handling_needed, "eventHandlingNeeded"),
            (terminate_simulation, "terminateSimulation"),
            (early_return, "earlyReturn"),
        ] {
            non_null(p, "fmi3DoStep", name)?;
        }
        non_null(last_successful_time, "fmi3DoStep", "lastSuccessfulTime")?;
        let result = common::do_step(inst, current_communication_point, communication_step_size);
        // No events, no early return: the step ends where it was asked to, or (when
        // it fails) where the last one ended.
        put(event_handling_needed, FMI3_FALSE);
        put(terminate_simulation, FMI3_FALSE);
        put(early_return, FMI3_FALSE);
        put(last_successful_time, inst.time);
        result
    })
}

/// A function of a capability the FMU does not offer: logs why and returns fmi3Error.
///
/// # Safety
/// As for [`with_instance`].
pub unsafe fn unsupported<M: Model>(
    c: Fmi3Instance,
    function: &'static str,
    mask: u32,
    why: &'static str,
) -> Fmi3Status {
    with_instance::<M>(c, function, mask, move |_| err(format!("not supported: {why}")))
}

// ---------------------------------------------------------------------------------
// FMU states
// ---------------------------------------------------------------------------------

/// # Safety
/// As for [`with_instance`]; `state` points to an fmi3FMUState.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    with_instance::<M>(c, "fmi3GetFMUState", allowed::ANY, move |inst| common::get_fmu_state(inst, state))
}

/// # Safety
/// As for [`with_instance`].
pub unsafe fn set_fmu_state<M: Model>(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
    with_instance::<M>(c, "fmi3SetFMUState", allowed::ANY, move |inst| common::set_fmu_state(inst, state))
}

/// # Safety
/// As for [`with_instance`]; `state` points to an fmi3FMUState.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
    with_instance::<M>(c, "fmi3FreeFMUState", allowed::ANY, move |inst| common::free_fmu_state(inst, state))
}

/// # Safety
/// As for [`with_instance`]; `size` points to a writable size_t.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    size: *mut usize,
) -> Fmi3Status {
    with_instance::<M>(c, "fmi3SerializedFMUStateSize", allowed::ANY, move |inst| {
        common::serialized_fmu_state_size(inst, state, size)
    })
}

/// # Safety
/// As for [`with_instance`]; `bytes` holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi3Instance,
    state: Fmi3FmuState,
    bytes: *mut Fmi3Byte,
    size: usize,
) -> Fmi3Status {
    with_instance::<M>(c, "fmi3SerializeFMUState", allowed::ANY, move |inst| {
        common::serialize_fmu_state(inst, state, bytes, size)
    })
}

/// # Safety
/// As for [`with_instance`]; `bytes` holds `size` readable bytes; `state` points to an fmi3FMUState.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi3Instance,
    bytes: *const Fmi3Byte,
    size: usize,
    state: *mut Fmi3FmuState,
) -> Fmi3Status {
    with_instance::<M>(c, "fmi3DeserializeFMUState", allowed::ANY, move |inst| {
        common::deserialize_fmu_state(inst, bytes, size, state)
    })
}

pub fn version() -> *const c_char {
    VERSION.as_ptr()
}
