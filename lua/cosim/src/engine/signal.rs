//! Time signals for external inputs: constants, tables, functions, and expressions
//! over the standard sources (sine, cosine, step, ramp, as Modelica.Blocks.Sources
//! defines them) evaluated natively, so a periodic disturbance costs a few
//! nanoseconds per step instead of a call into the script's interpreter.

use fmi_import::{Error, Result};

/// A time signal for an input.
pub enum Signal {
    Constant(f64),
    /// Linear interpolation, held beyond the ends; or, for Integer and Boolean inputs,
    /// each value held until the next sample (`steps`).
    Table {
        t: Vec<f64>,
        v: Vec<f64>,
        steps: bool,
    },
    Function(Box<dyn FnMut(f64) -> Result<f64>>),
    Expression(Expr),
}

impl Signal {
    pub fn table(t: Vec<f64>, v: Vec<f64>) -> Result<Signal> {
        if t.is_empty() || t.len() != v.len() {
            return Err(Error::new(format!(
                "a table needs as many times as values, and at least one ({} and {})",
                t.len(),
                v.len()
            )));
        }
        if let Some(bad) = t.iter().find(|x| !x.is_finite()) {
            return Err(Error::new(format!("table times must be finite numbers, not {bad}")));
        }
        if t.windows(2).any(|w| w[1] < w[0]) {
            return Err(Error::new("table times must not decrease"));
        }
        Ok(Signal::Table { t, v, steps: false })
    }

    /// Tables hold each value until the next sample instead of interpolating (what a
    /// discrete input needs); other signals are unchanged.
    pub fn in_steps(self) -> Signal {
        match self {
            Signal::Table { t, v, .. } => Signal::Table { t, v, steps: true },
            other => other,
        }
    }

    /// The first time after `after` where a table's value jumps: where two rows share
    /// a time, or, for a held table, where the value changes (fmpy's input events).
    pub fn next_event(&self, after: f64) -> Option<f64> {
        let Signal::Table { t, v, steps } = self else { return None };
        (1..t.len()).filter(|&i| t[i] > after).find(|&i| t[i] == t[i - 1] || (*steps && v[i] != v[i - 1])).map(|i| t[i])
    }

    pub fn at(&mut self, time: f64) -> Result<f64> {
        match self {
            Signal::Constant(c) => Ok(*c),
            Signal::Table { t, v, steps: false } => Ok(interpolate(t, v, time)),
            Signal::Table { t, v, steps: true } => Ok(v[t.partition_point(|&s| s <= time).saturating_sub(1)]),
            Signal::Function(f) => f(time),
            Signal::Expression(e) => Ok(e.at(time)),
        }
    }
}

/// Linear interpolation in a table, held constant beyond its ends.
pub fn interpolate(t: &[f64], v: &[f64], time: f64) -> f64 {
    let n = t.len();
    if time <= t[0] {
        return v[0];
    }
    if time >= t[n - 1] {
        return v[n - 1];
    }
    let k = t.partition_point(|&s| s <= time);
    let (a, b) = (k - 1, k);
    if t[b] == t[a] {
        return v[b];
    }
    // fmpy's weights, so a table gives the same inputs to the last bit.
    let w = (t[b] - time) / (t[b] - t[a]);
    w * v[a] + (1.0 - w) * v[b]
}

/// One of the standard sources; each is `offset` before `start` plus its own shape
/// from `start` on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Source {
    /// amplitude · sin(2π f (t − start) + phase).
    Sine { amplitude: f64, frequency: f64, phase: f64 },
    /// amplitude · cos(2π f (t − start) + phase).
    Cosine { amplitude: f64, frequency: f64, phase: f64 },
    /// height.
    Step { height: f64 },
    /// height · min((t − start) / duration, 1).
    Ramp { height: f64, duration: f64 },
}

#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    Constant(f64),
    Source { source: Source, offset: f64, start: f64, omega: f64 },
    Sum(Box<Expr>, Box<Expr>),
    Difference(Box<Expr>, Box<Expr>),
    Product(Box<Expr>, Box<Expr>),
    Quotient(Box<Expr>, Box<Expr>),
    Negation(Box<Expr>),
}

impl Expr {
    /// A source with its parameters checked: finite, and a ramp's duration positive.
    pub fn source(source: Source, offset: f64, start: f64) -> Result<Expr> {
        let (omega, parameters) = match source {
            Source::Sine { amplitude, frequency, phase } | Source::Cosine { amplitude, frequency, phase } => {
                // 2π f once: for the frequencies people write (0.5, 2.5 Hz) this is the
                // same double as π·(2f), so results match hand-written formulas exactly.
                (2.0 * std::f64::consts::PI * frequency, vec![amplitude, frequency, phase])
            }
            Source::Step { height } => (0.0, vec![height]),
            Source::Ramp { height, duration } => {
                if !(duration > 0.0) {
                    return Err(Error::new(format!("a ramp's duration must be positive, not {duration}")));
                }
                (0.0, vec![height, duration])
            }
        };
        if parameters.iter().chain([&offset, &start]).any(|p| !p.is_finite()) {
            return Err(Error::new(format!(
                "a signal's parameters must be finite: {source:?}, offset {offset}, start {start}"
            )));
        }
        Ok(Expr::Source { source, offset, start, omega })
    }

