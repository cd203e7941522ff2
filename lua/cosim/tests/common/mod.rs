//! What the master's integration tests share: a scratch folder, the small C FMU with
//! deliberate faults (tests/faulty/faulty.c) and the FMI 3.0 probe (tests/fmi3/probe3.c),
//! compiled and packed.
#![allow(dead_code)] // each test binary uses its own part

use std::path::{Path, PathBuf};
use std::process::Command;

pub const FAULTY_XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Faulty" guid="{faulty-0000-0000-0000-000000000001}">
  <CoSimulation modelIdentifier="Faulty" canHandleVariableCommunicationStepSize="true"/>
  <LogCategories><Category name="logAll"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="y" valueReference="0" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies=""/></Outputs>
    <InitialUnknowns><Unknown index="1" dependencies=""/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("check-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Compiles the faulty C FMU with the system's C compiler and packs it.
pub fn faulty_fmu(dir: &Path) -> PathBuf {
    faulty_fmu_described(dir, "Faulty", FAULTY_XML)
}

/// The faulty C FMU packed with another modelDescription (same variables), as `name`.fmu.
pub fn faulty_fmu_described(dir: &Path, name: &str, xml: &str) -> PathBuf {
    faulty_fmu_built(dir, name, xml, &[])
}

/// The faulty C FMU compiled with extra C flags (`-DWITHOUT_STATE_FUNCTIONS`).
pub fn faulty_fmu_built(dir: &Path, name: &str, xml: &str, flags: &[&str]) -> PathBuf {
    faulty_fmu_packed(dir, name, xml, flags, "Faulty")
}

/// The faulty C FMU under another modelIdentifier (the binary's name in the archive;
/// `xml` declares it).
pub fn faulty_fmu_identified(dir: &Path, name: &str, model_identifier: &str) -> PathBuf {
    let xml = FAULTY_XML.replace("modelIdentifier=\"Faulty\"", &format!("modelIdentifier=\"{model_identifier}\""));
    faulty_fmu_packed(dir, name, &xml, &[], model_identifier)
}

fn faulty_fmu_packed(dir: &Path, name: &str, xml: &str, flags: &[&str], model_identifier: &str) -> PathBuf {
    c_fmu(dir, "tests/faulty/faulty.c", name, xml, flags, model_identifier, fmu_pack::FMI2_LINUX)
}

/// The types of the FMI 3.0 probe's arrays, in the order of their value references
/// (u_<T> is 100 + the position, y_<T> 200 + it).
pub const PROBE3_TYPES: [&str; 11] =
    ["Float32", "Float64", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64", "Boolean"];

/// The FMI 3.0 probe's modelDescription (tests/fmi3/probe3.c says what each variable does).
pub fn probe3_xml() -> String {
    let mut arrays = String::new();
    let mut structure = String::new();
    for (k, ty) in PROBE3_TYPES.iter().enumerate() {
        let start = if *ty == "Boolean" { "true false true" } else { "1 2 3" };
        arrays += &format!(
            "    <{ty} name=\"u_{ty}\" valueReference=\"{}\" causality=\"input\" variability=\"discrete\" start=\"{start}\"><Dimension valueReference=\"8\"/></{ty}>\n\
             \x20   <{ty} name=\"y_{ty}\" valueReference=\"{}\" causality=\"output\" variability=\"discrete\"><Dimension valueReference=\"8\"/></{ty}>\n",
            100 + k,
            200 + k
        );
        structure += &format!("    <Output valueReference=\"{}\" dependencies=\"\"/>\n", 200 + k);
    }
    let initial: String = structure.replace("<Output", "<InitialUnknown");
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Probe3" instantiationToken="{{probe3-0000-0000-0000-000000000003}}">
  <CoSimulation modelIdentifier="Probe3" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.1"
    hasEventMode="true" mightReturnEarlyFromDoStep="true"/>
  <TypeDefinitions>
    <EnumerationType name="Modes"><Item name="a" value="0"/><Item name="b" value="1"/><Item name="c" value="2"/></EnumerationType>
  </TypeDefinitions>
  <LogCategories><Category name="logStatusError"/></LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.5"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="y" valueReference="1" causality="output" variability="continuous"/>
    <Float64 name="u" valueReference="2" causality="input" variability="continuous" start="0"/>
    <Enumeration name="mode" valueReference="3" declaredType="Modes" causality="output" variability="discrete"/>
    <Binary name="blob" valueReference="4" causality="output" variability="discrete"/>
    <Float32 name="samples" valueReference="5" causality="output" variability="discrete"><Dimension start="3"/></Float32>
    <Float64 name="stop_at" valueReference="6" causality="parameter" variability="fixed" start="1e300"/>
    <Float64 name="y0" valueReference="7" causality="parameter" variability="fixed" start="0"/>
    <UInt64 name="n" valueReference="8" causality="structuralParameter" variability="fixed" start="3"/>
    <Float64 name="m" valueReference="9" causality="output" variability="continuous"><Dimension start="2"/><Dimension valueReference="8"/></Float64>
    <Binary name="blob_in" valueReference="10" causality="input" variability="discrete"><Start value="0102"/></Binary>
    <UInt64 name="big" valueReference="11" causality="local" variability="discrete"/>
    <Float64 name="event_at" valueReference="12" causality="parameter" variability="fixed" start="1e300"/>
    <Int32 name="events" valueReference="13" causality="output" variability="discrete"/>
{arrays}  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
{structure}    <InitialUnknown valueReference="1" dependencies="7"/>
    <InitialUnknown valueReference="3" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="13" dependencies=""/>
{initial}  </ModelStructure>
</fmiModelDescription>
"#
    )
}

/// The FMI 3.0 probe compiled and packed as `name`.fmu.
pub fn probe3_fmu(dir: &Path, name: &str) -> PathBuf {
    probe3_fmu_described(dir, name, &probe3_xml())
}

/// The FMI 3.0 probe packed with another modelDescription.
pub fn probe3_fmu_described(dir: &Path, name: &str, xml: &str) -> PathBuf {
    probe3_fmu_built(dir, name, xml, &[])
}

/// The FMI 3.0 probe compiled with extra C flags (`-DALL_EXPORTS`).
pub fn probe3_fmu_built(dir: &Path, name: &str, xml: &str, flags: &[&str]) -> PathBuf {
    c_fmu(dir, "tests/fmi3/probe3.c", name, xml, flags, "Probe3", fmu_pack::FMI3_LINUX)
}

/// Compiles one of the tests' C FMUs with the system's C compiler and packs it.
fn c_fmu(
    dir: &Path,
    source: &str,
    name: &str,
    xml: &str,
    flags: &[&str],
    model_identifier: &str,
    platform: &str,
) -> PathBuf {
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join(source);
    let library = dir.join(format!("{name}.so"));
    let status = Command::new("cc")
        .args(["-shared", "-fPIC", "-O1"])
        .args(flags)
        .arg("-o")
        .arg(&library)
        .arg(&source)
        .status()
        .unwrap();
    assert!(status.success(), "cc failed");
    let path = dir.join(format!("{name}.fmu"));
    let binary = std::fs::read(&library).unwrap();
    let contents = fmu_pack::Contents {
        platform,
        model_identifier,
        model_description: xml,
        binary: &binary,
        documentation: "<p>faulty</p>",
    };
    fmu_pack::write_fmu(&path, &contents).unwrap();
    path
}
