//! The FMU a scenario drives, FMI 2.0 or 3.0, and what probes of refused calls share.

use fmi_import::binary::Status;
use fmi_import::description::{Causality, ModelDescription, ScalarVariable, Type, Validation, Value};
use fmi_import::instance::Instance;
use fmi_import::{Fmu, Interface, Library};
use std::path::Path;

/// The FMU a scenario drives, with the step and stop it runs at.
pub struct Subject {
    pub(super) fmu: Fmu,
    pub(super) path: std::path::PathBuf,
    pub(super) step: f64,
    pub(super) stop: f64,
    /// canBeInstantiatedOnlyOncePerProcess.
    pub once_per_process: bool,
    /// The interface the scenario drives.
    pub(super) interface: Interface,
}

impl Subject {
    pub(super) fn md(&self) -> &ModelDescription {
        &self.fmu.description
    }

    /// Whether the FMU is FMI 3.0.
    pub(super) fn fmi3(&self) -> bool {
        matches!(self.fmu.library, Library::Fmi3(_))
    }

    /// A function's name in the FMU's version: `fmi2` or `fmi3`.
    pub(super) fn named(&self, fmi2: &'static str, fmi3: &'static str) -> &'static str {
        if self.fmi3() {
            fmi3
        } else {
            fmi2
        }
    }

    /// The function that instantiates `interface` in the FMU's version.
    pub(super) fn instantiate_function(&self, interface: Interface) -> &'static str {
        match interface {
            Interface::CoSimulation => self.named("fmi2Instantiate", "fmi3InstantiateCoSimulation"),
            Interface::ModelExchange => self.named("fmi2Instantiate", "fmi3InstantiateModelExchange"),
        }
    }

    pub(super) fn instantiate(&self, name: &str) -> fmi_import::Result<Instance> {
        self.instantiate_as(name, self.interface, &self.md().guid)
    }

    /// The one way scenarios instantiate: the resources (FMI 2.0 a file URI, FMI 3.0
    /// a path, as fmpy and the engine pass them), callbacks and loggingOn are always
    /// these, whatever a probe varies (the interface, the GUID or instantiationToken).
    pub(super) fn instantiate_as(&self, name: &str, interface: Interface, token: &str) -> fmi_import::Result<Instance> {
        let resources = self.fmu.archive.root().join("resources");
        Instance::of_library(&self.fmu.library, interface, name, token, &resources, (false, false), Default::default())
    }

    /// Instantiated, set up, initialized; for Model Exchange also through the initial
    /// event iteration into Continuous-Time Mode.
    pub(super) fn ready(&self, name: &str) -> fmi_import::Result<Instance> {
        let mut inst = self.instantiate(name)?;
        self.initialize(&mut inst)?;
        Ok(inst)
    }

    /// Takes an instance in Instantiated where [`Self::ready`] leaves one.
    pub(super) fn initialize(&self, inst: &mut Instance) -> fmi_import::Result<()> {
        inst.setup_experiment(None, 0.0, None)?;
        inst.enter_initialization_mode()?;
        inst.exit_initialization_mode()?;
        if self.interface == Interface::ModelExchange {
            if let Err(why) = super::model_exchange::iterate(inst)? {
                return Err(fmi_import::Error::new(format!("the initial event iteration: {why}")));
            }
            inst.enter_continuous_time_mode()?;
        }
        Ok(())
    }

    /// The capabilities of the interface driven: (canGetAndSetFMUstate, canSerializeFMUstate).
    pub(super) fn state_capabilities(&self) -> (bool, bool) {
        let md = self.md();
        match self.interface {
            Interface::CoSimulation => md
                .co_simulation
                .as_ref()
                .map_or((false, false), |cs| (cs.can_get_and_set_fmu_state, cs.can_serialize_fmu_state)),
            Interface::ModelExchange => md
                .model_exchange
                .as_ref()
                .map_or((false, false), |me| (me.can_get_and_set_fmu_state, me.can_serialize_fmu_state)),
        }
    }

    /// A value reference no variable has: 1000 past the largest, or (when that is near
    /// u32::MAX, as Dymola's `time` at 4294967295) the first gap from 0.
    pub(super) fn unused_value_reference(&self) -> u32 {
        unused_value_reference(self.md().variables.iter().map(|v| v.value_reference))
    }

    /// The scalar Real (FMI 3.0 Float64) variables of one causality, in the
    /// description's order; FMI 3.0's arrays, clocked variables and aliases left out
    /// (a scalar call cannot address an array, a clocked variable is read only at its
    /// clock, an alias is its variable again).
    pub(super) fn reals(&self, causality: Causality) -> Vec<&ScalarVariable> {
        self.md()
            .variables
            .iter()
            .filter(|v| v.causality == causality && v.ty == Type::Real)
            .filter(|v| v.dimensions.is_empty() && !v.clocked && !v.alias)
            .collect()
    }

    pub(super) fn real_inputs(&self) -> Vec<&ScalarVariable> {
        self.reals(Causality::Input)
    }

    /// Sets the Real inputs for step `i` to a small signal around their start values
    /// (1 % of the start's size, at least 0.01, times `scale`), inside their declared
    /// range: far from the start an FMU's physics may take long or fail, which is not
    /// what a scenario is about.
    pub(super) fn set_inputs(&self, inst: &mut Instance, i: usize, scale: f64) -> fmi_import::Result<()> {
        let inputs = self.real_inputs();
        if inputs.is_empty() {
            return Ok(());
        }
        let t = i as f64 * self.step;
        let vrs: Vec<u32> = inputs.iter().map(|v| v.value_reference).collect();
        let values: Vec<f64> = inputs
            .iter()
            .enumerate()
            .map(|(k, v)| {
                let start = match v.start {
                    Some(Value::Real(x)) => x,
                    _ => 0.0,
                };
                let wave = scale * 0.01 * start.abs().max(1.0) * ((k + 1) as f64 * t * 10.0).sin();
                (start + wave).clamp(v.min.unwrap_or(f64::NEG_INFINITY), v.max.unwrap_or(f64::INFINITY))
            })
            .collect();
        inst.set_real(&vrs, &values)
    }

    /// Step `i` (for Model Exchange a forward Euler step, events left alone: the
    /// scenarios that use it compare runs, not physics), then the Real outputs.
    pub(super) fn step_and_read(&self, inst: &mut Instance, i: usize) -> fmi_import::Result<Vec<f64>> {
        match self.interface {
            Interface::CoSimulation => {
                inst.do_step(i as f64 * self.step, self.step)?;
            }
            Interface::ModelExchange => {
                let nx = self.md().continuous_states().unwrap_or(0);
                let (mut x, mut dx) = (vec![0.0; nx], vec![0.0; nx]);
                inst.set_time(i as f64 * self.step)?;
                inst.get_continuous_states(&mut x)?;
                inst.get_derivatives(&mut dx)?;
                for (x, dx) in x.iter_mut().zip(&dx) {
                    *x += self.step * dx;
                }
                inst.set_time((i + 1) as f64 * self.step)?;
                inst.set_continuous_states(&x)?;
            }
        }
        let outputs: Vec<u32> = self.reals(Causality::Output).iter().map(|v| v.value_reference).collect();
        let mut row = vec![0.0; outputs.len()];
        if !outputs.is_empty() {
            inst.get_real(&outputs, &mut row)?;
        }
        Ok(row)
    }

    /// `steps` steps from step `first` with the input signal, the outputs after each.
    pub(super) fn trajectory(
        &self,
        inst: &mut Instance,
        first: usize,
        steps: usize,
    ) -> fmi_import::Result<Vec<Vec<f64>>> {
        (first..first + steps)
            .map(|i| {
                self.set_inputs(inst, i, 1.0)?;
                self.step_and_read(inst, i)
            })
            .collect()
    }
}

