#!/usr/bin/env python3
"""report.html of an `ahc run` folder: one self-contained page (figures, metrics, provenance and the
video inlined) from what the run wrote: timeseries.csv, columns.json, metrics.json,
scenario.resolved.yaml and run.mp4 when present.

    scripts/report.py RUN_DIR        # writes RUN_DIR/report.html

The figures are of the kind of the paper's Fig. 10-12: crane-tip heave against payload heave;
rod position and velocity with the controller's bounds; the controller mode; the rope tension."""
import base64
import html
import io
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402



def figure_png(fig):
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


COLUMNS = ("crane_tip_z", "payload_z", "piston_pos", "position_ref", "piston_vel", "ctrl_mode",
           "cable_tension")
RAW_ROWS = 20000   # up to this many rows the figures draw every sample
BINS = 1000        # beyond, each line is its min-max envelope over this many time bins (about
                   # one per pixel column of a figure)


def load(run_dir):
    """The columns the figures need, read in chunks (memory does not grow with the run): every
    sample of a short run, else per-bin min and max, so that no excursion is hidden."""
    import pandas as pd
    cols = json.load(open(os.path.join(run_dir, "columns.json")))
    metrics = json.load(open(os.path.join(run_dir, "metrics.json")))
    names = [c["name"] for c in cols]
    # The column that plays each role (columns.json names it, as the metrics found it); the
    # figures know the signals by their roles' names.
    column = {c.get("role", c["name"]): c["name"] for c in cols}
    column.update({c["name"]: c["name"] for c in cols if c["name"] not in column})
    want = {"time": "time"}
    want.update({r: column[r] for r in COLUMNS if r in column and column[r] in names})
    use = list(dict.fromkeys(want.values()))
    duration = float(metrics.get("sim_time") or 1.0)
    width = duration / BINS
    raw, rows = [], 0
    lo = {c: np.full(BINS, np.inf) for c in use}
    hi = {c: np.full(BINS, -np.inf) for c in use}
    for chunk in pd.read_csv(os.path.join(run_dir, "timeseries.csv"), usecols=use,
                             chunksize=4000):
        rows += len(chunk)
        if rows <= RAW_ROWS:
            raw.append(chunk)
        else:
            raw = None
        idx = np.clip((chunk["time"].to_numpy() / width).astype(int), 0, BINS - 1)
        for c in use:
            v = chunk[c].to_numpy(dtype=float)
            np.minimum.at(lo[c], idx, v)
            np.maximum.at(hi[c], idx, v)
    if raw is not None:
        frame = pd.concat(raw) if raw else pd.DataFrame(columns=use)
        data = {r: (frame[c].to_numpy(dtype=float),) for r, c in want.items()}
        binned = None
    else:
        keep = np.isfinite(lo["time"])
        data = {r: (lo[c][keep], hi[c][keep]) for r, c in want.items()}
        binned = width
    return cols, data, metrics, binned


def levels(cols, role):
    """The names of a coded column's codes, as C++ wrote them to columns.json."""
    for c in cols:
        if c.get("role", c["name"]) == role:
            return {int(k): v for k, v in c.get("levels", {}).items()}
    return {}


def line(ax, t, series, **kw):
    """A sample line, or the min-max envelope of binned data."""
    if len(series) == 1:
        ax.plot(t[0], series[0], **kw)
    else:
        ax.fill_between(0.5 * (t[0] + t[1]), series[0], series[1], color=kw.get("color"),
                        alpha=0.8, lw=0, label=kw.get("label"))


def scaled(series, k):
    return tuple(k * s for s in series)


def figures(data, metrics, binned, modes):
    t = data["time"]
    settle = metrics.get("settle", 0)
    note = f" (min-max per {binned:.3g} s)" if binned else ""
    out = []

    # A model may lack any of the signals (its own sensors): a figure draws what there is.
    nan = tuple(np.full(len(t[0]), np.nan) for _ in t)
    for c in COLUMNS:
        if c not in data and c not in ("position_ref", "ctrl_mode"):
            data[c] = nan
    fig, ax = plt.subplots(figsize=(9, 3.2))
    line(ax, t, scaled(data["crane_tip_z"], 1e3), color="C3", lw=1, label="crane-tip heave")
    line(ax, t, scaled(data["payload_z"], 1e3), color="C0", lw=1.2, label="payload heave")
    ax.axvspan(t[0][0] if len(t[0]) else 0, settle, color="0.9",
               label=f"before settle ({settle:g} s)")
    title = "Crane tip and payload (Fig. 10 kind)" + note
    ax.set(xlabel="time [s]", ylabel="heave [mm]")
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    out.append((title, figure_png(fig)))

    fig, axs = plt.subplots(2, 1, figsize=(9, 4.6), sharex=True)
    pb, vb = metrics.get("position_bound"), metrics.get("velocity_bound")
    line(axs[0], t, data["piston_pos"], color="C0", lw=1, label="rod position")
    if "position_ref" in data:
        line(axs[0], t, data["position_ref"], color="C1", lw=0.8, ls="--", label="reference")
    line(axs[1], t, data["piston_vel"], color="C0", lw=1, label="rod velocity")
    for ax, b, unit in ((axs[0], pb, "m"), (axs[1], vb, "m/s")):
        if b:
            ax.axhline(b, color="k", ls=":", lw=1, label=f"bounds +-{b:g} {unit}")
            ax.axhline(-b, color="k", ls=":", lw=1)
        ax.legend(fontsize=8, loc="upper right")
    title = "Rod position and velocity with the controller's bounds (Fig. 11 kind)" + note
    axs[0].set(ylabel="position [m]")
    axs[1].set(xlabel="time [s]", ylabel="velocity [m/s]")
    fig.tight_layout()
    out.append((title, figure_png(fig)))

    if "ctrl_mode" in data:
        fig, ax = plt.subplots(figsize=(9, 2.4))
        mode = data["ctrl_mode"]
        if len(mode) == 1:
            ax.step(t[0], mode[0], where="post", color="C2", lw=1)
        else:
            line(ax, t, mode, color="C2")
        seen = set()
        for m in mode:
            seen |= set(int(v) for v in np.unique(m[np.isfinite(m)]))
        shown = sorted(seen | {0})
        ax.set_yticks(shown, [modes.get(m, f"mode {m}") for m in shown], fontsize=8)
        title = "Controller mode (Fig. 12 kind)" + note
        ax.set(xlabel="time [s]")
        fig.tight_layout()
        out.append((title, figure_png(fig)))

    fig, ax = plt.subplots(figsize=(9, 3.2))
    line(ax, t, scaled(data["cable_tension"], 1e-3), color="C4", lw=1,
         label="rope tension at the sheave")
    static = metrics.get("cable_tension_static")
    if static:
        ax.axhline(1e-3 * static, color="k", ls="--", lw=1, label=f"static {1e-3 * static:.1f} kN")
    title = "Rope tension" + note
    ax.set(xlabel="time [s]", ylabel="tension [kN]")
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    out.append((title, figure_png(fig)))
    return out


