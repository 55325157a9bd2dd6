#!/usr/bin/python3
"""Plots the verification curves written by pellet-verify (CSV files in DIR) to DIR/NAME.png.

Usage: /usr/bin/python3 analysis/verification/plot_curves.py docs/verification
"""
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# Points digitized from the published curves of Chung & Ooi, Granular Matter 13 (2011) 643.
DIGITIZED = {
    "chung_ooi_4_tangential_restitution": ([5, 10, 15, 20, 30], [0.92, 0.49, 0.37, 0.37, 0.47]),
    "chung_ooi_4_spin": ([49.6, 59.7, 69.5], [461, 358, 245]),
    "chung_ooi_8_beta": ([0.22, 0.55, 0.73, 1.5, 24], [-0.82, -0.44, -0.24, 0.11, -0.32]),
}


def main(folder):
    for path in sorted(glob.glob(os.path.join(folder, "*.csv"))):
        name = os.path.splitext(os.path.basename(path))[0]
        with open(path) as f:
            xlabel, ylabel = f.readline().lstrip("# ").strip().split(" | ")
        data = np.genfromtxt(path, delimiter=",", skip_header=2, missing_values="", filling_values=np.nan)
        data = np.atleast_2d(data)
        fig, ax = plt.subplots(figsize=(5.5, 4))
        ax.plot(data[:, 0], data[:, 1], "o", label="pellet")
        if np.isfinite(data[:, 2]).any():
            ax.plot(data[:, 0], data[:, 2], "-", label="theory (sliding branch)" if "chung" in name else "fit")
        if name in DIGITIZED:
            x, y = DIGITIZED[name]
            ax.plot(x, y, "x", color="k", label="Chung & Ooi (digitized)")
        if "beta" in name:
            ax.set_xscale("log")
        ax.set(xlabel=xlabel, ylabel=ylabel, title=name.replace("_", " "))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(folder, name + ".png"), dpi=100)
        plt.close(fig)
        print("wrote", os.path.join(folder, name + ".png"))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
