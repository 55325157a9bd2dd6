#!/usr/bin/env bash
# Installs this build into a temporary prefix, builds plugins/example_drag out of tree against
# it (the exported CMake package), then runs the test program on the library it built.
# Usage: example_drag.sh BUILD_DIR SOURCE_DIR TEST_PROGRAM
set -euo pipefail
build=$1 source=$2 program=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
cmake -S "$source/plugins/example_drag" -B "$tmp/drag" -DCMAKE_PREFIX_PATH="$tmp/prefix" >/dev/null
cmake --build "$tmp/drag" >/dev/null
PELLET_EXAMPLE_DRAG="$tmp/drag/libexample_drag.so" "$program"
