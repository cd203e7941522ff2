//! The master on FMUs that behave as other exporters' do, reproduced by the small C
//! FMU in tests/faulty (one behaviour at a time, chosen by FAULTY_FMU).

mod common;

use common::{faulty_fmu, scratch};
use std::path::Path;
use std::process::{Command, Output};

/// Runs `script` (with FMU in its `arg[1]`) in cosim with the fault set.
fn cosim(dir: &Path, fmu: &Path, fault: &str, script: &str) -> Output {
    let file = dir.join("script.lua");
    std::fs::write(&file, script).unwrap();
    Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("--output")
        .arg(dir.join("out"))
        .arg(&file)
        .arg(fmu)
        .env("FAULTY_FMU", fault)
        .output()
        .unwrap()
}

const LAG: &str = r#"
local sys = cosim.system{ stop = 0.1, step = 0.01 }
sys:add("lag", arg[1])
sys:input("lag.u", 1)
sys:record("lag.y")
sys:run():csv("lag.csv")
"#;

#[test]
fn a_logger_called_with_a_foreign_environment_pointer_reaches_the_instance_s_log() {
    let dir = scratch("foreign-environment");
    let fmu = faulty_fmu(&dir);
    let out = cosim(&dir, &fmu, "foreign_environment", LAG);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // Attributed by the instance name the FMU gives, not by the pointer it handed back.
    assert!(stderr.contains("[lag] fmi2OK logAll: stepped to 0.1"), "{stderr}");
    assert!(!stderr.contains("did not pass"), "{stderr}");
    let csv = std::fs::read_to_string(dir.join("out/lag.csv")).unwrap();
    assert_eq!(csv.lines().count(), 12, "{csv}");
    let _ = std::fs::remove_dir_all(dir);
}
