//! modelDescription.xml as a typed model, read with quick-xml, and checked against
//! the standard's rules (FMI 2.0 §2.2, FMI 3.0 §2.4). Every error names the file, the
//! line and the rule.
//!
//! Both versions read into one model. FMI 3.0's value references in `derivative` and
//! ModelStructure are resolved to the positions FMI 2.0 uses, so whatever reads the
//! model needs no second path; its typed variables keep their type ([`Type`]), their
//! `<Dimension>`s (arrays) and `<Alias>`es (as variables of their own, flagged).
//! What is read and what ignored of 3.0 is said per element in [`parse`]:
//! `<Annotations>`, terminals and icons, build descriptions and source files are
//! ignored (nothing a master runs depends on them); clocks are read as variables of
//! type Clock, which the engine refuses.

use crate::units::{BaseUnit, UnitDefinition};
use crate::xml::{self, at, Attributes, Node};
use crate::{Error, Result};
use std::collections::{HashMap, HashSet};
use std::path::Path;

pub use fmi2::{Causality, Initial, Variability};

/// A variable's type. FMI 2.0's Real and Integer are FMI 3.0's Float64 and Int32 (the
/// same values through each version's calls for them), so one variant serves both;
/// the other FMI 3.0 types have their own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Type {
    Real,
    Integer,
    Boolean,
    String,
    Enumeration,
    Float32,
    Int8,
    UInt8,
    Int16,
    UInt16,
    UInt32,
    Int64,
    UInt64,
    Binary,
    Clock,
}

impl Type {
    /// The FMI 2.0 name of the types both versions have, else the FMI 3.0 name.
    pub fn name(self) -> &'static str {
        match self {
            Type::Real => "Real",
            Type::Integer => "Integer",
            Type::Boolean => "Boolean",
            Type::String => "String",
            Type::Enumeration => "Enumeration",
            Type::Float32 => "Float32",
            Type::Int8 => "Int8",
            Type::UInt8 => "UInt8",
            Type::Int16 => "Int16",
            Type::UInt16 => "UInt16",
            Type::UInt32 => "UInt32",
            Type::Int64 => "Int64",
            Type::UInt64 => "UInt64",
            Type::Binary => "Binary",
            Type::Clock => "Clock",
        }
    }

    /// The type an FMI 2.0 type element names.
    fn of_fmi2(element: &str) -> Option<Type> {
        Some(match element {
            "Real" => Type::Real,
            "Integer" => Type::Integer,
            "Boolean" => Type::Boolean,
            "String" => Type::String,
            "Enumeration" => Type::Enumeration,
            _ => return None,
        })
    }

    /// The type an FMI 3.0 variable element names.
    fn of_fmi3(element: &str) -> Option<Type> {
        Some(match element {
            "Float64" => Type::Real,
            "Int32" => Type::Integer,
            "Boolean" => Type::Boolean,
            "String" => Type::String,
            "Enumeration" => Type::Enumeration,
            "Float32" => Type::Float32,
            "Int8" => Type::Int8,
            "UInt8" => Type::UInt8,
            "Int16" => Type::Int16,
            "UInt16" => Type::UInt16,
            "UInt32" => Type::UInt32,
            "Int64" => Type::Int64,
            "UInt64" => Type::UInt64,
            "Binary" => Type::Binary,
            "Clock" => Type::Clock,
            _ => return None,
        })
    }

    /// Floating point: the types that may be continuous.
    pub fn is_float(self) -> bool {
        matches!(self, Type::Real | Type::Float32)
    }
}

/// One `<Dimension>` of an FMI 3.0 array variable: a fixed size, or the value
/// reference of the structural parameter or constant that holds it.
#[derive(Debug, Clone, PartialEq)]
pub struct Dimension {
    pub start: Option<u64>,
    pub value_reference: Option<u32>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
    /// A start of a type the engine does not carry (FMI 3.0's other integers,
    /// Binary, Clock) or of an array, as written.
    Other(String),
}

