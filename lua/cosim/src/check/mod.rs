//! `cosim check FMU`: a runtime compliance checker for any FMI 2.0 Co-Simulation FMU.
//!
//! Static checks (archive, modelDescription, exported functions) run in this process;
//! every runtime scenario runs in a child process (`cosim __check-scenario NAME FMU`),
//! so a crash, abort, hang or exit becomes a failure naming the signal and the last
//! FMI call, and never takes the checker down. Each finding names the part of the
//! standard it checks; findings that are policy beyond the standard are marked and
//! can be switched off with `--no-policy`.

use fmi2_import::binary::{Binary, CallbackFunctions, Status};
use fmi2_import::description::{Causality, ModelDescription, Type, Value, Variability};
use fmi2_import::instance::{Callbacks, Instance};
use fmi2_import::{archive, Fmu};
use std::ffi::CString;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::Arc;
use std::time::{Duration, Instant};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outcome {
    Pass,
    Fail,
    Skip,
}

#[derive(Debug, Clone)]
pub struct Finding {
    pub id: String,
    pub section: String,
    pub outcome: Outcome,
    pub policy: bool,
    pub detail: String,
}

/// What a child reports: `CALL name` before each FMI call, `RESULT outcome|policy|id|section|detail`.
fn report(id: &str, section: &str, outcome: Outcome, policy: bool, detail: &str) {
    let o = match outcome {
        Outcome::Pass => "PASS",
        Outcome::Fail => "FAIL",
        Outcome::Skip => "SKIP",
    };
    println!("RESULT\t{o}\t{}\t{id}\t{section}\t{}", policy as u8, detail.replace(['\t', '\n'], " "));
    let _ = std::io::stdout().flush();
}

/// Whether this process is a scenario child that reports each FMI call it makes.
static TRACE_CALLS: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Reports a check that passes when `ok`.
fn verdict(id: &str, section: &str, policy: bool, ok: bool, detail: &str) {
    report(id, section, if ok { Outcome::Pass } else { Outcome::Fail }, policy, detail);
}

fn calling(name: &str) {
    if TRACE_CALLS.load(std::sync::atomic::Ordering::Relaxed) {
        println!("CALL\t{name}");
        let _ = std::io::stdout().flush();
    }
}

const SCENARIOS: &[&str] = &[
    "platform",
    "normal_run",
    "reset",
    "interleaved",
    "instantiate_free_cycles",
    "fmu_state",
    "calling_sequence",
    "invalid_arguments",
    "instantiation",
    "logging",
    "nan_inputs",
    "out_of_range",
];

/// How long a scenario may take before it counts as hung: 60 s, or the seconds in
/// the environment variable COSIM_CHECK_TIMEOUT.
fn scenario_timeout() -> Duration {
    let seconds = std::env::var("COSIM_CHECK_TIMEOUT").ok().and_then(|s| s.parse::<f64>().ok()).filter(|s| *s > 0.0);
    Duration::from_secs_f64(seconds.unwrap_or(60.0))
}

pub struct Options {
    pub policy: bool,
}

/// Runs every check on one FMU.
pub fn check(path: &Path, options: &Options) -> Vec<Finding> {
    let mut findings = Vec::new();
    let mut add = |id: &str, section: &str, outcome: Outcome, detail: String| {
        findings.push(Finding { id: id.into(), section: section.into(), outcome, policy: false, detail })
    };
    let extracted = match archive::extract(path) {
        Ok(e) => {
            add("archive", "FMI 2.0 §2.3 (FMU distribution, zip)", Outcome::Pass, "extracts safely".into());
            e
        }
        Err(e) => {
            add("archive", "FMI 2.0 §2.3 (FMU distribution, zip)", Outcome::Fail, e.message);
            return findings;
        }
    };
    let md = match ModelDescription::read(&extracted.root().join("modelDescription.xml")) {
        Ok(md) => {
            add(
                "model_description",
                "FMI 2.0 §2.2 (modelDescription.xml rules)",
                Outcome::Pass,
                format!("{} variables", md.variables.len()),
            );
            md
        }
        Err(e) => {
            add("model_description", "FMI 2.0 §2.2 (modelDescription.xml rules)", Outcome::Fail, e.message);
            return findings;
        }
    };
    let lint = md.lint();
    add(
        "model_structure",
        "FMI 2.0 §2.2.8 (InitialUnknowns), §2.2.7 (names)",
        if lint.is_empty() { Outcome::Pass } else { Outcome::Fail },
        if lint.is_empty() { "InitialUnknowns complete, names clean".into() } else { lint.join("; ") },
    );
    let Some(cs) = md.co_simulation.clone() else {
        add("co_simulation", "FMI 2.0 §4.3 (CoSimulation element)", Outcome::Fail, "no CoSimulation element".into());
        return findings;
    };
    let library = extracted.root().join(format!("binaries/linux64/{}.so", cs.model_identifier));
    if !library.is_file() {
        add(
            "binary",
            "FMI 2.0 §2.3 (binaries/linux64/<modelIdentifier>.so)",
            Outcome::Fail,
            format!("binaries/linux64/{}.so is missing", cs.model_identifier),
        );
        return findings;
    }
    add("binary", "FMI 2.0 §2.3 (binaries/linux64/<modelIdentifier>.so)", Outcome::Pass, "present".into());
    match Binary::missing_functions(&library) {
        Ok(missing) if missing.is_empty() => add(
            "exports",
            "FMI 2.0 §2.1, §4.2 (all common and CS functions exported)",
            Outcome::Pass,
            "all 34 functions".into(),
        ),
        Ok(missing) => add(
            "exports",
            "FMI 2.0 §2.1, §4.2 (all common and CS functions exported)",
            Outcome::Fail,
            format!("missing: {}", missing.join(", ")),
        ),
        Err(e) => {
            // Nothing can run without the library: one failure, not one per scenario.
            add("exports", "FMI 2.0 §2.1, §4.2 (all common and CS functions exported)", Outcome::Fail, e.message);
            return findings;
        }
    }
    drop(extracted);
    for scenario in SCENARIOS {
        findings.extend(run_scenario(path, scenario));
    }
    if !options.policy {
        for f in findings.iter_mut().filter(|f| f.policy) {
            f.outcome = Outcome::Skip;
            f.detail = format!("policy check switched off ({})", f.detail);
        }
    }
    findings
}

