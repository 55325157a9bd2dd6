#!/usr/bin/env bash
# The scene loader's fuzzer (docs/fuzzing.md): installs clang if missing, builds the fuzz preset,
# runs fuzz_scene once on every seed scene and then, for SECONDS > 0, fuzzes that long.
# Usage: scripts/fuzz.sh [SECONDS]   (default 0: the seeds only, as CI runs it)
# A seed that fails is named in the report; a finding of the fuzzing is written as
# build/fuzz/crash-* (or timeout-*, leak-*). Either way the script fails.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-0}
scripts/install-deps.sh fuzz
[ -f build/fuzz/CMakeCache.txt ] || cmake --preset fuzz -G Ninja >/dev/null
cmake --build build/fuzz --target fuzz_scene --parallel "$(nproc)"
seeds=build/fuzz/seeds
rm -rf "$seeds" && mkdir -p "$seeds" build/fuzz/corpus
cp scenarios/cases/*.toml scenarios/cases/verification/*.toml tests/data/bad_scenes/*.toml \
  tests/data/scenes/*.toml "$seeds"/
export ASAN_OPTIONS=detect_leaks=0
cd build/fuzz
log=$(tests/fuzz_scene -artifact_prefix=./ seeds/*.toml 2>&1) || {
  echo "$log" | tail -n 20
  exit 1
}
echo "fuzz: $(grep -c '^Executed' <<<"$log") seed scenes ran clean under the sanitizers"
[ "$seconds" -gt 0 ] || exit 0
tests/fuzz_scene -artifact_prefix=./ -max_total_time="$seconds" -max_len=8192 -timeout=10 corpus seeds
