//! Scenarios of the functions every FMU has, the same in FMI 2.0 (§2.1) and 3.0
//! (§2.2, §2.3): instantiation, logging, reset, independent instances, FMU states, and
//! what setting bad values does. They call through the importer's [`Instance`], which
//! speaks either version; the version tables ([`super::fmi2`], [`super::fmi3`]) cite
//! each version's sections.

use super::channel::{probe, report, verdict};
use super::subject::{refused_call, Subject};
use super::{Checked, Outcome};
use fmi_import::description::{Causality, Type};
use fmi_import::instance::Instance;
use fmi_import::Interface;
use std::path::Path;
use std::process::Command;

/// The exports check of a binary that cannot be loaded.
pub(super) fn exports_unloadable(e: fmi_import::Error) -> Checked {
    match e {
        // A library the binary needs that this machine lacks is the environment's
        // problem, not the FMU's: not checked, with the library's name from the loader
        // (FMI 2.0 §2.3 only says an FMU should bring what it needs).
        e if e.message.contains("cannot open shared object file") => report(
            "exports",
            Outcome::Skip,
            &format!("not checked: a library the binary needs is missing on this machine: {e}"),
        ),
        e => report("exports", Outcome::Fail, &format!("the binary cannot be loaded: {e}")),
    }
    Ok(())
}

