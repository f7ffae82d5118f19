#!/usr/bin/env bash
# Runs one SIL session -- the fsw and sim processes -- inside a private network namespace, so
# that LCM traffic cannot leave the machine (loopback only, multicast routed to lo, TTL 0).
#
#   tests/sil/sil_run.sh --bin BUILD/bin --out DIR [--scenario FILE] [--can lcm|IFACE]
#                        [--followers N] [--kill-fsw-after SECONDS [--kill-follower K]]
#                        [--fsw-arg ARG]... [--quiet]
#                        [--ground] [--console] [--console-fg] [--console-arg ARG]...
#                        [--credentials DIR | --insecure] -- [sim args...]
#
# --ground runs the fsw with its DDS ground link; --console also starts ground-console in the
# same namespace (headless, log in DIR/console.log; --console-fg: the dashboard on this terminal)
# with --console-arg ARGs and --fleet 1-N (the N followers it starts; a --console-arg --fleet
# replaces it), started before the fsw and stopped a few seconds after the run ends (at once with
# --console-fg when the operator quits). DDS uses $CYCLONEDDS_URI if set, else the
# shipped loopback-only configuration (fsw/interfaces/dds/cyclonedds-loopback.xml).
# The ground link needs --credentials DIR (ground/security/make-credentials: DDS Security as
# fsw1 and operator, telecommands signed, anti-replay state in DIR/fsw1/auth.state) or an
# explicit --insecure (neither DDS Security nor telecommand authentication).
#
# --followers N (or a scenario whose [fleet].followers is N) starts one fsw per follower, each
# with --spacecraft-id K (its own LCM channels and CAN bus), logs DIR/fsw.log (follower 1) and
# DIR/fsw_K.log; --kill-fsw-after kills follower K's fsw (--kill-follower, default 1);
# --kill-fsw-at-pct P kills it once the plant's progress line reaches P % (P a multiple of 5),
# whatever the machine's speed.
# Writes DIR/{fsw.log,sim.log,summary.json,timing.json,sil.lcmlog} and, with --console, DIR/sil_run.log
# (how long the fsws took to match the console, or a warning). Exit status: sim's status
# (0 ok, 4 fsw lost, ...); 77 if a network namespace cannot be created here (needs root and
# iproute2). The namespace is uniquely named and always deleted.
set -uo pipefail

here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin="" out="" scenario="$root/sim/scenarios/cho2013_sil.toml" can="lcm" kill_after="" quiet=0
ground=0 console=0 console_fg=0 followers="" kill_follower=1 kill_pct="" creds="" insecure=0
fsw_args=() console_args=() console_env=()
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --scenario) scenario="$2"; shift 2 ;;
    --can) can="$2"; shift 2 ;;
    --kill-fsw-after) kill_after="$2"; shift 2 ;;
    --followers) followers="$2"; shift 2 ;;
    --kill-follower) kill_follower="$2"; shift 2 ;;
    --kill-fsw-at-pct) kill_pct="$2"; shift 2 ;;
    --fsw-arg) fsw_args+=("$2"); shift 2 ;;
    --quiet) quiet=1; shift ;;
    --ground) ground=1; shift ;;
    --console) ground=1; console=1; shift ;;
    --console-fg) ground=1; console=1; console_fg=1; shift ;;
    --console-arg) console_args+=("$2"); shift 2 ;;
    --credentials) creds="$2"; shift 2 ;;
    --insecure) insecure=1; shift ;;
    --) shift; break ;;
    *) echo "sil_run: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -n "$bin" ] && [ -n "$out" ] || { echo "usage: $0 --bin DIR --out DIR [...] -- [sim args]" >&2; exit 2; }
[ -x "$bin/fsw" ] && [ -x "$bin/sim" ] || { echo "sil_run: $bin/fsw or $bin/sim missing (build them)" >&2; exit 2; }
mkdir -p "$out"
sim_fleet_args=()
[ -z "$followers" ] || sim_fleet_args=(--followers "$followers")
# The plant checks N (the one fleet size limit, fsw/config/fleet_table.hpp) before any process starts.
followers=$("$bin/sim" -s "$scenario" "${sim_fleet_args[@]}" --print-followers) ||
  { echo "sil_run: refused: scenario $scenario ${sim_fleet_args[*]}" >&2; exit 2; }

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
fi
if [ "$can" != lcm ]; then
  # A SocketCAN bus per follower (the kernel must have vcan): $can for follower 1, vcanK for
  # follower K; in the namespace's own set, or in the qemu guest (which brings up vcan0 itself).
  for k in $(seq "$followers"); do
    dev="$can"; [ "$k" = 1 ] || dev="vcan$k"
    "${in_ns[@]}" ip link show dev "$dev" >/dev/null 2>&1 && continue
    "${in_ns[@]}" ip link add dev "$dev" type vcan 2>"$out/vcan.err" &&
      "${in_ns[@]}" ip link set "$dev" up ||
      { echo "sil_run: cannot create $dev (kernel without vcan?): $(cat "$out/vcan.err")" >&2; exit 3; }
  done
