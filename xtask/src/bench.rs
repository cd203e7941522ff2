//! Benchmarks, printing figures (not timed tests):
//! - the plant through its C ABI, both integrators side by side on the test input
//!   (the committed torque table and the paper's disturbances, 5 s) at h = 1 ms and
//!   0.25 ms for n_modes 1, 4, 8, 12: the plan, wall time (fastest of 5 rounds),
//!   real-time factor, cost per communication step, callgrind's instructions per step
//!   of the whole host process (where valgrind exists), the tip and angle errors
//!   against RK4 in 1e-5 s steps at the same n_modes, and the energy drift over 10 s of
//!   free motion after a torque pulse;
//! - the paper campaign through `cosim` against the same FMI calls in a plain Rust loop
//!   and in a Python fmpy loop, in one run: per-trial times, their ratios, and the
//!   master's own time per communication step and connection;
//! - the export layer's cost per fmi2SetReal / fmi2GetReal call;
//! - sweeps: `cosim run` tasks one after another, cosim.parallel on 1 and 2 threads, and
//!   Dask LocalClusters of 1 and 2 workers on the same campaigns
//!   (python/cosim_sweep/bench.py): throughput, efficiency, the task contract's cost.
//!
//! `--quick` runs 1 s for two resolutions so CI keeps the code working; `--max-step X`
//! sets the integrator's largest sub-step instead of the default;
//! COSIM_BASELINE=path/to/another/cosim times that build on trials.lua in the same rounds
//! (a master before and after a change, compared within one run); `plant`, `fmi`,
//! `campaign` or `sweep` runs only that part.

use fmi_export::fmi2::types::Fmi2Status;
use fmi_export::fmi2::xml::{guid, index_of};
use rigid_flex_manipulator::Plant;
use std::time::Instant;
use testkit::{Fmu, Instance};

fn vr(name: &str) -> u32 {
    index_of::<Plant>(name) as u32
}

/// The test input at every communication point of `steps` of `h`: the committed torque
/// table and the paper's disturbances, as (tau1..3, d1..3).
fn test_input(h: f64, steps: usize) -> Vec<[f64; 6]> {
    let table = testkit::torque_table();
    (0..steps)
        .map(|i| {
            let (tau, d) = testkit::test_input(&table, i, h);
            [tau[0], tau[1], tau[2], d[0], d[1], d[2]]
        })
        .collect()
}

/// Rounds over every configuration; each keeps its fastest round, the one least
/// disturbed by the rest of a shared machine. Rounds rather than back-to-back repeats,
/// so that a slow spell of the machine does not fall on one configuration only.
const ROUNDS: usize = 5;
/// Rounds of the campaign's drivers (the fmpy loop takes most of the time).
const CAMPAIGN_ROUNDS: usize = 3;

/// The plant's settings for one benchmark run.
#[derive(Clone, Copy)]
struct Setup<'a> {
    integrator: &'a str,
    n_modes: i32,
    max_step: Option<f64>,
    h: f64,
}

/// An initialized plant instance with `setup`.
fn plant<'a>(fmu: &'a Fmu, setup: Setup) -> Result<Instance<'a>, String> {
    let inst = Instance::new(fmu, "bench", &guid::<Plant>()).ok_or("instantiation failed")?;
    let check = |s: Fmi2Status, what: &str| {
        if s == Fmi2Status::Ok {
            Ok(())
        } else {
            Err(format!("{what}: {s:?} {:?}", inst.callbacks.messages()))
        }
    };
    check(inst.set_integer(&[vr("n_modes")], &[setup.n_modes]), "n_modes")?;
    let name = std::ffi::CString::new(setup.integrator).map_err(|e| e.to_string())?;
    check(inst.set_string(&[vr("integrator")], &[name]), "integrator")?;
    if let Some(step) = setup.max_step {
        check(inst.set_real(&[vr("max_step")], &[step]), "max_step")?;
    }
    inst.setup(0.0, None);
    check(inst.enter_init(), "fmi2EnterInitializationMode")?;
    check(inst.exit_init(), "fmi2ExitInitializationMode")?;
    Ok(inst)
}

