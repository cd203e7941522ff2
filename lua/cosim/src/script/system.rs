//! `cosim.system{...}` and the methods of the system it returns: building it (add,
//! set, connect, input, record), running trials whole or in pieces, states, and
//! reading results.

use super::files::Output;
use super::signals::signal;
use super::trial::LuaTrial;
use super::{lua_error, runtime, Context};
use crate::engine::algorithm::StepSize;
use crate::engine::observer::Progress;
use crate::engine::unit::{Integration, Tolerance};
use crate::engine::{System, Trial};
use fmi_import::description::{Validation, Value};
use fmi_import::instance::CoSimulationModes;
use mlua::{Lua, MultiValue, Table, UserData, UserDataMethods, Value as LuaValue};
use std::io::IsTerminal;
use std::path::Path;
use std::sync::Arc;

struct LuaSystem {
    system: System,
    output: Output,
}

impl LuaSystem {
    fn trial(&self, trial: Arc<Trial>, number: usize) -> LuaTrial {
        LuaTrial { trial, number, output: self.output.clone() }
    }
}

/// The function `cosim.system`.
pub fn constructor(lua: &Lua, context: &Context) -> mlua::Result<mlua::Function> {
    let (output, worker) = (context.output.clone(), context.worker);
    lua.create_function(move |lua, options: Option<Table>| {
        let options = match options {
            Some(table) => table,
            None => lua.create_table()?,
        };
        let number =
            |key: &str, default: f64| -> mlua::Result<f64> { Ok(options.get::<Option<f64>>(key)?.unwrap_or(default)) };
        // `step` is a number, or a function of t for variable communication steps.
        let step = match options.get::<LuaValue>("step")? {
            LuaValue::Function(f) => StepSize::Variable(Box::new(move |t| {
                f.call::<f64>(t).map_err(|e| fmi_import::Error::new(e.to_string()))
            })),
            _ => StepSize::Fixed(number("step", 1e-3)?),
        };
        let (start, stop) = (number("start", 0.0)?, number("stop", 1.0)?);
        let mut system = System::new(start, stop, step).map_err(|e| lua_error(lua, e))?;
        system.input_events = options.get::<Option<bool>>("input_events")?.unwrap_or(false);
        system.recorder.before_inputs = options.get::<Option<bool>>("record_before_inputs")?.unwrap_or(false);
        system.recorder.decimation = options.get::<Option<usize>>("decimation")?.unwrap_or(1).max(1);
        lua_system(system, &options, &output, worker)
    })
}

/// What `cosim.system` and `cosim.ssp` take alike (`jacobi`, `tolerance`), and progress
/// on a terminal (not in a parallel worker).
fn lua_system(mut system: System, options: &Table, output: &Output, worker: bool) -> mlua::Result<LuaSystem> {
    system.jacobi = options.get::<Option<bool>>("jacobi")?.unwrap_or(false);
    system.tolerance = tolerance(options.get("tolerance")?)?;
    if std::io::stderr().is_terminal() && !worker {
        system.observers.push(Box::new(Progress::new(system.grid.start, system.grid.stop)));
    }
    Ok(LuaSystem { system, output: output.clone() })
}

/// The options `cosim.ssp` takes.
const SSP_OPTIONS: &[&str] = &["variant", "start", "stop", "step", "validate", "jacobi", "tolerance", "record"];

/// The function `cosim.ssp(path [, options])`: an SSP's system (an .ssp archive, an
/// unpacked folder or a bare .ssd), recording the root system's components' output
/// connectors unless `record` lists others.
pub fn ssp_constructor(lua: &Lua, context: &Context) -> mlua::Result<mlua::Function> {
    let (output, worker) = (context.output.clone(), context.worker);
    lua.create_function(move |lua, (path, options): (String, Option<Table>)| {
        let options = match options {
            Some(table) => table,
            None => lua.create_table()?,
        };
        known_options("ssp", &options, SSP_OPTIONS)?;
        let ssp_options = crate::ssp::Options {
            variant: options.get("variant")?,
            start: options.get("start")?,
            stop: options.get("stop")?,
            step: options.get("step")?,
            validation: validation(Some(&options))?,
        };
        let loaded = crate::ssp::load(Path::new(&path), &ssp_options).map_err(|e| lua_error(lua, e))?;
        let mut system = loaded.system;
        let record = match options.get::<Option<Table>>("record")? {
            Some(list) => list.sequence_values::<String>().collect::<mlua::Result<Vec<_>>>()?,
            None => loaded.outputs,
        };
        for name in &record {
            system.record(name).map_err(|e| lua_error(lua, e))?;
        }
        lua_system(system, &options, &output, worker)
    })
}

