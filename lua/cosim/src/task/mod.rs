//! The task contract every sweep backend uses: `cosim run SCRIPT.lua --params JSON
//! --output DIR`. A task is the script with its params; its results land in
//! `DIR/<key>-<content>`, where key hashes the script and params and content adds the
//! digests of every FMU file the run opened. The folder is assembled aside
//! (`DIR/.staging-...`) and renamed into place whole, with `meta.json` and, last,
//! `_SUCCESS` inside: a done task is found again and not rerun, a failed or killed one
//! never looks done, and two workers running the same task cannot leave a mixed folder
//! (the second rename finds the first's folder and drops its own).

use crate::script::{run_with, Context, Output};
use serde_json::{json, Map, Value};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

pub struct Task {
    pub script: PathBuf,
    pub params: Map<String, Value>,
    pub output: PathBuf,
    pub args: Vec<String>,
}

/// How a task ended.
pub enum Outcome {
    /// Its results are in this folder now.
    Done(PathBuf),
    /// It had been done before (by this or another worker): nothing was run.
    AlreadyDone(PathBuf),
    /// It failed: its error, and the folder holding meta.json.
    Failed(String, PathBuf),
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn sha256_file(path: &Path) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(hex(&Sha256::digest(&bytes)))
}

fn now() -> f64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0.0, |d| d.as_secs_f64())
}

/// The task's key: the script's bytes, its params (keys sorted, as serde_json's map
/// keeps them) and its arguments.
fn key(script: &[u8], task: &Task) -> String {
    let mut hash = Sha256::new();
    hash.update(script);
    hash.update([0]);
    hash.update(Value::Object(task.params.clone()).to_string());
    for arg in &task.args {
        hash.update([0]);
        hash.update(arg);
    }
    hex(&hash.finalize())[..16].to_string()
}

/// The task's done folder, if it has one.
pub fn find_done(task: &Task) -> Result<Option<PathBuf>, String> {
    let script = std::fs::read(&task.script).map_err(|e| format!("{}: {e}", task.script.display()))?;
    Ok(done_folder(&task.output, &key(&script, task)))
}

/// Asks the kernel to kill this process when its parent ends, and ends now if the
/// parent is already gone.
pub fn exit_with_parent() {
    #[cfg(target_os = "linux")]
    // SAFETY: prctl with an integer argument; getppid cannot fail.
    unsafe {
        let parent = libc::getppid();
        libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL as libc::c_ulong);
        // Gone before or during the call: re-parented to init (or a subreaper).
        if parent == 1 || libc::getppid() != parent {
            std::process::exit(1);
        }
    }
}

/// A done folder of this task whose recorded FMU files still have their digests.
fn done_folder(output: &Path, key: &str) -> Option<PathBuf> {
    let entries = std::fs::read_dir(output).ok()?;
    entries.filter_map(Result::ok).map(|e| e.path()).find(|dir| {
        let name = dir.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if !name.starts_with(&format!("{key}-")) || !dir.join("_SUCCESS").is_file() {
            return false;
        }
        let Ok(meta) = std::fs::read_to_string(dir.join("meta.json")) else { return false };
        let Ok(meta) = serde_json::from_str::<Value>(&meta) else { return false };
        meta["fmus"].as_array().is_some_and(|fmus| {
            fmus.iter().all(|f| {
                let path = f["path"].as_str().map(PathBuf::from);
                path.is_some_and(|p| sha256_file(&p).ok().as_deref() == f["sha256"].as_str())
            })
        })
    })
}

/// Points the process's stderr at `file` while `f` runs (what the FMUs and the script
/// print goes into the task's record), then back.
fn capturing_stderr<T>(file: &Path, f: impl FnOnce() -> T) -> (T, String) {
    use std::os::fd::AsRawFd;
    let log = std::fs::File::create(file);
    // SAFETY: plain descriptor calls; fd 2 is restored before returning.
    let saved = unsafe { libc::dup(2) };
    if let (Ok(log), true) = (&log, saved >= 0) {
        // SAFETY: plain descriptor calls on descriptors this process owns.
        unsafe { libc::dup2(log.as_raw_fd(), 2) };
    }
    let value = f();
    if saved >= 0 {
        // SAFETY: plain descriptor calls on descriptors this process owns.
        unsafe {
            libc::dup2(saved, 2);
            libc::close(saved);
        }
    }
    let text = std::fs::read(file).map(|b| String::from_utf8_lossy(&b).into_owned()).unwrap_or_default();
    (value, text)
}

