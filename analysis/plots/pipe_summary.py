#!/usr/bin/python3
"""Summary and plot of a dry pipe run: kinetic energy, bed height and wall loads over time,
and side and top views of the final state.

Usage: /usr/bin/python3 analysis/plots/pipe_summary.py OUTPUT.h5 PREFIX
writes PREFIX.png and PREFIX-summary.md and prints the summary.
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def bed_heights(f):
    times, top = [], []
    for name in sorted(f["snapshots"]):
        g = f["snapshots"][name]
        z = g["position"][:, 2] + g["radius"][:]
        times.append(g.attrs["time"])
        top.append(z.max())
    return np.array(times), np.array(top)


def main(path, prefix):
    with h5py.File(path, "r") as f:
        if f["pellet"].attrs.get("complete", 0) != 1:
            sys.exit(f"{path}: the run did not complete")
        ts = f["timeseries"]
        t, ke = ts["time"][:], ts["kinetic_energy"][:]
        wn, wt = ts["wall_normal_force"][:], ts["wall_tangential_force"][:]
        nwall = f["walls"].attrs["count"]
        kinds = [f["walls"][str(k)].attrs["type"].decode() for k in range(nwall)]
        last = f["snapshots"][sorted(f["snapshots"])[-1]]
        x, r, mass = last["position"][:], last["radius"][:], last["mass"][:]
        st, top = bed_heights(f)
    weight = mass.sum() * 9.81
    load = wn + wt  # rows: samples; cols: wall*3 + component
    vertical = -load[:, 2::3]  # upward support by each wall = minus the load it receives
    bottom = vertical[:, kinds.index("plane")] if "plane" in kinds else np.zeros_like(t)
    side = vertical[:, kinds.index("cylinder")] if "cylinder" in kinds else np.zeros_like(t)
    tail = t >= t[-1] - 0.1 * (t[-1] - t[0])
    lines = [
        f"# Dry pipe: {path}",
        "",
        f"- particles: {len(r)}, simulated time {t[-1]:.3f} s",
        f"- final kinetic energy: {ke[-1]:.3e} J",
        f"- bed top max(z + r): {top[-1] * 100:.3f} cm",
        f"- bottom support F_zb: {bottom[tail].mean():.5f} N, lateral wall F_zw: {side[tail].mean():.5f} N "
        f"(last 10 % of the run)",
        f"- weight of the bed: {weight:.5f} N; (F_zb + F_zw) / weight = {(bottom[tail] + side[tail]).mean() / weight:.5f}",
        f"- share carried by the wall (Janssen): {side[tail].mean() / weight:.3f}",
    ]
    text = "\n".join(lines) + "\n"
    print(text)
    with open(prefix + "-summary.md", "w") as out:
        out.write(text)

    fig = plt.figure(figsize=(12, 7))
    ax = fig.add_subplot(2, 3, 1)
    ax.semilogy(t, np.maximum(ke, 1e-30))
    ax.set(xlabel="t [s]", ylabel="kinetic energy [J]")
    ax = fig.add_subplot(2, 3, 2)
    ax.plot(st, top * 100)
    ax.set(xlabel="t [s]", ylabel="bed top max(z+r) [cm]")
    ax = fig.add_subplot(2, 3, 3)
    ax.plot(t, bottom, label="bottom F_zb")
    ax.plot(t, side, label="wall F_zw")
    ax.plot(t, bottom + side, label="sum")
    ax.axhline(weight, color="k", ls="--", lw=0.8, label="weight")
    ax.set(xlabel="t [s]", ylabel="vertical support [N]", ylim=(-0.2 * weight, 2.5 * weight))
    ax.legend(fontsize=8)
    for k, (i, j, name) in enumerate([(0, 2, "side view x-z"), (1, 2, "side view y-z"), (0, 1, "top view x-y")]):
        ax = fig.add_subplot(2, 3, 4 + k)
        for c, rr in zip(x, r):
            ax.add_patch(plt.Circle((c[i] * 100, c[j] * 100), rr * 100, fc="tab:blue", ec="k", lw=0.3, alpha=0.6))
        ax.set_aspect("equal")
        ax.set_xlim(-1.4, 1.4)
        ax.set_ylim(-0.2 if j == 2 else -1.4, top[-1] * 100 + 0.5 if j == 2 else 1.4)
        ax.set(title=name, xlabel="cm", ylabel="cm")
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=110)
    print(f"wrote {prefix}.png and {prefix}-summary.md")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
