#!/usr/bin/env python3
"""The paper's Figs. 10-11: gravity compensation on the simulated delta (section V-A).

Fig. 10: the force on the Fig. 9 sensor at (0.095, 0, 0.040) m, before and after the
compensation is switched on. Fig. 11: the residual force at the nine Table I points, mean
and standard deviation, with the nominal point-mass model and with the model identified on
the device. Both from hapto.eval.gravity (`hapto experiment gravity`).

    PYTHONPATH=build/python python3 examples/python/gravity_figs.py out/ [--quick]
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
    ap.add_argument("out_dir", help="where fig10_gravity_response.png and "
                                    "fig11_gravity_error.png go")
    ap.add_argument("--device", default="sim", help="sim or sim:MODEL.yaml")
    ap.add_argument("--quick", action="store_true", help="the shorter phases (a smoke run)")
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    r = hapto.eval.gravity(device=a.device, quick=a.quick)

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(r["fig10_t_s"], r["fig10_fz_n"], color="tab:red", label="Fz")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("Fz [N]")
    ax.set_title("Fig. 10: sensor force at (0.095, 0, 0.040) m (load %.2f N)"
                 % r["fig10_load_n"])
    ax.legend()
    fig.tight_layout()
    fig10 = os.path.join(a.out_dir, "fig10_gravity_response.png")
    fig.savefig(fig10, dpi=120)

    pts = r["points"]
    i = np.arange(1, len(pts) + 1)
    w = 0.38
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.bar(i - w / 2, [p["residual_mean_n"] for p in pts], w,
           yerr=[p["residual_std_n"] for p in pts], capsize=3, color="tab:red",
           label="nominal point-mass model (mean %.3f N)" % r["mean_residual_n"])
    ax.bar(i + w / 2, [p["residual_identified_mean_n"] for p in pts], w,
           yerr=[p["residual_identified_std_n"] for p in pts], capsize=3, color="tab:blue",
           label="identified on the device (mean %.3f N)" % r["mean_residual_identified_n"])
    ax.set_xticks(i)
    ax.set_xlabel("Table I point")
    ax.set_ylabel("|F| [N], mean and standard deviation")
    ax.set_title("Fig. 11: compensation residual at the Table I points")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig11 = os.path.join(a.out_dir, "fig11_gravity_error.png")
    fig.savefig(fig11, dpi=120)
    print("%s, %s: mean residual %.3f N (nominal), %.3f N (identified)"
          % (fig10, fig11, r["mean_residual_n"], r["mean_residual_identified_n"]))


if __name__ == "__main__":
    main()