def metrics_rows(metrics):
    skip = {"ahc_version", "mujoco_version", "scenario", "command_line"}
    rows = []
    for k in sorted(metrics):
        if k in skip:
            continue
        v = metrics[k]
        if isinstance(v, float):
            v = f"{v:.6g}"
        elif isinstance(v, list):
            v = ", ".join(f"{x:.6g}" if isinstance(x, float) else str(x) for x in v[:20]) + (
                " ..." if len(v) > 20 else "")
            v = v or "(none)"
        rows.append((k, str(v)))
    return rows


def main(run_dir):
    cols, data, metrics, binned = load(run_dir)
    figs = figures(data, metrics, binned, levels(cols, "ctrl_mode"))
    resolved = os.path.join(run_dir, "scenario.resolved.yaml")
    resolved_text = open(resolved).read() if os.path.exists(resolved) else ""
    video = os.path.join(run_dir, "run.mp4")
    esc = html.escape
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        f"<title>AHC run: {esc(str(metrics.get('scenario') or run_dir))}</title>",
        "<style>body{font-family:sans-serif;max-width:960px;margin:2em auto;color:#222}"
        "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;"
        "padding:2px 8px;text-align:left}img,video{max-width:100%}pre{background:#f4f4f4;"
        "padding:8px;font-size:12px;overflow:auto}h1{font-size:22px}</style></head><body>",
        "<h1>Active heave compensator run</h1>",
        "<table>",
    ]
    for k, label in (("scenario", "scenario"), ("command_line", "command line"),
                     ("ahc_version", "ahc"), ("mujoco_version", "MuJoCo"), ("seed", "sea seed"),
                     ("sim_time", "simulated [s]"), ("wall_time", "wall [s]")):
        parts.append(f"<tr><th>{label}</th><td>{esc(str(metrics.get(k)))}</td></tr>")
    parts.append("</table>")
    parts.append(f"<p>Heave reduction {100 * metrics.get('heave_reduction', 0):.1f} % "
                 f"(t &ge; settle = {metrics.get('settle', 0):g} s); payload heave RMS "
                 f"{1e3 * metrics.get('payload_heave_rms', 0):.1f} mm; end-stop hits "
                 f"{metrics.get('endstop_hits')} and slack events {metrics.get('slack_events')} "
                 "counted from t = 0.</p>")
    if os.path.exists(video):
        b64 = base64.b64encode(open(video, "rb").read()).decode()
        parts.append("<h2>Video</h2><video controls muted "
                     f"src='data:video/mp4;base64,{b64}'></video>")
    parts.append("<h2>Figures</h2>")
    for name, b64 in figs:
        parts.append(f"<h3>{esc(name)}</h3><img alt='{esc(name)}' "
                     f"src='data:image/png;base64,{b64}'>")
    parts.append("<h2>Metrics (metrics.json)</h2><table><tr><th>metric</th><th>value</th></tr>")
    for k, v in metrics_rows(metrics):
        parts.append(f"<tr><td>{esc(k)}</td><td>{esc(v)}</td></tr>")
    parts.append("</table><h2>Columns (timeseries.csv)</h2><table>"
                 "<tr><th>name</th><th>unit</th><th>meaning</th></tr>")
    for c in cols:
        parts.append(f"<tr><td>{esc(c['name'])}</td><td>{esc(c['unit'])}</td>"
                     f"<td>{esc(c['meaning'])}</td></tr>")
    parts.append("</table>")
    if resolved_text:
        parts.append("<h2>Resolved scenario (scenario.resolved.yaml)</h2>"
                     f"<pre>{esc(resolved_text)}</pre>")
    parts.append("</body></html>")
    out = os.path.join(run_dir, "report.html")
    tmp = out + ".tmp"
    with open(tmp, "w") as f:
        f.write("\n".join(parts))
    os.replace(tmp, out)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: report.py RUN_DIR")
    main(sys.argv[1])
