#!/usr/bin/env bash
# SIGTERM and SIGINT end the fsw cleanly: exit status 0 within a bounded time, with its final
# "fsw: done" line. The fsw runs on the in-process LCM (memq) with the CAN frames over LCM, so
# no network, plant or namespace is needed; it idles in STANDBY waiting for packets.
# Usage: fsw_signal_exit.sh <dir of the fsw binary>
set -u
bin="$1/fsw"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
# TERM and INT to the process, then TERM aimed at the gnc thread itself (tgkill).
send() {  # send <sig> <pid> <how>
  if [ "$3" = gnc ]; then
    python3 - "$1" "$2" <<'PY'
import ctypes, os, signal, sys
sig, pid = getattr(signal, "SIG" + sys.argv[1]), int(sys.argv[2])
tids = [t for t in os.listdir(f"/proc/{pid}/task") if open(f"/proc/{pid}/task/{t}/comm").read().strip() == "gnc"]
if not tids:
    sys.exit("no gnc thread")
libc = ctypes.CDLL(None, use_errno=True)
SYS_tgkill = 234  # x86_64
sys.exit(0 if libc.syscall(SYS_tgkill, pid, int(tids[0]), sig) == 0 else 1)
PY
  else
    kill -"$1" "$2"
  fi
}
for case in TERM:process INT:process TERM:gnc; do
  sig=${case%%:*}
  how=${case##*:}
  "$bin" --lcm-url memq:// --lcm-url-out memq:// --can lcm --mode standby 2>"$tmp/err.$sig.$how" &
  pid=$!
  sleep 1
  if ! kill -0 "$pid" 2>/dev/null; then
    echo "FAIL SIG$sig: fsw ended before the signal"; cat "$tmp/err.$sig.$how"; fail=1; continue
  fi
  send "$sig" "$pid" "$how" || { echo "FAIL SIG$sig ($how): cannot send"; kill -KILL "$pid"; wait "$pid"; fail=1; continue; }
  for _ in $(seq 1 50); do  # at most 5 s
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  if kill -0 "$pid" 2>/dev/null; then
    echo "FAIL SIG$sig: fsw still running 5 s after the signal"; kill -KILL "$pid"; wait "$pid"; fail=1; continue
  fi
  wait "$pid"
  rc=$?
  last=$(tail -n 1 "$tmp/err.$sig.$how")
  if [ "$rc" -ne 0 ]; then
    echo "FAIL SIG$sig: exit status $rc"; cat "$tmp/err.$sig.$how"; fail=1; continue
  fi
  case "$last" in
    "fsw: done:"*) echo "ok SIG$sig ($how): $last" ;;
    *) echo "FAIL SIG$sig: last line '$last'"; fail=1 ;;
  esac
done
exit $fail
