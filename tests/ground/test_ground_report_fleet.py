#!/usr/bin/env python3
"""ground-report's command verification on a fleet recording: a command to 'all' acknowledged by
three followers, their stages interleaved in the recording as they arrived, follower 2 rejecting
it and 1 and 3 executing it. The report must give each follower its own stages and outcome and
say exactly that (nothing more: no follower is invented, none is merged into another). A
recording made before acks carried their spacecraft id (no column, or a blank one) is still read,
its stages are listed under spacecraft '?', and the report says why.
usage: test_ground_report_fleet.py GROUND_REPORT WORKDIR"""
import html as htmllib
import os
import re
import subprocess
import sys

REPORT, WORK = sys.argv[1], sys.argv[2]
os.makedirs(WORK, exist_ok=True)
# The console's columns (console/recorder.cpp: kind, recv_ns, telemetry_points(), severity,
# text), as far as the report reads them, and spacecraft_id.
POINTS = (["seq", "step", "t", "mode", "gnc_status", "e1", "e2", "e3_deg", "e4"]
          + [f"force_{c}" for c in "xyz"] + [f"torque_{c}" for c in "xyz"]
          + [f"thr{i}" for i in range(12)] + ["rho0", "alpha", "beta", "spacecraft_id"])


def tlm(points, sc, seq):
    v = {p: "0" for p in points}
    v.update(seq=str(seq), step=str(seq * 10), t=str(float(seq)), mode="2", e1="5e-07", rho0="2000")
    if "spacecraft_id" in points:
        v["spacecraft_id"] = str(sc)
    return ",".join(["TLM", str(1000 + seq)] + [v[p] for p in points] + ["", ""])


def ack(points, sc, cmd_id, stage_code, text):
    """An ACK row as the recorder writes it: seq = command id, severity = stage code; sc None
    leaves spacecraft_id blank (recordings made before acks carried it)."""
    v = {p: "" for p in points}
    v.update(seq=str(cmd_id), t="0")
    if "spacecraft_id" in points and sc is not None:
        v["spacecraft_id"] = str(sc)
    return ",".join(["ACK", "2000"] + [v[p] for p in points] + [str(stage_code), text])


RECEIVED, ACCEPTED, REJECTED, EXECUTED = 0, 1, 2, 3
REASON = "argument out of range"
# Command 7 (set_rho0 to all), in the order the acks arrived: every follower's stages interleaved.
FLEET_ACKS = [(1, RECEIVED, "SET_RHO0 RECEIVED"), (2, RECEIVED, "SET_RHO0 RECEIVED"),
              (3, RECEIVED, "SET_RHO0 RECEIVED"), (1, ACCEPTED, "SET_RHO0 ACCEPTED"),
              (2, REJECTED, f"SET_RHO0 REJECTED: {REASON}"), (3, ACCEPTED, "SET_RHO0 ACCEPTED"),
              (3, EXECUTED, "SET_RHO0 EXECUTED"), (1, EXECUTED, "SET_RHO0 EXECUTED")]


