//! SSP (System Structure and Parameterization, 1.0 and 2.0) read into an ordinary
//! engine [`System`]: the components opened as units named by their paths
//! ("system.component"), the connections traced through the systems' connectors to
//! one output → input connection each (their transformations and unit conversions
//! composed), the parameter bindings applied by the standard's precedence as
//! settings. Trials, recording and states then work as for a system a script built.
//!
//! [`files`] reads the three formats; [`package`] finds the files and keeps them
//! inside the package; [`export`] writes a system as SSP.

pub mod export;
pub mod files;
mod package;
mod parameters;

use crate::engine::algorithm::{Grid, StepSize, Transform};
use crate::engine::observer::Derived;
use crate::engine::simulate::{communication_step, parse_setting};
use crate::engine::unit::{FmuUnit, Integration, Solver, Tolerance};
use crate::engine::{unit_conversion, System, Trial};
use files::{in_file, Connector, Implementation, Kind, Node, NodeKind, Ssd, Transformation};
use fmi_import::description::{Causality, ModelDescription, Type, Validation, Value};
use fmi_import::instance::CoSimulationModes;
use fmi_import::units::{Linear, UnitDefinition};
use fmi_import::{Error, Result};
use std::collections::HashMap;
use std::path::Path;

pub struct Options {
    /// A variant: the file name of an SSD beside SystemStructure.ssd (with or without
    /// ".ssd"), or the name its root element gives.
    pub variant: Option<String>,
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub validation: Validation,
}

/// A system read from SSP (its grid: the package's start, stop and step), and what
/// to record by default.
pub struct Loaded {
    pub system: System,
    /// The output connectors of the root system's components, as "component.variable".
    pub outputs: Vec<String>,
    /// Each unit's component as the SSD gives it, by unit index.
    pub components: Vec<Component>,
}

/// A component as the SSD declares it: its `source` and its connectors with the
/// units the SSD gives them (checked to agree with the FMU's where both give one).
pub struct Component {
    pub source: String,
    pub connectors: Vec<(String, Option<String>)>,
}

pub fn load(path: &Path, options: &Options) -> Result<Loaded> {
    let package = package::Package::open(path, options.variant.as_deref())?;
    let ssd_name = package.shown(&package.ssd);
    let text = std::fs::read_to_string(&package.ssd).map_err(|e| Error::new(format!("{ssd_name}: {e}")))?;
    let ssd = files::read_ssd(&text).map_err(in_file(&ssd_name))?;
    let mut builder = Builder {
        package: &package,
        ssd: &ssd,
        ssd_name: &ssd_name,
        system: System::new(0.0, 1.0, StepSize::Fixed(1.0))?,
        components: HashMap::new(),
        declared: Vec::new(),
        edges: Vec::new(),
    };
    builder.open_components(&ssd.system, "", options.validation)?;
    builder.collect_edges(&ssd.system, "")?;
    let values = parameters::Assignments::collect(&builder, &ssd.system)?;
    // Values that reach a variable through a connection from a system's connector are
    // set after (and so win over) the ones bound to it directly.
    values.apply_to_components(&mut builder)?;
    builder.connect(&values)?;

    let outputs = builder.root_outputs(&ssd.system);
    let components = builder.declared;
    let mut system = builder.system;
    let start = options.start.or(ssd.start).unwrap_or(0.0);
    let stop = options.stop.or(ssd.stop).unwrap_or(start + 1.0);
    // The smallest step a component suggests, when the package's annotations give none.
    let suggested = system
        .units
        .iter()
        .filter_map(|u| u.description().default_experiment.as_ref()?.step_size)
        .filter(|h| *h > 0.0)
        .reduce(f64::min);
    let step = match options.step.or(ssd.step) {
        Some(h) => h,
        None => communication_step(stop - start, suggested),
    };
    if !(start.is_finite() && stop.is_finite() && stop > start && step.is_finite() && step > 0.0) {
        return Err(Error::new(format!(
            "{ssd_name}: need start < stop and step > 0, got start {start}, stop {stop}, step {step}"
        )));
    }
    system.grid = Grid::new(start, stop, StepSize::Fixed(step));
    Ok(Loaded { system, outputs, components })
}

