//! FMI 2.0's Co-Simulation probes (§4.2): the state machine's forbidden calls and
//! invalid step arguments, each made raw, its status judged here.

use crate::check::channel::{probe, verdict};
use crate::check::co_simulation::{calling_sequence_of, ProbeInstances};
use crate::check::subject::{refused, Subject};
use crate::check::Checked;
use fmi_import::binary::Status;
use fmi_import::description::Type;
use fmi_import::instance::Instance;

/// One call the calling-sequence check probes.
#[derive(Clone, Copy)]
enum Probe {
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    DoStep,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    GetRealOutputDerivatives,
    CancelStep,
    GetRealStatus,
    SetRealInput,
}

/// The forbidden calls of the standard's table (FMI 2.0 §4.2.4) in the four states a
/// master passes through in order.
const FORBIDDEN: [(&str, &[Probe]); 4] = {
    use Probe::*;
    [
        (
            "Instantiated",
            &[
                ExitInitializationMode,
                Terminate,
                DoStep,
                GetReal,
                GetInteger,
                GetBoolean,
                GetString,
                GetRealOutputDerivatives,
                CancelStep,
                GetRealStatus,
            ],
        ),
        (
            "Initialization Mode",
            &[SetupExperiment, EnterInitializationMode, Terminate, DoStep, CancelStep, GetRealStatus],
        ),
        ("Step Complete", &[SetupExperiment, EnterInitializationMode, ExitInitializationMode, CancelStep]),
        (
            "Terminated",
            &[
                SetupExperiment,
                EnterInitializationMode,
                ExitInitializationMode,
                Terminate,
                DoStep,
                CancelStep,
                SetRealInput,
            ],
        ),
    ]
};

impl Probe {
    fn name(self) -> &'static str {
        match self {
            Probe::SetupExperiment => "fmi2SetupExperiment",
            Probe::EnterInitializationMode => "fmi2EnterInitializationMode",
            Probe::ExitInitializationMode => "fmi2ExitInitializationMode",
            Probe::Terminate => "fmi2Terminate",
            Probe::DoStep => "fmi2DoStep",
            Probe::GetReal => "fmi2GetReal",
            Probe::GetInteger => "fmi2GetInteger",
            Probe::GetBoolean => "fmi2GetBoolean",
            Probe::GetString => "fmi2GetString",
            Probe::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            Probe::CancelStep => "fmi2CancelStep",
            Probe::GetRealStatus => "fmi2GetRealStatus",
            Probe::SetRealInput => "fmi2SetReal (input)",
        }
    }

    /// Makes the call (reporting it first), with the first variable of each type as
    /// argument. None: the FMU has nothing to probe this call with.
    fn call(self, s: &Subject, inst: &Instance) -> Option<i32> {
        let first_of = |ty: Type| s.md().variables.iter().find(|v| v.ty == ty).map_or(0, |v| v.value_reference);
        let (mut x, mut i, mut b, mut text, mut time) = ([0.0], [0], [0], [std::ptr::null()], 0.0);
        let input = s.real_inputs().first().map(|v| v.value_reference);
        if matches!(self, Probe::SetRealInput) && input.is_none() {
            return None;
        }
        let function = self.name().split(' ').next().expect("a name");
        // A library without the Co-Simulation functions fails `exports`; nothing to probe.
        let cs = inst.binary()?.co_simulation().ok()?;
        // SAFETY: the arguments are valid pointers to locals of the right types.
        Some(inst.call_raw(function, |f, c| unsafe {
            match self {
                Probe::SetupExperiment => (f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0),
                Probe::EnterInitializationMode => (f.fmi2EnterInitializationMode)(c),
                Probe::ExitInitializationMode => (f.fmi2ExitInitializationMode)(c),
                Probe::Terminate => (f.fmi2Terminate)(c),
                Probe::DoStep => (cs.fmi2DoStep)(c, 0.0, s.step, 1),
                Probe::GetReal => (f.fmi2GetReal)(c, &first_of(Type::Real), 1, x.as_mut_ptr()),
                Probe::GetInteger => (f.fmi2GetInteger)(c, &first_of(Type::Integer), 1, i.as_mut_ptr()),
                Probe::GetBoolean => (f.fmi2GetBoolean)(c, &first_of(Type::Boolean), 1, b.as_mut_ptr()),
                Probe::GetString => (f.fmi2GetString)(c, &first_of(Type::String), 1, text.as_mut_ptr()),
                Probe::GetRealOutputDerivatives => {
                    (cs.fmi2GetRealOutputDerivatives)(c, &first_of(Type::Real), 1, [0].as_ptr(), x.as_mut_ptr())
                }
                Probe::CancelStep => (cs.fmi2CancelStep)(c),
                Probe::GetRealStatus => (cs.fmi2GetRealStatus)(c, 2, &mut time),
                Probe::SetRealInput => (f.fmi2SetReal)(c, &input.unwrap(), 1, &0.0),
            }
        }))
    }
}

