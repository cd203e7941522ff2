//! The master end to end: our two FMUs in closed loop against a plain loop of the
//! same FMI calls, evaluation order, algebraic loops, broken scripts, FMU errors
//! mid-run and hostile archives.

mod common;

use ailc_controller::Controller;
use cosim::script::{run_file, Output};
use rigid_flex_manipulator::Plant;
use std::path::{Path, PathBuf};
use testkit::pack_built;

struct Scratch {
    dir: PathBuf,
    plant: PathBuf,
    ctrl: PathBuf,
}

impl Scratch {
    fn new(test: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("cosim-{test}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let plant = pack_built::<Plant>("rigid-flex-manipulator", &dir);
        let ctrl = pack_built::<Controller>("ailc-controller", &dir);
        Scratch { dir, plant, ctrl }
    }

    /// Runs a script (text) with `PLANT` and `CTRL` replaced by the FMU paths.
    fn run(&self, name: &str, script: &str) -> Result<PathBuf, String> {
        let path = self.dir.join(name);
        let text = script
            .replace("PLANT", &self.plant.display().to_string())
            .replace("CTRL", &self.ctrl.display().to_string());
        std::fs::write(&path, text).unwrap();
        let out = self.dir.join("out");
        run_file(&path, Output::new(out.clone()), &[]).map(|_| out)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

const H: f64 = 2.5e-4;
/// What CLOSED_LOOP records.
const RECORDED: &[&str] = &[
    "plant.theta1",
    "plant.theta2",
    "plant.theta3",
    "plant.w_tip",
    "ctrl.tau1",
    "ctrl.tau2",
    "ctrl.tau3",
    "plant.tau_sat1",
];
const STOP: f64 = 0.25;

const CLOSED_LOOP: &str = r#"
local sys = cosim.system{ start = 0, stop = 0.25, step = 2.5e-4 }
sys:add("plant", "PLANT")
sys:add("ctrl", "CTRL")
sys:set{ ["plant.saturation"] = false, ["ctrl.memory_file"] = cosim.output .. "/memory.csv" }
for i = 1, 3 do
  sys:connect("plant.theta" .. i, "ctrl.theta" .. i)
  sys:connect("plant.dtheta" .. i, "ctrl.dtheta" .. i)
  sys:connect("ctrl.tau" .. i, "plant.tau" .. i)
end
local pi = math.pi
sys:input("plant.d1", function(t) return 0.24 * (0.3 * math.sin(pi * t)) + math.cos(5 * pi * t) end)
sys:input("plant.d2", function(t) return 0.32 * (0.5 * math.sin(pi * t)) + math.cos(2 * pi * t) end)
sys:input("plant.d3", function(t) return 0.28 * (0.3 * math.sin(pi * t)) + math.cos(4 * pi * t) end)
sys:record{"plant.theta1", "plant.theta2", "plant.theta3", "plant.w_tip", "ctrl.tau1", "ctrl.tau2", "ctrl.tau3", "plant.tau_sat1"}
for k = 1, 2 do sys:run():csv("trial" .. k .. ".csv") end
"#;

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_string).collect();
    let rows = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    (header, rows)
}

#[test]
fn closed_loop_equals_a_plain_loop_of_the_same_calls_trial_by_trial() {
    let s = Scratch::new("equal");
    let out = s.run("loop.lua", CLOSED_LOOP).unwrap();
    let recording = testkit::Recording { variables: RECORDED, decimation: 1 };
    let reference = testkit::paper_loop(&s.plant, &s.ctrl, 2, STOP, H, &s.dir.join("plain-memory.csv"), &recording);
    for k in 0..2 {
        let (header, rows) = read_csv(&out.join(format!("trial{}.csv", k + 1)));
        assert_eq!(header[0], "time");
        assert_eq!(header[1..], *RECORDED);
        assert_eq!(rows.len(), reference[k][0].len());
        let worst = rows
            .iter()
            .enumerate()
            .flat_map(|(r, row)| row.iter().zip(&reference[k]).map(move |(x, column)| (x - column[r]).abs()))
            .fold(0.0, f64::max);
        println!("trial {}: largest difference {worst:e}", k + 1);
        assert!(worst <= 1e-12, "trial {} differs by {worst}", k + 1);
        // Same-instant rows: the plant's saturated torque input is the controller's command at t.
        assert!(rows.iter().all(|r| r[8] == r[5]));
    }
    assert_ne!(reference[0], reference[1], "the second trial learned");
}

#[test]
fn signal_expressions_drive_inputs_exactly_as_the_lua_functions_they_spell() {
    let s = Scratch::new("signals");
    let functions = s.run("functions.lua", CLOSED_LOOP).unwrap();
    let by_function: Vec<String> =
        (1..=2).map(|k| std::fs::read_to_string(functions.join(format!("trial{k}.csv"))).unwrap()).collect();
    let mut script = CLOSED_LOOP.to_string();
    for (gain, amplitude, cosine) in [("0.24", "0.3", "5"), ("0.32", "0.5", "2"), ("0.28", "0.3", "4")] {
        let function =
            format!("function(t) return {gain} * ({amplitude} * math.sin(pi * t)) + math.cos({cosine} * pi * t) end");
        assert!(script.contains(&function));
        let frequency = cosine.parse::<f64>().unwrap() / 2.0;
        let signal = format!(
            "{gain} * cosim.sine{{ amplitude = {amplitude}, frequency = 0.5 }} + cosim.cosine{{ frequency = {frequency} }}"
        );
        script = script.replace(&function, &signal);
    }
    std::fs::remove_file(functions.join("memory.csv")).unwrap(); // both runs start from trial 1
    let signals = s.run("signals.lua", &script).unwrap();
    for (k, expected) in by_function.iter().enumerate() {
        let got = std::fs::read_to_string(signals.join(format!("trial{}.csv", k + 1))).unwrap();
        assert!(got == *expected, "trial {} differs", k + 1);
    }
}

#[test]
fn jacobi_stepping_delays_feedthrough_by_one_step() {
    let s = Scratch::new("jacobi");
    let out = s.run("jacobi.lua", &CLOSED_LOOP.replace("step = 2.5e-4 }", "step = 2.5e-4, jacobi = true }")).unwrap();
    let (_, rows) = read_csv(&out.join("trial1.csv"));
    // Plant input tau1 at row i is the controller's command from before its inputs at t_i.
    let delayed = rows.windows(2).skip(1).all(|w| w[1][8] != w[1][5]);
    assert!(delayed, "with Jacobi the command reaches the plant one step late");
}

#[test]
fn an_algebraic_loop_is_reported_with_its_variables() {
    let s = Scratch::new("loop");
    let e = s
        .run(
            "alg.lua",
            r#"
local sys = cosim.system{ stop = 0.01, step = 1e-3 }
sys:add("a", "PLANT")
sys:add("b", "PLANT")
sys:connect("a.tau_sat1", "b.tau1")
sys:connect("b.tau_sat1", "a.tau1")
sys:run()
"#,
        )
        .unwrap_err();
    assert!(
        e.contains("algebraic loop") && e.contains("a.tau_sat1 -> b.tau1") && e.contains("b.tau_sat1 -> a.tau1"),
        "{e}"
    );
}

#[test]
fn broken_scripts_say_file_and_line() {
    let s = Scratch::new("broken");
    let e = s.run("syntax.lua", "local x = 1\nlocal y = = 2\n").unwrap_err();
    assert!(e.contains("syntax.lua:2:"), "{e}");
    let e = s.run("unknown.lua", "local sys = cosim.system{ stop = 1, step = 0.1 }\nsys:add('p', 'PLANT')\nsys:connect('p.theta1', 'p.nothing')\n").unwrap_err();
    assert!(e.contains("has no variable 'nothing'") && e.contains("unknown.lua:3"), "{e}");
    let e = s.run("causality.lua", "local sys = cosim.system{ stop = 1, step = 0.1 }\nsys:add('p', 'PLANT')\nsys:connect('p.theta1', 'p.theta2')\n").unwrap_err();
    assert!(e.contains("not an input"), "{e}");
    let e = s
        .run(
            "type.lua",
            "local sys = cosim.system{ stop = 1, step = 0.1 }\nsys:add('p', 'PLANT')\nsys:set('p.n_modes', 'four')\n",
        )
        .unwrap_err();
    assert!(e.contains("'p.n_modes' is Integer, not a string"), "{e}");
    let e = s
        .run("input.lua", "local sys = cosim.system{ stop = 0.01, step = 1e-3 }\nsys:add('p', 'PLANT')\nsys:input('p.d1', function(t) error('bad signal') end)\nsys:run()\n")
        .unwrap_err();
    assert!(e.contains("bad signal") && e.contains("input.lua:3"), "{e}");
}

#[test]
fn fmu_errors_mid_run_name_the_instance_and_function_and_results_so_far_stay() {
    let s = Scratch::new("midrun");
    let script = r#"
local sys = cosim.system{ stop = 0.01, step = 1e-3 }
sys:add("ctrl", "CTRL")
sys:record("ctrl.tau1")
sys:run():csv("first.csv")
sys:set("ctrl.memory_file", "/nonexistent-folder/memory.csv")
sys:run()
"#;
    let e = s.run("midrun.lua", script).unwrap_err();
    // The controller refuses an unwritable memory path when the trial starts, not after
    // the whole trial at fmi2Terminate (issue 13, item 22).
    assert!(
        e.contains("ctrl: fmi2ExitInitializationMode returned fmi2Error")
            && e.contains("/nonexistent-folder/memory.csv"),
        "{e}"
    );
    assert!(s.dir.join("out/first.csv").is_file(), "results written before the error stay");
    let e = s.run("nan.lua", "local sys = cosim.system{ stop = 0.01, step = 1e-3 }\nsys:add('p', 'PLANT')\nsys:input('p.d1', function(t) return 0/0 end)\nsys:run()\n").unwrap_err();
    assert!(e.contains("input p.d1 at t = 0 is NaN"), "{e}");
}

#[test]
fn hostile_archives_fail_cleanly_and_writes_stay_in_the_output_folder() {
    let s = Scratch::new("hostile");
    let evil = s.dir.join("evil.fmu");
    {
        use std::io::Write;
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&evil).unwrap());
        zip.start_file("../escaped.txt", zip::write::SimpleFileOptions::default()).unwrap();
        zip.write_all(b"x").unwrap();
        zip.finish().unwrap();
    }
    let e =
        s.run("evil.lua", &format!("local sys = cosim.system{{}}\nsys:add('e', '{}')\n", evil.display())).unwrap_err();
    assert!(e.contains("'../escaped.txt'") && e.contains("outside"), "{e}");
    assert!(!std::env::temp_dir().join("escaped.txt").exists());
    let e = s.run("escape.lua", "local sys = cosim.system{ stop = 0.01, step = 1e-3 }\nsys:add('c', 'CTRL')\nsys:run():csv('../outside.csv')\n").unwrap_err();
    assert!(e.contains("below the output folder"), "{e}");
    assert!(!s.dir.join("outside.csv").exists());
}

