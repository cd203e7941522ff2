//! Dormand–Prince 5(4): an explicit Runge–Kutta pair with embedded error estimate and
//! adaptive steps (Hairer, Nørsett & Wanner, *Solving ODEs I*, II.5). The step size is
//! chosen from the local error against `atol + rtol·|y|`; the last accepted step size
//! carries over to the next call so that a sequence of communication steps does not
//! restart from small steps.

use serde::{Deserialize, Serialize};

// The system is autonomous over a step (inputs are held), so the nodes c_i are not needed.
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// 5th-order weights minus the embedded 4th-order weights.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];

#[derive(Debug, Clone, PartialEq)]
pub enum OdeError {
    StepSizeUnderflow { t: f64, h: f64 },
    NotFinite { t: f64 },
    TooManySteps { t: f64, steps: usize },
}

impl std::fmt::Display for OdeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OdeError::StepSizeUnderflow { t, h } => {
                write!(f, "integrator step size fell to {h:e} s at t = {t}: the motion is too violent to resolve")
            }
            OdeError::NotFinite { t } => write!(f, "the state became non-finite at t = {t}"),
            OdeError::TooManySteps { t, steps } => {
                write!(f, "integrator gave up after {steps} steps at t = {t} within one communication step")
            }
        }
    }
}

/// Statistics a benchmark or a test may read.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Stats {
    pub accepted: u64,
    pub rejected: u64,
    pub evaluations: u64,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Dopri5 {
    pub rtol: f64,
    pub atol: f64,
    /// The step size to try next, s (None before the first step).
    h_next: Option<f64>,
    pub stats: Stats,
    #[serde(skip)]
    scratch: Scratch,
}

#[derive(Clone, Debug, Default)]
struct Scratch {
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    y_new: Vec<f64>,
}

const MAX_STEPS_PER_CALL: usize = 1_000_000;

impl Dopri5 {
    pub fn new(rtol: f64, atol: f64) -> Dopri5 {
        Dopri5 { rtol, atol, h_next: None, stats: Stats::default(), scratch: Scratch::default() }
    }

    /// Integrates y' = f(y, y') from t0 to t1 in place.
    pub fn integrate(
        &mut self,
        mut f: impl FnMut(&[f64], &mut [f64]),
        y: &mut [f64],
        t0: f64,
        t1: f64,
    ) -> Result<(), OdeError> {
        let n = y.len();
        let s = &mut self.scratch;
        if s.stage.len() != n {
            s.k.iter_mut().for_each(|k| k.resize(n, 0.0));
            s.stage.resize(n, 0.0);
            s.y_new.resize(n, 0.0);
        }
        let span = t1 - t0;
        let mut t = t0;
        let mut h = self.h_next.unwrap_or(span).min(span);
        let mut steps = 0;
        while t < t1 {
            steps += 1;
            if steps > MAX_STEPS_PER_CALL {
                return Err(OdeError::TooManySteps { t, steps });
            }
            let remaining = t1 - t;
            // Land exactly on t1; stretch by up to 1 % rather than leave a sliver.
            let last = h >= remaining * 0.99;
            let h_step = if last { remaining } else { h };
            if h_step <= 1e-14 * t.abs().max(1.0) {
                return Err(OdeError::StepSizeUnderflow { t, h: h_step });
            }
            f(y, &mut s.k[0]);
            for stage in 1..7 {
                let (done, rest) = s.k.split_at_mut(stage);
                let a = &A[stage][..stage];
                for i in 0..n {
                    let sum: f64 = a.iter().zip(done.iter()).map(|(a, k)| a * k[i]).sum();
                    s.stage[i] = y[i] + h_step * sum;
                }
                f(&s.stage, &mut rest[0]);
            }
            // The last stage point is the 5th-order solution (FSAL).
            s.y_new.copy_from_slice(&s.stage);
            self.stats.evaluations += 7;
            let mut err2 = 0.0;
            for i in 0..n {
                let mut e = 0.0;
                for (j, ej) in E.iter().enumerate() {
                    e += ej * s.k[j][i];
                }
                let scale = self.atol + self.rtol * y[i].abs().max(s.y_new[i].abs());
                let r = h_step * e / scale;
                err2 += r * r;
            }
            let err = (err2 / n as f64).sqrt();
            if !err.is_finite() {
                if h_step < 1e-12 {
                    return Err(OdeError::NotFinite { t });
                }
                self.stats.rejected += 1;
                h = h_step * 0.1;
                continue;
            }
            let factor = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
            if err <= 1.0 {
                y.copy_from_slice(&s.y_new);
                t = if last { t1 } else { t + h_step };
                self.stats.accepted += 1;
                // A truncated last step says little about the step the motion allows.
                h = if last && factor >= 1.0 { h.max(h_step) } else { h_step * factor };
            } else {
                self.stats.rejected += 1;
                h = h_step * factor.min(1.0);
            }
        }
        self.h_next = Some(h);
        Ok(())
    }
}
