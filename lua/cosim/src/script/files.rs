//! Files a script reads and writes: everything it writes goes below the output
//! folder; `cosim.csv` reads an input signal from a CSV file.

use super::{lua_error, runtime};
use crate::engine::table::Table;
use mlua::Lua;
use std::path::{Component, Path, PathBuf};

/// Where a script may write: everything goes under the output folder.
#[derive(Clone)]
pub struct Output {
    pub dir: PathBuf,
}

impl Output {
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
    pub fn write(&self, relative: &str, contents: &str) -> mlua::Result<String> {
        let path = self.path(relative)?;
        std::fs::write(&path, contents).map_err(|e| runtime(format!("{}: {e}", path.display())))?;
        Ok(path.display().to_string())
    }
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
