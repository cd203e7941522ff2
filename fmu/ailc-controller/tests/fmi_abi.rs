//! The controller through its exported C functions: the shared conformance checks,
//! then trial memory — counting, round trips, and every way a file can be bad.

use ailc_controller::memory;
use ailc_controller::Controller;
use fmi_export::fmi2::types::*;
use fmi_export::fmi2::xml::{guid, index_of};
use std::ffi::CString;
use std::path::{Path, PathBuf};
use testkit::conformance::Subject;
use testkit::Instance;

fn vr(name: &str) -> u32 {
    index_of::<Controller>(name) as u32
}

const H: f64 = 2.5e-4;

/// Measurements that change every step.
fn drive(i: usize, inst: &Instance) {
    let t = i as f64 * H;
    let inputs = [vr("theta1"), vr("theta2"), vr("theta3"), vr("dtheta1"), vr("dtheta2"), vr("dtheta3")];
    let values = [0.1 * t, 0.3 * (2.0 * t).sin(), -0.05 * t, 0.1, 0.6 * (2.0 * t).cos(), -0.05 + 0.2 * (9.0 * t).sin()];
    assert_eq!(inst.set_real(&inputs, &values), Fmi2Status::Ok);
}

fn outputs() -> Vec<u32> {
    ["tau1", "tau2", "tau3", "tau_ilc1", "delta_hat2", "e3"].iter().map(|n| vr(n)).collect()
}

fn subject() -> Subject {
    Subject {
        crate_name: "ailc-controller",
        guid: guid::<Controller>(),
        outputs: outputs(),
        drive,
        fixed_parameter: (vr("kp1"), 100.0, -1.0),
        step: H,
    }
}

testkit::conformance_tests!(subject);

fn set_string(inst: &Instance, name: &str, value: &str) -> Fmi2Status {
    inst.set_string(&[vr(name)], &[CString::new(value).unwrap()])
}

fn trial_number(inst: &Instance) -> i32 {
    inst.get_integer(&[vr("trial")]).unwrap()[0]
}

/// A scratch folder per test.
fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ailc-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// One trial of `steps` steps of size `h` with memory in `file`; returns the
/// (tau_ilc1, delta_hat1) seen at each step, the trial number, and terminate's status.
fn trial(inst: &Instance, file: &Path, steps: usize, h: f64) -> (Vec<[f64; 2]>, i32, Fmi2Status) {
    trial_with(inst, file, steps, h, &|| {})
}

/// As [`trial`], with `meanwhile` run between initialization and the first step.
fn trial_with(
    inst: &Instance,
    file: &Path,
    steps: usize,
    h: f64,
    meanwhile: &dyn Fn(),
) -> (Vec<[f64; 2]>, i32, Fmi2Status) {
    assert_eq!(set_string(inst, "memory_file", file.to_str().unwrap()), Fmi2Status::Ok);
    inst.initialize(0.0, None);
    meanwhile();
    let number = trial_number(inst);
    let mut seen = Vec::new();
    for i in 0..steps {
        let t = i as f64 * h;
        inst.set_real(&[vr("theta1"), vr("dtheta1")], &[0.05 * (3.0 * t).sin(), 0.15 * (3.0 * t).cos()]);
        let v = inst.get_real(&[vr("tau_ilc1"), vr("delta_hat1")]).unwrap();
        seen.push([v[0], v[1]]);
        assert_eq!(inst.do_step(t, h), Fmi2Status::Ok);
    }
    let status = inst.terminate();
    (seen, number, status)
}

