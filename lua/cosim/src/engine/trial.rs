//! A trial's results: `time` first, then one column per recorded variable, as fmpy
//! returns them; CSV as fmpy writes it.

use crate::results::{self, Field, Values};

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
    /// Per column: its variable's unit and description from the modelDescription.
    pub about: Vec<About>,
    /// The FMUs of the system that recorded the trial.
    pub fmus: Vec<Source>,
}

/// What the modelDescription says of a recorded variable.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct About {
    pub unit: Option<String>,
    pub description: Option<String>,
}

/// One FMU instance of the system: its name, model name and GUID.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Source {
    pub instance: String,
    pub model: String,
    pub guid: String,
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

    /// The columns with `time` first, for [`crate::results`].
    pub fn fields(&self) -> Vec<Field<'_>> {
        let time = Field { name: "time", values: Values::Real(&self.time), unit: Some("s"), description: None };
        let columns = self.names.iter().enumerate().map(|(k, name)| Field {
            name,
            values: match self.kinds[k] {
                Kind::Real => Values::Real(&self.columns[k]),
                Kind::Whole => Values::Whole(&self.columns[k]),
                Kind::Text => Values::Text(&self.texts[k]),
            },
            unit: self.about.get(k).and_then(|a| a.unit.as_deref()),
            description: self.about.get(k).and_then(|a| a.description.as_deref()),
        });
        std::iter::once(time).chain(columns).collect()
    }

    /// CSV as fmpy writes it: a header of names, `time` first, one row per sample.
    pub fn to_csv(&self) -> String {
        results::csv(&self.fields()).expect("a trial's columns have one length")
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
