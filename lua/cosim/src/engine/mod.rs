//! The co-simulation engine, in libcosim's shape without its weight. It knows FMI
//! (through its units), not Lua and not any particular model.
//!
//! - [`System`] (here): the configuration a script builds: units, settings,
//!   connections, external inputs, recorded variables; every request checked;
//! - [`execution`]: the trial lifecycle (instantiate or reset, settings, initialize,
//!   step, terminate) and save/restore of states;
//! - [`algorithm`]: the evaluation order, Gauss–Seidel and Jacobi propagation, the
//!   communication points;
//! - [`observer`]: told of every communication point (the trial recorder, progress);
//! - [`manipulator`]: changes inputs before a point's values are set (external inputs);
//! - [`unit`]: what the engine drives (an FMU instance, or the tests' mock);
//! - [`signal`], [`table`] and [`trial`]: input signals, CSV tables and recorded results;
//! - [`simulate`]: one FMU from start to stop in one call, as fmpy's simulate_fmu.

pub mod algorithm;
pub mod convergence;
pub mod execution;
pub mod manipulator;
pub mod observer;
pub mod signal;
pub mod simulate;
pub mod table;
pub mod trial;
pub mod unit;

#[cfg(test)]
mod mock;
#[cfg(test)]
mod tests;

use algorithm::{Connection, Grid, StepSize};
use fmi_import::description::{Causality, ModelDescription, ScalarVariable, Type, Validation, Value, Variability};
use fmi_import::{Error, Result};
use manipulator::{ExternalInputs, Manipulator};
use observer::{Observer, Recorder};
use signal::Signal;
use std::collections::HashSet;
use std::sync::Arc;
pub use trial::{summarize, Summary, Trial};
use unit::{FmuUnit, Integration, Tolerance, Unit, VarRef};

pub struct System {
    pub grid: Grid,
    /// Parallel (Jacobi) stepping: every input at t is taken from the outputs before
    /// any input at t was set, so feedthrough paths see one step of delay.
    pub jacobi: bool,
    pub units: Vec<Box<dyn Unit>>,
    /// Parameters and start values the script set, re-applied before every trial.
    pub settings: Vec<(VarRef, Value)>,
    pub connections: Vec<Connection>,
    pub inputs: ExternalInputs,
    /// Manipulators beyond the external inputs, applied after them.
    pub manipulators: Vec<Box<dyn Manipulator>>,
    pub recorder: Recorder,
    /// Observers beyond the recorder, told after it.
    pub observers: Vec<Box<dyn Observer>>,
    /// Finished trials, shared with whoever reads them.
    pub trials: Vec<Arc<Trial>>,
    /// What fmi2SetupExperiment passes as tolerance.
    pub tolerance: Tolerance,
    /// Add a communication point where an input table jumps, as fmpy does for FMUs
    /// that can vary their step (off: the jump is seen at the next grid point).
    pub input_events: bool,
    /// Warnings printed so far, each once.
    warned: HashSet<String>,
    running: Option<execution::Running>,
    saved: Vec<execution::Saved>,
}

impl System {
    pub fn new(start: f64, stop: f64, step: StepSize) -> Result<System> {
        let fixed_ok = match step {
            StepSize::Fixed(h) => h.is_finite() && h > 0.0,
            StepSize::Variable(_) => true,
        };
        if !(fixed_ok && start.is_finite() && stop.is_finite() && stop > start) {
            let h = match step {
                StepSize::Fixed(h) => h.to_string(),
                StepSize::Variable(_) => "a function".into(),
            };
            return Err(Error::new(format!(
                "need start < stop and step > 0, got start {start}, stop {stop}, step {h}"
            )));
        }
        Ok(System {
            grid: Grid::new(start, stop, step),
            jacobi: false,
            units: Vec::new(),
            settings: Vec::new(),
            connections: Vec::new(),
            inputs: ExternalInputs::default(),
            manipulators: Vec::new(),
            recorder: Recorder::new(),
            observers: Vec::new(),
            trials: Vec::new(),
            tolerance: Tolerance::FromModel,
            input_events: false,
            warned: HashSet::new(),
            running: None,
            saved: Vec::new(),
        })
    }

