//! The controller's variable table (names and defaults of `docs/interface.md`)
//! and its binding to the FMI export layer.
//!
//! Direct feedthrough: the outputs at communication point t are computed from the
//! inputs set at t and the previous trial's memory at t; doStep(t, h) records this
//! trial's τ_i,k(t) and δ̂_ik(t) and advances.

use crate::law::{self, JointCommand, JointGains, Robustness};
use crate::memory::{self, Memory, Profile};
use fmi_export::variables::{Causality::*, Dependencies, Kind, Variability::*, STANDARD_LOG_CATEGORIES};
use fmi_export::{DefaultExperiment, Experiment, Logger, Model, ModelError, ModelInfo, Stepped, Unit, Variable};
use serde::{Deserialize, Serialize};
use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, PoisonError};

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Controller {
    gains: [JointGains; 3],
    robustness: Robustness,
    /// Rise time of the shaped reference, s (0: track θd and dθd as given).
    reference_rise_time: f64,
    /// The angles at the trial's first communication point, once stepped from it: where
    /// the shaped reference starts.
    theta0: Option<[f64; 3]>,
    learning: bool,
    memory_file: String,
    allow_other_gains: bool,
    /// Measured θ_i, θ̇_i and desired θ_id, θ̇_id.
    theta: [f64; 3],
    dtheta: [f64; 3],
    theta_d: [f64; 3],
    dtheta_d: [f64; 3],
    /// The previous trial (empty: zero memory) and how many trials it closes.
    previous: Profile,
    trials_in_memory: u32,
    /// This trial's record, written at fmi2Terminate.
    record: Profile,
    start_time: f64,
    stop_time: Option<f64>,
    /// Trial time t − startTime of the current communication point.
    trial_time: f64,
    /// The commands at the current inputs and time, computed when first read.
    #[serde(skip)]
    commands: Cell<Option<[JointCommand; 3]>>,
    /// Where the previous trial's profile was last sampled (a search hint).
    #[serde(skip)]
    cursor: Cell<usize>,
    /// What this instance last wrote, kept across fmi2Reset so that the next trial
    /// need not parse the file when it still holds those bytes.
    #[serde(skip)]
    written: Option<Arc<memory::Written>>,
    /// The memory file's lock while a trial uses it (initialization to terminate).
    /// FMU states taken meanwhile share it, so restoring one keeps the file; it is
    /// taken out (released) at fmi2Terminate and fmi2Reset.
    #[serde(skip)]
    lock: Arc<Mutex<Option<memory::Lock>>>,
    /// The settings the memory was last loaded for in Initialization Mode, where a
    /// master reads the initial outputs before fmi2ExitInitializationMode.
    #[serde(skip)]
    loaded_for: Option<(bool, String, [JointGains; 3], bool)>,
}

const UNITS: &[Unit] = &[
    Unit::new("rad", 0, 0, 0, 1),
    Unit::new("rad/s", 0, 0, -1, 1),
    Unit::new("N.m", 1, 2, -2, 0),
    Unit::new("N.m/rad", 1, 2, -2, -1),
    Unit::new("N.m.s/rad", 1, 2, -1, -1),
    Unit::new("Hz", 0, 0, -1, 0),
    Unit::new("s", 0, 0, 1, 0),
];

const POSITIVE: Option<f64> = Some(1e-12);

/// Trials a memory file may record: the next trial's number must fit the Integer
/// output `trial`.
const MAX_TRIALS_IN_MEMORY: u32 = i32::MAX as u32 - 1;

/// Samples reserved for a trial's record at most (56 MB): beyond, it grows as needed.
const MAX_RESERVED_SAMPLES: f64 = 1e6;

