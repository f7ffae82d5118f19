#!/usr/bin/env python3
"""ground-report: turns a ground-console recording (CSV, --record) into one self-contained HTML
page with SVG plots: constraint errors e1..e4 (log scale), control force and torque, thruster
commands and the mode timeline, plus the event log and the command verification: per command,
what each follower acknowledged (stages) and its outcome.

usage: ground-report RECORDING.csv [-o report.html] [--title TEXT] [--track TRACK.csv]

With --track (the plant's fleet track, sim --track: t, min_distance_m, x1, y1, z1, x2, ...) the
report adds the followers' paths in the leader's Hill frame (y-z and x-z planes) and the minimum
inter-follower distance over time. A recording with several spacecraft (a fleet) gets one set of
plots per spacecraft.
Standard library only (csv, html, math).
"""
import argparse
import csv
import html
import math
import os
import sys

MODE_COLOURS = {"BOOT": "#999999", "STANDBY": "#4c78a8", "KEEP": "#54a24b", "RECONFIG": "#f58518",
                "SAFE": "#e45756"}


def dbc_mode_names(path):
    """Mode code -> name from the DBC's value table (VAL_ <id> Mode 0 "BOOT" 1 "STANDBY" ...),
    the coding the flight software's telemetry uses (fsw/interfaces/modes.hpp mirrors it)."""
    import re
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("VAL_ ") and " Mode " in line:
                return {int(c): n for c, n in re.findall(r'(\d+)\s+"([^"]*)"', line.split(" Mode ", 1)[1])}
    raise ValueError(f"{path}: no VAL_ table for the Mode signal")


def default_dbc():
    here = os.path.dirname(os.path.abspath(__file__))
    for p in (os.path.join(here, "formation.dbc"),
              os.path.join(here, "..", "..", "fsw", "interfaces", "can", "formation.dbc")):
        if os.path.exists(p):
            return p
    return os.path.join(here, "formation.dbc")


MODES = {}


def shown(s):
    """s with every character that is not shown as itself written as \\xHH, \\uHHHH or \\UHHHHHHHH:
    controls (ESC, CSI, OSC, BEL, C1, DEL, tab, line breaks), bidirectional and other format
    characters, separators other than the space, and the lone surrogates Python makes of bytes
    that are not UTF-8. As ground-console shows such text (console/text.hpp), so that nothing read
    from a recording, a file name or the DBC acts on a terminal or hides in the page."""
    s = str(s)
    if s.isprintable():
        return s
    out = []
    for c in s:
        o = ord(c)
        out.append(c if c.isprintable() else f"\\x{o:02X}" if o < 0x100 else f"\\u{o:04X}" if o < 0x10000
                   else f"\\U{o:08X}")
    return "".join(out)


def esc(s):
    """Text for the page: shown() and HTML-escaped (quotes too: safe inside attributes)."""
    return html.escape(shown(s))


def warn(message):
    print("ground-report: " + shown(message), file=sys.stderr)


PALETTE = ["#4c78a8", "#f58518", "#54a24b", "#e45756", "#72b7b2", "#b279a2", "#ff9da6", "#9d755d",
           "#bab0ac", "#eeca3b", "#1f77b4", "#8c564b"]
W, H = 900, 300
ML, MR, MT, MB = 80, 170, 30, 45


def nice_ticks(lo, hi, n=6):
    """At most n + 2 round tick values in [lo, hi]; bounded even where lo + step == lo."""
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return []
    if hi <= lo:
        hi = lo + 1.0
    span = hi - lo
    step = 10 ** math.floor(math.log10(span / n))
    for m in (1, 2, 5, 10):
        if span / (step * m) <= n:
            step *= m
            break
    start = math.ceil(lo / step) * step
    if start + step == start:  # the step is below the resolution of the values: ends only
        return [lo, hi]
    ticks = []
    for i in range(n + 2):
        v = start + i * step
        if v > hi + 1e-12 * span:
            break
        ticks.append(0.0 if abs(v) < 1e-12 * span else v)
    return ticks


