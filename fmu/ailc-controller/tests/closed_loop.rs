//! Plant and controller in closed loop through both FMUs' C ABI, the way a master
//! drives them: at each communication point read the plant, feed the controller,
//! read its command (direct feedthrough, no added delay), feed the plant, step both.

use ailc_controller::{memory, Controller};
use fmi2_export::types::Fmi2Status;
use fmi2_export::xml::{guid, index_of};
use rigid_flex_manipulator::Plant;
use std::ffi::CString;
use std::path::Path;
use testkit::status;
use testkit::{built_library, Fmu, Instance};

const H: f64 = 2.5e-4;
const T: f64 = 4.0;
const TARGET: [f64; 3] = [0.1, 0.4, 0.0];

fn p(name: &str) -> u32 {
    index_of::<Plant>(name) as u32
}
fn c(name: &str) -> u32 {
    index_of::<Controller>(name) as u32
}

/// Quintic rise from 0 to θd over 2 s, then hold: starts at θ(0) with zero rate.
fn reference(t: f64) -> ([f64; 3], [f64; 3]) {
    let s = (t / 2.0).min(1.0);
    let shape = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
    let rate = if t < 2.0 { (30.0 * s * s - 60.0 * s.powi(3) + 30.0 * s.powi(4)) / 2.0 } else { 0.0 };
    (TARGET.map(|x| x * shape), TARGET.map(|x| x * rate))
}

struct Loop<'a> {
    plant: Instance<'a>,
    ctrl: Instance<'a>,
}

#[derive(Debug)]
struct Trial {
    number: i32,
    rms: [f64; 3],
}

fn ok(status: Fmi2Status, inst: &Instance, what: &str) {
    assert_eq!(status, Fmi2Status::Ok, "{what}: {:?}", inst.callbacks.messages());
}

impl Loop<'_> {
    /// One trial; `configure` sets controller parameters before initialization.
    fn trial(&self, memory_file: &Path, configure: &dyn Fn(&Instance)) -> Trial {
        let (plant, ctrl) = (&self.plant, &self.ctrl);
        ok(plant.reset(), plant, "plant reset");
        ok(ctrl.reset(), ctrl, "controller reset");
        ok(plant.set_boolean(&[p("saturation")], &[false]), plant, "saturation");
        let file = CString::new(memory_file.to_str().unwrap()).unwrap();
        ok(
            unsafe { status((ctrl.fmu.functions.fmi2SetString)(ctrl.c, &c("memory_file"), 1, &file.as_ptr())) },
            ctrl,
            "memory_file",
        );
        configure(ctrl);
        plant.initialize(0.0, Some(T));
        ctrl.initialize(0.0, Some(T));
        let number = ctrl.get_integer(&[c("trial")]).unwrap()[0];
        let measured = [p("theta1"), p("theta2"), p("theta3"), p("dtheta1"), p("dtheta2"), p("dtheta3")];
        let ctrl_in: Vec<u32> = [
            "theta1",
            "theta2",
            "theta3",
            "dtheta1",
            "dtheta2",
            "dtheta3",
            "theta_d1",
            "theta_d2",
            "theta_d3",
            "dtheta_d1",
            "dtheta_d2",
            "dtheta_d3",
        ]
        .iter()
        .map(|n| c(n))
        .collect();
        let (command, plant_in) =
            ([c("tau1"), c("tau2"), c("tau3")], [p("tau1"), p("tau2"), p("tau3"), p("d1"), p("d2"), p("d3")]);
        let steps = (T / H).round() as usize;
        let mut sum_sq = [0.0; 3];
        for i in 0..steps {
            let t = i as f64 * H;
            let y = plant.get_real(&measured).unwrap();
            let (qd, qd_dot) = reference(t);
            for j in 0..3 {
                sum_sq[j] += (y[j] - qd[j]).powi(2);
            }
            let mut u = y.clone();
            u.extend(qd);
            u.extend(qd_dot);
            ok(ctrl.set_real(&ctrl_in, &u), ctrl, "controller inputs");
            let tau = ctrl.get_real(&command).unwrap();
            let d = [0, 1, 2].map(|i| testkit::disturbance(i, t));
            ok(plant.set_real(&plant_in, &[tau[0], tau[1], tau[2], d[0], d[1], d[2]]), plant, "plant inputs");
            ok(ctrl.do_step(t, H), ctrl, "controller step");
            ok(plant.do_step(t, H), plant, "plant step");
        }
        ok(ctrl.terminate(), ctrl, "controller terminate");
        ok(plant.terminate(), plant, "plant terminate");
        Trial { number, rms: sum_sq.map(|s| (s / steps as f64).sqrt()) }
    }
}