/// Runs one scenario in a child process and collects its findings.
fn run_scenario(path: &Path, scenario: &str) -> Vec<Finding> {
    let exe = std::env::current_exe().expect("own executable");
    let mut child = match Command::new(exe)
        .args(["__check-scenario", scenario])
        .arg(path)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
    {
        Ok(c) => c,
        Err(e) => return vec![failure(scenario, &format!("cannot start the scenario process: {e}"))],
    };
    let stdout = child.stdout.take().unwrap();
    let (sender, receiver) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for line in BufReader::new(stdout).lines().map_while(Result::ok) {
            if sender.send(line).is_err() {
                break;
            }
        }
    });
    let started = Instant::now();
    let timeout = scenario_timeout();
    let (mut findings, mut last_call) = (Vec::new(), String::from("(none)"));
    loop {
        match receiver.recv_timeout(Duration::from_millis(50)) {
            Ok(line) => {
                let parts: Vec<&str> = line.splitn(6, '\t').collect();
                match parts.as_slice() {
                    ["CALL", name] => last_call = name.to_string(),
                    ["RESULT", o, policy, id, section, detail] => findings.push(Finding {
                        id: id.to_string(),
                        section: section.to_string(),
                        outcome: match *o {
                            "PASS" => Outcome::Pass,
                            "SKIP" => Outcome::Skip,
                            _ => Outcome::Fail,
                        },
                        policy: *policy == "1",
                        detail: detail.to_string(),
                    }),
                    _ => {}
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                if started.elapsed() > timeout {
                    let _ = child.kill();
                    let _ = child.wait();
                    findings.push(failure(
                        scenario,
                        &format!("hung for {} s; last FMI call: {last_call}", timeout.as_secs_f64()),
                    ));
                    return findings;
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    let status = child.wait();
    use std::os::unix::process::ExitStatusExt;
    match status {
        Ok(s) if s.success() => {}
        Ok(s) => {
            let how = match s.signal() {
                Some(sig) => format!("killed by signal {sig} ({})", signal_name(sig)),
                None => format!("exited with code {}", s.code().unwrap_or(-1)),
            };
            findings.push(failure(scenario, &format!("the FMU {how}; last FMI call: {last_call}")));
        }
        Err(e) => findings.push(failure(scenario, &format!("cannot wait for the scenario: {e}"))),
    }
    findings
}

fn signal_name(sig: i32) -> &'static str {
    match sig {
        libc::SIGSEGV => "SIGSEGV",
        libc::SIGABRT => "SIGABRT",
        libc::SIGBUS => "SIGBUS",
        libc::SIGFPE => "SIGFPE",
        libc::SIGILL => "SIGILL",
        libc::SIGKILL => "SIGKILL",
        _ => "signal",
    }
}

fn failure(scenario: &str, detail: &str) -> Finding {
    Finding {
        id: scenario.into(),
        section: "process isolation".into(),
        outcome: Outcome::Fail,
        policy: false,
        detail: detail.into(),
    }
}

// ------------------------------------------------------------------------------
// The child side: one scenario, reporting findings on stdout.
// ------------------------------------------------------------------------------

struct Subject {
    fmu: Fmu,
    path: std::path::PathBuf,
    step: f64,
    stop: f64,
}

impl Subject {
    fn md(&self) -> &ModelDescription {
        &self.fmu.description
    }

    fn instantiate(&self, name: &str) -> fmi2_import::Result<Instance> {
        calling("fmi2Instantiate");
        Instance::instantiate(Arc::clone(&self.fmu.binary), name, &self.md().guid, None, false, false)
    }

    /// Instantiated, set up, initialized.
    fn ready(&self, name: &str) -> fmi2_import::Result<Instance> {
        let mut inst = self.instantiate(name)?;
        calling("fmi2SetupExperiment");
        inst.setup_experiment(None, 0.0, None)?;
        calling("fmi2EnterInitializationMode");
        inst.enter_initialization_mode()?;
        calling("fmi2ExitInitializationMode");
        inst.exit_initialization_mode()?;
        Ok(inst)
    }

    fn real_outputs(&self) -> Vec<u32> {
        self.md()
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output && v.ty == Type::Real)
            .map(|v| v.value_reference)
            .collect()
    }

    fn real_inputs(&self) -> Vec<(u32, String)> {
        self.md()
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input && v.ty == Type::Real)
            .map(|v| (v.value_reference, v.name.clone()))
            .collect()
    }

    /// Sets the Real inputs for step `i` to a small signal, scaled by `scale`.
    fn set_inputs(&self, inst: &mut Instance, i: usize, scale: f64) -> fmi2_import::Result<()> {
        let inputs: Vec<u32> = self.real_inputs().iter().map(|(vr, _)| *vr).collect();
        if inputs.is_empty() {
            return Ok(());
        }
        let t = i as f64 * self.step;
        let values: Vec<f64> = (0..inputs.len()).map(|k| scale * 0.01 * ((k + 1) as f64 * t * 10.0).sin()).collect();
        calling("fmi2SetReal");
        inst.set_real(&inputs, &values)
    }

    /// Step `i`, then the Real outputs.
    fn step_and_read(&self, inst: &mut Instance, i: usize) -> fmi2_import::Result<Vec<f64>> {
        calling("fmi2DoStep");
        inst.do_step(i as f64 * self.step, self.step)?;
        let outputs = self.real_outputs();
        let mut row = vec![0.0; outputs.len()];
        if !outputs.is_empty() {
            calling("fmi2GetReal");
            inst.get_real(&outputs, &mut row)?;
        }
        Ok(row)
    }

    /// `steps` steps from step `first` with the input signal, the outputs after each.
    fn trajectory(&self, inst: &mut Instance, first: usize, steps: usize) -> fmi2_import::Result<Vec<Vec<f64>>> {
        (first..first + steps)
            .map(|i| {
                self.set_inputs(inst, i, 1.0)?;
                self.step_and_read(inst, i)
            })
            .collect()
    }
}

impl Subject {
    fn open(path: &Path) -> fmi2_import::Result<Subject> {
        let fmu = Fmu::open(path)?;
        let de = fmu.description.default_experiment.clone().unwrap_or_default();
        let step = de.step_size.filter(|s| *s > 0.0).unwrap_or(1e-3).min(0.01);
        let stop = de.stop_time.unwrap_or(1.0);
        Ok(Subject { fmu, path: path.to_path_buf(), step, stop })
    }
}

/// `cosim __check-restore FMU STATEFILE`: deserializes a state into a fresh instance,
/// continues from step 10 as `fmu_state` does, and prints the rows.
pub fn restore_child(path: &Path, state_file: &Path) -> i32 {
    let run = || -> fmi2_import::Result<String> {
        let s = Subject::open(path)?;
        let bytes = std::fs::read(state_file).map_err(|e| fmi2_import::Error::new(e.to_string()))?;
        let mut inst = Instance::instantiate(Arc::clone(&s.fmu.binary), "restore", &s.md().guid, None, false, false)?;
        let state = inst.deserialize_state(&bytes)?;
        inst.set_state(state)?;
        let rows = s.trajectory(&mut inst, 10, 10)?;
        inst.free_state(state)?;
        Ok(format!("{rows:?}"))
    };
    match run() {
        Ok(rows) => {
            println!("{rows}");
            0
        }
        Err(e) => {
            println!("error: {}", e.message);
            1
        }
    }
}

/// The entry point of `cosim __check-scenario NAME FMU`.
pub fn child(scenario: &str, path: &Path) -> i32 {
    TRACE_CALLS.store(true, std::sync::atomic::Ordering::Relaxed);
    let s = match Subject::open(path) {
        Ok(s) => s,
        Err(e) => {
            report(scenario, "loading", Outcome::Fail, false, &e.message);
            return 0;
        }
    };
    let result = match scenario {
        "platform" => platform(&s),
        "normal_run" => normal_run(&s),
        "reset" => reset(&s),
        "interleaved" => interleaved(&s),
        "instantiate_free_cycles" => cycles(&s),
        "fmu_state" => fmu_state(&s),
        "calling_sequence" => calling_sequence(&s),
        "invalid_arguments" => invalid_arguments(&s),
        "instantiation" => instantiation(&s),
        "logging" => logging(&s),
        "nan_inputs" => nan_inputs(&s),
        "out_of_range" => out_of_range(&s),
        other => Err(fmi2_import::Error::new(format!("unknown scenario {other}"))),
    };
    if let Err(e) = result {
        report(scenario, "scenario", Outcome::Fail, false, &e.message);
    }
    0
}

type Checked = fmi2_import::Result<()>;

fn c_str(p: *const std::os::raw::c_char) -> String {
    if p.is_null() {
        "(NULL)".into()
    } else {
        unsafe { std::ffi::CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

fn platform(s: &Subject) -> Checked {
    let f = &s.fmu.binary.functions;
    calling("fmi2GetTypesPlatform");
    let platform = c_str(unsafe { (f.fmi2GetTypesPlatform)() });
    calling("fmi2GetVersion");
    let version = c_str(unsafe { (f.fmi2GetVersion)() });
    verdict(
        "types_platform",
        "FMI 2.0 §2.1.4 (fmi2GetTypesPlatform = \"default\")",
        false,
        platform == "default",
        &platform,
    );
    verdict("version", "FMI 2.0 §2.1.4 (fmi2GetVersion = \"2.0\")", false, version == "2.0", &version);
    Ok(())
}

fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Real(x), Value::Real(y)) => x == y || (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
        _ => a == b,
    }
}

fn normal_run(s: &Subject) -> Checked {
    let mut inst = s.instantiate("normal")?;
    calling("fmi2SetupExperiment");
    inst.setup_experiment(None, 0.0, Some(s.stop))?;
    calling("fmi2EnterInitializationMode");
    inst.enter_initialization_mode()?;
    let mut mismatches = Vec::new();
    for v in &s.md().variables {
        let Some(start) = &v.start else { continue };
        if v.variability == Variability::Constant || v.causality == Causality::Independent {
            continue;
        }
        let read = match v.ty {
            Type::Real => {
                let mut x = [0.0];
                inst.get_real(&[v.value_reference], &mut x).map(|_| Value::Real(x[0]))
            }
            Type::Integer | Type::Enumeration => {
                let mut x = [0];
                inst.get_integer(&[v.value_reference], &mut x).map(|_| Value::Integer(x[0]))
            }
            Type::Boolean => {
                let mut x = [false];
                inst.get_boolean(&[v.value_reference], &mut x).map(|_| Value::Boolean(x[0]))
            }
            Type::String => inst.get_string(&[v.value_reference]).map(|x| Value::String(x[0].clone())),
        };
        match read {
            Ok(value) if same(&value, start) => {}
            Ok(value) => mismatches.push(format!("{} reads {value:?}, declared start {start:?}", v.name)),
            Err(e) => mismatches.push(format!("{}: {}", v.name, e.message)),
        }
    }
    verdict(
        "start_values",
        "FMI 2.0 §2.2.7 (start values hold after instantiation)",
        false,
        mismatches.is_empty(),
        &if mismatches.is_empty() {
            "every declared start value reads back".to_string()
        } else {
            mismatches.join("; ")
        },
    );
    calling("fmi2ExitInitializationMode");
    inst.exit_initialization_mode()?;
    let rows = s.trajectory(&mut inst, 0, 20)?;
    let finite = rows.iter().flatten().all(|x| x.is_finite());
    verdict(
        "finite_outputs",
        "policy: outputs are finite numbers",
        true,
        finite,
        &format!("{} steps of {} s", rows.len(), s.step),
    );
    calling("fmi2Terminate");
    inst.terminate()?;
    report(
        "normal_run",
        "FMI 2.0 §4.2.4 (instantiate, initialize, step, terminate)",
        Outcome::Pass,
        false,
        "completed",
    );
    Ok(())
}

fn reset(s: &Subject) -> Checked {
    let mut fresh = s.ready("fresh")?;
    let reference = s.trajectory(&mut fresh, 0, 20)?;
    drop(fresh);
    let mut inst = s.ready("reused")?;
    s.trajectory(&mut inst, 0, 10)?;
    calling("fmi2Reset");
    inst.reset()?;
    calling("fmi2SetupExperiment");
    inst.setup_experiment(None, 0.0, None)?;
    inst.enter_initialization_mode()?;
    inst.exit_initialization_mode()?;
    let again = s.trajectory(&mut inst, 0, 20)?;
    let ok = again == reference;
    verdict(
        "reset",
        "FMI 2.0 §2.1.6 (fmi2Reset returns to the instantiated state)",
        false,
        ok,
        if ok {
            "a run after fmi2Reset equals a fresh instance's"
        } else {
            "a run after fmi2Reset differs from a fresh instance's"
        },
    );
    Ok(())
}

fn interleaved(s: &Subject) -> Checked {
    let mut alone = s.ready("alone")?;
    let reference = s.trajectory(&mut alone, 0, 20)?;
    drop(alone);
    // Both instances get their inputs before either steps; the second is driven
    // differently, so shared state shows in the first one's outputs.
    let (mut a, mut b) = (s.ready("a")?, s.ready("b")?);
    let mut interleave = || -> fmi2_import::Result<Vec<Vec<f64>>> {
        let mut rows = Vec::new();
        for i in 0..20 {
            s.set_inputs(&mut a, i, 1.0)?;
            s.set_inputs(&mut b, i, -3.0)?;
            rows.push(s.step_and_read(&mut a, i)?);
            s.step_and_read(&mut b, i)?;
        }
        Ok(rows)
    };
    let (outcome, detail) = match interleave() {
        Ok(rows) if rows == reference => (Outcome::Pass, "two interleaved instances stay independent".to_string()),
        Ok(_) => (Outcome::Fail, "an interleaved second instance changed the first one's results".to_string()),
        // Alone each instance steps fine, so a failure here comes from the other one.
        Err(e) => (Outcome::Fail, format!("interleaved, the instances disturb each other: {}", e.message)),
    };
    report("independent_instances", "FMI 2.0 §2.1.5 (instances are independent)", outcome, false, &detail);
    Ok(())
}

fn resident() -> usize {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<usize>().ok())
        .unwrap_or(0)
        * 4096
}

fn cycles(s: &Subject) -> Checked {
    let cycle = || -> Checked {
        let mut inst = s.ready("cycle")?;
        s.trajectory(&mut inst, 0, 1)?;
        Ok(())
    };
    for _ in 0..100 {
        cycle()?;
    }
    let before = resident();
    for _ in 0..1000 {
        cycle()?;
    }
    let growth = resident().saturating_sub(before);
    verdict(
        "no_leak",
        "policy: no memory growth over 1000 instantiate/free cycles",
        true,
        growth < 4 << 20,
        &format!("resident memory grew by {growth} bytes"),
    );
    Ok(())
}

fn fmu_state(s: &Subject) -> Checked {
    let cs = s.md().co_simulation.clone().unwrap_or_default();
    if !cs.can_get_and_set_fmu_state {
        report("fmu_state", "FMI 2.0 §2.1.8 (FMU state)", Outcome::Skip, false, "canGetAndSetFMUstate is false");
        return Ok(());
    }
    let mut inst = s.ready("state")?;
    s.trajectory(&mut inst, 0, 10)?;
    calling("fmi2GetFMUstate");
    let state = inst.get_state()?;
    let first = s.trajectory(&mut inst, 10, 10)?;
    calling("fmi2SetFMUstate");
    inst.set_state(state)?;
    let again = s.trajectory(&mut inst, 10, 10)?;
    verdict(
        "fmu_state",
        "FMI 2.0 §2.1.8 (get and set FMU state)",
        false,
        again == first,
        if again == first {
            "a restored state repeats the trajectory"
        } else {
            "a restored state does not repeat the trajectory"
        },
    );
    if !cs.can_serialize_fmu_state {
        report(
            "serialized_state",
            "FMI 2.0 §2.1.8 (serialize FMU state)",
            Outcome::Skip,
            false,
            "canSerializeFMUstate is false",
        );
        calling("fmi2FreeFMUstate");
        return inst.free_state(state);
    }
    calling("fmi2SerializeFMUstate");
    let bytes = inst.serialize_state(state)?;
    let mut other = s.instantiate("restored")?;
    calling("fmi2DeSerializeFMUstate");
    let restored = other.deserialize_state(&bytes)?;
    calling("fmi2SetFMUstate");
    other.set_state(restored)?;
    let elsewhere = s.trajectory(&mut other, 10, 10)?;
    verdict(
        "serialized_state",
        "FMI 2.0 §2.1.8 (serialized state in a fresh instance)",
        false,
        elsewhere == first,
        &format!(
            "{} bytes; {}",
            bytes.len(),
            if elsewhere == first { "the fresh instance repeats the trajectory" } else { "the fresh instance differs" }
        ),
    );
    // And in another process: a fresh `cosim __check-restore` reads the bytes back.
    let file = std::env::temp_dir().join(format!("cosim-check-state-{}.bin", std::process::id()));
    let elsewhere_process =
        std::fs::write(&file, &bytes).map_err(|e| fmi2_import::Error::new(e.to_string())).and_then(|_| {
            let out = Command::new(std::env::current_exe().expect("own executable"))
                .arg("__check-restore")
                .arg(&s.path)
                .arg(&file)
                .output()
                .map_err(|e| fmi2_import::Error::new(e.to_string()))?;
            Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
        });
    let _ = std::fs::remove_file(&file);
    let expected = format!("{first:?}");
    let (outcome, detail) = match elsewhere_process {
        Ok(rows) if rows == expected => {
            (Outcome::Pass, "a fresh instance in another process repeats the trajectory".to_string())
        }
        Ok(rows) => (Outcome::Fail, format!("the other process gave {}", rows.chars().take(200).collect::<String>())),
        Err(e) => (Outcome::Fail, e.message),
    };
    report("serialized_state_process", "FMI 2.0 §2.1.8 (serialized state in another process)", outcome, false, &detail);
    calling("fmi2FreeFMUstate");
    inst.free_state(state)?;
    other.free_state(restored)
}

/// A raw call that must be refused: fmi2Error (or worse), never OK.
fn refused(code: i32) -> bool {
    matches!(Status::from_code(code), Some(Status::Error | Status::Fatal | Status::Discard))
}

/// One call the calling-sequence check probes.
#[derive(Clone, Copy)]
enum Probe {
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    DoStep,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    GetRealOutputDerivatives,
    CancelStep,
    GetRealStatus,
    SetRealInput,
}

/// The forbidden calls of the standard's table (FMI 2.0 §4.2.4) in the four states a
/// master passes through in order.
const FORBIDDEN: [(&str, &[Probe]); 4] = {
    use Probe::*;
    [
        (
            "Instantiated",
            &[
                ExitInitializationMode,
                Terminate,
                DoStep,
                GetReal,
                GetInteger,
                GetBoolean,
                GetString,
                GetRealOutputDerivatives,
                CancelStep,
                GetRealStatus,
            ],
        ),
        (
            "Initialization Mode",
            &[SetupExperiment, EnterInitializationMode, Terminate, DoStep, CancelStep, GetRealStatus],
        ),
        ("Step Complete", &[SetupExperiment, EnterInitializationMode, ExitInitializationMode, CancelStep]),
        (
            "Terminated",
            &[
                SetupExperiment,
                EnterInitializationMode,
                ExitInitializationMode,
                Terminate,
                DoStep,
                CancelStep,
                SetRealInput,
            ],
        ),
    ]
};

impl Probe {
    fn name(self) -> &'static str {
        match self {
            Probe::SetupExperiment => "fmi2SetupExperiment",
            Probe::EnterInitializationMode => "fmi2EnterInitializationMode",
            Probe::ExitInitializationMode => "fmi2ExitInitializationMode",
            Probe::Terminate => "fmi2Terminate",
            Probe::DoStep => "fmi2DoStep",
            Probe::GetReal => "fmi2GetReal",
            Probe::GetInteger => "fmi2GetInteger",
            Probe::GetBoolean => "fmi2GetBoolean",
            Probe::GetString => "fmi2GetString",
            Probe::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Probe::CancelStep => "fmi2CancelStep",
            Probe::GetRealStatus => "fmi2GetRealStatus",
            Probe::SetRealInput => "fmi2SetReal (input)",
        }
    }

    /// Makes the call (reporting it first), with the first variable of each type as
    /// argument. None: the FMU has nothing to probe this call with.
    fn call(self, s: &Subject, c: fmi2_import::binary::Component) -> Option<i32> {
        let f = &s.fmu.binary.functions;
        let first_of = |ty: Type| s.md().variables.iter().find(|v| v.ty == ty).map_or(0, |v| v.value_reference);
        let (mut x, mut i, mut b, mut text, mut time) = ([0.0], [0], [0], [std::ptr::null()], 0.0);
        let input = s.real_inputs().first().map(|(vr, _)| *vr);
        if matches!(self, Probe::SetRealInput) && input.is_none() {
            return None;
        }
        calling(self.name().split(' ').next().unwrap());
        // SAFETY: the arguments are valid pointers to locals of the right types.
        Some(unsafe {
            match self {
                Probe::SetupExperiment => (f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
                Probe::EnterInitializationMode => (f.fmi2EnterInitializationMode)(c),
                Probe::ExitInitializationMode => (f.fmi2ExitInitializationMode)(c),
                Probe::Terminate => (f.fmi2Terminate)(c),
                Probe::DoStep => (f.fmi2DoStep)(c, 0.0, s.step, 1),
                Probe::GetReal => (f.fmi2GetReal)(c, &first_of(Type::Real), 1, x.as_mut_ptr()),
                Probe::GetInteger => (f.fmi2GetInteger)(c, &first_of(Type::Integer), 1, i.as_mut_ptr()),
                Probe::GetBoolean => (f.fmi2GetBoolean)(c, &first_of(Type::Boolean), 1, b.as_mut_ptr()),
                Probe::GetString => (f.fmi2GetString)(c, &first_of(Type::String), 1, text.as_mut_ptr()),
                Probe::GetRealOutputDerivatives => {
                    (f.fmi2GetRealOutputDerivatives)(c, &first_of(Type::Real), 1, [0].as_ptr(), x.as_mut_ptr())
                }
                Probe::CancelStep => (f.fmi2CancelStep)(c),
                Probe::GetRealStatus => (f.fmi2GetRealStatus)(c, 2, &mut time),
                Probe::SetRealInput => (f.fmi2SetReal)(c, &input.unwrap(), 1, &0.0),
            }
        })
    }
}

fn calling_sequence(s: &Subject) -> Checked {
    let inst = s.instantiate("sequence")?;
    let c = inst.component;
    // The legal calls that lead from each state of FORBIDDEN to the next.
    let transitions: [&[Probe]; 4] = [
        &[Probe::SetupExperiment, Probe::EnterInitializationMode],
        &[Probe::ExitInitializationMode],
        &[Probe::Terminate],
        &[],
    ];
    let mut wrong = Vec::new();
    for ((state, probes), next) in FORBIDDEN.iter().zip(transitions) {
        for probe in probes.iter() {
            if let Some(code) = probe.call(s, c) {
                if !refused(code) {
                    wrong.push(format!("{} in {state} returned {}", probe.name(), Status::describe(code)));
                }
            }
        }
        for step in next {
            step.call(s, c);
        }
    }
    verdict(
        "calling_sequence",
        "FMI 2.0 §4.2.4 (state machine: forbidden calls return fmi2Error)",
        false,
        wrong.is_empty(),
        &if wrong.is_empty() {
            "every forbidden call of the table in Instantiated, Initialization Mode, Step Complete and Terminated was refused".to_string()
        } else {
            wrong.join("; ")
        },
    );
    Ok(())
}

fn invalid_arguments(s: &Subject) -> Checked {
    let f = &s.fmu.binary.functions;
    let inst = s.ready("arguments")?;
    let c = inst.component;
    let unknown = s.md().variables.iter().map(|v| v.value_reference).max().unwrap_or(0).saturating_add(1000);
    let mut x = [0.0];
    let mut wrong = Vec::new();
    unsafe {
        calling("fmi2GetReal");
        if !refused((f.fmi2GetReal)(c, &unknown, 1, x.as_mut_ptr())) {
            wrong.push(format!("fmi2GetReal accepted the unknown value reference {unknown}"));
        }
        calling("fmi2DoStep");
        if !refused((f.fmi2DoStep)(c, 0.0, 0.0, 1)) {
            wrong.push("fmi2DoStep accepted a step size of 0".into());
        }
        calling("fmi2DoStep");
        if !refused((f.fmi2DoStep)(c, 0.0, -s.step, 1)) {
            wrong.push("fmi2DoStep accepted a negative step size".into());
        }
        calling("fmi2DoStep");
        if !refused((f.fmi2DoStep)(c, 1000.0, s.step, 1)) {
            wrong.push("fmi2DoStep accepted a communication point that does not continue".into());
        }
    }
    verdict(
        "invalid_arguments",
        "FMI 2.0 §2.1.7, §4.2.2 (invalid value references, step sizes, communication points)",
        false,
        wrong.is_empty(),
        &if wrong.is_empty() { "all refused".to_string() } else { wrong.join("; ") },
    );
    Ok(())
}

fn instantiation(s: &Subject) -> Checked {
    let f = &s.fmu.binary.functions;
    let callbacks = Callbacks::new(false);
    let name = CString::new("probe").unwrap();
    let instantiate = |kind: i32, guid: &str, functions: *const CallbackFunctions| {
        let guid = CString::new(guid).unwrap();
        calling("fmi2Instantiate");
        let c = unsafe { (f.fmi2Instantiate)(name.as_ptr(), kind, guid.as_ptr(), std::ptr::null(), functions, 0, 0) };
        if !c.is_null() {
            calling("fmi2FreeInstance");
            unsafe { (f.fmi2FreeInstance)(c) };
        }
        !c.is_null()
    };
    let wrong_guid = instantiate(1, "{00000000-0000-0000-0000-000000000000}", &*callbacks.functions);
    verdict(
        "wrong_guid",
        "FMI 2.0 §2.1.5 (fmi2Instantiate checks the GUID)",
        false,
        !wrong_guid,
        if wrong_guid { "an instance was created for a wrong GUID" } else { "NULL for a wrong GUID" },
    );
    if s.md().model_exchange_identifier.is_none() {
        let wrong_type = instantiate(0, &s.md().guid, &*callbacks.functions);
        verdict(
            "wrong_fmu_type",
            "FMI 2.0 §2.1.5 (fmi2Instantiate checks fmuType)",
            false,
            !wrong_type,
            if wrong_type {
                "a Model Exchange instance was created by a Co-Simulation-only FMU"
            } else {
                "NULL for fmi2ModelExchange"
            },
        );
    }
    Ok(())
}

fn logging(s: &Subject) -> Checked {
    let f = &s.fmu.binary.functions;
    let inst = s.instantiate("logging")?;
    let set = |names: &[&str]| {
        let owned: Vec<CString> = names.iter().map(|n| CString::new(*n).unwrap()).collect();
        let ptrs: Vec<_> = owned.iter().map(|n| n.as_ptr()).collect();
        calling("fmi2SetDebugLogging");
        unsafe { (f.fmi2SetDebugLogging)(inst.component, 1, ptrs.len(), ptrs.as_ptr()) }
    };
    let declared: Vec<&str> = s.md().log_categories.iter().map(String::as_str).collect();
    let accepted = declared.iter().all(|c| !refused(set(&[c])));
    verdict(
        "log_categories",
        "FMI 2.0 §2.1.5 (fmi2SetDebugLogging with declared categories)",
        false,
        accepted,
        &format!("{} declared categories", declared.len()),
    );
    let unknown = refused(set(&["no-such-category-xyz"]));
    verdict(
        "unknown_log_category",
        "policy: an undeclared log category is rejected",
        true,
        unknown,
        if unknown { "refused" } else { "accepted an undeclared category" },
    );
    Ok(())
}

/// Sets each Real variable to its bad value, one call each; the policy check passes
/// when every call is refused.
fn refuses_each(
    s: &Subject,
    inst: &Instance,
    id: &str,
    section: &str,
    targets: &[(u32, &str, f64)],
    refused_all: &str,
) {
    let f = &s.fmu.binary.functions;
    let accepted: Vec<&str> = targets
        .iter()
        .filter(|(vr, _, bad)| {
            calling("fmi2SetReal");
            !refused(unsafe { (f.fmi2SetReal)(inst.component, vr, 1, bad) })
        })
        .map(|(_, name, _)| *name)
        .collect();
    let detail =
        if accepted.is_empty() { refused_all.to_string() } else { format!("accepted: {}", accepted.join(", ")) };
    verdict(id, section, true, accepted.is_empty(), &detail);
}

fn nan_inputs(s: &Subject) -> Checked {
    let (id, section) = ("nan_inputs", "policy: NaN inputs are rejected");
    let inputs = s.real_inputs();
    if inputs.is_empty() {
        report(id, section, Outcome::Skip, true, "no Real inputs");
        return Ok(());
    }
    let inst = s.ready("nan")?;
    let targets: Vec<(u32, &str, f64)> = inputs.iter().map(|(vr, name)| (*vr, name.as_str(), f64::NAN)).collect();
    refuses_each(s, &inst, id, section, &targets, &format!("{} inputs refuse NaN", inputs.len()));
    Ok(())
}

fn out_of_range(s: &Subject) -> Checked {
    let (id, section) = ("out_of_range", "policy: parameters below min are rejected");
    let targets: Vec<(u32, &str, f64)> = s
        .md()
        .variables
        .iter()
        .filter(|v| v.ty == Type::Real && v.causality == Causality::Parameter)
        .filter_map(|v| {
            v.min.filter(|m| m.is_finite()).map(|m| (v.value_reference, v.name.as_str(), m - 1.0 - m.abs()))
        })
        .collect();
    if targets.is_empty() {
        report(id, section, Outcome::Skip, true, "no Real parameter declares a min");
        return Ok(());
    }
    let inst = s.instantiate("range")?;
    refuses_each(
        s,
        &inst,
        id,
        section,
        &targets,
        &format!("{} bounded parameters refuse values below min", targets.len()),
    );
    Ok(())
}

// ------------------------------------------------------------------------------
// Output
// ------------------------------------------------------------------------------

fn outcome_name(o: Outcome) -> &'static str {
    match o {
        Outcome::Pass => "PASS",
        Outcome::Fail => "FAIL",
        Outcome::Skip => "SKIP",
    }
}