/// One communication step of `inst` per row of `inputs` (tau1..3, d1..3), from `t0`,
/// reading the outputs `read` after each; their values row by row, and the time spent
/// in those calls.
fn drive(
    inst: &Instance,
    setup: Setup,
    t0: f64,
    inputs: &[[f64; 6]],
    read: &[&str],
) -> Result<(Vec<f64>, f64), String> {
    let input_vrs = ["tau1", "tau2", "tau3", "d1", "d2", "d3"].map(vr);
    let read_vrs: Vec<u32> = read.iter().map(|name| vr(name)).collect();
    let mut values = vec![0.0; inputs.len() * read.len()];
    let start = Instant::now();
    for (i, (input, row)) in inputs.iter().zip(values.chunks_exact_mut(read.len())).enumerate() {
        inst.set_real(&input_vrs, input);
        let status = inst.do_step(t0 + i as f64 * setup.h, setup.h);
        if status != Fmi2Status::Ok {
            return Err(format!("doStep: {status:?} {:?}", inst.callbacks.messages()));
        }
        inst.get_real_into(&read_vrs, row).map_err(|s| format!("getReal: {s:?}"))?;
    }
    Ok((values, start.elapsed().as_secs_f64()))
}

/// What the benchmark reads after each step: the angles and the tip deflection.
const READ: [&str; 4] = ["theta1", "theta2", "theta3", "w_tip"];

/// `duration` of the test input; the wall time of its FMI calls and the rows of READ.
fn simulate(fmu: &Fmu, setup: Setup, duration: f64) -> Result<Run, String> {
    // Inputs are tabulated beforehand so that only the FMI calls are timed.
    let inputs = test_input(setup.h, (duration / setup.h).round() as usize);
    let (rows, seconds) = drive(&plant(fmu, setup)?, setup, 0.0, &inputs, &READ)?;
    Ok(Run { seconds, rows })
}

struct Run {
    seconds: f64,
    rows: Vec<f64>,
}

/// The largest |E(t) − E(0.2 s)|/E over `duration` of free motion after a 0.2 s torque
/// pulse, no damping, no gravity.
fn energy_drift(fmu: &Fmu, setup: Setup, duration: f64) -> Result<f64, String> {
    let inst = plant(fmu, setup)?;
    let pulse = vec![[1.0, -0.8, 0.6, 0.0, 0.0, 0.0]; (0.2 / setup.h).round() as usize];
    let (energy, _) = drive(&inst, setup, 0.0, &pulse, &["energy"])?;
    let e0 = *energy.last().ok_or("no pulse")?;
    let free = vec![[0.0; 6]; (duration / setup.h).round() as usize];
    let (energy, _) = drive(&inst, setup, pulse.len() as f64 * setup.h, &free, &["energy"])?;
    Ok(energy.iter().map(|e| (e - e0).abs() / e0).fold(0.0, f64::max))
}

/// `cargo xtask bench __host INTEGRATOR N_MODES H SECONDS [MAX_STEP]`: the plant alone
/// through its C ABI on the test input, for callgrind to count (`instructions_per_step`).
fn host(args: &[String]) -> Result<(), String> {
    let number = |i: usize| {
        args.get(i).and_then(|v| v.parse::<f64>().ok()).ok_or("__host INTEGRATOR N_MODES H SECONDS [MAX_STEP]")
    };
    let integrator = args.first().ok_or("__host needs an integrator")?;
    let setup = Setup { integrator, n_modes: number(1)? as i32, max_step: number(4).ok(), h: number(2)? };
    let fmu = Fmu::load(&library()).map_err(|e| e.to_string())?;
    simulate(&fmu, setup, number(3)?).map(|_| ())
}

fn library() -> std::path::PathBuf {
    crate::root().join("target/release/librigid_flex_manipulator.so")
}