def report(name, points, rows):
    path = os.path.join(WORK, name + ".csv")
    header = ",".join(["kind", "recv_ns"] + points + ["severity", "text"])
    with open(path, "w") as f:
        f.write("\n".join([header] + rows) + "\n")
    out = os.path.join(WORK, name + ".html")
    # The timeout only guards the test run against a hang.
    p = subprocess.run([sys.executable, REPORT, path, "-o", out], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "Traceback" not in p.stderr, (name, p.returncode, p.stderr)
    return p, open(out).read()


def command_table(page):
    """The command-verification table: (summary rows {id: text}, follower rows [(id, sc, stages,
    outcome, reason)])."""
    table = page.split("<h2>Command verification</h2>", 1)[1].split("</table>", 1)[0]
    cells = lambda row: [htmllib.unescape(re.sub("<[^>]+>", "", c)) for c in re.findall(r"<td[^>]*>(.*?)</td>", row)]
    summary, legs = {}, []
    for row in re.findall(r"<tr[^>]*>(.*?)</tr>", table):
        c = cells(row)
        if len(c) == 3:
            summary[c[0]] = c[2]
        elif len(c) == 6:
            legs.append((c[0], c[2], c[3], c[4], c[5]))
    return table, summary, legs


fleet = [tlm(POINTS, sc, k) for k in range(3) for sc in (1, 2, 3)]
rows = fleet + [ack(POINTS, sc, 7, code, text) for sc, code, text in FLEET_ACKS]
p, page = report("fleet_acks", POINTS, rows)
table, summary, legs = command_table(page)
assert summary == {"7": f"EXECUTED by sc 1, 3; REJECTED by sc 2 ({REASON})"}, summary
assert legs == [("7", "1", "RECEIVED > ACCEPTED > EXECUTED", "EXECUTED", ""),
                ("7", "2", "RECEIVED > REJECTED", "REJECTED", REASON),
                ("7", "3", "RECEIVED > ACCEPTED > EXECUTED", "EXECUTED", "")], legs
assert "carry no spacecraft id" not in page and "without a spacecraft id" not in p.stderr, p.stderr
# The closing line counts every follower's samples, not the first one's (the detailed plots'): 9 of 3.
assert "ground-report: 9 samples of 3 spacecraft, " in p.stdout, p.stdout
print("ok: fleet recording: command 7 EXECUTED by sc 1, 3; REJECTED by sc 2, each follower's stages on its own row")

# A follower that never sent a final stage (a recording cut before the console's time-out) is
# shown as such, not as an outcome it did not report.
p, page = report("fleet_no_final", POINTS, fleet + [ack(POINTS, sc, 7, code, text) for sc, code, text in FLEET_ACKS
                                                    if not (sc == 3 and code == EXECUTED)])
_, summary, legs = command_table(page)
assert summary == {"7": f"EXECUTED by sc 1; REJECTED by sc 2 ({REASON}); no final stage by sc 3"}, summary
assert legs[2] == ("7", "3", "RECEIVED > ACCEPTED", "no final stage", ""), legs
print("ok: a follower without a final stage is 'no final stage', not an outcome")

# The console's time-out is recorded as that follower's ACK row with the ground's stage
# TIMED_OUT (code 5, console.cpp timed_out_ack): the report gives it as the leg's outcome.
TIMED_OUT = 5
p, page = report("fleet_timed_out", POINTS, fleet + [ack(POINTS, sc, 7, code, text) for sc, code, text in FLEET_ACKS
                                                     if not (sc == 3 and code == EXECUTED)]
                 + [ack(POINTS, 3, 7, TIMED_OUT, "SET_RHO0 TIMED_OUT: no final stage in time")])
_, summary, legs = command_table(page)
assert summary == {"7": f"EXECUTED by sc 1; REJECTED by sc 2 ({REASON}); TIMED_OUT by sc 3 (no final stage in time)"}, summary
assert legs[2] == ("7", "3", "RECEIVED > ACCEPTED > TIMED_OUT", "TIMED_OUT", "no final stage in time"), legs
print("ok: a follower the console timed out is 'TIMED_OUT by sc 3' with its reason")

# Older recordings: no spacecraft_id column at all, or the column with blank ack ids. Still
# read; the acks are under '?' and the report and stderr say why.
old_points = [c for c in POINTS if c != "spacecraft_id"]
for name, points in (("no_column", old_points), ("blank_ids", POINTS)):
    rows = [tlm(points, 1, k) for k in range(3)] + [ack(points, None, 7, code, text) for _, code, text in FLEET_ACKS]
    p, page = report(name, points, rows)
    _, summary, legs = command_table(page)
    assert "carry no spacecraft id" in page and "without a spacecraft id (an older recording)" in p.stderr, (name, p.stderr)
    # One merged leg: all eight stages, the three final ones as they arrived.
    assert legs == [("7", "?", " > ".join(t.split(" ")[1].rstrip(":") for _, _, t in FLEET_ACKS),
                     "REJECTED, EXECUTED, EXECUTED", REASON)], (name, legs)
    assert summary == {"7": f"REJECTED, EXECUTED, EXECUTED by spacecraft not recorded ({REASON})"}, (name, summary)
print("ok: recordings without ack spacecraft ids are read, listed under '?', with a notice")