pub fn text(findings: &[Finding]) -> String {
    let mut out = String::new();
    for f in findings {
        out.push_str(&format!(
            "{} {}{}: {} [{}]\n",
            outcome_name(f.outcome),
            f.id,
            if f.policy { " (policy)" } else { "" },
            f.detail,
            f.section
        ));
    }
    let count = |o| findings.iter().filter(|f| f.outcome == o).count();
    out.push_str(&format!(
        "{} passed, {} failed, {} skipped\n",
        count(Outcome::Pass),
        count(Outcome::Fail),
        count(Outcome::Skip)
    ));
    out
}

fn json_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

pub fn json(fmu: &Path, findings: &[Finding]) -> String {
    let items: Vec<String> = findings
        .iter()
        .map(|f| {
            format!(
                "{{\"id\":{},\"outcome\":{},\"policy\":{},\"section\":{},\"detail\":{}}}",
                json_string(&f.id),
                json_string(outcome_name(f.outcome)),
                f.policy,
                json_string(&f.section),
                json_string(&f.detail)
            )
        })
        .collect();
    format!("{{\"fmu\":{},\"findings\":[{}]}}\n", json_string(&fmu.display().to_string()), items.join(","))
}

pub fn junit(fmu: &Path, findings: &[Finding]) -> String {
    let esc = |s: &str| s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;");
    let failures = findings.iter().filter(|f| f.outcome == Outcome::Fail).count();
    let skipped = findings.iter().filter(|f| f.outcome == Outcome::Skip).count();
    let mut out = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" skipped=\"{skipped}\">\n",
        esc(&fmu.display().to_string()),
        findings.len()
    );
    for f in findings {
        out.push_str(&format!("  <testcase classname=\"cosim.check\" name=\"{}\">", esc(&f.id)));
        match f.outcome {
            Outcome::Fail => {
                out.push_str(&format!("<failure message=\"{}\">{}</failure>", esc(&f.detail), esc(&f.section)))
            }
            Outcome::Skip => out.push_str(&format!("<skipped message=\"{}\"/>", esc(&f.detail))),
            Outcome::Pass => {}
        }
        out.push_str("</testcase>\n");
    }
    out.push_str("</testsuite>\n");
    out
}
