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


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]])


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
