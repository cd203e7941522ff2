//! What the engine drives: a [`Unit`] is one simulator with a modelDescription, stepped
//! from communication point to communication point. [`FmuUnit`] is an imported FMU's
//! instance, Co-Simulation (the FMU steps itself) or Model Exchange (the unit
//! integrates it with a solver of the master's, [`Integration`]); the tests'
//! in-process mock is another, so ordering, Jacobi delay, observers and manipulators
//! are tested without building FMUs.

use fmi_import::description::{Causality, ModelDescription, Type, Validation, Variability};
use fmi_import::instance::{CoSimulationModes, Instance, Iteration};
use fmi_import::{Error, Fmu, Interface, Result};
use std::collections::HashSet;

/// A saved state of one unit: an index into the unit's own list of states.
pub type StateHandle = usize;

/// How a communication step ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepEnd {
    Completed,
    /// The unit asks to end the run (fmi2DoStep returned fmi2Discard and
    /// fmi2GetBooleanStatus(fmi2Terminated) is true), having reached `reached` in the
    /// step (fmi2LastSuccessfulTime), if it says and that is past the step's start.
    TerminationRequested {
        reached: Option<f64>,
    },
    /// A unit that stops at events (Model Exchange, or FMI 3.0 Co-Simulation in Event
    /// Mode) stopped at `at` (at most the step's end) before an event: its values there
    /// are the ones before it, and `complete_event` handles it.
    Event {
        at: f64,
    },
    /// An FMI 3.0 Co-Simulation unit run alone returned early, at `at` before the
    /// step's end, without an event: the run goes on from there.
    ReturnedEarly {
        at: f64,
    },
}

/// The tolerance fmi2SetupExperiment passes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tolerance {
    /// The unit's DefaultExperiment tolerance, if it declares one (as fmpy does).
    FromModel,
    Given(f64),
    /// No tolerance (toleranceDefined = false).
    Off,
}

/// One simulator, as the engine sees it. Calls come in the standard's order:
/// `prepare` (instantiate or reset), settings, `setup`, inputs,
/// `exit_initialization`, then `do_step` and value access, then `terminate`.
pub trait Unit {
    fn name(&self) -> &str;
    fn description(&self) -> &ModelDescription;
    /// The FMU file the unit runs and how (what an SSP of the system names); None for
    /// a unit that is no FMU.
    fn source(&self) -> Option<(&std::path::Path, Interface)> {
        None
    }
    /// Whether the unit has an instance, i.e. a trial has started once.
    fn is_instantiated(&self) -> bool;
    /// The first time: instantiate; afterwards: fmi2Reset.
    fn prepare(&mut self) -> Result<()>;
    /// fmi2SetupExperiment (FMI 3.0: what fmi3EnterInitializationMode will pass).
    fn setup(&mut self, start: f64, stop: f64, tolerance: Tolerance) -> Result<()>;
    fn enter_initialization(&mut self) -> Result<()>;
    fn exit_initialization(&mut self) -> Result<()>;
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepEnd>;
    fn terminate(&mut self) -> Result<()>;
    /// fmi2Reset after an error, so the system can run again.
    fn reset(&mut self) -> Result<()>;
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<()>;
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<()>;
    fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> Result<()>;
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<()>;
    fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> Result<()>;
    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<()>;
    fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>>;
    fn set_string(&mut self, vr: &[u32], values: &[&str]) -> Result<()>;
    /// FMI 3.0's numeric types (and Booleans as 0 and 1) in their own C types, carried
    /// as numbers: `out` holds every element of the variables named (nValues). A value a
    /// 64-bit float does not hold exactly is an error, never a rounded number. Units
    /// without FMI 3.0's types refuse.
    fn get_numbers(&mut self, ty: Type, _vr: &[u32], _out: &mut [f64]) -> Result<()> {
        Err(Error::new(format!("{}: no {} variables", self.name(), ty.name())))
    }
    /// As [`Unit::get_numbers`]; a number the type does not hold is an error.
    fn set_numbers(&mut self, ty: Type, _vr: &[u32], _values: &[f64]) -> Result<()> {
        Err(Error::new(format!("{}: no {} variables", self.name(), ty.name())))
    }
    /// FMI 3.0 Binary values, `n_values` of them.
    fn get_binary(&mut self, _vr: &[u32], _n_values: usize) -> Result<Vec<Vec<u8>>> {
        Err(Error::new(format!("{}: no Binary variables", self.name())))
    }
    fn set_binary(&mut self, _vr: &[u32], _values: &[&[u8]]) -> Result<()> {
        Err(Error::new(format!("{}: no Binary variables", self.name())))
    }
    fn save_state(&mut self) -> Result<StateHandle>;
    /// Returns to a saved state; the state stays saved (it may be restored again).
    fn restore_state(&mut self, state: StateHandle) -> Result<()>;
    /// Whether communication steps may differ in length: a Co-Simulation FMU says so
    /// (canHandleVariableCommunicationStepSize); the master integrates Model Exchange.
    fn can_vary_step(&self) -> bool {
        declares_variable_steps(self.description())
    }
    /// Whether `do_step` ends at each event, before handling it (for one unit run
    /// alone, whose rows at events a master records, as fmpy does); otherwise
    /// events are handled inside the step. Model Exchange units have events, and FMI
    /// 3.0 Co-Simulation units in Event Mode.
    fn stop_at_events(&mut self, _on: bool) {}
    /// Handles the event a step ended before (`StepEnd::Event`): Completed, or
    /// TerminationRequested if the unit asks to end the run there.
    fn complete_event(&mut self) -> Result<StepEnd> {
        Ok(StepEnd::Completed)
    }
}