macro_rules! gain {
    ($name:literal, $desc:literal, $unit:expr, $start:expr, $i:literal, $field:ident) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Parameter,
            variability: Fixed,
            kind: Kind::Real {
                get: |c: &Controller| c.gains[$i].$field,
                set: Some(|c: &mut Controller, v| c.gains[$i].$field = v),
                start: Some($start),
                min: POSITIVE,
                max: None,
                unit: $unit,
                nominal: None,
                derivative: None,
            },
            dependencies: Dependencies::None,
            initial_dependencies: Dependencies::None,
        }
    };
}

macro_rules! input {
    ($name:literal, $desc:literal, $unit:expr, $start:expr, $array:ident, $i:literal) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Input,
            variability: Continuous,
            kind: Kind::Real {
                get: |c: &Controller| c.$array[$i],
                set: Some(|c: &mut Controller, v| {
                    c.$array[$i] = v;
                    c.commands.set(None);
                }),
                start: Some($start),
                min: None,
                max: None,
                unit: $unit,
                nominal: None,
                derivative: None,
            },
            dependencies: Dependencies::None,
            initial_dependencies: Dependencies::None,
        }
    };
}

/// An output of joint `$i`: the inputs it depends on directly while stepping, then
/// the knowns its initial value depends on.
macro_rules! output {
    ($name:literal, $desc:literal, $unit:expr, $i:literal, $field:ident, [$($dep:literal),*], initially [$($known:expr),*]) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Output,
            variability: Continuous,
            kind: Kind::Real {
                get: |c: &Controller| c.command($i).$field,
                set: None,
                start: None,
                min: None,
                max: None,
                unit: $unit,
                nominal: None,
                derivative: None,
            },
            dependencies: Dependencies::On(&[$($dep),*]),
            initial_dependencies: Dependencies::On(&[$($known),*]),
        }
    };
}

macro_rules! option {
    ($name:literal, $desc:literal, $unit:expr, $max:expr, $get:expr, $set:expr) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Parameter,
            variability: Fixed,
            kind: Kind::Real {
                get: $get,
                set: Some($set),
                start: Some(0.0),
                min: Some(0.0),
                max: $max,
                unit: $unit,
                nominal: None,
                derivative: None,
            },
            dependencies: Dependencies::None,
            initial_dependencies: Dependencies::None,
        }
    };
}

/// γ_p,i of the PD-type learning term.
macro_rules! pd_gain {
    ($name:literal, $i:literal) => {
        Variable {
            name: $name,
            description: "PD-type learning gain: eqs. 16-18 gain the term -gamma_p e (0: the paper's D-type law)",
            causality: Parameter,
            variability: Fixed,
            kind: Kind::Real {
                get: |c: &Controller| c.gains[$i].gamma_p,
                set: Some(|c: &mut Controller, v| c.gains[$i].gamma_p = v),
                start: Some(0.0),
                min: Some(0.0),
                max: None,
                unit: Some("N.m/rad"),
                nominal: None,
                derivative: None,
            },
            dependencies: Dependencies::None,
            initial_dependencies: Dependencies::None,
        }
    };
}

