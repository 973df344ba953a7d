"""One sweep point: one FMU instance, driven through fmpy, until it settles.

This is the code a Dask worker runs (and the serial mode, unchanged). It needs only
the FMU's bytes (an :class:`FmuArchive`, extracted once per process), the point's
description and, for a chain point, the previous point's result, whose ``state`` is
the serialized FMU state (fmi2SerializeFMUstate) the point continues from
(fmi2DeSerializeFMUstate + fmi2SetFMUstate in a fresh instance).

A point never raises: an fmi2Discard is the outcome ``status = "discard"`` with the
FMU's message and the data up to the last communication point; an fmi2Error or any
other exception is ``status = "error"``; a chain point whose predecessor left no
state is ``status = "skipped"``.
"""

from __future__ import annotations

import atexit
import ctypes
import hashlib
import math
import os
import pathlib
import shutil
import tempfile
import time
import traceback
from dataclasses import dataclass

import numpy as np

from .settle import Settings, is_settled, relative_change

#: fmi2Status codes (FMI 2.0 standard).
FMI2_DISCARD = 2

#: The outputs recorded at every communication point (the trace of a point);
#: ``probe_displacement`` is the beam at ``probe.position`` (the tip unless set).
TRACE = ("tip_displacement", "voltage", "power", "probe_displacement")

#: The FMU's statistics over its trailing ``statistics.window`` (the whole periods of
#: the tip displacement in it), read at every window's end and at the point's end.
STATISTICS = ("frequency", "rms_tip_displacement", "rms_voltage", "mean_power")


@dataclass(frozen=True)
class FmuArchive:
    """The .fmu file's bytes and their SHA-256, shipped to the workers, with its
    siblings by preset: ``cargo xtask fmu`` builds one FMU per preset next to the
    generic one (``FlutterHarvester_fast.fmu``, ...), whose start values are that
    preset. A point runs in its preset's FMU, so a parameter it sets to the generic
    FMU's start value still overrides the preset (in the generic FMU a parameter
    written with exactly its start value leaves the selected preset's value)."""

    digest: str
    data: bytes
    siblings: tuple = ()

    @classmethod
    def from_path(cls, path: str | os.PathLike) -> "FmuArchive":
        path = pathlib.Path(path)
        prefix = path.stem + "_"
        siblings = tuple(
            (p.stem[len(prefix):], cls._read(p)) for p in sorted(path.parent.glob(prefix + "*.fmu")) if p != path
        )
        own = cls._read(path)
        return cls(own.digest, own.data, siblings)

    @classmethod
    def _read(cls, path: pathlib.Path) -> "FmuArchive":
        data = path.read_bytes()
        return cls(hashlib.sha256(data).hexdigest(), data)

    def for_preset(self, preset: str) -> "FmuArchive":
        """The FMU whose start values are ``preset`` (this one when there is none)."""
        return dict(self.siblings).get(preset, self)


class _Unpacked:
    """An FMU extracted in this process: directory, model description, value references.

    The shared library is also opened once here and kept open for the life of the
    process, so that freeing an instance (fmpy then closes its own handle) never
    unloads the library while threads it started are still alive.
    """

    def __init__(self, archive: FmuArchive):
        from fmpy import extract, read_model_description

        self.directory = tempfile.mkdtemp(prefix="flutter_sweep_")
        atexit.register(shutil.rmtree, self.directory, True)
        path = os.path.join(self.directory, "model.fmu")
        with open(path, "wb") as f:
            f.write(archive.data)
        extract(path, os.path.join(self.directory, "fmu"))
        self.unzipped = os.path.join(self.directory, "fmu")
        self.model = read_model_description(path)
        self.variables = {v.name: v for v in self.model.modelVariables}
        identifier = self.model.coSimulation.modelIdentifier
        self._library = ctypes.CDLL(os.path.join(self.unzipped, "binaries", "linux64", identifier + ".so"))

    def vr(self, name: str) -> int:
        try:
            return self.variables[name].valueReference
        except KeyError:
            raise ValueError(f"the FMU has no variable called {name!r}") from None


_UNPACKED: dict[str, _Unpacked] = {}


def unpacked(archive: FmuArchive) -> _Unpacked:
    if archive.digest not in _UNPACKED:
        _UNPACKED[archive.digest] = _Unpacked(archive)
    return _UNPACKED[archive.digest]


