"""`cosim simulate` against `fmpy.simulate_fmu` with the same options: the same rows,
to the last bit. Run by `cargo xtask test`."""

import csv
import os
import subprocess
import tempfile

import numpy as np
from fmpy import simulate_fmu

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FMU_DIR = os.environ.get("COSIM_FMU_DIR", os.path.join(ROOT, "target", "fmu"))
PLANT = os.path.join(FMU_DIR, "RigidFlexManipulator3D.fmu")
COSIM = os.environ.get("COSIM_BIN", os.path.join(ROOT, "target", "release", "cosim"))


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(x) for x in row] for row in rows[1:]])


def test_cosim_simulate_equals_fmpy_simulate_to_the_last_bit():
    # A swing under gravity from the DefaultExperiment's defaults (stop 10 s, step
    # 0.25 ms doubled until at most 1000 steps remain), inputs at their start values.
    start_values = {"g": 9.81, "theta2_0": 0.5, "theta1_0": 0.2}
    expected = simulate_fmu(PLANT, start_values=start_values)
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "plant.csv")
        settings = [arg for name, value in start_values.items() for arg in ("--set", f"{name}={value}")]
        subprocess.run([COSIM, "simulate", PLANT, "--output", out, *settings], check=True)
        names, values = read_csv(out)
    assert names == list(expected.dtype.names), names
    assert values.shape == (len(expected), len(names)) == (626, len(names))
    for k, name in enumerate(names):
        column = np.asarray(expected[name], dtype=float)
        assert np.array_equal(values[:, k], column), (name, np.max(np.abs(values[:, k] - column)))
    theta2 = values[:, names.index("theta2")]
    assert np.ptp(theta2) > 0.1, "the arm swings"


def test_with_an_input_table_cosim_gives_fmpy_s_rows_when_recording_before_inputs():
    # Torques ramping in a table; tau_sat1..3 feed through from them, the angles do not.
    times = np.linspace(0.0, 1.0, 7)
    signals = np.array([(t, 2.0 * t, -1.5 * t * t, 0.5) for t in times],
                       dtype=[("time", float), ("tau1", float), ("tau2", float), ("tau3", float)])
    options = dict(stop_time=1.0, output_interval=1e-2, start_values={"saturation": False})
    expected = simulate_fmu(PLANT, input=signals, **options)
    with tempfile.TemporaryDirectory() as tmp:
        table = os.path.join(tmp, "in.csv")
        with open(table, "w") as f:
            f.write("time,tau1,tau2,tau3\n")
            for row in signals:
                f.write(",".join(repr(float(x)) for x in row) + "\n")
        runs = {}
        for convention in ("after", "before"):
            out = os.path.join(tmp, f"{convention}.csv")
            extra = ["--record-before-inputs"] if convention == "before" else []
            subprocess.run([COSIM, "simulate", PLANT, "--stop", "1", "--step", "0.01", "--set", "saturation=false",
                            "--input", table, "--output", out, *extra], check=True)
            runs[convention] = read_csv(out)
    names, before = runs["before"]
    assert names == list(expected.dtype.names)
    for k, name in enumerate(names):
        assert np.array_equal(before[:, k], np.asarray(expected[name], dtype=float)), name
    # cosim's own convention: a feedthrough output's row holds it from that row's inputs.
    _, after = runs["after"]
    k = names.index("tau_sat1")
    assert not np.array_equal(after[:, k], before[:, k])
    assert np.allclose(after[1:, k], 2.0 * after[1:, 0], rtol=0, atol=1e-12), "tau_sat1 = tau1(t) = 2 t"
    assert np.array_equal(after[:, names.index("theta1")], before[:, names.index("theta1")])
