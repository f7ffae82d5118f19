#!/usr/bin/env bash
# Inside the qemu guest (tests/vm/run_in_vm.sh): the lockstep SIL with the thruster commands on
# SocketCAN vcan0, the bus recorded by candump and checked against the DBC with cantools.
#   sil_socketcan_in_vm.sh BIN_DIR OUT_DIR PYTHON STEPS
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=$1 out=$2 python=$3 steps=$4
[ "${FSW_IN_VM:-0}" = 1 ] || { echo "sil_socketcan_in_vm: run me through tests/vm/run_in_vm.sh" >&2; exit 2; }
command -v candump >/dev/null || { echo "sil_socketcan_in_vm: SKIP: candump not installed (can-utils)"; exit 77; }
mkdir -p "$out"
# candump writes to the guest's tmpfs (a 9p write per frame could fall behind and make the
# socket drop frames) with a large receive buffer; the log is copied out at the end.
candump -r 4194304 -L vcan0 > /dev/shm/candump.log &
cd_pid=$!
sleep 0.2
"$root/tests/sil/sil_run.sh" --bin "$bin" --out "$out" --can vcan0 --quiet -- --max-steps "$steps" --noise 0 --step-timeout-ms 30000 --wait-fsw 60
rc=$?
sleep 0.2
kill "$cd_pid"; wait "$cd_pid" 2>/dev/null
cp /dev/shm/candump.log "$out/candump.log"
tail -3 "$out/sim.log"
[ "$rc" = 0 ] || { echo "sil_socketcan_in_vm: sim exit $rc"; cat "$out/fsw.log"; exit 1; }
grep -q '"transport": "socketcan:vcan0"' "$out/summary.json" || { echo "not on SocketCAN"; exit 1; }
grep -q '"missed_steps": 0' "$out/summary.json" || { echo "missed steps"; cat "$out/summary.json"; exit 1; }
"$python" "$here/check_candump.py" "$root/fsw/interfaces/can/formation.dbc" "$out/candump.log" "$steps"
