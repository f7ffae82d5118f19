#!/usr/bin/env python3
"""Closed-loop ground-link tests: the real fsw (executive + law, --ground) against the sim plant in
lockstep, with ground-console (headless) recording in the same network namespace, telecommands
scripted at fixed mission times, and the results checked from the console's recording and
summary and from the plant's own summary.

--case keep (Cho & Udwadia 2013 scenario, KEEP):
  t =  300 s  !rho0 50000        out of range (sent unchecked): REJECTED with its reason, nothing changes
  t =  400 s   reconfig 1000 9000  no two-thruster vehicle here: REJECTED, not available
  t =  700 s   rho0 1500         the PCO radius 2 km -> 1.5 km along the smooth profile
  t = 7000 s   target 0 0 100    point 100 m (ECI +Z) off the leader's centre
--case reconfig (Yoshimura 2018 case 1, the fsw in STANDBY from t = 4500 s, follower coasting):
  t = 4800 s  !reconfig 50 13400   size out of range (sent unchecked): REJECTED
  t = 4900 s   reconfig 1000 60    no Eq. (77) window ends within 70 s: ACCEPTED, then FAILED
  t = 5000 s   reconfig 1000 13400 planned from the measured state: the paper's window, J, size

usage: sil_ground.py --bin BUILD/bin --out DIR [--case keep|reconfig]
Exit status: 0 pass, 1 fail, 77 skipped (no network namespace here).
"""
import argparse
import atexit
import csv
import json
import math
import os
import shutil
import re
import subprocess
import tempfile
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
EVERY = 10          # fsw --telemetry-every (control steps per sample)
RATE_HZ = 10.0      # control rate of cho2013_sil.toml
RHO_NEW = 1500.0
T_RHO = 700.0
T_TARGET = 7000.0
TARGET = (0.0, 0.0, 100.0)


def check(cond, msg):
    if not cond:
        print("FAIL:", msg)
        sys.exit(1)
    print("ok:", msg)


def command(summary, text):
    return next((c for c in summary["commands"] if c["text"].strip() == text), None)


def run_session(a, scenario, fsw_args, console_cmds, sim_args):
    """Runs fsw + sim + console; returns (console summary, TLM rows, plant summary)."""
    os.makedirs(a.out, exist_ok=True)
    rec = os.path.join(a.out, "ground.csv")
    summ = os.path.join(a.out, "console.json")
    for f in (rec, summ):
        if os.path.exists(f):
            os.remove(f)
    # Secure, as an operator would run it: fresh credentials (outside the repository), DDS
    # Security for fsw1 and the operator console, signed telecommands.
    if a.insecure:
        security = ["--insecure"]
    else:
        creds = os.path.join(tempfile.mkdtemp(prefix="fsw-sil-creds-"), "c")
        atexit.register(shutil.rmtree, os.path.dirname(creds), True)
        subprocess.check_call([os.path.join(ROOT, "ground", "security", "make-credentials"), creds],
                              stdout=subprocess.DEVNULL)
        security = ["--credentials", creds]
    cmd = [os.path.join(HERE, "sil_run.sh"), "--bin", a.bin, "--out", a.out, "--quiet", "--console"] + security + \
          ["--scenario", os.path.join(ROOT, "sim", "scenarios", scenario)]
    for f in fsw_args:
        cmd += ["--fsw-arg", f]
    for c in ["--record", rec, "--summary", summ] + [x for at in console_cmds for x in ("--at-t", at)]:
        cmd += ["--console-arg", c]
    rc = subprocess.call(cmd + ["--"] + sim_args)
    if rc == 77:
        print("SKIP: no network namespace here")
        sys.exit(77)
    check(rc == 0, f"SIL run ended cleanly (sim status {rc})")
    rows = [r for r in csv.DictReader(open(rec)) if r["kind"] == "TLM"]
    return json.load(open(summ)), rows, json.load(open(os.path.join(a.out, "summary.json")))


T_FIRST_COMMAND = 300.0  # s, the keep case's first scripted command
RESYNC_SAMPLES = 10  # FleetView::kResyncSamples: a LOST follower's samples agreeing before it is followed again


