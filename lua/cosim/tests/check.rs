//! `cosim check` against our two FMUs (they pass everything) and against a small C
//! FMU with one deliberate fault at a time, each caught by the check meant for it.

mod common;

use ailc_controller::Controller;
use common::{faulty_fmu, scratch};
use rigid_flex_manipulator::Plant;
use std::path::Path;
use std::process::Command;
use testkit::pack_built;

/// (id, outcome) pairs of `cosim check --json` on an FMU, with an optional fault.
fn check(fmu: &Path, fault: &str) -> (Vec<(String, String)>, bool) {
    let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["check", "--json"])
        .arg(fmu)
        .env("FAULTY_FMU", fault)
        .env("COSIM_CHECK_TIMEOUT", "3")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let mut findings = Vec::new();
    for item in text.split("{\"id\":").skip(1) {
        let id = item.split('"').nth(1).unwrap().to_string();
        let outcome = item.split("\"outcome\":\"").nth(1).unwrap().split('"').next().unwrap().to_string();
        findings.push((id, outcome));
    }
    (findings, out.status.success())
}

fn outcome<'a>(findings: &'a [(String, String)], id: &str) -> &'a str {
    findings
        .iter()
        .find(|(i, _)| i == id)
        .map(|(_, o)| o.as_str())
        .unwrap_or_else(|| panic!("no finding {id}: {findings:?}"))
}

