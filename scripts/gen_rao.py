#!/usr/bin/env python3
"""Writes a displacement-RAO table of a box-hull vessel (models/rao/): by default the 80 m supply
vessel of the rig scene; --vessel construction gives the 130 m vessel of the full-scale scene.

The source is a first-principles box-hull model, not a diffraction analysis; replace the table
with your vessel's WAMIT or OrcaFlex RAOs for real studies (same CSV layout, plugin/README.md).

Hull: box L x B x T (supply vessel 80 x 18 x 5 m), long-crested deep-water waves of amplitude a travelling
toward `direction` (vessel frame, from the bow, counter-clockwise seen from above: 0 following,
90 beam waves from starboard, 180 head). Wave number k = omega^2 / g, kx = k cos(beta),
ky = k sin(beta), Smith factor e^{-kT}.

Excitation (Froude-Krylov, the waterplane's least-squares rigid fit to the wave surface and to
its orbital displacement; each tends to the wave's own value in long waves):
  heave  z = a e^{-kT} S0(kx, L)/L S0(ky, B)/B            (mean elevation)
  roll   phi = a e^{-kT} (12/B^3) S1(ky, B) S0(kx, L)/L    (slope across: port up positive)
  pitch  theta = -a e^{-kT} (12/L^3) S1(kx, L) S0(ky, B)/B (slope along: bow down positive)
  surge  x = i cos(beta) z,  sway y = i sin(beta) z        (orbital displacement)
  yaw    psi = i sin(beta) a e^{-kT} (12/L^3) S1(kx, L) S0(ky, B)/B
with S0(k, l) = int_{-l/2}^{l/2} e^{-ikx} dx and S1(k, l) = int x e^{-ikx} dx.
Heave, roll and pitch respond as uncoupled 1-DOF oscillators, static RAO times
1 / (1 - (omega/omega_n)^2 + 2 i zeta omega/omega_n). Supply vessel: natural periods 6.5 s
(heave), 10.5 s (roll: GM_T 1.4 m, bilge keels), 6.0 s (pitch); damping ratios 0.25, 0.06, 0.25.
Construction vessel (130 x 28 x 7 m): 7.5 s, 14 s (GM_T 2.2 m), 7.0 s; 0.25, 0.08, 0.25.
Phase convention: the motion is Re(|R| a e^{i(omega t - lag)}) for a wave a cos(omega t) at the
vessel's reference point, lag in degrees (OrcaFlex's phase lag).
"""
import argparse
import cmath
import math

G = 9.81
VESSELS = {
    "supply": {"hull": (80.0, 18.0, 5.0), "name": "80 m supply vessel",
               "natural": {"heave": (6.5, 0.25), "roll": (10.5, 0.06), "pitch": (6.0, 0.25)}},
    "construction": {"hull": (130.0, 28.0, 7.0), "name": "130 m construction vessel",
                     "natural": {"heave": (7.5, 0.25), "roll": (14.0, 0.08),
                                 "pitch": (7.0, 0.25)}},
}
L, B, T = VESSELS["supply"]["hull"]
NATURAL = VESSELS["supply"]["natural"]


def s0(k, l):
    u = 0.5 * k * l
    return l if abs(u) < 1e-9 else l * math.sin(u) / u


def s1(k, l):
    u = 0.5 * k * l
    if abs(u) < 1e-6:
        return -1j * k * l ** 3 / 12.0
    return 1j * l * (0.5 * l) * (u * math.cos(u) - math.sin(u)) / (u * u)


def amplification(omega, dof):
    period, zeta = NATURAL[dof]
    r = omega * period / (2.0 * math.pi)
    return 1.0 / complex(1.0 - r * r, 2.0 * zeta * r)


def raos(period, direction_deg):
    omega = 2.0 * math.pi / period
    k = omega * omega / G
    beta = math.radians(direction_deg)
    kx, ky = k * math.cos(beta), k * math.sin(beta)
    smith = math.exp(-k * T)
    zx, zy = s0(kx, L) / L, s0(ky, B) / B
    heave0 = smith * zx * zy
    roll0 = smith * (12.0 / B ** 3) * s1(ky, B) * zx
    pitch0 = -smith * (12.0 / L ** 3) * s1(kx, L) * zy
    return {
        "surge": 1j * math.cos(beta) * heave0,
        "sway": 1j * math.sin(beta) * heave0,
        "heave": heave0 * amplification(omega, "heave"),
        "roll": roll0 * amplification(omega, "roll"),
        "pitch": pitch0 * amplification(omega, "pitch"),
        "yaw": 1j * math.sin(beta) * smith * (12.0 / L ** 3) * s1(kx, L) * zy,
    }


def main(path, vessel):
    global L, B, T, NATURAL
    L, B, T = VESSELS[vessel]["hull"]
    NATURAL = VESSELS[vessel]["natural"]
    n = NATURAL
    dofs = ["surge", "sway", "heave", "roll", "pitch", "yaw"]
    periods = [3.0 + 0.5 * i for i in range(55)]  # 3 to 30 s
    directions = [15.0 * i for i in range(24)]     # 0 to 345 deg
    with open(path, "w") as f:
        f.write(f"# Displacement RAOs of the {VESSELS[vessel]['name']} (box hull {L:g} x {B:g} x "
                f"{T:g} m), written by\n")
        f.write("# scripts/gen_rao.py: Froude-Krylov excitation of the waterplane with the Smith\n")
        f.write(f"# factor, uncoupled 1-DOF heave/roll/pitch (natural periods {n['heave'][0]:g}/"
                f"{n['roll'][0]:g}/{n['pitch'][0]:g} s, damping\n")
        f.write(f"# {n['heave'][1]:g}/{n['roll'][1]:g}/{n['pitch'][1]:g}). Not a diffraction "
                "analysis: replace it with your vessel's table.\n")
        f.write("# period [s], direction [deg, waves travelling toward, from the bow, counter-clockwise],\n")
        f.write("# amplitudes [m/m] (surge, sway, heave) and [deg/m] (roll, pitch, yaw), phases [deg, lag]\n")
        f.write("period,direction," + ",".join(f"{d}_amp,{d}_phase" for d in dofs) + "\n")
        for p in periods:
            for b in directions:
                r = raos(p, b)
                row = [f"{p:g}", f"{b:g}"]
                for d in dofs:
                    z = r[d] * (180.0 / math.pi if d in ("roll", "pitch", "yaw") else 1.0)
                    amp = abs(z)
                    if amp < 1e-9:  # rounding of an exact zero (a head sea's sway)
                        amp = 0.0
                    lag = -math.degrees(cmath.phase(z)) if amp > 0 else 0.0
                    lag = 0.0 if abs(lag) < 1e-9 else lag
                    row += [f"{amp:.6g}", f"{lag:.6g}"]
                f.write(",".join(row) + "\n")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--vessel", choices=sorted(VESSELS), default="supply")
    parser.add_argument("out", nargs="?", help="CSV to write (default models/rao/<vessel>_vessel.csv)")
    args = parser.parse_args()
    main(args.out or f"models/rao/{args.vessel}_vessel.csv", args.vessel)