    /// Opens an FMU as a unit named `name` (the name checked first, so a bad one
    /// does not extract the archive).
    pub fn add_fmu(
        &mut self,
        name: &str,
        path: &std::path::Path,
        validation: Validation,
        integration: Integration,
    ) -> Result<usize> {
        self.check_new_name(name)?;
        self.add_unit(Box::new(FmuUnit::open_as(name, path, validation, integration)?))
    }

    pub fn add_unit(&mut self, unit: Box<dyn Unit>) -> Result<usize> {
        self.check_new_name(unit.name())?;
        self.units.push(unit);
        Ok(self.units.len() - 1)
    }

    fn check_new_name(&self, name: &str) -> Result<()> {
        if name.is_empty() || name.contains('.') {
            return Err(Error::new(format!("instance name '{name}' must be non-empty and contain no '.'")));
        }
        if self.units.iter().any(|u| u.name() == name) {
            return Err(Error::new(format!("an instance named '{name}' exists already")));
        }
        Ok(())
    }

    /// Resolves "instance.variable".
    pub fn resolve(&self, qualified: &str) -> Result<VarRef> {
        let (unit_name, var) = qualified
            .split_once('.')
            .ok_or_else(|| Error::new(format!("'{qualified}' is not of the form instance.variable")))?;
        let unit = self
            .units
            .iter()
            .position(|u| u.name() == unit_name)
            .ok_or_else(|| Error::new(format!("'{qualified}': no instance named '{unit_name}'")))?;
        let md = self.units[unit].description();
        let index = md
            .variables
            .iter()
            .position(|v| v.name == var)
            .ok_or_else(|| Error::new(format!("'{qualified}': {} has no variable '{var}'", md.model_name)))?;
        let v = &md.variables[index];
        unit::check_carried(qualified, v)?;
        Ok(VarRef { unit, index, vr: v.value_reference, ty: v.ty, name: qualified.to_string() })
    }

    /// The modelDescription of the instance `name`.
    pub fn description(&self, name: &str) -> Result<&ModelDescription> {
        self.units
            .iter()
            .find(|u| u.name() == name)
            .map(|u| u.description())
            .ok_or_else(|| Error::new(format!("no instance named '{name}'")))
    }

    fn variable(&self, v: &VarRef) -> &ScalarVariable {
        &self.units[v.unit].description().variables[v.index]
    }

    /// A parameter or start value, kept and re-applied at every initialization.
    pub fn set(&mut self, qualified: &str, value: Value) -> Result<()> {
        let v = self.resolve(qualified)?;
        let sv = self.variable(&v);
        let value = coerce(&value, sv.ty)
            .ok_or_else(|| Error::new(format!("'{qualified}' is {}, not {}", sv.ty.name(), value_type(&value))))?;
        let settable = matches!(sv.causality, Causality::Parameter | Causality::Input)
            || (sv.variability != Variability::Constant && sv.start.is_some());
        if !settable {
            return Err(Error::new(format!(
                "'{qualified}' has causality {} and no start value to set",
                sv.causality.xml()
            )));
        }
        self.settings.retain(|(w, _)| w.unit != v.unit || w.index != v.index);
        self.settings.push((v, value));
        Ok(())
    }

    pub fn connect(&mut self, from: &str, to: &str) -> Result<()> {
        let (f, t) = (self.resolve(from)?, self.resolve(to)?);
        let (fv, tv) = (self.variable(&f), self.variable(&t));
        if fv.causality != Causality::Output {
            return Err(Error::new(format!(
                "cannot connect from '{from}': it is a {}, not an output",
                fv.causality.xml()
            )));
        }
        if tv.causality != Causality::Input {
            return Err(Error::new(format!("cannot connect to '{to}': it is a {}, not an input", tv.causality.xml())));
        }
        if fv.ty != tv.ty {
            return Err(Error::new(format!("cannot connect '{from}' ({}) to '{to}' ({})", fv.ty.name(), tv.ty.name())));
        }
        if fv.ty == Type::String {
            return Err(Error::new(format!("String variables cannot be connected ('{from}')")));
        }
        if let (Some(a), Some(b)) = (&fv.unit, &tv.unit) {
            if a != b {
                return Err(Error::new(format!("cannot connect '{from}' [{a}] to '{to}' [{b}]: the units differ")));
            }
        }
        self.check_no_source(&t, to)?;
        self.connections.push(Connection { from: f, to: t });
        Ok(())
    }

