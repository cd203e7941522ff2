//! The stepping algorithm: the evaluation order from the connections and the FMUs'
//! ModelStructure, the batched calls that carry values along the connections at a
//! communication point (Gauss–Seidel, or Jacobi with one step of delay), and the
//! communication points themselves. Free functions and plain data over units and
//! connections, so execution, observers and manipulators do not import each other.

use super::carried::{read_number, representable, set_number, wanted};
use super::manipulator::Changes;
use super::unit::{Unit, VarRef};
use fmi_import::description::{Causality, ModelDescription};
use fmi_import::units::Linear;
use fmi_import::{Error, Result};

/// An output connected to an input, through what the connection does to the value.
pub struct Connection {
    pub from: VarRef,
    pub to: VarRef,
    pub transform: Transform,
}

/// What a connection does to a value on its way: nothing, a linear map (a unit
/// conversion, SSP's LinearTransformation, or both composed), or a table of values
/// (SSP's Boolean, Integer and Enumeration mappings: a value not in it passes unchanged).
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Transform {
    #[default]
    Identity,
    Linear(Linear),
    Map(Vec<(f64, f64)>),
}

impl Transform {
    pub fn apply(&self, x: f64) -> f64 {
        match self {
            Transform::Identity => x,
            Transform::Linear(l) => l.apply(x),
            Transform::Map(entries) => entries.iter().find(|(s, _)| *s == x).map_or(x, |&(_, t)| t),
        }
    }

    /// `self` after `first` (as a value passes `first`, then `self`).
    pub fn after(&self, first: &Transform) -> Result<Transform> {
        Ok(match (first, self) {
            (Transform::Identity, t) | (t, Transform::Identity) => t.clone(),
            (Transform::Linear(a), Transform::Linear(b)) => Transform::Linear(b.after(a)),
            (Transform::Map(a), Transform::Map(_)) => {
                // Every source the first maps, then what the second makes of the result; then
                // the second's own entries for values the first passes unchanged.
                let mut entries: Vec<(f64, f64)> = a.iter().map(|&(s, t)| (s, self.apply(t))).collect();
                if let Transform::Map(b) = self {
                    entries.extend(b.iter().filter(|(s, _)| !a.iter().any(|(x, _)| x == s)).copied());
                }
                Transform::Map(entries)
            }
            _ => return Err(Error::new("a linear transformation and a mapping cannot act on one value")),
        })
    }
}

/// The communication step: one size, or a function of the communication point t.
pub enum StepSize {
    Fixed(f64),
    Variable(Box<dyn FnMut(f64) -> Result<f64>>),
}

/// A communication point of a trial: how many steps of the grid were taken to reach
/// it (points added at input events do not count), and when.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Point {
    pub steps_taken: usize,
    pub time: f64,
}

/// The next communication point, with the overshoot of a requested time that still
/// counts as reaching it.
pub struct Next {
    pub at: Point,
    pub tolerance: f64,
}

/// The grid of a trial: communication points from `start` to `stop`, no step longer
/// than h.
pub struct Grid {
    pub start: f64,
    pub stop: f64,
    step: StepSize,
    /// With a fixed step, worked out for each trial: the number of steps, and the
    /// last point (stop, or the last whole step before it).
    fixed_steps: usize,
    end: f64,
}

impl Grid {
    pub fn new(start: f64, stop: f64, step: StepSize) -> Grid {
        Grid { start, stop, step, fixed_steps: 0, end: stop }
    }

    pub fn step(&self) -> &StepSize {
        &self.step
    }

    pub fn is_variable(&self) -> bool {
        matches!(self.step, StepSize::Variable(_))
    }

    /// Where the trial ends: stop, or with a fixed step that does not divide the span
    /// and units that cannot take a shorter last step, the last whole step before it.
    pub fn end(&self) -> f64 {
        self.end
    }

    /// Before a trial: when stop − start is not a whole number of fixed steps, the
    /// last step is shorter if every unit can vary its step (`can_vary`), and
    /// otherwise the trial ends at the last whole step, with the returned warning.
    pub fn prepare(&mut self, can_vary: bool) -> Option<String> {
        let StepSize::Fixed(h) = self.step else {
            self.end = self.stop;
            return None;
        };
        let exact = (self.stop - self.start) / h;
        let whole = exact.round();
        if (exact - whole).abs() <= 1e-9 * whole.max(1.0) {
            (self.fixed_steps, self.end) = (whole as usize, self.stop);
            return None;
        }
        let full = exact.floor();
        if can_vary {
            (self.fixed_steps, self.end) = (full as usize + 1, self.stop);
            None
        } else {
            (self.fixed_steps, self.end) = (full as usize, self.start + full * h);
            Some(format!(
                "stop - start = {} is not a whole number of steps of {h} s and not every FMU can take a shorter \
                 last step (canHandleVariableCommunicationStepSize); the trial ends at t = {}",
                self.stop - self.start,
                self.end
            ))
        }
    }