/// An options table holds only the keys `function` takes.
pub(super) fn known_options(function: &str, options: &Table, known: &[&str]) -> mlua::Result<()> {
    for key in options.pairs::<LuaValue, LuaValue>().map(|pair| pair.map(|(k, _)| k)) {
        let key = key?;
        if !key.as_str().is_some_and(|k| known.contains(&&*k)) {
            return Err(runtime(format!(
                "{function}: unknown option {}; it takes {}",
                key.to_string()?,
                known.join(", ")
            )));
        }
    }
    Ok(())
}

/// The `tolerance` option: absent (each FMU's DefaultExperiment), a positive number,
/// or false for none.
pub fn tolerance(value: LuaValue) -> mlua::Result<Tolerance> {
    match value {
        LuaValue::Nil => Ok(Tolerance::FromModel),
        LuaValue::Boolean(false) => Ok(Tolerance::Off),
        LuaValue::Integer(x) if x > 0 => Ok(Tolerance::Given(x as f64)),
        LuaValue::Number(x) if x.is_finite() && x > 0.0 => Ok(Tolerance::Given(x)),
        other => Err(runtime(format!(
            "tolerance is a positive number, or false for none (default: each FMU's DefaultExperiment), not {}",
            other.to_string().unwrap_or_else(|_| other.type_name().to_string())
        ))),
    }
}

/// The options `sys:add` takes.
const ADD_OPTIONS: &[&str] = &["validate", "interface", "solver", "event_mode", "early_return"];

/// The `validate` option: true (the default) refuses an FMU whose modelDescription
/// breaks any rule; false waives the harmless ones with a warning (fmpy's
/// validate=False).
pub fn validation(options: Option<&Table>) -> mlua::Result<Validation> {
    let validate = options.map(|o| o.get::<Option<bool>>("validate")).transpose()?.flatten().unwrap_or(true);
    Ok(if validate { Validation::Strict } else { Validation::Lenient })
}

/// The `interface` ("cs", the default, or "me") and `solver` options, and FMI 3.0
/// Co-Simulation's `event_mode` and `early_return` (false by default, as fmpy's).
pub fn integration(options: Option<&Table>) -> mlua::Result<Integration> {
    let text = |key: &str| options.map(|o| o.get::<Option<String>>(key)).transpose().map(Option::flatten);
    let flag =
        |key: &str| options.map(|o| o.get::<Option<bool>>(key)).transpose().map(|v| v.flatten().unwrap_or(false));
    let modes = CoSimulationModes { event_mode: flag("event_mode")?, early_return: flag("early_return")? };
    Integration::parse(text("interface")?.as_deref(), text("solver")?.as_deref(), modes)
        .map_err(|e| runtime(e.message.clone()))
}

pub fn to_value(v: &LuaValue) -> mlua::Result<Value> {
    Ok(match v {
        LuaValue::Boolean(b) => Value::Boolean(*b),
        // Beyond an Integer's range (for an Int64 or UInt64), exactly as a number up to 2^53.
        LuaValue::Integer(i) => match i32::try_from(*i) {
            Ok(i) => Value::Integer(i),
            Err(_) if i.unsigned_abs() <= 1 << 53 => Value::Real(*i as f64),
            Err(_) => return Err(runtime(format!("{i} is beyond 2^53, which cosim does not carry exactly"))),
        },
        LuaValue::Number(x) => Value::Real(*x),
        LuaValue::String(s) => Value::String(s.to_str()?.to_string()),
        other => return Err(runtime(format!("cannot set a {} as an FMI value", other.type_name()))),
    })
}

