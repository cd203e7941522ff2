//! Observers are told of every communication point of a trial (and of its start,
//! a return to a saved point and its end). The trial [`Recorder`] and the terminal
//! [`Progress`] bar are two; a streaming or Parquet recorder would be a third,
//! without touching the stepping loop.

use super::algorithm::{independent_of_inputs, Gather, Point, Transform};
use super::carried::{read_number, read_text};
use super::trial::{About, Kind, Source, Trial};
use super::unit::{Unit, VarRef};
use fmi_import::description::Type;
use fmi_import::Result;

pub trait Observer {
    /// After initialization: the values at the start point are set.
    fn trial_started(&mut self, _units: &mut [Box<dyn Unit>], _at: Point) -> Result<()> {
        Ok(())
    }
    /// At a communication point after the step to it, before its inputs are set;
    /// `last` at the trial's end.
    fn before_inputs(&mut self, _units: &mut [Box<dyn Unit>], _at: Point, _last: bool) -> Result<()> {
        Ok(())
    }
    /// After the values at a communication point were set; `last` at the trial's end.
    fn observe(&mut self, units: &mut [Box<dyn Unit>], at: Point, last: bool) -> Result<()>;
    /// The trial went back to a saved point.
    fn restored(&mut self, _at: Point) {}
    /// The trial ended (finished or aborted).
    fn trial_ended(&mut self) {}
}

/// Records the chosen variables at every `decimation`-th point (and at the end) into
/// a [`Trial`]; Real variables of one unit are read with one call per timing. Outputs
/// that depend on no input are read before the point's inputs are set, the rest
/// after (the first row: everything after the initial inputs), so an FMU whose
/// outputs move when inputs are set is recorded as fmpy records it, and a compliant
/// one gives the same row either way.
pub struct Recorder {
    pub variables: Vec<VarRef>,
    /// Per variable: recorded as it is, or as another name's values (a transformation of
    /// it, in that name's unit).
    derived: Vec<Option<Derived>>,
    pub decimation: usize,
    /// Read every variable before the point's inputs are set (fmpy's convention: a
    /// feedthrough output's row shows it from the previous point's inputs).
    pub before_inputs: bool,
    gathers: Vec<Gather>,
    /// Non-Real variables (Strings among them), with whether they are read early.
    discrete: Vec<(usize, bool)>,
    buffer: Vec<f64>,
    trial: Trial,
}

impl Recorder {
    pub fn new() -> Recorder {
        Recorder {
            variables: Vec::new(),
            derived: Vec::new(),
            decimation: 1,
            before_inputs: false,
            gathers: Vec::new(),
            discrete: Vec::new(),
            buffer: Vec::new(),
            trial: Trial::default(),
        }
    }

    pub fn record(&mut self, v: VarRef) {
        self.record_derived(v, None);
    }

    /// Records `v`'s values through `derived` (under the name `v` carries).
    pub fn record_derived(&mut self, v: VarRef, derived: Option<Derived>) {
        if !self.variables.contains(&v) {
            self.variables.push(v);
            self.derived.push(derived);
        }
    }

    /// The trial recorded since the last start.
    pub fn take(&mut self) -> Trial {
        std::mem::take(&mut self.trial)
    }

    fn recorded(&self, at: Point, last: bool) -> bool {
        at.steps_taken.is_multiple_of(self.decimation) || last
    }

    /// Reads the variables of one timing (None: all) into the last row.
    fn read(&mut self, units: &mut [Box<dyn Unit>], early: Option<bool>) -> Result<()> {
        for g in self.gathers.iter().filter(|g| early.is_none_or(|e| g.early() == e)) {
            self.buffer.resize(g.vrs.len(), 0.0);
            units[g.unit].get_real(&g.vrs, &mut self.buffer)?;
            for (&k, &x) in g.slots.iter().zip(&self.buffer) {
                self.trial.columns[k].push(self.derived[k].as_ref().map_or(x, |d| d.transform.apply(x)));
            }
        }
        for &(k, _) in self.discrete.iter().filter(|(_, e)| early.is_none_or(|wanted| *e == wanted)) {
            let v = &self.variables[k];
            if matches!(v.ty, Type::String | Type::Binary) {
                let text = read_text(&mut *units[v.unit], v)?;
                self.trial.texts[k].push(text);
            } else {
                let x = read_number(&mut *units[v.unit], v)?;
                self.trial.columns[k].push(self.derived[k].as_ref().map_or(x, |d| d.transform.apply(x)));
            }
        }
        Ok(())
    }
}

