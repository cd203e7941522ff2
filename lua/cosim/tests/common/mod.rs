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

/// The FMI 3.0 probe's modelDescription (tests/fmi3/probe3.c says what each variable does).
pub const PROBE3_XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Probe3" instantiationToken="{probe3-0000-0000-0000-000000000003}">
  <CoSimulation modelIdentifier="Probe3" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.1"/>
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
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies="7"/>
    <InitialUnknown valueReference="3" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="5" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
"#;

/// The FMI 3.0 probe compiled and packed as `name`.fmu.
pub fn probe3_fmu(dir: &Path, name: &str) -> PathBuf {
    probe3_fmu_described(dir, name, PROBE3_XML)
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