static VARIABLES: &[Variable<Controller>] = &[
    gain!("kp1", "Proportional gain k1p", Some("N.m/rad"), 110.0, 0, kp),
    gain!("kp2", "Proportional gain k2p", Some("N.m/rad"), 80.0, 1, kp),
    gain!("kp3", "Proportional gain k3p", Some("N.m/rad"), 80.0, 2, kp),
    gain!("kd1", "Derivative and learning gain k1d", Some("N.m.s/rad"), 60.0, 0, kd),
    gain!("kd2", "Derivative and learning gain k2d", Some("N.m.s/rad"), 40.0, 1, kd),
    gain!("kd3", "Derivative and learning gain k3d", Some("N.m.s/rad"), 40.0, 2, kd),
    gain!("gamma1", "Observer gain gamma1", None, 10.0, 0, gamma),
    gain!("gamma2", "Observer gain gamma2", None, 6.0, 1, gamma),
    gain!("gamma3", "Observer gain gamma3", None, 13.0, 2, gamma),
    gain!("tau_bar1", "Learning bound tau_bar1", Some("N.m"), 18.0, 0, tau_bar),
    gain!("tau_bar2", "Learning bound tau_bar2", Some("N.m"), 18.0, 1, tau_bar),
    gain!("tau_bar3", "Learning bound tau_bar3", Some("N.m"), 18.0, 2, tau_bar),
    Variable {
        name: "learning",
        description: "true: the AILC law with trial memory; false: the PD baseline, no memory read or written",
        causality: Parameter,
        variability: Fixed,
        kind: Kind::Boolean {
            get: |c: &Controller| c.learning,
            set: Some(|c: &mut Controller, v| c.learning = v),
            start: Some(true),
        },
        dependencies: Dependencies::None,
        initial_dependencies: Dependencies::None,
    },
    Variable {
        name: "memory_file",
        description:
            "Trial memory: read at fmi2ExitInitializationMode, replaced atomically at fmi2Terminate; empty: no memory",
        causality: Parameter,
        variability: Fixed,
        kind: Kind::String {
            get: |c: &Controller| &c.memory_file,
            set: Some(|c: &mut Controller, v| c.memory_file = v.to_string()),
            start: Some(""),
        },
        dependencies: Dependencies::None,
        initial_dependencies: Dependencies::None,
    },
    Variable {
        name: "allow_other_gains",
        description: "Accept a memory file recorded with other gains (otherwise an error)",
        causality: Parameter,
        variability: Fixed,
        kind: Kind::Boolean {
            get: |c: &Controller| c.allow_other_gains,
            set: Some(|c: &mut Controller, v| c.allow_other_gains = v),
            start: Some(false),
        },
        dependencies: Dependencies::None,
        initial_dependencies: Dependencies::None,
    },
    option!(
        "forgetting",
        "Forgetting factor lambda on the learned terms (0: the paper's law)",
        None,
        Some(1.0),
        |c: &Controller| c.robustness.forgetting,
        |c: &mut Controller, v| c.robustness.forgetting = v
    ),
    option!(
        "delta_hat_max",
        "Projection bound on delta_hat (0: no projection, the paper's law)",
        Some("N.m"),
        None,
        |c: &Controller| c.robustness.delta_hat_bound.unwrap_or(0.0),
        |c: &mut Controller, v| c.robustness.delta_hat_bound = (v > 0.0).then_some(v)
    ),
    option!(
        "q_filter_cutoff",
        "Cutoff of the zero-phase Q-filter on the stored profiles (0: no filter, the paper's law)",
        Some("Hz"),
        None,
        |c: &Controller| c.robustness.q_filter_cutoff.unwrap_or(0.0),
        |c: &mut Controller, v| c.robustness.q_filter_cutoff = (v > 0.0).then_some(v)
    ),
    input!("theta1", "Measured shoulder angle", Some("rad"), 0.0, theta, 0),
    input!("theta2", "Measured elbow angle", Some("rad"), 0.0, theta, 1),
    input!("theta3", "Measured base angle", Some("rad"), 0.0, theta, 2),
    input!("dtheta1", "Measured shoulder rate", Some("rad/s"), 0.0, dtheta, 0),
    input!("dtheta2", "Measured elbow rate", Some("rad/s"), 0.0, dtheta, 1),
    input!("dtheta3", "Measured base rate", Some("rad/s"), 0.0, dtheta, 2),
    input!("theta_d1", "Desired shoulder angle", Some("rad"), 0.1, theta_d, 0),
    input!("theta_d2", "Desired elbow angle", Some("rad"), 0.4, theta_d, 1),
    input!("theta_d3", "Desired base angle", Some("rad"), 0.0, theta_d, 2),
    input!("dtheta_d1", "Desired shoulder rate", Some("rad/s"), 0.0, dtheta_d, 0),
    input!("dtheta_d2", "Desired elbow rate", Some("rad/s"), 0.0, dtheta_d, 1),
    input!("dtheta_d3", "Desired base rate", Some("rad/s"), 0.0, dtheta_d, 2),
    output!("tau1", "Command tau01,k (eq. 10)", Some("N.m"), 0, tau0, ["theta1", "dtheta1", "theta_d1", "dtheta_d1"],
        initially ["delta_hat_max", "dtheta1", "dtheta_d1", "forgetting", "gamma1", "kd1", "kp1", "learning", "memory_file", "tau_bar1", "theta1", "theta_d1",
            "gamma_p1", "reference_rise_time"]),
    output!("tau2", "Command tau02,k (eq. 11)", Some("N.m"), 1, tau0, ["theta2", "dtheta2", "theta_d2", "dtheta_d2"],
        initially ["delta_hat_max", "dtheta2", "dtheta_d2", "forgetting", "gamma2", "kd2", "kp2", "learning", "memory_file", "tau_bar2", "theta2", "theta_d2",
            "gamma_p2", "reference_rise_time"]),
    output!("tau3", "Command tau03,k (eq. 12)", Some("N.m"), 2, tau0, ["theta3", "dtheta3", "theta_d3", "dtheta_d3"],
        initially ["delta_hat_max", "dtheta3", "dtheta_d3", "forgetting", "gamma3", "kd3", "kp3", "learning", "memory_file", "tau_bar3", "theta3", "theta_d3",
            "gamma_p3", "reference_rise_time"]),
    output!("tau_ilc1", "Learned feedforward tau1,k (eq. 16)", Some("N.m"), 0, tau_ilc, ["dtheta1", "dtheta_d1", "theta1", "theta_d1"],
        initially ["dtheta1", "dtheta_d1", "kd1", "tau_bar1", "learning", "memory_file", "forgetting",
            "gamma_p1", "reference_rise_time", "theta1", "theta_d1"]),
    output!("tau_ilc2", "Learned feedforward tau2,k (eq. 17)", Some("N.m"), 1, tau_ilc, ["dtheta2", "dtheta_d2", "theta2", "theta_d2"],
        initially ["dtheta2", "dtheta_d2", "kd2", "tau_bar2", "learning", "memory_file", "forgetting",
            "gamma_p2", "reference_rise_time", "theta2", "theta_d2"]),
    output!("tau_ilc3", "Learned feedforward tau3,k (eq. 18)", Some("N.m"), 2, tau_ilc, ["dtheta3", "dtheta_d3", "theta3", "theta_d3"],
        initially ["dtheta3", "dtheta_d3", "kd3", "tau_bar3", "learning", "memory_file", "forgetting",
            "gamma_p3", "reference_rise_time", "theta3", "theta_d3"]),
    output!("delta_hat1", "Observer delta_hat1k (eq. 13)", Some("N.m"), 0, delta_hat, ["dtheta1", "dtheta_d1", "theta_d1"],
        initially ["dtheta1", "dtheta_d1", "gamma1", "delta_hat_max", "learning", "memory_file", "forgetting",
            "reference_rise_time"]),
    output!("delta_hat2", "Observer delta_hat2k (eq. 14)", Some("N.m"), 1, delta_hat, ["dtheta2", "dtheta_d2", "theta_d2"],
        initially ["dtheta2", "dtheta_d2", "gamma2", "delta_hat_max", "learning", "memory_file", "forgetting",
            "reference_rise_time"]),
    output!("delta_hat3", "Observer delta_hat3k (eq. 15)", Some("N.m"), 2, delta_hat, ["dtheta3", "dtheta_d3", "theta_d3"],
        initially ["dtheta3", "dtheta_d3", "gamma3", "delta_hat_max", "learning", "memory_file", "forgetting",
            "reference_rise_time"]),
    output!("e1", "Tracking error theta1 - theta_d1", Some("rad"), 0, e, ["theta1", "theta_d1"],
        initially ["reference_rise_time", "theta1", "theta_d1"]),
    output!("e2", "Tracking error theta2 - theta_d2", Some("rad"), 1, e, ["theta2", "theta_d2"],
        initially ["reference_rise_time", "theta2", "theta_d2"]),
    output!("e3", "Tracking error theta3 - theta_d3", Some("rad"), 2, e, ["theta3", "theta_d3"],
        initially ["reference_rise_time", "theta3", "theta_d3"]),
    Variable {
        name: "trial",
        description: "This trial's number k: 1 + trials already in memory",
        causality: Output,
        variability: Discrete,
        kind: Kind::Integer {
            get: |c: &Controller| c.trials_in_memory as i32 + 1,
            set: None,
            start: None,
            min: None,
            max: None,
        },
        dependencies: Dependencies::None,
        initial_dependencies: Dependencies::On(&["learning", "memory_file"]),
    },
    // Beyond the paper (interface.md): appended, so the value references above stay.
    pd_gain!("gamma_p1", 0),
    pd_gain!("gamma_p2", 1),
    pd_gain!("gamma_p3", 2),
    option!(
        "reference_rise_time",
        "Reference shaping: > 0 tracks a quintic from the angles of the first communication point to theta_d over \
         this rise time, zero rate and acceleration at both ends (0: theta_d and dtheta_d as given, the paper's task)",
        Some("s"),
        None,
        |c: &Controller| c.reference_rise_time,
        |c: &mut Controller, v| c.reference_rise_time = v
    ),
    output!("theta_ref1", "Reference tracked by joint 1 (theta_d1 without shaping)", Some("rad"), 0, theta_ref,
        ["theta1", "theta_d1"], initially ["reference_rise_time", "theta1", "theta_d1"]),
    output!("theta_ref2", "Reference tracked by joint 2 (theta_d2 without shaping)", Some("rad"), 1, theta_ref,
        ["theta2", "theta_d2"], initially ["reference_rise_time", "theta2", "theta_d2"]),
    output!("theta_ref3", "Reference tracked by joint 3 (theta_d3 without shaping)", Some("rad"), 2, theta_ref,
        ["theta3", "theta_d3"], initially ["reference_rise_time", "theta3", "theta_d3"]),
];

