#!/usr/bin/python3
"""Pictures of `pellet analyze --plots`, from OUTPUT.analysis.json:
PREFIX-height.png (H(t)), PREFIX-views.png (side and top views), PREFIX-voronoi.png (the
unwrapped shell's Voronoi map coloured by coordination: 6 red, 5 green, 7 blue, as in the study),
PREFIX-chains.png (force chains on the unwrapped shell, the pipe wall's load on each shell
particle as grey levels), PREFIX-diagnostics.png (what carries the weight, the granular
temperature and the wall layer over time; where the centres sit across and along the pipe; the
fluid's radial profiles and the void fraction the particles see, when the output has fluid cells).

Usage: /usr/bin/python3 analyze_plots.py OUTPUT.analysis.json PREFIX
"""
import json
import sys
import textwrap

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
    # The unwrapped shell at equal scales: the figure takes its proportions (a tall shell in a
    # wide figure left most of it empty), plus room for the labels and a colour bar.
    z = [q["z"] for q in sh["points"]] or [0.0]
    width, tall = sh["period"] * 100, (max(z) - min(z)) * 100 + 2
    fig, ax = plt.subplots(figsize=(min(12, max(4.5, 5.5 * width / tall + 3)), 6))
    ax.set_xlim(0, sh["period"] * 100)
    ax.set_aspect("equal")
    ax.set(xlabel="arc length r theta [cm]", ylabel="z [cm]")
    ax.set_title(textwrap.fill(title, 45), fontsize=9)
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


def window(ax, a):
    ax.axvspan(a["window_from"], a["time"], color="0.92")


def diagnostics(a, prefix):
    fluid = a.get("fluid")
    rows = 3 if fluid else 2
    fig, axes = plt.subplots(rows, 2, figsize=(10, 3.2 * rows))
    ax = axes[0, 0]
    s = a["support"]
    t = np.array(s["time"])
    if any(v is not None for v in s["dp_over_weight"]):
        ax.plot(t, np.array(s["dp_over_weight"], dtype=float), lw=0.6, label="fluid dp A / W'")
    ax.plot(t, s["bottom_share"], lw=0.6, label="bottom F_zb / W'")
    ax.plot(t, s["wall_share"], lw=0.6, label="lateral wall F_zw / W'")
    window(ax, a)
    ax.set(xlabel="t [s]", ylabel="share of the weight", title="what carries the bed")
    ax.legend(fontsize=7)
    ax = axes[0, 1]
    g = a["granular_temperature"]
    ax.semilogy(g["time"], np.maximum(np.array(g["value"], dtype=float), 1e-12), "-", lw=0.7, label="T [m^2/s^2]")
    window(ax, a)
    ax.set(xlabel="t [s]", ylabel="granular temperature [m^2/s^2]", title="fluctuations")
    if "wall_layer" in a:
        ax2 = ax.twinx()
        ax2.plot(a["bed_height"]["time"], a["wall_layer"]["value"], "-", color="tab:red", lw=0.8)
        ax2.set_ylabel("fraction in the wall layer", color="tab:red")
        ax2.set_ylim(0, 1.05)  # a whole wall layer (1) stays off the frame
    if "radial_distribution" in a:
        rd = a["radial_distribution"]
        ax = axes[1, 0]
        ax.bar(np.array(rd["radius"]) * 1e3, rd["density"], width=rd["radius"][0] * 2e3, color="tab:blue")
        ax.axvline(a["wall_layer"]["from"] * 1e3, color="k", ls="--", lw=0.8, label="wall layer from")
        ax.axvline(rd["pipe_radius"] * 1e3, color="k", lw=1.2, label="pipe wall")
        ax.set(xlabel="distance of the centre from the axis [mm]", ylabel="probability density [1/m]",
               title="centres across the pipe (window)")
        ax.legend(fontsize=7)
        ax = axes[1, 1]
        ax.plot(a["axial_solid_fraction"]["value"], np.array(a["axial_solid_fraction"]["height"]) * 100, "-o", ms=2)
        ax.axhline(a["bed_height"]["mean"] * 100, color="k", ls="--", lw=0.8, label="mean H")
        ax.set(xlabel="solid fraction of the slab", ylabel="height [cm]", title="along the pipe (window)")
        ax.legend(fontsize=7)
    if fluid:
        ax = axes[2, 0]
        r = np.array(fluid["radius"]) * 1e3
        ax.plot(r, np.array(fluid["void_fraction"], dtype=float), "-o", label="void fraction")
        ax.set(xlabel="r [mm]", ylabel="void fraction", title="fluid over the bed (window)")
        ax2 = ax.twinx()
        ax2.plot(r, np.array(fluid["axial_velocity"], dtype=float), "-s", color="tab:orange", label="u_z")
        ax2.plot(r, np.array(fluid["slip"], dtype=float), "--^", color="tab:green", label="slip u_z - v_z")
        ax2.set_ylabel("velocity [m/s]")
        ax2.legend(fontsize=7, loc="lower left")
        ax = axes[2, 1]
        seen = np.array([v for v in fluid["seen_void_fraction"] if v is not None])
        if seen.size:
            ax.hist(seen, bins=40, color="tab:purple")
        ax.axvline(0.8, color="k", ls="--", lw=0.8, label="Gidaspow's switch")
        ax.set(xlabel="void fraction of the centre cell", ylabel="particles x snapshots",
               title="what the particles see (window)")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(prefix + "-diagnostics.png", dpi=110)


def main(path, prefix):
    with open(path) as f:
        a = json.load(f)
    height(a, prefix)
    views(a, prefix)
    diagnostics(a, prefix)
    written = ["height", "views", "diagnostics"]
    if "shell" in a and a["shell"]["points"]:
        voronoi(a, prefix)
        chains(a, prefix)
        written += ["voronoi", "chains"]
    print("wrote " + ", ".join(prefix + "-" + w + ".png" for w in written))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
