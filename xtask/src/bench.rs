//! Plant benchmark through its C ABI: 10 s simulated at h = 0.25 ms and 1 ms for
//! n_modes 1..10, printing wall time, real-time factor, cost per communication step
//! and the tip-deflection error against a converged run (12 modes, tolerance 1e-12).
//! `--quick` runs 1 s for two resolutions so CI keeps the code working;
//! `--tolerance X` sets the integrator's tolerance instead of the default.

use fmi2_export::types::Fmi2Status;
use fmi2_export::xml::{guid, index_of};
use fmu_testkit::{Fmu, Instance};
use rigid_flex_manipulator::Plant;
use std::time::Instant;

fn vr(name: &str) -> u32 {
    index_of::<Plant>(name) as u32
}

/// The torque profile of the benchmark: smooth, bending the beam by a few mm.
fn torques(t: f64) -> [f64; 3] {
    [1.5 * (4.0 * t).sin(), -1.0 * (6.0 * t).sin(), 0.8 * (3.0 * t).sin()]
}

struct Run {
    seconds: f64,
    tip: Vec<f64>,
}

fn simulate(fmu: &Fmu, n_modes: i32, tolerance: Option<f64>, h: f64, duration: f64) -> Result<Run, String> {
    let inst = Instance::new(fmu, "bench", &guid::<Plant>()).ok_or("instantiation failed")?;
    let check = |s: Fmi2Status, what: &str| {
        if s == Fmi2Status::Ok {
            Ok(())
        } else {
            Err(format!("{what}: {s:?} {:?}", inst.callbacks.messages()))
        }
    };
    check(inst.set_integer(&[vr("n_modes")], &[n_modes]), "n_modes")?;
    if let Some(tol) = tolerance {
        check(inst.set_real(&[vr("tolerance")], &[tol]), "tolerance")?;
    }
    inst.initialize(0.0, None);
    let steps = (duration / h).round() as usize;
    let (inputs, tip_vr) = ([vr("tau1"), vr("tau2"), vr("tau3")], [vr("w_tip")]);
    let mut tip = Vec::with_capacity(steps);
    let start = Instant::now();
    for i in 0..steps {
        let t = i as f64 * h;
        inst.set_real(&inputs, &torques(t));
        check(inst.do_step(t, h), "doStep")?;
        tip.push(inst.get_real(&tip_vr).map_err(|s| format!("getReal: {s:?}"))?[0]);
    }
    Ok(Run { seconds: start.elapsed().as_secs_f64(), tip })
}

pub fn run(args: &[String]) -> Result<(), String> {
    let quick = args.iter().any(|a| a == "--quick");
    let tolerance = match args.iter().position(|a| a == "--tolerance") {
        Some(i) => Some(
            args.get(i + 1)
                .and_then(|v| v.parse::<f64>().ok())
                .ok_or("--tolerance needs a number, for example --tolerance 1e-6")?,
        ),
        None => None,
    };
    let library = crate::root().join("target/release/librigid_flex_manipulator.so");
    if !library.exists() {
        crate::run(&crate::cargo(), &["build", "--release", "-p", "rigid-flex-manipulator"])?;
    }
    let fmu = Fmu::load(&library).map_err(|e| e.to_string())?;
    let duration = if quick { 1.0 } else { 10.0 };
    let resolutions: Vec<i32> = if quick { vec![1, 4] } else { (1..=10).collect() };
    let shown = tolerance.map_or("default".to_string(), |t| format!("{t:e}"));
    println!("RigidFlexManipulator3D through its C ABI, {duration} s simulated, tolerance {shown}");
    println!("tip error: max |w_tip - w_tip(converged)| over the run; converged = 12 modes, tolerance 1e-12");
    println!(
        "{:>8} {:>7} {:>10} {:>10} {:>13} {:>12}",
        "h (ms)", "n_modes", "wall (ms)", "x realtime", "ns per step", "tip err (m)"
    );
    for h in [1e-3, 2.5e-4] {
        let reference = simulate(&fmu, 12, Some(1e-12), h, duration)?;
        for &n in &resolutions {
            let r = simulate(&fmu, n, tolerance, h, duration)?;
            let error = r.tip.iter().zip(&reference.tip).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            let steps = r.tip.len() as f64;
            println!(
                "{:>8.2} {:>7} {:>10.2} {:>10.0} {:>13.0} {:>12.2e}",
                h * 1e3,
                n,
                r.seconds * 1e3,
                duration / r.seconds,
                r.seconds / steps * 1e9,
                error
            );
        }
    }
    Ok(())
}