#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    pub name: String,
    pub value_reference: u32,
    pub description: Option<String>,
    pub causality: Causality,
    pub variability: Variability,
    /// The declared `initial`, or the standard's default for the combination.
    pub initial: Option<Initial>,
    pub ty: Type,
    pub start: Option<Value>,
    pub unit: Option<String>,
    pub declared_type: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    /// For a derivative: the 1-based index of the state it is the derivative of.
    pub derivative: Option<usize>,
    pub can_handle_multiple_set_per_time_instant: Option<bool>,
    /// FMI 3.0 arrays: one per dimension; empty for a scalar.
    pub dimensions: Vec<Dimension>,
    /// An FMI 3.0 `<Alias>` of the variable before it: the same value reference and
    /// value under another name.
    pub alias: bool,
    /// FMI 3.0: the variable is clocked (it has a `clocks` attribute).
    pub clocked: bool,
    /// Line in modelDescription.xml.
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct CoSimulation {
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub can_interpolate_inputs: bool,
    pub max_output_derivative_order: u32,
    pub can_run_asynchronuously: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_not_use_memory_management_functions: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
    /// FMI 3.0: the step the FMU integrates with internally, if it says.
    pub fixed_internal_step_size: Option<f64>,
    /// FMI 3.0: the FMU offers Event Mode in Co-Simulation.
    pub has_event_mode: bool,
    /// FMI 3.0: fmi3DoStep may return before the step's end.
    pub might_return_early_from_do_step: bool,
    /// FMI 3.0: the FMU calls back during a step (intermediate update).
    pub provides_intermediate_update: bool,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelExchange {
    pub model_identifier: String,
    pub completed_integrator_step_not_needed: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub provides_directional_derivative: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Unknown {
    /// 1-based index into the variable list (FMI 3.0: of its value reference).
    pub index: usize,
    /// None: depends on all knowns; Some: exactly these (1-based indices).
    pub dependencies: Option<Vec<usize>>,
    pub line: usize,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct DefaultExperiment {
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    pub step_size: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Default)]
pub struct ModelDescription {
    pub fmi_version: String,
    pub model_name: String,
    /// FMI 2.0's guid, FMI 3.0's instantiationToken: what instantiation passes back.
    pub guid: String,
    pub description: Option<String>,
    pub generation_tool: Option<String>,
    pub number_of_event_indicators: Option<u32>,
    pub co_simulation: Option<CoSimulation>,
    pub model_exchange: Option<ModelExchange>,
    /// FMI 3.0: the FMU declares Scheduled Execution (not run by cosim).
    pub scheduled_execution: bool,
    pub units: Vec<UnitDefinition>,
    pub type_definitions: Vec<String>,
    /// The min and max a Real or Integer SimpleType declares, by type name.
    pub type_ranges: HashMap<String, (Option<f64>, Option<f64>)>,
    /// The unit a Real SimpleType declares, by type name: a variable of that type
    /// without a unit of its own has it (2.2.3).
    pub type_units: HashMap<String, String>,
    /// The items (name, value) an Enumeration type declares, by type name.
    pub type_items: HashMap<String, Vec<(String, i64)>>,
    pub log_categories: Vec<String>,
    pub default_experiment: Option<DefaultExperiment>,
    pub variables: Vec<ScalarVariable>,
    pub outputs: Vec<Unknown>,
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
    /// Harmless problems only the parser sees (a modelIdentifier that is a safe file
    /// name but not a C identifier), listed with the others.
    parse_problems: Vec<Problem>,
}

impl ModelDescription {
    /// Whether this is an FMI 3.0 description.
    pub fn is_fmi3(&self) -> bool {
        self.fmi_version.starts_with("3.")
    }

    /// The sizes of an FMI 3.0 array's dimensions (empty for a scalar), each its fixed
    /// start or the start of the structural parameter or constant that sizes it. None if
    /// a size cannot be told from the description.
    pub fn dimension_sizes(&self, v: &ScalarVariable) -> Option<Vec<u64>> {
        v.dimensions
            .iter()
            .map(|d| match (d.start, d.value_reference) {
                (Some(size), _) => Some(size),
                (None, Some(vr)) => match &self.variables.iter().find(|s| s.value_reference == vr && !s.alias)?.start {
                    Some(Value::Integer(size)) => u64::try_from(*size).ok(),
                    Some(Value::Other(size)) => size.trim().parse().ok(),
                    _ => None,
                },
                (None, None) => None,
            })
            .collect()
    }

    /// How many values a variable holds: 1 for a scalar, the product of an array's
    /// [`Self::dimension_sizes`].
    pub fn elements(&self, v: &ScalarVariable) -> Option<u64> {
        self.dimension_sizes(v)?.into_iter().try_fold(1u64, u64::checked_mul)
    }

    /// The number of continuous states: one per ContinuousStateDerivative (Derivatives
    /// in FMI 2.0), an array's counted by its elements; None if an array's size cannot
    /// be told from the description.
    pub fn continuous_states(&self) -> Option<usize> {
        self.derivatives
            .iter()
            .map(|d| self.variables.get(d.index.wrapping_sub(1)).and_then(|v| self.elements(v)).map(|n| n as usize))
            .sum()
    }

    /// The modelIdentifier of an interface the FMU declares.
    pub fn model_identifier(&self, interface: crate::Interface) -> Option<&str> {
        match interface {
            crate::Interface::CoSimulation => self.co_simulation.as_ref().map(|cs| cs.model_identifier.as_str()),
            crate::Interface::ModelExchange => self.model_exchange.as_ref().map(|me| me.model_identifier.as_str()),
        }
    }

    /// A variable's unit as UnitDefinitions define it (a unit they do not define has no
    /// BaseUnit); None for a variable without a unit.
    pub fn unit_of(&self, v: &ScalarVariable) -> Option<UnitDefinition> {
        let name = v.unit.as_ref()?;
        Some(
            self.units
                .iter()
                .find(|u| &u.name == name)
                .cloned()
                .unwrap_or_else(|| UnitDefinition { name: name.clone(), base: None }),
        )
    }

    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.variables.iter().find(|v| v.name == name)
    }

    pub fn read(path: &Path) -> Result<ModelDescription> {
        Self::read_with(path, Validation::Strict).map(|(md, _)| md)
    }

    /// Reads and checks; with [`Validation::Lenient`] the harmless problems come back
    /// as warnings (each "modelDescription.xml:<line>: ...").
    pub fn read_with(path: &Path, validation: Validation) -> Result<(ModelDescription, Vec<String>)> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::new(format!("modelDescription.xml cannot be read: {e}")))?;
        let named = |text: String| format!("modelDescription.xml{text}");
        Self::parse_with(&text, validation)
            .map(|(md, warnings)| (md, warnings.into_iter().map(named).collect()))
            .map_err(|e| Error::new(named(e.message.clone())))
    }

    /// Rules of the standard that many FMUs in use break without harm to a master
    /// (fmpy runs them too), so they do not stop loading: `cosim check` reports them.
    /// FMI 2.0 §2.2.8: InitialUnknowns lists exactly the outputs with initial approx or
    /// calculated, the calculated parameters, and the continuous states and the
    /// derivatives the Derivatives element exposes whose initial is approx or calculated
    /// (Co-Simulation too). §2.2.7: flat names hold no CR, LF or TAB.
    pub fn lint(&self) -> Vec<String> {
        let mut problems = Vec::new();
        // The derivatives and the continuous states they are the derivatives of.
        let derivatives: HashSet<usize> = self
            .derivatives
            .iter()
            .map(|u| u.index)
            .chain(self.derivatives.iter().filter_map(|u| self.variables.get(u.index.wrapping_sub(1))?.derivative))
            .collect();
        let expected: HashSet<usize> = self
            .variables
            .iter()
            .enumerate()
            .filter(|(i, v)| {
                let (default, _) = initial_rule(v.causality, v.variability, self.is_fmi3());
                let initial = v.initial.or(default);
                let unknown_at_start = matches!(initial, Some(Initial::Approx | Initial::Calculated));
                // FMI 3.0 leaves clocked variables and aliases out (fmpy's rule too).
                let listable = !v.alias && !v.clocked;
                listable && (v.causality == Causality::Output && unknown_at_start)
                    || v.causality == Causality::CalculatedParameter
                    || (derivatives.contains(&(i + 1)) && unknown_at_start)
            })
            .map(|(i, _)| i + 1)
            .collect();
        let listed: HashSet<usize> = self.initial_unknowns.iter().map(|u| u.index).collect();
        if listed != expected {
            let names = |set: &HashSet<usize>| {
                let mut n: Vec<&str> =
                    set.iter().filter_map(|i| self.variables.get(i - 1)).map(|v| v.name.as_str()).collect();
                n.sort_unstable();
                n.join(", ")
            };
            problems.push(format!(
                "ModelStructure/InitialUnknowns must list {{{}}} but lists {{{}}} (2.2.8)",
                names(&expected),
                names(&listed)
            ));
        }
        for v in &self.variables {
            if v.name.contains(['\r', '\n', '\t']) {
                problems.push(format!(":{}: variable name {:?} holds a CR, LF or TAB (2.2.7)", v.line, v.name));
            }
        }
        problems
    }

    /// Consistency rules few checkers make (after VDMCheck's): alias sets (variables
    /// sharing a type and value reference) hold at most one settable variable, one
    /// unit, one start when constant, and no settable variable beside an independent
    /// one; an Integer or Real start lies in [min, max]; unit and log category names are
    /// unique; ModelStructure lists are sorted; the DefaultExperiment's step is shorter
    /// than its span. Reported by `cosim check`, not refused: fmpy runs such FMUs.
    pub fn consistency(&self) -> Vec<String> {
        let mut problems = Vec::new();
        let settable = |v: &ScalarVariable| {
            matches!(v.causality, Causality::Parameter | Causality::Input)
                || (v.variability != Variability::Constant
                    && v.start.is_some()
                    && v.causality != Causality::Independent)
        };
        let mut sets: HashMap<(Type, u32), Vec<&ScalarVariable>> = HashMap::new();
        // An FMI 3.0 <Alias> is the variable itself under another name, not a set of its own.
        for v in self.variables.iter().filter(|v| !v.alias) {
            sets.entry((v.ty, v.value_reference)).or_default().push(v);
        }
        let mut keys: Vec<_> = sets.keys().copied().collect();
        keys.sort_by_key(|(ty, vr)| (ty.name(), *vr));
        for key in keys {
            let set = &sets[&key];
            if set.len() < 2 {
                continue;
            }
            let names = set.iter().map(|v| v.name.as_str()).collect::<Vec<_>>().join(", ");
            let line = set[0].line;
            let mut rule = |what: &str| {
                problems.push(format!(":{line}: alias set {{{names}}} ({} vr {}): {what}", key.0.name(), key.1))
            };
            if set.iter().filter(|v| settable(v)).count() > 1 {
                rule("more than one settable variable");
            }
            let units: HashSet<Option<&str>> = set.iter().map(|v| v.unit.as_deref()).collect();
            if units.len() > 1 {
                rule("more than one unit");
            }
            let constant_starts: Vec<&Option<Value>> =
                set.iter().filter(|v| v.variability == Variability::Constant).map(|v| &v.start).collect();
            if constant_starts.windows(2).any(|w| w[0] != w[1]) {
                rule("constants with different start values");
            }
            if set.iter().any(|v| v.causality == Causality::Independent) && set.iter().any(|v| settable(v)) {
                rule("a settable variable beside the independent one");
            }
        }
        for v in &self.variables {
            let start = match &v.start {
                Some(Value::Integer(i)) => Some(f64::from(*i)),
                _ => None,
            };
            if let Some(x) = start.filter(|x| v.min.is_some_and(|m| *x < m) || v.max.is_some_and(|m| *x > m)) {
                problems.push(format!(":{}: variable '{}': start {x} lies outside [min, max]", v.line, v.name));
            }
        }
        for v in &self.variables {
            let Some((min, max)) = v.declared_type.as_ref().and_then(|t| self.type_ranges.get(t)) else { continue };
            let below = matches!((v.min, min), (Some(m), Some(t)) if m < *t);
            let above = matches!((v.max, max), (Some(m), Some(t)) if m > *t);
            if below || above {
                problems.push(format!(
                    ":{}: variable '{}': its range leaves its declaredType '{}''s [{}, {}]",
                    v.line,
                    v.name,
                    v.declared_type.as_deref().unwrap_or(""),
                    min.unwrap_or(f64::NEG_INFINITY),
                    max.unwrap_or(f64::INFINITY)
                ));
            }
        }
        let duplicates = |names: Vec<&str>| {
            let mut seen = HashSet::new();
            names.into_iter().filter(|n| !seen.insert(*n)).map(str::to_string).collect::<Vec<_>>()
        };
        for name in duplicates(self.units.iter().map(|u| u.name.as_str()).collect()) {
            problems.push(format!("unit '{name}' is defined twice in UnitDefinitions"));
        }
        for name in duplicates(self.log_categories.iter().map(String::as_str).collect()) {
            problems.push(format!("log category '{name}' is declared twice"));
        }
        // Only InitialUnknowns has an order (2.2.8); that of Outputs and Derivatives "is
        // defined by the exporting tool".
        let sorted_by_index = !self.is_fmi3();
        if let Some(w) = self.initial_unknowns.windows(2).find(|w| sorted_by_index && w[1].index <= w[0].index) {
            problems.push(format!(":{}: ModelStructure/InitialUnknowns is not sorted by index (2.2.8)", w[1].line));
        }
        if let Some(de) = &self.default_experiment {
            let span = de.stop_time.unwrap_or(1.0) - de.start_time.unwrap_or(0.0);
            if let Some(h) = de.step_size.filter(|h| *h >= span) {
                problems
                    .push(format!("DefaultExperiment stepSize {h} is not shorter than stopTime - startTime = {span}"));
            }
        }
        problems
    }

    /// Parses and checks. Error messages start with ":<line>: " so callers can prefix
    /// the file name.
    pub fn parse(text: &str) -> Result<ModelDescription> {
        Self::parse_with(text, Validation::Strict).map(|(md, _)| md)
    }

    /// Parses and checks; the first problem not waived by `validation` refuses it.
    pub fn parse_with(text: &str, validation: Validation) -> Result<(ModelDescription, Vec<String>)> {
        let md = parse(text)?;
        let (waived, refused): (Vec<Problem>, Vec<Problem>) =
            problems(&md).into_iter().partition(|p| p.harmless && validation == Validation::Lenient);
        match refused.first() {
            Some(p) => Err(Error::new(p.to_string())),
            None => Ok((md, waived.iter().map(Problem::to_string).collect())),
        }
    }

    /// Every rule of §2.2 the description breaks (after it parsed), for reports that
    /// list them all.
    pub fn problems(&self) -> Vec<Problem> {
        problems(self)
    }
}

