"""The plant as Model Exchange: fmpy integrates it with CVode and with its forward
Euler, against the Co-Simulation plant's converged run and against `cosim simulate
--interface me`. Run by `cargo xtask test`."""

import csv
import os
import subprocess
import tempfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from test_simulate import read_csv

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FMU_DIR = os.environ.get("COSIM_FMU_DIR", os.path.join(ROOT, "target", "fmu"))
PLANT = os.path.join(FMU_DIR, "RigidFlexManipulator3D.fmu")
COSIM = os.environ.get("COSIM_BIN", os.path.join(ROOT, "target", "release", "cosim"))
TORQUES = os.path.join(ROOT, "fmu", "rigid-flex-manipulator", "tests", "data", "torque_table.csv")
COMPARED = ["theta1", "theta2", "theta3", "w_tip"]


def torque_rows():
    with open(TORQUES, newline="") as f:
        rows = [line for line in f if not line.startswith("#")]
    table = list(csv.reader(rows))
    return np.array([[float(x) for x in row] for row in table[1:]])


def held_input(rows):
    """The table as fmpy input signals, each row held until the next: every time but the
    first appears twice, the value before the jump and the value after it, which fmpy
    reads as an input event (so its solver stops there and is restarted)."""
    points = [(rows[0][0], *rows[0][1:])]
    for before, after in zip(rows, rows[1:]):
        points.append((after[0], *before[1:]))
        points.append((after[0], *after[1:]))
    # No disturbances: zero columns, so every input has a signal.
    points = [(*p, 0.0, 0.0, 0.0) for p in points]
    names = ["time", "tau1", "tau2", "tau3", "d1", "d2", "d3"]
    return np.array(points, dtype=[(name, float) for name in names])


# The arm starts hanging (the torques swing it about a stable pose and spin the light
# forearm; started level, it also tumbles over the shoulder, a motion so sensitive that
# CVode's own error at rtol 1e-8 reaches 1e-5 rad).
START = {"g": 9.81, "theta1_0": -np.pi / 2}


def converged_co_simulation(n_modes, rows):
    """The Co-Simulation plant by RK4 in 10 µs sub-steps, each row held over its 1 ms."""
    md = read_model_description(PLANT)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(PLANT), modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="converged")
    fmu.instantiate()
    fmu.setReal([vr["g"], vr["theta1_0"], vr["max_step"]], [START["g"], START["theta1_0"], 1e-5])
    fmu.setInteger([vr["n_modes"]], [n_modes])
    fmu.setString([vr["integrator"]], ["rk4"])
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    compared = [vr[name] for name in COMPARED]
    out = [fmu.getReal(compared)]
    for i, row in enumerate(rows[:-1]):
        fmu.setReal([vr["tau1"], vr["tau2"], vr["tau3"]], list(row[1:]))
        fmu.doStep(i * 1e-3, 1e-3)
        out.append(fmu.getReal(compared))
    fmu.terminate()
    fmu.freeInstance()
    return np.array(out)


# With one mode the system is smooth enough for CVode's longest steps, and its error at
# rtol 1e-8 is 1.6e-6 rad on the forearm's spin (1.6e-7 at 1e-9, 1.5e-8 at 1e-10: the
# solver's, falling with its tolerance); 1e-9 keeps it under the bar.
@pytest.mark.parametrize("n_modes,rtol", [(1, 1e-9), (4, 1e-8), (8, 1e-8), (12, 1e-8)])
def test_cvode_on_the_model_exchange_plant_agrees_with_the_converged_co_simulation_run(n_modes, rtol):
    rows = torque_rows()
    reference = converged_co_simulation(n_modes, rows)
    result = simulate_fmu(PLANT, fmi_type="ModelExchange", solver="CVode", relative_tolerance=rtol,
                          stop_time=rows[-1][0], output_interval=1e-3, input=held_input(rows),
                          start_values={**START, "n_modes": n_modes},
                          output=COMPARED)
    # Rows at the 1 ms points; an input event adds a row before the event at the same time.
    times = result["time"]
    last = np.append(times[1:] != times[:-1], True)
    result = result[last]
    assert len(result) == len(reference), (len(result), len(reference))
    angles = max(np.max(np.abs(result[name] - reference[:, k])) for k, name in enumerate(COMPARED[:3]))
    deflection = np.max(np.abs(result["w_tip"] - reference[:, 3]))
    print(f"{n_modes} modes: angles within {angles:.2e} rad, tip deflection within {deflection:.2e} m")
    assert angles < 1e-6 and deflection < 1e-6, (angles, deflection)
    assert np.ptp(result["theta1"]) > 0.05, "the arm moves"


