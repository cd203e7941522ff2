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
    /// Per column, what it holds; a Text column keeps its values in `texts`.
    pub kinds: Vec<Kind>,
    /// Per column: the values of a String variable (empty for the others).
    pub texts: Vec<Vec<String>>,
}

/// What a column holds, and so how the CSV writes it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Real,
    /// Integer, Enumeration and Boolean values, written as whole numbers (as fmpy does).
    Whole,
    /// A String variable's values, written quoted.
    Text,
}

impl Trial {
    /// A numeric column ("time" included); None for Strings and unrecorded names.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        if name == "time" {
            return Some(&self.time);
        }
        let k = self.names.iter().position(|n| n == name)?;
        (self.kinds[k] != Kind::Text).then(|| self.columns[k].as_slice())
    }

    /// A String variable's column.
    pub fn texts(&self, name: &str) -> Option<&[String]> {
        let k = self.names.iter().position(|n| n == name)?;
        (self.kinds[k] == Kind::Text).then(|| self.texts[k].as_slice())
    }

    /// Keeps the first `rows` rows.
    pub fn truncate(&mut self, rows: usize) {
        self.time.truncate(rows);
        self.columns.iter_mut().for_each(|c| c.truncate(rows));
        self.texts.iter_mut().for_each(|c| c.truncate(rows));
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
                match self.kinds[k] {
                    Kind::Real => out.push_str(number.format(c[i])),
                    Kind::Whole => out.push_str(&(c[i] as i64).to_string()),
                    Kind::Text => {
                        out.push('"');
                        out.push_str(&self.texts[k][i].replace('"', "\"\""));
                        out.push('"');
                    }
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
