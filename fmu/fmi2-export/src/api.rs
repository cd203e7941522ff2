//! The generic bodies of every exported fmi2 function. [`crate::export_fmi2!`] binds
//! them to C symbols for one model type.
//!
//! Every function opens the same way: reject a NULL or foreign instance, check the
//! call against the standard's table of allowed states, then run the body with
//! panics caught. Rejected calls change nothing (values and state stay as they were),
//! so nothing is lost; a failed computation moves the instance to the Error state.

pub use crate::instance::allowed as masks;
use crate::instance::{allowed, c_string, fresh_model, Instance, Interface, Logger, State, INSTANCE_MAGIC};
use crate::snapshot::{self, Snapshot};
use crate::types::*;
use crate::variables::{Causality, Kind, Variability, Variable, LOG_CALLS, LOG_ERROR, LOG_WARNING};
use crate::{xml, Experiment, Model, ModelError, Stepped};
use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// Two times are "the same communication point" within this: masters such as fmpy
/// accumulate t += h, which drifts by a few ulps per step.
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// # Safety
/// `c` is NULL or a pointer fmi2Instantiate of this model returned and not yet freed.
unsafe fn instance<'a, M: Model>(c: Fmi2Component) -> Option<&'a mut Instance<M>> {
    let inst = (c as *mut Instance<M>).as_mut()?;
    (inst.magic == INSTANCE_MAGIC).then_some(inst)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

fn category_of(status: Fmi2Status) -> &'static str {
    if status <= Fmi2Status::Warning {
        LOG_WARNING
    } else {
        LOG_ERROR
    }
}

pub(crate) unsafe fn with_instance<M: Model>(
    c: Fmi2Component,
    function: &str,
    mask: u32,
    body: impl FnOnce(&mut Instance<M>) -> Result<Fmi2Status, ModelError>,
) -> Fmi2Status {
    let Some(inst) = instance::<M>(c) else {
        return Fmi2Status::Error;
    };
    if inst.state.bit() & mask == 0 {
        inst.logger.error(&format!("{function}: illegal call sequence: not allowed in state {:?}", inst.state));
        return Fmi2Status::Error;
    }
    if inst.logger.traces_calls() {
        inst.logger.log(Fmi2Status::Ok, LOG_CALLS, &format!("{function} (state {:?}, time {})", inst.state, inst.time));
    }
    match catch_unwind(AssertUnwindSafe(|| body(&mut *inst))) {
        Ok(Ok(status)) => status,
        Ok(Err(e)) => {
            inst.logger.log(e.status, category_of(e.status), &format!("{function}: {}", e.message));
            e.status
        }
        Err(payload) => {
            inst.state = State::Fatal;
            inst.logger.log(
                Fmi2Status::Fatal,
                LOG_ERROR,
                &format!("{function}: internal error, instance unusable: {}", panic_message(&*payload)),
            );
            Fmi2Status::Fatal
        }
    }
}

pub(crate) fn err<T>(message: impl Into<String>) -> Result<T, ModelError> {
    Err(ModelError::error(message))
}

pub(crate) fn non_null<T>(p: *const T, function: &str, argument: &str) -> Result<(), ModelError> {
    if p.is_null() {
        err(format!("{argument} is NULL (in {function})"))
    } else {
        Ok(())
    }
}

/// A slice from a C array; NULL is accepted only for an empty array.
pub(crate) unsafe fn c_slice<'a, T>(p: *const T, n: usize, argument: &str) -> Result<&'a [T], ModelError> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return err(format!("{argument} is NULL but {n} elements were announced"));
    }
    Ok(std::slice::from_raw_parts(p, n))
}

pub(crate) unsafe fn c_slice_mut<'a, T>(p: *mut T, n: usize, argument: &str) -> Result<&'a mut [T], ModelError> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return err(format!("{argument} is NULL but {n} elements were announced"));
    }
    Ok(std::slice::from_raw_parts_mut(p, n))
}

