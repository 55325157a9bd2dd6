#!/usr/bin/env bash
# pellet and LIGGGHTS side by side on the benchmark scenes (same initial state,
# contact model, time step and number of steps), alternating the two engines in one invocation so
# that the machine's load hits both alike. Prints one line per run and the median ratio of the
# loop times (LIGGGHTS' "Loop time" against pellet's step loop; set-up and reading excluded).
#
# Usage: analysis/bench/side_by_side.sh [RUNS] [SCENE...]
#   SCENE: box50k box200k pipe5e6 pipe5e8, each as  NAME (one thread / one process)  or  NAME:2
#   (pellet on 2 threads against LIGGGHTS on 2 MPI processes). Default: 3 box50k box50k:2 pipe5e6
# Needs LIGGGHTS (apt-get install liggghts), a release build (scripts/build.sh), and in LIGGGHTS_BENCH
# the folder of the LIGGGHTS side's inputs: box/in.box and box/initial_state_{50k,200k}.csv.gz,
# pipe/in.pipe and pipe/data.pipe, tools/csv2data.py (the benchmark's own distribution; pellet's
# scenes read the same initial states from scenarios/data and analysis/bench/data).
set -euo pipefail
cd "$(dirname "$0")/../.."
runs=${1:-3}
shift || true
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(box50k box50k:2 pipe5e6)
shared=${LIGGGHTS_BENCH:?set LIGGGHTS_BENCH to the folder of the LIGGGHTS benchmark inputs}
pellet=build/release/scenarios/pellet
command -v liggghts >/dev/null || { echo "side_by_side: LIGGGHTS is not installed (apt-get install liggghts)" >&2; exit 2; }
[ -x "$pellet" ] || { echo "side_by_side: build pellet first (scripts/build.sh)" >&2; exit 2; }
work=build/bench
mkdir -p "$work"
[ -f "$work/data.bed50k" ] || /usr/bin/python3 "$shared/tools/csv2data.py" "$shared/box/initial_state_50k.csv.gz" 2500 0.030 0.030 0.002 "$work/data.bed50k"
[ -f "$work/data.bed200k" ] || /usr/bin/python3 "$shared/tools/csv2data.py" "$shared/box/initial_state_200k.csv.gz" 2500 0.060 0.060 0.002 "$work/data.bed200k"
cp "$shared/pipe/data.pipe" "$work/data.pipe"

liggghts_cmd() { # scene procs -> prints the loop time in seconds
  local scene=$1 procs=$2 mpi=()
  [ "$procs" -gt 1 ] && mpi=(mpirun --allow-run-as-root --oversubscribe -np "$procs")
  local args
  case $scene in
    box50k) args=(-in "$PWD/$shared/box/in.box" -var data data.bed50k -var L 0.030 -var nsteps 2000) ;;
    box200k) args=(-in "$PWD/$shared/box/in.box" -var data data.bed200k -var L 0.060 -var nsteps 1000) ;;
    pipe5e6) args=(-in "$PWD/$shared/pipe/in.pipe" -var E 5e6 -var dt 6.923674e-05 -var nsteps 14444) ;;
    pipe5e8) args=(-in "$PWD/$shared/pipe/in.pipe" -var E 5e8 -var dt 6.923674e-06 -var nsteps 144432) ;;
  esac
  (cd "$work" && "${mpi[@]}" liggghts "${args[@]}" -log none -echo none) | awk '/^Loop time of/ {print $4}'
}
pellet_scene() {
  case $1 in
    box50k) echo scenarios/cases/box_bed.toml ;;
    box200k) echo analysis/bench/scenes/box_200k.toml ;;
    pipe5e6) echo scenarios/cases/bench/pipe_E5e6.toml ;;
    pipe5e8) echo scenarios/cases/bench/pipe_E5e8.toml ;;
  esac
}

echo "# side by side, $(date -u +%F), commit $(git rev-parse --short HEAD), $(nproc) cores, $runs runs each"
printf "%-10s %7s %4s %12s %12s %8s\n" scene threads run pellet_s liggghts_s ratio
for spec in "${scenes[@]}"; do
  scene=${spec%%:*}
  threads=1
  [ "$spec" != "$scene" ] && threads=${spec##*:}
  ratios=()
  for ((r = 1; r <= runs; r++)); do
    line=$("$pellet" bench "$(pellet_scene "$scene")" --threads "$threads")
    p=$(sed -n 's/.* loop_s=\([^ ]*\).*/\1/p' <<<"$line")
    l=$(liggghts_cmd "$scene" "$threads")
    ratio=$(awk -v l="$l" -v p="$p" 'BEGIN {printf "%.3f", l / p}')
    ratios+=("$ratio")
    printf "%-10s %7s %4s %12s %12s %8s\n" "$scene" "$threads" "$r" "$p" "$l" "$ratio"
    echo "  pellet: $line"
  done
  median=$(printf "%s\n" "${ratios[@]}" | sort -g | awk '{a[NR] = $1} END {print (NR % 2) ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2}')
  echo "median LIGGGHTS/pellet loop-time ratio for $scene on $threads: $median (pellet is $median times as fast)"
done
