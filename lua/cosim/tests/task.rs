//! `cosim run`, the task contract: results in a folder named by content, meta.json and
//! _SUCCESS, done tasks not rerun, failed ones never looking done, concurrent workers
//! leaving one folder.

use rigid_flex_manipulator::Plant;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use testkit::pack_built;

const SCRIPT: &str = r#"
local sys = cosim.system{ stop = 0.01, step = 1e-3 }
sys:add("p", arg[1])
sys:set("p.g", cosim.params.g)
sys:set("p.theta2_0", 0.4)
sys:record("p.theta2")
sys:run():csv("theta.csv")
if cosim.params.fail then error("asked to fail") end
"#;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("cosim-task-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(dir: &Path, fmu: &Path, params: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("run")
        .arg(dir.join("task.lua"))
        .args(["--params", params, "--output"])
        .arg(dir.join("results"))
        .arg(fmu)
        .output()
        .unwrap()
}

/// The task folders (not staging ones), sorted.
fn folders(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir.join("results"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

fn meta(dir: &Path, folder: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("results").join(folder).join("meta.json")).unwrap()).unwrap()
}

#[test]
fn a_task_lands_in_a_content_named_folder_once_and_is_not_rerun() {
    let dir = scratch("done");
    std::fs::write(dir.join("task.lua"), SCRIPT).unwrap();
    let fmu = pack_built::<Plant>("rigid-flex-manipulator", &dir);
    let first = run(&dir, &fmu, r#"{"g": 9.81}"#);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let done = folders(&dir);
    assert_eq!(done.len(), 1, "{done:?}");
    let folder = &done[0];
    let results = dir.join("results").join(folder);
    assert!(results.join("_SUCCESS").is_file() && results.join("theta.csv").is_file());
    let m = meta(&dir, folder);
    assert_eq!(m["status"], "success");
    assert_eq!(m["params"]["g"], 9.81);
    assert_eq!(m["fmus"][0]["guid"], fmi_export::fmi2::xml::guid::<Plant>());
    assert_eq!(m["fmus"][0]["sha256"].as_str().unwrap().len(), 64);
    assert!(m["wall_time"].as_f64().unwrap() > 0.0);
    // Again: nothing is run, nothing is written.
    let again = run(&dir, &fmu, r#"{"g": 9.81}"#);
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stdout).contains("done before, not rerun"));
    assert_eq!(folders(&dir), done);
    // Other params, or another FMU file, make another task.
    assert!(run(&dir, &fmu, r#"{"g": 1.62}"#).status.success());
    assert_eq!(folders(&dir).len(), 2);
    let mut bytes = std::fs::read(&fmu).unwrap();
    bytes.extend_from_slice(b"changed"); // trailing bytes after the zip's end: still readable
    std::fs::write(&fmu, &bytes).unwrap();
    let changed = run(&dir, &fmu, r#"{"g": 9.81}"#);
    assert!(changed.status.success(), "{}", String::from_utf8_lossy(&changed.stderr));
    assert!(String::from_utf8_lossy(&changed.stdout).starts_with("done: "), "a changed FMU reruns");
    assert_eq!(folders(&dir).len(), 3);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_failed_task_never_looks_done_and_keeps_its_error() {
    let dir = scratch("failed");
    std::fs::write(dir.join("task.lua"), SCRIPT).unwrap();
    let fmu = pack_built::<Plant>("rigid-flex-manipulator", &dir);
    for _ in 0..2 {
        let out = run(&dir, &fmu, r#"{"g": 0, "fail": true}"#);
        assert_eq!(out.status.code(), Some(1));
    }
    let failed = folders(&dir);
    assert_eq!(failed.len(), 2, "a failed task is run again: {failed:?}");
    for folder in &failed {
        assert!(folder.contains("-failed-"), "{folder}");
        assert!(!dir.join("results").join(folder).join("_SUCCESS").exists());
        let m = meta(&dir, folder);
        assert_eq!(m["status"], "failed");
        assert!(m["error"].as_str().unwrap().contains("asked to fail"), "{m}");
        assert!(m["stderr"].is_string());
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn two_workers_running_one_task_leave_one_folder() {
    let dir = scratch("concurrent");
    std::fs::write(dir.join("task.lua"), SCRIPT).unwrap();
    let fmu = pack_built::<Plant>("rigid-flex-manipulator", &dir);
    let workers: Vec<_> = (0..2)
        .map(|_| {
            Command::new(env!("CARGO_BIN_EXE_cosim"))
                .arg("run")
                .arg(dir.join("task.lua"))
                .args(["--param", "g=3.7", "--output"])
                .arg(dir.join("results"))
                .arg(&fmu)
                .spawn()
                .unwrap()
        })
        .collect();
    for mut w in workers {
        assert!(w.wait().unwrap().success());
    }
    let left = folders(&dir);
    assert_eq!(left.len(), 1, "one folder, no staging left: {left:?}");
    assert_eq!(meta(&dir, &left[0])["params"]["g"], 3.7);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_dry_run_says_whether_the_task_is_done_and_runs_nothing() {
    let dir = scratch("dry-run");
    let script = dir.join("task.lua");
    std::fs::write(
        &script,
        "io.write('no newline')\ncosim.write_table('s.csv', { { name = 'x', values = { cosim.params.x } } })\n",
    )
    .unwrap();
    let run = |extra: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_cosim"))
            .args(["run", script.to_str().unwrap(), "--param", "x=1", "--output", dir.join("out").to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap()
    };
    let before = run(&["--dry-run"]);
    assert_eq!(before.status.code(), Some(3));
    assert_eq!(String::from_utf8_lossy(&before.stdout), "not done\n");
    assert!(!dir.join("out").exists() || std::fs::read_dir(dir.join("out")).unwrap().next().is_none(), "nothing ran");
    let done = run(&[]);
    let text = String::from_utf8_lossy(&done.stdout).into_owned();
    // The script's io.write is flushed before cosim's own line, which ends the output.
    assert!(done.status.success() && text.starts_with("no newline") && text.ends_with('\n'), "{text}");
    let folder = text.rsplit("done: ").next().unwrap().trim().to_string();
    let after = run(&["--dry-run"]);
    assert_eq!(after.status.code(), Some(0));
    assert_eq!(String::from_utf8_lossy(&after.stdout).trim(), format!("done: {folder}"));
    let meta: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(Path::new(&folder).join("meta.json")).unwrap()).unwrap();
    assert_eq!(meta["args"], serde_json::json!([]));
    let _ = std::fs::remove_dir_all(dir);
}
