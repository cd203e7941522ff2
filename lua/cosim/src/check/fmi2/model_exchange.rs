//! Scenarios of the Model Exchange interface (FMI 2.0 §3): a normal run that a
//! master's solver would make, and the state machine's forbidden calls.

use super::subject::Subject;
use crate::check::channel::{probe, report, verdict};
use crate::check::{Checked, Outcome};
use fmi_import::binary::Status;
use fmi_import::instance::Instance;

/// Rounds of fmi2NewDiscreteStates a converging event iteration may take.
const MAX_ROUNDS: usize = 100;

/// The event iteration: Ok(rounds) once converged, Err(why) if it does not or the
/// FMU asks to terminate.
pub(super) fn iterate(inst: &mut Instance) -> fmi_import::Result<Result<usize, String>> {
    for round in 1..=MAX_ROUNDS {
        let info = inst.new_discrete_states()?;
        if info.terminate_simulation {
            return Ok(Err(format!("the FMU asked to terminate in round {round}")));
        }
        if !info.new_discrete_states_needed {
            return Ok(Ok(round));
        }
    }
    Ok(Err(format!("newDiscreteStatesNeeded still true after {MAX_ROUNDS} rounds")))
}

/// The first value that is not a finite number, named.
fn not_finite(what: &str, values: &[f64], t: f64) -> Option<String> {
    values.iter().position(|v| !v.is_finite()).map(|i| format!("{what}[{i}] = {} at t = {t}", values[i]))
}

/// A master's run: instantiate, the initial state read in Initialization Mode, the
/// event iteration, then forward Euler over 20 steps with the event indicators read,
/// fmi2CompletedIntegratorStep called (unless declared not needed) and the events it
/// asks for handled, then terminate.
pub(super) fn me_normal_run(s: &Subject) -> Checked {
    let md = s.md();
    let nx = md.derivatives.len();
    let nz = md.number_of_event_indicators.unwrap_or(0) as usize;
    let step_needed = !md.model_exchange.as_ref().is_some_and(|me| me.completed_integrator_step_not_needed);
    let mut inst = s.instantiate("me")?;
    let mut vector_problems = Vec::new();
    let mut nominals = vec![f64::NAN; nx];
    match inst.get_nominals_of_continuous_states(&mut nominals) {
        Ok(()) if nominals.iter().all(|n| n.is_finite() && *n > 0.0) => {}
        Ok(()) => vector_problems.push(format!("nominals {nominals:?} are not all positive and finite")),
        Err(e) => vector_problems.push(format!("fmi2GetNominalsOfContinuousStates(nx = {nx}): {e}")),
    }
    inst.setup_experiment(None, 0.0, Some(s.stop))?;
    inst.enter_initialization_mode()?;
    let mut x = vec![0.0; nx];
    if let Err(e) = inst.get_continuous_states(&mut x) {
        vector_problems.push(format!("fmi2GetContinuousStates(nx = {nx}) in Initialization Mode: {e}"));
    }
    inst.exit_initialization_mode()?;
    let mut iteration = match iterate(&mut inst)? {
        Ok(rounds) => Ok(format!("the initial one converged in {rounds} round(s)")),
        Err(why) => {
            verdict("me_event_iteration", false, &format!("the initial event iteration: {why}"));
            return Ok(());
        }
    };
    inst.enter_continuous_time_mode()?;
    let (mut dx, mut z) = (vec![0.0; nx], vec![0.0; nz]);
    let (h, steps) = (s.step, 20);
    let mut infinite = None;
    let mut events = 0;
    for i in 0..steps {
        let t = i as f64 * h;
        inst.set_time(t)?;
        let read = inst.get_continuous_states(&mut x).and_then(|()| inst.get_derivatives(&mut dx));
        if let Err(e) = read {
            vector_problems.push(format!("at t = {t}: {e}"));
            break;
        }
        if let Err(e) = inst.get_event_indicators(&mut z) {
            vector_problems.push(format!("fmi2GetEventIndicators(nz = {nz}) at t = {t}: {e}"));
            break;
        }
        infinite = infinite
            .or_else(|| not_finite("x", &x, t))
            .or_else(|| not_finite("der(x)", &dx, t))
            .or_else(|| not_finite("z", &z, t));
        for (x, dx) in x.iter_mut().zip(&dx) {
            *x += h * dx;
        }
        inst.set_time(t + h)?;
        inst.set_continuous_states(&x)?;
        let (enter, terminate) = if step_needed { inst.completed_integrator_step()? } else { (false, false) };
        if terminate {
            break;
        }
        if enter {
            events += 1;
            inst.enter_event_mode()?;
            if let Err(why) = iterate(&mut inst)? {
                iteration = Err(format!("at t = {}: {why}", t + h));
                break;
            }
            inst.enter_continuous_time_mode()?;
        }
    }
    match &iteration {
        Ok(detail) => verdict("me_event_iteration", true, &format!("{detail}; {events} step event(s) converged")),
        Err(why) => verdict("me_event_iteration", false, why),
    }
    verdict(
        "me_state_vectors",
        vector_problems.is_empty(),
        &if vector_problems.is_empty() {
            format!("nx = {nx} states, derivatives and nominals, nz = {nz} event indicators")
        } else {
            vector_problems.join("; ")
        },
    );
    verdict("me_finite", infinite.is_none(), &infinite.unwrap_or_else(|| format!("{steps} Euler steps of {h} s")));
    inst.terminate()?;
    report("me_normal_run", Outcome::Pass, "completed");
    Ok(())
}

