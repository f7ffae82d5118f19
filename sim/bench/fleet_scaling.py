#!/usr/bin/env python3
"""Fleet scaling benchmark (a program, not a timed test).

In one invocation, in one private network namespace (root), runs:
  * the floor: lcm-round-trip, one sensor-sized message out and one status-sized message back
    between two processes over the SIL's LCM URLs; and the same with the two answers a step
    sends back (a CAN burst, then the status), for comparison;
  * the lockstep SIL (tests/sil/sil_run.sh) with N = 1, 2, 4, 8, 16 followers, each for the same
    number of steps (same simulated time), noise off, LCM loopback CAN.
and prints a Markdown table: step time p50/p99 (first sensor packet published -> every live
follower's command set and status received, plant side), real-time factor, N=1 step time over
the round trip, and step time over N x the N=1 step time.

usage: sim/bench/fleet_scaling.py --bin build/release/bin [--steps 3000] [--followers 1,2,4,8,16] [--repeat R]

With --repeat R the whole round (floor, then every N) runs R times and the table gives the
median of the rounds with its range: on a shared 2-core virtual machine a single round's floor
varies by 4x with the load of the moment.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def netns():
    name = f"fsw-bench-{os.getpid()}"
    if subprocess.call(["ip", "netns", "add", name]) != 0:
        print("SKIP: cannot create a network namespace (root and iproute2 needed)")
        sys.exit(77)
    for c in (["ip", "link", "set", "lo", "up"], ["ip", "link", "set", "lo", "multicast", "on"],
              ["ip", "route", "add", "224.0.0.0/4", "dev", "lo"]):
        subprocess.check_call(["ip", "netns", "exec", name] + c)
    return name


def round_trip(ns, bin_dir, count, replies=1):
    rt = os.path.join(bin_dir, "lcm-round-trip")
    echo = subprocess.Popen(["ip", "netns", "exec", ns, rt, "--role", "echo", "--idle-exit", "5", "--replies",
                             str(replies)])
    try:
        out = subprocess.check_output(["ip", "netns", "exec", ns, rt, "--role", "ping", "--count", str(count),
                                       "--replies", str(replies)], text=True)
    finally:
        echo.wait(timeout=30)
    return json.loads(out)


def sil(bin_dir, n, steps, out):
    rc = subprocess.call([os.path.join(ROOT, "tests", "sil", "sil_run.sh"), "--bin", bin_dir, "--out", out, "--quiet",
                          "--followers", str(n), "--", "--noise", "0", "--max-steps", str(steps),
                          "--step-timeout-ms", "20000"])
    if rc != 0:
        raise SystemExit(f"SIL run with {n} followers failed ({rc}); see {out}/sim.log")
    timing = json.load(open(os.path.join(out, "timing.json")))
    step = timing["fleet"]["step_us"]
    return {"n": n, "p50": step["p50"], "p99": step["p99"], "rtf": timing["real_time_factor"],
            "wall": timing["wall_time_s"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--followers", default="1,2,4,8,16")
    ap.add_argument("--round-trips", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=1, help="rounds (floor, then every N); >1 prints their median")
    a = ap.parse_args()
    if os.geteuid() != 0:
        print("SKIP: needs root (network namespaces)")
        return 77
    rounds = [one_round(a) for _ in range(a.repeat)]
    if a.repeat == 1:
        print_round(a, *rounds[0])
        return 0
    # Several rounds, each floor then fleets in turn (so that a change in the machine's load hits
    # both): per-round lines, then the median of the rounds with its range.
    for i, (rt, rt2, rows) in enumerate(rounds):
        print(f"round {i + 1}: floor p50 {rt['p50_us']:.1f} us, two answers {rt2['p50_us']:.1f} us, step p50 " +
              ", ".join(f"N={r['n']} {r['p50']:.0f} us ({r['rtf']:.0f}x)" for r in rows))
    med = statistics.median
    floor = [r[0]["p50_us"] for r in rounds]
    two = [r[1]["p50_us"] for r in rounds]
    print(f"\nmedian of {a.repeat} rounds: LCM round trip (floor) p50 {med(floor):.1f} us ({min(floor):.1f}-"
          f"{max(floor):.1f}), with a step's two answers p50 {med(two):.1f} us ({min(two):.1f}-{max(two):.1f})")
    print(f"{a.steps} lockstep steps of 0.1 s per run ({a.steps / 10:.0f} s simulated)\n")
    print("| followers N | step p50 (us) | step p99 (us) | real-time factor | N=1 step / round trip (p50) | "
          "step / (N x N=1 step) (p50) |")
    print("|---|---|---|---|---|---|")
    for j, n in enumerate(r["n"] for r in rounds[0][2]):
        col = lambda key: [rd[2][j][key] for rd in rounds]
        rng = lambda v, f: f"{f % med(v)} ({f % min(v)}-{f % max(v)})"
        lin = [rd[2][j]["p50"] / (n * next(r for r in rd[2] if r["n"] == 1)["p50"]) for rd in rounds]
        ratio = [next(r for r in rd[2] if r["n"] == 1)["p50"] / rd[0]["p50_us"] for rd in rounds]
        print(f"| {n} | {rng(col('p50'), '%.0f')} | {med(col('p99')):.0f} | {rng(col('rtf'), '%.0fx')} | "
              f"{rng(ratio, '%.2f') if n == 1 else '-'} | {med(lin):.2f} |")
    return 0


def one_round(a):
    ns = netns()
    try:
        rt = round_trip(ns, a.bin, a.round_trips)
        rt2 = round_trip(ns, a.bin, a.round_trips, replies=2)
    finally:
        subprocess.call(["ip", "netns", "del", ns])
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in [int(x) for x in a.followers.split(",")]:
            rows.append(sil(a.bin, n, a.steps, os.path.join(tmp, f"n{n}")))
    return rt, rt2, rows


def print_round(a, rt, rt2, rows):
    one = next(r for r in rows if r["n"] == 1)
    print(f"LCM round trip (floor), {rt['round_trips']} round trips: p50 {rt['p50_us']:.1f} us, "
          f"p99 {rt['p99_us']:.1f} us, mean {rt['mean_us']:.1f} us")
    print(f"LCM round trip with a step's two answers (CAN burst, status): p50 {rt2['p50_us']:.1f} us, "
          f"p99 {rt2['p99_us']:.1f} us, mean {rt2['mean_us']:.1f} us")
    print(f"{a.steps} lockstep steps of 0.1 s per run ({a.steps / 10:.0f} s simulated)\n")
    print("| followers N | step p50 (us) | step p99 (us) | real-time factor | N=1 step / round trip (p50) | "
          "step / (N x N=1 step) (p50) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        ratio_rt = one["p50"] / rt["p50_us"] if r["n"] == 1 else None
        print(f"| {r['n']} | {r['p50']:.0f} | {r['p99']:.0f} | {r['rtf']:.0f}x | "
              f"{'%.2f' % ratio_rt if ratio_rt else '-'} | {r['p50'] / (r['n'] * one['p50']):.2f} |")

if __name__ == "__main__":
    sys.exit(main())
