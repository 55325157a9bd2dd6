#!/usr/bin/env bash
# pellet's 3D fluid against OpenFOAM's DPMFoam on the study's pipe at about the same cell count,
# one core each, alternating the two codes in one invocation so that the machine's load hits
# both alike. Prints, per run, the CPU seconds per simulated second of each code's time loop
# (set-up excluded: pellet bench's loop_s, DPMFoam's ExecutionTime after its first step) and
# the median ratio DPMFoam / pellet.
#
# Usage: DPMFOAM_BENCH=DIR analysis/bench/fluid_vs_dpmfoam.sh [RUNS]
#   DIR: the DPMFoam benchmark's case generator (makecase.py, env.sh: an O-grid pipe with the
#   study's 100 spheres; its distribution, like the LIGGGHTS inputs of side_by_side.sh).
# pellet: scenarios/study/validation_cfdem.toml (CFDEM's big particle, Gidaspow, k-epsilon,
# implicit Euler, multigrid) on cells of 2.315 mm (about 23k cells, DPMFoam's mesh: 12 cells
# across, dz = 2.12 mm, 22,896 cells). Both: settle 0.2 s, ramp 0.2 s, hold 0.4 s.
# Needs Debian's openfoam (apt-get install openfoam) and a release build.
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:-2}
bench=${DPMFOAM_BENCH:?set DPMFOAM_BENCH to the folder of the DPMFoam case generator}
pellet=build/release/scenarios/pellet
command -v DPMFoam >/dev/null || { echo "fluid_vs_dpmfoam: OpenFOAM is not installed (apt-get install openfoam)" >&2; exit 2; }
[ -x "$pellet" ] || { echo "fluid_vs_dpmfoam: build pellet first (scripts/build.sh)" >&2; exit 2; }
work=build/bench/dpmfoam
mkdir -p "$work"
# shellcheck source=/dev/null
source "$bench/env.sh"
simulated=0.8

pellet_rate() { # -> cells and CPU s per simulated s of the step loop
  local line
  line=$("$pellet" bench scenarios/study/validation_cfdem.toml --threads 1 \
    --set fluid.cell_size=2.315e-3 --set fluid.start_time=0.2 --set fluid.ramp_time=0.2 \
    --set stage.settle.duration=0.2 --set stage.ramp.duration=0.2 --set stage.fluidized.duration=0.4)
  local loop cells
  loop=$(sed -n 's/.* loop_s=\([^ ]*\).*/\1/p' <<<"$line" | head -1)
  cells=$(sed -n 's/.*bench fluid cells=\([0-9]*\).*/\1/p' <<<"$line" | head -1)
  awk -v l="$loop" -v c="$cells" -v s="$simulated" 'BEGIN {printf "%s %.2f", c, l / s}'
}

dpmfoam_rate() { # -> cells and CPU s per simulated s after the first step
  local case=$work/pipe
  rm -rf "$case"
  /usr/bin/python3 "$bench/makecase.py" "$case" --N 6 --M 3 --H 0.45 --dz 0.00212 --turb kEpsilon \
    --tSettle 0.2 --tRamp 0.2 --endTime "$simulated" >/dev/null
  (cd "$case" && blockMesh >log.blockMesh 2>&1 && taskset -c 1 DPMFoam >log.DPMFoam 2>&1)
  local cells
  cells=$(sed -n 's/^ *nCells: *\([0-9]*\).*/\1/p' "$case/log.blockMesh" | head -1)
  awk -v c="$cells" '/^Time = / {t = $3} /^ExecutionTime/ {if (!n++) {t0 = t; e0 = $3} t1 = t; e1 = $3}
    END {printf "%s %.2f", c, (e1 - e0) / (t1 - t0)}' "$case/log.DPMFoam"
}

echo "# pellet's fluid against DPMFoam, $(date -u +%F), commit $(git rev-parse --short HEAD), $(nproc) cores, one core each"
printf "%4s %12s %14s %12s %14s %8s\n" run pellet_cells pellet_cpu_s_s dpm_cells dpm_cpu_s_s ratio
ratios=()
for ((r = 1; r <= runs; r++)); do
  read -r pc pr <<<"$(pellet_rate)"
  read -r dc dr <<<"$(dpmfoam_rate)"
  ratio=$(awk -v a="$dr" -v b="$pr" 'BEGIN {printf "%.2f", a / b}')
  ratios+=("$ratio")
  printf "%4d %12s %14s %12s %14s %8s\n" "$r" "$pc" "$pr" "$dc" "$dr" "$ratio"
done
printf "median DPMFoam / pellet: %s\n" "$(printf "%s\n" "${ratios[@]}" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}')"
