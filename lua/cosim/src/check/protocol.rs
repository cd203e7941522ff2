//! The parent and child sides of a scenario run. The child (`cosim __check-scenario
//! NAME FMU`) writes `CALL function` before each FMI call (the importer's own names,
//! through its trace listener) and `RESULT outcome id detail` per check, or `ERROR
//! section detail`; the parent reads the lines, enforces the time limit, and turns
//! a crash, abort, hang or exit into a failure naming the signal and the last call.
//!
//! The lines go through a pipe of their own (the child's fd 3), not stdout, which the
//! FMU shares (its noise is discarded), and each starts with a token the parent makes
//! for the run and hands over on the child's stdin, read before any FMU code is
//! loaded: a line without it is not the checker's and is ignored.

use super::scenarios::{Run, Scenario, Subject};
use super::{Finding, Outcome};
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How long a scenario may take before it counts as hung: 60 s, or the seconds in
/// the environment variable COSIM_CHECK_TIMEOUT.
fn scenario_timeout() -> Duration {
    let seconds = std::env::var("COSIM_CHECK_TIMEOUT").ok().and_then(|s| s.parse::<f64>().ok()).filter(|s| *s > 0.0);
    Duration::from_secs_f64(seconds.unwrap_or(60.0))
}

/// The child's end of the channel, and the run's token.
static CHANNEL: std::sync::OnceLock<(std::sync::Mutex<std::fs::File>, String)> = std::sync::OnceLock::new();

/// The file descriptor the channel's write end has in the child.
const CHANNEL_FD: i32 = 3;

fn line(fields: &[&str]) {
    let Some((channel, token)) = CHANNEL.get() else { return };
    let cleaned: Vec<String> = fields.iter().map(|f| f.replace(['\t', '\n'], " ")).collect();
    if let Ok(mut channel) = channel.lock() {
        let _ = writeln!(channel, "{token}\t{}", cleaned.join("\t"));
    }
}

/// Child side: takes the channel (fd 3) and the token (the first line on stdin).
fn open_channel() -> bool {
    use std::os::fd::FromRawFd;
    let mut token = String::new();
    if std::io::stdin().read_line(&mut token).is_err() || token.trim().is_empty() {
        return false;
    }
    // SAFETY: the parent passes the pipe's write end as fd 3 to this process only.
    let channel = unsafe { std::fs::File::from_raw_fd(CHANNEL_FD) };
    CHANNEL.set((std::sync::Mutex::new(channel), token.trim().to_string())).is_ok()
}

/// Child side: reports check `id` of the running scenario.
pub fn report(id: &str, outcome: Outcome, detail: &str) {
    line(&["RESULT", outcome.name(), id, detail]);
}

/// Child side: reports a check that passes when `ok`.
pub fn verdict(id: &str, ok: bool, detail: &str) {
    report(id, if ok { Outcome::Pass } else { Outcome::Fail }, detail);
}

fn error(section: &str, detail: &str) {
    line(&["ERROR", section, detail]);
}

fn announce_call(function: &'static str) {
    line(&["CALL", function]);
}

