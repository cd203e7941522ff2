//! Gauss–Legendre collocation with s = 2, 3 or 4 stages (order 2s; Hairer, Lubich &
//! Wanner, *Geometric Numerical Integration*, II.1.3 and VIII.5), built for the arm.
//!
//! Why this family: on a linear oscillator the stability function of every Gauss
//! method is the (s, s) Padé approximant of the exponential, of modulus one on the
//! whole imaginary axis, and the methods keep quadratic invariants exactly, so a mode
//! keeps its amplitude and its energy at any step, however far beyond resolution
//! (RK4 damps a mode with ωh = 2.25 by ×0.58 per step, and is unstable beyond
//! 2.83). What a step does get wrong is a mode's phase: (ωh)^(2s+1) times a constant
//! that falls fast with s (1/720, 1/100800, 1/25401600 for s = 2, 3, 4), which is why
//! the plant picks the number of stages and the sub-step from its modes
//! (`plant::gauss_plan`).
//!
//! Why it costs little here: the equations M(q)q̈ = F(q, q̇) − Kη − Dη̇ are stiff only
//! through the constant, diagonal K and D, and M_ηη = ρ l2 I. The stage equations
//! are solved by an iteration that treats exactly those terms implicitly and
//! re-evaluates M and F at each iterate: per mode an s×s block over the stages,
//! constant for a given step, is eliminated, which leaves a 2s×2s system in the
//! elevation accelerations of all stages (θ̈3 is explicit: M couples it to
//! nothing). What is left explicit, Coriolis, centrifugal and gravity forces and
//! the change of M within a step, contracts the iteration by about 1e-4 per iterate
//! at h = 1 ms and 3e-5 at 0.25 ms. The first iterate comes from the forces at the
//! three latest stages extrapolated (quadratically) to this step's stages with this
//! step's torques, solved as an iterate is, without evaluating any: it carries the
//! stiff modal response and a change of the torques exactly. From it one evaluated
//! iterate (the forces at every stage) usually meets the tolerance, judged by the
//! contraction rate a recent step measured.

use super::arm::{Arm, Coordinates, Forces, Params};
use super::ode::{finite, OdeError};
use super::plant::same_step;
use serde::{Deserialize, Serialize};

/// The most stages offered.
pub const MAX_STAGES: usize = 4;
/// Unknowns of the elevation system: θ̈1 and θ̈2 at each stage.
const MAX_ELEVATION: usize = 2 * MAX_STAGES;

/// The iteration stops when its estimated remaining error, relative to the velocity
/// change the step could make (|q̇|/h + |q̈| per block), is below this. With it, at the
/// default plans, the energy of 10 s of free motion after a pulse changes by 1.4e-11 at
/// 1 ms steps and 3.9e-14 at 0.25 ms, and every mode's energy holds to 9e-11 per
/// second; 1e-10 (the earlier value) changed those figures little (9.1e-12, 3.3e-14,
/// 9e-11) for 18 % more instructions per 4-stage step, from more second iterates.
const TOLERANCE: f64 = 1e-9;
/// A change this small (relative, as TOLERANCE) is rounding, whatever the rate.
const ROUNDING: f64 = 100.0 * f64::EPSILON;
/// The smallest change whose ratio to the next measures the contraction rate.
const MEASURABLE: f64 = 1000.0 * ROUNDING;
/// Steps that may take their contraction rate from an earlier step's measurement: a
/// step that iterates twice measures it again.
const MEASURE_EVERY: u32 = 16;
/// Iterates before a step is given up and halved.
const MAX_ITERATIONS: usize = 12;
/// Halvings of a step whose iteration does not converge.
const MAX_HALVINGS: u32 = 12;
/// Stage forces the predictor extrapolates from (no more: a higher degree amplifies the
/// modes' oscillation, which the forces carry).
const PREDICTOR_NODES: usize = 3;

type Square = [[f64; MAX_STAGES]; MAX_STAGES];

/// The coefficients of s-stage Gauss–Legendre collocation: nodes c, Runge–Kutta matrix
/// A and weights b, and Ā = A², b̄ = bᵀA, the position coefficients of collocation
/// applied to q̈ = f.
#[derive(Clone, Debug, PartialEq)]
pub struct Tableau {
    pub stages: usize,
    pub c: [f64; MAX_STAGES],
    pub a: Square,
    pub b: [f64; MAX_STAGES],
    pub a_bar: Square,
    pub b_bar: [f64; MAX_STAGES],
}

