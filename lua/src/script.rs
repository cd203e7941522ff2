//! The Lua API: `cosim.system{...}` returns a system with methods to add FMUs, set
//! values, connect, feed inputs, record and run trials. See lua/README.md.

use crate::engine::{summarize, System, Trial};
use crate::plot::{heat_map, line_plot, HeatMap, LinePlot, Series};
use crate::signal::{Expr, Signal, Source};
use fmi2_import::description::Value;
use mlua::{Lua, MultiValue, Table, UserData, UserDataMethods, Value as LuaValue};
use std::io::IsTerminal;
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

fn lua_error(e: fmi2_import::Error) -> mlua::Error {
    mlua::Error::RuntimeError(e.message)
}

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
            return Err(mlua::Error::RuntimeError(format!(
                "'{relative}': results are written below the output folder; give a relative path without '..'"
            )));
        }
        let full = self.dir.join(p);
        if let Some(parent) = full.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| mlua::Error::RuntimeError(format!("{}: {e}", parent.display())))?;
        }
        Ok(full)
    }
}

struct LuaSystem {
    system: System,
    output: Output,
}

/// A finished trial's results, shared with Lua.
#[derive(Clone)]
struct LuaTrial {
    trial: Arc<Trial>,
    number: usize,
    output: Output,
}

fn to_value(v: &LuaValue) -> mlua::Result<Value> {
    Ok(match v {
        LuaValue::Boolean(b) => Value::Boolean(*b),
        LuaValue::Integer(i) => Value::Integer(
            i32::try_from(*i).map_err(|_| mlua::Error::RuntimeError(format!("{i} does not fit an FMI Integer")))?,
        ),
        LuaValue::Number(x) => Value::Real(*x),
        LuaValue::String(s) => Value::String(s.to_str()?.to_string()),
        other => return Err(mlua::Error::RuntimeError(format!("cannot set a {} as an FMI value", other.type_name()))),
    })
}

fn signal(v: LuaValue) -> mlua::Result<Signal> {
    match v {
        LuaValue::Integer(_) | LuaValue::Number(_) | LuaValue::Boolean(_) => Ok(Signal::Constant(signal_value(&v)?)),
        LuaValue::Function(f) => Ok(Signal::Function(Box::new(move |t| {
            let value = f.call::<LuaValue>(t).map_err(|e| fmi2_import::Error::new(e.to_string()))?;
            signal_value(&value).map_err(|e| fmi2_import::Error::new(e.to_string()))
        }))),
        LuaValue::Table(t) => {
            let times: Vec<f64> = t.get::<Vec<f64>>("t")?;
            let values: Vec<f64> =
                t.get::<Vec<LuaValue>>("v")?.iter().map(signal_value).collect::<mlua::Result<_>>()?;
            Signal::table(times, values).map_err(lua_error)
        }
        LuaValue::UserData(u) if u.is::<LuaSignal>() => Ok(Signal::Expression(u.borrow::<LuaSignal>()?.0.clone())),
        other => Err(mlua::Error::RuntimeError(format!(
            "an input is a number, a function of time, a table {{t = {{...}}, v = {{...}}}} or a cosim signal \
             (cosim.sine{{...}} and the like), not a {}",
            other.type_name()
        ))),
    }
}

/// A signal's value from Lua: a number, or a boolean (true is 1) for Boolean inputs.
fn signal_value(v: &LuaValue) -> mlua::Result<f64> {
    match v {
        LuaValue::Integer(i) => Ok(*i as f64),
        LuaValue::Number(x) => Ok(*x),
        LuaValue::Boolean(b) => Ok(if *b { 1.0 } else { 0.0 }),
        other => Err(mlua::Error::RuntimeError(format!(
            "a signal's value is a number or a boolean, not a {}",
            other.type_name()
        ))),
    }
}

/// A signal expression in Lua: built by cosim.sine, cosine, step and ramp, combined
/// with numbers and other signals by + - * / and unary -, callable as s(t).
#[derive(Clone)]
struct LuaSignal(Expr);

