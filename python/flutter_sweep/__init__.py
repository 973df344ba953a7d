"""Flow-speed, load and parameter sweeps of the FlutterHarvester FMU, serially or on Dask.

- :mod:`.plan`: a sweep specification expanded into points (up/down chains, from rest);
- :mod:`.point`: one point, one FMU instance through fmpy, until it settles
  (:mod:`.settle` states the criterion);
- :mod:`.execute`: the points serially or as Dask tasks (chains as dependent tasks
  passing the serialized FMU state);
- :mod:`.output`: CSV, JSON and per-point traces;
- ``python -m flutter_sweep``: the command line (used by ``cargo xtask sweep``).
"""

from .execute import run, run_dask, run_serial
from .plan import expand
from .point import FmuArchive, run_point
from .settle import Settings

__all__ = ["FmuArchive", "Settings", "expand", "run", "run_dask", "run_point", "run_serial"]