unsafe fn c_str<'a>(p: *const c_char, argument: &str) -> Result<&'a str, ModelError> {
    if p.is_null() {
        return err(format!("{argument} is NULL"));
    }
    CStr::from_ptr(p).to_str().map_err(|_| ModelError::error(format!("{argument} is not valid UTF-8")))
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
        let name = if instance_name.is_null() {
            String::new()
        } else {
            CStr::from_ptr(instance_name).to_string_lossy().into_owned()
        };
        let logging_on = logging_on != FMI2_FALSE;
        let logger = Logger::new(
            logger_fn,
            callbacks.component_environment,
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
        let guid = xml::guid::<M>();
        let given = if fmu_guid.is_null() { None } else { CStr::from_ptr(fmu_guid).to_str().ok() };
        if given != Some(guid.as_str()) {
            logger.error(&format!(
                "fmi2Instantiate: GUID {} does not match this FMU's {guid}; the modelDescription.xml belongs to another build",
                given.unwrap_or("(NULL or not UTF-8)")
            ));
            return None;
        }
        let inst = Box::new(Instance::<M>::new(logger, logging_on, guid, interface));
        Some(Box::into_raw(inst) as Fmi2Component)
    });
    created.ok().flatten().unwrap_or(ptr::null_mut())
}

/// # Safety
/// As for [`instance`].
pub unsafe fn free_instance<M: Model>(c: Fmi2Component) {
    let Some(inst) = instance::<M>(c) else { return };
    let _ = catch_unwind(AssertUnwindSafe(|| {
        for address in inst.live_states.drain() {
            drop(Box::from_raw(address as *mut Snapshot<M>));
        }
        inst.magic = 0;
        drop(Box::from_raw(inst as *mut Instance<M>));
    }));
}

/// # Safety
/// As for [`instance`].
pub unsafe fn setup_experiment<M: Model>(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetupExperiment", allowed::SETUP_EXPERIMENT, move |inst| {
        if !start_time.is_finite() {
            return err(format!("startTime = {start_time} is not finite"));
        }
        let tolerance = if tolerance_defined != FMI2_FALSE {
            if !(tolerance.is_finite() && tolerance > 0.0) {
                return err(format!("tolerance = {tolerance} must be positive and finite"));
            }
            Some(tolerance)
        } else {
            None
        };
        let stop_time = if stop_time_defined != FMI2_FALSE {
            if !(stop_time.is_finite() && stop_time >= start_time) {
                return err(format!("stopTime = {stop_time} must be finite and not before startTime = {start_time}"));
            }
            Some(stop_time)
        } else {
            None
        };
        inst.experiment = Experiment { start_time, stop_time, tolerance };
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`instance`].
pub unsafe fn enter_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2EnterInitializationMode", allowed::ENTER_INITIALIZATION_MODE, |inst| {
        inst.time = inst.experiment.start_time;
        inst.state = State::InitializationMode;
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`instance`].
pub unsafe fn exit_initialization_mode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2ExitInitializationMode", allowed::EXIT_INITIALIZATION_MODE, |inst| {
        // The model validates before it changes anything, so a rejected parameter
        // set leaves the instance in Initialization Mode to be corrected.
        inst.model.exit_initialization(&inst.experiment, &inst.logger)?;
        inst.state = match inst.interface {
            Interface::CoSimulation => State::StepComplete,
            Interface::ModelExchange => State::EventMode,
        };
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`instance`].
pub unsafe fn terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2Terminate", allowed::TERMINATE, |inst| match inst.model.terminate(&inst.logger) {
        Ok(()) => {
            inst.state = State::Terminated;
            Ok(Fmi2Status::Ok)
        }
        Err(e) => {
            inst.state = State::Error;
            Err(e)
        }
    })
}

/// # Safety
/// As for [`instance`].
pub unsafe fn reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2Reset", allowed::RESET, |inst| {
        let previous = std::mem::replace(&mut inst.model, fresh_model::<M>());
        inst.model.carry_over_reset(previous);
        inst.state = State::Instantiated;
        inst.experiment = Experiment { start_time: 0.0, stop_time: None, tolerance: None };
        inst.time = 0.0;
        inst.returned_strings.clear();
        inst.logger.reset_categories(inst.logging_on_at_instantiation);
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`instance`]; `categories` holds `n` C strings when n > 0.
pub unsafe fn set_debug_logging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetDebugLogging", allowed::SET_DEBUG_LOGGING, move |inst| {
        let on = logging_on != FMI2_FALSE;
        let names = c_slice(categories, n, "categories[]")?;
        let mut indices = Vec::with_capacity(n);
        for &name in names {
            let name = c_str(name, "categories[i]")?;
            let index = inst.logger.category_index(name).ok_or_else(|| {
                let known: Vec<_> = M::INFO.log_categories.iter().map(|c| c.name).collect();
                ModelError::error(format!("unknown log category '{name}'; this FMU declares {}", known.join(", ")))
            })?;
            indices.push(index);
        }
        if indices.is_empty() {
            inst.logger.set_all(on);
        }
        for index in indices {
            inst.logger.set_enabled(index, on);
        }
        Ok(Fmi2Status::Ok)
    })
}