/// A number or a signal as an operand of signal arithmetic.
fn operand(v: LuaValue) -> mlua::Result<Box<Expr>> {
    match v {
        LuaValue::Integer(_) | LuaValue::Number(_) => Ok(Box::new(Expr::Constant(signal_value(&v)?))),
        LuaValue::UserData(u) if u.is::<LuaSignal>() => Ok(Box::new(u.borrow::<LuaSignal>()?.0.clone())),
        other => Err(mlua::Error::RuntimeError(format!(
            "signal arithmetic takes numbers and signals, not a {}",
            other.type_name()
        ))),
    }
}

impl UserData for LuaSignal {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        use mlua::MetaMethod;
        type Combine = fn(Box<Expr>, Box<Expr>) -> Expr;
        let operators: [(MetaMethod, Combine); 4] = [
            (MetaMethod::Add, Expr::Sum),
            (MetaMethod::Sub, Expr::Difference),
            (MetaMethod::Mul, Expr::Product),
            (MetaMethod::Div, Expr::Quotient),
        ];
        for (method, combine) in operators {
            methods.add_meta_function(method, move |_, (a, b): (LuaValue, LuaValue)| {
                Ok(LuaSignal(combine(operand(a)?, operand(b)?)))
            });
        }
        methods.add_meta_method(MetaMethod::Unm, |_, this, ()| Ok(LuaSignal(Expr::Negation(Box::new(this.0.clone())))));
        methods.add_meta_method(MetaMethod::Call, |_, this, t: f64| Ok(this.0.at(t)));
    }
}

/// The constructor cosim.<name>{...} of a standard source: `shape` reads the source's
/// own parameters from the option table, which may also give `offset` and `start`;
/// any other key is an error (a misspelt parameter must not silently default).
fn source_constructor(
    lua: &Lua,
    name: &'static str,
    keys: &'static [&'static str],
    shape: fn(&dyn Fn(&str, f64) -> mlua::Result<f64>) -> mlua::Result<Source>,
) -> mlua::Result<mlua::Function> {
    lua.create_function(move |lua, options: Option<Table>| {
        let options = match options {
            Some(table) => table,
            None => lua.create_table()?,
        };
        for pair in options.pairs::<LuaValue, LuaValue>() {
            let (key, _) = pair?;
            let known = key.as_str().is_some_and(|k| keys.contains(&&*k) || ["offset", "start"].contains(&&*k));
            if !known {
                let shown = key.as_str().map_or_else(|| format!("a {} key", key.type_name()), |k| format!("'{k}'"));
                return Err(mlua::Error::RuntimeError(format!(
                    "cosim.{name}: unknown parameter {shown}; it takes {}, offset and start",
                    keys.join(", ")
                )));
            }
        }
        let get =
            |key: &str, default: f64| -> mlua::Result<f64> { Ok(options.get::<Option<f64>>(key)?.unwrap_or(default)) };
        let source = shape(&get)?;
        let expr = Expr::source(source, get("offset", 0.0)?, get("start", 0.0)?)
            .map_err(|e| mlua::Error::RuntimeError(format!("cosim.{name}: {}", e.message)))?;
        Ok(LuaSignal(expr))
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
            other => {
                return Err(mlua::Error::RuntimeError(format!("expected variable names, got a {}", other.type_name())))
            }
        }
    }
    Ok(out)
}