/// Names from either varargs ("a", "b") or one table ({"a", "b"}).
fn names(args: MultiValue) -> mlua::Result<Vec<String>> {
    let mut out = Vec::new();
    for a in args {
        match a {
            LuaValue::String(s) => out.push(s.to_str()?.to_string()),
            LuaValue::Table(t) => {
                for s in t.sequence_values::<String>() {
                    out.push(s?);
                }
            }
            other => return Err(runtime(format!("expected variable names, got a {}", other.type_name()))),
        }
    }
    Ok(out)
}

impl UserData for LuaSystem {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        building(methods);
        describing(methods);
        running(methods);
        results(methods);
    }
}

/// add, set, connect, input, record.
fn building<M: UserDataMethods<LuaSystem>>(methods: &mut M) {
    methods.add_method_mut("add", |lua, this, (name, path, options): (String, String, Option<Table>)| {
        if let Some(options) = &options {
            known_options("add", options, ADD_OPTIONS)?;
        }
        let validation = validation(options.as_ref())?;
        let integration = integration(options.as_ref())?;
        this.system.add_fmu(&name, Path::new(&path), validation, integration).map(drop).map_err(|e| lua_error(lua, e))
    });
    methods.add_method("export_ssp", |lua, this, (file, name): (String, Option<String>)| {
        let path = this.output.path(&file)?;
        let name =
            name.unwrap_or_else(|| path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default());
        let warnings = crate::ssp::export::write(&this.system, &name, &path).map_err(|e| lua_error(lua, e))?;
        for warning in warnings {
            eprintln!("cosim: warning: {}: {warning}", path.display());
        }
        Ok(path.display().to_string())
    });
    methods.add_method_mut("set", |lua, this, (target, value): (LuaValue, Option<LuaValue>)| {
        // A table for an array sets its elements in order (a matrix row by row).
        let mut set = |name: &str, v: &LuaValue| match v {
            LuaValue::Table(values) => {
                let elements = this.system.expand(name).map_err(|e| lua_error(lua, e))?;
                let values: Vec<LuaValue> = values.sequence_values().collect::<mlua::Result<_>>()?;
                if values.len() != elements.len() {
                    return Err(runtime(format!(
                        "'{name}' has {} elements, the table {}",
                        elements.len(),
                        values.len()
                    )));
                }
                elements.iter().zip(&values).try_for_each(|(element, v)| {
                    this.system.set(&element.name, to_value(v)?).map_err(|e| lua_error(lua, e))
                })
            }
            v => this.system.set(name, to_value(v)?).map_err(|e| lua_error(lua, e)),
        };
        match (target, value) {
            (LuaValue::String(name), Some(v)) => set(&name.to_str()?, &v),
            (LuaValue::Table(t), None) => {
                t.pairs::<String, LuaValue>().try_for_each(|pair| pair.and_then(|(name, v)| set(&name, &v)))
            }
            _ => Err(runtime("set(\"instance.variable\", value) or set{[\"instance.variable\"] = value, ...}")),
        }
    });
    methods.add_method_mut("connect", |lua, this, (from, to): (String, String)| {
        this.system.connect(&from, &to).map_err(|e| lua_error(lua, e))
    });
    methods.add_method_mut("input", |lua, this, (to, source): (String, LuaValue)| {
        // A String input holds one text for the whole trial: set before initialization.
        if let LuaValue::String(text) = &source {
            let value = Value::String(text.to_str()?.to_string());
            return this.system.set_input_text(&to, value).map_err(|e| lua_error(lua, e));
        }
        let source = signal(lua, source)?;
        this.system.input(&to, source).map_err(|e| lua_error(lua, e))
    });
    methods.add_method_mut("record", |lua, this, args: MultiValue| {
        names(args)?.iter().try_for_each(|n| this.system.record(n).map_err(|e| lua_error(lua, e)))
    });
}