/// Rounds an event iteration may take (a model whose discrete states never settle
/// would otherwise hang the run).
const MAX_EVENT_ROUNDS: usize = 1000;

/// Whether an event iteration let the run go on: true once converged, false if the FMU
/// asked to end the run; one that did not converge is an error.
fn settled(instance: &Instance, iterated: Iteration) -> Result<bool> {
    match iterated {
        Iteration::Converged { .. } => Ok(true),
        Iteration::TerminationRequested { .. } => Ok(false),
        Iteration::NotConverged { rounds } => Err(Error::new(format!(
            "{}: the event iteration asked for more rounds after {rounds} (discrete states that never settle)",
            instance.name
        ))),
    }
}

/// FMI 3.0 Co-Simulation's Event Mode (entered first if `enter`): the event iteration,
/// then Step Mode. False if the FMU asks to end the run.
fn co_simulation_event(instance: &mut Instance, enter: bool) -> Result<bool> {
    if enter {
        instance.enter_event_mode()?;
    }
    let iterated = instance.event_iteration(MAX_EVENT_ROUNDS, |_| {})?;
    if !settled(instance, iterated)? {
        return Ok(false);
    }
    instance.enter_step_mode()?;
    Ok(true)
}

/// canHandleVariableCommunicationStepSize.
fn declares_variable_steps(md: &ModelDescription) -> bool {
    md.co_simulation.as_ref().is_some_and(|cs| cs.can_handle_variable_communication_step_size)
}

/// A variable of one unit, resolved: a scalar, or one element of an FMI 3.0 array.
#[derive(Debug, Clone, PartialEq)]
pub struct VarRef {
    pub unit: usize,
    /// 0-based position in the unit's variable list.
    pub index: usize,
    pub vr: u32,
    pub ty: Type,
    /// "instance.variable", or "instance.variable[i,j]" for an element, as the script names it.
    pub name: String,
    /// For an array's element: which one, and how many the array holds.
    pub element: Option<Element>,
}

/// One element of an array: its 0-based position in the row-major order FMI 3.0's
/// getters and setters use, and the array's number of elements.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Element {
    pub position: usize,
    pub count: usize,
}

impl VarRef {
    /// A scalar Real (Float64): the engine reads and sets these in batches.
    pub fn is_scalar_real(&self) -> bool {
        self.ty == Type::Real && self.element.is_none()
    }
}

/// How a unit runs its FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integration {
    /// Co-Simulation: the FMU integrates itself in its doStep; FMI 3.0's Event Mode and
    /// early return if asked for.
    CoSimulation(CoSimulationModes),
    /// Model Exchange, integrated between communication points by the master.
    ModelExchange(Solver),
}

/// The master's solvers for Model Exchange units.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// fmpy's forward Euler: one step per communication step (shortened to a time
    /// event), state events seen by a sign change of an indicator at a step's end.
    Euler,
    /// Variable-order, variable-step BDF (diffsol's, the method of fmpy's CVode) with
    /// a Newton iteration on a difference-quotient Jacobian, state events located
    /// by root finding on the event indicators; relative tolerance from the script
    /// or the DefaultExperiment (else 1e-5), absolute tolerances that times each
    /// state's nominal, as fmpy does.
    Bdf,
}

impl Solver {
    pub const ALL: [Solver; 2] = [Solver::Euler, Solver::Bdf];

    pub fn name(self) -> &'static str {
        match self {
            Solver::Euler => "euler",
            Solver::Bdf => "bdf",
        }
    }

    pub fn from_name(name: &str) -> Option<Solver> {
        Solver::ALL.into_iter().find(|s| s.name() == name)
    }
}

impl Integration {
    /// From the script's or the command line's words: `interface` "cs" (the default)
    /// or "me", and for "me" a `solver`.
    /// The `interface`, `solver` and (Co-Simulation only) FMI 3.0 `modes` a script or
    /// the command line names.
    pub fn parse(interface: Option<&str>, solver: Option<&str>, modes: CoSimulationModes) -> Result<Integration> {
        let solvers = || Solver::ALL.map(|s| format!("\"{}\"", s.name())).join(", ");
        match (interface.unwrap_or("cs"), solver) {
            ("cs", None) => Ok(Integration::CoSimulation(modes)),
            ("cs", Some(s)) => Err(Error::new(format!(
                "solver \"{s}\" is for Model Exchange (interface \"me\"); a Co-Simulation FMU integrates itself"
            ))),
            ("me", _) if modes != CoSimulationModes::default() => {
                Err(Error::new("Event Mode and early return are options of Co-Simulation (interface \"cs\")"))
            }
            ("me", Some(s)) => Solver::from_name(s)
                .map(Integration::ModelExchange)
                .ok_or_else(|| Error::new(format!("solver \"{s}\" is unknown: use one of {}", solvers()))),
            ("me", None) => Err(Error::new(format!("interface \"me\" needs a solver: one of {}", solvers()))),
            (other, _) => Err(Error::new(format!("interface \"{other}\" is unknown: use \"cs\" or \"me\""))),
        }
    }

    fn interface(self) -> Interface {
        match self {
            Integration::CoSimulation(_) => Interface::CoSimulation,
            Integration::ModelExchange(_) => Interface::ModelExchange,
        }
    }
}

