//! The manipulator in time: state, integrator, and the actuator saturation of eq. (2).

use super::arm::{Arm, Coordinates, Params};
use super::gauss::{GaussLegendre, Tableau, MAX_STAGES};
use super::ode::{equal_steps, OdeError, Rk4};
use serde::{Deserialize, Serialize};
use std::cell::Cell;

/// τ̄0 · sat(τ/τ̄0, 1), paper eq. (2), N m.
pub fn saturate(tau: f64, bound: f64) -> f64 {
    tau.clamp(-bound, bound)
}

/// |λ|·h that RK4 is given per step: its stability interval on the imaginary axis is
/// 2√2 ≈ 2.83 (2.79 on the negative real axis); the margin covers the estimate of the
/// fastest vibration and the elbow angles between those it was sampled at.
const STABLE_RATE_TIMES_STEP: f64 = 2.5;

/// The time integrators the plant offers (its parameter `integrator`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Integrator {
    /// Gauss–Legendre collocation, 2 to 4 stages (order 4 to 8), chosen with the
    /// sub-step from the modes: no numerical damping of any mode.
    Gauss,
    /// The classical Runge–Kutta method, order 4, explicit: damps modes near its
    /// stability limit, which bounds its sub-step.
    Rk4,
}

impl Integrator {
    pub const ALL: [Integrator; 2] = [Integrator::Gauss, Integrator::Rk4];

    pub fn name(self) -> &'static str {
        match self {
            Integrator::Gauss => "gauss",
            Integrator::Rk4 => "rk4",
        }
    }

    pub fn from_name(name: &str) -> Option<Integrator> {
        Integrator::ALL.into_iter().find(|i| i.name() == name)
    }
}

// One per plant instance: a box would only add an indirection to every step.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, Serialize, Deserialize)]
enum Solver {
    Gauss(GaussLegendre),
    /// With the arm's fastest vibration (rad/s), which bounds RK4's stable sub-step.
    Rk4(Rk4, f64),
}

/// Steps whose lengths differ by less than this (relative) are taken as one size:
/// communication steps of one size reach the plant as t + h − t.
const SAME_STEP: f64 = 1e-10;

/// Whether a step of `h` is one of `size`'s (see SAME_STEP).
pub fn same_step(size: f64, h: f64) -> bool {
    (size - h).abs() <= SAME_STEP * h
}

/// `max_step` that leaves the sub-step (and for Gauss–Legendre the number of stages)
/// to the plant.
pub const AUTOMATIC: f64 = 0.0;

/// RK4's largest sub-step when it is left to the plant, s (the default of earlier
/// releases): its stability limit is the other bound.
const RK4_AUTOMATIC_STEP: f64 = 1e-3;

/// How one communication step is integrated: `steps` equal sub-steps of `stages`
/// stages (RK4 has four, always).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Plan {
    pub steps: u64,
    pub stages: usize,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Simulation {
    pub arm: Arm,
    /// (q, q̇) with q = (θ1, θ2, θ3, η_1..η_n).
    y: Vec<f64>,
    solver: Solver,
    /// Largest sub-step asked for, s, or `AUTOMATIC`.
    max_step: f64,
    /// Where a step is computed before it is committed (reused, not serialized).
    #[serde(skip)]
    work: Vec<f64>,
    /// The last communication step planned and its plan (planning takes longer than
    /// a step).
    #[serde(skip)]
    planned: Cell<Option<(f64, Plan)>>,
}

impl Simulation {
    /// At rest with an undeflected beam at the given angles (model.md: every trial
    /// starts that way); steps no longer than `max_step` (s, or `AUTOMATIC`), by
    /// Gauss–Legendre.
    pub fn new(params: Params, theta0: [f64; 3], max_step: f64) -> Simulation {
        Simulation::with_integrator(params, theta0, max_step, Integrator::Gauss)
    }

    /// As `new`, by the given integrator; RK4 also keeps its sub-steps stable.
    pub fn with_integrator(params: Params, theta0: [f64; 3], max_step: f64, integrator: Integrator) -> Simulation {
        let arm = Arm::new(params);
        let mut y = vec![0.0; 2 * arm.dof()];
        y[..3].copy_from_slice(&theta0);
        // Only RK4 needs the fastest vibration (a power iteration over elbow angles).
        let solver = match integrator {
            Integrator::Gauss => Solver::Gauss(GaussLegendre::default()),
            Integrator::Rk4 => Solver::Rk4(Rk4::default(), arm.fastest_vibration()),
        };
        Simulation { arm, y, solver, max_step, work: Vec::new(), planned: Cell::new(None) }
    }

