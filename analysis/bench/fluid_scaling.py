#!/usr/bin/python3
"""pellet's 3D fluid cost per fluid step, per active cell and per particle, across cell sizes
and particle counts: `pellet bench` of the CFDEM scene (scenarios/study/validation_cfdem.toml,
its fluid settings: implicit Euler, multigrid, k-epsilon; pellet's divided void fraction, since
CFDEM's big particle refuses cells above d/2) with the inflow ramped up over the first 0.05 s (switched on at once, the first fluid step on cells of d/4 does
not converge),
cells of d, d/2, d/3, d/4 at N = 100 (5.88 mm spheres), and 100 to 10 000 spheres of 1.5 mm on
cells of 1.96 mm (the pipe holds 10 000 of them below 0.25 m). One invocation, one thread.

Usage: /usr/bin/python3 analysis/bench/fluid_scaling.py [--steps S] > table.md
Runs from the repository's root with build/release/scenarios/pellet (or $PELLET).
"""
import os
import re
import subprocess
import sys

PELLET = os.environ.get("PELLET", "build/release/scenarios/pellet")
SCENE = "scenarios/study/validation_cfdem.toml"
D = 5.88e-3
# CFDEM's big particle refuses cells above d/2: pellet's divided scheme in every row.
COMMON = ["fluid.start_time=0", "fluid.ramp_time=0.05", "fluid.void_fraction=divided"]


def bench(sets, steps):
    args = [PELLET, "bench", SCENE, "--threads", "1", "--steps", str(steps)]
    for s in COMMON + sets:
        args += ["--set", s]
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    line = next(l for l in out.splitlines() if l.startswith("bench fluid"))
    fields = dict(kv.split("=", 1) for kv in line.split()[2:])
    loop = float(re.search(r"loop_s=([0-9.e+-]+)", out).group(1))
    return fields, loop


def phases(fields):
    names = ("deposit", "filter", "exchange", "predictor", "pressure", "turbulence")
    return {n: float(fields[n + "_ms"]) for n in names}


def main(steps):
    print("Cost per fluid step (one thread, %d DEM steps = %d fluid steps, inflow ramped over the first 0.05 s).\n"
          % (steps, steps // 100))
    print("| cells | active cells | particles | fluid step ms | ns per cell-step | of which: predictor, "
          "pressure, turbulence ms | ns per particle-step (deposit + exchange) |")
    print("|---|---|---|---|---|---|---|")
    rows = [("d", D, 100, None), ("d/2", D / 2, 100, None), ("d/3", D / 3, 100, None), ("d/4", D / 4, 100, None)]
    for n in (100, 1000, 3000, 10000):
        rows.append(("1.96 mm", D / 3, n, 1.5e-3))
    for label, h, n, small in rows:
        sets = ["fluid.cell_size=%g" % h, "insert.0.count=%d" % n]
        if small:
            sets += ["insert.0.distribution=mono", "insert.0.diameter=%g" % small, "insert.0.z_max=0.25"]
        fields, loop = bench(sets, steps)
        ph = phases(fields)
        cells, fsteps = int(fields["cells"]), int(fields["fluid_steps"])
        step_ms = sum(ph.values())
        per_particle = 1e6 * (ph["deposit"] + ph["exchange"]) / n
        print("| %s | %d | %d | %.2f | %.0f | %.2f, %.2f, %.2f | %.0f |" % (
            label, cells, n, step_ms, 1e6 * step_ms / cells, ph["predictor"], ph["pressure"], ph["turbulence"],
            per_particle))
        sys.stdout.flush()


if __name__ == "__main__":
    args = sys.argv[1:]
    steps = int(args[args.index("--steps") + 1]) if "--steps" in args else 2000
    main(steps)
