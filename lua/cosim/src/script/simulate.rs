//! `cosim.simulate{ fmu = ..., ... }`: one FMU in one call (engine::simulate), its
//! trial returned and, with `output`, written as CSV below the output folder.

use super::files::Output;
use super::system::{integration, to_value, tolerance, validation};
use super::trial::LuaTrial;
use super::{lua_error, runtime};
use crate::engine::simulate::{simulate, Setting, Simulation};
use mlua::{Lua, Table, Value as LuaValue};
use std::path::PathBuf;
use std::sync::Arc;

const KEYS: &[&str] = &[
    "fmu",
    "start",
    "stop",
    "step",
    "tolerance",
    "inputs",
    "record",
    "set",
    "output",
    "validate",
    "input_events",
    "record_before_inputs",
    "interface",
    "solver",
];

pub fn function(lua: &Lua, output: &Output) -> mlua::Result<mlua::Function> {
    let output = output.clone();
    lua.create_function(move |lua, spec: Table| {
        for pair in spec.pairs::<LuaValue, LuaValue>() {
            let (key, _) = pair?;
            if !key.as_str().is_some_and(|k| KEYS.contains(&&*k)) {
                return Err(runtime(format!(
                    "cosim.simulate: unknown option {}; it takes {}",
                    key.to_string()?,
                    KEYS.join(", ")
                )));
            }
        }
        let mut settings = Vec::new();
        if let Some(set) = spec.get::<Option<Table>>("set")? {
            for pair in set.pairs::<String, LuaValue>() {
                let (name, value) = pair?;
                settings.push((name, Setting::Value(to_value(&value)?)));
            }
        }
        let simulation = Simulation {
            fmu: PathBuf::from(spec.get::<String>("fmu")?),
            start: spec.get("start")?,
            stop: spec.get("stop")?,
            step: spec.get("step")?,
            tolerance: tolerance(spec.get("tolerance")?)?,
            inputs: spec.get::<Option<String>>("inputs")?.map(PathBuf::from),
            record: spec.get("record")?,
            settings,
            validation: validation(Some(&spec))?,
            input_events: spec.get::<Option<bool>>("input_events")?.unwrap_or(true),
            record_before_inputs: spec.get::<Option<bool>>("record_before_inputs")?.unwrap_or(false),
            integration: integration(Some(&spec))?,
        };
        let trial = simulate(&simulation).map_err(|e| lua_error(lua, e))?;
        let trial = LuaTrial { trial: Arc::new(trial), number: 1, output: output.clone() };
        if let Some(file) = spec.get::<Option<String>>("output")? {
            output.write(&file, trial.trial.to_csv())?;
        }
        Ok(trial)
    })
}
