//! The bodies of FMI 3.0's Model Exchange functions (§3), for a model that is
//! [`crate::Continuous`], and their refusals for one that is not. The model has no
//! event indicators, time events or discrete states, as for FMI 2.0.

/// The functions of a model that offers Model Exchange.
pub mod offered {
    use crate::common;
    use crate::fmi3::masks as allowed;
    use crate::fmi3::types::*;
    use crate::fmi3::{put, with_instance};
    use crate::instance::{Interface, State};
    use crate::{Continuous, Model};
    use fmi2::Fmi2Status;

    /// # Safety
    /// `c` is NULL or an instance of this model.
    pub unsafe fn enter_event_mode<M: Continuous>(c: Fmi3Instance) -> Fmi3Status {
        with_instance::<M>(c, "fmi3EnterEventMode", allowed::ENTER_EVENT_MODE, |inst| {
            if inst.interface == Interface::CoSimulation {
                return common::err("hasEventMode is false: a Co-Simulation instance has no Event Mode");
            }
            inst.state = State::EventMode;
            Ok(Fmi2Status::Ok)
        })
    }

    /// # Safety
    /// As above; the out-arguments point to writable values.
    #[allow(clippy::too_many_arguments)]
    pub unsafe fn update_discrete_states<M: Continuous>(
        c: Fmi3Instance,
        discrete_states_need_update: *mut Fmi3Boolean,
        terminate_simulation: *mut Fmi3Boolean,
        nominals_changed: *mut Fmi3Boolean,
        values_changed: *mut Fmi3Boolean,
        next_event_time_defined: *mut Fmi3Boolean,
        next_event_time: *mut Fmi3Float64,
    ) -> Fmi3Status {
        with_instance::<M>(c, "fmi3UpdateDiscreteStates", allowed::UPDATE_DISCRETE_STATES, move |_| {
            let flags = [
                (discrete_states_need_update, "discreteStatesNeedUpdate"),
                (terminate_simulation, "terminateSimulation"),
                (nominals_changed, "nominalsOfContinuousStatesChanged"),
                (values_changed, "valuesOfContinuousStatesChanged"),
                (next_event_time_defined, "nextEventTimeDefined"),
            ];
            for (p, name) in flags {
                common::non_null(p, "fmi3UpdateDiscreteStates", name)?;
            }
            common::non_null(next_event_time, "fmi3UpdateDiscreteStates", "nextEventTime")?;
            // No discrete state, no event to come: the iteration has converged at once.
            for (p, _) in flags {
                put(p, FMI3_FALSE);
            }
            put(next_event_time, 0.0);
            Ok(Fmi2Status::Ok)
        })
    }

    /// # Safety
    /// As above.
    pub unsafe fn enter_continuous_time_mode<M: Continuous>(c: Fmi3Instance) -> Fmi3Status {
        with_instance::<M>(c, "fmi3EnterContinuousTimeMode", allowed::ENTER_CONTINUOUS_TIME_MODE, |inst| {
            inst.state = State::ContinuousTimeMode;
            Ok(Fmi2Status::Ok)
        })
    }

    /// # Safety
    /// As above; the two out-arguments point to writable fmi3Booleans.
    pub unsafe fn completed_integrator_step<M: Continuous>(
        c: Fmi3Instance,
        _no_set_fmu_state_prior: Fmi3Boolean,
        enter_event_mode: *mut Fmi3Boolean,
        terminate_simulation: *mut Fmi3Boolean,
    ) -> Fmi3Status {
        with_instance::<M>(c, "fmi3CompletedIntegratorStep", allowed::COMPLETED_INTEGRATOR_STEP, move |_| {
            common::non_null(enter_event_mode, "fmi3CompletedIntegratorStep", "enterEventMode")?;
            common::non_null(terminate_simulation, "fmi3CompletedIntegratorStep", "terminateSimulation")?;
            put(enter_event_mode, FMI3_FALSE);
            put(terminate_simulation, FMI3_FALSE);
            Ok(Fmi2Status::Ok)
        })
    }

    /// # Safety
    /// As above.
    pub unsafe fn set_time<M: Continuous>(c: Fmi3Instance, time: Fmi3Float64) -> Fmi3Status {
        with_instance::<M>(c, "fmi3SetTime", allowed::SET_TIME, move |inst| common::set_time(inst, time))
    }

    /// # Safety
    /// As above; `x` holds `nx` values.
    pub unsafe fn set_continuous_states<M: Continuous>(
        c: Fmi3Instance,
        x: *const Fmi3Float64,
        nx: usize,
    ) -> Fmi3Status {
        with_instance::<M>(c, "fmi3SetContinuousStates", allowed::SET_CONTINUOUS_STATES, move |inst| {
            common::set_continuous_states(inst, x, nx)
        })
    }

    /// # Safety
    /// As above; `x` has room for `nx` values.
    pub unsafe fn get_continuous_states<M: Continuous>(c: Fmi3Instance, x: *mut Fmi3Float64, nx: usize) -> Fmi3Status {
        with_instance::<M>(c, "fmi3GetContinuousStates", allowed::GET_CONTINUOUS_STATES, move |inst| {
            common::get_continuous_states(inst, x, nx)
        })
    }

