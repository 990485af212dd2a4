#!/usr/bin/env bash
# Configures (once) and builds Ambidex with Ninja into ./build. Extra arguments go to ninja.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh
if [ ! -f build/build.ninja ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >&2
fi
cmake --build build "$@" >&2
