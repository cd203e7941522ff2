//! Whether a learning campaign converges, from its recorded trials: the per-trial
//! ratio of an error's norms ‖e_{k+1}‖/‖e_k‖ (2-norm as RMS over the trial, ∞-norm as
//! max |e|), whether the 2-norm falls at every trial, the asymptotic ratio from the
//! last trials, and how fast a learned command's sample-to-sample alternation grows
//! per trial (a sampled learning update that amplifies the Nyquist rate shows there
//! first).

/// What the ratios say.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// The asymptotic 2-norm ratio is below 1 − [`STALL`].
    Converging,
    /// Above 1 + [`STALL`].
    Diverging,
    /// In between: learning neither gains nor loses.
    Stalled,
}

impl Verdict {
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Converging => "converging",
            Verdict::Diverging => "diverging",
            Verdict::Stalled => "stalled",
        }
    }
}

/// How far from 1 an asymptotic ratio must be to count as a trend.
pub const STALL: f64 = 1e-3;

#[derive(Debug, Clone, PartialEq)]
pub struct Convergence {
    /// Per trial: RMS and max |e|.
    pub rms: Vec<f64>,
    pub max_abs: Vec<f64>,
    /// Per pair of consecutive trials: ‖e_{k+1}‖/‖e_k‖ in the 2- and the ∞-norm.
    pub ratio_2: Vec<f64>,
    pub ratio_inf: Vec<f64>,
    /// The 2-norm falls at every trial (or is zero).
    pub monotone: bool,
    /// The geometric mean of the last `window` 2-norm ratios.
    pub asymptotic: f64,
    pub verdict: Verdict,
    /// Per trial, the command's largest sample-to-sample alternation
    /// max |u[j+1] − 2u[j] + u[j−1]| (when a command was given).
    pub alternation: Vec<f64>,
    /// The geometric mean of its last `window` per-trial ratios (> 1: a growing burst).
    pub burst_growth: Option<f64>,
}

fn rms(e: &[f64]) -> f64 {
    (e.iter().map(|x| x * x).sum::<f64>() / e.len().max(1) as f64).sqrt()
}

/// Consecutive ratios; two zeros in a row count as 1 (nothing changed).
fn ratios(norms: &[f64]) -> Vec<f64> {
    norms.windows(2).map(|w| if w[0] == 0.0 && w[1] == 0.0 { 1.0 } else { w[1] / w[0] }).collect()
}

/// The geometric mean of the last `window` consecutive ratios of `norms`:
/// (last / first of the window)^(1/window), which a zero in between cannot make NaN.
fn asymptotic_ratio(norms: &[f64], window: usize) -> f64 {
    let window = window.min(norms.len() - 1);
    let (first, last) = (norms[norms.len() - 1 - window], norms[norms.len() - 1]);
    if first == 0.0 && last == 0.0 {
        return 1.0;
    }
    (last / first).powf(1.0 / window as f64)
}

fn alternation(u: &[f64]) -> f64 {
    u.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]).abs()).fold(0.0, f64::max)
}

