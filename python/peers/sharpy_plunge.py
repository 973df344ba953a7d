"""Free-wake UVLM against SHARPy: a rigid flat plate plunging h = h0 sin(wt).

Runs the example `uvlm_plunge` (crates/physics/examples/uvlm_plunge.rs, our
`flutter_physics::aero::Uvlm`) and SHARPy 2.4 (`ic-sharpy`, DynamicUVLM + StepUvlm) on the
same case (chord 1, U = 1, rho = 1, aspect ratio A, M chordwise and N spanwise panels,
U dt = c/M, the same number of wake rows) and prints, for each case, the mid-span lift's
amplitude and phase (least-squares fit over the last period, phase against the plunge
displacement) of both codes, Theodorsen's where the amplitude is small, and for the free
wake the difference in z of the mid-span wake lines after the last step, line by line,
between the codes and against each code's prescribed wake.

SHARPy's plate stays in place and sees the plunge as a uniform, time-varying vertical
inflow w = -dh/dt (its `GustVelocityField`, 'time varying global', added to the free
stream on the lattice and on the wake): for a plate of zero thickness in a uniform stream
that is the same flow seen from the plate's frame (the frame's acceleration adds a
uniform pressure gradient, which loads no thin plate), and its wake in our frame is
its wake shifted by h(t).

Usage (docs/validation.md, "Free wake against SHARPy"):
    target/sharpy-venv/bin/python python/peers/sharpy_plunge.py --ours target/release/examples/uvlm_plunge
"""

import argparse
import contextlib
import io
import math
import os
import subprocess
import sys
import tempfile
import types

import numpy as np

# (k, Theodorsen F, G): Theodorsen's function C(k) = F + iG (as tests/validation/aero.rs).
THEODORSEN = {0.1: (0.8319, -0.1723), 0.5: (0.5979, -0.1507), 1.0: (0.5394, -0.1003)}


def fit(t, lift, omega, period_steps):
    """Least squares lift = A sin wt + B cos wt + C over the last period: (amplitude, phase [deg])."""
    t, lift = np.asarray(t[-period_steps:]), np.asarray(lift[-period_steps:])
    a = np.column_stack([np.sin(omega * t), np.cos(omega * t), np.ones_like(t)])
    (s, c, _), *_ = np.linalg.lstsq(a, lift, rcond=None)
    return math.hypot(s, c), math.degrees(math.atan2(c, s))


def theodorsen(k, h0):
    """Theodorsen's lift per unit span (rho = U = 1, b = 1/2): amplitude and phase [deg]."""
    f, g = THEODORSEN[k]
    s = math.pi * h0
    re, im = s * (k * k + 2 * k * g), -s * 2 * k * f
    return math.hypot(re, im), math.degrees(math.atan2(im, re))


def run_ours(binary, case):
    args = [binary] + [str(v) for v in (case["k"], case["m"], 1.0, case["wake"], case["periods"],
                                        case["h0"], int(case["free"]), case["ar"], case["n"])]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    t, lift, wake = [], [], []
    for line in out.splitlines()[1:]:
        kind, _, b, c, d = line.split(",")
        if kind == "step":
            t.append(float(b))
            lift.append(float(d))
        else:
            wake.append((float(b) - 1.0, float(c)))  # x from the trailing edge (x_TE = c = 1)
    return np.array(t), np.array(lift), np.array(wake)


def vtk_absent():
    """SHARPy imports mayavi's `tvtk` at start-up, only to write VTK files (not used here):
    without mayavi, a module that refuses to write stands in for it."""
    try:
        import tvtk.api  # noqa: F401
    except ImportError:
        def refuse(*_args, **_kwargs):
            raise RuntimeError("VTK output needs mayavi (tvtk), which is not installed")

        api = types.ModuleType("tvtk.api")
        api.tvtk = types.SimpleNamespace(__getattr__=refuse)
        api.write_data = refuse
        pkg = types.ModuleType("tvtk")
        pkg.api = api
        sys.modules.update({"tvtk": pkg, "tvtk.api": api})


