#!/usr/bin/env bash
# usage: sweep_mpi.sh PELLET MPIEXEC SWEEP.toml
# Runs the sweep with --jobs 2 and under MPIEXEC -np 2; the two results.csv must agree in every
# column but wall_s (each case is deterministic), and a second MPI run must resume every case.
set -euo pipefail
pellet=$1 mpiexec=$2 sweep=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
"$pellet" sweep "$sweep" --out "$dir/jobs" --jobs 2 --no-plots
"$mpiexec" -np 2 "$pellet" sweep "$sweep" --out "$dir/mpi" --no-plots
without_wall() { /usr/bin/python3 -c '
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
k = rows[0].index("wall_s")
for r in rows: print(",".join(r[:k] + r[k + 1:]))' "$1"; }
diff <(without_wall "$dir/jobs/results.csv") <(without_wall "$dir/mpi/results.csv")
rows=$(($(wc -l < "$dir/mpi/results.csv") - 1))
[ "$rows" -ge 4 ] || { echo "expected at least 4 cases, got $rows"; exit 1; }
grep -c ',done,0,' "$dir/mpi/results.csv" | grep -qx "$rows" || { echo "not every case is done"; exit 1; }
"$mpiexec" -np 2 "$pellet" sweep "$sweep" --out "$dir/mpi" --no-plots 2> "$dir/resume.txt"
grep -q "$rows already done, 0 to run" "$dir/resume.txt" || { cat "$dir/resume.txt"; exit 1; }
echo "jobs and MPI agree on $rows cases; the second MPI run resumed all of them"
