#!/usr/bin/python3
"""Summary and plot of a fluidized-bed run: the bed height H(t) = max(z + r) against the
reference study's 4.80 cm, the pressure drop against the buoyant weight, the inflow.

Usage: /usr/bin/python3 analysis/plots/fluidized_summary.py OUTPUT.h5 PREFIX
writes PREFIX.png and PREFIX-summary.md and prints the summary. The fluidized period starts
at the end of the ramp ([fluid] start_time + ramp_time, read from the scene in the file)
plus 2 s for the bed to forget the ramp.
"""
import re
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PAPER_HEIGHT = 0.0480  # m, validation case (the study; docs/study.md)
# The height of a homogeneous bed of the validation case (N = 100, U = 0.132 m/s) at each law's
# equilibrium void fraction, H = 2.101 cm / (1 - eps) (docs/study.md, "Homogeneous estimates").
HOMOGENEOUS = {"gidaspow": 0.0815, "ergun": 0.0815, "wen_yu": 0.0504, "tenneti": 0.0469, "tang": 0.0451,
               "koch_hill": 0.0529, "di_felice": 0.0537, "beetstra": 0.0559, "rong": 0.0575,
               "richardson_zaki": 0.0486}


def fluid_key(scene, key, default):
    """A number from the [fluid] table of the scene text stamped in the output."""
    table = re.search(r"^\[fluid\](.*?)(^\[|\Z)", scene, re.S | re.M)
    if not table:
        return default
    m = re.search(r"^\s*" + key + r"\s*=\s*([-+0-9.eE]+)", table.group(1), re.M)
    return float(m.group(1)) if m else default


def main(path, prefix):
    with h5py.File(path, "r") as f:
        if f["pellet"].attrs.get("complete", 0) != 1:
            sys.exit(path + ": the run did not complete")
        # A scalar dataset; older outputs hold it as an attribute.
        scene = f["scene"]["text"][()] if "text" in f["scene"] else f["scene"].attrs["text"]
        scene = scene.decode() if isinstance(scene, bytes) else str(scene)
        ts = f["timeseries"]
        t = ts["time"][:]
        top = ts["top"][:]
        probes = ts["probes/fluid"]
        dp = probes["pressure_drop"][:]
        U = probes["superficial_velocity"][:]
        last = f["snapshots"][sorted(f["snapshots"])[-1]]
        radius = last["radius"][:]
        mass = last["mass"][:]
    rho_f = fluid_key(scene, "density", 1000.0)
    start = fluid_key(scene, "start_time", 0.0) + fluid_key(scene, "ramp_time", 0.8) + 2.0
    radius_pipe = fluid_key(scene, "radius", 0.0127)
    volume = 4.0 / 3.0 * np.pi * radius**3
    weight = 9.81 * np.sum(mass - rho_f * volume)
    area = np.pi * radius_pipe**2
    held = t >= start
    if held.sum() < 2:
        sys.exit(path + ": no fluidized period after t = %.2f s" % start)
    H, Hs = top[held].mean(), top[held].std()
    ratio = dp[held].mean() * area / weight

    m = re.search(r'^\s*drag\s*=\s*"(\w+)"', scene, re.M)
    law = m.group(1) if m else "gidaspow"
    homogeneous = HOMOGENEOUS.get(law)
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    ax[0].plot(t, top * 100, lw=0.6, label="pellet H(t) = max(z + r)")
    ax[0].axhline(PAPER_HEIGHT * 100, color="k", ls="--", label="study, mean 4.80 cm")
    if homogeneous:
        ax[0].axhline(homogeneous * 100, color="gray", ls=":", label="%s, homogeneous bed %.2f cm" % (law, homogeneous * 100))
    ax[0].axvline(start, color="r", lw=0.5)
    ax[0].set_ylabel("bed height [cm]")
    ax[0].legend(fontsize=8)
    ax[1].plot(t, dp * area / weight, lw=0.6, label="dp A / W'")
    ax[1].plot(t, U / max(U.max(), 1e-12), lw=0.8, label="U / U_max")
    ax[1].axhline(1.0, color="k", ls="--", lw=0.5)
    ax[1].set_xlabel("t [s]")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=120)

    lines = [
        "# Fluidized bed: " + path,
        "",
        "| quantity | pellet | reference |",
        "|---|---|---|",
        "| mean bed height H over t >= %.1f s | %.2f cm (std %.2f) | 4.80 cm (study)%s |"
        % (start, H * 100, Hs * 100, "; %.2f cm (%s, homogeneous bed)" % (homogeneous * 100, law) if homogeneous else ""),
        "| H against the study | %+.1f %% | within 3 %% is the target |" % (100 * (H / PAPER_HEIGHT - 1)),
        "| mean dp A / W' | %.4f | 1 |" % ratio,
        "| samples | %d | |" % held.sum(),
        "",
        "![H(t) and dp](%s.png)" % prefix.split("/")[-1],
    ]
    with open(prefix + "-summary.md", "w") as out:
        out.write("\n".join(lines) + "\n")
    print("\n".join(lines[:7]))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