/// A modelIdentifier: it names the binary inside the archive
/// (`binaries/<platform>/<id>.so`), so any form that could resolve outside that folder
/// is refused outright (empty, `/`, `\`, NUL, a leading `.`, which covers `..`). The
/// standard also asks for a C identifier (FMI 2.0 §4.3.1); other departures from that
/// (a hyphen, say) are harmless to a master, which only loads the file, and are noted.
fn model_identifier(a: &Attributes, md: &mut ModelDescription) -> Result<String> {
    let text = a.required("modelIdentifier")?;
    if text.is_empty() || text.starts_with('.') || text.contains(['/', '\\', '\0']) {
        return Err(at(
            a.line,
            format!("modelIdentifier=\"{text}\" is not a file name inside binaries/<platform>/ (FMI 2.0 §2.3)"),
        ));
    }
    let mut chars = text.chars();
    let c_identifier = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !c_identifier {
        md.parse_problems.push(Problem::harmless(
            a.line,
            format!("modelIdentifier=\"{text}\" is not a C identifier (FMI 2.0 §4.3.1)"),
        ));
    }
    Ok(text.to_string())
}

/// An enumeration attribute in the standard's spelling, or its default when absent.
fn enumerated<T>(a: &Attributes, key: &str, parse: fn(&str) -> Option<T>) -> Result<Option<T>> {
    a.get(key)
        .map(|text| {
            parse(text).ok_or_else(|| at(a.line, format!("{key}=\"{text}\" is not one of the standard's values")))
        })
        .transpose()
}

