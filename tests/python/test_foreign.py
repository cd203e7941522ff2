"""A foreign FMU, built here with pythonfmu (not by this project), runs in cosim and
gives the same outputs as fmpy's simulate_fmu on the same FMU and step, to 1e-12."""

import csv
import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile

import numpy as np
from fmpy import simulate_fmu

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
COSIM = os.environ.get("COSIM_BIN", os.path.join(ROOT, "target", "release", "cosim"))

SCRIPT = """
local sys = cosim.system{ start = 0, stop = 2, step = 0.01 }
sys:add("lag", arg[1])
sys:set("lag.k", 3.0)
sys:input("lag.u", { t = { 0, 1, 2 }, v = { 0, 1, 1 } })
sys:record("lag.y")
sys:run():csv("lag.csv")
"""


def build(folder, name):
    shutil.copy(os.path.join(HERE, "foreign", f"{name}.py"), folder)
    subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", f"{name}.py"], cwd=folder, check=True,
                   stdout=subprocess.DEVNULL)
    return os.path.join(folder, f"{name}.fmu")


def build_lag(folder):
    return build(folder, "Lag")


def python_host_env():
    """pythonfmu's binary expects the Python runtime in the host process, as in fmpy."""
    libpython = os.path.join(sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("LDLIBRARY"))
    return dict(os.environ, LD_PRELOAD=libpython, PYTHONHOME=sysconfig.get_config_var("prefix"))


def run_cosim(folder, script_text, fmu, written_csv):
    """Runs a script on `fmu` (its arg[1]) in cosim and returns the rows of the CSV it wrote,
    values as floats."""
    script = os.path.join(folder, "script.lua")
    with open(script, "w") as f:
        f.write(script_text)
    subprocess.run([COSIM, "--output", os.path.join(folder, "out"), script, fmu], check=True, env=python_host_env())
    with open(os.path.join(folder, "out", written_csv)) as f:
        return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]


def test_a_pythonfmu_fmu_gives_the_same_outputs_in_cosim_and_fmpy():
    with tempfile.TemporaryDirectory() as folder:
        fmu = build_lag(folder)
        ours = [(r["time"], r["lag.y"]) for r in run_cosim(folder, SCRIPT, fmu, "lag.csv")]
        signals = np.array([(0.0, 0.0), (1.0, 1.0), (2.0, 1.0)], dtype=[("time", float), ("u", float)])
        theirs = simulate_fmu(fmu, stop_time=2.0, step_size=0.01, output_interval=0.01, input=signals,
                              start_values={"k": 3.0}, output=["y"])
    assert len(ours) == len(theirs) == 201
    for (t, y), row in zip(ours, theirs):
        assert abs(t - row["time"]) < 1e-12 and abs(y - row["y"]) < 1e-12, (t, y, row)
    assert ours[-1][1] > 2.5


def test_cosim_check_reports_on_a_foreign_fmu_without_failing_itself():
    with tempfile.TemporaryDirectory() as folder:
        fmu = build_lag(folder)
        for env in (dict(os.environ), python_host_env()):
            run = subprocess.run([COSIM, "check", fmu], env=env, capture_output=True, text=True, timeout=600)
            # 0: all passed, 1: findings failed; anything else would be the checker failing.
            assert run.returncode in (0, 1), run.stderr
            last = run.stdout.strip().splitlines()[-1]
            assert last.endswith("skipped") and "passed" in last, run.stdout


RELAYS = """
local sys = cosim.system{ stop = 0.05, step = 0.01 }
sys:add("a", arg[1])
sys:add("b", arg[1])
sys:set{ ["a.k"] = 3, ["a.b"] = true }
sys:connect("a.k2", "b.k")
sys:connect("a.b2", "b.b")
sys:record("a.k2", "a.b2", "b.k2", "b.b2")
sys:run():csv("relays.csv")
"""


def test_integer_and_boolean_connections_carry_values_between_foreign_fmus():
    with tempfile.TemporaryDirectory() as folder:
        last = run_cosim(folder, RELAYS, build(folder, "Relay"), "relays.csv")[-1]
    # a doubles 3 and negates true; b doubles and negates what it received.
    assert last["a.k2"] == 6 and last["a.b2"] == 0
    assert last["b.k2"] == 12 and last["b.b2"] == 1


DISCRETE_INPUTS = """
local sys = cosim.system{ stop = 0.05, step = 0.01 }
sys:add("a", arg[1])
sys:input("a.k", { t = { 0, 0.02, 0.035 }, v = { 1, 5, -7 } })
sys:input("a.b", function(t) return t >= 0.025 end)
sys:record("a.k", "a.b", "a.k2", "a.b2")
sys:run():csv("discrete.csv")
local bad = cosim.system{ stop = 0.05, step = 0.01 }
bad:add("a", arg[1])
bad:input("a.k", cosim.ramp{ height = 3, duration = 0.05 })
local ok, err = pcall(function() bad:run() end)
assert(not ok and tostring(err):find("not a whole number"), tostring(err))
"""


def test_integer_and_boolean_inputs_take_held_tables_and_functions_and_refuse_fractions():
    with tempfile.TemporaryDirectory() as folder:
        rows = run_cosim(folder, DISCRETE_INPUTS, build(folder, "Relay"), "discrete.csv")
    # The table holds each value until its next time (no interpolation between 1 and 5).
    assert [r["a.k"] for r in rows] == [1, 1, 5, 5, -7, -7]
    assert [r["a.b"] for r in rows] == [0, 0, 0, 1, 1, 1]
    # Relay has no feedthrough: the outputs at t come from the inputs at t - h.
    for before, row in zip(rows, rows[1:]):
        assert row["a.k2"] == 2 * before["a.k"] and row["a.b2"] == 1 - before["a.b"]


def test_string_inputs_and_outputs_run_in_cosim():
    script = """
local sys = cosim.system{ stop = 0.03, step = 0.01 }
sys:add("e", arg[1])
sys:input("e.text", "hello, fmi")
sys:record("e.echo")
local t = sys:run()
t:csv("echo.csv")
assert(t:column("e.echo")[4] == "HELLO, FMI", tostring(t:column("e.echo")[4]))
assert(sys:get("e.echo") == "HELLO, FMI")
"""
    with tempfile.TemporaryDirectory() as folder:
        fmu = build(folder, "Echo")
        path = os.path.join(folder, "script.lua")
        with open(path, "w") as f:
            f.write(script)
        subprocess.run([COSIM, "--output", os.path.join(folder, "out"), path, fmu], check=True, env=python_host_env())
        with open(os.path.join(folder, "out", "echo.csv")) as f:
            rows = list(csv.reader(f))
        assert rows[0] == ["time", "e.echo"]
        assert [r[1] for r in rows[1:]] == ["", "HELLO, FMI", "HELLO, FMI", "HELLO, FMI"]
