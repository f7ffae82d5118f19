#!/usr/bin/env python3
"""Benchmark of the campaign runner (a program that prints its numbers; not a test).

  tests/campaign/bench_campaign.py [--bin build/release/bin] [--runs 16] [--duration 0.05]

Flies the same N runs (sim/campaign/examples/ci_smoke.toml's dispersions, DURATION P_L each) three ways:
  by hand     each run's fsw + sim pair started directly, one after the other, in a network
              namespace of its own (unshare -n, lo up, multicast on lo: what sil_run.sh does)
  1 worker    campaign.py run --workers 1 (LocalCluster start, scenario files, Dask, checkpoint,
              table and report included)
  2 workers   campaign.py run --workers 2
and prints runs per minute for each, and the runner's overhead against by hand: the fixed cost
(a 1-run campaign's wall time - one run by hand) and the cost per further run
((T_1worker(N) - T_1worker(1)) / (N - 1) - the by-hand time per run). Needs root (network
namespaces).
"""
import argparse
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "sim", "campaign"))

import campaign_file  # noqa: E402
import draws  # noqa: E402

SMOKE = os.path.join(ROOT, "sim", "campaign", "examples", "ci_smoke.toml")
BY_HAND = r"""
ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo || exit 3
"$1/fsw" -c "$2/scenario.toml" --can lcm -q > "$2/fsw.log" 2>&1 &
fsw=$!
"$1/sim" -s "$2/scenario.toml" --can lcm -q --summary "$2/summary.json" --timing "$2/timing.json" > "$2/sim.log" 2>&1
rc=$?
wait $fsw
exit $rc
"""


def campaign_file_for(work, runs, duration):
    text = open(SMOKE).read()
    text = text.replace('scenario = "../../scenarios/cho2013_sil.toml"',
                        f'scenario = "{os.path.join(ROOT, "sim", "scenarios", "cho2013_sil.toml")}"')
    text = text.replace("runs = 20", f"runs = {runs}").replace("duration_periods = 0.02",
                                                               f"duration_periods = {duration}")
    path = os.path.join(work, "bench.toml")
    with open(path, "w") as f:
        f.write(text)
    return path


def by_hand(bin_dir, campaign, work):
    c = campaign_file.load(campaign)
    dirs = []
    for i in range(c["runs"]):
        d = os.path.join(work, f"hand{i:03d}")
        os.makedirs(d)
        for name, text in draws.scenario_files(c, draws.draw(c, i)).items():
            with open(os.path.join(d, name), "w") as f:
                f.write(text)
        dirs.append(d)
    t0 = time.monotonic()
    for d in dirs:  # files written beforehand: only the pairs are timed
        r = subprocess.run(["unshare", "-n", "bash", "-c", BY_HAND, "by-hand", bin_dir, d])
        if r.returncode != 0:
            raise SystemExit(f"bench: by-hand run in {d} failed ({r.returncode})")
    return time.monotonic() - t0


def runner(bin_dir, campaign, work, workers, tag=""):
    out = os.path.join(work, f"runner{workers}{tag}")
    t0 = time.monotonic()
    r = subprocess.run([sys.executable, os.path.join(ROOT, "sim", "campaign", "campaign.py"), "run", campaign,
                        "--out", out, "--workers", str(workers), "--bin", bin_dir],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    if r.returncode != 0:
        raise SystemExit(f"bench: campaign with {workers} workers failed ({r.returncode})")
    return wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "release", "bin"))
    ap.add_argument("--runs", type=int, default=16)
    ap.add_argument("--duration", type=float, default=0.05, help="P_L per run")
    a = ap.parse_args()
    if os.geteuid() != 0:
        print("bench: needs root (network namespaces)", file=sys.stderr)
        return 77
    bin_dir = os.path.abspath(a.bin)
    with tempfile.TemporaryDirectory(prefix="bench-campaign-") as work:
        campaign = campaign_file_for(work, a.runs, a.duration)
        hand = by_hand(bin_dir, campaign, work)
        one = runner(bin_dir, campaign, work, 1)
        two = runner(bin_dir, campaign, work, 2)
        single = os.path.join(work, "single")
        os.makedirs(single)
        one_run = runner(bin_dir, campaign_file_for(single, 1, a.duration), single, 1, "single")
    n = a.runs
    steps = round(a.duration * 6052.412664160156 * 10)
    print(f"campaign runner benchmark: {n} runs of {a.duration} P_L ({steps} lockstep steps at 10 Hz) each, "
          f"on {os.cpu_count()} cores")
    print(f"  {'how':<28}{'wall s':>9}{'s/run':>9}{'runs/min':>10}{'vs by hand':>12}")
    for name, wall in (("by hand (sequential)", hand), ("campaign, 1 worker", one), ("campaign, 2 workers", two)):
        print(f"  {name:<28}{wall:9.2f}{wall / n:9.3f}{60 * n / wall:10.1f}{hand / wall:11.2f}x")
    print(f"  runner overhead, fixed (1-run campaign {one_run:.2f} s - 1 run by hand {hand / n:.2f} s): "
          f"{one_run - hand / n:.2f} s (LocalCluster start and stop, table, report)")
    print(f"  runner overhead per further run ((T1({n}) - T1(1)) / {n - 1} - by hand per run): "
          f"{(one - one_run) / (n - 1) - hand / n:.3f} s")
    print(f"  runner overhead per run, all included ((T1 - by hand) / {n}): {(one - hand) / n:.3f} s")
    print(f"  speed-up 2 workers vs 1: {one / two:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