#[test]
fn trials_count_across_runs_and_resets_and_learning_accumulates() {
    let dir = scratch("count");
    let file = dir.join("memory.csv");
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "ailc");
    let (first, n1, s1) = trial(&inst, &file, 400, H);
    assert_eq!((n1, s1), (1, Fmi2Status::Ok));
    // Trial 1 starts from zero memory: τ_1 = −kd ė, δ̂_1 = γ ė tanh ė.
    let e_dot = 0.15f64;
    assert!((first[0][0] + 60.0 * e_dot).abs() < 1e-12 && (first[0][1] - 10.0 * e_dot * e_dot.tanh()).abs() < 1e-12);
    // The file holds exactly what the controller reported.
    let stored = memory::read(&file).unwrap().unwrap();
    assert_eq!(stored.trials, 1);
    assert_eq!(stored.profile.len(), 400);
    for (k, row) in first.iter().enumerate() {
        assert_eq!([stored.profile.tau_ilc[0][k], stored.profile.delta_hat[0][k]], *row);
    }
    assert_eq!(inst.reset(), Fmi2Status::Ok);
    let (second, n2, _) = trial(&inst, &file, 400, H);
    assert_eq!(n2, 2);
    // δ̂_2(t) = δ̂_1(t) + γ ė tanh ė at the same trial time, with the same inputs.
    for k in 0..400 {
        assert!((second[k][1] - 2.0 * first[k][1]).abs() < 1e-12, "observer accumulates over trials");
    }
    assert_eq!(inst.reset(), Fmi2Status::Ok);
    let (_, n3, _) = trial(&inst, &file, 10, H);
    assert_eq!(n3, 3);
    // fmi2Reset clears memory_file: a run without it is trial 1 and writes nothing.
    assert_eq!(inst.reset(), Fmi2Status::Ok);
    inst.initialize(0.0, None);
    assert_eq!(trial_number(&inst), 1);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn pd_baseline_neither_reads_nor_writes_memory() {
    let dir = scratch("pd");
    let file = dir.join("memory.csv");
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "pd");
    assert_eq!(inst.set_boolean(&[vr("learning")], &[false]), Fmi2Status::Ok);
    let (seen, n, status) = trial(&inst, &file, 50, H);
    assert_eq!((n, status), (1, Fmi2Status::Ok));
    assert!(seen.iter().all(|r| r == &[0.0, 0.0]));
    assert!(!file.exists());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn other_grids_are_read_by_linear_interpolation() {
    let dir = scratch("grid");
    let file = dir.join("memory.csv");
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "grid");
    trial(&inst, &file, 400, H);
    let stored = memory::read(&file).unwrap().unwrap().profile;
    inst.reset();
    // Trial 2 on a coarser grid that falls between the stored samples.
    let h2 = 3.7e-4;
    let (seen, _, _) = trial(&inst, &file, 300, h2);
    for (k, row) in seen.iter().enumerate() {
        let t = k as f64 * h2;
        let e_dot = 0.15 * (3.0 * t).cos();
        let previous = if t > stored.times[399] {
            0.0 // past the stored trial: zero memory
        } else {
            let j = stored.times.iter().position(|&s| s >= t).unwrap();
            let (a, b) = (j.saturating_sub(1), j);
            let w = if a == b { 0.0 } else { (t - stored.times[a]) / (stored.times[b] - stored.times[a]) };
            stored.delta_hat[0][a] + w * (stored.delta_hat[0][b] - stored.delta_hat[0][a])
        };
        let expected = previous + 10.0 * e_dot * e_dot.tanh();
        assert!((row[1] - expected).abs() < 1e-12, "t = {t}: {} vs {expected}", row[1]);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn bad_memory_files_are_errors_naming_the_file() {
    let dir = scratch("bad");
    let file = dir.join("memory.csv");
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "bad");
    trial(&inst, &file, 100, H);
    let good = std::fs::read_to_string(&file).unwrap();
    let attempt = |text: &str, setup: &dyn Fn(&Instance)| {
        std::fs::write(&file, text).unwrap();
        inst.reset();
        setup(&inst);
        set_string(&inst, "memory_file", file.to_str().unwrap());
        inst.setup(0.0, None);
        inst.enter_init();
        inst.callbacks.clear();
        inst.exit_init()
    };
    let none = |_: &Instance| {};
    let truncated = &good[..good.len() * 2 / 3];
    assert_eq!(attempt(truncated, &none), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&[file.to_str().unwrap()]));
    assert_eq!(attempt(&good.replace("# end\n", ""), &none), Fmi2Status::Error);
    assert_eq!(attempt(&good.replacen(",", ",x", 20), &none), Fmi2Status::Error);
    assert_eq!(attempt("something else\n", &none), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["not an AILCController memory file"]));
    assert_eq!(attempt(&good.replace("# format: 2", "# format: 7"), &none), Fmi2Status::Error);
    // Other gains: an error unless the user opts in.
    let other_gains = |i: &Instance| assert_eq!(i.set_real(&[vr("kp1")], &[100.0]), Fmi2Status::Ok);
    assert_eq!(attempt(&good, &other_gains), Fmi2Status::Error);
    // So is another learning law: a PD-type gain is recorded with the memory.
    let pd_type = |i: &Instance| assert_eq!(i.set_real(&[vr("gamma_p2")], &[5.0]), Fmi2Status::Ok);
    assert_eq!(attempt(&good, &pd_type), Fmi2Status::Error);
    // A format-1 file (before γp was recorded) reads as the D-type law it came from.
    let v1 = good.replace("# format: 2", "# format: 1");
    let v1: String = v1.lines().filter(|l| !l.starts_with("# gamma_p:")).map(|l| format!("{l}\n")).collect();
    assert_eq!(attempt(&v1, &none), Fmi2Status::Ok, "{:?}", inst.callbacks.messages());
    assert_eq!(attempt(&v1, &pd_type), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["other gains", "allow_other_gains"]));
    let opt_in = |i: &Instance| {
        other_gains(i);
        assert_eq!(i.set_boolean(&[vr("allow_other_gains")], &[true]), Fmi2Status::Ok);
    };
    assert_eq!(attempt(&good, &opt_in), Fmi2Status::Ok);
    assert_eq!(trial_number(&inst), 2);
    // A folder where the file should be cannot be read.
    std::fs::remove_file(&file).unwrap();
    std::fs::create_dir(&file).unwrap();
    inst.reset();
    set_string(&inst, "memory_file", file.to_str().unwrap());
    inst.setup(0.0, None);
    inst.enter_init();
    assert_eq!(inst.exit_init(), Fmi2Status::Error);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_failed_write_keeps_the_previous_file() {
    let dir = scratch("write");
    let file = dir.join("memory.csv");
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "write");
    trial(&inst, &file, 100, H);
    let before = std::fs::read(&file).unwrap();
    // The aside file cannot be created (a folder appears in its place during the
    // trial), so the write fails.
    inst.reset();
    let plant_folder = || std::fs::create_dir(dir.join("memory.csv.partial")).unwrap();
    let (_, n, status) = trial_with(&inst, &file, 200, H, &plant_folder);
    assert_eq!((n, status), (2, Fmi2Status::Error));
    assert!(inst.callbacks.logged(&["cannot be written", file.to_str().unwrap(), "previous file is unchanged"]));
    assert_eq!(std::fs::read(&file).unwrap(), before, "the previous trial's memory is intact");
    assert!(!dir.join("memory.csv.lock").exists(), "the lock is released after a failed write too");
    // A folder there already at initialization is reported then.
    inst.reset();
    assert_eq!(init_status(&inst, &file), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["cannot be written", "memory.csv.partial"]));
    let _ = std::fs::remove_dir_all(dir);
}

