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
pub mod carried;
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

use algorithm::{Connection, Grid, StepSize, Transform};
use carried::{representable, wanted};
use fmi_import::description::{Causality, ModelDescription, ScalarVariable, Type, Validation, Value, Variability};
use fmi_import::units::{self, Linear, UnitDefinition};
use fmi_import::{Error, Result};
use manipulator::{ExternalInputs, Manipulator};
use observer::{Derived, Observer, Recorder};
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
    /// Names that are no variable but record one's values transformed (an SSP system's
    /// connectors), by name.
    pub aliases: Vec<(String, VarRef, Derived)>,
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
            aliases: Vec::new(),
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

    /// A unit whose name is a path ("system.component", as SSP's nested systems name
    /// their components). No name may be another's path prefix, so "a.b.x" names one
    /// variable.
    pub fn add_unit_at_path(&mut self, unit: Box<dyn Unit>) -> Result<usize> {
        let name = unit.name();
        if name.is_empty() || name.split('.').any(str::is_empty) {
            return Err(Error::new(format!("instance path '{name}' has an empty part")));
        }
        let nested = |a: &str, b: &str| a.strip_prefix(b).is_some_and(|rest| rest.is_empty() || rest.starts_with('.'));
        if let Some(other) = self.units.iter().map(|u| u.name()).find(|o| nested(name, o) || nested(o, name)) {
            return Err(Error::new(format!(
                "instances '{other}' and '{name}' cannot both be named: one is a prefix of the other's variables"
            )));
        }
        self.units.push(unit);
        Ok(self.units.len() - 1)
    }

    fn check_new_name(&self, name: &str) -> Result<()> {
        if name.is_empty() || name.contains('.') {
            return Err(Error::new(format!("instance name '{name}' must be non-empty and contain no '.'")));
        }
        if self.units.iter().any(|u| u.name() == name || u.name().starts_with(&format!("{name}."))) {
            return Err(Error::new(format!("an instance named '{name}' exists already")));
        }
        Ok(())
    }

    /// Resolves "instance.variable", or "instance.variable[i]" ("[i,j]", ...) for one
    /// element of an FMI 3.0 array (1-based, as fmpy and Modelica count).
    pub fn resolve(&self, qualified: &str) -> Result<VarRef> {
        let (unit, index, element) = self.locate(qualified)?;
        let v = &self.units[unit].description().variables[index];
        carried::check_carried(qualified, v, element.is_some())?;
        // An element by its canonical name ("x[1,2]" however it was spelled).
        let name = match &element {
            Some(e) => format!("{}.{}[{}]", self.units[unit].name(), v.name, e.subscripts.join(",")),
            None => qualified.to_string(),
        };
        let element = element.map(|e| e.element);
        Ok(VarRef { unit, index, vr: v.value_reference, ty: v.ty, name, element })
    }

    /// Every variable `qualified` names: itself, or an array's elements in order
    /// ("y" gives y[1], y[2], ...; a matrix row by row).
    pub fn expand(&self, qualified: &str) -> Result<Vec<VarRef>> {
        let (unit, index, element) = self.locate(qualified)?;
        let md = self.units[unit].description();
        let v = &md.variables[index];
        if v.dimensions.is_empty() || element.is_some() {
            return Ok(vec![self.resolve(qualified)?]);
        }
        let sizes = md
            .dimension_sizes(v)
            .ok_or_else(|| Error::new(format!("'{qualified}': the description does not tell its size")))?;
        let mut names = vec![String::new()];
        for size in sizes {
            names = names
                .iter()
                .flat_map(|n| (1..=size).map(move |i| format!("{n}{}{i}", if n.is_empty() { "" } else { "," })))
                .collect();
        }
        names.iter().map(|n| self.resolve(&format!("{qualified}[{n}]"))).collect()
    }

    /// The unit, the variable's position and (for "name[i,j]") the element.
    fn locate(&self, qualified: &str) -> Result<(usize, usize, Option<Subscripted>)> {
        let (unit_name, _) = qualified
            .split_once('.')
            .ok_or_else(|| Error::new(format!("'{qualified}' is not of the form instance.variable")))?;
        // The instance whose name (a path for SSP's nested systems) the name starts with.
        let unit = self
            .units
            .iter()
            .position(|u| qualified.strip_prefix(u.name()).is_some_and(|rest| rest.starts_with('.')))
            .ok_or_else(|| Error::new(format!("'{qualified}': no instance named '{unit_name}'")))?;
        let var = &qualified[self.units[unit].name().len() + 1..];
        let md = self.units[unit].description();
        let position = |name: &str| md.variables.iter().position(|v| v.name == name);
        // A name may itself end in brackets (an FMI 2.0 exporter's scalarized "x[1]").
        if let Some(index) = position(var) {
            return Ok((unit, index, None));
        }
        let no_variable = || Error::new(format!("'{qualified}': {} has no variable '{var}'", md.model_name));
        let (base, subscripts) = var.strip_suffix(']').and_then(|v| v.rsplit_once('[')).ok_or_else(no_variable)?;
        let index = position(base).ok_or_else(no_variable)?;
        let v = &md.variables[index];
        let sizes = md
            .dimension_sizes(v)
            .filter(|s| !s.is_empty())
            .ok_or_else(|| Error::new(format!("'{qualified}': '{base}' is not an array of known size")))?;
        let subscripts: Vec<u64> = subscripts
            .split(',')
            .map(|i| i.trim().parse::<u64>().ok())
            .collect::<Option<_>>()
            .filter(|i: &Vec<u64>| i.len() == sizes.len() && i.iter().zip(&sizes).all(|(i, n)| (1..=*n).contains(i)))
            .ok_or_else(|| {
                let shape: Vec<String> = sizes.iter().map(u64::to_string).collect();
                Error::new(format!("'{qualified}': '{base}' is [{}]; subscripts count from 1", shape.join(",")))
            })?;
        // Row-major, as FMI 3.0 serializes arrays.
        let position = subscripts.iter().zip(&sizes).fold(0u64, |p, (i, n)| p * n + (i - 1));
        let count = md
            .elements(v)
            .and_then(|n| usize::try_from(n).ok())
            .ok_or_else(|| Error::new(format!("'{qualified}': '{base}' has more elements than cosim addresses")))?;
        let element = unit::Element { position: position as usize, count };
        let subscripts = subscripts.iter().map(u64::to_string).collect();
        Ok((unit, index, Some(Subscripted { element, subscripts })))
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
        let value = coerce(&value, sv.ty).ok_or_else(|| {
            let wanted = if sv.ty == Type::Binary { " (hex bytes as a string)" } else { "" };
            Error::new(format!("'{qualified}' is {}{wanted}, not {}", sv.ty.name(), value_type(&value)))
        })?;
        // Structural parameters change only in Configuration Mode, which cosim does not
        // use: the sizes it reads from the description are the FMU's.
        if sv.causality == Causality::StructuralParameter {
            return Err(Error::new(format!(
                "'{qualified}' is a structural parameter: cosim keeps it at its start (it does not use \
                 Configuration Mode)"
            )));
        }
        let settable = matches!(sv.causality, Causality::Parameter | Causality::Input)
            || (sv.variability != Variability::Constant && sv.start.is_some());
        if !settable {
            return Err(Error::new(format!(
                "'{qualified}' has causality {} and no start value to set",
                sv.causality.xml()
            )));
        }
        self.settings.retain(|(w, _)| (w.unit, w.index, w.element) != (v.unit, v.index, v.element));
        self.settings.push((v, value));
        Ok(())
    }

    /// Connects an output to an input: scalars or elements, or two arrays of the same
    /// size element by element. The value must reach the input unchanged
    /// ([`carried::widens`]: Float32 to Float64, Int8 to Int16, ...; never narrower).
    /// Values in different units are converted by the FMUs' UnitDefinitions
    /// ([`unit_conversion`]); units that cannot be converted refuse the connection.
    pub fn connect(&mut self, from: &str, to: &str) -> Result<()> {
        self.connect_through(from, to, None)
    }

    /// A connection whose transformation the caller worked out (SSP's, with its unit
    /// conversion): `None` converts by the FMUs' units as [`System::connect`] does.
    pub fn connect_through(&mut self, from: &str, to: &str, transform: Option<Transform>) -> Result<()> {
        let (sources, targets) = (self.expand(from)?, self.expand(to)?);
        if sources.len() != targets.len() {
            return Err(Error::new(format!(
                "cannot connect '{from}' ({} values) to '{to}' ({} values)",
                sources.len(),
                targets.len()
            )));
        }
        for (f, t) in sources.into_iter().zip(targets) {
            self.connect_one(f, t, transform.clone())?;
        }
        Ok(())
    }

    fn connect_one(&mut self, f: VarRef, t: VarRef, transform: Option<Transform>) -> Result<()> {
        let (from, to) = (&f.name, &t.name);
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
        if matches!(fv.ty, Type::String | Type::Binary) {
            return Err(Error::new(format!("{} variables cannot be connected ('{from}')", fv.ty.name())));
        }
        if !carried::widens(fv.ty, tv.ty) {
            return Err(Error::new(format!(
                "cannot connect '{from}' ({}) to '{to}' ({}): not every value of the one is a value of the other",
                fv.ty.name(),
                tv.ty.name()
            )));
        }
        let transform = match transform {
            Some(given) => given,
            None => {
                let unit = |v: &VarRef| self.units[v.unit].description().unit_of(self.variable(v));
                unit_conversion(unit(&f).as_ref(), unit(&t).as_ref(), tv.ty)
                    .map_err(|why| Error::new(format!("cannot connect '{from}' to '{to}': {why}")))?
            }
        };
        if let Transform::Map(entries) = &transform {
            if let Some((_, bad)) = entries.iter().find(|(_, x)| !representable(tv.ty, *x)) {
                return Err(Error::new(format!(
                    "cannot connect to '{to}': the mapping gives {bad}, not {}",
                    wanted(tv.ty)
                )));
            }
        }
        if matches!(transform, Transform::Linear(_)) && !tv.ty.is_float() {
            return Err(Error::new(format!(
                "cannot connect to '{to}': a linear transformation needs a float input, it is {}",
                tv.ty.name()
            )));
        }
        self.check_no_source(&t, to)?;
        self.connections.push(Connection { from: f, to: t, transform });
        Ok(())
    }

    fn check_no_source(&self, t: &VarRef, to: &str) -> Result<()> {
        let same = |v: &VarRef| (v.unit, v.index, v.element) == (t.unit, t.index, t.element);
        if self.connections.iter().any(|c| same(&c.to)) || self.inputs.targets().iter().any(same) {
            return Err(Error::new(format!("'{to}' already has a source")));
        }
        Ok(())
    }

    pub fn input(&mut self, to: &str, signal: Signal) -> Result<()> {
        let t = self.resolve(to)?;
        let tv = self.variable(&t);
        if tv.causality != Causality::Input || matches!(tv.ty, Type::String | Type::Binary) {
            return Err(Error::new(format!("'{to}' is not a numeric or Boolean input")));
        }
        // Integer, Boolean and discrete float inputs hold each table value (as fmpy does).
        let discrete = !tv.ty.is_float() || tv.variability == Variability::Discrete;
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

    /// Records a variable, every element of an array, or an alias.
    pub fn record(&mut self, qualified: &str) -> Result<()> {
        let variables = match self.expand(qualified) {
            Ok(variables) => variables,
            Err(e) => {
                let Some((name, source, derived)) = self.aliases.iter().find(|(name, ..)| name == qualified) else {
                    return Err(e);
                };
                let v = VarRef { name: name.clone(), ..source.clone() };
                self.recorder.record_derived(v, Some(derived.clone()));
                return Ok(());
            }
        };
        for v in variables {
            self.recorder.record(v);
        }
        Ok(())
    }

    /// The current value of a variable, in its own type.
    pub fn read(&mut self, v: &VarRef) -> Result<Value> {
        let unit = &mut *self.units[v.unit];
        if !unit.is_instantiated() {
            return Err(Error::new(format!("'{}': the system has not run yet", v.name)));
        }
        if matches!(v.ty, Type::String | Type::Binary) {
            return Ok(Value::String(carried::read_text(unit, v)?));
        }
        let number = carried::read_number(unit, v)?;
        Ok(match v.ty {
            Type::Boolean => Value::Boolean(number != 0.0),
            // Integers in an Integer's range as such; wider ones (exact below 2^53) as numbers.
            ty if !ty.is_float() && carried::representable(Type::Integer, number) => Value::Integer(number as i32),
            _ => Value::Real(number),
        })
    }
}