    /// The point after `now`; None at the end. Fixed steps: start + i·h (no
    /// accumulated drift), the last exactly the end. Variable steps: t + h(t), clipped
    /// to stop. An `event` before that point becomes a point of its own.
    pub fn next(&mut self, now: Point, event: Option<f64>) -> Result<Option<Next>> {
        if now.time >= self.end || (!self.is_variable() && now.steps_taken >= self.fixed_steps) {
            return Ok(None);
        }
        let (next, h) = match &mut self.step {
            StepSize::Fixed(h) => {
                let next = if now.steps_taken + 1 >= self.fixed_steps {
                    self.end
                } else {
                    self.start + (now.steps_taken + 1) as f64 * *h
                };
                (next, *h)
            }
            StepSize::Variable(step) => {
                let h = step(now.time)?;
                if !(h.is_finite() && h > 0.0) {
                    return Err(Error::new(format!("the step function gave h = {h} at t = {}", now.time)));
                }
                // Do not leave a sliver before stop.
                let next = if now.time + h >= self.stop - 1e-9 * h { self.stop } else { now.time + h };
                (next, h)
            }
        };
        let tolerance = 1e-9 * h;
        Ok(Some(match event.filter(|&e| e > now.time + tolerance && e < next - tolerance) {
            Some(e) => Next { at: Point { steps_taken: now.steps_taken, time: e }, tolerance },
            None => Next { at: Point { steps_taken: now.steps_taken + 1, time: next }, tolerance },
        }))
    }
}

/// Whether output `v` of its unit depends directly on one of the unit's inputs
/// (ModelStructure/Outputs; a missing `dependencies` attribute means it may).
pub fn feeds_through(md: &ModelDescription, v: &VarRef) -> bool {
    let Some(u) = md.outputs.iter().find(|u| u.index == v.index + 1) else { return true };
    match &u.dependencies {
        None => md.variables.iter().any(|w| w.causality == Causality::Input),
        Some(deps) => deps.iter().any(|&d| md.variables[d - 1].causality == Causality::Input),
    }
}

/// Units in an order where every unit comes after the units whose feedthrough
/// outputs it reads; an algebraic loop is an error naming its connections. Jacobi
/// stepping reads every output before any input is set, so any order serves.
pub fn evaluation_order(units: &[Box<dyn Unit>], connections: &[Connection], jacobi: bool) -> Result<Vec<usize>> {
    let n = units.len();
    let edges: Vec<&Connection> = if jacobi {
        Vec::new()
    } else {
        connections.iter().filter(|c| feeds_through(units[c.from.unit].description(), &c.from)).collect()
    };
    let mut indegree = vec![0usize; n];
    for c in &edges {
        indegree[c.to.unit] += 1;
    }
    let mut ready: Vec<usize> = (0..n).filter(|&u| indegree[u] == 0).rev().collect();
    let mut order = Vec::with_capacity(n);
    while let Some(u) = ready.pop() {
        order.push(u);
        for c in edges.iter().filter(|c| c.from.unit == u) {
            indegree[c.to.unit] -= 1;
            if indegree[c.to.unit] == 0 {
                ready.push(c.to.unit);
            }
        }
    }
    if order.len() < n {
        let looped: Vec<String> = edges
            .iter()
            .filter(|c| indegree[c.from.unit] > 0 && indegree[c.to.unit] > 0)
            .map(|c| format!("{} -> {}", c.from.name, c.to.name))
            .collect();
        return Err(Error::new(format!(
            "algebraic loop through direct feedthrough: {}; break it, or use Jacobi stepping",
            looped.join(", ")
        )));
    }
    Ok(order)
}

/// Values gathered from one source unit with one call: its value references, and
/// where each value goes (a slot of the consumer's input batch, or a column).
#[derive(Default)]
pub struct Gather {
    pub unit: usize,
    pub vrs: Vec<u32>,
    pub slots: Vec<usize>,
    /// The connection each value belongs to.
    connections: Vec<usize>,
    /// Read before any input at the point is set: outputs that do not depend on
    /// inputs (and, with Jacobi stepping, every output).
    early: bool,
}

impl Gather {
    /// Groups Real variables by unit and timing (`early`), one gather each, in
    /// first-seen order; each variable's slot is its position in `variables`.
    pub fn by_unit<'a>(variables: impl Iterator<Item = (usize, &'a VarRef, bool)>) -> Vec<Gather> {
        let mut gathers: Vec<Gather> = Vec::new();
        for (slot, v, early) in variables {
            let g = group(&mut gathers, v.unit, early);
            g.vrs.push(v.vr);
            g.slots.push(slot);
        }
        gathers
    }

    pub fn early(&self) -> bool {
        self.early
    }
}