/// variables, experiment: what an instance's modelDescription says.
fn describing<M: UserDataMethods<LuaSystem>>(methods: &mut M) {
    methods.add_method("variables", |lua, this, instance: String| {
        let md = this.system.description(&instance).map_err(|e| lua_error(lua, e))?;
        let list = lua.create_table()?;
        for (k, v) in md.variables.iter().enumerate() {
            let entry = lua.create_table()?;
            entry.set("name", v.name.as_str())?;
            entry.set("causality", v.causality.xml())?;
            entry.set("variability", v.variability.xml())?;
            entry.set("type", v.ty.name())?;
            entry.set("unit", v.unit.as_deref())?;
            entry.set("description", v.description.as_deref())?;
            entry.set("value_reference", v.value_reference)?;
            let start = match &v.start {
                None => LuaValue::Nil,
                Some(Value::Real(x)) => LuaValue::Number(*x),
                Some(Value::Integer(i)) => LuaValue::Integer((*i).into()),
                Some(Value::Boolean(b)) => LuaValue::Boolean(*b),
                Some(Value::String(text) | Value::Other(text)) => LuaValue::String(lua.create_string(text)?),
            };
            entry.set("start", start)?;
            list.set(k + 1, entry)?;
        }
        Ok(list)
    });
    methods.add_method("experiment", |lua, this, instance: String| {
        let md = this.system.description(&instance).map_err(|e| lua_error(lua, e))?;
        let experiment = md.default_experiment.clone().unwrap_or_default();
        let t = lua.create_table()?;
        t.set("start", experiment.start_time)?;
        t.set("stop", experiment.stop_time)?;
        t.set("step", experiment.step_size)?;
        t.set("tolerance", experiment.tolerance)?;
        Ok(t)
    });
}

/// run, initialize, step_until, time, finish, save_state, restore_state.
fn running<M: UserDataMethods<LuaSystem>>(methods: &mut M) {
    methods.add_method_mut("run", |lua, this, ()| {
        let trial = this.system.run_trial().map_err(|e| lua_error(lua, e))?;
        Ok(this.trial(trial, this.system.trials.len()))
    });
    methods.add_method_mut("initialize", |lua, this, ()| this.system.initialize().map_err(|e| lua_error(lua, e)));
    methods.add_method_mut("step_until", |lua, this, t: f64| this.system.step_until(t).map_err(|e| lua_error(lua, e)));
    methods.add_method("time", |_, this, ()| Ok(this.system.time()));
    methods.add_method_mut("finish", |lua, this, ()| {
        let trial = this.system.finish().map_err(|e| lua_error(lua, e))?;
        Ok(this.trial(trial, this.system.trials.len()))
    });
    methods.add_method_mut("save_state", |lua, this, ()| this.system.save_state().map_err(|e| lua_error(lua, e)));
    methods.add_method_mut("restore_state", |lua, this, handle: usize| {
        this.system.restore_state(handle).map_err(|e| lua_error(lua, e))
    });
}

/// trial, trials, get.
fn results<M: UserDataMethods<LuaSystem>>(methods: &mut M) {
    methods.add_method("trial", |_, this, k: usize| {
        let trial =
            this.system.trials.get(k.wrapping_sub(1)).ok_or_else(|| {
                runtime(format!("trial {k} does not exist ({} run so far)", this.system.trials.len()))
            })?;
        Ok(this.trial(Arc::clone(trial), k))
    });
    methods.add_method("trials", |_, this, ()| Ok(this.system.trials.len()));
    // A scalar or element as its value; an array as a table of its elements in order.
    methods.add_method_mut("get", |lua, this, name: String| {
        let elements = this.system.expand(&name).map_err(|e| lua_error(lua, e))?;
        let mut values = Vec::with_capacity(elements.len());
        for v in &elements {
            values.push(match this.system.read(v).map_err(|e| lua_error(lua, e))? {
                // A whole number of an integer type stays a Lua integer (exact below 2^53).
                Value::Real(x) if !v.ty.is_float() && x.fract() == 0.0 => LuaValue::Integer(x as i64),
                Value::Real(x) => LuaValue::Number(x),
                Value::Integer(i) => LuaValue::Integer(i.into()),
                Value::Boolean(b) => LuaValue::Boolean(b),
                Value::String(text) | Value::Other(text) => LuaValue::String(lua.create_string(&text)?),
            });
        }
        match elements.first() {
            Some(v) if v.name == name => Ok(values.remove(0)),
            _ => Ok(LuaValue::Table(lua.create_sequence_from(values)?)),
        }
    });
}