    fn check_no_source(&self, t: &VarRef, to: &str) -> Result<()> {
        if self.connections.iter().any(|c| c.to == *t) || self.inputs.targets().contains(t) {
            return Err(Error::new(format!("'{to}' already has a source")));
        }
        Ok(())
    }

    pub fn input(&mut self, to: &str, signal: Signal) -> Result<()> {
        let t = self.resolve(to)?;
        let tv = self.variable(&t);
        if tv.causality != Causality::Input || tv.ty == Type::String {
            return Err(Error::new(format!("'{to}' is not a Real, Integer or Boolean input")));
        }
        // Integer, Boolean and discrete Real inputs hold each table value (as fmpy does).
        let discrete = tv.ty != Type::Real || tv.variability == Variability::Discrete;
        self.check_no_source(&t, to)?;
        self.inputs.add(t, if discrete { signal.in_steps() } else { signal });
        Ok(())
    }

    /// A String input's text for every trial (a String cannot be interpolated, so it
    /// is set with the settings, before initialization, and holds).
    pub fn set_input_text(&mut self, to: &str, text: Value) -> Result<()> {
        let t = self.resolve(to)?;
        let tv = self.variable(&t);
        if tv.causality != Causality::Input || tv.ty != Type::String {
            return Err(Error::new(format!(
                "'{to}' is not a String input: give it a number, function, table or signal"
            )));
        }
        self.check_no_source(&t, to)?;
        self.set(to, text)
    }

    pub fn record(&mut self, qualified: &str) -> Result<()> {
        let v = self.resolve(qualified)?;
        self.recorder.record(v);
        Ok(())
    }

    /// The current value of a variable, in its own type.
    pub fn read(&mut self, v: &VarRef) -> Result<Value> {
        let unit = &mut *self.units[v.unit];
        if !unit.is_instantiated() {
            return Err(Error::new(format!("'{}': the system has not run yet", v.name)));
        }
        if v.ty == Type::String {
            return Ok(Value::String(unit.get_string(&[v.vr])?.remove(0)));
        }
        let number = unit::read_number(unit, v)?;
        Ok(match v.ty {
            Type::Integer | Type::Enumeration => Value::Integer(number as i32),
            Type::Boolean => Value::Boolean(number != 0.0),
            _ => Value::Real(number),
        })
    }
}

fn value_type(v: &Value) -> &'static str {
    match v {
        Value::Real(_) => "a number",
        Value::Integer(_) => "an integer",
        Value::Boolean(_) => "a boolean",
        Value::String(_) => "a string",
        Value::Other(_) => "a value of a type cosim does not carry",
    }
}

/// Converts a script value to the variable's type where that loses nothing.
fn coerce(v: &Value, ty: Type) -> Option<Value> {
    match (v, ty) {
        (Value::Real(x), Type::Real) => Some(Value::Real(*x)),
        (Value::Integer(x), Type::Real) => Some(Value::Real(*x as f64)),
        (Value::Integer(x), Type::Integer | Type::Enumeration) => Some(Value::Integer(*x)),
        (Value::Real(x), Type::Integer | Type::Enumeration) if x.fract() == 0.0 && x.abs() < 2.0e9 => {
            Some(Value::Integer(*x as i32))
        }
        (Value::Boolean(b), Type::Boolean) => Some(Value::Boolean(*b)),
        (Value::String(s), Type::String) => Some(Value::String(s.clone())),
        _ => None,
    }
}