    /// # Safety
    /// As above; `dx` has room for `nx` values.
    pub unsafe fn get_continuous_state_derivatives<M: Continuous>(
        c: Fmi3Instance,
        dx: *mut Fmi3Float64,
        nx: usize,
    ) -> Fmi3Status {
        with_instance::<M>(c, "fmi3GetContinuousStateDerivatives", allowed::GET_CONTINUOUS_STATES, move |inst| {
            common::get_derivatives(inst, dx, nx)
        })
    }

    /// # Safety
    /// As above; `z` has room for `ni` values.
    pub unsafe fn get_event_indicators<M: Continuous>(c: Fmi3Instance, _z: *mut Fmi3Float64, ni: usize) -> Fmi3Status {
        with_instance::<M>(c, "fmi3GetEventIndicators", allowed::GET_CONTINUOUS_STATES, move |_| {
            common::get_event_indicators::<M>(ni)
        })
    }

    /// # Safety
    /// As above; `nominals` has room for `nx` values.
    pub unsafe fn get_nominals_of_continuous_states<M: Continuous>(
        c: Fmi3Instance,
        nominals: *mut Fmi3Float64,
        nx: usize,
    ) -> Fmi3Status {
        with_instance::<M>(c, "fmi3GetNominalsOfContinuousStates", allowed::GET_CONTINUOUS_STATES, move |_| {
            common::get_nominals::<M>(nominals, nx)
        })
    }

    /// # Safety
    /// As above; `n` points to a writable size_t.
    pub unsafe fn get_number_of_event_indicators<M: Continuous>(c: Fmi3Instance, n: *mut usize) -> Fmi3Status {
        with_instance::<M>(c, "fmi3GetNumberOfEventIndicators", allowed::ANY, move |_| {
            common::non_null(n, "fmi3GetNumberOfEventIndicators", "nEventIndicators")?;
            put(n, 0);
            Ok(Fmi2Status::Ok)
        })
    }

    /// # Safety
    /// As above; `n` points to a writable size_t.
    pub unsafe fn get_number_of_continuous_states<M: Model>(c: Fmi3Instance, n: *mut usize) -> Fmi3Status {
        with_instance::<M>(c, "fmi3GetNumberOfContinuousStates", allowed::ANY, move |_| {
            common::non_null(n, "fmi3GetNumberOfContinuousStates", "nContinuousStates")?;
            put(n, crate::state_vector::count::<M>());
            Ok(Fmi2Status::Ok)
        })
    }
}

/// The functions of a model that offers Co-Simulation only: each logs that Model
/// Exchange is not offered and returns fmi3Error.
pub mod refused {
    use crate::fmi3::masks as allowed;
    use crate::fmi3::types::*;
    use crate::fmi3::unsupported;
    use crate::Model;

    const WHY: &str = "this FMU offers Co-Simulation only (and no Event Mode)";

    macro_rules! refuse {
        ($($name:ident($($arg:ident: $ty:ty),*) => $function:literal, $mask:ident;)+) => {
            $(
                /// # Safety
                /// `c` is NULL or an instance of this model.
                pub unsafe fn $name<M: Model>(c: Fmi3Instance, $(_: $ty),*) -> Fmi3Status {
                    unsupported::<M>(c, $function, allowed::$mask, WHY)
                }
            )+
        };
    }

    refuse! {
        enter_event_mode() => "fmi3EnterEventMode", ENTER_EVENT_MODE;
        update_discrete_states(a: *mut Fmi3Boolean, b: *mut Fmi3Boolean, c: *mut Fmi3Boolean, d: *mut Fmi3Boolean,
            e: *mut Fmi3Boolean, f: *mut Fmi3Float64) => "fmi3UpdateDiscreteStates", UPDATE_DISCRETE_STATES;
        enter_continuous_time_mode() => "fmi3EnterContinuousTimeMode", ENTER_CONTINUOUS_TIME_MODE;
        completed_integrator_step(no_set: Fmi3Boolean, enter: *mut Fmi3Boolean, terminate: *mut Fmi3Boolean)
            => "fmi3CompletedIntegratorStep", COMPLETED_INTEGRATOR_STEP;
        set_time(time: Fmi3Float64) => "fmi3SetTime", SET_TIME;
        set_continuous_states(x: *const Fmi3Float64, nx: usize) => "fmi3SetContinuousStates", SET_CONTINUOUS_STATES;
        get_continuous_state_derivatives(dx: *mut Fmi3Float64, nx: usize)
            => "fmi3GetContinuousStateDerivatives", GET_CONTINUOUS_STATES;
        get_event_indicators(z: *mut Fmi3Float64, ni: usize) => "fmi3GetEventIndicators", GET_CONTINUOUS_STATES;
        get_continuous_states(x: *mut Fmi3Float64, nx: usize) => "fmi3GetContinuousStates", GET_CONTINUOUS_STATES;
        get_nominals_of_continuous_states(x: *mut Fmi3Float64, nx: usize)
            => "fmi3GetNominalsOfContinuousStates", GET_CONTINUOUS_STATES;
        get_number_of_event_indicators(n: *mut usize) => "fmi3GetNumberOfEventIndicators", ANY;
        get_number_of_continuous_states(n: *mut usize) => "fmi3GetNumberOfContinuousStates", ANY;
    }
}
