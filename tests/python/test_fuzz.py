"""Fuzzing of FMI call sequences through fmpy's low-level FMU2Slave (the Rust twin is
tests/fmu_fuzz.rs). A fixed seed draws SEQUENCES random sequences of calls and
arguments; each status is checked against the FMI 2.0 co-simulation state machine
(the standard's table of allowed calls per state, written out here independently of
src/fmi2/states.rs) and the statuses FMI 2.0 allows for the call:

- a call not allowed in the current state is fmi2Error;
- an allowed call returns one of the statuses allowed for it, exactly the predicted
  one where the arguments decide (NaN, unknown value reference, wrong time);
- never fmi2Warning, fmi2Fatal, fmi2Pending; every non-OK status is logged with a
  message naming the function; every fmi2GetReal value is finite;
- no call takes longer than MAX_CALL_SECONDS.

Instances are freed exactly once (a freed instance pointer is dangling: calling into it
is undefined behaviour on the importer's side); terminate and reset are repeated freely.
"""

import math
import random
import time
from collections import Counter
from ctypes import byref, c_double, c_int, c_size_t, c_uint, create_string_buffer

from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2FMUstate

from test_fmu import make_slave

SEED = 20261213
SEQUENCES = 400
MAX_CALLS = 50
MAX_CALL_SECONDS = 20.0
COARSE_DT = 2e-4

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)
NAMES = ["OK", "Warning", "Discard", "Error", "Fatal", "Pending"]

# FMI 2.0.4, section 4.2.4: the states in which each co-simulation function may be called.
INST, INIT, DONE, FAIL, CANC, TERM, ERR = "instantiated", "init", "stepComplete", "stepFailed", "stepCanceled", "terminated", "error"
SETTABLE = {INST, INIT, DONE, FAIL, CANC, TERM, ERR}
GETTABLE = {INIT, DONE, FAIL, CANC, TERM, ERR}
ALLOWED = {
    "fmi2SetupExperiment": {INST},
    "fmi2EnterInitializationMode": {INST},
    "fmi2ExitInitializationMode": {INIT},
    "fmi2Terminate": {DONE, FAIL, CANC},
    "fmi2Reset": SETTABLE,
    "fmi2GetReal": GETTABLE,
    "fmi2SetReal": {INST, INIT, DONE},
    "fmi2SetString": {INST, INIT, DONE},
    "fmi2GetFMUstate": SETTABLE,
    "fmi2SetFMUstate": SETTABLE,
    "fmi2FreeFMUstate": SETTABLE,
    "fmi2SerializedFMUstateSize": SETTABLE,
    "fmi2SerializeFMUstate": SETTABLE,
    "fmi2DeSerializeFMUstate": SETTABLE,
    "fmi2DoStep": {DONE},
    "fmi2GetRealStatus": {DONE, FAIL, CANC, TERM},
    "fmi2GetBooleanStatus": {DONE, FAIL, CANC, TERM},
    "fmi2CancelStep": set(),  # only while an asynchronous step runs: never here
}

NASTY = [math.nan, math.inf, -math.inf, 1.7976931348623157e308, -1e300, 5e-324, 0.0, -0.0, -1.0, 1e16, 1e-12]
CHEAP = {"flow_speed": (0.0, 16.0), "load_resistance": (1.0, 1e12), "statistics.window": (1e-3, 10.0),
         "damping.alpha": (0.0, 50.0), "excitation.force": (-0.2, 0.2), "fluid.density": (0.0, 3.0)}