def run_sharpy(case, workdir):
    vtk_absent()
    import sharpy.sharpy_main
    from sharpy.cases.templates.flying_wings import FlyingWing

    m, n, k, h0 = case["m"], case["n"], case["k"], case["h0"]
    omega = 2.0 * k
    dt = 1.0 / m
    steps = int(round(case["periods"] * 2 * math.pi / omega / dt))
    mstar = int(round(case["wake"] / dt))
    name = "plunge"
    ws = FlyingWing(M=m, N=n, Mstar_fact=1, u_inf=1.0, alpha=0.0, rho=1.0,
                    b_ref=case["ar"], main_chord=1.0, aspect_ratio=case["ar"],
                    n_surfaces=2, physical_time=steps * dt, route=workdir, case_name=name)
    ws.gravity_on = False
    ws.clean_test_files()
    ws.update_derived_params()
    ws.generate_fem_file()
    ws.generate_aero_file()
    ws.set_default_config_dict()
    assert abs(ws.dt - dt) < 1e-15 and ws.n_tstep == steps

    # Inflow seen by the plate: w(t) = -dh/dt, tabulated finely and interpolated linearly.
    tt = np.linspace(0.0, (steps + 2) * dt, 200 * (steps + 2) + 1)
    gust = os.path.join(workdir, "inflow.txt")
    np.savetxt(gust, np.column_stack([tt, 0 * tt, 0 * tt, -h0 * omega * np.cos(omega * tt)]))

    inflow = {"u_inf": 1.0, "u_inf_direction": [1.0, 0.0, 0.0], "relative_motion": "on",
              "gust_shape": "time varying global",
              "gust_parameters": {"file": gust, "gust_component": [0, 1, 2]}}
    config = ws.config
    config["SHARPy"] = {"flow": ["BeamLoader", "AerogridLoader", "DynamicUVLM"],
                        "case": name, "route": workdir, "write_screen": "off",
                        "write_log": "off", "log_folder": workdir + "/output/"}
    config["BeamLoader"] = {"unsteady": "on", "orientation": ws.quat}
    config["AerogridLoader"] = {"unsteady": "on", "aligned_grid": "on", "mstar": mstar,
                                "freestream_dir": ["1", "0", "0"],
                                "wake_shape_generator": "StraightWake",
                                "wake_shape_generator_input": {"u_inf": 1.0,
                                                               "u_inf_direction": [1.0, 0.0, 0.0],
                                                               "dt": dt}}
    config["DynamicUVLM"] = {
        "print_info": "off", "n_time_steps": steps, "dt": dt,
        "include_unsteady_force_contribution": "on",
        "structural_solver": "NoStructural", "structural_solver_settings": {},
        "aero_solver": "StepUvlm",
        "aero_solver_settings": {"print_info": "off", "num_cores": case["threads"],
                                 "convection_scheme": 3 if case["free"] else 2,
                                 "velocity_field_generator": "GustVelocityField",
                                 "velocity_field_input": inflow,
                                 "rho": 1.0, "n_time_steps": steps, "dt": dt,
                                 "gamma_dot_filtering": 0}}
    config.write()
    with contextlib.redirect_stdout(io.StringIO()):
        data = sharpy.sharpy_main.main(["", os.path.join(workdir, name + ".sharpy")])

    db = case["ar"] / n
    t, lift, unsteady = [], [], []
    # DynamicUVLM solves step ts in place in timestep_info[ts - 1] (and appends a copy,
    # which the next step overwrites in place): step ts's solution is timestep_info[ts - 1].
    info = data.aero.timestep_info
    assert len(info) == steps + 1
    for ts in range(1, steps + 1):
        step = info[ts - 1]
        fz, fu = 0.0, 0.0
        for s in range(len(step.zeta)):
            mid = np.abs(step.zeta[s][1, 0, :]) < 1e-9
            fz += step.forces[s][2][:, mid].sum()
            fu += step.dynamic_forces[s][2][:, mid].sum()
        t.append(ts * dt)
        lift.append((fz + fu) / db)
        unsteady.append(fu / db)
    last = info[steps - 1]
    s0 = 0
    mid = np.abs(last.zeta[s0][1, 0, :]) < 1e-9
    x_te = last.zeta[s0][0, -1, mid][0]
    h_end = h0 * math.sin(omega * steps * dt)
    line = last.zeta_star[s0][:, :, mid][:, :, 0]
    wake = np.column_stack([line[0] - x_te, line[2] + h_end])
    case["sharpy_unsteady_lift"] = np.array(unsteady)  # its dGamma/dt part (sharpy_gamma_dot.py)
    return np.array(t), np.array(lift), wake


def wake_difference(ours, theirs, near):
    """Line by line (line r of both codes was shed in the same step: the wake at large
    amplitude rolls up and is no function z(x)): the largest |dz| over all lines present
    in both, the largest over those within `near` chords of the trailing edge (in SHARPy's
    wake), and the mean dx (the two lattices place their trailing vortex line differently)."""
    r = min(len(ours), len(theirs))
    dz = np.abs(ours[:r, 1] - theirs[:r, 1])
    close = theirs[:r, 0] <= near
    return dz.max(), dz[close].max(), float(np.mean(ours[:r, 0] - theirs[:r, 0]))