/// Where a Model Exchange unit stands between the solver's steps (from the end of
/// initialization on: before it, the instance takes every value as set).
#[derive(Clone)]
struct Integrator {
    solver: Solver,
    /// The adaptive solver's relative tolerance.
    rtol: f64,
    /// Continuous states, their derivatives, event indicators and the indicators
    /// before the last step (fmpy's arrays).
    x: Vec<f64>,
    dx: Vec<f64>,
    z: Vec<f64>,
    previous_z: Vec<f64>,
    /// The states' nominals as the adaptive solver last read them; None until it
    /// does, and again after an event that says they changed.
    nominals: Option<Vec<f64>>,
    next_event_time: Option<f64>,
    /// A value set in Continuous-Time Mode that only Event Mode takes: the unit is
    /// in Event Mode until the next step begins.
    in_event_mode: bool,
    /// End a step at an event before handling it (`StepEnd::Event`).
    stop_at_events: bool,
    /// The adaptive solver's state at the end of the last step, and whether a value
    /// was set since (a discontinuity the solver must start afresh from).
    history: Option<BdfHistory>,
    inputs_changed: bool,
    statistics: Statistics,
    /// Where a step ended before an event that `complete_event` has not handled yet.
    pending_event: Option<f64>,
    needs_completed_integrator_step: bool,
    /// Value references a master may set in Continuous-Time Mode: continuous inputs.
    continuous_inputs: HashSet<u32>,
}

/// What a Model Exchange unit's solver did in a trial, printed at its end when the
/// environment variable COSIM_SOLVER_STATISTICS is set.
#[derive(Clone, Copy, Debug, Default)]
struct Statistics {
    /// fmi2GetDerivatives calls, and how many of them formed Jacobians.
    derivatives: u64,
    for_jacobians: u64,
    /// BDF segments begun without the previous step's history.
    restarts: u64,
}

/// fmpy's relative tolerance for Model Exchange when neither the caller nor the
/// DefaultExperiment gives one.
const DEFAULT_SOLVER_TOLERANCE: f64 = 1e-5;

