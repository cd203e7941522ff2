//! Scenarios of the Model Exchange interface, the same in FMI 2.0 (§3) and 3.0 (§3):
//! a normal run that a master's solver would make, and the state machine's forbidden
//! calls (a few differ between the versions, said where).

use super::channel::{probe, report, verdict};
use super::subject::{refused_call, Subject};
use super::{Checked, Outcome};
use fmi_import::instance::{Instance, Iteration};

/// Rounds of the event iteration a converging event iteration may take.
const MAX_ROUNDS: usize = 100;

/// The event iteration (fmi2NewDiscreteStates, fmi3UpdateDiscreteStates): Ok(rounds)
/// once converged, Err(why) if it does not or the FMU asks to terminate.
pub(super) fn iterate(inst: &mut Instance) -> fmi_import::Result<Result<usize, String>> {
    Ok(match inst.event_iteration(MAX_ROUNDS, |_| {})? {
        Iteration::Converged { rounds } => Ok(rounds),
        Iteration::TerminationRequested { round } => Err(format!("the FMU asked to terminate in round {round}")),
        Iteration::NotConverged { rounds } => Err(format!("newDiscreteStatesNeeded still true after {rounds} rounds")),
    })
}

/// The first value that is not a finite number, named.
fn not_finite(what: &str, values: &[f64], t: f64) -> Option<String> {
    values.iter().position(|v| !v.is_finite()).map(|i| format!("{what}[{i}] = {} at t = {t}", values[i]))
}

