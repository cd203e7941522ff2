//! The AILC law of the paper, eqs. (10)–(18), for one joint i in trial k, with the
//! optional robustifications and the PD-type learning term (all off by default, so
//! the paper's law is exact).

use serde::{Deserialize, Serialize};

/// Gains of one joint (Table 2 of the paper).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointGains {
    /// k_ip, N m/rad.
    pub kp: f64,
    /// k_id, N m s/rad.
    pub kd: f64,
    /// γ_i.
    pub gamma: f64,
    /// τ̄_i, N m.
    pub tau_bar: f64,
    /// γ_p,i, N m/rad: the PD-type learning gain (0: the paper's D-type law).
    #[serde(default)]
    pub gamma_p: f64,
}

/// Robustifications an ILC engineer reaches for; `Default` is the paper's law.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Robustness {
    /// Forgetting factor λ ∈ [0, 1]: the previous trial's learned terms enter as
    /// (1 − λ)·τ̄ tanh(τ_{k−1}/τ̄) and (1 − λ)·δ̂_{k−1} in eqs. (16)–(18) and (13)–(15).
    pub forgetting: f64,
    /// Projection of δ̂ onto [0, bound] after eq. (13)–(15); None: no projection.
    pub delta_hat_bound: Option<f64>,
    /// Cutoff of the zero-phase Q-filter applied to the stored profiles at the end
    /// of a trial, Hz; None: no filter.
    pub q_filter_cutoff: Option<f64>,
}

/// What the law computes for one joint at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointCommand {
    /// τ_{0i,k}, the command, N m (eqs. 10–12).
    pub tau0: f64,
    /// τ_{i,k}, the learned feedforward, N m (eqs. 16–18).
    pub tau_ilc: f64,
    /// δ̂_{ik}, the disturbance-bound estimate, N m (eqs. 13–15).
    pub delta_hat: f64,
    /// e_ik = θ_ik − θ_id (θ_ref,i with reference shaping), rad.
    pub e: f64,
    /// The reference tracked: θ_id, or θ_ref,i(t) with reference shaping, rad.
    pub theta_ref: f64,
}

/// The AILC law for one joint, given the error, its rate, and the previous trial's
/// τ_{i,k−1}(t) and δ̂_{i,k−1}(t) at the same trial time. γ_p,i > 0 makes the learning
/// PD-type: eqs. (16)–(18) gain − γ_p,i e, which the D-type law lacks (with a constant
/// target it learns toward ė = 0, not e = 0).
pub fn ailc(g: &JointGains, r: &Robustness, e: f64, e_dot: f64, tau_prev: f64, delta_prev: f64) -> JointCommand {
    let keep = 1.0 - r.forgetting;
    let tanh_e_dot = e_dot.tanh();
    // (13)–(15): δ̂_ik = δ̂_i,k−1 + γ_i ė tanh(ė); ė tanh(ė) ≥ 0, so δ̂ never decreases
    // along the trials (without forgetting).
    let mut delta_hat = keep * delta_prev + g.gamma * e_dot * tanh_e_dot;
    if let Some(bound) = r.delta_hat_bound {
        delta_hat = delta_hat.clamp(0.0, bound);
    }
    // (16)–(18): τ_i,k = τ̄_i tanh(τ_i,k−1/τ̄_i) − k_id ė (− γ_p,i e, PD-type).
    let tau_ilc = keep * g.tau_bar * (tau_prev / g.tau_bar).tanh() - g.kd * e_dot - g.gamma_p * e;
    // (10)–(12): τ_0i,k = τ_i,k − k_ip e − δ̂_ik tanh(ė).
    let tau0 = tau_ilc - g.kp * e - delta_hat * tanh_e_dot;
    JointCommand { tau0, tau_ilc, delta_hat, e, theta_ref: 0.0 }
}

/// The paper's baseline "without AILC" (Figures 2–4 and 8): τ_0i = −k_ip e − k_id ė.
pub fn pd(g: &JointGains, e: f64, e_dot: f64) -> JointCommand {
    JointCommand { tau0: -g.kp * e - g.kd * e_dot, tau_ilc: 0.0, delta_hat: 0.0, e, theta_ref: 0.0 }
}

/// Zero-phase low-pass: a first-order filter run forward, then backward, over a
/// profile sampled at `times` (any spacing), cutoff `fc` Hz. The two passes cancel
/// each other's phase lag; the magnitude response is that of the first-order filter
/// squared.
pub fn zero_phase_lowpass(times: &[f64], values: &mut [f64], fc: f64) {
    let tau = 1.0 / (2.0 * std::f64::consts::PI * fc);
    let alpha = |i: usize, j: usize| {
        let dt = (times[i] - times[j]).abs();
        dt / (dt + tau)
    };
    for i in 1..values.len() {
        values[i] = values[i - 1] + alpha(i, i - 1) * (values[i] - values[i - 1]);
    }
    for i in (0..values.len().saturating_sub(1)).rev() {
        values[i] = values[i + 1] + alpha(i, i + 1) * (values[i] - values[i + 1]);
    }
}
