"""The harvester FMU's Norton port co-simulated with the circuit FMU (issue 14, item 2):
a full-bridge rectifier charging a storage capacitor, by a plain fixed-step master.

Master (Gauss-Seidel on the grid t_n = n h, h = 1e-4 s): the harvester steps
[t_n, t_n+1] with `terminal_voltage` V_n held and returns `source_current` i_s,n (its
mean over the step); the circuit steps the same interval with i_s,n held (backward
Euler, C^S and r on its side, so the loop is stable); its `terminal_voltage` V_n+1
goes back to the harvester. Harvester: `fast`, `circuit.external = true`, 15 and
17 m/s, internal step `solver.time_step` = TIME_STEP = h (one per communication step);
circuit: C^S and r copied from the harvester's `patch_capacitance` and
`circuit.internal_resistance`, storage 10 uF and 100 uF from 0 V, no load, 2 s.

What is checked, per case (each a property the coupling must have, none computed by
the code under test):
- the loop is stable: |V| stays below 1 kV, every output finite;
- the port's energy: the work of the Norton source at the voltage the harvester holds,
  sum h V_n i_s,n, and at the voltage the circuit ends the step with,
  sum h V_n+1 i_s,n, differ only by the explicit coupling's lag of one step:
  tolerance w h sum h |V_n i_s,n| (w = 2 pi f; for a sinusoid the lag's error is
  (pi/4) w h of it);
- the circuit's own books: what the bridge delivered (`harvested_energy`) equals the
  storage's energy C_st V_st^2 / 2 (no load) to the backward-Euler dissipation of C_st,
  tolerance 1e-3;
- the storage charged, and no more than the source's work went into it;
- issue 14's reference: the stored energy at t = 2 s within 2 % of the monolithic run,
  the same rectifier and storage inside the harvester (`circuit.kind = rectifier`,
  solved with the beam by generalised-alpha Newton) at the same internal step, and
  the monolithic run's books: without a load the bridge's delivered energy equals the
  stored energy, tolerance 1e-3. Measured: -0.003 to -0.004 % in the four cases. This
  checks the coupling (port, circuit FMU, master), not the harvester's own step, which
  both runs share: halving `solver.time_step` from 1e-4 s moves the monolithic stored
  energy by -2.2 % (15 m/s) and -0.9 % (17 m/s) (docs/circuit-fmu.md, "Issue 14's
  comparison").
The stored energies at t = 2 s are reported (`pytest -s`).

Suspect on failure: flutter_circuit::model (do_step), flutter_physics::piezo::rectifier,
the harvester's Norton port (flutter_harvester::model, source_current), or the
monolithic rectifier (flutter_physics::coupled::system).
Cost: 4 x (20 000 co-simulated + 20 000 monolithic) internal harvester steps on
`fast`: 324 s of wall time for the four, one after the other, on the 2-core machine
shared with two other simulations. With TIME_STEP = 5e-5 s (twice the steps, each with
twice the wake rows) the four took 2981 s against 560 s now, both in pytest-xdist's two
workers on the same loaded machine.
"""

import math
import os
import pathlib

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
HARVESTER = os.environ.get("FLUTTER_HARVESTER_FAST_FMU", str(ROOT / "target" / "fmu" / "FlutterHarvester_fast.fmu"))
CIRCUIT = os.environ.get("FLUTTER_CIRCUIT_FMU", str(ROOT / "target" / "fmu" / "FlutterCircuit.fmu"))
H = 1e-4
T_END = 2.0
# The harvester's internal step (`solver.time_step`) in both runs of the comparison
# with the monolithic reference: the communication step itself (the harvester's own
# step error is common to both runs and is not what the test checks: the monolithic
# run moves by 2.2 % at 15 m/s when this step is halved, docs/circuit-fmu.md).
# Several internal steps per communication step in the port's mean source current
# are checked by tests/python/test_norton_port.py (h = 1e-3 s on `fast` and `medium`).
TIME_STEP = H
# Stored energy at T_END, co-simulation against the monolithic run (issue 14).
MONOLITHIC_TOLERANCE = 0.02
CASES = [(15.0, 10e-6), (15.0, 100e-6), (17.0, 10e-6), (17.0, 100e-6)]


class Slave:
    """An fmpy co-simulation instance with its value references by name."""

    def __init__(self, path, name):
        md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)

    def real(self, name):
        return self.fmu.getReal([self.vr[name]])[0]

    def set_real(self, name, x):
        self.fmu.setReal([self.vr[name]], [x])


def fast_harvester(name, flow_speed, time_step=None):
    """The `fast` harvester FMU at `flow_speed`, in configuration mode; `time_step`:
    its `solver.time_step` (None: the preset's, 5e-4 s, so that the internal step is
    the communication step below it)."""
    harvester = Slave(HARVESTER, name)
    if "preset" in harvester.vr:
        harvester.fmu.setString([harvester.vr["preset"]], ["fast"])
    harvester.set_real("flow_speed", flow_speed)
    if time_step is not None:
        harvester.set_real("solver.time_step", time_step)
    return harvester