impl Controller {
    fn command(&self, i: usize) -> JointCommand {
        if let Some(c) = self.commands.get() {
            return c[i];
        }
        let commands = self.compute();
        self.commands.set(Some(commands));
        commands[i]
    }

    /// Eqs. (10)–(18) for the three joints at the current inputs and trial time.
    fn compute(&self) -> [JointCommand; 3] {
        let (tau_prev, delta_prev) = self.previous.sample(self.trial_time, &self.cursor);
        [0, 1, 2].map(|i| {
            let (theta_ref, dtheta_ref) = self.reference(i);
            let e = self.theta[i] - theta_ref;
            let e_dot = self.dtheta[i] - dtheta_ref;
            let command = if self.learning {
                law::ailc(&self.gains[i], &self.robustness, e, e_dot, tau_prev[i], delta_prev[i])
            } else {
                law::pd(&self.gains[i], e, e_dot)
            };
            JointCommand { theta_ref, ..command }
        })
    }

    /// The reference of joint i at the current trial time and its rate: θd and dθd as
    /// given, or with reference shaping the quintic from θ0 (the angles measured at the
    /// trial's first communication point) to θd over the rise time, zero rate and
    /// acceleration at both ends.
    fn reference(&self, i: usize) -> (f64, f64) {
        let rise = self.reference_rise_time;
        if rise <= 0.0 {
            return (self.theta_d[i], self.dtheta_d[i]);
        }
        let s = self.trial_time / rise;
        if s >= 1.0 {
            // The target itself, not start + span·1 rounded.
            return (self.theta_d[i], 0.0);
        }
        let start = self.theta0.unwrap_or(self.theta)[i];
        let span = self.theta_d[i] - start;
        let shape = s.powi(3) * (10.0 - 15.0 * s + 6.0 * s * s);
        (start + span * shape, span * 30.0 * (s * (1.0 - s)).powi(2) / rise)
    }

