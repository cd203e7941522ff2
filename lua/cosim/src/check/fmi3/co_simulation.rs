//! FMI 3.0's Co-Simulation probes: the calls the state machine (§2.3, §4.2) does not
//! allow and illegal arguments, which FMI 3.0 requires refused with fmi3Error
//! (§2.2.4), each made raw, its status judged here.

use crate::check::channel::{probe, report, verdict};
use crate::check::co_simulation::{calling_sequence_of, ProbeInstances};
use crate::check::subject::{refused, Subject};
use crate::check::{Checked, Outcome};
use fmi3::Fmi3Status;
use fmi_import::binary3::Binary3;
use fmi_import::description::{Causality, Type};
use fmi_import::instance::Instance;

/// One call the calling-sequence check probes.
#[derive(Clone, Copy)]
enum Call {
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    DoStep,
    EnterEventMode,
    EnterStepMode,
    EnterContinuousTimeMode,
    GetOutputDerivatives,
}

/// What a probe gives when the library lacks the function: not a refusal, and named.
const NOT_EXPORTED: i32 = -1;

/// The forbidden calls in the four states a master passes through in order. The
/// instance is made with eventModeUsed = false, so fmi3EnterEventMode is never allowed
/// (§4.2: "must not be called") and fmi3EnterStepMode neither (it leaves Event Mode
/// only); calls FMI 3.0 allows in more states than FMI 2.0 did (gets and sets in
/// Terminated, say) are not probed.
const FORBIDDEN: [(&str, &[Call]); 4] = {
    use Call::*;
    [
        (
            "Instantiated",
            &[ExitInitializationMode, Terminate, DoStep, EnterEventMode, EnterStepMode, GetOutputDerivatives],
        ),
        (
            "Initialization Mode",
            &[EnterInitializationMode, Terminate, DoStep, EnterEventMode, EnterStepMode, GetOutputDerivatives],
        ),
        (
            "Step Mode",
            &[EnterInitializationMode, ExitInitializationMode, EnterEventMode, EnterStepMode, EnterContinuousTimeMode],
        ),
        (
            "Terminated",
            &[EnterInitializationMode, ExitInitializationMode, Terminate, DoStep, EnterEventMode, EnterStepMode],
        ),
    ]
};

impl Call {
    fn name(self) -> &'static str {
        match self {
            Call::EnterInitializationMode => "fmi3EnterInitializationMode",
            Call::ExitInitializationMode => "fmi3ExitInitializationMode",
            Call::Terminate => "fmi3Terminate",
            Call::DoStep => "fmi3DoStep",
            Call::EnterEventMode => "fmi3EnterEventMode",
            Call::EnterStepMode => "fmi3EnterStepMode",
            Call::EnterContinuousTimeMode => "fmi3EnterContinuousTimeMode",
            Call::GetOutputDerivatives => "fmi3GetOutputDerivatives",
        }
    }

    /// Makes the call raw, with the first Float64 variable where one is needed.
    fn call(self, s: &Subject, inst: &Instance) -> i32 {
        let first_float64 = s.reals(Causality::Output).first().map_or(0, |v| v.value_reference);
        let step = s.step;
        let plain = |f: fn(&Binary3) -> Option<unsafe extern "C" fn(fmi3::Fmi3Instance) -> i32>| {
            inst.call_raw3(self.name(), |b, c| match f(b) {
                // SAFETY: a live instance of this library; the function takes only it.
                Some(f) => unsafe { f(c) },
                None => NOT_EXPORTED,
            })
        };
        match self {
            Call::EnterInitializationMode => {
                inst.call_raw3(self.name(), |b, c| match b.functions().fmi3EnterInitializationMode {
                    // SAFETY: a live instance; the arguments are values of the C types the function takes.
                    Some(f) => unsafe { f(c, 0, 0.0, 0.0, 0, 0.0) },
                    None => NOT_EXPORTED,
                })
            }
            Call::ExitInitializationMode => plain(|b| b.functions().fmi3ExitInitializationMode),
            Call::Terminate => plain(|b| b.functions().fmi3Terminate),
            Call::EnterEventMode => plain(|b| b.functions().fmi3EnterEventMode),
            Call::EnterStepMode => plain(|b| b.functions().fmi3EnterStepMode),
            Call::EnterContinuousTimeMode => plain(|b| b.functions().fmi3EnterContinuousTimeMode),
            Call::DoStep => do_step(inst, 0.0, step),
            Call::GetOutputDerivatives => {
                inst.call_raw3(self.name(), |b, c| match b.functions().fmi3GetOutputDerivatives {
                    // SAFETY: a live instance; one value reference, one order, one value, all locals.
                    Some(f) => unsafe { f(c, &first_float64, 1, &1, &mut 0.0, 1) },
                    None => NOT_EXPORTED,
                })
            }
        }
    }
}

/// fmi3DoStep made raw, its out-arguments locals.
fn do_step(inst: &Instance, t: f64, h: f64) -> i32 {
    inst.call_raw3("fmi3DoStep", |b, c| match b.functions().fmi3DoStep {
        Some(f) => {
            let (mut event, mut terminate, mut early, mut reached) = (0u8, 0u8, 0u8, 0.0);
            // SAFETY: a live instance; the out-arguments are locals the FMU writes.
            unsafe { f(c, t, h, 1, &mut event, &mut terminate, &mut early, &mut reached) }
        }
        None => NOT_EXPORTED,
    })
}

