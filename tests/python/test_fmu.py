"""The FMU through fmpy: validation, simulate_fmu with inputs changing mid-run,
bit-identity with the Rust `fmi` importer, state round trip, illegal calls.

These checks rely only on what any physics behind the FMU must satisfy (finite,
deterministic, responsive outputs), not on particular numbers of the physics.
"""

import math
import subprocess
import sys
import pathlib

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2LastSuccessfulTime, fmi2Terminated
from fmpy.validation import validate_fmu

from fmi_slaves import logging_slave

RECORDED = ["tip_displacement", "tip_velocity", "voltage", "current", "power", "harvested_energy"]
OUTPUTS = RECORDED + ["rms_voltage", "mean_power", "frequency", "lift", "piezo_strain_max", "rms_tip_displacement"]


def test_fmpy_validate_finds_no_problem(fmu_path):
    assert validate_fmu(fmu_path) == []
    fmpy_cli = pathlib.Path(sys.executable).parent / "fmpy"
    run = subprocess.run([str(fmpy_cli), "validate", fmu_path], capture_output=True, text=True)
    assert run.returncode == 0 and "No problems found" in run.stdout, run.stdout + run.stderr


def test_fmutool_check_reports_no_problem(fmu_path):
    fmutool = pathlib.Path(sys.executable).parent / "fmutool"
    run = subprocess.run([str(fmutool), "-input", fmu_path, "-check"], capture_output=True, text=True)
    output = run.stdout + run.stderr
    assert run.returncode == 0, output
    problems = [l for l in output.splitlines() if l.startswith(("ERROR", "WARNING", "CRITICAL"))]
    assert problems == [], output
    assert "compliant with FMI-2.0" in output, output
    assert "No semantic error" in output, output


def test_model_description(model):
    names = {v.name: v for v in model.modelVariables}
    for name, unit in [("flow_speed", "m/s"), ("load_resistance", "Ohm"), ("terminal_voltage", "V")]:
        assert names[name].causality == "input" and names[name].unit == unit
    for name, unit in [("tip_displacement", "m"), ("voltage", "V"), ("power", "W"), ("harvested_energy", "J"),
                       ("frequency", "Hz"), ("lift", "N"), ("rms_tip_displacement", "m")]:
        assert names[name].causality == "output" and names[name].unit == unit
    for name in ["beam.length", "beam.thickness", "beam.youngs_modulus", "beam.density", "beam.elements",
                 "patch.length", "patch.offset", "piezo.constant", "piezo.permittivity",
                 "circuit.internal_resistance", "circuit.external", "damping.alpha", "damping.beta",
                 "fluid.density", "aero.panels_chordwise", "aero.panels_spanwise", "aero.wake_length",
                 "solver.time_step", "excitation.force", "excitation.duration", "initial.tip_deflection", "preset"]:
        assert names[name].causality == "parameter" and names[name].variability == "fixed", name
    assert model.coSimulation.canGetAndSetFMUstate and model.coSimulation.canSerializeFMUstate
    assert model.coSimulation.canHandleVariableCommunicationStepSize
    assert model.coSimulation.modelIdentifier == "flutter_harvester"


def ramp_and_step_signal():
    """A flow-speed ramp 8 -> 16 m/s over [0, 0.6] s and a resistance step 1 MOhm -> 10 kOhm at 0.5 s."""
    dtype = [("time", np.float64), ("flow_speed", np.float64), ("load_resistance", np.float64)]
    u_at = lambda t: 8.0 + 8.0 * min(t, 0.6) / 0.6
    rows = [(0.0, u_at(0.0), 1e6), (0.5, u_at(0.5), 1e6), (0.5, u_at(0.5), 1e4), (0.6, 16.0, 1e4), (1.0, 16.0, 1e4)]
    return np.array(rows, dtype=dtype)


def simulate(fmu_path, inputs=None, **kw):
    return simulate_fmu(
        fmu_path,
        fmi_type="CoSimulation",
        start_values={"preset": "coarse"},
        input=inputs,
        stop_time=1.0,
        step_size=1e-3,
        output_interval=1e-3,
        output=OUTPUTS + ["flow_speed", "load_resistance"],
        **kw,
    )


