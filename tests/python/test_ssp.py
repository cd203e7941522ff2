"""The paper's closed loop exported as SSP 1.0 (examples/ssp.lua) read by fmpy, the SSP
reader people already have: the archive validates against the SSP 1.0 schema, fmpy sees
the two components, the nine connections and the bound parameters cosim wrote, the
connectors carry the FMUs' units, fmpy's simulate_ssp runs it to the end, and `cosim
simulate` runs the same archive. Run by `cargo xtask test`."""

import json
import os
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd
from test_simulate import read_csv

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("COSIM_FMU_DIR", ROOT / "target" / "fmu"))
COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
T, H = 0.5, 2.5e-4
NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
SOURCES = {"plant": "resources/RigidFlexManipulator3D.fmu", "ctrl": "resources/AILCController.fmu"}
CONNECTIONS = {c for i in (1, 2, 3) for c in (("plant", f"theta{i}", "ctrl", f"theta{i}"),
                                               ("plant", f"dtheta{i}", "ctrl", f"dtheta{i}"),
                                               ("ctrl", f"tau{i}", "plant", f"tau{i}"))}
# The scenario's parameters: saturation off (the plant's default is on), learning on,
# the paper's set points.
BOUND = {"plant.saturation": ("Boolean", "false"), "ctrl.learning": ("Boolean", "true"),
         "ctrl.theta_d1": ("Real", "0.1"), "ctrl.theta_d2": ("Real", "0.4")}


@pytest.fixture(scope="module")
def ssp(tmp_path_factory):
    """The archive as the example writes it; the example also checks that the SSP it
    reads back runs bit for bit as the loop it wired."""
    out = tmp_path_factory.mktemp("ssp")
    run = subprocess.run([COSIM, "--output", str(out), "examples/ssp.lua", str(T)], cwd=ROOT, capture_output=True,
                         text=True, timeout=600, env={**os.environ, "COSIM_FMU_DIR": str(FMU_DIR)})
    assert run.returncode == 0, run.stdout + run.stderr
    assert "bit for bit" in run.stdout, run.stdout
    path = out / "paper_loop.ssp"
    assert path.is_file()
    return path


@pytest.fixture(scope="module")
def ssd(ssp):
    # validate=True checks SystemStructure.ssd and every referenced .ssv against fmpy's
    # copy of the SSP 1.0 schemas, and raises on the first invalid file.
    return read_ssd(str(ssp), validate=True)


@pytest.fixture(scope="module")
def unpacked(ssp, tmp_path_factory):
    folder = tmp_path_factory.mktemp("unpacked")
    with zipfile.ZipFile(ssp) as z:
        z.extractall(folder)
    return folder


@pytest.fixture(scope="module")
def descriptions(unpacked):
    """The modelDescriptions of the FMUs inside the archive, by component."""
    return {name: read_model_description(str(unpacked / source)) for name, source in SOURCES.items()}


@pytest.fixture(scope="module")
def fmpy_result(ssp):
    return simulate_ssp(str(ssp), stop_time=T, step_size=H)