impl Tableau {
    /// The nodes are the roots of the Legendre polynomial P_s(2c − 1) (Newton's method
    /// from the usual asymptotic guesses), A and b the integrals of the Lagrange basis
    /// over them.
    pub fn gauss(stages: usize) -> Tableau {
        assert!((1..=MAX_STAGES).contains(&stages), "1 to {MAX_STAGES} stages");
        let mut c = [0.0; MAX_STAGES];
        for (i, node) in c.iter_mut().enumerate().take(stages) {
            let mut x = -(std::f64::consts::PI * (i as f64 + 0.75) / (stages as f64 + 0.5)).cos();
            for _ in 0..100 {
                let (p, dp) = legendre(stages, x);
                let dx = p / dp;
                x -= dx;
                if dx.abs() <= 1e-17 {
                    break;
                }
            }
            *node = 0.5 * (1.0 + x);
        }
        let (mut a, mut b) = (Square::default(), [0.0; MAX_STAGES]);
        for j in 0..stages {
            // ℓ_j(t) = Π_{m≠j} (t − c_m)/(c_j − c_m), coefficients by ascending power.
            let mut poly = [0.0; MAX_STAGES];
            poly[0] = 1.0;
            for (degree, m) in (0..stages).filter(|&m| m != j).enumerate() {
                let scale = 1.0 / (c[j] - c[m]);
                for k in (0..=degree + 1).rev() {
                    let lower = if k > 0 { poly[k - 1] } else { 0.0 };
                    poly[k] = (lower - c[m] * poly[k]) * scale;
                }
            }
            let integral = |t: f64| (0..stages).map(|k| poly[k] * t.powi(k as i32 + 1) / (k + 1) as f64).sum::<f64>();
            b[j] = integral(1.0);
            for i in 0..stages {
                a[i][j] = integral(c[i]);
            }
        }
        let (mut a_bar, mut b_bar) = (Square::default(), [0.0; MAX_STAGES]);
        for i in 0..stages {
            for j in 0..stages {
                a_bar[i][j] = (0..stages).map(|k| a[i][k] * a[k][j]).sum();
                b_bar[j] += b[i] * a[i][j];
            }
        }
        Tableau { stages, c, a, b, a_bar, b_bar }
    }

    /// The phase the method gives a free undamped oscillator over one step of ωh = z,
    /// 2 arg P(iz) with P the numerator of the (s, s) Padé approximant of e^z; exact is z.
    /// Continuous in z up to the step where the mode turns by half a turn or more.
    pub fn phase(&self, z: f64) -> f64 {
        let s = self.stages;
        // P(z) = Σ_k (2s − k)! s! / ((2s)! k! (s − k)!) z^k.
        let factorial = |n: usize| (1..=n).map(|k| k as f64).product::<f64>();
        let (mut re, mut im) = (0.0, 0.0);
        for k in 0..=s {
            let coefficient =
                factorial(2 * s - k) * factorial(s) / (factorial(2 * s) * factorial(k) * factorial(s - k));
            let term = coefficient * z.powi(k as i32);
            match k % 4 {
                0 => re += term,
                1 => im += term,
                2 => re -= term,
                _ => im -= term,
            }
        }
        2.0 * im.atan2(re)
    }
}

impl Default for Tableau {
    fn default() -> Tableau {
        Tableau::gauss(2)
    }
}