class _Instance:
    """An fmpy FMU2Slave with a logger that keeps (status, category, message)."""

    def __init__(self, fmu: _Unpacked, name: str):
        from fmpy.fmi2 import (
            FMU2Slave,
            fmi2CallbackAllocateMemoryTYPE,
            fmi2CallbackFreeMemoryTYPE,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
        )
        from fmpy.logging import addLoggerProxy

        self.fmu = fmu
        self.log: list[tuple[int, str, str]] = []

        def logger(env, instance, status, category, message):
            self.log.append((status, category.decode(errors="replace"), message.decode(errors="replace")))

        callbacks = fmi2CallbackFunctions()
        callbacks.logger = fmi2CallbackLoggerTYPE(logger)
        # canNotUseMemoryManagementFunctions="true": the FMU never calls these.
        callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(lambda n, size: None)
        callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(lambda p: None)
        addLoggerProxy(ctypes.byref(callbacks))  # formats the variadic message natively
        self._keep_alive = (callbacks, logger)
        self.slave = FMU2Slave(
            guid=fmu.model.guid,
            unzipDirectory=fmu.unzipped,
            modelIdentifier=fmu.model.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.slave.instantiate(callbacks=callbacks, loggingOn=False)
        # only warnings and discards (errors are always logged): all off, then these on
        self.slave.setDebugLogging(False, [])
        self.slave.setDebugLogging(True, ["logStatusWarning", "logStatusDiscard"])

    def set_value(self, name: str, value) -> None:
        v = self.fmu.variables.get(name)
        if v is None:
            raise ValueError(f"the FMU has no variable called {name!r}")
        vr = [v.valueReference]
        if v.type == "Real":
            self.slave.setReal(vr, [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.slave.setInteger(vr, [_integer(name, value, v)])
        elif v.type == "Boolean":
            self.slave.setBoolean(vr, [_boolean(name, value)])
        else:
            self.slave.setString(vr, [str(value)])

    def messages(self) -> str:
        return "; ".join(m for _, _, m in self.log)

    def serialized_state(self) -> bytes:
        state = self.slave.getFMUstate()
        try:
            return bytes(self.slave.serializeFMUstate(state))
        finally:
            self.slave.freeFMUstate(state)

    def restore(self, blob: bytes) -> None:
        state = self.slave.deSerializeFMUstate(blob)
        try:
            self.slave.setFMUstate(state)
        finally:
            self.slave.freeFMUstate(state)

    def close(self) -> None:
        for call in (self.slave.terminate, self.slave.freeInstance):
            try:
                call()
            except Exception:  # after a discard or an error, terminate may be refused
                pass


def _integer(name, value, variable) -> int:
    if isinstance(value, str) and variable.type == "Enumeration":
        items = {item.name: int(item.value) for item in variable.declaredType.items}
        if value in items:
            return items[value]
    as_float = float(value)
    if as_float != int(as_float):
        raise ValueError(f"{name} is an integer, got {value!r}")
    return int(as_float)


def _boolean(name, value) -> bool:
    if isinstance(value, bool):
        return value
    if str(value).lower() in ("true", "1"):
        return True
    if str(value).lower() in ("false", "0"):
        return False
    raise ValueError(f"{name} is a boolean, got {value!r}")


def _base_result(point: dict) -> dict:
    return {
        "index": point["index"],
        "sweep": point["sweep"],
        "series": point["series"],
        "position": point["position"],
        "values": dict(point["values"]),
        "start": point["start"],
        "status": "error",
        "settled": False,
        "reason": "",
        "message": "",
        "t_start": math.nan,
        "t_end": math.nan,
        "frequency": math.nan,
        "rms_tip_displacement": math.nan,
        "rms_voltage": math.nan,
        "mean_power": math.nan,
        "change_displacement": math.nan,
        "change_voltage": math.nan,
        "wall_time": 0.0,
        "trace": {"time": [], **{name: [] for name in TRACE}},
        "state": None,
        "state_time": math.nan,
    }


def _report_progress(index: int, t: float, t_max: float) -> None:
    """Publishes the simulated time of a running point (Dask worker event; no-op elsewhere)."""
    try:
        from distributed import get_worker

        worker = get_worker()
    except (ImportError, ValueError):
        return
    worker.log_event("flutter-sweep-progress", {"index": index, "t": t, "t_max": t_max})


def run_point(archive: FmuArchive, point: dict, previous: dict | None = None, progress=None) -> dict:
    """Simulates one point (see the module docs). ``progress(index, t, t_max)`` is
    called about once a second with the simulated time; by default it publishes a
    Dask worker event when running in a worker."""
    wall0 = time.perf_counter()
    result = _base_result(point)
    report = progress or _report_progress
    settings = Settings.from_dict(point.get("settings"))
    instance = None
    try:
        fmu = unpacked(archive.for_preset(point["preset"]))
        if point["start"] != "rest" and (previous is None or previous.get("state") is None):
            result["status"] = "skipped"
            result["message"] = "the previous point of the chain left no state to continue from"
            return result
        instance = _Instance(fmu, f"point{point['index']}")
        if point["start"] == "rest":
            instance.slave.setupExperiment(startTime=0.0)
            instance.set_value("preset", point["preset"])
            for name, value in point["set"].items():
                instance.set_value(name, value)
            for name, value in point["values"].items():
                instance.set_value(name, value)
            instance.set_value("statistics.window", _statistics_window(point, settings))
            instance.slave.enterInitializationMode()
            instance.slave.exitInitializationMode()
            t0 = 0.0
        else:
            instance.restore(previous["state"])
            _check_statistics_window(instance, settings)
            t0 = previous["state_time"]
            for name, value in point["values"].items():
                instance.set_value(name, value)  # inputs only (the plan checks that)
        _simulate(instance, point, settings, t0, result, report, None if previous is None else previous["state"])
    except Exception as e:  # an fmi2Error or a bug: recorded, the sweep goes on
        log = instance.messages() if instance is not None else ""
        result["status"] = "error"
        result["message"] = f"{type(e).__name__}: {e}" + (f" [FMU log: {log}]" if log else "")
        result["traceback"] = traceback.format_exc()
    finally:
        if instance is not None:
            instance.close()
        result["wall_time"] = time.perf_counter() - wall0
    return result


def _statistics_window(point: dict, settings: Settings) -> float:
    """The FMU's ``statistics.window``: the settling window (a sweep's own ``set`` of
    it would make the window statistics cover another interval)."""
    window = settings.window_length()
    if "statistics.window" in point["set"] and float(point["set"]["statistics.window"]) != window:
        raise ValueError(
            f"statistics.window is the sweep's settling window ({window} s); "
            "set the window in the settings, not statistics.window"
        )
    return window


def _check_statistics_window(instance, settings: Settings) -> None:
    """A chain point continues its predecessor's state, whose ``statistics.window``
    must be this point's settling window."""
    (window,) = instance.slave.getReal([instance.fmu.vr("statistics.window")])
    if window != settings.window_length():
        raise ValueError(
            f"the state continued from has statistics.window = {window} s, this point's window is "
            f"{settings.window_length()} s"
        )


def _window_statistics(instance) -> dict:
    """The FMU's trailing-window statistics now; a frequency of 0 (fewer than two
    whole periods in the window) is NaN."""
    values = instance.slave.getReal([instance.fmu.vr(name) for name in STATISTICS])
    stats = dict(zip(STATISTICS, values))
    if stats["frequency"] == 0.0:
        stats["frequency"] = math.nan
    return stats


def _simulate(instance, point, settings, t0, result, report, previous_state=None) -> None:
    """Steps ``instance`` from ``t0`` until the point settles, is discarded or reaches
    ``settings.max_time``, filling ``result``; ``previous_state``: the state blob it
    started from (None from rest)."""
    from fmpy.fmi1 import FMICallException

    slave = instance.slave
    h = settings.step
    per_window = settings.steps_per_window()
    n_max = max(1, round(settings.max_time / h))
    keep_state = point.get("keep_state", False)
    vrs = [instance.fmu.vr(name) for name in TRACE]
    times = [t0]
    rows = [slave.getReal(vrs)]
    windows: list[dict] = []
    checkpoint: tuple[bytes, float] | None = None
    status, reason, message = "ok", "max time", ""
    last_report = time.perf_counter()
    t = t0
    for k in range(1, n_max + 1):
        try:
            slave.doStep(t, h)
        except FMICallException as e:
            if e.status != FMI2_DISCARD:
                raise
            status, reason, message = "discard", "discard", instance.messages()
            break
        t = t0 + k * h
        times.append(t)
        rows.append(slave.getReal(vrs))
        if k % per_window == 0:
            stats = _window_statistics(instance)
            stats["start"] = t - per_window * h
            windows.append(stats)
            if keep_state:
                checkpoint = (instance.serialized_state(), t)
            if settings.settle and len(windows) >= 2 and windows[-2]["start"] >= t0 + settings.min_time - 1e-12:
                settled, why = is_settled(windows[-1], windows[-2], settings)
                if settled:
                    status, reason = "ok", why
                    result["settled"] = True
                    break
        now = time.perf_counter()
        if now - last_report >= 1.0:
            report(point["index"], t - t0, settings.max_time)
            last_report = now
    if status == "ok" and not settings.settle:
        reason = "fixed duration"
    trace = np.asarray(rows)
    result["trace"] = {"time": times, **{name: trace[:, j].tolist() for j, name in enumerate(TRACE)}}
    # over the trailing window: after a discard, the one ending at the last good step
    result.update(_window_statistics(instance))
    if len(windows) >= 2:
        result["change_displacement"] = relative_change(
            windows[-1]["rms_tip_displacement"], windows[-2]["rms_tip_displacement"]
        )
        result["change_voltage"] = relative_change(windows[-1]["rms_voltage"], windows[-2]["rms_voltage"])
    result.update(status=status, reason=reason, message=message, t_start=t0, t_end=t)
    if keep_state:
        if status == "ok":
            result["state"], result["state_time"] = instance.serialized_state(), t
        else:
            # the chain goes on from the last good state: this point's last window
            # boundary, else the state this point started from
            if checkpoint is None and previous_state is not None:
                checkpoint = (previous_state, t0)
            if checkpoint is not None:
                result["state"], result["state_time"] = checkpoint
                result["message"] += f" (the chain continues from the state at t = {checkpoint[1]:.6g} s)"
