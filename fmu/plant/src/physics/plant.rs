//! The manipulator in time: state, integrator, and the actuator saturation of eq. (2).

use super::arm::{Arm, Coordinates, Params};
use super::ode::{Dopri5, OdeError};
use serde::{Deserialize, Serialize};

/// τ̄0 · sat(τ/τ̄0, 1), paper eq. (2), N m.
pub fn saturate(tau: f64, bound: f64) -> f64 {
    tau.clamp(-bound, bound)
}

/// Absolute tolerance of the integrator relative to its relative tolerance: states
/// are angles (rad), rates (rad/s) and modal deflections (m, ~1e-3), so an absolute
/// floor of rtol·1e-3 keeps deflections resolved to a part in 1e3 of the tolerance.
const ATOL_PER_RTOL: f64 = 1e-3;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Simulation {
    pub arm: Arm,
    /// (q, q̇) with q = (θ1, θ2, θ3, η_1..η_n).
    y: Vec<f64>,
    solver: Dopri5,
    /// Where a step is computed before it is committed (reused, not serialized).
    #[serde(skip)]
    work: Vec<f64>,
}

impl Simulation {
    /// At rest with an undeflected beam at the given angles (model.md: every trial
    /// starts that way).
    pub fn new(params: Params, theta0: [f64; 3], tolerance: f64) -> Simulation {
        let arm = Arm::new(params);
        let mut y = vec![0.0; 2 * arm.dof()];
        y[..3].copy_from_slice(&theta0);
        Simulation { arm, y, solver: Dopri5::new(tolerance, tolerance * ATOL_PER_RTOL), work: Vec::new() }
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

    pub fn solver_stats(&self) -> super::ode::Stats {
        self.solver.stats
    }

    /// Advances by `h` with the generalized joint forces held. On failure the state
    /// is left as it was.
    pub fn advance(&mut self, generalized_force: [f64; 3], h: f64) -> Result<(), OdeError> {
        let dof = self.arm.dof();
        let arm = &self.arm;
        let y = &mut self.work;
        y.clear();
        y.extend_from_slice(&self.y);
        let rhs = |y: &[f64], dy: &mut [f64]| {
            let (q, qd) = y.split_at(dof);
            dy[..dof].copy_from_slice(qd);
            arm.accelerations(&Coordinates { q, qd }, generalized_force, &mut dy[dof..]);
        };
        self.solver.integrate(rhs, y, 0.0, h)?;
        if y.iter().any(|v| !v.is_finite()) {
            return Err(OdeError::NotFinite { t: h });
        }
        std::mem::swap(&mut self.y, &mut self.work);
        Ok(())
    }

    /// Consistency of a deserialized simulation.
    pub fn is_consistent(&self) -> bool {
        self.arm.is_consistent() && self.y.len() == 2 * self.arm.dof()
    }
}