def test_cosim_euler_gives_fmpy_euler_rows_to_the_last_bit():
    start_values = {"g": 9.81, "n_modes": 4, "theta1_0": 0.3, "theta2_0": 0.5}
    expected = simulate_fmu(PLANT, fmi_type="ModelExchange", solver="Euler", stop_time=0.05, step_size=1e-5,
                            output_interval=1e-5, start_values=start_values)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "plant.csv")
        settings = [arg for name, value in start_values.items() for arg in ("--set", f"{name}={value}")]
        subprocess.run([COSIM, "simulate", PLANT, "--interface", "me", "--solver", "euler", "--stop", "0.05",
                        "--step", "1e-5", "--output", out, *settings], check=True)
        names, values = read_csv(out)
    assert names == list(expected.dtype.names), names
    assert values.shape == (len(expected), len(names)) == (5001, len(names))
    for k, name in enumerate(names):
        column = np.asarray(expected[name], dtype=float)
        assert np.array_equal(values[:, k], column), (name, np.max(np.abs(values[:, k] - column)))
    assert np.ptp(values[:, names.index("w_tip")]) > 0, "the beam bends"


def fmpy_model_exchange_trial(rtol, stop=10.0, h=2.5e-4):
    """The paper's first AILC trial (saturation off, the disturbances) with the plant as
    Model Exchange under fmpy's own CVode class and the controller as Co-Simulation, in
    a plain loop: the controller steps, its commands are set, CVode integrates the plant
    to the next point (restarted there, since the commands jump, as fmpy's loop does at
    input events). For `cargo xtask bench me`: (seconds, derivative evaluations,
    rows of theta1..3 and w_tip at every point)."""
    import math
    import time as clock
    from ctypes import c_double, POINTER
    from fmpy.fmi2 import FMU2Model
    from fmpy.sundials import CVodeSolver

    ctrl_path = os.path.join(FMU_DIR, "AILCController.fmu")
    pmd, cmd = read_model_description(PLANT), read_model_description(ctrl_path)
    pvr = {v.name: v.valueReference for v in pmd.modelVariables}
    cvr = {v.name: v.valueReference for v in cmd.modelVariables}
    plant = FMU2Model(guid=pmd.guid, unzipDirectory=extract(PLANT), modelIdentifier=pmd.modelExchange.modelIdentifier,
                      instanceName="plant")
    ctrl = FMU2Slave(guid=cmd.guid, unzipDirectory=extract(ctrl_path), modelIdentifier=cmd.coSimulation.modelIdentifier,
                     instanceName="ctrl")
    with tempfile.TemporaryDirectory() as folder:
        plant.instantiate()
        plant.setBoolean([pvr["saturation"]], [False])
        plant.setupExperiment(startTime=0.0)
        plant.enterInitializationMode()
        plant.exitInitializationMode()
        while plant.newDiscreteStates()[0]:
            pass
        plant.enterContinuousTimeMode()
        ctrl.instantiate()
        ctrl.setString([cvr["memory_file"]], [os.path.join(folder, "memory.csv")])
        ctrl.setupExperiment(startTime=0.0)
        ctrl.enterInitializationMode()
        ctrl.exitInitializationMode()
        evaluations = [0]

        def derivatives(dx, nx):
            evaluations[0] += 1
            return plant.getDerivatives(dx, nx)

        class NoInput:
            def apply(self, t, **_):
                pass

        solver = CVodeSolver(nx=30, nz=0, get_x=plant.getContinuousStates, set_x=plant.setContinuousStates,
                             get_dx=derivatives, get_z=plant.getEventIndicators,
                             get_nominals=plant.getNominalsOfContinuousStates, set_time=plant.setTime,
                             input=NoInput(), startTime=0.0, maxStep=stop / 50, relativeTolerance=rtol,
                             maxNumSteps=100000)
        measured = [pvr[f"theta{i}"] for i in (1, 2, 3)] + [pvr[f"dtheta{i}"] for i in (1, 2, 3)]
        inputs = [cvr[f"theta{i}"] for i in (1, 2, 3)] + [cvr[f"dtheta{i}"] for i in (1, 2, 3)]
        commands = [cvr[f"tau{i}"] for i in (1, 2, 3)]
        torques = [pvr[f"tau{i}"] for i in (1, 2, 3)] + [pvr[f"d{i}"] for i in (1, 2, 3)]
        recorded = [pvr[n] for n in ("theta1", "theta2", "theta3", "w_tip")]
        pi = math.pi
        steps = round(stop / h)
        rows = []
        started = clock.perf_counter()
        for k in range(steps + 1):
            t = k * h
            ctrl.setReal(inputs, plant.getReal(measured))
            d = [0.24 * (0.3 * math.sin(pi * t)) + math.cos(5 * pi * t),
                 0.32 * (0.5 * math.sin(pi * t)) + math.cos(2 * pi * t),
                 0.28 * (0.3 * math.sin(pi * t)) + math.cos(4 * pi * t)]
            plant.setReal(torques, ctrl.getReal(commands) + d)
            rows.append(plant.getReal(recorded))
            if k == steps:
                break
            ctrl.doStep(t, h)
            solver.reset(t)
            _, _, reached = solver.step(t, (k + 1) * h)
            plant.setTime(reached)
        seconds = clock.perf_counter() - started
        plant.terminate()
        ctrl.terminate()
    return seconds, evaluations[0], rows