/// What cosim read from an SSP, as JSON: the grid, the components (source, FMI
/// version, the interface run, the connectors with causality, type and unit), the
/// connections as the engine runs them (traced through system connectors, with the
/// composed transformation), the system connectors a component's output reaches (and
/// from which, so recordable), the values set, and what is recorded by default.
pub fn structure(loaded: &Loaded) -> serde_json::Value {
    use serde_json::json;
    let system = &loaded.system;
    let components: Vec<_> = system
        .units
        .iter()
        .zip(&loaded.components)
        .map(|(unit, component)| {
            let md = unit.description();
            let connectors: Vec<_> = component
                .connectors
                .iter()
                .map(|(name, declared)| {
                    let v = md.variable(name).expect("connectors were checked to name variables");
                    json!({
                        "name": name,
                        "causality": v.causality.xml(),
                        "type": v.ty.name(),
                        "unit": declared.as_ref().or(v.unit.as_ref()),
                    })
                })
                .collect();
            json!({
                "name": unit.name(),
                "source": component.source,
                "fmi_version": md.fmi_version,
                "interface": unit.source().map(|(_, interface)| interface.name()),
                "connectors": connectors,
            })
        })
        .collect();
    let transform = |t: &Transform| match t {
        Transform::Identity => serde_json::Value::Null,
        Transform::Linear(l) => json!({"factor": l.factor, "offset": l.offset}),
        Transform::Map(entries) => json!({"map": entries}),
    };
    let connections: Vec<_> = system
        .connections
        .iter()
        .map(|c| json!({"from": c.from.name, "to": c.to.name, "transform": transform(&c.transform)}))
        .collect();
    let system_connectors: Vec<_> = system
        .aliases
        .iter()
        .map(|(name, v, d)| json!({"name": name, "from": v.name, "transform": transform(&d.transform)}))
        .collect();
    let values: Vec<_> = system
        .settings
        .iter()
        .map(|(v, value)| {
            let value = match value {
                Value::Real(x) => json!(x),
                Value::Integer(i) => json!(i),
                Value::Boolean(b) => json!(b),
                Value::String(text) | Value::Other(text) => json!(text),
            };
            json!({"name": v.name, "type": v.ty.name(), "value": value})
        })
        .collect();
    let (start, stop) = (system.grid.start, system.grid.stop);
    let step = match system.grid.step() {
        StepSize::Fixed(h) => Some(*h),
        StepSize::Variable(_) => None,
    };
    json!({
        "start": start,
        "stop": stop,
        "step": step,
        "components": components,
        "connections": connections,
        "system_connectors": system_connectors,
        "values": values,
        "outputs": loaded.outputs,
    })
}

/// `cosim simulate` of an SSP: every output connector of the root system's components
/// recorded (or `record`), `settings` as "component.variable" = text in the variable's
/// type, one trial; `jacobi` steps the components in parallel (no algebraic loop).
pub fn simulate(
    path: &Path,
    options: &Options,
    settings: &[(String, String)],
    record: Option<&[String]>,
    (tolerance, jacobi): (Tolerance, bool),
) -> Result<Trial> {
    let mut loaded = load(path, options)?;
    let system = &mut loaded.system;
    system.tolerance = tolerance;
    system.jacobi = jacobi;
    for (name, text) in settings {
        let ty = system.resolve(name)?.ty;
        system.set(name, parse_setting(name, text, ty)?)?;
    }
    for name in record.unwrap_or(&loaded.outputs) {
        system.record(name)?;
    }
    let trial = system.run_trial()?;
    Ok(Trial::clone(&trial))
}

/// A connector: of a component (a variable of its FMU) or of a system.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
struct Port {
    /// The component's or system's path ("" for the root system).
    owner: String,
    connector: String,
}

impl Port {
    fn qualified(&self) -> String {
        format!("{}.{}", self.owner, self.connector)
    }
}

/// One SSD connection with its data flow worked out.
struct Edge {
    from: Port,
    to: Port,
    transformation: Option<Transformation>,
    suppress_unit_conversion: bool,
    /// The units the SSD gives the two connectors (a component's from its FMU when
    /// the SSD gives none), by name.
    from_unit: Option<String>,
    to_unit: Option<String>,
    /// The enumeration the connectors' types name, for EnumerationMappingTransformation.
    from_enumeration: Option<String>,
    to_enumeration: Option<String>,
    line: usize,
}

pub(crate) struct Builder<'a> {
    package: &'a package::Package,
    ssd: &'a Ssd,
    ssd_name: &'a str,
    system: System,
    /// The unit of each component, by path.
    components: HashMap<String, usize>,
    /// Each unit's component as declared, by unit index.
    declared: Vec<Component>,
    edges: Vec<Edge>,
}