pub(super) fn c_str(p: *const std::os::raw::c_char) -> String {
    if p.is_null() {
        "(NULL)".into()
    } else {
        // SAFETY: checked non-NULL above; FMI returns NUL-terminated strings.
        unsafe { std::ffi::CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

pub(super) fn reset(s: &Subject) -> Checked {
    let mut fresh = s.ready("fresh")?;
    let reference = s.trajectory(&mut fresh, 0, 20)?;
    drop(fresh);
    let mut inst = s.ready("reused")?;
    s.trajectory(&mut inst, 0, 10)?;
    inst.reset()?;
    s.initialize(&mut inst)?;
    let again = s.trajectory(&mut inst, 0, 20)?;
    let ok = again == reference;
    let reset = s.named("fmi2Reset", "fmi3Reset");
    let detail = if ok { "equals a fresh instance's" } else { "differs from a fresh instance's" };
    verdict("reset", ok, &format!("a run after {reset} {detail}"));
    Ok(())
}

pub(super) fn interleaved(s: &Subject) -> Checked {
    let mut alone = s.ready("alone")?;
    let reference = s.trajectory(&mut alone, 0, 20)?;
    drop(alone);
    // Both instances get their inputs before either steps; the second is driven
    // differently, so shared state shows in the first one's outputs.
    let (mut a, mut b) = (s.ready("a")?, s.ready("b")?);
    let mut interleave = || -> fmi_import::Result<Vec<Vec<f64>>> {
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
    report("independent_instances", outcome, &detail);
    Ok(())
}

/// Resident memory in bytes (/proc/self/statm counts pages).
fn resident() -> usize {
    // SAFETY: sysconf has no preconditions.
    let page = usize::try_from(unsafe { libc::sysconf(libc::_SC_PAGESIZE) }).unwrap_or(4096);
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<usize>().ok())
        .unwrap_or(0)
        * page
}

pub(super) fn cycles(s: &Subject) -> Checked {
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
    verdict("no_leak", growth < 4 << 20, &format!("resident memory grew by {growth} bytes"));
    Ok(())
}

pub(super) fn fmu_state(s: &Subject) -> Checked {
    let (can_get_and_set, can_serialize) = s.state_capabilities();
    if !can_get_and_set {
        let why = s.named("canGetAndSetFMUstate is false", "canGetAndSetFMUState is false");
        for id in ["fmu_state", "serialized_state", "serialized_state_process"] {
            report(id, Outcome::Skip, why);
        }
        return Ok(());
    }
    let mut inst = s.ready("state")?;
    s.trajectory(&mut inst, 0, 10)?;
    let state = inst.get_state()?;
    let first = s.trajectory(&mut inst, 10, 10)?;
    inst.set_state(&state)?;
    let again = s.trajectory(&mut inst, 10, 10)?;
    verdict(
        "fmu_state",
        again == first,
        if again == first {
            "a restored state repeats the trajectory"
        } else {
            "a restored state does not repeat the trajectory"
        },
    );
    if !can_serialize {
        let why = s.named("canSerializeFMUstate is false", "canSerializeFMUState is false");
        report("serialized_state", Outcome::Skip, why);
        report("serialized_state_process", Outcome::Skip, why);
        return inst.free_state(state);
    }
    // Each serialized use is a probe: a crash in it fails that check, not the ones before.
    if probe("serialized_state", 0, "a serialized state restored in a fresh instance") {
        let bytes = inst.serialize_state(&state)?;
        // Initialized first: FMI 2.0 does not say which state a state restored into a
        // merely instantiated instance leaves it in, and some FMUs refuse to step there.
        let mut other = s.ready("restored")?;
        let restored = other.deserialize_state(&bytes)?;
        other.set_state(&restored)?;
        let elsewhere = s.trajectory(&mut other, 10, 10)?;
        verdict(
            "serialized_state",
            elsewhere == first,
            &format!(
                "{} bytes; {}",
                bytes.len(),
                if elsewhere == first {
                    "the fresh instance repeats the trajectory"
                } else {
                    "the fresh instance differs"
                }
            ),
        );
        other.free_state(restored)?;
    }
    if probe("serialized_state_process", 1, "a serialized state restored in another process") {
        let bytes = inst.serialize_state(&state)?;
        // And in another process: a fresh `cosim __check-restore` reads the bytes back.
        let file = std::env::temp_dir().join(format!("cosim-check-state-{}.bin", std::process::id()));
        let elsewhere_process =
            std::fs::write(&file, &bytes).map_err(|e| fmi_import::Error::new(e.to_string())).and_then(|_| {
                let mut restore = Command::new(std::env::current_exe().expect("own executable"));
                restore.arg("__check-restore").arg(&s.path).arg(&file);
                // SAFETY: prctl is async-signal-safe; it runs in the child between fork and
                // exec, so the restoring process dies with this one when the checker kills it.
                unsafe {
                    std::os::unix::process::CommandExt::pre_exec(&mut restore, || {
                        libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGKILL);
                        Ok(())
                    });
                }
                let status = restore
                    .stdout(std::process::Stdio::null())
                    .status()
                    .map_err(|e| fmi_import::Error::new(e.to_string()))?;
                if let Ok(rows) = std::fs::read_to_string(rows_file(&file)) {
                    return Ok(rows.trim().to_string());
                }
                use std::os::unix::process::ExitStatusExt;
                Err(fmi_import::Error::new(match status.signal() {
                    Some(signal) => format!("the other process was killed by signal {signal} before it wrote its rows"),
                    None => format!("the other process exited with {status} before it wrote its rows"),
                }))
            });
        let _ = std::fs::remove_file(&file);
        let _ = std::fs::remove_file(rows_file(&file));
        let expected = format!("{first:?}");
        let (outcome, detail) = match elsewhere_process {
            Ok(rows) if rows == expected => {
                (Outcome::Pass, "a fresh instance in another process repeats the trajectory".to_string())
            }
            Ok(rows) => {
                (Outcome::Fail, format!("the other process gave {}", rows.chars().take(200).collect::<String>()))
            }
            Err(e) => (Outcome::Fail, e.to_string()),
        };
        report("serialized_state_process", outcome, &detail);
    }
    inst.free_state(state)
}

pub(super) fn instantiation(s: &Subject) -> Checked {
    // Everything but what is probed as in a normal instantiation: some FMUs abort on
    // a NULL resource location before they look at the GUID.
    let created = |interface, token: &str| s.instantiate_as("probe", interface, token).is_ok();
    let token = s.named("GUID", "instantiationToken");
    let function = s.instantiate_function(s.interface);
    if probe("wrong_guid", 0, &format!("{function} with a wrong {token}")) {
        let wrong_guid = created(s.interface, "{00000000-0000-0000-0000-000000000000}");
        verdict(
            "wrong_guid",
            !wrong_guid,
            &if wrong_guid {
                format!("an instance was created for a wrong {token}")
            } else {
                format!("NULL for a wrong {token}")
            },
        );
    }
    // The interface the FMU does not declare, if there is one.
    let other = match (s.md().co_simulation.is_some(), s.md().model_exchange.is_some()) {
        (true, true) => None,
        (true, false) => Some(Interface::ModelExchange),
        _ => Some(Interface::CoSimulation),
    };
    match other {
        None => report("wrong_fmu_type", Outcome::Skip, "not probed: the FMU declares both interfaces"),
        Some(other)
            if probe("wrong_fmu_type", 1, &format!("{} as {}", s.instantiate_function(other), other.name())) =>
        {
            let wrong_type = created(other, &s.md().guid);
            let detail = if wrong_type {
                format!("a {} instance was created by an FMU that does not declare it", other.name())
            } else {
                format!("NULL for the undeclared {}", other.name())
            };
            verdict("wrong_fmu_type", !wrong_type, &detail);
        }
        Some(_) => {}
    }
    Ok(())
}

pub(super) fn logging(s: &Subject) -> Checked {
    let mut inst = s.instantiate("logging")?;
    let declared: Vec<&str> = s.md().log_categories.iter().map(String::as_str).collect();
    let function = s.named("fmi2SetDebugLogging", "fmi3SetDebugLogging");
    if probe("log_categories", 0, &format!("{function} with each declared category")) {
        let accepted = declared.iter().all(|c| !refused_call(&inst.set_debug_logging(true, &[c])));
        verdict("log_categories", accepted, &format!("{} declared categories", declared.len()));
    }
    if probe("unknown_log_category", 1, &format!("{function} with an undeclared category")) {
        let unknown = refused_call(&inst.set_debug_logging(true, &["no-such-category-xyz"]));
        verdict("unknown_log_category", unknown, if unknown { "refused" } else { "accepted an undeclared category" });
    }
    Ok(())
}

/// Sets each Real variable to its bad value, one call each; the policy check passes
/// when every call is refused.
fn refuses_each(inst: &mut Instance, id: &str, targets: &[(u32, &str, f64)], refused_all: &str) {
    let accepted: Vec<&str> = targets
        .iter()
        .filter(|(vr, _, bad)| !refused_call(&inst.set_real(&[*vr], &[*bad])))
        .map(|(_, name, _)| *name)
        .collect();
    let detail =
        if accepted.is_empty() { refused_all.to_string() } else { format!("accepted: {}", accepted.join(", ")) };
    verdict(id, accepted.is_empty(), &detail);
}

pub(super) fn nan_inputs(s: &Subject) -> Checked {
    let id = "nan_inputs";
    let inputs = s.real_inputs();
    if inputs.is_empty() {
        report(id, Outcome::Skip, "no Real inputs");
        return Ok(());
    }
    let mut inst = s.ready("nan")?;
    let targets: Vec<(u32, &str, f64)> =
        inputs.iter().map(|v| (v.value_reference, v.name.as_str(), f64::NAN)).collect();
    refuses_each(&mut inst, id, &targets, &format!("{} inputs refuse NaN", inputs.len()));
    Ok(())
}

pub(super) fn out_of_range(s: &Subject) -> Checked {
    let id = "out_of_range";
    let targets: Vec<(u32, &str, f64)> = s
        .md()
        .variables
        .iter()
        .filter(|v| v.ty == Type::Real && v.causality == Causality::Parameter && v.dimensions.is_empty())
        .filter_map(|v| {
            v.min.filter(|m| m.is_finite()).map(|m| (v.value_reference, v.name.as_str(), m - 1.0 - m.abs()))
        })
        .collect();
    if targets.is_empty() {
        report(id, Outcome::Skip, "no Real parameter declares a min");
        return Ok(());
    }
    let mut inst = s.instantiate("range")?;
    refuses_each(&mut inst, id, &targets, &format!("{} bounded parameters refuse values below min", targets.len()));
    Ok(())
}

/// `cosim __check-restore FMU STATEFILE`: deserializes a state into a fresh instance,
/// continues from step 10 as `fmu_state` does, and writes the rows (or the error) to
/// [`rows_file`].
pub fn restore_child(path: &Path, state_file: &Path) -> i32 {
    let run = || -> fmi_import::Result<String> {
        let s = Subject::open(path, None)?;
        let bytes = std::fs::read(state_file).map_err(|e| fmi_import::Error::new(e.to_string()))?;
        let mut inst = s.ready("restore")?;
        let state = inst.deserialize_state(&bytes)?;
        inst.set_state(&state)?;
        let rows = s.trajectory(&mut inst, 10, 10)?;
        inst.free_state(state)?;
        Ok(format!("{rows:?}"))
    };
    // To a file of its own, not stdout, which the FMU shares (some print banners there).
    let (text, code) = match run() {
        Ok(rows) => (rows, 0),
        Err(e) => (format!("error: {e}"), 1),
    };
    match std::fs::write(rows_file(state_file), text) {
        Ok(()) => code,
        Err(_) => 1,
    }
}

/// Where `cosim __check-restore` writes the rows it got from STATEFILE.
fn rows_file(state_file: &Path) -> std::path::PathBuf {
    state_file.with_extension("rows")
}
