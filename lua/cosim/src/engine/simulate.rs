//! One FMU from start to stop in one call, with fmpy's `simulate_fmu` defaults, so
//! its results diff directly against fmpy's: start, stop and step from the
//! DefaultExperiment (the step doubled until at most 1000 steps remain, or fmpy's
//! automatic interval without one), inputs from a CSV whose columns name inputs,
//! every output but Strings and Binaries recorded in fmpy's order of types (without
//! outputs, the first five continuous states), an array as its elements ("y[1]", ...),
//! columns named without an instance prefix.

use super::algorithm::StepSize;
use super::carried::{not_carried, representable};
use super::signal::Signal;
use super::table::Table;
use super::trial::Trial;
use super::unit::{FmuUnit, Integration, Tolerance, Unit};
use super::System;
use fmi_import::description::{Causality, Type, Validation, Value};
use fmi_import::{Error, Result};
use std::path::PathBuf;

/// A value for a variable: typed already, or text read in the variable's type.
pub enum Setting {
    Value(Value),
    Text(String),
}

pub struct Simulation {
    pub fmu: PathBuf,
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub tolerance: Tolerance,
    /// A CSV file with time first; the columns that name inputs drive them.
    pub inputs: Option<PathBuf>,
    /// Variable names to record; None: every output but Strings (as fmpy).
    pub record: Option<Vec<String>>,
    pub settings: Vec<(String, Setting)>,
    pub validation: Validation,
    /// A communication point where an input table jumps (fmpy's default).
    pub input_events: bool,
    /// Record every output before the point's inputs are set, as fmpy does.
    pub record_before_inputs: bool,
    pub integration: Integration,
}

/// fmpy's `auto_interval`: a round interval that divides `span` into 500 to 1000 steps.
fn auto_interval(span: f64) -> f64 {
    let h = 10f64.powf(span.log10().round() - 3.0);
    let samples = span / h;
    match samples {
        n if n >= 2500.0 => h * 5.0,
        n if n >= 2000.0 => h * 4.0,
        n if n >= 1000.0 => h * 2.0,
        n if n <= 200.0 => h / 5.0,
        n if n <= 250.0 => h / 4.0,
        n if n <= 500.0 => h / 2.0,
        _ => h,
    }
}

pub fn parse_setting(name: &str, text: &str, ty: Type) -> Result<Value> {
    let wrong = || Error::new(format!("'{name}' is {}; '{text}' is not one", ty.name()));
    Ok(match ty {
        Type::Real | Type::Float32 => Value::Real(text.parse().map_err(|_| wrong())?),
        Type::Integer | Type::Enumeration => Value::Integer(text.parse().map_err(|_| wrong())?),
        Type::Boolean => Value::Boolean(match text {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return Err(wrong()),
        }),
        Type::String | Type::Binary => Value::String(text.to_string()),
        Type::Clock => return Err(not_carried(name, ty)),
        // Read as an integer first: a float would round 2^53 + 1 silently.
        integer => {
            let x = text.parse::<i128>().map_err(|_| wrong())?;
            if !representable(integer, x as f64) || (x as f64) as i128 != x {
                return Err(Error::new(format!("'{name}': {text} is not a {} value cosim carries exactly", ty.name())));
            }
            Value::Real(x as f64)
        }
    })
}

/// `cosim simulate`'s communication step over `span`: a step size the model suggests,
/// doubled until at most 1000 steps remain, or without one fmpy's automatic interval.
pub fn communication_step(span: f64, suggested: Option<f64>) -> f64 {
    match suggested {
        Some(mut h) if h > 0.0 && h.is_finite() => {
            while span / h > 1000.0 {
                h *= 2.0;
            }
            h
        }
        _ => auto_interval(span),
    }
}

