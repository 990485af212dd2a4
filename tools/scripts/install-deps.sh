#!/usr/bin/env bash
# Installs the Debian 12 packages Ambidex needs, only those missing. Idempotent; runs as root
# (or through sudo when available). Used by README's two commands and by .ci/run. Arguments name
# more packages (tools/scripts/fuzz.sh: clang and its libFuzzer runtime).
set -euo pipefail
packages=(cmake ninja-build g++ pkg-config libsimbody-dev libeigen3-dev libccd-dev liburdfdom-dev
  cyclonedds-dev cyclonedds-tools libtbb-dev libyaml-cpp-dev libtinyxml2-dev libgtest-dev
  libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  clang-format libzstd-dev liblz4-dev zlib1g-dev libssl-dev python3 binutils
  # benchmark peers (optional in the build, installed so the benches can compare)
  libompl-dev liborocos-kdl-dev libboost-serialization-dev libboost-filesystem-dev
  libboost-system-dev)
packages+=("$@")
# Node.js runs the tests that read recordings with independent libraries; a machine that has it
# from elsewhere (NodeSource) keeps it.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then packages+=(nodejs npm); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
