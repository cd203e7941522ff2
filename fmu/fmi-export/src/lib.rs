//! A model-agnostic FMI 2.0 export layer, Co-Simulation and Model Exchange.
//!
//! A model implements [`Model`] (its variable table and initialization), [`Stepped`]
//! (one communication step) and, to be offered as Model Exchange too, [`Continuous`]
//! (its state vector and derivatives), then calls [`export_fmi2!`] once; the layer
//! supplies every `fmi2*` function of the interfaces it offers with the standard's
//! calling-sequence state machines, argument checks, logging, FMU state handling and
//! panic containment. It knows nothing about any physics.

mod common;
pub mod fmi2;
pub mod fmi3;
mod instance;
mod snapshot;
pub mod state_vector;
pub mod variables;
mod xml;

pub use ::fmi2::Fmi2Status;
pub use instance::{fresh_model, Logger};
pub use variables::{Causality, Dependencies, Kind, LogCategory, Unit, Variability, Variable};

use serde::{de::DeserializeOwned, Serialize};

/// What a modelDescription.xml says about the model beyond its variables.
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub default_experiment: DefaultExperiment,
    pub units: &'static [Unit],
    pub log_categories: &'static [LogCategory],
    pub can_handle_variable_step: bool,
    /// Whether the FMU offers Model Exchange beside Co-Simulation: the model then
    /// implements [`Continuous`] and is exported with `export_fmi2!(M, ModelExchange)`,
    /// which checks this at compile time.
    pub model_exchange: bool,
}

pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// The experiment as fmi2SetupExperiment gave it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, serde::Deserialize)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
}

/// A failed model computation: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelError {
    pub status: Fmi2Status,
    pub message: String,
}

impl ModelError {
    pub fn error(message: impl Into<String>) -> Self {
        ModelError { status: Fmi2Status::Error, message: message.into() }
    }
    pub fn discard(message: impl Into<String>) -> Self {
        ModelError { status: Fmi2Status::Discard, message: message.into() }
    }
}

/// A model the layer can export. The instance is the model value itself: all of its
/// state lives in it, so instances are independent and FMU states are clones.
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    const INFO: ModelInfo;

    /// The variable table; value reference = position in it.
    fn variables() -> &'static [Variable<Self>];

    /// A fresh model before start values are applied (the layer then applies every
    /// start value of the table through its setter).
    fn new() -> Self;

    /// fmi2ExitInitializationMode: parameters are final; size storage, validate the
    /// parameter set as a whole and compute initial outputs.
    fn exit_initialization(&mut self, experiment: &Experiment, log: &Logger) -> Result<(), ModelError>;

    /// Before a value is read in Initialization Mode: bring the initial unknowns up to
    /// date with the knowns set so far, since a master reads them there (FMI 2.0
    /// §2.2.8, §3.2.3). Called on every read in that mode, so it should be cheap when
    /// nothing changed; the outputs of most models need nothing.
    fn update_initial_unknowns(&mut self, _log: &Logger) -> Result<(), ModelError> {
        Ok(())
    }

    /// fmi2Terminate.
    fn terminate(&mut self, _log: &Logger) -> Result<(), ModelError> {
        Ok(())
    }

    /// fmi2Reset replaces the model with a fresh one. What the old one held that is no
    /// state (a cache whose use cannot change any result) may be carried over here.
    fn carry_over_reset(&mut self, _previous: Self) {}

    /// Checks a model restored from serialized bytes for internal consistency.
    fn check_restored(&self) -> Result<(), String> {
        Ok(())
    }
}

/// A model driven in communication steps (Co-Simulation).
pub trait Stepped: Model {
    /// Advance from `t` by `h` (h > 0) with the inputs held.
    fn do_step(&mut self, t: f64, h: f64, log: &Logger) -> Result<(), ModelError>;

    /// Whether the model takes a communication step of `h` (> 0) s; a refusal is an
    /// argument error (fmi2Error, nothing changes), not a failed computation.
    fn check_step(&self, _h: f64) -> Result<(), String> {
        Ok(())
    }
}

/// A model whose continuous state a solver integrates (Model Exchange). The state
/// vector is the one the table declares: the variables that the derivatives name
/// (`Kind::Real`'s `derivative`), in the order of those derivatives in the table,
/// which is also the order of ModelStructure/Derivatives. It has no event
/// indicators: whatever is discontinuous in the model changes only with the inputs,
/// which are constant between the solver's updates.
pub trait Continuous: Model {
    /// The continuous state, one value per state variable (`x.len()` is their count);
    /// also before initialization ends, when a master reads the initial state.
    fn states(&self, x: &mut [f64]);

    /// Sets the continuous state (finite values, checked by the layer).
    fn set_states(&mut self, x: &[f64]);

    /// The state's time derivatives at time `t` with the inputs as set.
    fn derivatives(&self, t: f64, dx: &mut [f64]) -> Result<(), ModelError>;
}
