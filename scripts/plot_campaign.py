#!/usr/bin/env python3
"""Operability plot and heat map of an ahc campaign (ahc campaign calls it).

usage: plot_campaign.py CAMPAIGN.csv OUT_DIR X_KEY Y_KEY METRIC

operability.png: the X x Y plane coloured pass/fail, the governing criterion (the one with the
least margin: the one that failed, or the nearest to failing) written in each cell. A grid
campaign gives one cell per (x, y); a random one is binned into a 10 x 10 grid, its cases drawn
as points. heatmap_METRIC.png: the metric's mean per cell (its worst where a cell holds several
cases is in campaign.json).
"""
import collections
import csv
import json
import math
import re
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    try:
        v = float(text)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def cells(rows, xk, yk):
    """(x edges or values, y ..., {(i, j): [rows]}, grid?)"""
    xs = sorted({number(r[xk]) for r in rows if number(r[xk]) is not None})
    ys = sorted({number(r[yk]) for r in rows if number(r[yk]) is not None})
    grid = len(xs) * len(ys) <= 400 and len(xs) <= 20 and len(ys) <= 20
    out = collections.defaultdict(list)
    if grid:
        for r in rows:
            x, y = number(r[xk]), number(r[yk])
            if x is not None and y is not None:
                out[(xs.index(x), ys.index(y))].append(r)
        return xs, ys, out, True
    n = 10
    x0, x1, y0, y1 = xs[0], xs[-1], ys[0], ys[-1]
    xe = [x0 + (x1 - x0) * k / n for k in range(n + 1)]
    ye = [y0 + (y1 - y0) * k / n for k in range(n + 1)]
    for r in rows:
        x, y = number(r[xk]), number(r[yk])
        if x is None or y is None:
            continue
        i = min(int((x - x0) / (x1 - x0 or 1) * n), n - 1)
        j = min(int((y - y0) / (y1 - y0 or 1) * n), n - 1)
        out[(i, j)].append(r)
    return xe, ye, out, False


def governing(group):
    failed = [r["governing"] for r in group if r["pass"] != "true" and r["governing"]]
    if any(r["error"] for r in group):
        return "error"
    pool = failed or [r["governing"] for r in group if r["governing"]]
    return collections.Counter(pool).most_common(1)[0][0] if pool else ""


def extent(values, grid):
    if not grid:
        return values[0], values[-1]
    if len(values) == 1:
        return values[0] - 0.5, values[0] + 0.5
    lo = values[0] - (values[1] - values[0]) / 2
    hi = values[-1] + (values[-1] - values[-2]) / 2
    return lo, hi


def centres(values, grid):
    if grid:
        return values
    return [(a + b) / 2 for a, b in zip(values[:-1], values[1:])]


def draw_cells(ax, xs, ys, grid, fill):
    """fill(i, j) -> (colour, text) or None; cells drawn as rectangles."""
    cx, cy = centres(xs, grid), centres(ys, grid)

    def edges(v, k):
        if not grid:
            return v[k], v[k + 1]
        lo = v[k] - ((v[k] - v[k - 1]) / 2 if k > 0 else (v[1] - v[0]) / 2 if len(v) > 1 else 0.5)
        hi = v[k] + ((v[k + 1] - v[k]) / 2 if k + 1 < len(v) else (v[k] - v[k - 1]) / 2 if k > 0 else 0.5)
        return lo, hi

    for i in range(len(cx)):
        for j in range(len(cy)):
            f = fill(i, j)
            if f is None:
                continue
            colour, text, text_colour = f
            x0, x1 = edges(xs, i)
            y0, y1 = edges(ys, j)
            ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, facecolor=colour,
                                       edgecolor="white", linewidth=1.5))
            ax.text((x0 + x1) / 2, (y0 + y1) / 2, text, ha="center", va="center", fontsize=7,
                    color=text_colour)
    ax.set_xlim(*extent(xs, grid))
    ax.set_ylim(*extent(ys, grid))


def main():
    if len(sys.argv) != 6:
        sys.exit(__doc__)
    path, out, xk, yk, metric = sys.argv[1:]
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or xk not in rows[0] or yk not in rows[0]:
        sys.exit(f"{path}: no columns {xk} and {yk}")
    xs, ys, groups, grid = cells(rows, xk, yk)
    # The criteria's metrics (campaign.json beside the CSV), for the governing value per cell.
    metric_of = {}
    summary = os.path.join(os.path.dirname(os.path.abspath(path)), "campaign.json")
    if os.path.exists(summary):
        with open(summary) as f:
            for cname, crit in json.load(f).get("criteria", {}).items():
                metric_of[cname] = re.split(r"\s*(?:<=|>=|==|!=|<|>)", crit["criterion"])[0].strip()
    name = os.path.basename(os.path.dirname(os.path.abspath(path)))

    fig, ax = plt.subplots(figsize=(7.5, 5.5))

    def operability(i, j):
        g = groups.get((i, j))
        if not g:
            return None
        passed = sum(r["pass"] == "true" for r in g)
        gov = governing(g)
        if any(r["error"] for r in g):
            colour = "#9e9e9e"
        elif passed == len(g):
            colour = "#4caf50"
        elif passed == 0:
            colour = "#e53935"
        else:
            colour = "#ffb300"
        text = gov
        values = [number(r.get(metric_of.get(gov, ""), "")) for r in g]
        values = [v for v in values if v is not None]
        if values and len(g) == 1:
            text += f"\n{values[0]:.3g}"
        if len(g) > 1:
            text += f"\n{passed}/{len(g)}"
        return colour, text, "black" if passed == len(g) else "white"

    draw_cells(ax, xs, ys, grid, operability)
    if not grid:
        for r in rows:
            x, y = number(r[xk]), number(r[yk])
            if x is not None and y is not None:
                ax.plot(x, y, ".", color="black" if r["pass"] == "true" else "white",
                        markersize=2, alpha=0.6)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in
               ("#4caf50", "#ffb300", "#e53935", "#9e9e9e")]
    ax.legend(handles, ["all pass", "some pass", "none pass", "error"], loc="upper left",
              bbox_to_anchor=(1.01, 1.0), fontsize=8)
    ax.set_xlabel(xk)
    ax.set_ylabel(yk)
    total = sum(r["pass"] == "true" for r in rows)
    ax.set_title(f"{name}: operability, {total}/{len(rows)} cases pass\n"
                 "(text: the governing criterion, its metric; or the cases passing)", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "operability.png"), dpi=110)
    plt.close(fig)

    values = {}
    for key, g in groups.items():
        v = [number(r.get(metric, "")) for r in g]
        v = [x for x in v if x is not None]
        if v:
            values[key] = sum(v) / len(v)
    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    if values:
        lo, hi = min(values.values()), max(values.values())
        cmap = plt.get_cmap("viridis")
        norm = matplotlib.colors.Normalize(lo, hi if hi > lo else lo + 1)

        def heat(i, j):
            if (i, j) not in values:
                return None
            v = values[(i, j)]
            return cmap(norm(v)), f"{v:.3g}", "white" if norm(v) < 0.6 else "black"

        draw_cells(ax, xs, ys, grid, heat)
        sm = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
        fig.colorbar(sm, ax=ax, label=metric)
    ax.set_xlabel(xk)
    ax.set_ylabel(yk)
    ax.set_title(f"{name}: {metric}" + (" (mean per cell)" if not grid or
                                         any(len(g) > 1 for g in groups.values()) else ""),
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, f"heatmap_{metric}.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
