//! Manipulators change inputs (or parameters) before the values at a communication
//! point are set: a [`Manipulator`] declares its targets once per trial and, at each
//! point, writes the values it changes into its [`Changes`]; the algorithm merges
//! them into its batched calls. [`ExternalInputs`] (constants, signals, tables, CSV,
//! script functions) is one; a timed change of a parameter would be another, written
//! only at its time.

use super::signal::Signal;
use super::unit::VarRef;
use fmi_import::{Error, Result};

pub trait Manipulator {
    /// The variables it may change; fixed for a trial.
    fn targets(&self) -> &[VarRef];
    /// At communication point t, before the inputs there are set: writes the values
    /// of the targets it changes (the others keep theirs).
    fn apply(&mut self, t: f64, changes: &mut Changes) -> Result<()>;
    /// The first time after `after` where its values jump, for masters that put a
    /// communication point there.
    fn next_event(&self, _after: f64) -> Option<f64> {
        None
    }
}

/// The values a manipulator writes at one communication point, by target.
#[derive(Debug, Default)]
pub struct Changes {
    values: Vec<f64>,
    written: Vec<bool>,
}

impl Changes {
    pub fn new(targets: usize) -> Changes {
        Changes { values: vec![0.0; targets], written: vec![false; targets] }
    }

    pub fn set(&mut self, target: usize, value: f64) {
        self.values[target] = value;
        self.written[target] = true;
    }

    /// The value written for `target` at this point, if any.
    pub fn get(&self, target: usize) -> Option<f64> {
        self.written[target].then(|| self.values[target])
    }

    /// Before the next point: nothing written yet.
    pub fn clear(&mut self) {
        self.written.iter_mut().for_each(|w| *w = false);
    }
}

/// The script's external inputs: each target gets its signal's value at every point.
#[derive(Default)]
pub struct ExternalInputs {
    targets: Vec<VarRef>,
    signals: Vec<Signal>,
}

impl ExternalInputs {
    pub fn add(&mut self, to: VarRef, signal: Signal) {
        self.targets.push(to);
        self.signals.push(signal);
    }
}

impl Manipulator for ExternalInputs {
    fn targets(&self) -> &[VarRef] {
        &self.targets
    }

    fn apply(&mut self, t: f64, changes: &mut Changes) -> Result<()> {
        for (k, (to, signal)) in self.targets.iter().zip(&mut self.signals).enumerate() {
            let value = signal.at(t).map_err(|e| Error::new(format!("input {} at t = {t}: {e}", to.name)))?;
            if !value.is_finite() {
                return Err(Error::new(format!("input {} at t = {t} is {value}", to.name)));
            }
            changes.set(k, value);
        }
        Ok(())
    }

    fn next_event(&self, after: f64) -> Option<f64> {
        self.signals.iter().filter_map(|s| s.next_event(after)).reduce(f64::min)
    }
}
