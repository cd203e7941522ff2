//! An in-process unit for the engine's tests, as libcosim's `mock_slave`: Real
//! variables only, value reference = position, behaviour given as a function that
//! recomputes the outputs from the inputs (feedthrough) and, on a step, from the time.

use super::unit::{StateHandle, StepEnd, Tolerance, Unit};
use fmi_import::description::ModelDescription;
use fmi_import::{Error, Result};

/// How the mock's outputs follow: `values` by value reference, `step` the step just
/// taken (t, h) or None after inputs were set.
pub type Behaviour = fn(values: &mut [f64], step: Option<(f64, f64)>);

pub struct Mock {
    name: String,
    description: ModelDescription,
    values: Vec<f64>,
    starts: Vec<f64>,
    behaviour: Behaviour,
    instantiated: bool,
    states: Vec<Vec<f64>>,
}

/// A variable of a mock: name, and for outputs the inputs it depends on directly
/// (None: an input, with its start value).
pub enum Var {
    Input(&'static str, f64),
    /// An output and the inputs it feeds through from.
    Output(&'static str, &'static [&'static str]),
}

impl Mock {
    pub fn new(name: &str, variables: &[Var], behaviour: Behaviour) -> Mock {
        let index = |wanted: &str| {
            1 + variables
                .iter()
                .position(|v| matches!(v, Var::Input(n, _) | Var::Output(n, _) if *n == wanted))
                .expect("a dependency names a variable of the mock")
        };
        let (mut scalars, mut outputs) = (String::new(), String::new());
        for (vr, v) in variables.iter().enumerate() {
            match v {
                Var::Input(n, start) => scalars.push_str(&format!(
                    "<ScalarVariable name=\"{n}\" valueReference=\"{vr}\" causality=\"input\"><Real start=\"{start}\"/></ScalarVariable>\n"
                )),
                Var::Output(n, deps) => {
                    scalars.push_str(&format!(
                        "<ScalarVariable name=\"{n}\" valueReference=\"{vr}\" causality=\"output\"><Real/></ScalarVariable>\n"
                    ));
                    let deps: Vec<String> = deps.iter().map(|d| index(d).to_string()).collect();
                    outputs.push_str(&format!("<Unknown index=\"{}\" dependencies=\"{}\"/>", vr + 1, deps.join(" ")));
                }
            }
        }
        let xml = format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{name}\" guid=\"{{mock}}\">\n\
             <CoSimulation modelIdentifier=\"{name}\" canHandleVariableCommunicationStepSize=\"true\"/>\n\
             <ModelVariables>\n{scalars}</ModelVariables>\n<ModelStructure><Outputs>{outputs}</Outputs></ModelStructure>\n\
             </fmiModelDescription>\n"
        );
        let description = ModelDescription::parse(&xml).unwrap_or_else(|e| panic!("mock XML: {e}\n{xml}"));
        let starts = variables.iter().map(|v| if let Var::Input(_, s) = v { *s } else { 0.0 }).collect();
        Mock {
            name: name.to_string(),
            description,
            values: Vec::new(),
            starts,
            behaviour,
            instantiated: false,
            states: Vec::new(),
        }
    }

    fn slots(&self, vr: &[u32]) -> Result<Vec<usize>> {
        vr.iter()
            .map(|&r| {
                let k = r as usize;
                (k < self.values.len()).then_some(k).ok_or_else(|| Error::new(format!("{}: no vr {r}", self.name)))
            })
            .collect()
    }
}

impl Unit for Mock {
    fn name(&self) -> &str {
        &self.name
    }
    fn description(&self) -> &ModelDescription {
        &self.description
    }
    fn is_instantiated(&self) -> bool {
        self.instantiated
    }
    fn prepare(&mut self) -> Result<()> {
        self.instantiated = true;
        self.values = self.starts.clone();
        (self.behaviour)(&mut self.values, None);
        Ok(())
    }
    fn setup(&mut self, _start: f64, _stop: f64, _tolerance: Tolerance) -> Result<()> {
        Ok(())
    }
    fn enter_initialization(&mut self) -> Result<()> {
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<()> {
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<StepEnd> {
        (self.behaviour)(&mut self.values, Some((t, h)));
        Ok(StepEnd::Completed)
    }
    fn terminate(&mut self) -> Result<()> {
        Ok(())
    }
    fn reset(&mut self) -> Result<()> {
        self.prepare()
    }
    fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<()> {
        for (o, k) in out.iter_mut().zip(self.slots(vr)?) {
            *o = self.values[k];
        }
        Ok(())
    }
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<()> {
        for (&x, k) in values.iter().zip(self.slots(vr)?) {
            self.values[k] = x;
        }
        (self.behaviour)(&mut self.values, None);
        Ok(())
    }
    fn get_integer(&mut self, _vr: &[u32], _out: &mut [i32]) -> Result<()> {
        Err(Error::new("the mock has Real variables only"))
    }
    fn set_integer(&mut self, _vr: &[u32], _values: &[i32]) -> Result<()> {
        Err(Error::new("the mock has Real variables only"))
    }
    fn get_boolean(&mut self, _vr: &[u32], _out: &mut [bool]) -> Result<()> {
        Err(Error::new("the mock has Real variables only"))
    }
    fn set_boolean(&mut self, _vr: &[u32], _values: &[bool]) -> Result<()> {
        Err(Error::new("the mock has Real variables only"))
    }
    fn get_string(&mut self, _vr: &[u32]) -> Result<Vec<String>> {
        Err(Error::new("the mock has Real variables only"))
    }
    fn set_string(&mut self, _vr: &[u32], _values: &[&str]) -> Result<()> {
        Err(Error::new("the mock has Real variables only"))
    }
    fn save_state(&mut self) -> Result<StateHandle> {
        self.states.push(self.values.clone());
        Ok(self.states.len() - 1)
    }
    fn restore_state(&mut self, state: StateHandle) -> Result<()> {
        self.values = self.states[state].clone();
        Ok(())
    }
}
