#!/usr/bin/env bash
# Builds everything and runs every unit and system test with ctest, in parallel.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/build.sh
cd build
ctest --output-on-failure -j "$(nproc)" --timeout 300 "$@"