/// Whether a variable's value at a point is fixed before the point's inputs are set:
/// an output that depends on no input.
pub fn independent_of_inputs(md: &ModelDescription, v: &VarRef) -> bool {
    md.variables[v.index].causality == Causality::Output && !feeds_through(md, v)
}

/// The gather of `unit` with the given timing, added if there is none yet.
fn group(gathers: &mut Vec<Gather>, unit: usize, early: bool) -> &mut Gather {
    let k = match gathers.iter().position(|g| g.unit == unit && g.early == early) {
        Some(k) => k,
        None => {
            gathers.push(Gather { unit, early, ..Gather::default() });
            gathers.len() - 1
        }
    };
    &mut gathers[k]
}

/// A manipulator's target, by manipulator and position in its targets.
#[derive(Clone, Copy)]
struct Target {
    manipulator: usize,
    index: usize,
}

/// One unit's inputs at a communication point: gathered from its sources and the
/// manipulators' changes, then set with one call.
#[derive(Default)]
struct UnitPlan {
    unit: usize,
    sources: Vec<Gather>,
    /// Manipulated Real inputs and their slots in the batch.
    manipulated: Vec<(Target, usize)>,
    /// Integer and Boolean connections (with their timing, as for a gather) and
    /// manipulated inputs, set one by one.
    discrete: Vec<(usize, bool)>,
    discrete_manipulated: Vec<(Target, VarRef)>,
    set_vrs: Vec<u32>,
    values: Vec<f64>,
}

/// The batched calls of one communication point, worked out once per trial.
pub struct Plan {
    units: Vec<UnitPlan>,
    buffer: Vec<f64>,
    snapshot: Vec<f64>,
    /// For the slow path, when a manipulator leaves some of its Real targets alone.
    partial_vrs: Vec<u32>,
    partial_values: Vec<f64>,
}

impl Plan {
    /// `targets[m]`: the variables manipulator m may change. Outputs that do not
    /// depend on inputs (ModelStructure) are read before any input at a point is set,
    /// feedthrough outputs after their own unit's inputs: a compliant FMU gives the
    /// same values either way, and one whose outputs move when inputs are set gives
    /// what fmpy reads. Jacobi stepping reads every output first.
    pub fn new(
        order: &[usize],
        units: &[Box<dyn Unit>],
        connections: &[Connection],
        targets: &[&[VarRef]],
        jacobi: bool,
    ) -> Plan {
        let mut plans = Vec::new();
        for &unit in order {
            let mut p = UnitPlan { unit, ..UnitPlan::default() };
            for (k, c) in connections.iter().enumerate().filter(|(_, c)| c.to.unit == unit) {
                let early = jacobi || !feeds_through(units[c.from.unit].description(), &c.from);
                // Scalar Reals go in batches; everything else value by value.
                if !(c.from.is_scalar_real() && c.to.is_scalar_real()) {
                    p.discrete.push((k, early));
                    continue;
                }
                let g = group(&mut p.sources, c.from.unit, early);
                g.vrs.push(c.from.vr);
                g.slots.push(p.set_vrs.len());
                g.connections.push(k);
                p.set_vrs.push(c.to.vr);
            }
            for (manipulator, variables) in targets.iter().enumerate() {
                for (index, v) in variables.iter().enumerate().filter(|(_, v)| v.unit == unit) {
                    let target = Target { manipulator, index };
                    if v.is_scalar_real() {
                        p.manipulated.push((target, p.set_vrs.len()));
                        p.set_vrs.push(v.vr);
                    } else {
                        p.discrete_manipulated.push((target, v.clone()));
                    }
                }
            }
            p.values = vec![0.0; p.set_vrs.len()];
            plans.push(p);
        }
        Plan {
            units: plans,
            buffer: Vec::new(),
            snapshot: vec![0.0; connections.len()],
            partial_vrs: Vec::new(),
            partial_values: Vec::new(),
        }
    }

