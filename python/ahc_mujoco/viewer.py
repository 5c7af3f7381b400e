"""MuJoCo's passive viewer on an AHC scene, with live figures and key bindings (`ahc view`).

    python -m ahc_mujoco.viewer MODEL.xml [--speed 1] [--duration T --screenshot FILE]

Figures (right-hand column, the last 20 s, each in its own unit):
  heave    crane-tip heave and payload heave [m];
  stroke   rod position [m] with the controller's position bounds;
  tension  rope tension at the sheave [kN].
Text (top left): time, compensation, controller kind, the keys.
Keys:
  C  compensation on/off (the cylinder actuator's ctrl: 0 on, -1 off; closed-loop models);
  K  the next controller kind (vs, vs_published, backstepping): the model is rebuilt with it and
     restarts at t = 0.
--duration T --screenshot FILE: simulate T seconds as fast as it can, grab the window (ffmpeg's
x11grab on $DISPLAY, e.g. under Xvfb) into FILE and close: the viewer test.
--press KEY@T (repeatable): press KEY when the simulated time reaches T [s], as if typed (a
scripted session: the test's way to press the keys).
"""
import argparse
import json
import os
import subprocess
import sys
import time

import mujoco
import mujoco.viewer
import numpy as np

from ahc_mujoco import ahc_binary, load_plugin

KINDS = ["vs", "vs_published", "backstepping"]
WINDOW = 20.0      # [s] of history in the figures
POINTS = 400       # per line (mjMAXLINEPNT is 1000)
KEY_C, KEY_K = ord("C"), ord("K")


def role_addresses(path):
    """Each role's sensordata address in the model at `path`, found by the C++ side as the
    metrics find it (the column named for the role, or the one an ahc.role text names):
    `ahc params MODEL --columns`, the run's columns.json with the addresses."""
    r = subprocess.run([ahc_binary(), "params", os.fspath(path), "--columns"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"ahc params {path} --columns: {r.stderr.strip()}")
    return {c["role"]: c["adr"] for c in json.loads(r.stdout) if "role" in c}


def _controller_config(spec):
    for p in spec.plugins:
        if p.plugin_name == "ahc.controller":
            return p
    return None


class Live:
    """One model and its data, the signals the figures show, and their history."""

    def __init__(self, path, kind=None):
        load_plugin()
        self.path = path
        spec = mujoco.MjSpec.from_file(os.fspath(path))
        ctl = _controller_config(spec)
        self.kind = None
        self.position_bound = None
        if ctl is not None:
            config = dict(ctl.config)
            if kind:
                config["kind"] = kind
                ctl.config = config
            self.kind = config.get("kind", "vs")
            if "position_max" in config:
                self.position_bound = float(config["position_max"])
        self.m = spec.compile()
        self.d = mujoco.MjData(self.m)
        mujoco.mj_forward(self.m, self.d)
        self.actuator = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_ACTUATOR, "cylinder")
        roles = role_addresses(path)
        self.signals = {n: (lambda adr=roles[n]: self.d.sensordata[adr]) if n in roles else None
                        for n in ("crane_tip_z", "payload_z", "piston_pos", "cable_tension")}
        self.history = []  # (t, crane, payload, rod, tension)

    @property
    def compensating(self):
        return self.actuator >= 0 and self.d.ctrl[self.actuator] > -0.5

    def toggle_compensation(self):
        if self.actuator >= 0:
            self.d.ctrl[self.actuator] = 0.0 if not self.compensating else -1.0

    def record(self):
        get = lambda n: self.signals[n]() if self.signals[n] else np.nan  # noqa: E731
        self.history.append((self.d.time, get("crane_tip_z"), get("payload_z"),
                             get("piston_pos"), 1e-3 * get("cable_tension")))
        while self.history and self.history[0][0] < self.d.time - WINDOW:
            self.history.pop(0)


