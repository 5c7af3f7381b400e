#!/usr/bin/env python3
"""Plots of `ahc study double-integrator` in the layout of the paper's Fig. 5 and Fig. 6."""
import csv
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, out_dir):
    rows = list(csv.DictReader(open(csv_path)))
    col = {k: [float(r[k]) for r in rows] for k in rows[0]}
    t = col["t"]
    styles = {"x_d": ("target $x_d$", "k:"), "A": ("A: refinement", "C1-"),
              "B": ("B: VS", "C0-"), "ideal": ("ideal constrained", "C2--")}

    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    v_d = [2 * math.pi * math.cos(2 * math.pi * (s + 0.25)) for s in t]
    ax[0].plot(col["x_d"], v_d, styles["x_d"][1], label=styles["x_d"][0])
    for k in ("A", "B", "ideal"):
        ax[0].plot(col["x1_" + k], col["x2_" + k], styles[k][1], label=styles[k][0])
    ax[0].axvline(-0.95, color="r", lw=0.8)
    ax[0].axhline(-6, color="r", lw=0.8, label="bound")
    ax[0].set(xlabel="$x_1$ [m]", ylabel="$x_2$ [m/s]", title="phase plane (Fig. 5)")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, col["x_d"], styles["x_d"][1], label=styles["x_d"][0])
    for k in ("A", "B", "ideal"):
        ax[1].plot(t, col["x1_" + k], styles[k][1], label=styles[k][0])
    ax[1].axhline(-0.95, color="r", lw=0.8, label="bound")
    ax[1].set(xlabel="t [s]", ylabel="$x_1$ [m]", title="position (iii: tracking again from 0.84 s)")
    ax[2].plot(t, col["u_A"], styles["A"][1], label="A")
    ax[2].plot(t, col["u_B"], styles["B"][1], label="B")
    ax[2].axhline(38, color="r", lw=0.8, label="bound")
    ax[2].set(xlabel="t [s]", ylabel="u [m/s$^2$]", title="control", ylim=(-200, 60))
    for a in ax[1:]:
        a.axvline(0.5, color="0.6", lw=0.6, ls="--")  # end of the paper's window (A ends)
    ax[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out_dir + "/fig5_states.png", dpi=110)

    fig, ax = plt.subplots(figsize=(7, 4))
    for k in ("A", "B"):
        ax.plot(t, [a - b for a, b in zip(col["x1_" + k], col["x1_ideal"])], styles[k][1],
                label=styles[k][0])
    ax.set(xlabel="t [s]", ylabel="$x_1 - x_{1,ideal}$ [m]", title="error to the ideal (Fig. 6)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out_dir + "/fig6_errors.png", dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
