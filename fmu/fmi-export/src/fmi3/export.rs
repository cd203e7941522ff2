//! [`export_fmi3!`]: binds the generic bodies of [`crate::fmi3`] to the 75 C symbols
//! of FMI 3.0 (`fmi3Functions.h`) for one model type. Every binary exports all of
//! them, as the standard requires; those of capabilities the FMU does not offer log
//! why and return fmi3Error.

/// `export_fmi3!(M)` exports a Co-Simulation FMU; `export_fmi3!(M, ModelExchange)` one
/// that is also Model Exchange. Either checks at compile time that
/// `M::INFO.model_exchange` says the same.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        const _: () = assert!(
            !<$model as $crate::Model>::INFO.model_exchange,
            "INFO.model_exchange is true: export with export_fmi3!(M, ModelExchange)"
        );
        $crate::export_fmi3!(@common $model);
        $crate::export_fmi3!(@model_exchange $model, refused);
    };
    ($model:ty, ModelExchange) => {
        const _: () = assert!(
            <$model as $crate::Model>::INFO.model_exchange,
            "INFO.model_exchange is false, but the model is exported as Model Exchange"
        );
        $crate::export_fmi3!(@common $model);
        $crate::export_fmi3!(@model_exchange $model, offered);
    };
    (@model_exchange $model:ty, $me:ident) => {
        const _: () = {
            use $crate::fmi3::model_exchange::$me as me;
            use $crate::fmi3::types::*;
            type M = $model;

            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status {
                me::enter_event_mode::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: Fmi3Instance,
                discrete_states_need_update: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
                nominals_changed: *mut Fmi3Boolean,
                values_changed: *mut Fmi3Boolean,
                next_event_time_defined: *mut Fmi3Boolean,
                next_event_time: *mut Fmi3Float64,
            ) -> Fmi3Status {
                me::update_discrete_states::<M>(
                    c,
                    discrete_states_need_update,
                    terminate_simulation,
                    nominals_changed,
                    values_changed,
                    next_event_time_defined,
                    next_event_time,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status {
                me::enter_continuous_time_mode::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: Fmi3Instance,
                no_set_fmu_state_prior: Fmi3Boolean,
                enter_event_mode: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
            ) -> Fmi3Status {
                me::completed_integrator_step::<M>(c, no_set_fmu_state_prior, enter_event_mode, terminate_simulation)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, time: Fmi3Float64) -> Fmi3Status {
                me::set_time::<M>(c, time)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                c: Fmi3Instance,
                x: *const Fmi3Float64,
                nx: usize,
            ) -> Fmi3Status {
                me::set_continuous_states::<M>(c, x, nx)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                c: Fmi3Instance,
                dx: *mut Fmi3Float64,
                nx: usize,
            ) -> Fmi3Status {
                me::get_continuous_state_derivatives::<M>(c, dx, nx)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetEventIndicators(c: Fmi3Instance, z: *mut Fmi3Float64, ni: usize) -> Fmi3Status {
                me::get_event_indicators::<M>(c, z, ni)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetContinuousStates(c: Fmi3Instance, x: *mut Fmi3Float64, nx: usize) -> Fmi3Status {
                me::get_continuous_states::<M>(c, x, nx)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                c: Fmi3Instance,
                nominals: *mut Fmi3Float64,
                nx: usize,
            ) -> Fmi3Status {
                me::get_nominals_of_continuous_states::<M>(c, nominals, nx)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(c: Fmi3Instance, n: *mut usize) -> Fmi3Status {
                me::get_number_of_event_indicators::<M>(c, n)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(c: Fmi3Instance, n: *mut usize) -> Fmi3Status {
                me::get_number_of_continuous_states::<M>(c, n)
            }
        };
    };
    (@common $model:ty) => {
        const _: () = {
            use std::os::raw::c_char;
            use $crate::fmi3 as api;
            use $crate::fmi3::masks;
            use $crate::fmi3::types::*;
            type M = $model;

            #[no_mangle]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                api::version()
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: Fmi3Instance,
                logging_on: Fmi3Boolean,
                n: usize,
                categories: *const Fmi3String,
            ) -> Fmi3Status {
                api::set_debug_logging::<M>(c, logging_on, n, categories)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instance_name: Fmi3String,
                instantiation_token: Fmi3String,
                resource_path: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                environment: Fmi3InstanceEnvironment,
                log_message: Option<Fmi3LogMessageCallback>,
            ) -> Fmi3Instance {
                api::instantiate_model_exchange::<M>(
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    environment,
                    log_message,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instance_name: Fmi3String,
                instantiation_token: Fmi3String,
                resource_path: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                event_mode_used: Fmi3Boolean,
                early_return_allowed: Fmi3Boolean,
                required_intermediate_variables: *const Fmi3ValueReference,
                n_required_intermediate_variables: usize,
                environment: Fmi3InstanceEnvironment,
                log_message: Option<Fmi3LogMessageCallback>,
                intermediate_update: Option<Fmi3IntermediateUpdateCallback>,
            ) -> Fmi3Instance {
                api::instantiate_co_simulation::<M>(
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    event_mode_used,
                    early_return_allowed,
                    required_intermediate_variables,
                    n_required_intermediate_variables,
                    environment,
                    log_message,
                    intermediate_update,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instance_name: Fmi3String,
                instantiation_token: Fmi3String,
                resource_path: Fmi3String,
                visible: Fmi3Boolean,
                logging_on: Fmi3Boolean,
                environment: Fmi3InstanceEnvironment,
                log_message: Option<Fmi3LogMessageCallback>,
                clock_update: Option<Fmi3ClockUpdateCallback>,
                lock_preemption: Option<Fmi3LockPreemptionCallback>,
                unlock_preemption: Option<Fmi3UnlockPreemptionCallback>,
            ) -> Fmi3Instance {
                api::instantiate_scheduled_execution::<M>(
                    instance_name,
                    instantiation_token,
                    resource_path,
                    visible,
                    logging_on,
                    environment,
                    log_message,
                    clock_update,
                    lock_preemption,
                    unlock_preemption,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeInstance(c: Fmi3Instance) {
                api::free_instance::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: Fmi3Instance,
                tolerance_defined: Fmi3Boolean,
                tolerance: Fmi3Float64,
                start_time: Fmi3Float64,
                stop_time_defined: Fmi3Boolean,
                stop_time: Fmi3Float64,
            ) -> Fmi3Status {
                api::enter_initialization_mode::<M>(c, tolerance_defined, tolerance, start_time, stop_time_defined, stop_time)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3Status {
                api::exit_initialization_mode::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Terminate(c: Fmi3Instance) -> Fmi3Status {
                api::terminate::<M>(c)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3Reset(c: Fmi3Instance) -> Fmi3Status {
                api::reset::<M>(c)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFloat64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut Fmi3Float64,
                n_values: usize,
            ) -> Fmi3Status {
                api::get_float64::<M>(c, vr, nvr, values, n_values)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut Fmi3Int32,
                n_values: usize,
            ) -> Fmi3Status {
                api::get_values::<M, i32>(c, "fmi3GetInt32", vr, nvr, values, n_values, |x, _| x)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBoolean(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut Fmi3Boolean,
                n_values: usize,
            ) -> Fmi3Status {
                api::get_values::<M, api::Fmi3BooleanValue>(
                    c,
                    "fmi3GetBoolean",
                    vr,
                    nvr,
                    values,
                    n_values,
                    api::boolean_out::<M>,
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetString(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *mut Fmi3String,
                n_values: usize,
            ) -> Fmi3Status {
                api::get_string::<M>(c, vr, nvr, values, n_values)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFloat64(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const Fmi3Float64,
                n_values: usize,
            ) -> Fmi3Status {
                api::set_values::<M, f64>(c, "fmi3SetFloat64", vr, nvr, values, n_values)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetInt32(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const Fmi3Int32,
                n_values: usize,
            ) -> Fmi3Status {
                api::set_values::<M, i32>(c, "fmi3SetInt32", vr, nvr, values, n_values)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBoolean(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const Fmi3Boolean,
                n_values: usize,
            ) -> Fmi3Status {
                api::set_values::<M, api::Fmi3BooleanValue>(c, "fmi3SetBoolean", vr, nvr, values, n_values)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetString(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                values: *const Fmi3String,
                n_values: usize,
            ) -> Fmi3Status {
                api::set_values::<M, String>(c, "fmi3SetString", vr, nvr, values, n_values)
            }
            $crate::__fmi3_absent_type!(M;
                fmi3GetFloat32, fmi3SetFloat32, Fmi3Float32, "Float32";
                fmi3GetInt8, fmi3SetInt8, Fmi3Int8, "Int8";
                fmi3GetUInt8, fmi3SetUInt8, Fmi3UInt8, "UInt8";
                fmi3GetInt16, fmi3SetInt16, Fmi3Int16, "Int16";
                fmi3GetUInt16, fmi3SetUInt16, Fmi3UInt16, "UInt16";
                fmi3GetUInt32, fmi3SetUInt32, Fmi3UInt32, "UInt32";
                fmi3GetInt64, fmi3SetInt64, Fmi3Int64, "Int64";
                fmi3GetUInt64, fmi3SetUInt64, Fmi3UInt64, "UInt64";
            );
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _value_sizes: *mut usize,
                _values: *mut Fmi3Binary,
                _n_values: usize,
            ) -> Fmi3Status {
                api::absent_type::<M>(c, "fmi3GetBinary", masks::GET_VALUE, "Binary", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _value_sizes: *const usize,
                _values: *const Fmi3Binary,
                _n_values: usize,
            ) -> Fmi3Status {
                api::absent_type::<M>(c, "fmi3SetBinary", masks::SET_VALUE, "Binary", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetClock(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _values: *mut Fmi3Clock,
            ) -> Fmi3Status {
                api::absent_type::<M>(c, "fmi3GetClock", masks::ANY, "Clock", vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetClock(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _values: *const Fmi3Clock,
            ) -> Fmi3Status {
                api::absent_type::<M>(c, "fmi3SetClock", masks::ANY, "Clock", vr, nvr)
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: Fmi3Instance,
                _vr: Fmi3ValueReference,
                _n: *mut usize,
            ) -> Fmi3Status {
                api::unsupported::<M>(
                    c,
                    "fmi3GetNumberOfVariableDependencies",
                    masks::ANY,
                    "providesPerElementDependencies is false; ModelStructure holds the dependencies",
                )
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: Fmi3Instance,
                _dependent: Fmi3ValueReference,
                _element_indices_of_dependent: *mut usize,
                _independents: *mut Fmi3ValueReference,
                _element_indices_of_independents: *mut usize,
                _dependency_kinds: *mut Fmi3DependencyKind,
                _n: usize,
            ) -> Fmi3Status {
                api::unsupported::<M>(
                    c,
                    "fmi3GetVariableDependencies",
                    masks::ANY,
                    "providesPerElementDependencies is false; ModelStructure holds the dependencies",
                )
            }

            #[no_mangle]
            pub unsafe extern "C" fn fmi3GetFMUState(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
                api::get_fmu_state::<M>(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SetFMUState(c: Fmi3Instance, state: Fmi3FmuState) -> Fmi3Status {
                api::set_fmu_state::<M>(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: Fmi3Instance, state: *mut Fmi3FmuState) -> Fmi3Status {
                api::free_fmu_state::<M>(c, state)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: Fmi3Instance,
                state: Fmi3FmuState,
                size: *mut usize,
            ) -> Fmi3Status {
                api::serialized_fmu_state_size::<M>(c, state, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: Fmi3Instance,
                state: Fmi3FmuState,
                bytes: *mut Fmi3Byte,
                size: usize,
            ) -> Fmi3Status {
                api::serialize_fmu_state::<M>(c, state, bytes, size)
            }
            #[no_mangle]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: Fmi3Instance,
                bytes: *const Fmi3Byte,
                size: usize,
                state: *mut Fmi3FmuState,
            ) -> Fmi3Status {
                api::deserialize_fmu_state::<M>(c, bytes, size, state)
            }

            $crate::__fmi3_refused!(M;
                fmi3GetDirectionalDerivative(
                    _unknowns: *const Fmi3ValueReference, _n_unknowns: usize,
                    _knowns: *const Fmi3ValueReference, _n_knowns: usize,
                    _seed: *const Fmi3Float64, _n_seed: usize,
                    _sensitivity: *mut Fmi3Float64, _n_sensitivity: usize
                ) => DIRECTIONAL_DERIVATIVE, "providesDirectionalDerivatives is false";
                fmi3GetAdjointDerivative(
                    _unknowns: *const Fmi3ValueReference, _n_unknowns: usize,
                    _knowns: *const Fmi3ValueReference, _n_knowns: usize,
                    _seed: *const Fmi3Float64, _n_seed: usize,
                    _sensitivity: *mut Fmi3Float64, _n_sensitivity: usize
                ) => DIRECTIONAL_DERIVATIVE, "providesAdjointDerivatives is false";
                fmi3EnterConfigurationMode() => ENTER_CONFIGURATION_MODE, "the FMU has no structural parameters";
                fmi3ExitConfigurationMode() => ANY, "the FMU has no structural parameters, so never a Configuration Mode";
                fmi3GetIntervalDecimal(
                    _vr: *const Fmi3ValueReference, _nvr: usize,
                    _intervals: *mut Fmi3Float64, _qualifiers: *mut Fmi3IntervalQualifier
                ) => ANY, "the FMU has no clocks";
                fmi3GetIntervalFraction(
                    _vr: *const Fmi3ValueReference, _nvr: usize,
                    _counters: *mut Fmi3UInt64, _resolutions: *mut Fmi3UInt64,
                    _qualifiers: *mut Fmi3IntervalQualifier
                ) => ANY, "the FMU has no clocks";
                fmi3GetShiftDecimal(_vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *mut Fmi3Float64)
                    => ANY, "the FMU has no clocks";
                fmi3GetShiftFraction(
                    _vr: *const Fmi3ValueReference, _nvr: usize,
                    _counters: *mut Fmi3UInt64, _resolutions: *mut Fmi3UInt64
                ) => ANY, "the FMU has no clocks";
                fmi3SetIntervalDecimal(_vr: *const Fmi3ValueReference, _nvr: usize, _intervals: *const Fmi3Float64)
                    => ANY, "the FMU has no clocks";
                fmi3SetIntervalFraction(
                    _vr: *const Fmi3ValueReference, _nvr: usize,
                    _counters: *const Fmi3UInt64, _resolutions: *const Fmi3UInt64
                ) => ANY, "the FMU has no clocks";
                fmi3SetShiftDecimal(_vr: *const Fmi3ValueReference, _nvr: usize, _shifts: *const Fmi3Float64)
                    => ANY, "the FMU has no clocks";
                fmi3SetShiftFraction(
                    _vr: *const Fmi3ValueReference, _nvr: usize,
                    _counters: *const Fmi3UInt64, _resolutions: *const Fmi3UInt64
                ) => ANY, "the FMU has no clocks";
                fmi3EvaluateDiscreteStates() => ANY, "providesEvaluateDiscreteStates is false";
                fmi3EnterStepMode() => ENTER_STEP_MODE, "hasEventMode is false: Step Mode follows fmi3ExitInitializationMode";
                fmi3GetOutputDerivatives(
                    _vr: *const Fmi3ValueReference, _nvr: usize, _orders: *const Fmi3Int32,
                    _values: *mut Fmi3Float64, _n_values: usize
                ) => GET_OUTPUT_DERIVATIVES, "maxOutputDerivativeOrder is 0";
                fmi3ActivateModelPartition(_clock: Fmi3ValueReference, _activation_time: Fmi3Float64)
                    => ANY, "the FMU does not offer Scheduled Execution";
            );

            #[no_mangle]
            pub unsafe extern "C" fn fmi3DoStep(
                c: Fmi3Instance,
                current_communication_point: Fmi3Float64,
                communication_step_size: Fmi3Float64,
                no_set_fmu_state_prior: Fmi3Boolean,
                event_handling_needed: *mut Fmi3Boolean,
                terminate_simulation: *mut Fmi3Boolean,
                early_return: *mut Fmi3Boolean,
                last_successful_time: *mut Fmi3Float64,
            ) -> Fmi3Status {
                api::do_step::<M>(
                    c,
                    current_communication_point,
                    communication_step_size,
                    no_set_fmu_state_prior,
                    event_handling_needed,
                    terminate_simulation,
                    early_return,
                    last_successful_time,
                )
            }
        };
    };
}

/// The get and set functions of the types the table has no variable of.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_absent_type {
    ($model:ty; $($get:ident, $set:ident, $c:ty, $name:literal;)+) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $get(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _values: *mut $c,
                _n_values: usize,
            ) -> Fmi3Status {
                $crate::fmi3::absent_type::<$model>(c, stringify!($get), $crate::fmi3::masks::GET_VALUE, $name, vr, nvr)
            }
            #[no_mangle]
            pub unsafe extern "C" fn $set(
                c: Fmi3Instance,
                vr: *const Fmi3ValueReference,
                nvr: usize,
                _values: *const $c,
                _n_values: usize,
            ) -> Fmi3Status {
                $crate::fmi3::absent_type::<$model>(c, stringify!($set), $crate::fmi3::masks::SET_VALUE, $name, vr, nvr)
            }
        )+
    };
}

/// Functions of capabilities the FMU does not offer.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_refused {
    ($model:ty; $($function:ident($($arg:ident: $ty:ty),*) => $mask:ident, $why:literal;)+) => {
        $(
            #[no_mangle]
            pub unsafe extern "C" fn $function(c: Fmi3Instance, $($arg: $ty),*) -> Fmi3Status {
                $crate::fmi3::unsupported::<$model>(c, stringify!($function), $crate::fmi3::masks::$mask, $why)
            }
        )+
    };
}
