//! The bodies of the Model Exchange functions (FMI 2.0 §3.2), for a model that is
//! [`Continuous`]. [`crate::export_fmi2!`] binds them with `ModelExchange`.
//!
//! The model has no event indicators, no time events and no discrete states: Event
//! Mode has nothing to iterate, and an integrator step never asks for an event. The
//! state vector's length is the table's count of state derivatives, and every array
//! a master passes must have that length.

/// The functions of a model that offers Model Exchange.
pub mod offered {
    use crate::common;
    use crate::fmi2::masks as allowed;
    use crate::fmi2::types::*;
    use crate::fmi2::{non_null, with_instance};
    use crate::instance::State;
    use crate::Continuous;

    fn boolean(b: bool) -> Fmi2Boolean {
        if b {
            FMI2_TRUE
        } else {
            FMI2_FALSE
        }
    }

    /// # Safety
    /// `c` is NULL or an instance of this model.
    pub unsafe fn enter_event_mode<M: Continuous>(c: Fmi2Component) -> Fmi2Status {
        with_instance::<M>(c, "fmi2EnterEventMode", allowed::ENTER_EVENT_MODE, |inst| {
            inst.state = State::EventMode;
            Ok(Fmi2Status::Ok)
        })
    }

    /// # Safety
    /// As above; `info` points to a writable fmi2EventInfo.
    pub unsafe fn new_discrete_states<M: Continuous>(c: Fmi2Component, info: *mut Fmi2EventInfo) -> Fmi2Status {
        with_instance::<M>(c, "fmi2NewDiscreteStates", allowed::NEW_DISCRETE_STATES, move |_| {
            non_null(info, "fmi2NewDiscreteStates", "fmi2eventInfo")?;
            // No discrete state, no event to come: the iteration has converged at once.
            *info = Fmi2EventInfo::default();
            Ok(Fmi2Status::Ok)
        })
    }

    /// # Safety
    /// As above.
    pub unsafe fn enter_continuous_time_mode<M: Continuous>(c: Fmi2Component) -> Fmi2Status {
        with_instance::<M>(c, "fmi2EnterContinuousTimeMode", allowed::ENTER_CONTINUOUS_TIME_MODE, |inst| {
            inst.state = State::ContinuousTimeMode;
            Ok(Fmi2Status::Ok)
        })
    }

    /// # Safety
    /// As above; the two out-arguments point to writable fmi2Booleans.
    pub unsafe fn completed_integrator_step<M: Continuous>(
        c: Fmi2Component,
        _no_set_fmu_state_prior: Fmi2Boolean,
        enter_event_mode: *mut Fmi2Boolean,
        terminate_simulation: *mut Fmi2Boolean,
    ) -> Fmi2Status {
        with_instance::<M>(c, "fmi2CompletedIntegratorStep", allowed::COMPLETED_INTEGRATOR_STEP, move |_| {
            non_null(enter_event_mode, "fmi2CompletedIntegratorStep", "enterEventMode")?;
            non_null(terminate_simulation, "fmi2CompletedIntegratorStep", "terminateSimulation")?;
            *enter_event_mode = boolean(false);
            *terminate_simulation = boolean(false);
            Ok(Fmi2Status::Ok)
        })
    }

    /// # Safety
    /// As above.
    pub unsafe fn set_time<M: Continuous>(c: Fmi2Component, time: Fmi2Real) -> Fmi2Status {
        with_instance::<M>(c, "fmi2SetTime", allowed::SET_TIME, move |inst| common::set_time(inst, time))
    }

    /// # Safety
    /// As above; `x` holds `nx` values.
    pub unsafe fn set_continuous_states<M: Continuous>(c: Fmi2Component, x: *const Fmi2Real, nx: usize) -> Fmi2Status {
        with_instance::<M>(c, "fmi2SetContinuousStates", allowed::SET_CONTINUOUS_STATES, move |inst| {
            common::set_continuous_states(inst, x, nx)
        })
    }

