#!/usr/bin/python3
"""Pictures of a sweep's results.csv (`pellet sweep` calls this for the sweep file's [[plot]]s).

usage: sweep_plots.py RESULTS.csv KIND:X:Y [KIND:X:Y ...]
  mean:X:Y    the ensemble mean of Y against X, the seeds' standard deviation as error bars,
              one line per combination of the other axes
  regime:X:Y  a map in (X, Y): one marker per regime, the most frequent over the seeds (a grey
              cross where every case of the point failed)
Each picture is written beside RESULTS.csv as plot-KIND-X-Y.png. Only cases whose status is
"done" are drawn.
"""
import collections
import csv
import json
import math
import os
import sys

import matplotlib.pyplot as plt

MARKERS = {"fluidized": ("o", "tab:blue"), "crystal-like shell": ("h", "tab:red"),
           "metastable": ("s", "tab:orange"), "fixed bed": ("X", "k"), "entrained": ("^", "tab:green")}


def number(text):
    try:
        v = float(text)
        return v if math.isfinite(v) else None
    except ValueError:
        return None


def axis_columns(header):
    return header[1:header.index("seed")]


def mean_plot(rows, header, x, y, ax):
    others = [c for c in axis_columns(header) if c not in (x, y)]
    lines = collections.defaultdict(lambda: collections.defaultdict(list))
    for r in rows:
        xv, yv = number(r[x]), number(r[y])
        if xv is not None and yv is not None:
            lines[tuple(r[c] for c in others)][xv].append(yv)
    for key, points in sorted(lines.items()):
        xs = sorted(points)
        means = [sum(points[v]) / len(points[v]) for v in xs]
        stds = [math.sqrt(sum((p - m) ** 2 for p in points[v]) / max(1, len(points[v]) - 1))
                for v, m in zip(xs, means)]
        label = ", ".join(f"{c} = {v}" for c, v in zip(others, key)) or None
        ax.errorbar(xs, means, yerr=stds, marker="o", capsize=3, label=label)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    xs = [v for points in lines.values() for v in points]
    if xs and min(xs) > 0 and max(xs) >= 20 * min(xs):  # a logarithmic range
        ax.set_xscale("log")
    if any(k for k in lines):
        ax.legend(fontsize=7)


def regime_plot(rows, x, y, ax, failed=()):
    votes = collections.defaultdict(collections.Counter)
    for r in failed:  # a point whose every case failed shows as such
        xv, yv = number(r[x]), number(r[y])
        if xv is not None and yv is not None:
            votes[(xv, yv)]["failed"] += 0
    for r in rows:
        xv, yv = number(r[x]), number(r[y])
        if xv is not None and yv is not None and r["regime"]:
            votes[(xv, yv)][r["regime"]] += 1
    shown = set()
    for (xv, yv), count in votes.items():
        regime = max(count, key=lambda k: (count[k], not k.startswith("failed")))
        marker, colour = MARKERS.get(regime, ("x", "0.5") if regime.startswith("failed") else ("D", "tab:purple"))
        ax.scatter([xv], [yv], marker=marker, color=colour, s=80, label=None if regime in shown else regime)
        shown.add(regime)
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    # Beside the axes: inside, the legend would hide the points of a corner.
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def sweep_name(path):
    """The sweep's name from results.json beside results.csv, else the folder's."""
    try:
        with open(os.path.join(os.path.dirname(path), "results.json")) as f:
            return json.load(f)["sweep"]
    except (OSError, ValueError, KeyError):
        return os.path.basename(os.path.dirname(os.path.abspath(path)))


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    path = sys.argv[1]
    with open(path, newline="") as f:
        reader = csv.reader(f)
        header = next(reader)
        rows = [dict(zip(header, r)) for r in reader]
    done = [r for r in rows if r["status"] == "done"]
    for spec in sys.argv[2:]:
        kind, x, y = spec.split(":")
        fig, ax = plt.subplots(figsize=(7.0 if kind == "regime" else 5.5, 4))
        if kind == "regime":
            regime_plot(done, x, y, ax, [r for r in rows if r["status"] not in ("done", "not_run")])
        else:
            mean_plot(done, header, x, y, ax)
        ax.set_title(f"{sweep_name(path)}: {len(done)} of {len(rows)} cases", fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(os.path.dirname(path), f"plot-{kind}-{x}-{y}.png"), dpi=120)
        plt.close(fig)


if __name__ == "__main__":
    main()