/// fmpy's order of the recorded types (FMI 3.0: an Enumeration is an Int64).
fn fmpy_group(ty: Type, fmi3: bool) -> usize {
    let order: &[&[Type]] = if fmi3 {
        &[
            &[Type::Float32],
            &[Type::Real],
            &[Type::Int8],
            &[Type::UInt8],
            &[Type::Int16],
            &[Type::UInt16],
            &[Type::Integer],
            &[Type::UInt32],
            &[Type::Int64, Type::Enumeration],
            &[Type::UInt64],
            &[Type::Boolean],
        ]
    } else {
        &[&[Type::Real], &[Type::Integer, Type::Enumeration], &[Type::Boolean]]
    };
    order.iter().position(|g| g.contains(&ty)).unwrap_or(order.len())
}

pub fn simulate(s: &Simulation) -> Result<Trial> {
    let mut unit = FmuUnit::open_as("fmu", &s.fmu, s.validation, s.integration)?;
    // Alone, a Model Exchange unit's events get rows of their own, as in fmpy.
    unit.stop_at_events(true);
    let md = unit.description();
    let experiment = md.default_experiment.clone().unwrap_or_default();
    let start = s.start.or(experiment.start_time).unwrap_or(0.0);
    let stop = s.stop.or(experiment.stop_time).unwrap_or(start + 1.0);
    // fmpy's rule: an FMI 3.0 FMU's fixedInternalStepSize first, then the DefaultExperiment's.
    let fixed = md.co_simulation.as_ref().and_then(|cs| cs.fixed_internal_step_size).filter(|h| *h > 0.0);
    let step = s.step.unwrap_or_else(|| match s.integration {
        // fmpy's Model Exchange loop ignores the DefaultExperiment's step size.
        Integration::ModelExchange(_) => {
            communication_step(stop - start, Some(10f64.powf((stop - start).log10().round() - 3.0)))
        }
        Integration::CoSimulation(_) => communication_step(stop - start, fixed.or(experiment.step_size)),
    });
    let record: Vec<String> = match &s.record {
        Some(names) => names.clone(),
        None => {
            let mut outputs: Vec<_> = md
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Output)
                .filter(|v| !matches!(v.ty, Type::String | Type::Binary))
                .filter(|v| match v.ty {
                    Type::Clock => {
                        eprintln!("cosim: warning: {}; not recorded", not_carried(&v.name, v.ty));
                        false
                    }
                    _ => true,
                })
                .collect();
            if outputs.is_empty() {
                // fmpy's next choice: the first five continuous states (of Derivatives),
                // in the order of the variables.
                let states: Vec<usize> =
                    md.derivatives.iter().filter_map(|d| md.variables.get(d.index - 1)?.derivative).take(5).collect();
                outputs = md
                    .variables
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| states.contains(&(i + 1)))
                    .map(|(_, v)| v)
                    .collect();
            }
            let fmi3 = md.is_fmi3();
            // fmpy lists an FMI 3.0 variable's <Alias>es after all the variables.
            outputs.sort_by_key(|v| (fmpy_group(v.ty, fmi3), v.alias));
            outputs.iter().map(|v| v.name.clone()).collect()
        }
    };
    let input_names: Vec<String> =
        md.variables.iter().filter(|v| v.causality == Causality::Input).map(|v| v.name.clone()).collect();
    let mut system = System::new(start, stop, StepSize::Fixed(step))?;
    system.tolerance = s.tolerance;
    system.input_events = s.input_events;
    system.recorder.before_inputs = s.record_before_inputs;
    system.add_unit(Box::new(unit))?;
    for (name, setting) in &s.settings {
        let value = match setting {
            Setting::Value(v) => v.clone(),
            Setting::Text(text) => parse_setting(name, text, system.resolve(&format!("fmu.{name}"))?.ty)?,
        };
        system.set(&format!("fmu.{name}"), value)?;
    }
    if let Some(path) = &s.inputs {
        let table = Table::read(path)?;
        for name in table.names.iter().skip(1).filter(|n| input_names.contains(n)) {
            let (t, v) = table.column(name)?;
            system.input(&format!("fmu.{name}"), Signal::table(t, v)?)?;
        }
    }
    for name in &record {
        system.record(&format!("fmu.{name}"))?;
    }
    let trial = system.run_trial()?;
    let mut trial = Trial::clone(&trial);
    for name in &mut trial.names {
        *name = name.strip_prefix("fmu.").unwrap_or(name).to_string();
    }
    Ok(trial)
}