/// math.isclose with its defaults (rel_tol 1e-9), as fmpy compares times.
fn isclose(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

impl Integrator {
    fn new(md: &ModelDescription, solver: Solver, rtol: f64) -> Integrator {
        // open_as refuses a Model Exchange unit whose state count the description hides.
        let nx = md.continuous_states().unwrap_or(0);
        let nz = md.number_of_event_indicators.unwrap_or(0) as usize;
        let continuous_inputs = md
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input && v.variability == Variability::Continuous)
            .map(|v| v.value_reference)
            .collect();
        Integrator {
            solver,
            rtol,
            x: vec![0.0; nx],
            dx: vec![0.0; nx],
            z: vec![0.0; nz],
            previous_z: vec![0.0; nz],
            nominals: None,
            next_event_time: None,
            in_event_mode: false,
            stop_at_events: false,
            history: None,
            inputs_changed: false,
            statistics: Statistics::default(),
            pending_event: None,
            needs_completed_integrator_step: !md
                .model_exchange
                .as_ref()
                .is_some_and(|me| me.completed_integrator_step_not_needed),
            continuous_inputs,
        }
    }

    /// fmi2NewDiscreteStates until the FMU needs no more rounds; false if it asks
    /// to terminate. The instance is in Event Mode.
    fn iterate_events(&mut self, instance: &mut Instance) -> Result<bool> {
        let (mut next_event_time, mut nominals_changed) = (None, false);
        let iterated = instance.event_iteration(MAX_EVENT_ROUNDS, |info| {
            next_event_time = info.next_event_time;
            nominals_changed |= info.nominals_changed;
        })?;
        self.next_event_time = next_event_time;
        if nominals_changed {
            self.nominals = None;
        }
        settled(instance, iterated)
    }

    fn start(&mut self, instance: &mut Instance) -> Result<()> {
        instance.exit_initialization_mode()?;
        if !self.iterate_events(instance)? {
            return Err(Error::new(format!(
                "{}: the model requested termination during the initial event update",
                instance.name
            )));
        }
        instance.enter_continuous_time_mode()?;
        instance.get_event_indicators(&mut self.z)
    }

    /// Integrates from `t` to `t + h`, handling the events on the way.
    fn step(&mut self, instance: &mut Instance, t: f64, h: f64) -> Result<StepEnd> {
        if self.in_event_mode {
            self.in_event_mode = false;
            if !self.iterate_events(instance)? {
                return Ok(StepEnd::TerminationRequested { reached: None });
            }
            instance.enter_continuous_time_mode()?;
        }
        let target = t + h;
        let mut time = t;
        loop {
            let mut next = target;
            if let Some(event) = self.next_event_time.filter(|&e| e < next && !isclose(e, next)) {
                next = event;
            }
            let (next, state_event) = match self.solver {
                Solver::Euler => (next, self.euler(instance, time, next)?),
                Solver::Bdf => self.bdf(instance, time, next)?,
            };
            // Where the solver stopped: BDF may stop short, at a state event.
            let time_event = self.next_event_time.is_some_and(|e| isclose(e, next));
            instance.set_time(next)?;
            let (step_event, terminate) = match self.needs_completed_integrator_step {
                true => instance.completed_integrator_step()?,
                false => (false, false),
            };
            if terminate {
                // As fmpy: the run ends without a row where the FMU asked.
                return Ok(StepEnd::TerminationRequested { reached: None });
            }
            if time_event || state_event || step_event {
                if self.stop_at_events {
                    self.pending_event = Some(next);
                    return Ok(StepEnd::Event { at: next });
                }
                if let end @ StepEnd::TerminationRequested { .. } = self.handle_event(instance, next)? {
                    return Ok(end);
                }
            }
            time = next;
            if isclose(time, target) {
                return Ok(StepEnd::Completed);
            }
        }
    }

    /// Event Mode, the event iteration, and back to Continuous-Time Mode.
    fn handle_event(&mut self, instance: &mut Instance, at: f64) -> Result<StepEnd> {
        self.pending_event = None;
        // The right-hand side may change at an event: the solver starts afresh.
        self.history = None;
        instance.enter_event_mode()?;
        if !self.iterate_events(instance)? {
            return Ok(StepEnd::TerminationRequested { reached: Some(at) });
        }
        instance.enter_continuous_time_mode()?;
        Ok(StepEnd::Completed)
    }

    /// fmpy's ForwardEuler.step: x += (t_next − t)·ẋ, then a state event where an
    /// indicator changes sign (from < 0 to ≥ 0, or from > 0 to ≤ 0).
    fn euler(&mut self, instance: &mut Instance, t: f64, next: f64) -> Result<bool> {
        instance.get_continuous_states(&mut self.x)?;
        instance.get_derivatives(&mut self.dx)?;
        self.statistics.derivatives += 1;
        let dt = next - t;
        for (x, dx) in self.x.iter_mut().zip(&self.dx) {
            *x += dt * dx;
        }
        instance.set_continuous_states(&self.x)?;
        self.read_indicators(instance)
    }

    /// Reads the event indicators, keeping the previous ones: whether one changed
    /// sign (fmpy's rule: from < 0 to ≥ 0, or from > 0 to ≤ 0).
    fn read_indicators(&mut self, instance: &mut Instance) -> Result<bool> {
        self.previous_z.copy_from_slice(&self.z);
        instance.get_event_indicators(&mut self.z)?;
        Ok(self
            .previous_z
            .iter()
            .zip(&self.z)
            .any(|(&before, &now)| (before < 0.0 && now >= 0.0) || (before > 0.0 && now <= 0.0)))
    }

    /// Integrates from `t` towards `stop` by BDF: to `stop`, or to the first state
    /// event on the way. Returns where it stopped (the states set there) and whether
    /// that is a state event.
    fn bdf(&mut self, instance: &mut Instance, t: f64, stop: f64) -> Result<(f64, bool)> {
        use diffsol::{NalgebraMat, OdeBuilder};
        let nx = self.x.len();
        let nz = self.z.len();
        instance.get_continuous_states(&mut self.x)?;
        if nx == 0 {
            // Nothing to integrate: only the indicators can change, with time.
            return self.bdf_without_states(instance, stop);
        }
        if self.nominals.is_none() {
            let mut nominals = vec![1.0; nx];
            instance.get_nominals_of_continuous_states(&mut nominals)?;
            self.nominals = Some(nominals);
        }
        let nominals = self.nominals.as_deref().expect("read above");
        let atol: Vec<f64> = nominals.iter().map(|n| self.rtol * n.abs()).collect();
        // The closures the solver calls cannot fail: the first error is kept, the
        // solver is fed NaN (and gives up), and the error is returned after.
        let fmu = std::cell::RefCell::new((instance, None::<Error>));
        let evaluate = |x: &[f64], t: f64, out: &mut [f64], indicators: bool| {
            let (instance, failed) = &mut *fmu.borrow_mut();
            if failed.is_some() {
                out.fill(f64::NAN);
                return;
            }
            let result = instance.set_time(t).and_then(|()| instance.set_continuous_states(x)).and_then(|()| {
                if indicators {
                    instance.get_event_indicators(out)
                } else {
                    instance.get_derivatives(out)
                }
            });
            if let Err(e) = result {
                *failed = Some(e);
                out.fill(f64::NAN);
            }
        };
        let (rhs_calls, jacobian_calls) = (std::cell::Cell::new(0u64), std::cell::Cell::new(0u64));
        let rhs = |x: &[f64], _p: &[f64], t: f64, dx: &mut [f64]| {
            rhs_calls.set(rhs_calls.get() + 1);
            evaluate(x, t, dx, false)
        };
        // J·v by a forward difference along v, the step scaled to the state. The
        // solver asks for J·v column by column at one point: f there is computed once.
        let base = std::cell::RefCell::new((f64::NAN, Vec::<f64>::new(), Vec::<f64>::new()));
        let jacobian_times = |x: &[f64], _p: &[f64], t: f64, v: &[f64], out: &mut [f64]| {
            let norm = v.iter().zip(nominals).map(|(v, n)| (v / n).powi(2)).sum::<f64>().sqrt();
            if norm == 0.0 {
                out.fill(0.0);
                return;
            }
            let mut base = base.borrow_mut();
            let (at, point, f) = &mut *base;
            if *at != t || point.as_slice() != x {
                (*at, *point) = (t, x.to_vec());
                f.resize(x.len(), 0.0);
                evaluate(x, t, f, false);
                jacobian_calls.set(jacobian_calls.get() + 1);
            }
            let eps = f64::EPSILON.sqrt() / norm;
            let moved: Vec<f64> = x.iter().zip(v).map(|(x, v)| x + eps * v).collect();
            evaluate(&moved, t, out, false);
            jacobian_calls.set(jacobian_calls.get() + 1);
            for (out, f) in out.iter_mut().zip(f.iter()) {
                *out = (*out - f) / eps;
            }
        };
        let start = self.x.clone();
        let builder = OdeBuilder::<NalgebraMat<f64>>::new()
            .t0(t)
            .h0(stop - t)
            .rtol(self.rtol)
            .atol(atol)
            .use_coloring(false)
            .rhs_implicit(rhs, jacobian_times)
            .init(move |_p: &[f64], _t: f64, y: &mut [f64]| y.copy_from_slice(&start), nx);
        let solver_error = |e: diffsol::DiffsolError| Error::new(format!("the BDF solver failed: {e}"));
        // The solver's history goes on from the last step where nothing else touched
        // the FMU (no input set, no event, the state where the solver left it): BDF
        // keeps its order and step, as CVode does between fmpy's output points.
        let history = self.history.take().filter(|h| {
            use diffsol::OdeSolverState;
            let state = h.as_ref();
            !self.inputs_changed && state.t == t && (0..nx).all(|i| state.y[i].to_bits() == self.x[i].to_bits())
        });
        self.inputs_changed = false;
        let continued = history.is_some();
        let outcome = if nz > 0 {
            let indicators = |x: &[f64], _p: &[f64], t: f64, z: &mut [f64]| evaluate(x, t, z, true);
            let problem = builder.root(indicators, nz).build().map_err(solver_error)?;
            advance(&problem, history, stop)
        } else {
            let problem = builder.build().map_err(solver_error)?;
            advance(&problem, history, stop)
        };
        let (instance, failed) = fmu.into_inner();
        if let Some(e) = failed {
            return Err(e);
        }
        let (reached, x, root, history) = outcome.map_err(solver_error)?;
        self.statistics.derivatives += rhs_calls.get() + jacobian_calls.get();
        self.statistics.for_jacobians += jacobian_calls.get();
        self.statistics.restarts += u64::from(!continued);
        self.history = history;
        self.x.copy_from_slice(&x);
        instance.set_time(reached)?;
        instance.set_continuous_states(&self.x)?;
        // The solver located its roots itself; the indicators are kept for the next step.
        self.read_indicators(instance)?;
        Ok((reached, root))
    }

    /// A model without continuous states: time alone moves its indicators, so the
    /// step goes to `stop` and a sign change there is the event (located to the step).
    fn bdf_without_states(&mut self, instance: &mut Instance, stop: f64) -> Result<(f64, bool)> {
        instance.set_time(stop)?;
        Ok((stop, self.read_indicators(instance)?))
    }

    /// Before a value is set in Continuous-Time Mode: Event Mode unless every
    /// variable set is a continuous input (FMI 2.0 §3.2.3).
    fn before_set(&mut self, instance: &mut Instance, vr: &[u32], real: bool) -> Result<()> {
        self.inputs_changed = true;
        let continuous = real && vr.iter().all(|r| self.continuous_inputs.contains(r));
        if !continuous && !self.in_event_mode {
            instance.enter_event_mode()?;
            self.in_event_mode = true;
        }
        Ok(())
    }
}