def _figure(title, xlabel, lines, bounds=None, yrange=None):
    """lines: [(name, rgb, t, y)]; bounds: (lo, hi) drawn as grey lines; yrange: (lo, hi)."""
    fig = mujoco.MjvFigure()
    mujoco.mjv_defaultFigure(fig)
    fig.title = title
    fig.xlabel = xlabel
    fig.flg_legend = 1
    fig.flg_extend = 0
    fig.range[0][:] = (-WINDOW, 0)
    if yrange:
        fig.range[1][:] = yrange
    fig.figurergba[:] = (0.1, 0.1, 0.12, 0.85)
    fig.panergba[:] = (0.16, 0.16, 0.19, 0.9)
    fig.legendrgba[:] = (0.1, 0.1, 0.12, 0.7)
    fig.gridsize[:] = (4, 4)
    fig.linewidth = 2.0
    if bounds:
        for b in bounds:
            lines = lines + [(f"bound {b:+g}", (0.6, 0.6, 0.6), lines[0][2],
                              np.full(len(lines[0][2]), b))]
    for k, (name, rgb, t, y) in enumerate(lines):
        n = min(len(t), POINTS)
        idx = np.linspace(0, len(t) - 1, n).astype(int) if len(t) > POINTS else np.arange(n)
        fig.linename[k] = name
        fig.linergb[k] = rgb
        fig.linepnt[k] = n
        data = np.zeros((n, 2))
        data[:, 0] = np.asarray(t)[idx] if n else []
        data[:, 1] = np.asarray(y)[idx] if n else []
        fig.linedata[k][: 2 * n] = data.ravel()
    return fig


def figures(live, viewport):
    h = np.array(live.history) if live.history else np.zeros((0, 5))
    t = h[:, 0] - live.d.time  # seconds ago: the x axis ends at 0 (now)
    out = []
    w, ht = max(360, viewport.width // 3), viewport.height // 3
    def span(*cols, floor):  # symmetric about 0, or about the columns' mean (tension)
        v = np.concatenate([c[np.isfinite(c)] for c in cols]) if len(h) else np.zeros(1)
        v = v if v.size else np.zeros(1)
        return v, max(floor, 1.15 * float(np.max(np.abs(v - (v.mean() if floor > 1 else 0)))))

    heave, a = span(h[:, 1], h[:, 2], floor=0.05)
    pb = live.position_bound
    rod_a = 1.25 * pb if pb else span(h[:, 3], floor=0.05)[1]
    tension, ta = span(h[:, 4], floor=2.0)
    specs = [
        ("heave [m]", [("crane tip", (0.9, 0.3, 0.25), t, h[:, 1]),
                       ("payload", (0.3, 0.6, 1.0), t, h[:, 2])], None, (-a, a)),
        ("rod stroke [m]", [("rod", (1.0, 0.65, 0.1), t, h[:, 3])], (-pb, pb) if pb else None,
         (-rod_a, rod_a)),
        ("rope tension [kN]", [("tension", (0.75, 0.5, 1.0), t, h[:, 4])], None,
         (tension.mean() - ta, tension.mean() + ta)),
    ]
    for k, (title, lines, bounds, yrange) in enumerate(specs):
        rect = mujoco.MjrRect(viewport.left + viewport.width - w,
                              viewport.bottom + k * ht, w, ht)
        out.append((rect, _figure(title, "time [s] (0: now)", lines, bounds, yrange)))
    return out


def frame_scene(viewer, m):
    """The free camera where the model's overview camera looks (the user can still orbit)."""
    cam = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, "overview")
    if cam < 0:
        return
    forward = -m.cam_mat0[cam].reshape(3, 3)[:, 2]
    distance = 33.0
    viewer.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    viewer.cam.lookat[:] = m.cam_pos[cam] + distance * forward
    viewer.cam.distance = distance
    viewer.cam.azimuth = float(np.degrees(np.arctan2(forward[1], forward[0])))
    viewer.cam.elevation = float(np.degrees(np.arcsin(forward[2])))


def texts(live):
    left = "time\ncompensation\ncontroller\nkeys"
    right = (f"{live.d.time:.2f} s\n{'on' if live.compensating else 'off'}\n"
             f"{live.kind or '-'}\nC compensation, K controller kind")
    return [(mujoco.mjtFontScale.mjFONTSCALE_150, mujoco.mjtGridPos.mjGRID_TOPLEFT, left, right)]


def grab(path):
    """The X display ($DISPLAY) into a PNG, through ffmpeg's x11grab."""
    display = os.environ.get("DISPLAY", ":0")
    subprocess.run(["ffmpeg", "-y", "-loglevel", "error", "-f", "x11grab", "-draw_mouse", "0",
                    "-i", display, "-frames:v", "1", path], check=True)


