#!/usr/bin/env python3
"""Flies one SIL run: the real fsw and sim programs in lockstep, as tests/sil/sil_run.sh starts
them (fsw -c SCENARIO --can lcm, then sim -s SCENARIO --can lcm --summary --timing), isolated from
every other run:
  as root: in a network namespace of its own (unshare(CLONE_NEWNET), loopback up with multicast
           routed to it, as tests/ground/run_in_netns.sh), on the default LCM URLs;
  otherwise: on LCM URLs of a slot no other pair on this host holds (claim_slot: two multicast
           groups and ports; --lcm-port-base is the slot tried first, the run index).
fsw and sim die with this process (PR_SET_PDEATHSIG), so a worker that dies leaves no run behind.

    fly_pair.py --bin build/release/bin --scenario RUN/scenario.toml --out RUN [--timeout-s S]

Writes RUN/{summary.json,timing.json,fsw.log,sim.log,exit.json}; exits with sim's status
(0 ok, 4 fsw lost, ...), 124 on timeout, 2 on bad use.
"""
import argparse
import ctypes
import fcntl
import json
import os
import signal
import stat
import subprocess
import sys
import tempfile
import time

CLONE_NEWNET = 0x40000000
PR_SET_PDEATHSIG = 1
_libc = ctypes.CDLL(None, use_errno=True)


def die_with_parent():
    _libc.prctl(PR_SET_PDEATHSIG, signal.SIGKILL)


def enter_private_network():
    """This process into a new network namespace with only lo (up, multicast to lo)."""
    if _libc.unshare(CLONE_NEWNET) != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"unshare(CLONE_NEWNET): {os.strerror(err)}")
    for cmd in (["ip", "link", "set", "lo", "up"], ["ip", "link", "set", "lo", "multicast", "on"],
                ["ip", "route", "add", "224.0.0.0/4", "dev", "lo"]):
        subprocess.run(cmd, check=True, capture_output=True)


# A slot: a pair of LCM URLs (ports 10000 + 2 s and 10001 + 2 s) on the host's loopback (TTL 0).
NUM_SLOTS = 25000
SLOT_DIR = os.path.join(tempfile.gettempdir(), "fsw-campaign-lcm-slots")


def unique_urls(slot):
    """The two LCM URLs of a slot in [0, NUM_SLOTS): groups and ports of their own."""
    g = slot % NUM_SLOTS
    a, b = 1 + (g // 250) % 250, 1 + g % 250
    sensors = f"udpm://239.254.{a}.{b}:{10000 + 2 * g}?ttl=0"
    fsw_out = f"udpm://239.253.{a}.{b}:{10001 + 2 * g}?ttl=0"
    return sensors, fsw_out


def claim_slot(preferred):
    """(slot, fd): the first slot from `preferred` on that no other process on this host holds,
    held (flock on SLOT_DIR/<slot>) until fd is closed or this process ends, however it ends.
    Two pairs on one slot hear each other's packets: two campaigns flown at once (run k of each)
    or a run re-flown beside its campaign would fly on each other's commands."""
    try:
        os.mkdir(SLOT_DIR)
        os.chmod(SLOT_DIR, 0o1777)  # every user's pairs share the host's ports (sticky, as /tmp)
    except FileExistsError:
        pass  # made before, by this or another user
    st = os.lstat(SLOT_DIR)
    if not stat.S_ISDIR(st.st_mode) or (st.st_uid not in (0, os.geteuid()) and not st.st_mode & stat.S_ISVTX):
        # A symlink or someone else's writable folder in /tmp: nothing is opened through it.
        raise OSError(f"{SLOT_DIR}: not a directory of this user's or root's, or a sticky one")
    for k in range(NUM_SLOTS):
        slot = (preferred + k) % NUM_SLOTS
        path = os.path.join(SLOT_DIR, str(slot))
        try:  # read-only, never through a symlink: a slot file is only a lock
            fd = os.open(path, os.O_RDONLY | os.O_CREAT | os.O_NOFOLLOW, 0o444)
        except OSError:  # another user's slot file we cannot open, a symlink: not ours to use
            continue
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return slot, fd
        except BlockingIOError:
            os.close(fd)
    raise OSError(f"all {NUM_SLOTS} LCM URL slots of {SLOT_DIR} are held")


def stop(proc, grace_s):
    t_end = time.monotonic() + grace_s
    while proc.poll() is None and time.monotonic() < t_end:
        time.sleep(0.02)
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=3)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    return proc.returncode


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--timeout-s", type=float, default=3600.0)
    ap.add_argument("--isolation", choices=["auto", "netns", "url"], default="auto")
    ap.add_argument("--lcm-port-base", type=int, default=os.getpid())
    a = ap.parse_args(argv)
    die_with_parent()
    fsw_bin, sim_bin = os.path.join(a.bin, "fsw"), os.path.join(a.bin, "sim")
    for b in (fsw_bin, sim_bin):
        if not os.access(b, os.X_OK):
            print(f"fly_pair: {b} missing (build the release preset)", file=sys.stderr)
            return 2
    os.makedirs(a.out, exist_ok=True)
    isolation = a.isolation
    if isolation == "auto":
        isolation = "netns" if os.geteuid() == 0 else "url"
    fsw_cmd = [fsw_bin, "-c", a.scenario, "--can", "lcm", "-q"]
    sim_cmd = [sim_bin, "-s", a.scenario, "--can", "lcm", "-q",
               "--summary", os.path.join(a.out, "summary.json"), "--timing", os.path.join(a.out, "timing.json")]
    if isolation == "netns":
        enter_private_network()
    else:
        slot, _held = claim_slot(a.lcm_port_base)  # held until this process ends (fsw and sim with it)
        sensors, fsw_out = unique_urls(slot)
        fsw_cmd += ["--lcm-url", sensors, "--lcm-url-out", fsw_out]
        sim_cmd += ["--lcm-url", sensors, "--lcm-url-fsw", fsw_out]
    t0 = time.monotonic()
    with open(os.path.join(a.out, "fsw.log"), "wb") as flog, open(os.path.join(a.out, "sim.log"), "wb") as slog:
        fsw = subprocess.Popen(fsw_cmd, stdout=flog, stderr=subprocess.STDOUT, preexec_fn=die_with_parent)
        sim = subprocess.Popen(sim_cmd, stdout=slog, stderr=subprocess.STDOUT, preexec_fn=die_with_parent)
        timed_out = False
        try:
            sim_rc = sim.wait(timeout=a.timeout_s)
        except subprocess.TimeoutExpired:
            timed_out = True
            sim_rc = stop(sim, 0)
        # The fsw ends by itself on the plant's last-tick flag; give it a moment, then stop it.
        fsw_rc = stop(fsw, 5.0)
    wall = time.monotonic() - t0
    rc = 124 if timed_out else sim_rc
    with open(os.path.join(a.out, "exit.json"), "w") as f:
        json.dump({"sim_rc": sim_rc, "fsw_rc": fsw_rc, "timed_out": timed_out, "isolation": isolation,
                   "wall_s": wall}, f)
    return rc


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
