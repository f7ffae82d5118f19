#!/usr/bin/env python3
"""Checks a `candump -L` log of the follower bus against fsw/interfaces/can/formation.dbc:
every frame must be a DBC message that cantools decodes (both through `python3 -m cantools
decode`, as an operator would, and through the cantools API), with a valid CRC, and the thruster
frames must come in complete, consistently numbered command sets.
usage: check_candump.py DBC CANDUMP_LOG MIN_COMMAND_SETS"""
import collections
import re
import subprocess
import sys

try:
    import cantools
    from crccheck.crc import Crc8SaeJ1850
except ImportError as e:
    print(f"SKIP: cantools/crccheck not installed ({e}); pip install cantools")
    sys.exit(77)

dbc_path, log_path, min_sets = sys.argv[1], sys.argv[2], int(sys.argv[3])
db = cantools.database.load_file(dbc_path)
lines = [l for l in open(log_path).read().splitlines() if l.strip()]
assert lines, "empty candump log"

# 1. The operator's view: cantools decode over the whole log; every line must decode.
out = subprocess.run([sys.executable, "-m", "cantools", "decode", "--single-line", dbc_path],
                     input="\n".join(lines) + "\n", capture_output=True, text=True, check=True).stdout
decoded = [l for l in out.splitlines() if " :: " in l]
unknown = [l for l in decoded if "Unknown frame id" in l or ":: " not in l]
assert len(decoded) == len(lines) and not unknown, (len(decoded), len(lines), unknown[:3])

# 2. Field-level checks through the API.
pat = re.compile(r"^\(([\d.]+)\)\s+(\S+)\s+([0-9A-Fa-f]+)#([0-9A-Fa-f]*)$")
counts = collections.Counter()
sets = collections.defaultdict(set)
order = []
for l in lines:
    m = pat.match(l.strip())
    assert m, f"unparsable candump line: {l}"
    fid, data = int(m.group(3), 16), bytes.fromhex(m.group(4))
    msg = db.get_message_by_frame_id(fid)
    sig = msg.decode(data, decode_choices=False)
    crc = Crc8SaeJ1850.calc(bytes([fid & 0xFF, fid >> 8]) + data[:7])
    assert sig["Crc"] == crc, (l, sig["Crc"], crc)
    counts[msg.name] += 1
    if msg.name.startswith("THR_CMD_"):
        key = (sig["Seq"], sig["Mode"])
        if not order or order[-1] != key:
            order.append(key)
        sets[len(order) - 1].add(msg.name)
complete = sum(1 for s in sets.values() if len(s) == 6)
assert complete >= min_sets, (complete, min_sets)
for i in range(1, len(order)):
    assert order[i][0] == (order[i - 1][0] + 1) % 16, ("rolling counter skipped", order[i - 1], order[i])
print(f"OK: {len(lines)} frames decoded by cantools against the DBC "
      f"({dict(sorted(counts.items()))}); {complete} complete command sets, rolling counter continuous")
