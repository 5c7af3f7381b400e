#!/usr/bin/env python3
"""Plots of `ahc study lowering`: the rope's axial natural period against the paid-out length
(simulated beside analytic), the top-tension envelope against length with compensation on and
off (MBL and slack line marked), and the payload heave against length."""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, out, mbl, weight, rope_weight_per_m, sea_period, moving_mass="4000",
         ea="4.0e7"):
    rows = list(csv.DictReader(open(csv_path)))
    col = {k: [float(r[k]) for r in rows] for k in rows[0]}
    length = col["rope_length"]

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(length, col["natural_period_analytic"], "k-",
            label="analytic, top held by the in-air rope (EA / l_air)")
    ax.plot(length, col["natural_period_fixed_top"], "k:", lw=1,
            label="analytic, fixed top: (wL/c) tan(wL/c) = mL/(M + m_a)")
    ax.plot(length, col["natural_period_sim"], "C0o", ms=4, label="simulated (kicked payload)")
    moving_mass, ea = float(moving_mass), float(ea)
    massless = [2 * 3.141592653589793 * (moving_mass * l / ea) ** 0.5 for l in length]
    ax.plot(length, massless, "C7--", lw=1, label="massless spring 2 pi sqrt((M + m_a) L / EA)")
    ax.axhline(sea_period, color="C3", lw=1, ls=":", label=f"sea period {sea_period:g} s")
    ax.set(xlabel="paid-out rope length [m]", ylabel="axial natural period [s]",
           title="Payload on the rope with mass: fundamental axial period")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out + "/lowering_period.png", dpi=110)

    fig, ax = plt.subplots(figsize=(7, 4))
    kn = [1e-3 * v for v in col["tension_max_off"]]
    ax.fill_between(length, [1e-3 * v for v in col["tension_min_off"]], kn, color="C3", alpha=0.3,
                    label="uncompensated (min to max)")
    ax.fill_between(length, [1e-3 * v for v in col["tension_min_on"]],
                    [1e-3 * v for v in col["tension_max_on"]], color="C0", alpha=0.6,
                    label="compensated, vs (min to max)")
    static = [1e-3 * (weight + rope_weight_per_m * l) for l in length]
    ax.plot(length, static, "k-", lw=1, label="static: payload and rope, weights in water")
    ax.plot(length, [0.1 * s for s in static], "k:", lw=1, label="slack line, 0.1 x static")
    ax.axhline(1e-3 * mbl, color="k", lw=1.5, ls="--", label=f"MBL {1e-3 * mbl:.0f} kN")
    ax.set(xlabel="paid-out rope length [m]", ylabel="top tension [kN]",
           title="Tension at the sheave while lowering")
    ax.legend(fontsize=8, loc="center left")
    fig.tight_layout()
    fig.savefig(out + "/lowering_tension.png", dpi=110)

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(length, [1e3 * v for v in col["payload_heave_rms_off"]], "C3-o", ms=3,
            label="uncompensated")
    ax.plot(length, [1e3 * v for v in col["payload_heave_rms_on"]], "C0-o", ms=3,
            label="compensated, vs")
    ax.set(xlabel="paid-out rope length [m]", ylabel="payload heave RMS about its descent [mm]",
           title="Payload heave while lowering")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out + "/lowering_heave.png", dpi=110)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]), float(sys.argv[5]),
         float(sys.argv[6]), *sys.argv[7:9])
