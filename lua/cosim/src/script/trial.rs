//! A finished trial in Lua: its number, columns, summaries, CSV and Parquet; and
//! `cosim.convergence` over a campaign's trials. The trial is shared with the system,
//! not copied.

use super::files::Output;
use super::runtime;
use crate::engine::convergence::convergence;
use crate::engine::{summarize, Trial};
use mlua::{AnyUserData, Lua, Table, UserData, UserDataMethods};
use serde_json::json;
use std::sync::Arc;

pub struct LuaTrial {
    pub trial: Arc<Trial>,
    pub number: usize,
    pub output: Output,
}

impl LuaTrial {
    fn column(&self, name: &str) -> mlua::Result<&[f64]> {
        self.trial.column(name).ok_or_else(|| match self.trial.texts(name) {
            Some(_) => runtime(format!("'{name}' is a String column, not numbers")),
            None => runtime(format!("'{name}' was not recorded")),
        })
    }
}

impl UserData for LuaTrial {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method("number", |_, this, ()| Ok(this.number));
        // Why the trial ended before its stop time (an FMU asked to stop), or nil.
        methods.add_method("ended_early", |_, this, ()| Ok(this.trial.ended_early.clone()));
        methods.add_method("column", |lua, this, name: String| match this.trial.texts(&name) {
            Some(texts) => lua.create_sequence_from(texts.iter().map(String::as_str)),
            None => lua.create_sequence_from(this.column(&name)?.iter().copied()),
        });
        methods.add_method("summary", |lua, this, name: String| {
            let s = summarize(this.column(&name)?);
            let t = lua.create_table()?;
            t.set("max_abs", s.max_abs)?;
            t.set("rms", s.rms)?;
            t.set("final", s.final_value)?;
            Ok(t)
        });
        methods.add_method("csv", |_, this, path: String| this.output.write(&path, this.trial.to_csv()));
        // Parquet: the columns with units and descriptions, the run's params, the
        // system's FMUs and the trial's number as metadata.
        methods.add_method("parquet", |_, this, path: String| {
            let fmus = this
                .trial
                .fmus
                .iter()
                .map(|f| json!({ "instance": f.instance, "model": f.model, "guid": f.guid }))
                .collect();
            this.output.write_table(&path, &this.trial.fields(), fmus, &[("trial", this.number.to_string())])
        });
    }
}

/// `cosim.convergence(trials, error [, { command = name, window = n }])`: the verdict
/// over a sequence of trials on the recorded column `error` (engine::convergence), the
/// burst measure on `command` when given; window (default 3) is how many of the last
/// ratios the asymptotic figures average.
pub fn convergence_function(lua: &Lua) -> mlua::Result<mlua::Function> {
    lua.create_function(|lua, (trials, error, options): (Table, String, Option<Table>)| {
        let trials: Vec<AnyUserData> = trials.sequence_values().collect::<mlua::Result<_>>()?;
        let trials: Vec<mlua::UserDataRef<LuaTrial>> =
            trials.iter().map(|t| t.borrow()).collect::<mlua::Result<_>>()?;
        let command: Option<String> = options.as_ref().map(|o| o.get("command")).transpose()?.flatten();
        let window: usize =
            options.as_ref().map(|o| o.get::<Option<usize>>("window")).transpose()?.flatten().unwrap_or(3);
        let errors = trials.iter().map(|t| t.column(&error)).collect::<mlua::Result<Vec<_>>>()?;
        let commands = match &command {
            Some(name) => trials.iter().map(|t| t.column(name)).collect::<mlua::Result<Vec<_>>>()?,
            None => Vec::new(),
        };
        let c = convergence(&errors, &commands, window).map_err(|e| runtime(format!("cosim.convergence: {e}")))?;
        let t = lua.create_table()?;
        t.set("rms", c.rms)?;
        t.set("max_abs", c.max_abs)?;
        t.set("ratio_2", c.ratio_2)?;
        t.set("ratio_inf", c.ratio_inf)?;
        t.set("monotone", c.monotone)?;
        t.set("asymptotic", c.asymptotic)?;
        t.set("verdict", c.verdict.label())?;
        if command.is_some() {
            t.set("alternation", c.alternation)?;
            t.set("burst_growth", c.burst_growth)?;
        }
        Ok(t)
    })
}