/// The verdict over trials' error columns (and optionally their commands'), the
/// asymptotic figures taken over the last `window` ratios.
pub fn convergence(errors: &[&[f64]], commands: &[&[f64]], window: usize) -> Result<Convergence, String> {
    if errors.len() < 2 {
        return Err(format!("convergence needs two trials or more, got {}", errors.len()));
    }
    if window == 0 {
        return Err("the window takes one ratio or more".into());
    }
    if !commands.is_empty() && commands.len() != errors.len() {
        return Err(format!("{} command columns for {} trials", commands.len(), errors.len()));
    }
    for (what, columns) in [("error", errors), ("command", commands)] {
        if let Some(k) = columns.iter().position(|c| c.iter().any(|x| !x.is_finite())) {
            return Err(format!("trial {}'s {what} column holds a value that is not finite", k + 1));
        }
    }
    let rms: Vec<f64> = errors.iter().map(|e| rms(e)).collect();
    let max_abs: Vec<f64> = errors.iter().map(|e| e.iter().fold(0.0, |m: f64, x| m.max(x.abs()))).collect();
    let (ratio_2, ratio_inf) = (ratios(&rms), ratios(&max_abs));
    let asymptotic = asymptotic_ratio(&rms, window);
    let verdict = if asymptotic < 1.0 - STALL {
        Verdict::Converging
    } else if asymptotic > 1.0 + STALL {
        Verdict::Diverging
    } else {
        Verdict::Stalled
    };
    let alternation: Vec<f64> = commands.iter().map(|u| alternation(u)).collect();
    let burst_growth = (!commands.is_empty()).then(|| asymptotic_ratio(&alternation, window));
    Ok(Convergence {
        // Falling at every trial, or already exactly zero.
        monotone: rms.windows(2).all(|w| w[1] < w[0] || (w[0] == 0.0 && w[1] == 0.0)),
        rms,
        max_abs,
        ratio_2,
        ratio_inf,
        asymptotic,
        verdict,
        alternation,
        burst_growth,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometric_decay_and_growth_get_their_ratio_and_verdict() {
        let trials = |r: f64| -> Vec<Vec<f64>> { (0..6).map(|k| vec![r.powi(k), -r.powi(k)]).collect() };
        for (r, verdict) in [(0.5, Verdict::Converging), (1.25, Verdict::Diverging), (1.0, Verdict::Stalled)] {
            let e = trials(r);
            let e: Vec<&[f64]> = e.iter().map(Vec::as_slice).collect();
            let c = convergence(&e, &[], 3).unwrap();
            assert!((c.asymptotic - r).abs() < 1e-12 && c.verdict == verdict, "{r}: {c:?}");
            assert!(c.ratio_inf.iter().all(|x| (x - r).abs() < 1e-12));
            assert_eq!(c.monotone, r < 1.0);
            assert_eq!(c.burst_growth, None);
        }
    }

    #[test]
    fn an_alternation_growing_by_half_per_trial_is_a_burst_a_smooth_ramp_is_not() {
        let e: Vec<Vec<f64>> = (0..4).map(|k| vec![1.0 / (k + 1) as f64; 8]).collect();
        let e: Vec<&[f64]> = e.iter().map(Vec::as_slice).collect();
        let burst: Vec<Vec<f64>> = (0..4)
            .map(|k| (0..8).map(|j| j as f64 + 1.5f64.powi(k) * if j % 2 == 0 { 1.0 } else { -1.0 }).collect())
            .collect();
        let burst: Vec<&[f64]> = burst.iter().map(Vec::as_slice).collect();
        let c = convergence(&e, &burst, 3).unwrap();
        assert!((c.burst_growth.unwrap() - 1.5).abs() < 1e-12, "{c:?}");
        let ramp: Vec<Vec<f64>> = (0..4).map(|k| (0..8).map(|j| (k * j) as f64).collect()).collect();
        let ramp: Vec<&[f64]> = ramp.iter().map(Vec::as_slice).collect();
        let smooth = convergence(&e, &ramp, 3).unwrap();
        assert!(smooth.alternation.iter().all(|&a| a == 0.0) && smooth.burst_growth == Some(1.0), "{smooth:?}");
    }

    #[test]
    fn too_few_trials_and_non_finite_values_are_errors() {
        assert!(convergence(&[&[1.0]], &[], 3).unwrap_err().contains("two trials"));
        assert!(convergence(&[&[1.0], &[f64::NAN]], &[], 3).unwrap_err().contains("trial 2's error column"));
        let e: [&[f64]; 2] = [&[1.0], &[0.5]];
        assert!(convergence(&e, &[&[0.0], &[f64::INFINITY]], 3).unwrap_err().contains("trial 2's command column"));
    }

    #[test]
    fn an_error_that_reaches_zero_converges_and_stays_monotone() {
        let e: [&[f64]; 4] = [&[1.0], &[0.5], &[0.0], &[0.0]];
        let c = convergence(&e, &[], 3).unwrap();
        assert!(c.monotone && c.verdict == Verdict::Converging && c.asymptotic == 0.0, "{c:?}");
    }
}