/// (P_n(x), P_n'(x)) by the three-term recurrence.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut previous, mut p) = (1.0, x);
    for k in 1..n {
        let next = ((2 * k + 1) as f64 * x * p - k as f64 * previous) / (k + 1) as f64;
        previous = p;
        p = next;
    }
    (p, n as f64 * (x * p - previous) / (x * x - 1.0))
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct GaussLegendre {
    /// Stage evaluations of the forces so far (for benchmarks and tests).
    pub evaluations: u64,
    /// Steps taken so far.
    pub steps: u64,
    /// The iteration's tolerance instead of TOLERANCE (tests solve to rounding).
    tolerance: Option<f64>,
    /// What the last step leaves for the next one's predictor. Part of the state, so
    /// that a restored FMU state continues exactly as the original did.
    history: Option<History>,
    /// The step the per-mode blocks are built for, which serves every step of its size
    /// (`plant::same_step`). Part of the state for the same reason.
    blocks_step: Option<f64>,
    #[serde(skip)]
    scratch: Scratch,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
struct History {
    /// q̈ at the step's end and its rate of change, from the collocation polynomial's
    /// last two nodes.
    end: Vec<f64>,
    rate: Vec<f64>,
    /// The forces without the joint torques at the latest stages, oldest first, with
    /// their times relative to the last step's end (s).
    recent: Vec<(f64, Forces)>,
    /// The iteration's contraction rate as last measured, with the step and the number
    /// of stages it was measured at, and the steps since.
    contraction: Option<(f64, f64, usize)>,
    unmeasured: u32,
}

#[derive(Clone, Debug, Default)]
struct Scratch {
    /// The step, the stages and the arm that `modes` and the sums were computed for.
    key: Option<(f64, usize, Params)>,
    tableau: Tableau,
    modes: Vec<ModeStep>,
    /// −ρ² Σ_j P_j a_j², −ρ² Σ_j P_j a_j b_j, −ρ² Σ_j P_j b_j²: the modes' share of the
    /// elevation system.
    paa: Square,
    pab: Square,
    pbb: Square,
    /// Per coordinate, its accelerations at the stages, of the current iterate and of
    /// the next.
    x: Vec<Stages>,
    next: Vec<Stages>,
    /// Per stage, the positions and velocities of every coordinate (contiguous, as the
    /// forces read them), and the accelerations at the step's start.
    q: [Vec<f64>; MAX_STAGES],
    v: [Vec<f64>; MAX_STAGES],
    start: Vec<f64>,
    /// Per mode, P_j r_j by stage.
    y: Vec<Stages>,
}

/// One value per stage (the first `stages` used).
type Stages = [f64; MAX_STAGES];

/// One mode's constants for a step: a_j, b_j, K_j, D_j and
/// P_j = (ρ l2 I + h² K_j Ā + h D_j A)⁻¹ over the stages.
#[derive(Clone, Debug, Default)]
struct ModeStep {
    a: f64,
    b: f64,
    k: f64,
    d: f64,
    p: Square,
}

/// Why a step's iteration stopped without converging.
struct NotConverged;

impl GaussLegendre {
    /// An integrator whose iteration stops at `tolerance` instead of the default.
    pub fn with_tolerance(tolerance: f64) -> GaussLegendre {
        GaussLegendre { tolerance: Some(tolerance), ..GaussLegendre::default() }
    }

    /// Consistency of a deserialized integrator with `dof` coordinates.
    pub fn is_consistent(&self, dof: usize) -> bool {
        self.blocks_step.is_none_or(|step| step.is_finite() && step > 0.0)
            && self.history.as_ref().is_none_or(|h| {
                h.end.len() == dof
                    && h.rate.len() == dof
                    && h.recent.len() <= PREDICTOR_NODES
                    && h.contraction.is_none_or(|(_, _, stages)| (1..=MAX_STAGES).contains(&stages))
            })
    }

    /// Forgets the predictor: the next step starts from the accelerations at its start
    /// (after the state was set from outside).
    pub fn restart(&mut self) {
        self.history = None;
    }

    /// Integrates the arm over `span` in `steps` equal steps of `stages` stages, with
    /// the joint torques held. On failure `q` and `qd` hold a partial result.
    #[allow(clippy::too_many_arguments)]
    pub fn integrate(
        &mut self,
        arm: &Arm,
        torque: [f64; 3],
        q: &mut [f64],
        qd: &mut [f64],
        span: f64,
        steps: u64,
        stages: usize,
    ) -> Result<(), OdeError> {
        assert!((1..=MAX_STAGES).contains(&stages), "1 to {MAX_STAGES} stages");
        let h = span / steps as f64;
        for step in 0..steps {
            self.step_or_halve(arm, torque, q, qd, h, stages, 0)?;
            finite(q, qd, (step + 1) as f64 * h)?;
        }
        Ok(())
    }

    /// One step of `h`, or two of h/2 where its iteration does not converge (a step
    /// far beyond the arm's slow time scales).
    #[allow(clippy::too_many_arguments)]
    fn step_or_halve(
        &mut self,
        arm: &Arm,
        torque: [f64; 3],
        q: &mut [f64],
        qd: &mut [f64],
        h: f64,
        stages: usize,
        halvings: u32,
    ) -> Result<(), OdeError> {
        match self.step(arm, torque, q, qd, h, stages) {
            Ok(()) => Ok(()),
            Err(NotConverged) if halvings < MAX_HALVINGS => {
                self.step_or_halve(arm, torque, q, qd, 0.5 * h, stages, halvings + 1)?;
                self.step_or_halve(arm, torque, q, qd, 0.5 * h, stages, halvings + 1)
            }
            Err(NotConverged) => Err(OdeError::NotConverged { step: h }),
        }
    }

    fn step(
        &mut self,
        arm: &Arm,
        torque: [f64; 3],
        q: &mut [f64],
        qd: &mut [f64],
        h: f64,
        stages: usize,
    ) -> Result<(), NotConverged> {
        // One copy of the step per number of stages, so that every loop over the stages
        // has a known length (unrolled, without bounds checks).
        match stages {
            1 => self.step_of::<1>(arm, torque, q, qd, h),
            2 => self.step_of::<2>(arm, torque, q, qd, h),
            3 => self.step_of::<3>(arm, torque, q, qd, h),
            _ => self.step_of::<MAX_STAGES>(arm, torque, q, qd, h),
        }
    }

    fn step_of<const S: usize>(
        &mut self,
        arm: &Arm,
        torque: [f64; 3],
        q: &mut [f64],
        qd: &mut [f64],
        h: f64,
    ) -> Result<(), NotConverged> {
        let n = q.len();
        self.prepare(arm, h, n, S);
        let s = &mut self.scratch;
        let c: [f64; S] = std::array::from_fn(|i| s.tableau.c[i]);
        // The predictor: the latest stage forces, extrapolated to this step's stages
        // with this step's torques, give a first iterate without evaluating any; it
        // carries the stiff modal response and a change of the torques exactly, which
        // extrapolating accelerations cannot (mode 4 turns by 2.25 rad per 1 ms step).
        let mut predicted = None;
        match &self.history {
            Some(history) => {
                for ((x, end), rate) in s.x.iter_mut().zip(&history.end).zip(&history.rate) {
                    for i in 0..S {
                        x[i] = end + rate * c[i] * h;
                    }
                }
                predicted = Some(std::array::from_fn::<Forces, S, _>(|i| {
                    let mut f = extrapolate(&history.recent, c[i] * h);
                    for (joint, torque) in f.joint.iter_mut().zip(torque) {
                        *joint += torque;
                    }
                    f
                }));
            }
            None => {
                arm.accelerations(&Coordinates { q: &*q, qd: &*qd }, torque, &mut s.start);
                self.evaluations += 1;
                for (x, start) in s.x.iter_mut().zip(&s.start) {
                    *x = [*start; MAX_STAGES];
                }
            }
        }
        // A rate measured lately, at a step no shorter (the rate grows with h) and as
        // many stages, lets the first iterate be judged on its own.
        let known_contraction = self.history.as_ref().and_then(|history| match history.contraction {
            Some((rate, at, measured_stages))
                if history.unmeasured < MEASURE_EVERY && h <= at && measured_stages == S =>
            {
                Some(rate)
            }
            _ => None,
        });
        let mut measured = None;
        let tolerance = self.tolerance.unwrap_or(TOLERANCE);
        let mut previous_change: Option<f64> = None;
        let mut converged = false;
        let mut forces = None;
        let mut step_scales = None;
        for _ in 0..MAX_ITERATIONS {
            let from_predictor = predicted.is_some();
            // The predictor's solve needs only the stage deflections (the forces are given).
            s.stages::<S>(q, qd, h, if from_predictor { 3 } else { 0 }, !from_predictor);
            let stage_forces = predicted.take().unwrap_or_else(|| {
                self.evaluations += S as u64;
                std::array::from_fn(|i| arm.forces(&Coordinates { q: &s.q[i], qd: &s.v[i] }, torque))
            });
            s.solve::<S>(arm.params.rho, &stage_forces, q, qd, h);
            let inverse_scales = *step_scales.get_or_insert_with(|| s.scales::<S>(qd, h).map(|s| 1.0 / s));
            std::mem::swap(&mut s.x, &mut s.next);
            if from_predictor {
                continue;
            }
            let change = s.change::<S>(inverse_scales);
            forces = Some(stage_forces);
            // Linear convergence at rate θ leaves an error of θ/(1 − θ) times the change.
            let estimate = match (previous_change, known_contraction) {
                (None, Some(rate)) if rate < 1.0 => rate / (1.0 - rate) * change,
                (None, _) => change,
                (Some(previous), _) if change < previous => {
                    // A ratio of changes near rounding is no measure of the rate.
                    if previous > MEASURABLE {
                        measured = Some(change / previous);
                    }
                    change / (previous - change) * change
                }
                (Some(_), _) => {
                    // No longer contracting: converged if the change is rounding, and
                    // then the iterate before it is as good; otherwise diverging (or
                    // NaN), and the step is halved.
                    converged = change <= ROUNDING;
                    std::mem::swap(&mut s.x, &mut s.next);
                    break;
                }
            };
            if estimate <= tolerance {
                converged = true;
                break;
            }
            previous_change = Some(change);
        }
        let (true, Some(mut forces)) = (converged, forces) else {
            self.history = None;
            return Err(NotConverged);
        };
        let t = &s.tableau;
        let (b, b_bar): ([f64; S], [f64; S]) = (std::array::from_fn(|i| t.b[i]), std::array::from_fn(|i| t.b_bar[i]));
        for ((q, qd), x) in q.iter_mut().zip(qd.iter_mut()).zip(&s.x) {
            let (mut position, mut velocity) = (0.0, 0.0);
            for i in 0..S {
                position += b_bar[i] * x[i];
                velocity += b[i] * x[i];
            }
            *q += h * (*qd + h * position);
            *qd += h * velocity;
        }
        for f in &mut forces {
            for (joint, torque) in f.joint.iter_mut().zip(torque) {
                *joint -= torque;
            }
        }
        let history = self.history.get_or_insert_with(|| History {
            end: vec![0.0; n],
            rate: vec![0.0; n],
            recent: Vec::with_capacity(PREDICTOR_NODES + MAX_STAGES),
            contraction: None,
            unmeasured: 0,
        });
        // The forces were evaluated at the stages of the step now taken, which ends h later.
        for (time, _) in &mut history.recent {
            *time -= h;
        }
        history.recent.extend((0..S).map(|i| ((c[i] - 1.0) * h, forces[i])));
        let surplus = history.recent.len().saturating_sub(PREDICTOR_NODES);
        history.recent.drain(..surplus);
        match measured {
            Some(rate) => (history.contraction, history.unmeasured) = (Some((rate, h, S)), 0),
            None => history.unmeasured += 1,
        }
        // The collocation polynomial's q̈ through its last two nodes, extended to the
        // step's end, predicts the next step's stages.
        let (last, before) = (S - 1, S.saturating_sub(2));
        let inv_spacing = if S > 1 { 1.0 / (c[last] - c[before]) } else { 0.0 };
        let inv_h = 1.0 / h;
        for ((end, rate), x) in history.end.iter_mut().zip(history.rate.iter_mut()).zip(&s.x) {
            let slope = (x[last] - x[before]) * inv_spacing;
            *end = x[last] + (1.0 - c[last]) * slope;
            *rate = slope * inv_h;
        }
        self.steps += 1;
        Ok(())
    }

    /// The per-mode stage blocks for step `h`, when h, the stages or the arm changed.
    fn prepare(&mut self, arm: &Arm, h: f64, n: usize, stages: usize) {
        // Steps of one size differ in their last bits; the blocks of either solve the
        // other's stage equations to well within the iteration's tolerance.
        let h = match self.blocks_step {
            Some(step) if same_step(step, h) => step,
            _ => h,
        };
        self.blocks_step = Some(h);
        let s = &mut self.scratch;
        if s.key.as_ref().is_some_and(|(step, count, params)| *step == h && *count == stages && *params == arm.params)
            && s.x.len() == n
        {
            return;
        }
        s.key = Some((h, stages, arm.params.clone()));
        if s.tableau.stages != stages {
            s.tableau = Tableau::gauss(stages);
        }
        for v in s.q.iter_mut().chain(&mut s.v) {
            v.resize(n, 0.0);
        }
        s.start.resize(n, 0.0);
        for v in [&mut s.x, &mut s.next] {
            v.resize(n, [0.0; MAX_STAGES]);
        }
        s.y.resize(arm.n(), [0.0; MAX_STAGES]);
        let modal_mass = arm.params.rho * arm.params.l2;
        let (a, b) = arm.modal_integrals();
        let t = &s.tableau;
        (s.paa, s.pab, s.pbb) = Default::default();
        s.modes = (0..arm.n())
            .map(|j| {
                let (k, d) = (arm.stiffness()[j], arm.damping(j));
                let mut m = Square::default();
                for r in 0..stages {
                    for c in 0..stages {
                        let identity = if r == c { modal_mass } else { 0.0 };
                        m[r][c] = identity + h * h * k * t.a_bar[r][c] + h * d * t.a[r][c];
                    }
                }
                let p = invert(m, stages);
                let minus_rho2 = -arm.params.rho * arm.params.rho;
                for r in 0..stages {
                    for c in 0..stages {
                        s.paa[r][c] += minus_rho2 * p[r][c] * a[j] * a[j];
                        s.pab[r][c] += minus_rho2 * p[r][c] * a[j] * b[j];
                        s.pbb[r][c] += minus_rho2 * p[r][c] * b[j] * b[j];
                    }
                }
                ModeStep { a: a[j], b: b[j], k, d, p }
            })
            .collect();
    }
}

impl Scratch {
    /// Stage positions of the current iterate from coordinate `from` on, and their
    /// velocities if `rates`.
    fn stages<const S: usize>(&mut self, q: &[f64], qd: &[f64], h: f64, from: usize, rates: bool) {
        let t = &self.tableau;
        let x = &self.x[from..];
        let (q, qd) = (&q[from..], &qd[from..]);
        for i in 0..S {
            let position: [f64; S] = std::array::from_fn(|m| h * h * t.a_bar[i][m]);
            let offset = h * t.c[i];
            for ((sq, x), (q, qd)) in self.q[i][from..].iter_mut().zip(x).zip(q.iter().zip(qd)) {
                let mut sum = 0.0;
                for m in 0..S {
                    sum += position[m] * x[m];
                }
                *sq = q + (offset * qd + sum);
            }
            if rates {
                let velocity: [f64; S] = std::array::from_fn(|m| h * t.a[i][m]);
                for ((sv, x), qd) in self.v[i][from..].iter_mut().zip(x).zip(qd) {
                    let mut sum = 0.0;
                    for m in 0..S {
                        sum += velocity[m] * x[m];
                    }
                    *sv = qd + sum;
                }
            }
        }
    }

    /// The next iterate of the stage accelerations, `next`, from the forces at the
    /// current one: the stage equations M(Q_i) X_i = F_i − K(q + c_i h q̇ + h² Σ ā_ik X_k)
    /// − D(q̇ + h Σ a_ik X_k) with M and F frozen at the current iterate.
    fn solve<const S: usize>(&mut self, rho: f64, forces: &[Forces; S], q: &[f64], qd: &[f64], h: f64) {
        let offsets: [f64; S] = std::array::from_fn(|i| self.tableau.c[i] * h);
        // y_j = P_j r_j, r_ij the modal stage forces without the implicit terms.
        let mut sum_ay = [0.0; S];
        let mut sum_by = [0.0; S];
        let stage_q: [&[f64]; S] = std::array::from_fn(|i| &self.q[i][3..]);
        let modal = q[3..].iter().zip(&qd[3..]).enumerate();
        for ((m, y), (j, (&eta, &eta_dot))) in self.modes.iter().zip(&mut self.y).zip(modal) {
            let held = -m.k * eta - m.d * eta_dot;
            let r: [f64; S] = std::array::from_fn(|i| {
                let f = &forces[i];
                f.alpha_a * m.a + f.alpha_b * m.b + f.beta * stage_q[i][j] + held - m.k * offsets[i] * eta_dot
            });
            for i in 0..S {
                let mut value = 0.0;
                for k in 0..S {
                    value += m.p[i][k] * r[k];
                }
                y[i] = value;
                sum_ay[i] += m.a * value;
                sum_by[i] += m.b * value;
            }
        }
        // The 2s×2s Schur complement in z = (θ̈1, θ̈2 at each stage): row 2i + r is
        // stage i's equation of θ_(r+1), column 2k + c stage k's acceleration of θ_(c+1).
        let mut s = [[0.0; MAX_ELEVATION]; MAX_ELEVATION];
        let mut rhs = [0.0; MAX_ELEVATION];
        for i in 0..S {
            let li = forces[i].lc;
            for k in 0..S {
                let lk = forces[k].lc;
                let (paa, pab, pbb) = (self.paa[i][k], self.pab[i][k], self.pbb[i][k]);
                let (upper, lower) = (li * pab + pbb, lk * pab + pbb);
                s[2 * i][2 * k] = li * (lk * paa + pab) + lower;
                s[2 * i][2 * k + 1] = upper;
                s[2 * i + 1][2 * k] = lower;
                s[2 * i + 1][2 * k + 1] = pbb;
            }
            let f = &forces[i];
            s[2 * i][2 * i] += f.m11;
            s[2 * i][2 * i + 1] += f.m12;
            s[2 * i + 1][2 * i] += f.m12;
            s[2 * i + 1][2 * i + 1] += f.m22;
            rhs[2 * i] = f.joint[0] - rho * (f.lc * sum_ay[i] + sum_by[i]);
            rhs[2 * i + 1] = f.joint[1] - rho * sum_by[i];
        }
        let z = solve_dense::<S>(&mut s, rhs);
        // η̈_ij = y_ij − Σ_k P_j[i][k] (a_j γ_k + b_j δ_k), with the coupling of mode j to
        // stage k's elevation accelerations.
        let gamma: [f64; S] = std::array::from_fn(|k| rho * forces[k].lc * z[2 * k]);
        let delta: [f64; S] = std::array::from_fn(|k| rho * (z[2 * k] + z[2 * k + 1]));
        for i in 0..S {
            self.next[0][i] = z[2 * i];
            self.next[1][i] = z[2 * i + 1];
            self.next[2][i] = forces[i].joint[2] / forces[i].iz;
        }
        for ((m, y), next) in self.modes.iter().zip(&self.y).zip(&mut self.next[3..]) {
            let g: [f64; S] = std::array::from_fn(|k| m.a * gamma[k] + m.b * delta[k]);
            for i in 0..S {
                let mut coupled = 0.0;
                for k in 0..S {
                    coupled += m.p[i][k] * g[k];
                }
                next[i] = y[i] - coupled;
            }
        }
    }

    /// The scale of the step's stage accelerations per block (joints, modes): the
    /// velocity change the step could make there, |q̇|/h + |q̈|, from the first solved
    /// iterate (the predictor's accelerations are zero at rest, and carry no new input).
    fn scales<const S: usize>(&self, qd: &[f64], h: f64) -> [f64; 2] {
        let inv_h = 1.0 / h;
        let block = |range: std::ops::Range<usize>| {
            let accelerations = self.next[range.clone()].iter().map(|x| largest_magnitude(&x[..S])).fold(0.0, f64::max);
            largest_magnitude(&qd[range]) * inv_h + accelerations
        };
        [block(0..3), block(3..qd.len())]
    }

    /// The largest change from the current iterate (`next`, after the swap) to the next
    /// (`x`), relative to the scales whose inverses are given; NaN if any is.
    fn change<const S: usize>(&self, inverse_scales: [f64; 2]) -> f64 {
        let largest = |x: &[Stages], previous: &[Stages]| {
            let mut change = 0.0f64;
            for (x, previous) in x.iter().zip(previous) {
                for i in 0..S {
                    let d = (x[i] - previous[i]).abs();
                    if !(d <= change) {
                        change = d;
                    }
                }
            }
            change
        };
        let ((joints, modes), (previous_joints, previous_modes)) = (self.x.split_at(3), self.next.split_at(3));
        let change = [largest(joints, previous_joints), largest(modes, previous_modes)];
        let relative = |c: f64, inverse: f64| if c == 0.0 { 0.0 } else { c * inverse };
        let (joints, modes) = (relative(change[0], inverse_scales[0]), relative(change[1], inverse_scales[1]));
        if joints.is_nan() || modes.is_nan() {
            f64::NAN
        } else {
            joints.max(modes)
        }
    }
}

/// max |v_k| (NaNs ignored: `change` reports them).
fn largest_magnitude(v: &[f64]) -> f64 {
    let mut largest = 0.0;
    for x in v {
        let magnitude = x.abs();
        if magnitude > largest {
            largest = magnitude;
        }
    }
    largest
}

/// The forces at time `t` from the polynomial through `nodes` (time, forces), field by
/// field, in the Lagrange form.
fn extrapolate(nodes: &[(f64, Forces)], t: f64) -> Forces {
    let mut f = Forces::default();
    for (a, (at, node)) in nodes.iter().enumerate() {
        let (mut numerator, mut denominator) = (1.0, 1.0);
        for (b, (other, _)) in nodes.iter().enumerate() {
            if b != a {
                numerator *= t - other;
                denominator *= at - other;
            }
        }
        f.add_scaled(numerator / denominator, node);
    }
    f
}

/// The inverse of the leading `size`×`size` block of `m`, by Gauss–Jordan elimination
/// with partial pivoting.
fn invert(mut m: Square, size: usize) -> Square {
    let mut inverse = Square::default();
    for (i, row) in inverse.iter_mut().enumerate().take(size) {
        row[i] = 1.0;
    }
    for col in 0..size {
        let pivot = (col..size).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs())).unwrap_or(col);
        m.swap(col, pivot);
        inverse.swap(col, pivot);
        let inv_pivot = 1.0 / m[col][col];
        for k in 0..size {
            m[col][k] *= inv_pivot;
            inverse[col][k] *= inv_pivot;
        }
        for row in (0..size).filter(|&r| r != col) {
            let factor = m[row][col];
            for k in 0..size {
                m[row][k] -= factor * m[col][k];
                inverse[row][k] -= factor * inverse[col][k];
            }
        }
    }
    inverse
}

