"""Model Exchange events in `cosim simulate` against fmpy's Model Exchange loop, on a
small C FMU of our own with one kind of event each (tests/python/events/events.c):
a state event, time events, a step event, a terminate request, an event iteration
of several rounds, and time events without continuous states (nx = 0). Forward Euler
rows equal fmpy's to the last bit, rows at events included; BDF rows lie within 10·(rtol·|x| + atol) of fmpy's CVode and its
events within 1e-6 s of CVode's (the bounce, within 1e-6 s of the analytic time, which
CVode itself misses by 1.2e-6 s at its default tolerance). Run by `cargo xtask test`."""

import os
import subprocess
import tempfile
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from test_simulate import read_csv

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
COSIM = os.environ.get("COSIM_BIN", os.path.join(ROOT, "target", "release", "cosim"))
KINDS = ["state_event", "time_event", "step_event", "terminate", "iteration", "stateless"]
NAMES = ["x0", "x1", "n"]


def model_description(kind, outputs=True):
    indicators = 1 if kind == "state_event" else 0
    step_not_needed = "false" if kind == "step_event" else "true"
    xml = f"""<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Events" guid="{{events-{kind}}}" numberOfEventIndicators="{indicators}">
  <ModelExchange modelIdentifier="Events" completedIntegratorStepNotNeeded="{step_not_needed}" canGetAndSetFMUstate="true"/>
  <DefaultExperiment startTime="0" stopTime="1"/>
  <ModelVariables>
    <ScalarVariable name="x0" valueReference="0" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="der(x0)" valueReference="1" causality="local" variability="continuous" initial="calculated"><Real derivative="1"/></ScalarVariable>
    <ScalarVariable name="x1" valueReference="2" causality="output" variability="continuous" initial="exact"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="der(x1)" valueReference="3" causality="local" variability="continuous" initial="calculated"><Real derivative="3"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="4" causality="output" variability="discrete" initial="exact"><Real start="0"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="1" dependencies=""/><Unknown index="3" dependencies=""/><Unknown index="5" dependencies=""/></Outputs>
    <Derivatives><Unknown index="2" dependencies="1 3"/><Unknown index="4" dependencies="3"/></Derivatives>
    <InitialUnknowns><Unknown index="2" dependencies="1 3"/><Unknown index="4" dependencies="3"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"""
    if kind == "stateless":
        # No states: x0 and x1 are plain outputs, no derivatives.
        xml = xml.replace('<ScalarVariable name="der(x0)" valueReference="1" causality="local" variability="continuous" initial="calculated"><Real derivative="1"/></ScalarVariable>', "")
        xml = xml.replace('<ScalarVariable name="der(x1)" valueReference="3" causality="local" variability="continuous" initial="calculated"><Real derivative="3"/></ScalarVariable>', "")
        xml = xml.replace('<Outputs><Unknown index="1" dependencies=""/><Unknown index="3" dependencies=""/><Unknown index="5" dependencies=""/></Outputs>', '<Outputs><Unknown index="1" dependencies=""/><Unknown index="2" dependencies=""/><Unknown index="3" dependencies=""/></Outputs>')
        xml = xml.replace('<Derivatives><Unknown index="2" dependencies="1 3"/><Unknown index="4" dependencies="3"/></Derivatives>', "")
        xml = xml.replace('<InitialUnknowns><Unknown index="2" dependencies="1 3"/><Unknown index="4" dependencies="3"/></InitialUnknowns>', "")
    if outputs:
        return xml
    # Without outputs fmpy records the first five continuous states, and so does cosim.
    xml = xml.replace('causality="output"', 'causality="local"')
    return xml.replace('<Outputs><Unknown index="1" dependencies=""/><Unknown index="3" dependencies=""/><Unknown index="5" dependencies=""/></Outputs>', "")


@pytest.fixture(scope="module")
def library(tmp_path_factory):
    out = tmp_path_factory.mktemp("events") / "Events.so"
    subprocess.run(["cc", "-shared", "-fPIC", "-O1", "-o", str(out), os.path.join(HERE, "events", "events.c")],
                   check=True)
    return out


def fmu(library, kind, folder, outputs=True):
    """The FMU of one kind (its modelDescription says which events it has; the
    binary picks its behaviour from EVENTS_FMU)."""
    path = os.path.join(folder, f"{kind}.fmu")
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("modelDescription.xml", model_description(kind, outputs))
        z.write(library, "binaries/linux64/Events.so")
    return path


