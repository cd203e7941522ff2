//! The trial lifecycle: instantiate or reset every unit, apply the script's
//! settings, initialize, step, terminate; save and restore states within a trial.
//! Each communication point is three moves, as in libcosim's `execution::step`:
//! the manipulators change values, the algorithm sets every input, the observers
//! look.

use super::algorithm::{evaluation_order, Next, Plan, Point};
use super::manipulator::{Changes, Manipulator};
use super::observer::{Observer, Recorder};
use super::trial::Trial;
use super::unit::{StateHandle, StepEnd, VarRef};
use super::System;
use fmi_import::description::Value;
use fmi_import::{Error, Result};
use std::sync::Arc;

/// A trial in progress.
pub(super) struct Running {
    plan: Plan,
    order: Vec<usize>,
    changes: Vec<Changes>,
    now: Point,
    /// Set when a unit asked to end the trial: why.
    ended_early: Option<String>,
    /// Communication points are added where an input table jumps (every unit can vary
    /// its step and the script asked for it).
    stop_at_input_events: bool,
}

/// The recorder, then the other observers.
fn observers<'a>(
    recorder: &'a mut Recorder,
    others: &'a mut [Box<dyn Observer>],
) -> impl Iterator<Item = &'a mut (dyn Observer + 'static)> {
    std::iter::once(recorder as &mut (dyn Observer + 'static)).chain(others.iter_mut().map(|o| &mut **o))
}

/// Every unit's saved state, with the point it was taken at.
pub(super) struct Saved {
    states: Vec<StateHandle>,
    at: Point,
}

impl System {
    fn manipulators(&mut self) -> impl Iterator<Item = &mut (dyn Manipulator + 'static)> + '_ {
        std::iter::once(&mut self.inputs as &mut (dyn Manipulator + 'static))
            .chain(self.manipulators.iter_mut().map(|m| &mut **m))
    }

    fn observers(&mut self) -> impl Iterator<Item = &mut (dyn Observer + 'static)> + '_ {
        observers(&mut self.recorder, &mut self.observers)
    }

    /// The manipulators, read only, in the order of [`Self::manipulators`].
    fn manipulators_ref(&self) -> impl Iterator<Item = &dyn Manipulator> {
        std::iter::once(&self.inputs as &dyn Manipulator).chain(self.manipulators.iter().map(|m| &**m))
    }

    /// The variables each manipulator may change, in the order of [`Self::manipulators`].
    fn targets(&self) -> Vec<&[VarRef]> {
        self.manipulators_ref().map(|m| m.targets()).collect()
    }

    /// Prints a warning, once per system.
    fn warn_once(&mut self, warning: String) {
        if self.warned.insert(warning.clone()) {
            eprintln!("cosim: warning: {warning}");
        }
    }

    /// Runs one trial from start to stop and keeps its results. Every instance is
    /// terminated at the end (so an FMU that persists at terminate, like a learning
    /// controller, writes); after an error the instances are reset instead, and the
    /// failed trial writes nothing.
    pub fn run_trial(&mut self) -> Result<Arc<Trial>> {
        self.initialize()?;
        self.step_until(self.grid.stop)?;
        self.finish()
    }

    /// Starts a trial: instantiates or resets every unit, applies the script's values,
    /// initializes, and tells the observers (the recorder takes the first row).
    pub fn initialize(&mut self) -> Result<()> {
        if self.running.is_some() {
            return Err(Error::new("a trial is running already: finish it first"));
        }
        let fixed_only = self.units.iter().find(|u| !u.can_vary_step());
        if self.grid.is_variable() {
            if let Some(u) = fixed_only {
                return Err(Error::new(format!(
                    "'{}' cannot handle variable communication steps (canHandleVariableCommunicationStepSize is false)",
                    u.name()
                )));
            }
        }
        let order = evaluation_order(&self.units, &self.connections, self.jacobi)?;
        let can_vary = fixed_only.is_none();
        if let Some(warning) = self.grid.prepare(can_vary) {
            self.warn_once(warning);
        }
        let targets = self.targets();
        let plan = Plan::new(&order, &self.units, &self.connections, &targets, self.jacobi);
        let changes = targets.iter().map(|t| Changes::new(t.len())).collect();
        let start = Point { steps_taken: 0, time: self.grid.start };
        if self.input_events && !can_vary {
            self.warn_once("input_events needs FMUs that can vary their step; inputs change at grid points".into());
        }
        let stop_at_input_events = self.input_events && can_vary;
        let mut run = Running { plan, order, changes, now: start, ended_early: None, stop_at_input_events };
        let outcome = (|| -> Result<()> {
            self.prepare()?;
            self.set_inputs(&mut run, start.time)?;
            for &u in &run.order {
                self.units[u].exit_initialization()?;
            }
            self.set_inputs(&mut run, start.time)?;
            for o in observers(&mut self.recorder, &mut self.observers) {
                o.trial_started(&mut self.units, start)?;
            }
            Ok(())
        })();
        match outcome {
            Ok(()) => {
                self.running = Some(run);
                Ok(())
            }
            Err(e) => Err(self.abort(e.at(start.time))),
        }
    }

    /// Instantiates (first trial) or resets each unit, sets up the experiment, applies
    /// the script's settings and enters initialization: fmpy's and libcosim's order
    /// (an FMU may reset its parameters in fmi2SetupExperiment, as 20-sim's do).
    fn prepare(&mut self) -> Result<()> {
        let (start, stop, tolerance) = (self.grid.start, self.grid.stop, self.tolerance);
        for (k, u) in self.units.iter_mut().enumerate() {
            u.prepare()?;
            u.setup(start, stop, tolerance)?;
            let mine = || self.settings.iter().filter(move |(v, _)| v.unit == k);
            for (v, value) in mine().filter(|(v, _)| v.element.is_none()) {
                super::carried::set_value(&mut **u, v, value)?;
            }
            // An array's elements together, in one set of the whole array.
            let mut arrays: Vec<usize> = mine().filter(|(v, _)| v.element.is_some()).map(|(v, _)| v.index).collect();
            arrays.sort_unstable();
            arrays.dedup();
            for index in arrays {
                let elements: Vec<&(VarRef, Value)> = mine().filter(|(v, _)| v.index == index).collect();
                let changes = elements
                    .iter()
                    .map(|(v, value)| Ok((v.element.map_or(0, |e| e.position), super::carried::as_number(v, value)?)))
                    .collect::<Result<Vec<_>>>()?;
                super::carried::set_elements(&mut **u, &elements[0].0, &changes)?;
            }
        }
        self.units.iter_mut().try_for_each(|u| u.enter_initialization())
    }

    /// The values at communication point t: the manipulators' changes, then every
    /// input along the connections.
    fn set_inputs(&mut self, run: &mut Running, t: f64) -> Result<()> {
        for (m, changes) in self.manipulators().zip(&mut run.changes) {
            changes.clear();
            m.apply(t, changes)?;
        }
        run.plan.propagate(&mut self.units, &self.connections, &run.changes, t)
    }

    /// Tells the recorder, then the other observers, of communication point `at`:
    /// before its inputs are set, or after.
    fn observe(&mut self, at: Point, last: bool, before_inputs: bool) -> Result<()> {
        for o in observers(&mut self.recorder, &mut self.observers) {
            if before_inputs {
                o.before_inputs(&mut self.units, at, last)?;
            } else {
                o.observe(&mut self.units, at, last)?;
            }
        }
        Ok(())
    }

    /// A row at `point` where nothing was set: the observers before and after inputs.
    fn observe_row(&mut self, point: Point, last: bool) -> Result<()> {
        self.observe(point, last, true)?;
        self.observe(point, last, false)
    }

    /// The trial reaches `point`: the observers before its inputs, the inputs, the
    /// observers after them.
    fn arrive(&mut self, run: &mut Running, point: Point, last: bool) -> Result<()> {
        self.observe(point, last, true)?;
        self.set_inputs(run, point.time).map_err(|e| e.at(point.time))?;
        run.now = point;
        self.observe(point, last, false)
    }

    /// The first jump of any manipulator's values after `after`.
    fn next_input_event(&self, after: f64) -> Option<f64> {
        self.manipulators_ref().filter_map(|m| m.next_event(after)).reduce(f64::min)
    }

    /// Time of the running trial, if one runs.
    pub fn time(&self) -> Option<f64> {
        self.running.as_ref().map(|r| r.now.time)
    }

    /// Steps the running trial up to time `t` (at most to its end). When a unit asks
    /// to stop, the trial stays at the last point every unit reached, and stepping
    /// further does nothing; `finish` ends it with the reason.
    pub fn step_until(&mut self, t: f64) -> Result<()> {
        if t.is_nan() {
            return Err(Error::new("step_until needs a time, got NaN"));
        }
        let mut run = self.running.take().ok_or_else(|| Error::new("no trial is running: initialize first"))?;
        let outcome = (|| -> Result<()> {
            'points: while run.ended_early.is_none() {
                let event = if run.stop_at_input_events { self.next_input_event(run.now.time) } else { None };
                let Some(Next { at, tolerance }) = self.grid.next(run.now, event)? else { break };
                let next = at.time;
                if next > t + tolerance {
                    break;
                }
                let now = run.now.time;
                for &u in &run.order {
                    let end = self.units[u].do_step(now, next - now).map_err(|e| e.at(now))?;
                    if let StepEnd::Event { at: event } = end {
                        // Only a unit run alone stops at events (Unit::stop_at_events):
                        // a row before the event and one after, as fmpy records them.
                        let point =
                            if (event - next).abs() <= tolerance { at } else { Point { time: event, ..run.now } };
                        let last = point.time >= self.grid.end();
                        self.arrive(&mut run, point, last)?;
                        let handled = self.units[u].complete_event().map_err(|e| e.at(event))?;
                        if let StepEnd::TerminationRequested { .. } = handled {
                            run.ended_early =
                                Some(format!("{} asked to end the run at t = {event}", self.units[u].name()));
                            return Ok(());
                        }
                        self.observe_row(point, last)?;
                        continue 'points;
                    }
                    if let StepEnd::ReturnedEarly { at: early } = end {
                        // Only a unit run alone: the row where it got to, and on from there
                        // (at the grid point if that is where it got to, within tolerance).
                        if (early - next).abs() > tolerance {
                            let point = Point { time: early, ..run.now };
                            self.arrive(&mut run, point, false)?;
                            continue 'points;
                        }
                    }
                    if let StepEnd::TerminationRequested { reached } = end {
                        let end = reached.unwrap_or(now);
                        run.ended_early = Some(format!(
                            "{} asked to end the run at t = {end} (fmi2DoStep returned fmi2Discard with \
                             fmi2Terminated true, or fmi3DoStep set terminateSimulation)",
                            self.units[u].name()
                        ));
                        if let Some(time) = reached {
                            // As fmpy does: the outputs where the FMU got to, as the last row.
                            run.now = Point { time, ..at };
                            self.observe_row(run.now, true)?;
                        }
                        return Ok(());
                    }
                }
                self.arrive(&mut run, at, next >= self.grid.end())?;
            }
            Ok(())
        })();
        match outcome {
            Ok(()) => {
                self.running = Some(run);
                Ok(())
            }
            Err(e) => Err(self.abort(e)),
        }
    }

    /// Ends the running trial (wherever it stands): terminates every instance and keeps
    /// the results.
    pub fn finish(&mut self) -> Result<Arc<Trial>> {
        let run = self.running.take().ok_or_else(|| Error::new("no trial is running"))?;
        for k in 0..self.units.len() {
            if let Err(e) = self.units[k].terminate() {
                return Err(self.abort(e.at(run.now.time)));
            }
        }
        self.observers().for_each(|o| o.trial_ended());
        let trial = Arc::new(Trial { ended_early: run.ended_early, ..self.recorder.take() });
        self.trials.push(Arc::clone(&trial));
        Ok(trial)
    }

    /// After an error: resets every instance so the system can run again, and drops
    /// the trial in progress.
    fn abort(&mut self, e: Error) -> Error {
        self.running = None;
        for u in &mut self.units {
            let _ = u.reset();
        }
        self.observers().for_each(|o| o.trial_ended());
        e
    }

    /// Saves every unit's state and the trial's point; returns a handle.
    pub fn save_state(&mut self) -> Result<usize> {
        let at = self.running.as_ref().ok_or_else(|| Error::new("save_state needs a running trial"))?.now;
        let states = self.units.iter_mut().map(|u| u.save_state()).collect::<Result<Vec<_>>>()?;
        self.saved.push(Saved { states, at });
        Ok(self.saved.len() - 1)
    }

    /// Returns the running trial to a saved state: every unit's state, the point, and
    /// what the observers hold (the recorded rows up to then).
    pub fn restore_state(&mut self, handle: usize) -> Result<()> {
        let saved = self.saved.get(handle).ok_or_else(|| Error::new(format!("no saved state {handle}")))?;
        if self.running.is_none() {
            return Err(Error::new("restore_state needs a running trial"));
        }
        for (u, &state) in self.units.iter_mut().zip(&saved.states) {
            u.restore_state(state)?;
        }
        let at = saved.at;
        self.running.as_mut().expect("checked above").now = at;
        self.observers().for_each(|o| o.restored(at));
        Ok(())
    }
}
