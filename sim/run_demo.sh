#!/usr/bin/env bash
# The SIL demo: builds the tree (Release preset), then runs the formation-keeping scenario of
# Cho & Udwadia 2013 (sim/scenarios/cho2013_sil.toml, 2 P_L at 10 Hz) end to end -- the fsw and
# sim processes in lockstep inside a private network namespace, thruster commands as CAN
# frames -- with the ground console attached over DDS and a summary.
#
#   sim/run_demo.sh [--insecure] [sim options...]      e.g.  sim/run_demo.sh --noise 1
#   sim/run_demo.sh --followers 3         a formation: three followers on the PCO at 120 deg,
#                                         one fsw process each (or a scenario with [fleet])
#
# The ground link is secure: DDS Security and signed telecommands with the credentials in
# $SIL_DEMO_CREDENTIALS (default ~/.local/state/formation-flying/credentials, outside the
# repository), made fresh by ground/security/make-credentials on the first run. --insecure
# runs without (loudly reported by the fsw; for debugging only).
#
# On a terminal the console's dashboard takes the screen (type telecommands at its prompt, e.g.
# "rho0 1500"; "quit" leaves the dashboard, the run goes on to its end); without one it records
# headless. Either way the recording becomes an HTML report with plots.
# The CAN bus is SocketCAN vcan0 when the kernel supports vcan, otherwise the loopback transport
# (the same frames carried over LCM). Needs root for the network namespace. Results:
# build/release/sil-demo/{summary.json,timing.json,sil.lcmlog,fsw.log,sim.log,
# ground.csv,ground.html,console.json}.
set -euo pipefail
cd "$(dirname "$0")/.."

# SIL_DEMO_BUILD_DIR=<dir> skips the build and uses <dir>/bin (development shortcut).
build_dir="${SIL_DEMO_BUILD_DIR:-}"
if [ -z "$build_dir" ]; then
  cmake/install-deps.sh
  echo "== build (cmake --preset release && cmake --build --preset release)"
  cmake --preset release
  cmake --build --preset release
  build_dir=build/release
fi

can=lcm
if [ "$(id -u)" = 0 ] && modprobe -q vcan 2>/dev/null; then
  can=vcan0
fi
out="$build_dir/sil-demo"
# A run's results are its own: nothing of an earlier demo is shown as this one's.
rm -f "$out"/{summary.json,timing.json,ground.csv,ground.html,console.json,console.log,track.csv}
# --followers N goes to the session runner (one fsw per follower; it passes N on to the plant);
# --insecure drops the ground link's security (for debugging only); the rest goes to the plant.
fleet=() sim_args=() insecure=0
while [ $# -gt 0 ]; do
  case "$1" in
    --followers) fleet=(--followers "$2"); shift 2 ;;
    --insecure) insecure=1; shift ;;
    *) sim_args+=("$1"); shift ;;
  esac
done
rm -f "$out/track.csv"
security=()
if [ "$insecure" = 1 ]; then
  security=(--insecure)
  echo "== WARNING: --insecure: ground link without DDS Security, telecommands not authenticated"
else
  creds="${SIL_DEMO_CREDENTIALS:-${XDG_STATE_HOME:-$HOME/.local/state}/formation-flying/credentials}"
  # Made on the first run; a set of an older format or with a certificate about to end is kept
  # aside and made again, a CRL about to end renewed (ground/security/keep-credentials).
  ground/security/keep-credentials "$creds"
  security=(--credentials "$creds")
fi
echo "== SIL: fsw + sim in a private network namespace, CAN transport: $can"
set +e
console=(--console-arg --record --console-arg "$out/ground.csv"
         --console-arg --limits --console-arg ground/config/limits.toml
         --console-arg --summary --console-arg "$out/console.json")
if [ -t 0 ] && [ -t 1 ] && [ "${SIL_DEMO_HEADLESS:-0}" != 1 ]; then
  echo "== ground console on this terminal (type quit to leave it; the run continues to its end)"
  sleep 2
  console+=(--console-fg)
else
  echo "== no terminal: ground console records headless ($out/console.log)"
  console+=(--console)
fi
tests/sil/sil_run.sh --bin "$build_dir/bin" --out "$out" --can "$can" "${fleet[@]}" "${console[@]}" "${security[@]}" -- \
  --track "$out/track.csv" "${sim_args[@]}"
