//! SSP's three file formats read into plain data: the system structure (.ssd), parameter
//! sets (.ssv) and parameter mappings (.ssm), SSP 1.0 and 2.0 (both in the SSP1
//! namespaces). What cosim does not run is refused here, naming the element and its
//! line; what has no effect on a simulation (geometry, icons, graphical elements,
//! meta data, signatures, annotations other than a step size) is passed over.

use fmi_import::units::{BaseUnit, UnitDefinition};
use fmi_import::xml::{at, Element};
use fmi_import::{Error, Result};

/// An .ssd file.
pub struct Ssd {
    pub name: String,
    pub system: Node,
    pub units: Vec<UnitDefinition>,
    pub enumerations: Vec<Enumeration>,
    pub start: Option<f64>,
    pub stop: Option<f64>,
    /// A communication step an annotation gives (OMSimulator's FixedStepMaster
    /// stepSize, OSP's FixedStepAlgorithm baseStepSize), on the root system or the
    /// DefaultExperiment.
    pub step: Option<f64>,
}

/// A system or a component.
pub struct Node {
    pub name: String,
    pub line: usize,
    pub connectors: Vec<Connector>,
    pub bindings: Vec<Binding>,
    pub kind: NodeKind,
}

pub enum NodeKind {
    System { elements: Vec<Node>, connections: Vec<Connection> },
    Component { source: String, implementation: Implementation },
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Implementation {
    Any,
    CoSimulation,
    ModelExchange,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Kind {
    Input,
    Output,
    Parameter,
    CalculatedParameter,
    StructuralParameter,
    Constant,
    Local,
    Inout,
    Unspecified,
}

impl Kind {
    fn parse(text: &str) -> Option<Kind> {
        Some(match text {
            "input" => Kind::Input,
            "output" => Kind::Output,
            "parameter" => Kind::Parameter,
            "calculatedParameter" => Kind::CalculatedParameter,
            "structuralParameter" => Kind::StructuralParameter,
            "constant" => Kind::Constant,
            "local" => Kind::Local,
            "inout" => Kind::Inout,
            "unspecified" => Kind::Unspecified,
            _ => return None,
        })
    }

    pub fn xml(self) -> &'static str {
        match self {
            Kind::Input => "input",
            Kind::Output => "output",
            Kind::Parameter => "parameter",
            Kind::CalculatedParameter => "calculatedParameter",
            Kind::StructuralParameter => "structuralParameter",
            Kind::Constant => "constant",
            Kind::Local => "local",
            Kind::Inout => "inout",
            Kind::Unspecified => "unspecified",
        }
    }
}

pub struct Connector {
    pub name: String,
    pub kind: Kind,
    /// The type element's name (Real, Float64, Integer, Boolean, ...), if given.
    pub ty: Option<String>,
    pub unit: Option<String>,
    /// An Enumeration connector's enumeration (by name, in the SSD's Enumerations).
    pub enumeration: Option<String>,
    pub line: usize,
}

pub struct Connection {
    /// (element, connector); no element: a connector of the system itself.
    pub start: (Option<String>, String),
    pub end: (Option<String>, String),
    pub transformation: Option<Transformation>,
    pub suppress_unit_conversion: bool,
    pub line: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Transformation {
    Linear { factor: f64, offset: f64 },
    Boolean(Vec<(bool, bool)>),
    Integer(Vec<(i64, i64)>),
    Enumeration(Vec<(String, String)>),
}

pub struct Enumeration {
    pub name: String,
    pub items: Vec<(String, i64)>,
}

/// A ParameterBinding: where its values come from, under which prefix, through which
/// mapping.
pub struct Binding {
    pub values: Source<ParameterSet>,
    pub prefix: String,
    pub mapping: Option<Source<Mapping>>,
    pub line: usize,
}

/// A file the SSD refers to, or its content inline.
pub enum Source<T> {
    File(String),
    Inline(T),
}

/// An .ssv parameter set.
pub struct ParameterSet {
    pub parameters: Vec<Parameter>,
    pub units: Vec<UnitDefinition>,
    pub enumerations: Vec<Enumeration>,
}

pub struct Parameter {
    pub name: String,
    pub value: ParameterValue,
    pub unit: Option<String>,
    pub line: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ParameterValue {
    Real(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
    /// An enumeration item by name, with the enumeration's name if given.
    Enumeration {
        item: String,
        enumeration: Option<String>,
    },
    Binary(String),
}

/// An .ssm parameter mapping.
pub struct Mapping {
    pub entries: Vec<MappingEntry>,
}

pub struct MappingEntry {
    pub source: String,
    pub target: String,
    pub transformation: Option<Transformation>,
    pub suppress_unit_conversion: bool,
    pub line: usize,
}

/// Prefixes an error from inside a file with the file's name ("file:line: ...").
pub fn in_file(file: &str) -> impl Fn(Error) -> Error + '_ {
    move |e| Error::new(format!("{file}{}", e.message))
}

fn refuse(e: &Element, what: &str) -> Error {
    at(e.line(), format!("{what} (<{}>): cosim does not run this", e.name()))
}

fn check_version(root: &Element) -> Result<()> {
    match root.attributes.required("version")? {
        "1.0" | "2.0" => Ok(()),
        other => Err(at(root.line(), format!("version=\"{other}\": cosim reads SSP 1.0 and 2.0"))),
    }
}

pub fn read_ssd(text: &str) -> Result<Ssd> {
    let root = fmi_import::xml::tree(text, true)?;
    if root.name() != "SystemStructureDescription" {
        return Err(at(
            root.line(),
            format!("the root element is <{}>, not <SystemStructureDescription>", root.name()),
        ));
    }
    check_version(&root)?;
    let system = root.one("System")?.ok_or_else(|| at(root.line(), "no <System>"))?;
    let experiment = root.one("DefaultExperiment")?;
    let step = step_annotation(system)?.or(experiment.map(step_annotation).transpose()?.flatten());
    Ok(Ssd {
        name: root.attributes.required("name")?.to_string(),
        system: read_system(system)?,
        units: read_units(root.one("Units")?)?,
        enumerations: read_enumerations(root.one("Enumerations")?)?,
        start: experiment.map(|e| e.attributes.real("startTime")).transpose()?.flatten(),
        stop: experiment.map(|e| e.attributes.real("stopTime")).transpose()?.flatten(),
        step,
    })
}

fn step_annotation(e: &Element) -> Result<Option<f64>> {
    let Some(annotations) = e.one("Annotations")? else { return Ok(None) };
    fn find(e: &Element) -> Result<Option<f64>> {
        let key = match e.name() {
            "FixedStepMaster" => Some("stepSize"),
            "FixedStepAlgorithm" => Some("baseStepSize"),
            _ => None,
        };
        if let Some(step) = key.map(|k| e.attributes.real(k)).transpose()?.flatten() {
            return Ok(Some(step));
        }
        for c in &e.children {
            if let Some(step) = find(c)? {
                return Ok(Some(step));
            }
        }
        Ok(None)
    }
    find(annotations)
}

fn read_system(e: &Element) -> Result<Node> {
    if let Some(d) = e.one("SignalDictionaries")? {
        return Err(refuse(d, "signal dictionaries"));
    }
    let mut elements = Vec::new();
    if let Some(list) = e.one("Elements")? {
        for child in &list.children {
            elements.push(match child.name() {
                "System" => read_system(child)?,
                "Component" => read_component(child)?,
                "SignalDictionaryReference" => return Err(refuse(child, "a signal dictionary reference")),
                _ => continue,
            });
        }
    }
    let mut connections = Vec::new();
    if let Some(list) = e.one("Connections")? {
        for c in list.all("Connection") {
            connections.push(read_connection(c)?);
        }
    }
    Ok(Node {
        name: e.attributes.required("name")?.to_string(),
        line: e.line(),
        connectors: read_connectors(e)?,
        bindings: read_bindings(e)?,
        kind: NodeKind::System { elements, connections },
    })
}

fn read_component(e: &Element) -> Result<Node> {
    let a = &e.attributes;
    let ty = a.get("type").unwrap_or("application/x-fmu-sharedlibrary");
    match ty.split(';').next().unwrap_or("").trim() {
        "application/x-fmu-sharedlibrary" => {}
        "text/x-modelica" => return Err(refuse(e, "a Modelica component")),
        "application/x-ssp-definition" | "application/x-ssp-package" => {
            return Err(refuse(e, "a component that is itself an SSD or SSP"))
        }
        other => return Err(refuse(e, &format!("a component of type {other}"))),
    }
    let source = a.get("source").ok_or_else(|| refuse(e, "a component without a source"))?;
    let implementation = match a.get("implementation").unwrap_or("any") {
        "any" => Implementation::Any,
        "CoSimulation" => Implementation::CoSimulation,
        "ModelExchange" => Implementation::ModelExchange,
        "ScheduledExecution" => return Err(refuse(e, "implementation=\"ScheduledExecution\"")),
        other => return Err(at(e.line(), format!("implementation=\"{other}\" is not one of the standard's values"))),
    };
    Ok(Node {
        name: a.required("name")?.to_string(),
        line: e.line(),
        connectors: read_connectors(e)?,
        bindings: read_bindings(e)?,
        kind: NodeKind::Component { source: source.to_string(), implementation },
    })
}

/// The type elements of connectors and parameters (SSP 2.0 adds the sized ones).
const TYPES: &[&str] = &[
    "Real",
    "Float64",
    "Float32",
    "Integer",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Enumeration",
    "Binary",
    "Clock",
];

fn read_connectors(e: &Element) -> Result<Vec<Connector>> {
    let Some(list) = e.one("Connectors")? else { return Ok(Vec::new()) };
    let mut connectors: Vec<Connector> = Vec::new();
    for c in list.all("Connector") {
        let a = &c.attributes;
        let name = a.required("name")?.to_string();
        let kind = Kind::parse(a.required("kind")?).ok_or_else(|| {
            at(c.line(), format!("kind=\"{}\" is not one of the standard's values", a.get("kind").unwrap_or("")))
        })?;
        if let Some(d) = c.one("Dimension")? {
            return Err(refuse(d, &format!("array connector '{name}'")));
        }
        let types: Vec<&Element> = c.children.iter().filter(|t| TYPES.contains(&t.name())).collect();
        if types.len() > 1 && types.iter().all(|t| t.name() != "Clock") {
            return Err(at(types[1].line(), format!("connector '{name}' has two type elements")));
        }
        if let Some(clock) = types.iter().find(|t| t.name() == "Clock") {
            return Err(refuse(clock, &format!("clocked connector '{name}'")));
        }
        if connectors.iter().any(|k| k.name == name) {
            return Err(at(c.line(), format!("a second connector named '{name}'")));
        }
        let ty = types.first();
        connectors.push(Connector {
            name,
            kind,
            ty: ty.map(|t| t.name().to_string()),
            // unit="" is no unit (OMSimulator writes it for unitless connectors).
            unit: ty.and_then(|t| t.attributes.get("unit")).filter(|u| !u.is_empty()).map(str::to_string),
            enumeration: ty
                .filter(|t| t.name() == "Enumeration")
                .and_then(|t| t.attributes.get("name"))
                .map(str::to_string),
            line: c.line(),
        });
    }
    Ok(connectors)
}

fn read_connection(c: &Element) -> Result<Connection> {
    let a = &c.attributes;
    for key in ["startIndices", "endIndices"] {
        if a.get(key).is_some() {
            return Err(refuse(c, &format!("a connection with {key} (array connectors)")));
        }
    }
    let end = |element: &str, connector: &str| -> Result<(Option<String>, String)> {
        // An empty element names the system, as an absent one does (OMSimulator writes "").
        Ok((a.get(element).filter(|e| !e.is_empty()).map(str::to_string), a.required(connector)?.to_string()))
    };
    Ok(Connection {
        start: end("startElement", "startConnector")?,
        end: end("endElement", "endConnector")?,
        transformation: read_transformation(c)?,
        suppress_unit_conversion: a.flag("suppressUnitConversion")?,
        line: c.line(),
    })
}

fn read_transformation(e: &Element) -> Result<Option<Transformation>> {
    let names = [
        "LinearTransformation",
        "BooleanMappingTransformation",
        "IntegerMappingTransformation",
        "EnumerationMappingTransformation",
    ];
    let found: Vec<&Element> = e.children.iter().filter(|c| names.contains(&c.name())).collect();
    let Some(t) = found.first() else { return Ok(None) };
    if found.len() > 1 {
        return Err(at(found[1].line(), "a second transformation (at most one is allowed)"));
    }
    let entries = || t.all("MapEntry");
    let transformation = match t.name() {
        "LinearTransformation" => Transformation::Linear {
            factor: t.attributes.real("factor")?.unwrap_or(1.0),
            offset: t.attributes.real("offset")?.unwrap_or(0.0),
        },
        "BooleanMappingTransformation" => Transformation::Boolean(
            entries()
                .map(|m| {
                    let value =
                        |key| m.attributes.boolean(key)?.ok_or_else(|| at(m.line(), format!("<MapEntry> lacks {key}")));
                    Ok((value("source")?, value("target")?))
                })
                .collect::<Result<_>>()?,
        ),
        "IntegerMappingTransformation" => Transformation::Integer(
            entries()
                .map(|m| {
                    let value = |key| {
                        m.attributes.number::<i64>(key)?.ok_or_else(|| at(m.line(), format!("<MapEntry> lacks {key}")))
                    };
                    Ok((value("source")?, value("target")?))
                })
                .collect::<Result<_>>()?,
        ),
        _ => Transformation::Enumeration(
            entries()
                .map(|m| {
                    Ok((m.attributes.required("source")?.to_string(), m.attributes.required("target")?.to_string()))
                })
                .collect::<Result<_>>()?,
        ),
    };
    // "Mapping entries MUST be unambiguous."
    let sources: Vec<String> = match &transformation {
        Transformation::Linear { .. } => Vec::new(),
        Transformation::Boolean(m) => m.iter().map(|(s, _)| s.to_string()).collect(),
        Transformation::Integer(m) => m.iter().map(|(s, _)| s.to_string()).collect(),
        Transformation::Enumeration(m) => m.iter().map(|(s, _)| s.clone()).collect(),
    };
    if let Some((i, s)) = sources.iter().enumerate().find(|(i, s)| sources[..*i].contains(s)) {
        let line = t.all("MapEntry").nth(i).map_or(t.line(), Element::line);
        return Err(at(line, format!("a second <MapEntry> for source {s} (entries must be unambiguous)")));
    }
    Ok(Some(transformation))
}

fn read_bindings(e: &Element) -> Result<Vec<Binding>> {
    let Some(list) = e.one("ParameterBindings")? else { return Ok(Vec::new()) };
    let mut bindings = Vec::new();
    for b in list.all("ParameterBinding") {
        let a = &b.attributes;
        check_media_type(b, "application/x-ssp-parameter-set")?;
        check_source_base(b)?;
        let inline = b.one("ParameterValues")?;
        let values = match (a.get("source"), inline) {
            (Some(_), Some(v)) => return Err(at(v.line(), "<ParameterValues> inline and a source attribute both")),
            (Some(source), None) => Source::File(source.to_string()),
            (None, Some(v)) => {
                let set =
                    v.one("ParameterSet")?.ok_or_else(|| at(v.line(), "<ParameterValues> without <ParameterSet>"))?;
                Source::Inline(read_parameter_set_element(set)?)
            }
            (None, None) => {
                return Err(at(b.line(), "a <ParameterBinding> with neither a source nor <ParameterValues>"))
            }
        };
        let mapping = match b.one("ParameterMapping")? {
            None => None,
            Some(m) => {
                check_media_type(m, "application/x-ssp-parameter-mapping")?;
                check_source_base(m)?;
                Some(match (m.attributes.get("source"), m.one("ParameterMapping")?) {
                    (Some(_), Some(inner)) => {
                        return Err(at(inner.line(), "a <ParameterMapping> with a source must be empty"))
                    }
                    (Some(source), None) => Source::File(source.to_string()),
                    (None, Some(inner)) => Source::Inline(read_mapping_element(inner)?),
                    (None, None) => return Err(at(m.line(), "a <ParameterMapping> with neither a source nor content")),
                })
            }
        };
        bindings.push(Binding { values, prefix: a.get("prefix").unwrap_or("").to_string(), mapping, line: b.line() });
    }
    Ok(bindings)
}

fn check_media_type(e: &Element, expected: &str) -> Result<()> {
    match e.attributes.get("type") {
        None => Ok(()),
        Some(t) if t == expected => Ok(()),
        Some(t) => Err(refuse(e, &format!("parameters of type {t}"))),
    }
}

fn check_source_base(e: &Element) -> Result<()> {
    match e.attributes.get("sourceBase") {
        None | Some("SSD") => Ok(()),
        Some("component") => Err(refuse(e, "sourceBase=\"component\" (parameters inside an FMU)")),
        Some(other) => Err(at(e.line(), format!("sourceBase=\"{other}\" is not SSD or component"))),
    }
}

fn read_units(e: Option<&Element>) -> Result<Vec<UnitDefinition>> {
    let Some(list) = e else { return Ok(Vec::new()) };
    let mut units: Vec<UnitDefinition> = Vec::new();
    for u in list.all("Unit") {
        let name = u.attributes.required("name")?.to_string();
        if units.iter().any(|d| d.name == name) {
            return Err(at(u.line(), format!("unit '{name}' is defined twice")));
        }
        let base = u.one("BaseUnit")?.map(|b| BaseUnit::read(&b.attributes)).transpose()?;
        units.push(UnitDefinition { name, base });
    }
    Ok(units)
}

fn read_enumerations(e: Option<&Element>) -> Result<Vec<Enumeration>> {
    let Some(list) = e else { return Ok(Vec::new()) };
    list.all("Enumeration")
        .map(|en| {
            let items = en
                .all("Item")
                .map(|i| {
                    let value =
                        i.attributes.number::<i64>("value")?.ok_or_else(|| at(i.line(), "<Item> lacks value"))?;
                    Ok((i.attributes.required("name")?.to_string(), value))
                })
                .collect::<Result<_>>()?;
            Ok(Enumeration { name: en.attributes.required("name")?.to_string(), items })
        })
        .collect()
}

pub fn read_ssv(text: &str) -> Result<ParameterSet> {
    let root = fmi_import::xml::tree(text, true)?;
    if root.name() != "ParameterSet" {
        return Err(at(root.line(), format!("the root element is <{}>, not <ParameterSet>", root.name())));
    }
    read_parameter_set_element(&root)
}

fn read_parameter_set_element(set: &Element) -> Result<ParameterSet> {
    check_version(set)?;
    set.attributes.required("name")?;
    let list = set.one("Parameters")?.ok_or_else(|| at(set.line(), "<ParameterSet> without <Parameters>"))?;
    let mut parameters: Vec<Parameter> = Vec::new();
    for p in list.all("Parameter") {
        let name = p.attributes.required("name")?.to_string();
        if parameters.iter().any(|q| q.name == name) {
            return Err(at(p.line(), format!("a second parameter named '{name}' (names are unique in a set)")));
        }
        if let Some(d) = p.one("Dimension")? {
            return Err(refuse(d, &format!("array parameter '{name}'")));
        }
        let types: Vec<&Element> = p.children.iter().filter(|t| TYPES.contains(&t.name())).collect();
        let [t] = types[..] else {
            return Err(at(
                p.line(),
                format!("parameter '{name}' needs exactly one type element, it has {}", types.len()),
            ));
        };
        let a = &t.attributes;
        let text = a.required("value")?;
        let value = match t.name() {
            "Real" | "Float64" | "Float32" => ParameterValue::Real(a.real("value")?.expect("required")),
            "Boolean" => ParameterValue::Boolean(a.boolean("value")?.expect("required")),
            "String" => ParameterValue::String(text.to_string()),
            "Binary" => ParameterValue::Binary(text.to_string()),
            "Enumeration" => {
                ParameterValue::Enumeration { item: text.to_string(), enumeration: a.get("name").map(str::to_string) }
            }
            "Clock" => return Err(refuse(t, &format!("clock parameter '{name}'"))),
            _ => ParameterValue::Integer(a.number::<i64>("value")?.expect("required")),
        };
        let unit = a.get("unit").filter(|u| !u.is_empty()).map(str::to_string);
        parameters.push(Parameter { name, value, unit, line: p.line() });
    }
    Ok(ParameterSet {
        parameters,
        units: read_units(set.one("Units")?)?,
        enumerations: read_enumerations(set.one("Enumerations")?)?,
    })
}

pub fn read_ssm(text: &str) -> Result<Mapping> {
    let root = fmi_import::xml::tree(text, true)?;
    if root.name() != "ParameterMapping" {
        return Err(at(root.line(), format!("the root element is <{}>, not <ParameterMapping>", root.name())));
    }
    read_mapping_element(&root)
}

fn read_mapping_element(m: &Element) -> Result<Mapping> {
    check_version(m)?;
    let mut entries: Vec<MappingEntry> = Vec::new();
    for e in m.all("MappingEntry") {
        let target = e.attributes.required("target")?.to_string();
        // "Implementations MUST NOT map multiple parameters to the same name."
        if entries.iter().any(|x| x.target == target) {
            return Err(at(e.line(), format!("a second mapping entry to '{target}'")));
        }
        entries.push(MappingEntry {
            source: e.attributes.required("source")?.to_string(),
            target,
            transformation: read_transformation(e)?,
            suppress_unit_conversion: e.attributes.flag("suppressUnitConversion")?,
            line: e.line(),
        });
    }
    Ok(Mapping { entries })
}
