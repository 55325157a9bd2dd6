#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the dry pipe scene (the reference
# study's pipe, 300 tridisperse spheres settling), then analyses it (bed height, wall loads,
# the shell's Voronoi map, force chains, regime) and writes the summaries and pictures to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh release
mkdir -p out
build/release/scenarios/pellet run scenarios/cases/pipe_settle.toml --out out/pipe_settle.h5
build/release/scenarios/pellet analyze out/pipe_settle.h5 --window 0.1 --plots
MPLBACKEND=Agg /usr/bin/python3 analysis/plots/pipe_summary.py out/pipe_settle.h5 out/pipe_settle
