#!/usr/bin/env bash
# Two hosts on one machine, for tests and measurements: network namespaces ambidex-ID-a and
# ambidex-ID-b joined by a veth pair, 10.231.0.1/24 (host a) and 10.231.0.2/24 (host b), each
# with its loopback up. tests/dds/two_hosts.xml is the Cyclone configuration for both hosts.
# Needs root (CAP_NET_ADMIN).
#   two_hosts.sh up ID        create both hosts and the link
#   two_hosts.sh link ID up|down   bring host a's end of the link up or down (a cut)
#   two_hosts.sh down ID      remove both (also what a failed `up` leaves behind)
set -euo pipefail
cmd=${1:?usage: two_hosts.sh up|link|down ID [up|down]}
id=${2:?an id, e.g. the test process pid}
a=ambidex-$id-a b=ambidex-$id-b
va=va$id vb=vb$id
case "$cmd" in
  up)
    ip netns add "$a"
    ip netns add "$b"
    ip link add "$va" netns "$a" type veth peer name "$vb" netns "$b"
    ip -n "$a" addr add 10.231.0.1/24 dev "$va"
    ip -n "$b" addr add 10.231.0.2/24 dev "$vb"
    for ns in "$a" "$b"; do ip -n "$ns" link set lo up; done
    ip -n "$a" link set "$va" up
    ip -n "$b" link set "$vb" up
    ;;
  link)
    ip -n "$a" link set "$va" "${3:?up or down}"
    ;;
  down)
    ip netns del "$a" 2>/dev/null || true
    ip netns del "$b" 2>/dev/null || true
    ;;
  *)
    echo "two_hosts.sh: unknown command '$cmd'" >&2
    exit 2
    ;;
esac
