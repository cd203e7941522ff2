//! The Lua API (lua/README.md): the `cosim` table and what its functions return.
//! One file per method group: [`system`] (cosim.system and its methods), [`trial`]
//! (what a trial offers), [`simulate`] (cosim.simulate), [`signals`] (cosim.sine and the
//! other sources), [`parallel`]
//! (cosim.parallel and its workers), [`figures`] (cosim.plot, cosim.heatmap),
//! [`files`] (the output folder, cosim.csv, cosim.write_table).

mod figures;
mod files;
mod parallel;
mod signals;
mod simulate;
mod system;
mod trial;

pub use files::Output;

use mlua::{Lua, Table};
use std::path::{Path, PathBuf};

/// What a Lua state runs for: a script, in the main process or as one of
/// `cosim.parallel`'s workers.
#[derive(Clone)]
pub struct Context {
    pub output: Output,
    pub args: Vec<String>,
    /// The running script, which `cosim.parallel` re-runs in its workers.
    pub script: Option<PathBuf>,
    /// A worker of `cosim.parallel`: no progress bar (the main script has the terminal).
    pub worker: bool,
}

/// An engine or importer error as a Lua error, naming the script's file:line that
/// made the request (the innermost Lua function on the stack).
fn lua_error(lua: &Lua, e: fmi_import::Error) -> mlua::Error {
    let location = lua.inspect_stack(1).and_then(|frame| {
        let line = frame.curr_line();
        let source = frame.source().short_src?.into_owned();
        (line > 0).then(|| format!("{source}:{line}"))
    });
    let e = match location {
        Some(location) => e.from_script(location),
        None => e,
    };
    mlua::Error::RuntimeError(e.to_string())
}

fn runtime(message: impl Into<String>) -> mlua::Error {
    mlua::Error::RuntimeError(message.into())
}

/// Registers the `cosim` table (and `arg`) in `lua`.
pub fn register(lua: &Lua, context: &Context) -> mlua::Result<()> {
    let cosim = lua.create_table()?;
    if let Some(script) = &context.script {
        module_path(lua, script)?;
        cosim.set("parallel", parallel::function(lua, context)?)?;
    }
    cosim.set("system", system::constructor(lua, context)?)?;
    cosim.set("ssp", system::ssp_constructor(lua, context)?)?;
    cosim.set("simulate", simulate::function(lua, &context.output)?)?;
    figures::register(lua, &cosim, &context.output)?;
    signals::register(lua, &cosim)?;
    cosim.set("csv", files::csv_function(lua)?)?;
    cosim.set("convergence", trial::convergence_function(lua)?)?;
    cosim.set("write_table", files::write_table_function(lua, &context.output)?)?;
    cosim.set("params", params_table(lua, &context.output.params)?)?;
    cosim.set("output", context.output.dir.display().to_string())?;
    cosim.set("args", lua.create_sequence_from(context.args.iter().cloned())?)?;
    lua.globals().set("cosim", cosim)?;
    lua.globals().set("arg", lua.create_sequence_from(context.args.iter().cloned())?)?;
    Ok(())
}

/// A task's params as a Lua table of numbers (integers kept), strings and booleans.
fn params_table(lua: &Lua, params: &serde_json::Map<String, serde_json::Value>) -> mlua::Result<Table> {
    use serde_json::Value as Json;
    let table = lua.create_table()?;
    for (name, value) in params {
        match value {
            Json::Bool(b) => table.set(name.as_str(), *b)?,
            Json::Number(n) if n.is_i64() => table.set(name.as_str(), n.as_i64())?,
            Json::Number(n) => table.set(name.as_str(), n.as_f64())?,
            Json::String(text) => table.set(name.as_str(), text.as_str())?,
            other => {
                return Err(runtime(format!("param '{name}' is {other}: params are numbers, strings or booleans")))
            }
        }
    }
    Ok(table)
}

/// `require` finds modules beside the script and in its lib/ folder.
fn module_path(lua: &Lua, script: &Path) -> mlua::Result<()> {
    let dir = script.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let package: Table = lua.globals().get("package")?;
    let path: String = package.get("path")?;
    let here = dir.display();
    package.set("path", format!("{here}/?.lua;{here}/lib/?.lua;{path}"))
}

/// Runs a script file; errors carry the file and line.
pub fn run_file(script: &Path, output: Output, args: &[String]) -> Result<(), String> {
    let context = Context { output, args: args.to_vec(), script: Some(script.to_path_buf()), worker: false };
    run_with(&context)
}

/// Runs the context's script.
pub fn run_with(context: &Context) -> Result<(), String> {
    let script = context.script.as_ref().ok_or("no script to run")?;
    let code = std::fs::read_to_string(script).map_err(|e| format!("{}: {e}", script.display()))?;
    let dir = &context.output.dir;
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let lua = Lua::new();
    register(&lua, context).map_err(|e| e.to_string())?;
    lua.load(&code).set_name(format!("@{}", script.display())).exec().map_err(|e| e.to_string())
}
