//! Files a script reads and writes: everything it writes goes below the output
//! folder; `cosim.csv` reads an input signal from a CSV file.

use super::runtime;
use mlua::Lua;
use std::path::{Component, Path, PathBuf};

/// Where a script may write: everything goes under the output folder.
#[derive(Clone)]
pub struct Output {
    pub dir: PathBuf,
}

impl Output {
    /// A path below the output folder; absolute paths and `..` are refused.
    pub fn path(&self, relative: &str) -> mlua::Result<PathBuf> {
        let p = Path::new(relative);
        if p.is_absolute() || p.components().any(|c| matches!(c, Component::ParentDir)) {
            return Err(runtime(format!(
                "'{relative}': results are written below the output folder; give a relative path without '..'"
            )));
        }
        let full = self.dir.join(p);
        if let Some(parent) = full.parent() {
            std::fs::create_dir_all(parent).map_err(|e| runtime(format!("{}: {e}", parent.display())))?;
        }
        Ok(full)
    }

    /// Writes `contents` below the output folder; returns the full path.
    pub fn write(&self, relative: &str, contents: &str) -> mlua::Result<String> {
        let path = self.path(relative)?;
        std::fs::write(&path, contents).map_err(|e| runtime(format!("{}: {e}", path.display())))?;
        Ok(path.display().to_string())
    }
}

/// `cosim.csv(file, column)`: a table {t = ..., v = ...} for `sys:input`.
pub fn csv_function(lua: &Lua) -> mlua::Result<mlua::Function> {
    lua.create_function(|lua, (path, column): (String, String)| {
        let (t, v) = read_csv_signal(Path::new(&path), &column).map_err(runtime)?;
        let table = lua.create_table()?;
        table.set("t", t)?;
        table.set("v", v)?;
        Ok(table)
    })
}

/// A cell without its surrounding blanks and quotes (the FMI cross-check files quote
/// their headers: `"time","u"`).
fn cell(text: &str) -> &str {
    let text = text.trim();
    text.strip_prefix('"').and_then(|t| t.strip_suffix('"')).unwrap_or(text)
}

/// A signal from a CSV file with a header: the first column is time, `column` names
/// the values (the format cosim and fmpy write); `true` and `false` are 1 and 0.
fn read_csv_signal(path: &Path, column: &str) -> Result<(Vec<f64>, Vec<f64>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines().enumerate();
    let (_, header) = lines.next().ok_or_else(|| format!("{}: empty file", path.display()))?;
    let names: Vec<&str> = header.split(',').map(cell).collect();
    let k = names
        .iter()
        .position(|n| *n == column)
        .ok_or_else(|| format!("{}: no column '{column}' (columns: {})", path.display(), names.join(", ")))?;
    let (mut t, mut v) = (Vec::new(), Vec::new());
    for (n, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').map(cell).collect();
        let number = |i: usize| -> Result<f64, String> {
            cells
                .get(i)
                .and_then(|c| match *c {
                    "true" => Some(1.0),
                    "false" => Some(0.0),
                    c => c.parse::<f64>().ok(),
                })
                .ok_or_else(|| format!("{}:{}: column {} is not a number", path.display(), n + 1, i + 1))
        };
        t.push(number(0)?);
        v.push(number(k)?);
    }
    Ok((t, v))
}
