#!/usr/bin/env python3
"""Closed-loop ground-link test: the real fsw (executive + law, --ground) against the sim plant in
lockstep, with ground-console (headless) recording in the same network namespace. Scripted
telecommands at fixed mission times:

  t =  300 s  !rho0 50000      out of range (sent unchecked): REJECTED with its reason, nothing changes
  t =  700 s   rho0 1500       the PCO radius 2 km -> 1.5 km along the smooth profile
  t = 7000 s   target 0 0 100  point 100 m (ECI +Z) off the leader's centre

and then checks, from the console's recording and summary, that the formation moved to the new
circle and the new pointing, and that telemetry arrived at the configured rate.

usage: sil_ground.py --bin BUILD/bin --out DIR
Exit status: 0 pass, 1 fail, 77 skipped (no network namespace here).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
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


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    rec = os.path.join(a.out, "ground.csv")
    summ = os.path.join(a.out, "console.json")
    for f in (rec, summ):
        if os.path.exists(f):
            os.remove(f)
    cmd = [os.path.join(HERE, "sil_run.sh"), "--bin", a.bin, "--out", a.out, "--quiet", "--console",
           "--fsw-arg", "--telemetry-every", "--fsw-arg", str(EVERY)]
    for c in ("--record", rec, "--summary", summ,
              "--at-t", "300 !rho0 50000", "--at-t", f"{T_RHO:.0f} rho0 {RHO_NEW:.0f}",
              "--at-t", f"{T_TARGET:.0f} target {TARGET[0]:.0f} {TARGET[1]:.0f} {TARGET[2]:.0f}"):
        cmd += ["--console-arg", c]
    rc = subprocess.call(cmd)
    if rc == 77:
        print("SKIP: no network namespace here")
        return 77
    check(rc == 0, f"SIL run ended cleanly (sim status {rc})")
    s = json.load(open(summ))
    rows = [r for r in csv.DictReader(open(rec)) if r["kind"] == "TLM"]
    f = lambda r, k: float(r[k])

    # Telemetry at the configured rate: one sample every EVERY steps, none lost.
    steps = [int(r["step"]) for r in rows]
    check(len(rows) > 12000 and s["telemetry_gaps"] == 0, f"{len(rows)} samples, no sequence gaps")
    check(all(b - a == EVERY for a, b in zip(steps, steps[1:])),
          f"a sample every {EVERY} steps = {RATE_HZ / EVERY:g} Hz of mission time")

    # The out-of-range command is rejected with its reason and changes nothing.
    bad = command(s, "!rho0 50000")
    check(bad is not None and bad["stages"] == ["RECEIVED", "REJECTED"], f"rho0 50000 rejected: {bad}")
    check(bad["reason"] == "argument out of range", "the rejection carries its reason")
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
    # offset subtends, between 0 and atan(100 m / 1500 m) = 3.81 deg (unchanged pointing: 5e-6 deg).
    plant = json.load(open(os.path.join(a.out, "summary.json")))["errors"]
    check(abs(plant["e1_m"]["final"] + (2000.0 - RHO_NEW)) < 1e-5,
          f"plant: final radius {2000.0 + plant['e1_m']['final']:.7f} m")
    off = plant["e3_deg"]["final"]
    check(1.0 < off < math.degrees(math.atan(100.0 / RHO_NEW)),
          f"plant: pointing {off:.3f} deg off the leader's centre (in (1, 3.81) deg)")

    lat = s["latency_us"]
    print(f"telemetry latency flight -> console: p50 {lat['p50']:.0f} us, p99 {lat['p99']:.0f} us")
    print(f"max |e1| during the change {max(during):.3e} m; last 5 %: e1(1.5 km) {e1_new:.3e} m, "
          f"e2 {e2_tail:.3e} m, e3 {e3_tail:.3e} deg")
    return 0


if __name__ == "__main__":
    sys.exit(main())