    /// The previous trial from the memory file, checked against these gains, with the
    /// file's lock held until fmi2Terminate; zero memory when learning is off or no file
    /// is named or it does not exist yet (trial 1).
    fn load_memory(&mut self, log: &Logger) -> Result<(), ModelError> {
        self.commands.set(None);
        self.previous = Profile::default();
        self.trials_in_memory = 0;
        if !self.uses_memory() {
            return Ok(());
        }
        let path = PathBuf::from(&self.memory_file);
        // Before anything is created beside it: the file must be a regular one (or none).
        memory::check_file(&path).map_err(ModelError::error)?;
        // Held until fmi2Terminate (released on any error here): this instance's file.
        let lock = self.lock_for(&path).map_err(ModelError::error)?;
        if let Some(warning) = lock.warning() {
            log.warning(&warning);
        }
        lock.check_writable().map_err(ModelError::error)?;
        let Some(memory) = memory::read_or_reuse(&path, self.written.as_deref()).map_err(ModelError::error)? else {
            *self.lock.lock().unwrap_or_else(PoisonError::into_inner) = Some(lock);
            return Ok(()); // no file yet: trial 1, zero memory
        };
        if memory.trials > MAX_TRIALS_IN_MEMORY {
            return Err(ModelError::error(format!(
                "memory file {} records {} trials: the next trial's number does not fit the Integer output \
                 'trial' (at most {}); start from a new memory file",
                path.display(),
                memory.trials,
                i32::MAX
            )));
        }
        if memory.gains != self.gains {
            let message = format!(
                "memory file {} was recorded with other gains ({:?}) than these ({:?})",
                path.display(),
                memory.gains,
                self.gains
            );
            if !self.allow_other_gains {
                return Err(ModelError::error(format!("{message}; set allow_other_gains to use it anyway")));
            }
            log.warning(&message);
        }
        self.trials_in_memory = memory.trials;
        self.previous = memory.profile;
        *self.lock.lock().unwrap_or_else(PoisonError::into_inner) = Some(lock);
        Ok(())
    }