#[test]
fn the_cli_exits_non_zero_on_errors() {
    let s = Scratch::new("cli");
    let script = s.dir.join("fail.lua");
    std::fs::write(&script, "print('hello')\nerror('stop here')\n").unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
        .arg("--output")
        .arg(s.dir.join("o"))
        .arg(&script)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("fail.lua:2: stop here"), "{stderr}");
    assert_eq!(String::from_utf8_lossy(&out.stdout), "hello\n");
}

#[test]
fn trials_in_pieces_and_saved_states_repeat_the_run() {
    // With the plant as Co-Simulation, and as Model Exchange under BDF (the solver's
    // own state, its history included, is saved and restored with the FMU's; forward
    // Euler is unstable on the plant's modes at this step).
    for plant_as in ["", ", { interface = \"me\", solver = \"bdf\" }"] {
        pieces_repeat_the_run(plant_as);
    }
}

fn pieces_repeat_the_run(plant_as: &str) {
    let s = Scratch::new("pieces");
    let script =
        CLOSED_LOOP.replace("sys:add(\"plant\", \"PLANT\")", &format!("sys:add(\"plant\", \"PLANT\"{plant_as})"));
    let script = script.replace(
        "for k = 1, 2 do sys:run():csv(\"trial\" .. k .. \".csv\") end",
        r#"
sys:run():csv("whole.csv")
sys:set("ctrl.memory_file", cosim.output .. "/memory2.csv")
sys:initialize()
sys:step_until(0.1)
assert(math.abs(sys:time() - 0.1) < 1e-12, "time " .. sys:time())
local saved = sys:save_state()
sys:step_until(0.2)
local first = sys:get("plant.theta2")
sys:restore_state(saved)
assert(math.abs(sys:time() - 0.1) < 1e-12)
sys:step_until(0.2)
assert(sys:get("plant.theta2") == first, "restored run differs")
sys:step_until(1.0)
sys:finish():csv("pieces.csv")
"#,
    );
    let out = s.run("pieces.lua", &script).unwrap();
    let (_, whole) = read_csv(&out.join("whole.csv"));
    let (_, pieces) = read_csv(&out.join("pieces.csv"));
    assert_eq!(whole, pieces, "{plant_as}: a trial run in pieces, with a state restored midway, equals the whole run");
}

