//! The FMI 3.0 modelDescription.xml, generated from the same variable table as the
//! FMI 2.0 one: the same variables with the same names and value references, typed
//! (Real → Float64, Integer → Int32), plus the mandatory independent variable `time`.
//! Dependencies and `derivative` name value references, not positions.

use super::TIME_VALUE_REFERENCE;
use crate::variables::{Causality, Dependencies, Kind, Variable};
use crate::xml::{escape, index_of, integer_attributes, real_attributes, Structure};
use crate::Model;
use std::fmt::Write;

/// The instantiationToken: the FMI 2.0 GUID. Both archives carry the same binary and
/// the same table, so one token says that document and binary belong together, and
/// an FMU state serialized by one version's instance restores in the other's.
pub fn instantiation_token<M: Model>() -> String {
    crate::fmi2::xml::guid::<M>()
}

/// The complete FMI 3.0 modelDescription.xml.
pub fn model_description<M: Model>() -> String {
    let info = &M::INFO;
    let mut x = String::new();
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"{}\" instantiationToken=\"{}\" description=\"{}\" \
         author=\"{}\" version=\"{}\" generationTool=\"fmi-export {}\" variableNamingConvention=\"flat\">",
        escape(info.model_name),
        instantiation_token::<M>(),
        escape(info.description),
        escape(info.author),
        escape(info.version),
        env!("CARGO_PKG_VERSION"),
    );
    // What both interfaces say alike: no directional derivatives, per-element
    // dependencies, or once-per-process limit; FMU states get, set and serialize.
    let capabilities = format!(
        "modelIdentifier=\"{}\" needsExecutionTool=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" \
         canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\" providesDirectionalDerivatives=\"false\" \
         providesAdjointDerivatives=\"false\" providesPerElementDependencies=\"false\"",
        escape(info.model_identifier)
    );
    if info.model_exchange {
        // No event indicators, no discrete states: a step never needs the call.
        let _ = writeln!(
            x,
            "  <ModelExchange {capabilities} needsCompletedIntegratorStep=\"false\" \
             providesEvaluateDiscreteStates=\"false\"/>"
        );
    }
    let _ = writeln!(
        x,
        "  <CoSimulation {capabilities} canHandleVariableCommunicationStepSize=\"{}\" \
         maxOutputDerivativeOrder=\"0\" providesIntermediateUpdate=\"false\" \
         mightReturnEarlyFromDoStep=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\" \
         hasEventMode=\"false\" providesEvaluateDiscreteStates=\"false\"/>",
        info.can_handle_variable_step,
    );
    crate::xml::units_categories_experiment(&mut x, info);
    x.push_str("  <ModelVariables>\n");
    let unit = if info.units.iter().any(|u| u.name == "s") { " unit=\"s\"" } else { "" };
    let _ = writeln!(
        x,
        "    <Float64 name=\"time\" valueReference=\"{TIME_VALUE_REFERENCE}\" description=\"Simulation time\" \
         causality=\"independent\" variability=\"continuous\"{unit}/>"
    );
    for (vr, v) in M::variables().iter().enumerate() {
        x.push_str(&variable::<M>(vr, v));
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    let structure = Structure::<M>::of_table();
    for (element, list, initial) in [
        ("Output", &structure.outputs, false),
        ("ContinuousStateDerivative", &structure.derivatives, false),
        ("InitialUnknown", &structure.initial_unknowns, true),
    ] {
        for (vr, v) in list {
            x.push_str(&unknown::<M>(element, *vr, if initial { v.initial_dependencies } else { v.dependencies }));
        }
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// One unknown of ModelStructure: its dependencies as sorted value references, each
/// of kind "dependent" (the attributes are left out of an empty list).
fn unknown<M: Model>(element: &str, vr: usize, dependencies: Dependencies) -> String {
    let mut references: Vec<usize> = match dependencies {
        Dependencies::None => Vec::new(),
        Dependencies::On(names) => names.iter().map(|n| index_of::<M>(n)).collect(),
    };
    references.sort_unstable();
    let list = references.iter().map(usize::to_string).collect::<Vec<_>>().join(" ");
    let kinds = match references.len() {
        0 => String::new(),
        n => format!(" dependenciesKind=\"{}\"", vec!["dependent"; n].join(" ")),
    };
    format!("    <{element} valueReference=\"{vr}\" dependencies=\"{list}\"{kinds}/>\n")
}

fn variable<M: Model>(vr: usize, v: &Variable<M>) -> String {
    let computed = matches!(v.causality, Causality::Output | Causality::CalculatedParameter | Causality::Local);
    let initial = if computed && !v.has_start() { " initial=\"calculated\"" } else { "" };
    let common = format!(
        "name=\"{}\" valueReference=\"{vr}\" description=\"{}\" causality=\"{}\" variability=\"{}\"{initial}",
        escape(v.name),
        escape(v.description),
        v.causality.xml(),
        v.variability.xml(),
    );
    let mut a = String::new();
    let element = match &v.kind {
        Kind::Real { derivative, .. } => {
            a = real_attributes(&v.kind, derivative.map(index_of::<M>));
            "Float64"
        }
        Kind::Integer { .. } => {
            a = integer_attributes(&v.kind);
            "Int32"
        }
        Kind::Boolean { start, .. } => {
            if let Some(s) = start {
                let _ = write!(a, " start=\"{s}\"");
            }
            "Boolean"
        }
        // A String's start is an element of its own in FMI 3.0.
        Kind::String { start, .. } => {
            return match start {
                Some(s) => {
                    format!("    <String {common}>\n      <Start value=\"{}\"/>\n    </String>\n", escape(s))
                }
                None => format!("    <String {common}/>\n"),
            };
        }
    };
    format!("    <{element} {common}{a}/>\n")
}