fn causality(a: &Attributes) -> Result<Causality> {
    Ok(enumerated(a, "causality", Causality::from_xml)?.unwrap_or(Causality::Local))
}

fn variability(a: &Attributes) -> Result<Variability> {
    Ok(enumerated(a, "variability", Variability::from_xml)?.unwrap_or(Variability::Continuous))
}

fn initial(a: &Attributes) -> Result<Option<Initial>> {
    enumerated(a, "initial", Initial::from_xml)
}

fn dependencies(a: &Attributes) -> Result<Option<Vec<usize>>> {
    a.get("dependencies")
        .map(|d| {
            d.split_whitespace()
                .map(|i| {
                    i.parse::<usize>().map_err(|_| at(a.line, format!("dependencies=\"{d}\" holds a non-index '{i}'")))
                })
                .collect()
        })
        .transpose()
}

fn parse(text: &str) -> Result<ModelDescription> {
    let mut reader = xml::Reader::new(text);
    let mut md = ModelDescription::default();
    let mut stack: Vec<String> = Vec::new();
    let mut pending: Option<Attributes> = None; // the open ScalarVariable
    let mut pending_fmi3: Option<Fmi3Variable> = None; // the open FMI 3.0 variable
    let mut references = References::default();
    let mut pending_unit: Option<UnitDefinition> = None;
    let mut seen_root = false;
    while let Some(node) = reader.next_node()? {
        let (a, is_empty) = match node {
            Node::Open { attributes, empty } => (attributes, empty),
            Node::Close => {
                let closed = stack.pop().unwrap_or_default();
                if closed == "ScalarVariable" {
                    finish_variable(&mut md, pending.take(), None)?;
                } else if closed == "Fmi3Variable" {
                    if let Some(variable) = pending_fmi3.take() {
                        finish_fmi3_variable(&mut md, variable, &mut references)?;
                    }
                } else if closed == "Unit" {
                    md.units.extend(pending_unit.take());
                }
                continue;
            }
        };
        let parent = stack.last().map(String::as_str).unwrap_or("");
        match (parent, a.element.as_str()) {
            ("", "fmiModelDescription") if seen_root => {
                return Err(at(a.line, "a second <fmiModelDescription> root element"));
            }
            ("", "fmiModelDescription") => {
                seen_root = true;
                md.fmi_version = a.required("fmiVersion")?.to_string();
                md.model_name = a.required("modelName")?.to_string();
                md.guid = match md.fmi_version.as_str() {
                    "2.0" => a.required("guid")?.to_string(),
                    _ if md.is_fmi3() => a.required("instantiationToken")?.to_string(),
                    // Another version: refused by the checks, which name it.
                    _ => a.get("guid").or(a.get("instantiationToken")).unwrap_or_default().to_string(),
                };
                md.description = a.get("description").map(str::to_string);
                md.generation_tool = a.get("generationTool").map(str::to_string);
                md.number_of_event_indicators = a.number("numberOfEventIndicators")?;
            }
            ("", other) => return Err(at(a.line, format!("the root element is <{other}>, not <fmiModelDescription>"))),
            ("fmiModelDescription", "CoSimulation") => {
                // FMI 3.0 spells FMUState with a capital S and pluralizes the derivatives.
                let fmi3 = md.is_fmi3();
                let key = |two: &'static str, three: &'static str| if fmi3 { three } else { two };
                md.co_simulation = Some(CoSimulation {
                    model_identifier: model_identifier(&a, &mut md)?,
                    needs_execution_tool: a.flag("needsExecutionTool")?,
                    can_handle_variable_communication_step_size: a.flag("canHandleVariableCommunicationStepSize")?,
                    can_interpolate_inputs: a.flag("canInterpolateInputs")?,
                    max_output_derivative_order: a.number("maxOutputDerivativeOrder")?.unwrap_or(0),
                    can_run_asynchronuously: a.flag("canRunAsynchronuously")?,
                    can_be_instantiated_only_once_per_process: a.flag("canBeInstantiatedOnlyOncePerProcess")?,
                    can_not_use_memory_management_functions: a.flag("canNotUseMemoryManagementFunctions")?,
                    can_get_and_set_fmu_state: a.flag(key("canGetAndSetFMUstate", "canGetAndSetFMUState"))?,
                    can_serialize_fmu_state: a.flag(key("canSerializeFMUstate", "canSerializeFMUState"))?,
                    provides_directional_derivative: a
                        .flag(key("providesDirectionalDerivative", "providesDirectionalDerivatives"))?,
                    fixed_internal_step_size: a.real("fixedInternalStepSize")?,
                    has_event_mode: a.flag("hasEventMode")?,
                    might_return_early_from_do_step: a.flag("mightReturnEarlyFromDoStep")?,
                    provides_intermediate_update: a.flag("providesIntermediateUpdate")?,
                })
            }
            ("fmiModelDescription", "ModelExchange") => {
                let fmi3 = md.is_fmi3();
                let key = |two: &'static str, three: &'static str| if fmi3 { three } else { two };
                md.model_exchange = Some(ModelExchange {
                    model_identifier: model_identifier(&a, &mut md)?,
                    completed_integrator_step_not_needed: if fmi3 {
                        !a.flag("needsCompletedIntegratorStep")?
                    } else {
                        a.flag("completedIntegratorStepNotNeeded")?
                    },
                    can_be_instantiated_only_once_per_process: a.flag("canBeInstantiatedOnlyOncePerProcess")?,
                    can_get_and_set_fmu_state: a.flag(key("canGetAndSetFMUstate", "canGetAndSetFMUState"))?,
                    can_serialize_fmu_state: a.flag(key("canSerializeFMUstate", "canSerializeFMUState"))?,
                    provides_directional_derivative: a
                        .flag(key("providesDirectionalDerivative", "providesDirectionalDerivatives"))?,
                })
            }
            ("fmiModelDescription", "ScheduledExecution") => md.scheduled_execution = true,
            ("UnitDefinitions", "Unit") => {
                let unit = UnitDefinition { name: a.required("name")?.to_string(), base: None };
                if is_empty {
                    md.units.push(unit);
                } else {
                    pending_unit = Some(unit);
                }
            }
            ("Unit", "BaseUnit") => {
                if let Some(unit) = pending_unit.as_mut() {
                    unit.base = Some(BaseUnit::read(&a)?);
                }
            }
            ("TypeDefinitions", "SimpleType") => md.type_definitions.push(a.required("name")?.to_string()),
            // FMI 3.0: the type is the element (Float64Type, Int32Type, ...), its attributes on it.
            ("TypeDefinitions", element) if md.is_fmi3() && element.ends_with("Type") => {
                let name = a.required("name")?.to_string();
                if element.starts_with("Float") || element.starts_with("Int") || element.starts_with("UInt") {
                    md.type_ranges.insert(name.clone(), (a.real("min")?, a.real("max")?));
                }
                if let Some(unit) = a.get("unit") {
                    md.type_units.insert(name.clone(), unit.to_string());
                }
                md.type_definitions.push(name);
            }
            ("SimpleType", "Real" | "Integer") => {
                if let Some(name) = md.type_definitions.last() {
                    md.type_ranges.insert(name.clone(), (a.real("min")?, a.real("max")?));
                    if let Some(unit) = a.get("unit") {
                        md.type_units.insert(name.clone(), unit.to_string());
                    }
                }
            }
            // FMI 2.0: SimpleType > Enumeration > Item; 3.0: EnumerationType > Item. Only
            // SSP's enumeration mappings use them: an item without a name or a whole-number
            // value is left out rather than refusing the FMU.
            ("Enumeration" | "EnumerationType", "Item") => {
                if let (Some(type_name), Some(item), Ok(Some(value))) =
                    (md.type_definitions.last(), a.get("name"), a.number::<i64>("value"))
                {
                    md.type_items.entry(type_name.clone()).or_default().push((item.to_string(), value));
                }
            }
            ("LogCategories", "Category") => md.log_categories.push(a.required("name")?.to_string()),
            ("fmiModelDescription", "DefaultExperiment") => {
                md.default_experiment = Some(DefaultExperiment {
                    start_time: a.real("startTime")?,
                    stop_time: a.real("stopTime")?,
                    tolerance: a.real("tolerance")?,
                    step_size: a.real("stepSize")?,
                })
            }
            ("ModelVariables", element) if md.is_fmi3() => {
                let ty = Type::of_fmi3(element)
                    .ok_or_else(|| at(a.line, format!("<{element}> is not an FMI 3.0 variable type")))?;
                let variable =
                    Fmi3Variable { attributes: a, ty, dimensions: Vec::new(), start: None, aliases: Vec::new() };
                if is_empty {
                    finish_fmi3_variable(&mut md, variable, &mut references)?;
                } else {
                    pending_fmi3 = Some(variable);
                    stack.push("Fmi3Variable".into());
                }
                continue;
            }
            ("Fmi3Variable", child) => {
                if let Some(v) = pending_fmi3.as_mut() {
                    match child {
                        "Dimension" => v.dimensions.push(Dimension {
                            start: a.number("start")?,
                            value_reference: a.number("valueReference")?,
                        }),
                        // String and Binary starts are elements; one per array element.
                        "Start" => v.start.get_or_insert_with(Vec::new).push(a.required("value")?.to_string()),
                        "Alias" => {
                            v.aliases.push((a.required("name")?.to_string(), a.get("description").map(str::to_string)))
                        }
                        _ => {}
                    }
                }
            }
            (
                "ModelStructure",
                kind @ ("Output" | "ContinuousStateDerivative" | "InitialUnknown" | "EventIndicator" | "ClockedState"),
            ) if md.is_fmi3() => {
                let vr =
                    a.number("valueReference")?.ok_or_else(|| at(a.line, format!("<{kind}> lacks valueReference")))?;
                let dependencies = a
                    .get("dependencies")
                    .map(|d| {
                        d.split_whitespace()
                            .map(|r| {
                                r.parse::<u32>().map_err(|_| {
                                    at(a.line, format!("dependencies=\"{d}\" holds a non-value-reference '{r}'"))
                                })
                            })
                            .collect::<Result<Vec<u32>>>()
                    })
                    .transpose()?;
                references.unknowns.push((kind.to_string(), vr, dependencies, a.line));
            }
            ("ModelVariables", "ScalarVariable") => {
                if is_empty {
                    return Err(at(a.line, "<ScalarVariable> needs exactly one type element (Real, Integer, ...)"));
                }
                pending = Some(a);
                stack.push("ScalarVariable".into());
                continue;
            }
            ("ScalarVariable", "Real" | "Integer" | "Boolean" | "String" | "Enumeration") => {
                let variable =
                    pending.take().ok_or_else(|| at(a.line, "a second type element in one <ScalarVariable>"))?;
                finish_variable(&mut md, Some(variable), Some(a))?;
                if !is_empty {
                    stack.push("type".into());
                }
                continue;
            }
            ("Outputs" | "Derivatives" | "InitialUnknowns", "Unknown") => {
                let unknown =
                    Unknown { index: a.number("index")?.unwrap_or(0), dependencies: dependencies(&a)?, line: a.line };
                match parent {
                    "Outputs" => md.outputs.push(unknown),
                    "Derivatives" => md.derivatives.push(unknown),
                    _ => md.initial_unknowns.push(unknown),
                }
            }
            _ => {}
        }
        if !is_empty {
            stack.push(a.element);
        }
    }
    if !seen_root {
        return Err(at(1, "no <fmiModelDescription> element"));
    }
    if !stack.is_empty() {
        return Err(at(reader.line(), format!("the document ends inside <{}>", stack.last().unwrap())));
    }
    if md.is_fmi3() {
        references.resolve(&mut md);
    }
    Ok(md)
}

