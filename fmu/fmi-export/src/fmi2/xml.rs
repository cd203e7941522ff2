//! modelDescription.xml, generated from the variable table. Deterministic: the same
//! table gives the same bytes, and the GUID is a hash of the rest of the document.
//! Numbers use Rust's formatting, which never depends on a locale.

use crate::variables::{Causality, Dependencies, Kind, Variable};
pub use crate::xml::{escape, index_of, real};
use crate::xml::{integer_attributes, real_attributes, Structure};
use crate::Model;
use std::fmt::Write;

const GUID_PLACEHOLDER: &str = "@GUID@";

/// The GUID: a 128-bit FNV-1a hash of the document with the GUID left out, in the
/// usual 8-4-4-4-12 form.
pub fn guid<M: Model>() -> String {
    format_guid(fnv1a128(document::<M>().as_bytes()))
}

/// The complete modelDescription.xml.
pub fn model_description<M: Model>() -> String {
    document::<M>().replacen(GUID_PLACEHOLDER, &guid::<M>(), 1)
}

fn fnv1a128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes.iter().fold(OFFSET, |h, &b| (h ^ b as u128).wrapping_mul(PRIME))
}

fn format_guid(h: u128) -> String {
    let hex = format!("{h:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}

fn document<M: Model>() -> String {
    let info = &M::INFO;
    let vars = M::variables();
    let mut x = String::new();
    // The front end keeps the generationTool it shipped under (the crate was fmi2-export),
    // so the FMI 2.0 document, and with it the GUID, did not change with the rename.
    x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let _ = writeln!(
        x,
        "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"{}\" guid=\"{GUID_PLACEHOLDER}\" description=\"{}\" \
         author=\"{}\" version=\"{}\" generationTool=\"fmi2-export {}\" variableNamingConvention=\"flat\" \
         numberOfEventIndicators=\"0\">",
        escape(info.model_name),
        escape(info.description),
        escape(info.author),
        escape(info.version),
        env!("CARGO_PKG_VERSION"),
    );
    if info.model_exchange {
        // No event indicators, no discrete states: a step never needs the call.
        let _ = writeln!(
            x,
            "  <ModelExchange modelIdentifier=\"{}\" needsExecutionTool=\"false\" \
             completedIntegratorStepNotNeeded=\"true\" canBeInstantiatedOnlyOncePerProcess=\"false\" \
             canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"true\" \
             canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>",
            escape(info.model_identifier),
        );
    }
    let _ = writeln!(
        x,
        "  <CoSimulation modelIdentifier=\"{}\" needsExecutionTool=\"false\" \
         canHandleVariableCommunicationStepSize=\"{}\" canInterpolateInputs=\"false\" \
         maxOutputDerivativeOrder=\"0\" canRunAsynchronuously=\"false\" \
         canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" \
         canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>",
        escape(info.model_identifier),
        info.can_handle_variable_step,
    );
    crate::xml::units_categories_experiment(&mut x, info);
    x.push_str("  <ModelVariables>\n");
    for (vr, v) in vars.iter().enumerate() {
        let _ = writeln!(x, "    <!-- index {} -->", vr + 1);
        x.push_str(&scalar_variable(vr, v));
    }
    x.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    let structure = Structure::<M>::of_table();
    for (element, list, initial) in [
        ("Outputs", &structure.outputs, false),
        ("Derivatives", &structure.derivatives, false),
        ("InitialUnknowns", &structure.initial_unknowns, true),
    ] {
        if list.is_empty() {
            continue;
        }
        let _ = writeln!(x, "    <{element}>");
        for (i, v) in list {
            x.push_str(&unknown::<M>(*i, if initial { v.initial_dependencies } else { v.dependencies }));
        }
        let _ = writeln!(x, "    </{element}>");
    }
    x.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    x
}

/// One `<Unknown>` of ModelStructure: its dependencies as sorted 1-based indices, each
/// of kind "dependent" (no particular structure claimed; the attribute is left out of
/// an empty list).
fn unknown<M: Model>(i: usize, dependencies: Dependencies) -> String {
    let mut indices: Vec<usize> = match dependencies {
        Dependencies::None => Vec::new(),
        Dependencies::On(names) => names.iter().map(|n| index_of::<M>(n) + 1).collect(),
    };
    indices.sort_unstable();
    let list = indices.iter().map(usize::to_string).collect::<Vec<_>>().join(" ");
    let kinds = match indices.len() {
        0 => String::new(),
        n => format!(" dependenciesKind=\"{}\"", vec!["dependent"; n].join(" ")),
    };
    format!("      <Unknown index=\"{}\" dependencies=\"{list}\"{kinds}/>\n", i + 1)
}

fn scalar_variable<M: Model>(vr: usize, v: &Variable<M>) -> String {
    let computed = matches!(v.causality, Causality::Output | Causality::CalculatedParameter | Causality::Local);
    let initial = if computed && !v.has_start() { " initial=\"calculated\"" } else { "" };
    let mut x = format!(
        "    <ScalarVariable name=\"{}\" valueReference=\"{vr}\" description=\"{}\" causality=\"{}\" variability=\"{}\"{initial}>\n",
        escape(v.name),
        escape(v.description),
        v.causality.xml(),
        v.variability.xml(),
    );
    let body = match &v.kind {
        Kind::Real { derivative, .. } => {
            format!("<Real{}/>", real_attributes(&v.kind, derivative.map(|state| index_of::<M>(state) + 1)))
        }
        Kind::Integer { .. } => format!("<Integer{}/>", integer_attributes(&v.kind)),
        Kind::Boolean { start, .. } => match start {
            Some(s) => format!("<Boolean start=\"{s}\"/>"),
            None => "<Boolean/>".to_string(),
        },
        Kind::String { start, .. } => match start {
            Some(s) => format!("<String start=\"{}\"/>", escape(s)),
            None => "<String/>".to_string(),
        },
    };
    let _ = writeln!(x, "      {body}\n    </ScalarVariable>");
    x
}
