#!/usr/bin/python3
"""Pictures of `pellet analyze --plots`, from OUTPUT.analysis.json:
PREFIX-height.png (H(t)), PREFIX-views.png (side and top views), PREFIX-voronoi.png (the
unwrapped shell's Voronoi map coloured by coordination: 6 red, 5 green, 7 blue, as in the study),
PREFIX-chains.png (force chains on the unwrapped shell, the pipe wall's load on each shell
particle as grey levels).

Usage: /usr/bin/python3 analyze_plots.py OUTPUT.analysis.json PREFIX
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PolyCollection  # noqa: E402

COLOURS = {5: "tab:green", 6: "tab:red", 7: "tab:blue"}


def height(a, prefix):
    h = a["bed_height"]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(h["time"], np.array(h["height"]) * 100, "-o", ms=3)
    ax.axvspan(a["window_from"], a["time"], color="0.9", label="window")
    ax.set(xlabel="t [s]", ylabel="bed height H [cm]", title=h["definition"])
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(prefix + "-height.png", dpi=110)


def views(a, prefix):
    p = np.array(a["positions"])
    fig, axes = plt.subplots(1, 3, figsize=(10, 5), gridspec_kw={"width_ratios": [1, 1, 1.6]})
    top = (p[:, 2] + p[:, 3]).max() * 100
    for ax, (i, j, name) in zip(axes, [(0, 2, "side x-z"), (1, 2, "side y-z"), (0, 1, "top x-y")]):
        order = np.argsort(p[:, 1 if j == 2 else 2])
        for c in p[order]:
            ax.add_patch(plt.Circle((c[i] * 100, c[j] * 100), c[3] * 100, fc="tab:blue", ec="k", lw=0.3, alpha=0.7))
        ax.set_aspect("equal")
        r = 1.05 * np.abs(p[:, :2]).max() * 100 + p[:, 3].max() * 100
        ax.set_xlim(-r, r)
        ax.set_ylim((-0.2, top + 0.5) if j == 2 else (-r, r))
        ax.set(title=name, xlabel="cm", ylabel="cm")
    fig.tight_layout()
    fig.savefig(prefix + "-views.png", dpi=110)


def shell_axes(a, title):
    sh = a["shell"]
    fig, ax = plt.subplots(figsize=(9, 5))
    ax.set_xlim(0, sh["period"] * 100)
    ax.set_aspect("equal")
    ax.set(xlabel="arc length r theta [cm]", ylabel="z [cm]", title=title)
    return fig, ax, sh


def voronoi(a, prefix):
    fig, ax, sh = shell_axes(a, "unwrapped shell: 6 red, 5 green, 7 blue (edge cells pale)")
    polys, colours = [], []
    d = a["mean_diameter"]
    for q in sh["points"]:
        cell = np.array(q["cell"])
        # Edge cells are open towards the free end: draw only their centres.
        if len(cell) < 3 or (q["edge"] and np.abs(cell).max() > 1.5 * d):
            continue
        for shift in (-sh["period"], 0.0, sh["period"]):
            polys.append((cell + [q["s"] + shift, q["z"]]) * 100)
            c = matplotlib.colors.to_rgba(COLOURS.get(q["n"], "0.6"), 0.25 if q["edge"] else 0.85)
            colours.append(c)
    ax.add_collection(PolyCollection(polys, facecolors=colours, edgecolors="k", linewidths=0.4))
    s = np.array([[q["s"], q["z"]] for q in sh["points"]]) * 100
    ax.plot(s[:, 0], s[:, 1], "k.", ms=3)
    ax.set_ylim(s[:, 1].min() - 1, s[:, 1].max() + 1)
    fig.tight_layout()
    fig.savefig(prefix + "-voronoi.png", dpi=110)


def chains(a, prefix):
    fig, ax, sh = shell_axes(a, "force chains on the shell (width and colour by force); wall load in grey")
    s = np.array([[q["s"], q["z"]] for q in sh["points"]])
    segments, forces = [], []
    for i, j, f in sh["chains"]:
        d = s[j] - s[i]
        d[0] -= sh["period"] * np.round(d[0] / sh["period"])
        for shift in (-sh["period"], 0.0, sh["period"]):
            p0 = s[i] + [shift, 0]
            segments.append([p0 * 100, (p0 + d) * 100])
            forces.append(f)
    wall = np.zeros(len(s))
    for i, f in sh["wall_force"]:
        wall[i] = f
    ax.scatter(s[:, 0] * 100, s[:, 1] * 100, c=wall, cmap="Greys", s=60, edgecolors="k", linewidths=0.3,
               vmin=0, vmax=max(wall.max(), 1e-30))
    if segments:
        f = np.array(forces)
        lc = LineCollection(segments, linewidths=0.5 + 3.0 * f / f.max(), cmap="inferno_r", array=f)
        ax.add_collection(lc)
        fig.colorbar(lc, ax=ax, label="contact force [N]", shrink=0.7)
    ax.set_ylim(s[:, 1].min() * 100 - 1, s[:, 1].max() * 100 + 1)
    fig.tight_layout()
    fig.savefig(prefix + "-chains.png", dpi=110)


def main(path, prefix):
    with open(path) as f:
        a = json.load(f)
    height(a, prefix)
    views(a, prefix)
    written = ["height", "views"]
    if "shell" in a and a["shell"]["points"]:
        voronoi(a, prefix)
        chains(a, prefix)
        written += ["voronoi", "chains"]
    print("wrote " + ", ".join(prefix + "-" + w + ".png" for w in written))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