fn join(path: &str, name: &str) -> String {
    if path.is_empty() {
        name.to_string()
    } else {
        format!("{path}.{name}")
    }
}

impl Builder<'_> {
    fn error(&self, line: usize, message: impl std::fmt::Display) -> Error {
        Error::new(format!("{}:{line}: {message}", self.ssd_name))
    }

    fn open_components(&mut self, node: &Node, path: &str, validation: Validation) -> Result<()> {
        let NodeKind::System { elements, .. } = &node.kind else { unreachable!("a system") };
        for element in elements {
            let here = join(path, &element.name);
            match &element.kind {
                NodeKind::System { .. } => self.open_components(element, &here, validation)?,
                NodeKind::Component { source, implementation } => {
                    let fmu = self
                        .package
                        .resolve(&self.package.ssd_dir(), source)
                        .map_err(|why| self.error(element.line, format!("component '{here}': {why}")))?;
                    let unit = self.open_fmu(&here, &fmu, *implementation, validation, element.line)?;
                    let index =
                        self.system.add_unit_at_path(Box::new(unit)).map_err(|e| self.error(element.line, e))?;
                    self.check_connectors(element, &here, index)?;
                    self.components.insert(here, index);
                    let connectors = element.connectors.iter().map(|c| (c.name.clone(), c.unit.clone())).collect();
                    self.declared.push(Component { source: source.clone(), connectors });
                }
            }
        }
        Ok(())
    }

    /// The FMU by `implementation`: Co-Simulation when it has it and any will do,
    /// else Model Exchange integrated by BDF.
    fn open_fmu(
        &self,
        name: &str,
        fmu: &Path,
        implementation: Implementation,
        validation: Validation,
        line: usize,
    ) -> Result<FmuUnit> {
        let me = Integration::ModelExchange(Solver::Bdf);
        let cs = Integration::CoSimulation(CoSimulationModes::default());
        let choose = |md: &ModelDescription| match implementation {
            Implementation::CoSimulation => cs,
            Implementation::ModelExchange => me,
            Implementation::Any if md.co_simulation.is_some() => cs,
            Implementation::Any => me,
        };
        FmuUnit::open_choosing(name, fmu, validation, choose)
            .map_err(|e| self.error(line, format!("component '{name}': {}", e.message)))
    }

    fn description(&self, unit: usize) -> &ModelDescription {
        self.system.units[unit].description()
    }

    /// A component's connectors must name its FMU's variables, with a kind that
    /// matches the causality and a unit (if given) that is the variable's.
    fn check_connectors(&self, element: &Node, path: &str, unit: usize) -> Result<()> {
        let md = self.description(unit);
        for c in &element.connectors {
            let v = md.variable(&c.name).ok_or_else(|| {
                self.error(c.line, format!("component '{path}' ({}) has no variable '{}'", md.model_name, c.name))
            })?;
            let kind = kind_of(v.causality);
            if c.kind != kind && c.kind != Kind::Unspecified {
                return Err(self.error(
                    c.line,
                    format!(
                        "connector '{path}.{}' is of kind {}, its variable's causality is {}",
                        c.name,
                        c.kind.xml(),
                        v.causality.xml()
                    ),
                ));
            }
            if let (Some(declared), Some(own)) = (&c.unit, &v.unit) {
                if declared != own {
                    return Err(self.error(
                        c.line,
                        format!("connector '{path}.{}' declares unit '{declared}', its variable's is '{own}'", c.name),
                    ));
                }
            }
        }
        Ok(())
    }

    /// Every connection of every system, with its direction from the connectors' kinds
    /// (SSP 2.0 §5.3.2's table: an element's output feeds, a system's own input feeds
    /// inside it).
    fn collect_edges(&mut self, node: &Node, path: &str) -> Result<()> {
        let NodeKind::System { elements, connections } = &node.kind else { return Ok(()) };
        for c in connections {
            let end =
                |(element, connector): &(Option<String>, String)| -> Result<(Port, Kind, Option<&Connector>, bool)> {
                    let (owner_node, owner, own) = match element {
                        None => (node, path.to_string(), true),
                        Some(name) => {
                            let e = elements.iter().find(|e| &e.name == name).ok_or_else(|| {
                                self.error(c.line, format!("system '{}' has no element '{name}'", node.name))
                            })?;
                            (e, join(path, name), false)
                        }
                    };
                    let declared = owner_node.connectors.iter().find(|k| &k.name == connector);
                    let kind = match (declared, &owner_node.kind) {
                        (Some(k), _) => k.kind,
                        // A component's variable without a connector: its causality says.
                        (None, NodeKind::Component { .. }) => {
                            let unit = self.components[&owner];
                            let v = self.description(unit).variable(connector).ok_or_else(|| {
                                self.error(c.line, format!("component '{owner}' has no variable '{connector}'"))
                            })?;
                            kind_of(v.causality)
                        }
                        (None, NodeKind::System { .. }) => {
                            return Err(self
                                .error(c.line, format!("system '{}' has no connector '{connector}'", owner_node.name)))
                        }
                    };
                    Ok((Port { owner, connector: connector.clone() }, kind, declared, own))
                };
            let (a, b) = (end(&c.start)?, end(&c.end)?);
            let feeds = |kind: Kind, own: bool| match (own, kind) {
                (false, Kind::Output | Kind::CalculatedParameter | Kind::Constant | Kind::Local | Kind::Inout) => {
                    Some(true)
                }
                (false, Kind::Input | Kind::Parameter | Kind::StructuralParameter) => Some(false),
                (true, Kind::Input | Kind::Parameter | Kind::StructuralParameter) => Some(true),
                (true, Kind::Output | Kind::CalculatedParameter | Kind::Constant | Kind::Local) => Some(false),
                _ => None,
            };
            let (from, to) = match (feeds(a.1, a.3), feeds(b.1, b.3)) {
                (Some(true), Some(false) | None) | (None, Some(false)) => (a, b),
                (Some(false), Some(true) | None) | (None, Some(true)) => (b, a),
                _ => {
                    return Err(self.error(
                        c.line,
                        format!(
                            "connection {} → {}: kinds {} and {} give no direction of data flow",
                            a.0.qualified(),
                            b.0.qualified(),
                            a.1.xml(),
                            b.1.xml()
                        ),
                    ))
                }
            };
            let unit_of = |(port, _, declared, _): &(Port, Kind, Option<&Connector>, bool)| {
                declared.and_then(|k| k.unit.clone()).or_else(|| {
                    let unit = *self.components.get(&port.owner)?;
                    self.description(unit).variable(&port.connector)?.unit.clone()
                })
            };
            // The connector's enumeration, else its variable's declared type.
            let enumeration = |(port, _, declared, _): &(Port, Kind, Option<&Connector>, bool)| {
                declared.and_then(|k| k.enumeration.clone()).or_else(|| {
                    let v = self.description(*self.components.get(&port.owner)?).variable(&port.connector)?;
                    (v.ty == Type::Enumeration).then(|| v.declared_type.clone()).flatten()
                })
            };
            let edge = Edge {
                from_unit: unit_of(&from),
                to_unit: unit_of(&to),
                from_enumeration: enumeration(&from),
                to_enumeration: enumeration(&to),
                from: from.0,
                to: to.0,
                transformation: c.transformation.clone(),
                suppress_unit_conversion: c.suppress_unit_conversion,
                line: c.line,
            };
            if let Some(other) = self.edges.iter().find(|e| e.to == edge.to) {
                return Err(self.error(
                    c.line,
                    format!("'{}' has a second source (the first at line {})", edge.to.qualified(), other.line),
                ));
            }
            self.edges.push(edge);
        }
        for e in elements {
            self.collect_edges(e, &join(path, &e.name))?;
        }
        Ok(())
    }

    /// A unit by name for a component (or a system: None): the SSD's definition, else
    /// the FMU's; both defining it differently is an error.
    fn unit_definition(&self, name: &str, component: Option<&str>, line: usize) -> Result<UnitDefinition> {
        let ssd = self.ssd.units.iter().find(|u| u.name == name);
        let fmu = component
            .and_then(|c| self.components.get(c))
            .and_then(|&unit| self.description(unit).units.iter().find(|u| u.name == name));
        match (ssd, fmu) {
            (Some(a), Some(b)) if a.base != b.base => Err(self.error(
                line,
                format!(
                    "unit '{name}' is defined differently by the SSD's Units ({}) and by component '{}' ({})",
                    describe(a),
                    component.unwrap_or(""),
                    describe(b)
                ),
            )),
            (Some(d), _) | (None, Some(d)) => Ok(d.clone()),
            (None, None) => Ok(UnitDefinition { name: name.to_string(), base: None }),
        }
    }

    /// One hop of a traced connection: the unit conversion (unless suppressed), then the
    /// SSD's transformation. `unit` is the value's unit so far, and becomes the
    /// target's (a system connector without a unit passes the value's on).
    fn hop(&self, edge: &Edge, unit: &mut Option<UnitDefinition>, target_ty: Type) -> Result<Transform> {
        let owner = |p: &Port| self.components.contains_key(&p.owner).then_some(p.owner.clone());
        let target_unit = edge
            .to_unit
            .as_ref()
            .map(|u| self.unit_definition(u, owner(&edge.to).as_deref(), edge.line))
            .transpose()?;
        let conversion = if edge.suppress_unit_conversion {
            Transform::Identity
        } else {
            unit_conversion(unit.as_ref(), target_unit.as_ref(), target_ty).map_err(|why| {
                self.error(edge.line, format!("connection {} → {}: {why}", edge.from.qualified(), edge.to.qualified()))
            })?
        };
        if target_unit.is_some() {
            *unit = target_unit;
        }
        let transformation = match &edge.transformation {
            None => Transform::Identity,
            Some(t) => self.transform(t, edge, target_ty)?,
        };
        transformation.after(&conversion).map_err(|e| self.error(edge.line, e))
    }

    fn transform(&self, t: &Transformation, edge: &Edge, target_ty: Type) -> Result<Transform> {
        let refuse = |why: &str| self.error(edge.line, format!("connection to '{}': {why}", edge.to.qualified()));
        Ok(match t {
            Transformation::Linear { .. } if !target_ty.is_float() => {
                return Err(refuse("a LinearTransformation is only for Real, Float64 and Float32 connectors"))
            }
            Transformation::Boolean(_) if target_ty != Type::Boolean => {
                return Err(refuse("a BooleanMappingTransformation is only for Boolean connectors"))
            }
            Transformation::Integer(_)
                if target_ty.is_float()
                    || matches!(target_ty, Type::Boolean | Type::String | Type::Binary | Type::Clock) =>
            {
                return Err(refuse("an IntegerMappingTransformation is only for integer and Enumeration connectors"))
            }
            Transformation::Enumeration(map) => {
                // The SSD's Enumerations, else the component FMU's type of that name.
                let items = |name: &Option<String>, port: &Port| -> Result<&Vec<(String, i64)>> {
                    let name = name.as_ref().ok_or_else(|| {
                        refuse("an EnumerationMappingTransformation needs both connectors of an enumeration type")
                    })?;
                    let fmu =
                        || self.components.get(&port.owner).and_then(|&u| self.description(u).type_items.get(name));
                    self.ssd.enumerations.iter().find(|e| &e.name == name).map(|e| &e.items).or_else(fmu).ok_or_else(
                        || {
                            refuse(&format!(
                                "enumeration '{name}' is defined neither in the SSD's Enumerations nor by the FMU"
                            ))
                        },
                    )
                };
                let (from, to) = (items(&edge.from_enumeration, &edge.from)?, items(&edge.to_enumeration, &edge.to)?);
                let value = |items: &Vec<(String, i64)>, name: &str| {
                    items
                        .iter()
                        .find(|(n, _)| n == name)
                        .map(|&(_, v)| v as f64)
                        .ok_or_else(|| refuse(&format!("'{name}' is no item of its enumeration")))
                };
                Transform::Map(map.iter().map(|(s, t)| Ok((value(from, s)?, value(to, t)?))).collect::<Result<_>>()?)
            }
            numeric => on_numbers(numeric).expect("only an enumeration mapping names its values"),
        })
    }

    /// Every component input or parameter a connection feeds, traced back through the
    /// systems' connectors to a component's output (a connection) or to a system
    /// connector with a bound value (a setting); one with neither keeps its start. Every
    /// system connector a component's output reaches becomes a recordable alias.
    fn connect(&mut self, values: &parameters::Assignments) -> Result<()> {
        for k in 0..self.edges.len() {
            let path = self.trace(k)?;
            let first = &self.edges[path[0]];
            let (source, target, line) = (first.from.clone(), self.edges[k].to.clone(), self.edges[k].line);
            let source_unit = |owner: Option<&str>| {
                first.from_unit.as_ref().map(|u| self.unit_definition(u, owner, first.line)).transpose()
            };
            let from_component = self.components.contains_key(&source.owner);
            if !self.components.contains_key(&target.owner) {
                // A system's connector: recordable by its name, as its source's values
                // carried to it (one with a bound value instead is a parameter, not a signal).
                if from_component {
                    let v = self.system.resolve(&source.qualified()).map_err(|e| self.error(line, e))?;
                    let mut unit = source_unit(Some(&source.owner))?;
                    let transform = self.along(&path, &mut unit, v.ty, line)?;
                    let derived = Derived { transform, unit: unit.map(|u| u.name) };
                    self.system.aliases.push((join(&target.owner, &target.connector), v, derived));
                }
                continue;
            }
            let target_ty = self.system.resolve(&target.qualified()).map_err(|e| self.error(line, e))?.ty;
            if from_component {
                let mut unit = source_unit(Some(&source.owner))?;
                let transform = self.along(&path, &mut unit, target_ty, line)?;
                self.system
                    .connect_through(&source.qualified(), &target.qualified(), Some(transform))
                    .map_err(|e| self.error(line, e))?;
            } else if let Some(assigned) = values.system_value(&source) {
                // The bound value in the system connector's unit (if it declares one),
                // then along the connections as any value from there.
                let fail = |why: String| self.error(line, format!("{}: {why}", assigned.origin));
                let (value, mut unit) = assigned.at(source_unit(None)?.as_ref(), target_ty).map_err(fail)?;
                let transform = self.along(&path, &mut unit, target_ty, line)?;
                let value = parameters::transformed(&value, &transform, target_ty).map_err(fail)?;
                self.system.set(&target.qualified(), value).map_err(|e| self.error(line, e))?;
            }
        }
        Ok(())
    }

    /// The edges that lead to edge `k`, traced back through the systems' connectors to a
    /// component's output or to a connector nothing feeds; the first first.
    fn trace(&self, k: usize) -> Result<Vec<usize>> {
        let mut path = vec![k];
        loop {
            let from = &self.edges[*path.last().expect("one edge")].from;
            if self.components.contains_key(&from.owner) {
                break;
            }
            match self.edges.iter().position(|e| &e.to == from) {
                Some(up) if path.contains(&up) => {
                    return Err(self.error(self.edges[up].line, "connections through system connectors form a loop"))
                }
                Some(up) => path.push(up),
                None => break,
            }
        }
        path.reverse();
        Ok(path)
    }

    /// The hops of a traced connection composed, the first first.
    fn along(&self, path: &[usize], unit: &mut Option<UnitDefinition>, ty: Type, line: usize) -> Result<Transform> {
        let mut transform = Transform::Identity;
        for &e in path {
            transform = self.hop(&self.edges[e], unit, ty)?.after(&transform).map_err(|e| self.error(line, e))?;
        }
        Ok(transform)
    }

    /// The root system's components' output connectors (all outputs of one that
    /// declares no connectors).
    fn root_outputs(&self, root: &Node) -> Vec<String> {
        let NodeKind::System { elements, .. } = &root.kind else { return Vec::new() };
        let mut outputs = Vec::new();
        for e in elements.iter().filter(|e| matches!(e.kind, NodeKind::Component { .. })) {
            let md = self.description(self.components[&e.name]);
            let names: Vec<String> = if e.connectors.is_empty() {
                md.variables.iter().filter(|v| v.causality == Causality::Output).map(|v| v.name.clone()).collect()
            } else {
                e.connectors.iter().filter(|c| c.kind == Kind::Output).map(|c| c.name.clone()).collect()
            };
            outputs.extend(names.into_iter().map(|n| join(&e.name, &n)));
        }
        outputs
    }
}