/// Instructions per communication step of the whole host process (`host`) under
/// callgrind: the count for 2T less the count for T, over the steps of T, so that
/// loading, instantiation and the input table cancel. None without valgrind.
fn instructions_per_step(setup: Setup, seconds: f64) -> Result<Option<f64>, String> {
    if std::process::Command::new("valgrind").arg("--version").output().is_err() {
        return Ok(None);
    }
    let exe = std::env::current_exe().map_err(|e| e.to_string())?;
    let scratch = crate::root().join("target/bench");
    std::fs::create_dir_all(&scratch).map_err(|e| e.to_string())?;
    let count = |span: f64| -> Result<f64, String> {
        let out = scratch.join("callgrind.out");
        let mut args = vec![
            "--tool=callgrind".to_string(),
            format!("--callgrind-out-file={}", out.display()),
            exe.display().to_string(),
            "bench".into(),
            "__host".into(),
            setup.integrator.into(),
            setup.n_modes.to_string(),
            setup.h.to_string(),
            span.to_string(),
        ];
        if let Some(step) = setup.max_step {
            args.push(step.to_string());
        }
        let status = std::process::Command::new("valgrind")
            .args(&args)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .status()
            .map_err(|e| e.to_string())?;
        if !status.success() {
            return Err(format!("valgrind {} failed ({status})", args.join(" ")));
        }
        let text = std::fs::read_to_string(&out).map_err(|e| format!("{}: {e}", out.display()))?;
        text.lines()
            .find_map(|line| line.strip_prefix("summary:").or_else(|| line.strip_prefix("totals:")))
            .and_then(|v| v.trim().parse::<f64>().ok())
            .ok_or_else(|| format!("{}: no instruction total", out.display()))
    };
    let steps = (seconds / setup.h).round();
    Ok(Some((count(2.0 * seconds)? - count(seconds)?) / steps))
}

pub fn run(args: &[String]) -> Result<(), String> {
    if args.first().map(String::as_str) == Some("__host") {
        return host(&args[1..]);
    }
    let quick = args.iter().any(|a| a == "--quick");
    let max_step = match args.iter().position(|a| a == "--max-step") {
        Some(i) => Some(
            args.get(i + 1)
                .and_then(|v| v.parse::<f64>().ok())
                .ok_or("--max-step needs a number of seconds, for example --max-step 2.5e-4")?,
        ),
        None => None,
    };
    crate::run(&crate::cargo(), &["build", "--release", "-p", "rigid-flex-manipulator"])?;
    // `plant` or `campaign` alone runs only that part.
    let only = |part: &str| args.iter().any(|a| a == part);
    let all = !only("plant") && !only("fmi") && !only("campaign") && !only("sweep") && !only("me");
    if all || only("plant") {
        plant_table(quick, max_step)?;
    }
    if all || only("fmi") {
        fmi_calls(quick)?;
    }
    if all || only("campaign") {
        campaign(quick)?;
    }
    if all || only("sweep") {
        sweep(quick)?;
    }
    if all || only("me") {
        model_exchange(quick)?;
    }
    Ok(())
}

/// The plant as Model Exchange against the plant as Co-Simulation on the paper's first
/// trial (tests/python/test_model_exchange.py, `bench_model_exchange`).
fn model_exchange(quick: bool) -> Result<(), String> {
    crate::package::build_fmus()?;
    crate::run(&crate::cargo(), &["build", "--release", "-p", "cosim"])?;
    let python = crate::venv_python()?;
    let stop = if quick { "0.2" } else { "10.0" };
    let code = format!(
        "import sys; sys.path.insert(0, 'tests/python'); import test_model_exchange as t; t.bench_model_exchange({stop})"
    );
    crate::run(python.to_str().ok_or("the venv's path is not UTF-8")?, &["-c", &code])
}

/// The sweep benchmark, python/cosim_sweep/bench.py: `cosim run` tasks, cosim.parallel
/// and Dask LocalClusters on the same campaigns, in one run.
fn sweep(quick: bool) -> Result<(), String> {
    crate::package::build_fmus()?;
    crate::run(&crate::cargo(), &["build", "--release", "-p", "cosim"])?;
    let python = crate::venv_python()?;
    let mut args = vec!["-m", "cosim_sweep.bench"];
    if quick {
        args.push("--quick");
    }
    crate::run(python.to_str().ok_or("the venv's path is not UTF-8")?, &args)
}

