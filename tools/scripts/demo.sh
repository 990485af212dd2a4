#!/usr/bin/env bash
# Builds Ambidex and runs the main job: the grasping demo (`ambidex demo`, arguments passed on);
# on a build without it, the example graph.
set -euo pipefail
cd "$(dirname "$0")/../.."
bash tools/scripts/build.sh
export AMBIDEX_PLUGIN_PATH="$PWD/build/plugins"
export CYCLONEDDS_URI="file://$PWD/tests/dds/loopback.xml"
if ./build/bin/ambidex --help 2>/dev/null | grep -qE "^  demo( |$)"; then
  exec ./build/bin/ambidex demo "$@"
fi
exec ./build/bin/ambidex run scenes/example.yaml --duration 3 "$@"
