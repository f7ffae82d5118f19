#!/usr/bin/env python3
"""Ground-link security, end to end, with real DDS participants (ctest runs each scenario in a
fresh network namespace with the loopback-only Cyclone configuration, run_in_netns.sh):

  transport  DDS Security (make-credentials): a participant without credentials gets no
             telemetry sample and its command (even correctly signed) never reaches the flight
             side; participants with an expired or a revoked certificate neither; a viewer reads
             telemetry but cannot create a command writer; an operator commands.
  replay     transport security off, telecommand authentication on: a valid command executes;
             a forged one (wrong MAC), one under an unknown key, a replay of a captured valid
             command, an old sequence number, and the replay after a restart of the flight side
             are each rejected with their reason; RETIRE_KEY retires a key.
  flood      a bounded flood of forged commands while an operator's signed command goes
             through and is executed; every rejection is counted.
  flood_memory  bounded DDS resources: floods of forged commands with fresh command ids and
             with fresh spacecraft ids leave the flight side's resident memory within a bound;
             a valid command before the floods keeps its ack history, one after them executes.
  revocation a console commands; its certificate is revoked (make-credentials --revoke) while
             the flight side runs: the flight side sees the new CRL, recreates its participant
             (counted, an event), the revoked console's next command never reaches it, and
             another operator's still does.
  console_revocation  a console watches its CRL: fsw1 is revoked in the console's CRL only
             (each fsw keeps its own copy of the old one); the console reopens its link
             (counted, a log line), fsw1's telemetry stops within a bound and never comes back,
             fsw2's goes on.
  partition_refused  fsw1's credentials may create telemetry, events and acks writers in
             DDS partition spacecraft-1 only: in spacecraft-2 (or the default partition, or
             spacecraft-*) DDS Security refuses them (NOT_ALLOWED_BY_SECURITY).
  partition_impersonation  a participant with fsw1's credentials writes, in its own
             partition, samples claiming spacecraft 2: the console (fleet 1-2) refuses and counts
             each one, and has no data for spacecraft 2.
  partition_insecure  the same without DDS Security (anyone may write anywhere): the console's
             partition/id check still refuses and counts them.
  fail_closed  secure mode without a usable DDS Security configuration (no <Security>, one only
             in a comment, a missing CRL or key, a plugin that does not load): fsw and console
             refuse to start, naming what is missing, before any thread or participant exists;
             with the complete configuration, or an explicit opt-out, they start.

The flight side is ground-test-source: the fsw's DDS bridge and authenticator (the same code
and the same options as fsw --ground) driven by a stand-in executive.
usage: security_scenarios.py --bin BUILD/bin --idl IDL --work DIR SCENARIO
"""
import argparse
import csv
import json
import os
import shutil
import signal
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
MAKE_CREDENTIALS = os.path.join(ROOT, "ground", "security", "make-credentials")


sys.path.insert(0, HERE)
from ground_scenarios import check, fail, partition, wait  # noqa: E402  (the ground scenarios' own helpers)


# A Python DDS participant (cyclonedds, types generated from the IDL). argv: pygen dir, JSON
# job. Prints one JSON line with what it saw. Signs with the canonical encoding of
# fsw/security/command_auth.hpp (independently written here).
PARTICIPANT = r'''
import hmac, hashlib, json, struct, sys, time
sys.path.insert(0, sys.argv[1])
job = json.loads(sys.argv[2])
out = {"created": False, "telemetry": 0, "writer": False, "sent": 0, "acks": [], "captured": [], "last": None}
def done():
    print(json.dumps(out), flush=True)
    sys.exit(0)
try:
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.sub import DataReader
    from cyclonedds.qos import Policy, Qos
    from cyclonedds.topic import Topic
    from formation.ground import Telemetry, Telecommand, CommandAck
    dp = DomainParticipant()
    out["created"] = True
except Exception as e:
    out["error"] = str(e)
    done()

def canonical(c):
    args = list(c["args"]) + [0.0] * (6 - len(c["args"]))
    bits = [struct.unpack(">Q", struct.pack(">d", a))[0] for a in args]
    return struct.pack(">4sIQB6QIQ", b"FTC1", c["spacecraft_id"], c["cmd_id"], c["kind"], *bits, c["key_id"], c["seq"])

def wire(c, mac=None):
    if mac is None:
        mac = list(hmac.new(bytes.fromhex(c["key"]), canonical(c), hashlib.sha256).digest()) if c.get("key") else [0] * 32
    args = list(c["args"]) + [0.0] * (6 - len(c["args"]))
    return Telecommand(spacecraft_id=c["spacecraft_id"], cmd_id=c["cmd_id"], kind=c["kind"], args=args,
                       origin=c.get("origin", "python"), key_id=c["key_id"], seq=c["seq"], mac=mac)

readers = {}
try:
    from cyclonedds.sub import Subscriber
    sub = Subscriber(dp, qos=Qos(Policy.Partition([job["partition"]])))  # the flight side's telemetry and acks
    readers["tlm"] = DataReader(sub, Topic(dp, "formation/telemetry", Telemetry),
                                qos=Qos(Policy.Reliability.BestEffort, Policy.History.KeepLast(64)))
    readers["ack"] = DataReader(sub, Topic(dp, "formation/acks", CommandAck),
                                qos=Qos(Policy.Reliability.Reliable(0), Policy.Durability.TransientLocal,
                                        Policy.History.KeepLast(8)))
    if job.get("capture"):
        readers["cmd"] = DataReader(dp, Topic(dp, "formation/commands", Telecommand),
                                    qos=Qos(Policy.Reliability.Reliable(0), Policy.History.KeepLast(16)))
except Exception as e:
    out["reader_error"] = str(e)
writer = None
matched = [0]
from cyclonedds.core import Listener
class Matched(Listener):
    def on_publication_matched(self, writer, status):
        matched[0] = status.current_count
if job.get("write", True):
    try:
        writer = DataWriter(dp, Topic(dp, "formation/commands", Telecommand),
                            qos=Qos(Policy.Reliability.Reliable(0), Policy.History.KeepLast(16)), listener=Matched())
        out["writer"] = True
    except Exception as e:
        out["writer_error"] = str(e)

def pump():
    if "tlm" in readers:
        for s in readers["tlm"].take(N=64):
            if type(s).__name__ == "InvalidSample":
                continue
            out["telemetry"] += 1
            out["last"] = {k: getattr(s, k) for k in ("seq", "rho0", "link_insecure", "auth_bad_mac", "auth_replay",
                                                       "auth_old_sequence", "auth_unknown_key", "auth_unauthenticated",
                                                       "auth_other", "commands_queue_full", "commands_rejected",
                                                       "commands_reader_full", "crl_reloads")}
    if "ack" in readers:
        for a in readers["ack"].take(N=256):
            if type(a).__name__ == "InvalidSample":
                continue
            out["acks"].append([a.cmd_id, a.stage, a.text, time.time()])
    if "cmd" in readers:
        for c in readers["cmd"].take(N=16):
            if type(c).__name__ == "InvalidSample":
                continue
            out["captured"].append({"spacecraft_id": c.spacecraft_id, "cmd_id": c.cmd_id, "kind": c.kind,
                                    "args": list(c.args), "key_id": c.key_id, "seq": c.seq, "mac": list(c.mac),
                                    "origin": c.origin})

end = time.time() + job.get("wait", 2.0)
while time.time() < end:
    pump()
    if job.get("until_telemetry") and out["telemetry"] > 0:
        break
    if job.get("until_captured") and out["captured"]:
        break
    time.sleep(0.02)
# Commands written before the flight's reader is matched would be lost (volatile): wait for it
# (a participant the flight side refuses never gets matched; then it writes anyway).
end = time.time() + job.get("match_timeout", 10.0)
while writer is not None and matched[0] == 0 and time.time() < end:
    pump()
    time.sleep(0.02)
out["matched"] = matched[0]
for step in job.get("send", []):
    if step.get("sleep"):
        t_end = time.time() + step["sleep"]
        while time.time() < t_end:
            pump()
            time.sleep(0.02)
        continue
    if writer is None:
        break
    n = step.get("repeat", 1)
    for i in range(n):
        c = dict(step["cmd"])
        c["cmd_id"] = c["cmd_id"] + (i if n > 1 else 0)
        if step.get("forge"):
            c["seq"] = c["seq"] + i
        writer.write(wire(c, step.get("mac")))
        out["sent"] += 1
        if "t_first_send" not in out:
            out["t_first_send"] = time.time()
            print("SENDING", flush=True)
        out["t_last_send"] = time.time()
end = time.time() + job.get("linger", 2.0)
while time.time() < end:
    pump()
    time.sleep(0.02)
done()
'''


