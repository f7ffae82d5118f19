#!/usr/bin/env python3
"""Decodes the flight codec's frames with cantools against fsw/interfaces/can/formation.dbc and
checks every signal and the CRC (computed independently with crccheck). Exit 77 = skipped."""
import json
import subprocess
import sys

try:
    import cantools
    from crccheck.crc import Crc8SaeJ1850
except ImportError as e:  # pragma: no cover
    print(f"SKIP: cantools/crccheck not installed ({e}); pip install cantools")
    sys.exit(77)

dbc, vectors = sys.argv[1], sys.argv[2]
db = cantools.database.load_file(dbc)
out = subprocess.run([vectors], check=True, capture_output=True, text=True).stdout
n = 0
for line in out.splitlines():
    v = json.loads(line)
    data = bytes.fromhex(v["data"])
    msg = db.get_message_by_frame_id(v["id"])
    assert msg.length == 8, msg.name
    sig = msg.decode(data, decode_choices=False, scaling=True)
    for key in ("ThrustA", "ThrustB"):
        if key in v:
            assert abs(sig[key] - v[key]) <= 0.5e-9, (msg.name, key, sig[key], v[key])
    for key in ("Seq", "Cycle", "Mode", "FaultCount"):
        if key in v:
            assert sig[key] == v[key], (msg.name, key, sig[key], v[key])
    crc = Crc8SaeJ1850.calc(bytes([v["id"] & 0xFF, (v["id"] >> 8) & 0xFF]) + data[:7])
    assert sig["Crc"] == crc, (msg.name, sig["Crc"], crc)
    # Re-encoding with cantools reproduces the bytes exactly.
    assert msg.encode(sig, scaling=True, strict=False) == data, msg.name
    n += 1
assert n == 50 * 6 + 1, n
names = sorted(m.name for m in db.messages)
assert names == ["FSW_HEARTBEAT"] + [f"THR_CMD_{k}" for k in range(6)], names
print(f"OK: {n} frames decoded by cantools match the flight codec")