/// A master's run: instantiate, the nominals and the initial state read, the event
/// iteration, then forward Euler over 20 steps with the event indicators read,
/// CompletedIntegratorStep called (unless declared not needed) and the events it asks
/// for handled, then terminate.
pub(super) fn me_normal_run(s: &Subject) -> Checked {
    let md = s.md();
    let Some(nx) = md.continuous_states() else {
        let why = "the size of a continuous-state array cannot be told from the modelDescription";
        report("me_state_vectors", Outcome::Fail, why);
        for id in ["me_event_iteration", "me_finite", "me_normal_run"] {
            report(id, Outcome::Skip, &format!("not run: {why}"));
        }
        return Ok(());
    };
    let nz = md.number_of_event_indicators.unwrap_or(0) as usize;
    let step_needed = !md.model_exchange.as_ref().is_some_and(|me| me.completed_integrator_step_not_needed);
    let name = |fmi2, fmi3| s.named(fmi2, fmi3);
    let mut inst = s.instantiate("me")?;
    let mut vector_problems = Vec::new();
    let mut nominals = vec![f64::NAN; nx];
    let mut read_nominals = |inst: &mut Instance, problems: &mut Vec<String>| {
        let function = name("fmi2GetNominalsOfContinuousStates", "fmi3GetNominalsOfContinuousStates");
        match inst.get_nominals_of_continuous_states(&mut nominals) {
            Ok(()) if nominals.iter().all(|n| n.is_finite() && *n > 0.0) => {}
            Ok(()) => problems.push(format!("nominals {nominals:?} are not all positive and finite")),
            Err(e) => problems.push(format!("{function}(nx = {nx}): {e}")),
        }
    };
    // FMI 2.0 allows the nominals in Instantiated, FMI 3.0 from Initialization Mode on.
    if !s.fmi3() {
        read_nominals(&mut inst, &mut vector_problems);
    }
    inst.setup_experiment(None, 0.0, Some(s.stop))?;
    inst.enter_initialization_mode()?;
    if s.fmi3() {
        read_nominals(&mut inst, &mut vector_problems);
        // FMI 3.0 has the FMU count its states and indicators (§3.2.1); they must be
        // the description's.
        match inst.sizes3() {
            Ok(counted) if counted == (nx, nz) => {}
            Ok((x, z)) => vector_problems.push(format!(
                "fmi3GetNumberOfContinuousStates = {x}, fmi3GetNumberOfEventIndicators = {z}; the modelDescription \
                 gives {nx} continuous states and {nz} event indicators (the elements of its \
                 ContinuousStateDerivatives and EventIndicators)"
            )),
            Err(e) => vector_problems.push(e.to_string()),
        }
    }
    let mut x = vec![0.0; nx];
    if let Err(e) = inst.get_continuous_states(&mut x) {
        vector_problems.push(format!(
            "{}(nx = {nx}) in Initialization Mode: {e}",
            name("fmi2GetContinuousStates", "fmi3GetContinuousStates")
        ));
    }
    inst.exit_initialization_mode()?;
    let mut iteration = match iterate(&mut inst)? {
        Ok(rounds) => Ok(format!("the initial one converged in {rounds} round(s)")),
        Err(why) => {
            // Nothing to integrate: every check of the scenario says so.
            let why = format!("the initial event iteration: {why}");
            verdict("me_event_iteration", false, &why);
            report("me_state_vectors", Outcome::Skip, &format!("not reached: {why}"));
            report("me_finite", Outcome::Skip, &format!("not reached: {why}"));
            report("me_normal_run", Outcome::Fail, &why);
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
            vector_problems.push(format!(
                "{}(nz = {nz}) at t = {t}: {e}",
                name("fmi2GetEventIndicators", "fmi3GetEventIndicators")
            ));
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

/// The calls the state machine (FMI 2.0 §3.2.3, FMI 3.0 §3.2) does not allow, in each
/// of its states, each in a fresh instance (an FMU that wrongly accepts one would
/// leave the next probe in an unknown state).
pub(super) fn me_calling_sequence(s: &Subject) -> Checked {
    type Call = fn(&mut Instance, usize) -> fmi_import::Result<()>;
    let derivatives: Call = |inst, nx| inst.get_derivatives(&mut vec![0.0; nx]);
    let set_states: Call = |inst, nx| inst.set_continuous_states(&vec![0.0; nx]);
    let new_discrete_states: Call = |inst, _| inst.new_discrete_states().map(drop);
    let completed_step: Call = |inst, _| inst.completed_integrator_step().map(drop);
    let enter_event_mode: Call = |inst, _| inst.enter_event_mode();
    let enter_continuous: Call = |inst, _| inst.enter_continuous_time_mode();
    let set_time: Call = |inst, _| inst.set_time(0.0);
    let get_derivatives = s.named("fmi2GetDerivatives", "fmi3GetContinuousStateDerivatives");
    let set_continuous_states = s.named("fmi2SetContinuousStates", "fmi3SetContinuousStates");
    let enter = s.named("fmi2EnterEventMode", "fmi3EnterEventMode");
    let discrete = s.named("fmi2NewDiscreteStates", "fmi3UpdateDiscreteStates");
    let probes: Vec<(Mode, &str, Call)> = [
        (Mode::Instantiated, get_derivatives, derivatives),
        (Mode::Instantiated, set_continuous_states, set_states),
        (Mode::Instantiated, enter, enter_event_mode),
        (Mode::Instantiated, discrete, new_discrete_states),
        // FMI 3.0 allows the derivatives in Initialization Mode.
        (Mode::Initialization, get_derivatives, derivatives),
        (Mode::Initialization, s.named("fmi2SetTime", "fmi3SetTime"), set_time),
        (Mode::Event, set_continuous_states, set_states),
        (Mode::Event, s.named("fmi2CompletedIntegratorStep", "fmi3CompletedIntegratorStep"), completed_step),
        (Mode::ContinuousTime, discrete, new_discrete_states),
        (Mode::ContinuousTime, s.named("fmi2EnterContinuousTimeMode", "fmi3EnterContinuousTimeMode"), enter_continuous),
        (Mode::Terminated, set_continuous_states, set_states),
        (Mode::Terminated, enter, enter_event_mode),
    ]
    .into_iter()
    .filter(|(mode, function, _)| !(s.fmi3() && matches!(mode, Mode::Initialization) && *function == get_derivatives))
    .collect();
    let nx = s.md().continuous_states().unwrap_or(0);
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
            Ok(()) => accepted
                .push(format!("{what} was accepted ({})", s.named("fmi2OK or fmi2Warning", "fmi3OK or fmi3Warning"))),
            refused if refused_call(&refused) => {}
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
