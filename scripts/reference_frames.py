#!/usr/bin/env python3
"""Regenerates the reference frames in renders/ from `ahc run` (look at them after):

    .venv/bin/python scripts/reference_frames.py

- overview_compensated_t30.png, ..._fast.png: the default scenario at t = 30 s, render.quality
  high and fast;
- closeup_ahc_t12.png: the default scenario at t = 12 s from the closeup camera;
- overview_overrange_vs_t14.png: the 0.4 m over-range sea at t = 14 s, overview camera;
- jonswap_overrange_stroke_t990.png: the JONSWAP over-range run at t = 990 s, stroke gauge;
- splash_submerged_t40.png: the splash-zone lift at t = 40 s;
- overrange_vs_left_backstepping_right.png: the 0.4 m over-range sea at t = 14 s from the stroke
  gauge camera, vs (left: held at its bound) beside backstepping (right: on the end stop), each
  half titled;
- fullscale_overview_t200.png, fullscale_closeup_t200.png: the full-scale scene (50 t, six DOF,
  Hs 2.5 m) at t = 200 s, compensating through the MRU;
- faults_safe_state.png: each injected hardware fault (src/core/control/faults.h) 3 s after it starts,
  closeup camera, the controller mode and the detected fault in the overlay;
- six_dof_beam_swing_astern.png: the rig on the six-DOF vessel in a beam sea (Hs 1.2 m, Tp 7.5 s,
  near its 7.3 s pendulum), from the astern camera, at t = 180 s and 190 s: the payload swung
  outboard and inboard (docs/validity.md).
renders/viewer_t14.png is the viewer test's reference (tests/python/test_viewer.py writes the
candidate)."""
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib
matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ahc = os.environ.get("AHC_BIN", os.path.join(root, "build", "bin", "ahc"))
renders = os.path.join(root, "renders")
scenarios = os.path.join(root, "models", "scenarios")


def frame(scenario, t, fps, *sets):
    """The frame at time t (a multiple of 1 / fps) of a short run; its path in a temp folder."""
    out = tempfile.mkdtemp(prefix="ahc_ref_")
    r = subprocess.run([ahc, "run", os.path.join(scenarios, scenario), "--out", out,
                        "--no-report", "--set", f"duration={t}", "--set", f"settle={t / 2}",
                        "--set", f"render.fps={fps}"] + [a for s in sets for a in ("--set", s)],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"ahc run {scenario} {' '.join(sets)} failed:\n{r.stderr}")
    png = os.path.join(out, "frames", f"frame_{round(t * fps):05d}.png")
    if not os.path.exists(png):
        sys.exit(f"ahc run {scenario} {' '.join(sets)} wrote no {png}")
    return png


def show(ax, png, title, fontsize):
    """One titled frame in a panel figure."""
    ax.imshow(mpimg.imread(png))
    ax.set_title(title, fontsize=fontsize)
    ax.axis("off")


def save(fig, title, name):
    """A panel figure with its overall title, into renders/."""
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(renders, name), dpi=100)


