"""fmpy's container FMU of plant + controller (sequential doStep) runs and gives the
same trajectory as cosim's default (same-instant) stepping of the two FMUs."""

import csv
import json
import os
import subprocess
import tempfile
from pathlib import Path

import fmpy.container_fmu.cli as container_cli
from fmpy import read_model_description, simulate_fmu
from fmpy.container_fmu.config import Component, Configuration, Connection
from fmpy.model_description import CoSimulation, DefaultExperiment, ModelDescription, ModelVariable

ROOT = Path(__file__).resolve().parents[2]
FMU_DIR = Path(os.environ.get("COSIM_FMU_DIR", ROOT / "target" / "fmu"))
COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
OUTPUTS = [("plant", "theta1"), ("plant", "theta2"), ("plant", "w_tip"), ("ctrl", "tau1")]

SCRIPT = """
local sys = cosim.system{ stop = 0.5, step = 2.5e-4 }
sys:add("plant", arg[1] .. "/RigidFlexManipulator3D.fmu")
sys:add("ctrl", arg[1] .. "/AILCController.fmu")
for i = 1, 3 do
  sys:connect("plant.theta" .. i, "ctrl.theta" .. i)
  sys:connect("plant.dtheta" .. i, "ctrl.dtheta" .. i)
  sys:connect("ctrl.tau" .. i, "plant.tau" .. i)
end
sys:record("plant.theta1", "plant.theta2", "plant.w_tip", "ctrl.tau1")
sys:run():csv("loop.csv")
"""


def write_configuration_with_fmi2_types(config, filename):
    # fmpy 0.3.32 writes connection types as "Real"; its container binary wants "Float64".
    original_write_configuration(config, filename)
    with open(filename) as f:
        data = json.load(f)
    for c in data["connections"]:
        c["variableType"] = {"Real": "Float64", "Integer": "Int32"}.get(c["variableType"], c["variableType"])
    with open(filename, "w") as f:
        json.dump(data, f, indent=2)


original_write_configuration = container_cli.write_configuration


def build_container(folder):
    components = {}
    variables = {}
    for name, file in (("plant", "RigidFlexManipulator3D.fmu"), ("ctrl", "AILCController.fmu")):
        md = read_model_description(FMU_DIR / file)
        components[name] = Component(name=name, filename=FMU_DIR / file, modelDescription=md)
        variables[name] = {v.name: v for v in md.modelVariables}
    md = ModelDescription()
    md.fmiVersion = "2.0"
    md.modelName = "PlantAndController"
    md.guid = md.instantiationToken = "{6b1f3c2e-0000-4000-8000-00000000c0de}"
    md.coSimulation = CoSimulation()
    md.coSimulation.modelIdentifier = "container_fmu"
    md.coSimulation.fixedInternalStepSize = 2.5e-4
    md.defaultExperiment = DefaultExperiment()
    # The container's value reference 0 is time; mapped variables start at 1.
    md.modelVariables.append(ModelVariable(name="time", causality="independent", valueReference=0, type="Real",
                                           variability="continuous"))
    mappings = {}
    for component, name in OUTPUTS:
        source = variables[component][name]
        v = ModelVariable(name=f"{component}_{name}", causality="output", valueReference=0, type="Real",
                          variability="continuous")
        md.modelVariables.append(v)
        mappings[v] = [(components[component], source)]
    connections = []
    for i in (1, 2, 3):
        for a, b, out, inp in (("plant", "ctrl", f"theta{i}", f"theta{i}"), ("plant", "ctrl", f"dtheta{i}", f"dtheta{i}"),
                               ("ctrl", "plant", f"tau{i}", f"tau{i}")):
            connections.append(Connection(components[a], [variables[a][out]], components[b], [variables[b][inp]]))
    config = Configuration(parallelDoStep=False, modelDescription=md, components=list(components.values()),
                           connections=connections, variableMappings=mappings)
    container_cli.write_configuration = write_configuration_with_fmi2_types
    unzipdir = Path(folder) / "unzipped"
    unzipdir.mkdir()
    filename = Path(folder) / "PlantAndController.fmu"
    container_cli.create_container_fmu(config, unzipdir, filename)
    return filename


def test_the_container_fmu_matches_cosim():
    with tempfile.TemporaryDirectory() as folder:
        container = build_container(folder)
        result = simulate_fmu(str(container), stop_time=0.5, step_size=2.5e-4, output_interval=2.5e-4)
        script = Path(folder) / "loop.lua"
        script.write_text(SCRIPT)
        subprocess.run([COSIM, "--output", str(Path(folder) / "out"), str(script), str(FMU_DIR)], check=True)
        with open(Path(folder) / "out" / "loop.csv") as f:
            ours = list(csv.DictReader(f))
    assert len(result) == len(ours) == 2001
    # Every instant agrees, the controller's feedthrough command included: fmpy's
    # sequential container and cosim both hand it to the plant without delay.
    for row, mine in zip(result, ours):
        for component, name in OUTPUTS:
            assert abs(row[f"{component}_{name}"] - float(mine[f"{component}.{name}"])) < 1e-12, (row["time"], name)
    assert abs(result["plant_theta2"][-1]) > 0.1
