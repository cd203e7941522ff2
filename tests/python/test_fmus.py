"""The FMUs in fmpy, the FMI master people already use: validation, each FMU alone,
the closed loop as a plain fmpy trial loop against cosim's per-trial table, and
independent instances on threads. Run by `cargo xtask test` in a venv it creates."""

import csv
import math
import os
import subprocess
import tempfile
import threading

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FMU_DIR = os.environ.get("COSIM_FMU_DIR", os.path.join(ROOT, "target", "fmu"))
PLANT = os.path.join(FMU_DIR, "RigidFlexManipulator3D.fmu")
CTRL = os.path.join(FMU_DIR, "AILCController.fmu")
# The same FMUs as FMI 3.0 archives.
PLANT3 = os.path.join(FMU_DIR, "fmi3", "RigidFlexManipulator3D.fmu")
CTRL3 = os.path.join(FMU_DIR, "fmi3", "AILCController.fmu")
COSIM = os.environ.get("COSIM_BIN", os.path.join(ROOT, "target", "release", "cosim"))


def test_fmpy_validate_reports_nothing():
    for fmu in (PLANT, CTRL):
        assert validate_fmu(fmu) == [], fmu


def test_plant_alone_with_an_input_table():
    signals = np.array([(0.0, 1.0, 0.0, 0.0), (1.0, 1.0, 0.0, 0.0)],
                       dtype=[("time", float), ("tau1", float), ("tau2", float), ("tau3", float)])
    result = simulate_fmu(PLANT, stop_time=1.0, output_interval=1e-3, input=signals,
                          start_values={"saturation": False}, output=["theta1", "theta2", "energy", "w_tip"])
    assert len(result) == 1001
    for name in ("theta1", "theta2", "energy", "w_tip"):
        assert np.all(np.isfinite(result[name]))
    # Starting at rest with no gravity, the energy is the work of the constant torque.
    assert abs(result["energy"][-1] - 1.0 * result["theta1"][-1]) < 1e-6 * abs(result["energy"][-1])
    assert result["theta1"][-1] > 0.5


def test_controller_alone_gives_the_first_trial_law():
    result = simulate_fmu(CTRL, stop_time=0.1, output_interval=1e-3, output=["tau1", "tau2", "tau3", "trial"])
    # θ = 0, θ̇ = 0, θd = (0.1, 0.4, 0): τ0 = −kp·e with no memory.
    assert np.allclose(result["tau1"], 110 * 0.1) and np.allclose(result["tau2"], 80 * 0.4)
    assert np.all(result["tau3"] == 0.0) and np.all(result["trial"] == 1)


def disturbance(i, t):
    pi = math.pi
    return [0.24 * (0.3 * math.sin(pi * t)) + math.cos(5 * pi * t),
            0.32 * (0.5 * math.sin(pi * t)) + math.cos(2 * pi * t),
            0.28 * (0.3 * math.sin(pi * t)) + math.cos(4 * pi * t)][i]


class Fmi3AsFmi2:
    """An FMU3Slave under the FMU2Slave calls the campaign makes: the same loop drives
    either version, so their rows compare call for call."""

    def __init__(self, fmu):
        self.fmu = fmu
        self.experiment = {}

    def setupExperiment(self, startTime, stopTime):
        self.experiment = {"startTime": startTime, "stopTime": stopTime}

    def enterInitializationMode(self):
        self.fmu.enterInitializationMode(**self.experiment)

    def getReal(self, vr):
        return self.fmu.getFloat64(vr)

    def setReal(self, vr, values):
        self.fmu.setFloat64(vr, values)

    def doStep(self, t, h):
        event, terminate, early, last = self.fmu.doStep(t, h)
        assert not (event or terminate or early) and last == t + h

    def __getattr__(self, name):
        return getattr(self.fmu, name)


def slave(path, name):
    md = read_model_description(path)
    kind = FMU2Slave if md.fmiVersion == "2.0" else FMU3Slave
    fmu = kind(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
               instanceName=name)
    return fmu if kind is FMU2Slave else Fmi3AsFmi2(fmu), {v.name: v.valueReference for v in md.modelVariables}


