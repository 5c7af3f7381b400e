#!/usr/bin/env python3
"""Plots of `ahc study splash-zone`: the hook tension through the crossing at each Hs, with
compensation on and off (the first seed), and the simulated extremes beside the DNV-RP-H103
hand-calculation estimates."""
import csv
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    rows = list(csv.DictReader(open(path)))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def main(csv_path, out, hs_list, static_air, static_water):
    hs_values = [float(h) for h in hs_list.split(",")]
    static_air, static_water = float(static_air), float(static_water)

    fig, axes = plt.subplots(len(hs_values), 1, figsize=(8, 2.6 * len(hs_values)), sharex=True,
                             squeeze=False)
    for ax, hs in zip(axes[:, 0], hs_values):
        for mode, colour in (("off", "C3"), ("on", "C0")):
            path = os.path.join(out, f"splash_hs{hs:g}_{mode}.csv")
            if not os.path.exists(path):
                continue
            s = read(path)
            label = "compensated (vs)" if mode == "on" else "uncompensated"
            ax.plot(s["time"], [1e-3 * v for v in s["payload_tension"]], colour, lw=0.8,
                    label=label)
        wet = read(os.path.join(out, f"splash_hs{hs:g}_on.csv"))
        ax2 = ax.twinx()
        ax2.plot(wet["time"], wet["submerged"], "k:", lw=1)
        ax2.set_ylim(-0.05, 1.05)
        ax2.set_ylabel("submerged fraction (dotted)", fontsize=8)
        ax.axhline(1e-3 * static_air, color="k", lw=0.8, ls="--")
        ax.axhline(1e-3 * static_water, color="k", lw=0.8, ls="-.")
        ax.axhline(0.1e-3 * static_water, color="C1", lw=0.8, ls=":")
        ax.set_ylabel("hook tension [kN]")
        ax.set_title(f"Hs {hs:g} m: static in air (--), in water (-.), slack line 0.1 x static "
                     "(orange)", fontsize=9)
        ax.legend(fontsize=8, loc="lower left")
    axes[-1, 0].set_xlabel("time [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "splash_tension.png"), dpi=110)

    rows = list(csv.DictReader(open(csv_path)))
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for mode, colour, dx in (("off", "C3", -0.08), ("on", "C0", 0.08)):
        r = [x for x in rows if x["compensation"] == mode]
        hs = [float(x["hs"]) + dx for x in r]
        label = "compensated" if mode == "on" else "uncompensated"
        ax.plot(hs, [1e-3 * float(x["tension_max"]) for x in r], colour + "^", ms=7,
                label=f"simulated max, {label}")
        ax.plot(hs, [1e-3 * float(x["tension_min"]) for x in r], colour + "v", ms=7,
                label=f"simulated min, {label}")
        ax.plot(hs, [1e-3 * float(x["dnv_tension_max"]) for x in r], colour + "_", ms=16, mew=2,
                label=f"DNV-RP-H103 estimate, {label}")
        ax.plot(hs, [1e-3 * float(x["dnv_tension_min"]) for x in r], colour + "_", ms=16, mew=2)
    ax.axhline(0, color="k", lw=0.8)
    ax.axhline(1e-3 * static_air, color="k", lw=0.8, ls="--", label="static in air")
    ax.set(xlabel="significant wave height Hs [m]", ylabel="hook tension [kN]",
           title="Splash zone: simulated extremes and the DNV simplified method")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "splash_extremes.png"), dpi=110)


if __name__ == "__main__":
    main(*sys.argv[1:6])