/// What the export layer costs per call and per value: the controller's fmi2SetReal of
/// its six measurements (as a master sets them each step) and of one value, and
/// fmi2GetReal of its three commands (computed once, then read back).
fn fmi_calls(quick: bool) -> Result<(), String> {
    use ailc_controller::Controller;
    let library = crate::root().join("target/release/libailc_controller.so");
    crate::run(&crate::cargo(), &["build", "--release", "-p", "ailc-controller"])?;
    let fmu = Fmu::load(&library).map_err(|e| e.to_string())?;
    let inst = Instance::new(&fmu, "bench", &guid::<Controller>()).ok_or("instantiation failed")?;
    inst.initialize(0.0, None);
    let vr = |n: &str| index_of::<Controller>(n) as u32;
    let measured: Vec<u32> =
        ["theta1", "theta2", "theta3", "dtheta1", "dtheta2", "dtheta3"].iter().map(|n| vr(n)).collect();
    let commands: Vec<u32> = ["tau1", "tau2", "tau3"].iter().map(|n| vr(n)).collect();
    let calls = if quick { 10_000 } else { 2_000_000 };
    let per_call = |f: &mut dyn FnMut(usize)| {
        (0..ROUNDS)
            .map(|_| {
                let start = Instant::now();
                (0..calls).for_each(&mut *f);
                start.elapsed().as_secs_f64() / calls as f64 * 1e9
            })
            .fold(f64::INFINITY, f64::min)
    };
    let set6 = per_call(&mut |i| {
        inst.set_real(&measured, &[i as f64 * 1e-9; 6]);
    });
    let set1 = per_call(&mut |i| {
        inst.set_real(&measured[..1], &[i as f64 * 1e-9]);
    });
    let mut out = [0.0; 3];
    let get3 = per_call(&mut |_| {
        let _ = inst.get_real_into(&commands, &mut out);
    });
    println!();
    println!("AILCController through its C ABI, ns per call (fastest of {ROUNDS} rounds of {calls} calls):");
    println!("fmi2SetReal of 6 inputs {set6:.1}, of 1 input {set1:.1}; fmi2GetReal of 3 outputs {get3:.1}");
    versions(quick)
}

