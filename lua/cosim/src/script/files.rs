//! Files a script reads and writes: everything it writes goes below the output
//! folder; `cosim.csv` reads an input signal from a CSV file; `cosim.write_table`
//! writes a table of the script's own (a campaign's summary) as CSV or Parquet.

use super::{lua_error, runtime};
use crate::engine::table::Table;
use crate::results::{self, Field, Values};
use mlua::Lua;
use mlua::Table as LuaTable;
use serde_json::{json, Map, Value as Json};
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

/// Where a script may write (everything goes under the output folder), and the run's
/// params, which the Parquet files written there record.
#[derive(Clone)]
pub struct Output {
    pub dir: PathBuf,
    pub params: Arc<Map<String, Json>>,
}

impl Output {
    pub fn new(dir: PathBuf) -> Output {
        Output { dir, params: Arc::default() }
    }

    /// The key-value metadata of a Parquet file written here: cosim's version, the
    /// run's params and the FMUs the values came from (GUIDs included), as JSON.
    fn metadata(&self, fmus: Vec<Json>, extra: &[(&str, String)]) -> Vec<(String, String)> {
        let mut metadata = vec![
            ("cosim.version".to_string(), env!("CARGO_PKG_VERSION").to_string()),
            ("cosim.params".to_string(), Json::Object((*self.params).clone()).to_string()),
            ("cosim.fmus".to_string(), Json::Array(fmus).to_string()),
        ];
        metadata.extend(extra.iter().map(|(k, v)| (format!("cosim.{k}"), v.clone())));
        metadata
    }

    /// A path below the output folder; absolute paths and `..` are refused, and so is
    /// a path that a symbolic link inside the folder leads out of it (checked on the
    /// real folders before any is created).
    pub fn path(&self, relative: &str) -> mlua::Result<PathBuf> {
        let p = Path::new(relative);
        if p.is_absolute() || p.components().any(|c| matches!(c, Component::ParentDir)) {
            return Err(runtime(format!(
                "'{relative}': results are written below the output folder; give a relative path without '..'"
            )));
        }
        let outside = || runtime(format!("'{relative}' leads out of the output folder through a symbolic link"));
        let real = |p: &Path| p.canonicalize().map_err(|e| runtime(format!("{}: {e}", p.display())));
        std::fs::create_dir_all(&self.dir).map_err(|e| runtime(format!("{}: {e}", self.dir.display())))?;
        let root = real(&self.dir)?;
        let full = self.dir.join(p);
        let existing = full.ancestors().skip(1).find(|a| a.exists()).unwrap_or(&self.dir);
        if !real(existing)?.starts_with(&root) {
            return Err(outside());
        }
        if let Some(parent) = full.parent() {
            std::fs::create_dir_all(parent).map_err(|e| runtime(format!("{}: {e}", parent.display())))?;
        }
        let is_link = std::fs::symlink_metadata(&full).is_ok_and(|m| m.file_type().is_symlink());
        if is_link && !full.canonicalize().is_ok_and(|target| target.starts_with(&root)) {
            return Err(outside());
        }
        Ok(full)
    }

    /// Writes `contents` below the output folder; returns the full path.
    pub fn write(&self, relative: &str, contents: impl AsRef<[u8]>) -> mlua::Result<String> {
        let path = self.path(relative)?;
        std::fs::write(&path, contents).map_err(|e| runtime(format!("{}: {e}", path.display())))?;
        Ok(path.display().to_string())
    }

    /// Writes a table as Parquet when the name ends in `.parquet`, else as CSV.
    /// `fmus` are recorded in the metadata.
    pub fn write_table(
        &self,
        relative: &str,
        fields: &[Field],
        fmus: Vec<Json>,
        extra: &[(&str, String)],
    ) -> mlua::Result<String> {
        let bytes = if relative.ends_with(".parquet") {
            results::parquet(fields, &self.metadata(fmus, extra))
        } else {
            results::csv(fields).map(String::into_bytes)
        };
        self.write(relative, bytes.map_err(|e| runtime(format!("{relative}: {e}")))?)
    }
}

/// A column of `cosim.write_table`, owned while the file is written.
enum Column {
    Numbers(Vec<f64>, bool),
    Texts(Vec<String>),
}

/// `cosim.write_table(file, columns)`: columns is a sequence of {name = ..., values =
/// {...}, unit = ..., description = ...}; a column of Lua integers is written as
/// whole numbers, of strings as text, else as Reals.
pub fn write_table_function(lua: &Lua, output: &Output) -> mlua::Result<mlua::Function> {
    let output = output.clone();
    lua.create_function(move |_, (file, spec): (String, LuaTable)| {
        if spec.raw_len() == 0 {
            return Err(runtime(format!(
                "{file}: columns are a sequence {{ {{ name = ..., values = {{...}} }}, ... }}, with one column or more"
            )));
        }
        let mut owned = Vec::new();
        for column in spec.sequence_values::<LuaTable>() {
            let column = column?;
            let name: String = column.get("name").map_err(|_| runtime(format!("{file}: every column needs a name")))?;
            let values: LuaTable =
                column.get("values").map_err(|_| runtime(format!("{file}: column '{name}' needs values")))?;
            let values: Vec<mlua::Value> = values.sequence_values().collect::<mlua::Result<_>>()?;
            let data = if values.iter().all(|v| matches!(v, mlua::Value::String(_))) && !values.is_empty() {
                Column::Texts(values.iter().map(|v| v.to_string()).collect::<mlua::Result<_>>()?)
            } else {
                let whole = values.iter().all(|v| matches!(v, mlua::Value::Integer(_)));
                let numbers = values
                    .iter()
                    .map(|v| match v {
                        mlua::Value::Integer(i) => Ok(*i as f64),
                        mlua::Value::Number(x) => Ok(*x),
                        other => Err(runtime(format!(
                            "{file}: column '{name}' holds a {}: a column holds numbers or strings, one kind",
                            other.type_name()
                        ))),
                    })
                    .collect::<mlua::Result<Vec<f64>>>()?;
                Column::Numbers(numbers, whole)
            };
            let unit: Option<String> = column.get("unit")?;
            let description: Option<String> = column.get("description")?;
            owned.push((name, data, unit, description));
        }
        let fields: Vec<Field> = owned
            .iter()
            .map(|(name, data, unit, description)| Field {
                name,
                values: match data {
                    Column::Numbers(v, true) => Values::Whole(v),
                    Column::Numbers(v, false) => Values::Real(v),
                    Column::Texts(v) => Values::Text(v),
                },
                unit: unit.as_deref(),
                description: description.as_deref(),
            })
            .collect();
        // A script's table may draw on every FMU the run opened.
        let fmus = fmi_import::opened_fmus()
            .into_iter()
            .map(|(path, guid)| json!({ "path": path.display().to_string(), "guid": guid }))
            .collect();
        output.write_table(&file, &fields, fmus, &[])
    })
}

/// `cosim.csv(file, column)`: a table {t = ..., v = ...} for `sys:input`.
pub fn csv_function(lua: &Lua) -> mlua::Result<mlua::Function> {
    lua.create_function(|lua, (path, column): (String, String)| {
        let (t, v) = Table::read(Path::new(&path)).and_then(|t| t.column(&column)).map_err(|e| lua_error(lua, e))?;
        let table = lua.create_table()?;
        table.set("t", t)?;
        table.set("v", v)?;
        Ok(table)
    })
}