/// A recorded name whose values are another variable's, transformed: a connector of
/// an SSP system, say, which carries its source's value on to its own unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Derived {
    pub transform: Transform,
    pub unit: Option<String>,
}

impl Default for Recorder {
    fn default() -> Self {
        Self::new()
    }
}

impl Observer for Recorder {
    fn trial_started(&mut self, units: &mut [Box<dyn Unit>], at: Point) -> Result<()> {
        let all = self.before_inputs;
        let early = |v: &VarRef| all || independent_of_inputs(units[v.unit].description(), v);
        let real = self.variables.iter().enumerate().filter(|(_, v)| v.is_scalar_real());
        self.gathers = Gather::by_unit(real.map(|(k, v)| (k, v, early(v))));
        self.discrete = self
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| !v.is_scalar_real())
            .map(|(k, v)| (k, early(v)))
            .collect();
        self.trial = Trial {
            names: self.variables.iter().map(|v| v.name.clone()).collect(),
            time: vec![at.time],
            columns: vec![Vec::new(); self.variables.len()],
            ended_early: None,
            kinds: self
                .variables
                .iter()
                .map(|v| match v.ty {
                    Type::Real | Type::Float32 => Kind::Real,
                    Type::String | Type::Binary => Kind::Text,
                    _ => Kind::Whole,
                })
                .collect(),
            texts: vec![Vec::new(); self.variables.len()],
            about: self
                .variables
                .iter()
                .zip(&self.derived)
                .map(|(v, derived)| {
                    let variable = &units[v.unit].description().variables[v.index];
                    let unit = match derived {
                        Some(d) => d.unit.clone(),
                        None => variable.unit.clone(),
                    };
                    About { unit, description: variable.description.clone() }
                })
                .collect(),
            fmus: units
                .iter()
                .map(|u| Source {
                    instance: u.name().to_string(),
                    model: u.description().model_name.clone(),
                    guid: u.description().guid.clone(),
                })
                .collect(),
        };
        self.read(units, None)
    }

    fn before_inputs(&mut self, units: &mut [Box<dyn Unit>], at: Point, last: bool) -> Result<()> {
        if self.recorded(at, last) {
            self.trial.time.push(at.time);
            self.read(units, Some(true))?;
        }
        Ok(())
    }

    fn observe(&mut self, units: &mut [Box<dyn Unit>], at: Point, last: bool) -> Result<()> {
        if self.recorded(at, last) {
            self.read(units, Some(false))?;
        }
        Ok(())
    }

    fn restored(&mut self, at: Point) {
        let rows = self.trial.time.partition_point(|&t| t <= at.time);
        self.trial.truncate(rows);
    }
}

/// A one-line progress bar on the terminal, by simulated time (so variable steps
/// report truthfully too), redrawn at each percent and cleared at the end.
pub struct Progress {
    start: f64,
    stop: f64,
    shown: Option<usize>,
}

impl Progress {
    pub fn new(start: f64, stop: f64) -> Progress {
        Progress { start, stop, shown: None }
    }
}

impl Observer for Progress {
    fn observe(&mut self, _units: &mut [Box<dyn Unit>], at: Point, last: bool) -> Result<()> {
        if last {
            eprint!("\r{}\r", " ".repeat(34));
            return Ok(());
        }
        let percent = ((((at.time - self.start) / (self.stop - self.start)) * 100.0) as usize).min(100);
        if self.shown != Some(percent) {
            self.shown = Some(percent);
            let filled = percent / 4;
            eprint!("\r[{}{}] {percent:3}%", "#".repeat(filled), " ".repeat(25 - filled));
        }
        Ok(())
    }

    fn trial_ended(&mut self) {
        self.shown = None;
    }
}