/// Where a probe puts a fresh instance before its call.
#[derive(Clone, Copy)]
enum Mode {
    Instantiated,
    Initialization,
    Event,
    ContinuousTime,
    Terminated,
}

impl Mode {
    fn name(self) -> &'static str {
        match self {
            Mode::Instantiated => "Instantiated",
            Mode::Initialization => "Initialization Mode",
            Mode::Event => "Event Mode",
            Mode::ContinuousTime => "Continuous-Time Mode",
            Mode::Terminated => "Terminated",
        }
    }
}

/// The calls §3.2.3's state machine does not allow, in each of its states, each in a
/// fresh instance (an FMU that wrongly accepts one would leave the next probe in an
/// unknown state).
pub(super) fn me_calling_sequence(s: &Subject) -> Checked {
    type Call = fn(&mut Instance, usize) -> fmi_import::Result<()>;
    let derivatives: Call = |inst, nx| inst.get_derivatives(&mut vec![0.0; nx]);
    let set_states: Call = |inst, nx| inst.set_continuous_states(&vec![0.0; nx]);
    let new_discrete_states: Call = |inst, _| inst.new_discrete_states().map(drop);
    let completed_step: Call = |inst, _| inst.completed_integrator_step().map(drop);
    let enter_event_mode: Call = |inst, _| inst.enter_event_mode();
    let enter_continuous: Call = |inst, _| inst.enter_continuous_time_mode();
    let set_time: Call = |inst, _| inst.set_time(0.0);
    let probes: [(Mode, &str, Call); 12] = [
        (Mode::Instantiated, "fmi2GetDerivatives", derivatives),
        (Mode::Instantiated, "fmi2SetContinuousStates", set_states),
        (Mode::Instantiated, "fmi2EnterEventMode", enter_event_mode),
        (Mode::Instantiated, "fmi2NewDiscreteStates", new_discrete_states),
        (Mode::Initialization, "fmi2GetDerivatives", derivatives),
        (Mode::Initialization, "fmi2SetTime", set_time),
        (Mode::Event, "fmi2SetContinuousStates", set_states),
        (Mode::Event, "fmi2CompletedIntegratorStep", completed_step),
        (Mode::ContinuousTime, "fmi2NewDiscreteStates", new_discrete_states),
        (Mode::ContinuousTime, "fmi2EnterContinuousTimeMode", enter_continuous),
        (Mode::Terminated, "fmi2SetContinuousStates", set_states),
        (Mode::Terminated, "fmi2EnterEventMode", enter_event_mode),
    ];
    let nx = s.md().derivatives.len();
    let (mut accepted, mut probed) = (Vec::new(), 0);
    for (index, (mode, function, call)) in probes.into_iter().enumerate() {
        let what = format!("{function} in {}", mode.name());
        if !probe("me_calling_sequence", index, &what) {
            continue;
        }
        probed += 1;
        let mut inst = s.instantiate("sequence")?;
        if !matches!(mode, Mode::Instantiated) {
            inst.setup_experiment(None, 0.0, None)?;
            inst.enter_initialization_mode()?;
        }
        if matches!(mode, Mode::Event | Mode::ContinuousTime | Mode::Terminated) {
            inst.exit_initialization_mode()?;
            if let Err(why) = iterate(&mut inst)? {
                return Err(fmi_import::Error::new(format!("the initial event iteration: {why}")));
            }
        }
        if matches!(mode, Mode::ContinuousTime | Mode::Terminated) {
            inst.enter_continuous_time_mode()?;
        }
        if matches!(mode, Mode::Terminated) {
            inst.terminate()?;
        }
        match call(&mut inst, nx) {
            Ok(()) => accepted.push(format!("{what} returned fmi2OK")),
            Err(e) if matches!(e.status(), Some(Status::Error | Status::Fatal | Status::Discard)) => {}
            Err(e) => accepted.push(format!("{what}: {e}")),
        }
    }
    if probed > 0 {
        verdict(
            "me_calling_sequence",
            accepted.is_empty(),
            &if accepted.is_empty() { format!("{probed} calls refused") } else { accepted.join("; ") },
        );
    }
    Ok(())
}