/// The entry point of `cosim __check-scenario NAME FMU`.
pub fn child(name: &str, path: &Path) -> i32 {
    if !open_channel() {
        eprintln!("cosim: __check-scenario is started by `cosim check`, with its channel");
        return 2;
    }
    let Some(scenario) = super::scenarios::scenario(name) else {
        error("scenario", &format!("unknown scenario {name}"));
        return 0;
    };
    fmi2_import::trace::listen(announce_call);
    let run = match scenario.run {
        Run::Archive(run) => {
            if let Err(e) = run(path) {
                error("scenario", &e.to_string());
            }
            return 0;
        }
        Run::Subject(run) => run,
    };
    match Subject::open(path) {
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

/// Parent side: runs one scenario in a child process and collects its findings.
pub fn run_scenario(path: &Path, scenario: &Scenario) -> Vec<Finding> {
    let exe = std::env::current_exe().expect("own executable");
    // The child extracts the FMU into its own temporary folder, removed here however
    // the child ends (a crash or a kill leaves its extraction behind otherwise).
    let temp = PrivateTemp::new(scenario.name);
    let token = run_token();
    let (read_end, write_end) = match pipe() {
        Ok(ends) => ends,
        Err(e) => {
            let mut findings = Vec::new();
            fail_unreported(&mut findings, scenario, &format!("cannot make the scenario's channel: {e}"));
            return findings;
        }
    };
    let mut command = Command::new(exe);
    command
        .args(["__check-scenario", scenario.name])
        .arg(path)
        .env("TMPDIR", &temp.0)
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
        Err(e) => {
            let mut findings = Vec::new();
            fail_unreported(&mut findings, scenario, &format!("cannot start the scenario process: {e}"));
            return findings;
        }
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
    let started = Instant::now();
    let timeout = scenario_timeout();
    let (mut findings, mut last_call) = (Vec::new(), String::from("(none)"));
    loop {
        match receiver.recv_timeout(Duration::from_millis(50)) {
            Ok(line) => {
                let parts: Vec<&str> = line.splitn(4, '\t').collect();
                match parts.as_slice() {
                    ["CALL", name] => last_call = name.to_string(),
                    ["RESULT", outcome, id, detail] => {
                        match scenario.checks.iter().find(|c| c.id == *id) {
                            Some(check) if !findings.iter().any(|f: &Finding| f.id == check.id) => {
                                findings.push(check.finding(Outcome::parse(outcome).unwrap_or(Outcome::Fail), *detail))
                            }
                            // An id the table does not list, or one reported twice: not
                            // the checker's own words.
                            _ => fail_unreported(&mut findings, scenario, &format!("reported '{id}' out of turn")),
                        }
                    }
                    ["ERROR", section, detail] => {
                        fail_unreported(&mut findings, scenario, &format!("{section}: {detail}"))
                    }
                    _ => {}
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                if started.elapsed() > timeout {
                    let _ = child.kill();
                    let _ = child.wait();
                    let detail = format!("hung for {} s; last FMI call: {last_call}", timeout.as_secs_f64());
                    fail_unreported(&mut findings, scenario, &detail);
                    return findings;
                }
            }
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
        }
    }
    use std::os::unix::process::ExitStatusExt;
    match child.wait() {
        Ok(s) if s.success() => {}
        Ok(s) => {
            let how = match s.signal() {
                Some(sig) => format!("killed by signal {sig} ({})", signal_name(sig)),
                None => format!("exited with code {}", s.code().unwrap_or(-1)),
            };
            let detail = format!("the FMU {how}; last FMI call: {last_call}");
            // A crash after a check passed (in fmi2FreeInstance, say) still fails it.
            for f in findings.iter_mut().filter(|f| f.outcome == Outcome::Pass) {
                f.outcome = Outcome::Fail;
                f.detail = format!("{} passed, then {detail}", f.detail);
            }
            fail_unreported(&mut findings, scenario, &detail);
        }
        Err(e) => fail_unreported(&mut findings, scenario, &format!("cannot wait for the scenario: {e}")),
    }
    let seconds = started.elapsed().as_secs_f64();
    findings.iter_mut().for_each(|f| f.seconds = Some(seconds));
    findings
}

/// Both ends of a pipe, closed on exec (the child gets the write end as fd 3 only).
fn pipe() -> std::io::Result<(std::fs::File, std::os::fd::OwnedFd)> {
    use std::os::fd::FromRawFd;
    let mut fds = [0; 2];
    // SAFETY: pipe2 fills the two descriptors it returns, owned from here on.
    if unsafe { libc::pipe2(fds.as_mut_ptr(), libc::O_CLOEXEC) } != 0 {
        return Err(std::io::Error::last_os_error());
    }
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
