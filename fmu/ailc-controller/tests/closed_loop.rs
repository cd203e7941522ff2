//! Plant and controller in closed loop through both FMUs' C ABI, the way a master
//! drives them: at each communication point read the plant, feed the controller,
//! read its command (direct feedthrough, no added delay), feed the plant, step both.

use ailc_controller::{memory, Controller};
use fmi_export::fmi2::types::Fmi2Status;
use fmi_export::fmi2::xml::{guid, index_of};
use rigid_flex_manipulator::Plant;
use std::ffi::CString;
use std::path::Path;
use testkit::{built_library, Fmu, Instance};

const H: f64 = 2.5e-4;
const TARGET: [f64; 3] = [0.1, 0.4, 0.0];

/// What a trial tracks, for how long.
#[derive(Clone, Copy)]
enum Task {
    /// The quintic below, fed as θd and dθd, over `T` s.
    Smooth(f64),
    /// The paper's constant target θd over `T` s (the controller may shape it).
    Constant(f64),
}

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

/// θd(t) and θ̇d(t) of a task.
type Reference = dyn Fn(f64) -> ([f64; 3], [f64; 3]);

impl Loop<'_> {
    /// One trial; `configure` sets controller parameters before initialization. The
    /// RMS errors are of the controller's e_i (against the reference it tracks).
    fn trial(&self, memory_file: &Path, configure: &dyn Fn(&Instance), task: Task) -> Trial {
        let (stop, reference): (f64, &Reference) = match task {
            Task::Smooth(stop) => (stop, &reference),
            Task::Constant(stop) => (stop, &|_| (TARGET, [0.0; 3])),
        };
        let (plant, ctrl) = (&self.plant, &self.ctrl);
        ok(plant.reset(), plant, "plant reset");
        ok(ctrl.reset(), ctrl, "controller reset");
        ok(plant.set_boolean(&[p("saturation")], &[false]), plant, "saturation");
        let file = CString::new(memory_file.to_str().unwrap()).unwrap();
        ok(ctrl.set_string(&[c("memory_file")], &[file]), ctrl, "memory_file");
        configure(ctrl);
        plant.initialize(0.0, Some(stop));
        ctrl.initialize(0.0, Some(stop));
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
        let steps = (stop / H).round() as usize;
        let errors = [c("e1"), c("e2"), c("e3")];
        let mut sum_sq = [0.0; 3];
        for i in 0..steps {
            let t = i as f64 * H;
            let y = plant.get_real(&measured).unwrap();
            let (qd, qd_dot) = reference(t);
            let mut u = y.clone();
            u.extend(qd);
            u.extend(qd_dot);
            ok(ctrl.set_real(&ctrl_in, &u), ctrl, "controller inputs");
            let tau = ctrl.get_real(&command).unwrap();
            let e = ctrl.get_real(&errors).unwrap();
            for j in 0..3 {
                sum_sq[j] += e[j] * e[j];
            }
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
const SMOOTH: Task = Task::Smooth(4.0);
/// The paper's Section 4 task: constant target, T = 10 s.
const PAPER_TASK: Task = Task::Constant(10.0);

fn set(name: &'static str, v: f64) -> impl Fn(&Instance) {
    move |ctrl: &Instance| ok(ctrl.set_real(&[c(name)], &[v]), ctrl, name)
}

#[test]
fn with_reference_shaping_the_paper_task_is_learned_on_every_joint() {
    with_loop("shaping", |l, dir| {
        let file = dir.join("memory.csv");
        let shaping = set("reference_rise_time", 2.0);
        let trials: Vec<Trial> = (0..5).map(|_| l.trial(&file, &shaping, PAPER_TASK)).collect();
        for t in &trials {
            println!("shaping, trial {}: RMS e = {:.4e} {:.4e} {:.4e} rad", t.number, t.rms[0], t.rms[1], t.rms[2]);
        }
        for j in 0..3 {
            for k in 1..5 {
                assert!(trials[k].rms[j] < trials[k - 1].rms[j], "joint {}: trial {} did not improve", j + 1, k + 1);
            }
        }
        // The reference starts at the measured θ(0) = 0, so e(0) = 0 instead of −θd.
        let paper = l.trial(&dir.join("paper.csv"), PAPER_LAW, PAPER_TASK);
        assert!((0..2).all(|j| trials[0].rms[j] < 0.1 * paper.rms[j]), "{:?} against {:?}", trials[0], paper);
    });
}

#[test]
fn pd_type_learning_stays_below_the_pd_baseline_on_the_constant_target() {
    with_loop("pd-type", |l, dir| {
        let pd: &dyn Fn(&Instance) = &|ctrl| ok(ctrl.set_boolean(&[c("learning")], &[false]), ctrl, "learning");
        let baseline = l.trial(&dir.join("pd.csv"), pd, PAPER_TASK);
        let pd_type =
            |ctrl: &Instance| (1..=3).for_each(|i| set(["gamma_p1", "gamma_p2", "gamma_p3"][i - 1], 300.0)(ctrl));
        let file = dir.join("memory.csv");
        let trials: Vec<Trial> = (0..15).map(|_| l.trial(&file, &pd_type, PAPER_TASK)).collect();
        let (first, last) = (&trials[0], &trials[14]);
        println!("PD baseline RMS e = {:.4e} {:.4e} {:.4e}; PD-type trial 1 {:.4e} {:.4e} {:.4e}, trial 15 {:.4e} {:.4e} {:.4e}",
            baseline.rms[0], baseline.rms[1], baseline.rms[2], first.rms[0], first.rms[1], first.rms[2],
            last.rms[0], last.rms[1], last.rms[2]);
        for t in &trials {
            for j in 0..2 {
                assert!(
                    t.rms[j] < 0.8 * baseline.rms[j],
                    "joint {}, trial {}: {:?} against {:?}",
                    j + 1,
                    t.number,
                    t,
                    baseline
                );
            }
        }
        // The paper's D-type law on the same task ends above the baseline.
        let paper = (0..15).map(|_| l.trial(&dir.join("paper.csv"), PAPER_LAW, PAPER_TASK)).next_back().unwrap();
        assert!((0..2).all(|j| paper.rms[j] > baseline.rms[j]), "{paper:?} against {baseline:?}");
    });
}

#[test]
fn learning_reduces_the_error_of_every_joint_over_five_trials() {
    with_loop("learn", |l, dir| {
        let file = dir.join("memory.csv");
        let trials: Vec<Trial> = (0..5).map(|_| l.trial(&file, PAPER_LAW, SMOOTH)).collect();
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
        let (a, b) = (l.trial(&file, pd, SMOOTH), l.trial(&file, pd, SMOOTH));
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
            l.trial(&file, configure, SMOOTH);
            l.trial(&file, configure, SMOOTH);
            memory::read(&file).unwrap().unwrap()
        };
        let paper = run("paper", PAPER_LAW);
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