/// The FMI 3.0 archives against the FMI 2.0 ones, through the importer both versions
/// share (its status checks and tracing cost the same for both): ns per set, get and
/// step, in one run.
fn versions(quick: bool) -> Result<(), String> {
    crate::package::build_fmus()?;
    let fmus = crate::root().join("target/fmu");
    let calls = if quick { 2_000 } else { 200_000 };
    let steps = if quick { 200 } else { 20_000 };
    let mut rows = Vec::new();
    for (version, folder) in [("FMI 2.0", fmus.clone()), ("FMI 3.0", fmus.join("fmi3"))] {
        let open = |name: &str| fmi_import::Fmu::open(&folder.join(name)).map_err(|e| e.to_string());
        let (ctrl_fmu, plant_fmu) = (open("AILCController.fmu")?, open("RigidFlexManipulator3D.fmu")?);
        let ready = |fmu: &fmi_import::Fmu, name: &str| -> Result<fmi_import::instance::Instance, String> {
            let mut inst =
                fmi_import::instance::Instance::of_fmu(fmu, name, false, false).map_err(|e| e.to_string())?;
            inst.setup_experiment(None, 0.0, None).map_err(|e| e.to_string())?;
            inst.enter_initialization_mode().map_err(|e| e.to_string())?;
            inst.exit_initialization_mode().map_err(|e| e.to_string())?;
            Ok(inst)
        };
        let (mut ctrl, mut plant) = (ready(&ctrl_fmu, "ctrl")?, ready(&plant_fmu, "plant")?);
        let vr = |fmu: &fmi_import::Fmu, n: &str| fmu.description.variable(n).map(|v| v.value_reference).unwrap_or(0);
        // Torques that move the arm, so each step integrates (at rest the plant does little).
        let torques: Vec<u32> = ["tau1", "tau2", "tau3"].iter().map(|n| vr(&plant_fmu, n)).collect();
        plant.set_real(&torques, &[1.0, -0.5, 0.2]).map_err(|e| e.to_string())?;
        let measured: Vec<u32> =
            ["theta1", "theta2", "theta3", "dtheta1", "dtheta2", "dtheta3"].iter().map(|n| vr(&ctrl_fmu, n)).collect();
        let commands: Vec<u32> = ["tau1", "tau2", "tau3"].iter().map(|n| vr(&ctrl_fmu, n)).collect();
        let fastest = |f: &mut dyn FnMut(usize) -> Result<(), String>, n: usize| -> Result<f64, String> {
            let mut best = f64::INFINITY;
            for _ in 0..ROUNDS {
                let start = Instant::now();
                for i in 0..n {
                    f(i)?;
                }
                best = best.min(start.elapsed().as_secs_f64() / n as f64 * 1e9);
            }
            Ok(best)
        };
        let set6 = fastest(&mut |i| ctrl.set_real(&measured, &[i as f64 * 1e-9; 6]).map_err(|e| e.to_string()), calls)?;
        let mut out = [0.0; 3];
        let get3 = fastest(&mut |_| ctrl.get_real(&commands, &mut out).map_err(|e| e.to_string()), calls)?;
        let mut t = 0.0;
        let step = fastest(
            &mut |_| {
                let result = plant.do_step(t, 2.5e-4).map(drop).map_err(|e| e.to_string());
                t += 2.5e-4;
                result
            },
            steps,
        )?;
        rows.push((version, set6, get3, step));
    }
    println!();
    println!("The FMUs through fmi-import's Instance, FMI 3.0 archives against FMI 2.0 (same binary), ns per call:");
    println!(
        "{:<8} {:>22} {:>22} {:>26}",
        "version", "controller set 6 reals", "controller get 3 reals", "plant step (0.25 ms, 4 modes)"
    );
    for (version, set6, get3, step) in &rows {
        println!("{version:<8} {set6:>22.1} {get3:>22.1} {step:>26.0}");
    }
    let (two, three) = (rows[0], rows[1]);
    println!(
        "FMI 3.0 / FMI 2.0: set {:.3}, get {:.3}, step {:.3} (fastest of {ROUNDS} rounds)",
        three.1 / two.1,
        three.2 / two.2,
        three.3 / two.3
    );
    Ok(())
}

