#!/usr/bin/env python3
"""ground-report on a long recording: what it keeps is bounded, what it prints is exact.

The test writes ROWS telemetry rows of one spacecraft at 100 Hz (a seq missing every LOST_EVERY
rows, one row with e1 = NaN, EVENTS events, one sample of e1 a spike SPIKE times the others)
and runs the report on it. It asserts
  * the peak resident memory of the report process (getrusage of the child) below MAX_RSS_KB:
    the report keeps per plotted series at most 1024 buckets of 8 doubles (24 series, 1.5 MB)
    and the first and the last 100 events, on top of the interpreter's ~10 MB; reading every
    row into memory, as the report did, took 315 MB for these rows;
  * the page below MAX_PAGE bytes (every sample drawn, as before: 26 MB);
  * the planted spike in the |e1| plot: the path goes through the point of that sample;
  * the samples, lost samples, mission time, final e1, the row skipped (its line) and the
    event count exactly as computed here from the rows written.
Then a short recording of what else may come without bound (40 spacecraft ids, a mode flapping
at every sample, 300 commands): the 32 lowest ids plotted, the first and the last 256 mode
segments and 50 commands shown, and the numbers left out said exactly. Last a long --track:
a single-row close approach stays in the minimum-distance plot, each path at most 2048 points.
usage: test_ground_report_long.py GROUND_REPORT WORKDIR"""
import math
import os
import re
import resource
import subprocess
import sys

REPORT, WORK = sys.argv[1], sys.argv[2]
os.makedirs(WORK, exist_ok=True)
ROWS = 100_000
LOST_EVERY = 997          # seq k * LOST_EVERY is never sent
EVENTS, EVENT_EVERY = 250, 397
SPIKE_ROW = 61_728        # the sample of e1 that is SPIKE (the others are in [1e-3, 2e-3])
SPIKE = 123.456
NAN_ROW = 5_000           # e1 = nan: skipped, with its line number
MAX_RSS_KB = 64 * 1024
MAX_PAGE = 2_000_000
POINTS = (["seq", "step", "t", "mode", "gnc_status", "e1", "e2", "e3_deg", "e4"]
          + [f"force_{c}" for c in "xyz"] + [f"torque_{c}" for c in "xyz"]
          + [f"thr{i}" for i in range(12)] + ["rho0", "alpha", "beta"])
HEADER = ",".join(["kind", "recv_ns"] + POINTS + ["severity", "text"])
E1, SEQ, T = POINTS.index("e1"), POINTS.index("seq"), POINTS.index("t")


def e1_of(n):
    return SPIKE if n == SPIKE_ROW else 1e-3 * (1.5 + 0.5 * math.sin(n / 977.0))


# Write the recording; keep only what the exact figures need.
path = os.path.join(WORK, "long.csv")
template = ["0"] * len(POINTS)
template[POINTS.index("mode")], template[POINTS.index("rho0")] = "2", "2000"
count, first, last, skipped_line, events = 0, None, None, None, 0
with open(path, "w") as f:
    f.write(HEADER + "\n")
    line = 1
    for n in range(ROWS):
        seq = n + n // (LOST_EVERY - 1) + 1          # seqs 1.. with every LOST_EVERY-th left out
        v = list(template)
        v[SEQ], v[POINTS.index("step")], v[T] = str(seq), str(seq), repr(n * 0.01)
        v[E1] = "nan" if n == NAN_ROW else repr(e1_of(n))
        f.write("TLM,0," + ",".join(v) + ",,\n")
        line += 1
        if n == NAN_ROW:
            skipped_line = line
        else:
            count += 1
            first = first or (seq, n * 0.01)
            last = (seq, n * 0.01, e1_of(n))
        if n % EVENT_EVERY == 0 and events < EVENTS:
            cols = [""] * len(POINTS)
            cols[SEQ], cols[T] = str(events), repr(n * 0.01)
            f.write("EVT,0," + ",".join(cols) + f",1,event {events}\n")
            line += 1
            events += 1
assert events == EVENTS
lost = int(last[0] - first[0] + 1 - count)

out = os.path.join(WORK, "long.html")
# The timeout only guards the test run against a hang.
p = subprocess.run([sys.executable, REPORT, path, "-o", out], capture_output=True, text=True, timeout=600)
rss_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
assert p.returncode == 0 and "Traceback" not in p.stderr, (p.returncode, p.stderr)
page_size = os.path.getsize(out)
page = open(out).read()
print(f"report: peak RSS {rss_kb / 1024:.1f} MB, page {page_size / 1e6:.2f} MB ({ROWS} rows, "
      f"{os.path.getsize(path) / 1e6:.0f} MB)")
assert rss_kb < MAX_RSS_KB, f"peak RSS {rss_kb} kB >= {MAX_RSS_KB} kB"
assert page_size < MAX_PAGE, f"page {page_size} bytes >= {MAX_PAGE}"

