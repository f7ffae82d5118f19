#!/usr/bin/env python3
"""Fleet scaling benchmark (a program, not a timed test).

In one invocation, in one private network namespace (root), runs:
  * the floor: lcm-round-trip, one sensor-sized message out and one status-sized message back
    between two processes over the SIL's LCM URLs; and the same with the two answers a step
    sends back (a CAN burst, then the status), for comparison;
  * the lockstep SIL (tests/sil/sil_run.sh) with N = 1, 2, 4, 8, 16 followers, each for the same
    number of steps (same simulated time), noise off, LCM loopback CAN.
and prints a Markdown table of the step period -- the whole lockstep loop, first sensor packet
of step k published -> first sensor packet of step k+1 published (timing.json fleet.step_us):
its p50 and p99, and the run's wall time over its steps (the mean period, also given for a sim
whose timing.json predates the period) --, the close time (packet published -> every live
follower's step closed, fleet.close_us; a sub-interval of the period), the real-time factor,
the N=1 period over the round trip, and the period over N x the N=1 period.

usage: sim/bench/fleet_scaling.py --bin build/release/bin [--steps 3000] [--followers 1,2,4,8,16] [--repeat R]
                                  [--sim-arg ARG]...   (e.g. --sim-arg=--status-lag --sim-arg=0)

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


def sil(bin_dir, n, steps, out, sim_args):
    rc = subprocess.call([os.path.join(ROOT, "tests", "sil", "sil_run.sh"), "--bin", bin_dir, "--out", out, "--quiet",
                          "--followers", str(n), "--", "--noise", "0", "--max-steps", str(steps),
                          "--step-timeout-ms", "20000"] + sim_args)
    if rc != 0:
        raise SystemExit(f"SIL run with {n} followers failed ({rc}); see {out}/sim.log")
    timing = json.load(open(os.path.join(out, "timing.json")))
    summary = json.load(open(os.path.join(out, "summary.json")))
    fleet = timing["fleet"]
    # A sim without fleet.close_us reported the close time as fleet.step_us (no period p50).
    period = fleet["step_us"] if "close_us" in fleet else None
    close = fleet["close_us"] if "close_us" in fleet else fleet["step_us"]
    return {"n": n, "p50": period["p50"] if period else None, "p99": period["p99"] if period else None,
            "mean": timing["wall_time_s"] * 1e6 / max(1, summary["steps_done"]), "close": close["p50"],
            "rtf": timing["real_time_factor"], "wall": timing["wall_time_s"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--followers", default="1,2,4,8,16")
    ap.add_argument("--round-trips", type=int, default=20000)
    ap.add_argument("--repeat", type=int, default=1, help="rounds (floor, then every N); >1 prints their median")
    ap.add_argument("--sim-arg", action="append", default=[], help="extra sim argument (repeatable)")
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
        print(f"round {i + 1}: floor p50 {rt['p50_us']:.1f} us, two answers {rt2['p50_us']:.1f} us, step period " +
              ", ".join(f"N={r['n']} p50 {fmt(r['p50'])} / mean {r['mean']:.0f} us ({r['rtf']:.0f}x)" for r in rows))
    med = statistics.median
    floor = [r[0]["p50_us"] for r in rounds]
    two = [r[1]["p50_us"] for r in rounds]
    print(f"\nmedian of {a.repeat} rounds: LCM round trip (floor) p50 {med(floor):.1f} us ({min(floor):.1f}-"
          f"{max(floor):.1f}), with a step's two answers p50 {med(two):.1f} us ({min(two):.1f}-{max(two):.1f})")
    print(f"{a.steps} lockstep steps of 0.1 s per run ({a.steps / 10:.0f} s simulated)\n")
    print_header()
    for j, n in enumerate(r["n"] for r in rounds[0][2]):
        col = lambda key: [rd[2][j][key] for rd in rounds]
        one = lambda rd: next(r for r in rd[2] if r["n"] == 1)
        rng = lambda v, f: "-" if None in v else f"{f % med(v)} ({f % min(v)}-{f % max(v)})"
        ratio = lambda key: [None if one(rd)[key] is None else one(rd)[key] / rd[0]["p50_us"] for rd in rounds]
        lin = [None if rd[2][j]["p50"] is None else rd[2][j]["p50"] / (n * one(rd)["p50"]) for rd in rounds]
        print(f"| {n} | {rng(col('p50'), '%.0f')} | {fmt(None if None in col('p99') else med(col('p99')))} | "
              f"{rng(col('mean'), '%.0f')} | {med(col('close')):.0f} | {rng(col('rtf'), '%.0fx')} | "
              f"{rng(ratio('p50'), '%.2f') if n == 1 else '-'} | {rng(ratio('mean'), '%.2f') if n == 1 else '-'} | "
              f"{fmt(None if None in lin else med(lin), '%.2f')} |")
    return 0


def fmt(v, f="%.0f"):
    return "-" if v is None else f % v


def print_header():
    print("| followers N | step period p50 (us) | period p99 (us) | wall / steps (us) | close p50 (us) | "
          "real-time factor | N=1 period p50 / round trip | N=1 wall/steps / round trip | "
          "period / (N x N=1 period) (p50) |")
    print("|---|---|---|---|---|---|---|---|---|")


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
            rows.append(sil(a.bin, n, a.steps, os.path.join(tmp, f"n{n}"), a.sim_arg))
    return rt, rt2, rows


def print_round(a, rt, rt2, rows):
    one = next(r for r in rows if r["n"] == 1)
    print(f"LCM round trip (floor), {rt['round_trips']} round trips: p50 {rt['p50_us']:.1f} us, "
          f"p99 {rt['p99_us']:.1f} us, mean {rt['mean_us']:.1f} us")
    print(f"LCM round trip with a step's two answers (CAN burst, status): p50 {rt2['p50_us']:.1f} us, "
          f"p99 {rt2['p99_us']:.1f} us, mean {rt2['mean_us']:.1f} us")
    print(f"{a.steps} lockstep steps of 0.1 s per run ({a.steps / 10:.0f} s simulated)\n")
    print_header()
    for r in rows:
        first = r["n"] == 1
        p50_ratio = fmt(one["p50"] / rt["p50_us"], "%.2f") if first and one["p50"] is not None else "-"
        mean_ratio = fmt(one["mean"] / rt["p50_us"], "%.2f") if first else "-"
        lin = fmt(r["p50"] / (r["n"] * one["p50"]), "%.2f") if r["p50"] is not None else "-"
        print(f"| {r['n']} | {fmt(r['p50'])} | {fmt(r['p99'])} | {r['mean']:.0f} | {r['close']:.0f} | "
              f"{r['rtf']:.0f}x | {p50_ratio} | {mean_ratio} | {lin} |")


if __name__ == "__main__":
    sys.exit(main())
