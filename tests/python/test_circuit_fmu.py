"""The circuit FMU through fmpy's C calls: validation; bad input (NaN or out-of-range
input, a fixed parameter set while stepping, a negative capacitance, a wrong
communication point) answered with fmi2Error and a message that names it, outputs
unchanged; and a rollback with serialized FMU state that continues bit-identically.

These rely only on the FMU's contract, not on numbers of the physics.
Suspect on failure: flutter_circuit::model (set_real, save/restore) or the entry
guard in fmi2_slave::instance.
"""

import math
import os
import pathlib

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from fmi_slaves import logging_slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
CIRCUIT = os.environ.get("FLUTTER_CIRCUIT_FMU", str(ROOT / "target" / "fmu" / "FlutterCircuit.fmu"))
OUTPUTS = ["terminal_voltage", "storage_voltage", "stored_energy", "load_power", "harvested_energy"]


@pytest.fixture(scope="module")
def fmu():
    assert os.path.exists(CIRCUIT), f"{CIRCUIT} is missing: build it with `cargo xtask fmu`"
    md = read_model_description(CIRCUIT)
    return md, extract(CIRCUIT), {v.name: v.valueReference for v in md.modelVariables}


def make_slave(fmu):
    md, unzipped, _ = fmu
    return logging_slave(unzipped, md, "circuit")


def expect_error(call, log, needle):
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == 3, f"expected fmi2Error, got {e.value.status}"
    assert log and needle in log[-1][2], (needle, log[-3:])


def test_the_circuit_fmu_validates():
    problems = validate_fmu(CIRCUIT)
    assert not problems, problems


def drive(slave, vr, t0, n, h=1e-4):
    """n steps with a 4 uA, 27 Hz source; every output's value after each."""
    out = []
    t = t0
    for _ in range(n):
        slave.setReal([vr["source_current"]], [4e-6 * math.sin(2 * math.pi * 27.0 * t)])
        slave.doStep(t, h)
        t += h
        out.append(tuple(slave.getReal([vr[o] for o in OUTPUTS])) + tuple(slave.getBoolean([vr["load_on"]])))
    return out, t


def test_bad_input_is_an_error_that_names_it_and_nothing_is_lost(fmu):
    """After fmi2Error the FMI 2.0 state machine allows getters, state restore, reset and
    free: the outputs must be unchanged, and restoring the state saved before the bad
    call must continue exactly as a run that never saw it."""
    _, _, vr = fmu
    slave, log = make_slave(fmu)
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    expect_error(lambda: slave.setReal([vr["storage.capacitance"]], [-1e-6]), log, "storage.capacitance")
    slave.reset()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    slave.setReal([vr["storage.capacitance"]], [47e-9])
    slave.exitInitializationMode()
    _, t = drive(slave, vr, 0.0, 30)
    saved = slave.serializeFMUstate(slave.getFMUstate())
    reference, _ = drive(slave, vr, t, 50)
    for bad, needle in (
        (lambda: slave.setReal([vr["source_current"]], [float("nan")]), "source_current"),
        (lambda: slave.setReal([vr["source_current"]], [-5.0]), "source_current"),
        (lambda: slave.setReal([vr["storage.capacitance"]], [1e-6]), "fixed parameter"),
        (lambda: slave.doStep(0.5, 1e-4), "communication point"),
    ):
        slave.setFMUstate(slave.deSerializeFMUstate(saved))
        before = slave.getReal([vr[o] for o in OUTPUTS])
        expect_error(bad, log, needle)
        assert slave.getReal([vr[o] for o in OUTPUTS]) == before, f"a rejected call ({needle}) changed the outputs"
        slave.setFMUstate(slave.deSerializeFMUstate(saved))
        again, _ = drive(slave, vr, t, 50)
        assert again == reference, f"flutter_circuit: steps after the rejected call ({needle}) and a rollback differ"
    assert reference[-1][1] > 0.0, "the storage should have charged"
    slave.terminate()
    slave.freeInstance()
