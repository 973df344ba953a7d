"""A sweep specification expanded into points and their dependencies.

A specification (JSON, written by ``cargo xtask sweep`` / ``cargo xtask paper`` or by
hand) holds one or more sweeps::

    {"sweeps": [{"name": "speed", "preset": "coarse",
                 "set": {"beam.length": 0.13},            # applied to every point
                 "axes": [{"name": "flow_speed", "values": [5, 7, 9]}],
                 "series": ["up", "down", "rest"],
                 "down_from": "up",                       # or "rest"
                 "settings": {"max_time": 2.0, "window": 0.25}}]}

Points are the Cartesian product of the axes (the first axis varies fastest).

- ``rest``: every point starts from rest (the preset's initial condition and starting
  force); the points are independent.
- ``up`` / ``down``: along the first axis in increasing / decreasing order, each point
  continues from the state the previous point ended in (one chain per combination of
  the other axes), so the first axis must be an FMU input. The first point of an
  ``up`` chain starts from rest. With ``down_from = "up"`` (the wind-tunnel protocol:
  speed raised, then lowered) the ``down`` chain continues from the last point of the
  ``up`` chain and starts at the next lower value (the top value is that point);
  with ``"rest"`` it starts from rest at the top value.

Each point gets a global ``index`` (the order of the results), and ``after``: the
index of the point whose state it continues from, or None.
"""

from __future__ import annotations

import itertools

from .settle import Settings

#: The FMU inputs (the only variables a chain may change between points).
INPUTS = ("flow_speed", "load_resistance", "terminal_voltage")
SERIES = ("up", "down", "rest")


def expand(spec: dict) -> list[dict]:
    points: list[dict] = []
    names = set()
    for sweep in spec["sweeps"]:
        name = sweep["name"]
        if name in names:
            raise ValueError(f"two sweeps are called {name!r}")
        names.add(name)
        points.extend(_expand_sweep(sweep, len(points)))
    return points


def _expand_sweep(sweep: dict, first_index: int) -> list[dict]:
    axes = [(a["name"], [_number_or_text(v) for v in a["values"]]) for a in sweep.get("axes", [])]
    series = list(sweep.get("series", ["rest"]))
    bad = [s for s in series if s not in SERIES]
    if bad or not series:
        raise ValueError(f"sweep {sweep['name']!r}: series must be among {SERIES}, got {series}")
    settings = Settings.from_dict(sweep.get("settings"))
    down_from = sweep.get("down_from", "up")
    if down_from not in ("up", "rest"):
        raise ValueError(f"sweep {sweep['name']!r}: down_from must be 'up' or 'rest', got {down_from!r}")
    if ("up" in series or "down" in series) and (not axes or axes[0][0] not in INPUTS):
        raise ValueError(
            f"sweep {sweep['name']!r}: up/down chains need an FMU input ({', '.join(INPUTS)}) as the first axis"
        )
    common = {
        "sweep": sweep["name"],
        "preset": sweep.get("preset", "paper"),
        "set": dict(sweep.get("set", {})),
        "settings": settings.__dict__.copy(),
    }
    points: list[dict] = []

    def add(series_name, position, values, start, after, keep_state):
        points.append(
            {
                **common,
                "index": first_index + len(points),
                "series": series_name,
                "position": position,
                "values": values,
                "start": start,
                "after": after,
                "keep_state": keep_state,
            }
        )
        return points[-1]["index"]

    first = axes[0] if axes else None
    others = axes[1:]
    other_combos = list(itertools.product(*[vals for _, vals in others])) or [()]
    up_last: dict[tuple, int] = {}
    for s in ("up", "down"):
        if s not in series:
            continue
        for combo in other_combos:
            fixed = {n: v for (n, _), v in zip(others, combo)}
            order = sorted(first[1], reverse=(s == "down"))
            after = up_last.get(combo) if (s == "down" and down_from == "up") else None
            if after is not None:
                order = order[1:]  # the top value is the up chain's last point already
            for position, value in enumerate(order):
                start = "rest" if after is None else "previous"
                last = position + 1 == len(order)
                keep = not last or (s == "up" and "down" in series and down_from == "up")
                after = add(s, position, {first[0]: value, **fixed}, start, after, keep)
            if s == "up":
                up_last[combo] = after
    if "rest" in series:
        # itertools.product varies its last factor fastest: reverse the axes for it
        backwards = list(reversed(axes))
        for position, combo in enumerate(itertools.product(*[vals for _, vals in backwards])):
            values = {n: v for (n, _), v in zip(backwards, combo)}
            add("rest", position, {n: values[n] for n, _ in axes}, "rest", None, False)
    return points


def _number_or_text(v):
    if isinstance(v, (int, float)):
        return v
    try:
        return float(v)
    except (TypeError, ValueError):
        return v