/// The last 64 KiB of a text, at a character boundary.
fn tail(text: &str) -> &str {
    let mut start = text.len().saturating_sub(64 << 10);
    while !text.is_char_boundary(start) {
        start += 1;
    }
    &text[start..]
}

pub fn run(task: &Task) -> Result<Outcome, String> {
    let script = std::fs::read(&task.script).map_err(|e| format!("{}: {e}", task.script.display()))?;
    let key = key(&script, task);
    std::fs::create_dir_all(&task.output).map_err(|e| format!("{}: {e}", task.output.display()))?;
    if let Some(done) = done_folder(&task.output, &key) {
        return Ok(Outcome::AlreadyDone(done));
    }
    let started = now();
    let staging = task.output.join(format!(".staging-{key}-{}-{}", std::process::id(), (started * 1e6) as u64));
    std::fs::create_dir_all(&staging).map_err(|e| format!("{}: {e}", staging.display()))?;
    let context = Context {
        output: Output { dir: staging.clone(), params: std::sync::Arc::new(task.params.clone()) },
        args: task.args.clone(),
        script: Some(task.script.clone()),
        worker: false,
    };
    let (result, stderr) = capturing_stderr(&staging.join("stderr.log"), || run_with(&context));
    let ended = now();
    let mut fmus = Vec::new();
    let mut digests = Sha256::new();
    digests.update(&key);
    for (path, guid) in fmi_import::opened_fmus() {
        let sha256 = sha256_file(&path)?;
        digests.update(&sha256);
        fmus.push(json!({ "path": path.display().to_string(), "guid": guid, "sha256": sha256 }));
    }
    let content = hex(&digests.finalize())[..16].to_string();
    let mut meta = json!({
        "script": task.script.display().to_string(),
        "script_sha256": hex(&Sha256::digest(&script)),
        "params": Value::Object(task.params.clone()),
        "args": task.args,
        "fmus": fmus,
        "cosim_version": env!("CARGO_PKG_VERSION"),
        "start_time": started,
        "end_time": ended,
        "wall_time": ended - started,
        "status": if result.is_ok() { "success" } else { "failed" },
    });
    if let Err(e) = &result {
        meta["error"] = Value::String(e.clone());
        meta["stderr"] = Value::String(tail(&stderr).to_string());
    }
    let write = |name: &str, text: &str| -> Result<(), String> {
        let aside = staging.join(format!(".{name}.partial"));
        std::fs::write(&aside, text).map_err(|e| format!("{}: {e}", aside.display()))?;
        std::fs::rename(&aside, staging.join(name)).map_err(|e| format!("{name}: {e}"))
    };
    write("meta.json", &serde_json::to_string_pretty(&meta).expect("JSON values serialize"))?;
    let (final_name, outcome) = match result {
        Ok(()) => {
            write("_SUCCESS", "")?;
            (format!("{key}-{content}"), None)
        }
        Err(e) => (format!("{key}-failed-{}", (started * 1e6) as u64), Some(e)),
    };
    let target = task.output.join(&final_name);
    if let Err(e) = std::fs::rename(&staging, &target) {
        let _ = std::fs::remove_dir_all(&staging);
        // Another worker finished the same task first: its folder stands.
        if target.join("_SUCCESS").is_file() {
            return Ok(Outcome::AlreadyDone(target));
        }
        return Err(format!("{}: {e}", target.display()));
    }
    Ok(match outcome {
        None => Outcome::Done(target),
        Some(e) => Outcome::Failed(e, target),
    })
}
