//! The parent and child sides of a scenario run. The child (`cosim __check-scenario
//! VERSION NAME FMU`, the scenario NAME of FMI VERSION's table) writes `CALL function arguments` before each FMI call (the importer's
//! own names, through its trace listener), `PROBE check index description` before
//! each probe of a check that probes many calls, and `RESULT outcome id detail` per
//! check, or `ERROR section detail`; the parent reads the lines, enforces the time
//! limits, and turns a crash, abort, hang or exit into a failure naming the signal
//! and the call.
//!
//! Each FMI call has its own time limit (a slow FMU is not a hung one), a scenario ten
//! times that. A call that hangs or crashes inside a probe fails that probe, and the
//! scenario goes on in a new child process from the next probe, so a check lists every
//! forbidden call an FMU accepts or hangs in.
//!
//! The lines go through a pipe of their own (the child's fd 3), not stdout, which the
//! FMU shares (its noise is discarded), and each starts with a token the parent makes
//! for the run and hands over on the child's stdin, read before any FMU code is
//! loaded: a line without it is not the checker's and is ignored.

use super::channel::{announce_call, error, open_channel, report, CHANNEL_FD, FIRST_PROBE, SWITCHED_OFF_CHECKS};
use super::scenario::{Run, Scenario, Version};
use super::subject::Subject;
use super::{Finding, Outcome};
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How long one FMI call may take before it counts as hung: 60 s, or the seconds in
/// the environment variable COSIM_CHECK_TIMEOUT. A scenario may take ten times that.
fn call_timeout() -> Duration {
    let seconds = std::env::var("COSIM_CHECK_TIMEOUT").ok().and_then(|s| s.parse::<f64>().ok()).filter(|s| *s > 0.0);
    Duration::from_secs_f64(seconds.unwrap_or(60.0))
}

/// How many per-call limits a whole scenario may take.
const SCENARIO_CALLS: u32 = 10;

/// The entry point of `cosim __check-scenario VERSION NAME FMU`.
pub fn child(version: &str, name: &str, path: &Path) -> i32 {
    if !open_channel() {
        eprintln!("cosim: __check-scenario is started by `cosim check`, with its channel");
        return 2;
    }
    let Some(scenario) = Version::parse(version).and_then(|v| v.scenario(name)) else {
        error("scenario", &format!("unknown scenario {name} of FMI {version}"));
        return 0;
    };
    fmi_import::trace::listen(announce_call);
    let run = match scenario.run {
        Run::Archive(run) => {
            if let Err(e) = run(path) {
                error("scenario", &e.to_string());
            }
            return 0;
        }
        Run::Subject(run) => run,
    };
    match Subject::open(path, scenario.interface) {
        Ok(subject) if scenario.several_instances && subject.once_per_process => {
            for check in scenario.checks {
                report(
                    check.id,
                    Outcome::Skip,
                    "needs two instances in one process; canBeInstantiatedOnlyOncePerProcess",
                );
            }
        }
        Ok(subject) => {
            if let Err(e) = run(&subject) {
                error("scenario", &e.to_string());
            }
        }
        Err(e) => error("loading", &e.to_string()),
    }
    0
}

/// A scenario's time limits: each call's, the whole scenario's, from when it started.
struct Limits {
    started: Instant,
    call: Duration,
    scenario: Duration,
}

/// A probe a child was in: its check, index and description.
struct Probe {
    check: String,
    index: usize,
    description: String,
}

/// How one child process of a scenario ended.
enum Ending {
    /// It exited on its own (its findings say how the checks went).
    Exited,
    /// It died, crashed or exited with an error code: what happened.
    Died(String),
    /// A call did not return within the per-call limit: which call.
    Hung(String),
    /// The scenario's cap ran out.
    OutOfTime(String),
}

/// One child's run: how it ended, and the probe it was in if it ended in one.
struct ChildRun {
    ending: Ending,
    probe: Option<Probe>,
}