# A participant with some fsw's credentials (or none) that tries writers of telemetry, events
# and acks in given partitions (job["attempts"]: each one's DDS return code, 0 if created), then,
# in job["partition"], waits for the console's readers and writes job["write"] telemetry samples,
# events and acks that claim spacecraft job["claim"]. argv: pygen dir, JSON job; prints one JSON line.
IMPOSTOR = r"""
import json, sys, time
sys.path.insert(0, sys.argv[1])
job = json.loads(sys.argv[2])
from cyclonedds.core import DDSException, Listener
from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter, Publisher
from cyclonedds.qos import Policy, Qos
from cyclonedds.topic import Topic
from formation.ground import Telemetry, Event, CommandAck
dp = DomainParticipant()
types = {"telemetry": Telemetry, "events": Event, "acks": CommandAck}
topics = {k: Topic(dp, "formation/" + k, t) for k, t in types.items()}
qos = {"telemetry": Qos(Policy.Reliability.BestEffort),
       "events": Qos(Policy.Reliability.Reliable(0), Policy.Durability.TransientLocal, Policy.History.KeepLast(64)),
       "acks": Qos(Policy.Reliability.Reliable(0), Policy.Durability.TransientLocal, Policy.History.KeepLast(8))}
out = {"attempts": [], "not_allowed_code": DDSException.DDS_RETCODE_NOT_ALLOWED_BY_SECURITY, "matched": {}, "written": 0}

def writer(partitions, name, listener=None):
    # partitions None: no partition QoS at all (the default partition)
    pub = dp if partitions is None else Publisher(dp, qos=Qos(Policy.Partition(partitions)))
    return DataWriter(pub, topics[name], qos=qos[name], listener=listener)

for a in job.get("attempts", []):
    try:
        writer(a["partitions"], a["topic"])
        code = 0
    except DDSException as e:
        code = e.code
    out["attempts"].append({"partitions": a["partitions"], "topic": a["topic"], "code": code})

def counting(name):
    class Matched(Listener):
        def on_publication_matched(self, w, status):
            out["matched"][name] = status.current_count
    return Matched()

def blank(t):
    arrays = {"force_eci": 3, "torque_body": 3, "separation": 3, "thrust_n": 12}
    return t(**{k: ("" if k == "text" else [0.0] * arrays[k] if k in arrays else 0) for k in t.__annotations__})

n = job.get("write", 0)
if n:
    ws = {k: writer([job["partition"]], k, counting(k)) for k in types}
    end = time.time() + 20
    while time.time() < end and not all(out["matched"].get(k, 0) > 0 for k in ws):
        time.sleep(0.05)
    time.sleep(0.5)
    for i in range(n):
        t = blank(Telemetry)
        t.spacecraft_id, t.seq, t.e1, t.mode = job["claim"], 1000 + i, 4242.0, 2
        ws["telemetry"].write(t)
        ev = blank(Event)
        ev.spacecraft_id, ev.seq, ev.severity, ev.text = job["claim"], i, 4, "impostor event"
        ws["events"].write(ev)
        a = blank(CommandAck)
        a.spacecraft_id, a.lane, a.cmd_id, a.stage, a.text = job["claim"], i, 5000 + i, 3, "impostor ack"
        ws["acks"].write(a)
        out["written"] += 1
        time.sleep(0.02)
    time.sleep(job.get("linger", 2.0))
print(json.dumps(out), flush=True)
"""


