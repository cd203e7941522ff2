//! The plant's variable table (names and defaults of `docs/interface.md`) and
//! its binding to the FMI export layer.

use crate::physics::arm::{Params, MAX_MODES};
use crate::physics::plant::{saturate, Integrator, Simulation, AUTOMATIC};
use fmi_export::variables::{Causality::*, Dependencies, Kind, Variability::*, STANDARD_LOG_CATEGORIES};
use fmi_export::{
    Continuous, DefaultExperiment, Experiment, Logger, Model, ModelError, ModelInfo, Stepped, Unit, Variable,
};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// Default of the parameter `max_step`: the plant plans its sub-steps itself.
pub const DEFAULT_MAX_STEP: f64 = AUTOMATIC;

/// The shortest explicit `max_step`, s: shorter sub-steps would take minutes per second
/// simulated.
const SHORTEST_MAX_STEP: f64 = 1e-7;

/// The longest communication step the plant takes, s: beyond it one fmi2DoStep could
/// be seconds of work that no master can cancel.
pub const MAX_COMMUNICATION_STEP: f64 = 0.05;

/// The model's parameters at the variable table's start values (the paper's Table 1
/// and the model's defaults), for tests and tools that use the physics directly.
pub fn default_params() -> Params {
    fmi_export::fresh_model::<Plant>().params
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plant {
    params: Params,
    saturation: bool,
    tau0_bar: f64,
    theta0: [f64; 3],
    max_step: f64,
    /// The time integrator's name (`Integrator::name`), checked at initialization.
    integrator: String,
    /// Commanded torques τ0i and disturbances d_i, N m.
    tau: [f64; 3],
    d: [f64; 3],
    /// Exists from fmi2ExitInitializationMode on, sized by n_modes.
    sim: Option<Simulation>,
}

const UNITS: &[Unit] = &[
    Unit::new("rad", 0, 0, 0, 1),
    Unit::new("rad/s", 0, 0, -1, 1),
    Unit::new("m", 0, 1, 0, 0),
    Unit::new("kg", 1, 0, 0, 0),
    Unit::new("kg.m2", 1, 2, 0, 0),
    Unit::new("kg/m", 1, -1, 0, 0),
    Unit::new("N.m", 1, 2, -2, 0),
    Unit::new("N.m2", 1, 3, -2, 0),
    Unit::new("m/s2", 0, 1, -2, 0),
    Unit::new("J", 1, 2, -2, 0),
    Unit::new("s", 0, 0, 1, 0),
    Unit::new("m/s", 0, 1, -1, 0),
    Unit::new("rad/s2", 0, 0, -2, 1),
];

// What the unknowns depend on while integrating (ModelStructure/Outputs and
// /Derivatives): continuous states and inputs. θ3 enters nothing but the positions (the
// base angle is cyclic), and the base's equation is decoupled from the others' torques.

/// The modal coordinates: the deflections.
const MODES: &[&str] = &[
    "eta_01", "eta_02", "eta_03", "eta_04", "eta_05", "eta_06", "eta_07", "eta_08", "eta_09", "eta_10", "eta_11",
    "eta_12",
];
/// A position in space: the arm's angles and deflection.
const POSITION: &[&str] = &[
    "theta1", "theta2", "theta3", "eta_01", "eta_02", "eta_03", "eta_04", "eta_05", "eta_06", "eta_07", "eta_08",
    "eta_09", "eta_10", "eta_11", "eta_12",
];
/// A height: the base angle turns about Z and does not change it.
const HEIGHT: &[&str] = &[
    "theta1", "theta2", "eta_01", "eta_02", "eta_03", "eta_04", "eta_05", "eta_06", "eta_07", "eta_08", "eta_09",
    "eta_10", "eta_11", "eta_12",
];
const ENERGY: &[&str] = &[
    "theta1", "theta2", "eta_01", "eta_02", "eta_03", "eta_04", "eta_05", "eta_06", "eta_07", "eta_08", "eta_09",
    "eta_10", "eta_11", "eta_12", "dtheta1", "dtheta2", "dtheta3", "deta_01", "deta_02", "deta_03", "deta_04",
    "deta_05", "deta_06", "deta_07", "deta_08", "deta_09", "deta_10", "deta_11", "deta_12",
];
/// θ̈1, θ̈2 and the modal accelerations: the mass matrix, the velocity terms, the
/// elastic and damping forces, gravity and the shoulder and elbow torques.
const ARM_ACCELERATION: &[&str] = &[
    "theta1", "theta2", "eta_01", "eta_02", "eta_03", "eta_04", "eta_05", "eta_06", "eta_07", "eta_08", "eta_09",
    "eta_10", "eta_11", "eta_12", "dtheta1", "dtheta2", "dtheta3", "deta_01", "deta_02", "deta_03", "deta_04",
    "deta_05", "deta_06", "deta_07", "deta_08", "deta_09", "deta_10", "deta_11", "deta_12", "tau1", "tau2", "d1", "d2",
];
/// θ̈3 = (τ3 + d3 − İz θ̇3)/Iz.
const BASE_ACCELERATION: &[&str] = &[
    "theta1", "theta2", "eta_01", "eta_02", "eta_03", "eta_04", "eta_05", "eta_06", "eta_07", "eta_08", "eta_09",
    "eta_10", "eta_11", "eta_12", "dtheta1", "dtheta2", "dtheta3", "deta_01", "deta_02", "deta_03", "deta_04",
    "deta_05", "deta_06", "deta_07", "deta_08", "deta_09", "deta_10", "deta_11", "deta_12", "tau3", "d3",
];

// What the initial derivatives depend on (ModelStructure/InitialUnknowns): the arm
// starts at rest and undeflected, so only the torques, gravity and the mass matrix
// move them.
const INITIAL_ARM_ACCELERATION: &[&str] = &[
    "J1",
    "J2",
    "l1",
    "l2",
    "m",
    "rho",
    "g",
    "n_modes",
    "saturation",
    "tau0_bar",
    "theta1_0",
    "theta2_0",
    "tau1",
    "tau2",
    "d1",
    "d2",
];
const INITIAL_BASE_ACCELERATION: &[&str] =
    &["J3", "l1", "l2", "m", "rho", "saturation", "tau0_bar", "theta1_0", "theta2_0", "tau3", "d3"];

/// The state vector of Model Exchange: (θ1..3, η_1..η_12, θ̇1..3, η̇_1..η̇_12), the
/// coordinates q and their rates for the largest beam; the rates start at `RATES`.
const STATES: usize = 2 * RATES;
const RATES: usize = 3 + MAX_MODES;

/// Smallest value accepted where physics demands a strictly positive one.
const POSITIVE: Option<f64> = Some(1e-12);

macro_rules! parameter {
    ($name:literal, $desc:literal, $unit:expr, $start:expr, $min:expr, $max:expr, $var:expr, $($field:tt)+) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Parameter,
            variability: $var,
            kind: Kind::Real {
                get: |p: &Plant| p.$($field)+,
                set: Some(|p: &mut Plant, v| p.$($field)+ = v),
                start: Some($start),
                min: $min,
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

/// An output; `on` names the states and inputs it depends on (none: it is a state
/// itself), `initially [...]` the knowns its initial value depends on (none: it starts
/// at zero whatever the parameters).
macro_rules! output {
    ($name:literal, $desc:literal, $unit:expr, $get:expr) => {
        output!($name, $desc, $unit, $get, initially [])
    };
    ($name:literal, $desc:literal, $unit:expr, $get:expr, initially [$($known:literal),*]) => {
        output!($name, $desc, $unit, $get, on Dependencies::None, initially [$($known),*])
    };
    ($name:literal, $desc:literal, $unit:expr, $get:expr, on $on:expr, initially [$($known:literal),*]) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Output,
            variability: Continuous,
            kind: Kind::Real { get: $get, set: None, start: None, min: None, max: None, unit: $unit, nominal: None, derivative: None },
            dependencies: $on,
            initial_dependencies: Dependencies::On(&[$($known),*]),
        }
    };
}

/// A modal coordinate or rate, a continuous state (`k` its place in the state vector).
macro_rules! modal_state {
    ($name:literal, $desc:literal, $unit:literal, $nominal:expr, $k:expr) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Local,
            variability: Continuous,
            kind: Kind::Real {
                get: |p: &Plant| p.state($k),
                set: None,
                start: None,
                min: None,
                max: None,
                unit: Some($unit),
                nominal: Some($nominal),
                derivative: None,
            },
            dependencies: Dependencies::None,
            initial_dependencies: Dependencies::None,
        }
    };
}