/// An FMI 3.0 variable being read: its element's attributes and its children.
struct Fmi3Variable {
    attributes: Attributes,
    ty: Type,
    dimensions: Vec<Dimension>,
    /// The values of `<Start>` children (String, Binary).
    start: Option<Vec<String>>,
    aliases: Vec<(String, Option<String>)>,
}

/// FMI 3.0 names variables by value reference where FMI 2.0 uses positions; they are
/// resolved once every variable is read.
#[derive(Default)]
struct References {
    /// (position of the derivative, value reference of its state, line).
    derivatives: Vec<(usize, u32, usize)>,
    /// (element, value reference, dependencies, line) of ModelStructure.
    unknowns: Vec<(String, u32, Option<Vec<u32>>, usize)>,
}

impl References {
    fn resolve(self, md: &mut ModelDescription) {
        let positions: HashMap<u32, usize> = md
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| !v.alias)
            .map(|(i, v)| (v.value_reference, i + 1))
            .collect();
        let mut unresolved = Vec::new();
        let mut index = |vr: u32, line: usize, what: &str| {
            positions.get(&vr).copied().unwrap_or_else(|| {
                unresolved.push(Problem::fatal(line, format!("{what}: valueReference {vr} names no variable")));
                0
            })
        };
        for (derivative, vr, line) in self.derivatives {
            md.variables[derivative].derivative = Some(index(vr, line, "derivative"));
        }
        let mut event_indicators = 0;
        let elements = |md: &ModelDescription, index: usize| {
            md.variables.get(index.wrapping_sub(1)).and_then(|v| md.elements(v)).unwrap_or(1) as u32
        };
        for (kind, vr, dependencies, line) in self.unknowns {
            let what = format!("ModelStructure/{kind}");
            let unknown = Unknown {
                index: index(vr, line, &what),
                dependencies: dependencies.map(|d| d.into_iter().map(|r| index(r, line, &what)).collect()),
                line,
            };
            match kind.as_str() {
                "Output" => md.outputs.push(unknown),
                "ContinuousStateDerivative" => md.derivatives.push(unknown),
                "InitialUnknown" => md.initial_unknowns.push(unknown),
                // An array of indicators counts its elements, as fmi3GetNumberOfEventIndicators does.
                "EventIndicator" => event_indicators += elements(md, unknown.index),
                _ => {}
            }
        }
        md.number_of_event_indicators = Some(event_indicators);
        md.parse_problems.extend(unresolved);
    }
}

