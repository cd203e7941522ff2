//! The Co-Simulation run both versions share (FMI 2.0 §4, FMI 3.0 §4), and the
//! instances the versions' probes of forbidden calls and bad arguments are made on.

use super::channel::{probe, report, verdict};
use super::subject::Subject;
use super::{Checked, Outcome};
use fmi_import::description::{Causality, Initial, ScalarVariable, Type, Value, Variability};
use fmi_import::instance::Instance;

fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Real(x), Value::Real(y)) => x == y || (x - y).abs() <= 1e-12 * x.abs().max(y.abs()),
        _ => a == b,
    }
}

/// Each variable whose value differs from its declared start, or cannot be read.
fn start_mismatches(inst: &mut Instance, variables: &[&ScalarVariable]) -> Vec<String> {
    let mut mismatches = Vec::new();
    for v in variables {
        // Starts the importer keeps as written (arrays, FMI 3.0's Enumerations and
        // sized types) are not compared.
        let Some(start) = v.start.as_ref().filter(|s| !matches!(s, Value::Other(_))) else { continue };
        let read = match v.ty {
            Type::Real => {
                let mut x = [0.0];
                inst.get_real(&[v.value_reference], &mut x).map(|_| Value::Real(x[0]))
            }
            Type::Integer | Type::Enumeration => {
                let mut x = [0];
                inst.get_integer(&[v.value_reference], &mut x).map(|_| Value::Integer(x[0]))
            }
            Type::Boolean => {
                let mut x = [false];
                inst.get_boolean(&[v.value_reference], &mut x).map(|_| Value::Boolean(x[0]))
            }
            Type::String => inst.get_string(&[v.value_reference]).map(|x| Value::String(x[0].clone())),
            _ => continue,
        };
        match read {
            Ok(value) if same(&value, start) => {}
            Ok(value) => mismatches.push(format!("{} reads {value:?}, declared start {start:?}", v.name)),
            Err(e) => mismatches.push(format!("{}: {}", v.name, e.message)),
        }
    }
    mismatches
}

pub(super) fn normal_run(s: &Subject) -> Checked {
    let mut inst = s.instantiate("normal")?;
    inst.setup_experiment(None, 0.0, Some(s.stop))?;
    inst.enter_initialization_mode()?;
    // Where the standard lets a master read a start back: in Initialization Mode the
    // outputs and initial unknowns with initial="exact" (§4.2.4 allows no other reads
    // there); once initialized, the parameters and inputs nobody has set. An approx
    // start is an iteration start that initialization may change, a calculated one has
    // no meaning (the description check reports it), and locals are the FMU's own.
    let md = s.md();
    let initial_unknown = |i: usize| md.initial_unknowns.iter().any(|u| u.index == i + 1);
    let settled = |v: &ScalarVariable| {
        v.start.is_some() && v.variability != Variability::Constant && v.causality != Causality::Independent
    };
    let in_initialization: Vec<&ScalarVariable> = md
        .variables
        .iter()
        .enumerate()
        .filter(|(i, v)| {
            settled(v) && v.initial == Some(Initial::Exact) && (v.causality == Causality::Output || initial_unknown(*i))
        })
        .map(|(_, v)| v)
        .collect();
    let once_initialized: Vec<&ScalarVariable> = md
        .variables
        .iter()
        .filter(|v| settled(v) && matches!(v.causality, Causality::Parameter | Causality::Input))
        .collect();
    let mut mismatches = start_mismatches(&mut inst, &in_initialization);
    inst.exit_initialization_mode()?;
    mismatches.extend(start_mismatches(&mut inst, &once_initialized));
    verdict(
        "start_values",
        mismatches.is_empty(),
        &if mismatches.is_empty() {
            format!(
                "{} declared start values read back (outputs and initial unknowns in Initialization Mode, \
                 parameters and inputs after it)",
                in_initialization.len() + once_initialized.len()
            )
        } else {
            mismatches.join("; ")
        },
    );
    let rows = s.trajectory(&mut inst, 0, 20)?;
    let finite = rows.iter().flatten().all(|x| x.is_finite());
    verdict("finite_outputs", finite, &format!("{} steps of {} s", rows.len(), s.step));
    // The rows hold these outputs, in this order.
    let outputs = s.reals(Causality::Output);
    let outside: Vec<String> = outputs
        .iter()
        .enumerate()
        .filter_map(|(k, v)| {
            let bad =
                rows.iter().map(|r| r[k]).find(|x| v.min.is_some_and(|m| *x < m) || v.max.is_some_and(|m| *x > m));
            bad.map(|x| {
                format!(
                    "{} = {x} outside [{}, {}]",
                    v.name,
                    v.min.unwrap_or(f64::NEG_INFINITY),
                    v.max.unwrap_or(f64::INFINITY)
                )
            })
        })
        .collect();
    verdict(
        "outputs_in_range",
        outside.is_empty(),
        &if outside.is_empty() {
            "every output within its declared min and max".to_string()
        } else {
            outside.join("; ")
        },
    );
    let end = 20.0 * s.step;
    match inst.last_successful_time() {
        Ok(t) => verdict(
            "last_successful_time",
            (t - end).abs() <= 1e-9 * end.max(1.0),
            &format!(
                "{} {t} after 20 steps to {end}",
                s.named("fmi2LastSuccessfulTime", "fmi3DoStep's lastSuccessfulTime")
            ),
        ),
        Err(e) => report("last_successful_time", Outcome::Skip, &format!("not answered: {e}")),
    }
    inst.terminate()?;
    report("normal_run", Outcome::Pass, "completed");
    Ok(())
}

