//! The master on FMUs that behave as other exporters' do, reproduced by the small C
//! FMU in tests/faulty (one behaviour at a time, chosen by FAULTY_FMU).

mod common;

use common::{faulty_fmu, faulty_fmu_described, scratch, FAULTY_XML};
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

/// LAG with the FMU added under `validate = false`.
fn lag_without_validation() -> String {
    LAG.replace("sys:add(\"lag\", arg[1])", "sys:add(\"lag\", arg[1], { validate = false })")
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

#[test]
fn start_values_are_set_after_the_experiment_is_set_up_where_an_fmu_may_reset_them() {
    // fmpy's and libcosim's order: fmi2SetupExperiment, the start values, then
    // fmi2EnterInitializationMode (libcosim's 20-sim crane resets its parameters in
    // fmi2SetupExperiment). y' = u − y from 0 with u = 1 set: y(0.1) = 1 − e^−0.1 > 0.09.
    let dir = scratch("resets-in-setup");
    let fmu = faulty_fmu(&dir);
    let script = r#"
local sys = cosim.system{ stop = 0.1, step = 0.01 }
sys:add("lag", arg[1])
sys:set("lag.u", 1)
sys:record("lag.u", "lag.y")
sys:run():csv("lag.csv")
"#;
    let out = cosim(&dir, &fmu, "resets_in_setup", script);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rows = csv_rows(&dir.join("out/lag.csv"));
    let last = rows.last().unwrap();
    assert_eq!(rows[0][1], 1.0, "u as set");
    assert!(last[2] > 0.09, "y follows u = 1: {last:?}");
    let _ = std::fs::remove_dir_all(dir);
}

fn csv_rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines().skip(1).map(|l| l.split(',').map(|c| c.parse().unwrap()).collect()).collect()
}