/// Parent side: runs one scenario in child processes (a new one after a probe that
/// hangs or crashes) and collects its findings.
pub fn run_scenario(path: &Path, version: Version, scenario: &Scenario, policy: bool) -> Vec<Finding> {
    let limit = call_timeout();
    let limits = Limits { started: Instant::now(), call: limit, scenario: limit * SCENARIO_CALLS };
    let switched_off: Vec<&str> = scenario.checks.iter().filter(|c| c.policy && !policy).map(|c| c.id).collect();
    let mut findings: Vec<Finding> = Vec::new();
    // Per check: the probes that hung or crashed, each in its own child.
    let mut failed_probes: Vec<(String, String)> = Vec::new();
    let mut first_probe = 0;
    loop {
        let run = run_child(path, version, scenario, first_probe, &switched_off.join(","), &limits, &mut findings);
        match (run.ending, run.probe) {
            (Ending::Exited, _) => break,
            (Ending::Hung(what) | Ending::Died(what), Some(probe)) => {
                failed_probes.push((probe.check, what));
                first_probe = probe.index + 1;
            }
            (Ending::Died(what), None) => {
                // A crash after a check passed (in fmi2FreeInstance, say) still fails it.
                for f in findings.iter_mut().filter(|f| f.outcome == Outcome::Pass) {
                    f.outcome = Outcome::Fail;
                    f.detail = format!("{} passed, then {what}", f.detail);
                }
                fail_unreported(&mut findings, scenario, &what);
                break;
            }
            (Ending::Hung(what) | Ending::OutOfTime(what), _) => {
                fail_unreported(&mut findings, scenario, &what);
                break;
            }
        }
    }
    for (check, what) in failed_probes {
        match findings.iter_mut().find(|f| f.id == check) {
            // A pass from a later child covers only the probes after the failed ones.
            Some(f) if f.outcome == Outcome::Pass => {
                f.outcome = Outcome::Fail;
                f.detail = what;
            }
            Some(f) => f.detail = format!("{what}; {}", f.detail),
            None => fail_unreported(&mut findings, scenario, &what),
        }
    }
    let seconds = limits.started.elapsed().as_secs_f64();
    findings.iter_mut().for_each(|f| f.seconds = Some(seconds));
    findings
}