    pub fn at(&self, t: f64) -> f64 {
        match self {
            Expr::Constant(c) => *c,
            Expr::Source { source, offset, start, omega } => {
                if t < *start {
                    return *offset;
                }
                let since = t - start;
                offset
                    + match *source {
                        Source::Sine { amplitude, phase, .. } => amplitude * (omega * since + phase).sin(),
                        Source::Cosine { amplitude, phase, .. } => amplitude * (omega * since + phase).cos(),
                        Source::Step { height } => height,
                        Source::Ramp { height, duration } => height * (since / duration).min(1.0),
                    }
            }
            Expr::Sum(a, b) => a.at(t) + b.at(t),
            Expr::Difference(a, b) => a.at(t) - b.at(t),
            Expr::Product(a, b) => a.at(t) * b.at(t),
            Expr::Quotient(a, b) => a.at(t) / b.at(t),
            Expr::Negation(a) => -a.at(t),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn source(s: Source, offset: f64, start: f64) -> Expr {
        Expr::source(s, offset, start).unwrap()
    }

    #[test]
    fn sources_follow_their_definitions() {
        let sine = source(Source::Sine { amplitude: 2.0, frequency: 0.25, phase: 0.5 }, 1.0, 1.0);
        assert_eq!(sine.at(0.5), 1.0, "offset alone before the start");
        // A quarter period (1 s at 0.25 Hz) after the start: sin(π/2 + 0.5).
        assert!((sine.at(2.0) - (1.0 + 2.0 * (PI / 2.0 + 0.5).sin())).abs() < 1e-15);
        let cosine = source(Source::Cosine { amplitude: 1.0, frequency: 2.5, phase: 0.0 }, 0.0, 0.0);
        assert_eq!(cosine.at(0.2), (5.0 * PI * 0.2).cos(), "bitwise the hand-written cos(5πt)");
        let step = source(Source::Step { height: 3.0 }, -1.0, 0.5);
        assert_eq!((step.at(0.49), step.at(0.5), step.at(9.0)), (-1.0, 2.0, 2.0));
        let ramp = source(Source::Ramp { height: 4.0, duration: 2.0 }, 0.0, 1.0);
        assert_eq!((ramp.at(0.0), ramp.at(2.0), ramp.at(3.0), ramp.at(10.0)), (0.0, 2.0, 4.0, 4.0));
    }

    #[test]
    fn expressions_combine_like_the_formula_they_spell() {
        // The paper's d1 = 0.24 (0.3 sin πt) + cos 5πt, bit for bit.
        let sine = source(Source::Sine { amplitude: 0.3, frequency: 0.5, phase: 0.0 }, 0.0, 0.0);
        let cosine = source(Source::Cosine { amplitude: 1.0, frequency: 2.5, phase: 0.0 }, 0.0, 0.0);
        let d1 = Expr::Sum(Box::new(Expr::Product(Box::new(Expr::Constant(0.24)), Box::new(sine))), Box::new(cosine));
        for k in 0..4000 {
            let t = k as f64 * 2.5e-3;
            assert_eq!(d1.at(t), 0.24 * (0.3 * (PI * t).sin()) + (5.0 * PI * t).cos(), "t = {t}");
        }
        let (two, three) = (Box::new(Expr::Constant(2.0)), Box::new(Expr::Constant(3.0)));
        assert_eq!(Expr::Difference(two.clone(), three.clone()).at(0.0), -1.0);
        assert_eq!(Expr::Quotient(three, two.clone()).at(0.0), 1.5);
        assert_eq!(Expr::Negation(two).at(0.0), -2.0);
    }

    #[test]
    fn tables_interpolate_or_hold_each_value_until_the_next_sample() {
        let table = || Signal::table(vec![0.0, 1.0, 3.0], vec![2.0, 4.0, -1.0]).unwrap();
        let (mut linear, mut steps) = (table(), table().in_steps());
        let at = |s: &mut Signal, t: f64| s.at(t).unwrap();
        assert_eq!([-1.0, 0.5, 2.0, 9.0].map(|t| at(&mut linear, t)), [2.0, 3.0, 1.5, -1.0]);
        assert_eq!([-1.0, 0.5, 1.0, 2.0, 3.0, 9.0].map(|t| at(&mut steps, t)), [2.0, 2.0, 4.0, 4.0, -1.0, -1.0]);
    }

    #[test]
    fn bad_parameters_are_refused() {
        assert!(Expr::source(Source::Ramp { height: 1.0, duration: 0.0 }, 0.0, 0.0).is_err());
        assert!(Expr::source(Source::Sine { amplitude: f64::NAN, frequency: 1.0, phase: 0.0 }, 0.0, 0.0).is_err());
        assert!(Expr::source(Source::Step { height: 1.0 }, 0.0, f64::INFINITY).is_err());
    }
}