# Exact figures: the closing line, the summary table, the row skipped, the events.
assert p.stdout.strip() == f"ground-report: {count} samples, {EVENTS} events, 1 rows skipped -> {out}", p.stdout
row = (f"<tr><td>{count}</td><td>{lost}</td><td>{first[1]:.1f} .. {last[1]:.1f} s</td><td>KEEP</td>"
       f"<td>{last[2]:.4g}</td>")
assert row in page, (row, re.findall(r"<tr><td>\d+</td><td>\d+</td>.*?</tr>", page)[:1])
assert f":{skipped_line}: row skipped: e1 = 'nan'" in p.stderr and f"<td>{skipped_line}</td>" in page, p.stderr
listed = page.count("<td>event ")
assert listed == 200 and f"{EVENTS - 200} events not listed" in page, listed
assert "<td>event 0</td>" in page and f"<td>event {EVENTS - 1}</td>" in page

# The spike: the |e1| line (the only one on the log plot: e2, e3, e4 are 0) passes through it.
# The y axis spans the decades floor(log10(1e-3)) .. ceil(log10(SPIKE)); plot area as in the report.
ML, MT, PW, PH = 80, 30, 900 - 80 - 170, 300 - 30 - 45
svg = page.split("<title>Constraint errors (log scale)</title>", 1)[1].split("</svg>", 1)[0]
d = re.search(r'<path d="([^"]*)"', svg).group(1)
pts = re.findall(r"[ML](-?[\d.]+),(-?[\d.]+)", d)
t0, t1 = 0.0, (ROWS - 1) * 0.01
X = ML + (SPIKE_ROW * 0.01 - t0) / (t1 - t0) * PW
Y = MT + PH - (math.log10(SPIKE) - -3) / (3 - -3) * PH
assert (f"{X:.1f}", f"{Y:.1f}") in pts, (X, Y, min(pts, key=lambda q: float(q[1])))
assert len(pts) <= 4 * 1024, len(pts)
print(f"OK: {count} samples, {lost} lost, final e1 {last[2]:.4g}, the spike at t = {SPIKE_ROW * 0.01} s in the "
      f"plot ({len(pts)} points of |e1|), {listed} of {EVENTS} events listed")

# The other things a recording may hold without bound, each kept to its first and last ones
# with the number left out said: 40 spacecraft ids (the 32 lowest plotted, whatever the order
# they come in), a mode flapping at every sample of spacecraft 1 (FLAPS segments), COMMANDS
# commands acknowledged by two followers.
FLEET = POINTS + ["spacecraft_id"]
FLAPS, COMMANDS, SEGMENTS, SHOWN = 1000, 300, 256, 50


def fleet_row(sc, seq, mode):
    v = {c: "0" for c in FLEET}
    v.update(seq=str(seq), t=repr(seq * 0.01), mode=str(mode), e1="1e-3", rho0="2000", spacecraft_id=str(sc))
    return ",".join(["TLM", "0"] + [v[c] for c in FLEET] + ["", ""])


def ack_row(sc, cmd, code, stage):
    v = {c: "" for c in FLEET}
    v.update(seq=str(cmd), t="0", spacecraft_id=str(sc))
    return ",".join(["ACK", "0"] + [v[c] for c in FLEET] + [str(code), f"SET_RHO0 {stage}"])


rows = [fleet_row(sc, 0, 2) for sc in range(40, 1, -1)] + [fleet_row(1, k, 1 + k % 2) for k in range(FLAPS)]
rows += [ack_row(sc, c, code, stage) for c in range(COMMANDS) for sc in (1, 2)
         for code, stage in ((0, "RECEIVED"), (3, "EXECUTED"))]
path = os.path.join(WORK, "unbounded.csv")
with open(path, "w") as f:
    f.write("\n".join([",".join(["kind", "recv_ns"] + FLEET + ["severity", "text"])] + rows) + "\n")
out = os.path.join(WORK, "unbounded.html")
p = subprocess.run([sys.executable, REPORT, path, "-o", out], capture_output=True, text=True, timeout=120)
assert p.returncode == 0 and "Traceback" not in p.stderr, (p.returncode, p.stderr)
page = open(out).read()
assert p.stdout.startswith(f"ground-report: {39 + FLAPS} samples of 32+ spacecraft, 0 events"), p.stdout
assert "8 samples of spacecraft ids beyond the 32 lowest not plotted" in p.stderr, p.stderr
assert "<tr><td>1000</td><td>0</td><td>0.0 .. 10.0 s</td><td>KEEP</td>" in page  # sc 1's figures, exact
assert f"{FLAPS - 1} mode changes: the first and the last {SEGMENTS} segments are drawn, " \
       f"{FLAPS - 2 * SEGMENTS} between them are not" in page
