"""The FMU as a guest in someone else's process (DESIGN.md, "The FMU as a system
component"), driven the users' way:

- `fmpy.simulate_fmu` 50 times in one process (each call extracts the FMU to a new
  temporary directory, loads, simulates, frees and unloads it): no thread is left
  behind, no copy of the library stays mapped, and the resident memory does not grow;
- a process that forks after using the FMU: the child continues the parent's instance
  and simulates a new one (no deadlock on the parent's worker threads), with the same
  numbers as the parent;
- log messages with `%` in them, as an importer that formats the C varargs shows them
  (fmpy's logger proxy) and as one that ignores them and prints the format.

The load/unload and fork scenarios run in fresh interpreters: the threads and mappings
of the pytest process itself (other tests, Dask) are none of their business.
"""

import json
import os
import subprocess
import sys
import textwrap

import pytest
from fmpy.fmi1 import FMICallException

from fmi_slaves import logging_slave

CYCLES = 50
# the first cycles settle the interpreter's own allocations (imports, numpy, fmpy's caches)
WARM_UP = 5
MAX_RSS_GROWTH_MB = 5.0
# a deadlocked child would hang for ever: this is a hang guard, far above the seconds it takes
CHILD_TIMEOUT_S = 300

CENSUS = textwrap.dedent(
    """
    import json, sys
    import numpy as np
    from fmpy import simulate_fmu

    def status():
        fields = dict(line.split(":", 1) for line in open("/proc/self/status"))
        return int(fields["VmRSS"].split()[0]) / 1024.0, int(fields["Threads"])

    def copies():
        # one (device, inode) per mapped copy of the library, deleted file or not
        return len({tuple(l.split()[3:5]) for l in open("/proc/self/maps") if "flutter_harvester" in l})

    fmu, cycles = sys.argv[1], int(sys.argv[2])
    signal = np.array([(0.0, 17.0), (0.01, 17.0)], dtype=[("time", np.float64), ("flow_speed", np.float64)])
    rows = [status() + (copies(),)]
    for k in range(cycles):
        simulate_fmu(fmu, start_values={"preset": "fast"}, input=signal, stop_time=0.01, output_interval=1e-3)
        rows.append(status() + (copies(),))
    print(json.dumps(rows))
    """
)


def census(fmu_path, cycles):
    """(RSS [MB], threads, mapped copies of the library) before and after each cycle."""
    run = subprocess.run([sys.executable, "-c", CENSUS, fmu_path, str(cycles)], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    return json.loads(run.stdout.strip().splitlines()[-1])


def test_simulate_fmu_50_times_leaves_no_thread_no_mapping_and_no_memory_behind(fmu_path):
    rows = census(fmu_path, CYCLES)
    table = "\n".join(f"  cycle {k:2d}: {rss:6.1f} MB, {threads} threads, {maps} copies mapped"
                      for k, (rss, threads, maps) in enumerate(rows))
    print(f"\nsimulate_fmu x {CYCLES} (fast, 10 ms each):\n{table}")
    threads0 = rows[0][1]
    assert all(threads == threads0 for _, threads, _ in rows), \
        f"model::workers: worker threads outlive the instance:\n{table}"
    assert all(maps == 0 for _, _, maps in rows[1:]), \
        f"model::workers: the library stays mapped after fmi2FreeInstance + dlclose (pinned):\n{table}"
    growth = rows[-1][0] - rows[WARM_UP][0]
    assert growth < MAX_RSS_GROWTH_MB, \
        f"model::workers: RSS grew {growth:.1f} MB over cycles {WARM_UP}..{CYCLES}:\n{table}"


FORK = textwrap.dedent(
    """
    import json, os, shutil, sys, tempfile
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    fmu, threads = sys.argv[1], int(sys.argv[2])
    BEFORE = 300
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = tempfile.mkdtemp(prefix="flutter_harvester_fork_")
    extract(fmu, unzipped)
    outputs = [vr[n] for n in ("tip_displacement", "voltage", "lift")]

    def started(name):
        s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="flutter_harvester", instanceName=name)
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.setString([vr["preset"]], ["coarse"])
        s.setInteger([vr["solver.threads"]], [threads])
        s.setReal([vr["flow_speed"]], [15.0])
        s.enterInitializationMode()
        s.exitInitializationMode()
        return s

    def steps(s, k0, n):
        rows = []
        for k in range(k0, k0 + n):
            s.doStep(k * 1e-3, 1e-3)
            rows.append(s.getReal(outputs))
        return rows

    parent = started("parent")
    steps(parent, 0, BEFORE)  # long enough for the wake to grow and the kernels to run in parallel
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(r)
        code = 1
        try:
            continued = steps(parent, BEFORE, 20)
            fresh = started("child")
            new = steps(fresh, 0, 40)
            fresh.terminate()
            fresh.freeInstance()
            os.write(w, json.dumps({"continued": continued, "new": new}).encode())
            code = 0
        finally:
            os.close(w)
            os._exit(code)
    os.close(w)
    continued = steps(parent, BEFORE, 20)
    again = started("again")
    new = steps(again, 0, 40)
    data = b""
    while chunk := os.read(r, 1 << 16):
        data += chunk
    _, status = os.waitpid(pid, 0)
    shutil.rmtree(unzipped, ignore_errors=True)
    print(json.dumps({"status": status, "child": json.loads(data or b"null"),
                      "parent": {"continued": continued, "new": new}}))
    """
)


@pytest.mark.parametrize("threads", [1, 2])
def test_a_forked_child_continues_and_simulates_without_deadlock(fmu_path, threads):
    try:
        run = subprocess.run([sys.executable, "-c", FORK, fmu_path, str(threads)], capture_output=True, text=True,
                             timeout=CHILD_TIMEOUT_S)
    except subprocess.TimeoutExpired as e:
        pytest.fail(f"model::workers: the forked process hung (deadlock on the parent's worker threads?): {e}")
    assert run.returncode == 0, run.stdout + run.stderr
    result = json.loads(run.stdout.strip().splitlines()[-1])
    assert result["status"] == 0, f"the child failed: {run.stderr}"
    assert result["child"] == result["parent"], "model::workers: the child computes other numbers than the parent"


def slave_with_logger(unzipped, model, formats):
    """An FMU2Slave whose log shows the message as the FMU passed it when `formats` is
    false, or as fmpy's native logger proxy formats it when true (`logging_slave`)."""
    return logging_slave(unzipped, model, "log", formats=formats)


@pytest.mark.parametrize("formats", [True, False], ids=["fmpy-proxy-formats", "format-printed-as-is"])
def test_log_messages_with_percent_signs_reach_every_importer_intact(unzipped, model, vr, formats):
    slave, log = slave_with_logger(unzipped, model, formats)
    with pytest.raises(FMICallException):
        slave.setString([vr("preset")], ["100%s"])
    slave.freeInstance()
    shown = log[-1][2]
    print(f"\nshown ({'formatted' if formats else 'format as is'}): {shown}")
    # formatted: the message itself; printed as the format: '%' doubled, the FMI practice
    expected = "unknown preset `100%s`" if formats else "unknown preset `100%%s`"
    assert expected in shown, f"fmi2_slave::instance::log_to: the importer shows {shown!r}"
