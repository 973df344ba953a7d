"""``python -m flutter_sweep SPEC.json --fmu FlutterHarvester.fmu --out DIR``

Runs the sweeps of a specification (see :mod:`flutter_sweep.plan`) on a Dask
LocalCluster (default), on a running cluster (``--scheduler tcp://host:port``) or
serially in this process (``--serial``), and writes the results (see
:mod:`flutter_sweep.output`). ``cargo xtask sweep`` and ``cargo xtask paper`` call
it with ``--events``: one JSON object per line on stdout, which they turn into a
progress bar; without it, progress goes to stderr as text.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import threading
import time

from . import execute, output, plan
from .point import FmuArchive


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m flutter_sweep", description="Runs FlutterHarvester FMU sweeps serially or on Dask."
    )
    ap.add_argument("spec", help="sweep specification (JSON)")
    ap.add_argument("--fmu", required=True, help="the .fmu file")
    ap.add_argument("--out", required=True, help="output directory")
    where = ap.add_mutually_exclusive_group()
    where.add_argument("--serial", action="store_true", help="no Dask: every point in this process, in order")
    where.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:port)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    ap.add_argument("--threads-per-point", type=int, help="rayon threads per FMU instance on a LocalCluster")
    ap.add_argument("--events", action="store_true", help="JSON-lines events on stdout (for cargo xtask)")
    args = ap.parse_args(argv)

    with open(args.spec) as f:
        spec = json.load(f)
    points = plan.expand(spec)
    archive = FmuArchive.from_path(args.fmu)
    mode = "serial" if args.serial else ("remote" if args.scheduler else "local")
    on_event = _json_lines if args.events else _TextProgress(len(points))
    t0 = time.perf_counter()
    results = execute.run(
        points,
        archive,
        mode=mode,
        workers=args.workers,
        scheduler=args.scheduler,
        threads_per_point=args.threads_per_point,
        on_event=on_event,
    )
    meta = {
        "mode": mode,
        "workers": 1 if mode == "serial" else args.workers if mode == "local" else None,
        "scheduler": args.scheduler,
        "wall_time": time.perf_counter() - t0,
        "fmu_sha256": archive.digest,
        "host": platform.node(),
        "python": sys.version.split()[0],
    }
    output.write(args.out, spec, results, meta)
    if args.events:
        _json_lines({"event": "finished", "wall_time": meta["wall_time"], "out": os.path.abspath(args.out)})
    else:
        print(f"wrote {args.out} ({len(results)} points, {meta['wall_time']:.1f} s)", file=sys.stderr)
    return 0


_OUTPUT = threading.Lock()


def _json_lines(event: dict) -> None:
    # events come from the main thread and from Dask's event-loop thread: one write
    # per line, under a lock, so that lines never interleave
    line = json.dumps(output.json_safe(event), allow_nan=False) + "\n"
    with _OUTPUT:
        sys.stdout.write(line)
        sys.stdout.flush()


class _TextProgress:
    def __init__(self, n: int):
        self.n = n
        self.done = 0

    def __call__(self, event: dict) -> None:
        if event["event"] == "done":
            self.done += 1
            line = (
                f"[{self.done}/{self.n}] point {event['index']} {event['series']} {event['values']}: "
                f"{event['status']}{' (settled)' if event['settled'] else ''}, {event['wall_time']:.1f} s"
            )
        elif event["event"] == "progress":
            line = f"  point {event['index']}: t = {event['t']:.3f} / {event['t_max']:g} s"
        else:
            return
        with _OUTPUT:
            print(line, file=sys.stderr, flush=True)


if __name__ == "__main__":
    sys.exit(main())
