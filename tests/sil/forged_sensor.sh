#!/usr/bin/env bash
# A forger on the SIL's LCM bus (sil-sensor-forger) injects, right after the plant's step 100, one
# sensor packet inside the step window (step + 20) and a burst of five agreeing packets far ahead
# (step + 1000001..5), each valid but for the step the forger chose. The flight software must
# refuse every one as a jump while the plant is live (counted per reason), keep its window on the
# plant's stream, never go SAFE, and the lockstep run must end complete with no missed step.
# Run in a private network namespace (ctest: tests/ground/run_in_netns.sh). usage: forged_sensor.sh BIN_DIR SCENARIO_DIR OUT_DIR
set -u
bin=$1 scenarios=$2 out=$3
mkdir -p "$out"
fail() { echo "FAIL: $*"; for f in fsw.log sim.log forger.log; do echo "--- $f"; tail -5 "$out/$f"; done; exit 1; }
url="udpm://239.255.76.67:7667?ttl=0"
steps=400
timeout 120 "$bin/fsw" -c "$scenarios/cho2013_sil.toml" --can lcm > "$out/fsw.log" 2>&1 &
fsw=$!
timeout 60 "$bin/sil-sensor-forger" "$url" SIL_SENSOR 100 20 5 50 > "$out/forger.log" 2>&1 &
forger=$!
# The plant starts once the forger's subscription is up (bounded: 10 s).
for _ in $(seq 100); do grep -q '^ready$' "$out/forger.log" && break; sleep 0.1; done
timeout 100 "$bin/sim" -s "$scenarios/cho2013_sil.toml" --can lcm --noise 0 --max-steps $steps \
  --summary "$out/summary.json" > "$out/sim.log" 2>&1
sim_rc=$?
wait $forger; forger_rc=$?
wait $fsw; fsw_rc=$?
[ "$sim_rc" = 0 ] || fail "sim exit $sim_rc"
[ "$forger_rc" = 0 ] || fail "forger exit $forger_rc (it never saw step 100)"
[ "$fsw_rc" = 0 ] || fail "fsw exit $fsw_rc"
forged=$(sed -n 's/^forged=\([0-9]*\) .*$/\1/p' "$out/forger.log")
[ "$forged" = 6 ] || fail "forger published $forged packets, expected 6"
done_line=$(grep '^fsw: done:' "$out/fsw.log") || fail "no final line from the fsw"
echo "$done_line"
python3 - "$out/summary.json" "$steps" <<'PY' || fail "summary"
import json, sys
s = json.load(open(sys.argv[1])); steps = int(sys.argv[2])
assert s["steps_done"] == steps, s["steps_done"]
assert s["missed_steps"] == 0, s["missed_steps"]
assert not s["fsw_lost"]
st = s["fsw_last_status"]
assert st["mode"] == 2, st["mode"]  # KEEP throughout
assert st["sensor_rejected"] == 6, st["sensor_rejected"]
assert st["sensor_accepted"] >= steps - 2, st["sensor_accepted"]
PY
# The five far ahead can only be jumps; the one inside the window is a jump while live, or, if
# a loaded host delivered it after the plant had passed its step, a stale step. Never accepted.
live=$(echo "$done_line" | sed -n 's/.*jump while live:\([0-9]*\).*/\1/p')
stale=$(echo "$done_line" | sed -n 's/.*stale step:\([0-9]*\).*/\1/p')
[ "${live:-0}" -ge 5 ] && [ $(( ${live:-0} + ${stale:-0} )) = 6 ] ||
  fail "the six forged packets are not all refused as jumps while live (or the in-window one as stale)"
case "$done_line" in *" resyncs=0 "*) ;; *) fail "the window was re-synchronised" ;; esac
case "$done_line" in *" mode=KEEP "*) ;; *) fail "the fsw left KEEP" ;; esac
grep -q "SAFE" "$out/fsw.log" && fail "the fsw went SAFE"
echo "PASS: 6 forged packets refused (jump while live: $live, stale: ${stale:-0}); $steps steps, none missed, KEEP throughout"