    pub fn integrator(&self) -> Integrator {
        match self.solver {
            Solver::Gauss(_) => Integrator::Gauss,
            Solver::Rk4(..) => Integrator::Rk4,
        }
    }

    /// Sets the state (q, q̇), for experiments that start elsewhere than at rest.
    pub fn set_state(&mut self, q: &[f64], qd: &[f64]) {
        let dof = self.arm.dof();
        assert!(q.len() == dof && qd.len() == dof, "a state has {dof} coordinates and as many rates");
        self.y[..dof].copy_from_slice(q);
        self.y[dof..].copy_from_slice(qd);
        if let Solver::Gauss(gauss) = &mut self.solver {
            gauss.restart();
        }
    }

    pub fn q(&self) -> &[f64] {
        &self.y[..self.arm.dof()]
    }

    pub fn qd(&self) -> &[f64] {
        &self.y[self.arm.dof()..]
    }

    pub fn coordinates(&self) -> Coordinates<'_> {
        Coordinates { q: self.q(), qd: self.qd() }
    }

    pub fn energy(&self) -> f64 {
        self.arm.energy(&self.coordinates())
    }

    /// Evaluations of the forces so far (a whole right-hand side for RK4, one stage's
    /// forces for Gauss–Legendre).
    pub fn evaluations(&self) -> u64 {
        match &self.solver {
            Solver::Gauss(gauss) => gauss.evaluations,
            Solver::Rk4(rk4, _) => rk4.evaluations,
        }
    }

    /// How a communication step of `span` is integrated: for RK4, equal sub-steps no
    /// longer than `max_step` (1 ms if automatic) nor its stability limit; for
    /// Gauss–Legendre, the plan `gauss_plan` chooses, with sub-steps no longer than an
    /// explicit `max_step`. The largest eigenvalue of a mode damped at ratio ζ has
    /// modulus ≤ ω(ζ + √(1 + ζ²)).
    pub fn plan(&self, span: f64) -> Result<Plan, OdeError> {
        // A master's steps of one size differ in their last bits (t + h − t), and a
        // plan is the same for them.
        if let Some((planned_span, plan)) = self.planned.get() {
            if same_step(planned_span, span) {
                return Ok(plan);
            }
        }
        let plan = self.plan_anew(span)?;
        self.planned.set(Some((span, plan)));
        Ok(plan)
    }

    fn plan_anew(&self, span: f64) -> Result<Plan, OdeError> {
        let explicit = (self.max_step != AUTOMATIC).then_some(self.max_step);
        match self.solver {
            Solver::Rk4(_, fastest_vibration) => {
                let zeta = self.arm.params.zeta;
                let rate = fastest_vibration * (zeta + (1.0 + zeta * zeta).sqrt());
                let limit = explicit.unwrap_or(RK4_AUTOMATIC_STEP).min(STABLE_RATE_TIMES_STEP / rate);
                Ok(Plan { steps: equal_steps(span, limit)?.0, stages: 4 })
            }
            Solver::Gauss(_) => gauss_plan(&self.arm, span, explicit),
        }
    }

    /// Advances by `h` with the generalized joint forces held. On failure the state
    /// is left as it was.
    pub fn advance(&mut self, generalized_force: [f64; 3], h: f64) -> Result<(), OdeError> {
        let plan = self.plan(h)?;
        self.advance_as(generalized_force, h, plan)
    }

    /// As `advance`, by the given plan (for studies of the integrators).
    pub fn advance_as(&mut self, generalized_force: [f64; 3], h: f64, plan: Plan) -> Result<(), OdeError> {
        let arm = &self.arm;
        let y = &mut self.work;
        y.clear();
        y.extend_from_slice(&self.y);
        let (q, qd) = y.split_at_mut(arm.dof());
        match &mut self.solver {
            Solver::Gauss(gauss) => {
                gauss.integrate(arm, generalized_force, q, qd, h, plan.steps, plan.stages).inspect_err(|_| {
                    // Its predictor would carry the abandoned sub-steps.
                    gauss.restart();
                })?
            }
            Solver::Rk4(rk4, _) => {
                let accel = |q: &[f64], qd: &[f64], qdd: &mut [f64]| {
                    arm.accelerations(&Coordinates { q, qd }, generalized_force, qdd);
                };
                rk4.integrate(accel, q, qd, h, plan.steps)?;
            }
        }
        std::mem::swap(&mut self.y, &mut self.work);
        Ok(())
    }

    /// Consistency of a deserialized simulation.
    pub fn is_consistent(&self) -> bool {
        let solver = match &self.solver {
            Solver::Gauss(gauss) => gauss.is_consistent(self.arm.dof()),
            Solver::Rk4(_, fastest_vibration) => *fastest_vibration == self.arm.fastest_vibration(),
        };
        solver && self.arm.is_consistent() && self.y.len() == 2 * self.arm.dof()
    }
}