/// Sets `memory_file` and initializes; the status of fmi2ExitInitializationMode (the
/// log holds only what that call reported).
fn init_status(inst: &Instance, file: &Path) -> Fmi2Status {
    assert_eq!(set_string(inst, "memory_file", file.to_str().unwrap()), Fmi2Status::Ok);
    assert_eq!(inst.setup(0.0, None), Fmi2Status::Ok);
    assert_eq!(inst.enter_init(), Fmi2Status::Ok);
    inst.callbacks.clear();
    inst.exit_init()
}

#[test]
fn symbolic_links_at_the_aside_file_are_not_followed() {
    let dir = scratch("symlink");
    let file = dir.join("memory.csv");
    let partial = dir.join("memory.csv.partial");
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious\n").unwrap();
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "symlink");
    // Planted before the trial, and again while it runs (after initialization).
    let plant = |target: &Path| {
        let _ = std::fs::remove_file(&partial);
        std::os::unix::fs::symlink(target, &partial).unwrap();
    };
    plant(&victim);
    let (seen, n, status) = trial_with(&inst, &file, 100, H, &|| plant(&victim));
    assert_eq!((n, status), (1, Fmi2Status::Ok), "{:?}", inst.callbacks.messages());
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious\n", "the link's target is untouched");
    assert!(std::fs::symlink_metadata(&file).unwrap().file_type().is_file(), "the memory is a file, not a link");
    assert!(std::fs::symlink_metadata(&partial).is_err(), "no aside file is left");
    let stored = memory::read(&file).unwrap().unwrap();
    assert_eq!(stored.trials, 1);
    for (k, row) in seen.iter().enumerate() {
        assert_eq!([stored.profile.tau_ilc[0][k], stored.profile.delta_hat[0][k]], *row);
    }
    // A dangling link: its target is not created. A stale aside file left by a writer
    // that crashed is replaced.
    let nowhere = dir.join("nowhere.txt");
    inst.reset();
    let (_, n, status) = trial_with(&inst, &file, 100, H, &|| plant(&nowhere));
    assert_eq!((n, status), (2, Fmi2Status::Ok));
    assert!(!nowhere.exists(), "a dangling link's target is not created");
    std::fs::write(&partial, "half a memory").unwrap();
    inst.reset();
    let (_, n, status) = trial(&inst, &file, 100, H);
    assert_eq!((n, status), (3, Fmi2Status::Ok));
    assert_eq!(memory::read(&file).unwrap().unwrap().trials, 3);
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious\n");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn trial_counts_that_cannot_advance_are_refused_at_initialization() {
    let dir = scratch("count-limit");
    let file = dir.join("memory.csv");
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "count-limit");
    trial(&inst, &file, 10, H);
    let good = std::fs::read_to_string(&file).unwrap();
    assert!(good.contains("# trials: 1\n"));
    for count in ["4294967295", "2147483647"] {
        std::fs::write(&file, good.replace("# trials: 1\n", &format!("# trials: {count}\n"))).unwrap();
        inst.reset();
        assert_eq!(init_status(&inst, &file), Fmi2Status::Error, "{count} trials");
        assert!(inst.callbacks.logged(&[file.to_str().unwrap(), count, "2147483647"]), "{count} trials");
    }
    // The last count that still advances: this is trial 2147483647, and it is stored.
    std::fs::write(&file, good.replace("# trials: 1\n", "# trials: 2147483646\n")).unwrap();
    inst.reset();
    assert_eq!(init_status(&inst, &file), Fmi2Status::Ok);
    assert_eq!(trial_number(&inst), i32::MAX);
    assert_eq!(inst.do_step(0.0, H), Fmi2Status::Ok);
    assert_eq!(inst.terminate(), Fmi2Status::Ok);
    assert_eq!(memory::read(&file).unwrap().unwrap().trials, i32::MAX as u32);
    inst.reset();
    assert_eq!(init_status(&inst, &file), Fmi2Status::Error);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_device_as_memory_file_is_refused_at_initialization() {
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "device");
    let start = std::time::Instant::now();
    assert_eq!(init_status(&inst, Path::new("/dev/zero")), Fmi2Status::Error);
    assert!(start.elapsed().as_secs_f64() < 5.0, "took {:?}", start.elapsed());
    assert!(inst.callbacks.logged(&["/dev/zero", "not a regular file"]), "{:?}", inst.callbacks.messages());
    assert!(!Path::new("/dev/zero.lock").exists() && !Path::new("/dev/zero.partial").exists());
}