def main():
    shutil.copy(frame("default.yaml", 30, 1), os.path.join(renders, "overview_compensated_t30.png"))
    shutil.copy(frame("default.yaml", 30, 1, "render.quality=fast"),
                os.path.join(renders, "overview_compensated_t30_fast.png"))
    shutil.copy(frame("default.yaml", 12, 1, "render.camera=closeup"),
                os.path.join(renders, "closeup_ahc_t12.png"))
    shutil.copy(frame("fullscale.yaml", 200, 0.2, "render.camera=overview"),
                os.path.join(renders, "fullscale_overview_t200.png"))
    shutil.copy(frame("fullscale.yaml", 200, 0.2, "render.camera=closeup"),
                os.path.join(renders, "fullscale_closeup_t200.png"))
    shutil.copy(frame("overrange.yaml", 14, 1, "render.camera=overview"),
                os.path.join(renders, "overview_overrange_vs_t14.png"))
    shutil.copy(frame("jonswap_overrange.yaml", 990, 0.1, "render.camera=stroke",
                      "render.enabled=true"),
                os.path.join(renders, "jonswap_overrange_stroke_t990.png"))
    shutil.copy(frame("splash.yaml", 40, 1), os.path.join(renders, "splash_submerged_t40.png"))
    halves = [("vs (default, the planned reference)", "vs"),
              ("backstepping (tracking only, no bounds)", "backstepping")]
    fig, axs = plt.subplots(1, 2, figsize=(12.8, 4.0))
    for ax, (title, kind) in zip(axs, halves):
        png = frame("overrange.yaml", 14, 1, f"controller.kind={kind}", "render.camera=stroke")
        csv = os.path.join(os.path.dirname(os.path.dirname(png)), "timeseries.csv")
        rows = open(csv).read().split("\n")
        header, last = rows[0].split(","), rows[-2].split(",")
        x = float(last[header.index("piston_pos")])
        where = "on the +0.15 m end stop" if abs(x) > 0.145 else "inside the +-0.12 m bounds"
        show(ax, png, f"{title}: rod {x:+.3f} m, {where}", 10)
    save(fig, "0.4 m / 8 s over-range sea at t = 14 s, stroke gauge: orange marks = the "
         "controller's +-0.12 m bounds, red = the +-0.15 m end stops",
         "overrange_vs_left_backstepping_right.png")
    faults = [("pump trip (regular 0.2 m / 8 s)", "default.yaml", "pump_trip", 30),
              ("stuck valve (over range, moving)", "overrange.yaml", "stuck_valve", 33),
              ("tension signal lost", "default.yaml", "tension_sensor", 30),
              ("MRU frozen (MRU, 0.5 s delay)", "mru.yaml", "mru_freeze", 120),
              ("MRU dropout, 3 s", "mru.yaml", "mru_dropout", 120),
              ("MRU spike 0.5 m (rejected)", "mru.yaml", "mru_spike", 120)]
    fig, axs = plt.subplots(2, 3, figsize=(12.8, 5.6))
    for ax, (title, scenario, kind, t) in zip(axs.flat, faults):
        png = frame(scenario, t + 3, 1, f"fault.kind={kind}", f"fault.time={t}",
                    "fault.duration=3" if kind == "mru_dropout" else "fault.size=0.5",
                    "render.camera=closeup", "render.enabled=true")
        show(ax, png, f"{title}, t = fault + 3 s", 9)
    save(fig, "Injected faults: the controller's mode and the detected fault in the overlay "
         "(src/core/control/faults.h)", "faults_safe_state.png")
    beam = ["sea.kind=irregular", "sea.hs=1.2", "sea.tp=7.5", "sea.direction=90", "sea.seed=3",
            "render.camera=astern", "render.enabled=true"]
    fig, axs = plt.subplots(1, 2, figsize=(12.8, 3.9))
    for ax, t in zip(axs, (180, 190)):
        png = frame("six_dof.yaml", t, 0.1, *beam)
        csv = os.path.join(os.path.dirname(os.path.dirname(png)), "timeseries.csv")
        rows = open(csv).read().split("\n")
        header, last = rows[0].split(","), rows[-2].split(",")
        swing = float(last[header.index("payload_y")]) - float(last[header.index("crane_tip_y")])
        side = "outboard" if swing > 0 else "inboard"
        show(ax, png, f"t = {t} s: the payload {abs(swing):.1f} m {side} of the sheave", 10)
    save(fig, "The rig on the six-DOF vessel, beam sea Hs 1.2 m / Tp 7.5 s (near its 7.3 s "
         "pendulum), from astern: the swing across the ship", "six_dof_beam_swing_astern.png")
    print("wrote renders/overview_compensated_t30{,_fast}.png, closeup_ahc_t12.png, "
          "overview_overrange_vs_t14.png, jonswap_overrange_stroke_t990.png, "
          "splash_submerged_t40.png, overrange_vs_left_backstepping_right.png, "
          "faults_safe_state.png, six_dof_beam_swing_astern.png")


if __name__ == "__main__":
    sys.exit(main())