/// Instances for probes. After a refused call the standard lets an FMU change state
/// (to Terminated or Error), so each probe gets a fresh instance made for it; an FMU
/// that allows one instance per process gets one for all, kept in `shared`.
pub(super) struct ProbeInstances {
    pub(super) shared: Option<Instance>,
}

impl ProbeInstances {
    pub(super) fn new(
        s: &Subject,
        make: impl Fn() -> fmi_import::Result<Instance>,
    ) -> fmi_import::Result<ProbeInstances> {
        Ok(ProbeInstances { shared: if s.once_per_process { Some(make()?) } else { None } })
    }

    /// Runs `probe` on the shared instance, or on a fresh one from `make`.
    pub(super) fn probe<R>(
        &self,
        make: impl Fn() -> fmi_import::Result<Instance>,
        probe: impl FnOnce(&Instance) -> R,
    ) -> fmi_import::Result<R> {
        match &self.shared {
            Some(inst) => Ok(probe(inst)),
            None => Ok(probe(&make()?)),
        }
    }

    pub(super) fn note(&self) -> &'static str {
        if self.shared.is_some() {
            " (one instance for all probes: canBeInstantiatedOnlyOncePerProcess)"
        } else {
            ""
        }
    }
}

/// The calling-sequence check both versions make: each forbidden call of each state in
/// `forbidden` (the states a master passes through in order), made on an instance in
/// that state (`in_state(k)`, or the one shared instance moved on by `transitions`),
/// `judge` saying what is wrong with its answer, if anything. `done` starts the detail
/// when every call was refused.
pub(super) fn calling_sequence_of<C: Copy>(
    s: &Subject,
    forbidden: &[(&str, &[C])],
    transitions: &[&[C]],
    name: impl Fn(C) -> &'static str,
    in_state: impl Fn(usize) -> fmi_import::Result<Instance>,
    judge: impl Fn(C, &Instance, &str) -> Option<String>,
    done: &str,
) -> Checked {
    let instances = ProbeInstances::new(s, || in_state(0))?;
    let mut wrong = Vec::new();
    let (mut index, mut probed) = (0, 0);
    for (k, ((state, calls), next)) in forbidden.iter().zip(transitions).enumerate() {
        for &call in calls.iter() {
            index += 1;
            let what = format!("{} in {state}", name(call));
            if !probe("calling_sequence", index, &what) {
                continue;
            }
            probed += 1;
            wrong.extend(instances.probe(|| in_state(k), |inst| judge(call, inst, &what))?);
        }
        if let Some(inst) = &instances.shared {
            for &step in next.iter() {
                judge(step, inst, "");
            }
        }
    }
    if probed == 0 {
        return Ok(()); // an earlier child of this scenario made them all
    }
    let states: Vec<&str> = forbidden.iter().map(|(state, _)| *state).collect();
    let (last, others) = states.split_last().expect("states to probe");
    verdict(
        "calling_sequence",
        wrong.is_empty(),
        &if wrong.is_empty() {
            format!("{done} {} and {last} was refused{}", others.join(", "), instances.note())
        } else {
            format!("{}{}", wrong.join("; "), instances.note())
        },
    );
    Ok(())
}
