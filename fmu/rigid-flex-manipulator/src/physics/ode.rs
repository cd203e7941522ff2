//! The classical fourth-order Runge–Kutta method in equal sub-steps (Hairer, Nørsett &
//! Wanner, *Solving ODEs I*, II.1). Fixed steps suit this plant: it is driven through
//! zero-order-held inputs at a regular communication step, its stiffest vibration is
//! known in advance (so the stable step is too), and a step costs four evaluations
//! with no rejected attempts. Accuracy is set by the largest sub-step; the error of a
//! run falls as its fourth power.

use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq)]
pub enum OdeError {
    NotFinite { t: f64 },
    TooManySteps { span: f64, steps: f64 },
    NotConverged { step: f64 },
}

impl std::fmt::Display for OdeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OdeError::NotFinite { t } => write!(f, "the state became non-finite at t = {t} within the step"),
            OdeError::NotConverged { step } => {
                write!(f, "the implicit integrator's iteration did not converge even at a step of {step:e} s")
            }
            OdeError::TooManySteps { span, steps } => {
                write!(f, "a step of {span} s would need {steps:e} sub-steps; split it into shorter steps")
            }
        }
    }
}

/// Sub-steps of one call are capped so that a huge step fails at once instead of
/// running for hours.
const MAX_SUBSTEPS: f64 = 1e7;

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Rk4 {
    /// Evaluations of the accelerations so far (for benchmarks and tests).
    pub evaluations: u64,
    #[serde(skip)]
    scratch: Scratch,
}

#[derive(Clone, Debug, Default)]
struct Scratch {
    /// Accelerations at the four stages.
    a: [Vec<f64>; 4],
    /// Stage velocities 2..4 (the first is the step's own).
    v: [Vec<f64>; 3],
    q: Vec<f64>,
}

impl Rk4 {
    /// Integrates the second-order system q̈ = accel(q, q̇) over `span` in place, in
    /// `steps` equal sub-steps. This is RK4 on y = (q, q̇), with the
    /// position rows of each stage derivative being that stage's velocity, so they
    /// are read from the stage instead of copied. On failure `q` and `qd` hold a
    /// partial result; the caller keeps its own copy.
    pub fn integrate(
        &mut self,
        mut accel: impl FnMut(&[f64], &[f64], &mut [f64]),
        q: &mut [f64],
        qd: &mut [f64],
        span: f64,
        steps: u64,
    ) -> Result<(), OdeError> {
        let h = span / steps as f64;
        let n = q.len();
        let s = &mut self.scratch;
        if s.q.len() != n {
            s.a.iter_mut().chain(s.v.iter_mut()).for_each(|x| x.resize(n, 0.0));
            s.q.resize(n, 0.0);
        }
        // Slices of one length let the loops below run without bounds checks.
        let qd = &mut qd[..n];
        let [a1, a2, a3, a4] = s.a.each_mut().map(|a| &mut a[..n]);
        let [v2, v3, v4] = s.v.each_mut().map(|v| &mut v[..n]);
        let sq = &mut s.q[..n];
        for step in 0..steps {
            accel(q, qd, a1);
            stage(sq, v2, q, qd, 0.5 * h, qd, a1);
            accel(sq, v2, a2);
            stage(sq, v3, q, qd, 0.5 * h, v2, a2);
            accel(sq, v3, a3);
            stage(sq, v4, q, qd, h, v3, a3);
            accel(sq, v4, a4);
            let sixth = h / 6.0;
            for i in 0..n {
                q[i] += sixth * (qd[i] + 2.0 * (v2[i] + v3[i]) + v4[i]);
                qd[i] += sixth * (a1[i] + 2.0 * (a2[i] + a3[i]) + a4[i]);
            }
            finite(q, qd, (step + 1) as f64 * h)?;
        }
        self.evaluations += 4 * steps;
        Ok(())
    }
}

/// The number of equal steps no longer than `max_step` that make up `span`, and their
/// length.
pub(super) fn equal_steps(span: f64, max_step: f64) -> Result<(u64, f64), OdeError> {
    // The relative slack keeps a span of exactly k·max_step (up to rounding) at k.
    let steps = (span / max_step * (1.0 - 1e-12)).ceil().max(1.0);
    if steps > MAX_SUBSTEPS {
        return Err(OdeError::TooManySteps { span, steps });
    }
    Ok((steps as u64, span / steps))
}

/// An error unless the state after the step that ends at `t` (into the span) is finite.
pub(super) fn finite(q: &[f64], qd: &[f64], t: f64) -> Result<(), OdeError> {
    if q.iter().chain(qd).all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(OdeError::NotFinite { t })
    }
}

/// The stage point (q + c·v_prev, q̇ + c·a_prev) of the previous stage's derivative.
fn stage(sq: &mut [f64], sv: &mut [f64], q: &[f64], qd: &[f64], c: f64, v_prev: &[f64], a_prev: &[f64]) {
    for (sq, (q, v_prev)) in sq.iter_mut().zip(q.iter().zip(v_prev)) {
        *sq = q + c * v_prev;
    }
    for (sv, (qd, a_prev)) in sv.iter_mut().zip(qd.iter().zip(a_prev)) {
        *sv = qd + c * a_prev;
    }
}
