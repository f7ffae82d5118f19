#!/usr/bin/env bash
# Runs one SIL session -- the fsw and sim processes -- inside a private network namespace, so
# that LCM traffic cannot leave the machine (loopback only, multicast routed to lo, TTL 0).
#
#   tests/sil/sil_run.sh --bin BUILD/bin --out DIR [--scenario FILE] [--can lcm|IFACE]
#                        [--kill-fsw-after SECONDS] [--fsw-arg ARG]... [--quiet] -- [sim args...]
#
# Writes DIR/{fsw.log,sim.log,summary.json,timing.json,sil.lcmlog}. Exit status: sim's status
# (0 ok, 4 fsw lost, ...); 77 if a network namespace cannot be created here (needs root and
# iproute2). The namespace is uniquely named and always deleted.
set -uo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin="" out="" scenario="$root/sim/scenarios/cho2013_sil.toml" can="lcm" kill_after="" quiet=0
fsw_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --can) can="$2"; shift 2 ;;
    --kill-fsw-after) kill_after="$2"; shift 2 ;;
    --fsw-arg) fsw_args+=("$2"); shift 2 ;;
    --quiet) quiet=1; shift ;;
    --) shift; break ;;
    *) echo "sil_run: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -n "$bin" ] && [ -n "$out" ] || { echo "usage: $0 --bin DIR --out DIR [...] -- [sim args]" >&2; exit 2; }
[ -x "$bin/fsw" ] && [ -x "$bin/sim" ] || { echo "sil_run: $bin/fsw or $bin/sim missing (build them)" >&2; exit 2; }
mkdir -p "$out"

in_ns=()
ns=""
if [ "${FSW_IN_VM:-0}" = 1 ]; then
  # The qemu guest has no network device at all: its loopback is already private.
  ip link set lo up; ip link set lo multicast on
  ip route replace 224.0.0.0/4 dev lo 2>/dev/null
else
  [ "$(id -u)" = 0 ] || { echo "sil_run: SKIP: needs root to create a network namespace" >&2; exit 77; }
  command -v ip >/dev/null || { echo "sil_run: SKIP: iproute2 (ip) not installed" >&2; exit 77; }
  ns="fsw-sil-$$-$RANDOM"
  ip netns add "$ns" 2>"$out/netns.err" || { echo "sil_run: SKIP: cannot create a network namespace: $(cat "$out/netns.err")" >&2; exit 77; }
  trap 'ip netns del "$ns" 2>/dev/null' EXIT
  ip netns exec "$ns" ip link set lo up
  ip netns exec "$ns" ip link set lo multicast on
  ip netns exec "$ns" ip route add 224.0.0.0/4 dev lo
  in_ns=(ip netns exec "$ns")
  if [ "$can" != lcm ]; then
    # A SocketCAN bus of the namespace's own (the kernel must have vcan).
    ip netns exec "$ns" ip link add dev "$can" type vcan 2>"$out/vcan.err" &&
      ip netns exec "$ns" ip link set "$can" up ||
      { echo "sil_run: cannot create $can (kernel without vcan?): $(cat "$out/vcan.err")" >&2; exit 3; }
  fi
fi

"${in_ns[@]}" "$bin/fsw" -c "$scenario" --can "$can" "${fsw_args[@]}" > "$out/fsw.log" 2>&1 &
fsw_pid=$!
# Record the fsw's thread names once it is up (the control thread must be called "gnc").
# Polled for as long as the fsw lives.
( while kill -0 "$fsw_pid" 2>/dev/null; do
    names=$(cat /proc/"$fsw_pid"/task/*/comm 2>/dev/null | sort | tr '\n' ' ')
    case " $names " in *" gnc "*) echo "$names" > "$out/fsw.threads"; break ;; esac
    sleep 0.02
  done ) &
killer=""
if [ -n "$kill_after" ]; then
  ( sleep "$kill_after"; kill -KILL "$fsw_pid" 2>/dev/null ) &
  killer=$!
fi
sim_cmd=("${in_ns[@]}" "$bin/sim" -s "$scenario" --can "$can" --log "$out/sil.lcmlog"
         --summary "$out/summary.json" --timing "$out/timing.json" "$@")
if [ "$quiet" = 1 ]; then
  "${sim_cmd[@]}" > "$out/sim.log" 2>&1
  sim_rc=$?
else
  "${sim_cmd[@]}" 2>&1 | tee "$out/sim.log" >&2
  sim_rc=${PIPESTATUS[0]}
fi
# The fsw ends by itself on the plant's last-tick flag; give it a moment, then stop it.
for _ in $(seq 50); do kill -0 "$fsw_pid" 2>/dev/null || break; sleep 0.1; done
kill -TERM "$fsw_pid" 2>/dev/null
wait "$fsw_pid" 2>/dev/null
fsw_rc=$?
[ -n "$killer" ] && { kill "$killer" 2>/dev/null; wait "$killer" 2>/dev/null; }
echo "$fsw_rc" > "$out/fsw.rc"
exit "$sim_rc"