def cosimulate(flow_speed, storage, t_end=T_END, time_step=None):
    """The master loop; per step V_n, i_s,n, V_n+1 and the circuit's storage outputs; the
    harvester's frequency at the end, C^S and r. `time_step`: the harvester's internal
    step (`fast_harvester`)."""
    harvester = fast_harvester("harvester", flow_speed, time_step)
    harvester.fmu.setBoolean([harvester.vr["circuit.external"]], [True])
    harvester.fmu.enterInitializationMode()
    harvester.fmu.exitInitializationMode()
    circuit = Slave(CIRCUIT, "circuit")
    circuit.fmu.enterInitializationMode()
    c_s, r = harvester.real("patch_capacitance"), harvester.real("circuit.internal_resistance")
    circuit.set_real("patch.capacitance", c_s)
    circuit.set_real("patch.internal_resistance", r)
    circuit.set_real("storage.capacitance", storage)
    circuit.set_real("load.resistance", 1e300)
    circuit.fmu.exitInitializationMode()
    n = int(round(t_end / H))
    rows = np.empty((n, 5))
    v, t = 0.0, 0.0
    for k in range(n):
        harvester.set_real("terminal_voltage", v)
        harvester.fmu.doStep(t, H)
        i_s = harvester.real("source_current")
        circuit.set_real("source_current", i_s)
        circuit.fmu.doStep(t, H)
        v_next = circuit.real("terminal_voltage")
        rows[k] = (v, i_s, v_next, circuit.real("stored_energy"), circuit.real("harvested_energy"))
        v, t = v_next, (k + 1) * H
    frequency = harvester.real("frequency")
    for s in (harvester, circuit):
        s.fmu.terminate()
        s.fmu.freeInstance()
    return rows, frequency, c_s, r


def monolithic(flow_speed, storage, time_step, t_end=T_END, step=0.01):
    """The same rectifier and storage inside the harvester (`circuit.kind = rectifier`,
    the circuit FMU's start values, no load), solved monolithically with the beam at the
    internal step `time_step`; communication step `step` (the inputs are constant, so
    it changes nothing). Returns the outputs at `t_end`."""
    harvester = fast_harvester("monolithic", flow_speed, time_step)
    harvester.fmu.setInteger([harvester.vr["circuit.kind"]], [2])  # rectifier
    harvester.set_real("storage.capacitance", storage)
    harvester.set_real("load.resistance", 1e300)
    harvester.fmu.enterInitializationMode()
    harvester.fmu.exitInitializationMode()
    for k in range(int(round(t_end / step))):
        harvester.fmu.doStep(k * step, step)
    names = ["stored_energy", "storage_voltage", "rectified_energy", "harvested_energy", "frequency"]
    out = {name: harvester.real(name) for name in names}
    harvester.fmu.terminate()
    harvester.fmu.freeInstance()
    return out


@pytest.mark.skipif(not os.path.exists(HARVESTER), reason=f"{HARVESTER} is missing: `cargo xtask fmu`")
@pytest.mark.parametrize("flow_speed,storage", CASES)
def test_harvester_charges_storage_through_the_circuit_fmu(flow_speed, storage):
    assert os.path.exists(CIRCUIT), f"{CIRCUIT} is missing: build it with `cargo xtask fmu`"
    rows, frequency, _, _ = cosimulate(flow_speed, storage, time_step=TIME_STEP)
    v_held, i_s, v_end, stored, harvested = rows.T
    case = f"{flow_speed} m/s, {storage * 1e6:g} uF"
    assert np.all(np.isfinite(rows)), f"{case}: non-finite outputs"
    assert np.max(np.abs(v_end)) < 1e3, f"{case}: the loop diverged, max |V| = {np.max(np.abs(v_end))} V"

    work_held = H * np.sum(v_held * i_s)
    work_end = H * np.sum(v_end * i_s)
    scale = H * np.sum(np.abs(v_held * i_s))
    omega = 2.0 * math.pi * frequency
    assert frequency > 10.0, f"{case}: the harvester does not flutter (frequency {frequency} Hz)"
    assert abs(work_end - work_held) <= omega * H * scale, (
        f"{case}: port energy at held and end voltage {work_held:.6e} J, {work_end:.6e} J differ more than "
        f"w h = {omega * H:.3e} of {scale:.6e} J (flutter_circuit::model or the harvester's source_current)")

    assert stored[-1] > 0.0, f"{case}: the storage did not charge"
    assert stored[-1] <= work_end, f"{case}: stored {stored[-1]:.6e} J exceeds the source's work {work_end:.6e} J"
    assert abs(harvested[-1] - stored[-1]) <= 1e-3 * stored[-1], (
        f"{case}: bridge delivered {harvested[-1]:.6e} J, storage holds {stored[-1]:.6e} J "
        "(flutter_physics::piezo::rectifier energy books)")
    v_st = math.sqrt(2.0 * stored[-1] / storage)
    print(f"\n{case}: stored energy at t = {T_END} s: {stored[-1]:.6e} J (V_st = {v_st:.4f} V), "
          f"source work {work_end:.6e} J, frequency {frequency:.2f} Hz, max |V| {np.max(np.abs(v_end)):.3f} V")

    reference = monolithic(flow_speed, storage, TIME_STEP)
    difference = stored[-1] / reference["stored_energy"] - 1.0
    print(f"{case}: monolithic stored energy {reference['stored_energy']:.6e} J, co-simulation {difference:+.3%}")
    assert abs(difference) <= MONOLITHIC_TOLERANCE, (
        f"{case}: co-simulated stored energy {stored[-1]:.6e} J is {difference:+.2%} off the monolithic "
        f"{reference['stored_energy']:.6e} J (tolerance {MONOLITHIC_TOLERANCE:.0%}): the Norton port "
        "(flutter_harvester::model source_current), flutter_circuit::model, or the monolithic rectifier "
        "(flutter_physics::coupled::system)")
    assert abs(reference["rectified_energy"] - reference["stored_energy"]) <= 1e-3 * reference["stored_energy"], (
        f"{case}: monolithic bridge energy {reference['rectified_energy']:.6e} J, stored "
        f"{reference['stored_energy']:.6e} J without a load (flutter_physics::coupled::harvester books)")