#[test]
fn parallel_workers_give_the_results_of_sequential_runs_in_job_order() {
    let s = Scratch::new("parallel");
    let script = r#"
local function final_angle(torque)
  local sys = cosim.system{ stop = 0.05, step = 1e-3 }
  sys:add("plant", "PLANT")
  sys:set("plant.saturation", false)
  sys:input("plant.tau1", torque)
  sys:record("plant.theta1")
  return sys:run():summary("plant.theta1").final
end
if cosim.job then return { torque = cosim.job.torque, angle = final_angle(cosim.job.torque) } end
local jobs = {}
for k = 1, 5 do jobs[k] = { torque = 0.5 * k } end
local results = cosim.parallel{ jobs = jobs, workers = 2 }
assert(#results == 5, "five results")
for k = 1, 5 do
  assert(results[k].torque == 0.5 * k, "job order")
  assert(results[k].angle == final_angle(0.5 * k), "worker result differs from a sequential run")
end
"#;
    s.run("parallel.lua", script).unwrap();
    let e = s
        .run("bad.lua", "if cosim.job then error('worker failed') end\ncosim.parallel{ jobs = { {} } }\n")
        .unwrap_err();
    assert!(e.contains("parallel job 1") && e.contains("worker failed"), "{e}");
}

#[test]
fn variable_communication_steps_follow_the_step_function() {
    let s = Scratch::new("variable");
    let script = r#"
local function final(step)
  local sys = cosim.system{ stop = 0.2, step = step }
  sys:add("plant", "PLANT")
  sys:set("plant.saturation", false)
  -- Sub-steps of 0.25 ms on either grid, so only the grid differs.
  sys:set("plant.max_step", 2.5e-4)
  sys:input("plant.tau1", 0.5)
  sys:record("plant.theta1")
  return sys:run()
end
local variable = final(function(t) if t < 0.1 - 1e-9 then return 2.5e-4 else return 1e-3 end end)
local time = variable:column("time")
assert(#time == 401 + 100, "points: " .. #time)
assert(math.abs(time[402] - time[401] - 1e-3) < 1e-12 and math.abs(time[2] - 2.5e-4) < 1e-15)
assert(time[#time] == 0.2, "ends exactly at stop")
-- With a constant input the communication grid must not change the motion.
local fixed = final(2.5e-4)
local a, b = variable:summary("plant.theta1").final, fixed:summary("plant.theta1").final
assert(math.abs(a - b) < 1e-9 * math.abs(b), string.format("%.17g vs %.17g", a, b))
"#;
    s.run("variable.lua", script).unwrap();
    // An FMU that declares it cannot take variable steps is refused before it runs.
    let xml = fmi_export::fmi2::xml::model_description::<Plant>()
        .replace("canHandleVariableCommunicationStepSize=\"true\"", "canHandleVariableCommunicationStepSize=\"false\"");
    let binary = std::fs::read(testkit::built_library("rigid-flex-manipulator")).unwrap();
    let fixed_only = s.dir.join("FixedOnly.fmu");
    let contents = fmu_pack::Contents {
        platform: fmu_pack::FMI2_LINUX,
        model_identifier: "RigidFlexManipulator3D",
        model_description: &xml,
        binary: &binary,
        documentation: "",
    };
    fmu_pack::write_fmu(&fixed_only, &contents).unwrap();
    let e = s
        .run("refused.lua", &format!("local sys = cosim.system{{ stop = 0.01, step = function(t) return 1e-3 end }}\nsys:add('p', '{}')\nsys:run()\n", fixed_only.display()))
        .unwrap_err();
    assert!(e.contains("'p' cannot handle variable communication steps"), "{e}");
}

#[test]
fn csv_signals_drive_inputs_by_interpolation() {
    let s = Scratch::new("csv");
    std::fs::write(s.dir.join("torque.csv"), "time,tau,other\n0,0,9\n0.1,1,9\n0.2,1,9\n").unwrap();
    let script = format!(
        r#"
local signal = cosim.csv("{}", "tau")
assert(#signal.t == 3 and signal.v[2] == 1)
local sys = cosim.system{{ stop = 0.2, step = 0.05 }}
sys:add("plant", "PLANT")
sys:set("plant.saturation", false)
sys:input("plant.tau1", signal)
sys:record("plant.tau_sat1")
local column = sys:run():column("plant.tau_sat1")
assert(column[1] == 0 and math.abs(column[2] - 0.5) < 1e-15 and column[3] == 1, table.concat(column, " "))
local ok, err = pcall(cosim.csv, "{}", "missing")
assert(not ok and tostring(err):find("no column 'missing'"), tostring(err))
"#,
        s.dir.join("torque.csv").display(),
        s.dir.join("torque.csv").display()
    );
    s.run("csv.lua", &script).unwrap();
}

#[test]
fn hostile_scripts_and_inputs_get_clear_errors() {
    let s = Scratch::new("hostile-scripts");
    let plant = "local sys = cosim.system{ stop = 0.01, step = 1e-3 }\nsys:add('p', 'PLANT')\n";
    let nan_table = format!("{plant}sys:input('p.d1', {{ t = {{0, 0/0}}, v = {{0, 1}} }})\nsys:run()\n");
    let e = s.run("nan_table.lua", &nan_table).unwrap_err();
    assert!(e.contains("nan_table.lua:3:") && e.contains("table times must be finite numbers, not NaN"), "{e}");
    std::fs::write(s.dir.join("nan.csv"), "time,d\n0,0\nnan,1\n").unwrap();
    let nan_csv = format!("{plant}sys:input('p.d1', cosim.csv('{}', 'd'))\n", s.dir.join("nan.csv").display());
    let e = s.run("nan_csv.lua", &nan_csv).unwrap_err();
    assert!(e.contains("table times must be finite numbers"), "{e}");
    let e = s.run("nan_step.lua", &format!("{plant}sys:initialize()\nsys:step_until(0/0)\n")).unwrap_err();
    assert!(e.contains("step_until needs a time, got NaN"), "{e}");
    // Without the `if cosim.job` guard every worker would start workers of its own.
    let e = s.run("unguarded.lua", "cosim.parallel{ jobs = { {}, {} }, workers = 1 }\n").unwrap_err();
    assert!(e.contains("cosim.parallel was called from one of its workers"), "{e}");
}

#[test]
fn job_keys_and_values_keep_their_lua_types_across_workers() {
    let s = Scratch::new("job-types");
    let script = r#"
if cosim.job then
  return { string_key = cosim.job["01"], integer = math.type(cosim.job.n), [7] = "seven" }
end
local r = cosim.parallel{ jobs = { { ["01"] = "kept", n = 3 } } }[1]
assert(r.string_key == "kept", "the key '01' stays a string")
assert(r.integer == "integer", "3 stays an integer, not " .. tostring(r.integer))
assert(r[7] == "seven", "integer keys stay integers")
"#;
    s.run("types.lua", script).unwrap();
}

#[test]
fn csv_inputs_accept_quoted_headers_and_booleans_and_strings_can_be_read() {
    let s = Scratch::new("csv-quoted");
    std::fs::write(s.dir.join("in.csv"), "\"time\",\"d\",\"on\"\n0,0,false\n1,2,true\n").unwrap();
    let script = format!(
        r#"
local d = cosim.csv("{csv}", "d")
assert(d.v[2] == 2, "quoted header found")
local on = cosim.csv("{csv}", "on")
assert(on.v[1] == 0 and on.v[2] == 1, "false and true read as 0 and 1")
local sys = cosim.system{{ stop = 0.01, step = 1e-3 }}
sys:add("ctrl", "CTRL")
sys:set("ctrl.learning", false)
sys:set("ctrl.memory_file", "kept.csv")
sys:record("ctrl.memory_file", "ctrl.learning")
local t = sys:run()
t:csv("strings.csv")
assert(t:column("ctrl.memory_file")[1] == "kept.csv", "a String column holds text")
assert(sys:get("ctrl.memory_file") == "kept.csv", "a String reads back as text")
assert(sys:get("ctrl.learning") == false, "a Boolean reads back as a boolean")
"#,
        csv = s.dir.join("in.csv").display()
    );
    let out = s.run("quoted.lua", &script).unwrap();
    let written = std::fs::read_to_string(out.join("strings.csv")).unwrap();
    assert_eq!(written.lines().nth(1), Some("0.0,\"kept.csv\",0"), "quoted text, a whole-number Boolean: {written}");
}

#[test]
fn one_call_simulates_one_fmu_and_a_system_lists_what_an_fmu_declares() {
    let s = Scratch::new("simulate");
    let script = r#"
local t = cosim.simulate{ fmu = "PLANT", stop = 0.1, step = 0.01, set = { g = 9.81, theta2_0 = 0.5 }, output = "sim.csv" }
assert(#t:column("time") == 11, "11 rows")
assert(t:column("theta2")[11] ~= 0.5, "the arm moved under gravity")
local sys = cosim.system{}
sys:add("p", "PLANT")
local found
for _, v in ipairs(sys:variables("p")) do
  if v.name == "J1" then found = v end
end
assert(found.causality == "parameter" and found.type == "Real" and found.start == 0.15, "J1 as declared")
local e = sys:experiment("p")
assert(e.start == 0 and e.stop == 10 and e.step == 0.00025, "the DefaultExperiment")
"#;
    let out = s.run("simulate.lua", script).unwrap();
    let (names, rows) = read_csv(&out.join("sim.csv"));
    assert_eq!(names[0], "time");
    assert!(names.contains(&"theta2".to_string()) && names.iter().all(|n| !n.contains('.')), "{names:?}");
    assert_eq!(rows.len(), 11);
    let e = s.run("typo.lua", "cosim.simulate{ fmu = 'PLANT', stpo = 1 }\n").unwrap_err();
    assert!(e.contains("unknown option stpo"), "{e}");
}

#[test]
fn a_symbolic_link_inside_the_output_folder_cannot_lead_results_out_of_it() {
    let s = Scratch::new("symlink-out");
    let outside = s.dir.join("elsewhere");
    std::fs::create_dir_all(s.dir.join("out")).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    std::os::unix::fs::symlink(&outside, s.dir.join("out/link")).unwrap();
    std::os::unix::fs::symlink(outside.join("file.svg"), s.dir.join("out/file.svg")).unwrap();
    let plot = "cosim.plot{ file = 'FILE', series = { { name = 'a', x = {0, 1}, y = {0, 1} } } }\n";
    for file in ["link/x.svg", "link/new/x.svg", "file.svg"] {
        let e = s.run("link.lua", &plot.replace("FILE", file)).unwrap_err();
        assert!(e.contains("leads out of the output folder through a symbolic link"), "{file}: {e}");
    }
    assert_eq!(std::fs::read_dir(&outside).unwrap().count(), 0, "nothing landed outside");
    s.run("inside.lua", &plot.replace("FILE", "sub/ok.svg")).unwrap();
    assert!(s.dir.join("out/sub/ok.svg").is_file());
}

#[test]
fn parquet_files_hold_the_trial_as_the_csv_does_and_bad_tables_get_clear_errors() {
    let s = Scratch::new("parquet");
    let out = s
        .run(
            "parquet.lua",
            &format!(
                "{CLOSED_LOOP}\nlocal t = sys:run()\nt:csv('t.csv')\nt:parquet('t.parquet')\n\
                 cosim.write_table('s.parquet', {{ {{ name = 'k', values = {{ 1, 2 }} }}, {{ name = 'x', values = {{ 0.5, 1e-300 }}, unit = 'rad' }} }})"
            ),
        )
        .unwrap();
    let file = std::fs::File::open(out.join("t.parquet")).unwrap();
    let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(file).unwrap();
    let schema = reader.schema().clone();
    assert_eq!(schema.field_with_name("plant.theta1").unwrap().metadata()["unit"], "rad");
    let (names, rows) = read_csv(&out.join("t.csv"));
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    assert_eq!(schema.fields().iter().map(|f| f.name().as_str()).collect::<Vec<_>>(), names);
    let batch = reader.build().unwrap().next().unwrap().unwrap();
    for (k, name) in names.iter().enumerate() {
        let column = batch.column(k).as_any().downcast_ref::<arrow_array::Float64Array>().unwrap();
        let csv: Vec<f64> = rows.iter().map(|r| r[k]).collect();
        assert_eq!(column.values().to_vec(), csv, "{name}: the Parquet values are the CSV's, to the bit");
    }
    let bad = [
        ("{ { name = 'a', values = { 1, 2 } }, { name = 'b', values = { 1 } } }", "'b' has 1 values where 'a' has 2"),
        ("{ { name = 'a', values = { 1, 'x' } } }", "column 'a' holds a string"),
        ("{ { name = 'a', values = { true } } }", "column 'a' holds a boolean"),
        ("{ a = { 1, 2 } }", "columns are a sequence"),
        ("{ { values = { 1 } } }", "every column needs a name"),
    ];
    for (columns, message) in bad {
        let e = s.run("bad.lua", &format!("cosim.write_table('bad.parquet', {columns})")).unwrap_err();
        assert!(e.contains(message) && e.contains("bad.lua:1"), "{e}");
    }
    let e = s.run("outside.lua", "cosim.write_table('../x.parquet', { { name = 'a', values = { 1 } } })").unwrap_err();
    assert!(e.contains("below the output folder"), "{e}");
}

/// `cosim examples/goal.lua` on the packed FMUs: its summary rows by way.
fn goal_summary(s: &Scratch, trials: &str, stop: &str) -> Vec<std::collections::HashMap<String, String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let out = s.dir.join("goal");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["--output", out.to_str().unwrap(), "examples/goal.lua", trials, stop])
        .current_dir(&root)
        .env("COSIM_FMU_DIR", &s.dir)
        .stdout(std::process::Stdio::null())
        .status()
        .unwrap();
    assert!(status.success());
    let text = std::fs::read_to_string(out.join("goal_summary.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header.iter().zip(l.split(',')).map(|(h, v)| (h.to_string(), v.trim_matches('"').to_string())).collect()
        })
        .collect()
}

#[test]
fn the_convergence_verdict_tells_the_papers_law_from_the_shaped_one_and_sees_the_burst() {
    let s = Scratch::new("goal");
    std::fs::rename(&s.plant, s.dir.join("RigidFlexManipulator3D.fmu")).unwrap();
    std::fs::rename(&s.ctrl, s.dir.join("AILCController.fmu")).unwrap();
    let rows = goal_summary(&s, "15", "10");
    let way = |name: &str| rows.iter().find(|r| r["way"] == name).unwrap_or_else(|| panic!("{name}: {rows:?}"));
    let number = |r: &std::collections::HashMap<String, String>, k: &str| r[k].parse::<f64>().unwrap();
    // The paper's law on its own task: e1 and e2 grow, e3 shrinks.
    let paper = way("paper law");
    assert_eq!((paper["verdict_e1"].as_str(), paper["verdict_e2"].as_str()), ("diverging", "diverging"), "{paper:?}");
    assert_eq!(paper["verdict_e3"], "converging", "{paper:?}");
    // Shaped: every joint converges, and without the Q-filter the learned command's
    // alternation grows trial after trial; with it, it does not.
    let (shaped, filtered) = (way("shaping"), way("shaping + Q-filter"));
    for r in [shaped, filtered] {
        assert!((1..=3).all(|i| r[&format!("verdict_e{i}")] == "converging"), "{r:?}");
    }
    assert!(number(shaped, "burst_growth") > 1.1, "{shaped:?}");
    assert!(number(filtered, "burst_growth") <= 1.0 + 1e-3, "{filtered:?}");
    assert!(number(filtered, "max_tau") < 0.2 * number(shaped, "max_tau"), "the burst is what drives the peak");
}

/// The paper's loop with the plant as Model Exchange, integrated by cosim's BDF, and as
/// Co-Simulation: the same learning, trial by trial.
#[test]
fn the_closed_loop_learns_alike_with_the_plant_as_model_exchange() {
    let s = Scratch::new("model-exchange-loop");
    let script = r#"
local function learning_loop(plant_options, memory)
  local sys = cosim.system{ start = 0, stop = 2, step = 2.5e-4, tolerance = 1e-8 }
  sys:add("plant", "PLANT", plant_options)
  sys:add("ctrl", "CTRL")
  sys:set{ ["plant.saturation"] = false, ["ctrl.memory_file"] = cosim.output .. "/" .. memory }
  local pi = math.pi
  local d = { function(t) return 0.24 * (0.3 * math.sin(pi * t)) + math.cos(5 * pi * t) end,
              function(t) return 0.32 * (0.5 * math.sin(pi * t)) + math.cos(2 * pi * t) end,
              function(t) return 0.28 * (0.3 * math.sin(pi * t)) + math.cos(4 * pi * t) end }
  for i = 1, 3 do
    sys:connect("plant.theta" .. i, "ctrl.theta" .. i)
    sys:connect("plant.dtheta" .. i, "ctrl.dtheta" .. i)
    sys:connect("ctrl.tau" .. i, "plant.tau" .. i)
    sys:input("plant.d" .. i, d[i])
    sys:record("ctrl.e" .. i)
  end
  return sys
end
local lines = { "interface,trial,rms_e1,rms_e2,rms_e3" }
for _, way in ipairs({ { "cs", nil, "cs.csv" }, { "me", { interface = "me", solver = "bdf" }, "me.csv" } }) do
  local sys = learning_loop(way[2], way[3])
  for k = 1, 3 do
    local trial = sys:run()
    lines[#lines + 1] = string.format("%s,%d,%.17g,%.17g,%.17g", way[1], k,
      trial:summary("ctrl.e1").rms, trial:summary("ctrl.e2").rms, trial:summary("ctrl.e3").rms)
  end
end
local f = assert(io.open(cosim.output .. "/rms.csv", "w"))
f:write(table.concat(lines, "\n"), "\n")
f:close()
"#;
    let out = s.run("me_loop.lua", script).unwrap();
    let (_, rows) = {
        let text = std::fs::read_to_string(out.join("rms.csv")).unwrap();
        let mut lines = text.lines();
        let header: Vec<String> = lines.next().unwrap().split(',').map(str::to_string).collect();
        let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').skip(1).map(|x| x.parse().unwrap()).collect()).collect();
        (header, rows)
    };
    let (cs, me) = rows.split_at(3);
    for (c, m) in cs.iter().zip(me) {
        for joint in 1..=3 {
            let relative = (m[joint] - c[joint]).abs() / c[joint];
            println!(
                "trial {}: rms e{joint} {:.6e} (CS) {:.6e} (ME), relative {relative:.1e}",
                c[0], c[joint], m[joint]
            );
            assert!(relative < 1e-4, "trial {} e{joint}: {relative:e}", c[0]);
        }
    }
    // The paper's law on its task: e3 falls from trial to trial (e1 and e2 grow; see
    // the convergence verdict's test).
    assert!(cs[2][3] < 0.2 * cs[0][3], "the loop learns: e3 falls from trial 1 to 3");
}

/// The same archives as FMI 3.0 (their one binary exports both versions), in dir/fmi3/.
fn pack_fmi3(s: &Scratch) -> (PathBuf, PathBuf) {
    (
        testkit::pack_built_fmi3::<Plant>("rigid-flex-manipulator", &s.dir),
        testkit::pack_built_fmi3::<Controller>("ailc-controller", &s.dir),
    )
}

#[test]
fn the_paper_campaign_with_fmi3_units_equals_the_one_with_fmi2_units_bit_for_bit() {
    let s = Scratch::new("fmi3-paper");
    std::fs::rename(&s.plant, s.dir.join("RigidFlexManipulator3D.fmu")).unwrap();
    std::fs::rename(&s.ctrl, s.dir.join("AILCController.fmu")).unwrap();
    pack_fmi3(&s);
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let campaign = |fmus: &Path, out: &str| {
        let out = s.dir.join(out);
        let status = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
            .args(["--output", out.to_str().unwrap(), "examples/paper.lua", "3", "0.5"])
            .current_dir(&root)
            .env("COSIM_FMU_DIR", fmus)
            .stdout(std::process::Stdio::null())
            .status()
            .unwrap();
        assert!(status.success());
        out
    };
    let (two, three) = (campaign(&s.dir, "fmi2"), campaign(&s.dir.join("fmi3"), "fmi3"));
    let mut compared = 0;
    for entry in std::fs::read_dir(&two).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "csv") {
            let name = path.file_name().unwrap();
            assert_eq!(std::fs::read(&path).unwrap(), std::fs::read(three.join(name)).unwrap(), "{name:?}");
            compared += 1;
        }
    }
    // summary.csv, the baseline's and each trial's rows.
    assert!(compared >= 5, "{compared} CSV files");
}

#[test]
fn fmi3_and_fmi2_units_run_side_by_side_in_one_system_cs_and_me() {
    let s = Scratch::new("fmi3-mixed");
    let (plant3, ctrl3) = pack_fmi3(&s);
    let run = |name: &str, plant: &Path, ctrl: &Path, plant_options: &str| {
        let script = CLOSED_LOOP
            .replace("sys:add(\"plant\", \"PLANT\")", &format!("sys:add(\"plant\", \"PLANT\"{plant_options})"))
            .replace("PLANT", &plant.display().to_string())
            .replace("CTRL", &ctrl.display().to_string())
            .replace("cosim.output .. \"/memory.csv\"", &format!("cosim.output .. \"/{name}-memory.csv\""))
            .replace("\"trial\" .. k", &format!("\"{name}-trial\" .. k"));
        let path = s.dir.join(format!("{name}.lua"));
        std::fs::write(&path, script).unwrap();
        let out = s.dir.join("out");
        run_file(&path, Output::new(out.clone()), &[]).unwrap();
        (1..=2).map(|k| std::fs::read(out.join(format!("{name}-trial{k}.csv"))).unwrap()).collect::<Vec<_>>()
    };
    let reference = run("fmi2", &s.plant, &s.ctrl, "");
    // An FMI 3.0 plant with the FMI 2.0 controller, and the other way round.
    assert_eq!(run("plant3", &plant3, &s.ctrl, ""), reference);
    assert_eq!(run("ctrl3", &s.plant, &ctrl3, ""), reference);
    // The plant as Model Exchange, integrated by cosim's BDF, through either version's functions.
    let me = ", { interface = \"me\", solver = \"bdf\" }";
    assert_eq!(run("me3", &plant3, &ctrl3, me), run("me2", &s.plant, &s.ctrl, me));
    // The importer's own loop over the FMI 3.0 archives gives cosim's rows.
    let recording = testkit::Recording { variables: RECORDED, decimation: 1 };
    let plain3 = testkit::paper_loop(&plant3, &ctrl3, 2, STOP, H, &s.dir.join("plain3-memory.csv"), &recording);
    let plain2 = testkit::paper_loop(&s.plant, &s.ctrl, 2, STOP, H, &s.dir.join("plain2-memory.csv"), &recording);
    assert_eq!(plain3, plain2);
}

/// `cosim simulate` on the FMI 3.0 probe: (exit status, stdout + stderr, the CSV's path).
fn simulate_probe3(s: &Scratch, fmu: &Path, args: &[&str]) -> (bool, String, PathBuf) {
    let csv = s.dir.join("probe3.csv");
    let _ = std::fs::remove_file(&csv);
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_cosim"))
        .args(["simulate", fmu.to_str().unwrap(), "--output", csv.to_str().unwrap()])
        .args(args)
        .output()
        .unwrap();
    let text = format!("{}{}", String::from_utf8_lossy(&output.stdout), String::from_utf8_lossy(&output.stderr));
    (output.status.success(), text, csv)
}

#[test]
fn an_fmi3_fmu_that_lacks_exports_runs_while_none_of_them_is_called() {
    let s = Scratch::new("probe3");
    let fmu = common::probe3_fmu(&s.dir, "probe3");
    let only = ["--record", "y", "--record", "mode"];
    let (ok, text, csv) = simulate_probe3(&s, &fmu, &[&only[..], &["--set", "u=2", "--set", "y0=1"]].concat());
    assert!(ok, "{text}");
    // It exports 10 of the 75 functions: the others are listed, and it runs, since none is called.
    assert!(text.contains("lacks 65 of FMI 3.0's 75 functions") && text.contains("fmi3GetFloat32"), "{text}");
    let (header, rows) = read_csv(&csv);
    assert_eq!(header, ["time", "y", "mode"]);
    // fixedInternalStepSize 0.1 is the default step (fmpy's rule), not the DefaultExperiment's 0.5.
    assert_eq!(rows.len(), 21);
    for (k, row) in rows.iter().enumerate() {
        assert!((row[0] - 0.1 * k as f64).abs() < 1e-12);
        assert!((row[1] - (1.0 + 2.0 * row[0])).abs() < 1e-12, "y = y0 + u t: {row:?}");
        // The Enumeration arrives through fmi3GetInt64 as an integer.
        assert_eq!(row[2], (k % 3) as f64);
    }
    // terminateSimulation from fmi3DoStep ends the run where the FMU got to.
    let (ok, text, csv) = simulate_probe3(&s, &fmu, &[&only[..], &["--set", "stop_at=1.05"]].concat());
    assert!(ok, "{text}");
    assert!(text.contains("asked to end the run at t = 1.1"), "{text}");
    assert!((read_csv(&csv).1.last().unwrap()[0] - 1.1).abs() < 1e-12);
    // A call to a function the FMU lacks is an error naming it.
    let (ok, text, _) = simulate_probe3(&s, &fmu, &["--record", "samples"]);
    assert!(!ok && text.contains("does not export fmi3GetFloat32"), "{text}");
}

/// A CSV of numbers and texts read back: the header and each row's fields as written.
fn read_fields(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let split = |line: &str| {
        let (mut fields, mut field, mut quoted) = (Vec::new(), String::new(), false);
        for c in line.chars() {
            match c {
                '"' => quoted = !quoted,
                ',' if !quoted => fields.push(std::mem::take(&mut field)),
                c => field.push(c),
            }
        }
        fields.push(field);
        fields
    };
    let mut lines = text.lines();
    (split(lines.next().unwrap()), lines.map(split).collect())
}

/// Arrays of every FMI 3.0 type, a matrix and Binary: recorded element by element in
/// fmpy's order of types, set by element, and values no 64-bit float holds refused.
#[test]
fn fmi3_arrays_of_every_type_binary_and_wide_integers_are_carried_exactly() {
    let s = Scratch::new("types3");
    let fmu = common::probe3_fmu_built(&s.dir, "types3", &common::probe3_xml(), &["-DALL_EXPORTS"]);
    let (ok, text, csv) = simulate_probe3(
        &s,
        &fmu,
        &["--set", "u_Int8[2]=-5", "--set", "u_UInt64[3]=9007199254740991", "--set", "u_Boolean[2]=true"],
    );
    assert!(ok, "{text}");
    let (header, rows) = read_fields(&csv);
    let element = |name: &str| (1..=3).map(|i| format!("{name}[{i}]")).collect::<Vec<_>>();
    // fmpy's order: Float32, Float64, Int8, ..., UInt64 (an Enumeration among Int64), Boolean.
    let mut expected = vec!["time".to_string()];
    expected.extend(element("samples"));
    expected.extend(element("y_Float32"));
    expected.push("y".into());
    expected.extend((1..=2).flat_map(|i| (1..=3).map(move |j| format!("m[{i},{j}]"))));
    expected.extend(element("y_Float64"));
    for ty in &common::PROBE3_TYPES[2..] {
        match *ty {
            "Int32" => expected.push("events".into()),
            "Int64" => expected.push("mode".into()),
            _ => {}
        }
        expected.extend(element(&format!("y_{ty}")));
    }
    assert_eq!(header, expected);
    // An <Alias> of an output comes after all the variables of its type, as in fmpy.
    let xml = common::probe3_xml().replace(
        r#"causality="output" variability="continuous"/>"#,
        r#"causality="output" variability="continuous"><Alias name="y_alias"/></Float64>"#,
    );
    let aliased = common::probe3_fmu_built(&s.dir, "aliased", &xml, &["-DALL_EXPORTS"]);
    let (ok, text, aliased_csv) = simulate_probe3(&s, &aliased, &[]);
    assert!(ok, "{text}");
    let float64_end = expected.iter().position(|n| n == "y_Float64[3]").unwrap() + 1;
    assert_eq!(read_fields(&aliased_csv).0[float64_end], "y_alias");
    let at = |row: &[String], name: &str| row[header.iter().position(|h| h == name).unwrap()].clone();
    let last = rows.last().unwrap();
    let t: f64 = at(last, "time").parse().unwrap();
    assert_eq!(at(last, "y_Int8[2]"), "-4", "an element set, y = u + 1");
    assert_eq!(at(last, "y_UInt8[3]"), "4");
    assert_eq!(at(last, "y_UInt64[3]"), "9007199254740992", "2^53, the largest whole number carried");
    assert_eq!(at(last, "y_Boolean[1]"), "0");
    assert_eq!(at(last, "y_Boolean[2]"), "0", "u_Boolean[2] set true");
    assert_eq!(at(last, "m[2,3]").parse::<f64>().unwrap(), 23.0 + t, "row-major: m[i,j] = 10 i + j + t");
    assert_eq!(at(last, "samples[2]").parse::<f64>().unwrap(), (2.0 * t) as f32 as f64, "a Float32, widened");
    // Beyond 2^53 a value is refused, not rounded: read (y = 2^53 + 1) and set.
    let (ok, text, _) = simulate_probe3(&s, &fmu, &["--set", "u_UInt64[3]=9007199254740992"]);
    assert!(!ok && text.contains("UInt64 value of vr [209] is beyond 2^53"), "{text}");
    let (ok, text, _) = simulate_probe3(&s, &fmu, &["--record", "big"]);
    assert!(!ok && text.contains("beyond 2^53"), "{text}");
    let (ok, text, _) = simulate_probe3(&s, &fmu, &["--set", "u_UInt64[1]=9007199254740993"]);
    assert!(!ok && text.contains("is not a UInt64 value cosim carries exactly"), "{text}");
    // Out of range, or not whole: refused with the type's name.
    let (ok, text, _) = simulate_probe3(&s, &fmu, &["--set", "u_UInt8[1]=256"]);
    assert!(!ok && text.contains("UInt8"), "{text}");
    // Subscripts count from 1 and stay within the dimensions; an array is named by element.
    let (ok, text, _) = simulate_probe3(&s, &fmu, &["--set", "u_Int16[0]=1"]);
    assert!(!ok && text.contains("'u_Int16' is [3]; subscripts count from 1"), "{text}");
    let (ok, text, _) = simulate_probe3(&s, &fmu, &["--set", "n=4"]);
    assert!(!ok && text.contains("'fmu.n' is a structural parameter"), "{text}");
    let (ok, text, _) = simulate_probe3(&s, &fmu, &["--set", "u_Int16=1"]);
    assert!(!ok && text.contains("name an element, as fmu.u_Int16[1]"), "{text}");
    // Binary in hex, both ways: blob is blob_in reversed.
    let (ok, text, _) =
        simulate_probe3(&s, &fmu, &["--set", "blob_in=0A0b0c", "--record", "blob", "--record", "blob_in"]);
    assert!(ok, "{text}");
    let (header, rows) = read_fields(&csv);
    assert_eq!(header, ["time", "blob", "blob_in"]);
    assert_eq!(rows.last().unwrap()[1..], ["0c0b0a".to_string(), "0a0b0c".to_string()]);
    let (ok, text, _) = simulate_probe3(&s, &fmu, &["--set", "blob_in=xyz"]);
    assert!(!ok && text.contains("hex"), "{text}");
}

/// FMI 3.0 Co-Simulation's Event Mode and early return, as options: an FMU that asks for
/// an event gets it (a row before and one after, as fmpy records them), and one that
/// returns early goes on from where it got to; in a system the events are handled inside
/// the step, and an early return is refused.
#[test]
fn fmi3_event_mode_and_early_return_are_options_and_follow_fmpy() {
    let s = Scratch::new("events3");
    let fmu = common::probe3_fmu_built(&s.dir, "events3", &common::probe3_xml(), &["-DALL_EXPORTS"]);
    let run = |flags: &[&str]| {
        let args = [&["--set", "u=1", "--set", "event_at=0.55", "--record", "y", "--record", "events"][..], flags];
        let (ok, text, csv) = simulate_probe3(&s, &fmu, &args.concat());
        assert!(ok, "{text}");
        read_csv(&csv).1
    };
    // Without the options the FMU is asked for neither: y = u t throughout.
    let plain = run(&[]);
    assert_eq!(plain.len(), 21);
    assert!(plain.iter().all(|r| (r[1] - r[0]).abs() < 1e-12 && r[2] == 0.0), "{plain:?}");
    // Event Mode: the step to 0.6 reaches the event; a row before it (y = 0.6), one after (y reset).
    let events = run(&["--event-mode"]);
    assert_eq!(events.len(), 22);
    let at = events.iter().position(|r| r[0] > 0.59).unwrap();
    assert_eq!((events[at][0], events[at][2]), (events[at + 1][0], 0.0));
    assert!((events[at][1] - 0.6).abs() < 1e-12 && events[at + 1][1] == 0.0 && events[at + 1][2] == 1.0);
    assert!((events.last().unwrap()[1] - 1.4).abs() < 1e-12, "y = t - 0.6 after the event");
    // And early return: the step stops at 0.55, the event is handled there, and the run
    // goes on from 0.55 to the grid's 0.6.
    let early = run(&["--event-mode", "--early-return"]);
    assert_eq!(early.len(), 23);
    let at = early.iter().position(|r| r[0] > 0.54).unwrap();
    assert!((early[at][0] - 0.55).abs() < 1e-12 && (early[at][1] - 0.55).abs() < 1e-12, "{:?}", early[at]);
    assert_eq!((early[at + 1][1], early[at + 1][2]), (0.0, 1.0));
    assert!((early[at + 2][0] - 0.6).abs() < 1e-12 && (early[at + 2][1] - 0.05).abs() < 1e-12);
    // An FMU without Event Mode is refused the option; a system handles events inside
    // its steps and refuses an early return.
    let (ok, text, _) = simulate_probe3(&s, &s.ctrl, &["--event-mode"]);
    assert!(!ok && text.contains("this is an FMI 2.0 FMU"), "{text}");
    let ctrl3 = testkit::pack_built_fmi3::<Controller>("ailc-controller", &s.dir);
    let (ok, text, _) = simulate_probe3(&s, &ctrl3, &["--event-mode"]);
    assert!(!ok && text.contains("does not offer Event Mode (hasEventMode)"), "{text}");
    let system = |options: &str| {
        format!(
            "local sys = cosim.system{{ stop = 1, step = 0.1 }}\nsys:add('a', '{}', {{ {options} }})\n\
             sys:add('b', '{}')\nsys:set{{['a.u'] = 1, ['a.event_at'] = 0.55}}\nsys:connect('a.y', 'b.u')\n\
             sys:record{{'a.y', 'a.events'}}\nsys:run():csv('out.csv')\n",
            fmu.display(),
            fmu.display()
        )
    };
    let out = s.run("system.lua", &system("event_mode = true")).unwrap();
    let (_, rows) = read_csv(&out.join("out.csv"));
    assert_eq!(rows.len(), 11, "no extra rows in a system");
    assert_eq!((rows[6][1], rows[6][2]), (0.0, 1.0), "the event at 0.6 handled inside the step");
    let e = s.run("early.lua", &system("event_mode = true, early_return = true")).unwrap_err();
    assert!(e.contains("returned early at t = 0.55") && e.contains("run alone"), "{e}");
}

/// Arrays connect whole or by element; a connection must not lose values: Float32 to
/// Float64 and Int8 to Int16 widen and are taken, the other way round refused.
#[test]
fn fmi3_connections_widen_and_never_narrow() {
    let s = Scratch::new("connect3");
    let fmu = common::probe3_fmu_built(&s.dir, "types3", &common::probe3_xml(), &["-DALL_EXPORTS"]);
    let script = |connections: &str| {
        format!(
            "local sys = cosim.system{{ stop = 0.3, step = 0.1 }}\n\
             sys:add('a', '{0}')\nsys:add('b', '{0}')\n{connections}\n\
             sys:record{{'b.y_Float64', 'b.y_Int16[3]', 'b.y_Int64[3]'}}\nsys:run():csv('out.csv')\n",
            fmu.display()
        )
    };
    let out = s
        .run(
            "widen.lua",
            &script("sys:connect('a.y_Float32', 'b.u_Float64')\nsys:connect('a.y_Int8', 'b.u_Int16')\nsys:connect('a.y_Int32[1]', 'b.u_Int64[3]')"),
        )
        .unwrap();
    let (header, rows) = read_fields(&out.join("out.csv"));
    assert_eq!(header, ["time", "b.y_Float64[1]", "b.y_Float64[2]", "b.y_Float64[3]", "b.y_Int16[3]", "b.y_Int64[3]"]);
    // a's outputs are u + 1 = (2, 3, 4); b's are those + 1, one step later (a Gauss-Seidel step).
    assert_eq!(rows.last().unwrap()[1..], ["3.0", "4.0", "5.0", "5", "3"].map(String::from));
    // Whole arrays set and read from Lua as tables; an Int64 beyond an Int32 stays exact;
    // a Float32 element takes the nearest Float32 and reads back widened.
    let float32 = (0.1f32 as f64 + 1.0) as f32 as f64;
    s.run(
        "tables.lua",
        &format!(
            "local sys = cosim.system{{ stop = 0.2, step = 0.1 }}\nsys:add('a', '{}')\n\
             sys:set('a.u_Int64', {{1, 5000000000, -3}})\nsys:set{{['a.u_Float32[2]'] = 0.1}}\nsys:run()\n\
             local y = sys:get('a.y_Int64')\nlocal f = sys:get('a.y_Float32')\n\
             local out = io.open('{}', 'w')\n\
             out:write(#y, ' ', y[1], ' ', string.format('%d', y[2]), ' ', y[3], ' ', tostring(f[2] == {float32:?}), ' ', sys:get('a.y_Int64[3]'), ' ', math.type(y[2]))\n\
             out:close()\n",
            fmu.display(),
            s.dir.join("got.txt").display()
        ),
    )
    .unwrap();
    let got = std::fs::read_to_string(s.dir.join("got.txt")).unwrap();
    assert_eq!(got, "3 2 5000000001 -2 true -2 integer");
    for (connection, refused) in [
        ("sys:connect('a.y_Float64', 'b.u_Float32')", "(Real) to 'b.u_Float32[1]' (Float32)"),
        ("sys:connect('a.y_Int16', 'b.u_Int8')", "(Int16) to 'b.u_Int8[1]' (Int8)"),
        ("sys:connect('a.y_Int64[1]', 'b.u_Float64[1]')", "(Int64) to 'b.u_Float64[1]' (Real)"),
        ("sys:connect('a.samples', 'b.u_Float64[1]')", "'a.samples' (3 values) to 'b.u_Float64[1]' (1 values)"),
        ("sys:connect('a.blob', 'b.blob_in')", "Binary variables cannot be connected"),
    ] {
        let e = s.run("narrow.lua", &script(connection)).unwrap_err();
        assert!(e.contains(refused), "{connection}: {e}");
    }
}