def fmt(v):
    if v == 0:
        return "0"
    a = abs(v)
    if a >= 1e4 or a < 1e-3:
        return f"{v:.0e}"
    return f"{v:g}"


def plot(title, series, ylabel, xlabel="mission time t [s]", ylog=False, step=False):
    """series: list of (name, xs, ys). Returns an <svg> element as a string."""
    pts = [(x, y) for _, xs, ys in series for x, y in zip(xs, ys) if y is not None and math.isfinite(y)]
    if ylog:
        pts = [(x, y) for x, y in pts if y > 0]
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" '
           f'font-family="sans-serif" font-size="11"><title>{esc(title)}</title>',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{ML}" y="18" font-size="14" font-weight="bold">{esc(title)}</text>']
    if not pts:
        out.append(f'<text x="{W/2}" y="{H/2}" text-anchor="middle">no data</text></svg>')
        return "".join(out)
    x0, x1 = min(p[0] for p in pts), max(p[0] for p in pts)
    if x1 <= x0:
        x1 = x0 + 1
    if ylog:
        ly = [math.log10(p[1]) for p in pts]
        y0, y1 = math.floor(min(ly)), math.ceil(max(ly))
        if y1 <= y0:
            y1 = y0 + 1
    else:
        y0, y1 = min(p[1] for p in pts), max(p[1] for p in pts)
        if y1 <= y0:
            y0, y1 = y0 - 1, y1 + 1
        pad = 0.05 * (y1 - y0)
        y0, y1 = y0 - pad, y1 + pad
    pw, ph = W - ML - MR, H - MT - MB

    def sx(x):
        return ML + (x - x0) / (x1 - x0) * pw

    def sy(y):
        v = math.log10(y) if ylog else y
        return MT + ph - (v - y0) / (y1 - y0) * ph

    out.append(f'<rect x="{ML}" y="{MT}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>')
    for t in nice_ticks(x0, x1):
        X = sx(t)
        out.append(f'<line x1="{X:.1f}" y1="{MT}" x2="{X:.1f}" y2="{MT+ph}" stroke="#eee"/>'
                   f'<text x="{X:.1f}" y="{MT+ph+14}" text-anchor="middle">{fmt(t)}</text>')
    yt = [10.0 ** k for k in range(int(y0), int(y1) + 1)] if ylog else nice_ticks(y0, y1)
    for t in yt:
        Y = sy(t)
        out.append(f'<line x1="{ML}" y1="{Y:.1f}" x2="{ML+pw}" y2="{Y:.1f}" stroke="#eee"/>'
                   f'<text x="{ML-5}" y="{Y+4:.1f}" text-anchor="end">{fmt(t)}</text>')
    out.append(f'<text x="{ML+pw/2}" y="{H-8}" text-anchor="middle">{esc(xlabel)}</text>')
    out.append(f'<text transform="translate(14,{MT+ph/2}) rotate(-90)" text-anchor="middle">{esc(ylabel)}</text>')
    for i, (name, xs, ys) in enumerate(series):
        colour = PALETTE[i % len(PALETTE)]
        path = []
        prev = None
        for x, y in zip(xs, ys):
            if y is None or not math.isfinite(y) or (ylog and y <= 0):
                prev = None
                continue
            X, Y = sx(x), sy(y)
            if prev is None:
                path.append(f"M{X:.1f},{Y:.1f}")
            elif step:
                path.append(f"H{X:.1f}V{Y:.1f}")
            else:
                path.append(f"L{X:.1f},{Y:.1f}")
            prev = (X, Y)
        if path:
            out.append(f'<path d="{" ".join(path)}" fill="none" stroke="{colour}" stroke-width="1.4"/>')
        ly = MT + 12 + 14 * i
        out.append(f'<line x1="{ML+pw+10}" y1="{ly-4}" x2="{ML+pw+28}" y2="{ly-4}" stroke="{colour}" stroke-width="2"/>'
                   f'<text x="{ML+pw+32}" y="{ly}">{esc(name)}</text>')
    out.append("</svg>")
    return "".join(out)