impl UserData for LuaSystem {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method_mut("add", |_, this, (name, path): (String, String)| {
            this.system.add_unit(&name, Path::new(&path)).map_err(lua_error)?;
            Ok(())
        });
        methods.add_method_mut("set", |_, this, (target, value): (LuaValue, Option<LuaValue>)| match (target, value) {
            (LuaValue::String(name), Some(v)) => this.system.set(&name.to_str()?, to_value(&v)?).map_err(lua_error),
            (LuaValue::Table(t), None) => {
                for pair in t.pairs::<String, LuaValue>() {
                    let (name, v) = pair?;
                    this.system.set(&name, to_value(&v)?).map_err(lua_error)?;
                }
                Ok(())
            }
            _ => Err(mlua::Error::RuntimeError(
                "set(\"instance.variable\", value) or set{[\"instance.variable\"] = value, ...}".into(),
            )),
        });
        methods.add_method_mut("connect", |_, this, (from, to): (String, String)| {
            this.system.connect(&from, &to).map_err(lua_error)
        });
        methods.add_method_mut("input", |_, this, (to, source): (String, LuaValue)| {
            this.system.input(&to, signal(source)?).map_err(lua_error)
        });
        methods.add_method_mut("record", |_, this, args: MultiValue| {
            for n in names(args)? {
                this.system.record(&n).map_err(lua_error)?;
            }
            Ok(())
        });
        methods.add_method_mut("run", |_, this, ()| {
            let trial = this.system.run_trial().map_err(lua_error)?.clone();
            Ok(LuaTrial { trial: Arc::new(trial), number: this.system.trials.len(), output: this.output.clone() })
        });
        methods.add_method_mut("initialize", |_, this, ()| this.system.initialize().map_err(lua_error));
        methods.add_method_mut("step_until", |_, this, t: f64| this.system.step_until(t).map_err(lua_error));
        methods.add_method("time", |_, this, ()| Ok(this.system.time()));
        methods.add_method_mut("finish", |_, this, ()| {
            let trial = this.system.finish().map_err(lua_error)?.clone();
            Ok(LuaTrial { trial: Arc::new(trial), number: this.system.trials.len(), output: this.output.clone() })
        });
        methods.add_method_mut("save_state", |_, this, ()| this.system.save_state().map_err(lua_error));
        methods.add_method_mut("restore_state", |_, this, handle: usize| {
            this.system.restore_state(handle).map_err(lua_error)
        });
        methods.add_method("trial", |_, this, k: usize| {
            let trial = this.system.trials.get(k.wrapping_sub(1)).ok_or_else(|| {
                mlua::Error::RuntimeError(format!("trial {k} does not exist ({} run so far)", this.system.trials.len()))
            })?;
            Ok(LuaTrial { trial: Arc::new(trial.clone()), number: k, output: this.output.clone() })
        });
        methods.add_method("trials", |_, this, ()| Ok(this.system.trials.len()));
        methods.add_method_mut("get", |_, this, name: String| {
            let v = this.system.resolve(&name).map_err(lua_error)?;
            if this.system.units[v.unit].instance.is_none() {
                return Err(mlua::Error::RuntimeError(format!("'{name}': the system has not run yet")));
            }
            this.system.read(&v).map_err(lua_error)
        });
    }
}

impl UserData for LuaTrial {
    fn add_methods<M: UserDataMethods<Self>>(methods: &mut M) {
        methods.add_method("number", |_, this, ()| Ok(this.number));
        methods.add_method("column", |lua, this, name: String| {
            let c = this
                .trial
                .column(&name)
                .ok_or_else(|| mlua::Error::RuntimeError(format!("'{name}' was not recorded")))?;
            lua.create_sequence_from(c.iter().copied())
        });
        methods.add_method("summary", |lua, this, name: String| {
            let c = this
                .trial
                .column(&name)
                .ok_or_else(|| mlua::Error::RuntimeError(format!("'{name}' was not recorded")))?;
            let s = summarize(c);
            let t = lua.create_table()?;
            t.set("max_abs", s.max_abs)?;
            t.set("rms", s.rms)?;
            t.set("final", s.final_value)?;
            Ok(t)
        });
        methods.add_method("csv", |_, this, path: String| {
            let full = this.output.path(&path)?;
            std::fs::write(&full, this.trial.to_csv())
                .map_err(|e| mlua::Error::RuntimeError(format!("{}: {e}", full.display())))?;
            Ok(full.display().to_string())
        });
    }
}

/// A value that crosses between Lua states (jobs and results of `cosim.parallel`).
#[derive(Clone, Debug)]
enum Scalar {
    Number(f64),
    Text(String),
    Flag(bool),
}

type Record = Vec<(String, Scalar)>;