fi

if [ "$ground" = 1 ]; then
  export CYCLONEDDS_URI="${CYCLONEDDS_URI:-file://$root/fsw/interfaces/dds/cyclonedds-loopback.xml}"
  fsw_args+=(--ground)
  [ "$console" = 0 ] || [ -x "$bin/ground-console" ] || { echo "sil_run: $bin/ground-console missing" >&2; exit 2; }
  if [ -n "$creds" ]; then
    [ -f "$creds/command_keys" ] || { echo "sil_run: $creds holds no credentials (make-credentials)" >&2; exit 2; }
    # Follower K is participant fsw<K>: its own identity, permissions and anti-replay state. A
    # set made for fewer spacecraft gets the missing ones added (same CAs, same command keys).
    for k in $(seq "$followers"); do
      [ -d "$creds/fsw$k" ] ||
        "$root/ground/security/make-credentials" "$creds" --add "fsw$k" --role fsw --spacecraft "$k" >/dev/null ||
        { echo "sil_run: cannot add fsw$k to $creds" >&2; exit 2; }
    done
    fsw_args+=(--command-keys "$creds/command_keys")
    console_env=(env "CYCLONEDDS_URI=$CYCLONEDDS_URI,file://$creds/operator/cyclonedds.xml")
    console_args+=(--command-key "$creds/operator/command.key")
  elif [ "$insecure" = 1 ]; then
    fsw_args+=(--insecure)
    console_args+=(--insecure)
  else
    echo "sil_run: the ground link needs --credentials DIR or --insecure" >&2; exit 2
  fi
fi
if [ "$console" = 1 ]; then
  # The console expects exactly the followers flown: samples of any other spacecraft id (a
  # forger on the domain) are refused and never take a fleet row (docs/ground.md).
  own_fleet=0
  for a in "${console_args[@]}"; do [ "$a" = --fleet ] && own_fleet=1; done
  [ "$own_fleet" = 1 ] || console_args+=(--fleet "1-$followers")
fi
console_pid=""
console_cmd=("${in_ns[@]}" "${console_env[@]}" "$bin/ground-console" "${console_args[@]}")
if [ "$console" = 1 ] && [ "$console_fg" = 0 ]; then
  "${console_cmd[@]}" --headless > "$out/console.log" 2>&1 &
  console_pid=$!
fi

# Before the plant starts the run, every fsw's telemetry writer must have matched the console's
# reader, so that the console sees the run from its first sample. Under DDS Security that is
# the end of the authentication handshake (~0.5 s on an idle host, longer on a loaded one):
# each fsw prints one line at its writer's first match (fsw/io/dds/match_watch.hpp). Bounded:
# after match_timeout seconds the run goes on with a warning (in DIR/sil_run.log and on stderr).
match_timeout=${FSW_SIL_MATCH_TIMEOUT_S:-15}
wait_for_console_match() {
  local t0=${EPOCHREALTIME/./} k log pid now
  for k in $(seq "$followers"); do
    log="$out/fsw.log"; [ "$k" = 1 ] || log="$out/fsw_$k.log"
    pid=${fsw_pids[$((k - 1))]}
    until grep -q "telemetry writer matched a reader" "$log" 2>/dev/null; do
      if ! kill -0 "$pid" 2>/dev/null; then
        echo "sil_run: fsw $k ended before its telemetry writer matched the console" | tee -a "$out/sil_run.log" >&2
        break
      fi
      now=${EPOCHREALTIME/./}
      if [ $((now - t0)) -ge $((match_timeout * 1000000)) ]; then
        echo "sil_run: WARNING: fsw $k's telemetry writer matched no console reader within ${match_timeout} s;" \
             "starting the run anyway: the console will miss its start" | tee -a "$out/sil_run.log" >&2
        return
      fi
      sleep 0.02
    done
  done
  now=${EPOCHREALTIME/./}
  printf 'sil_run: console matched by %d fsw(s) after %d ms\n' "$followers" $(((now - t0) / 1000)) >> "$out/sil_run.log"
}