def fmpy_campaign(trials, stop, step, memory_file, decimation=4, options=None, fmus=(PLANT, CTRL)):
    """The paper's loop, as examples/paper.lua runs it, with plain fmpy calls;
    `options` are controller parameters (Reals) set before each trial; `fmus` the
    plant's and controller's archives (FMI 2.0 or 3.0)."""
    plant, pv = slave(fmus[0], "plant")
    ctrl, cv = slave(fmus[1], "ctrl")
    plant.instantiate()
    ctrl.instantiate()
    measured = [pv[n] for n in ("theta1", "theta2", "theta3", "dtheta1", "dtheta2", "dtheta3")]
    ctrl_in = [cv[n] for n in ("theta1", "theta2", "theta3", "dtheta1", "dtheta2", "dtheta3")]
    tau_out, tau_in = [cv[f"tau{i}"] for i in (1, 2, 3)], [pv[f"tau{i}"] for i in (1, 2, 3)]
    d_in = [pv[f"d{i}"] for i in (1, 2, 3)]
    errors = [cv[f"e{i}"] for i in (1, 2, 3)]
    table = []
    for k in range(trials):
        if k > 0:
            plant.reset()
            ctrl.reset()
        plant.setBoolean([pv["saturation"]], [False])
        ctrl.setReal([cv["theta_d1"], cv["theta_d2"], cv["theta_d3"]], [0.1, 0.4, 0.0])
        ctrl.setBoolean([cv["learning"]], [True])
        ctrl.setString([cv["memory_file"]], [memory_file])
        for name, value in (options or {}).items():
            ctrl.setReal([cv[name]], [value])
        for fmu in (plant, ctrl):
            fmu.setupExperiment(startTime=0.0, stopTime=stop)
            fmu.enterInitializationMode()

        def exchange(t):
            ctrl.setReal(ctrl_in, plant.getReal(measured))
            plant.setReal(tau_in, ctrl.getReal(tau_out))
            plant.setReal(d_in, [disturbance(i, t) for i in range(3)])

        exchange(0.0)
        ctrl.exitInitializationMode()
        plant.exitInitializationMode()
        exchange(0.0)
        rows = []

        def record():
            rows.append(ctrl.getReal(errors) + ctrl.getReal(tau_out) + plant.getReal([pv["w_tip"]]))

        record()
        steps = round(stop / step)
        for i in range(steps):
            t = 0.0 + i * step
            h = stop - t if i + 1 == steps else step
            ctrl.doStep(t, h)
            plant.doStep(t, h)
            exchange(stop if i + 1 == steps else 0.0 + (i + 1) * step)
            if (i + 1) % decimation == 0 or i + 1 == steps:
                record()
        ctrl.terminate()
        plant.terminate()
        r = np.array(rows)
        row = {}
        for i in range(3):
            row[f"max_e{i + 1}"] = np.max(np.abs(r[:, i]))
            row[f"rms_e{i + 1}"] = math.sqrt(sum(x * x for x in r[:, i]) / len(r))
            row[f"final_e{i + 1}"] = abs(r[-1, i])
            row[f"max_tau{i + 1}"] = np.max(np.abs(r[:, 3 + i]))
        row["max_w_tip"] = np.max(np.abs(r[:, 6]))
        table.append(row)
    plant.freeInstance()
    ctrl.freeInstance()
    return table


def test_a_plain_fmpy_loop_reproduces_cosims_per_trial_table():
    with tempfile.TemporaryDirectory() as out:
        env = dict(os.environ, COSIM_FMU_DIR=FMU_DIR)
        subprocess.run([COSIM, "--output", out, os.path.join(ROOT, "examples", "paper.lua"), "3", "0.5"],
                       check=True, env=env, cwd=ROOT, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "summary.csv")) as f:
            cosim_table = [row for row in csv.DictReader(f) if row["trial"] != "0"]
        fmpy_table = fmpy_campaign(3, 0.5, 2.5e-4, os.path.join(out, "fmpy-memory.csv"))
    assert len(cosim_table) == len(fmpy_table) == 3
    for ours, theirs in zip(cosim_table, fmpy_table):
        for key, value in theirs.items():
            assert abs(float(ours[key]) - value) <= 1e-9 * max(1.0, abs(value)), (ours["trial"], key, ours[key], value)
    # The learning changed the second trial.
    assert fmpy_table[0]["max_w_tip"] != fmpy_table[1]["max_w_tip"]


def test_the_new_learning_laws_in_fmpy_reproduce_cosims_per_trial_table():
    # examples/goal.lua's ways: reference shaping; PD-type learning with the Q-filter.
    ways = {"shaping": {"reference_rise_time": 2.0},
            "PD-type + Q-filter": {"gamma_p1": 300.0, "gamma_p2": 300.0, "gamma_p3": 300.0, "q_filter_cutoff": 20.0}}
    with tempfile.TemporaryDirectory() as out:
        env = dict(os.environ, COSIM_FMU_DIR=FMU_DIR)
        subprocess.run([COSIM, "--output", out, os.path.join(ROOT, "examples", "goal.lua"), "3", "0.5"],
                       check=True, env=env, cwd=ROOT, stdout=subprocess.DEVNULL)
        with open(os.path.join(out, "goal_trials.csv")) as f:
            rows = list(csv.DictReader(f))
        for way, options in ways.items():
            ours = [r for r in rows if r["way"] == way]
            theirs = fmpy_campaign(3, 0.5, 2.5e-4, os.path.join(out, f"fmpy-{len(way)}.csv"), decimation=1, options=options)
            assert len(ours) == len(theirs) == 3
            for o, t in zip(ours, theirs):
                for i in (1, 2, 3):
                    value = t[f"rms_e{i}"]
                    assert abs(float(o[f"rms_e{i}"]) - value) <= 1e-9 * max(1.0, abs(value)), (way, o["trial"], i)
                peak = max(t[f"max_tau{i}"] for i in (1, 2, 3))
                assert abs(float(o["max_tau"]) - peak) <= 1e-9 * max(1.0, peak), (way, o["trial"])
            assert theirs[0]["rms_e2"] != theirs[2]["rms_e2"], "learning changed the trials"


def run_plant(results, k):
    plant, pv = slave(PLANT, f"thread{k}")
    plant.instantiate()
    plant.setupExperiment(startTime=0.0)
    plant.enterInitializationMode()
    plant.exitInitializationMode()
    out = []
    for i in range(2000):
        t = i * 2.5e-4
        plant.setReal([pv["tau1"], pv["tau2"]], [math.sin(7 * t), 0.5])
        plant.doStep(t, 2.5e-4)
        out.append(plant.getReal([pv["theta1"], pv["w_tip"]]))
    plant.terminate()
    plant.freeInstance()
    results[k] = out


def test_instances_on_threads_are_independent_and_identical():
    results = {}
    threads = [threading.Thread(target=run_plant, args=(results, k)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 4 and all(results[k] == results[0] for k in range(4))