    fn uses_memory(&self) -> bool {
        self.learning && !self.memory_file.is_empty()
    }

    fn take_lock(&self) -> Option<memory::Lock> {
        self.lock.lock().unwrap_or_else(PoisonError::into_inner).take()
    }

    /// The lock of the memory file at `path`: the one held, or taken now.
    fn lock_for(&self, path: &Path) -> Result<memory::Lock, String> {
        match self.take_lock() {
            Some(lock) if lock.memory() == path => Ok(lock),
            _ => memory::Lock::acquire(path),
        }
    }

    /// The memory recorded in this trial, Q-filtered if asked, as it will be stored.
    fn memory_to_store(&mut self) -> Memory {
        // The record is not read after fmi2Terminate (outputs use the previous trial).
        let mut profile = std::mem::take(&mut self.record);
        if let Some(fc) = self.robustness.q_filter_cutoff {
            for series in profile.tau_ilc.iter_mut().chain(profile.delta_hat.iter_mut()) {
                law::zero_phase_lowpass(&profile.times, series, fc);
            }
        }
        Memory { trials: self.trials_in_memory + 1, gains: self.gains, profile }
    }
}

impl Model for Controller {
    const INFO: ModelInfo = ModelInfo {
        model_name: "AILCController",
        model_identifier: "AILCController",
        description: "Adaptive iterative learning controller of Zhang et al. (Actuators 2022), eqs. 10-18, with \
                      trial memory carried between runs in a file",
        author: "rigid-flex-ailc contributors",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.00025 },
        units: UNITS,
        log_categories: STANDARD_LOG_CATEGORIES,
        can_handle_variable_step: true,
        // A sampled law by design: it has no continuous state for a solver to integrate.
        model_exchange: false,
    };

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    /// Placeholders for what the table sets: the export layer applies every start
    /// value of the table (the one place they live) before any use.
    fn new() -> Self {
        let gains = JointGains { kp: 0.0, kd: 0.0, gamma: 0.0, tau_bar: 1.0, gamma_p: 0.0 };
        Controller {
            gains: [gains; 3],
            robustness: Robustness::default(),
            reference_rise_time: 0.0,
            theta0: None,
            learning: true,
            memory_file: String::new(),
            allow_other_gains: false,
            theta: [0.0; 3],
            dtheta: [0.0; 3],
            theta_d: [0.0; 3],
            dtheta_d: [0.0; 3],
            previous: Profile::default(),
            trials_in_memory: 0,
            record: Profile::default(),
            start_time: 0.0,
            stop_time: None,
            trial_time: 0.0,
            commands: Cell::new(None),
            cursor: Cell::new(0),
            written: None,
            lock: Arc::default(),
            loaded_for: None,
        }
    }

    fn update_initial_unknowns(&mut self, log: &Logger) -> Result<(), ModelError> {
        let settings = (self.learning, self.memory_file.clone(), self.gains, self.allow_other_gains);
        if self.loaded_for.as_ref() != Some(&settings) {
            self.load_memory(log)?;
            self.loaded_for = Some(settings);
        }
        // Parameters may have been set since the last read (they may be, in this mode).
        self.commands.set(None);
        Ok(())
    }

    fn exit_initialization(&mut self, experiment: &Experiment, log: &Logger) -> Result<(), ModelError> {
        self.start_time = experiment.start_time;
        self.stop_time = experiment.stop_time;
        self.trial_time = 0.0;
        self.theta0 = None;
        // Read again: the file may have changed since a read in Initialization Mode.
        self.load_memory(log)
    }

    fn carry_over_reset(&mut self, previous: Self) {
        drop(previous.take_lock());
        self.written = previous.written;
    }

    fn terminate(&mut self, _log: &Logger) -> Result<(), ModelError> {
        // Released on return, whatever the outcome.
        let held = self.take_lock();
        if self.uses_memory() {
            let path = PathBuf::from(&self.memory_file);
            let stored = self.memory_to_store();
            // Taken again if this model holds none (restored from serialized bytes).
            let lock = match held {
                Some(lock) if lock.memory() == path => lock,
                other => {
                    drop(other);
                    memory::Lock::acquire(&path)
                        .map_err(|e| ModelError::error(format!("{e}; this trial's memory is not stored")))?
                }
            };
            self.written = Some(memory::write_locked(&lock, stored).map_err(ModelError::error)?);
        }
        Ok(())
    }

    fn check_restored(&self) -> Result<(), String> {
        if self.trials_in_memory > MAX_TRIALS_IN_MEMORY {
            return Err(format!(
                "{} trials in memory: more than the Integer output 'trial' counts",
                self.trials_in_memory
            ));
        }
        Ok(())
    }
}

impl Stepped for Controller {
    fn do_step(&mut self, t: f64, h: f64, _log: &Logger) -> Result<(), ModelError> {
        if self.learning {
            if self.record.is_empty() {
                // The trial's samples at this step size (growing by doubling copied the
                // record several times a trial); a hint only, bounded.
                let expected = self.stop_time.map_or(0.0, |stop| ((stop - t) / h).ceil() + 1.0);
                self.record.reserve(expected.clamp(0.0, MAX_RESERVED_SAMPLES) as usize);
            }
            let c = [0, 1, 2].map(|i| self.command(i));
            self.record.push(t - self.start_time, c.map(|c| c.tau_ilc), c.map(|c| c.delta_hat));
        }
        // The shaped reference starts from the angles of the first communication point.
        self.theta0.get_or_insert(self.theta);
        self.trial_time = t + h - self.start_time;
        self.commands.set(None);
        Ok(())
    }
}
