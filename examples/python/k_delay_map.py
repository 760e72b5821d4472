#!/usr/bin/env python3
"""The K-delay passivity map of a 1-DOF virtual wall (docs/passivity.md, docs/python.md).

Every cell is one contact run of the 1-DOF bench (hapto.passivity.sweep, the map of
`hapto passivity sweep`): blue decays, red grows. Over it, per delay, the largest stable K
found by bisection, the exact linear boundary and Gil's approximation (b + B)/(T/2 + d T).

    PYTHONPATH=build/python python3 examples/python/k_delay_map.py k_delay_map.png
"""
import argparse
import os

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hapto  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", help="the PNG to write")
    ap.add_argument("--mass", type=float, default=0.1, help="plant mass [kg]")
    ap.add_argument("--damping", type=float, default=1.0, help="plant damping [N s/m]")
    ap.add_argument("--max-delay", type=int, default=8, help="delay rows 0 .. D [samples]")
    ap.add_argument("--k-count", type=int, default=40, help="K cells")
    ap.add_argument("--duration", type=float, default=5.0, help="virtual time per run [s]")
    a = ap.parse_args()

    s = hapto.passivity.sweep(mass=a.mass, damping=a.damping, max_delay=a.max_delay,
                              k_count=a.k_count, duration=a.duration)
    k, d, g = s["k_n_per_m"], s["row_values"], s["growth_per_s"]
    lim = np.percentile(np.abs(g[np.isfinite(g)]), 90)  # the boundary's neighbourhood shows
    fig, ax = plt.subplots(figsize=(7, 4.5))
    mesh = ax.pcolormesh(k, d, g, cmap="coolwarm", vmin=-lim, vmax=lim, shading="nearest")
    fig.colorbar(mesh, ax=ax, label="envelope growth [1/s]")
    ax.plot(s["k_stable_max_n_per_m"], d, "k-o", label="measured boundary")
    ax.plot(s["exact_linear_k_crit_n_per_m"], d, "--", color="orange", label="exact (linear)")
    ax.plot(s["gil_bound_n_per_m"], d, ":", color="purple", label="Gil (b+B)/(T/2+dT)")
    ax.set_xlabel("wall stiffness K [N/m]")
    ax.set_ylabel(s["row_label"])
    ax.set_title("K-delay stability map: m %g kg, b %g N s/m, T 1 ms (%d runs, %.2f s)"
                 % (a.mass, a.damping, s["runs"], s["seconds"]))
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    fig.savefig(a.out, dpi=120)
    worst = np.max(np.abs(s["k_stable_max_n_per_m"] / s["exact_linear_k_crit_n_per_m"] - 1))
    print("%s: %d delays x %d K cells; measured vs exact boundary within %.2g %%"
          % (a.out, len(d), len(k), 100 * worst))


if __name__ == "__main__":
    main()