/// The BDF solver's own state: its history of differences, order and step.
type BdfHistory = diffsol::BdfState<diffsol::NalgebraVec<f64>>;

/// What `advance` gives: where the solver stopped, the state there, whether at a
/// root, and the history to go on from (none past a root: the solver stepped beyond).
type Advanced = (f64, Vec<f64>, bool, Option<BdfHistory>);

/// BDF until `stop` or a root, from `history` if given, else from the problem's
/// initial state.
fn advance<Eqn>(
    problem: &diffsol::OdeSolverProblem<Eqn>,
    history: Option<BdfHistory>,
    stop: f64,
) -> std::result::Result<Advanced, diffsol::DiffsolError>
where
    Eqn: diffsol::OdeEquationsImplicit<
        T = f64,
        V = diffsol::NalgebraVec<f64>,
        M = diffsol::NalgebraMat<f64>,
        C = diffsol::NalgebraContext,
    >,
{
    use diffsol::{NalgebraLU, OdeSolverMethod, OdeSolverStopReason, Vector};
    let mut solver = match history {
        Some(history) => problem.bdf_solver::<NalgebraLU<f64>>(history)?,
        None => problem.bdf::<NalgebraLU<f64>>()?,
    };
    solver.set_stop_time(stop)?;
    loop {
        match solver.step()? {
            OdeSolverStopReason::InternalTimestep => continue,
            OdeSolverStopReason::RootFound(t, _) => {
                let x = solver.interpolate(t)?;
                return Ok((t, x.clone_as_vec(), true, None));
            }
            OdeSolverStopReason::TstopReached => {
                let state = solver.state();
                let (t, x) = (state.t, state.y.clone_as_vec());
                return Ok((t, x, false, Some(solver.into_state())));
            }
        }
    }
}