class Fuzz:
    def __init__(self, slave, log, model, vr):
        self.s, self.log, self.model, self.vr = slave, log, model, vr
        self.vars = {v.valueReference: v for v in model.modelVariables}
        self.state, self.phase, self.time, self.stop = INST, "conf", 0.0, None
        self.saved = {}  # slot -> (fmi2FMUstate, snapshot)
        self.blobs = {}  # slot -> (bytes, snapshot)
        self.seen = 0
        self.tally = Counter()
        self.slowest = (0.0, "")

    def snapshot(self):
        return (self.phase, self.time, self.stop)

    def restore(self, snap):
        self.phase, self.time, self.stop = snap
        self.state = {"conf": INST, "init": INIT}.get(self.phase, DONE)

    def call(self, fname, fn, expect, what):
        """Calls `fn` (which returns the status or raises FMICallException) and checks it."""
        t0 = time.perf_counter()
        try:
            status = fn()
        except FMICallException as e:
            status = e.status
        secs = time.perf_counter() - t0
        if secs > self.slowest[0]:
            self.slowest = (secs, what)
        assert secs < MAX_CALL_SECONDS, f"{what} took {secs:.1f} s (hang?)"
        self.tally[(fname, status)] += 1
        assert status in (OK, DISCARD, ERROR), f"{what}: undocumented status {status}; log {self.log[self.seen:]}"
        if self.state not in ALLOWED[fname]:
            assert status == ERROR, f"{what} in state {self.state}: must be fmi2Error, got {NAMES[status]}"
        else:
            assert status in expect, f"{what} in state {self.state}: {NAMES[status]} not in {[NAMES[x] for x in expect]}; log {self.log[self.seen:]}"
        if status != OK:
            new = self.log[self.seen:]
            assert any(l[0] == status and l[2].startswith(fname) and len(l[2]) > len(fname) + 4 for l in new), \
                f"{what} returned {NAMES[status]} without a message naming {fname}: {new}"
        self.seen = len(self.log)
        if status == ERROR:
            self.state = ERR
        return status

    def real_ok(self, vr, x):
        v = self.vars.get(vr)
        if v is None or v.type != "Real" or v.causality in ("output", "calculatedParameter"):
            return False
        if v.causality == "parameter" and self.phase == "sim":
            return False
        lo = float(v.min) if v.min is not None else -math.inf
        hi = float(v.max) if v.max is not None else math.inf
        return math.isfinite(x) and lo <= x <= hi

    # ---- the calls ------------------------------------------------------------------

    def initialize(self):
        s = self.s
        if self.call("fmi2EnterInitializationMode", lambda: s.fmi2EnterInitializationMode(s.component), {OK}, "enter") == OK:
            self.state, self.phase = INIT, "init"
        if self.call("fmi2ExitInitializationMode", lambda: s.fmi2ExitInitializationMode(s.component), {OK, ERROR}, "exit") == OK:
            self.state, self.phase = DONE, "sim"

    def reset(self, reinit):
        s = self.s
        if self.call("fmi2Reset", lambda: s.fmi2Reset(s.component), {OK}, "reset") == OK:
            self.state, self.phase, self.time, self.stop = INST, "conf", 0.0, None
            s.setString([self.vr("preset")], ["coarse"])
            self.seen = len(self.log)
            if reinit:
                self.initialize()

    def op(self, rng):
        s, vr = self.s, self.vr
        kind = rng.choices(
            ["setup", "enter", "exit", "terminate", "reset", "setReal", "getReal", "doStep", "getState",
             "setState", "freeState", "serialize", "deserialize", "status", "preset", "cancel"],
            weights=[1, 2, 2, 1, 4, 8, 6, 24, 3, 3, 2, 3, 3, 3, 1, 1])[0]
        if kind == "setup":
            start = rng.choice([0.0, 0.0, 1.5, math.nan])
            stop = rng.choice([None, 10.0, 1e-3, -1.0])
            ok = math.isfinite(start) and (stop is None or stop >= start)
            st = self.call("fmi2SetupExperiment", lambda: s.fmi2SetupExperiment(
                s.component, 0, 0.0, start, 0 if stop is None else 1, 0.0 if stop is None else stop),
                {OK} if ok else {ERROR}, f"setupExperiment({start}, {stop})")
            if st == OK:
                self.time, self.stop = start, stop
        elif kind == "enter":
            if self.call("fmi2EnterInitializationMode", lambda: s.fmi2EnterInitializationMode(s.component), {OK}, "enter") == OK:
                self.state, self.phase = INIT, "init"
        elif kind == "exit":
            if self.call("fmi2ExitInitializationMode", lambda: s.fmi2ExitInitializationMode(s.component), {OK, ERROR}, "exit") == OK:
                self.state, self.phase = DONE, "sim"
        elif kind == "terminate":
            if self.call("fmi2Terminate", lambda: s.fmi2Terminate(s.component), {OK}, "terminate") == OK:
                self.state = TERM
        elif kind == "reset":
            self.reset(reinit=rng.random() < 0.8)
        elif kind == "setReal":
            cheap = [r for r, v in self.vars.items() if v.name in CHEAP]
            refs = [rng.choice(cheap) if rng.random() < 0.7 else rng.choice(list(self.vars)) if rng.random() < 0.9
                    else rng.randrange(0, 2**32) for _ in range(rng.randint(1, 3))]
            values = []
            for r in refs:
                v = self.vars.get(r)
                if v is not None and v.name in CHEAP and rng.random() < 0.75:
                    lo, hi = CHEAP[v.name]
                    values.append(rng.uniform(lo, hi))
                else:
                    values.append(rng.choice(NASTY))
            ok = all(self.real_ok(r, x) for r, x in zip(refs, values))
            n = len(refs)
            self.call("fmi2SetReal", lambda: s.fmi2SetReal(s.component, (c_uint * n)(*refs), n, (c_double * n)(*values)),
                      {OK} if ok else {ERROR}, f"setReal({refs}, {values})")
        elif kind == "getReal":
            reals = [r for r, v in self.vars.items() if v.type == "Real"]
            refs = [rng.choice(reals) if rng.random() < 0.9 else rng.randrange(0, 2**32) for _ in range(rng.randint(1, 4))]
            n = len(refs)
            out = (c_double * n)()
            known = all(r in self.vars and self.vars[r].type == "Real" for r in refs)
            expect = {ERROR} if not known else ({OK} if self.phase == "sim" else {OK, ERROR})
            if self.call("fmi2GetReal", lambda: s.fmi2GetReal(s.component, (c_uint * n)(*refs), n, out), expect, f"getReal({refs})") == OK:
                assert all(math.isfinite(x) for x in out), f"getReal({refs}) = {list(out)}"
        elif kind == "doStep":
            if self.state != DONE and rng.random() < 0.5:
                self.reset(reinit=True)
            h = rng.choice([1e-4, 2e-4, 5e-4, 1e-3, 2e-3] * 3 + [0.0, -1e-3, math.nan, math.inf, 1e-300, 1e300])
            t = self.time if rng.random() < 0.9 else rng.choice([self.time + 1.0, math.nan, self.time - 1e-3])
            t_ok = math.isfinite(t) and abs(t - self.time) <= 1e-9 * max(abs(self.time), 1.0)
            h_ok = math.isfinite(h) and h >= 1e-9 * COARSE_DT and t + h > t and math.ceil(h / COARSE_DT - 1e-9) <= 1e12
            stop_ok = self.stop is None or t + h <= self.stop + 1e-9 * max(abs(self.stop), 1.0)
            expect = {OK, DISCARD} if (t_ok and h_ok and stop_ok) else {ERROR}
            st = self.call("fmi2DoStep", lambda: s.fmi2DoStep(s.component, t, h, 1), expect, f"doStep({t}, {h})")
            if st == OK:
                self.time = t + h
            elif st == DISCARD:
                # The FMU stays at its communication point, in stepComplete, and does not
                # ask to terminate (it used to stop at the failed sub-step, in stepFailed).
                assert s.getRealStatus(2) == self.time, (s.getRealStatus(2), self.time)
                self.seen = len(self.log)
        elif kind == "getState":
            slot = rng.randrange(2)
            state = self.saved[slot][0] if slot in self.saved else fmi2FMUstate()
            if self.call("fmi2GetFMUstate", lambda: s.fmi2GetFMUstate(s.component, byref(state)), {OK}, "getFMUstate") == OK:
                self.saved[slot] = (state, self.snapshot())
        elif kind == "setState":
            slot = rng.randrange(2)
            if slot in self.saved:
                state, snap = self.saved[slot]
                if self.call("fmi2SetFMUstate", lambda: s.fmi2SetFMUstate(s.component, state), {OK}, "setFMUstate") == OK:
                    self.restore(snap)
            else:
                self.call("fmi2SetFMUstate", lambda: s.fmi2SetFMUstate(s.component, None), {ERROR}, "setFMUstate(NULL)")
        elif kind == "freeState":
            slot = rng.randrange(2)
            if slot in self.saved:
                state, _ = self.saved[slot]
                if self.call("fmi2FreeFMUstate", lambda: s.fmi2FreeFMUstate(s.component, byref(state)), {OK}, "freeFMUstate") == OK:
                    assert not state, "fmi2FreeFMUstate must set the handle to NULL"
                    del self.saved[slot]
        elif kind == "serialize":
            slot = rng.randrange(2)
            if slot in self.saved and self.state in SETTABLE:
                state, snap = self.saved[slot]
                size = c_size_t()
                self.call("fmi2SerializedFMUstateSize", lambda: s.fmi2SerializedFMUstateSize(s.component, state, byref(size)), {OK}, "size")
                short = rng.random() < 0.2
                n = size.value - (1 if short else 0)
                buf = create_string_buffer(max(n, 1))
                if self.call("fmi2SerializeFMUstate", lambda: s.fmi2SerializeFMUstate(s.component, state, buf, n),
                             {ERROR} if short else {OK}, f"serialize(short={short})") == OK:
                    self.blobs[slot] = (buf.raw[:n], snap)
        elif kind == "deserialize":
            slot = rng.randrange(2)
            good = None
            if slot in self.blobs and rng.random() < 0.6:
                data, good = self.blobs[slot]
            elif slot in self.blobs:
                data = bytearray(self.blobs[slot][0])
                how = rng.choice(["flip", "truncate", "header"])
                if how == "flip":
                    i = rng.randrange(len(data))
                    data[i] ^= 1 << rng.randrange(8)
                elif how == "truncate":
                    data = data[: rng.randrange(len(data))]
                else:
                    data[rng.randrange(28)] ^= 0xFF
                data = bytes(data)
            else:
                data = bytes(rng.randrange(256) for _ in range(rng.randrange(0, 80)))
            state = fmi2FMUstate()
            buf = create_string_buffer(data, size=max(len(data), 1))
            st = self.call("fmi2DeSerializeFMUstate", lambda: s.fmi2DeSerializeFMUstate(s.component, buf, len(data), byref(state)),
                           {OK} if good is not None else {ERROR}, f"deserialize({len(data)} bytes, good={good is not None})")
            if st == OK:
                # a second handle: keep it in slot 2 + slot
                old = self.saved.pop(2 + slot, None)
                if old is not None and self.state in SETTABLE:
                    self.call("fmi2FreeFMUstate", lambda: s.fmi2FreeFMUstate(s.component, byref(old[0])), {OK}, "freeFMUstate")
                self.saved[2 + slot] = (state, good)
        elif kind == "status":
            if rng.random() < 0.5:
                k = rng.choice([2, 2, 0, 3])
                out = c_double()
                if self.call("fmi2GetRealStatus", lambda: s.fmi2GetRealStatus(s.component, k, byref(out)),
                             {OK} if k == 2 else {DISCARD}, f"getRealStatus({k})") == OK:
                    assert out.value == self.time, (out.value, self.time)
            else:
                k = rng.choice([3, 3, 0, 2])
                out = c_int()
                if self.call("fmi2GetBooleanStatus", lambda: s.fmi2GetBooleanStatus(s.component, k, byref(out)),
                             {OK} if k == 3 else {DISCARD}, f"getBooleanStatus({k})") == OK:
                    assert not out.value, "fmi2Terminated: a discard leaves the FMU where it goes on"
        elif kind == "preset":
            name = rng.choice(["coarse", "coarse", "no_such_preset", "%s%n%x"])
            ok = name == "coarse" and self.phase != "sim"
            self.call("fmi2SetString", lambda: s.fmi2SetString(s.component, (c_uint * 1)(vr("preset")), 1,
                                                                (c_char_p_array(name))), {OK} if ok else {ERROR}, f"setString({name})")
        elif kind == "cancel":
            self.call("fmi2CancelStep", lambda: s.fmi2CancelStep(s.component), {ERROR}, "cancelStep")