/// The error the automatic plan allows: the estimate of `phase_error_estimate`, relative
/// to the first mode's static tip response. On the committed test input (tip deflections
/// up to 28 mm) the tip error is about 5e-3 m times the estimate, so this bound keeps it
/// near 2.5e-7 m, a quarter of the accuracy bar of 1e-6 m.
const ALLOWED_ESTIMATE: f64 = 5e-5;
/// The span over which a mode's phase error is taken to accumulate, s (a trial of the
/// paper's campaign).
const PHASE_HORIZON: f64 = 10.0;
/// Force evaluations a step costs besides its stages (the measured average of the
/// second iterates some steps take, and the predictor's work).
const STEP_OVERHEAD: f64 = 0.5;
/// Stages the plan chooses among.
const PLANNED_STAGES: std::ops::RangeInclusive<usize> = 2..=MAX_STAGES;

/// An estimate of the tip error of `stages`-stage Gauss–Legendre in sub-steps of `h`,
/// relative to the first mode's static tip response: Σ_j (w_j/w_1) · min(2, T·e_j),
/// with w_j a mode's static tip response (`Arm::static_tip_responses`), e_j the
/// method's phase error per second on the free mode (`Tableau::phase`, at the
/// clamped-free frequency), T = PHASE_HORIZON, and 2 the most a mode's amplitude can
/// be off by, once its phase is lost (a mode that turns by half a turn or more per
/// sub-step is lost).
fn phase_error_estimate(tableau: &Tableau, frequencies: &[f64], responses: &[f64], h: f64) -> f64 {
    let first = responses.first().copied().unwrap_or(1.0);
    frequencies
        .iter()
        .zip(responses)
        .map(|(omega, w)| {
            let z = omega * h;
            let lost = if z < std::f64::consts::PI { PHASE_HORIZON * (z - tableau.phase(z)).abs() / h } else { 2.0 };
            w / first * lost.min(2.0)
        })
        .sum()
}

/// Gauss–Legendre's plan for a communication step of `span`. Automatic (no
/// `max_step`): the cheapest number of stages and of equal sub-steps, in force
/// evaluations, whose `phase_error_estimate` is within ALLOWED_ESTIMATE. With a
/// `max_step`: sub-steps no longer than it, by the fewest stages that meet the same
/// estimate there, or the most stages if none does.
pub fn gauss_plan(arm: &Arm, span: f64, max_step: Option<f64>) -> Result<Plan, OdeError> {
    let fewest = match max_step {
        Some(step) => equal_steps(span, step)?.0,
        None => 1,
    };
    let frequencies = arm.natural_frequencies();
    let responses = arm.static_tip_responses();
    let meets = |tableau: &Tableau, steps: u64| {
        phase_error_estimate(tableau, frequencies, &responses, span / steps as f64) <= ALLOWED_ESTIMATE
    };
    let tableaus: Vec<Tableau> = PLANNED_STAGES.map(Tableau::gauss).collect();
    if max_step.is_some() {
        let stages = tableaus.iter().find(|t| meets(t, fewest)).map_or(MAX_STAGES, |t| t.stages);
        return Ok(Plan { steps: fewest, stages });
    }
    let mut best: Option<(f64, Plan)> = None;
    for tableau in &tableaus {
        // The estimate falls as the sub-steps shorten: the fewest that meet it, by
        // doubling and then bisection.
        let mut enough = fewest;
        while !meets(tableau, enough) {
            enough *= 2;
            // Refused past the sub-step cap, as an explicit max_step that short is.
            equal_steps(span, span / enough as f64)?;
        }
        let mut short = enough / 2;
        while enough - short > 1 {
            let middle = short + (enough - short) / 2;
            if meets(tableau, middle) {
                enough = middle;
            } else {
                short = middle;
            }
        }
        let cost = enough as f64 * (tableau.stages as f64 + STEP_OVERHEAD);
        if best.as_ref().is_none_or(|(least, _)| cost < *least) {
            best = Some((cost, Plan { steps: enough, stages: tableau.stages }));
        }
    }
    Ok(best.expect("stages to choose from").1)
}