/// An imported FMU and, once a trial has started, its instance.
pub struct FmuUnit {
    // Fields drop in order: the instance goes before its FMU's folder.
    instance: Option<Instance>,
    integration: Integration,
    /// For Model Exchange, once initialized.
    integrator: Option<Integrator>,
    /// The relative tolerance the adaptive solver takes: the one set up, else fmpy's 1e-5.
    solver_tolerance: f64,
    /// Steps end at events (`Unit::stop_at_events`): Model Exchange's, and FMI 3.0
    /// Co-Simulation's in Event Mode, or where it returns early.
    stops_at_events: bool,
    /// An FMI 3.0 Co-Simulation step ended before an event (at this time), which
    /// `complete_event` handles.
    pending_event: Option<f64>,
    /// Saved states by handle, with the integrator's own; None once freed with the
    /// instance they belonged to.
    states: Vec<Option<(fmi_import::instance::FmuState, Option<Integrator>)>>,
    fmu: Fmu,
    name: String,
    source: std::path::PathBuf,
    /// The FMU refused fmi2Reset: each trial gets a new instance in a freshly loaded
    /// library instead.
    no_reset: bool,
    /// Print what the FMU logs to stderr.
    pub echo_log: bool,
    /// The value references of an FMI 3.0 FMU's Enumerations: Int64 values, which the
    /// engine carries as Integers.
    int64: HashSet<u32>,
}

impl FmuUnit {
    /// Opens an FMU; with `Validation::Lenient`, harmless modelDescription problems
    /// are printed as warnings instead of refusing it (fmpy's validate=False).
    pub fn open(name: &str, path: &std::path::Path, validation: Validation) -> Result<FmuUnit> {
        Self::open_as(name, path, validation, Integration::CoSimulation(CoSimulationModes::default()))
    }

    /// As `open`, run through the given interface.
    pub fn open_as(
        name: &str,
        path: &std::path::Path,
        validation: Validation,
        integration: Integration,
    ) -> Result<FmuUnit> {
        Self::open_choosing(name, path, validation, |_| integration)
    }

    /// As `open_as`, the way to run it chosen from the modelDescription once it is read
    /// (the archive extracted and the library loaded once).
    pub fn open_choosing(
        name: &str,
        path: &std::path::Path,
        validation: Validation,
        choose: impl FnOnce(&ModelDescription) -> Integration,
    ) -> Result<FmuUnit> {
        let mut integration = None;
        let (fmu, warnings) = Fmu::open_choosing(path, validation, |md| {
            let chosen = choose(md);
            integration = Some(chosen);
            chosen.interface()
        })?;
        let integration = integration.expect("chosen while opening");
        for warning in warnings {
            eprintln!("cosim: warning: {warning} (validation relaxed)");
        }
        if !fmu.missing_functions().is_empty() {
            eprintln!(
                "cosim: warning: {}: the binary lacks {} of FMI 3.0's 75 functions ({}); it runs while none of them is called",
                path.display(),
                fmu.missing_functions().len(),
                fmu.missing_functions().join(", ")
            );
        }
        let md = &fmu.description;
        if matches!(integration, Integration::ModelExchange(_)) && md.continuous_states().is_none() {
            return Err(Error::new(format!(
                "{}: the size of a continuous-state array cannot be told from the modelDescription",
                path.display()
            )));
        }
        let int64 = md
            .variables
            .iter()
            .filter(|v| md.is_fmi3() && v.ty == Type::Enumeration)
            .map(|v| v.value_reference)
            .collect();
        Ok(FmuUnit {
            instance: None,
            integration,
            integrator: None,
            solver_tolerance: DEFAULT_SOLVER_TOLERANCE,
            stops_at_events: false,
            pending_event: None,
            states: Vec::new(),
            fmu,
            name: name.to_string(),
            source: path.to_path_buf(),
            no_reset: false,
            echo_log: true,
            int64,
        })
    }

    /// After an FMI 3.0 Co-Simulation step, with Event Mode or early return asked for:
    /// an event the FMU needs handled, or a step that ended early at lastSuccessfulTime.
    /// Run alone, the step ends there (and `complete_event` handles the event: a row
    /// before it and one after, as fmpy records them); in a system the event is handled
    /// at once, and an early return, which the other units cannot follow, is an error.
    fn after_step3(&mut self, t: f64, h: f64) -> Result<StepEnd> {
        let Integration::CoSimulation(modes) = self.integration else { return Ok(StepEnd::Completed) };
        let Some(step) = self.instance().last_step3() else { return Ok(StepEnd::Completed) };
        let event = modes.event_mode && step.event_handling_needed;
        let early = modes.early_return && step.early_return && step.last_successful_time < t + h;
        // An early return must get somewhere: at or before the step's start the run would
        // repeat the step for ever, or go back in time.
        if early && step.last_successful_time <= t {
            return Err(Error::new(format!(
                "{}: fmi3DoStep from t = {t} returned early at lastSuccessfulTime = {}, which is not past the \
                 step's start",
                self.name, step.last_successful_time
            )));
        }
        let at = if early { step.last_successful_time } else { t + h };
        match (event, early, self.stops_at_events) {
            (false, false, _) => Ok(StepEnd::Completed),
            (true, _, true) => {
                self.pending_event = Some(at);
                Ok(StepEnd::Event { at })
            }
            (false, true, true) => Ok(StepEnd::ReturnedEarly { at }),
            (_, true, false) => Err(Error::new(format!(
                "{}: fmi3DoStep returned early at t = {at}, before {}; a unit in a system cannot (early return \
                 is for a unit run alone, as by cosim simulate)",
                self.name,
                t + h
            ))),
            (true, false, false) => match co_simulation_event(self.instance(), true)? {
                true => Ok(StepEnd::Completed),
                false => Ok(StepEnd::TerminationRequested { reached: Some(at) }),
            },
        }
    }