fn to_record(t: &Table) -> mlua::Result<Record> {
    let mut out = Vec::new();
    for pair in t.pairs::<LuaValue, LuaValue>() {
        let (k, v) = pair?;
        let key = match k {
            LuaValue::String(s) => s.to_str()?.to_string(),
            LuaValue::Integer(i) => i.to_string(),
            other => {
                return Err(mlua::Error::RuntimeError(format!(
                    "keys must be strings or integers, not {}",
                    other.type_name()
                )))
            }
        };
        let value = match v {
            LuaValue::Integer(i) => Scalar::Number(i as f64),
            LuaValue::Number(x) => Scalar::Number(x),
            LuaValue::String(s) => Scalar::Text(s.to_str()?.to_string()),
            LuaValue::Boolean(b) => Scalar::Flag(b),
            other => {
                return Err(mlua::Error::RuntimeError(format!(
                    "'{key}': only numbers, strings and booleans cross workers, not {}",
                    other.type_name()
                )))
            }
        };
        out.push((key, value));
    }
    Ok(out)
}

fn from_record(lua: &Lua, r: &Record) -> mlua::Result<Table> {
    let t = lua.create_table()?;
    for (k, v) in r {
        let key: LuaValue = match k.parse::<i64>() {
            Ok(i) => LuaValue::Integer(i),
            Err(_) => LuaValue::String(lua.create_string(k)?),
        };
        match v {
            Scalar::Number(x) => t.set(key, *x)?,
            Scalar::Text(s) => t.set(key, s.as_str())?,
            Scalar::Flag(b) => t.set(key, *b)?,
        }
    }
    Ok(t)
}

/// Runs `script` once per job on `workers` threads, each run in its own Lua state
/// with its own FMU instances and `cosim.job` set; returns what each run returned.
fn parallel(
    script: &Path,
    output: &Output,
    args: &[String],
    jobs: Vec<Record>,
    workers: usize,
) -> Vec<Result<Record, String>> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results = std::sync::Mutex::new(vec![None; jobs.len()]);
    std::thread::scope(|scope| {
        for _ in 0..workers.max(1).min(jobs.len().max(1)) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(job) = jobs.get(k) else { break };
                let outcome = run_job(script, output, args, job);
                results.lock().unwrap()[k] = Some(outcome);
            });
        }
    });
    results.into_inner().unwrap().into_iter().map(|r| r.unwrap_or_else(|| Err("job did not run".into()))).collect()
}

fn run_job(script: &Path, output: &Output, args: &[String], job: &Record) -> Result<Record, String> {
    let lua = Lua::new();
    let setup = || -> mlua::Result<()> {
        register(&lua, output.clone(), args, Some(script))?;
        let cosim: Table = lua.globals().get("cosim")?;
        cosim.set("job", from_record(&lua, job)?)?;
        Ok(())
    };
    setup().map_err(|e| e.to_string())?;
    let code = std::fs::read_to_string(script).map_err(|e| format!("{}: {e}", script.display()))?;
    let returned: Option<Table> =
        lua.load(&code).set_name(format!("@{}", script.display())).eval().map_err(|e| e.to_string())?;
    returned.map(|t| to_record(&t).map_err(|e| e.to_string())).unwrap_or_else(|| Ok(Vec::new()))
}

