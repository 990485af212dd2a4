#!/usr/bin/env bash
# The cross-host port round trip against the same-host one: tests/dds/two_hosts.sh makes two
# hosts (network namespaces joined by a veth pair), and port_roundtrip_bench's two-process
# exchanges run with the echo process on the same host and on the other one, alternately, ROUNDS
# times (default 3). Needs root and a build with benchmarks (build/tests/bench/...).
#   bash tools/scripts/two_hosts_bench.sh [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/../.."
rounds=${1:-3}
bench=build/tests/bench/framework/port_roundtrip_bench
id=$$
bash tests/dds/two_hosts.sh up "$id"
trap 'bash tests/dds/two_hosts.sh down "$id"' EXIT
export CYCLONEDDS_URI="file://$PWD/tests/dds/two_hosts.xml"
run() {
  ip netns exec "ambidex-$id-a" env "$@" "$bench" --benchmark_filter='TwoProcesses' \
    --benchmark_repetitions=5 --benchmark_report_aggregates_only=true 2>/dev/null |
    grep -E '_median' | sed "s/^/$where: /"
}
for ((r = 1; r <= rounds; r++)); do
  where="same host " run AMBIDEX_BENCH_ROUND="$r"
  where="cross host" run AMBIDEX_BENCH_ECHO_NETNS="ambidex-$id-b"
done