    /// Before a value is set: a Model Exchange unit past initialization goes to
    /// Event Mode for what Continuous-Time Mode does not take.
    fn before_set(&mut self, vr: &[u32], real: bool) -> Result<()> {
        match (&mut self.integrator, &mut self.instance) {
            (Some(integrator), Some(instance)) => integrator.before_set(instance, vr, real),
            _ => Ok(()),
        }
    }

    fn instance(&mut self) -> &mut Instance {
        self.instance.as_mut().expect("the engine prepares a unit before any other call")
    }
}

impl Unit for FmuUnit {
    fn name(&self) -> &str {
        &self.name
    }

    fn source(&self) -> Option<(&std::path::Path, Interface)> {
        Some((&self.source, self.integration.interface()))
    }

    fn description(&self) -> &ModelDescription {
        &self.fmu.description
    }

    fn is_instantiated(&self) -> bool {
        self.instance.is_some()
    }

    fn prepare(&mut self) -> Result<()> {
        self.integrator = None;
        if !self.no_reset {
            if let Some(instance) = &mut self.instance {
                match instance.reset() {
                    Ok(()) => return Ok(()),
                    Err(e) => {
                        eprintln!(
                            "cosim: warning: {e}; {} gets a new instance in a freshly loaded library for each trial",
                            self.name
                        );
                        self.no_reset = true;
                    }
                }
            }
        }
        if self.instance.is_some() {
            self.free_instance();
            // A new instance in the same library is not always enough: some FMUs keep
            // process-wide state that only a fresh load clears.
            self.fmu.load_fresh_copy()?;
        }
        // As fmpy does: FMUs that read their resources are told where the folder is.
        let modes = match self.integration {
            Integration::CoSimulation(modes) => modes,
            Integration::ModelExchange(_) => CoSimulationModes::default(),
        };
        let declared = self.fmu.description.co_simulation.as_ref().is_some_and(|cs| cs.has_event_mode);
        if modes != CoSimulationModes::default() && !self.fmu.description.is_fmi3() {
            return Err(Error::new(format!(
                "{}: Event Mode and early return are FMI 3.0 Co-Simulation's; this is an FMI 2.0 FMU",
                self.name
            )));
        }
        if modes.event_mode && !declared {
            return Err(Error::new(format!("{}: the FMU does not offer Event Mode (hasEventMode)", self.name)));
        }
        let instance = Instance::of_fmu_with(&self.fmu, &self.name, false, self.echo_log, modes)?;
        self.instance = Some(instance);
        Ok(())
    }

    fn setup(&mut self, start: f64, stop: f64, tolerance: Tolerance) -> Result<()> {
        let tolerance = match tolerance {
            Tolerance::FromModel => self.fmu.description.default_experiment.as_ref().and_then(|d| d.tolerance),
            Tolerance::Given(x) => Some(x),
            Tolerance::Off => None,
        };
        self.solver_tolerance = tolerance.unwrap_or(DEFAULT_SOLVER_TOLERANCE);
        self.instance().setup_experiment(tolerance, start, Some(stop))
    }

    fn enter_initialization(&mut self) -> Result<()> {
        self.instance().enter_initialization_mode()
    }