def check_telemetry_accounted(a, s, rows):
    """Every telemetry sample the fsw made is in the recording or counted as lost where it was lost.

    The topic is best-effort (docs/ground.md) and this SIL runs the flight software some 400 times
    faster than real time: a sample every ~2.5 ms of wall time instead of every second. A consumer
    that falls more than its 64-sample buffer behind its producer loses the excess, and on a
    loaded host the processes here do fall behind. Measured on this 2-core machine with four
    busy loops at nice -5 beside a running Monte Carlo campaign (sim/campaign), of 12105 samples:
    731, 1137 and 1078 lost (6.0, 9.4, 8.9 %; the old bound here was 5 %), each split exactly into
    the three places below; with the campaign alone 35 (0.3 %); with a 1024-deep console reader
    instead of 64 the console fell 6200 samples behind and was stopped before it had read them. So the loss is the best-effort design at this rate, and
    how much depends on how long the host starves these processes: no fraction of it is a
    property of the product, and none is asserted. What is asserted is that each loss is counted,
    exactly, where it happened:
      - in flight: the control thread finds the starved bridge thread's queue full
        (DdsBridge::kTelemetryDepth = 1024: 2.5 s here, 1024 s at the flight rate); the fsw's exit
        line and telemetry_dropped count it;
      - at the console: a follower silent for longer than --lost is LOST and its first
        RESYNC_SAMPLES - 1 samples after it are held ("unconfirmed"), exactly that many per rejoin;
      - between them (the console's reader, KEEP_LAST 64 per follower, overwriting the oldest):
        the seq gaps the console counts, the rest of its telemetry_gaps.
    """
    steps = [int(r["step"]) for r in rows]
    holes = sum((b - a) // EVERY - 1 for a, b in zip(steps, steps[1:]))
    expected = (steps[-1] - steps[0]) // EVERY + 1 if steps else 0
    line = re.search(r"telemetry written=(\d+) dropped=(\d+)", open(os.path.join(a.out, "fsw.log")).read())
    check(line is not None, "the fsw's exit line counts the telemetry it wrote and dropped")
    written, dropped = int(line.group(1)), int(line.group(2))
    held, rejoins = s["telemetry_rejected"]["unconfirmed"], s["fleet"]["rejoins"]
    # seq counts every sample the fsw made from 0 and telemetry_dropped the flight drops before
    # it: `pre` samples came before the console's first one (a late match), `pre_dropped` of them
    # dropped in flight.
    count = lambda r, k: int(float(r[k]))
    pre, pre_dropped = count(rows[0], "seq"), count(rows[0], "telemetry_dropped")
    in_flight = count(rows[-1], "telemetry_dropped") - pre_dropped
    reader = s["telemetry_gaps"] - in_flight - held
    print(f"telemetry: {written + dropped} made ({pre} before the console's first); recorded {len(rows)}; lost "
          f"{s['telemetry_gaps']} = {in_flight} in flight + {held} held after {rejoins} LOST + {reader} at the "
          f"console's reader ({100.0 * s['telemetry_gaps'] / max(expected, 1):.2f} %)")
    check(float(rows[0]["t"]) < T_FIRST_COMMAND,
          f"the recording starts at t = {rows[0]['t']} s, before the first command (t = {T_FIRST_COMMAND:g} s)")
    check(written + dropped == pre + expected and dropped == pre_dropped + in_flight,
          f"the fsw made {written + dropped} samples, the recording spans {pre} + {expected}, "
          f"its {dropped} drops all counted in telemetry")
    check(len(rows) + s["telemetry_gaps"] == expected and holes == s["telemetry_gaps"],
          f"{len(rows)} samples + {s['telemetry_gaps']} counted gaps = {expected} (one per {EVERY} steps)")
    check(held == (RESYNC_SAMPLES - 1) * rejoins and s["telemetry_rejected"]["total"] == held and reader >= 0,
          f"held after LOST: {held} = {RESYNC_SAMPLES - 1} x {rejoins} rejoins, nothing else rejected")


def case_keep(a):
    s, rows, plant_summary = run_session(
        a, "cho2013_sil.toml", ["--telemetry-every", str(EVERY)],
        [f"{T_FIRST_COMMAND:.0f} !rho0 50000", "400 reconfig 1000 9000", f"{T_RHO:.0f} rho0 {RHO_NEW:.0f}",
         f"{T_TARGET:.0f} target {TARGET[0]:.0f} {TARGET[1]:.0f} {TARGET[2]:.0f}"], [])
    f = lambda r, k: float(r[k])

    check_telemetry_accounted(a, s, rows)
    steps = [int(r["step"]) for r in rows]
    check(all(b > a and (b - a) % EVERY == 0 for a, b in zip(steps, steps[1:])),
          f"a sample every {EVERY} steps = {RATE_HZ / EVERY:g} Hz of mission time (or a whole number of them)")

    # The out-of-range command is rejected with its reason and changes nothing.
    bad = command(s, "!rho0 50000")
    check(bad is not None and bad["stages"] == ["RECEIVED", "REJECTED"], f"rho0 50000 rejected: {bad}")
    check(bad["reason"] == "argument out of range", "the rejection carries its reason")
    rc_cmd = command(s, "reconfig 1000 9000")
    check(rc_cmd is not None and rc_cmd["stages"] == ["RECEIVED", "REJECTED"] and
          rc_cmd["reason"] == "function not available in this configuration",
          f"reconfig without a two-thruster vehicle: rejected, not available ({rc_cmd})")
    before = [r for r in rows if f(r, "t") < T_RHO]
    check(all(f(r, "rho0") == 2000.0 for r in before), "rho0 stays 2000 m until the valid command")

    good = command(s, f"rho0 {RHO_NEW:.0f}")
    check(good is not None and good["stages"] == ["RECEIVED", "ACCEPTED", "EXECUTED"],
          f"rho0 1500: RECEIVED > ACCEPTED > EXECUTED ({good})")
    check(any("rho0 2000.0 m -> 1500.0 m" in e for e in s["events"]), "the change is logged as an event")

    # The radius in use moves monotonically from 2000 to 1500 m and arrives before t = 6000 s.
    rho = [f(r, "rho0") for r in rows]
    check(all(b <= a for a, b in zip(rho, rho[1:])), "rho0 in use decreases monotonically")
    arrived = next(f(r, "t") for r in rows if f(r, "rho0") == RHO_NEW)
    check(arrived < 6000.0, f"rho0 reaches 1500 m at t = {arrived:.0f} s")

    # Along the change the constraint holds: the rates are fed forward (orbit_constraints.hpp),
    # so e1 against the radius in use stays at the level of the initial transient (0.025 m from
    # the sensor errors of Eq. 86) and no thruster saturates.
    during = [abs(f(r, "e1")) for r in rows if T_RHO <= f(r, "t") <= arrived]
    check(max(during) < 0.03, f"max |e1| during the change {max(during):.2e} m (< 0.03 m)")
    check(int(rows[-1]["saturations"]) == 0, "no saturated allocation in the whole run")

    # Converged on the new circle: e1 against 1.5 km over the last 5 % of the run. The noiseless
    # paper run ends at ~5e-7 m; 1e-5 m leaves margin for the later target change.
    tail = rows[int(0.95 * len(rows)):]
    e1_new = max(abs(f(r, "e1") + f(r, "rho0") - RHO_NEW) for r in tail)
    e2_tail = max(abs(f(r, "e2")) for r in tail)
    check(e1_new < 1e-5, f"e1 against the new 1.5 km radius, last 5 %: {e1_new:.2e} m (< 1e-5 m)")
    check(e2_tail < 1e-5, f"e2 last 5 %: {e2_tail:.2e} m (< 1e-5 m)")

    # The new pointing target: e3 is measured against it, so it must converge again.
    tgt = command(s, f"target {TARGET[0]:.0f} {TARGET[1]:.0f} {TARGET[2]:.0f}")
    check(tgt is not None and tgt["stages"] == ["RECEIVED", "ACCEPTED", "EXECUTED"], f"target verified ({tgt})")
    e3_tail = max(abs(f(r, "e3_deg")) for r in tail)
    check(e3_tail < 1e-3, f"e3 against the new target, last 5 %: {e3_tail:.2e} deg (< 1e-3 deg)")

    # The plant's own measurement (sim summary, against the scenario's 2 km radius and the
    # leader's centre) confirms both changes independently of the flight's telemetry: the radius
    # is 1500 m, and the body z axis is turned off the leader's centre by the angle the 100 m
    # offset subtends, at most atan(100 m / 1500 m) = 3.81 deg. That angle goes with the part of
    # the offset across the line of sight, which turns with the orbit, so the check takes the
    # largest over the last 5 % (a tenth of an orbit): above 0.1 deg (unchanged pointing: 1e-5).
    plant = plant_summary["errors"]
    check(abs(plant["e1_m"]["final"] + (2000.0 - RHO_NEW)) < 1e-5,
          f"plant: final radius {2000.0 + plant['e1_m']['final']:.7f} m")
    off = plant["e3_deg"]["max_abs_last_5pct"]
    check(0.1 < off < math.degrees(math.atan(100.0 / RHO_NEW)),
          f"plant: pointing up to {off:.3f} deg off the leader's centre over the last 5 % (in (0.1, 3.81) deg)")

    # The change is flown at the follower's own circulation rate (GncConfig::rho0_change_keeps_phase),
    # so the 1.5 km circle is again a natural orbit: the force after the change is no larger than
    # on the 2 km circle before it (0.42 mN there, with the initial transient). Without the phase
    # constraint it was 8.6 mN.
    def mean_force(lo, hi):
        v = [math.sqrt(sum(f(r, "force_" + k) ** 2 for k in "xyz")) for r in rows if lo <= f(r, "t") < hi]
        return sum(v) / len(v)
    f_before, f_after = mean_force(100.0, T_RHO), mean_force(9000.0, 12100.0)
    check(f_after < f_before, f"mean |F| on the new circle {f_after * 1e3:.3f} mN <= before the change {f_before * 1e3:.3f} mN")

    lat = s["latency_us"]
    print(f"telemetry latency flight -> console: p50 {lat['p50']:.0f} us, p99 {lat['p99']:.0f} us")
    print(f"max |e1| during the change {max(during):.3e} m; last 5 %: e1(1.5 km) {e1_new:.3e} m, "
          f"e2 {e2_tail:.3e} m, e3 {e3_tail:.3e} deg")
    return 0


def case_reconfig(a):
    # Sec. 4 of Yoshimura 2018, case 1: the plant starts at 4500 s on the coast to t0 with the
    # attitude held on the printed window's start direction; nothing in the fsw knows that window.
    s, rows, plant_summary = run_session(
        a, "yoshimura2018_case1_sil.toml", ["--mode", "standby", "--telemetry-every", str(EVERY)],
        ["4800 !reconfig 50 13400", "4900 reconfig 1000 60", "5000 reconfig 1000 13400"], ["--start-t", "4500"])
    small = command(s, "!reconfig 50 13400")
    check(small is not None and small["stages"] == ["RECEIVED", "REJECTED"] and small["reason"] == "argument out of range",
          f"size 50 m: rejected out of range ({small})")
    short = command(s, "reconfig 1000 60")
    check(short is not None and short["stages"] == ["RECEIVED", "ACCEPTED", "FAILED"],
          f"no window ends within 70 s: accepted, then FAILED ({short})")
    good = command(s, "reconfig 1000 13400")
    check(good is not None and good["stages"] == ["RECEIVED", "ACCEPTED", "EXECUTED"], f"reconfig verified ({good})")
    ev = next((e for e in s["events"] if e.startswith("reconfig planned:")), None)
    check(ev is not None, f"plan event: {ev}")
    m = re.search(r"start t=([0-9.]+) s, end t=([0-9.]+) s .*J=([0-9.e+-]+)", ev)
    t0, tf, J = float(m.group(1)), float(m.group(2)), float(m.group(3))
    # Sec. 4 prints t0 = 7036 s, tf = 18396 s; the exact Eq. (77) root is tf = 18385.8 s, and
    # here the state is measured on the nonlinear plant: within 15 s of the printed window.
    check(abs(t0 - 7036.0) < 15.0 and abs(tf - 18396.0) < 15.0, f"re-planned window t0 {t0} s, tf {tf} s (7036, 18396)")
    # J of Eq. (41) for the printed window is 1.3468e-5 m^2/s^3 (reconfig-reference); the plant
    # integrates |F/m|^2 dt of what it applied.
    r = plant_summary["reconfiguration"]
    energy = plant_summary["thrust"]["energy_m2_s3"]
    check(abs(J / 1.3468e-5 - 1.0) < 0.01, f"planned J {J:.4e} within 1 % of the paper window's 1.3468e-5")
    check(abs(energy / J - 1.0) < 0.01, f"applied energy {energy:.4e} within 1 % of the plan's J")
    modes = [e for e in s["events"] if e.startswith("mode ")]
    check(any("STANDBY -> RECONFIG (command)" in e for e in modes) and
          any("RECONFIG -> STANDBY (manoeuvre complete)" in e for e in modes), f"modes: {modes}")
    # The preplanned SIL ends at 999.92 m; the open-loop plan on the nonlinear plant misses by
    # metres (docs/reconfiguration.md), so 1 m on the size.
    check(abs(r["final_a_m"] - 1000.0) < 1.0, f"final relative-orbit size {r['final_a_m']:.3f} m (1000 m)")
    check(r["max_abs_Psi_deg"] <= r["bound_exact_deg"] + 0.1,
          f"max |Psi| {r['max_abs_Psi_deg']:.2f} deg within the exact bound {r['bound_exact_deg']:.2f} deg")
    check(r["min_commanded_thrust_N"] >= 0.0 and r["max_other_thrusters_N"] == 0.0,
          "thrust never negative, the ten other thrusters never fired")
    thrust_before = max(float(x["thr0"]) + float(x["thr1"]) for x in rows if float(x["t"]) < t0 - 1.0)
    check(thrust_before == 0.0, "no thrust before the planned start")
    return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--case", choices=("keep", "reconfig"), default="keep")
    ap.add_argument("--insecure", action="store_true", help="ground link without DDS Security and command keys (comparison runs)")
    a = ap.parse_args()
    return case_keep(a) if a.case == "keep" else case_reconfig(a)


if __name__ == "__main__":
    sys.exit(main())