timeline = page.split("<title>Mode timeline</title>", 1)[1].split("</svg>", 1)[0]
assert timeline.count("<rect x=") == 2 * SEGMENTS + 1 + 5, timeline.count("<rect x=")  # + the grey one, the legend
assert page.count("<tr class='cmd'>") == 2 * SHOWN and f"{(COMMANDS - 2 * SHOWN) * 4} ack(s) not listed" in page
assert f"the first and the last {SHOWN} commands ({COMMANDS - 2 * SHOWN} command(s) between them left out)" in page
assert "<td>0</td><td>SET_RHO0</td>" in page and f"<td>{COMMANDS - 1}</td><td>SET_RHO0</td>" in page
assert len(page) < MAX_PAGE, len(page)
print(f"OK: 40 ids (32 plotted), {FLAPS} mode segments ({2 * SEGMENTS} drawn), {COMMANDS} commands "
      f"({2 * SHOWN} listed), page {len(page) / 1e6:.2f} MB")

# A long fleet track (--track, TRACK_ROWS rows of three followers): read as a stream too. The
# minimum inter-follower distance keeps a single-row close approach; each path is drawn through
# at most two samples per bucket.
TRACK_ROWS, DIP_ROW, DIP = 50_000, 31_337, 3.0
track = os.path.join(WORK, "track.csv")
d_all = []
with open(track, "w") as f:
    f.write("t,min_distance_m," + ",".join(f"{a}{k}" for k in (1, 2, 3) for a in "xyz") + "\n")
    for n in range(TRACK_ROWS):
        a = n * 0.1 / 5800 * 2 * math.pi
        d = DIP if n == DIP_ROW else 100 + 50 * math.sin(a)
        d_all.append(d)
        f.write(f"{n * 0.1!r},{d!r}," + ",".join(f"{500 * math.cos(a + ph)!r},{1000 * math.sin(a + ph)!r},"
                                                 f"{500 * math.sin(a + ph)!r}" for ph in (0, 2.1, 4.2)) + "\n")
out = os.path.join(WORK, "track.html")
p = subprocess.run([sys.executable, REPORT, os.path.join(WORK, "unbounded.csv"), "-o", out, "--track", track],
                   capture_output=True, text=True, timeout=120)
assert p.returncode == 0 and "Traceback" not in p.stderr, (p.returncode, p.stderr)
page = open(out).read()
svg = page.split("<title>Minimum inter-follower distance</title>", 1)[1].split("</svg>", 1)[0]
pts = re.findall(r"[ML](-?[\d.]+),(-?[\d.]+)", re.search(r'<path d="([^"]*)"', svg).group(1))
lo, hi = min(d_all), max(d_all)
y0, y1 = lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo)
X = ML + DIP_ROW * 0.1 / ((TRACK_ROWS - 1) * 0.1) * PW
Y = MT + PH - (DIP - y0) / (y1 - y0) * PH
assert (f"{X:.1f}", f"{Y:.1f}") in pts, (X, Y, max(pts, key=lambda q: float(q[1])))
for plane in ("y-z", "x-z"):
    svg = page.split(f"<title>Paths in the leader&#x27;s Hill frame, {plane} plane</title>", 1)[1].split("</svg>", 1)[0]
    paths = re.findall(r'<path d="([^"]*)"', svg)
    assert len(paths) == 3 and all(0 < len(re.findall(r"[ML]", d)) <= 2 * 1024 for d in paths), [len(d) for d in paths]
assert os.path.getsize(out) < MAX_PAGE, os.path.getsize(out)
print(f"OK: a track of {TRACK_ROWS} rows: the close approach of {DIP} m in the plot, page "
      f"{os.path.getsize(out) / 1e6:.2f} MB")

# Up to 1024 samples a series is drawn sample by sample, as before the summary: one point each.
for rows_n in (1000, 1024):
    path = os.path.join(WORK, f"exact_{rows_n}.csv")
    with open(path, "w") as f:
        f.write(HEADER + "\n")
        for n in range(rows_n):
            v = list(template)
            v[SEQ], v[T], v[E1] = str(n), repr(n * 0.01), repr(e1_of(n))
            f.write("TLM,0," + ",".join(v) + ",,\n")
    out = os.path.join(WORK, f"exact_{rows_n}.html")
    p = subprocess.run([sys.executable, REPORT, path, "-o", out], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    svg = open(out).read().split("<title>Constraint errors (log scale)</title>", 1)[1].split("</svg>", 1)[0]
    d = re.search(r'<path d="([^"]*)"', svg).group(1)
    assert len(re.findall(r"[ML]", d)) == rows_n, (rows_n, len(re.findall(r"[ML]", d)))
print("OK: recordings of up to 1024 samples drawn sample by sample")
