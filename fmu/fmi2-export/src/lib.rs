//! A model-agnostic FMI 2.0 Co-Simulation export layer.
//!
//! A model implements [`Model`] (its variable table, initialization and one
//! communication step) and calls [`export_fmi2!`] once; the layer supplies every
//! `fmi2*` function of the common and Co-Simulation interfaces with the standard's
//! calling-sequence state machine, argument checks, logging, FMU state handling and
//! panic containment. It knows nothing about any physics.

pub mod api;
mod export;
mod instance;
mod snapshot;
/// The standard's C types and enumerations, shared with the importer.
pub use fmi2 as types;
pub mod variables;
pub mod xml;

pub use fmi2::Fmi2Status;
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

    /// Advance from `t` by `h` (h > 0) with the inputs held.
    fn do_step(&mut self, t: f64, h: f64, log: &Logger) -> Result<(), ModelError>;

    /// fmi2Terminate.
    fn terminate(&mut self, _log: &Logger) -> Result<(), ModelError> {
        Ok(())
    }

    /// fmi2Reset replaces the model with a fresh one. What the old one held that is no
    /// state (a cache whose use cannot change any result) may be carried over here.
    fn carry_over_reset(&mut self, _previous: Self) {}

    /// Whether the model takes a communication step of `h` (> 0) s; a refusal is an
    /// argument error (fmi2Error, nothing changes), not a failed computation.
    fn check_step(&self, _h: f64) -> Result<(), String> {
        Ok(())
    }

    /// Checks a model restored from serialized bytes for internal consistency.
    fn check_restored(&self) -> Result<(), String> {
        Ok(())
    }
}