    /// # Safety
    /// As above; `x` has room for `nx` values.
    pub unsafe fn get_continuous_states<M: Continuous>(c: Fmi2Component, x: *mut Fmi2Real, nx: usize) -> Fmi2Status {
        with_instance::<M>(c, "fmi2GetContinuousStates", allowed::GET_CONTINUOUS_STATES, move |inst| {
            common::get_continuous_states(inst, x, nx)
        })
    }

    /// # Safety
    /// As above; `dx` has room for `nx` values.
    pub unsafe fn get_derivatives<M: Continuous>(c: Fmi2Component, dx: *mut Fmi2Real, nx: usize) -> Fmi2Status {
        with_instance::<M>(c, "fmi2GetDerivatives", allowed::GET_DERIVATIVES, move |inst| {
            common::get_derivatives(inst, dx, nx)
        })
    }

    /// # Safety
    /// As above; `z` has room for `ni` values.
    pub unsafe fn get_event_indicators<M: Continuous>(c: Fmi2Component, _z: *mut Fmi2Real, ni: usize) -> Fmi2Status {
        with_instance::<M>(c, "fmi2GetEventIndicators", allowed::GET_EVENT_INDICATORS, move |_| {
            common::get_event_indicators::<M>(ni)
        })
    }

    /// # Safety
    /// As above; `x_nominal` has room for `nx` values.
    pub unsafe fn get_nominals_of_continuous_states<M: Continuous>(
        c: Fmi2Component,
        x_nominal: *mut Fmi2Real,
        nx: usize,
    ) -> Fmi2Status {
        with_instance::<M>(c, "fmi2GetNominalsOfContinuousStates", allowed::GET_NOMINALS, move |_| {
            common::get_nominals::<M>(x_nominal, nx)
        })
    }
}

/// The functions of a model that offers Co-Simulation only: each logs that Model
/// Exchange is not offered and returns fmi2Error (an instance of such a model is
/// never in a Model Exchange state, so most are refused by the state check first).
pub mod refused {
    use crate::fmi2::masks as allowed;
    use crate::fmi2::types::*;
    use crate::fmi2::unsupported;
    use crate::Model;

    const WHY: &str = "this FMU offers Co-Simulation only";

    macro_rules! refuse {
        ($($name:ident($($arg:ident: $ty:ty),*) => $function:literal, $mask:ident;)+) => {
            $(
                /// # Safety
                /// `c` is NULL or an instance of this model.
                pub unsafe fn $name<M: Model>(c: Fmi2Component, $(_: $ty),*) -> Fmi2Status {
                    unsupported::<M>(c, $function, allowed::$mask, WHY)
                }
            )+
        };
    }

    refuse! {
        enter_event_mode() => "fmi2EnterEventMode", ENTER_EVENT_MODE;
        new_discrete_states(info: *mut Fmi2EventInfo) => "fmi2NewDiscreteStates", NEW_DISCRETE_STATES;
        enter_continuous_time_mode() => "fmi2EnterContinuousTimeMode", ENTER_CONTINUOUS_TIME_MODE;
        completed_integrator_step(no_set: Fmi2Boolean, enter: *mut Fmi2Boolean, terminate: *mut Fmi2Boolean)
            => "fmi2CompletedIntegratorStep", COMPLETED_INTEGRATOR_STEP;
        set_time(time: Fmi2Real) => "fmi2SetTime", SET_TIME;
        set_continuous_states(x: *const Fmi2Real, nx: usize) => "fmi2SetContinuousStates", SET_CONTINUOUS_STATES;
        get_derivatives(dx: *mut Fmi2Real, nx: usize) => "fmi2GetDerivatives", GET_DERIVATIVES;
        get_event_indicators(z: *mut Fmi2Real, ni: usize) => "fmi2GetEventIndicators", GET_EVENT_INDICATORS;
        get_continuous_states(x: *mut Fmi2Real, nx: usize) => "fmi2GetContinuousStates", GET_CONTINUOUS_STATES;
        get_nominals_of_continuous_states(x: *mut Fmi2Real, nx: usize)
            => "fmi2GetNominalsOfContinuousStates", GET_NOMINALS;
    }
}