# The session: fsw, then the plant (which ends the run). With --console-fg it runs in the
# background while the dashboard has the terminal.
run_session() {
  fsw_pids=()
  for k in $(seq "$followers"); do
    log="$out/fsw.log"; [ "$k" = 1 ] || log="$out/fsw_$k.log"
    fsw_can="$can"; [ "$can" = lcm ] || [ "$k" = 1 ] || fsw_can="vcan$k"
    fsw_env=() fsw_auth=()
    if [ -n "$creds" ] && [ "$ground" = 1 ]; then
      fsw_env=(env "CYCLONEDDS_URI=$CYCLONEDDS_URI,file://$creds/fsw$k/cyclonedds.xml")
      fsw_auth=(--auth-state "$creds/fsw$k/auth.state")
      [ -f "$creds/fsw$k/auth.state" ] || fsw_auth+=(--auth-state-init)
    fi
    "${in_ns[@]}" "${fsw_env[@]}" "$bin/fsw" -c "$scenario" --can "$fsw_can" --spacecraft-id "$k" \
      "${fsw_args[@]}" "${fsw_auth[@]}" > "$log" 2>&1 &
    fsw_pids+=($!)
  done
  fsw_pid=${fsw_pids[0]}
  # (the fsw counts nothing stale before its first sensor packet: waiting here costs nothing)
  if [ "$console" = 1 ]; then wait_for_console_match; fi
  # Record the fsw's thread names once it is up (the control thread must be called "gnc").
  # Polled for as long as the fsw lives.
  ( while kill -0 "$fsw_pid" 2>/dev/null; do
      names=$(cat /proc/"$fsw_pid"/task/*/comm 2>/dev/null | sort | tr '\n' ' ')
      case " $names " in *" gnc "*) echo "$names" > "$out/fsw.threads"; break ;; esac
      sleep 0.02
    done ) &
  killer=""
  victim=${fsw_pids[$((kill_follower - 1))]}
  if [ -n "$kill_after" ]; then
    ( sleep "$kill_after"; kill -KILL "$victim" 2>/dev/null ) &
    killer=$!
  elif [ -n "$kill_pct" ]; then
    ( until grep -q "\[ *$kill_pct%\]" "$out/sim.log" 2>/dev/null; do sleep 0.01; done
      kill -KILL "$victim" 2>/dev/null ) &
    killer=$!
  fi
  sim_cmd=("${in_ns[@]}" "$bin/sim" -s "$scenario" --can "$can" --log "$out/sil.lcmlog"
           --summary "$out/summary.json" --timing "$out/timing.json" "${sim_fleet_args[@]}" "$@")
  if [ "$quiet" = 1 ] || [ "$console_fg" = 1 ]; then
    "${sim_cmd[@]}" > "$out/sim.log" 2>&1
    sim_rc=$?
  else
    "${sim_cmd[@]}" 2>&1 | tee "$out/sim.log" >&2
    sim_rc=${PIPESTATUS[0]}
  fi
  # Each fsw ends by itself on the plant's last-tick flag; give them a moment, then stop them.
  for pid in "${fsw_pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -TERM "$pid" 2>/dev/null
  done
  fsw_rc=0
  for k in "${!fsw_pids[@]}"; do
    wait "${fsw_pids[$k]}" 2>/dev/null
    rc=$?
    [ "$k" = 0 ] && fsw_rc=$rc
    echo "$rc" > "$out/fsw_$((k + 1)).rc"
  done
  [ -n "$killer" ] && { kill "$killer" 2>/dev/null; wait "$killer" 2>/dev/null; }
  echo "$fsw_rc" > "$out/fsw.rc"
  echo "$sim_rc" > "$out/sim.rc"
}

stop_console() {  # let it take the last samples, then SIGINT (it flushes and writes its summary)
  local pid=$1 grace=$2
  for _ in $(seq $((grace * 10))); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -INT "$pid" 2>/dev/null
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
}

rm -f "$out/sim.rc" "$out/sim.log" "$out/sil_run.log"
if [ "$console_fg" = 1 ]; then
  ( run_session "$@" ) &
  session_pid=$!
  # Started in the background to know its pid, its input taken explicitly from the terminal
  # (a background job of a script otherwise reads /dev/null).
  "${console_cmd[@]}" < /dev/tty &
  console_pid=$!
  # Leave the dashboard up for a while after the run ends (the operator may quit earlier).
  ( while kill -0 "$session_pid" 2>/dev/null; do sleep 0.2; done
    stop_console "$console_pid" 15 ) &
  watcher=$!
  wait "$console_pid" 2>/dev/null
  wait "$session_pid" 2>/dev/null
  kill "$watcher" 2>/dev/null; wait "$watcher" 2>/dev/null
else
  run_session "$@"
  if [ -n "$console_pid" ]; then
    stop_console "$console_pid" 3
  fi
fi
sim_rc=$(cat "$out/sim.rc" 2>/dev/null || echo 1)
exit "$sim_rc"