def _join_viewer_threads(timeout=10.0):
    """Waits for the closed viewer's render thread: GLFW's atexit terminate (or the next
    viewer's window) while it still renders crashes in glfw."""
    import threading
    for t in threading.enumerate():
        if t is not threading.main_thread() and t.is_alive():
            t.join(timeout)


def run(path, speed=1.0, duration=None, screenshot=None, presses=()):
    state = {"live": Live(path), "pending": []}
    presses = sorted(presses, key=lambda p: p[1])  # (key code, simulated time)

    def on_key(key):  # the viewer's thread: queue it for the loop below
        state["pending"].append(key)

    while True:
        live = state["live"]
        restart = False
        with mujoco.viewer.launch_passive(live.m, live.d, key_callback=on_key) as viewer:
            with viewer.lock():
                frame_scene(viewer, live.m)
            start_wall, start_sim, last_draw = time.time(), live.d.time, 0.0
            while viewer.is_running():
                while presses and live.d.time >= presses[0][1]:
                    state["pending"].append(presses.pop(0)[0])
                for key in state["pending"][:]:
                    state["pending"].remove(key)
                    if key == KEY_C:
                        with viewer.lock():
                            live.toggle_compensation()
                        print(f"t = {live.d.time:.2f} s: compensation "
                              f"{'on' if live.compensating else 'off'}", flush=True)
                    elif key == KEY_K and live.kind:
                        nxt = KINDS[(KINDS.index(live.kind) + 1) % len(KINDS)]
                        state["live"] = Live(path, nxt)
                        restart = True
                        print(f"t = {live.d.time:.2f} s: controller kind {nxt} (restarts at "
                              "t = 0)", flush=True)
                if restart:
                    break
                # Real time (times speed); a test runs flat out to `duration`.
                target = (start_sim + (time.time() - start_wall) * speed if duration is None
                          else live.d.time + 0.5)
                with viewer.lock():
                    if presses:
                        target = min(target, presses[0][1])
                    while live.d.time < target:
                        mujoco.mj_step(live.m, live.d)
                        if len(live.history) == 0 or live.d.time - live.history[-1][0] >= 0.05:
                            live.record()
                now = time.time()
                if now - last_draw > 1 / 30 or duration is not None:
                    viewer.set_figures(figures(live, viewer.viewport))
                    viewer.set_texts(texts(live))
                    last_draw = now
                viewer.sync()
                if duration is not None and live.d.time >= duration:
                    if screenshot:
                        for _ in range(3):  # let the window draw the last figures
                            viewer.sync()
                            time.sleep(0.5)
                        grab(screenshot)
                    viewer.close()
                    _join_viewer_threads()
                    return 0
                if duration is None:
                    time.sleep(0.002)
        _join_viewer_threads()
        if not restart:
            return 0


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python -m ahc_mujoco.viewer", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("model", help="MJCF scene")
    ap.add_argument("--speed", type=float, default=1.0, help="simulated seconds per wall second")
    ap.add_argument("--duration", type=float, help="simulate this long flat out, then close [s]")
    ap.add_argument("--screenshot", help="with --duration: grab the window into this PNG")
    ap.add_argument("--press", action="append", default=[], metavar="KEY@T",
                    help="press KEY (C or K) at simulated time T [s]; repeatable")
    a = ap.parse_args(argv)
    presses = []
    for p in a.press:
        key, _, at = p.partition("@")
        try:
            t = float(at)
        except ValueError:
            ap.error(f"--press = {p!r}: give KEY@T, e.g. C@5 (T a time in s)")
        if key.upper() not in ("C", "K") or not t >= 0:
            ap.error(f"--press = {p!r}: KEY is C or K, T >= 0 s")
        presses.append((ord(key.upper()), t))
    if a.speed <= 0 or a.speed > 100:
        ap.error(f"--speed = {a.speed:g}: allowed (0, 100]")
    if a.screenshot and a.duration is None:
        ap.error("--screenshot needs --duration")
    if a.duration is not None and not a.duration > 0:
        ap.error(f"--duration = {a.duration:g}: must be > 0")
    return run(a.model, a.speed, a.duration, a.screenshot, presses)


if __name__ == "__main__":
    sys.exit(main())