/// Completes an FMI 3.0 variable (and its aliases) from its element and children.
fn finish_fmi3_variable(md: &mut ModelDescription, v: Fmi3Variable, references: &mut References) -> Result<()> {
    let a = &v.attributes;
    let scalar = v.dimensions.is_empty();
    // Array starts are lists; the engine addresses scalars only, so they stay unread.
    let written = || a.get("start").map(str::to_string).or_else(|| v.start.as_ref().map(|s| s.join(" ")));
    let start = match (v.ty, scalar) {
        (_, false) => written().map(Value::Other),
        (Type::Real | Type::Float32, true) => a.real("start")?.map(Value::Real),
        (Type::Integer, true) => a.number::<i32>("start")?.map(Value::Integer),
        (Type::Boolean, true) => a.boolean("start")?.map(Value::Boolean),
        (Type::String, true) => v.start.as_ref().and_then(|s| s.first()).map(|s| Value::String(s.clone())).or_else(|| {
            // Dymola 2023x writes a String's start as an attribute, which FMI 3.0 does not
            // have: read, and listed.
            let text = a.get("start")?;
            md.parse_problems.push(Problem::harmless(
                a.line,
                format!(
                    "variable '{}': a String's start is given as an attribute; FMI 3.0 puts it in <Start value=\"...\"/> (§2.4.7)",
                    a.get("name").unwrap_or("?")
                ),
            ));
            Some(Value::String(text.to_string()))
        }),
        _ => written().map(Value::Other),
    };
    let declared_type = a.get("declaredType").map(str::to_string);
    let variable = ScalarVariable {
        name: a.required("name")?.to_string(),
        value_reference: a
            .number("valueReference")?
            .ok_or_else(|| at(a.line, format!("<{}> lacks valueReference", a.element)))?,
        description: a.get("description").map(str::to_string),
        causality: causality(a)?,
        variability: match a.get("variability") {
            // FMI 3.0's default: continuous only for floating point, else discrete.
            None if !v.ty.is_float() => Variability::Discrete,
            _ => variability(a)?,
        },
        initial: initial(a)?,
        ty: v.ty,
        start,
        unit: a
            .get("unit")
            .or_else(|| declared_type.as_deref().and_then(|d| md.type_units.get(d)).map(String::as_str))
            .map(str::to_string),
        declared_type,
        min: if v.ty.is_float() || v.ty == Type::Integer { a.real("min")? } else { None },
        max: if v.ty.is_float() || v.ty == Type::Integer { a.real("max")? } else { None },
        nominal: a.real("nominal")?,
        derivative: None,
        can_handle_multiple_set_per_time_instant: a.boolean("canHandleMultipleSetPerTimeInstant")?,
        dimensions: v.dimensions,
        alias: false,
        clocked: a.get("clocks").is_some(),
        line: a.line,
    };
    if let Some(state) = a.number::<u32>("derivative")? {
        references.derivatives.push((md.variables.len(), state, a.line));
    }
    let aliases: Vec<ScalarVariable> = v
        .aliases
        .into_iter()
        .map(|(name, description)| ScalarVariable {
            name,
            description: description.or_else(|| variable.description.clone()),
            alias: true,
            ..variable.clone()
        })
        .collect();
    md.variables.push(variable);
    md.variables.extend(aliases);
    Ok(())
}

/// Completes a ScalarVariable from its attributes and its type element. A variable
/// closed without a type element arrives with `type_element` None.
fn finish_variable(
    md: &mut ModelDescription,
    variable: Option<Attributes>,
    type_element: Option<Attributes>,
) -> Result<()> {
    let Some(v) = variable else { return Ok(()) };
    let t = type_element.ok_or_else(|| at(v.line, "<ScalarVariable> has no type element (Real, Integer, ...)"))?;
    let ty = Type::of_fmi2(&t.element).unwrap_or(Type::Enumeration);
    let start = match (ty, t.get("start")) {
        (_, None) => None,
        (Type::Real, Some(_)) => t.real("start")?.map(Value::Real),
        (Type::Integer | Type::Enumeration, Some(_)) => t.number::<i32>("start")?.map(Value::Integer),
        (Type::Boolean, Some(_)) => t.boolean("start")?.map(Value::Boolean),
        (Type::String, Some(s)) => Some(Value::String(s.to_string())),
        (_, Some(_)) => None,
    };
    md.variables.push(ScalarVariable {
        name: v.required("name")?.to_string(),
        value_reference: v
            .number("valueReference")?
            .ok_or_else(|| at(v.line, "<ScalarVariable> lacks valueReference"))?,
        description: v.get("description").map(str::to_string),
        causality: causality(&v)?,
        variability: variability(&v)?,
        initial: initial(&v)?,
        ty,
        start,
        unit: t
            .get("unit")
            .or_else(|| t.get("declaredType").and_then(|d| md.type_units.get(d)).map(String::as_str))
            .map(str::to_string),
        declared_type: t.get("declaredType").map(str::to_string),
        min: t.real("min")?,
        max: t.real("max")?,
        nominal: t.real("nominal")?,
        derivative: t.number("derivative")?,
        can_handle_multiple_set_per_time_instant: v.boolean("canHandleMultipleSetPerTimeInstant")?,
        dimensions: Vec::new(),
        alias: false,
        clocked: false,
        line: v.line,
    });
    Ok(())
}