// ---------------------------------------------------------------------------------
// Getting and setting values
// ---------------------------------------------------------------------------------

/// A value type of the FMI API and its Rust counterpart in the variable table.
pub trait ScalarType: Sized {
    const NAME: &'static str;
    type C: Copy;
    fn read<M>(kind: &Kind<M>, model: &M) -> Option<Self>;
    /// Converts the C value and checks it against the variable's declared range.
    ///
    /// # Safety
    /// A C string value (`Fmi2String`) is NULL or points to a NUL-terminated string.
    unsafe fn accept<M>(kind: &Kind<M>, value: Self::C) -> Result<Self, String>;
    fn write<M>(kind: &Kind<M>, model: &mut M, value: Self);
}

impl ScalarType for f64 {
    const NAME: &'static str = "Real";
    type C = Fmi2Real;
    fn read<M>(kind: &Kind<M>, model: &M) -> Option<f64> {
        match kind {
            Kind::Real { get, .. } => Some(get(model)),
            _ => None,
        }
    }
    #[inline]
    unsafe fn accept<M>(kind: &Kind<M>, value: f64) -> Result<f64, String> {
        let Kind::Real { min, max, .. } = kind else { unreachable!("type checked before") };
        if value.is_finite() && !min.is_some_and(|m| value < m) && !max.is_some_and(|m| value > m) {
            return Ok(value);
        }
        Err(rejected_real(value, min, max))
    }
    fn write<M>(kind: &Kind<M>, model: &mut M, value: f64) {
        if let Kind::Real { set: Some(set), .. } = kind {
            set(model, value)
        }
    }
}

// Rejections are built out of line so that the checks that pass, once per value of
// every fmi2Set call, stay inlined and small.
#[cold]
#[inline(never)]
fn rejected_real(value: f64, min: &Option<f64>, max: &Option<f64>) -> String {
    if !value.is_finite() {
        return format!("{value} is not a finite number");
    }
    format!("{value} is outside [{}, {}]", bound(min), bound(max))
}

fn bound<T: std::fmt::Display>(b: &Option<T>) -> String {
    b.as_ref().map_or("unbounded".to_string(), |b| b.to_string())
}

impl ScalarType for i32 {
    const NAME: &'static str = "Integer";
    type C = Fmi2Integer;
    fn read<M>(kind: &Kind<M>, model: &M) -> Option<i32> {
        match kind {
            Kind::Integer { get, .. } => Some(get(model)),
            _ => None,
        }
    }
    unsafe fn accept<M>(kind: &Kind<M>, value: i32) -> Result<i32, String> {
        let Kind::Integer { min, max, .. } = kind else { unreachable!("type checked before") };
        if min.is_some_and(|m| value < m) || max.is_some_and(|m| value > m) {
            return Err(format!("{value} is outside [{}, {}]", bound(min), bound(max)));
        }
        Ok(value)
    }
    fn write<M>(kind: &Kind<M>, model: &mut M, value: i32) {
        if let Kind::Integer { set: Some(set), .. } = kind {
            set(model, value)
        }
    }
}

impl ScalarType for bool {
    const NAME: &'static str = "Boolean";
    type C = Fmi2Boolean;
    fn read<M>(kind: &Kind<M>, model: &M) -> Option<bool> {
        match kind {
            Kind::Boolean { get, .. } => Some(get(model)),
            _ => None,
        }
    }
    unsafe fn accept<M>(_kind: &Kind<M>, value: Fmi2Boolean) -> Result<bool, String> {
        match value {
            FMI2_FALSE => Ok(false),
            FMI2_TRUE => Ok(true),
            other => Err(format!("{other} is neither fmi2True (1) nor fmi2False (0)")),
        }
    }
    fn write<M>(kind: &Kind<M>, model: &mut M, value: bool) {
        if let Kind::Boolean { set: Some(set), .. } = kind {
            set(model, value)
        }
    }
}

