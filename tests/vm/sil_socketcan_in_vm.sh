#!/usr/bin/env bash
# Inside the qemu guest (tests/vm/run_in_vm.sh): the lockstep SIL with the thruster commands on
# SocketCAN, each follower's bus recorded by candump and checked against the DBC with cantools.
#   sil_socketcan_in_vm.sh BIN_DIR OUT_DIR PYTHON STEPS [FOLLOWERS]
# Follower 1 flies on vcan0, follower K on vcanK (as tests/sil/sil_run.sh names them); each bus
# must carry only its own follower's frames, in complete command sets.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
bin=$1 out=$2 python=$3 steps=$4 followers=${5:-1}
[ "${FSW_IN_VM:-0}" = 1 ] || { echo "sil_socketcan_in_vm: run me through tests/vm/run_in_vm.sh" >&2; exit 2; }
command -v candump >/dev/null || { echo "sil_socketcan_in_vm: SKIP: candump not installed (can-utils)"; exit 77; }
mkdir -p "$out"
buses=(vcan0)
for k in $(seq 2 "$followers"); do
  buses+=("vcan$k")
  ip link add dev "vcan$k" type vcan && ip link set "vcan$k" up || { echo "cannot create vcan$k"; exit 1; }
done
# candump writes to the guest's tmpfs (a 9p write per frame could fall behind and make the
# socket drop frames) with a large receive buffer; the logs are copied out at the end.
cd_pids=()
for b in "${buses[@]}"; do
  candump -r 4194304 -L "$b" > "/dev/shm/candump-$b.log" &
  cd_pids+=($!)
done
sleep 0.2
fleet=(); [ "$followers" = 1 ] || fleet=(--followers "$followers")
"$root/tests/sil/sil_run.sh" --bin "$bin" --out "$out" --can vcan0 "${fleet[@]}" --quiet -- \
  --max-steps "$steps" --noise 0 --step-timeout-ms 30000 --wait-fsw 60
rc=$?
sleep 0.2
kill "${cd_pids[@]}"; wait "${cd_pids[@]}" 2>/dev/null
for b in "${buses[@]}"; do cp "/dev/shm/candump-$b.log" "$out/candump-$b.log"; done
[ "$followers" = 1 ] && cp "$out/candump-vcan0.log" "$out/candump.log"
tail -3 "$out/sim.log"
[ "$rc" = 0 ] || { echo "sil_socketcan_in_vm: sim exit $rc"; cat "$out"/fsw*.log; exit 1; }
grep -q '"transport": "socketcan:vcan0"' "$out/summary.json" || { echo "not on SocketCAN"; exit 1; }
"$python" - "$out/summary.json" "$followers" <<'PY' || { cat "$out/summary.json"; exit 1; }
import json, sys
s, n = json.load(open(sys.argv[1])), int(sys.argv[2])
blocks = s["followers"]
assert len(blocks) == n, f"{len(blocks)} follower blocks, expected {n}"
missed = [b.get("missed_steps") for b in blocks]
assert all(m == 0 for m in missed), f"missed steps per follower: {missed}"
rejected = [b.get("can_frames_rejected") for b in blocks]
assert all(r == 0 for r in rejected), f"CAN frames rejected per follower: {rejected}"
assert s["fleet"]["lost"] == [], f"lost followers: {s['fleet']['lost']}"
print(f"summary: {n} follower(s), no missed step, none lost")
PY
for b in "${buses[@]}"; do
  echo "bus $b:"
  "$python" "$here/check_candump.py" "$root/fsw/interfaces/can/formation.dbc" "$out/candump-$b.log" "$steps" || exit 1
done