#[test]
fn a_file_larger_than_its_header_allows_is_refused_unread() {
    let dir = scratch("large");
    let file = dir.join("memory.csv");
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "large");
    trial(&inst, &file, 100, H);
    // 100 samples, then a quarter of a GiB (sparse: nothing is stored) after '# end'.
    let size = 1u64 << 28;
    std::fs::OpenOptions::new().write(true).open(&file).unwrap().set_len(size).unwrap();
    inst.reset();
    let start = std::time::Instant::now();
    assert_eq!(init_status(&inst, &file), Fmi2Status::Error);
    assert!(start.elapsed().as_secs_f64() < 1.0, "took {:?}", start.elapsed());
    assert!(
        inst.callbacks.logged(&[file.to_str().unwrap(), &size.to_string(), "100 samples"]),
        "{:?}",
        inst.callbacks.messages()
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn an_unwritable_memory_path_is_reported_at_initialization() {
    let dir = scratch("unwritable");
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "unwritable");
    // Tests may run as root, who can write anywhere there is a folder: so no folder.
    let missing = dir.join("no/such/folder/memory.csv");
    assert_eq!(init_status(&inst, &missing), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&[missing.to_str().unwrap(), "cannot be written"]));
    std::fs::write(dir.join("plain"), "a file, not a folder").unwrap();
    let under_a_file = dir.join("plain/memory.csv");
    inst.reset();
    assert_eq!(init_status(&inst, &under_a_file), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&[under_a_file.to_str().unwrap()]), "{:?}", inst.callbacks.messages());
    // The instance can be corrected in Initialization Mode and then runs.
    let file = dir.join("memory.csv");
    assert_eq!(set_string(&inst, "memory_file", file.to_str().unwrap()), Fmi2Status::Ok);
    assert_eq!(inst.exit_init(), Fmi2Status::Ok);
    assert_eq!(inst.do_step(0.0, H), Fmi2Status::Ok);
    assert_eq!(inst.terminate(), Fmi2Status::Ok);
    assert_eq!(memory::read(&file).unwrap().unwrap().trials, 1);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn instances_sharing_a_memory_file_are_refused_clearly() {
    let dir = scratch("shared");
    let file = dir.join("memory.csv");
    let lock = dir.join("memory.csv.lock");
    let fmu = subject().fmu();
    let (a, b) = (subject().instance(&fmu, "a"), subject().instance(&fmu, "b"));
    assert_eq!(init_status(&a, &file), Fmi2Status::Ok);
    assert_eq!(init_status(&b, &file), Fmi2Status::Error);
    assert!(
        b.callbacks.logged(&[file.to_str().unwrap(), "another controller instance or process"]),
        "{:?}",
        b.callbacks.messages()
    );
    // An FMU state taken and restored keeps the file in a's hands.
    let state = a.get_state();
    assert_eq!(a.do_step(0.0, H), Fmi2Status::Ok);
    assert_eq!(a.set_state(state), Fmi2Status::Ok);
    assert_eq!(a.free_state(state), Fmi2Status::Ok);
    b.reset();
    assert_eq!(init_status(&b, &file), Fmi2Status::Error);
    // A standalone write is refused too.
    let gains = ailc_controller::law::JointGains { kp: 110.0, kd: 60.0, gamma: 10.0, tau_bar: 18.0, gamma_p: 0.0 };
    let other = memory::Memory { trials: 9, gains: [gains; 3], profile: memory::Profile::default() };
    let error = memory::write(&file, other).unwrap_err();
    assert!(error.contains("another controller instance or process"), "{error}");
    assert!(!file.exists());
    assert_eq!(a.do_step(0.0, H), Fmi2Status::Ok);
    assert_eq!(a.terminate(), Fmi2Status::Ok);
    assert_eq!(memory::read(&file).unwrap().unwrap().trials, 1);
    assert!(!lock.exists(), "terminate releases the file");
    // Now b may use it; an instance freed without fmi2Terminate releases it too.
    b.reset();
    assert_eq!(init_status(&b, &file), Fmi2Status::Ok);
    assert_eq!(trial_number(&b), 2);
    drop(b);
    assert!(!lock.exists());
    a.reset();
    assert_eq!(init_status(&a, &file), Fmi2Status::Ok);
    // fmi2Reset releases it as well.
    a.reset();
    let c = subject().instance(&fmu, "c");
    assert_eq!(init_status(&c, &file), Fmi2Status::Ok);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_memory_file_changed_between_trials_is_read_as_it_now_is() {
    let dir = scratch("edited");
    let file = dir.join("memory.csv");
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "edited");
    let (first, _, _) = trial(&inst, &file, 400, H);
    // Another program doubles δ̂ in the file this instance just wrote (the instance
    // keeps what it wrote to skip parsing an unchanged file).
    let mut edited = memory::read(&file).unwrap().unwrap();
    edited.profile.delta_hat[0].iter_mut().for_each(|d| *d *= 2.0);
    std::fs::write(&file, memory::format(&edited)).unwrap();
    inst.reset();
    let (second, n, _) = trial(&inst, &file, 400, H);
    assert_eq!(n, 2);
    // δ̂_2 = 2 δ̂_1 (the edited file) + γ ė tanh ė = 3 δ̂_1.
    for k in 0..400 {
        assert!((second[k][1] - 3.0 * first[k][1]).abs() < 1e-12, "step {k}: the edit was not read");
    }
    // Trial 3 reads the unchanged file trial 2 wrote: δ̂_3 = δ̂_2 + γ ė tanh ė = 4 δ̂_1.
    inst.reset();
    let (third, n, _) = trial(&inst, &file, 400, H);
    assert_eq!(n, 3);
    for k in 0..400 {
        assert!((third[k][1] - 4.0 * first[k][1]).abs() < 1e-12);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_memory_that_could_not_be_read_back_is_not_written() {
    let dir = scratch("unreadable");
    let file = dir.join("memory.csv");
    let gains = ailc_controller::law::JointGains { kp: 110.0, kd: 60.0, gamma: 10.0, tau_bar: 18.0, gamma_p: 0.0 };
    let memory_with = |profile| memory::Memory { trials: 1, gains: [gains; 3], profile };
    let mut good = memory::Profile::default();
    good.push(0.0, [1.0; 3], [0.5; 3]);
    memory::write(&file, memory_with(good.clone())).unwrap();
    let before = std::fs::read(&file).unwrap();
    let mut non_finite = good.clone();
    non_finite.push(1e-3, [f64::INFINITY, 0.0, 0.0], [0.0; 3]);
    let error = memory::write(&file, memory_with(non_finite)).unwrap_err();
    assert!(error.contains("sample 1") && error.contains("finite"), "{error}");
    let mut repeated_time = good;
    repeated_time.push(0.0, [0.0; 3], [0.0; 3]);
    let error = memory::write(&file, memory_with(repeated_time)).unwrap_err();
    assert!(error.contains("does not increase"), "{error}");
    assert_eq!(std::fs::read(&file).unwrap(), before);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn sampling_from_any_cursor_gives_the_same_values() {
    let mut profile = memory::Profile::default();
    for k in 0..500 {
        let t = k as f64 * 1e-3 + 1e-4 * (k as f64 * 0.7).sin().abs();
        profile.push(t, [t.sin(), t * t, -t], [t.cos(), 2.0 * t, 0.5]);
    }
    let cursor = std::cell::Cell::new(0);
    // Forward by small and large strides, backwards, onto samples and past the end.
    let times = (0..2000).map(|i| (i as f64 * 7.3e-4) % 0.61 - 0.01).chain([0.0, 0.25, 0.499, 1e-3, 0.6]);
    for t in times {
        let fresh = profile.sample(t, &std::cell::Cell::new(0));
        assert_eq!(profile.sample(t, &cursor), fresh, "t = {t}");
        assert_eq!(profile.sample(t, &std::cell::Cell::new(10_000)), fresh, "t = {t}");
    }
}

#[test]
fn memory_files_round_trip_exactly() {
    let mut profile = memory::Profile::default();
    for k in 0..1000 {
        let t = k as f64 * 1e-4 + 1e-17 * k as f64;
        profile.push(
            t,
            [(t * 7.0).sin() * 1e-300, 1.0 / 3.0 + t, -t.exp()],
            [t * t, 0.1 + t, std::f64::consts::PI * t],
        );
    }
    let gains = ailc_controller::law::JointGains { kp: 110.0, kd: 60.0, gamma: 10.0, tau_bar: 18.0, gamma_p: 0.0 };
    let m = memory::Memory { trials: 7, gains: [gains; 3], profile };
    assert_eq!(memory::parse(&memory::format(&m)).unwrap(), m);
}

#[test]
fn nan_measurements_are_rejected_by_name() {
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "nan");
    inst.initialize(0.0, None);
    assert_eq!(inst.set_real(&[vr("dtheta2")], &[f64::NAN]), Fmi2Status::Error);
    assert!(inst.callbacks.logged(&["'dtheta2'", "NaN"]));
    assert_eq!(inst.set_real(&[vr("theta_d1")], &[f64::INFINITY]), Fmi2Status::Error);
}

#[test]
fn another_process_using_the_memory_file_is_detected() {
    use std::io::{BufRead, Read, Write};
    const HOLD: &str = "AILC_TEST_HOLD_MEMORY";
    if let Ok(file) = std::env::var(HOLD) {
        // The other process: holds the file's lock until its standard input closes.
        let lock = memory::Lock::acquire(Path::new(&file)).unwrap();
        println!("locked");
        std::io::stdout().flush().unwrap();
        let _ = std::io::stdin().read_to_end(&mut Vec::new());
        drop(lock);
        return;
    }
    let dir = scratch("process");
    let file = dir.join("memory.csv");
    let mut other = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["another_process_using_the_memory_file_is_detected", "--exact", "--nocapture"])
        .env(HOLD, &file)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = std::io::BufReader::new(other.stdout.take().unwrap());
    let mut line = String::new();
    while line.trim() != "locked" {
        line.clear();
        assert!(out.read_line(&mut line).unwrap() > 0, "the other process ended before it locked");
    }
    let fmu = subject().fmu();
    let inst = subject().instance(&fmu, "process");
    assert_eq!(init_status(&inst, &file), Fmi2Status::Error);
    assert!(
        inst.callbacks.logged(&[file.to_str().unwrap(), "another controller instance or process"]),
        "{:?}",
        inst.callbacks.messages()
    );
    drop(other.stdin.take());
    assert!(other.wait().unwrap().success());
    inst.reset();
    assert_eq!(init_status(&inst, &file), Fmi2Status::Ok);
    assert_eq!(inst.do_step(0.0, H), Fmi2Status::Ok);
    assert_eq!(inst.terminate(), Fmi2Status::Ok);
    assert_eq!(memory::read(&file).unwrap().unwrap().trials, 1);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_shaped_reference_runs_from_the_first_measured_angles_to_the_target() {
    let fmu = testkit::load(&testkit::built_library("ailc-controller"));
    let inst = Instance::new(&fmu, "shaped", &guid::<Controller>()).unwrap();
    assert_eq!(inst.set_real(&[vr("reference_rise_time")], &[1.0]), Fmi2Status::Ok);
    assert_eq!(inst.set_boolean(&[vr("learning")], &[false]), Fmi2Status::Ok);
    let angles = [vr("theta1"), vr("theta2"), vr("theta3")];
    let start = [0.05, -0.2, 0.3];
    assert_eq!(inst.set_real(&angles, &start), Fmi2Status::Ok);
    inst.initialize(0.0, Some(2.0));
    let reference = [vr("theta_ref1"), vr("theta_ref2"), vr("theta_ref3")];
    assert_eq!(inst.get_real(&reference).unwrap(), start, "it starts where the arm is");
    assert_eq!(inst.get_real(&[vr("e1"), vr("e2"), vr("e3")]).unwrap(), [0.0; 3]);
    let target = [0.1, 0.4, 0.0]; // theta_d's defaults
    let h = 0.01;
    for k in 0..200 {
        let t = k as f64 * h;
        // The arm moves after the first point; the reference keeps its start.
        if k > 0 {
            assert_eq!(inst.set_real(&angles, &[t, -t, 2.0 * t]), Fmi2Status::Ok);
        }
        let got = inst.get_real(&reference).unwrap();
        let s = t.min(1.0);
        let shape = s.powi(3) * (10.0 - 15.0 * s + 6.0 * s * s);
        for i in 0..3 {
            let expected = start[i] + (target[i] - start[i]) * shape;
            assert!((got[i] - expected).abs() < 1e-12, "t = {t}, joint {}: {} against {expected}", i + 1, got[i]);
        }
        if k == 50 {
            // Halfway the quintic is at its fastest, 15/8 of the span per rise time, and
            // the PD law sees e = θ − θ_ref, ė = θ̇ − dθ_ref (θ̇ = 0 here).
            let rate = 1.875 * (target[1] - start[1]);
            let tau2 = inst.get_real(&[vr("tau2")]).unwrap()[0];
            let expected = -80.0 * (-t - got[1]) - 40.0 * (0.0 - rate);
            assert!((tau2 - expected).abs() < 1e-9, "{tau2} against {expected}");
        }
        assert_eq!(inst.do_step(t, h), Fmi2Status::Ok);
    }
    assert_eq!(inst.get_real(&reference).unwrap(), target, "from the rise time on, the target itself");
}

#[test]
fn outputs_read_in_initialization_mode_follow_parameters_set_there() {
    let fmu = testkit::load(&testkit::built_library("ailc-controller"));
    let inst = Instance::new(&fmu, "init", &guid::<Controller>()).unwrap();
    assert_eq!(inst.setup(0.0, Some(1.0)), Fmi2Status::Ok);
    assert_eq!(inst.enter_init(), Fmi2Status::Ok);
    let tau1 = || inst.get_real(&[vr("tau1")]).unwrap()[0];
    let before = tau1();
    // PD-type gain: τ gains −γp e = −5·(0 − 0.1).
    assert_eq!(inst.set_real(&[vr("gamma_p1")], &[5.0]), Fmi2Status::Ok);
    assert!((tau1() - (before + 0.5)).abs() < 1e-12, "{} against {before} + 0.5", tau1());
    // Shaping: the reference starts at θ(0) = 0, so e = 0 and the command too.
    assert_eq!(inst.set_real(&[vr("reference_rise_time")], &[1.0]), Fmi2Status::Ok);
    assert_eq!(tau1(), 0.0);
    assert_eq!(inst.exit_init(), Fmi2Status::Ok);
    assert_eq!(tau1(), 0.0, "the same after initialization");
}

#[test]
fn the_controller_offers_co_simulation_only() {
    let fmu = testkit::load(&testkit::built_library("ailc-controller"));
    let guid = guid::<Controller>();
    let refused = Instance::new_model_exchange(&fmu, "controller", &guid);
    assert!(refused.is_none());
    // Its Model Exchange symbols exist (every binary exports them all) and refuse.
    let cs = Instance::new(&fmu, "controller", &guid).unwrap();
    assert_eq!(cs.nominals(0), Err(Fmi2Status::Error));
    assert!(cs.callbacks.logged(&["fmi2GetNominalsOfContinuousStates", "Co-Simulation only"]));
}
