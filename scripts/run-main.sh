#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the reference study's validation case
# (100 tridisperse spheres fluidized by water at U = 0.132 m/s in the D = 25.4 mm pipe: settle,
# ramp 0.8 s, hold 60 s; scenarios/cases/fluidized_bed.toml), then analyses it (bed height
# against the study's 4.80 cm, pressure drop against the buoyant weight, wall loads, the
# shell's Voronoi map, regime) and writes the summaries and pictures to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release
mkdir -p out
build/release/scenarios/pellet run scenarios/cases/fluidized_bed.toml --out out/fluidized_bed.h5
build/release/scenarios/pellet analyze out/fluidized_bed.h5 --window 58 --fluid-density 1000 --plots
MPLBACKEND=Agg /usr/bin/python3 analysis/plots/fluidized_summary.py out/fluidized_bed.h5 out/fluidized_bed