impl ScalarType for String {
    const NAME: &'static str = "String";
    type C = Fmi2String;
    fn read<M>(kind: &Kind<M>, model: &M) -> Option<String> {
        match kind {
            Kind::String { get, .. } => Some(get(model).to_string()),
            _ => None,
        }
    }
    unsafe fn accept<M>(_kind: &Kind<M>, value: Fmi2String) -> Result<String, String> {
        if value.is_null() {
            return Err("NULL is not a string".into());
        }
        // SAFETY: the host passes NUL-terminated strings (checked non-NULL above).
        unsafe { CStr::from_ptr(value) }.to_str().map(str::to_string).map_err(|_| "not valid UTF-8".to_string())
    }
    fn write<M>(kind: &Kind<M>, model: &mut M, value: String) {
        if let Kind::String { set: Some(set), .. } = kind {
            set(model, &value)
        }
    }
}

#[inline]
fn lookup<M: Model, T: ScalarType>(vr: Fmi2ValueReference) -> Result<&'static Variable<M>, ModelError> {
    match M::variables().get(vr as usize) {
        Some(v) if v.type_name() == T::NAME => Ok(v),
        found => Err(bad_reference::<M, T>(vr, found)),
    }
}

#[cold]
#[inline(never)]
fn bad_reference<M: Model, T: ScalarType>(vr: Fmi2ValueReference, found: Option<&Variable<M>>) -> ModelError {
    ModelError::error(match found {
        None => format!("unknown value reference {vr}"),
        Some(v) => format!("value reference {vr} is '{}' of type {}, not {}", v.name, v.type_name(), T::NAME),
    })
}

/// The standard's rules (FMI 2.0, 3.2.3 and 4.2.4) for which variables may be set now.
/// In Continuous-Time Mode only continuous inputs change (a tunable parameter or a
/// discrete input waits for Event Mode, where the solver expects discontinuities).
#[inline]
fn check_settable<M>(v: &Variable<M>, state: State) -> Result<(), String> {
    let input = v.causality == Causality::Input;
    let tunable = v.causality == Causality::Parameter && v.variability == Variability::Tunable;
    let ok = v.is_settable()
        && match state {
            State::Instantiated | State::InitializationMode => input || v.causality == Causality::Parameter,
            State::ContinuousTimeMode => input && v.variability == Variability::Continuous,
            _ => input || tunable,
        };
    if ok {
        Ok(())
    } else {
        Err(not_settable(v, state))
    }
}

#[cold]
#[inline(never)]
fn not_settable<M>(v: &Variable<M>, state: State) -> String {
    if !v.is_settable() {
        return format!("'{}' has causality {} and cannot be set", v.name, v.causality.xml());
    }
    if state == State::ContinuousTimeMode {
        return format!(
            "'{}' is a {} {}; in Continuous-Time Mode only continuous inputs are set (call fmi2EnterEventMode first)",
            v.name,
            v.variability.xml(),
            v.causality.xml()
        );
    }
    format!(
        "'{}' is a {} {}; it can only be set before fmi2ExitInitializationMode",
        v.name,
        v.variability.xml(),
        v.causality.xml()
    )
}

