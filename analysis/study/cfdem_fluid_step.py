#!/usr/bin/python3
"""The CFDEM mode against its fluid step (docs/study.md, "The CFDEM mode's fluid step"): the runs
of analysis/study/cfdem_scan.py that differ in coupling_interval and void_fraction_rate, H (the
mean of max(z + r) over t >= 3.8 s) and dp A / W' against the fluid step, one line per
continuity form and porosity.

Usage: /usr/bin/python3 analysis/study/cfdem_fluid_step.py OUT.png SCANDIR [SCANDIR ...]
Reads every complete run (NAME.h5 beside NAME.toml) in the folders of the scene's model A, centre-cell
sampling, held forces and insertion seed, and prints them as a table; a run whose spheres reached
the outlet screen is listed, not drawn.
"""
import glob
import json
import os
import re
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DEFAULT_INTERVAL = 100  # validation_cfdem.toml's coupling_interval


def setting(text, key, default):
    m = re.search(r"^%s = (\S+)" % key, text, flags=re.M)
    return m.group(1) if m else default


def runs(folders):
    """(porosity, d eps/dt on, fluid step [s], H [m], dp A / W', at the screen) per complete run."""
    out = []
    for folder in folders:
        for scene in sorted(glob.glob(os.path.join(folder, "*.toml"))):
            h5 = scene[:-5] + ".h5"
            if not os.path.exists(h5):
                continue
            text = open(scene).read()
            if setting(text, "model_type", '"A"') != '"A"' or setting(text, "sampling", '"centre_cell"') != '"centre_cell"':
                continue
            if setting(text, "force_update", '"fluid_step"') != '"fluid_step"' or "min_void_fraction = 0.3" in text:
                continue
            if setting(text, "overlap", "true") != "true" or setting(text, "seed", "") == "2":
                continue
            with h5py.File(h5, "r") as f:
                dt = float(f["pellet"].attrs["dt"])  # the DEM step; a fluid step is interval of them
                t, top = f["timeseries/time"][:], f["timeseries/top"][:]
            held = t >= 3.8
            with open(h5 + ".analysis.json") as f:
                support = json.load(f).get("support", {}).get("dp_over_weight", [])
            dp = sum(support) / len(support) if support else float("nan")
            interval = int(setting(text, "coupling_interval", DEFAULT_INTERVAL))
            out.append((float(setting(text, "cfdem_porosity", "1")), setting(text, "void_fraction_rate", "false") == "true",
                        interval * dt, top[held].mean(), dp, top[held].max() > 0.44))
    return out


def main(png, folders):
    data = runs(folders)
    fig, (ax_h, ax_dp) = plt.subplots(1, 2, figsize=(10, 4.2))
    print("| porosity | d eps/dt | fluid step [ms] | H [cm] | dp A / W' |\n|---|---|---|---|---|")
    for p, r, s, h, dp, screen in sorted(data):
        print("| %g | %s | %.2f | %s | %.3f |" % (p, "on" if r else "off", 1e3 * s,
                                                "%.2f" % (100 * h) if not screen else "at the outlet screen", dp))
    for (porosity, rate), style in [((5.0, False), "o-"), ((5.0, True), "s-"), ((3.0, False), "^-")]:
        points = sorted((s, h, dp) for p, r, s, h, dp, screen in data if p == porosity and r == rate and not screen)
        if not points:
            continue
        label = "porosity %g, d eps/dt %s" % (porosity, "on" if rate else "off (CFDEM)")
        ax_h.plot([1e3 * s for s, _, _ in points], [100 * h for _, h, _ in points], style, label=label)
        ax_dp.plot([1e3 * s for s, _, _ in points], [dp for _, _, dp in points], style, label=label)
    ax_h.axhline(4.80, color="k", ls="--", lw=1, label="the study: 4.80 cm")
    for ax in (ax_h, ax_dp):
        ax.set_xscale("log", base=2)
        ax.set_xticks([0.53, 1.1, 2.2, 4.4, 8.8], ["0.53", "1.1", "2.2", "4.4", "8.8"])
        ax.minorticks_off()
        ax.set_xlabel("fluid step [ms]")
        ax.grid(alpha=0.3)
    ax_h.set_ylabel("H: mean of max(z + r), 12-s hold [cm]")
    ax_dp.set_ylabel("dp A / W'")
    ax_dp.axhline(1.0, color="k", ls=":", lw=1)
    ax_h.legend(fontsize=8)
    fig.suptitle("validation_cfdem.toml (CFDEM's big particle, cells of d/3): the bed against the fluid step")
    fig.tight_layout()
    fig.savefig(png, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