def mode_timeline(ts, modes):
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="110" viewBox="0 0 {W} 110" '
           'font-family="sans-serif" font-size="11"><title>Mode timeline</title><rect width="100%" height="100%" fill="white"/>',
           f'<text x="{ML}" y="18" font-size="14" font-weight="bold">Mode timeline</text>']
    if not ts:
        return "".join(out) + "</svg>"
    x0, x1 = ts[0], ts[-1] if ts[-1] > ts[0] else ts[0] + 1
    pw = W - ML - MR

    def sx(x):
        return ML + (x - x0) / (x1 - x0) * pw

    start = 0
    for i in range(1, len(ts) + 1):
        if i == len(ts) or modes[i] != modes[start]:
            m = modes[start]
            X0, X1 = sx(ts[start]), sx(ts[i - 1] if i == len(ts) else ts[i])
            out.append(f'<rect x="{X0:.1f}" y="30" width="{max(1.0, X1 - X0):.1f}" height="40" '
                       f'fill="{MODE_COLOURS.get(MODES.get(m), "#000")}"><title>{esc(str(MODES.get(m, m)))}</title></rect>')
            if X1 - X0 > 50:
                out.append(f'<text x="{(X0+X1)/2:.1f}" y="54" text-anchor="middle" fill="white">{esc(str(MODES.get(m, m)))}</text>')
            start = i
    for t in nice_ticks(x0, x1):
        out.append(f'<text x="{sx(t):.1f}" y="86" text-anchor="middle">{fmt(t)}</text>')
    out.append(f'<text x="{ML+pw/2}" y="104" text-anchor="middle">mission time t [s]</text>')
    for i, name in enumerate(MODES[c] for c in sorted(MODES)):
        out.append(f'<rect x="{ML+pw+10}" y="{28+14*i}" width="12" height="10" fill="{MODE_COLOURS.get(name, "#000")}"/>'
                   f'<text x="{ML+pw+26}" y="{37+14*i}">{esc(name)}</text>')
    return "".join(out) + "</svg>"


def num(r, k):
    v = r.get(k, "")
    try:
        return float(v) if v != "" else None
    except ValueError:
        return None


# Bounds of what a recording may hold: a field longer than MAX_FIELD, a number beyond MAX_ABS or
# a mission time outside [0, MAX_T] is not something the console writes, so the row is skipped
# and reported (with its line number) instead of being plotted.
MAX_FIELD = 4096
MAX_ABS = 1e30
MAX_T = 1e10          # s, three centuries of mission time
MAX_SEQ = 2.0 ** 53   # sequence numbers and command ids are exact integers below this
MAX_SPACECRAFT_ID = 2.0 ** 32 - 1  # the IDL's unsigned long
MAX_FOLLOWERS = 32    # fsw::interfaces::kMaxFollowers (fsw/interfaces/fleet_size.hpp); a test checks they agree
MAX_LISTED = 50       # skipped rows listed one by one in the report (all are counted)
# The columns the report reads (the console writes them all, console/recorder.cpp).
REQUIRED = (["kind", "seq", "t", "mode", "e1", "e2", "e3_deg", "e4", "rho0", "severity", "text"]
            + [f"force_{c}" for c in "xyz"] + [f"torque_{c}" for c in "xyz"] + [f"thr{i}" for i in range(12)])


def _finite(v, lo=-MAX_ABS, hi=MAX_ABS):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) and lo <= x <= hi else None