/// Runs one child of a scenario from probe `first_probe` on, adding the findings it
/// reports; a check an earlier child of the scenario reported is not reported again.
fn run_child(
    path: &Path,
    version: Version,
    scenario: &Scenario,
    first_probe: usize,
    switched_off: &str,
    limits: &Limits,
    findings: &mut Vec<Finding>,
) -> ChildRun {
    let (started, limit, cap) = (limits.started, limits.call, limits.scenario);
    let exe = std::env::current_exe().expect("own executable");
    // The child extracts the FMU into its own temporary folder, removed here however
    // the child ends (a crash or a kill leaves its extraction behind otherwise).
    let temp = PrivateTemp::new(scenario.name);
    let token = run_token();
    let died = |what: String| ChildRun { ending: Ending::Died(what), probe: None };
    let (read_end, write_end) = match pipe() {
        Ok(ends) => ends,
        Err(e) => return died(format!("cannot make the scenario's channel: {e}")),
    };
    let mut command = Command::new(exe);
    command
        .args(["__check-scenario", version.number(), scenario.name])
        .arg(path)
        .env("TMPDIR", &temp.0)
        .env(FIRST_PROBE, first_probe.to_string())
        .env(SWITCHED_OFF_CHECKS, switched_off)
        .stdin(Stdio::piped())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    let write_fd = std::os::fd::AsRawFd::as_raw_fd(&write_end);
    // SAFETY: dup2 is async-signal-safe; it runs in the child between fork and exec.
    unsafe {
        std::os::unix::process::CommandExt::pre_exec(&mut command, move || {
            if libc::dup2(write_fd, CHANNEL_FD) < 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let spawned = command.spawn();
    drop(write_end);
    let mut child = match spawned {
        Ok(c) => c,
        Err(e) => return died(format!("cannot start the scenario process: {e}")),
    };
    if let Some(mut stdin) = child.stdin.take() {
        let _ = writeln!(stdin, "{token}");
    }
    let (sender, receiver) = std::sync::mpsc::channel();
    let prefix = format!("{token}\t");
    std::thread::spawn(move || {
        for line in BufReader::new(read_end).lines().map_while(Result::ok) {
            let Some(line) = line.strip_prefix(&prefix) else { continue };
            if sender.send(line.to_string()).is_err() {
                break;
            }
        }
    });
    let reported_before: Vec<String> = findings.iter().map(|f| f.id.clone()).collect();
    // The call running now (function, arguments, when it started) and the probe.
    let (mut call, mut call_started) = (None::<(String, String)>, Instant::now());
    let mut probe: Option<Probe> = None;
    let ending = loop {
        match receiver.recv_timeout(Duration::from_millis(50)) {
            Ok(line) => {
                let parts: Vec<&str> = line.splitn(4, '\t').collect();
                match parts.as_slice() {
                    ["CALL", function, arguments] => {
                        call = Some((function.to_string(), arguments.to_string()));
                        call_started = Instant::now();
                    }
                    ["PROBE", check, index, description] => {
                        probe = index.parse().ok().map(|index| Probe {
                            check: check.to_string(),
                            index,
                            description: description.to_string(),
                        });
                        call_started = Instant::now();
                    }
                    ["RESULT", outcome, id, detail] => {
                        if probe.as_ref().is_some_and(|p| p.check == *id) {
                            probe = None;
                        }
                        match scenario.checks.iter().find(|c| c.id == *id) {
                            Some(_) if reported_before.iter().any(|r| r == id) => {}
                            Some(check) if !findings.iter().any(|f: &Finding| f.id == check.id) => {
                                findings.push(check.finding(Outcome::parse(outcome).unwrap_or(Outcome::Fail), *detail))
                            }
                            // An id the table does not list, or one reported twice: not
                            // the checker's own words.
                            _ => fail_unreported(findings, scenario, &format!("reported '{id}' out of turn")),
                        }
                    }
                    ["ERROR", section, detail] => fail_unreported(findings, scenario, &format!("{section}: {detail}")),
                    _ => {}
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                let running = call_started.elapsed();
                if running > limit {
                    break Ending::Hung(hung(call.as_ref(), probe.as_ref(), limit));
                }
                if started.elapsed() > cap {
                    break Ending::OutOfTime(format!(
                        "the scenario ran past its limit of {} s ({SCENARIO_CALLS} × the per-call limit); {}",
                        cap.as_secs_f64(),
                        match &call {
                            Some((function, arguments)) => format!(
                                "last FMI call: {}, running for {:.1} s",
                                called(function, arguments),
                                running.as_secs_f64()
                            ),
                            None => "no FMI call yet".to_string(),
                        }
                    ));
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break Ending::Exited,
        }
    };
    if !matches!(ending, Ending::Exited) {
        let _ = child.kill();
        let _ = child.wait();
        return ChildRun { ending, probe };
    }
    use std::os::unix::process::ExitStatusExt;
    let ending = match child.wait() {
        Ok(s) if s.success() => Ending::Exited,
        Ok(s) => {
            let how = match s.signal() {
                Some(sig) => format!("killed by signal {sig} ({})", signal_name(sig)),
                None => format!("exited with code {}", s.code().unwrap_or(-1)),
            };
            let last = call.as_ref().map_or("(none)".to_string(), |(function, _)| function.clone());
            Ending::Died(match &probe {
                Some(p) => format!("{}: the FMU {how}; last FMI call: {last}", p.description),
                None => format!("the FMU {how}; last FMI call: {last}"),
            })
        }
        Err(e) => Ending::Died(format!("cannot wait for the scenario: {e}")),
    };
    ChildRun { ending, probe }
}

/// A call as a report names it: "fmi2DoStep(t = 0, h = 0.01)".
fn called(function: &str, arguments: &str) -> String {
    format!("{function}({arguments})")
}

/// What hung: the probe's call in its state ("fmi2DoStep in Instantiated"), or the call
/// with its arguments, or the loading before any call.
fn hung(call: Option<&(String, String)>, probe: Option<&Probe>, limit: Duration) -> String {
    let within = format!("did not return within {} s", limit.as_secs_f64());
    match (call, probe) {
        (Some((function, _)), Some(p)) if p.description.starts_with(function.as_str()) => {
            format!("{} {within}", p.description)
        }
        (Some((function, arguments)), Some(p)) => {
            format!("{} {within} (preparing the probe {})", called(function, arguments), p.description)
        }
        (Some((function, arguments)), None) => format!("{} {within}", called(function, arguments)),
        (None, _) => format!("hung for {} s before its first FMI call", limit.as_secs_f64()),
    }
}

/// Both ends of a pipe, closed on exec (the child gets the write end as fd 3 only).
fn pipe() -> std::io::Result<(std::fs::File, std::os::fd::OwnedFd)> {
    use std::os::fd::FromRawFd;
    let mut fds = [0; 2];
    // SAFETY: pipe2 fills the two descriptors it returns, owned from here on.
    if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
        return Err(std::io::Error::last_os_error());
    }
    // SAFETY: pipe2 filled both descriptors; they are owned from here on.
    Ok(unsafe { (std::fs::File::from_raw_fd(fds[0]), std::os::fd::OwnedFd::from_raw_fd(fds[1])) })
}

/// A token no FMU can guess: 128 bits from the kernel's random source.
fn run_token() -> String {
    let mut bytes = [0u8; 16];
    let read = std::fs::File::open("/dev/urandom").and_then(|mut f| std::io::Read::read_exact(&mut f, &mut bytes));
    if read.is_err() {
        // Still unique per run, if not secret.
        let nanos = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos());
        bytes = nanos.to_le_bytes();
    }
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// A child's own temporary folder, removed when this goes, however the run ended.
struct PrivateTemp(std::path::PathBuf);

impl PrivateTemp {
    fn new(scenario: &str) -> PrivateTemp {
        static COUNT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = COUNT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let temp = std::env::temp_dir().join(format!("cosim-check-{}-{n}-{scenario}", std::process::id()));
        let _ = std::fs::create_dir_all(&temp);
        PrivateTemp(temp)
    }
}

impl Drop for PrivateTemp {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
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

/// A failure of the scenario as a whole (it could not run, or its process died):
/// every check it has not reported yet fails with the reason, under its own id and
/// policy flag, so ids stay the same whatever happens and --no-policy still applies.
fn fail_unreported(findings: &mut Vec<Finding>, scenario: &Scenario, detail: &str) {
    for check in scenario.checks {
        if !findings.iter().any(|f| f.id == check.id) {
            // Named by the scenario where its checks' ids do not already say it.
            let detail =
                if check.id == scenario.name { detail.to_string() } else { format!("{}: {detail}", scenario.name) };
            findings.push(check.finding(Outcome::Fail, detail));
        }
    }
}