def cosim(path, kind, solver, folder, extra=(), names=NAMES):
    out = os.path.join(folder, f"{kind}-{solver}.csv")
    env = {**os.environ, "EVENTS_FMU": kind}
    subprocess.run([COSIM, "simulate", path, "--interface", "me", "--solver", solver, "--output", out, *extra],
                   check=True, env=env)
    header, rows = read_csv(out)
    assert header == ["time", *names], header
    return rows


def fmpy(path, kind, solver, names=NAMES, **options):
    os.environ["EVENTS_FMU"] = kind
    try:
        result = simulate_fmu(path, fmi_type="ModelExchange", solver=solver, **options)
    finally:
        del os.environ["EVENTS_FMU"]
    assert list(result.dtype.names) == ["time", *names], result.dtype.names
    return np.column_stack([result["time"], *[result[name] for name in names]])


def test_without_outputs_both_record_the_continuous_states(library):
    with tempfile.TemporaryDirectory() as folder:
        path = fmu(library, "time_event", folder, outputs=False)
        expected = fmpy(path, "time_event", "Euler", names=["x0", "x1"], step_size=0.01, output_interval=0.01)
        got = cosim(path, "time_event", "euler", folder, ["--step", "0.01"], names=["x0", "x1"])
    assert np.array_equal(got, expected)


@pytest.mark.parametrize("kind", KINDS)
def test_euler_rows_equal_fmpys_to_the_last_bit_rows_at_events_included(library, kind):
    with tempfile.TemporaryDirectory() as folder:
        path = fmu(library, kind, folder)
        expected = fmpy(path, kind, "Euler", step_size=0.01, output_interval=0.01)
        got = cosim(path, kind, "euler", folder, ["--step", "0.01"])
    assert got.shape == expected.shape, (got.shape, expected.shape)
    assert np.array_equal(got, expected), np.max(np.abs(got - expected), axis=0)
    events = np.sum(np.diff(got[:, 0]) == 0)
    assert events > 0 or kind == "terminate", "the kind's events happened (rows twice at their times)"
    if kind == "terminate":
        assert got[-1, 0] == 0.5, "the run ends where the FMU asked"


def event_times(rows):
    """The times that appear twice: a row before the event and one after."""
    return rows[1:, 0][np.diff(rows[:, 0]) == 0]


@pytest.mark.parametrize("kind", KINDS)
def test_bdf_rows_lie_within_the_tolerance_of_fmpys_cvode_and_its_events_within_a_microsecond(library, kind):
    rtol = 1e-5  # fmpy's default, and cosim's for Model Exchange without one
    with tempfile.TemporaryDirectory() as folder:
        path = fmu(library, kind, folder)
        expected = fmpy(path, kind, "CVode", output_interval=0.01)
        got = cosim(path, kind, "bdf", folder, ["--step", "0.01"])
    times, fmpy_times = event_times(got), event_times(expected)
    assert len(times) == len(fmpy_times), (times, fmpy_times)
    if kind == "state_event":
        # The analytic bounce, h = 1 − g t²/2 = 0, is the arbiter: cosim's within 1e-6 s
        # of it, and of CVode's within CVode's own error (1.2e-6 s at rtol 1e-5) plus 1e-6.
        bounce = np.sqrt(2.0 / 9.81)
        assert abs(times[0] - bounce) <= 1e-6, (times, bounce)
        assert abs(times[0] - fmpy_times[0]) <= abs(fmpy_times[0] - bounce) + 1e-6, (times, fmpy_times)
    else:
        assert np.allclose(times, fmpy_times, rtol=0, atol=1e-6), (times, fmpy_times)
    assert got.shape == expected.shape, (got.shape, expected.shape)
    at_events = np.isin(got[:, 0], times)
    assert np.array_equal(got[~at_events, 0], expected[~at_events, 0]), "the output points are the same"
    atol = rtol  # rtol times the nominal, 1
    bound = 10 * (rtol * np.abs(expected[:, 1:]) + atol)
    worst = np.max(np.abs(got[:, 1:] - expected[:, 1:]) / bound)
    print(f"{kind}: worst difference {worst:.2f} of the bound, events at {event_times(got)}")
    assert worst <= 1.0, worst
