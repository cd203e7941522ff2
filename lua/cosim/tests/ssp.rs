//! SSP read into systems: one package per feature, written here with the faulty C FMU
//! (y' = u − y) under modelDescriptions that give its two variables units, each checked
//! against what the standard's text implies; and the files and archives that must be
//! refused, with the file and line named.

mod common;

use cosim::engine::System;
use cosim::ssp::{load, Options};
use fmi_import::description::Validation;
use std::path::{Path, PathBuf};

const SSD_HEAD: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" name="test" version="2.0">
"#;

/// The faulty FMU with units on y and u (and the UnitDefinitions given).
fn lag_xml(y_unit: &str, u_unit: &str, definitions: &str) -> String {
    common::FAULTY_XML
        .replace(r#"causality="output"><Real/>"#, &format!(r#"causality="output"><Real unit="{y_unit}"/>"#))
        .replace(
            r#"causality="input"><Real start="0"/>"#,
            &format!(r#"causality="input"><Real unit="{u_unit}" start="0"/>"#),
        )
        .replace("  <LogCategories>", &format!("  <UnitDefinitions>{definitions}</UnitDefinitions>\n  <LogCategories>"))
}

const KELVIN: &str = r#"<Unit name="K"><BaseUnit K="1"/></Unit>"#;
const CELSIUS: &str = r#"<Unit name="degC"><BaseUnit K="1" offset="273.15"/></Unit>"#;

/// A package folder: the SSD, other files under resources/, and the lag FMUs named.
fn package(name: &str, ssd: &str, files: &[(&str, &str)], fmus: &[(&str, String)]) -> PathBuf {
    let dir = common::scratch(&format!("ssp-{name}"));
    std::fs::create_dir_all(dir.join("resources")).unwrap();
    std::fs::write(dir.join("SystemStructure.ssd"), format!("{SSD_HEAD}{ssd}</ssd:SystemStructureDescription>\n"))
        .unwrap();
    for (file, text) in files {
        std::fs::write(dir.join(file), text).unwrap();
    }
    let build = dir.join("build");
    std::fs::create_dir_all(&build).unwrap();
    for (fmu, xml) in fmus {
        let packed = common::faulty_fmu_described(&build, fmu, xml);
        std::fs::rename(packed, dir.join("resources").join(format!("{fmu}.fmu"))).unwrap();
    }
    dir
}

/// What refuses the package (its error message).
fn refusal(path: &Path, variant: Option<&str>) -> String {
    loaded(path, variant).err().expect("refused").message.clone()
}

fn options() -> Options {
    Options { variant: None, start: None, stop: None, step: None, validation: Validation::Strict }
}

fn loaded(path: &Path, variant: Option<&str>) -> fmi_import::Result<System> {
    load(path, &Options { variant: variant.map(str::to_string), ..options() }).map(|l| l.system)
}

/// What refuses recording `name`.
fn run_error(mut system: System, name: &str) -> String {
    system.record(name).expect_err("refused").message.clone()
}

/// Runs one trial recording `names`; their columns.
fn run(mut system: System, names: &[&str]) -> Vec<Vec<f64>> {
    for n in names {
        system.record(n).unwrap();
    }
    let trial = system.run_trial().unwrap();
    names.iter().map(|n| trial.column(n).unwrap().to_vec()).collect()
}

fn component(name: &str, fmu: &str, connectors: &str, bindings: &str) -> String {
    format!(
        r#"<ssd:Component name="{name}" source="resources/{fmu}.fmu"><ssd:Connectors>{connectors}</ssd:Connectors>{bindings}</ssd:Component>"#
    )
}

/// Real parameters as SSV <Parameter> elements.
fn parameter_list(parameters: &[(&str, f64)]) -> String {
    parameters
        .iter()
        .map(|(n, v)| format!(r#"<ssv:Parameter name="{n}"><ssv:Real value="{v}"/></ssv:Parameter>"#))
        .collect()
}

fn inline(parameters: &[(&str, f64)]) -> String {
    let list = parameter_list(parameters);
    format!(
        r#"<ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="2.0" name="p"><ssv:Parameters>{list}</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>"#
    )
}

fn ssv(parameters: &[(&str, f64)]) -> String {
    let list = parameter_list(parameters);
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="set">
<ssv:Parameters>{list}</ssv:Parameters></ssv:ParameterSet>
"#
    )
}

const IO: &str = r#"<ssd:Connector name="y" kind="output"><ssc:Real/></ssd:Connector><ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector>"#;

fn plain() -> String {
    lag_xml("1", "1", r#"<Unit name="1"/>"#)
}

#[test]
fn nested_systems_trace_their_connectors_and_compose_the_transformations() {
    // A.y → (×3 + 0.5) → S.in → (×2 + 1) → S.B.u: target = factor·source + offset, hop by hop.
    // (An empty startElement names the system, as OMSimulator writes it; unit="" is none.)
    let ssd = format!(
        r#"<ssd:System name="root"><ssd:Elements>
{a}
<ssd:System name="S"><ssd:Connectors><ssd:Connector name="in" kind="input"><ssc:Real unit=""/></ssd:Connector></ssd:Connectors>
<ssd:Elements>{b}</ssd:Elements>
<ssd:Connections><ssd:Connection startElement="" startConnector="in" endElement="B" endConnector="u"><ssc:LinearTransformation factor="2" offset="1"/></ssd:Connection></ssd:Connections>
</ssd:System></ssd:Elements>
<ssd:Connections><ssd:Connection startElement="A" startConnector="y" endElement="S" endConnector="in"><ssc:LinearTransformation factor="3" offset="0.5"/></ssd:Connection></ssd:Connections>
</ssd:System><ssd:DefaultExperiment startTime="0" stopTime="1"/>"#,
        a = component(
            "A",
            "lag",
            IO,
            &format!("<ssd:ParameterBindings>{}</ssd:ParameterBindings>", inline(&[("u", 1.0)]))
        ),
        b = component("B", "lag", IO, ""),
    );
    let dir = package("nested", &ssd, &[], &[("lag", plain())]);
    // S.in is a system's connector: recorded as what reaches it, 3·A.y + 0.5.
    let columns = run(loaded(&dir, None).unwrap(), &["A.y", "S.B.u", "S.B.y", "S.in"]);
    let (y, u, at_connector) = (&columns[0], &columns[1], &columns[3]);
    assert!(y.len() > 10 && y.last().unwrap() > &0.5, "A follows its input 1: {:?}", y.last());
    for ((y, u), s) in y.iter().zip(u).zip(at_connector) {
        let expected = 2.0 * (3.0 * y + 0.5) + 1.0;
        assert!((u - expected).abs() <= 1e-12 * expected.abs(), "S.B.u = {u}, 2(3·{y} + 0.5) + 1 = {expected}");
        assert!((s - (3.0 * y + 0.5)).abs() <= 1e-12 * s.abs(), "S.in = {s}, 3·{y} + 0.5");
    }
    let e = run_error(loaded(&dir, None).unwrap(), "S.out");
    assert!(e.contains("S.out"), "{e}");
    // B's output moves towards its input.
    assert!(columns[2].last().unwrap() > &1.0);

    // `cosim describe`'s view: the one traced connection with the hops composed
    // (2·(3x + 0.5) + 1 = 6x + 2), the bound value, the components by path.
    let structure = cosim::ssp::structure(&cosim::ssp::load(&dir, &options()).unwrap());
    assert_eq!(
        structure["connections"],
        serde_json::json!([{"from": "A.y", "to": "S.B.u", "transform": {"factor": 6.0, "offset": 2.0}}])
    );
    assert_eq!(structure["values"], serde_json::json!([{"name": "A.u", "type": "Real", "value": 1.0}]));
    let components: Vec<_> = structure["components"].as_array().unwrap().iter().map(|c| &c["name"]).collect();
    assert_eq!(components, ["A", "S.B"]);
    assert_eq!(structure["components"][1]["source"], "resources/lag.fmu");
    assert_eq!(
        structure["system_connectors"],
        serde_json::json!([{"name": "S.in", "from": "A.y", "transform": {"factor": 3.0, "offset": 0.5}}])
    );
}

#[test]
fn units_are_converted_by_their_base_units_as_sys_connect_converts_them() {
    let definitions = format!("{KELVIN}{CELSIUS}");
    let fmus = [("celsius", lag_xml("degC", "degC", &definitions)), ("kelvin", lag_xml("K", "K", &definitions))];
    let ssd = format!(
        r#"<ssd:System name="root"><ssd:Elements>{a}{b}</ssd:Elements>
<ssd:Connections><ssd:Connection startElement="A" startConnector="y" endElement="B" endConnector="u"/></ssd:Connections>
</ssd:System>"#,
        a = component(
            "A",
            "celsius",
            "",
            &format!("<ssd:ParameterBindings>{}</ssd:ParameterBindings>", inline(&[("u", 10.0)]))
        ),
        b = component("B", "kelvin", "", ""),
    );
    let dir = package("units", &ssd, &[], &fmus);
    let names = ["A.y", "B.u", "B.y"];
    let from_ssp = run(loaded(&dir, None).unwrap(), &names);
    for (y, u) in from_ssp[0].iter().zip(&from_ssp[1]) {
        assert_eq!(*u, y + 273.15, "a temperature in degC reaches a K input 273.15 higher");
    }
    // The same loop wired through the engine's connect: the same rows, bit for bit.
    let mut wired = System::new(0.0, 1.0, cosim::engine::algorithm::StepSize::Fixed(0.01)).unwrap();
    let integration = cosim::engine::unit::Integration::CoSimulation(Default::default());
    wired.add_fmu("A", &dir.join("resources/celsius.fmu"), Validation::Strict, integration).unwrap();
    wired.add_fmu("B", &dir.join("resources/kelvin.fmu"), Validation::Strict, integration).unwrap();
    wired.set("A.u", fmi_import::description::Value::Real(10.0)).unwrap();
    wired.connect("A.y", "B.u").unwrap();
    assert_eq!(run(wired, &names), from_ssp);
}

#[test]
fn units_that_cannot_be_converted_are_refused() {
    let metre = r#"<Unit name="m"><BaseUnit m="1"/></Unit><Unit name="s"><BaseUnit s="1"/></Unit>"#;
    let fmus = [("metre", lag_xml("m", "m", metre)), ("second", lag_xml("s", "s", metre))];
    let connection = r#"<ssd:Connections><ssd:Connection startElement="A" startConnector="y" endElement="B" endConnector="u"/></ssd:Connections>"#;
    let ssd = format!(
        r#"<ssd:System name="root"><ssd:Elements>{}{}</ssd:Elements>
{connection}</ssd:System>"#,
        component("A", "metre", "", ""),
        component("B", "second", "", "")
    );
    let dir = package("dimensions", &ssd, &[], &fmus);
    let e = refusal(&dir, None);
    assert!(e.contains("SystemStructure.ssd:4:") && e.contains("different dimensions"), "{e}");

    // The SSD and the FMU defining one unit differently: an error naming both.
    let ssd = format!(
        r#"<ssd:System name="root"><ssd:Elements>{}{}</ssd:Elements>
{connection}</ssd:System><ssd:Units><ssc:Unit name="degC"><ssc:BaseUnit K="1"/></ssc:Unit></ssd:Units>"#,
        component("A", "celsius", "", ""),
        component("B", "kelvin", "", "")
    );
    let definitions = format!("{KELVIN}{CELSIUS}");
    let fmus = [("celsius", lag_xml("degC", "degC", &definitions)), ("kelvin", lag_xml("K", "K", &definitions))];
    let dir = package("disagree", &ssd, &[], &fmus);
    let e = refusal(&dir, None);
    assert!(e.contains("'degC' is defined differently by the SSD's Units") && e.contains("component 'A'"), "{e}");
}

/// The value of A.u, B.u, ... a package's bindings give (as the inputs are recorded).
fn inputs(dir: &Path, variant: Option<&str>, names: &[&str]) -> Vec<f64> {
    run(loaded(dir, variant).unwrap(), names).iter().map(|c| c[0]).collect()
}

#[test]
fn parameter_bindings_follow_the_standards_precedence_prefixes_and_mappings() {
    let mapping = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssm:ParameterMapping xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" version="1.0">
<ssm:MappingEntry source="gain" target="C.u"><ssc:LinearTransformation factor="10" offset="1"/></ssm:MappingEntry>
<ssm:MappingEntry source="gain" target="D.u"/>
</ssm:ParameterMapping>
"#;
    let ssd = format!(
        r#"<ssd:System name="root"><ssd:ParameterBindings>
{first}
<ssd:ParameterBinding source="resources/later.ssv"/>
<ssd:ParameterBinding source="resources/bare.ssv" prefix="B."/>
<ssd:ParameterBinding source="resources/mapped.ssv"><ssd:ParameterMapping source="resources/map.ssm"/></ssd:ParameterBinding>
</ssd:ParameterBindings><ssd:Elements>{a}{b}{c}{d}{e}</ssd:Elements></ssd:System>"#,
        first = inline(&[("A.u", 5.0), ("E.u", 4.0)]),
        // A component's own binding loses to the system's.
        a = component(
            "A",
            "lag",
            "",
            &format!("<ssd:ParameterBindings>{}</ssd:ParameterBindings>", inline(&[("u", 2.0)]))
        ),
        b = component("B", "lag", "", ""),
        c = component("C", "lag", "", ""),
        d = component("D", "lag", "", ""),
        // Only bound by itself.
        e = component("E", "lag", "", ""),
    );
    let files = [
        ("resources/later.ssv", ssv(&[("A.u", 3.0)])),
        ("resources/bare.ssv", ssv(&[("u", 7.0)])),
        // Mapped: only the mapped values apply ("B.u" here is not mapped, so B keeps 7).
        ("resources/mapped.ssv", ssv(&[("gain", 2.0), ("B.u", 100.0)])),
        ("resources/map.ssm", mapping.to_string()),
    ];
    let files: Vec<(&str, &str)> = files.iter().map(|(f, t)| (*f, t.as_str())).collect();
    let dir = package("bindings", &ssd, &files, &[("lag", plain())]);
    let values = inputs(&dir, None, &["A.u", "B.u", "C.u", "D.u", "E.u"]);
    // A: root's later binding (3) over root's first (5) over A's own (2); B: by prefix;
    // C: 10·2 + 1 through the mapping; D: the same value mapped to a second name.
    assert_eq!(values, [3.0, 7.0, 21.0, 2.0, 4.0]);
}

/// The faulty FMU with its discrete pass-throughs declared: Integer k → n, Boolean
/// b → on, Enumeration (Gear: low 1, high 2) gear_in → gear.
fn switches_xml() -> String {
    let variables = r#"
    <ScalarVariable name="k" valueReference="2" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="3" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="b" valueReference="4" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="on" valueReference="5" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="gear_in" valueReference="6" causality="input" variability="discrete"><Enumeration declaredType="Gear" start="1"/></ScalarVariable>
    <ScalarVariable name="gear" valueReference="7" causality="output" variability="discrete"><Enumeration declaredType="Gear"/></ScalarVariable>
  </ModelVariables>"#;
    let outputs = r#"<Unknown index="1" dependencies=""/><Unknown index="4" dependencies="3"/><Unknown index="6" dependencies="5"/><Unknown index="8" dependencies="7"/>"#;
    common::FAULTY_XML
        .replace("\n  </ModelVariables>", variables)
        .replace(
            "  <LogCategories>",
            r#"  <TypeDefinitions><SimpleType name="Gear"><Enumeration><Item name="low" value="1"/><Item name="high" value="2"/></Enumeration></SimpleType></TypeDefinitions>
  <LogCategories>"#,
        )
        .replace(r#"<Outputs><Unknown index="1" dependencies=""/></Outputs>"#, &format!("<Outputs>{outputs}</Outputs>"))
        .replace(
            r#"<InitialUnknowns><Unknown index="1" dependencies=""/></InitialUnknowns>"#,
            &format!("<InitialUnknowns>{outputs}</InitialUnknowns>"),
        )
}

#[test]
fn boolean_integer_and_enumeration_mappings_carry_values_between_fmus() {
    // A's inputs bound (k = 1, b = true, gear_in = low); its outputs pass them on, through
    // each mapping, to B's inputs: 1 → 5, true → false, low → high. B's outputs show what
    // arrived, at every point of the run.
    let gear = r#"<ssc:Enumeration name="Gear"/>"#;
    let connectors = format!(
        r#"<ssd:Connector name="n" kind="output"><ssc:Integer/></ssd:Connector><ssd:Connector name="k" kind="input"><ssc:Integer/></ssd:Connector><ssd:Connector name="on" kind="output"><ssc:Boolean/></ssd:Connector><ssd:Connector name="b" kind="input"><ssc:Boolean/></ssd:Connector><ssd:Connector name="gear" kind="output">{gear}</ssd:Connector><ssd:Connector name="gear_in" kind="input">{gear}</ssd:Connector>"#
    );
    let bindings = r#"<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="2.0" name="p"><ssv:Parameters><ssv:Parameter name="k"><ssv:Integer value="1"/></ssv:Parameter><ssv:Parameter name="b"><ssv:Boolean value="true"/></ssv:Parameter><ssv:Parameter name="gear_in"><ssv:Enumeration value="low" name="Gear"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"#;
    let entries = |pairs: &[(&str, &str)]| -> String {
        pairs.iter().map(|(s, t)| format!(r#"<ssc:MapEntry source="{s}" target="{t}"/>"#)).collect()
    };
    let ssd = format!(
        r#"<ssd:System name="root"><ssd:Elements>{a}{b}</ssd:Elements>
<ssd:Connections>
<ssd:Connection startElement="A" startConnector="n" endElement="B" endConnector="k"><ssc:IntegerMappingTransformation>{int}</ssc:IntegerMappingTransformation></ssd:Connection>
<ssd:Connection startElement="A" startConnector="on" endElement="B" endConnector="b"><ssc:BooleanMappingTransformation>{boolean}</ssc:BooleanMappingTransformation></ssd:Connection>
<ssd:Connection startElement="A" startConnector="gear" endElement="B" endConnector="gear_in"><ssc:EnumerationMappingTransformation>{enumeration}</ssc:EnumerationMappingTransformation></ssd:Connection>
</ssd:Connections></ssd:System>
<ssd:Enumerations><ssc:Enumeration name="Gear"><ssc:Item name="low" value="1"/><ssc:Item name="high" value="2"/></ssc:Enumeration></ssd:Enumerations>
<ssd:DefaultExperiment startTime="0" stopTime="0.1"/>"#,
        a = component("A", "switches", &connectors, bindings),
        b = component("B", "switches", &connectors, ""),
        int = entries(&[("1", "5"), ("2", "7")]),
        boolean = entries(&[("true", "false"), ("false", "true")]),
        enumeration = entries(&[("low", "high"), ("high", "low")]),
    );
    let dir = package("mappings", &ssd, &[], &[("switches", switches_xml())]);
    let names = ["A.n", "A.on", "A.gear", "B.n", "B.on", "B.gear"];
    let columns = run(loaded(&dir, None).unwrap(), &names);
    for (name, (column, expected)) in names.iter().zip(columns.iter().zip([1.0, 1.0, 1.0, 5.0, 0.0, 2.0])) {
        assert!(column.len() > 5 && column.iter().all(|v| *v == expected), "{name}: {column:?}, expected {expected}");
    }

    // Without the SSD's Enumerations, and with untyped gear connectors, the items come
    // from the FMUs' TypeDefinitions (and the Enumeration binding's value too).
    let bare = ssd.replace(gear, "").replace(
        r#"<ssd:Enumerations><ssc:Enumeration name="Gear"><ssc:Item name="low" value="1"/><ssc:Item name="high" value="2"/></ssc:Enumeration></ssd:Enumerations>"#,
        "",
    );
    assert!(!bare.contains("Enumeration name"));
    let dir = package("mappings-fmu-items", &bare, &[], &[("switches", switches_xml())]);
    let columns = run(loaded(&dir, None).unwrap(), &["A.gear", "B.gear"]);
    assert!(columns[0].iter().all(|v| *v == 1.0) && columns[1].iter().all(|v| *v == 2.0), "{columns:?}");
}

#[test]
fn feedthrough_both_ways_is_an_algebraic_loop_unless_stepped_in_parallel() {
    // A.n → (0 → 5) → B.k and B.n → (5 → 7) → A.k, each output its input at once: in
    // order, a loop; in parallel (Jacobi), each input takes the other's output from
    // before the point, and the values settle at 7.
    let int = |k: &str, n: &str| {
        format!(
            r#"<ssd:Connector name="{n}" kind="output"><ssc:Integer/></ssd:Connector><ssd:Connector name="{k}" kind="input"><ssc:Integer/></ssd:Connector>"#
        )
    };
    let ssd = format!(
        r#"<ssd:System name="root"><ssd:Elements>{a}{b}</ssd:Elements>
<ssd:Connections>
<ssd:Connection startElement="A" startConnector="n" endElement="B" endConnector="k"><ssc:IntegerMappingTransformation><ssc:MapEntry source="0" target="5"/></ssc:IntegerMappingTransformation></ssd:Connection>
<ssd:Connection startElement="B" startConnector="n" endElement="A" endConnector="k"><ssc:IntegerMappingTransformation><ssc:MapEntry source="5" target="7"/></ssc:IntegerMappingTransformation></ssd:Connection>
</ssd:Connections></ssd:System>
<ssd:DefaultExperiment startTime="0" stopTime="0.1"/>"#,
        a = component("A", "switches", &int("k", "n"), ""),
        b = component("B", "switches", &int("k", "n"), ""),
    );
    let dir = package("loop", &ssd, &[], &[("switches", switches_xml())]);
    let record = ["A.n".to_string(), "B.n".to_string()];
    let run = |jacobi| {
        cosim::ssp::simulate(&dir, &options(), &[], Some(&record), (cosim::engine::unit::Tolerance::FromModel, jacobi))
    };
    let e = run(false).expect_err("a loop").message.clone();
    assert!(e.contains("algebraic loop"), "{e}");
    let trial = run(true).unwrap();
    let (a, b) = (trial.column("A.n").unwrap(), trial.column("B.n").unwrap());
    assert_eq!((a.last(), b.last()), (Some(&7.0), Some(&7.0)), "A.n {a:?}, B.n {b:?}");
    // B's input at a point is A's output before it: B.n lags A.n by one point.
    assert!(a.len() > 5 && (1..a.len()).all(|i| b[i] == a[i - 1]), "A.n {a:?}, B.n {b:?}");
}

#[test]
fn a_variant_is_chosen_by_file_or_name() {
    let body = |u: f64| {
        format!(
            r#"<ssd:System name="root"><ssd:Elements>{}</ssd:Elements></ssd:System>"#,
            component(
                "A",
                "lag",
                "",
                &format!("<ssd:ParameterBindings>{}</ssd:ParameterBindings>", inline(&[("u", u)]))
            )
        )
    };
    let variant = format!("{SSD_HEAD}{}</ssd:SystemStructureDescription>\n", body(9.0))
        .replace(r#"name="test""#, r#"name="heavy""#);
    let dir = package("variants", &body(1.0), &[("VarB.ssd", &variant)], &[("lag", plain())]);
    assert_eq!(inputs(&dir, None, &["A.u"]), [1.0]);
    assert_eq!(inputs(&dir, Some("VarB"), &["A.u"]), [9.0]);
    assert_eq!(inputs(&dir, Some("heavy"), &["A.u"]), [9.0]);
    let e = refusal(&dir, Some("light"));
    assert!(e.contains("no variant 'light'") && e.contains("VarB.ssd (heavy)"), "{e}");
}

#[test]
fn invalid_files_are_refused_naming_the_file_and_the_line() {
    let lag = [("lag", plain())];
    // A malformed SSD.
    let dir = package("bad-ssd", "<ssd:System name=\"root\">\n<ssd:Elements>\n</ssd:System>", &[], &lag);
    let e = refusal(&dir, None);
    assert!(e.contains("SystemStructure.ssd:") && e.contains("malformed XML"), "{e}");
    // A parameter set naming one parameter twice (line 4 of the file).
    let twice = ssv(&[("u", 1.0)]).replace(
        "</ssv:Parameters>",
        "\n<ssv:Parameter name=\"u\"><ssv:Real value=\"2\"/></ssv:Parameter></ssv:Parameters>",
    );
    let ssd = format!(
        r#"<ssd:System name="root"><ssd:Elements>{}</ssd:Elements></ssd:System>"#,
        component(
            "A",
            "lag",
            "",
            r#"<ssd:ParameterBindings><ssd:ParameterBinding source="resources/p.ssv"/></ssd:ParameterBindings>"#
        )
    );
    let dir = package("bad-ssv", &ssd, &[("resources/p.ssv", &twice)], &lag);
    let e = refusal(&dir, None);
    assert!(e.contains("p.ssv:4:") && e.contains("second parameter named 'u'"), "{e}");
    // A mapping that maps two parameters to one name.
    let map = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssm:ParameterMapping xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping" version="1.0">
<ssm:MappingEntry source="a" target="u"/>
<ssm:MappingEntry source="b" target="u"/>
</ssm:ParameterMapping>
"#;
    let ssd = ssd.replace("<ssd:ParameterBinding source=\"resources/p.ssv\"/>", "<ssd:ParameterBinding source=\"resources/p.ssv\"><ssd:ParameterMapping source=\"resources/m.ssm\"/></ssd:ParameterBinding>");
    let dir = package("bad-ssm", &ssd, &[("resources/p.ssv", &ssv(&[("a", 1.0)])), ("resources/m.ssm", map)], &lag);
    let e = refusal(&dir, None);
    assert!(e.contains("m.ssm:4:") && e.contains("second mapping entry to 'u'"), "{e}");
    // A connector its FMU does not have, and a kind that does not match the causality.
    for (connector, why) in [
        (r#"<ssd:Connector name="v" kind="input"/>"#, "has no variable 'v'"),
        (r#"<ssd:Connector name="y" kind="input"/>"#, "is of kind input, its variable's causality is output"),
    ] {
        let ssd = format!(
            r#"<ssd:System name="root"><ssd:Elements>{}</ssd:Elements></ssd:System>"#,
            component("A", "lag", connector, "")
        );
        let dir = package("bad-connector", &ssd, &[], &lag);
        let e = refusal(&dir, None);
        assert!(e.contains("SystemStructure.ssd:3:") && e.contains(why), "{e}");
    }
}

#[test]
fn what_cosim_does_not_run_is_refused_with_what_and_where() {
    let lag = [("lag", plain())];
    let cases = [
        (
            r#"<ssd:Component name="M" type="text/x-modelica; path=A.B" source="resources/m.mo"/>"#,
            "a Modelica component",
        ),
        (
            r#"<ssd:Component name="S" type="application/x-ssp-package" source="resources/sub.ssp"/>"#,
            "itself an SSD or SSP",
        ),
        (r#"<ssd:SignalDictionaryReference name="D" dictionary="d"/>"#, "a signal dictionary reference"),
        (
            r#"<ssd:Component name="A" source="resources/lag.fmu"><ssd:Connectors><ssd:Connector name="u" kind="input"><ssc:Real/><ssc:Dimension size="2"/></ssd:Connector></ssd:Connectors></ssd:Component>"#,
            "array connector 'u'",
        ),
        (r#"<ssd:Component name="A" source="resources/lag.fmu" implementation="ModelExchange"/>"#, "Model Exchange"),
    ];
    for (element, why) in cases {
        let ssd = format!("<ssd:System name=\"root\"><ssd:Elements>\n{element}</ssd:Elements></ssd:System>");
        let dir = package("unsupported", &ssd, &[], &lag);
        let e = refusal(&dir, None);
        assert!(e.contains("SystemStructure.ssd:4:") && e.contains(why), "{why}: {e}");
    }
}

#[test]
fn sources_outside_the_package_and_unsafe_archives_are_refused() {
    let lag = [("lag", plain())];
    for source in
        ["../lag.fmu", "/tmp/lag.fmu", "file:///tmp/lag.fmu", "http://example.com/lag.fmu", "resources/../../lag.fmu"]
    {
        let ssd = format!(
            r#"<ssd:System name="root"><ssd:Elements><ssd:Component name="A" source="{source}"/></ssd:Elements></ssd:System>"#
        );
        let dir = package("outside", &ssd, &[], &lag);
        std::fs::copy(dir.join("resources/lag.fmu"), dir.parent().unwrap().join("lag.fmu")).unwrap();
        let e = refusal(&dir, None);
        assert!(
            e.contains("leads outside the package") || e.contains("not a relative URI inside the package"),
            "{source}: {e}"
        );
    }
    // An archive whose entry would land outside the folder it is extracted to.
    let dir = common::scratch("ssp-slip");
    let ssp = dir.join("slip.ssp");
    let mut zip = zip::ZipWriter::new(std::fs::File::create(&ssp).unwrap());
    let options = zip::write::SimpleFileOptions::default();
    zip.start_file("SystemStructure.ssd", options).unwrap();
    std::io::Write::write_all(&mut zip, b"<x/>").unwrap();
    zip.start_file("../evil.txt", options).unwrap();
    std::io::Write::write_all(&mut zip, b"evil").unwrap();
    zip.finish().unwrap();
    let e = refusal(&ssp, None);
    assert!(e.contains("would be extracted outside"), "{e}");
}

#[test]
fn an_ssp_archive_runs_as_its_folder_does() {
    let ssd = format!(
        r#"<ssd:System name="root"><ssd:Elements>{}</ssd:Elements></ssd:System><ssd:DefaultExperiment startTime="0" stopTime="0.5"/>"#,
        component("A", "lag", IO, &format!("<ssd:ParameterBindings>{}</ssd:ParameterBindings>", inline(&[("u", 1.0)])))
    );
    let dir = package("archive", &ssd, &[], &[("lag", plain())]);
    let ssp = dir.parent().unwrap().join(format!("archive-{}.ssp", std::process::id()));
    let entries: Vec<(String, Vec<u8>)> = ["SystemStructure.ssd", "resources/lag.fmu"]
        .iter()
        .map(|n| (n.to_string(), std::fs::read(dir.join(n)).unwrap()))
        .collect();
    let borrowed: Vec<(String, &[u8])> = entries.iter().map(|(n, b)| (n.clone(), b.as_slice())).collect();
    fmu_pack::write_archive(&ssp, &borrowed).unwrap();
    let from_folder = load(&dir, &options()).unwrap();
    let grid = &from_folder.system.grid;
    assert_eq!((grid.start, grid.stop), (0.0, 0.5));
    assert_eq!(from_folder.outputs, ["A.y"]);
    // The step: the component's DefaultExperiment stepSize (0.01).
    assert!(matches!(grid.step(), cosim::engine::algorithm::StepSize::Fixed(h) if *h == 0.01));
    let archived = run(loaded(&ssp, None).unwrap(), &["A.y"]);
    assert_eq!(run(from_folder.system, &["A.y"]), archived);
    // A message about a file inside the archive names the archive and the entry.
    let broken: Vec<(String, &[u8])> = vec![("SystemStructure.ssd".into(), b"<ssd:SystemStructureDescription>\n<x>")];
    fmu_pack::write_archive(&ssp, &broken).unwrap();
    let e = refusal(&ssp, None);
    assert!(e.starts_with(&format!("{}/SystemStructure.ssd:", ssp.display())), "{e}");
    std::fs::remove_file(ssp).unwrap();
}
