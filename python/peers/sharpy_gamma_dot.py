"""Where SHARPy's lift phase lag comes from: its dGamma/dt, recombined at second order.

SHARPy 2.4's `compute_gamma_dot` (sharpy/aero/models/aerogrid.py) takes the backward
difference (G^n - G^(n-1))/dt, which lags by dt/2. On a rigid plate that stays in place
(sharpy_plunge.py gives it the plunge as an inflow) its unsteady force is linear in
dGamma/dt with coefficients that do not change in time, so the force it would give with
the second-order backward difference (3G^n - 4G^(n-1) + G^(n-2))/(2 dt) (ours, BDF2) is
exactly 3/2 of its unsteady force at step n minus 1/2 of that at step n - 1. Prints the
lift amplitude and phase of ours, of SHARPy as it is and of SHARPy so recombined, and
Theodorsen's (h0 = 1e-3 c, prescribed wake, 10-chord wake, 4 periods).

Usage (docs/validation.md, "Free wake against SHARPy"):
    target/sharpy-venv/bin/python python/peers/sharpy_gamma_dot.py
"""

import math
import sys
import tempfile

import sharpy_plunge as sp


def main():
    ours = sys.argv[1] if len(sys.argv) > 1 else "target/release/examples/uvlm_plunge"
    print("| k, M | ours | SHARPy | SHARPy, ∂Γ/∂t second order | Theodorsen |")
    print("|---|---|---|---|---|")
    for k, m in [(0.5, 8), (1.0, 8), (1.0, 16), (1.0, 32)]:
        c = dict(k=k, h0=1e-3, wake=10.0, periods=4.0, free=False, ar=1000.0, n=4, m=m, threads=1)
        t1, l1, _ = sp.run_ours(ours, c)
        with tempfile.TemporaryDirectory() as d:
            t2, l2, _ = sp.run_sharpy(c, d)
        u = c["sharpy_unsteady_lift"]
        l3 = l2.copy()
        l3[1:] += 0.5 * (u[1:] - u[:-1])  # (3/2 u_n - 1/2 u_(n-1)) - u_n
        per = int(round(math.pi / k * m))
        cells = [sp.fit(t1, l1, 2 * k, per), sp.fit(t2, l2, 2 * k, per), sp.fit(t2, l3, 2 * k, per),
                 sp.theodorsen(k, 1e-3)]
        print(f"| {k}, {m} | " + " | ".join(f"{a:.4e}, {p:.2f}°" for a, p in cells) + " |", flush=True)


if __name__ == "__main__":
    main()