#[test]
fn an_fmu_that_asks_to_stop_ends_the_trial_there_with_its_rows_and_the_reason() {
    let dir = scratch("asks-to-stop");
    let fmu = faulty_fmu(&dir);
    // Whole and in pieces: both keep the rows up to t = 0.05 and say why they end.
    let script = r#"
local sys = cosim.system{ stop = 0.1, step = 0.01 }
sys:add("lag", arg[1])
sys:input("lag.u", 1)
sys:record("lag.y")
local t = sys:run()
t:csv("whole.csv")
print("whole: " .. t:ended_early())
sys:initialize()
sys:step_until(0.03)
sys:step_until(0.08)
print("time " .. sys:time())
sys:step_until(0.1)
local p = sys:finish()
p:csv("pieces.csv")
print("pieces: " .. p:ended_early())
"#;
    let out = cosim(&dir, &fmu, "asks_to_stop", script);
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{stderr}");
    assert!(stdout.contains("whole: lag asked to end the run at t = 0.05"), "{stdout}");
    assert!(stdout.contains("time 0.05") && stdout.contains("pieces: lag asked to end"), "{stdout}");
    for file in ["whole.csv", "pieces.csv"] {
        let rows = csv_rows(&dir.join("out").join(file));
        let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        assert_eq!(times.len(), 6, "{file}: rows to t = 0.05: {times:?}");
        assert!((times[5] - 0.05).abs() < 1e-12, "{times:?}");
        // y' = 1 - y by explicit Euler steps of 0.01.
        let expected = 1.0 - 0.99f64.powi(5);
        assert!((rows[5][1] - expected).abs() < 1e-12, "{file}: {:?}", rows[5]);
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn an_fmu_that_stops_after_a_step_gives_its_last_row_where_it_got_to() {
    // As the Reference FMU Stair at t = 9 and as fmpy records it: a row at
    // fmi2LastSuccessfulTime, the end of the step that asked to stop.
    let dir = scratch("stops-after-step");
    let fmu = faulty_fmu(&dir);
    let out = cosim(&dir, &fmu, "stops_after_step", &format!("{LAG}print(sys:trial(1):ended_early())\n"));
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    assert!(out.status.success(), "{stderr}");
    assert!(stdout.contains("lag asked to end the run at t = 0.06"), "{stdout}");
    let rows = csv_rows(&dir.join("out/lag.csv"));
    assert_eq!(rows.len(), 7, "rows to t = 0.06: {rows:?}");
    assert!((rows[6][0] - 0.06).abs() < 1e-12 && (rows[6][1] - (1.0 - 0.99f64.powi(6))).abs() < 1e-12, "{:?}", rows[6]);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_discard_without_a_terminate_request_is_an_error_naming_the_time() {
    let dir = scratch("discards");
    let fmu = faulty_fmu(&dir);
    let out = cosim(&dir, &fmu, "discards", LAG);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("lag: fmi2DoStep returned fmi2Discard") && stderr.contains("(at t = 0.05)"), "{stderr}");
    let _ = std::fs::remove_dir_all(dir);
}

/// Records y of the lag under FAULTY_FMU `fault` with `system` as cosim.system's options.
fn recorded(dir: &Path, fmu: &Path, fault: &str, system: &str, input: &str) -> Vec<Vec<f64>> {
    let script = format!(
        "local sys = cosim.system{{ {system} }}\nsys:add('lag', arg[1])\nsys:input('lag.u', {input})\n\
         sys:record('lag.y', 'lag.u')\nsys:run():csv('y.csv')\n"
    );
    let out = cosim(dir, fmu, fault, &script);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    csv_rows(&dir.join("out/y.csv"))
}

#[test]
fn no_step_is_longer_than_h_and_the_last_is_shorter_only_where_the_fmu_allows_it() {
    let dir = scratch("last-step");
    let varying = faulty_fmu(&dir);
    let fixed_xml = FAULTY_XML
        .replace("canHandleVariableCommunicationStepSize=\"true\"", "canHandleVariableCommunicationStepSize=\"false\"");
    let fixed = faulty_fmu_described(&dir, "Fixed", &fixed_xml);
    let system = "stop = 0.105, step = 0.01";
    let times = |rows: Vec<Vec<f64>>| rows.iter().map(|r| r[0]).collect::<Vec<f64>>();
    let t = times(recorded(&dir, &varying, "none", system, "1"));
    assert_eq!(t.len(), 12, "{t:?}");
    assert!((t[10] - 0.1).abs() < 1e-12 && t[11] == 0.105, "a shorter last step to stop: {t:?}");
    assert!(t.windows(2).all(|w| w[1] - w[0] <= 0.01 + 1e-12), "{t:?}");
    let out = cosim(
        &dir,
        &fixed,
        "none",
        &format!(
        "local sys = cosim.system{{ {system} }}\nsys:add('lag', arg[1])\nsys:record('lag.y')\nsys:run():csv('y.csv')\n"
    ),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("warning") && stderr.contains("ends at t = 0.1"), "{stderr}");
    let t = times(csv_rows(&dir.join("out/y.csv")));
    assert_eq!(t.len(), 11, "{t:?}");
    assert!((t[10] - 0.1).abs() < 1e-12, "ends at the last whole step: {t:?}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn discrete_real_inputs_hold_table_values_and_continuous_ones_interpolate() {
    let dir = scratch("discrete-real");
    let continuous = faulty_fmu(&dir);
    let discrete_xml = FAULTY_XML.replace(
        "causality=\"input\"><Real start=\"0\"/>",
        "causality=\"input\" variability=\"discrete\"><Real start=\"0\"/>",
    );
    assert_ne!(discrete_xml, FAULTY_XML);
    let discrete = faulty_fmu_described(&dir, "Discrete", &discrete_xml);
    let table = "{ t = {0, 0.1}, v = {0, 1} }";
    let u_at_half = |rows: Vec<Vec<f64>>| rows[5][2];
    assert!((u_at_half(recorded(&dir, &continuous, "none", "stop = 0.1, step = 0.01", table)) - 0.5).abs() < 1e-12);
    assert_eq!(u_at_half(recorded(&dir, &discrete, "none", "stop = 0.1, step = 0.01", table)), 0.0);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_default_experiment_tolerance_is_passed_unless_the_script_gives_another_or_none() {
    let dir = scratch("tolerance");
    let with_tolerance = FAULTY_XML.replace("stepSize=\"0.01\"", "stepSize=\"0.01\" tolerance=\"0.0001\"");
    assert_ne!(with_tolerance, FAULTY_XML);
    let fmu = faulty_fmu_described(&dir, "Tolerant", &with_tolerance);
    let y0 = |system: &str| recorded(&dir, &fmu, "reports_tolerance", system, "0")[0][1];
    assert_eq!(y0("stop = 0.1, step = 0.01"), 1e-4);
    assert_eq!(y0("stop = 0.1, step = 0.01, tolerance = 1e-7"), 1e-7);
    assert_eq!(y0("stop = 0.1, step = 0.01, tolerance = false"), -1.0);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn outputs_without_input_dependencies_are_read_before_the_inputs_are_set() {
    // y declares no dependency but reads y + u: recorded (and passed on) as it stood
    // before the point's input was set, as fmpy reads it.
    let dir = scratch("read-order");
    let fmu = faulty_fmu(&dir);
    let rows =
        recorded(&dir, &fmu, "output_moves_with_input", "stop = 0.05, step = 0.01", "{ t = {0, 1}, v = {0, 100} }");
    let mut state = 0.0;
    for k in 1..rows.len() {
        // The lag's state after the step from t_(k-1), driven by u(t_(k-1)).
        let u_before = rows[k - 1][2];
        state += 0.01 * (u_before - state);
        assert!((rows[k][1] - (state + u_before)).abs() < 1e-12, "row {k}: {:?}", rows[k]);
        assert!((rows[k][2] - k as f64).abs() < 1e-12, "u(t_k) = 100 t_k is recorded after it is set");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn an_fmu_that_refuses_reset_runs_every_trial_in_a_freshly_loaded_library() {
    let dir = scratch("refuses-reset");
    let fmu = faulty_fmu(&dir);
    let script = r#"
local sys = cosim.system{ stop = 0.05, step = 0.01 }
sys:add("lag", arg[1])
sys:input("lag.u", 1)
sys:record("lag.y")
for k = 1, 3 do sys:run():csv("trial" .. k .. ".csv") end
"#;
    // Refusing fmi2Reset alone, and also failing a second initialization in one loaded
    // library (a new instance is then not enough).
    for fault in ["refuses_reset", "refuses_reset,once_per_library"] {
        let out = cosim(&dir, &fmu, fault, script);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.success(), "{fault}: {stderr}");
        assert_eq!(stderr.matches("cosim: warning:").count(), 1, "said once: {stderr}");
        assert!(
            stderr.contains("fmi2Reset called. This is not allowed") && stderr.contains("freshly loaded"),
            "{stderr}"
        );
        let first = csv_rows(&dir.join("out/trial1.csv"));
        assert_eq!(first.len(), 6);
        for k in 2..=3 {
            assert_eq!(csv_rows(&dir.join(format!("out/trial{k}.csv"))), first, "{fault}: trial {k} starts afresh");
        }
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn sigint_and_sigterm_leave_no_extracted_fmu_behind() {
    use std::io::{BufRead, BufReader};
    use std::os::unix::process::ExitStatusExt;
    let dir = scratch("stop-signals");
    let fmu = faulty_fmu(&dir);
    let script = dir.join("forever.lua");
    std::fs::write(
        &script,
        "cosim.system{}:add('lag', arg[1])\nprint('ready')\nio.stdout:flush()\nwhile true do end\n",
    )
    .unwrap();
    for signal in [libc::SIGINT, libc::SIGTERM] {
        let temp = dir.join(format!("tmp{signal}"));
        std::fs::create_dir_all(&temp).unwrap();
        let mut child = Command::new(env!("CARGO_BIN_EXE_cosim"))
            .arg("--output")
            .arg(dir.join("out"))
            .arg(&script)
            .arg(&fmu)
            .env("TMPDIR", &temp)
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
        assert_eq!(line, "ready\n");
        assert_eq!(std::fs::read_dir(&temp).unwrap().count(), 1, "the FMU is extracted");
        // SAFETY: kill has no memory preconditions; the pid is our own child.
        unsafe { libc::kill(child.id() as i32, signal) };
        let status = child.wait().unwrap();
        assert_eq!(status.signal(), Some(signal), "ended by the signal it got");
        assert_eq!(std::fs::read_dir(&temp).unwrap().count(), 0, "signal {signal}: the extraction folder is gone");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn harmless_description_problems_are_waived_on_request_and_the_others_never() {
    let dir = scratch("validate");
    let harmless = FAULTY_XML.replace(
        "name=\"y\" valueReference=\"0\" causality=\"output\"><Real/>",
        "name=\"y\" valueReference=\"0\" causality=\"output\" initial=\"calculated\"><Real start=\"0\"/>",
    );
    assert_ne!(harmless, FAULTY_XML);
    let fmu = faulty_fmu_described(&dir, "Harmless", &harmless);
    let strict = cosim(&dir, &fmu, "none", LAG);
    assert_eq!(strict.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&strict.stderr).contains("a start value is not allowed with initial=\"calculated\"")
    );
    let lenient = cosim(&dir, &fmu, "none", &lag_without_validation());
    let stderr = String::from_utf8_lossy(&lenient.stderr);
    assert!(lenient.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning")
            && stderr.contains("modelDescription.xml:7:")
            && stderr.contains("validation relaxed"),
        "{stderr}"
    );
    assert_eq!(csv_rows(&dir.join("out/lag.csv")).len(), 11);
    // An index out of range is never waived: the master would read past the variables.
    let broken =
        harmless.replace("<Unknown index=\"1\" dependencies=\"\"/>", "<Unknown index=\"9\" dependencies=\"\"/>");
    let fmu = faulty_fmu_described(&dir, "Broken", &broken);
    let out = Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["simulate", "--no-validate", "--output"])
        .arg(dir.join("broken.csv"))
        .arg(&fmu)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("index 9 is not in 1..2"), "{stderr}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_hyphenated_model_identifier_loads_with_validation_relaxed() {
    // As an Overture exporter names its FMUs: the binary is an ordinary file name.
    let dir = scratch("hyphenated");
    let fmu = common::faulty_fmu_identified(&dir, "Hyphenated", "watertank-Standalone");
    let strict = cosim(&dir, &fmu, "none", LAG);
    assert_eq!(strict.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&strict.stderr)
        .contains(":3: modelIdentifier=\"watertank-Standalone\" is not a C identifier"));
    let lenient = cosim(&dir, &fmu, "none", &lag_without_validation());
    let stderr = String::from_utf8_lossy(&lenient.stderr);
    assert!(lenient.status.success(), "{stderr}");
    assert!(stderr.contains("warning") && stderr.contains("is not a C identifier"), "{stderr}");
    assert_eq!(csv_rows(&dir.join("out/lag.csv")).len(), 11);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn input_events_add_a_communication_point_where_a_table_jumps_when_asked() {
    let dir = scratch("input-events");
    let discrete_xml = FAULTY_XML.replace(
        "causality=\"input\"><Real start=\"0\"/>",
        "causality=\"input\" variability=\"discrete\"><Real start=\"0\"/>",
    );
    let fmu = faulty_fmu_described(&dir, "Discrete", &discrete_xml);
    let table = "{ t = {0, 0.0137}, v = {0, 1} }";
    let times = |events: &str| -> Vec<f64> {
        recorded(&dir, &fmu, "none", &format!("stop = 0.03, step = 0.01, input_events = {events}"), table)
            .iter()
            .map(|r| r[0])
            .collect()
    };
    assert_eq!(times("false"), vec![0.0, 0.01, 0.02, 0.03]);
    let with_events = times("true");
    assert_eq!(with_events, vec![0.0, 0.01, 0.0137, 0.02, 0.03], "the grid points stay where they were");
    let _ = std::fs::remove_dir_all(dir);
}
