#!/usr/bin/env bash
# Runs a command inside a fresh, uniquely named network namespace that has only the loopback
# interface (so DDS traffic cannot leave the machine), multicast enabled on it for discovery, with CYCLONEDDS_URI pointing at the
# project's loopback-only Cyclone DDS configuration. The namespace is deleted on exit.
# usage: run_in_netns.sh <cyclonedds.xml> <command> [args...]
# Exit status 77 (ctest SKIP_RETURN_CODE) when namespaces cannot be created here.
set -u
cfg=$1
shift
ns="fswground-$$-${RANDOM}"
if ! command -v ip >/dev/null 2>&1; then
  echo "SKIP: iproute2 (ip) not installed"
  exit 77
fi
if ! ip netns add "$ns" 2>/dev/null; then
  echo "SKIP: cannot create a network namespace (needs root / CAP_SYS_ADMIN)"
  exit 77
fi
trap 'ip netns delete "$ns" 2>/dev/null' EXIT
if ! ip netns exec "$ns" ip link set lo up; then
  echo "SKIP: cannot bring up lo in the namespace"
  exit 77
fi
# DDS discovery is multicast on lo (TTL 0), as in the SIL's namespaces (cyclonedds-loopback.xml).
ip netns exec "$ns" ip link set lo multicast on
ip netns exec "$ns" ip route add 224.0.0.0/4 dev lo
CYCLONEDDS_URI="file://${cfg}" ip netns exec "$ns" "$@"
rc=$?
exit $rc