/// The derivative of the state `k` of the state vector; `on` names the states and
/// inputs it depends on, `initially` the knowns its initial value depends on.
macro_rules! derivative {
    ($state:literal, $unit:literal, $k:expr, on $on:expr, initially $initially:expr) => {
        Variable {
            name: concat!("der(", $state, ")"),
            description: concat!("Time derivative of ", $state, " (Model Exchange)"),
            causality: Local,
            variability: Continuous,
            kind: Kind::Real {
                get: |p: &Plant| p.derivative($k),
                set: None,
                start: None,
                min: None,
                max: None,
                unit: Some($unit),
                nominal: None,
                derivative: Some($state),
            },
            dependencies: $on,
            initial_dependencies: $initially,
        }
    };
}

/// A position output of the arm's kinematics, from the state alone: axis 0, 1, 2 =
/// X, Y, Z; Z does not depend on the base angle.
macro_rules! position {
    ($name:literal, $desc:literal, $get:expr, 2) => {
        output!($name, $desc, Some("m"), $get, on Dependencies::On(HEIGHT), initially ["l1", "l2", "theta1_0", "theta2_0"])
    };
    ($name:literal, $desc:literal, $get:expr, $axis:literal) => {
        output!($name, $desc, Some("m"), $get, on Dependencies::On(POSITION),
            initially ["l1", "l2", "theta1_0", "theta2_0", "theta3_0"])
    };
}

