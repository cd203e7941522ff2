//! The stepping engine: named FMU instances, connections, external inputs, an
//! evaluation order from the connections and the FMUs' declared dependencies,
//! trials, and recording. It knows FMI, not Lua and not any particular model.

use crate::signal::Signal;
use fmi2_import::description::{Causality, ModelDescription, Type, Value, Variability};
use fmi2_import::instance::Instance;
use fmi2_import::{Error, Fmu, Result};
use std::path::Path;

/// A variable of one unit, resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct VarRef {
    pub unit: usize,
    /// 0-based position in the unit's variable list.
    pub index: usize,
    pub vr: u32,
    pub ty: Type,
    pub name: String,
}

pub struct Unit {
    pub name: String,
    pub fmu: Fmu,
    pub instance: Option<Instance>,
    /// Parameters and start values the script set, re-applied after every reset.
    pub settings: Vec<(VarRef, Value)>,
    pub echo_log: bool,
}

pub struct Connection {
    pub from: VarRef,
    pub to: VarRef,
}

pub struct ExternalInput {
    pub to: VarRef,
    pub signal: Signal,
}

/// The results of one trial: `time` first, then one column per recorded variable.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trial {
    pub names: Vec<String>,
    pub time: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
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
            for c in &self.columns {
                out.push(',');
                out.push_str(number.format(c[i]));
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

/// Values gathered from one source unit with one call: its value references, and
/// where each value goes (a slot of the consumer's input batch, or a column).
#[derive(Default)]
struct Gather {
    unit: usize,
    vrs: Vec<u32>,
    slots: Vec<usize>,
    /// For Jacobi stepping: the connection each value belongs to.
    connections: Vec<usize>,
}

/// One unit's inputs at a communication point: gathered from its sources and the
/// external signals, then set with one call.
#[derive(Default)]
struct UnitPlan {
    unit: usize,
    sources: Vec<Gather>,
    external: Vec<(usize, usize)>,
    /// Integer and Boolean connections and external inputs, set one by one.
    discrete: Vec<usize>,
    discrete_external: Vec<usize>,
    set_vrs: Vec<u32>,
    values: Vec<f64>,
}

struct Plan {
    units: Vec<UnitPlan>,
    recorded: Vec<Gather>,
    buffer: Vec<f64>,
    snapshot: Vec<f64>,
}

pub struct System {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    /// Parallel (Jacobi) stepping: every input at t is taken from the outputs before
    /// any input at t was set, so feedthrough paths see one step of delay.
    pub jacobi: bool,
    /// Record every n-th communication point.
    pub decimation: usize,
    pub units: Vec<Unit>,
    pub connections: Vec<Connection>,
    pub inputs: Vec<ExternalInput>,
    pub recorded: Vec<VarRef>,
    pub trials: Vec<Trial>,
    /// Variable communication steps: h as a function of the communication point t;
    /// None: the fixed `step`.
    pub variable_step: Option<Box<dyn FnMut(f64) -> Result<f64>>>,
    /// Called after each communication point with (step, total steps).
    pub progress: Option<Box<dyn FnMut(usize, usize)>>,
    running: Option<Running>,
    saved: Vec<Option<Saved>>,
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

impl System {
    pub fn new(start: f64, stop: f64, step: f64) -> Result<System> {
        if !(step.is_finite() && step > 0.0 && start.is_finite() && stop.is_finite() && stop > start) {
            return Err(Error::new(format!(
                "need start < stop and step > 0, got start {start}, stop {stop}, step {step}"
            )));
        }
        Ok(System {
            start,
            stop,
            step,
            jacobi: false,
            decimation: 1,
            units: Vec::new(),
            connections: Vec::new(),
            inputs: Vec::new(),
            recorded: Vec::new(),
            trials: Vec::new(),
            variable_step: None,
            progress: None,
            running: None,
            saved: Vec::new(),
        })
    }

    pub fn add_unit(&mut self, name: &str, path: &Path) -> Result<usize> {
        if name.is_empty() || name.contains('.') {
            return Err(Error::new(format!("instance name '{name}' must be non-empty and contain no '.'")));
        }
        if self.units.iter().any(|u| u.name == name) {
            return Err(Error::new(format!("an instance named '{name}' exists already")));
        }
        let fmu = Fmu::open(path)?;
        self.units.push(Unit { name: name.to_string(), fmu, instance: None, settings: Vec::new(), echo_log: true });
        Ok(self.units.len() - 1)
    }

    /// Resolves "instance.variable".
    pub fn resolve(&self, qualified: &str) -> Result<VarRef> {
        let (unit_name, var) = qualified
            .split_once('.')
            .ok_or_else(|| Error::new(format!("'{qualified}' is not of the form instance.variable")))?;
        let unit = self
            .units
            .iter()
            .position(|u| u.name == unit_name)
            .ok_or_else(|| Error::new(format!("'{qualified}': no instance named '{unit_name}'")))?;
        let md = &self.units[unit].fmu.description;
        let index = md
            .variables
            .iter()
            .position(|v| v.name == var)
            .ok_or_else(|| Error::new(format!("'{qualified}': {} has no variable '{var}'", md.model_name)))?;
        let v = &md.variables[index];
        Ok(VarRef { unit, index, vr: v.value_reference, ty: v.ty, name: qualified.to_string() })
    }

    fn description(&self, v: &VarRef) -> &ModelDescription {
        &self.units[v.unit].fmu.description
    }

    fn variable(&self, v: &VarRef) -> &fmi2_import::description::ScalarVariable {
        &self.description(v).variables[v.index]
    }

    /// A parameter or start value, kept and re-applied at every initialization.
    pub fn set(&mut self, qualified: &str, value: Value) -> Result<()> {
        let v = self.resolve(qualified)?;
        let sv = self.variable(&v);
        let value = coerce(&value, sv.ty)
            .ok_or_else(|| Error::new(format!("'{qualified}' is {}, not {}", sv.ty.name(), value_type(&value))))?;
        let settable = matches!(sv.causality, Causality::Parameter | Causality::Input)
            || (sv.variability != Variability::Constant && sv.start.is_some());
        if !settable {
            return Err(Error::new(format!(
                "'{qualified}' has causality {} and no start value to set",
                causality_name(sv.causality)
            )));
        }
        let unit = &mut self.units[v.unit];
        unit.settings.retain(|(w, _)| w.index != v.index);
        unit.settings.push((v, value));
        Ok(())
    }

    pub fn connect(&mut self, from: &str, to: &str) -> Result<()> {
        let (f, t) = (self.resolve(from)?, self.resolve(to)?);
        let (fv, tv) = (self.variable(&f), self.variable(&t));
        if fv.causality != Causality::Output {
            return Err(Error::new(format!(
                "cannot connect from '{from}': it is a {}, not an output",
                causality_name(fv.causality)
            )));
        }
        if tv.causality != Causality::Input {
            return Err(Error::new(format!(
                "cannot connect to '{to}': it is a {}, not an input",
                causality_name(tv.causality)
            )));
        }
        if fv.ty != tv.ty {
            return Err(Error::new(format!("cannot connect '{from}' ({}) to '{to}' ({})", fv.ty.name(), tv.ty.name())));
        }
        if fv.ty == Type::String {
            return Err(Error::new(format!("String variables cannot be connected ('{from}')")));
        }
        if let (Some(a), Some(b)) = (&fv.unit, &tv.unit) {
            if a != b {
                return Err(Error::new(format!("cannot connect '{from}' [{a}] to '{to}' [{b}]: the units differ")));
            }
        }
        if self.connections.iter().any(|c| c.to == t) || self.inputs.iter().any(|i| i.to == t) {
            return Err(Error::new(format!("'{to}' already has a source")));
        }
        self.connections.push(Connection { from: f, to: t });
        Ok(())
    }

    pub fn input(&mut self, to: &str, signal: Signal) -> Result<()> {
        let t = self.resolve(to)?;
        let tv = self.variable(&t);
        if tv.causality != Causality::Input || tv.ty == Type::String {
            return Err(Error::new(format!("'{to}' is not a Real, Integer or Boolean input")));
        }
        if self.connections.iter().any(|c| c.to == t) || self.inputs.iter().any(|i| i.to == t) {
            return Err(Error::new(format!("'{to}' already has a source")));
        }
        let signal = if tv.ty == Type::Real { signal } else { signal.in_steps() };
        self.inputs.push(ExternalInput { to: t, signal });
        Ok(())
    }

    pub fn record(&mut self, qualified: &str) -> Result<()> {
        let v = self.resolve(qualified)?;
        if !self.recorded.contains(&v) {
            self.recorded.push(v);
        }
        Ok(())
    }

    /// Whether output `v` of its unit depends directly on one of the unit's inputs
    /// (ModelStructure/Outputs; a missing `dependencies` attribute means it may).
    fn feeds_through(&self, v: &VarRef) -> bool {
        let md = self.description(v);
        let Some(u) = md.outputs.iter().find(|u| u.index == v.index + 1) else { return true };
        match &u.dependencies {
            None => md.variables.iter().any(|w| w.causality == Causality::Input),
            Some(deps) => deps.iter().any(|&d| md.variables[d - 1].causality == Causality::Input),
        }
    }

    /// Units in an order where every unit comes after the units whose feedthrough
    /// outputs it reads; an algebraic loop is an error naming its connections.
    pub fn evaluation_order(&self) -> Result<Vec<usize>> {
        let n = self.units.len();
        let mut edges: Vec<(usize, usize, &Connection)> = Vec::new();
        if !self.jacobi {
            for c in &self.connections {
                if self.feeds_through(&c.from) {
                    edges.push((c.from.unit, c.to.unit, c));
                }
            }
        }
        let mut indegree = vec![0usize; n];
        for &(_, b, _) in &edges {
            indegree[b] += 1;
        }
        let mut ready: Vec<usize> = (0..n).filter(|&u| indegree[u] == 0).rev().collect();
        let mut order = Vec::with_capacity(n);
        while let Some(u) = ready.pop() {
            order.push(u);
            for &(a, b, _) in &edges {
                if a == u {
                    indegree[b] -= 1;
                    if indegree[b] == 0 {
                        ready.push(b);
                    }
                }
            }
        }
        if order.len() < n {
            let looped: Vec<String> = edges
                .iter()
                .filter(|(a, b, _)| indegree[*a] > 0 && indegree[*b] > 0)
                .map(|(_, _, c)| format!("{} -> {}", c.from.name, c.to.name))
                .collect();
            return Err(Error::new(format!(
                "algebraic loop through direct feedthrough: {}; break it, or use Jacobi stepping",
                looped.join(", ")
            )));
        }
        Ok(order)
    }

    fn instance(&mut self, unit: usize) -> &mut Instance {
        instance_of(&mut self.units, unit)
    }

    /// A recorded or inspected value of any type, as f64.
    pub fn read(&mut self, v: &VarRef) -> Result<f64> {
        read_value(&mut self.units, v)
    }

    /// Instantiates (first trial) or resets each unit, applies the script's settings
    /// and enters initialization.
    fn prepare(&mut self) -> Result<()> {
        for u in &mut self.units {
            match &mut u.instance {
                Some(inst) => inst.reset()?,
                None => {
                    let resources = format!("file://{}/resources", u.fmu.archive.root().display());
                    u.instance = Some(Instance::instantiate(
                        u.fmu.binary.clone(),
                        &u.name,
                        &u.fmu.description.guid,
                        Some(&resources),
                        false,
                        u.echo_log,
                    )?)
                }
            }
            let inst = u.instance.as_mut().unwrap();
            for (v, value) in &u.settings {
                match value {
                    Value::Real(x) => inst.set_real(&[v.vr], &[*x])?,
                    Value::Integer(x) => inst.set_integer(&[v.vr], &[*x])?,
                    Value::Boolean(x) => inst.set_boolean(&[v.vr], &[*x])?,
                    Value::String(x) => inst.set_string(&[v.vr], &[x.as_str()])?,
                }
            }
        }
        for u in &mut self.units {
            let inst = u.instance.as_mut().unwrap();
            inst.setup_experiment(None, self.start, Some(self.stop))?;
            inst.enter_initialization_mode()?;
        }
        Ok(())
    }

    /// The batched calls of one communication point, worked out once per trial.
    fn plan(&self, order: &[usize]) -> Plan {
        let mut units = Vec::new();
        for &unit in order {
            let mut p = UnitPlan { unit, ..UnitPlan::default() };
            for (k, c) in self.connections.iter().enumerate().filter(|(_, c)| c.to.unit == unit) {
                if c.from.ty != Type::Real {
                    p.discrete.push(k);
                    continue;
                }
                let group = match p.sources.iter().position(|g| g.unit == c.from.unit) {
                    Some(g) => g,
                    None => {
                        p.sources.push(Gather { unit: c.from.unit, ..Gather::default() });
                        p.sources.len() - 1
                    }
                };
                let g = &mut p.sources[group];
                g.vrs.push(c.from.vr);
                g.slots.push(p.set_vrs.len());
                g.connections.push(k);
                p.set_vrs.push(c.to.vr);
            }
            for (k, input) in self.inputs.iter().enumerate().filter(|(_, i)| i.to.unit == unit) {
                if input.to.ty != Type::Real {
                    p.discrete_external.push(k);
                    continue;
                }
                p.external.push((k, p.set_vrs.len()));
                p.set_vrs.push(input.to.vr);
            }
            p.values = vec![0.0; p.set_vrs.len()];
            units.push(p);
        }
        let mut recorded: Vec<Gather> = Vec::new();
        for (k, v) in self.recorded.iter().enumerate().filter(|(_, v)| v.ty == Type::Real) {
            let group = match recorded.iter().position(|g| g.unit == v.unit) {
                Some(g) => g,
                None => {
                    recorded.push(Gather { unit: v.unit, ..Gather::default() });
                    recorded.len() - 1
                }
            };
            recorded[group].vrs.push(v.vr);
            recorded[group].slots.push(k);
        }
        Plan { units, recorded, buffer: Vec::new(), snapshot: vec![0.0; self.connections.len()] }
    }

    /// Sets every unit's inputs for time t, unit by unit in the plan's order, so a
    /// unit's feedthrough outputs are read only after its own inputs are set. One
    /// fmi2GetReal per source unit and one fmi2SetReal per unit.
    fn propagate(&mut self, plan: &mut Plan, t: f64) -> Result<()> {
        if self.jacobi {
            // Every source value before any input is set.
            for p in &plan.units {
                for &k in &p.discrete {
                    plan.snapshot[k] = read_value(&mut self.units, &self.connections[k].from)?;
                }
                for g in &p.sources {
                    plan.buffer.resize(g.vrs.len(), 0.0);
                    self.instance(g.unit).get_real(&g.vrs, &mut plan.buffer)?;
                    for (&k, &x) in g.connections.iter().zip(&plan.buffer) {
                        plan.snapshot[k] = x;
                    }
                }
            }
        }
        for p in &mut plan.units {
            for g in &p.sources {
                if self.jacobi {
                    for (&slot, &k) in g.slots.iter().zip(&g.connections) {
                        p.values[slot] = plan.snapshot[k];
                    }
                } else {
                    plan.buffer.resize(g.vrs.len(), 0.0);
                    self.instance(g.unit).get_real(&g.vrs, &mut plan.buffer)?;
                    for (&slot, &x) in g.slots.iter().zip(&plan.buffer) {
                        p.values[slot] = x;
                    }
                }
            }
            for &(k, slot) in &p.external {
                p.values[slot] = self.input_value(k, t)?;
            }
            if !p.set_vrs.is_empty() {
                let unit = p.unit;
                self.instance(unit).set_real(&p.set_vrs, &p.values)?;
            }
            for &k in &p.discrete {
                let c = &self.connections[k];
                let value = if self.jacobi { plan.snapshot[k] } else { read_value(&mut self.units, &c.from)? };
                set_discrete(&mut self.units, &c.to, value)?;
            }
            for &k in &p.discrete_external {
                let value = self.input_value(k, t)?;
                let to = &self.inputs[k].to;
                // A signal gives any number; an Integer or Boolean input takes only its own
                // values, never a silently rounded one.
                let in_range = match to.ty {
                    Type::Boolean => value == 0.0 || value == 1.0,
                    _ => value.fract() == 0.0 && value.abs() <= i32::MAX as f64,
                };
                if !in_range {
                    let wanted =
                        if to.ty == Type::Boolean { "a boolean (true, false, 1 or 0)" } else { "a whole number" };
                    return Err(Error::new(format!("input {} at t = {t} is {value}, not {wanted}", to.name)));
                }
                set_discrete(&mut self.units, to, value)?;
            }
        }
        Ok(())
    }

    /// External input k at time t, which must be finite.
    fn input_value(&mut self, k: usize, t: f64) -> Result<f64> {
        let input = &mut self.inputs[k];
        let value = input.signal.at(t).map_err(|e| Error::new(format!("input {} at t = {t}: {e}", input.to.name)))?;
        if !value.is_finite() {
            return Err(Error::new(format!("input {} at t = {t} is {value}", input.to.name)));
        }
        Ok(value)
    }

    fn record_row(&mut self, plan: &mut Plan, trial: &mut Trial, t: f64) -> Result<()> {
        trial.time.push(t);
        for g in &plan.recorded {
            plan.buffer.resize(g.vrs.len(), 0.0);
            self.instance(g.unit).get_real(&g.vrs, &mut plan.buffer)?;
            for (&k, &x) in g.slots.iter().zip(&plan.buffer) {
                trial.columns[k].push(x);
            }
        }
        for k in 0..self.recorded.len() {
            if self.recorded[k].ty != Type::Real {
                trial.columns[k].push(read_value(&mut self.units, &self.recorded[k])?);
            }
        }
        Ok(())
    }

    /// Runs one trial from start to stop and keeps its results. Every instance is
    /// terminated at the end (so an FMU that persists at terminate, like a learning
    /// controller, writes); after an error the instances are reset instead, and the
    /// failed trial writes nothing.
    pub fn run_trial(&mut self) -> Result<&Trial> {
        self.initialize()?;
        self.step_until(self.stop)?;
        self.finish()
    }

    /// Starts a trial: instantiates or resets every unit, applies the script's values,
    /// initializes, and records the first row.
    pub fn initialize(&mut self) -> Result<()> {
        if self.running.is_some() {
            return Err(Error::new("a trial is running already: finish it first"));
        }
        if self.variable_step.is_some() {
            if let Some(u) = self.units.iter().find(|u| {
                !u.fmu
                    .description
                    .co_simulation
                    .as_ref()
                    .is_some_and(|cs| cs.can_handle_variable_communication_step_size)
            }) {
                return Err(Error::new(format!(
                    "'{}' cannot handle variable communication steps (canHandleVariableCommunicationStepSize is false)",
                    u.name
                )));
            }
        }
        let order = self.evaluation_order()?;
        let mut plan = self.plan(&order);
        let outcome = (|| {
            self.prepare()?;
            self.propagate(&mut plan, self.start)?;
            for &u in &order {
                self.instance(u).exit_initialization_mode()?;
            }
            let mut trial = Trial {
                names: self.recorded.iter().map(|v| v.name.clone()).collect(),
                time: Vec::new(),
                columns: vec![Vec::new(); self.recorded.len()],
            };
            self.propagate(&mut plan, self.start)?;
            self.record_row(&mut plan, &mut trial, self.start)?;
            Ok(trial)
        })();
        match outcome {
            Ok(trial) => {
                let steps = ((self.stop - self.start) / self.step).round() as usize;
                self.running = Some(Running { plan, order, trial, step: 0, steps, time: self.start });
                Ok(())
            }
            Err(e) => Err(self.abort(e)),
        }
    }

    /// Time of the running trial, if one runs.
    pub fn time(&self) -> Option<f64> {
        self.running.as_ref().map(|r| r.time)
    }

    /// The communication point after the running one, or None at stop. Fixed steps:
    /// start + i·h (no accumulated drift), the last exactly stop. Variable steps:
    /// t + h(t), clipped to stop.
    fn next_point(&mut self, run: &Running) -> Result<Option<f64>> {
        if run.time >= self.stop {
            return Ok(None);
        }
        let next = match self.variable_step.as_mut() {
            None if run.step + 1 >= run.steps => self.stop,
            None => self.start + (run.step + 1) as f64 * self.step,
            Some(h) => {
                let h = h(run.time)?;
                if !(h.is_finite() && h > 0.0) {
                    return Err(Error::new(format!("the step function gave h = {h} at t = {}", run.time)));
                }
                let next = run.time + h;
                // Do not leave a sliver before stop.
                if next >= self.stop - 1e-9 * h {
                    self.stop
                } else {
                    next
                }
            }
        };
        Ok(Some(next))
    }

    /// Steps the running trial up to time `t` (at most to stop).
    pub fn step_until(&mut self, t: f64) -> Result<()> {
        let mut run = self.running.take().ok_or_else(|| Error::new("no trial is running: initialize first"))?;
        let tolerance = 1e-9 * self.step;
        let outcome = (|| {
            loop {
                let now = run.time;
                let Some(next) = self.next_point(&run)? else { break };
                if next > t + tolerance {
                    break;
                }
                for k in 0..run.order.len() {
                    let u = run.order[k];
                    self.instance(u).do_step(now, next - now)?;
                }
                self.propagate(&mut run.plan, next)?;
                run.step += 1;
                run.time = next;
                let last = next >= self.stop;
                if run.step % self.decimation == 0 || last {
                    self.record_row(&mut run.plan, &mut run.trial, next)?;
                }
                if let Some(p) = self.progress.as_mut() {
                    // By time, so variable steps report truthfully too.
                    let total = 1000;
                    p((((next - self.start) / (self.stop - self.start)) * total as f64) as usize, total);
                }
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
    pub fn finish(&mut self) -> Result<&Trial> {
        let run = self.running.take().ok_or_else(|| Error::new("no trial is running"))?;
        for k in 0..self.units.len() {
            if let Err(e) = self.instance(k).terminate() {
                return Err(self.abort(e));
            }
        }
        self.trials.push(run.trial);
        Ok(self.trials.last().unwrap())
    }

    /// After an error: resets every instance so the system can run again, and drops
    /// the trial in progress.
    fn abort(&mut self, e: Error) -> Error {
        self.running = None;
        for u in &mut self.units {
            if let Some(inst) = u.instance.as_mut() {
                let _ = inst.reset();
            }
        }
        e
    }

    /// Saves every instance's FMU state and the trial's progress; returns a handle.
    pub fn save_state(&mut self) -> Result<usize> {
        let run = self.running.as_ref().ok_or_else(|| Error::new("save_state needs a running trial"))?;
        let (step, time, rows) = (run.step, run.time, run.trial.time.len());
        let mut states = Vec::with_capacity(self.units.len());
        for k in 0..self.units.len() {
            states.push(self.instance(k).get_state()?);
        }
        self.saved.push(Some(Saved { states, step, time, rows }));
        Ok(self.saved.len() - 1)
    }

    /// Returns the running trial to a saved state: every instance's FMU state, the
    /// step, and the recorded rows up to then.
    pub fn restore_state(&mut self, handle: usize) -> Result<()> {
        let saved = self
            .saved
            .get(handle)
            .and_then(Option::as_ref)
            .ok_or_else(|| Error::new(format!("no saved state {handle}")))?;
        let (states, step, time, rows) = (saved.states.clone(), saved.step, saved.time, saved.rows);
        if self.running.is_none() {
            return Err(Error::new("restore_state needs a running trial"));
        }
        for (k, state) in states.into_iter().enumerate() {
            self.instance(k).set_state(state)?;
        }
        let run = self.running.as_mut().unwrap();
        run.step = step;
        run.time = time;
        run.trial.time.truncate(rows);
        run.trial.columns.iter_mut().for_each(|c| c.truncate(rows));
        Ok(())
    }
}

impl Drop for System {
    /// FMU states belong to their instances: free them before the instances go.
    fn drop(&mut self) {
        for saved in self.saved.drain(..).flatten() {
            for (k, state) in saved.states.into_iter().enumerate() {
                if let Some(inst) = self.units[k].instance.as_mut() {
                    let _ = inst.free_state(state);
                }
            }
        }
    }
}

/// A trial in progress.
struct Running {
    plan: Plan,
    order: Vec<usize>,
    trial: Trial,
    step: usize,
    steps: usize,
    /// The current communication point.
    time: f64,
}

/// FMU states of every unit, with the trial's progress when they were taken.
struct Saved {
    states: Vec<fmi2_import::binary::FmuState>,
    step: usize,
    time: f64,
    rows: usize,
}

fn value_type(v: &Value) -> &'static str {
    match v {
        Value::Real(_) => "a number",
        Value::Integer(_) => "an integer",
        Value::Boolean(_) => "a boolean",
        Value::String(_) => "a string",
    }
}

/// Converts a script value to the variable's type where that loses nothing.

// Free functions over the units, so that a caller can keep the system's connections,
// inputs or recorded variables borrowed (no copy of a variable per step).

fn instance_of(units: &mut [Unit], unit: usize) -> &mut Instance {
    units[unit].instance.as_mut().expect("instantiated before use")
}

/// A value of any type but String, as f64.
fn read_value(units: &mut [Unit], v: &VarRef) -> Result<f64> {
    let inst = instance_of(units, v.unit);
    match v.ty {
        Type::Real => {
            let mut x = [0.0];
            inst.get_real(&[v.vr], &mut x)?;
            Ok(x[0])
        }
        Type::Integer | Type::Enumeration => {
            let mut x = [0];
            inst.get_integer(&[v.vr], &mut x)?;
            Ok(x[0] as f64)
        }
        Type::Boolean => {
            let mut x = [false];
            inst.get_boolean(&[v.vr], &mut x)?;
            Ok(x[0] as i32 as f64)
        }
        Type::String => Err(Error::new(format!("'{}' is a String and cannot be recorded as a number", v.name))),
    }
}

/// Sets an Integer or Boolean input from a value carried as a number.
fn set_discrete(units: &mut [Unit], to: &VarRef, value: f64) -> Result<()> {
    let inst = instance_of(units, to.unit);
    match to.ty {
        Type::Boolean => inst.set_boolean(&[to.vr], &[value != 0.0]),
        _ => inst.set_integer(&[to.vr], &[value as i32]),
    }
}

fn coerce(v: &Value, ty: Type) -> Option<Value> {
    match (v, ty) {
        (Value::Real(x), Type::Real) => Some(Value::Real(*x)),
        (Value::Integer(x), Type::Real) => Some(Value::Real(*x as f64)),
        (Value::Integer(x), Type::Integer | Type::Enumeration) => Some(Value::Integer(*x)),
        (Value::Real(x), Type::Integer | Type::Enumeration) if x.fract() == 0.0 && x.abs() < 2.0e9 => {
            Some(Value::Integer(*x as i32))
        }
        (Value::Boolean(b), Type::Boolean) => Some(Value::Boolean(*b)),
        (Value::String(s), Type::String) => Some(Value::String(s.clone())),
        _ => None,
    }
}