def c_char_p_array(text):
    from ctypes import c_char_p
    return (c_char_p * 1)(text.encode())


def test_fuzzed_call_sequences_never_crash_hang_or_return_an_undocumented_status(unzipped, model, vr):
    rng = random.Random(SEED)
    tally, calls, slowest = Counter(), 0, (0.0, "")
    t0 = time.perf_counter()
    for k in range(SEQUENCES):
        slave, log = make_slave(unzipped, model, f"fuzz{k}")
        f = Fuzz(slave, log, model, vr)
        slave.setString([vr("preset")], ["coarse"])
        if rng.random() < 0.8:
            f.initialize()
        for _ in range(rng.randint(1, MAX_CALLS)):
            f.op(rng)
        for state, _ in list(f.saved.values()):
            if f.state in SETTABLE:
                f.call("fmi2FreeFMUstate", lambda: slave.fmi2FreeFMUstate(slave.component, byref(state)), {OK}, "final free")
        slave.freeInstance()
        tally.update(f.tally)
        calls += sum(f.tally.values())
        slowest = max(slowest, f.slowest)
    by_status = Counter()
    for (_, st), n in tally.items():
        by_status[NAMES[st]] += n
    print(f"\nfuzz (fmpy): {SEQUENCES} sequences, {calls} calls in {time.perf_counter() - t0:.1f} s; "
          f"statuses {dict(by_status)}; slowest call {slowest[0]:.2f} s ({slowest[1]})")
    for (fname, st), n in sorted(tally.items()):
        print(f"  {fname:<30} {NAMES[st]:<8} {n}")
    for needed, status, at_least in [("fmi2DoStep", OK, 300), ("fmi2SetFMUstate", OK, 20),
                                     ("fmi2DeSerializeFMUstate", OK, 5), ("fmi2ExitInitializationMode", OK, 100)]:
        assert tally[(needed, status)] >= at_least, f"{needed} returned {NAMES[status]} only {tally[(needed, status)]} times"