macro_rules! input {
    ($name:literal, $desc:literal, $array:ident, $i:literal) => {
        Variable {
            name: $name,
            description: $desc,
            causality: Input,
            variability: Continuous,
            kind: Kind::Real {
                get: |p: &Plant| p.$array[$i],
                set: Some(|p: &mut Plant, v| p.$array[$i] = v),
                start: Some(0.0),
                min: None,
                max: None,
                unit: Some("N.m"),
                nominal: None,
                derivative: None,
            },
            dependencies: Dependencies::None,
            initial_dependencies: Dependencies::None,
        }
    };
}

static VARIABLES: &[Variable<Plant>] = &[
    parameter!("J1", "Shoulder joint inertia", Some("kg.m2"), 0.15, POSITIVE, None, Fixed, params.j1),
    parameter!("J2", "Elbow joint inertia", Some("kg.m2"), 0.02, POSITIVE, None, Fixed, params.j2),
    parameter!("J3", "Base inertia about Z", Some("kg.m2"), 0.20, POSITIVE, None, Fixed, params.j3),
    parameter!("l1", "Rigid link length", Some("m"), 0.1, POSITIVE, None, Fixed, params.l1),
    parameter!("l2", "Flexible link length", Some("m"), 0.6, POSITIVE, None, Fixed, params.l2),
    parameter!("m", "Elbow joint mass", Some("kg"), 2.0, Some(0.0), None, Fixed, params.m),
    parameter!("rho", "Flexible link mass per length", Some("kg/m"), 0.2, POSITIVE, None, Fixed, params.rho),
    parameter!("EI", "Flexural rigidity of the flexible link", Some("N.m2"), 9.0, POSITIVE, None, Fixed, params.ei),
    Variable {
        name: "g",
        description: "Gravity along -Z",
        causality: Parameter,
        variability: Tunable,
        kind: Kind::Real {
            get: |p: &Plant| p.params.g,
            set: Some(|p: &mut Plant, v| {
                p.params.g = v;
                if let Some(sim) = &mut p.sim {
                    sim.arm.params.g = v;
                }
            }),
            start: Some(0.0),
            min: None,
            max: None,
            unit: Some("m/s2"),
            nominal: None,
            derivative: None,
        },
        dependencies: Dependencies::None,
        initial_dependencies: Dependencies::None,
    },
    Variable {
        name: "zeta",
        description: "Modal damping ratio of the flexible link (each mode at its clamped-free frequency)",
        causality: Parameter,
        variability: Tunable,
        kind: Kind::Real {
            get: |p: &Plant| p.params.zeta,
            set: Some(|p: &mut Plant, v| {
                p.params.zeta = v;
                if let Some(sim) = &mut p.sim {
                    sim.arm.params.zeta = v;
                }
            }),
            start: Some(0.0),
            min: Some(0.0),
            max: Some(10.0),
            unit: None,
            nominal: None,
            derivative: None,
        },
        dependencies: Dependencies::None,
        initial_dependencies: Dependencies::None,
    },
    Variable {
        name: "n_modes",
        description: "Beam resolution: number of clamped-free assumed modes",
        causality: Parameter,
        variability: Fixed,
        kind: Kind::Integer {
            get: |p: &Plant| p.params.n_modes as i32,
            set: Some(|p: &mut Plant, v| p.params.n_modes = v as usize),
            start: Some(4),
            min: Some(1),
            max: Some(MAX_MODES as i32),
        },
        dependencies: Dependencies::None,
        initial_dependencies: Dependencies::None,
    },
    Variable {
        name: "saturation",
        description: "Apply the input saturation of eq. (2) to tau1..3",
        causality: Parameter,
        variability: Tunable,
        kind: Kind::Boolean {
            get: |p: &Plant| p.saturation,
            set: Some(|p: &mut Plant, v| p.saturation = v),
            start: Some(true),
        },
        dependencies: Dependencies::None,
        initial_dependencies: Dependencies::None,
    },
    parameter!(
        "tau0_bar",
        "Saturation bound of the commanded torques",
        Some("N.m"),
        6.0,
        POSITIVE,
        None,
        Tunable,
        tau0_bar
    ),
    parameter!("theta1_0", "Initial shoulder angle", Some("rad"), 0.0, None, None, Fixed, theta0[0]),
    parameter!("theta2_0", "Initial elbow angle", Some("rad"), 0.0, None, None, Fixed, theta0[1]),
    parameter!("theta3_0", "Initial base angle", Some("rad"), 0.0, None, None, Fixed, theta0[2]),
    parameter!(
        "max_step",
        "Largest integrator sub-step inside a communication step: 0 (the default) is automatic, gauss choosing its stages and sub-steps from the modes and rk4 taking at most 1 ms; otherwise at least 1e-7 s; rk4 always stays below its stability limit. Co-Simulation only: in Model Exchange the master's solver integrates",
        Some("s"),
        DEFAULT_MAX_STEP,
        Some(0.0),
        Some(0.05),
        Fixed,
        max_step
    ),
    input!("tau1", "Commanded shoulder torque tau01", tau, 0),
    input!("tau2", "Commanded elbow torque tau02", tau, 1),
    input!("tau3", "Commanded base torque tau03", tau, 2),
    input!("d1", "Disturbance torque at the shoulder", d, 0),
    input!("d2", "Disturbance torque at the elbow", d, 1),
    input!("d3", "Disturbance torque at the base", d, 2),
    output!("theta1", "Shoulder angle (elevation of the rigid link)", Some("rad"), |p| p.q(0), initially ["theta1_0"]),
    output!("theta2", "Elbow angle (flexible link relative to the rigid link)", Some("rad"), |p| p.q(1), initially ["theta2_0"]),
    output!("theta3", "Base angle about Z", Some("rad"), |p| p.q(2), initially ["theta3_0"]),
    output!("dtheta1", "Shoulder rate", Some("rad/s"), |p| p.qd(0)),
    output!("dtheta2", "Elbow rate", Some("rad/s"), |p| p.qd(1)),
    output!("dtheta3", "Base rate", Some("rad/s"), |p| p.qd(2)),
    Variable {
        dependencies: Dependencies::On(&["tau1"]),
        initial_dependencies: Dependencies::On(&["saturation", "tau0_bar", "tau1"]),
        ..output!("tau_sat1", "Shoulder torque after saturation, d excluded", Some("N.m"), |p| p.tau_sat(0))
    },
    Variable {
        dependencies: Dependencies::On(&["tau2"]),
        initial_dependencies: Dependencies::On(&["saturation", "tau0_bar", "tau2"]),
        ..output!("tau_sat2", "Elbow torque after saturation, d excluded", Some("N.m"), |p| p.tau_sat(1))
    },
    Variable {
        dependencies: Dependencies::On(&["tau3"]),
        initial_dependencies: Dependencies::On(&["saturation", "tau0_bar", "tau3"]),
        ..output!("tau_sat3", "Base torque after saturation, d excluded", Some("N.m"), |p| p.tau_sat(2))
    },
    output!("w_tip", "Tip deflection w(l2, t)", Some("m"), |p| p.deflection_at(9), on Dependencies::On(MODES), initially []),
    output!("w_01", "Deflection at 0.1 l2", Some("m"), |p| p.deflection_at(0), on Dependencies::On(MODES), initially []),
    output!("w_02", "Deflection at 0.2 l2", Some("m"), |p| p.deflection_at(1), on Dependencies::On(MODES), initially []),
    output!("w_03", "Deflection at 0.3 l2", Some("m"), |p| p.deflection_at(2), on Dependencies::On(MODES), initially []),
    output!("w_04", "Deflection at 0.4 l2", Some("m"), |p| p.deflection_at(3), on Dependencies::On(MODES), initially []),
    output!("w_05", "Deflection at 0.5 l2", Some("m"), |p| p.deflection_at(4), on Dependencies::On(MODES), initially []),
    output!("w_06", "Deflection at 0.6 l2", Some("m"), |p| p.deflection_at(5), on Dependencies::On(MODES), initially []),
    output!("w_07", "Deflection at 0.7 l2", Some("m"), |p| p.deflection_at(6), on Dependencies::On(MODES), initially []),
    output!("w_08", "Deflection at 0.8 l2", Some("m"), |p| p.deflection_at(7), on Dependencies::On(MODES), initially []),
    output!("w_09", "Deflection at 0.9 l2", Some("m"), |p| p.deflection_at(8), on Dependencies::On(MODES), initially []),
    output!("w_10", "Deflection at l2 (same as w_tip)", Some("m"), |p| p.deflection_at(9), on Dependencies::On(MODES), initially []),
    position!("tip_x", "Tip position X, deflection included", |p| p.tip(0), 0),
    position!("tip_y", "Tip position Y, deflection included", |p| p.tip(1), 1),
    position!("tip_z", "Tip position Z, deflection included", |p| p.tip(2), 2),
    output!("energy", "Total energy T + U", Some("J"), |p| p.simulation().energy(), on Dependencies::On(ENERGY),
        initially ["g", "l1", "l2", "m", "rho", "theta1_0", "theta2_0"]),
    Variable {
        name: "integrator",
        description: "Time integrator: gauss (Gauss-Legendre collocation, 2 to 4 stages, order 4 to 8, implicit: \
                      keeps every mode's amplitude and the energy at any step; stages and sub-steps chosen from the \
                      modes) or rk4 (classical Runge-Kutta, explicit: damps modes near its stability limit, sub-steps \
                      kept below it). Co-Simulation only: in Model Exchange the master's solver integrates",
        causality: Parameter,
        variability: Fixed,
        kind: Kind::String {
            get: |p: &Plant| &p.integrator,
            set: Some(|p: &mut Plant, v| p.integrator = v.to_string()),
            start: Some("gauss"),
        },
        dependencies: Dependencies::None,
        initial_dependencies: Dependencies::None,
    },
    output!("elbow_x", "Elbow position X", Some("m"), |p| p.elbow(0), on Dependencies::On(&["theta1", "theta3"]),
        initially ["l1", "theta1_0", "theta3_0"]),
    output!("elbow_y", "Elbow position Y", Some("m"), |p| p.elbow(1), on Dependencies::On(&["theta1", "theta3"]),
        initially ["l1", "theta1_0", "theta3_0"]),
    output!("elbow_z", "Elbow position Z", Some("m"), |p| p.elbow(2), on Dependencies::On(&["theta1"]),
        initially ["l1", "theta1_0"]),
    position!("x_01", "Station at 0.1 l2 (that of w_01): X, deflection included", |p| p.station(0, 0), 0),
    position!("y_01", "Station at 0.1 l2 (that of w_01): Y, deflection included", |p| p.station(0, 1), 1),
    position!("z_01", "Station at 0.1 l2 (that of w_01): Z, deflection included", |p| p.station(0, 2), 2),
    position!("x_02", "Station at 0.2 l2 (that of w_02): X, deflection included", |p| p.station(1, 0), 0),
    position!("y_02", "Station at 0.2 l2 (that of w_02): Y, deflection included", |p| p.station(1, 1), 1),
    position!("z_02", "Station at 0.2 l2 (that of w_02): Z, deflection included", |p| p.station(1, 2), 2),
    position!("x_03", "Station at 0.3 l2 (that of w_03): X, deflection included", |p| p.station(2, 0), 0),
    position!("y_03", "Station at 0.3 l2 (that of w_03): Y, deflection included", |p| p.station(2, 1), 1),
    position!("z_03", "Station at 0.3 l2 (that of w_03): Z, deflection included", |p| p.station(2, 2), 2),
    position!("x_04", "Station at 0.4 l2 (that of w_04): X, deflection included", |p| p.station(3, 0), 0),
    position!("y_04", "Station at 0.4 l2 (that of w_04): Y, deflection included", |p| p.station(3, 1), 1),
    position!("z_04", "Station at 0.4 l2 (that of w_04): Z, deflection included", |p| p.station(3, 2), 2),
    position!("x_05", "Station at 0.5 l2 (that of w_05): X, deflection included", |p| p.station(4, 0), 0),
    position!("y_05", "Station at 0.5 l2 (that of w_05): Y, deflection included", |p| p.station(4, 1), 1),
    position!("z_05", "Station at 0.5 l2 (that of w_05): Z, deflection included", |p| p.station(4, 2), 2),
    position!("x_06", "Station at 0.6 l2 (that of w_06): X, deflection included", |p| p.station(5, 0), 0),
    position!("y_06", "Station at 0.6 l2 (that of w_06): Y, deflection included", |p| p.station(5, 1), 1),
    position!("z_06", "Station at 0.6 l2 (that of w_06): Z, deflection included", |p| p.station(5, 2), 2),
    position!("x_07", "Station at 0.7 l2 (that of w_07): X, deflection included", |p| p.station(6, 0), 0),
    position!("y_07", "Station at 0.7 l2 (that of w_07): Y, deflection included", |p| p.station(6, 1), 1),
    position!("z_07", "Station at 0.7 l2 (that of w_07): Z, deflection included", |p| p.station(6, 2), 2),
    position!("x_08", "Station at 0.8 l2 (that of w_08): X, deflection included", |p| p.station(7, 0), 0),
    position!("y_08", "Station at 0.8 l2 (that of w_08): Y, deflection included", |p| p.station(7, 1), 1),
    position!("z_08", "Station at 0.8 l2 (that of w_08): Z, deflection included", |p| p.station(7, 2), 2),
    position!("x_09", "Station at 0.9 l2 (that of w_09): X, deflection included", |p| p.station(8, 0), 0),
    position!("y_09", "Station at 0.9 l2 (that of w_09): Y, deflection included", |p| p.station(8, 1), 1),
    position!("z_09", "Station at 0.9 l2 (that of w_09): Z, deflection included", |p| p.station(8, 2), 2),
    position!("x_10", "Station at 1 l2 (that of w_10): X, deflection included", |p| p.station(9, 0), 0),
    position!("y_10", "Station at 1 l2 (that of w_10): Y, deflection included", |p| p.station(9, 1), 1),
    position!("z_10", "Station at 1 l2 (that of w_10): Z, deflection included", |p| p.station(9, 2), 2),
    modal_state!("eta_01", "Modal coordinate 1 of the flexible link (0 beyond n_modes)", "m", 1e-5, 3),
    modal_state!("eta_02", "Modal coordinate 2 of the flexible link (0 beyond n_modes)", "m", 1e-5, 4),
    modal_state!("eta_03", "Modal coordinate 3 of the flexible link (0 beyond n_modes)", "m", 1e-5, 5),
    modal_state!("eta_04", "Modal coordinate 4 of the flexible link (0 beyond n_modes)", "m", 1e-5, 6),
    modal_state!("eta_05", "Modal coordinate 5 of the flexible link (0 beyond n_modes)", "m", 1e-5, 7),
    modal_state!("eta_06", "Modal coordinate 6 of the flexible link (0 beyond n_modes)", "m", 1e-5, 8),
    modal_state!("eta_07", "Modal coordinate 7 of the flexible link (0 beyond n_modes)", "m", 1e-5, 9),
    modal_state!("eta_08", "Modal coordinate 8 of the flexible link (0 beyond n_modes)", "m", 1e-5, 10),
    modal_state!("eta_09", "Modal coordinate 9 of the flexible link (0 beyond n_modes)", "m", 1e-5, 11),
    modal_state!("eta_10", "Modal coordinate 10 of the flexible link (0 beyond n_modes)", "m", 1e-5, 12),
    modal_state!("eta_11", "Modal coordinate 11 of the flexible link (0 beyond n_modes)", "m", 1e-5, 13),
    modal_state!("eta_12", "Modal coordinate 12 of the flexible link (0 beyond n_modes)", "m", 1e-5, 14),
    modal_state!("deta_01", "Modal rate 1 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 18),
    modal_state!("deta_02", "Modal rate 2 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 19),
    modal_state!("deta_03", "Modal rate 3 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 20),
    modal_state!("deta_04", "Modal rate 4 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 21),
    modal_state!("deta_05", "Modal rate 5 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 22),
    modal_state!("deta_06", "Modal rate 6 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 23),
    modal_state!("deta_07", "Modal rate 7 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 24),
    modal_state!("deta_08", "Modal rate 8 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 25),
    modal_state!("deta_09", "Modal rate 9 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 26),
    modal_state!("deta_10", "Modal rate 10 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 27),
    modal_state!("deta_11", "Modal rate 11 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 28),
    modal_state!("deta_12", "Modal rate 12 of the flexible link (0 beyond n_modes)", "m/s", 1e-3, 29),
    derivative!("theta1", "rad/s", 0, on Dependencies::On(&["dtheta1"]), initially Dependencies::None),
    derivative!("theta2", "rad/s", 1, on Dependencies::On(&["dtheta2"]), initially Dependencies::None),
    derivative!("theta3", "rad/s", 2, on Dependencies::On(&["dtheta3"]), initially Dependencies::None),
    derivative!("eta_01", "m/s", 3, on Dependencies::On(&["deta_01"]), initially Dependencies::None),
    derivative!("eta_02", "m/s", 4, on Dependencies::On(&["deta_02"]), initially Dependencies::None),
    derivative!("eta_03", "m/s", 5, on Dependencies::On(&["deta_03"]), initially Dependencies::None),
    derivative!("eta_04", "m/s", 6, on Dependencies::On(&["deta_04"]), initially Dependencies::None),
    derivative!("eta_05", "m/s", 7, on Dependencies::On(&["deta_05"]), initially Dependencies::None),
    derivative!("eta_06", "m/s", 8, on Dependencies::On(&["deta_06"]), initially Dependencies::None),
    derivative!("eta_07", "m/s", 9, on Dependencies::On(&["deta_07"]), initially Dependencies::None),
    derivative!("eta_08", "m/s", 10, on Dependencies::On(&["deta_08"]), initially Dependencies::None),
    derivative!("eta_09", "m/s", 11, on Dependencies::On(&["deta_09"]), initially Dependencies::None),
    derivative!("eta_10", "m/s", 12, on Dependencies::On(&["deta_10"]), initially Dependencies::None),
    derivative!("eta_11", "m/s", 13, on Dependencies::On(&["deta_11"]), initially Dependencies::None),
    derivative!("eta_12", "m/s", 14, on Dependencies::On(&["deta_12"]), initially Dependencies::None),
    derivative!("dtheta1", "rad/s2", 15, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("dtheta2", "rad/s2", 16, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("dtheta3", "rad/s2", 17, on Dependencies::On(BASE_ACCELERATION), initially Dependencies::On(INITIAL_BASE_ACCELERATION)),
    derivative!("deta_01", "m/s2", 18, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_02", "m/s2", 19, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_03", "m/s2", 20, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_04", "m/s2", 21, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_05", "m/s2", 22, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_06", "m/s2", 23, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_07", "m/s2", 24, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_08", "m/s2", 25, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_09", "m/s2", 26, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_10", "m/s2", 27, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_11", "m/s2", 28, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
    derivative!("deta_12", "m/s2", 29, on Dependencies::On(ARM_ACCELERATION), initially Dependencies::On(INITIAL_ARM_ACCELERATION)),
];

impl Plant {
    /// The running simulation, or before initialization the state it will start from.
    fn simulation(&self) -> Cow<'_, Simulation> {
        match &self.sim {
            Some(sim) => Cow::Borrowed(sim),
            None => Cow::Owned(self.initial_simulation()),
        }
    }

    /// Before initialization an unknown integrator name is not yet an error: the state
    /// reported then does not depend on the integrator.
    fn initial_simulation(&self) -> Simulation {
        let integrator = self.integrator().unwrap_or(Integrator::Gauss);
        Simulation::with_integrator(self.params.clone(), self.theta0, self.max_step, integrator)
    }

    fn integrator(&self) -> Result<Integrator, ModelError> {
        Integrator::from_name(&self.integrator).ok_or_else(|| {
            let known: Vec<String> = Integrator::ALL.iter().map(|i| format!("\"{}\"", i.name())).collect();
            ModelError::error(format!("integrator \"{}\" is unknown: use {}", self.integrator, known.join(" or ")))
        })
    }

    fn q(&self, i: usize) -> f64 {
        self.sim.as_ref().map_or(self.theta0[i], |s| s.q()[i])
    }

    fn qd(&self, i: usize) -> f64 {
        self.sim.as_ref().map_or(0.0, |s| s.qd()[i])
    }

    /// ω at the station (k+1)/10 · l2, m (zero before initialization: the beam starts
    /// undeflected).
    fn deflection_at(&self, station: usize) -> f64 {
        self.sim.as_ref().map_or(0.0, |s| s.arm.deflection_at_station(s.q(), station))
    }

    /// Station k (0-based, that of w_NN) position along `axis`, m.
    fn station(&self, k: usize, axis: usize) -> f64 {
        let sim = self.simulation();
        sim.arm.station_position(sim.q(), k)[axis]
    }

    /// The elbow's position along `axis`, m: the flexible link's root.
    fn elbow(&self, axis: usize) -> f64 {
        let sim = self.simulation();
        sim.arm.beam_point(sim.q(), 0.0, 0.0)[axis]
    }

    /// The tip is station 10.
    fn tip(&self, axis: usize) -> f64 {
        self.station(9, axis)
    }

    /// The state vector's element `k` (zero for modes beyond n_modes).
    fn state(&self, k: usize) -> f64 {
        let mut x = [0.0; STATES];
        self.states(&mut x);
        x[k]
    }

    /// The state derivative's element `k`, for reading one by its variable: the
    /// derivatives are computed together.
    fn derivative(&self, k: usize) -> f64 {
        let mut dx = [0.0; STATES];
        match self.derivatives(0.0, &mut dx) {
            Ok(()) => dx[k],
            Err(_) => f64::NAN,
        }
    }

    /// The torques that drive the joints: saturated commands plus disturbances.
    fn generalized_force(&self) -> [f64; 3] {
        [0, 1, 2].map(|i| self.tau_sat(i) + self.d[i])
    }

    fn tau_sat(&self, i: usize) -> f64 {
        if self.saturation {
            saturate(self.tau[i], self.tau0_bar)
        } else {
            self.tau[i]
        }
    }
}

impl Model for Plant {
    const INFO: ModelInfo = ModelInfo {
        model_name: "RigidFlexManipulator3D",
        model_identifier: "RigidFlexManipulator3D",
        description: "3D two-link rigid-flexible manipulator (Zhang et al., Actuators 2022): rigid shoulder link, \
                      Euler-Bernoulli flexible forearm with assumed modes, rotating base; energy-consistent \
                      equations of motion",
        author: "rigid-flex-ailc contributors",
        version: env!("CARGO_PKG_VERSION"),
        default_experiment: DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.00025 },
        units: UNITS,
        log_categories: STANDARD_LOG_CATEGORIES,
        can_handle_variable_step: true,
        model_exchange: true,
    };

    fn variables() -> &'static [Variable<Self>] {
        VARIABLES
    }

    /// Placeholders only: the export layer applies every start value of the table
    /// (the one place they live) before any use.
    fn new() -> Self {
        let unset = f64::NAN;
        Plant {
            params: Params {
                j1: unset,
                j2: unset,
                j3: unset,
                l1: unset,
                l2: unset,
                m: unset,
                rho: unset,
                ei: unset,
                g: unset,
                zeta: unset,
                n_modes: 0,
            },
            saturation: false,
            tau0_bar: unset,
            theta0: [unset; 3],
            max_step: unset,
            integrator: String::new(),
            tau: [unset; 3],
            d: [unset; 3],
            sim: None,
        }
    }

    fn exit_initialization(&mut self, _experiment: &Experiment, _log: &Logger) -> Result<(), ModelError> {
        self.integrator()?;
        if self.max_step != AUTOMATIC && self.max_step < SHORTEST_MAX_STEP {
            return Err(ModelError::error(format!(
                "max_step = {} s: use 0 (automatic) or a sub-step of at least {SHORTEST_MAX_STEP} s",
                self.max_step
            )));
        }
        self.sim = Some(self.initial_simulation());
        Ok(())
    }

    fn check_restored(&self) -> Result<(), String> {
        match &self.sim {
            Some(sim)
                if !sim.is_consistent()
                    || sim.arm.params != self.params
                    || self.integrator().ok() != Some(sim.integrator()) =>
            {
                Err("restored plant state is inconsistent with its parameters".into())
            }
            _ => Ok(()),
        }
    }
}

impl Stepped for Plant {
    fn do_step(&mut self, _t: f64, h: f64, _log: &Logger) -> Result<(), ModelError> {
        let force = self.generalized_force();
        let sim = self.sim.as_mut().ok_or_else(|| ModelError::error("not initialized"))?;
        sim.advance(force, h).map_err(|e| ModelError::error(e.to_string()))
    }

    fn check_step(&self, h: f64) -> Result<(), String> {
        if h > MAX_COMMUNICATION_STEP * (1.0 + 1e-12) {
            return Err(format!("the plant takes communication steps up to {MAX_COMMUNICATION_STEP} s"));
        }
        Ok(())
    }
}

/// The same `Arm::accelerations` the Co-Simulation step integrates, with the same
/// saturated torques; the modes beyond n_modes are zero and stay so.
impl Continuous for Plant {
    fn states(&self, x: &mut [f64]) {
        let sim = self.simulation();
        let dof = sim.arm.dof();
        x.fill(0.0);
        x[..dof].copy_from_slice(sim.q());
        x[RATES..RATES + dof].copy_from_slice(sim.qd());
    }

    fn set_states(&mut self, x: &[f64]) {
        // Only called once initialized (in Continuous-Time Mode).
        if let Some(sim) = &mut self.sim {
            let dof = sim.arm.dof();
            sim.set_state(&x[..dof], &x[RATES..RATES + dof]);
        }
    }

    fn derivatives(&self, _t: f64, dx: &mut [f64]) -> Result<(), ModelError> {
        let sim = self.simulation();
        let dof = sim.arm.dof();
        dx.fill(0.0);
        dx[..dof].copy_from_slice(sim.qd());
        sim.arm.accelerations(&sim.coordinates(), self.generalized_force(), &mut dx[RATES..RATES + dof]);
        Ok(())
    }
}