/// A transformation of numbers as the engine carries them (Booleans 0 and 1); None for
/// an EnumerationMappingTransformation, whose entries are item names.
fn on_numbers(t: &Transformation) -> Option<Transform> {
    Some(match t {
        Transformation::Linear { factor, offset } => Transform::Linear(Linear { factor: *factor, offset: *offset }),
        Transformation::Boolean(map) => {
            Transform::Map(map.iter().map(|&(s, t)| (f64::from(u8::from(s)), f64::from(u8::from(t)))).collect())
        }
        Transformation::Integer(map) => Transform::Map(map.iter().map(|&(s, t)| (s as f64, t as f64)).collect()),
        Transformation::Enumeration(_) => return None,
    })
}

fn kind_of(c: Causality) -> Kind {
    match c {
        Causality::Input => Kind::Input,
        Causality::Output => Kind::Output,
        Causality::Parameter => Kind::Parameter,
        Causality::CalculatedParameter => Kind::CalculatedParameter,
        Causality::StructuralParameter => Kind::StructuralParameter,
        Causality::Local | Causality::Independent => Kind::Local,
    }
}

fn describe(u: &UnitDefinition) -> String {
    match &u.base {
        None => "no BaseUnit".into(),
        Some(b) => format!("{} × {} + {}", b.dimension(), b.factor, b.offset),
    }
}