impl Subject {
    /// Opens the FMU to drive `interface`, or (None) the one the common scenarios drive:
    /// Co-Simulation if declared, else Model Exchange.
    pub fn open(path: &Path, interface: Option<Interface>) -> fmi_import::Result<Subject> {
        // Harmless description problems are reported by the static checks; the
        // scenarios still run the FMU.
        let choose = |md: &fmi_import::description::ModelDescription| match interface {
            Some(interface) => interface,
            None if md.co_simulation.is_some() => Interface::CoSimulation,
            None => Interface::ModelExchange,
        };
        let (fmu, _) = Fmu::open_choosing(path, Validation::Lenient, choose)?;
        let interface = fmu.interface;
        let de = fmu.description.default_experiment.clone().unwrap_or_default();
        let step = de.step_size.filter(|s| *s > 0.0).unwrap_or(1e-3).min(0.01);
        let stop = de.stop_time.unwrap_or(1.0);
        let md = &fmu.description;
        let once_per_process = match interface {
            Interface::CoSimulation => md.co_simulation.as_ref().map(|cs| cs.can_be_instantiated_only_once_per_process),
            Interface::ModelExchange => {
                md.model_exchange.as_ref().map(|me| me.can_be_instantiated_only_once_per_process)
            }
        }
        .unwrap_or(false);
        Ok(Subject { fmu, path: path.to_path_buf(), step, stop, once_per_process, interface })
    }
}

/// A raw call that must be refused: Error (or worse), never OK. FMI 2.0 and 3.0 give
/// their statuses the same codes.
pub(super) fn refused(code: i32) -> bool {
    matches!(Status::from_code(code), Some(Status::Error | Status::Fatal | Status::Discard))
}

/// [`refused`] for a call made through the importer: an error with one of those
/// statuses (not one of its own, such as a function the library lacks).
pub(super) fn refused_call<T>(result: &fmi_import::Result<T>) -> bool {
    matches!(result, Err(e) if matches!(e.status(), Some(Status::Error | Status::Fatal | Status::Discard)))
}

/// A value reference not among `used`: 1000 past the largest, or the first gap from 0.
fn unused_value_reference(used: impl Iterator<Item = u32>) -> u32 {
    let used: std::collections::HashSet<u32> = used.collect();
    let beyond = used.iter().max().and_then(|max| max.checked_add(1000)).unwrap_or(0);
    (beyond..=u32::MAX).chain(0..beyond).find(|vr| !used.contains(vr)).unwrap_or(u32::MAX)
}

#[cfg(test)]
mod tests {
    #[test]
    fn an_unused_value_reference_is_found_even_next_to_u32_max() {
        use super::unused_value_reference as unused;
        assert_eq!(unused([0, 1, 7].into_iter()), 1007);
        // Dymola gives `time` 4294967295 and its variables 0x8000000 | index.
        assert_eq!(unused([u32::MAX, 0, 1, 134217728].into_iter()), 2);
        assert_eq!(unused(std::iter::empty()), 0);
    }
}