/// The standard's default `initial` for a combination, and the values it allows
/// (FMI 2.0, section 2.2.7, the table under "initial").
fn initial_rule(c: Causality, v: Variability, fmi3: bool) -> (Option<Initial>, &'static [Initial]) {
    use Causality::*;
    use Initial::*;
    use Variability::*;
    match (v, c) {
        // FMI 3.0 gives inputs initial="exact" (§2.4.7.5); FMI 2.0 none.
        (Discrete | Continuous, Input) if fmi3 => (Some(Exact), &[Exact]),
        (Constant, Output | Local) => (Some(Exact), &[Exact]),
        (Fixed | Tunable, Parameter | StructuralParameter) => (Some(Exact), &[Exact]),
        (Fixed | Tunable, CalculatedParameter | Local) => (Some(Calculated), &[Calculated, Approx]),
        (Discrete | Continuous, Output | Local) => (Some(Calculated), &[Calculated, Exact, Approx]),
        _ => (None, &[]),
    }
}

/// Combinations the standard forbids (FMI 2.0, section 2.2.7, the table of
/// causality against variability).
fn combination_allowed(c: Causality, v: Variability) -> bool {
    use Causality::*;
    use Variability::*;
    !matches!(
        (v, c),
        (Constant, Parameter | StructuralParameter | CalculatedParameter | Input | Independent)
            | (Fixed | Tunable, Input | Output | Independent)
            | (Discrete, Parameter | StructuralParameter | CalculatedParameter | Independent)
            | (Continuous, Parameter | StructuralParameter | CalculatedParameter)
    )
}

/// A rule the description breaks. Harmless ones leave every value reference,
/// index and bound the master relies on sound (a start value with
/// initial="calculated", an Integer marked continuous, ...): fmpy runs such FMUs with
/// validate=False, and so does this importer with [`Validation::Lenient`]. The others
/// (indices out of range, NaN bounds, duplicate or empty names, another FMI version)
/// are never waived.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub line: usize,
    pub message: String,
    pub harmless: bool,
}

impl Problem {
    fn fatal(line: usize, message: String) -> Problem {
        Problem { line, message, harmless: false }
    }

    fn harmless(line: usize, message: String) -> Problem {
        Problem { line, message, harmless: true }
    }
}

impl std::fmt::Display for Problem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, ":{}: {}", self.line, self.message)
    }
}

/// How strictly a description is checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Validation {
    /// Any broken rule refuses the description.
    Strict,
    /// Harmless broken rules are returned as warnings.
    Lenient,
}

/// Every rule of §2.2 the description breaks, in document order.
fn problems(md: &ModelDescription) -> Vec<Problem> {
    let mut found = md.parse_problems.clone();
    if md.fmi_version != "2.0" && md.fmi_version != "3.0" {
        found
            .push(Problem::fatal(1, format!("fmiVersion=\"{}\": this importer reads FMI 2.0 and 3.0", md.fmi_version)));
        return found;
    }
    if md.is_fmi3() {
        found.extend(fmi3_problems(md));
    }
    let mut names = HashSet::new();
    for v in &md.variables {
        let line = v.line;
        let text = |what: String| format!("variable '{}': {what}", v.name);
        if v.causality == Causality::StructuralParameter && !md.is_fmi3() {
            found.push(Problem::fatal(line, text("causality structuralParameter is FMI 3.0's, not 2.0's".into())));
        }
        if v.name.is_empty() {
            found.push(Problem::fatal(line, text("the name is empty (2.2.7)".into())));
        }
        let nan = |x: &Option<f64>| x.is_some_and(f64::is_nan);
        if nan(&v.min) || nan(&v.max) || nan(&v.nominal) || matches!(v.start, Some(Value::Real(x)) if x.is_nan()) {
            found.push(Problem::fatal(line, text("a start, min, max or nominal of NaN bounds nothing".into())));
        }
        if !names.insert(v.name.as_str()) {
            found.push(Problem::fatal(line, text("the name is not unique (2.2.7)".into())));
        }
        if !combination_allowed(v.causality, v.variability) {
            found.push(Problem::harmless(
                line,
                text(format!(
                    "causality {:?} with variability {:?} is not allowed (2.2.7)",
                    v.causality, v.variability
                )),
            ));
        }
        if v.variability == Variability::Continuous && !v.ty.is_float() {
            found.push(Problem::harmless(
                line,
                text(format!("only floating-point variables can be continuous, this is {}", v.ty.name())),
            ));
        }
        let (default, allowed) = initial_rule(v.causality, v.variability, md.is_fmi3());
        let initial = match v.initial {
            Some(i) if !allowed.contains(&i) => {
                found.push(Problem::harmless(
                    line,
                    text(format!(
                        "initial {:?} is not allowed for causality {:?}, variability {:?} (2.2.7)",
                        i, v.causality, v.variability
                    )),
                ));
                Some(i)
            }
            Some(i) => Some(i),
            None => default,
        };
        // A clock has no start (FMI 3.0 §2.4.7.6).
        let needs_start = (matches!(initial, Some(Initial::Exact | Initial::Approx))
            || v.causality == Causality::Input)
            && v.ty != Type::Clock;
        if needs_start && v.start.is_none() {
            found.push(Problem::harmless(
                line,
                text("a start value is required (initial exact or approx, or an input) (2.2.7)".into()),
            ));
        }
        if (initial == Some(Initial::Calculated) || v.causality == Causality::Independent) && v.start.is_some() {
            found.push(Problem::harmless(
                line,
                text("a start value is not allowed with initial=\"calculated\" or causality independent".into()),
            ));
        }
        if let (Some(min), Some(max)) = (v.min, v.max) {
            if min > max {
                found.push(Problem::harmless(line, text(format!("min {min} exceeds max {max}"))));
            }
        }
        if let (Some(Value::Real(s)), true) = (&v.start, v.min.is_some() || v.max.is_some()) {
            if v.min.is_some_and(|m| *s < m) || v.max.is_some_and(|m| *s > m) {
                found.push(Problem::harmless(line, text(format!("start {s} lies outside [min, max]"))));
            }
        }
        if let Some(unit) = &v.unit {
            if !md.units.iter().any(|u| &u.name == unit) {
                found.push(Problem::harmless(line, text(format!("unit '{unit}' is not declared in UnitDefinitions"))));
            }
        }
        if let Some(t) = &v.declared_type {
            if !md.type_definitions.contains(t) {
                found.push(Problem::harmless(
                    line,
                    text(format!("declaredType '{t}' is not defined in TypeDefinitions")),
                ));
            }
        }
    }
    let n = md.variables.len();
    for (list, name) in
        [(&md.outputs, "Outputs"), (&md.derivatives, "Derivatives"), (&md.initial_unknowns, "InitialUnknowns")]
    {
        for u in list {
            if u.index == 0 || u.index > n {
                found
                    .push(Problem::fatal(u.line, format!("ModelStructure/{name}: index {} is not in 1..{n}", u.index)));
            }
            if let Some(d) = u.dependencies.as_ref().and_then(|d| d.iter().find(|&&i| i == 0 || i > n)) {
                found.push(Problem::fatal(u.line, format!("ModelStructure/{name}: dependency {d} is not in 1..{n}")));
            }
        }
    }
    found.extend(unknown_dependencies(md));
    let listed: HashSet<usize> = md.outputs.iter().map(|u| u.index).collect();
    for (i, v) in md.variables.iter().enumerate() {
        if v.causality == Causality::Output && !v.alias && !listed.contains(&(i + 1)) {
            let what = format!("output '{}' is missing from ModelStructure/Outputs (2.2.8)", v.name);
            found.push(Problem::harmless(v.line, what));
        }
    }
    for u in md.outputs.iter().filter(|u| (1..=n).contains(&u.index)) {
        let v = &md.variables[u.index - 1];
        if v.causality != Causality::Output {
            let what = format!("ModelStructure/Outputs lists '{}', which is not an output (2.2.8)", v.name);
            found.push(Problem::harmless(u.line, what));
        }
    }
    found
}

