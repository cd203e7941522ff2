//! What every front end does the same way, whatever FMI version calls it: finding the
//! instance behind a pointer, the state check, panic containment, argument checks,
//! typed access to the variable table, FMU states, the life cycle, stepping and the
//! continuous state. Each front end (`fmi2`, `fmi3`) wraps these bodies in its C
//! signatures, its tables of allowed states and its status type.
//!
//! Rejected calls change nothing (values and state stay as they were), so nothing is
//! lost; a failed computation moves the instance to the Error state.

use crate::instance::{c_string, fresh_model, Instance, Interface, State, Version};
use crate::snapshot::{self, Snapshot};
use crate::state_vector;
use crate::variables::{Causality, Kind, Variability, Variable, LOG_CALLS, LOG_ERROR, LOG_WARNING};
use crate::{Continuous, Experiment, Model, ModelError, Stepped};
use fmi2::Fmi2Status;
use std::ffi::CStr;
use std::os::raw::{c_char, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::ptr;

/// Two times are "the same communication point" within this: masters such as fmpy
/// accumulate t += h, which drifts by a few ulps per step.
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// # Safety
/// `c` is NULL or a pointer the instantiate function of this model returned and not yet freed.
pub(crate) unsafe fn instance<'a, M: Model>(c: *mut c_void, version: Version) -> Option<&'a mut Instance<M>> {
    let inst = (c as *mut Instance<M>).as_mut()?;
    (inst.magic == version.magic()).then_some(inst)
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

/// Runs `body` on the instance behind `c` if the call is allowed in its state
/// (`mask` over [`State`]), with panics caught: a panic makes the instance Fatal.
///
/// # Safety
/// As for [`instance`].
pub(crate) unsafe fn with_instance<M: Model>(
    c: *mut c_void,
    version: Version,
    function: &str,
    mask: u32,
    state_name: fn(State) -> &'static str,
    body: impl FnOnce(&mut Instance<M>) -> Result<Fmi2Status, ModelError>,
) -> Fmi2Status {
    let Some(inst) = instance::<M>(c, version) else {
        return Fmi2Status::Error;
    };
    if inst.state.bit() & mask == 0 {
        illegal_call(inst, function, state_name);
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

#[cold]
#[inline(never)]
fn illegal_call<M: Model>(inst: &Instance<M>, function: &str, state_name: fn(State) -> &'static str) {
    inst.logger.error(&format!("{function}: illegal call sequence: not allowed in {}", state_name(inst.state)));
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

pub(crate) unsafe fn c_str<'a>(p: *const c_char, argument: &str) -> Result<&'a str, ModelError> {
    if p.is_null() {
        return err(format!("{argument} is NULL"));
    }
    CStr::from_ptr(p).to_str().map_err(|_| ModelError::error(format!("{argument} is not valid UTF-8")))
}

/// The instance name a host passed; "" for NULL.
pub(crate) unsafe fn instance_name(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        CStr::from_ptr(p).to_string_lossy().into_owned()
    }
}

/// Checks the GUID (FMI 2.0) or instantiation token (FMI 3.0) a host passed against
/// this build's, the one written into its modelDescription.xml.
pub(crate) unsafe fn check_token<M: Model>(given: *const c_char, function: &str, what: &str) -> Result<String, String> {
    let token = crate::fmi2::xml::guid::<M>();
    let given = if given.is_null() { None } else { CStr::from_ptr(given).to_str().ok() };
    if given == Some(token.as_str()) {
        return Ok(token);
    }
    Err(format!(
        "{function}: {what} {} does not match this FMU's {token}; the modelDescription.xml belongs to another build",
        given.unwrap_or("(NULL or not UTF-8)")
    ))
}

// ---------------------------------------------------------------------------------
// Life cycle
// ---------------------------------------------------------------------------------

/// Frees the instance and every FMU state it still owns.
///
/// # Safety
/// As for [`instance`].
pub(crate) unsafe fn free_instance<M: Model>(c: *mut c_void, version: Version) {
    let Some(inst) = instance::<M>(c, version) else { return };
    let _ = catch_unwind(AssertUnwindSafe(|| {
        for address in inst.live_states.drain() {
            drop(Box::from_raw(address as *mut Snapshot<M>));
        }
        inst.magic = 0;
        drop(Box::from_raw(inst as *mut Instance<M>));
    }));
}

/// The experiment as the host states it, checked.
pub(crate) fn experiment(
    tolerance: Option<f64>,
    start_time: f64,
    stop_time: Option<f64>,
) -> Result<Experiment, ModelError> {
    if !start_time.is_finite() {
        return err(format!("startTime = {start_time} is not finite"));
    }
    if let Some(tolerance) = tolerance {
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return err(format!("tolerance = {tolerance} must be positive and finite"));
        }
    }
    if let Some(stop_time) = stop_time {
        if !(stop_time.is_finite() && stop_time >= start_time) {
            return err(format!("stopTime = {stop_time} must be finite and not before startTime = {start_time}"));
        }
    }
    Ok(Experiment { start_time, stop_time, tolerance })
}

pub(crate) fn enter_initialization_mode<M: Model>(inst: &mut Instance<M>) -> Result<Fmi2Status, ModelError> {
    inst.time = inst.experiment.start_time;
    inst.state = State::InitializationMode;
    Ok(Fmi2Status::Ok)
}

/// Leaves Initialization Mode for the interface's first state: Step Mode (Step
/// Complete) for Co-Simulation, Event Mode for Model Exchange.
pub(crate) fn exit_initialization_mode<M: Model>(inst: &mut Instance<M>) -> Result<Fmi2Status, ModelError> {
    // The model validates before it changes anything, so a rejected parameter set
    // leaves the instance in Initialization Mode to be corrected.
    inst.model.exit_initialization(&inst.experiment, &inst.logger)?;
    inst.state = match inst.interface {
        Interface::CoSimulation => State::StepComplete,
        Interface::ModelExchange => State::EventMode,
    };
    Ok(Fmi2Status::Ok)
}

pub(crate) fn terminate<M: Model>(inst: &mut Instance<M>) -> Result<Fmi2Status, ModelError> {
    match inst.model.terminate(&inst.logger) {
        Ok(()) => {
            inst.state = State::Terminated;
            Ok(Fmi2Status::Ok)
        }
        Err(e) => {
            inst.state = State::Error;
            Err(e)
        }
    }
}

pub(crate) fn reset<M: Model>(inst: &mut Instance<M>) -> Result<Fmi2Status, ModelError> {
    let previous = std::mem::replace(&mut inst.model, fresh_model::<M>());
    inst.model.carry_over_reset(previous);
    inst.state = State::Instantiated;
    inst.experiment = Experiment { start_time: 0.0, stop_time: None, tolerance: None };
    inst.time = 0.0;
    inst.returned_strings.clear();
    inst.logger.reset_categories(inst.logging_on_at_instantiation);
    Ok(Fmi2Status::Ok)
}

/// # Safety
/// `categories` holds `n` C strings when n > 0.
pub(crate) unsafe fn set_debug_logging<M: Model>(
    inst: &mut Instance<M>,
    on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Result<Fmi2Status, ModelError> {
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
}

// ---------------------------------------------------------------------------------
// Getting and setting values
// ---------------------------------------------------------------------------------

/// A value type of the FMI API and its Rust counterpart in the variable table.
pub trait ScalarType: Sized {
    /// The table's type (as [`Variable::type_name`] spells it) this API type reads.
    const NAME: &'static str;
    type C: Copy;
    fn read<M>(kind: &Kind<M>, model: &M) -> Option<Self>;
    /// Converts the C value and checks it against the variable's declared range.
    ///
    /// # Safety
    /// A C string value is NULL or points to a NUL-terminated string.
    unsafe fn accept<M>(kind: &Kind<M>, value: Self::C) -> Result<Self, String>;
    fn write<M>(kind: &Kind<M>, model: &mut M, value: Self);
}

impl ScalarType for f64 {
    const NAME: &'static str = "Real";
    type C = f64;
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
// every set call, stay inlined and small.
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
    type C = i32;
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

/// A Boolean as one version's C type carries it: fmi2Boolean is an `int`, fmi3Boolean
/// a `bool` (taken as a byte, see the fmi3 crate); either must be 0 or 1.
pub struct Boolean<C>(pub bool, std::marker::PhantomData<C>);

impl<C> Boolean<C> {
    pub fn new(b: bool) -> Self {
        Boolean(b, std::marker::PhantomData)
    }
}

impl<C: Copy + Into<i64> + TryFrom<u8> + std::fmt::Display> ScalarType for Boolean<C> {
    const NAME: &'static str = "Boolean";
    type C = C;
    fn read<M>(kind: &Kind<M>, model: &M) -> Option<Self> {
        match kind {
            Kind::Boolean { get, .. } => Some(Boolean::new(get(model))),
            _ => None,
        }
    }
    unsafe fn accept<M>(_kind: &Kind<M>, value: C) -> Result<Self, String> {
        match value.into() {
            0 => Ok(Boolean::new(false)),
            1 => Ok(Boolean::new(true)),
            _ => Err(format!("{value} is neither true (1) nor false (0)")),
        }
    }
    fn write<M>(kind: &Kind<M>, model: &mut M, value: Self) {
        if let Kind::Boolean { set: Some(set), .. } = kind {
            set(model, value.0)
        }
    }
}

impl<C: TryFrom<u8>> Boolean<C> {
    /// The C value of this Boolean.
    pub fn to_c(&self) -> C {
        C::try_from(self.0 as u8).unwrap_or_else(|_| unreachable!("0 and 1 fit every C Boolean"))
    }
}

impl ScalarType for String {
    const NAME: &'static str = "String";
    type C = *const c_char;
    fn read<M>(kind: &Kind<M>, model: &M) -> Option<String> {
        match kind {
            Kind::String { get, .. } => Some(get(model).to_string()),
            _ => None,
        }
    }
    unsafe fn accept<M>(_kind: &Kind<M>, value: *const c_char) -> Result<String, String> {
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

/// A type's name as the instance's version spells it in modelDescription.xml.
pub(crate) fn type_name(name: &'static str, version: Version) -> &'static str {
    match (version, name) {
        (Version::Fmi3, "Real") => "Float64",
        (Version::Fmi3, "Integer") => "Int32",
        _ => name,
    }
}

#[inline]
pub(crate) fn lookup<M: Model, T: ScalarType>(vr: u32, version: Version) -> Result<&'static Variable<M>, ModelError> {
    match M::variables().get(vr as usize) {
        Some(v) if v.type_name() == T::NAME => Ok(v),
        found => Err(bad_reference::<M>(vr, found, type_name(T::NAME, version), version)),
    }
}

#[cold]
#[inline(never)]
pub(crate) fn bad_reference<M: Model>(
    vr: u32,
    found: Option<&Variable<M>>,
    wanted: &str,
    version: Version,
) -> ModelError {
    ModelError::error(match found {
        None => format!("unknown value reference {vr}"),
        Some(v) => {
            format!("value reference {vr} is '{}' of type {}, not {wanted}", v.name, type_name(v.type_name(), version))
        }
    })
}

/// The standard's rules (FMI 2.0 §3.2.3 and §4.2.4, FMI 3.0 §2.3) for which variables
/// may be set now. In Continuous-Time Mode only continuous inputs change (a tunable
/// parameter or a discrete input waits for Event Mode, where the solver expects
/// discontinuities).
#[inline]
fn check_settable<M>(v: &Variable<M>, state: State, version: Version) -> Result<(), String> {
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
        Err(not_settable(v, state, version))
    }
}

#[cold]
#[inline(never)]
fn not_settable<M>(v: &Variable<M>, state: State, version: Version) -> String {
    if !v.is_settable() {
        return format!("'{}' has causality {} and cannot be set", v.name, v.causality.xml());
    }
    if state == State::ContinuousTimeMode {
        return format!(
            "'{}' is a {} {}; in Continuous-Time Mode only continuous inputs are set (call {} first)",
            v.name,
            v.variability.xml(),
            v.causality.xml(),
            version.function("fmi2EnterEventMode", "fmi3EnterEventMode"),
        );
    }
    format!(
        "'{}' is a {} {}; it can only be set before {}",
        v.name,
        v.variability.xml(),
        v.causality.xml(),
        version.function("fmi2ExitInitializationMode", "fmi3ExitInitializationMode"),
    )
}

/// Reads the variables `vrs` into `out` (as long as `vrs`) through `convert`.
pub(crate) fn get_values<M: Model, T: ScalarType, C>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    out: &mut [C],
    convert: fn(T, &mut Instance<M>) -> C,
) -> Result<Fmi2Status, ModelError> {
    if inst.state == State::InitializationMode {
        inst.model.update_initial_unknowns(&inst.logger)?;
    }
    for (slot, &r) in out.iter_mut().zip(vrs) {
        let v = lookup::<M, T>(r, inst.version)?;
        let x = T::read(&v.kind, &inst.model).expect("type checked");
        *slot = convert(x, inst);
    }
    Ok(Fmi2Status::Ok)
}

/// Sets the variables `vrs` to `values` (as long as `vrs`): all of them, or, if one
/// is refused, none.
pub(crate) fn set_values<M: Model, T: ScalarType>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    values: &[T::C],
) -> Result<Fmi2Status, ModelError> {
    let accept = |r: u32, x: T::C| -> Result<(&'static Variable<M>, T), ModelError> {
        let v = lookup::<M, T>(r, inst.version)?;
        check_settable(v, inst.state, inst.version).map_err(ModelError::error)?;
        // SAFETY: the host passes strings per the standard, as the front end's caller vouches.
        let x = unsafe { T::accept(&v.kind, x) }.map_err(|why| ModelError::error(format!("'{}' = {why}", v.name)))?;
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
}

/// Returned strings live in the instance until the next get-string call.
pub(crate) fn string_out<M: Model>(x: String, inst: &mut Instance<M>) -> *const c_char {
    let s = c_string(&x);
    let p = s.as_ptr();
    inst.returned_strings.push(s);
    p
}

// ---------------------------------------------------------------------------------
// Co-Simulation stepping
// ---------------------------------------------------------------------------------

/// One communication step from `t` by `h`; a failed step leaves the instance in
/// Step Failed (FMI 3.0: Step Discarded) for a discard, else in Error.
pub(crate) fn do_step<M: Stepped>(inst: &mut Instance<M>, t: f64, h: f64) -> Result<Fmi2Status, ModelError> {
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
}

// ---------------------------------------------------------------------------------
// FMU states
// ---------------------------------------------------------------------------------

fn snapshot_of<M: Model>(inst: &Instance<M>) -> Snapshot<M> {
    Snapshot { state: inst.state, time: inst.time, experiment: inst.experiment, model: inst.model.clone() }
}

fn owned_state<'a, M: Model>(inst: &Instance<M>, s: *mut c_void) -> Result<&'a mut Snapshot<M>, ModelError> {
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
    slot: *mut *mut c_void,
    snapshot: Snapshot<M>,
) -> Result<(), ModelError> {
    non_null(slot, "FMU state function", "FMUstate")?;
    // SAFETY: checked non-NULL; the host passes a pointer to a writable FMU state.
    let current = unsafe { *slot };
    if current.is_null() {
        let address = Box::into_raw(Box::new(snapshot)) as *mut c_void;
        inst.live_states.insert(address as usize);
        // SAFETY: checked non-NULL above; the host passes a pointer to a writable FMU state.
        unsafe { *slot = address };
    } else {
        *owned_state(inst, current)? = snapshot;
    }
    Ok(())
}

pub(crate) fn get_fmu_state<M: Model>(
    inst: &mut Instance<M>,
    slot: *mut *mut c_void,
) -> Result<Fmi2Status, ModelError> {
    let snapshot = snapshot_of(inst);
    store_state(inst, slot, snapshot)?;
    Ok(Fmi2Status::Ok)
}

pub(crate) fn set_fmu_state<M: Model>(inst: &mut Instance<M>, state: *mut c_void) -> Result<Fmi2Status, ModelError> {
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
}

/// # Safety
/// `state` is NULL or points to an FMU state pointer.
pub(crate) unsafe fn free_fmu_state<M: Model>(
    inst: &mut Instance<M>,
    state: *mut *mut c_void,
) -> Result<Fmi2Status, ModelError> {
    non_null(state, "free FMU state", "FMUstate")?;
    let s = *state;
    if s.is_null() {
        return Ok(Fmi2Status::Ok);
    }
    owned_state(inst, s)?;
    inst.live_states.remove(&(s as usize));
    drop(Box::from_raw(s as *mut Snapshot<M>));
    *state = ptr::null_mut();
    Ok(Fmi2Status::Ok)
}

/// # Safety
/// `size` is NULL or points to a writable size_t.
pub(crate) unsafe fn serialized_fmu_state_size<M: Model>(
    inst: &mut Instance<M>,
    state: *mut c_void,
    size: *mut usize,
) -> Result<Fmi2Status, ModelError> {
    non_null(size, "serialized FMU state size", "size")?;
    let bytes = snapshot::serialize(owned_state(inst, state)?, &inst.guid);
    *size = bytes.len();
    Ok(Fmi2Status::Ok)
}

/// # Safety
/// `bytes` holds `size` writable bytes.
pub(crate) unsafe fn serialize_fmu_state<M: Model>(
    inst: &mut Instance<M>,
    state: *mut c_void,
    bytes: *mut u8,
    size: usize,
) -> Result<Fmi2Status, ModelError> {
    let serialized = snapshot::serialize(owned_state(inst, state)?, &inst.guid);
    if size != serialized.len() {
        return err(format!(
            "size = {size}, but this state serializes to {} bytes (ask {})",
            serialized.len(),
            inst.version.function("fmi2SerializedFMUstateSize", "fmi3SerializedFMUStateSize"),
        ));
    }
    let out = c_slice_mut(bytes, size, "serializedState[]")?;
    out.copy_from_slice(&serialized);
    Ok(Fmi2Status::Ok)
}

/// # Safety
/// `bytes` holds `size` readable bytes; `state` points to an FMU state pointer.
pub(crate) unsafe fn deserialize_fmu_state<M: Model>(
    inst: &mut Instance<M>,
    bytes: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Result<Fmi2Status, ModelError> {
    let input = c_slice(bytes, size, "serializedState[]")?;
    let snapshot = snapshot::deserialize::<M>(input, &inst.guid).map_err(ModelError::error)?;
    store_state(inst, state, snapshot)?;
    Ok(Fmi2Status::Ok)
}

// ---------------------------------------------------------------------------------
// The continuous state (Model Exchange)
// ---------------------------------------------------------------------------------

/// Every array of the continuous state a master passes must have its length.
pub(crate) fn check_state_length<M: Model>(n: usize, argument: &str) -> Result<(), ModelError> {
    let expected = state_vector::count::<M>();
    if n == expected {
        return Ok(());
    }
    err(format!("{argument} = {n}, but {} has {expected} continuous states", M::INFO.model_identifier))
}

pub(crate) fn set_time<M: Model>(inst: &mut Instance<M>, time: f64) -> Result<Fmi2Status, ModelError> {
    if !time.is_finite() {
        return err(format!("time = {time} is not finite"));
    }
    inst.time = time;
    Ok(Fmi2Status::Ok)
}

pub(crate) unsafe fn set_continuous_states<M: Continuous>(
    inst: &mut Instance<M>,
    x: *const f64,
    nx: usize,
) -> Result<Fmi2Status, ModelError> {
    check_state_length::<M>(nx, "nx")?;
    let x = c_slice(x, nx, "x[]")?;
    if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        let name = state_vector::states::<M>().nth(i).map_or("?", |s| s.name);
        return err(format!("x[{i}] ({name}) = {v} is not finite; the state is unchanged"));
    }
    inst.model.set_states(x);
    Ok(Fmi2Status::Ok)
}

pub(crate) unsafe fn get_continuous_states<M: Continuous>(
    inst: &mut Instance<M>,
    x: *mut f64,
    nx: usize,
) -> Result<Fmi2Status, ModelError> {
    check_state_length::<M>(nx, "nx")?;
    let x = c_slice_mut(x, nx, "x[]")?;
    if inst.state == State::InitializationMode {
        inst.model.update_initial_unknowns(&inst.logger)?;
    }
    inst.model.states(x);
    Ok(Fmi2Status::Ok)
}

pub(crate) unsafe fn get_derivatives<M: Continuous>(
    inst: &mut Instance<M>,
    dx: *mut f64,
    nx: usize,
) -> Result<Fmi2Status, ModelError> {
    check_state_length::<M>(nx, "nx")?;
    let dx = c_slice_mut(dx, nx, "derivatives[]")?;
    if inst.state == State::InitializationMode {
        inst.model.update_initial_unknowns(&inst.logger)?;
    }
    inst.model.derivatives(inst.time, dx)?;
    if let Some((i, v)) = dx.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        // The solver may retry with a shorter step from a state it trusts.
        return Err(ModelError::discard(format!("the derivative {i} is {v} at t = {}", inst.time)));
    }
    Ok(Fmi2Status::Ok)
}

pub(crate) fn get_event_indicators<M: Model>(ni: usize) -> Result<Fmi2Status, ModelError> {
    if ni != 0 {
        return err(format!("ni = {ni}, but {} has no event indicators", M::INFO.model_identifier));
    }
    Ok(Fmi2Status::Ok)
}

pub(crate) unsafe fn get_nominals<M: Model>(x_nominal: *mut f64, nx: usize) -> Result<Fmi2Status, ModelError> {
    check_state_length::<M>(nx, "nx")?;
    let out = c_slice_mut(x_nominal, nx, "x_nominal[]")?;
    for (slot, state) in out.iter_mut().zip(state_vector::states::<M>()) {
        *slot = match state.kind {
            Kind::Real { nominal, .. } => nominal.unwrap_or(1.0),
            _ => 1.0,
        };
    }
    Ok(Fmi2Status::Ok)
}
