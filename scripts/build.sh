#!/usr/bin/env bash
# Installs what is missing, then configures and builds one preset (default: release).
# Usage: scripts/build.sh [PRESET]
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
scripts/install-deps.sh
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
[ -f "build/$preset/CMakeCache.txt" ] || cmake --preset "$preset" "${generator[@]}" >/dev/null
cmake --build --preset "$preset" --parallel "$(nproc)"