/// How a value in unit `from` reaches an input in unit `to` (of type `ty`): unchanged
/// when either has no unit or both the same, else converted by their BaseUnits (only
/// into a float). The one rule for `sys:connect` and SSP connections.
pub fn unit_conversion(
    from: Option<&UnitDefinition>,
    to: Option<&UnitDefinition>,
    ty: Type,
) -> std::result::Result<Transform, String> {
    let (Some(a), Some(b)) = (from, to) else { return Ok(Transform::Identity) };
    let linear = units::conversion(a, b)?;
    if linear == Linear::IDENTITY {
        return Ok(Transform::Identity);
    }
    if !ty.is_float() {
        return Err(format!(
            "units '{}' and '{}' differ and a {} cannot take a converted value",
            a.name,
            b.name,
            ty.name()
        ));
    }
    Ok(Transform::Linear(linear))
}

/// An array element as located: where it is, and its subscripts as written canonically.
struct Subscripted {
    element: unit::Element,
    subscripts: Vec<String>,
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

/// Converts a script value to the variable's type where that loses nothing (a float
/// takes any number, rounded to its precision; a Binary takes hex text).
fn coerce(v: &Value, ty: Type) -> Option<Value> {
    match (v, ty) {
        (Value::Integer(x), Type::Integer | Type::Enumeration) => Some(Value::Integer(*x)),
        (Value::Real(x), Type::Integer | Type::Enumeration) if carried::representable(ty, *x) => {
            Some(Value::Integer(*x as i32))
        }
        (Value::Real(x), _) if carried::representable(ty, *x) && ty != Type::Boolean => Some(Value::Real(*x)),
        (Value::Integer(x), _) if carried::representable(ty, f64::from(*x)) && ty != Type::Boolean => {
            Some(Value::Real(f64::from(*x)))
        }
        (Value::Boolean(b), Type::Boolean) => Some(Value::Boolean(*b)),
        (Value::String(s), Type::String) => Some(Value::String(s.clone())),
        (Value::String(s), Type::Binary) if carried::unhex(s).is_some() => Some(Value::String(s.clone())),
        _ => None,
    }
}