fn plant_table(quick: bool, max_step: Option<f64>) -> Result<(), String> {
    use rigid_flex_manipulator::fmu::{default_params, DEFAULT_MAX_STEP};
    use rigid_flex_manipulator::physics::arm::Params;
    use rigid_flex_manipulator::physics::plant::{Integrator, Simulation};
    let fmu = Fmu::load(&library()).map_err(|e| e.to_string())?;
    let (duration, energy_span, counted) = if quick { (0.5, 1.0, 0.05) } else { (5.0, 10.0, 1.0) };
    let resolutions: Vec<i32> = if quick { vec![1, 4] } else { vec![1, 4, 8, 12] };
    let integrators = ["gauss", "rk4"];
    let shown = max_step.map_or("default (automatic)".to_string(), |t| format!("{t:e} s"));
    println!("RigidFlexManipulator3D through its C ABI, max_step {shown}");
    println!("test input: the torque table of fmu/rigid-flex-manipulator/tests/data and the paper's disturbances, {duration} s");
    println!("plan: stages x sub-steps per communication step (rk4: 4 stages)");
    println!("errors: max |w_tip - ref| (m) and max |theta - ref| (rad) over the test input; ref = rk4, max_step 1e-5 s, same n_modes");
    println!("energy drift: max |E - E0|/E0 over {energy_span} s of free motion after a 0.2 s torque pulse");
    println!("times: fastest of {ROUNDS} rounds over all rows; slow/fast: slowest round over fastest (machine noise)");
    println!("vs rk4: this row's real-time factor over rk4's at the same h and n_modes, in this run");
    println!(
        "instr/step: callgrind, the whole host process ({} s of the test input less {counted} s, over its steps)",
        2.0 * counted
    );
    println!(
        "{:>6} {:>7} {:>10} {:>5} {:>9} {:>10} {:>8} {:>7} {:>10} {:>9} {:>10} {:>10} {:>12} {:>9}",
        "h (ms)",
        "n_modes",
        "integrator",
        "plan",
        "wall (ms)",
        "x realtime",
        "ns/step",
        "vs rk4",
        "instr/step",
        "instr/rk4",
        "tip err",
        "angle err",
        "energy drift",
        "slow/fast"
    );
    let step_sizes = [1e-3, 2.5e-4];
    // The integrators of one h and n_modes side by side.
    let configurations: Vec<Setup> = step_sizes
        .into_iter()
        .flat_map(|h| {
            let resolutions = &resolutions;
            resolutions.iter().flat_map(move |&n_modes| {
                integrators.into_iter().map(move |integrator| Setup { integrator, n_modes, max_step, h })
            })
        })
        .collect();
    let mut fastest = vec![f64::INFINITY; configurations.len()];
    let mut slowest = vec![0.0f64; configurations.len()];
    let mut rows = vec![Vec::new(); configurations.len()];
    for _ in 0..ROUNDS {
        for (i, &setup) in configurations.iter().enumerate() {
            let r = simulate(&fmu, setup, duration)?;
            fastest[i] = fastest[i].min(r.seconds);
            slowest[i] = slowest[i].max(r.seconds);
            rows[i] = r.rows;
        }
    }
    let rk4_of = |setup: &Setup| {
        configurations.iter().position(|s| s.integrator == "rk4" && s.h == setup.h && s.n_modes == setup.n_modes)
    };
    let mut instructions = vec![None; configurations.len()];
    for (i, &setup) in configurations.iter().enumerate() {
        instructions[i] = instructions_per_step(setup, counted)?;
    }
    for (i, &setup) in configurations.iter().enumerate() {
        let reference = simulate(&fmu, Setup { integrator: "rk4", max_step: Some(1e-5), ..setup }, duration)?.rows;
        let (mut tip, mut angle) = (0.0f64, 0.0f64);
        for (row, reference) in rows[i].chunks_exact(READ.len()).zip(reference.chunks_exact(READ.len())) {
            (0..3).for_each(|k| angle = angle.max((row[k] - reference[k]).abs()));
            tip = tip.max((row[3] - reference[3]).abs());
        }
        let drift = energy_drift(&fmu, setup, energy_span)?;
        let seconds = fastest[i];
        let rk4 = rk4_of(&setup);
        let vs_rk4 = rk4.map_or(f64::NAN, |j| fastest[j] / seconds);
        let instructions_of = |k: usize| instructions[k].unwrap_or(f64::NAN);
        let instructions_vs_rk4 = rk4.map_or(f64::NAN, |j| instructions_of(i) / instructions_of(j));
        let integrator = Integrator::from_name(setup.integrator).ok_or("unknown integrator")?;
        let params = Params { n_modes: setup.n_modes as usize, ..default_params() };
        let plan =
            Simulation::with_integrator(params, [0.0; 3], setup.max_step.unwrap_or(DEFAULT_MAX_STEP), integrator)
                .plan(setup.h)
                .map_err(|e| e.to_string())?;
        let steps = rows[i].len() / READ.len();
        println!(
            "{:>6.2} {:>7} {:>10} {:>5} {:>9.2} {:>10.0} {:>8.0} {:>7.2} {:>10.0} {:>9.2} {:>10.2e} {:>10.2e} {:>12.2e} {:>9.2}",
            setup.h * 1e3,
            setup.n_modes,
            setup.integrator,
            format!("{}x{}", plan.stages, plan.steps),
            seconds * 1e3,
            duration / seconds,
            seconds / steps as f64 * 1e9,
            vs_rk4,
            instructions_of(i),
            instructions_vs_rk4,
            tip,
            angle,
            drift,
            slowest[i] / seconds
        );
    }
    Ok(())
}

/// Seconds taken by `f`.
fn timed<T>(f: impl FnOnce() -> Result<T, String>) -> Result<(T, f64), String> {
    let start = Instant::now();
    let value = f()?;
    Ok((value, start.elapsed().as_secs_f64()))
}