/// Registers the `cosim` table in `lua`; `script` is the running script's path, which
/// `cosim.parallel` re-runs in its workers.
pub fn register(lua: &Lua, output: Output, args: &[String], script: Option<&Path>) -> mlua::Result<()> {
    let cosim = lua.create_table()?;
    if let Some(script) = script {
        // `require` finds modules beside the script and in its lib/ folder.
        let dir = script.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let package: Table = lua.globals().get("package")?;
        let path: String = package.get("path")?;
        let here = dir.display();
        package.set("path", format!("{here}/?.lua;{here}/lib/?.lua;{path}"))?;
        let (script, out, args_owned) = (script.to_path_buf(), output.clone(), args.to_vec());
        cosim.set(
            "parallel",
            lua.create_function(move |lua, spec: Table| {
                let jobs: Vec<Record> = spec
                    .get::<Table>("jobs")?
                    .sequence_values::<Table>()
                    .map(|t| t.and_then(|t| to_record(&t)))
                    .collect::<mlua::Result<_>>()?;
                let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
                let workers = spec.get::<Option<usize>>("workers")?.unwrap_or(cores);
                let results = lua.create_table()?;
                for (k, r) in parallel(&script, &out, &args_owned, jobs, workers).into_iter().enumerate() {
                    let r = r.map_err(|e| mlua::Error::RuntimeError(format!("parallel job {}: {e}", k + 1)))?;
                    results.set(k + 1, from_record(lua, &r)?)?;
                }
                Ok(results)
            })?,
        )?;
    }
    let out = output.clone();
    let in_worker = std::thread::current().name() != Some("main");
    cosim.set(
        "system",
        lua.create_function(move |_, options: Option<Table>| {
            let get = |key: &str, default: f64| -> mlua::Result<f64> {
                Ok(options.as_ref().map(|o| o.get::<Option<f64>>(key)).transpose()?.flatten().unwrap_or(default))
            };
            // `step` is a number, or a function of t for variable communication steps.
            let step_function = match options.as_ref().map(|o| o.get::<LuaValue>("step")).transpose()? {
                Some(LuaValue::Function(f)) => Some(f),
                _ => None,
            };
            let fixed = if step_function.is_some() { 1e-3 } else { get("step", 1e-3)? };
            let mut system = System::new(get("start", 0.0)?, get("stop", 1.0)?, fixed).map_err(lua_error)?;
            if let Some(f) = step_function {
                system.variable_step =
                    Some(Box::new(move |t| f.call::<f64>(t).map_err(|e| fmi2_import::Error::new(e.to_string()))));
            }
            if let Some(o) = &options {
                system.jacobi = o.get::<Option<bool>>("jacobi")?.unwrap_or(false);
                system.decimation = o.get::<Option<usize>>("decimation")?.unwrap_or(1).max(1);
            }
            if std::io::stderr().is_terminal() && !in_worker {
                system.progress = Some(progress_bar());
            }
            Ok(LuaSystem { system, output: out.clone() })
        })?,
    )?;
    let out = output.clone();
    cosim.set(
        "plot",
        lua.create_function(move |_, spec: Table| {
            let mut series = Vec::new();
            for s in spec.get::<Table>("series")?.sequence_values::<Table>() {
                let s = s?;
                series.push(Series {
                    name: text(&s, "name")?,
                    x: s.get("x")?,
                    y: s.get("y")?,
                    dashed: s.get::<Option<bool>>("dashed")?.unwrap_or(false),
                });
            }
            let plot = LinePlot {
                title: text(&spec, "title")?,
                xlabel: text(&spec, "xlabel")?,
                ylabel: text(&spec, "ylabel")?,
                log_y: spec.get::<Option<bool>>("log")?.unwrap_or(false),
                series,
            };
            write_figure(&out, &spec.get::<String>("file")?, &line_plot(&plot))
        })?,
    )?;
    let out = output.clone();
    cosim.set(
        "heatmap",
        lua.create_function(move |_, spec: Table| {
            let x: Vec<f64> = spec.get("x")?;
            let y: Vec<f64> = spec.get("y")?;
            let z: Vec<Vec<f64>> = spec.get("z")?;
            if x.is_empty() || y.is_empty() || z.len() != y.len() || z.iter().any(|row| row.len() != x.len()) {
                return Err(mlua::Error::RuntimeError("heatmap: z needs one row of #x values per y".into()));
            }
            let map = HeatMap {
                title: text(&spec, "title")?,
                xlabel: text(&spec, "xlabel")?,
                ylabel: text(&spec, "ylabel")?,
                colorbar_label: text(&spec, "label")?,
                x,
                y,
                z,
            };
            write_figure(&out, &spec.get::<String>("file")?, &heat_map(&map))
        })?,
    )?;
    cosim.set(
        "csv",
        lua.create_function(|lua, (path, column): (String, String)| {
            let (t, v) = read_csv_signal(Path::new(&path), &column).map_err(mlua::Error::RuntimeError)?;
            let table = lua.create_table()?;
            table.set("t", t)?;
            table.set("v", v)?;
            Ok(table)
        })?,
    )?;
    const WAVE: &[&str] = &["amplitude", "frequency", "phase"];
    type Get<'a> = &'a dyn Fn(&str, f64) -> mlua::Result<f64>;
    fn wave(get: Get) -> mlua::Result<[f64; 3]> {
        Ok([get("amplitude", 1.0)?, get("frequency", 1.0)?, get("phase", 0.0)?])
    }
    let sine = |get: Get| wave(get).map(|[amplitude, frequency, phase]| Source::Sine { amplitude, frequency, phase });
    let cosine =
        |get: Get| wave(get).map(|[amplitude, frequency, phase]| Source::Cosine { amplitude, frequency, phase });
    let step = |get: Get| Ok(Source::Step { height: get("height", 1.0)? });
    let ramp = |get: Get| Ok(Source::Ramp { height: get("height", 1.0)?, duration: get("duration", 1.0)? });
    cosim.set("sine", source_constructor(lua, "sine", WAVE, sine)?)?;
    cosim.set("cosine", source_constructor(lua, "cosine", WAVE, cosine)?)?;
    cosim.set("step", source_constructor(lua, "step", &["height"], step)?)?;
    cosim.set("ramp", source_constructor(lua, "ramp", &["height", "duration"], ramp)?)?;
    cosim.set("output", output.dir.display().to_string())?;
    cosim.set("args", lua.create_sequence_from(args.iter().cloned())?)?;
    lua.globals().set("cosim", cosim)?;
    lua.globals().set("arg", lua.create_sequence_from(args.iter().cloned())?)?;
    Ok(())
}