# Tolerances, stated before the measurement (docs/validation.md, "Free wake against SHARPy"):
# lift amplitude within 3 % of SHARPy's and phase within 3 % of Theodorsen's phase (the
# suite's Theodorsen tolerances, tests/validation/aero.rs: two codes that each satisfy the
# linear theory should satisfy it against each other); with a large amplitude the
# same 3 % amplitude and 3 % of SHARPy's prescribed-wake phase. Wake lines, line by line:
# |z_ours - z_SHARPy| within our wake core, 2 % of the chord (`aero.wake_core_radius`: the regularisation
# length below which the two free wakes are different models by construction).
TOL_AMPLITUDE = 0.03
TOL_PHASE = 0.03
TOL_WAKE = 0.02


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--ours", default="target/release/examples/uvlm_plunge")
    p.add_argument("--threads", type=int, default=1, help="SHARPy's OpenMP threads")
    p.add_argument("--only", default="", help="run only the cases whose label contains this")
    a = p.parse_args()

    ar, n = 1000.0, 4
    # (k, h0, wake length [chords], periods, M). Small amplitude (linear: Theodorsen
    # applies) at the validation's wake lengths (at k = 1 the large amplitude's); large amplitude at k = 1 (plunge velocity
    # amplitude 0.2 U and 0.5 U), where the free wake rolls up, over 4 periods (12.6
    # chords: the starting vortex has left the 10-chord wake). k = 1 also with M = 16 and
    # 32 (U dt = c/M: the time step halves with the panels).
    groups = [(0.1, 1e-3, 60.0, 3.0, 8), (0.5, 1e-3, 30.0, 4.0, 8), (1.0, 1e-3, 10.0, 4.0, 8),
              (1.0, 1e-3, 10.0, 4.0, 16), (1.0, 1e-3, 10.0, 4.0, 32),
              (1.0, 0.1, 10.0, 4.0, 8), (1.0, 0.25, 10.0, 4.0, 8), (1.0, 0.1, 10.0, 4.0, 16)]
    rows = []
    for k, h0, wake, periods, m in groups:
        label = f"k = {k}, h0 = {h0}, M = {m}"
        if a.only and a.only not in label:
            continue
        omega = 2.0 * k
        per = int(round(2 * math.pi / omega * m))
        res = {}
        for free in (False, True):
            c = dict(k=k, h0=h0, wake=wake, periods=periods, free=free, ar=ar, n=n, m=m,
                     threads=a.threads)
            t1, l1, w1 = run_ours(a.ours, c)
            with tempfile.TemporaryDirectory() as d:
                t2, l2, w2 = run_sharpy(c, d)
            assert np.allclose(t1, t2, rtol=0, atol=1e-12)
            res[free] = (fit(t1, l1, omega, per), fit(t2, l2, omega, per), w1, w2)
        th = theodorsen(k, h0) if h0 <= 1e-3 else None
        ref_phase = th[1] if th else res[False][1][1]
        for free in (False, True):
            (amp1, ph1), (amp2, ph2), w1, w2 = res[free]
            ea, ep = amp1 / amp2 - 1, (ph1 - ph2) / abs(ref_phase)
            wake_cols = ("–", "–", "–")
            ok = abs(ea) <= TOL_AMPLITUDE and abs(ep) <= TOL_PHASE
            if free:
                near = math.pi / k  # one period's travel
                dmax, dnear, dx = wake_difference(w1, w2, near)
                own, own_near, _ = wake_difference(w1, res[False][2], near)
                theirs, theirs_near, _ = wake_difference(w2, res[False][3], near)
                ok = ok and dmax <= TOL_WAKE
                wake_cols = (f"{dmax:.2e} / {dnear:.2e} (Δx {dx:+.3f})",
                             f"{own:.2e} / {own_near:.2e}; {theirs:.2e} / {theirs_near:.2e}", "")
            row = (f"{label}, {'free' if free else 'prescribed'}",
                   f"{amp1:.4e} / {amp2:.4e}" + (f" / {th[0]:.4e}" if th else ""),
                   f"{100 * ea:+.2f} %",
                   f"{ph1:.2f}° / {ph2:.2f}°" + (f" / {th[1]:.2f}°" if th else ""),
                   f"{ph1 - ph2:+.2f}° ({100 * ep:+.2f} %)",
                   wake_cols[0], wake_cols[1], "yes" if ok else "**no**")
            rows.append(row)
            print(" | ".join(row), flush=True)
    print()
    print("| case | lift amplitude ours / SHARPy (/ Theodorsen) | ours/SHARPy − 1 | phase ours / SHARPy "
          "(/ Theodorsen) | ours − SHARPy | wake, max Δz ours − SHARPy [c], all lines / first period | "
          "free − prescribed wake, max Δz [c], all / first period: ours; SHARPy | within tolerance |")
    print("|---|---|---|---|---|---|---|---|")
    for row in rows:
        print("| " + " | ".join(row) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