/// # Safety
/// As for [`instance`]; `vr` and `value` hold `nvr` elements.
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
        if inst.state == State::InitializationMode {
            inst.model.update_initial_unknowns(&inst.logger)?;
        }
        for (slot, &r) in out.iter_mut().zip(vrs) {
            let v = lookup::<M, T>(r)?;
            let x = T::read(&v.kind, &inst.model).expect("type checked");
            *slot = convert(x, inst);
        }
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`instance`]; `vr` and `value` hold `nvr` elements.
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
        let accept = |r: Fmi2ValueReference, x: T::C| -> Result<(&'static Variable<M>, T), ModelError> {
            let v = lookup::<M, T>(r)?;
            check_settable(v, inst.state).map_err(ModelError::error)?;
            // SAFETY: the host passes strings per the standard, as set_values' caller vouches.
            let x =
                unsafe { T::accept(&v.kind, x) }.map_err(|why| ModelError::error(format!("'{}' = {why}", v.name)))?;
            Ok((v, x))
        };
        // Check everything first, so a rejected call sets nothing.
        for (&r, &x) in vrs.iter().zip(values) {
            accept(r, x)?;
        }
        for (&r, &x) in vrs.iter().zip(values) {
            let kind = &M::variables()[r as usize].kind;
            // SAFETY: as above; the same values were accepted a moment ago.
            T::write(kind, &mut inst.model, unsafe { T::accept(kind, x) }.expect("accepted above"));
        }
        Ok(Fmi2Status::Ok)
    })
}

pub fn real_out<M: Model>(x: f64, _: &mut Instance<M>) -> f64 {
    x
}
pub fn integer_out<M: Model>(x: i32, _: &mut Instance<M>) -> i32 {
    x
}
pub fn boolean_out<M: Model>(x: bool, _: &mut Instance<M>) -> Fmi2Boolean {
    if x {
        FMI2_TRUE
    } else {
        FMI2_FALSE
    }
}
/// Returned strings live in the instance until the next fmi2GetString call.
pub fn string_out<M: Model>(x: String, inst: &mut Instance<M>) -> Fmi2String {
    let s = c_string(&x);
    let p = s.as_ptr();
    inst.returned_strings.push(s);
    p
}

/// # Safety
/// As for [`get_values`].
pub unsafe fn get_string<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2String,
) -> Fmi2Status {
    if let Some(inst) = instance::<M>(c) {
        inst.returned_strings.clear();
    }
    get_values::<M, String>(c, "fmi2GetString", vr, nvr, value, string_out::<M>)
}

// ---------------------------------------------------------------------------------
// Co-Simulation stepping and status
// ---------------------------------------------------------------------------------

/// # Safety
/// As for [`instance`].
pub unsafe fn do_step<M: Stepped>(
    c: Fmi2Component,
    current_communication_point: Fmi2Real,
    communication_step_size: Fmi2Real,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    let (t, h) = (current_communication_point, communication_step_size);
    with_instance::<M>(c, "fmi2DoStep", allowed::DO_STEP, move |inst| {
        if !(h.is_finite() && h > 0.0) {
            return err(format!("communicationStepSize = {h} must be positive and finite"));
        }
        if !t.is_finite() || (t - inst.time).abs() > time_tolerance(inst.time) {
            return err(format!(
                "currentCommunicationPoint = {t} does not continue the previous step, which ended at {}",
                inst.time
            ));
        }
        // The end comes from the master, so no internal t += h drift builds up.
        let end = t + h;
        if let Some(stop) = inst.experiment.stop_time {
            if end > stop + time_tolerance(stop) {
                return err(format!("a step to t = {end} passes the stopTime {stop}"));
            }
        }
        let span = end - inst.time;
        if span <= 0.0 {
            return err(format!("step from {} to {end} is empty", inst.time));
        }
        if let Err(why) = inst.model.check_step(span) {
            return err(format!("communicationStepSize = {h}: {why}"));
        }
        match inst.model.do_step(inst.time, span, &inst.logger) {
            Ok(()) => {
                inst.time = end;
                Ok(Fmi2Status::Ok)
            }
            Err(e) => {
                inst.state = if e.status == Fmi2Status::Discard { State::StepFailed } else { State::Error };
                Err(e)
            }
        }
    })
}

/// # Safety
/// As for [`instance`].
pub unsafe fn cancel_step<M: Model>(c: Fmi2Component) -> Fmi2Status {
    // doStep is synchronous, so no step is ever in progress: the state check rejects it.
    with_instance::<M>(c, "fmi2CancelStep", allowed::CANCEL_STEP, |_| Ok(Fmi2Status::Ok))
}

/// # Safety
/// As for [`instance`]; `value` is NULL or points to one writable element.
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
/// As for [`instance`].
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

fn snapshot_of<M: Model>(inst: &Instance<M>) -> Snapshot<M> {
    Snapshot { state: inst.state, time: inst.time, experiment: inst.experiment, model: inst.model.clone() }
}

