#!/usr/bin/env bash
# The whole test suite: installs what is missing, builds, runs every CTest test.
# Usage: scripts/test.sh [PRESET] [extra ctest arguments]   (default preset: release)
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
shift || true
scripts/build.sh "$preset"
ctest --preset "$preset" --parallel "$(nproc)" "$@"
