#!/usr/bin/env bash
# A forger on the SIL's LCM bus (sil-status-forger) publishes, during steps FIRST .. FIRST+COUNT-1
# of a lockstep run, fsw statuses for the step being waited for with a field broken (NaN, Inf,
# out of range), statuses far ahead of and far behind the lockstep, a flood of more of those, and
# a copy with forged figures of each of the fsw's own statuses (a duplicate of an answered step).
# The plant must refuse every one of them, counted by reason (exactly the forger's counts), and
# the run must be the run without the forger: the same summary (but for the refusal counts) and
# the same LCM log byte for byte, one fsw cycle time per step in the timing report.
# Run in a private network namespace (ctest: tests/ground/run_in_netns.sh). usage: forged_status.sh BIN_DIR SCENARIO_DIR OUT_DIR
set -u
bin=$1 scenarios=$2 out=$3
mkdir -p "$out"
fail() { echo "FAIL: $*"; for f in ref/fsw.log ref/sim.log run/fsw.log run/sim.log forger.log; do echo "--- $f"; tail -5 "$out/$f"; done; exit 1; }
sensor_url="udpm://239.255.76.67:7667?ttl=0" fsw_url="udpm://239.255.76.68:7668?ttl=0"
steps=600 first=50 count=400 flood=20
sim_args=(-s "$scenarios/cho2013_sil.toml" --can lcm --noise 1 --max-steps $steps --step-timeout-ms 5000)

# One session: the fsw, optionally the forger, then the plant; in DIR: logs, summary, timing, LCM log.
session() {
  local dir=$1 forge=$2
  mkdir -p "$dir"
  timeout 60 "$bin/fsw" -c "$scenarios/cho2013_sil.toml" --can lcm > "$dir/fsw.log" 2>&1 &
  local fsw=$! forger=""
  if [ "$forge" = 1 ]; then
    timeout 60 "$bin/sil-status-forger" "$sensor_url" "$fsw_url" SIL_SENSOR FSW_STATUS $first $count $flood 50 \
      > "$out/forger.log" 2>&1 &
    forger=$!
    sleep 0.3  # the forger's subscriptions are up before the plant's first packet
  fi
  timeout 50 "$bin/sim" "${sim_args[@]}" --summary "$dir/summary.json" --timing "$dir/timing.json" \
    --log "$dir/sil.lcmlog" > "$dir/sim.log" 2>&1
  echo $? > "$dir/sim.rc"
  if [ -n "$forger" ]; then wait "$forger"; echo $? > "$out/forger.rc"; fi
  wait "$fsw"; echo $? > "$dir/fsw.rc"
}
session "$out/ref" 0
session "$out/run" 1
[ "$(cat "$out/ref/sim.rc")" = 0 ] || fail "reference sim exit $(cat "$out/ref/sim.rc")"
[ "$(cat "$out/run/sim.rc")" = 0 ] || fail "sim exit $(cat "$out/run/sim.rc") with the forger"
[ "$(cat "$out/forger.rc")" = 0 ] || fail "forger exit $(cat "$out/forger.rc") (it never saw the end of its window)"
[ "$(cat "$out/run/fsw.rc")" = 0 ] || fail "fsw exit $(cat "$out/run/fsw.rc")"
cat "$out/forger.log"
cmp -s "$out/ref/sil.lcmlog" "$out/run/sil.lcmlog" || fail "the LCM log differs from the run without the forger"
grep -q "fsw statuses refused" "$out/run/sim.log" || fail "no refusal line in sim.log"
grep "fsw statuses refused" "$out/run/sim.log"
python3 - "$out" "$steps" <<'PY' || fail "summary"
import json, re, sys
out, steps = sys.argv[1], int(sys.argv[2])
ref = json.load(open(f"{out}/ref/summary.json")); run = json.load(open(f"{out}/run/summary.json"))
timing = json.load(open(f"{out}/run/timing.json"))
forged = {k: int(v) for k, v in re.findall(r"(\w+)=(-?\d+)", open(f"{out}/forger.log").read())}
refused = run["fsw_status_refused"]
print("refused:", json.dumps(refused))
assert ref["fsw_status_refused"]["total"] == 0, ref["fsw_status_refused"]
# Every kind was sent (how many depends on how many steps a loaded host let the forger keep up
# with: 806-3574 measured); the counts below must match the forger's exactly whatever that is.
assert min(forged[k] for k in ("invalid", "ahead", "behind", "duplicate")) > 0, forged
assert refused["total"] == forged["forged"], (refused, forged)
assert refused["invalid"] == forged["invalid"], (refused, forged)
assert refused["ahead"] == forged["ahead"], (refused, forged)
# A copy of an answered step is a duplicate while its step is open, stale once it is written.
assert refused["stale"] + refused["duplicate"] == forged["behind"] + forged["duplicate"], (refused, forged)
assert refused["no_command_set"] == refused["lost"] == refused["malformed"] == refused["overflow"] == 0, refused
assert run["followers"][0]["fsw_status_refused"] == refused
# The run is the run without the forger: every figure the same (the fsw's last status, its
# counters and mode, the errors, the thrust, steps done and missed), but the refusal counts.
for s in (ref, run):
    s.pop("fsw_status_refused"); s["followers"][0].pop("fsw_status_refused")
assert run == ref, [k for k in run if run.get(k) != ref.get(k)]
assert run["steps_done"] == steps and run["missed_steps"] == 0 and run["fsw_status_missing"] == 0, run
assert run["fsw_status_accepted"] == steps + 1, run["fsw_status_accepted"]
assert run["fsw_last_status"]["mode"] == 2, run["fsw_last_status"]  # KEEP throughout
# One fsw cycle time per step (packets 0..steps), none of them the forged 3000 s.
cyc = timing["fsw_cycle_us"]
assert cyc["samples"] == steps + 1 and cyc["max"] < 1e9, cyc
PY
echo "PASS: $(sed -n 's/^forged=\([0-9]*\).*/\1/p' "$out/forger.log") forged statuses refused by reason; run, summary and log as without the forger"