BENCH_LOOP = """
-- The paper's first AILC trial (examples/lib/manipulator.lua's loop); arg: way (cs,
-- converged, me), tolerance, T.
package.path = "%s/examples/lib/?.lua;" .. package.path
local M = require("manipulator")
local way, tolerance, T = arg[1], tonumber(arg[2]), tonumber(arg[3])
local sys = M.closed_loop{ T = T, learning = true, memory = cosim.output .. "/memory-" .. way .. ".csv",
                           decimation = 1, tolerance = tolerance,
                           plant_as = way == "me" and { interface = "me", solver = "bdf" } or nil,
                           plant = way == "converged" and { integrator = "rk4", max_step = 1e-5 } or nil }
local started = os.clock()
local trial = sys:run()
io.stderr:write(string.format("SECONDS %%.6f\\n", os.clock() - started))
trial:csv(way .. ".csv")
""" % ROOT


def bench_model_exchange(stop=10.0, tolerances=(1e-6, 1e-8)):
    """`cargo xtask bench me`: the paper's first trial (10 s, h = 0.25 ms) with the plant
    as Co-Simulation at its defaults, as Model Exchange under cosim's BDF and under
    fmpy's CVode, each against the converged run (RK4 at 10 µs): time per trial,
    derivative evaluations and the largest angle and tip differences, in one run."""
    import re
    with tempfile.TemporaryDirectory() as folder:
        script = os.path.join(folder, "loop.lua")
        with open(script, "w") as f:
            f.write(BENCH_LOOP)

        def cosim_trial(way, tolerance):
            env = {**os.environ, "COSIM_FMU_DIR": FMU_DIR, "COSIM_SOLVER_STATISTICS": "1"}
            run = subprocess.run([COSIM, "--output", folder, script, way, str(tolerance), str(stop)], env=env,
                                 capture_output=True, text=True, check=True)
            seconds = float(re.search(r"SECONDS (\S+)", run.stderr).group(1))
            counted = re.search(r"(\d+) derivative evaluations, (\d+) of them for Jacobians", run.stderr)
            names, rows = read_csv(os.path.join(folder, f"{way}.csv"))
            compared = [names.index(f"plant.{name}") for name in COMPARED]
            return seconds, counted and (int(counted.group(1)), int(counted.group(2))), rows[:, compared]

        _, _, reference = cosim_trial("converged", 1e-8)
        lines = []

        def line(name, seconds, evaluations, rows):
            rows = np.asarray(rows)
            angles = np.max(np.abs(rows[:, :3] - reference[:, :3]))
            tip = np.max(np.abs(rows[:, 3] - reference[:, 3]))
            lines.append(f"| {name} | {seconds:.2f} | {evaluations} | {angles:.1e} | {tip:.1e} |")

        seconds, _, rows = cosim_trial("cs", 1e-8)
        line("cosim, plant Co-Simulation (defaults)", seconds, "—", rows)
        for rtol in tolerances:
            seconds, counted, rows = cosim_trial("me", rtol)
            line(f"cosim, plant ME, BDF rtol {rtol:g}", seconds, f"{counted[0]} ({counted[1]} for Jacobians)", rows)
        for rtol in tolerances:
            seconds, evaluations, rows = fmpy_model_exchange_trial(rtol, stop=stop)
            line(f"fmpy loop, plant ME, CVode rtol {rtol:g}", seconds, evaluations, rows)
    print(f"The paper's first trial, {stop:g} s at 0.25 ms; differences from the converged run (RK4 at 10 µs)")
    print("| run | seconds | derivative evaluations | angles (rad) | tip (m) |")
    print("|---|---|---|---|---|")
    print("\n".join(lines))