class Env:
    def __init__(self, a):
        self.bin, self.idl, self.work = a.bin, a.idl, a.work
        if os.path.isdir(self.work):
            shutil.rmtree(self.work)
        os.makedirs(self.work)
        self.loopback = os.environ["CYCLONEDDS_URI"]
        self.pygen = self.python_types()
        # Credentials outside the repository (the build tree is inside it).
        self.creds = os.path.join(tempfile.mkdtemp(prefix="fsw-sec-test-"), "creds")

    def path(self, name):
        return os.path.join(self.work, name)

    def python_types(self):
        idlc = shutil.which("idlc")
        check(idlc is not None, "idlc installed")
        plugin = subprocess.run([sys.executable, "-m", "cyclonedds.__idlc__"], capture_output=True,
                                text=True).stdout.strip()
        gen = self.path("pygen")
        os.makedirs(gen)
        r = subprocess.run([idlc, "-l", plugin, self.idl], cwd=gen, capture_output=True, text=True)
        check(r.returncode == 0, "Python types generated from the IDL " + r.stderr[-300:])
        return gen

    def uri(self, who):
        return self.loopback if who is None else f"{self.loopback},file://{self.creds}/{who}/cyclonedds.xml"

    def source(self, who, *args, summary="source.json"):
        env = dict(os.environ, CYCLONEDDS_URI=self.uri(who))
        # Without credentials the transport is unprotected on purpose (replay, rotation, flood):
        # an explicit opt-out, since a secure link refuses to start without DDS Security.
        opt_out = ["--insecure-transport"] if who is None else []
        cmd = [os.path.join(self.bin, "ground-test-source"), "--summary", self.path(summary)] + opt_out + list(args)
        return subprocess.Popen(cmd, env=env, stderr=open(self.path(summary + ".log"), "w"))

    def console(self, who, *args, name="console"):
        env = dict(os.environ, CYCLONEDDS_URI=self.uri(who))
        opt_out = ["--insecure-transport"] if who is None else []
        cmd = [os.path.join(self.bin, "ground-console"), "--headless", "--summary", self.path(name + ".json")] + \
            opt_out + list(args)
        return subprocess.Popen(cmd, env=env, stdout=open(self.path(name + ".out"), "w"), stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL)

    def participant(self, who, job):
        job = dict(job, partition=job.get("partition", partition(1)))  # spacecraft 1 (ground-test-source)
        env = dict(os.environ, CYCLONEDDS_URI=self.uri(who))
        return subprocess.Popen([sys.executable, "-c", PARTICIPANT, self.pygen, json.dumps(job)], env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)

    def load(self, name):
        with open(self.path(name)) as f:
            return json.load(f)

    def impostor(self, who, job):
        env = dict(os.environ, CYCLONEDDS_URI=self.uri(who))
        return subprocess.Popen([sys.executable, "-c", IMPOSTOR, self.pygen, json.dumps(job)], env=env,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def last_json(p, what, timeout):
    """The last JSON line a participant process printed (it must finish within timeout)."""
    try:
        so, se = p.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        p.kill()
        fail(f"{what} did not finish")
    lines = [x for x in so.splitlines() if x.startswith("{")]
    if not lines:
        fail(f"{what} printed nothing: {se[-800:]}")
    return json.loads(lines[-1])


def result(p, what, timeout=60):
    r = last_json(p, what, timeout)
    print(f"{what}: created={r['created']} telemetry={r['telemetry']} writer={r['writer']} sent={r['sent']} "
          f"acks={len(r['acks'])} {r.get('error', '')}{r.get('writer_error', '')}")
    return r


def stop(p, what):
    """Ends the flight side (SIGINT: it drains, stops the bridge and writes its summary)."""
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    wait(p, 30, what)


def read_key(path):
    for line in open(path):
        if line.strip() and not line.startswith("#"):
            kid, key = line.split()
            return int(kid), key
    fail(f"no key in {path}")


def cmd(key_id, key, seq, cmd_id, rho0=1500.0, kind=2):
    return {"spacecraft_id": 1, "cmd_id": cmd_id, "kind": kind, "args": [rho0], "key_id": key_id, "seq": seq, "key": key}


def stages(acks, cmd_id):
    return [(a[1], a[2]) for a in acks if a[0] == cmd_id]


def scenario_transport(e):
    mc = lambda *a: subprocess.run([MAKE_CREDENTIALS, e.creds] + list(a), check=True, capture_output=True, text=True)
    mc()
    mc("--add", "expired", "--role", "operator", "--expired")
    mc("--add", "revoked", "--role", "operator")
    mc("--revoke", "revoked")
    # The revoked participant again, but its own configuration without the CRL (so that it
    # starts): the flight side's CRL must refuse it in the handshake.
    os.makedirs(os.path.join(e.creds, "revoked-nocrl"))
    with open(os.path.join(e.creds, "revoked", "cyclonedds.xml")) as f:
        xml = "".join(line for line in f if "<CRL>" not in line)
    with open(os.path.join(e.creds, "revoked-nocrl", "cyclonedds.xml"), "w") as f:
        f.write(xml)
    # Control: a valid operator configured the same way (no CRL of its own) is admitted, so the
    # refusal above is the flight side's CRL at work.
    mc("--add", "control", "--role", "operator")
    with open(os.path.join(e.creds, "control", "cyclonedds.xml")) as f:
        xml = "".join(line for line in f if "<CRL>" not in line)
    with open(os.path.join(e.creds, "control", "cyclonedds.xml"), "w") as f:
        f.write(xml)
    control = e.participant("control", {"write": False, "wait": 20.0, "until_telemetry": True, "linger": 0.0})
    kid, key = read_key(os.path.join(e.creds, "operator", "command.key"))
    src = e.source("fsw1", "--rate", "20", "--duration", "120", "--initial-error", "0",
                   "--command-keys", os.path.join(e.creds, "command_keys"), "--auth-state", e.path("auth.state"),
                   "--auth-state-init")
    time.sleep(0.5)
    seq0 = int(time.time() * 1e6)
    # Each intruder sends a correctly signed SET_RHO0 9000 (so only the transport can stop it).
    intruder_job = lambda seq, cid: {"wait": 3.0, "linger": 3.0, "match_timeout": 1.0,
                                     "send": [{"cmd": cmd(kid, key, seq, cid, rho0=9000.0)}]}
    intruders = {w: e.participant(w, intruder_job(seq0 + i, 900 + i))
                 for i, w in enumerate([None, "expired", "revoked", "revoked-nocrl"])}
    viewer_py = e.participant("viewer", {"wait": 20.0, "until_telemetry": True, "linger": 1.0, "match_timeout": 1.0, "send": [{"cmd": cmd(kid, key, seq0 + 10, 910, 9000.0)}]})
    viewer = e.console("viewer", "--duration", "12", "--command-key", os.path.join(e.creds, "operator", "command.key"),
                       "--at", "1 rho0 1700", name="viewer")
    operator = e.console("operator", "--duration", "12", "--command-key", os.path.join(e.creds, "operator", "command.key"),
                         "--at", "1.5 rho0 1500", name="operator")
    res = {w if w else "uncredentialed": result(p, f"participant {w or 'without credentials'}")
           for w, p in intruders.items()}
    vpy = result(viewer_py, "viewer (Python)")
    ctl = result(control, "control operator without CRL")
    wait(operator, 40, "operator console")
    wait(viewer, 40, "viewer console")
    stop(src, "flight side")
    s = e.load("source.json")
    op = e.load("operator.json")
    vw = e.load("viewer.json")
    print(json.dumps({k: s[k] for k in s if "command" in k or "auth" in k}))
    for w, r in res.items():
        check(r["telemetry"] == 0, f"{w}: no telemetry sample ({r.get('error', 'participant created')})")
        check(not any(a[0] >= 900 for a in r["acks"]), f"{w}: no acknowledgement of its command")
    for w in ("uncredentialed", "revoked-nocrl"):
        check(res[w]["matched"] == 0, f"{w}: its command writer was never matched with the flight's reader")
    check(res["uncredentialed"]["created"] and res["uncredentialed"]["sent"] == 1,
          "the participant without credentials did write its command")
    check(not res["expired"]["created"] and not res["revoked"]["created"],
          "expired and revoked certificates: Cyclone refuses to create the participant")
    check(res["revoked-nocrl"]["created"] and res["revoked-nocrl"]["sent"] == 1,
          "the revoked certificate without its own CRL check starts and writes its command")
    check(ctl["telemetry"] > 0, f"control: a valid certificate without the CRL line reads telemetry ({ctl['telemetry']})")
    check(vpy["telemetry"] > 0, f"viewer (Python) reads telemetry: {vpy['telemetry']} samples")
    check(vpy["last"]["link_insecure"] == 0, "link_insecure 0: commands authenticated and DDS Security on")
    check(not vpy["writer"], "viewer (Python): DDS Security refuses its command writer: " + vpy.get("writer_error", "")[:80])
    check(vw["telemetry_count"] > 0 and vw["read_only"], "viewer console reads telemetry, read-only")
    check(not vw["commands"], "viewer console sent no command")
    c = [x for x in op["commands"] if x["text"].strip() == "rho0 1500"]
    check(c and c[0]["stages"] == ["RECEIVED", "ACCEPTED", "EXECUTED"], f"operator's command executed: {c}")
    check(s["commands_received"] == 1, f"only the operator's command reached the flight side ({s['commands_received']})")
    check(s["rho0"] == 1500.0, "rho0 is the operator's 1500 m, never an intruder's 9000 m")


def scenario_replay(e):
    subprocess.run([MAKE_CREDENTIALS, e.creds], check=True, capture_output=True)
    keys = os.path.join(e.creds, "command_keys")
    opkey = os.path.join(e.creds, "operator", "command.key")
    kid, key = read_key(opkey)
    state = e.path("auth.state")
    args = ["--rate", "20", "--initial-error", "0", "--command-keys", keys, "--auth-state", state]
    src = e.source(None, "--duration", "120", "--auth-state-init", *args)
    # The operator console signs "rho0 1500"; an eavesdropper on the unprotected transport
    # captures the sample on the wire.
    spy = e.participant(None, {"capture": True, "write": False, "wait": 30.0, "until_captured": True, "linger": 0.0})
    time.sleep(1.0)  # the spy's reader is up before the console writes
    con = e.console(None, "--duration", "8", "--command-key", opkey, "--at", "2 rho0 1500")
    wait(con, 30, "operator console")
    captured = result(spy, "eavesdropper")["captured"]
    check(len(captured) == 1, "the eavesdropper captured the signed command")
    cap = captured[0]
    check(cap["key_id"] == kid and any(cap["mac"]), "it carries key id and MAC")
    replay = dict(cap, key=None)
    old = cmd(kid, key, cap["seq"] - 1, 501, rho0=1600.0)
    forged = cmd(kid, key, cap["seq"] + 10, 502, rho0=9000.0)
    unknown = cmd(12345, key, cap["seq"] + 11, 503, rho0=9000.0)
    unsigned = cmd(0, None, 0, 504, rho0=9000.0)
    valid = cmd(kid, key, cap["seq"] + 20, 505, rho0=1800.0)
    att = e.participant(None, {"wait": 1.0, "linger": 2.0, "send": [
        {"cmd": replay, "mac": cap["mac"]},
        {"cmd": old},
        {"cmd": forged, "mac": list(range(32))},
        {"cmd": unknown},
        {"cmd": unsigned},
        {"cmd": valid},
    ]})
    r = result(att, "attacker 1")
    stop(src, "flight side")
    acks = r["acks"]
    check(stages(acks, cap["cmd_id"])[-1][1].startswith("replay"), f"replayed capture: {stages(acks, cap['cmd_id'])}")
    check(stages(acks, 501)[-1] == (2, "old sequence number"), f"old sequence: {stages(acks, 501)}")
    check(stages(acks, 502)[-1] == (2, "bad MAC"), f"forged MAC: {stages(acks, 502)}")
    check(stages(acks, 503)[-1] == (2, "unknown command key"), f"unknown key: {stages(acks, 503)}")
    check(stages(acks, 504)[-1][1].startswith("not authenticated"), f"unsigned: {stages(acks, 504)}")
    check([s for s, _ in stages(acks, 505)] == [0, 1, 3], f"valid command RECEIVED, ACCEPTED, EXECUTED: {stages(acks, 505)}")
    s = e.load("source.json")
    check(s["rho0"] == 1800.0, "rho0 = 1800 m: the valid command executed, none of the others")
    check((s["auth_replay"], s["auth_old_sequence"], s["auth_bad_mac"], s["auth_unknown_key"],
           s["auth_unauthenticated"]) == (1, 1, 1, 1, 1), f"each rejection counted once by reason: {s}")
    tl = r["last"]
    check(tl is not None and tl["auth_bad_mac"] == 1 and tl["auth_replay"] == 1 and tl["link_insecure"] == 2,
          f"and reported in telemetry (link_insecure 2: commands authenticated, transport without DDS Security): {tl}")
    # Restart of the flight side (same state file, no init): the captured command and the
    # last valid one are replays, a fresh one executes.
    src = e.source(None, "--duration", "120", *args, summary="source2.json")
    att = e.participant(None, {"wait": 2.0, "linger": 2.0, "send": [
        {"cmd": replay, "mac": cap["mac"]},
        {"cmd": dict(valid, cmd_id=506)},
        {"cmd": cmd(kid, key, cap["seq"] + 30, 507, rho0=1900.0)},
    ]})
    r = result(att, "attacker after restart")
    stop(src, "restarted flight side")
    acks = r["acks"]
    check(stages(acks, cap["cmd_id"])[-1][1].startswith("old sequence"), f"capture after restart: {stages(acks, cap['cmd_id'])}")
    check(stages(acks, 506)[-1][1].startswith("replay"), f"last valid command replayed after restart: {stages(acks, 506)}")
    check([s for s, _ in stages(acks, 507)] == [0, 1, 3], f"a fresh command executes after restart: {stages(acks, 507)}")
    check(e.load("source2.json")["rho0"] == 1900.0, "rho0 = 1900 m after the restart")
    # A missing state (and no init) refuses everything: fail safe.
    os.remove(state)
    src = e.source(None, "--duration", "120", *args, summary="source3.json")
    att = e.participant(None, {"wait": 2.0, "linger": 1.5, "send": [{"cmd": cmd(kid, key, cap["seq"] + 40, 508, 1950.0)}]})
    r = result(att, "command without anti-replay state")
    stop(src, "flight side without state")
    check(stages(r["acks"], 508)[-1][1].startswith("anti-replay state unavailable"), f"refused: {stages(r['acks'], 508)}")
    check("CRITICAL" in open(e.path("source3.json.log")).read(), "the missing state is reported CRITICAL")


def scenario_rotation(e):
    subprocess.run([MAKE_CREDENTIALS, e.creds, "--operators", "alice bob"], check=True, capture_output=True)
    alice = os.path.join(e.creds, "alice", "command.key")
    ka, kb = read_key(alice), read_key(os.path.join(e.creds, "bob", "command.key"))
    src = e.source(None, "--rate", "20", "--duration", "120", "--initial-error", "0", "--command-keys",
                   os.path.join(e.creds, "command_keys"), "--auth-state", e.path("auth.state"), "--auth-state-init")
    s0 = int(time.time() * 1e6)
    r1 = result(e.participant(None, {"wait": 1.5, "linger": 1.0, "send": [{"cmd": cmd(kb[0], kb[1], s0, 600, 1500.0)}]}),
                "bob")
    # Alice's console retires bob's key, as an operator types it.
    con = e.console(None, "--duration", "6", "--command-key", alice, "--at", f"0.5 retire {kb[0]}")
    wait(con, 30, "alice's console")
    retire = {"spacecraft_id": 1, "cmd_id": 603, "kind": 6, "args": [float(ka[0])], "key_id": ka[0],
              "seq": int(time.time() * 1e6) + 10**6, "key": ka[1]}
    r2 = result(e.participant(None, {"wait": 1.0, "linger": 1.5, "send": [
        {"cmd": cmd(kb[0], kb[1], s0 + 2, 602, 1600.0)},   # bob's key is refused now
        {"cmd": retire},                                    # alice's key is the last one
    ]}), "after the retirement")
    stop(src, "flight side")
    check([s for s, _ in stages(r1["acks"], 600)] == [0, 1, 3], f"bob's command executed: {stages(r1['acks'], 600)}")
    c = [x for x in e.load("console.json")["commands"] if x["text"].strip().startswith("retire")]
    check(c and c[0]["stages"] == ["RECEIVED", "ACCEPTED", "EXECUTED"], f"alice's 'retire {kb[0]}' executed: {c}")
    check(stages(r2["acks"], 602)[-1] == (2, "command key retired"), f"retired key refused: {stages(r2['acks'], 602)}")
    check(stages(r2["acks"], 603)[-1] == (2, "cannot retire the last active key"), f"last key kept: {stages(r2['acks'], 603)}")
    s = e.load("source.json")
    check(s["rho0"] == 1500.0 and s["keys_retired"] == 1 and s["retire_refused"] == 1,
          f"rho0 = 1500 m (bob's first command only), one key retired, one retirement refused: {s}")
    check(f"key {kb[0]} " in open(e.path("auth.state")).read() and
          any(l.startswith(f"key {kb[0]} ") and l.strip().endswith(" 1") for l in open(e.path("auth.state"))),
          "the retirement is in the persisted state")


def scenario_flood(e):
    subprocess.run([MAKE_CREDENTIALS, e.creds], check=True, capture_output=True)
    opkey = os.path.join(e.creds, "operator", "command.key")
    kid, key = read_key(opkey)
    src = e.source(None, "--rate", "20", "--duration", "120", "--initial-error", "0", "--command-keys",
                   os.path.join(e.creds, "command_keys"), "--auth-state", e.path("auth.state"), "--auth-state-init")
    n = 2000
    seq = int(time.time() * 1e6) + 10**9
    # 20 bursts of 100, 0.2 s apart (about 4 s); the operator's command lands among them.
    bursts = []
    for b in range(20):
        bursts += [{"cmd": cmd(kid, key, seq + 100 * b, 10000 + 100 * b, 9000.0), "mac": [7] * 32, "repeat": n // 20,
                    "forge": True}, {"sleep": 0.2}]
    flood = e.participant(None, {"wait": 1.5, "linger": 2.0, "send": bursts})
    line = flood.stdout.readline()  # the flood has begun
    check(line.strip() == "SENDING", "the flood began")
    con = e.console(None, "--duration", "6", "--command-key", opkey, "--at", "0.5 rho0 1500")
    r = result(flood, "flooder", timeout=120)
    wait(con, 30, "operator console")
    # A flood faster than the flight reader's 512-sample limit: every forged command written
    # (reliable, KEEP_ALL, each write acknowledged by the flight reader) must be answered, or
    # counted lost. The reader refuses what is beyond its limit (counted) and Cyclone delivers
    # it again, so none is lost: sent = answered exactly.
    n_fast = 5000
    fast = subprocess.run([os.path.join(e.bin, "ground-test-flood"), "--count", str(n_fast), "--key-id", str(kid),
                           "--seq-base", str(seq + 10**6)], env=dict(os.environ, CYCLONEDDS_URI=e.uri(None)),
                          capture_output=True, text=True, timeout=120)
    check(fast.returncode == 0, f"the fast flooder ran: {fast.stderr[-300:]}")
    fr = json.loads(fast.stdout.strip().splitlines()[-1])
    print(f"fast flood: {fr}")
    time.sleep(1.0)  # the bridge answers the last ones; then the telemetry holds the final counts
    viewer = result(e.participant(None, {"write": False, "wait": 1.5, "linger": 0.0}), "telemetry reader")
    stop(src, "flight side")
    s = e.load("source.json")
    op = e.load("console.json")
    print(json.dumps({k: s[k] for k in s if "command" in k or "auth" in k}))
    c = [x for x in op["commands"] if x["text"].strip() == "rho0 1500"]
    check(r["sent"] == n, f"the flooder wrote {n} forged commands")
    check(c and c[0]["stages"] == ["RECEIVED", "ACCEPTED", "EXECUTED"], f"the operator's command executed: {c}")
    seen = [a[3] for a in r["acks"] if a[0] == c[0]["id"] and a[1] == 0]
    check(seen and r["t_first_send"] < seen[0] < r["t_last_send"],
          f"its RECEIVED came during the flood ({r['t_first_send']:.2f} < {seen[0] if seen else 0:.2f} < {r['t_last_send']:.2f})")
    check(s["rho0"] == 1500.0, "rho0 = 1500 m")
    check(s["commands_received"] == s["auth_bad_mac"] + 1,
          f"every command seen is accounted for: {s['commands_received']} = {s['auth_bad_mac']} bad MAC + 1")
    check(fr["sent"] == n_fast and fr["failed"] == 0 and fr["acked"],
          f"the fast flooder wrote {n_fast} in {fr['seconds']:.3f} s, all acknowledged by the flight reader")
    check(s["commands_reader_full"] > 0,
          f"the fast flood overflowed the 512-sample reader ({s['commands_reader_full']} refusals, each redelivered)")
    check(r["sent"] + fr["sent"] + 1 == s["commands_received"],
          f"sent = answered + lost: {r['sent']} + {fr['sent']} forged + 1 operator = {s['commands_received']} "
          f"answered + 0 lost (KEEP_ALL: a refused sample is delivered again)")
    check(s["auth_bad_mac"] == n + n_fast, f"{s['auth_bad_mac']} of {n + n_fast} forged commands seen and refused")
    check(s["commands_queue_full"] == 0, "no verified command lost to a full queue")
    tl = r["last"]
    check(tl is not None and tl["auth_bad_mac"] == n, f"the count is in telemetry: {tl}")
    tl = viewer["last"]
    check(tl is not None and tl["auth_bad_mac"] == n + n_fast and tl["commands_reader_full"] == s["commands_reader_full"],
          f"and the fast flood's counts, refusals at the reader included: {tl}")


def vm_rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    fail(f"no VmRSS for pid {pid}")


def settled_rss_kib(pid, timeout=15.0):
    """VmRSS once the flight side has answered what was sent (two equal readings 0.5 s apart)."""
    prev, end = None, time.time() + timeout
    while time.time() < end:
        time.sleep(0.5)
        cur = vm_rss_kib(pid)
        if cur == prev:
            return cur
        prev = cur
    return prev


def scenario_flood_memory(e):
    """Forged commands with fresh command ids (each one an instance of the ack writer) and with
    fresh spacecraft ids (each one an instance of the command reader, were it keyed) must not
    grow the flight side. Keyed by the command id, 5000 forged commands with fresh ids grew its
    VmRSS by 6.9 MB, linearly (1.4 kB per command: the instance, its key, its two acks kept for
    late joiners; 4 floods: 8.3 -> 15.3 -> 22.2 -> 29.0 -> 35.9 MB), and still by 1.7 MB with
    each instance unregistered after its REJECTED (Cyclone 0.10 keeps an unregistered
    instance's key map entry)."""
    subprocess.run([MAKE_CREDENTIALS, e.creds], check=True, capture_output=True)
    kid, key = read_key(os.path.join(e.creds, "operator", "command.key"))
    src = e.source(None, "--rate", "20", "--duration", "120", "--initial-error", "0", "--command-keys",
                   os.path.join(e.creds, "command_keys"), "--auth-state", e.path("auth.state"), "--auth-state-init")
    seq = int(time.time() * 1e6)
    before = result(e.participant(None, {"wait": 1.0, "linger": 1.5, "send": [{"cmd": cmd(kid, key, seq, 700, 1500.0)}]}),
                    "operator before the floods")
    check([s for s, _ in stages(before["acks"], 700)] == [0, 1, 3], f"the first command executed: {stages(before['acks'], 700)}")

    def flood(n, base, *extra):
        r = subprocess.run([os.path.join(e.bin, "ground-test-flood"), "--count", str(n), "--key-id", str(kid),
                            "--cmd-base", str(base), "--seq-base", str(seq + base)] + list(extra),
                           env=dict(os.environ, CYCLONEDDS_URI=e.uri(None)), capture_output=True, text=True, timeout=120)
        check(r.returncode == 0, f"the flooder ran: {r.stderr[-300:]}")
        fr = json.loads(r.stdout.strip().splitlines()[-1])
        check(fr["sent"] == n and fr["acked"], f"{n} forged commands written and acknowledged by the flight reader: {fr}")
        return settled_rss_kib(src.pid)

    n = 5000
    # A first flood brings Cyclone's buffers and pools and the allocator's arenas to their size
    # under a flood; the bound is on what further floods add.
    rss0 = flood(n, 10**7)
    rss1 = flood(n, 2 * 10**7)
    rss2 = flood(n, 3 * 10**7, "--vary-spacecraft")
    print(f"VmRSS after the first flood {rss0} KiB, after 5000 more with fresh command ids {rss1} KiB, "
          f"after 5000 with fresh spacecraft ids {rss2} KiB")
    # Unbounded, the second flood alone adds 6.9 MB (1.4 kB x 5000; 1.7 MB unregistering each
    # instance). The bound, 1 MiB for both floods together, is below either: 10 000 commands
    # within 1 MiB is at most 105 bytes each, less than one key map entry, so a per-command cost
    # fails it; what is left is the allocator's and Cyclone's noise.
    check(rss1 - rss0 <= 1024, f"5000 forged commands with fresh ids grew VmRSS by {rss1 - rss0} KiB (bound 1024)")
    check(rss2 - rss0 <= 1024, f"and 5000 with fresh spacecraft ids: {rss2 - rss0} KiB in all (bound 1024)")
    # A valid command after the floods is executed; a late-joining reader gets the first one's
    # stages from the ack history and nothing of the 10 000 forged ones.
    after = result(e.participant(None, {"wait": 3.0, "linger": 1.5,
                                        "send": [{"cmd": cmd(kid, key, seq + 10**9, 701, 1600.0)}]}),
                   "operator after the floods")
    stop(src, "flight side")
    s = e.load("source.json")
    print(json.dumps({k: s[k] for k in s if "command" in k or "auth" in k or "ack" in k}))
    check([x for x, _ in stages(after["acks"], 701)] == [0, 1, 3], f"the command after the floods executed: {stages(after['acks'], 701)}")
    check([x for x, _ in stages(after["acks"], 700)] == [0, 1, 3],
          f"the first command's acks are still in the history for a late joiner: {stages(after['acks'], 700)}")
    forged = [a for a in after["acks"] if a[0] >= 10**7]
    check(len(forged) <= 16 * 8,
          f"of the forged commands' acks a late joiner gets at most the 16 refused lanes' last 8 ({len(forged)})")
    check(s["rho0"] == 1600.0, f"rho0 = 1600 m: both valid commands executed, no forged one ({s['rho0']})")
    check(s["auth_bad_mac"] == 2 * n, f"the {2 * n} forged commands to this spacecraft refused bad MAC ({s['auth_bad_mac']})")
    check(s["commands_received"] == 2 * n + 2,
          f"the {n} addressed to other spacecraft ignored: received {s['commands_received']} = {2 * n} + 2")
    check(s["ack_lanes_recycled"] == 0 and s["ack_lane_misses"] == 0,
          f"the 2 verified commands kept their own lanes ({s['ack_lanes_recycled']} recycled, {s['ack_lane_misses']} misses)")


def wait_text(path, text, timeout, what, count=1):
    end = time.time() + timeout
    while time.time() < end:
        if os.path.exists(path) and open(path).read().count(text) >= count:
            return
        time.sleep(0.1)
    fail(f"{what}: not {count} x {text!r} in {path} within {timeout} s")


def scenario_revocation(e):
    mc = lambda *a: subprocess.run([MAKE_CREDENTIALS, e.creds] + list(a), check=True, capture_output=True, text=True)
    mc("--operators", "alice bob")
    src = e.source("fsw1", "--rate", "20", "--duration", "120", "--initial-error", "0",
                   "--command-keys", os.path.join(e.creds, "command_keys"), "--auth-state", e.path("auth.state"),
                   "--auth-state-init")
    key = lambda who: os.path.join(e.creds, who, "command.key")
    # alice: rho0 1500, then (after a CRL change that revokes nobody) 1550, then (after her own
    # revocation) 1600; bob: rho0 1700 after that.
    alice = e.console("alice", "--duration", "45", "--command-key", key("alice"), "--at", "1 rho0 1500",
                      "--at", "12 rho0 1550", "--at", "24 rho0 1600", "--command-timeout", "5", name="alice")
    bob = e.console("bob", "--duration", "45", "--command-key", key("bob"), "--at", "30 rho0 1700", name="bob")
    wait_text(e.path("alice.out"), "EXECUTED", 30, "alice's first command")
    # Control: the CRL file changes but revokes nobody. The flight side recreates its
    # participant all the same, and alice, re-authenticated, still commands: what stops her
    # below is the revocation, not the recreation.
    os.utime(os.path.join(e.creds, "crl.pem"))
    wait_text(e.path("bob.out"), "CRL changed", 15, "the flight side's CRL event (bob's console)")
    wait_text(e.path("alice.out"), "EXECUTED", 30, "alice's command after the CRL change", count=2)
    t_revoke = time.time()
    mc("--revoke", "alice")
    wait_text(e.path("bob.out"), "CRL changed", 15, "the flight side's second CRL event", count=2)
    print(f"revoked alice; the flight side's event reached bob after {time.time() - t_revoke:.1f} s")
    wait(alice, 90, "alice's console")
    wait(bob, 90, "bob's console")
    stop(src, "flight side")
    s = e.load("source.json")
    a, b = e.load("alice.json"), e.load("bob.json")
    print(json.dumps({k: s[k] for k in s if "command" in k or "crl" in k}))
    mine = lambda c, text: [x for x in c["commands"] if x["text"].strip() == text]
    done = ["RECEIVED", "ACCEPTED", "EXECUTED"]
    first, second, third, bobs = mine(a, "rho0 1500"), mine(a, "rho0 1550"), mine(a, "rho0 1600"), mine(b, "rho0 1700")
    check(first and first[0]["stages"] == done, f"alice commanded: {first}")
    check(second and second[0]["stages"] == done, f"and still did after a CRL change that revokes nobody: {second}")
    check(s["crl_reloads"] == 2 and s["crl_reload_failures"] == 0,
          f"the flight side recreated its participant once per CRL change ({s['crl_reloads']}, "
          f"{s['crl_reload_failures']} failures)")
    check(third and "RECEIVED" not in third[0]["stages"] and "EXECUTED" not in third[0]["stages"],
          f"alice's command after her revocation never reached the flight side (no ack): {third}")
    check(bobs and bobs[0]["stages"] == done, f"bob still commands: {bobs}")
    check(s["commands_received"] == 3, f"the flight side received alice's two and bob's ({s['commands_received']})")
    check(s["rho0"] == 1700.0, f"rho0 = bob's 1700 m, never alice's late 1600 m ({s['rho0']})")
    check(sum("CRL changed" in t for t in b["events"]) == 2, "each recreation is an event on the ground")


def scenario_console_revocation(e):
    mc = lambda *a: subprocess.run([MAKE_CREDENTIALS, e.creds] + list(a), check=True, capture_output=True, text=True)
    mc("--spacecraft", "1 2", "--operators", "alice")
    # Each fsw keeps its own copy of today's CRL: revoking fsw1 below changes only the console's
    # CRL, so what cuts fsw1 off is the console's refusal, not fsw1 taking its own link down.
    crl = os.path.join(e.creds, "crl.pem")
    shutil.copy(crl, os.path.join(e.creds, "crl-fsw.pem"))
    for fsw in ("fsw1", "fsw2"):
        xml_path = os.path.join(e.creds, fsw, "cyclonedds.xml")
        with open(xml_path) as f:
            xml = f.read()
        check(f"file:{crl}<" in xml, f"{fsw}'s configuration names the CRL")
        with open(xml_path, "w") as f:
            f.write(xml.replace(f"file:{crl}<", f"file:{crl[:-4]}-fsw.pem<"))
    src = {n: e.source(f"fsw{n}", "--spacecraft", str(n), "--rate", "20", "--duration", "60", "--initial-error", "0",
                       "--command-keys", os.path.join(e.creds, "command_keys"),
                       "--auth-state", e.path(f"auth{n}.state"), "--auth-state-init", summary=f"source{n}.json")
           for n in (1, 2)}
    con = e.console("alice", "--duration", "24", "--fleet", "1,2", "--lost", "2", "--command-key",
                    os.path.join(e.creds, "alice", "command.key"), name="alice")
    time.sleep(10.0)  # both followers heard (the first handshakes take ~1-2 s)
    out = open(e.path("alice.out")).read()
    check("LOST" not in out and "CRL file updated" not in out, "before the revocation: no follower LOST, no reload")
    t_revoke = time.time()
    mc("--revoke", "fsw1")
    wait_text(e.path("alice.out"), "CRL file updated", 5, "the console's reload line")
    print(f"revoked fsw1; the console reopened its link after {time.time() - t_revoke:.1f} s")
    wait_text(e.path("alice.out"), "FLEET sc 1 LOST", 10, "fsw1 LOST at the console after the reload")
    wait(con, 60, "the console")
    t_exit = time.time()
    for n in (1, 2):
        stop(src[n], f"fsw{n}")
    a = e.load("alice.json")
    f = {x["id"]: x for x in a["followers"]}
    print(json.dumps({"crl_reloads": a["crl_reloads"], "crl_reload_failures": a["crl_reload_failures"],
                      "followers": {i: {k: f[i][k] for k in ("health", "samples", "last_sample_age_s", "rejoins")}
                                    for i in f}}))
    check(a["crl_reloads"] == 1 and a["crl_reload_failures"] == 0,
          f"the console reopened its link once ({a['crl_reloads']}, {a['crl_reload_failures']} failures)")
    check(set(f) == {1, 2}, f"both followers were heard ({sorted(f)})")
    # 10 s at 20 Hz before the revocation: well over 100 samples of fsw1 (allow a slow start).
    check(f[1]["samples"] >= 100, f"before the revocation the console received fsw1 ({f[1]['samples']} samples)")
    # fsw1's last sample arrived at most t_exit - age after the epoch (t_exit is after the console's end).
    last1 = t_exit - f[1]["last_sample_age_s"] - t_revoke
    check(last1 <= 4.0, f"fsw1's telemetry stopped within 4 s of its revocation (last sample {last1:.1f} s after)")
    check(f[1]["health"] == "LOST" and f[1]["rejoins"] == 0, f"and never came back ({f[1]['health']})")
    check(f[2]["health"] == "LIVE" and f[2]["last_sample_age_s"] < 1.0,
          f"fsw2 re-authenticated after the reload and is live ({f[2]['health']}, {f[2]['last_sample_age_s']} s)")
    for n in (1, 2):
        s = e.load(f"source{n}.json")
        check(s["crl_reloads"] == 0, f"fsw{n} kept its own CRL (no recreation of its own: {s['crl_reloads']})")


def impostor_result(p, what, timeout=90):
    r = last_json(p, what, timeout)
    print(f"{what}: {json.dumps(r)}")
    return r


def scenario_partition_refused(e):
    """DDS Security binds fsw<K> to partition spacecraft-K: with fsw1's credentials a writer of
    telemetry, events or acks in spacecraft 2's partition is refused at creation
    (DDS_RETCODE_NOT_ALLOWED_BY_SECURITY), as are one in the default partition, in the pattern
    spacecraft-* and in spacecraft-1 and -2 together; in spacecraft-1 it is created. fsw2 is
    the mirror image, and a viewer may write in neither."""
    subprocess.run([MAKE_CREDENTIALS, e.creds, "--spacecraft", "1 2"], check=True, capture_output=True)
    p1, p2 = partition(1), partition(2)
    tries = {"fsw1": [([p2], "telemetry"), ([p2], "events"), ([p2], "acks"), (None, "telemetry"),
                      ([partition("*")], "telemetry"), ([p1, p2], "telemetry"),
                      ([p1], "telemetry"), ([p1], "events"), ([p1], "acks")],
             "fsw2": [([p1], "telemetry"), ([p2], "telemetry")],
             "viewer": [([p1], "telemetry"), ([p2], "acks")]}
    runs = {who: e.impostor(who, {"attempts": [{"partitions": p, "topic": t} for p, t in a]}) for who, a in tries.items()}
    res = {who: impostor_result(p, who) for who, p in runs.items()}
    refused = res["fsw1"]["not_allowed_code"]
    check(refused == -13, f"DDS_RETCODE_NOT_ALLOWED_BY_SECURITY is {refused} (Cyclone's retcode.h: -13)")
    granted = {"fsw1": {(p1,)}, "fsw2": {(p2,)}, "viewer": set()}
    for who, r in res.items():
        check(len(r["attempts"]) == len(tries[who]), f"{who}: every writer attempted")
        for a in r["attempts"]:
            parts = tuple(a["partitions"]) if a["partitions"] is not None else None
            want = 0 if parts in granted[who] else refused
            check(a["code"] == want, f"{who}: {a['topic']} writer in partition(s) {a['partitions'] or 'default'}: "
                                     f"{'created' if want == 0 else 'refused by DDS Security'} (code {a['code']})")


def impersonation(e, secure):
    """fsw1 (the real flight side, spacecraft 1) runs; a second participant (with fsw1's
    credentials, or none without DDS Security) writes, in spacecraft 1's partition, telemetry,
    events and acks claiming spacecraft 2. The console expecting 1-2 refuses and counts every
    one of them (dds_partition_mismatch), logs it, records none, and has no row for spacecraft
    2, while spacecraft 1's own telemetry is taken."""
    subprocess.run([MAKE_CREDENTIALS, e.creds, "--spacecraft", "1 2", "--operators", "alice"], check=True,
                   capture_output=True)
    who_fsw, who_console = ("fsw1", "alice") if secure else (None, None)
    src = e.source(who_fsw, "--spacecraft", "1", "--rate", "20", "--duration", "60", "--initial-error", "0",
                   "--command-keys", os.path.join(e.creds, "command_keys"), "--auth-state", e.path("auth.state"),
                   "--auth-state-init")
    rec = e.path("rec.csv")
    con = e.console(who_console, "--duration", "14", "--fleet", "1,2", "--record", rec)
    time.sleep(0.5)
    n = 20
    imp = impostor_result(e.impostor(who_fsw, {"partition": partition(1), "claim": 2, "write": n}), "impostor")
    wait(con, 60, "the console")
    stop(src, "fsw1")
    check(imp["written"] == n and all(imp["matched"].get(k, 0) >= 1 for k in ("telemetry", "events", "acks")),
          f"the impostor's writers matched the console's readers in {partition(1)} and wrote {n} of each: {imp['matched']}")
    s = e.load("console.json")
    out = open(e.path("console.out")).read()
    mism = s["dds_partition_mismatch"]
    print(json.dumps({"dds_partition_mismatch": mism, "fleet": s["fleet"],
                      "followers": [{k: f[k] for k in ("id", "samples", "health")} for f in s["followers"]]}))
    # Loopback, one reader, writers matched first: none of the 20 of each is lost (events and
    # acks are reliable; 20 telemetry samples at 50 Hz into a keep-last 64 reader).
    check(mism == {"telemetry": n, "events": n, "acks": n},
          f"every sample claiming spacecraft 2 from spacecraft 1's partition refused and counted: {mism}")
    check("PARTITION-REFUSED" in out and f"{3 * n} refused as not their partition's spacecraft" in out,
          "the refusals on the console log and in its exit line")
    ids = [f["id"] for f in s["followers"]]
    check(ids == [1] and s["fleet"]["not_heard"] == [2],
          f"spacecraft 2 has no row, never heard (the console shows nothing claiming it): {ids}, {s['fleet']}")
    f1 = s["followers"][0]
    check(f1["samples"] >= 100 and f1["health"] == "LIVE", f"spacecraft 1's own telemetry taken: {f1['samples']} samples")
    check(s["not_in_fleet"]["total"] == 0, f"nothing reached the fleet check: {s['not_in_fleet']}")
    check(not any("impostor" in t for t in s["events"]), "no impostor event in the console's events")
    rows = list(csv.DictReader(open(rec)))
    check(rows and not any(r["spacecraft_id"] == "2" for r in rows), f"nothing of spacecraft 2 in the {len(rows)} recorded rows")


def scenario_partition_impersonation(e):
    impersonation(e, secure=True)


def scenario_partition_insecure(e):
    impersonation(e, secure=False)


def run_refused(e, name, argv, uri, expect):
    """Runs argv (under strace -f: every thread creation is a clone) with CYCLONEDDS_URI=uri;
    checks it exits non-zero at once, says `expect` on stderr, and created no thread."""
    trace = e.path(name + ".strace")
    env = dict(os.environ, CYCLONEDDS_URI=uri)
    r = subprocess.run(["strace", "-f", "-qq", "-e", "trace=clone,clone3,fork,vfork", "-o", trace] + argv, env=env,
                       capture_output=True, text=True, timeout=30, stdin=subprocess.DEVNULL)
    err = r.stderr.strip().splitlines()
    print(f"{name}: rc={r.returncode}: {err[-1] if err else ''}")
    check(r.returncode != 0, f"{name}: refused to start (exit {r.returncode})")
    check(expect in r.stderr, f"{name}: the error names what is missing ({expect!r})")
    clones = [x for x in open(trace) if "clone" in x or "fork" in x]
    check(not clones, f"{name}: no thread was started ({len(clones)} clone calls)")
    check("fsw: up" not in r.stderr, f"{name}: the control loop never started")


def started(e, name, argv, uri, up_text, expect_warning=None):
    """Starts argv with CYCLONEDDS_URI=uri, waits for up_text on stderr, stops it (SIGINT)."""
    log = e.path(name + ".log")
    p = subprocess.Popen(argv, env=dict(os.environ, CYCLONEDDS_URI=uri), stderr=open(log, "w"),
                         stdout=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
    end = time.time() + 30
    while time.time() < end and p.poll() is None and up_text not in open(log).read():
        time.sleep(0.05)
    text = open(log).read()
    alive = p.poll() is None
    if alive:
        p.send_signal(signal.SIGINT)
    wait(p, 30, name)
    check(alive and up_text in text, f"{name}: started ({up_text!r}): {text[-300:]}")
    if expect_warning:
        check(expect_warning in text, f"{name}: and says {expect_warning!r}")


def scenario_fail_closed(e):
    check(shutil.which("strace") is not None, "strace installed (cmake/install-deps.sh)")
    subprocess.run([MAKE_CREDENTIALS, e.creds], check=True, capture_output=True)
    fsw = [os.path.join(e.bin, "fsw"), "-c", os.path.join(ROOT, "sim", "scenarios", "cho2013_sil.toml"), "--can", "lcm",
           "--ground", "--command-keys", os.path.join(e.creds, "command_keys"), "--auth-state", e.path("auth.state"),
           "--auth-state-init"]
    con = [os.path.join(e.bin, "ground-console"), "--headless", "--duration", "3"]
    opkey = ["--command-key", os.path.join(e.creds, "operator", "command.key")]
    fsw1 = os.path.join(e.creds, "fsw1", "cyclonedds.xml")
    xml = open(fsw1).read()

    def variant(name, text):
        path = e.path(name + ".xml")
        with open(path, "w") as f:
            f.write(text)
        return f"{e.loopback},file://{path}"

    # 1. No <Security> at all (the loopback configuration alone), and one only in a comment.
    run_refused(e, "fsw-no-security", fsw, e.loopback, "has no <Security> section")
    commented = xml.replace("<Security>", "<!-- <Security>").replace("</Security>", "</Security> -->")
    run_refused(e, "fsw-commented-security", fsw, variant("commented", commented), "has no <Security> section")
    # 2. Credentials missing or unreadable: the CRL, the private key.
    crl = os.path.join(e.creds, "crl.pem")
    run_refused(e, "fsw-no-crl", fsw, variant("nocrl", xml.replace(crl, crl + ".gone")), f"CRL {crl}.gone")
    key = os.path.join(e.creds, "fsw1", "key.pem")
    run_refused(e, "fsw-no-key", fsw, variant("nokey", xml.replace(key, key + ".gone")), f"PrivateKey {key}.gone")
    empty = e.path("empty.pem")
    open(empty, "w").close()
    run_refused(e, "fsw-empty-cert", fsw,
                variant("emptycert", xml.replace(os.path.join(e.creds, "fsw1", "cert.pem"), empty)),
                f"IdentityCertificate {empty} is missing, unreadable or empty")
    no_element = "".join(line for line in xml.splitlines(True) if "<Governance>" not in line)
    run_refused(e, "fsw-no-governance", fsw, variant("nogov", no_element), "<Governance> missing")
    # 3. A security plugin that does not load.
    run_refused(e, "fsw-bad-plugin", fsw, variant("badplugin", xml.replace('path="dds_security_auth"',
                                                                          'path="dds_security_nonexistent"')),
                "Authentication plugin 'dds_security_nonexistent' cannot be loaded")
    # 4. The console in secure mode: an operator (signing key) and a viewer (no key).
    run_refused(e, "console-operator-no-security", con + opkey, e.loopback, "has no <Security> section")
    run_refused(e, "console-viewer-no-security", con, e.loopback, "has no <Security> section")
    opxml = open(os.path.join(e.creds, "operator", "cyclonedds.xml")).read()
    run_refused(e, "console-no-crl", con + opkey, variant("opnocrl", opxml.replace(crl, crl + ".gone")),
                f"CRL {crl}.gone")
    # Controls: the complete configuration starts; so does an explicit opt-out, loudly.
    started(e, "fsw-secure", fsw, f"{e.loopback},file://{fsw1}", "fsw: up")
    started(e, "fsw-insecure-transport", fsw + ["--insecure-transport"], e.loopback, "fsw: up",
            "WARNING: ground link transport without DDS Security")
    r = subprocess.run(con + opkey, env=dict(os.environ, CYCLONEDDS_URI=f"{e.loopback},file://{e.creds}/operator/cyclonedds.xml"),
                       capture_output=True, text=True, timeout=60, stdin=subprocess.DEVNULL)
    check(r.returncode == 0, f"console-secure: runs and ends normally (exit {r.returncode}): {r.stderr[-300:]}")
    r = subprocess.run(con + ["--insecure"], env=dict(os.environ, CYCLONEDDS_URI=e.loopback), capture_output=True,
                       text=True, timeout=60, stdin=subprocess.DEVNULL)
    check(r.returncode == 0 and "transport without DDS Security" in r.stderr,
          f"console --insecure: runs, with a warning (exit {r.returncode})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--idl", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("scenario")
    a = ap.parse_args()
    if "cyclonedds-loopback.xml" not in os.environ.get("CYCLONEDDS_URI", ""):
        fail("must run with the loopback-only CYCLONEDDS_URI inside a network namespace (run_in_netns.sh)")
    import cyclonedds  # noqa: F401  (installed by cmake/install-deps.sh; a missing one is a failure)
    e = Env(a)
    try:
        globals()["scenario_" + a.scenario](e)
    finally:
        shutil.rmtree(os.path.dirname(e.creds), ignore_errors=True)
    print("PASS")


if __name__ == "__main__":
    main()
