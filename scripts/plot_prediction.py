#!/usr/bin/env python3
"""Plots of `ahc study prediction`: a JONSWAP trace (true, MRU-measured, predicted 0.5 s ahead)
and the relative prediction error against the horizon for SMOPA, the delayed measurement, AR."""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out):
    rows = list(csv.DictReader(open(out + "/prediction_trace.csv")))
    t = [float(r["t"]) for r in rows]
    fig, ax = plt.subplots(figsize=(9, 4))
    ax.plot(t, [float(r["measured"]) for r in rows], ".", ms=2, color="0.6",
            label="measured (5 mm noise)")
    ax.plot(t, [float(r["true_future"]) for r in rows], "k-", lw=1.2, label="true heave at t + 0.5 s")
    ax.plot(t, [float(r["predicted"]) for r in rows], "C0--", lw=1.2, label="SMOPA prediction")
    ax.set(xlabel="t [s]", ylabel="heave [m]", title="JONSWAP Tp 8 s: prediction 0.5 s ahead")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out + "/prediction_trace.png", dpi=110)

    rows = list(csv.DictReader(open(out + "/prediction_horizon.csv")))
    cases = []
    for r in rows:
        if r["case"] not in cases:
            cases.append(r["case"])
    fig, axes = plt.subplots(1, len(cases), figsize=(14, 4), sharey=True)
    for ax, case in zip(axes, cases):
        sel = [r for r in rows if r["case"] == case]
        h = [float(r["horizon"]) for r in sel]
        for key, style, label in (("smopa", "C0-o", "SMOPA (paper II-B)"),
                                  ("delayed", "C3-s", "delayed measurement (no prediction)"),
                                  ("ar", "C2-^", "AR(40) least squares")):
            ax.plot(h, [float(r[key]) for r in sel], style, ms=3, label=label)
        titles = {"two_component": "two-component sea", "jonswap": "JONSWAP sea"}
        ax.set(xlabel="horizon [s]", title=titles.get(case, case.replace("_", " ")), yscale="log")
        ax.grid(True, which="both", lw=0.3)
    axes[0].set_ylabel("RMS error / RMS heave")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(out + "/prediction_horizon.png", dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