/// A probe's outcome in words, or None when the FMU refused as it must.
fn judged(what: &str, code: i32) -> Option<String> {
    match code {
        NOT_EXPORTED => Some(format!("{what}: the function is not exported")),
        code if refused(code) => None,
        code => Some(format!("{what} returned {}", Fmi3Status::describe(code))),
    }
}

pub(super) fn calling_sequence(s: &Subject) -> Checked {
    // The legal calls that lead from each state of FORBIDDEN to the next.
    let transitions: [&[Call]; 4] =
        [&[Call::EnterInitializationMode], &[Call::ExitInitializationMode], &[Call::Terminate], &[]];
    // An instance in the k-th state of FORBIDDEN, through the importer's calls.
    let in_state = |k: usize| -> fmi_import::Result<Instance> {
        let mut inst = s.instantiate("sequence")?;
        if k >= 1 {
            inst.enter_initialization_mode()?;
        }
        if k >= 2 {
            inst.exit_initialization_mode()?;
        }
        if k >= 3 {
            inst.terminate()?;
        }
        Ok(inst)
    };
    let judge = |call: Call, inst: &Instance, what: &str| judged(what, call.call(s, inst));
    calling_sequence_of(s, &FORBIDDEN, &transitions, Call::name, in_state, judge, "every forbidden call in")
}

pub(super) fn invalid_arguments(s: &Subject) -> Checked {
    let ready = || s.ready("arguments");
    let instances = ProbeInstances::new(s, ready)?;
    let unknown = s.unused_value_reference();
    let get = |vr: u32, n_values: usize| {
        move |inst: &Instance| {
            inst.call_raw3("fmi3GetFloat64", |b, c| match b.functions().fmi3GetFloat64 {
                Some(f) => {
                    let mut values = vec![0.0; n_values];
                    // SAFETY: a live instance; `values` holds the n_values asked for.
                    unsafe { f(c, &vr, 1, values.as_mut_ptr(), n_values) }
                }
                None => NOT_EXPORTED,
            })
        }
    };
    let what = format!("fmi3GetFloat64 with the unknown value reference {unknown}");
    if probe("invalid_value_reference", 0, &what) {
        let problem = judged(&what, instances.probe(ready, get(unknown, 1))?);
        verdict(
            "invalid_value_reference",
            problem.is_none(),
            &problem.unwrap_or_else(|| format!("refused{}", instances.note())),
        );
    }
    // nValues one more than the variable's values (§2.2.6): a scalar Float64's, a model
    // variable rather than the independent `time`, which an FMU may treat apart; and an
    // array's, if the FMU has a Float64 array of a size the description tells.
    let md = s.md();
    let scalars = || md.variables.iter().filter(|v| v.ty == Type::Real && v.dimensions.is_empty() && !v.clocked);
    let scalar = scalars().find(|v| v.causality != Causality::Independent).or_else(|| scalars().next());
    let array = md
        .variables
        .iter()
        .filter(|v| v.ty == Type::Real && !v.dimensions.is_empty() && !v.clocked)
        .find_map(|v| Some((v, md.elements(v)? as usize)).filter(|(_, n)| *n < 64));
    let probes: Vec<(&str, u32, usize)> = scalar
        .map(|v| (v.name.as_str(), v.value_reference, 1))
        .into_iter()
        .chain(array.map(|(v, n)| (v.name.as_str(), v.value_reference, n)))
        .collect();
    let (mut wrong, mut made) = (Vec::new(), 0);
    for (k, (name, vr, n)) in probes.iter().enumerate() {
        let what = format!("fmi3GetFloat64 of {name} ({n} value(s)) with nValues = {}", n + 1);
        if probe("n_values", 1 + k, &what) {
            made += 1;
            wrong.extend(judged(&what, instances.probe(ready, get(*vr, n + 1))?));
        }
    }
    if probes.is_empty() {
        report("n_values", Outcome::Skip, "no Float64 variable to probe");
    } else if made > 0 {
        let detail = if wrong.is_empty() { format!("refused{}", instances.note()) } else { wrong.join("; ") };
        verdict("n_values", wrong.is_empty(), &detail);
    }
    let steps = [
        (0.0, 0.0, "a step size of 0"),
        (0.0, -s.step, "a negative step size"),
        // The first step must start at the startTime (§4.2.1).
        (3.0 * s.step, s.step, "a first communication point that is not the startTime"),
    ];
    let (mut wrong, mut probed) = (Vec::new(), 0);
    for (index, (t, h, what)) in steps.into_iter().enumerate() {
        let what = format!("fmi3DoStep with {what}");
        if !probe("invalid_step", index + 3, &what) {
            continue;
        }
        probed += 1;
        wrong.extend(judged(&what, instances.probe(ready, |inst| do_step(inst, t, h))?));
    }
    if probed > 0 {
        verdict(
            "invalid_step",
            wrong.is_empty(),
            &if wrong.is_empty() { format!("all refused{}", instances.note()) } else { wrong.join("; ") },
        );
    }
    Ok(())
}
