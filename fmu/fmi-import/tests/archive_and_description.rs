//! Hostile and broken archives and model descriptions give clear errors and leave
//! nothing behind; valid ones parse into the typed model.

use fmi_import::archive;
use fmi_import::description::{Causality, Initial, ModelDescription, Type, Validation, Value, Variability};
use std::io::Write;
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("import-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes a zip with the given (name, bytes) entries; `link` entries become symlinks.
fn write_zip(path: &Path, entries: &[(&str, &[u8])], links: &[(&str, &str)]) {
    let mut zip = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    let options = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in entries {
        zip.start_file(*name, options).unwrap();
        zip.write_all(bytes).unwrap();
    }
    for (name, target) in links {
        zip.add_symlink(*name, *target, options).unwrap();
    }
    zip.finish().unwrap();
}

const MINIMAL: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{1}">
  <CoSimulation modelIdentifier="M" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions><Unit name="m"><BaseUnit m="1"/></Unit></UnitDefinitions>
  <ModelVariables>
    <ScalarVariable name="k" valueReference="0" causality="parameter" variability="fixed">
      <Real start="1.5" unit="m" min="0"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="1" causality="input">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="0" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="on" valueReference="0" causality="parameter" variability="tunable">
      <Boolean start="true"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="3" dependencies="2"/></Outputs>
  </ModelStructure>
</fmiModelDescription>
"#;

fn error_of(path: &Path) -> String {
    archive::extract(path).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn entries_outside_the_folder_are_refused() {
    let dir = scratch("traversal");
    let fmu = dir.join("evil.fmu");
    write_zip(&fmu, &[("modelDescription.xml", MINIMAL.as_bytes()), ("../../evil.txt", b"owned")], &[]);
    let e = error_of(&fmu);
    assert!(e.contains("'../../evil.txt'") && e.contains("outside"), "{e}");
    write_zip(&fmu, &[("/tmp/absolute-evil.txt", b"owned")], &[]);
    assert!(error_of(&fmu).contains("outside"));
    write_zip(&fmu, &[("modelDescription.xml", MINIMAL.as_bytes())], &[("binaries", "/etc")]);
    assert!(error_of(&fmu).contains("symbolic link"));
    assert!(!std::env::temp_dir().join("evil.txt").exists() && !Path::new("/tmp/absolute-evil.txt").exists());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn zip_bombs_and_non_archives_are_refused() {
    let dir = scratch("bomb");
    let fmu = dir.join("bomb.fmu");
    let zeros = vec![0u8; 64 << 20];
    write_zip(&fmu, &[("modelDescription.xml", MINIMAL.as_bytes()), ("resources/zeros.bin", &zeros)], &[]);
    let e = error_of(&fmu);
    assert!(e.contains("'resources/zeros.bin'") && e.contains("zip bomb"), "{e}");
    std::fs::write(&fmu, b"this is not a zip file").unwrap();
    assert!(error_of(&fmu).contains("not a valid zip archive"));
    assert!(error_of(&dir.join("missing.fmu")).contains("cannot open"));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_extracted_folder_goes_away_and_a_missing_binary_is_named() {
    let dir = scratch("missing-binary");
    let fmu = dir.join("m.fmu");
    write_zip(&fmu, &[("modelDescription.xml", MINIMAL.as_bytes()), ("documentation/index.html", b"<p>")], &[]);
    let extracted = archive::extract(&fmu).unwrap();
    let root = extracted.root().to_path_buf();
    assert!(root.join("documentation/index.html").is_file());
    drop(extracted);
    assert!(!root.exists(), "the temporary folder is removed");
    let e = fmi_import::Fmu::open(&fmu).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("binaries/linux64/M.so is missing"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_valid_description_becomes_a_typed_model() {
    let md = ModelDescription::parse(MINIMAL).unwrap();
    assert_eq!(md.guid, "{1}");
    assert_eq!(md.co_simulation.as_ref().unwrap().model_identifier, "M");
    assert!(md.co_simulation.as_ref().unwrap().can_handle_variable_communication_step_size);
    let k = md.variable("k").unwrap();
    assert_eq!((k.causality, k.variability, k.ty), (Causality::Parameter, Variability::Fixed, Type::Real));
    assert_eq!((k.start.clone(), k.min, k.unit.as_deref(), k.line), (Some(Value::Real(1.5)), Some(0.0), Some("m"), 6));
    let u = md.variable("u").unwrap();
    assert_eq!((u.causality, u.variability, u.initial), (Causality::Input, Variability::Continuous, None));
    let y = md.variable("y").unwrap();
    assert_eq!((y.ty, y.variability), (Type::Integer, Variability::Discrete));
    assert_eq!(md.outputs[0].dependencies, Some(vec![2]));
    assert_eq!(md.variable("on").unwrap().start, Some(Value::Boolean(true)));
    assert_eq!(md.variable("on").unwrap().initial, None, "no initial declared; the default applies");
    let with_initial = MINIMAL
        .replacen("causality=\"output\" variability", "causality=\"output\" initial=\"exact\" variability", 1)
        .replacen("<Integer/>", "<Integer start=\"2\"/>", 1);
    assert_eq!(ModelDescription::parse(&with_initial).unwrap().variable("y").unwrap().initial, Some(Initial::Exact));
}

#[test]
fn broken_descriptions_name_the_line_and_the_rule() {
    let cases: &[(&str, &str, &str)] = &[
        ("<Real start=\"1.5\" unit=\"m\" min=\"0\"/>", "<Real start=\"1,5\" unit=\"m\"/>", ":7: start=\"1,5\""),
        ("causality=\"input\">", "causality=\"input\" variability=\"fixed\">", "not allowed"),
        (
            "<Outputs><Unknown index=\"3\" dependencies=\"2\"/></Outputs>",
            "<Outputs/>",
            "missing from ModelStructure/Outputs",
        ),
        ("dependencies=\"2\"", "dependencies=\"9\"", "dependency 9 is not in 1..4"),
        ("name=\"u\"", "name=\"k\"", "not unique"),
        ("<Real start=\"0\"/>", "<Real/>", "a start value is required"),
        ("variability=\"discrete\"", "", "only floating-point variables can be continuous"),
        ("unit=\"m\" min", "unit=\"ft\" min", "unit 'ft' is not declared"),
        ("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"", "reads FMI 2.0 and 3.0"),
        ("</ModelStructure>", "", "malformed XML"),
    ];
    for (from, to, expected) in cases {
        assert!(MINIMAL.contains(from), "{from}");
        let broken = MINIMAL.replacen(from, to, 1);
        let e = ModelDescription::parse(&broken).unwrap_err().to_string();
        assert!(e.contains(expected), "replacing {from:?} by {to:?}: '{e}' lacks '{expected}'");
        assert!(e.starts_with(':'), "errors carry a line: {e}");
    }
    // Output with a start value although initial is calculated.
    let broken = MINIMAL.replacen("<Integer/>", "<Integer start=\"3\"/>", 1);
    assert!(ModelDescription::parse(&broken).unwrap_err().message.contains("not allowed with initial=\"calculated\""));
}

#[test]
fn the_shipped_model_descriptions_parse_and_pass_the_checks() {
    for name in ["RigidFlexManipulator3D", "AILCController"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../../modelDescription/{name}.xml"));
        let md = ModelDescription::read(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(md.co_simulation.unwrap().model_identifier, name);
        assert!(md.variables.len() > 20 && !md.outputs.is_empty());
    }
}

#[test]
fn lint_reports_incomplete_initial_unknowns_without_refusing_the_fmu() {
    // MINIMAL declares the output y but no InitialUnknowns: loadable, but not clean.
    let md = ModelDescription::parse(MINIMAL).unwrap();
    let problems = md.lint();
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(problems[0].contains("must list {y} but lists {}"), "{}", problems[0]);
    let complete =
        MINIMAL.replacen("</Outputs>", "</Outputs><InitialUnknowns><Unknown index=\"3\"/></InitialUnknowns>", 1);
    assert!(ModelDescription::parse(&complete).unwrap().lint().is_empty());
}

#[test]
fn numbers_names_and_roots_outside_the_standard_are_refused_with_their_line() {
    let cases: &[(&str, &str, &str)] = &[
        ("start=\"1.5\"", "start=\"inf\"", "is not an xs:double"),
        ("start=\"1.5\"", "start=\"Infinity\"", "is not an xs:double"),
        ("start=\"1.5\"", "start=\"1e999\"", "overflows a double"),
        ("min=\"0\"", "min=\"NaN\"", "of NaN bounds nothing"),
        ("start=\"1.5\"", "start=\"NaN\"", "of NaN bounds nothing"),
        ("name=\"k\"", "name=\"\"", "the name is empty"),
        ("modelIdentifier=\"M\"", "modelIdentifier=\"\"", "is not a file name inside binaries"),
        ("modelIdentifier=\"M\"", "modelIdentifier=\"../../tmp/evil\"", "is not a file name inside binaries"),
        ("modelIdentifier=\"M\"", "modelIdentifier=\"..\"", "is not a file name inside binaries"),
        ("modelIdentifier=\"M\"", "modelIdentifier=\".hidden\"", "is not a file name inside binaries"),
        ("modelIdentifier=\"M\"", "modelIdentifier=\"a\\b\"", "is not a file name inside binaries"),
        ("modelIdentifier=\"M\"", "modelIdentifier=\"a&#0;b\"", "modelIdentifier"),
        (
            "</fmiModelDescription>",
            "</fmiModelDescription>\n<fmiModelDescription fmiVersion=\"2.0\" modelName=\"X\" guid=\"{2}\"/>",
            "a second <fmiModelDescription>",
        ),
    ];
    for (from, to, expected) in cases {
        assert!(MINIMAL.contains(from), "{from}");
        let broken = MINIMAL.replacen(from, to, 1);
        let e = ModelDescription::parse(&broken).unwrap_err().to_string();
        assert!(e.contains(expected) && e.starts_with(':'), "replacing {from:?} by {to:?}: '{e}' lacks '{expected}'");
    }
    // What xs:double does allow stays allowed.
    for text in ["INF", "1.5E+3", ".5", "+2"] {
        let md = ModelDescription::parse(&MINIMAL.replacen("start=\"1.5\"", &format!("start=\"{text}\""), 1));
        assert!(md.is_ok(), "{text}: {:?}", md.err());
    }
}

#[test]
fn a_model_identifier_that_is_a_file_name_but_not_a_c_identifier_is_a_harmless_problem() {
    let hyphenated = MINIMAL.replacen("modelIdentifier=\"M\"", "modelIdentifier=\"watertank-Standalone\"", 1);
    let e = ModelDescription::parse(&hyphenated).unwrap_err().to_string();
    assert!(e.starts_with(":3:") && e.contains("is not a C identifier"), "{e}");
    let (md, waived) = ModelDescription::parse_with(&hyphenated, Validation::Lenient).unwrap();
    assert_eq!(md.co_simulation.unwrap().model_identifier, "watertank-Standalone");
    assert_eq!(waived.len(), 1, "{waived:?}");
    assert!(waived[0].starts_with(":3:") && waived[0].contains("\"watertank-Standalone\" is not a C identifier"));
}

#[test]
fn a_dependency_on_a_variable_that_is_not_a_known_is_a_harmless_problem() {
    // y depending on the parameter k while stepping: a parameter does not change while
    // the model runs, and the Reference FMU BouncingBall lists one, so it passes.
    let on_parameter =
        MINIMAL.replacen("<Unknown index=\"3\" dependencies=\"2\"/>", "<Unknown index=\"3\" dependencies=\"1 2\"/>", 1);
    assert!(ModelDescription::parse(&on_parameter).is_ok());
    // y depending on itself, an output, while stepping: not a known.
    let on_itself =
        MINIMAL.replacen("<Unknown index=\"3\" dependencies=\"2\"/>", "<Unknown index=\"3\" dependencies=\"2 3\"/>", 1);
    let e = ModelDescription::parse(&on_itself).unwrap_err().to_string();
    assert!(e.starts_with(":20:") && e.contains("ModelStructure/Outputs: 'y' depends on y, not a known here"), "{e}");
    let (_, waived) = ModelDescription::parse_with(&on_itself, Validation::Lenient).unwrap();
    assert_eq!(waived.len(), 1, "{waived:?}");
    let at_initialization = MINIMAL.replacen(
        "</Outputs>",
        "</Outputs><InitialUnknowns><Unknown index=\"3\" dependencies=\"1 2\"/></InitialUnknowns>",
        1,
    );
    assert!(ModelDescription::parse(&at_initialization).is_ok());
    // An output is never a known, not even at initialization.
    let on_output = at_initialization.replacen("dependencies=\"1 2\"/></Init", "dependencies=\"3\"/></Init", 1);
    let e = ModelDescription::parse(&on_output).unwrap_err().to_string();
    assert!(e.contains("ModelStructure/InitialUnknowns: 'y' depends on y, not a known here"), "{e}");
}

#[test]
fn duplicate_entries_and_expansions_past_the_budget_are_refused_and_repetitive_descriptions_pass() {
    let dir = scratch("budget");
    let fmu = dir.join("twice.fmu");
    write_zip(
        &fmu,
        &[("modelDescription.xml", MINIMAL.as_bytes()), ("resources/a.txt", b"1"), ("resources/b.txt", b"2")],
        &[],
    );
    // The same name twice: rename b to a in the local header and the central directory.
    let name_b_as_a = |fmu: &Path| {
        let mut bytes = std::fs::read(fmu).unwrap();
        let (from, to) = (b"resources/b.txt", b"resources/a.txt");
        for k in 0..bytes.len() - from.len() {
            if &bytes[k..k + from.len()] == from {
                bytes[k..k + from.len()].copy_from_slice(to);
            }
        }
        std::fs::write(fmu, &bytes).unwrap();
    };
    name_b_as_a(&fmu);
    assert!(
        error_of(&fmu).contains(
            "names the entry 'resources/a.txt' twice with different contents: its directory lists 3 entries, 2 of them distinct"
        ),
        "{}",
        error_of(&fmu)
    );
    // Twice with the same bytes, as the Reference FMUs' build packs Roberts: whichever copy
    // a tool reads, it reads the same.
    write_zip(
        &fmu,
        &[("modelDescription.xml", MINIMAL.as_bytes()), ("resources/a.txt", b"1"), ("resources/b.txt", b"1")],
        &[],
    );
    name_b_as_a(&fmu);
    let extracted = archive::extract(&fmu).unwrap();
    assert_eq!(std::fs::read(extracted.root().join("resources/a.txt")).unwrap(), b"1");
    // Seventy 1 MiB entries of zeros in a ~70 kB archive: past the 64 MiB budget, although
    // no single entry is large.
    let zeros = vec![0u8; 1 << 20];
    let names: Vec<String> = (0..70).map(|k| format!("resources/z{k}.bin")).collect();
    let mut entries: Vec<(&str, &[u8])> = vec![("modelDescription.xml", MINIMAL.as_bytes())];
    entries.extend(names.iter().map(|n| (n.as_str(), zeros.as_slice())));
    write_zip(&fmu, &entries, &[]);
    let e = error_of(&fmu);
    assert!(e.contains("past 67108864 bytes") && e.contains("COSIM_MAX_FMU_BYTES"), "{e}");
    // A repetitive 1.4 MB modelDescription compresses some 200-fold and is a real FMU's.
    let variables: String = (0..12_000)
        .map(|k| format!("    <ScalarVariable name=\"p{k}\" valueReference=\"{}\" causality=\"parameter\" variability=\"fixed\"><Real start=\"1\"/></ScalarVariable>\n", k + 10))
        .collect();
    let big = MINIMAL.replacen("  </ModelVariables>", &format!("{variables}  </ModelVariables>"), 1);
    assert!(big.len() > 1_400_000);
    write_zip(&fmu, &[("modelDescription.xml", big.as_bytes())], &[]);
    assert!(archive::extract(&fmu).is_ok());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn initial_unknowns_are_checked_with_derivatives_too() {
    // As fmpy validate: an exposed derivative (initial calculated by default) must be
    // an InitialUnknown, in Co-Simulation too.
    let with_state = MINIMAL
        .replacen(
            "  </ModelVariables>",
            "    <ScalarVariable name=\"x\" valueReference=\"5\" causality=\"local\" initial=\"exact\"><Real start=\"0\"/></ScalarVariable>\n    \
             <ScalarVariable name=\"der(x)\" valueReference=\"6\" causality=\"local\"><Real derivative=\"5\"/></ScalarVariable>\n  </ModelVariables>",
            1,
        )
        .replacen("</Outputs>", "</Outputs><Derivatives><Unknown index=\"6\"/></Derivatives>", 1);
    let problems = ModelDescription::parse(&with_state).unwrap().lint();
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(problems[0].contains("must list {der(x), y} but lists {}"), "{}", problems[0]);
    // A state whose initial is calculated (a local's default) is an initial unknown too
    // (2.2.8 item 3), as Dymola lists its states.
    let calculated_state = with_state.replacen(
        " causality=\"local\" initial=\"exact\"><Real start=\"0\"/>",
        " causality=\"local\"><Real/>",
        1,
    );
    let problems = ModelDescription::parse(&calculated_state).unwrap().lint();
    assert!(problems[0].contains("must list {der(x), x, y} but lists {}"), "{problems:?}");
    let listed = calculated_state.replacen(
        "</Derivatives>",
        "</Derivatives><InitialUnknowns><Unknown index=\"3\"/><Unknown index=\"5\"/><Unknown index=\"6\"/></InitialUnknowns>",
        1,
    );
    let problems = ModelDescription::parse(&listed).unwrap().lint();
    assert!(problems.is_empty(), "{problems:?}");
}

#[test]
fn a_variable_without_a_unit_has_its_declared_type_s() {
    let typed = MINIMAL
        .replacen(
            "</UnitDefinitions>",
            "</UnitDefinitions>\n  <TypeDefinitions><SimpleType name=\"Length\"><Real unit=\"m\"/></SimpleType></TypeDefinitions>",
            1,
        )
        .replacen("<Real start=\"0\"/>", "<Real start=\"0\" declaredType=\"Length\"/>", 1);
    let md = ModelDescription::parse(&typed).unwrap();
    assert_eq!(md.variable("u").unwrap().unit.as_deref(), Some("m"));
    assert_eq!(md.variable("k").unwrap().unit.as_deref(), Some("m"), "its own unit");
}

#[test]
fn consistency_rules_beyond_the_usual_checkers_are_reported() {
    assert!(ModelDescription::parse(MINIMAL).unwrap().consistency().is_empty(), "MINIMAL is consistent");
    let inconsistent = MINIMAL
        // A second settable variable on k's value reference, with another unit.
        .replacen(
            "  </ModelVariables>",
            "    <ScalarVariable name=\"k2\" valueReference=\"0\" causality=\"parameter\" variability=\"fixed\"><Real start=\"2\"/></ScalarVariable>\n  </ModelVariables>",
            1,
        )
        .replacen(
            "</UnitDefinitions>",
            "<Unit name=\"m\"><BaseUnit m=\"1\"/></Unit></UnitDefinitions>\n  \
             <TypeDefinitions><SimpleType name=\"Positive\"><Real min=\"0\"/></SimpleType></TypeDefinitions>",
            1,
        )
        .replacen("<Real start=\"1.5\" unit=\"m\" min=\"0\"/>", "<Real start=\"1.5\" unit=\"m\" min=\"-1\" declaredType=\"Positive\"/>", 1)
        .replacen("<ModelVariables>", "<DefaultExperiment startTime=\"0\" stopTime=\"1\" stepSize=\"2\"/>\n  <ModelVariables>", 1)
        .replacen("guid=\"{1}\"", "guid=\"{1}\" numberOfEventIndicators=\"2\"", 1);
    let problems = ModelDescription::parse(&inconsistent).unwrap().consistency().join("\n");
    for expected in [
        "alias set {k, k2} (Real vr 0): more than one settable variable",
        "alias set {k, k2} (Real vr 0): more than one unit",
        "unit 'm' is defined twice",
        "DefaultExperiment stepSize 2 is not shorter than stopTime - startTime = 1",
        "variable 'k': its range leaves its declaredType 'Positive''s [0, inf]",
    ] {
        assert!(problems.contains(expected), "'{expected}' missing from:\n{problems}");
    }
    // Only InitialUnknowns has an order (2.2.8); the exporter orders the others.
    let swapped = MINIMAL.replacen(
        "<Outputs><Unknown index=\"3\" dependencies=\"2\"/></Outputs>",
        "<Outputs><Unknown index=\"3\" dependencies=\"2\"/><Unknown index=\"2\"/></Outputs>\n    \
         <InitialUnknowns><Unknown index=\"3\"/><Unknown index=\"1\"/></InitialUnknowns>",
        1,
    );
    let order = ModelDescription::parse_with(&swapped, Validation::Lenient).unwrap().0.consistency().join("\n");
    assert!(order.contains("InitialUnknowns is not sorted") && !order.contains("Outputs is not sorted"), "{order}");
    // "For Co-Simulation, this value is ignored" (2.2.1): no finding.
    assert!(!problems.contains("numberOfEventIndicators"), "{problems}");
}

#[test]
fn the_shipped_fmi3_model_descriptions_read_as_the_fmi2_ones_do() {
    for name in ["RigidFlexManipulator3D", "AILCController"] {
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../modelDescription");
        let two = ModelDescription::read(Path::new(&format!("{root}/{name}.xml"))).unwrap();
        let three = ModelDescription::read(Path::new(&format!("{root}/fmi3/{name}.xml"))).unwrap();
        assert!(three.is_fmi3() && !two.is_fmi3());
        assert_eq!(three.guid, two.guid, "the instantiationToken is the GUID");
        // FMI 3.0 adds the independent variable; every other variable is the 2.0 one.
        let time = &three.variables[0];
        assert_eq!((time.name.as_str(), time.causality), ("time", Causality::Independent));
        for (a, b) in two.variables.iter().zip(&three.variables[1..]) {
            assert_eq!(
                (&a.name, a.value_reference, a.ty, a.causality, a.variability),
                (&b.name, b.value_reference, b.ty, b.causality, b.variability)
            );
            assert_eq!(
                (&a.start, &a.unit, a.min, a.max, a.nominal),
                (&b.start, &b.unit, b.min, b.max, b.nominal),
                "{}",
                a.name
            );
            // Positions shift by the one variable in front; derivative and ModelStructure follow.
            assert_eq!(a.derivative.map(|i| i + 1), b.derivative, "{}", a.name);
        }
        for (x, y) in [
            (&two.outputs, &three.outputs),
            (&two.derivatives, &three.derivatives),
            (&two.initial_unknowns, &three.initial_unknowns),
        ] {
            assert_eq!(x.len(), y.len());
            for (u, w) in x.iter().zip(y) {
                assert_eq!(u.index + 1, w.index);
                assert_eq!(
                    u.dependencies.as_ref().map(|d| d.iter().map(|i| i + 1).collect::<Vec<_>>()),
                    w.dependencies
                );
            }
        }
        assert!(three.co_simulation.as_ref().unwrap().can_get_and_set_fmu_state);
        assert_eq!(three.number_of_event_indicators, Some(0));
        assert_eq!(two.model_exchange.is_some(), three.model_exchange.is_some());
    }
}

const FMI3: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{3}">
  <CoSimulation modelIdentifier="M" canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="7" causality="independent" variability="continuous"/>
    <UInt64 name="n" valueReference="3" causality="structuralParameter" variability="fixed" start="4"/>
    <Float32 name="a" valueReference="5" causality="output" variability="continuous">
      <Dimension valueReference="3"/>
      <Alias name="b" description="another name"/>
    </Float32>
    <String name="s" valueReference="9" causality="parameter" variability="fixed"><Start value="x"/></String>
    <Binary name="bin" valueReference="10" causality="input"><Start value="0aff"/></Binary>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="10"/>
    <InitialUnknown valueReference="5" dependencies="3"/>
  </ModelStructure>
</fmiModelDescription>
"#;

#[test]
fn fmi3_types_arrays_aliases_and_value_references_are_read() {
    let md = ModelDescription::parse(FMI3).unwrap();
    let types: Vec<(&str, Type)> = md.variables.iter().map(|v| (v.name.as_str(), v.ty)).collect();
    assert_eq!(
        types,
        [
            ("time", Type::Real),
            ("n", Type::UInt64),
            ("a", Type::Float32),
            ("b", Type::Float32),
            ("s", Type::String),
            ("bin", Type::Binary)
        ]
    );
    let a = md.variable("a").unwrap();
    assert_eq!(a.dimensions, [fmi_import::description::Dimension { start: None, value_reference: Some(3) }]);
    let b = md.variable("b").unwrap();
    assert!(b.alias && b.value_reference == 5 && b.description.as_deref() == Some("another name"));
    assert_eq!(md.variable("s").unwrap().start, Some(Value::String("x".into())));
    assert_eq!(md.variable("n").unwrap().variability, Variability::Fixed);
    assert_eq!(md.variable("n").unwrap().start, Some(Value::Other("4".into())));
    assert_eq!(md.variable("bin").unwrap().start, Some(Value::Other("0aff".into())));
    // Dependencies by value reference become positions (1-based), as in FMI 2.0.
    assert_eq!((md.outputs[0].index, md.outputs[0].dependencies.clone()), (3, Some(vec![6])));
    assert_eq!(md.initial_unknowns[0].dependencies, Some(vec![2]));
    assert_eq!(md.co_simulation.unwrap().fixed_internal_step_size, Some(0.01));
}

/// What other exporters write that FMI 3.0 does not have, read and listed (Lenient), or
/// refused (Strict): a String's start as an attribute (Dymola 2023x), and an array with
/// a number of start values that is neither one nor one per element.
#[test]
fn fmi3_string_start_attributes_and_array_start_counts_are_listed() {
    let xml = FMI3.replace(
        r#"<String name="s" valueReference="9" causality="parameter" variability="fixed"><Start value="x"/></String>"#,
        r#"<String name="s" valueReference="9" causality="parameter" variability="fixed" start="Hello World!"/>"#,
    );
    let (md, waived) = ModelDescription::parse_with(&xml, Validation::Lenient).unwrap();
    assert_eq!(md.variable("s").unwrap().start, Some(Value::String("Hello World!".into())));
    assert!(waived.iter().any(|w| w.contains("'s': a String's start is given as an attribute")), "{waived:?}");
    assert!(ModelDescription::parse(&xml).is_err());
    let arrays = FMI3.replace(
        r#"causality="output" variability="continuous">"#,
        r#"causality="output" variability="continuous" initial="exact" start="1 2">"#,
    );
    let (_, waived) = ModelDescription::parse_with(&arrays, Validation::Lenient).unwrap();
    assert!(waived.iter().any(|w| w.contains("'a': 2 start values for an array of 4")), "{waived:?}");
    for fine in ["1", "1 2 3 4"] {
        let xml = FMI3.replace(
            r#"causality="output" variability="continuous">"#,
            &format!(r#"causality="output" variability="continuous" initial="exact" start="{fine}">"#),
        );
        assert!(ModelDescription::parse(&xml).is_ok(), "{fine}: {:?}", ModelDescription::parse(&xml).err());
    }
}

/// An array state and an array of event indicators count their elements, sized by the
/// structural parameter's start (what fmi3GetNumberOfContinuousStates must then say).
#[test]
fn fmi3_array_states_and_indicators_count_their_elements() {
    let xml = FMI3
        .replace(
            "<Binary name",
            "<Float64 name=\"x\" valueReference=\"11\" causality=\"local\"><Dimension valueReference=\"3\"/></Float64>\n    \
             <Float64 name=\"der(x)\" valueReference=\"12\" causality=\"local\" derivative=\"11\"><Dimension valueReference=\"3\"/></Float64>\n    \
             <Float64 name=\"z\" valueReference=\"13\" causality=\"local\"><Dimension start=\"2\"/><Dimension start=\"3\"/></Float64>\n    \
             <Binary name",
        )
        .replace(
            "<InitialUnknown",
            "<ContinuousStateDerivative valueReference=\"12\"/>\n    <EventIndicator valueReference=\"13\"/>\n    <InitialUnknown",
        );
    let md = ModelDescription::parse(&xml).unwrap();
    assert_eq!(md.derivatives.len(), 1);
    assert_eq!(md.continuous_states(), Some(4), "n = 4 elements of der(x)");
    assert_eq!(md.number_of_event_indicators, Some(6), "z is 2 × 3");
    assert_eq!(md.elements(md.variable("time").unwrap()), Some(1));
    // A size the description cannot tell: a dimension naming no variable.
    let mut unsized_ = md.variable("z").unwrap().clone();
    unsized_.dimensions[0] = fmi_import::description::Dimension { start: None, value_reference: Some(99) };
    assert_eq!(md.elements(&unsized_), None);
}

#[test]
fn fmi3_rules_refuse_with_the_line() {
    let cases = [
        (
            FMI3.replace("causality=\"independent\"", "causality=\"local\""),
            "exactly one variable with causality=\"independent\"",
        ),
        (FMI3.replace("valueReference=\"9\"", "valueReference=\"5\""), "valueReference 5 is also 'a's"),
        (
            FMI3.replace("<Dimension valueReference=\"3\"/>", "<Dimension valueReference=\"9\"/>"),
            ":7: variable 'a': a <Dimension> needs",
        ),
        (
            FMI3.replace("<Output valueReference=\"5\"", "<Output valueReference=\"6\""),
            ":15: ModelStructure/Output: valueReference 6 names no variable",
        ),
        (FMI3.replace("<Float32 name=\"a\"", "<Float128 name=\"a\""), ":7: <Float128> is not an FMI 3.0 variable type"),
        (FMI3.replace("fmiVersion=\"3.0\"", "fmiVersion=\"4.0\""), "this importer reads FMI 2.0 and 3.0"),
    ];
    for (text, expected) in cases {
        let error = ModelDescription::parse(&text).unwrap_err().to_string();
        assert!(error.contains(expected), "{error}\nexpected: {expected}");
    }
    let two = MINIMAL.replace("causality=\"parameter\"", "causality=\"structuralParameter\"");
    assert!(ModelDescription::parse(&two).unwrap_err().to_string().contains("FMI 3.0's, not 2.0's"));
}

#[test]
fn enumeration_items_are_read_by_type_and_items_without_a_value_left_out() {
    let types = r#"<TypeDefinitions>
    <SimpleType name="Gear"><Enumeration><Item name="low" value="1"/><Item name="high" value="2"/></Enumeration></SimpleType>
    <SimpleType name="Loose"><Enumeration><Item name="a"/><Item name="b" value="x"/><Item name="c" value="-3"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>"#;
    let md = ModelDescription::parse(&MINIMAL.replacen("<ModelVariables>", types, 1)).unwrap();
    assert_eq!(md.type_items["Gear"], [("low".to_string(), 1), ("high".to_string(), 2)]);
    assert_eq!(md.type_items["Loose"], [("c".to_string(), -3)]);
    // FMI 3.0: the type is the element.
    let fmi3 = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{1}">
  <CoSimulation modelIdentifier="M"/>
  <TypeDefinitions><EnumerationType name="Option"><Item name="Option 1" value="1"/><Item name="Option 2" value="2"/></EnumerationType></TypeDefinitions>
  <ModelVariables><Float64 name="time" valueReference="0" causality="independent" variability="continuous"/></ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
"#;
    let md = ModelDescription::parse(fmi3).unwrap();
    assert_eq!(md.type_items["Option"], [("Option 1".to_string(), 1), ("Option 2".to_string(), 2)]);
}