def _check_tlm(r, numeric):
    for k in numeric:
        if r[k] == "" or _finite(r[k]) is None:
            return f"{k} = {r[k][:40]!r} is not a finite number within +/-{MAX_ABS:g}"
    if _finite(r["t"], 0.0, MAX_T) is None:
        return f"t = {r['t'][:40]!r} outside [0, {MAX_T:g}] s"
    seq = float(r["seq"])
    if seq != int(seq) or not 0 <= seq < MAX_SEQ:
        return f"seq = {r['seq'][:40]!r} is not a sequence number"
    mode = float(r["mode"])
    if mode != int(mode) or int(mode) not in MODES:
        return f"mode = {r['mode'][:40]!r} is not a mode code of the DBC"
    sc = r.get("spacecraft_id") or ""  # blank (or absent) in recordings of one follower
    if sc != "" and (_finite(sc, 0.0, MAX_SPACECRAFT_ID) is None or float(sc) != int(float(sc))):
        return f"spacecraft_id = {sc[:40]!r} is not a spacecraft id"
    return None


def _check_tail(r):
    seq = _finite(r.get("seq"), 0.0, MAX_SEQ)
    if seq is None or seq != int(seq):
        return f"seq = {str(r.get('seq'))[:40]!r} is not a sequence number or command id"
    if r.get("t", "") != "" and _finite(r["t"], 0.0, MAX_T) is None:
        return f"t = {r['t'][:40]!r} outside [0, {MAX_T:g}] s"
    sev = _finite(r.get("severity"), 0.0, 255.0)
    if sev is None or sev != int(sev):
        return f"severity = {str(r.get('severity'))[:40]!r} is not a small whole number"
    return None


def read_recording(path):
    """Returns (tlm, evt, ack, skipped, mid_row): valid rows of each kind, the (line, reason)
    of every row skipped, and whether the file ends part-way through a row (a console killed
    mid-write, or a full disk). Raises ValueError if it is not a ground-console recording."""
    csv.field_size_limit(MAX_FIELD)
    with open(path, "rb") as fb:
        fb.seek(0, os.SEEK_END)
        size = fb.tell()
        mid_row = False
        if size > 0:
            fb.seek(-1, os.SEEK_END)
            mid_row = fb.read(1) != b"\n"
    tlm, evt, ack, skipped = [], [], [], []
    with open(path, newline="", encoding="utf-8", errors="replace") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except (StopIteration, csv.Error):
            header = None
        if not header or header[0] != "kind":
            raise ValueError("not a ground-console recording")
        missing = [k for k in REQUIRED if k not in header]
        if missing or len(set(header)) != len(header):
            # the report reads each of these columns of every row: without one (or with one
            # twice) it cannot say what the row means
            raise ValueError("not a ground-console recording: " + (f"column {missing[0][:40]!r} missing" if missing
                             else "a column name repeated"))
        numeric = [k for k in header if k not in ("kind", "severity", "text")]
        while True:
            try:
                row = next(reader)
            except StopIteration:
                break
            except csv.Error as e:
                skipped.append((reader.line_num, f"unreadable: {e}"))
                continue
            line = reader.line_num
            if len(row) != len(header):
                skipped.append((line, f"{len(row)} fields, expected {len(header)}"))
                continue
            r = dict(zip(header, row))
            kind = r["kind"]
            why = _check_tlm(r, numeric) if kind == "TLM" else _check_tail(r) if kind in ("EVT", "ACK") else \
                f"unknown row kind {kind[:20]!r}"
            if why is not None:
                skipped.append((line, why))
            elif kind == "TLM":
                tlm.append(r)
            else:
                (evt if kind == "EVT" else ack).append(r)
    return tlm, evt, ack, skipped, mid_row