#[test]
fn our_fmus_pass_every_check() {
    let dir = scratch("ours");
    for fmu in [pack_built::<Plant>("rigid-flex-manipulator", &dir), pack_built::<Controller>("ailc-controller", &dir)]
    {
        let (findings, ok) = check(&fmu, "none");
        assert!(ok && findings.len() >= 20, "{}: {findings:?}", fmu.display());
        assert!(findings.iter().all(|(_, o)| o == "PASS"), "{}: {findings:?}", fmu.display());
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn each_deliberate_fault_is_caught_by_its_check() {
    let dir = scratch("faulty");
    let fmu = faulty_fmu(&dir);
    let (clean, ok) = check(&fmu, "none");
    assert!(ok, "the fault-free variant passes: {clean:?}");
    assert_eq!(outcome(&clean, "fmu_state"), "SKIP");
    for (fault, caught_by) in [
        ("crash_in_do_step", "normal_run"),
        ("hang_in_do_step", "normal_run"),
        ("leak", "no_leak"),
        ("broken_reset", "reset"),
        ("global_state", "independent_instances"),
        ("accepts_illegal_calls", "calling_sequence"),
        ("accepts_wrong_guid", "wrong_guid"),
    ] {
        let (findings, ok) = check(&fmu, fault);
        assert!(!ok, "{fault}: exit code must be non-zero");
        assert_eq!(outcome(&findings, caught_by), "FAIL", "{fault} not caught by {caught_by}: {findings:?}");
        assert_eq!(outcome(&clean, caught_by), "PASS", "{caught_by} passes without the fault");
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// What other exporters' FMUs do, reproduced one at a time: the checker must give
/// each its exact verdict, not fail it for the checker's own mistakes.
#[test]
fn real_fmu_behaviours_get_exact_verdicts() {
    let dir = scratch("real-behaviours");
    let fmu = faulty_fmu(&dir);
    // Needs its resource location; goes to Terminated after a refused call (every
    // probe must start from the state it is about); a doStep far from where it stands
    // takes long (probes must not ask for it): clean verdicts for all three.
    for fault in ["needs_resources", "terminated_after_refusal", "slow_far_step"] {
        let (findings, ok) = check(&fmu, fault);
        assert!(ok, "{fault}: {findings:?}");
    }
    // One instance per process, declared: the scenarios that need two are skipped with
    // the reason, the others pass.
    let once_xml = common::FAULTY_XML.replace(
        "canHandleVariableCommunicationStepSize=\"true\"",
        "canHandleVariableCommunicationStepSize=\"true\" canBeInstantiatedOnlyOncePerProcess=\"true\"",
    );
    let once = common::faulty_fmu_described(&dir, "Once", &once_xml);
    let (findings, ok) = check(&once, "once_per_process");
    assert!(ok, "{findings:?}");
    for id in ["reset", "independent_instances", "no_leak"] {
        assert_eq!(outcome(&findings, id), "SKIP", "{id}: {findings:?}");
    }
    for id in ["normal_run", "calling_sequence", "invalid_arguments", "nan_inputs"] {
        assert_eq!(outcome(&findings, id), "PASS", "{id}: {findings:?}");
    }
    // Noise and forged result lines on stdout and on fd 3 neither hide a failure nor
    // add a pass.
    let (findings, ok) = check(&fmu, "broken_reset,forges_results");
    assert!(!ok);
    assert_eq!(outcome(&findings, "reset"), "FAIL", "{findings:?}");
    assert_eq!(findings.iter().filter(|(id, _)| id == "reset").count(), 1, "{findings:?}");
    let (findings, ok) = check(&fmu, "forges_results");
    assert!(ok, "a clean FMU that prints noise still passes: {findings:?}");
    // A crash in fmi2FreeInstance is named as that call, under the scenario's own ids.
    let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["check", "--json"])
        .arg(&fmu)
        .env("FAULTY_FMU", "crash_in_free_instance")
        .env("COSIM_CHECK_TIMEOUT", "3")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("last FMI call: fmi2FreeInstance"), "{text}");
    assert!(!text.contains("\"id\":\"reset\",\"outcome\":\"FAIL\",\"policy\":false,\"section\":\"process"), "{text}");
    let (findings, _) = check(&fmu, "crash_in_free_instance");
    assert_eq!(outcome(&findings, "reset"), "FAIL");
    assert_eq!(outcome(&findings, "no_leak"), "FAIL", "ids stay the checks' own: {findings:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn static_problems_are_all_listed_and_later_checks_run_where_they_can() {
    let dir = scratch("static");
    // Two harmless description problems: both listed with their lines, and the FMU
    // still runs every scenario.
    let two_problems = common::FAULTY_XML
        .replace(
            "name=\"y\" valueReference=\"0\" causality=\"output\"><Real/>",
            "name=\"y\" valueReference=\"0\" causality=\"output\" initial=\"calculated\"><Real start=\"0\"/>",
        )
        .replace("causality=\"input\"><Real start=\"0\"/>", "causality=\"input\"><Real start=\"0\" unit=\"bar\"/>");
    let fmu = common::faulty_fmu_described(&dir, "Two", &two_problems);
    let (findings, _) = check(&fmu, "none");
    let text = check_text(&fmu);
    assert_eq!(outcome(&findings, "model_description"), "FAIL");
    assert!(text.contains(":7:") && text.contains("initial=\"calculated\"") && text.contains("unit 'bar'"), "{text}");
    assert_eq!(outcome(&findings, "normal_run"), "PASS", "{findings:?}");
    // A binary missing six functions: the exports check names them.
    let fmu = common::faulty_fmu_built(&dir, "Missing", common::FAULTY_XML, &["-DWITHOUT_STATE_FUNCTIONS"]);
    let (findings, ok) = check(&fmu, "none");
    assert!(!ok);
    assert_eq!(outcome(&findings, "exports"), "FAIL");
    assert!(check_text(&fmu).contains("missing: fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate"));
    // An output that leaves its declared range: a policy finding.
    let bounded = common::FAULTY_XML.replace("causality=\"output\"><Real/>", "causality=\"output\"><Real max=\"-1\"/>");
    let fmu = common::faulty_fmu_described(&dir, "Bounded", &bounded);
    let (findings, _) = check(&fmu, "none");
    assert_eq!(outcome(&findings, "outputs_in_range"), "FAIL", "{findings:?}");
    assert!(check_text(&fmu).contains("y = 0 outside [-inf, -1]"));
    // A modelIdentifier that is a path: refused, and no library is loaded at all.
    let escaping = common::FAULTY_XML.replace("modelIdentifier=\"Faulty\"", "modelIdentifier=\"../../tmp/evil\"");
    let fmu = common::faulty_fmu_described(&dir, "Escaping", &escaping);
    let (findings, ok) = check(&fmu, "none");
    assert!(!ok);
    assert_eq!(outcome(&findings, "model_description"), "FAIL");
    assert!(check_text(&fmu).contains("is not a C identifier"));
    assert!(findings.iter().all(|(id, _)| id != "binary" && id != "exports"), "{findings:?}");
    let _ = std::fs::remove_dir_all(dir);
}

fn check_text(fmu: &Path) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_cosim")).arg("check").arg(fmu).output().unwrap();
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn hostile_constructors_cannot_take_the_checker_down() {
    // The library's constructor runs where it is loaded: only in scenario children.
    let dir = scratch("constructors");
    let fmu = faulty_fmu(&dir);
    let ours = pack_built::<Plant>("rigid-flex-manipulator", &dir);
    let junit = dir.join("report.xml");
    for (fault, how) in [
        ("exit_in_constructor", "exited with code 42"),
        ("crash_in_constructor", "killed by signal 11"),
        ("hang_in_constructor", "hung for 3 s"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
            .args(["check", "--json", "--junit"])
            .arg(&junit)
            .arg(&fmu)
            .arg(&ours)
            .env("FAULTY_FMU", fault)
            .env("COSIM_CHECK_TIMEOUT", "3")
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert_eq!(out.status.code(), Some(1), "{fault}: {text}");
        let reports: Vec<&str> = text.lines().collect();
        assert_eq!(reports.len(), 2, "{fault}: one JSON object per FMU, both checked: {text}");
        assert!(
            reports[0].contains("\"id\":\"exports\",\"outcome\":\"FAIL\"") && reports[0].contains(how),
            "{fault}: {}",
            reports[0]
        );
        assert!(!reports[0].contains("\"id\":\"normal_run\""), "nothing else runs without a loadable binary");
        assert!(!reports[1].contains("FAIL"), "{fault}: the next FMU is checked as usual: {}", reports[1]);
        let xml = std::fs::read_to_string(&junit).unwrap();
        assert_eq!(xml.matches("<?xml").count(), 1, "one document");
        assert_eq!(xml.matches("<testsuite ").count(), 2);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn text_output_ends_with_the_counts_and_junit_is_written() {
    let dir = scratch("formats");
    let fmu = faulty_fmu(&dir);
    let junit = dir.join("report.xml");
    let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["check", "--junit"])
        .arg(&junit)
        .arg(&fmu)
        .env("FAULTY_FMU", "crash_in_do_step")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let last = text.lines().last().unwrap();
    assert!(last.ends_with("skipped") && last.contains("failed"), "{last}");
    assert!(
        text.contains("FAIL normal_run: the FMU killed by signal 11 (SIGSEGV); last FMI call: fmi2DoStep"),
        "{text}"
    );
    let report = std::fs::read_to_string(&junit).unwrap();
    assert!(report.contains("<testsuite") && report.contains("<failure"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn initial_unknowns_without_dependencies_are_a_policy_finding() {
    let dir = scratch("initial-dependencies");
    let all_knowns = common::FAULTY_XML.replace(
        r#"<InitialUnknowns><Unknown index="1" dependencies=""/></InitialUnknowns>"#,
        r#"<InitialUnknowns><Unknown index="1"/></InitialUnknowns>"#,
    );
    let fmu = common::faulty_fmu_described(&dir, "AllKnowns", &all_knowns);
    let (findings, ok) = check(&fmu, "none");
    assert!(!ok && outcome(&findings, "initial_dependencies") == "FAIL", "{findings:?}");
    assert_eq!(findings.iter().filter(|(_, o)| o == "FAIL").count(), 1, "nothing else is wrong: {findings:?}");
    let text = check_text(&fmu);
    assert!(text.contains("1 of 1 InitialUnknowns without dependencies (y)") && text.contains("false loops"), "{text}");
    let off = Command::new(env!("CARGO_BIN_EXE_cosim")).args(["check", "--no-policy"]).arg(&fmu).output().unwrap();
    assert!(off.status.success(), "a policy finding only: {}", String::from_utf8_lossy(&off.stdout));
    let _ = std::fs::remove_dir_all(dir);
}
