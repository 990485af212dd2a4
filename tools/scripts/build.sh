#!/usr/bin/env bash
# Configures (once) and builds Ambidex with Ninja into ./build. Extra arguments go to ninja.
# AMBIDEX_BUILD_DIR names another build folder, AMBIDEX_CONFIGURE_ARGS adds arguments to its first
# configure (test.sh --asan/--tsan use both).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/install-deps.sh
dir=${AMBIDEX_BUILD_DIR:-build}
if [ ! -f "$dir/build.ninja" ]; then
  # shellcheck disable=SC2086 # the configure arguments are words
  cmake -S . -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo ${AMBIDEX_CONFIGURE_ARGS:-} >&2
fi
cmake --build "$dir" "$@" >&2
