#!/usr/bin/env bash
# sil_run.sh (the demo's and the SIL tests' session runner) refuses a fleet size the plant does not
# accept (0, not a number, above the fleet maximum) before any process starts: exit 2 with the
# plant's reason, at once, never a shell error or a hang. usage: bad_followers.sh BIN_DIR OUT_DIR
set -u
bin=$1 out=$2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$out"
# One above the fleet maximum, read from its one definition.
max=$(sed -n 's/.*kMaxFollowers = \([0-9][0-9]*\);.*/\1/p' "$here/../../fsw/interfaces/fleet_size.hpp")
[ -n "$max" ] || { echo "FAIL: no kMaxFollowers in fsw/interfaces/fleet_size.hpp"; exit 1; }
status=0
for n in 0 x -3 $((max + 1)) 1e9; do
  timeout 20 "$here/sil_run.sh" --bin "$bin" --out "$out/n_$n" --can lcm --insecure --followers "$n" -- --max-steps 5 \
    > "$out/n_$n.log" 2>&1
  rc=$?
  if [ "$rc" != 2 ] || ! grep -q "sil_run: refused" "$out/n_$n.log" || grep -q "unbound variable\|Traceback" "$out/n_$n.log" ||
     [ -e "$out/n_$n/fsw.log" ]; then
    echo "FAIL: --followers $n: exit $rc"; cat "$out/n_$n.log"; status=1
  else
    echo "ok: --followers $n refused: $(grep -v '^Run with' "$out/n_$n.log" | head -1)"
  fi
done
exit $status
