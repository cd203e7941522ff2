//! A finished trial in Lua: its number, columns, summaries and CSV. The trial is
//! shared with the system, not copied.

use super::files::Output;
use super::runtime;
use crate::engine::{summarize, Trial};
use mlua::{UserData, UserDataMethods};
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