pub(super) fn calling_sequence(s: &Subject) -> Checked {
    // The legal calls that lead from each state of FORBIDDEN to the next.
    let transitions: [&[Probe]; 4] = [
        &[Probe::SetupExperiment, Probe::EnterInitializationMode],
        &[Probe::ExitInitializationMode],
        &[Probe::Terminate],
        &[],
    ];
    // An instance in the k-th state of FORBIDDEN.
    let in_state = |k: usize| -> fmi_import::Result<Instance> {
        let inst = s.instantiate("sequence")?;
        for step in transitions[..k].iter().flat_map(|t| t.iter()) {
            step.call(s, &inst);
        }
        Ok(inst)
    };
    // None: the FMU has nothing to probe the call with.
    let judge = |call: Probe, inst: &Instance, what: &str| match call.call(s, inst) {
        Some(code) if !refused(code) => Some(format!("{what} returned {}", Status::describe(code))),
        _ => None,
    };
    calling_sequence_of(
        s,
        &FORBIDDEN,
        &transitions,
        Probe::name,
        in_state,
        judge,
        "every forbidden call of the table in",
    )
}

pub(super) fn invalid_arguments(s: &Subject) -> Checked {
    let ready = || s.ready("arguments");
    let instances = ProbeInstances::new(s, ready)?;
    let unknown = s.unused_value_reference();
    let get = |inst: &Instance| {
        let mut x = [0.0];
        // SAFETY: a live component of this binary; the arguments are locals of the C types the function takes.
        inst.call_raw("fmi2GetReal", |f, c| unsafe { (f.fmi2GetReal)(c, &unknown, 1, x.as_mut_ptr()) })
    };
    let what = format!("fmi2GetReal with the unknown value reference {unknown}");
    if probe("invalid_value_reference", 0, &what) {
        let accepted = !refused(instances.probe(ready, get)?);
        let detail = if accepted { format!("{what} was accepted") } else { format!("refused{}", instances.note()) };
        verdict("invalid_value_reference", !accepted, &detail);
    }
    let steps = [
        (0.0, 0.0, "a step size of 0"),
        (0.0, -s.step, "a negative step size"),
        // Near the point it stands at: a distant one could be a long integration.
        (3.0 * s.step, s.step, "a communication point that does not continue"),
    ];
    let (mut wrong, mut probed) = (Vec::new(), 0);
    for (index, (t, h, what)) in steps.into_iter().enumerate() {
        let unexported = std::cell::Cell::new(false);
        let step = |inst: &Instance| match inst.binary().map(|b| b.co_simulation()) {
            // SAFETY: a live component of this binary; the arguments are values of the C types the function takes.
            Some(Ok(cs)) => inst.call_raw("fmi2DoStep", |_, c| unsafe { (cs.fmi2DoStep)(c, t, h, 1) }),
            _ => {
                unexported.set(true);
                fmi_import::binary::Status::Error as i32
            }
        };
        let what = format!("fmi2DoStep with {what}");
        if !probe("invalid_step", index + 1, &what) {
            continue;
        }
        probed += 1;
        let code = instances.probe(ready, step)?;
        if unexported.get() {
            wrong.push("fmi2DoStep is not exported".to_string());
        } else if !refused(code) {
            wrong.push(format!("{what} was accepted"));
        }
    }
    if probed == 0 {
        return Ok(()); // switched off, or made by an earlier child of this scenario
    }
    verdict(
        "invalid_step",
        wrong.is_empty(),
        &if wrong.is_empty() { format!("all refused{}", instances.note()) } else { wrong.join("; ") },
    );
    Ok(())
}
