//! The control law against values computed by hand from eqs. (10)–(18).

use ailc_controller::law::{ailc, pd, zero_phase_lowpass, JointGains, Robustness};

const G: JointGains = JointGains { kp: 110.0, kd: 60.0, gamma: 10.0, tau_bar: 18.0, gamma_p: 0.0 };

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

#[test]
fn first_trial_with_zero_memory() {
    // e = −0.1, ė = 0.5: δ̂ = 10·0.5·tanh(0.5) = 2.310585786300049,
    // τ = 18 tanh(0) − 60·0.5 = −30, τ0 = −30 + 11 − 2.310585786300049·tanh(0.5).
    let c = ailc(&G, &Robustness::default(), -0.1, 0.5, 0.0, 0.0);
    let t = 0.5f64.tanh();
    assert!(close(c.delta_hat, 10.0 * 0.5 * t));
    assert!(close(c.delta_hat, 2.310585786300049));
    assert!(close(c.tau_ilc, -30.0));
    assert!(close(c.tau0, -30.0 + 11.0 - 2.310585786300049 * t));
    assert!(close(c.e, -0.1));
    // Trial 1: −kp e − kd ė − γ ė tanh²(ė).
    assert!(close(c.tau0, -110.0 * -0.1 - 60.0 * 0.5 - 10.0 * 0.5 * t * t));
}

#[test]
fn later_trial_uses_the_previous_profiles() {
    // τ_{k−1} = 25, δ̂_{k−1} = 3, e = 0.02, ė = −0.3.
    let c = ailc(&G, &Robustness::default(), 0.02, -0.3, 25.0, 3.0);
    let th = (-0.3f64).tanh();
    let delta = 3.0 + 10.0 * -0.3 * th;
    let tau = 18.0 * (25.0f64 / 18.0).tanh() - 60.0 * -0.3;
    assert!(close(c.delta_hat, delta) && close(c.delta_hat, 3.873_937_837_354_773));
    assert!(close(c.tau_ilc, tau));
    assert!(close(c.tau0, tau - 110.0 * 0.02 - delta * th));
}

#[test]
fn observer_never_decreases_and_the_learned_term_stays_bounded() {
    let r = Robustness::default();
    for k in 0..2000 {
        let e_dot = ((k as f64) * 0.37).sin() * 3.0;
        let prev_delta = k as f64 * 0.01;
        let prev_tau = ((k as f64) * 0.11).cos() * 200.0;
        let c = ailc(&G, &r, 0.0, e_dot, prev_tau, prev_delta);
        assert!(c.delta_hat >= prev_delta, "observer decreased");
        let bounded = c.tau_ilc + G.kd * e_dot;
        assert!(bounded.abs() < G.tau_bar, "|τ̄ tanh(τ/τ̄)| = {} ≥ τ̄", bounded.abs());
    }
}

#[test]
fn pd_baseline_and_robustifications() {
    let c = pd(&G, 0.05, -0.2);
    assert!(close(c.tau0, -110.0 * 0.05 + 60.0 * 0.2) && c.tau_ilc == 0.0 && c.delta_hat == 0.0);
    let forget = Robustness { forgetting: 0.25, ..Robustness::default() };
    let c = ailc(&G, &forget, 0.0, 0.0, 10.0, 4.0);
    assert!(close(c.tau_ilc, 0.75 * 18.0 * (10.0f64 / 18.0).tanh()) && close(c.delta_hat, 3.0));
    let project = Robustness { delta_hat_bound: Some(2.0), ..Robustness::default() };
    assert_eq!(ailc(&G, &project, 0.0, 1.0, 0.0, 5.0).delta_hat, 2.0);
}

#[test]
fn q_filter_is_zero_phase_and_removes_the_nyquist_component() {
    let h = 2.5e-4;
    let times: Vec<f64> = (0..4000).map(|i| i as f64 * h).collect();
    let slow = |t: f64| (2.0 * std::f64::consts::PI * 1.0 * t).sin();
    let mut values: Vec<f64> =
        times.iter().enumerate().map(|(i, &t)| slow(t) + if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
    zero_phase_lowpass(&times, &mut values, 20.0);
    // Middle of the record, away from the ends: the 1 Hz wave passes without lag,
    // the alternating component is gone.
    let worst = (1000..3000).map(|i| (values[i] - slow(times[i])).abs()).fold(0.0, f64::max);
    assert!(worst < 2e-2, "filtered profile deviates by {worst}");
}

#[test]
fn pd_type_learning_adds_the_position_error_term() {
    // τ_{k−1} = 25, e = 0.02, ė = −0.3, γp = 40: the D-type value minus 40·0.02.
    let d_type = ailc(&G, &Robustness::default(), 0.02, -0.3, 25.0, 3.0);
    let pd_type = ailc(&JointGains { gamma_p: 40.0, ..G }, &Robustness::default(), 0.02, -0.3, 25.0, 3.0);
    assert!(close(pd_type.tau_ilc, d_type.tau_ilc - 0.8));
    assert!(close(pd_type.tau0, d_type.tau0 - 0.8));
    assert_eq!(pd_type.delta_hat, d_type.delta_hat, "the observer is the paper's");
}