/// The rules FMI 3.0 adds (§2.4.7): exactly one independent variable; value
/// references unique but for aliases; a dimension sized by a structural parameter or
/// a constant of an integer type, or fixed.
fn fmi3_problems(md: &ModelDescription) -> Vec<Problem> {
    let mut found = Vec::new();
    let independents: Vec<&ScalarVariable> =
        md.variables.iter().filter(|v| !v.alias && v.causality == Causality::Independent).collect();
    if independents.len() != 1 {
        found.push(Problem::fatal(
            1,
            format!(
                "FMI 3.0 requires exactly one variable with causality=\"independent\", this description has {}",
                independents.len()
            ),
        ));
    }
    let mut owners: HashMap<u32, &str> = HashMap::new();
    for v in md.variables.iter().filter(|v| !v.alias) {
        if let Some(first) = owners.insert(v.value_reference, &v.name) {
            found.push(Problem::fatal(
                v.line,
                format!(
                    "variable '{}': valueReference {} is also '{first}'s (FMI 3.0 §2.4.7)",
                    v.name, v.value_reference
                ),
            ));
        }
    }
    let integer = |ty: Type| {
        matches!(
            ty,
            Type::Integer
                | Type::Int8
                | Type::UInt8
                | Type::Int16
                | Type::UInt16
                | Type::UInt32
                | Type::Int64
                | Type::UInt64
        )
    };
    for v in &md.variables {
        // An array's start is one value for all its elements, or one per element (§2.4.7).
        if let (Some(Value::Other(start)), Some(elements), false) =
            (&v.start, md.elements(v), matches!(v.ty, Type::String | Type::Binary))
        {
            let given = start.split_whitespace().count() as u64;
            if !v.dimensions.is_empty() && given != 1 && given != elements {
                found.push(Problem::harmless(
                    v.line,
                    format!(
                        "variable '{}': {given} start values for an array of {elements} (one, or one per element)",
                        v.name
                    ),
                ));
            }
        }
        for d in &v.dimensions {
            let sized = match (d.start, d.value_reference) {
                (Some(_), None) => true,
                (None, Some(vr)) => md.variables.iter().any(|s| {
                    s.value_reference == vr
                        && integer(s.ty)
                        && (s.causality == Causality::StructuralParameter || s.variability == Variability::Constant)
                }),
                _ => false,
            };
            if !sized {
                found.push(Problem::fatal(
                    v.line,
                    format!(
                        "variable '{}': a <Dimension> needs a start or the valueReference of an integer structural parameter or constant",
                        v.name
                    ),
                ));
            }
        }
    }
    found
}

/// FMI 2.0 §2.2.8: a dependency names a known. Outputs and Derivatives depend on
/// inputs, continuous states and the independent variable; InitialUnknowns also on
/// parameters and variables with initial="exact". A parameter or a constant is taken
/// as known everywhere: the Reference FMU BouncingBall lists `g` among der(v)'s
/// dependencies and fmpy runs it, and a value fixed while the model runs cannot
/// mislead a master. Indices out of range are refused elsewhere and skipped here.
fn unknown_dependencies(md: &ModelDescription) -> Vec<Problem> {
    let states: HashSet<usize> = md.variables.iter().filter_map(|v| v.derivative).collect();
    let known = |index: usize, at_initialization: bool| {
        let v = &md.variables[index - 1];
        let initial = v.initial.or(initial_rule(v.causality, v.variability, md.is_fmi3()).0);
        matches!(
            v.causality,
            Causality::Input | Causality::Independent | Causality::Parameter | Causality::StructuralParameter
        ) || v.variability == Variability::Constant
            || states.contains(&index)
            || (at_initialization && initial == Some(Initial::Exact))
    };
    let n = md.variables.len();
    let mut found = Vec::new();
    for (list, name, at_initialization) in [
        (&md.outputs, "Outputs", false),
        (&md.derivatives, "Derivatives", false),
        (&md.initial_unknowns, "InitialUnknowns", true),
    ] {
        for u in list.iter().filter(|u| (1..=n).contains(&u.index)) {
            let strangers: Vec<&str> = u
                .dependencies
                .iter()
                .flatten()
                .filter(|&&d| (1..=n).contains(&d) && !known(d, at_initialization))
                .map(|&d| md.variables[d - 1].name.as_str())
                .collect();
            if !strangers.is_empty() {
                found.push(Problem::harmless(
                    u.line,
                    format!(
                        "ModelStructure/{name}: '{}' depends on {}, not a known here (2.2.8)",
                        md.variables[u.index - 1].name,
                        strangers.join(", ")
                    ),
                ));
            }
        }
    }
    found
}
