//! `cosim.parallel{ jobs = {...}, workers = n }`: re-runs the script once per job on
//! worker threads, each in its own Lua state with its own FMU instances and
//! `cosim.job` set; returns what each run returned, in job order.

use super::{register, runtime, Context};
use mlua::{Lua, Table, Value as LuaValue};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// A value that crosses between Lua states (jobs and results of `cosim.parallel`),
/// keeping its Lua type.
#[derive(Clone, Debug)]
enum Scalar {
    Integer(i64),
    Number(f64),
    Text(String),
    Flag(bool),
}

/// A key that crosses between Lua states: "01" stays a string, 1 an integer.
#[derive(Clone, Debug)]
enum Key {
    Index(i64),
    Name(String),
}

type Record = Vec<(Key, Scalar)>;

fn to_record(t: &Table) -> mlua::Result<Record> {
    let mut out = Vec::new();
    for pair in t.pairs::<LuaValue, LuaValue>() {
        let (k, v) = pair?;
        let key = match k {
            LuaValue::String(s) => Key::Name(s.to_str()?.to_string()),
            LuaValue::Integer(i) => Key::Index(i),
            other => return Err(runtime(format!("keys must be strings or integers, not {}", other.type_name()))),
        };
        let value = match v {
            LuaValue::Integer(i) => Scalar::Integer(i),
            LuaValue::Number(x) => Scalar::Number(x),
            LuaValue::String(s) => Scalar::Text(s.to_str()?.to_string()),
            LuaValue::Boolean(b) => Scalar::Flag(b),
            other => {
                let key = match &key {
                    Key::Index(i) => i.to_string(),
                    Key::Name(n) => n.clone(),
                };
                return Err(runtime(format!(
                    "'{key}': only numbers, strings and booleans cross workers, not {}",
                    other.type_name()
                )));
            }
        };
        out.push((key, value));
    }
    Ok(out)
}

fn from_record(lua: &Lua, r: &Record) -> mlua::Result<Table> {
    let t = lua.create_table()?;
    for (k, v) in r {
        let key = match k {
            Key::Index(i) => LuaValue::Integer(*i),
            Key::Name(n) => LuaValue::String(lua.create_string(n)?),
        };
        match v {
            Scalar::Integer(i) => t.set(key, *i)?,
            Scalar::Number(x) => t.set(key, *x)?,
            Scalar::Text(s) => t.set(key, s.as_str())?,
            Scalar::Flag(b) => t.set(key, *b)?,
        }
    }
    Ok(t)
}

/// The function `cosim.parallel` for the script of `context`.
pub fn function(lua: &Lua, context: &Context) -> mlua::Result<mlua::Function> {
    let in_worker = context.worker;
    let worker = Context { worker: true, ..context.clone() };
    lua.create_function(move |lua, spec: Table| {
        if in_worker {
            // Each worker would start workers of its own, without end.
            return Err(runtime(
                "cosim.parallel was called from one of its workers: guard the script's sweep with \
                 `if cosim.job then ... return ... end`",
            ));
        }
        let jobs: Vec<Record> = spec
            .get::<Table>("jobs")?
            .sequence_values::<Table>()
            .map(|t| t.and_then(|t| to_record(&t)))
            .collect::<mlua::Result<_>>()?;
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let workers = spec.get::<Option<usize>>("workers")?.unwrap_or(cores);
        let results = lua.create_table()?;
        for (k, r) in parallel(&worker, jobs, workers).into_iter().enumerate() {
            let r = r.map_err(|e| runtime(format!("parallel job {}: {e}", k + 1)))?;
            results.set(k + 1, from_record(lua, &r)?)?;
        }
        Ok(results)
    })
}

/// Runs the worker's script once per job on `workers` threads.
fn parallel(worker: &Context, jobs: Vec<Record>, workers: usize) -> Vec<Result<Record, String>> {
    let next = AtomicUsize::new(0);
    let results = Mutex::new(vec![None; jobs.len()]);
    std::thread::scope(|scope| {
        for _ in 0..workers.max(1).min(jobs.len().max(1)) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(job) = jobs.get(k) else { break };
                let outcome = run_job(worker, job);
                results.lock().unwrap()[k] = Some(outcome);
            });
        }
    });
    results.into_inner().unwrap().into_iter().map(|r| r.unwrap_or_else(|| Err("job did not run".into()))).collect()
}

fn run_job(worker: &Context, job: &Record) -> Result<Record, String> {
    let script = worker.script.as_ref().expect("cosim.parallel exists only for a script");
    let lua = Lua::new();
    let setup = || -> mlua::Result<()> {
        register(&lua, worker)?;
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
