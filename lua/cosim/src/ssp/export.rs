//! A system written as an SSP 1.0 archive (1.0: fmpy's and Ecos's readers refuse
//! 2.0): `SystemStructure.ssd` with one component per unit and every connection, the
//! FMUs under `resources/`, the system's settings as `resources/parameters.ssv` bound
//! at the root system by hierarchical name, the DefaultExperiment, and the fixed
//! communication step in the two annotations tools read (OMSimulator's
//! FixedStepMaster, OSP's FixedStepAlgorithm). SSP has no time functions: inputs a
//! signal drives are left at their start, and said so.

use crate::engine::algorithm::{StepSize, Transform};
use crate::engine::manipulator::Manipulator;
use crate::engine::unit::{Tolerance, VarRef};
use crate::engine::System;
use fmi_import::description::{Causality, Type, Value};
use fmi_import::units::{UnitDefinition, BASE_UNITS};
use fmi_import::{Error, Interface, Result};
use std::collections::BTreeSet;
use std::fmt::Write;
use std::path::Path;

const NAMESPACES: &str = concat!(
    r#"xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" "#,
    r#"xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" "#,
    r#"xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues""#
);

/// Writes `system` as `path` (an .ssp archive) named `name`; returns the warnings
/// (what SSP cannot carry).
pub fn write(system: &System, name: &str, path: &Path) -> Result<Vec<String>> {
    let mut warnings = Vec::new();
    let mut resources: Vec<(String, Vec<u8>)> = Vec::new();
    let mut components = Vec::new();
    for unit in &system.units {
        let (source, interface) =
            unit.source().ok_or_else(|| Error::new(format!("'{}' is not an FMU; SSP components are", unit.name())))?;
        if unit.name().contains('.') {
            return Err(Error::new(format!("'{}': a component name of an exported system has no '.'", unit.name())));
        }
        let bytes = std::fs::read(source).map_err(|e| Error::new(format!("{}: {e}", source.display())))?;
        let file = source.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
        // Two units of one FMU share its resource; two FMUs of one file name do not.
        let resource = match resources.iter().find(|(n, b)| n == &file && *b == bytes) {
            Some((n, _)) => n.clone(),
            None if resources.iter().any(|(n, _)| n == &file) => format!("{}_{file}", unit.name()),
            None => file,
        };
        if !resources.iter().any(|(n, _)| n == &resource) {
            resources.push((resource.clone(), bytes));
        }
        components.push((resource, interface));
    }

    // The variables each component shows as connectors: the connected and the set ones.
    let mut shown: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); system.units.len()];
    let scalar = |v: &VarRef| -> Result<()> {
        match v.element {
            Some(_) => Err(Error::new(format!("'{}': SSP 1.0 connects scalar variables, not array elements", v.name))),
            None => Ok(()),
        }
    };
    for c in &system.connections {
        scalar(&c.from)?;
        scalar(&c.to)?;
        shown[c.from.unit].insert(c.from.index);
        shown[c.to.unit].insert(c.to.index);
    }
    // Set parameters show as connectors too; set inputs do not (a binding reaches any
    // variable by name, and fmpy's reader feeds an unconnected input connector from
    // another connection's source).
    for (v, _) in &system.settings {
        scalar(v)?;
        let causality = system.units[v.unit].description().variables[v.index].causality;
        if causality != Causality::Input {
            shown[v.unit].insert(v.index);
        }
    }
    for v in system.inputs.targets() {
        warnings.push(format!(
            "'{}' is driven by a signal, which SSP cannot carry: the SSP leaves it at its start value",
            v.name
        ));
    }

    let mut units: Vec<UnitDefinition> = Vec::new();
    let mut xml = String::new();
    let _ = writeln!(xml, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        xml,
        r#"<ssd:SystemStructureDescription {NAMESPACES} name="{}" version="1.0" generationTool="cosim">"#,
        escape(name)
    );
    let _ = writeln!(xml, r#"  <ssd:System name="{}">"#, escape(name));
    if !system.settings.is_empty() {
        xml.push_str(concat!(
            "    <ssd:ParameterBindings>\n",
            "      <ssd:ParameterBinding source=\"resources/parameters.ssv\"/>\n",
            "    </ssd:ParameterBindings>\n"
        ));
    }
    xml.push_str("    <ssd:Elements>\n");
    for (k, unit) in system.units.iter().enumerate() {
        let (resource, interface) = &components[k];
        let implementation = match interface {
            Interface::CoSimulation => "CoSimulation",
            Interface::ModelExchange => "ModelExchange",
        };
        let _ = writeln!(
            xml,
            r#"      <ssd:Component name="{}" type="application/x-fmu-sharedlibrary" source="resources/{}" implementation="{implementation}">"#,
            escape(unit.name()),
            escape(resource)
        );
        xml.push_str("        <ssd:Connectors>\n");
        let md = unit.description();
        for &index in &shown[k] {
            let v = &md.variables[index];
            // "For FMI 2.0 and 3.0 … the causality of the variable MUST match the kind"
            // (SSP 2.0 §5.1.2), a constant's too.
            let kind = v.causality.xml();
            let unit_attribute = match (&v.unit, v.ty.is_float()) {
                (Some(u), true) => {
                    let definition = md.unit_of(v).expect("a unit");
                    if !units.iter().any(|d| d.name == definition.name) {
                        units.push(definition);
                    }
                    format!(r#" unit="{}""#, escape(u))
                }
                _ => String::new(),
            };
            let _ = writeln!(
                xml,
                r#"          <ssd:Connector name="{}" kind="{kind}"><ssc:{}{unit_attribute}/></ssd:Connector>"#,
                escape(&v.name),
                ssp_type(v.ty)?
            );
        }
        xml.push_str("        </ssd:Connectors>\n      </ssd:Component>\n");
    }
    xml.push_str("    </ssd:Elements>\n");
    if !system.connections.is_empty() {
        xml.push_str("    <ssd:Connections>\n");
        for c in &system.connections {
            let variable = |v: &VarRef| &system.units[v.unit].description().variables[v.index].name;
            let ends = format!(
                r#"startElement="{}" startConnector="{}" endElement="{}" endConnector="{}""#,
                escape(system.units[c.from.unit].name()),
                escape(variable(&c.from)),
                escape(system.units[c.to.unit].name()),
                escape(variable(&c.to))
            );
            // A transformation already holds any unit conversion, so none is to be added.
            match &c.transform {
                Transform::Identity => {
                    let _ = writeln!(xml, "      <ssd:Connection {ends}/>");
                }
                Transform::Linear(l) => {
                    let _ = writeln!(
                        xml,
                        "      <ssd:Connection {ends} suppressUnitConversion=\"true\">\n        \
                         <ssc:LinearTransformation factor=\"{}\" offset=\"{}\"/>\n      </ssd:Connection>",
                        number(l.factor),
                        number(l.offset)
                    );
                }
                Transform::Map(entries) => {
                    let boolean = c.to.ty == Type::Boolean;
                    let element = if boolean { "BooleanMappingTransformation" } else { "IntegerMappingTransformation" };
                    let value = |x: f64| if boolean { (x != 0.0).to_string() } else { (x as i64).to_string() };
                    let _ = writeln!(xml, "      <ssd:Connection {ends} suppressUnitConversion=\"true\">");
                    let _ = writeln!(xml, "        <ssc:{element}>");
                    for &(s, t) in entries {
                        let _ =
                            writeln!(xml, r#"          <ssc:MapEntry source="{}" target="{}"/>"#, value(s), value(t));
                    }
                    let _ = writeln!(xml, "        </ssc:{element}>\n      </ssd:Connection>");
                }
            }
        }
        xml.push_str("    </ssd:Connections>\n");
    }
    let step = match system.grid.step() {
        StepSize::Fixed(h) => Some(*h),
        StepSize::Variable(_) => {
            warnings.push(
                "the communication step is a function of time, which SSP cannot carry: no step annotation".into(),
            );
            None
        }
    };
    // OMSimulator's schema requires a relativeTolerance: the system's, else the
    // smallest a component suggests, else OMSimulator's default.
    let tolerance = match system.tolerance {
        Tolerance::Given(x) => Some(x),
        Tolerance::FromModel | Tolerance::Off => None,
    }
    .or_else(|| {
        system.units.iter().filter_map(|u| u.description().default_experiment.as_ref()?.tolerance).reduce(f64::min)
    })
    .unwrap_or(1e-4);
    if let Some(h) = step {
        let _ = writeln!(
            xml,
            "    <ssd:Annotations>\n      <ssc:Annotation type=\"org.openmodelica\">\n        \
             <oms:Annotations xmlns:oms=\"https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd\">\n          \
             <oms:SimulationInformation>\n            <oms:FixedStepMaster description=\"oms-ma\" stepSize=\"{}\" relativeTolerance=\"{}\"/>\n          \
             </oms:SimulationInformation>\n        </oms:Annotations>\n      </ssc:Annotation>\n    </ssd:Annotations>",
            number(h),
            number(tolerance)
        );
    }
    xml.push_str("  </ssd:System>\n");
    if !units.is_empty() {
        xml.push_str("  <ssd:Units>\n");
        for u in &units {
            let _ = write!(xml, r#"    <ssc:Unit name="{}">"#, escape(&u.name));
            match &u.base {
                None => xml.push_str("<ssc:BaseUnit/>"),
                Some(b) => {
                    xml.push_str("<ssc:BaseUnit");
                    for (key, e) in BASE_UNITS.iter().zip(b.exponents).filter(|(_, e)| *e != 0) {
                        let _ = write!(xml, r#" {key}="{e}""#);
                    }
                    if b.factor != 1.0 {
                        let _ = write!(xml, r#" factor="{}""#, number(b.factor));
                    }
                    if b.offset != 0.0 {
                        let _ = write!(xml, r#" offset="{}""#, number(b.offset));
                    }
                    xml.push_str("/>");
                }
            }
            xml.push_str("</ssc:Unit>\n");
        }
        xml.push_str("  </ssd:Units>\n");
    }
    let grid = &system.grid;
    let _ =
        write!(xml, r#"  <ssd:DefaultExperiment startTime="{}" stopTime="{}""#, number(grid.start), number(grid.stop));
    match step {
        Some(h) => {
            let _ = writeln!(
                xml,
                ">\n    <ssd:Annotations>\n      <ssc:Annotation type=\"com.opensimulationplatform\">\n        \
                 <osp:Algorithm xmlns:osp=\"http://opensimulationplatform.com/SSP/OSPAnnotations\">\n          \
                 <osp:FixedStepAlgorithm baseStepSize=\"{}\"/>\n        </osp:Algorithm>\n      </ssc:Annotation>\n    \
                 </ssd:Annotations>\n  </ssd:DefaultExperiment>",
                number(h)
            );
        }
        None => xml.push_str("/>\n"),
    }
    xml.push_str("</ssd:SystemStructureDescription>\n");

    let mut entries: Vec<(String, Vec<u8>)> = vec![("SystemStructure.ssd".into(), xml.into_bytes())];
    if !system.settings.is_empty() {
        entries.push(("resources/parameters.ssv".into(), parameter_set(system)?.into_bytes()));
    }
    entries.extend(resources.into_iter().map(|(n, b)| (format!("resources/{n}"), b)));
    let borrowed: Vec<(String, &[u8])> = entries.iter().map(|(n, b)| (n.clone(), b.as_slice())).collect();
    fmu_pack::write_archive(path, &borrowed).map_err(Error::new)?;
    Ok(warnings)
}

/// The settings as an SSV, each named "component.variable" (bound at the root system).
fn parameter_set(system: &System) -> Result<String> {
    let mut xml = String::new();
    let _ = writeln!(xml, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(xml, r#"<ssv:ParameterSet {NAMESPACES} version="1.0" name="parameters">"#);
    xml.push_str("  <ssv:Parameters>\n");
    for (v, value) in &system.settings {
        let (element, text) = match (value, v.ty) {
            (Value::Boolean(b), _) => ("Boolean", b.to_string()),
            (Value::String(s), Type::Binary) => ("Binary", s.clone()),
            (Value::String(s), _) => ("String", s.clone()),
            (Value::Integer(i), ty) if !ty.is_float() => ("Integer", i.to_string()),
            (Value::Real(x), ty) if !ty.is_float() => ("Integer", format!("{}", *x as i64)),
            (Value::Integer(i), _) => ("Real", i.to_string()),
            (Value::Real(x), _) => ("Real", number(*x)),
            (Value::Other(_), _) => return Err(Error::new(format!("'{}': a value SSP cannot carry", v.name))),
        };
        let _ = writeln!(
            xml,
            r#"    <ssv:Parameter name="{}"><ssv:{element} value="{}"/></ssv:Parameter>"#,
            escape(&v.name),
            escape(&text)
        );
    }
    xml.push_str("  </ssv:Parameters>\n</ssv:ParameterSet>\n");
    Ok(xml)
}

/// SSP 1.0's type element for a variable's type (its sized FMI 3.0 types are 2.0's).
fn ssp_type(ty: Type) -> Result<&'static str> {
    Ok(match ty {
        Type::Boolean => "Boolean",
        Type::String => "String",
        Type::Binary => "Binary",
        Type::Clock => return Err(Error::new("a Clock cannot be exported")),
        t if t.is_float() => "Real",
        _ => "Integer",
    })
}

/// A double that reads back as the same double.
fn number(x: f64) -> String {
    let mut buffer = zmij::Buffer::new();
    buffer.format(x).to_string()
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}