    /// Sets every unit's inputs for time t, unit by unit in the plan's order, so a
    /// unit's feedthrough outputs are read only after its own inputs are set. One
    /// fmi2GetReal per source unit and one fmi2SetReal per unit.
    pub fn propagate(
        &mut self,
        units: &mut [Box<dyn Unit>],
        connections: &[Connection],
        changes: &[Changes],
        t: f64,
    ) -> Result<()> {
        // What does not depend on any input, before any input is set.
        for p in &self.units {
            for &(k, _) in p.discrete.iter().filter(|(_, early)| *early) {
                let c = &connections[k];
                self.snapshot[k] = c.transform.apply(read_number(&mut *units[c.from.unit], &c.from)?);
            }
            for g in p.sources.iter().filter(|g| g.early) {
                self.buffer.resize(g.vrs.len(), 0.0);
                units[g.unit].get_real(&g.vrs, &mut self.buffer)?;
                for (&k, &x) in g.connections.iter().zip(&self.buffer) {
                    self.snapshot[k] = connections[k].transform.apply(x);
                }
            }
        }
        for p in &mut self.units {
            for g in &p.sources {
                if g.early {
                    for (&slot, &k) in g.slots.iter().zip(&g.connections) {
                        p.values[slot] = self.snapshot[k];
                    }
                } else {
                    self.buffer.resize(g.vrs.len(), 0.0);
                    units[g.unit].get_real(&g.vrs, &mut self.buffer)?;
                    for ((&slot, &k), &x) in g.slots.iter().zip(&g.connections).zip(&self.buffer) {
                        p.values[slot] = connections[k].transform.apply(x);
                    }
                }
            }
            let mut all_changed = true;
            for &(target, slot) in &p.manipulated {
                match changes[target.manipulator].get(target.index) {
                    Some(x) => p.values[slot] = x,
                    None => all_changed = false,
                }
            }
            let unit = &mut *units[p.unit];
            if all_changed {
                if !p.set_vrs.is_empty() {
                    unit.set_real(&p.set_vrs, &p.values)?;
                }
            } else {
                // Only what a manipulator changed: an input it leaves alone keeps its value.
                let untouched: Vec<usize> = p
                    .manipulated
                    .iter()
                    .filter(|(target, _)| changes[target.manipulator].get(target.index).is_none())
                    .map(|&(_, slot)| slot)
                    .collect();
                self.partial_vrs.clear();
                self.partial_values.clear();
                for (slot, (&vr, &x)) in p.set_vrs.iter().zip(&p.values).enumerate() {
                    if !untouched.contains(&slot) {
                        self.partial_vrs.push(vr);
                        self.partial_values.push(x);
                    }
                }
                if !self.partial_vrs.is_empty() {
                    unit.set_real(&self.partial_vrs, &self.partial_values)?;
                }
            }
            for &(k, early) in &p.discrete {
                let c = &connections[k];
                let value = if early {
                    self.snapshot[k]
                } else {
                    c.transform.apply(read_number(&mut *units[c.from.unit], &c.from)?)
                };
                set_number(&mut *units[c.to.unit], &c.to, value)?;
            }
            for (target, to) in &p.discrete_manipulated {
                let Some(value) = changes[target.manipulator].get(target.index) else { continue };
                // A signal gives any number; an integer or Boolean input takes only its own
                // values, never a silently rounded one.
                if !representable(to.ty, value) {
                    return Err(Error::new(format!("input {} at t = {t} is {value}, not {}", to.name, wanted(to.ty))));
                }
                set_number(&mut *units[to.unit], to, value)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod transform_tests {
    use super::Transform;
    use fmi_import::units::Linear;

    #[test]
    fn a_mapping_changes_the_values_it_lists_and_passes_the_others() {
        // SSP's BooleanMappingTransformation true → false (an inverter left partial).
        let map = Transform::Map(vec![(1.0, 0.0)]);
        assert_eq!((map.apply(1.0), map.apply(0.0)), (0.0, 0.0));
        let integers = Transform::Map(vec![(1.0, 10.0), (2.0, 20.0)]);
        assert_eq!([1.0, 2.0, 3.0].map(|x| integers.apply(x)), [10.0, 20.0, 3.0]);
    }

    #[test]
    fn composed_transformations_act_as_one_after_the_other() {
        let (first, second) =
            (Transform::Map(vec![(1.0, 2.0), (5.0, 6.0)]), Transform::Map(vec![(2.0, 3.0), (7.0, 8.0)]));
        let both = second.after(&first).unwrap();
        for x in [1.0, 2.0, 5.0, 7.0, 9.0] {
            assert_eq!(both.apply(x), second.apply(first.apply(x)), "x = {x}");
        }
        let (a, b) = (Linear { factor: 3.0, offset: 0.5 }, Linear { factor: 2.0, offset: 1.0 });
        let linear = Transform::Linear(b).after(&Transform::Linear(a)).unwrap();
        assert_eq!(linear.apply(4.0), 2.0 * (3.0 * 4.0 + 0.5) + 1.0);
        assert_eq!(Transform::Identity.after(&first).unwrap(), first);
        assert!(Transform::Linear(a).after(&first).is_err(), "a number is not both mapped and scaled");
    }
}