rc=$?
set -e
if [ "$rc" = 77 ]; then
  echo "run_demo: needs root (network namespace); run as root or with sudo" >&2
  exit 1
fi
if [ -s "$out/ground.csv" ]; then
  "$build_dir/bin/ground-report" "$out/ground.csv" -o "$out/ground.html" --track "$out/track.csv" \
    --title "SIL demo: Cho & Udwadia 2013 formation keeping" ||
    echo "run_demo: the report could not be built" >&2
fi
if [ "$rc" != 0 ] && [ ! -s "$out/summary.json" ]; then
  echo "run_demo: the run failed (exit $rc) before the plant wrote a summary; see the messages above and $out/" >&2
  exit "$rc"
fi
echo "== summary ($out/summary.json, $out/timing.json)"
python3 - "$out" <<'PY'
import json, sys
d = sys.argv[1]
s = json.load(open(f"{d}/summary.json"))
t = json.load(open(f"{d}/timing.json"))
e = s["errors"]
print(f"  steps            {s['steps_done']} / {s['steps_planned']} at {s['rate_hz']} Hz, {s['sim_time_s']:.1f} s simulated ({s['sim_time_s']/s['period_s']:.2f} P_L)")
print(f"  transport        {s['transport']}, {s['mode']}, noise {'on' if s['noise'] else 'off'}, disturbance {'on' if s['disturbance'] else 'off'}")
for k, unit in (("e1_m", "m"), ("e2_m", "m"), ("e3_deg", "deg"), ("e4", "")):
    print(f"  {k:<7}          final {e[k]['final']:+.3e} {unit:<3}  max |.| over last 5 % {e[k]['max_abs_last_5pct']:.3e}")
print(f"  thrust use       delta-v {s['thrust']['delta_v_m_s']:.4f} m/s, energy {s['thrust']['energy_m2_s3']:.3e} m^2/s^3, impulse {s['thrust']['impulse_N_s']:.3f} N s")
print(f"  missed steps     {s['missed_steps']}   fsw lost: {s['fsw_lost']}")
fl = s.get("fleet", {})
if fl.get("followers", 1) > 1:
    for f in s["followers"]:
        fe = f["errors"]
        print(f"  follower {f['id']:<2}      last 5 %: |e1| {fe['e1_m']['max_abs_last_5pct']:.3e} m, |e2| {fe['e2_m']['max_abs_last_5pct']:.3e} m, "
              f"e3 {fe['e3_deg']['max_abs_last_5pct']:.3e} deg, missed {f['missed_steps']}{', LOST' if f['lost'] else ''}")
    print(f"  fleet            {fl['live_at_end']} of {fl['followers']} live, min inter-follower distance {fl['min_distance_m']:.3f} m "
          f"(pair {fl['min_distance_pair']}), {fl['keep_out_event_count']} keep-out events")
lat = t["cycle_latency_us"]
print(f"  wall time        {t['wall_time_s']:.1f} s, real-time factor {t['real_time_factor']:.0f}x")
print(f"  cycle latency    p50 {lat['p50']:.1f} us, p99 {lat['p99']:.1f} us, max {lat['max']:.1f} us ({lat['what']})")
fc = t.get("fsw_cycle_us")
if fc:
    print(f"  fsw cycle time   p50 {fc['p50']:.1f} us, p99 {fc['p99']:.1f} us, max {fc['max']:.1f} us (ground link on)")
import os
cj = f"{d}/console.json"
if os.path.exists(cj):
    c = json.load(open(cj))
    lat = c["latency_us"]
    cf = c.get("fleet", {})
    if cf.get("followers", 1) > 1:  # the fleet's totals, then each follower's counts
        print(f"  ground console   {cf['samples']} samples of {cf['followers']} followers, {cf['lost_samples']} lost, "
              f"{c['event_count']} events, latency flight->console p50 {lat['p50']:.0f} us, p99 {lat['p99']:.0f} us")
        for f in c["followers"]:
            print(f"  console, sc {f['id']:<2}  {f['samples']} samples, {f['lost_samples']} lost, last mode {f['last_mode']}")
    else:
        print(f"  ground console   {c['telemetry_count']} samples, {c['telemetry_gaps']} lost, {c['event_count']} events, "
              f"latency flight->console p50 {lat['p50']:.0f} us, p99 {lat['p99']:.0f} us")
if os.path.exists(f"{d}/ground.html"):
    print(f"  report           {d}/ground.html (recording {d}/ground.csv)")
PY
exit "$rc"
