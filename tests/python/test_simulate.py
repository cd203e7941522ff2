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
