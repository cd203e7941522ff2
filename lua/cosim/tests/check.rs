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
    let (findings, ok) = check_with(fmu, fault, &[], "3");
    (findings.into_iter().map(|f| (f.id, f.outcome)).collect(), ok)
}

/// One finding of `cosim check --json`.
#[derive(Debug)]
struct Found {
    id: String,
    outcome: String,
    detail: String,
    seconds: f64,
}

/// `cosim check --json` with a fault, extra arguments and a per-call time limit.
fn check_with(fmu: &Path, fault: &str, args: &[&str], timeout: &str) -> (Vec<Found>, bool) {
    let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["check", "--json"])
        .args(args)
        .arg(fmu)
        .env("FAULTY_FMU", fault)
        .env("COSIM_CHECK_TIMEOUT", timeout)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let report: serde_json::Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
    let findings = report["findings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| Found {
            id: f["id"].as_str().unwrap().to_string(),
            outcome: f["outcome"].as_str().unwrap().to_string(),
            detail: f["detail"].as_str().unwrap().to_string(),
            seconds: f["seconds"].as_f64().unwrap_or(f64::NAN),
        })
        .collect();
    (findings, out.status.success())
}

fn found<'a>(findings: &'a [Found], id: &str) -> &'a Found {
    findings.iter().find(|f| f.id == id).unwrap_or_else(|| panic!("no finding {id}: {findings:?}"))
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
        // The plant declares both interfaces: no fmuType is not offered.
        let skipped = |id: &str| id == "wrong_fmu_type" && fmu.ends_with("RigidFlexManipulator3D.fmu");
        assert!(
            findings.iter().all(|(id, o)| o == "PASS" || (o == "SKIP" && skipped(id))),
            "{}: {findings:?}",
            fmu.display()
        );
    }
    let plant = check(&pack_built::<Plant>("rigid-flex-manipulator", &dir), "none").0;
    for id in ["me_state_vectors", "me_event_iteration", "me_finite", "me_normal_run", "me_calling_sequence"] {
        assert_eq!(outcome(&plant, id), "PASS", "the plant as Model Exchange: {id}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// The Model Exchange test FMU of the fmpy suite (tests/python/events), built and
/// packed here as Model Exchange only, its behaviour chosen by EVENTS_FMU.
fn events_fmu(dir: &Path) -> std::path::PathBuf {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/python/events/events.c");
    let library = dir.join("Events.so");
    let status = Command::new("cc").args(["-shared", "-fPIC", "-O1", "-o"]).arg(&library).arg(&source).status();
    assert!(status.unwrap().success(), "cc failed");
    let xml = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Events" guid="{events}" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="Events" completedIntegratorStepNotNeeded="true" canGetAndSetFMUstate="true"/>
  <ModelVariables>
    <ScalarVariable name="x0" valueReference="0" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="der(x0)" valueReference="1" causality="local" variability="continuous" initial="calculated"><Real derivative="1"/></ScalarVariable>
    <ScalarVariable name="x1" valueReference="2" causality="output" variability="continuous" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="der(x1)" valueReference="3" causality="local" variability="continuous" initial="calculated"><Real derivative="3"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies=""/><Unknown index="3" dependencies=""/></Outputs>
    <Derivatives><Unknown index="2" dependencies="3"/><Unknown index="4" dependencies="3"/></Derivatives>
    <InitialUnknowns><Unknown index="2" dependencies="3"/><Unknown index="4" dependencies="3"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;
    let path = dir.join("Events.fmu");
    let binary = std::fs::read(&library).unwrap();
    let contents = fmu_pack::Contents {
        platform: fmu_pack::FMI2_LINUX,
        model_identifier: "Events",
        model_description: xml,
        binary: &binary,
        documentation: "<p>events</p>",
    };
    fmu_pack::write_fmu(&path, &contents).unwrap();
    path
}

#[test]
fn a_model_exchange_only_fmu_gets_the_model_exchange_scenarios() {
    let dir = scratch("model-exchange");
    let fmu = events_fmu(&dir);
    let run = |kind: &str| {
        let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
            .args(["check", "--json"])
            .arg(&fmu)
            .env("EVENTS_FMU", kind)
            .output()
            .unwrap();
        let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let findings: Vec<(String, String, String)> = report["findings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| {
                (
                    f["id"].as_str().unwrap().into(),
                    f["outcome"].as_str().unwrap().into(),
                    f["detail"].as_str().unwrap().into(),
                )
            })
            .collect();
        findings
    };
    let well = run("time_event");
    let outcome = |findings: &[(String, String, String)], id: &str| {
        findings.iter().find(|f| f.0 == id).map(|f| f.1.clone()).unwrap_or_else(|| panic!("no {id}: {findings:?}"))
    };
    for id in ["archive", "exports", "binary", "me_state_vectors", "me_event_iteration", "me_finite", "me_normal_run"] {
        assert_eq!(outcome(&well, id), "PASS", "{id}: {well:?}");
    }
    // This small FMU keeps no state machine: every forbidden call is accepted.
    assert_eq!(outcome(&well, "me_calling_sequence"), "FAIL");
    let sequence = &well.iter().find(|f| f.0 == "me_calling_sequence").unwrap().2;
    assert!(sequence.contains("fmi2GetDerivatives in Instantiated was accepted"), "{sequence}");
    // No Co-Simulation scenario runs on an FMU that does not declare it; the common
    // ones drive Model Exchange.
    assert!(well.iter().all(|f| f.0 != "normal_run" && f.0 != "co_simulation"), "{well:?}");
    for id in ["reset", "independent_instances", "no_leak", "fmu_state", "wrong_fmu_type", "types_platform"] {
        assert_eq!(outcome(&well, id), "PASS", "{id}: {well:?}");
    }
    // It ignores the GUID and accepts any log category: both found through Model Exchange.
    assert_eq!(outcome(&well, "wrong_guid"), "FAIL");
    assert_eq!(outcome(&well, "unknown_log_category"), "FAIL");

    let endless = run("endless_iteration");
    assert_eq!(outcome(&endless, "me_event_iteration"), "FAIL");
    let detail = &endless.iter().find(|f| f.0 == "me_event_iteration").unwrap().2;
    assert!(detail.contains("still true after 100 rounds"), "{detail}");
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
    for id in ["normal_run", "calling_sequence", "invalid_value_reference", "invalid_step", "nan_inputs"] {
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
    let text = check_text(&fmu);
    assert!(
        text.contains("missing: Faulty (Co-Simulation): fmi2GetFMUstate, fmi2SetFMUstate, fmi2FreeFMUstate"),
        "{text}"
    );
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
    assert!(check_text(&fmu).contains("is not a file name inside binaries/<platform>/"));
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
        ("hang_in_constructor", "Faulty.so) did not return within 3 s"),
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

#[test]
fn probes_instantiate_as_a_normal_run_does() {
    // An FMU that aborts on a NULL resource location before it looks at the GUID:
    // the probes give it its location, so they see its GUID and fmuType handling.
    let dir = scratch("probe-resources");
    let fmu = faulty_fmu(&dir);
    let (findings, ok) = check_with(&fmu, "aborts_on_null_resources", &[], "3");
    assert!(ok, "{findings:?}");
    for id in ["wrong_guid", "wrong_fmu_type"] {
        assert_eq!(found(&findings, id).outcome, "PASS", "{findings:?}");
    }
    let (findings, _) = check_with(&fmu, "aborts_on_null_resources,accepts_wrong_guid", &[], "3");
    assert_eq!(found(&findings, "wrong_guid").outcome, "FAIL", "the probe still probes: {findings:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_call_that_hangs_in_a_probe_is_named_with_its_state_and_the_later_probes_still_run() {
    let dir = scratch("probe-hang");
    let fmu = faulty_fmu(&dir);
    let (findings, ok) = check_with(&fmu, "hangs_in_early_do_step,accepts_early_get_real", &[], "3");
    assert!(!ok);
    let sequence = found(&findings, "calling_sequence");
    assert_eq!(sequence.outcome, "FAIL", "{findings:?}");
    // The hang, then the forbidden call probed after it in a new process.
    assert!(sequence.detail.contains("fmi2DoStep in Instantiated did not return within 3 s"), "{}", sequence.detail);
    assert!(sequence.detail.contains("fmi2GetReal in Instantiated returned fmi2OK"), "{}", sequence.detail);
    assert!(!sequence.detail.contains("Step Complete"), "nothing else is wrong: {}", sequence.detail);
    let failed: Vec<&str> = findings.iter().filter(|f| f.outcome == "FAIL").map(|f| f.id.as_str()).collect();
    assert_eq!(failed, ["calling_sequence"], "{findings:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_slow_fmu_is_not_a_hung_one_and_switched_off_scenarios_are_not_started() {
    // 20 steps of 0.06 s in the normal run: past 1 s as a whole, each call well within.
    let dir = scratch("slow");
    let fmu = faulty_fmu(&dir);
    let (findings, ok) = check_with(&fmu, "slow_step", &["--no-policy"], "1");
    assert!(ok, "{findings:?}");
    assert!(found(&findings, "normal_run").seconds > 1.0, "{findings:?}");
    // The instance cycles (1100 slow steps) would run into the scenario's cap.
    let cycles = found(&findings, "no_leak");
    assert_eq!((cycles.outcome.as_str(), cycles.detail.as_str()), ("SKIP", "not run: policy checks off"));
    assert_eq!(cycles.seconds, 0.0);
    // A leak only the switched-off scenario would find: nothing runs it, the FMU passes.
    let (findings, ok) = check_with(&fmu, "leak", &["--no-policy"], "3");
    assert!(ok && found(&findings, "no_leak").seconds == 0.0, "{findings:?}");
    let (findings, ok) = check_with(&fmu, "leak", &[], "3");
    assert!(!ok && found(&findings, "no_leak").outcome == "FAIL", "{findings:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_scenario_past_its_cap_names_the_call_it_was_in() {
    // Calls within 0.5 s each, so a scenario may take 5 s: the normal run's 20 steps
    // of 0.3 s do not fit.
    let dir = scratch("cap");
    let fmu = faulty_fmu(&dir);
    let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["check", "--no-policy"])
        .arg(&fmu)
        .env("FAULTY_FMU", "slow_step")
        .env("FAULTY_SLOW_STEP", "0.3")
        .env("COSIM_CHECK_TIMEOUT", "0.5")
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!out.status.success());
    let run = text.lines().find(|l| l.contains(" normal_run: ")).unwrap_or_else(|| panic!("{text}"));
    assert!(run.starts_with("FAIL"), "{run}");
    assert!(run.contains("ran past its limit of 5 s") && run.contains("last FMI call: fmi2DoStep(t = "), "{run}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_hyphenated_model_identifier_is_a_listed_problem_and_every_scenario_still_runs() {
    let dir = scratch("hyphenated");
    let fmu = common::faulty_fmu_identified(&dir, "Hyphenated", "Faulty-Standalone");
    let (findings, ok) = check_with(&fmu, "none", &[], "3");
    assert!(!ok);
    let description = found(&findings, "model_description");
    assert_eq!(description.outcome, "FAIL");
    assert!(
        description.detail.contains(":3: modelIdentifier=\"Faulty-Standalone\" is not a C identifier"),
        "{}",
        description.detail
    );
    let failed: Vec<&str> = findings.iter().filter(|f| f.outcome == "FAIL").map(|f| f.id.as_str()).collect();
    assert_eq!(failed, ["model_description"], "{findings:?}");
    for id in ["exports", "normal_run", "reset", "calling_sequence", "wrong_guid"] {
        assert_eq!(found(&findings, id).outcome, "PASS", "{id}: {findings:?}");
    }
    // Forms that could name a file outside binaries/linux64/: nothing is loaded.
    for (name, identifier) in [("Hidden", ".hidden"), ("Backslash", "a\\b"), ("Empty", "")] {
        let xml =
            common::FAULTY_XML.replace("modelIdentifier=\"Faulty\"", &format!("modelIdentifier=\"{identifier}\""));
        let fmu = common::faulty_fmu_described(&dir, name, &xml);
        let (findings, ok) = check_with(&fmu, "none", &[], "3");
        assert!(!ok && found(&findings, "model_description").outcome == "FAIL", "{identifier}: {findings:?}");
        assert!(found(&findings, "model_description").detail.contains("is not a file name inside binaries"));
        assert!(findings.iter().all(|f| f.id != "binary" && f.id != "exports"), "{identifier}: {findings:?}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_dependency_on_what_is_not_a_known_is_listed_with_its_line() {
    let dir = scratch("stranger");
    let xml = common::FAULTY_XML.replace(
        r#"<Outputs><Unknown index="1" dependencies=""/></Outputs>"#,
        r#"<Outputs><Unknown index="1" dependencies="1"/></Outputs>"#,
    );
    let fmu = common::faulty_fmu_described(&dir, "Stranger", &xml);
    let (findings, _) = check_with(&fmu, "none", &[], "3");
    let description = found(&findings, "model_description");
    assert_eq!(description.outcome, "FAIL");
    assert!(
        description.detail.contains(":11: ModelStructure/Outputs: 'y' depends on y, not a known here"),
        "{}",
        description.detail
    );
    assert_eq!(found(&findings, "normal_run").outcome, "PASS", "the FMU still runs: {findings:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn switched_off_probes_make_no_calls() {
    // wrong_fmu_type (policy) instantiates as Model Exchange, where this FMU crashes:
    // with policy checks off that call is never made, so wrong_guid's pass stands.
    let dir = scratch("switched-off-probe");
    let fmu = faulty_fmu(&dir);
    let (findings, ok) = check_with(&fmu, "crashes_as_model_exchange", &["--no-policy"], "3");
    assert!(ok, "{findings:?}");
    assert_eq!(found(&findings, "wrong_guid").outcome, "PASS", "{findings:?}");
    let skipped = found(&findings, "wrong_fmu_type");
    assert_eq!((skipped.outcome.as_str(), skipped.detail.as_str()), ("SKIP", "not run: policy checks off"));
    let (findings, ok) = check_with(&fmu, "crashes_as_model_exchange", &[], "3");
    assert!(!ok && found(&findings, "wrong_fmu_type").outcome == "FAIL", "{findings:?}");
    assert!(found(&findings, "wrong_fmu_type").detail.contains("SIGSEGV"), "{findings:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn our_fmi3_fmus_pass_every_check_and_the_fmi3_static_rules_are_applied() {
    let dir = scratch("fmi3");
    let plant = testkit::pack_built_fmi3::<Plant>("rigid-flex-manipulator", &dir);
    for fmu in [plant.clone(), testkit::pack_built_fmi3::<Controller>("ailc-controller", &dir)] {
        let (findings, ok) = check(&fmu, "none");
        assert!(ok, "{}: {findings:?}", fmu.display());
        for id in ["exports", "version", "calling_sequence", "n_values", "invalid_step", "wrong_guid", "fmu_state"] {
            assert_eq!(outcome(&findings, id), "PASS", "{id}: {findings:?}");
        }
        let text = check_text(&fmu);
        assert!(text.contains("PASS binary: present [FMI 3.0 §2.5.1.4 (binaries/x86_64-linux/"), "{text}");
    }
    let (findings, _) = check(&plant, "none");
    for id in ["me_state_vectors", "me_event_iteration", "me_calling_sequence", "me_normal_run"] {
        assert_eq!(outcome(&findings, id), "PASS", "{id}: {findings:?}");
    }
    // An FMI 2.0 rule that FMI 3.0 does not have is not applied: an <Alias> is the
    // variable itself (the Reference FMU BouncingBall's h_ft), not a second settable one.
    let xml = common::probe3_xml().replace(
        r#"valueReference="6" causality="parameter" variability="fixed" start="1e300"/>"#,
        r#"valueReference="6" causality="parameter" variability="fixed" start="1e300"><Alias name="stop_alias"/></Float64>"#,
    );
    let aliased = dir.join("aliased");
    std::fs::create_dir_all(&aliased).unwrap();
    let fmu = common::probe3_fmu_built(&aliased, "aliased", &xml, &["-DALL_EXPORTS"]);
    let text = check_text(&fmu);
    assert!(text.contains("PASS model_consistency"), "{text}");
    let _ = std::fs::remove_dir_all(dir);
}

/// The FMI 3.0 probe with all 75 exports passes; each deliberate fault fails the
/// check meant for it, which FMI 3.0 makes the standard's (FMI 2.0's are policy).
#[test]
fn each_fmi3_fault_is_caught_by_its_standard_check() {
    let dir = scratch("fmi3-faults");
    let fmu = common::probe3_fmu_built(&dir, "probe3", &common::probe3_xml(), &["-DALL_EXPORTS"]);
    let (clean, ok) = check(&fmu, "none");
    assert!(ok, "the fault-free probe passes: {clean:?}");
    assert_eq!(outcome(&clean, "fmu_state"), "SKIP", "canGetAndSetFMUState is not declared");
    for (fault, caught_by) in [
        ("accepts_illegal_calls", "calling_sequence"),
        ("accepts_wrong_token", "wrong_guid"),
        ("ignores_n_values", "n_values"),
        ("accepts_unknown_references", "invalid_value_reference"),
        ("accepts_bad_steps", "invalid_step"),
    ] {
        let (findings, ok) = check_with(&fmu, fault, &["--no-policy"], "3");
        assert!(!ok, "{fault}: exit code must be non-zero");
        let f = found(&findings, caught_by);
        assert_eq!(f.outcome, "FAIL", "{fault} not caught by {caught_by}: {findings:?}");
        assert_eq!(outcome(&clean, caught_by), "PASS", "{caught_by} passes without the fault");
        // A standard check of FMI 3.0: --no-policy does not switch it off.
        assert!(!f.detail.contains("policy check switched off"), "{}", f.detail);
    }
    let (findings, _) = check_with(&fmu, "accepts_illegal_calls", &[], "3");
    let detail = &found(&findings, "calling_sequence").detail;
    for call in ["fmi3DoStep in Instantiated", "fmi3Terminate in Initialization Mode", "fmi3EnterStepMode in Step Mode"]
    {
        assert!(detail.contains(call), "{call} not named: {detail}");
    }
    let _ = std::fs::remove_dir_all(dir);
}

/// An FMI 3.0 binary that lacks some of the 75 functions fails `exports`, naming
/// them, and the scenarios still run on what it has (the master runs such an FMU).
#[test]
fn an_fmi3_fmu_that_lacks_exports_fails_that_check_and_the_rest_still_run() {
    let dir = scratch("fmi3-missing");
    let fmu = common::probe3_fmu(&dir, "probe3");
    let (findings, ok) = check_with(&fmu, "none", &[], "3");
    assert!(!ok);
    let exports = found(&findings, "exports");
    assert_eq!(exports.outcome, "FAIL");
    assert!(exports.detail.contains("fmi3GetVersion") && exports.detail.contains("65 of 75"), "{}", exports.detail);
    for id in ["normal_run", "reset", "independent_instances", "invalid_step", "wrong_guid"] {
        assert_eq!(found(&findings, id).outcome, "PASS", "{id}: {findings:?}");
    }
    let _ = std::fs::remove_dir_all(dir);
}