@pytest.fixture(scope="module")
def cosim_rows(ssp, tmp_path_factory):
    out = tmp_path_factory.mktemp("simulate") / "x.csv"
    run = subprocess.run([COSIM, "simulate", str(ssp), "--stop", str(T), "--step", str(H), "--output", str(out)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    return read_csv(out)


def test_the_archive_holds_the_ssd_the_parameters_and_both_fmus(ssp):
    with zipfile.ZipFile(ssp) as z:
        assert z.testzip() is None
        names = set(z.namelist())
    assert names == {"SystemStructure.ssd", "resources/parameters.ssv", *SOURCES.values()}, names


def test_fmpy_reads_the_two_components(ssd):
    assert ssd.version == "1.0"
    components = {e.name: e for e in ssd.system.elements}
    assert {name: c.source for name, c in components.items()} == SOURCES
    assert {c.type for c in components.values()} == {"application/x-fmu-sharedlibrary"}


def test_fmpy_reads_exactly_the_nine_connections(ssd):
    connections = [(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections]
    assert len(connections) == 9 and set(connections) == CONNECTIONS, connections
    assert not any(hasattr(c, "linearTransformation") for c in ssd.system.connections), "no unit conversions"


def test_fmpy_reads_the_bound_parameters_as_cosim_wrote_them(ssp, ssd, descriptions):
    # One binding on the system, names prefixed by their component.
    bindings = ssd.system.parameterBindings
    assert [(b.source, b.prefix) for b in bindings] == [("resources/parameters.ssv", None)], bindings
    assert not any(e.parameterBindings for e in ssd.system.elements)
    [parameter_set] = bindings[0].parameterValues
    fmpy_view = [(p.name, p.type, p.value) for p in parameter_set.parameters]

    # The same file read independently of fmpy.
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("resources/parameters.ssv"))
    assert root.tag == f"{{{NS['ssv']}}}ParameterSet" and root.get("version") == "1.0"
    xml_view = []
    for p in root.findall("ssv:Parameters/ssv:Parameter", NS):
        [value] = list(p)
        xml_view.append((p.get("name"), value.tag.split("}")[1], value.get("value")))
    assert fmpy_view == xml_view

    bound = {name: (kind, value) for name, kind, value in xml_view}
    assert len(bound) == len(xml_view), "no name bound twice"
    for name, expected in BOUND.items():
        assert bound.get(name) == expected, (name, bound.get(name))
    # Every bound name is a variable of its component's FMU, of the type the .ssv says.
    for name, (kind, _) in bound.items():
        component, variable = name.split(".", 1)
        variables = {v.name: v for v in descriptions[component].modelVariables}
        assert variable in variables and variables[variable].type == kind, name


def test_the_connectors_carry_the_fmus_units_kinds_and_types(ssp, ssd, descriptions):
    # fmpy's Connector holds name and kind only (fmpy.ssp.ssd.get_connectors reads no
    # type or unit), so the type and unit come from the SSD's XML; the names and kinds
    # fmpy reads must be the XML's.
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    fmpy_components = {e.name: e for e in ssd.system.elements}
    for element in root.findall("ssd:System/ssd:Elements/ssd:Component", NS):
        name = element.get("name")
        variables = {v.name: v for v in descriptions[name].modelVariables}
        xml_connectors = element.findall("ssd:Connectors/ssd:Connector", NS)
        assert [(c.name, c.kind) for c in fmpy_components[name].connectors] == \
            [(c.get("name"), c.get("kind")) for c in xml_connectors]
        for connector in xml_connectors:
            v = variables[connector.get("name")]
            [kind] = list(connector)
            unit = v.unit or (v.declaredType.unit if v.declaredType is not None else None)
            assert (connector.get("kind"), kind.tag.split("}")[1], kind.get("unit")) == \
                (v.causality, v.type, unit), (name, v.name)
    # The SSD's unit definitions, which fmpy does read, are the FMUs' for the same name.
    used = {c.get("unit") for c in root.iter(f"{{{NS['ssc']}}}Real")} - {None}
    assert {u.name for u in ssd.units} == used
    fmu_units = {u.name: u.baseUnit for md in descriptions.values() for u in md.unitDefinitions}
    for u in ssd.units:
        base = fmu_units[u.name]
        assert [getattr(u, k) for k in ("kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset")] == \
            [getattr(base, k) for k in ("kg", "m", "s", "A", "K", "mol", "cd", "rad", "factor", "offset")], u


def test_fmpy_simulate_ssp_runs_to_the_end_with_finite_values(ssd, fmpy_result):
    # fmpy records every connector, named component.connector, one row per step stamped
    # with the step's start time.
    expected = ["time"] + [f"{e.name}.{c.name}" for e in ssd.system.elements for c in e.connectors]
    assert list(fmpy_result.dtype.names) == expected
    time = fmpy_result["time"]
    assert time[0] == 0.0 and np.allclose(np.diff(time), H, rtol=0, atol=1e-12)
    assert len(fmpy_result) >= round(T / H) and time[-1] >= T - H - 1e-9, (len(fmpy_result), time[-1])
    for name in expected:
        assert np.all(np.isfinite(fmpy_result[name].astype(float))), name


def test_fmpy_simulate_ssp_runs_the_paper_loop(fmpy_result, cosim_rows):
    """fmpy 0.3.32's simulate_ssp applies none of the SSD's ParameterBindings (the set
    points are the controller's start values, equal to the bound ones; plant.saturation
    stays at its start, true) and exchanges values one step late: the arm moves as
    cosim's does, to within 1e-3 rad at 0.5 s. (cosim exports no connector for a set
    input: fmpy's reader would feed it from another connection's source.)"""
    names, values = cosim_rows
    theta2 = values[:, names.index("plant.theta2")]
    assert np.ptp(fmpy_result["plant.theta2"]) > 0.1
    assert abs(fmpy_result["plant.theta2"][-1] - theta2[-1]) < 1e-3


def test_cosim_simulate_runs_the_ssp_with_component_variable_columns(ssd, cosim_rows):
    names, values = cosim_rows
    # Every output connector, in the SSD's order, named component.variable.
    outputs = [f"{e.name}.{c.name}" for e in ssd.system.elements for c in e.connectors if c.kind == "output"]
    assert names == ["time", *outputs], names
    assert names[1:4] == ["plant.theta1", "plant.theta2", "plant.theta3"]
    assert values.shape == (round(T / H) + 1, len(names))
    assert np.all(np.isfinite(values))
    assert values[0, 0] == 0.0 and abs(values[-1, 0] - T) < 1e-12
    # The bound set points reach the controller: τ(0) = kp·θd with the arm at rest.
    assert values[0, names.index("ctrl.tau1")] == pytest.approx(110 * 0.1, abs=1e-12)
    assert values[0, names.index("ctrl.tau2")] == pytest.approx(80 * 0.4, abs=1e-12)
    assert np.ptp(values[:, names.index("plant.theta2")]) > 0.1, "the arm moves"


def describe(path):
    run = subprocess.run([COSIM, "describe", str(path)], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    return json.loads(run.stdout)


def as_ssv_text(value):
    """A value of cosim's JSON as an .ssv writes it."""
    return ("true" if value else "false") if isinstance(value, bool) else repr(value)


def test_cosim_reads_what_fmpy_reads(ssp, ssd):
    """`cosim describe` (what cosim will run) against fmpy's read_ssd of the same file:
    components and sources, connectors' names and kinds, connections, bound values."""
    cosim = describe(ssp)
    fmpy_elements = {e.name: e for e in ssd.system.elements}
    assert {c["name"]: c["source"] for c in cosim["components"]} == {n: e.source for n, e in fmpy_elements.items()}
    for component in cosim["components"]:
        assert [(k["name"], k["causality"]) for k in component["connectors"]] == \
            [(k.name, k.kind) for k in fmpy_elements[component["name"]].connectors], component["name"]
        assert (component["fmi_version"], component["interface"]) == ("2.0", "Co-Simulation")
    fmpy_connections = {(f"{c.startElement}.{c.startConnector}", f"{c.endElement}.{c.endConnector}")
                        for c in ssd.system.connections}
    assert {(c["from"], c["to"]) for c in cosim["connections"]} == fmpy_connections
    assert len(cosim["connections"]) == 9 and all(c["transform"] is None for c in cosim["connections"])
    [parameter_set] = ssd.system.parameterBindings[0].parameterValues
    fmpy_values = {p.name: (p.type, p.value) for p in parameter_set.parameters}
    cosim_values = {v["name"]: (v["type"], v["value"]) for v in cosim["values"]}
    assert cosim_values.keys() == fmpy_values.keys()
    for name, (kind, value) in cosim_values.items():
        fmpy_kind, fmpy_value = fmpy_values[name]
        assert kind == fmpy_kind, name
        assert value == float(fmpy_value) if kind == "Real" else as_ssv_text(value) == fmpy_value, name
    # Units: fmpy keeps the SSD's unit definitions, not the connectors' units; every
    # unit a cosim connector carries is one of them.
    used = {k["unit"] for c in cosim["components"] for k in c["connectors"]} - {None}
    assert used and used == {u.name for u in ssd.units}
    assert (cosim["start"], cosim["stop"], cosim["step"]) == (0.0, T, H)


def test_cosim_reads_a_linear_transformation_of_a_schema_valid_ssd(ssp, tmp_path):
    """The exported SSD with a LinearTransformation on one connection, valid by fmpy's
    SSP 1.0 schema check. fmpy 0.3.32 looks for ssd:LinearTransformation where the
    schema has ssc:LinearTransformation, so it reads the connection without it; cosim's
    transformation is compared with the XML's attributes instead."""
    transformed = tmp_path / "transformed.ssp"
    connection = '<ssd:Connection startElement="ctrl" startConnector="tau2" endElement="plant" endConnector="tau2"/>'
    with zipfile.ZipFile(ssp) as source, zipfile.ZipFile(transformed, "w") as target:
        for entry in source.namelist():
            data = source.read(entry)
            if entry == "SystemStructure.ssd":
                text = data.decode()
                assert connection in text
                data = text.replace(connection, connection[:-2] + '><ssc:LinearTransformation factor="0.5" '
                                    'offset="-1.25"/></ssd:Connection>').encode()
            target.writestr(entry, data)
    fmpy_view = read_ssd(str(transformed), validate=True)
    assert len(fmpy_view.system.connections) == 9
    with zipfile.ZipFile(transformed) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    [xml_transformed] = root.iter(f"{{{NS['ssc']}}}LinearTransformation")
    cosim = describe(transformed)
    [cosim_transformed] = [c for c in cosim["connections"] if c["transform"] is not None]
    assert (cosim_transformed["from"], cosim_transformed["to"]) == ("ctrl.tau2", "plant.tau2")
    assert cosim_transformed["transform"] == {"factor": float(xml_transformed.get("factor")),
                                              "offset": float(xml_transformed.get("offset"))} \
        == {"factor": 0.5, "offset": -1.25}
