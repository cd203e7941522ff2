//! A trial's results: `time` first, then one column per recorded variable, as fmpy
//! returns them; CSV as fmpy writes it.

/// The results of one trial: `time` first, then one column per recorded variable.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trial {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
    /// Why the trial ended before its stop time, if it did (an FMU asked to stop).
    pub ended_early: Option<String>,
    /// Per column: whether it holds Integer, Enumeration or Boolean values, which the
    /// CSV writes as whole numbers (as fmpy does).
    pub whole: Vec<bool>,
}

impl Trial {
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        if name == "time" {
            return Some(&self.time);
        }
        self.names.iter().position(|n| n == name).map(|i| self.columns[i].as_slice())
    }

    /// CSV as fmpy writes it: a header of names, `time` first, one row per sample.
    pub fn to_csv(&self) -> String {
        let mut out = String::with_capacity(self.time.len() * (self.columns.len() + 1) * 20);
        out.push_str("time");
        for n in &self.names {
            out.push(',');
            out.push_str(n);
        }
        out.push('\n');
        // Shortest round-trip decimals by Żmij, several times faster than std's.
        let mut number = zmij::Buffer::new();
        for (i, &t) in self.time.iter().enumerate() {
            out.push_str(number.format(t));
            for (k, c) in self.columns.iter().enumerate() {
                out.push(',');
                if self.whole.get(k) == Some(&true) {
                    out.push_str(&(c[i] as i64).to_string());
                } else {
                    out.push_str(number.format(c[i]));
                }
            }
            out.push('\n');
        }
        out
    }
}

/// Max |x|, RMS and final value of a column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Summary {
    pub max_abs: f64,
    pub rms: f64,
    pub final_value: f64,
}

pub fn summarize(values: &[f64]) -> Summary {
    let n = values.len().max(1) as f64;
    Summary {
        max_abs: values.iter().fold(0.0, |m, v| m.max(v.abs())),
        rms: (values.iter().map(|v| v * v).sum::<f64>() / n).sqrt(),
        final_value: values.last().copied().unwrap_or(f64::NAN),
    }
}