def test_simulate_fmu_with_inputs_changing_mid_run(fmu_path):
    ramp = simulate(fmu_path, ramp_and_step_signal())
    const = simulate(fmu_path, None)
    for name in OUTPUTS:
        assert np.all(np.isfinite(ramp[name])), name
    t = ramp["time"]
    # the inputs really reach the FMU
    u = np.asarray(ramp["flow_speed"], dtype=float)
    r = np.asarray(ramp["load_resistance"], dtype=float)
    assert u[0] == pytest.approx(8.0) and u[-1] == pytest.approx(16.0)
    assert np.all(np.diff(u) >= 0) and u[len(u) // 4] > 8.5, "the ramp reaches the FMU"
    assert r[t < 0.49].min() == pytest.approx(1e6) and r[t > 0.51].max() == pytest.approx(1e4), "the step reaches the FMU"
    # ... and the outputs respond to them
    assert not np.array_equal(ramp["tip_displacement"], const["tip_displacement"])
    before = np.abs(ramp["current"][(t > 0.45) & (t < 0.5)]).mean()
    after = np.abs(ramp["current"][(t > 0.5) & (t < 0.55)]).mean()
    assert before != after
    assert np.all(np.diff(ramp["harvested_energy"]) >= -1e-18), "harvested energy never decreases into R"


def test_flow_speed_ramp_through_the_onset_and_a_load_step_give_the_expected_physics(fmu_path):
    """Coarse preset (flutter onset between 11 and 13 m/s, measured with examples/flutter_probe):
    8 m/s while the start-up force (0-0.1 s) excites the plate, a ramp to 18 m/s over
    [0.5, 0.6] s, then R = 1 MOhm -> 10 kOhm at 1.2 s.

    Expected, and checked:
    - below the onset the excited motion decays (tip amplitude over 0.35-0.5 s below a
      fifth of that over 0-0.15 s);
    - above it a limit cycle (RMS tip displacement over 0.9-1.2 s above 1 cm) whose
      `frequency` and `rms_tip_displacement` outputs at 1.2 s (statistics.window = 0.3 s:
      over the whole periods in 0.9-1.2 s, from the internal steps) agree with the mean
      crossings and the RMS of the recorded tip over that window: the frequency within
      1e-4 (the same crossings, interpolated between samples 1e-3 s instead of 2e-4 s
      apart: ~1e-5 s per crossing from the harmonics' curvature; measured 6e-6), the RMS
      within 1 % (the recorded window holds a partial period: up to 1/(4 pi f W) = 1 % in
      RMS at 27 Hz; measured 0.5 %);
    - the load step scales the voltage per unit tip motion by |Z(10 kOhm)| / |Z(1 MOhm)|,
      Z = (R || r) / (1 + j w (R || r) C^S) (the patch as a current source, Eqs. 10-13),
      within 3 % (measured 0.2 %; the motion changes a little with the electrical damping).
    A failure points at src/coupled (onset, limit cycle) or src/piezo/circuit.rs (load step).
    """
    dtype = [("time", np.float64), ("flow_speed", np.float64), ("load_resistance", np.float64)]
    rows = [(0.0, 8.0, 1e6), (0.5, 8.0, 1e6), (0.6, 18.0, 1e6), (1.2, 18.0, 1e6), (1.2, 18.0, 1e4), (1.5, 18.0, 1e4)]
    res = simulate_fmu(fmu_path, fmi_type="CoSimulation", start_values={"preset": "coarse", "statistics.window": 0.3},
                       input=np.array(rows, dtype=dtype), stop_time=1.5, step_size=1e-3, output_interval=1e-3,
                       output=OUTPUTS + ["flow_speed", "load_resistance"])
    for name in OUTPUTS:
        assert np.all(np.isfinite(res[name])), name
    t, tip, v = res["time"], res["tip_displacement"], res["voltage"]
    window = lambda a, b: (t > a) & (t <= b)
    excited = np.abs(tip[window(0.0, 0.15)]).max()
    decayed = np.abs(tip[window(0.35, 0.5)]).max()
    assert decayed < 0.2 * excited, f"src/coupled: no decay below the onset ({decayed:.3e} vs {excited:.3e} m)"
    lco = window(0.9, 1.2)
    rms_tip = np.sqrt(np.mean(tip[lco] ** 2))
    assert rms_tip > 0.01, f"src/coupled: no limit cycle at 18 m/s (RMS tip {rms_tip:.3e} m)"
    x = tip[lco] - tip[lco].mean()
    up = np.flatnonzero((x[:-1] < 0) & (x[1:] >= 0))
    tl = t[lco]
    crossing = [tl[i] - x[i] * (tl[i + 1] - tl[i]) / (x[i + 1] - x[i]) for i in up]
    f_tip = (len(crossing) - 1) / (crossing[-1] - crossing[0])
    f_out = res["frequency"][np.searchsorted(t, 1.2)]
    assert abs(f_out / f_tip - 1) < 1e-4, f"src/model (frequency output): {f_out:.3f} Hz vs tip {f_tip:.3f} Hz"
    rms_out = res["rms_tip_displacement"][np.searchsorted(t, 1.2)]
    assert abs(rms_out / rms_tip - 1) < 0.01, f"src/model (rms_tip_displacement): {rms_out:.5e} vs {rms_tip:.5e} m"
    # the load step: voltage per tip motion scales with |Z|
    after = window(1.35, 1.5)
    ratio = (np.sqrt(np.mean(v[after] ** 2)) / np.sqrt(np.mean(tip[after] ** 2))) / (
        np.sqrt(np.mean(v[lco] ** 2)) / rms_tip)
    r_int = 400e6
    c_s = 0.829e-9  # C^S of the paper patch (N C_i, Eq. 11; tests/validation and README)
    w = 2 * np.pi * f_tip
    z = lambda r: abs((r * r_int / (r + r_int)) / (1 + 1j * w * (r * r_int / (r + r_int)) * c_s))
    expected = z(1e4) / z(1e6)
    assert abs(ratio / expected - 1) < 0.03, f"src/piezo/circuit.rs: V/tip ratio {ratio:.4e} vs |Z| ratio {expected:.4e}"
    print(f"onset ramp: decay {decayed / excited:.3f}, RMS tip {rms_tip * 1e3:.2f} mm at 18 m/s, "
          f"f {f_tip:.3f} Hz (output {f_out / f_tip - 1:+.1e} rel), RMS tip output {rms_out / rms_tip - 1:+.1e} rel, "
          f"load-step ratio {ratio:.4e} vs |Z| {expected:.4e}")


def make_slave(unzipped, model, name="fmpy", logging_on=False):
    """An FMU2Slave with a logger that records (status, category, message)."""
    return logging_slave(unzipped, model, name, logging_on=logging_on)


def initialize(slave, vr, flow_speed):
    slave.setupExperiment(startTime=0.0)
    slave.setString([vr("preset")], ["coarse"])
    slave.setReal([vr("flow_speed")], [flow_speed])
    slave.enterInitializationMode()
    slave.exitInitializationMode()


def ramp_inputs(k):
    """The shared scenario of tests/common/mod.rs (same arithmetic, same doubles)."""
    return 8.0 + 0.01 * float(k), (1e6 if k < 500 else 1e4)


def run(slave, vr, k0, steps, h=1e-3):
    vrs = [vr(n) for n in RECORDED]
    rows = []
    for k in range(k0, k0 + steps):
        u, r = ramp_inputs(k)
        slave.setReal([vr("flow_speed"), vr("load_resistance")], [u, r])
        slave.doStep(float(k) * h, h)
        rows.append(slave.getReal(vrs))
    return rows


def test_same_numbers_as_the_rust_fmi_importer(unzipped, model, vr, fmu_path):
    rust_csv = pathlib.Path(fmu_path).with_name("ramp_rust.csv")
    assert rust_csv.exists(), f"{rust_csv} missing: it is written by `cargo test --test fmu_import` (cargo xtask test runs it first)"
    lines = rust_csv.read_text().splitlines()
    assert lines[0].split(",") == RECORDED
    rust = [[float(x) for x in line.split(",")] for line in lines[1:]]
    slave, _ = make_slave(unzipped, model)
    initialize(slave, vr, 8.0)
    ours = run(slave, vr, 0, len(rust))
    slave.terminate()
    slave.freeInstance()
    assert len(ours) == 800
    mismatch = [(k, a, b) for k, (a, b) in enumerate(zip(ours, rust)) if a != b]
    assert mismatch == [], f"first mismatch at step {mismatch[0][0]}: fmpy {mismatch[0][1]} vs Rust {mismatch[0][2]}"


def test_state_round_trip_is_bit_identical(unzipped, model, vr):
    slave, _ = make_slave(unzipped, model)
    initialize(slave, vr, 15.0)
    run(slave, vr, 0, 200)
    state = slave.getFMUstate()
    blob = slave.serializeFMUstate(state)
    expected = run(slave, vr, 200, 200)
    slave.setFMUstate(state)
    assert run(slave, vr, 200, 200) == expected
    other, _ = make_slave(unzipped, model, "other")
    restored = other.deSerializeFMUstate(blob)
    other.setFMUstate(restored)
    assert run(other, vr, 200, 200) == expected
    slave.freeFMUstate(state)
    other.freeFMUstate(restored)
    for s in (slave, other):
        s.terminate()
        s.freeInstance()


def expect_error(call, log, needle):
    with pytest.raises(FMICallException) as e:
        call()
    assert e.value.status == 3, f"expected fmi2Error, got {e.value.status}"
    assert log and needle in log[-1][2], (needle, log[-3:])
    assert log[-1][1] == "logStatusError"


def test_illegal_calls_null_pointers_and_bad_values_are_errors_with_a_message(unzipped, model, vr):
    slave, log = make_slave(unzipped, model)
    expect_error(lambda: slave.doStep(0.0, 1e-3), log, "illegal call sequence")
    slave.reset()
    expect_error(lambda: slave.getReal([vr("voltage")]), log, "illegal call sequence")
    slave.reset()
    expect_error(lambda: slave.setReal([vr("load_resistance")], [-5.0]), log, "below its minimum")
    slave.reset()
    expect_error(lambda: slave.setReal([vr("flow_speed")], [math.nan]), log, "not a finite number")
    slave.reset()
    expect_error(lambda: slave.setReal([987654], [1.0]), log, "unknown value reference 987654")
    slave.reset()
    expect_error(lambda: slave.setString([vr("preset")], ["nope"]), log, "unknown preset")
    slave.reset()
    initialize(slave, vr, 15.0)
    expect_error(lambda: slave.fmi2GetReal(slave.component, None, 1, None), log, "null pointer")
    slave.reset()
    expect_error(lambda: slave.fmi2SetFMUstate(slave.component, None), log, "null pointer")
    slave.reset()
    expect_error(lambda: slave.deSerializeFMUstate(b"FHSTATE\0garbage"), log, "corrupted FMU state")
    slave.reset()
    initialize(slave, vr, 15.0)
    expect_error(lambda: slave.setReal([vr("beam.length")], [0.2]), log, "fixed parameter")
    slave.reset()
    initialize(slave, vr, 15.0)
    expect_error(lambda: slave.doStep(0.3, 1e-3), log, "does not match the model time")
    slave.reset()
    initialize(slave, vr, 15.0)
    expect_error(lambda: slave.doStep(0.0, -1e-3), log, "must be finite and > 0")
    slave.reset()
    initialize(slave, vr, 15.0)
    expect_error(lambda: slave.getDirectionalDerivative([vr("voltage")], [vr("flow_speed")], [1.0]), log,
                 "not supported")
    slave.reset()
    initialize(slave, vr, 15.0)
    slave.doStep(0.0, 0.01)
    assert slave.getRealStatus(fmi2LastSuccessfulTime) == 0.01
    assert slave.getBooleanStatus(fmi2Terminated) is False
    slave.terminate()
    slave.freeInstance()


def test_the_logger_is_silent_unless_logging_is_on(unzipped, model, vr):
    quiet, quiet_log = make_slave(unzipped, model, "quiet", logging_on=False)
    initialize(quiet, vr, 15.0)
    quiet.doStep(0.0, 1e-3)
    assert quiet_log == []
    loud, loud_log = make_slave(unzipped, model, "loud", logging_on=True)
    initialize(loud, vr, 15.0)
    assert any(c == "logCalls" and m == "fmi2DoStep" for _, c, m in loud_log) is False
    loud.doStep(0.0, 1e-3)
    assert any(c == "logCalls" and m == "fmi2DoStep" for _, c, m in loud_log)
    assert any(c == "logEvents" and "initialized" in m for _, c, m in loud_log)
    for s in (quiet, loud):
        s.terminate()
        s.freeInstance()


def test_the_shared_library_exports_only_fmi2_symbols(unzipped):
    so = pathlib.Path(unzipped) / "binaries" / "linux64" / "flutter_harvester.so"
    nm = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True)
    symbols = sorted(line.split()[-1] for line in nm.stdout.splitlines() if line.strip())
    assert symbols and all(s.startswith("fmi2") for s in symbols), symbols
    common_and_cs = {
        "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate", "fmi2FreeInstance",
        "fmi2SetupExperiment", "fmi2EnterInitializationMode", "fmi2ExitInitializationMode", "fmi2Terminate",
        "fmi2Reset", "fmi2GetReal", "fmi2GetInteger", "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal",
        "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate",
        "fmi2FreeFMUstate", "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
        "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives", "fmi2GetRealOutputDerivatives",
        "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus", "fmi2GetRealStatus", "fmi2GetIntegerStatus",
        "fmi2GetBooleanStatus", "fmi2GetStringStatus",
    }
    assert len(common_and_cs) == 34
    assert common_and_cs <= set(symbols), common_and_cs - set(symbols)


def test_instances_in_threads_match_serial_runs(unzipped, model, vr):
    import threading

    def scenario(i, out):
        slave, _ = make_slave(unzipped, model, f"thread{i}")
        initialize(slave, vr, 7.0 + 1.0 * i)
        rows = []
        for k in range(300):
            slave.setReal([vr("flow_speed")], [7.0 + 1.0 * i + 0.01 * k])
            slave.doStep(k * 1e-3, 1e-3)
            rows.append(slave.getReal([vr(n) for n in RECORDED]))
        slave.terminate()
        slave.freeInstance()
        out[i] = rows

    serial, parallel = {}, {}
    for i in range(3):
        scenario(i, serial)
    threads = [threading.Thread(target=scenario, args=(i, parallel)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert parallel == serial
    assert serial[0] != serial[1]
