#!/usr/bin/env python3
"""A telemetry subscriber written with the Python `cyclonedds` package, using only the IDL:
the Python types are generated from fsw/interfaces/dds/formation_ground.idl by idlc's Python
back end, then formation/telemetry is read with best-effort QoS in spacecraft 1's partition.

usage: python_subscriber.py --idl IDL --work DIR [--samples N] [--timeout S]
Exit 0 when N valid samples were read, 1 on failure, 77 when the Python package (or an idlc
that can load its back end) is not available.
"""
import argparse
import re
import os
import shutil
import subprocess
import sys
import time

SKIP = 77
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from ground_scenarios import partition  # noqa: E402  (spacecraft K's DDS partition)


def keep_code(dbc):
    """The KEEP mode code from the DBC's Mode value table (the coding the telemetry uses)."""
    with open(dbc) as f:
        for line in f:
            if line.startswith("VAL_ ") and " Mode " in line:
                codes = dict((n, int(c)) for c, n in re.findall(r'(\d+)\s+"([^"]*)"', line))
                return codes["KEEP"]
    raise ValueError(f"{dbc}: no Mode value table")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--idl", required=True)
    ap.add_argument("--dbc", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "fsw",
                                                   "interfaces", "can", "formation.dbc"))
    ap.add_argument("--work", required=True)
    ap.add_argument("--samples", type=int, default=10)
    ap.add_argument("--timeout", type=float, default=10.0)
    a = ap.parse_args()
    try:
        import cyclonedds  # noqa: F401
        from cyclonedds.domain import DomainParticipant
        from cyclonedds.qos import Policy, Qos
        from cyclonedds.sub import DataReader, Subscriber
        from cyclonedds.topic import Topic
    except ImportError as e:
        print(f"SKIP: Python cyclonedds package not importable ({e})")
        return SKIP
    idlc = shutil.which("idlc")
    if idlc is None:
        print("SKIP: idlc (cyclonedds-tools) not installed")
        return SKIP
    plugin = subprocess.run([sys.executable, "-m", "cyclonedds.__idlc__"], capture_output=True, text=True).stdout.strip()
    gen = os.path.join(a.work, "pygen")
    os.makedirs(gen, exist_ok=True)
    r = subprocess.run([idlc, "-l", plugin, a.idl], cwd=gen, capture_output=True, text=True)
    if r.returncode != 0:
        import importlib.metadata as md
        print(f"SKIP: idlc could not run the Python back end of cyclonedds {md.version('cyclonedds')} "
              f"(rc {r.returncode}); the Python package must match the C library (0.10.x): "
              "see cmake/install-deps.sh")
        return SKIP
    sys.path.insert(0, gen)
    from formation.ground import Telemetry  # generated from the IDL above

    dp = DomainParticipant()
    topic = Topic(dp, "formation/telemetry", Telemetry)
    sub = Subscriber(dp, qos=Qos(Policy.Partition([partition(1)])))  # spacecraft 1's telemetry
    reader = DataReader(sub, topic, qos=Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(64)))
    got = []
    end = time.time() + a.timeout
    while len(got) < a.samples and time.time() < end:
        got.extend(reader.take(N=32))
        time.sleep(0.05)
    if len(got) < a.samples:
        print(f"FAIL: {len(got)} of {a.samples} samples in {a.timeout} s")
        return 1
    seqs = [s.seq for s in got]
    last = got[-1]
    print(f"read {len(got)} samples: seq {seqs[0]}..{seqs[-1]}, mode {last.mode}, e1 {last.e1:.4g} m, "
          f"rho0 {last.rho0} m, thrust[0] {last.thrust_n[0]:.3g} N")
    ok = (all(b > a_ for a_, b in zip(seqs, seqs[1:])) and last.spacecraft_id == 1 and len(last.thrust_n) == 12
          and last.rho0 == 2000.0 and last.mode == keep_code(a.dbc))
    if not ok:
        print("FAIL: unexpected sample contents")
        return 1
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