    fn exit_initialization(&mut self) -> Result<()> {
        let solver = match self.integration {
            Integration::ModelExchange(solver) => solver,
            Integration::CoSimulation(modes) => {
                self.instance().exit_initialization_mode()?;
                // With Event Mode the FMU leaves initialization in Event Mode (FMI 3.0 §4.2).
                if modes.event_mode && !co_simulation_event(self.instance(), false)? {
                    return Err(Error::new(format!("{}: asked to end the run during initialization", self.name)));
                }
                return Ok(());
            }
        };
        let mut integrator = Integrator::new(&self.fmu.description, solver, self.solver_tolerance);
        integrator.stop_at_events = self.stops_at_events;
        integrator.start(self.instance.as_mut().expect("the engine prepares a unit before any other call"))?;
        self.integrator = Some(integrator);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<StepEnd> {
        let instance = self.instance.as_mut().expect("the engine prepares a unit before any other call");
        if let Some(integrator) = &mut self.integrator {
            return integrator.step(instance, t, h);
        }
        // FMI 2.0 asks to end the run by a Discard and fmi2Terminated; FMI 3.0 by
        // fmi3DoStep's terminateSimulation, with any status that lets the step count.
        let outcome = instance.do_step(t, h);
        match &outcome {
            Ok(_) if !instance.is_fmi3() => return Ok(StepEnd::Completed),
            Err(e) if e.status() != Some(fmi_import::binary::Status::Discard) => {
                return outcome.map(|_| StepEnd::Completed)
            }
            _ => {}
        }
        match instance.terminate_requested() {
            Ok(true) => {
                let reached = instance.last_successful_time().ok().filter(|&r| r > t && r <= t + h);
                Ok(StepEnd::TerminationRequested { reached })
            }
            // A Discard without a terminate request (or without an answer) stays an error.
            _ if outcome.is_err() => outcome.map(|_| StepEnd::Completed),
            _ => self.after_step3(t, h),
        }
    }

    fn terminate(&mut self) -> Result<()> {
        if let Some(integrator) = self.integrator.take() {
            if std::env::var_os("COSIM_SOLVER_STATISTICS").is_some() {
                let s = integrator.statistics;
                eprintln!(
                    "cosim: {} (Model Exchange, {}): {} derivative evaluations, {} of them for Jacobians, {} restarts",
                    self.name,
                    integrator.solver.name(),
                    s.derivatives,
                    s.for_jacobians,
                    s.restarts
                );
            }
        }
        self.instance().terminate()
    }

    fn reset(&mut self) -> Result<()> {
        self.integrator = None;
        self.instance.as_mut().map_or(Ok(()), Instance::reset)
    }

    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<()> {
        self.instance().get_real(vr, out)
    }

    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<()> {
        self.before_set(vr, true)?;
        self.instance().set_real(vr, values)
    }

    fn get_integer(&mut self, vr: &[u32], out: &mut [i32]) -> Result<()> {
        if !vr.iter().any(|r| self.int64.contains(r)) {
            return self.instance().get_integer(vr, out);
        }
        for (r, slot) in vr.iter().zip(out.iter_mut()) {
            if self.int64.contains(r) {
                let mut x = [0i64];
                self.instance().get3(&[*r], &mut x)?;
                *slot = i32::try_from(x[0]).map_err(|_| {
                    Error::new(format!("{}: the Enumeration value {} (vr {r}) exceeds an Integer", self.name, x[0]))
                })?;
            } else {
                self.instance().get_integer(std::slice::from_ref(r), std::slice::from_mut(slot))?;
            }
        }
        Ok(())
    }

    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<()> {
        self.before_set(vr, false)?;
        if !vr.iter().any(|r| self.int64.contains(r)) {
            return self.instance().set_integer(vr, values);
        }
        for (r, value) in vr.iter().zip(values) {
            if self.int64.contains(r) {
                self.instance().set3(&[*r], &[i64::from(*value)])?;
            } else {
                self.instance().set_integer(&[*r], &[*value])?;
            }
        }
        Ok(())
    }

    fn get_boolean(&mut self, vr: &[u32], out: &mut [bool]) -> Result<()> {
        self.instance().get_boolean(vr, out)
    }

    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<()> {
        self.before_set(vr, false)?;
        self.instance().set_boolean(vr, values)
    }

    fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>> {
        self.instance().get_string(vr)
    }

    fn set_string(&mut self, vr: &[u32], values: &[&str]) -> Result<()> {
        self.before_set(vr, false)?;
        self.instance().set_string(vr, values)
    }

    fn get_numbers(&mut self, ty: Type, vr: &[u32], out: &mut [f64]) -> Result<()> {
        let fmi3 = self.fmu.description.is_fmi3();
        super::carried::get_numbers(self.instance(), ty, fmi3, vr, out)
    }

    fn set_numbers(&mut self, ty: Type, vr: &[u32], values: &[f64]) -> Result<()> {
        self.before_set(vr, ty.is_float())?;
        let fmi3 = self.fmu.description.is_fmi3();
        super::carried::set_numbers(self.instance(), ty, fmi3, vr, values)
    }

    fn get_binary(&mut self, vr: &[u32], n_values: usize) -> Result<Vec<Vec<u8>>> {
        self.instance().get_binary(vr, n_values)
    }

    fn set_binary(&mut self, vr: &[u32], values: &[&[u8]]) -> Result<()> {
        self.before_set(vr, false)?;
        self.instance().set_binary(vr, values)
    }

    fn save_state(&mut self) -> Result<StateHandle> {
        let state = self.instance().get_state()?;
        self.states.push(Some((state, self.integrator.clone())));
        Ok(self.states.len() - 1)
    }

    fn can_vary_step(&self) -> bool {
        match self.integration {
            Integration::CoSimulation(_) => declares_variable_steps(&self.fmu.description),
            Integration::ModelExchange(_) => true,
        }
    }

    fn stop_at_events(&mut self, on: bool) {
        self.stops_at_events = on;
    }

    fn complete_event(&mut self) -> Result<StepEnd> {
        match (&mut self.integrator, &mut self.instance) {
            (Some(integrator), Some(instance)) => match integrator.pending_event {
                Some(at) => integrator.handle_event(instance, at),
                None => Ok(StepEnd::Completed),
            },
            (None, Some(instance)) => match self.pending_event.take() {
                Some(at) if !co_simulation_event(instance, true)? => {
                    Ok(StepEnd::TerminationRequested { reached: Some(at) })
                }
                _ => Ok(StepEnd::Completed),
            },
            _ => Ok(StepEnd::Completed),
        }
    }

    fn restore_state(&mut self, state: StateHandle) -> Result<()> {
        let saved = match self.states.get(state) {
            Some(Some(saved)) => saved,
            Some(None) => {
                return Err(Error::new(format!(
                    "{}: saved state {state} belonged to an instance that was freed (the FMU refused fmi2Reset)",
                    self.name
                )))
            }
            None => return Err(Error::new(format!("{}: no saved state {state}", self.name))),
        };
        let (state, integrator) = saved;
        self.instance.as_mut().expect("the engine prepares a unit before any other call").set_state(state)?;
        self.integrator = integrator.clone();
        Ok(())
    }
}

impl FmuUnit {
    /// Frees the instance, and with it the FMU states that belong to it.
    fn free_instance(&mut self) {
        self.states.iter_mut().for_each(|state| *state = None);
        self.instance = None;
    }
}

impl Drop for FmuUnit {
    fn drop(&mut self) {
        self.free_instance();
    }
}