fn owned_state<'a, M: Model>(inst: &Instance<M>, s: Fmi2FmuState) -> Result<&'a mut Snapshot<M>, ModelError> {
    if s.is_null() {
        return err("FMUstate is NULL");
    }
    if !inst.live_states.contains(&(s as usize)) {
        return err("FMUstate was not created by this instance or was already freed");
    }
    // SAFETY: the address is one this instance boxed and has not freed.
    Ok(unsafe { &mut *(s as *mut Snapshot<M>) })
}

/// Stores `snapshot` in `*slot`: reuses the state there if it is ours, else boxes a new one.
fn store_state<M: Model>(
    inst: &mut Instance<M>,
    slot: *mut Fmi2FmuState,
    snapshot: Snapshot<M>,
) -> Result<(), ModelError> {
    non_null(slot, "FMU state function", "FMUstate")?;
    // SAFETY: checked non-NULL; the host passes a pointer to a writable fmi2FMUstate.
    let current = unsafe { *slot };
    if current.is_null() {
        let address = Box::into_raw(Box::new(snapshot)) as Fmi2FmuState;
        inst.live_states.insert(address as usize);
        // SAFETY: checked non-NULL above; the host passes a pointer to a writable fmi2FMUstate.
        unsafe { *slot = address };
    } else {
        *owned_state(inst, current)? = snapshot;
    }
    Ok(())
}

/// # Safety
/// As for [`instance`]; `state` points to an fmi2FMUstate.
pub unsafe fn get_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetFMUstate", allowed::FMU_STATE, move |inst| {
        let snapshot = snapshot_of(inst);
        store_state(inst, state, snapshot)?;
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`instance`].
pub unsafe fn set_fmu_state<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetFMUstate", allowed::FMU_STATE, move |inst| {
        let snapshot = owned_state(inst, state)?.clone();
        if !inst.interface.holds(snapshot.state) {
            return err(format!(
                "the FMU state was taken in {}, a state of another interface than this instance's {:?}",
                snapshot.state.name(),
                inst.interface
            ));
        }
        inst.state = snapshot.state;
        inst.time = snapshot.time;
        inst.experiment = snapshot.experiment;
        inst.model = snapshot.model;
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`instance`]; `state` points to an fmi2FMUstate.
pub unsafe fn free_fmu_state<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2FreeFMUstate", allowed::FMU_STATE, move |inst| {
        non_null(state, "fmi2FreeFMUstate", "FMUstate")?;
        let s = *state;
        if s.is_null() {
            return Ok(Fmi2Status::Ok);
        }
        owned_state(inst, s)?;
        inst.live_states.remove(&(s as usize));
        drop(Box::from_raw(s as *mut Snapshot<M>));
        *state = ptr::null_mut();
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`instance`]; `size` points to a writable size_t.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SerializedFMUstateSize", allowed::FMU_STATE, move |inst| {
        non_null(size, "fmi2SerializedFMUstateSize", "size")?;
        let bytes = snapshot::serialize(owned_state(inst, state)?, &inst.guid);
        *size = bytes.len();
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`instance`]; `bytes` holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SerializeFMUstate", allowed::FMU_STATE, move |inst| {
        let serialized = snapshot::serialize(owned_state(inst, state)?, &inst.guid);
        if size != serialized.len() {
            return err(format!(
                "size = {size}, but this state serializes to {} bytes (ask fmi2SerializedFMUstateSize)",
                serialized.len()
            ));
        }
        let out = c_slice_mut(bytes as *mut u8, size, "serializedState[]")?;
        out.copy_from_slice(&serialized);
        Ok(Fmi2Status::Ok)
    })
}

/// # Safety
/// As for [`instance`]; `bytes` holds `size` readable bytes; `state` points to an fmi2FMUstate.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2DeSerializeFMUstate", allowed::FMU_STATE, move |inst| {
        let input = c_slice(bytes as *const u8, size, "serializedState[]")?;
        let snapshot = snapshot::deserialize::<M>(input, &inst.guid).map_err(ModelError::error)?;
        store_state(inst, state, snapshot)?;
        Ok(Fmi2Status::Ok)
    })
}

pub fn types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

pub fn version() -> *const c_char {
    VERSION.as_ptr()
}