def read_track(path):
    """The fleet track CSV: (times, min distances, {follower id: (xs, ys, zs)}). Rows that are not
    all finite numbers are skipped; at most MAX_FOLLOWERS followers. Raises ValueError for a file the csv
    module cannot read (a field beyond MAX_FIELD, an unterminated quote, a NUL): a track is the
    plant's own output, so such a file is not a track and is skipped whole."""
    csv.field_size_limit(MAX_FIELD)
    with open(path, newline="", encoding="utf-8", errors="replace") as f:
        rows = csv.reader(f)
        try:
            return _track_rows(rows)
        except csv.Error as e:
            raise ValueError(f"unreadable at line {rows.line_num}: {e}") from None


def _track_rows(rows):
    header = next(rows, None)
    if not header or header[:2] != ["t", "min_distance_m"] or (len(header) - 2) % 3 != 0:
        raise ValueError("not a fleet track (header t,min_distance_m,x1,y1,z1,...)")
    n = min((len(header) - 2) // 3, MAX_FOLLOWERS)
    ts, dmin, paths = [], [], {k: ([], [], []) for k in range(1, n + 1)}
    for row in rows:
        try:
            v = [float(c) for c in row[:2 + 3 * n]]
        except ValueError:
            continue
        if len(v) != 2 + 3 * n or not all(math.isfinite(x) and abs(x) < MAX_ABS for x in v):
            continue
        ts.append(v[0])
        dmin.append(v[1] if v[1] >= 0 else None)  # -1: a single follower has no pair
        for k in range(1, n + 1):
            for axis in range(3):
                paths[k][axis].append(v[2 + 3 * (k - 1) + axis])
    return ts, dmin, paths


def track_figures(path):
    ts, dmin, paths = read_track(path)
    yz = [(f"follower {k}", p[1], p[2]) for k, p in paths.items()]
    xz = [(f"follower {k}", p[0], p[2]) for k, p in paths.items()]
    return [
        ("Followers in the leader's Hill frame (y-z)", plot("Paths in the leader's Hill frame, y-z plane", yz, "z [m]",
                                                            xlabel="y (along-track) [m]")),
        ("Followers in the leader's Hill frame (x-z)", plot("Paths in the leader's Hill frame, x-z plane", xz, "z [m]",
                                                            xlabel="x (radial) [m]")),
        ("Minimum inter-follower distance", plot("Minimum inter-follower distance", [("min d [m]", ts, dmin)], "m")),
    ]


# The stages after which a follower's verification of a command is over (fsw/interfaces/
# telecommand.hpp, Stage); an ACK row's text is "<KIND> <STAGE>[: <reason>]" (console/recorder.cpp).
FINAL_STAGES = ("REJECTED", "EXECUTED", "FAILED", "TIMED_OUT")
NO_SPACECRAFT = "?"  # an ack row without a spacecraft id (recordings made before acks carried it)


def _spacecraft(r):
    """The row's spacecraft id as text, or NO_SPACECRAFT when the row has none (blank or absent)."""
    sc = _finite(r.get("spacecraft_id"), 0.0, MAX_SPACECRAFT_ID)
    return NO_SPACECRAFT if sc is None or sc != int(sc) else str(int(sc))


def command_legs(ack):
    """ACK rows -> [(command id, kind, [(spacecraft, [stages], reason, outcome)])], commands in the
    order of their first ack, followers by id. outcome: the follower's final stage (the console
    records one per follower), None if it sent none; under NO_SPACECRAFT, where several
    followers' stages may be merged, every final stage as it arrived, comma-separated."""
    cmds = {}
    for r in ack:
        kind, _, rest = r["text"].partition(" ")
        stage, _, reason = rest.partition(": ")
        cmd = cmds.setdefault(int(float(r["seq"])), {"kind": kind, "legs": {}})
        leg = cmd["legs"].setdefault(_spacecraft(r), ([], []))
        leg[0].append(stage)
        if stage in FINAL_STAGES:
            leg[1].append((stage, reason))

    def entry(sc, stages, finals):
        reasons = "; ".join(dict.fromkeys(why for _, why in finals if why))
        return sc, stages, reasons, ", ".join(st for st, _ in finals) or None

    order = lambda sc: (sc == NO_SPACECRAFT, int(sc) if sc != NO_SPACECRAFT else 0)
    return [(cid, c["kind"], [entry(sc, *c["legs"][sc]) for sc in sorted(c["legs"], key=order)])
            for cid, c in cmds.items()]


def outcome_summary(legs):
    """'EXECUTED by sc 1, 3; REJECTED by sc 2 (argument out of range)': each outcome once, with
    the followers that reached it, outcomes in the order of their lowest follower id; followers
    with no final stage recorded are 'no final stage by sc K'."""
    groups = {}
    for sc, _, reason, outcome in legs:
        key = (outcome or "no final stage", reason)
        groups.setdefault(key, []).append(sc)
    parts = []
    for (outcome, reason), scs in groups.items():  # legs come by follower id
        who = "sc " + ", ".join(scs) if scs != [NO_SPACECRAFT] else "spacecraft not recorded"
        parts.append(f"{outcome} by {who}" + (f" ({reason})" if reason else ""))
    return "; ".join(parts)


def commands_html(ack):
    """The command-verification table: per command the outcome of each follower, then one row per
    follower with the stages it acknowledged. A recording whose acks carry no spacecraft id says so."""
    cmds = command_legs(ack)
    parts = ["<h2>Command verification</h2>"]
    if any(sc == NO_SPACECRAFT for _, _, legs in cmds for sc, *_ in legs):
        parts.append("<p class='sev2'><b>Some acks in this recording carry no spacecraft id</b> (a recording made "
                     "before the console recorded it): their stages are listed under spacecraft "
                     f"'{NO_SPACECRAFT}', and for a command sent to several followers they cannot be told "
                     "apart.</p>")
    parts.append("<table><tr><th>command id</th><th>kind</th><th>spacecraft</th><th>stages</th><th>outcome</th>"
                 "<th>reason</th></tr>")
    for cid, kind, legs in cmds:
        parts.append(f"<tr class='cmd'><td>{cid}</td><td>{esc(kind)}</td><td colspan='4'>"
                     f"<b>{esc(outcome_summary(legs))}</b></td></tr>")
        for sc, stages, reason, outcome in legs:
            cls = "" if outcome in (None, "EXECUTED") else " class='sev3'"
            parts.append(f"<tr{cls}><td>{cid}</td><td>{esc(kind)}</td><td>{esc(sc)}</td>"
                         f"<td>{esc(' > '.join(stages))}</td><td>{esc(outcome or 'no final stage')}</td>"
                         f"<td>{esc(reason)}</td></tr>")
    parts.append("</table>")
    return "".join(parts), sum(sc == NO_SPACECRAFT for _, _, legs in cmds for sc, *_ in legs)


def skipped_html(skipped, mid_row):
    if not skipped and not mid_row:
        return ""
    parts = ["<h2>Rows not used</h2>"]
    if mid_row:
        parts.append("<p class='sev3'><b>The recording ends part-way through a row</b> (the console was stopped "
                     "mid-write or its disk was full): that row is not shown.</p>")
    if skipped:
        parts.append(f"<p>{len(skipped)} row(s) skipped; the first {min(len(skipped), MAX_LISTED)}:</p>"
                     "<table><tr><th>line</th><th>reason</th></tr>")
        for line, why in skipped[:MAX_LISTED]:
            parts.append(f"<tr><td>{line}</td><td>{esc(why)}</td></tr>")
        parts.append("</table>")
    return "".join(parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("recording")
    ap.add_argument("-o", "--output", default="report.html")
    ap.add_argument("--title", default=None)
    ap.add_argument("--dbc", default=default_dbc(), help="the CAN DBC whose Mode value table names the modes")
    ap.add_argument("--track", default=None, help="the plant's fleet track CSV (sim --track)")
    a = ap.parse_args()
    # The page must not replace what it is made from: a recording cannot be made again.
    for name, path in (("recording", a.recording), ("track", a.track)):
        if path and os.path.exists(path) and os.path.exists(a.output) and os.path.samefile(path, a.output):
            warn(f"-o {a.output}: is an input of the report (the {name}): give another name")
            return 2
    try:
        MODES.update(dbc_mode_names(a.dbc))
    except (OSError, ValueError) as e:
        warn(f"mode names: {e}")
        return 2
    try:
        tlm, evt, ack, skipped, mid_row = read_recording(a.recording)
    except (OSError, ValueError) as e:
        warn(f"{a.recording}: {e}")
        return 2
    for line, why in skipped[:MAX_LISTED]:
        warn(f"{a.recording}:{line}: row skipped: {why}")
    if len(skipped) > MAX_LISTED:
        warn(f"{a.recording}: {len(skipped) - MAX_LISTED} more rows skipped")
    if mid_row:
        warn(f"{a.recording}: the recording ends part-way through a row")
    if not tlm:
        warn(f"{a.recording}: no telemetry rows")
        return 1
    # A fleet recording: the detailed plots are the first spacecraft's, and every follower gets
    # its line in the per-follower plots.
    ids = sorted({int(num(r, "spacecraft_id")) for r in tlm if num(r, "spacecraft_id") is not None})
    by_id = {i: [r for r in tlm if num(r, "spacecraft_id") == i] for i in ids}
    samples_read = f"{len(tlm)} samples" + (f" of {len(ids)} spacecraft" if len(ids) > 1 else "")
    if len(ids) > 1:
        tlm = by_id[ids[0]]
    t = [num(r, "t") for r in tlm]

    def col(k, scale=1.0):
        return [None if num(r, k) is None else num(r, k) * scale for r in tlm]

    def absol(k):
        return [None if v is None else abs(v) for v in col(k)]

    figs = [
        ("Constraint errors", plot("Constraint errors (log scale)",
                                   [("|e1| [m]", t, absol("e1")), ("|e2| [m]", t, absol("e2")),
                                    ("|e3| [deg]", t, absol("e3_deg")), ("|e4|", t, absol("e4"))],
                                   "absolute error", ylog=True)),
        ("Control force", plot("Control force (ECI)", [(f"F{c} [N]", t, col("force_" + c)) for c in "xyz"], "N")),
        ("Control torque", plot("Control torque (body)", [(f"T{c} [N m]", t, col("torque_" + c)) for c in "xyz"], "N m")),
        ("Thruster commands", plot("Thruster commands", [(f"thr{i} [mN]", t, col(f"thr{i}")) for i in range(12)], "mN", step=True)),
        ("Radius", plot("PCO radius in use", [("rho0 [m]", t, col("rho0"))], "m", step=True)),
    ]
    if len(ids) > 1:
        def series(key, name, fn=abs):
            return [(f"sc {i} {name}", [num(r, "t") for r in rows],
                     [None if num(r, key) is None else fn(num(r, key)) for r in rows]) for i, rows in by_id.items()]

        def force(r):
            f = [num(r, "force_" + c) for c in "xyz"]
            return None if None in f else math.sqrt(sum(v * v for v in f))

        figs += [
            ("Fleet: |e1| per follower", plot("|e1| per follower (log scale)", series("e1", "[m]"), "m", ylog=True)),
            ("Fleet: |e2| per follower", plot("|e2| per follower (log scale)", series("e2", "[m]"), "m", ylog=True)),
            ("Fleet: e3 per follower", plot("e3 per follower (log scale)", series("e3_deg", "[deg]"), "deg", ylog=True)),
            ("Fleet: control force per follower", plot("|F| per follower", [
                (f"sc {i} |F| [N]", [num(r, "t") for r in rows], [force(r) for r in rows]) for i, rows in by_id.items()],
                "N")),
        ]
    if a.track and os.path.exists(a.track):
        try:
            figs += track_figures(a.track)
        except (OSError, ValueError) as e:  # read_track turns a csv.Error into a ValueError
            warn(f"{a.track}: track skipped: {e}")
            figs.append(("Fleet track", f"<p>The track {esc(a.track)} was skipped: "
                                        f"{esc(str(e)[:300])}</p>"))
    modes = [int(num(r, "mode")) for r in tlm]
    title = a.title or f"Formation run report: {os.path.basename(a.recording)}"
    seqs = [num(r, "seq") for r in tlm]
    lost = int(seqs[-1] - seqs[0] + 1 - len(seqs)) if len(seqs) > 1 else 0
    last = tlm[-1]
    # No script, no fetch: the page is text and inline SVG (a defence behind the escaping).
    parts = ["<!DOCTYPE html><html><head><meta charset='utf-8'>",
             "<meta http-equiv='Content-Security-Policy' content=\"default-src 'none'; style-src 'unsafe-inline'\">",
             f"<title>{esc(title)}</title>",
             "<style>body{font-family:sans-serif;margin:20px;max-width:1100px}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:3px 8px;font-size:12px}th{background:#f4f4f4}"
             ".sev3,.sev4{color:#c00}.sev2{color:#b60}</style></head><body>",
             f"<h1>{esc(title)}</h1>",
             "<table><tr><th>samples</th><th>lost</th><th>mission time</th><th>final mode</th>"
             "<th>final e1 [m]</th><th>final e2 [m]</th><th>final e3 [deg]</th><th>final rho0 [m]</th></tr>",
             f"<tr><td>{len(tlm)}</td><td>{lost}</td><td>{t[0]:.1f} .. {t[-1]:.1f} s</td>"
             f"<td>{esc(MODES.get(modes[-1], modes[-1]))}</td><td>{num(last,'e1'):.4g}</td><td>{num(last,'e2'):.4g}</td>"
             f"<td>{num(last,'e3_deg'):.4g}</td><td>{num(last,'rho0'):.1f}</td></tr></table>"]
    parts.append(skipped_html(skipped, mid_row))
    for name, svg in figs:
        parts.append(f"<h2>{esc(name)}</h2>{svg}")
    parts.append(f"<h2>Mode timeline</h2>{mode_timeline(t, modes)}")
    parts.append("<h2>Events</h2><table><tr><th>t [s]</th><th>spacecraft</th><th>severity</th><th>text</th></tr>")
    for r in evt:
        sev = int(num(r, "severity"))
        sc = _spacecraft(r)  # blank in older recordings
        sc = "" if sc == NO_SPACECRAFT else sc
        parts.append(f"<tr class='sev{sev}'><td>{num(r, 't') or 0:.1f}</td><td>{sc}</td><td>{sev}</td>"
                     f"<td>{esc(r['text'])}</td></tr>")
    link = [(k, num(last, k)) for k in ("commands_rejected", "commands_reader_full", "crl_reloads")]
    if any(v is not None for _, v in link):  # older recordings lack some of these columns
        parts.append("</table><h2>Ground link</h2><table><tr>" + "".join(f"<th>{k}</th>" for k, _ in link) + "</tr><tr>"
                     + "".join(f"<td>{'' if v is None else int(v)}</td>" for _, v in link) + "</tr>")
    cmd_table, unattributed = commands_html(ack)
    if unattributed:
        warn(f"{a.recording}: {unattributed} command leg(s) from acks without a spacecraft id "
             "(an older recording): listed under spacecraft '?'")
    parts.append("</table>" + cmd_table + "</body></html>\n")
    with open(a.output, "w") as f:
        f.write("\n".join(parts))
    note = f", {len(skipped)} rows skipped" if skipped else ""
    note += ", recording ends mid-row" if mid_row else ""
    print("ground-report: " + shown(f"{samples_read}, {len(evt)} events{note} -> {a.output}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
