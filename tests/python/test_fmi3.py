"""Our FMUs as FMI 3.0 (target/fmu/fmi3/), through fmpy's FMI 3.0 implementation: the
archives validate, give the FMI 2.0 archives' rows column by column, learn like them in
the paper's loop, share the trial memory with them, and answer what the standard asks
of calls they refuse."""

import ctypes
import os
import tempfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Model, FMU3Slave, fmi3Float64, fmi3ValueReference, fmi3Int8
from fmpy.validation import validate_fmu

from test_fmus import CTRL, CTRL3, PLANT, PLANT3, fmpy_campaign

INPUT = np.array([(0.0, 1.0, -0.5, 0.2), (0.3, -2.0, 0.5, 0.1), (1.0, -2.0, 0.5, 0.1)],
                 dtype=[("time", float), ("tau1", float), ("tau2", float), ("tau3", float)])


def test_fmpy_validate_reports_nothing():
    for fmu in (PLANT3, CTRL3):
        assert read_model_description(fmu).fmiVersion == "3.0"
        assert validate_fmu(fmu) == [], fmu


def assert_same_rows(ours, theirs, exact=True, rtol=0.0):
    assert ours.dtype.names == theirs.dtype.names
    assert len(ours) == len(theirs)
    for name in ours.dtype.names:
        if exact:
            assert np.array_equal(ours[name], theirs[name]), name
        else:
            scale = np.maximum(np.abs(theirs[name]), 1e-3)
            assert np.all(np.abs(ours[name] - theirs[name]) <= rtol * scale), name


def test_co_simulation_rows_equal_the_fmi2_rows_bit_for_bit():
    outputs = [v.name for v in read_model_description(PLANT).modelVariables if v.causality == "output"]
    for kwargs in ({"stop_time": 1.0, "input": INPUT, "start_values": {"n_modes": 8, "g": 9.81}},
                   {"stop_time": 0.5, "output_interval": 2.5e-4}):
        ours = simulate_fmu(PLANT3, output=outputs, **kwargs)
        theirs = simulate_fmu(PLANT, output=outputs, **kwargs)
        assert_same_rows(ours, theirs)
    ctrl_outputs = ["tau1", "tau2", "tau3", "e1", "e2", "e3", "trial"]
    assert_same_rows(simulate_fmu(CTRL3, stop_time=0.2, output=ctrl_outputs),
                     simulate_fmu(CTRL, stop_time=0.2, output=ctrl_outputs))


def test_model_exchange_rows_equal_the_fmi2_rows_within_the_solver_tolerance():
    kwargs = {"stop_time": 0.5, "fmi_type": "ModelExchange", "relative_tolerance": 1e-8, "input": INPUT,
              "output": ["theta1", "theta2", "theta3", "dtheta2", "w_tip"]}
    ours = simulate_fmu(PLANT3, **kwargs)
    theirs = simulate_fmu(PLANT, **kwargs)
    # Same solver (CVode), same right-hand side through either version's functions.
    assert_same_rows(ours, theirs, exact=False, rtol=1e-6)
    assert np.all(np.isfinite(ours["theta2"])) and abs(ours["theta2"][-1]) > 1e-3


def test_the_paper_loop_through_fmu3slave_learns_like_the_fmi2_loop():
    with tempfile.TemporaryDirectory() as out:
        fmi2 = fmpy_campaign(15, 2.0, 2.5e-4, os.path.join(out, "fmi2.csv"))
        fmi3 = fmpy_campaign(15, 2.0, 2.5e-4, os.path.join(out, "fmi3.csv"), fmus=(PLANT3, CTRL3))
    # Every trial's norms (RMS, peak, final error; peak torque and deflection) to the last bit.
    assert fmi2 == fmi3
    assert len({row["rms_e3"] for row in fmi3}) == 15, "each trial learned something"
    assert fmi3[-1]["rms_e3"] < fmi3[0]["rms_e3"], "the base joint, whose target is its start, is learned"


def test_the_trial_memory_is_shared_by_both_versions():
    with tempfile.TemporaryDirectory() as out:
        mixed = os.path.join(out, "mixed.csv")
        first = fmpy_campaign(1, 0.5, 2.5e-4, mixed)
        second = fmpy_campaign(1, 0.5, 2.5e-4, mixed, fmus=(PLANT3, CTRL3))
        pure = fmpy_campaign(2, 0.5, 2.5e-4, os.path.join(out, "pure.csv"))
    assert first + second == pure
    assert second[0] != first[0]


def instance(path, kind=FMU3Slave, **instantiate):
    md = read_model_description(path)
    fmu = kind(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
               instanceName="probe")
    messages = []
    if kind is FMU2Slave:
        fmu.instantiate()
    else:
        fmu.instantiate(logMessage=lambda env, status, category, message: messages.append(message.decode()),
                        **instantiate)
    return fmu, {v.name: v.valueReference for v in md.modelVariables}, messages


