#!/usr/bin/env bash
# Installs the npm packages the tests use (tests/interop/*/package-lock.json), only when missing or
# older than their lock file. Run by test.sh; Node.js and npm come from install-deps.sh.
set -euo pipefail
cd "$(dirname "$0")/../.."
for lock in tests/interop/*/package-lock.json; do
  dir=$(dirname "$lock")
  if [ ! -d "$dir/node_modules" ] || [ "$lock" -nt "$dir/node_modules" ]; then
    echo "install-js: npm ci in $dir" >&2
    npm ci --prefix "$dir" --no-audit --no-fund --ignore-scripts --loglevel=error >&2
    touch "$dir/node_modules"
  fi
done