/// The paper campaign three ways, in one run.
fn campaign(quick: bool) -> Result<(), String> {
    let (trials, stop, h) = if quick { (1usize, 1.0, 2.5e-4) } else { (15, 10.0, 2.5e-4) };
    let root = crate::root();
    let fmus = root.join("target/fmu");
    let (plant, ctrl) = (fmus.join("RigidFlexManipulator3D.fmu"), fmus.join("AILCController.fmu"));
    // Always rebuilt (cargo makes it cheap when nothing changed): a stale FMU would
    // time old code.
    crate::package::build_fmus()?;
    crate::run(&crate::cargo(), &["build", "--release", "-p", "cosim"])?;
    let scratch = root.join("target/bench");
    std::fs::create_dir_all(&scratch).map_err(|e| e.to_string())?;
    let (trials_s, stop_s) = (trials.to_string(), stop.to_string());
    let cosim = root.join("target/release/cosim");
    // Another cosim build (say, before a change) timed in the same rounds, so the two
    // masters' own times are compared within one run.
    let baseline = std::env::var_os("COSIM_BASELINE").map(std::path::PathBuf::from);
    let fmus3 = fmus.join("fmi3");
    let cosim_in = |binary: &std::path::Path, script: &str, folder: &std::path::Path| {
        timed(|| {
            let status = std::process::Command::new(binary)
                .args(["--output", scratch.join("cosim").to_str().unwrap(), script, &trials_s, &stop_s])
                .current_dir(&root)
                .env("COSIM_FMU_DIR", folder)
                .stdout(std::process::Stdio::null())
                .status()
                .map_err(|e| e.to_string())?;
            status.success().then_some(()).ok_or(format!("cosim {script} failed"))
        })
        .map(|(_, seconds)| seconds)
    };
    let cosim_run = |binary: &std::path::Path, script: &str| cosim_in(binary, script, &fmus);
    // paper.lua runs the PD baseline and then the AILC trials (trials + 1 in all) and
    // writes CSVs and figures; trials.lua runs the AILC trials alone, as the loops do.
    let memory = scratch.join("plain-memory.csv");
    // What trials.lua records (examples/lib/manipulator.lua), so that the plain loop
    // makes the FMI calls cosim makes and the difference is the master's own time.
    let mut recorded: Vec<String> = (1..=3)
        .flat_map(|i| {
            [format!("plant.theta{i}"), format!("ctrl.e{i}"), format!("ctrl.tau{i}"), format!("plant.tau_sat{i}")]
        })
        .collect();
    recorded.push("plant.w_tip".into());
    recorded.extend((1..=10).map(|k| format!("plant.w_{k:02}")));
    let recorded: Vec<&str> = recorded.iter().map(String::as_str).collect();
    let recording = testkit::Recording { variables: &recorded, decimation: 4 };
    let plain_loop_of = |plant: &std::path::Path, ctrl: &std::path::Path| {
        let _ = std::fs::remove_file(&memory);
        timed(|| Ok(testkit::paper_loop(plant, ctrl, trials, stop, h, &memory, &recording))).map(|(_, seconds)| seconds)
    };
    let plain_loop = || plain_loop_of(&plant, &ctrl);
    let (plant3, ctrl3) = (fmus3.join("RigidFlexManipulator3D.fmu"), fmus3.join("AILCController.fmu"));
    let python = crate::venv_python()?;
    let fmpy_memory = scratch.join("fmpy-memory.csv");
    let code = format!(
        "import sys, time; sys.path.insert(0, 'tests/python'); import test_fmus as t; s = time.perf_counter(); \
         t.fmpy_campaign({trials}, {stop}, {h}, {:?}); print(time.perf_counter() - s)",
        fmpy_memory.display().to_string()
    );
    let fmpy_loop = || {
        let _ = std::fs::remove_file(&fmpy_memory);
        let out = std::process::Command::new(&python)
            .args(["-c", &code])
            .current_dir(&root)
            .env("COSIM_FMU_DIR", &fmus)
            .output()
            .map_err(|e| e.to_string())?;
        if !out.status.success() {
            return Err(format!("fmpy loop failed: {}", String::from_utf8_lossy(&out.stderr)));
        }
        String::from_utf8_lossy(&out.stdout).trim().parse::<f64>().map_err(|e| format!("fmpy timing: {e}"))
    };
    // Rounds over the four drivers; each keeps its fastest round (as for the plant).
    let rounds = if quick { 1 } else { CAMPAIGN_ROUNDS };
    let (mut fastest, mut slowest) = ([f64::INFINITY; 7], [0.0f64; 7]);
    for _ in 0..rounds {
        let baseline_s = match &baseline {
            Some(binary) => cosim_run(binary, "examples/trials.lua")?,
            None => f64::NAN,
        };
        let seconds = [
            cosim_run(&cosim, "examples/trials.lua")?,
            cosim_run(&cosim, "examples/paper.lua")?,
            plain_loop()?,
            fmpy_loop()?,
            baseline_s,
            cosim_in(&cosim, "examples/trials.lua", &fmus3)?,
            plain_loop_of(&plant3, &ctrl3)?,
        ];
        for (i, s) in seconds.into_iter().enumerate() {
            fastest[i] = fastest[i].min(s);
            slowest[i] = slowest[i].max(s);
        }
    }
    let [cosim_s, paper_s, plain_s, fmpy_s, baseline_s, cosim3_s, plain3_s] = fastest;
    let noise = (0..4).map(|i| slowest[i] / fastest[i]).fold(1.0, f64::max);
    let steps = (stop / h).round();
    let (paper_trial, cosim_trial, plain_trial, fmpy_trial) =
        (paper_s / (trials + 1) as f64, cosim_s / trials as f64, plain_s / trials as f64, fmpy_s / trials as f64);
    // 9 connections and 3 external inputs per communication point.
    let connections = 12.0;
    println!();
    println!(
        "Paper campaign, {trials} AILC trials x {stop} s, h = {h} s, both FMUs (paper.lua adds the PD baseline trial)"
    );
    println!("{:<34} {:>12} {:>14}", "driver", "s per trial", "vs cosim");
    println!("{:<34} {:>12.3} {:>14}", "cosim examples/trials.lua", cosim_trial, "1");
    println!("{:<34} {:>12.3} {:>13.2}x", "cosim examples/paper.lua (+files)", paper_trial, paper_trial / cosim_trial);
    println!("{:<34} {:>12.3} {:>13.2}x", "plain Rust loop, same FMI calls", plain_trial, plain_trial / cosim_trial);
    println!("{:<34} {:>12.3} {:>13.1}x", "Python fmpy loop, same FMI calls", fmpy_trial, fmpy_trial / cosim_trial);
    let per_connection = |trial: f64| (trial - plain_trial) / steps / connections * 1e9;
    println!(
        "master overhead: (trials.lua - plain loop) / steps / connections = {:.0} ns per connection per step",
        per_connection(cosim_trial)
    );
    if let Some(binary) = &baseline {
        let baseline_trial = baseline_s / trials as f64;
        println!(
            "baseline {} on trials.lua: {baseline_trial:.3} s per trial ({:.3}x this build), {:.0} ns per connection per step \
             (slowest round over fastest {:.2})",
            binary.display(),
            baseline_trial / cosim_trial,
            per_connection(baseline_trial),
            slowest[4] / fastest[4]
        );
    }
    println!(
        "Python's own time: (fmpy loop - plain loop) / steps = {:.2} us per step; the master's: {:.2} us ({:.0}x less)",
        (fmpy_trial - plain_trial) / steps * 1e6,
        (cosim_trial - plain_trial) / steps * 1e6,
        (fmpy_trial - plain_trial) / (cosim_trial - plain_trial)
    );
    println!(
        "the FMUs alone (plain loop) take {:.2} us per step: a master that cost nothing would be {:.1}x faster than fmpy",
        plain_trial / steps * 1e6,
        fmpy_trial / plain_trial
    );
    println!(
        "FMI 3.0 archives of the same FMUs: cosim trials.lua {:.3} s per trial ({:.3}x the FMI 2.0 units), \
         plain loop {:.3} s ({:.3}x)",
        cosim3_s / trials as f64,
        cosim3_s / cosim_s,
        plain3_s / trials as f64,
        plain3_s / plain_s
    );
    println!("fastest of {rounds} rounds; slowest round over fastest, worst driver: {noise:.2}");
    Ok(())
}