def status_of(call):
    """The status of an fmi3 call; fmpy raises on anything above fmi3Warning."""
    try:
        call()
        return "ok"
    except Exception as e:  # fmpy's FMICallException
        return str(e)


def test_refused_calls_return_an_error_and_say_why():
    fmu, vr, messages = instance(PLANT3)
    fmu.enterInitializationMode(startTime=0.0, stopTime=1.0)
    fmu.exitInitializationMode()
    # nValues must match the scalars asked for.
    values = (fmi3Float64 * 2)()
    refs = (fmi3ValueReference * 1)(vr["theta1"])
    assert "status 3 (error)" in status_of(lambda: fmu.fmi3GetFloat64(fmu.component, refs, 1, values, 2))
    assert "nValues = 2" in messages[-1]
    # time is the independent variable: read, never set.
    fmu.doStep(0.0, 1e-3)
    assert fmu.getFloat64([vr["time"], vr["theta1"]])[0] == 1e-3
    assert "status 3 (error)" in status_of(lambda: fmu.setFloat64([vr["time"]], [1.0]))
    assert "independent variable" in messages[-1]
    # No Int8 variable: any value reference is refused with what it is.
    int8 = (fmi3Int8 * 1)()
    assert "status 3 (error)" in status_of(lambda: fmu.fmi3GetInt8(fmu.component, refs, 1, int8, 1))
    assert "'theta1' of type Float64, not Int8" in messages[-1]
    # No Event Mode in Co-Simulation, no clocks, no directional derivatives.
    assert "status 3 (error)" in status_of(lambda: fmu.enterEventMode())
    assert "hasEventMode is false" in messages[-1]
    assert "status 3 (error)" in status_of(lambda: fmu.enterConfigurationMode())
    assert "structural parameters" in messages[-1]
    # A Boolean byte other than 0 or 1 is refused, nothing set.
    raw = (ctypes.c_uint8 * 1)(2)
    bools = (fmi3ValueReference * 1)(vr["saturation"])
    fmu.terminate()
    fmu.reset()
    assert "status 3 (error)" in status_of(lambda: fmu.fmi3SetBoolean(fmu.component, bools, 1, ctypes.cast(raw, ctypes.POINTER(ctypes.c_bool)), 1))
    assert "neither true (1) nor false (0)" in messages[-1]
    assert fmu.getBoolean([vr["saturation"]]) == [True]
    fmu.freeInstance()


def test_instantiation_refuses_a_wrong_token_and_event_mode():
    md = read_model_description(PLANT3)
    for kwargs, reason in (({"eventModeUsed": True}, "hasEventMode is false"),):
        messages = []
        fmu = FMU3Slave(guid=md.guid, unzipDirectory=extract(PLANT3), modelIdentifier="RigidFlexManipulator3D",
                        instanceName="probe")
        with pytest.raises(Exception):
            fmu.instantiate(logMessage=lambda env, s, c, m: messages.append(m.decode()), **kwargs)
        assert any(reason in m for m in messages), messages
    messages = []
    fmu = FMU3Slave(guid="{not-this-build}", unzipDirectory=extract(PLANT3), modelIdentifier="RigidFlexManipulator3D",
                    instanceName="probe")
    with pytest.raises(Exception):
        fmu.instantiate(logMessage=lambda env, s, c, m: messages.append(m.decode()))
    assert any("does not match this FMU's" in m for m in messages), messages
    ctrl = read_model_description(CTRL3)
    model = FMU3Model(guid=ctrl.guid, unzipDirectory=extract(CTRL3), modelIdentifier="AILCController",
                      instanceName="probe")
    with pytest.raises(Exception):
        model.instantiate()


def test_an_fmu_state_serialized_by_the_fmi2_instance_restores_in_the_fmi3_instance():
    two, vr, _ = instance(PLANT, kind=FMU2Slave)
    three, vr3, _ = instance(PLANT3)
    two.setupExperiment(startTime=0.0)
    two.enterInitializationMode()
    two.exitInitializationMode()
    three.enterInitializationMode(startTime=0.0)
    three.exitInitializationMode()
    tau = [vr["tau1"], vr["tau2"]]
    two.setReal(tau, [1.0, -1.0])
    for i in range(100):
        two.doStep(i * 1e-3, 1e-3)
    state = two.deSerializeFMUstate(two.serializeFMUstate(two.getFMUstate()))
    bytes_ = bytes(two.serializeFMUstate(state))
    three.setFMUState(three.deserializeFMUState(bytes_))
    three.setFloat64(tau, [1.0, -1.0])
    watched = [vr[n] for n in ("theta1", "theta2", "w_tip", "energy")]
    for i in range(100, 200):
        two.doStep(i * 1e-3, 1e-3)
        three.doStep(i * 1e-3, 1e-3)
    assert two.getReal(watched) == three.getFloat64(watched)
    assert three.getFloat64([vr3["time"]]) == [199 * 1e-3 + 1e-3]
    two.freeInstance()
    three.freeInstance()
