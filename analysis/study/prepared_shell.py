#!/usr/bin/python3
"""A hexagonal wall shell as a particle file for `[[insert]] type = "file"` (docs/study.md,
"Prepared shells"): rings of m spheres against the pipe's wall, each ring turned by half a step
against the one below, so that every sphere rests in the saddle of two below it, the lattice the
study's shells show (six neighbours on the unwrapped wall). The spheres start at rest with a gap
of `gap` to the wall and to each other; the scene's settling stage closes it.

Usage: /usr/bin/python3 analysis/study/prepared_shell.py N FILE [--per-ring M] [--diameters D,...]
       [--fractions F,...] [--pipe-radius R] [--seed S] [--above K]
Defaults: the study's tridisperse spheres (5.86, 5.88, 5.90 mm; 25/50/25 %), 10 a ring, R = 12.7 mm.
The diameters are drawn in the fractions with numpy's generator seeded by S; the ring spacing is
set by the largest, so that no two spheres overlap. --above K adds K spheres at random positions
from 1 cm above the lattice's top over 30 cm (no two closer than 0.1 mm; their own generator,
seed 11), to settle on and into the lattice: a shell's nucleus under a bed.
"""
import argparse
import math

import numpy as np


def shell(n, per_ring, diameters, fractions, pipe_radius, seed, gap=2e-5):
    """Rows (x, y, z, radius) of the shell, bottom ring first."""
    rng = np.random.default_rng(seed)
    d = rng.choice(diameters, size=n, p=fractions)
    d_max = max(diameters)
    ring_radius = pipe_radius - 0.5 * d_max - gap
    chord = 2.0 * ring_radius * math.sin(math.pi / per_ring)
    if chord < d_max + gap:
        raise SystemExit(f"{per_ring} spheres of {d_max} m do not fit in a ring of radius {ring_radius} m")
    # Rings turned by half a step: neighbours in the next ring are half a chord apart along the
    # wall, so the ring spacing follows from their distance d_max + gap.
    half = 2.0 * ring_radius * math.sin(0.5 * math.pi / per_ring)
    spacing = math.sqrt((d_max + gap) ** 2 - half**2)
    rows = []
    for i in range(n):
        ring, k = divmod(i, per_ring)
        theta = 2.0 * math.pi * (k + 0.5 * (ring % 2)) / per_ring
        r = 0.5 * d[i]
        rr = pipe_radius - r - gap
        rows.append((rr * math.cos(theta), rr * math.sin(theta), 0.5 * d_max + gap + ring * spacing, r))
    return rows


def above(rows, k, diameters, fractions, pipe_radius, seed=11, gap=1e-4):
    """k more spheres at random above the rows, none within gap of another or of the wall."""
    rng = np.random.default_rng(seed)
    top = max(z + r for _, _, z, r in rows)
    out = list(rows)
    while len(out) < len(rows) + k:
        r = 0.5 * rng.choice(diameters, p=fractions)
        rr = (pipe_radius - r - gap) * math.sqrt(rng.random())
        theta = 2.0 * math.pi * rng.random()
        z = top + 0.01 + 0.30 * rng.random()
        x, y = rr * math.cos(theta), rr * math.sin(theta)
        if all((x - a) ** 2 + (y - b) ** 2 + (z - c) ** 2 > (r + e + gap) ** 2 for a, b, c, e in out):
            out.append((x, y, z, r))
    return out


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("n", type=int)
    p.add_argument("file")
    p.add_argument("--per-ring", type=int, default=10)
    p.add_argument("--diameters", default="5.86e-3,5.88e-3,5.90e-3")
    p.add_argument("--fractions", default=None)
    p.add_argument("--pipe-radius", type=float, default=0.0127)
    p.add_argument("--seed", type=int, default=7)
    p.add_argument("--above", type=int, default=0)
    a = p.parse_args()
    diameters = [float(x) for x in a.diameters.split(",")]
    if a.fractions:
        fractions = [float(x) for x in a.fractions.split(",")]
    else:
        fractions = [0.25, 0.5, 0.25] if len(diameters) == 3 else [1.0 / len(diameters)] * len(diameters)
    rows = shell(a.n, a.per_ring, diameters, fractions, a.pipe_radius, a.seed)
    if a.above:
        rows = above(rows, a.above, diameters, fractions, a.pipe_radius)
    with open(a.file, "w") as f:
        f.write("id,x,y,z,radius,vx,vy,vz\n")
        for i, (x, y, z, r) in enumerate(rows):
            f.write(f"{i},{x:.7e},{y:.7e},{z:.7e},{r:.7e},0,0,0\n")


if __name__ == "__main__":
    main()