fn with_loop(test: &str, body: impl FnOnce(&Loop, &Path)) {
    let plant_fmu = Fmu::load(&built_library("rigid-flex-manipulator")).unwrap();
    let ctrl_fmu = Fmu::load(&built_library("ailc-controller")).unwrap();
    let looped = Loop {
        plant: Instance::new(&plant_fmu, "plant", &guid::<Plant>()).unwrap(),
        ctrl: Instance::new(&ctrl_fmu, "ailc", &guid::<Controller>()).unwrap(),
    };
    let dir = std::env::temp_dir().join(format!("ailc-loop-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    body(&looped, &dir);
    let _ = std::fs::remove_dir_all(&dir);
}

const PAPER_LAW: &dyn Fn(&Instance) = &|_| {};

#[test]
fn learning_reduces_the_error_of_every_joint_over_five_trials() {
    with_loop("learn", |l, dir| {
        let file = dir.join("memory.csv");
        let trials: Vec<Trial> = (0..5).map(|_| l.trial(&file, PAPER_LAW)).collect();
        for t in &trials {
            println!("trial {}: RMS e = {:.4e} {:.4e} {:.4e} rad", t.number, t.rms[0], t.rms[1], t.rms[2]);
        }
        assert_eq!(trials.iter().map(|t| t.number).collect::<Vec<_>>(), vec![1, 2, 3, 4, 5]);
        for j in 0..3 {
            for k in 1..5 {
                assert!(trials[k].rms[j] < trials[k - 1].rms[j], "joint {}: trial {} did not improve", j + 1, k + 1);
            }
        }
    });
}

#[test]
fn the_pd_baseline_gives_identical_trials() {
    with_loop("pd", |l, dir| {
        let file = dir.join("memory.csv");
        let pd: &dyn Fn(&Instance) = &|ctrl| ok(ctrl.set_boolean(&[c("learning")], &[false]), ctrl, "learning");
        let (a, b) = (l.trial(&file, pd), l.trial(&file, pd));
        println!("PD baseline: RMS e = {:.4e} {:.4e} {:.4e} rad", a.rms[0], a.rms[1], a.rms[2]);
        assert_eq!(a.rms, b.rms);
        assert_eq!((a.number, b.number), (1, 1));
        assert!(!file.exists(), "the baseline keeps no memory");
    });
}

/// Energy of the sample-to-sample alternation of a profile (its Nyquist content).
fn alternation(series: &[f64]) -> f64 {
    series.windows(3).map(|w| (w[0] - 2.0 * w[1] + w[2]).powi(2)).sum::<f64>()
}

#[test]
fn robustifications_change_what_they_claim() {
    with_loop("robust", |l, dir| {
        let run = |name: &str, configure: &dyn Fn(&Instance)| {
            let file = dir.join(format!("{name}.csv"));
            l.trial(&file, configure);
            l.trial(&file, configure);
            memory::read(&file).unwrap().unwrap()
        };
        let paper = run("paper", PAPER_LAW);
        let set = |name: &'static str, v: f64| move |ctrl: &Instance| ok(ctrl.set_real(&[c(name)], &[v]), ctrl, name);
        let filtered = run("q", &set("q_filter_cutoff", 20.0));
        let forgetting = run("forget", &set("forgetting", 0.5));
        let peak = |m: &memory::Memory, j: usize| m.profile.delta_hat[j].iter().fold(0.0f64, |a, &b| a.max(b));
        let bound = 0.5 * (0..3).map(|j| peak(&paper, j)).fold(f64::INFINITY, f64::min);
        let projected = run("project", &set("delta_hat_max", bound));
        for j in 0..3 {
            println!(
                "joint {}: peak δ̂ paper {:.4e}, forgetting {:.4e}, projected {:.4e} (bound {bound:.4e}); \
                 alternation of τ paper {:.3e}, Q-filtered {:.3e}",
                j + 1,
                peak(&paper, j),
                peak(&forgetting, j),
                peak(&projected, j),
                alternation(&paper.profile.tau_ilc[j]),
                alternation(&filtered.profile.tau_ilc[j])
            );
            // The Q-filter removes the high-frequency content of the stored profile.
            assert!(alternation(&filtered.profile.tau_ilc[j]) < 0.1 * alternation(&paper.profile.tau_ilc[j]));
            // Forgetting keeps less of the learned observer.
            assert!(peak(&forgetting, j) < peak(&paper, j));
            // The projection bounds δ̂, which the paper's law lets grow past it.
            assert!(peak(&projected, j) <= bound && peak(&paper, j) > bound);
        }
    });
}