/// Runs a script file; errors carry the file and line.
pub fn run_file(script: &Path, output: Output, args: &[String]) -> Result<(), String> {
    let code = std::fs::read_to_string(script).map_err(|e| format!("{}: {e}", script.display()))?;
    std::fs::create_dir_all(&output.dir).map_err(|e| format!("{}: {e}", output.dir.display()))?;
    let lua = Lua::new();
    register(&lua, output, args, Some(script)).map_err(|e| e.to_string())?;
    lua.load(&code).set_name(format!("@{}", script.display())).exec().map_err(|e| e.to_string())
}

/// An optional text field of a figure's table, "" when absent.
fn text(table: &Table, key: &str) -> mlua::Result<String> {
    Ok(table.get::<Option<String>>(key)?.unwrap_or_default())
}

fn write_figure(output: &Output, file: &str, svg: &str) -> mlua::Result<String> {
    let path = output.path(file)?;
    std::fs::write(&path, svg).map_err(|e| mlua::Error::RuntimeError(format!("{}: {e}", path.display())))?;
    Ok(path.display().to_string())
}

/// A one-line progress bar on the terminal, redrawn at each percent.
fn progress_bar() -> Box<dyn FnMut(usize, usize)> {
    let mut shown = usize::MAX;
    Box::new(move |step, total| {
        let percent = step * 100 / total.max(1);
        if percent != shown {
            shown = percent;
            let filled = percent / 4;
            eprint!("\r[{}{}] {percent:3}%", "#".repeat(filled), " ".repeat(25 - filled));
            if step == total {
                eprint!("\r{}\r", " ".repeat(34));
            }
        }
    })
}

/// A signal from a CSV file with a header: the first column is time, `column` names
/// the values (the format cosim and fmpy write).
fn read_csv_signal(path: &Path, column: &str) -> Result<(Vec<f64>, Vec<f64>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines().enumerate();
    let (_, header) = lines.next().ok_or_else(|| format!("{}: empty file", path.display()))?;
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let k = names
        .iter()
        .position(|n| *n == column)
        .ok_or_else(|| format!("{}: no column '{column}' (columns: {})", path.display(), names.join(", ")))?;
    let (mut t, mut v) = (Vec::new(), Vec::new());
    for (n, line) in lines.filter(|(_, l)| !l.trim().is_empty()) {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let number = |i: usize| -> Result<f64, String> {
            cells
                .get(i)
                .and_then(|c| c.parse::<f64>().ok())
                .ok_or_else(|| format!("{}:{}: column {} is not a number", path.display(), n + 1, i + 1))
        };
        t.push(number(0)?);
        v.push(number(k)?);
    }
    Ok((t, v))
}