/// Solves the leading 2S×2S system s z = r by Gaussian elimination. No pivoting: s
/// is the stages' mass matrices less a part of the beam's, which stay positive
/// definite, and its diagonal dominates.
fn solve_dense<const S: usize>(
    s: &mut [[f64; MAX_ELEVATION]; MAX_ELEVATION],
    mut r: [f64; MAX_ELEVATION],
) -> [f64; MAX_ELEVATION] {
    let size = 2 * S;
    for col in 0..size {
        let inv_pivot = 1.0 / s[col][col];
        let pivot_row = s[col];
        for row in col + 1..size {
            let factor = s[row][col] * inv_pivot;
            // Whole rows (the columns left of the pivot are zero in both): a loop of
            // fixed length, which the compiler unrolls and vectorizes.
            for (entry, pivot) in s[row].iter_mut().zip(&pivot_row) {
                *entry -= factor * pivot;
            }
            r[row] -= factor * r[col];
        }
    }
    for col in (0..size).rev() {
        let mut sum = r[col];
        for k in col + 1..size {
            sum -= s[col][k] * r[k];
        }
        r[col] = sum / s[col][col];
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableaus_are_those_of_gauss_collocation() {
        for stages in 1..=MAX_STAGES {
            let t = Tableau::gauss(stages);
            let (s, c) = (stages, t.c);
            // Collocation: Σ_j a_ij c_j^(k−1) = c_i^k / k and Σ_j b_j c_j^(k−1) = 1/k for
            // k = 1..s; the quadrature is exact to degree 2s − 1.
            for i in 0..s {
                for k in 1..=s {
                    let lhs: f64 = (0..s).map(|j| t.a[i][j] * c[j].powi(k as i32 - 1)).sum();
                    assert!((lhs - c[i].powi(k as i32) / k as f64).abs() < 1e-14, "s {s}: A row {i}, k {k}");
                }
                assert!((t.b_bar[i] - t.b[i] * (1.0 - c[i])).abs() < 1e-14);
            }
            for k in 1..=2 * s {
                let quadrature: f64 = (0..s).map(|j| t.b[j] * c[j].powi(k as i32 - 1)).sum();
                assert!((quadrature - 1.0 / k as f64).abs() < 1e-14, "s {s}: quadrature of degree {}", k - 1);
            }
            // The phase error of the (s, s) Padé approximant on the imaginary axis leads
            // with s!² / ((2s)! (2s+1)!) z^(2s+1): 1/720, 1/100800, 1/25401600.
            let factorial = |n: usize| (1..=n).map(|k| k as f64).product::<f64>();
            let z: f64 = 0.5;
            let leading = factorial(s).powi(2) / (factorial(2 * s) * factorial(2 * s + 1)) * z.powi(2 * s as i32 + 1);
            let error = z - t.phase(z);
            assert!((error / leading - 1.0).abs() < 0.05, "s {s}: phase error {error:e}, leading term {leading:e}");
        }
        let r = 3f64.sqrt() / 6.0;
        let two = Tableau::gauss(2);
        assert!((two.c[0] - (0.5 - r)).abs() < 1e-16 && (two.a[0][1] - (0.25 - r)).abs() < 1e-16);
    }

    #[test]
    fn dense_solves_solve() {
        let s = [[4.0, 0.5, 0.2, -0.4], [0.3, 3.5, 0.1, 0.3], [0.5, 0.1, 3.0, 1.0], [-0.2, 0.4, 0.5, 2.0]];
        let z = [1.0, -2.0, 0.5, 3.0];
        let mut m = [[0.0; MAX_ELEVATION]; MAX_ELEVATION];
        let mut r = [0.0; MAX_ELEVATION];
        let mut square = Square::default();
        for i in 0..4 {
            for k in 0..4 {
                m[i][k] = s[i][k];
                square[i][k] = s[i][k];
                r[i] += s[i][k] * z[k];
            }
        }
        let solved = solve_dense::<2>(&mut m, r);
        let inverse = invert(square, 4);
        for i in 0..4 {
            assert!((solved[i] - z[i]).abs() < 1e-14, "{solved:?}");
            let back: f64 = (0..4).map(|k| inverse[i][k] * r[k]).sum();
            assert!((back - z[i]).abs() < 1e-14);
        }
    }
}
