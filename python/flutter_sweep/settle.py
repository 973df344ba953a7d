"""Statistics over a window of samples and the settling criterion of a sweep point.

A point is simulated in windows of equal length W. After each window the RMS tip
displacement and the RMS voltage of that window are compared with those of the
window before. The point has *settled* when, for both quantities,

    |r_k - r_(k-1)| <= tolerance * max(r_k, r_(k-1))      (the limit cycle is steady)
 or max(r_k, r_(k-1)) <= floor                             (it is at rest)
    and r_k - r_(k-1) <= tolerance * max(r_k, r_(k-1))     (and not growing)

where both windows start at least ``min_time`` after the point's start (the paper's
starting force acts for 0.1 s; a chain point starts with a jump of the flow speed).
The floors default to the paper's measurement errors (1e-4 m, 1e-2 V): below them an
oscillation cannot be told from rest, unless it grows: an amplitude below the floors
that still grows by more than the tolerance per window is an onset of flutter from a
small perturbation (a chain point continued from a state at rest), and the point runs
on. A point that has not settled by ``max_time``
is reported as not settled, with the last relative changes.

Window statistics are taken over whole periods: the upward crossings of the signal
through its window mean (with a hysteresis band, so that higher harmonics do not
count as crossings) delimit an integer number of periods, over which the RMS values
and the mean power are computed; the frequency is periods / (last - first crossing).
A window with fewer than two crossings has no frequency (NaN) and its RMS values are
taken over the whole window.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: Relative half-width of the hysteresis band of the crossing detector, as a fraction
#: of the window's half peak-to-peak amplitude.
HYSTERESIS = 0.1


@dataclass(frozen=True)
class Settings:
    """How long and how a point is simulated (all times in seconds of simulated time)."""

    step: float = 1e-3
    """FMI communication step h (the sampling interval of the recorded outputs)."""
    window: float = 0.3
    """Length W of a settling window (rounded to a whole number of steps)."""
    tolerance: float = 0.02
    """Relative change of the RMS values between two windows that counts as settled."""
    min_time: float = 0.2
    """No window that starts earlier than this after the point's start is compared."""
    max_time: float = 3.0
    """Simulated time after which the point stops, settled or not."""
    floor_displacement: float = 1e-4
    """RMS tip displacement [m] below which the beam counts as at rest."""
    floor_voltage: float = 1e-2
    """RMS voltage [V] below which the patch counts as silent."""
    settle: bool = True
    """False: run exactly ``max_time`` and report the last window (no criterion)."""

    @classmethod
    def from_dict(cls, d: dict | None) -> "Settings":
        d = dict(d or {})
        unknown = set(d) - set(cls.__dataclass_fields__)
        if unknown:
            raise ValueError(f"unknown settings: {sorted(unknown)}")
        s = cls(**d)
        if not (s.step > 0 and s.window >= s.step and s.max_time > 0 and s.tolerance > 0):
            raise ValueError(f"invalid settings {s}: need step > 0, window >= step, max_time > 0, tolerance > 0")
        return s

    def steps_per_window(self) -> int:
        return max(1, round(self.window / self.step))


def upward_crossings(t: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Times at which ``x`` crosses its mean upwards, after having been below the
    hysteresis band (linear interpolation between samples)."""
    if len(x) < 3:
        return np.empty(0)
    y = x - x.mean()
    band = HYSTERESIS * 0.5 * (y.max() - y.min())
    if band <= 0.0:
        return np.empty(0)
    crossings = []
    armed = False
    for i in range(1, len(y)):
        if y[i - 1] < -band:
            armed = True
        if armed and y[i - 1] < 0.0 <= y[i]:
            crossings.append(t[i - 1] + (t[i] - t[i - 1]) * (-y[i - 1]) / (y[i] - y[i - 1]))
            armed = False
    return np.asarray(crossings)


def rms(v: np.ndarray) -> float:
    return math.sqrt(float(np.mean(np.square(v)))) if len(v) else math.nan


def window_stats(t: np.ndarray, x: np.ndarray, v: np.ndarray, p: np.ndarray) -> dict:
    """Frequency, RMS tip displacement, RMS voltage and mean power of one window of
    samples (time, tip displacement, voltage, power), over whole periods of ``x``."""
    crossings = upward_crossings(t, x)
    if len(crossings) >= 2:
        t_a, t_b = float(crossings[0]), float(crossings[-1])
        periods = len(crossings) - 1
        frequency = periods / (t_b - t_a)
        inside = (t >= t_a) & (t <= t_b)
    else:
        t_a, t_b = (float(t[0]), float(t[-1])) if len(t) else (math.nan, math.nan)
        periods = 0
        frequency = math.nan
        inside = np.ones(len(t), dtype=bool)
    return {
        "window_start": t_a,
        "window_end": t_b,
        "periods": periods,
        "frequency": frequency,
        "rms_tip_displacement": rms(x[inside]),
        "rms_voltage": rms(v[inside]),
        "mean_power": float(np.mean(p[inside])) if inside.any() else math.nan,
    }


def relative_change(new: float, old: float) -> float:
    """(new - old) / max(|new|, |old|): positive while an amplitude grows."""
    scale = max(abs(new), abs(old))
    return (new - old) / scale if scale > 0 else 0.0


def is_settled(new: dict, old: dict, s: Settings) -> tuple[bool, str]:
    """The criterion of the module docs for two successive windows' statistics."""
    reasons = []
    for key, floor in (("rms_tip_displacement", s.floor_displacement), ("rms_voltage", s.floor_voltage)):
        a, b = new[key], old[key]
        if max(a, b) <= floor and relative_change(a, b) <= s.tolerance:
            reasons.append("at rest")
        elif abs(relative_change(a, b)) <= s.tolerance:
            reasons.append("steady")
        else:
            return False, ""
    return True, "at rest" if all(r == "at rest" for r in reasons) else "steady"
