"""A campaign's directory: every run's inputs and outputs as they finish, the results table.

    OUT/campaign.toml                the campaign file flown (a resume must name the same one)
    OUT/sources.json                 sha256 of the fsw and sim programs flown (a resume must fly the same)
    OUT/.lock                        held (flock) by the one campaign.py writing here, its pid inside
    OUT/runs/NNNNN/inputs.json       run index, noise seed, dispersed values
    OUT/runs/NNNNN/scenario.toml     the run's SIL scenario and paper file
    OUT/runs/NNNNN/paper.toml
    OUT/runs/NNNNN/{summary,timing,exit}.json, fsw.log, sim.log (tails)
    OUT/runs/NNNNN/row.json          written last (atomically): the run is done
    OUT/results.csv                  one row per finished run, in run order
A run without a valid row.json is flown again on resume; a run with one never is. A row.json that
is not this run's row of this campaign (cut short, garbage, another run's, another table's) is set
aside as row.json.bad (.bad.1, ... when that exists), kept as it was, and the run flown again.
"""
import csv
import fcntl
import hashlib
import json
import math
import os

import flight


class StoreError(RuntimeError):
    pass


def atomic_write(path, text, sync=False):
    """Written whole or not at all; sync: on the disk before the rename (row.json: the row itself
    and the marker that the run is done; the other outputs are its evidence, not needed to resume)."""
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "wb" if isinstance(text, bytes) else "w") as f:
        f.write(text)
        if sync:
            f.flush()
            os.fsync(f.fileno())
    os.replace(tmp, path)


def _cell(v):
    if isinstance(v, float):
        return "nan" if math.isnan(v) else repr(v)  # repr: reads back to the same double
    if isinstance(v, bool):
        return "true" if v else "false"
    return "" if v is None else str(v)


def _free_name(path):
    """path, else path.1, path.2, ...: the first that does not exist (an earlier one is kept)."""
    name, k = path, 0
    while os.path.exists(name):
        k += 1
        name = f"{path}.{k}"
    return name


def sha256_of(path):
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


class Store:
    """create: `run` (the folder is made if absent, and held: one runner at a time); else `report`
    and `refly --compare`, which only read a campaign folder that exists."""

    def __init__(self, out, campaign, create=False):
        self.out = os.path.abspath(out)
        self.runs_dir = os.path.join(self.out, "runs")
        self.cols = flight.columns(campaign)
        self._lock = None
        with open(campaign["path"], "rb") as f:
            text = f.read()
        copy = os.path.join(self.out, "campaign.toml")
        if os.path.exists(self.out) and not os.path.isdir(self.out):
            raise StoreError(f"{self.out}: not a directory")
        if not os.path.exists(copy):
            if not create:
                raise StoreError(f"{self.out}: not a campaign directory (no campaign.toml)")
            # Never write into a folder of the user's: results.csv, report.html, runs/ would
            # overwrite or mix with what is there.
            if os.path.isdir(self.out) and set(os.listdir(self.out)) - {".lock"}:  # .lock: a runner starting
                raise StoreError(f"{self.out}: not empty and not a campaign directory (no campaign.toml); "
                                 "give a new or empty --out")
            os.makedirs(self.out, exist_ok=True)
        if create:
            self.lock()
        if os.path.exists(copy):
            with open(copy, "rb") as f:
                if f.read() != text:
                    self.unlock()
                    raise StoreError(f"{self.out} holds another campaign (its campaign.toml differs from "
                                     f"{campaign['path']}: another file, or this one edited since; rows of "
                                     "the two would mix); give a new --out")
        else:
            atomic_write(copy, text, sync=True)
        if create:
            os.makedirs(self.runs_dir, exist_ok=True)

    def lock(self):
        """One runner per folder: a second one would fly the same runs and write the same files."""
        path = os.path.join(self.out, ".lock")
        fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 64, 0).decode(errors="replace").strip() or "?"
            os.close(fd)
            raise StoreError(f"{self.out}: in use by another campaign.py (pid {holder}); wait for it to end "
                             "or stop it, then run the same command again") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self._lock = fd

    def unlock(self):
        if self._lock is not None:
            os.close(self._lock)
            self._lock = None

    def check_sources(self, sources):
        """sources: {name: path} of the programs the runs are flown with. The first invocation
        records their paths and sha256; a resume with another build is refused: its rows would
        mix with rows of the first."""
        path = os.path.join(self.out, "sources.json")
        for p in sources.values():
            if not os.access(p, os.X_OK):  # else every run would fail on it
                raise StoreError(f"{p}: no such program (--bin)")
        if not os.path.exists(path):
            now = {name: {"path": p, "sha256": sha256_of(p)} for name, p in sources.items()}
            atomic_write(path, json.dumps(now, indent=1) + "\n", sync=True)
            return
        other = self.other_build(sources)
        if other:
            raise StoreError(other + ": its rows would mix two builds; fly that build again or give a new --out")

    def other_build(self, sources):
        """"" when the programs at `sources` are those check_sources recorded (or none is), else
        what differs: "<path> differs from the build the campaign in OUT started with (...)"."""
        then = self.sources()
        for name, p in sources.items():
            was = then.get(name, {}).get("sha256")
            now = sha256_of(p) if os.path.exists(p) else "none"
            if then and was != now:
                return (f"{p} differs from the build the campaign in {self.out} started with "
                        f"(sha256 {was}, now {now})")
        return ""

    def sources(self):
        """What check_sources recorded: {name: {"path", "sha256"}} ({} before the first run)."""
        try:
            with open(os.path.join(self.out, "sources.json")) as f:
                return json.load(f)
        except FileNotFoundError:
            return {}
        except (OSError, json.JSONDecodeError) as e:
            raise StoreError(f"{self.out}/sources.json: unreadable ({e})") from None

    def run_dir(self, index):
        return os.path.join(self.runs_dir, f"{index:05d}")

    def _read(self, index):
        """(row, "") for a valid row of run `index`, (None, "") without row.json, (None, why)
        for a row.json that is not this run's row of this campaign."""
        path = os.path.join(self.run_dir(index), "row.json")
        try:
            with open(path, "rb") as f:
                r = json.loads(f.read().decode())
        except FileNotFoundError:
            return None, ""
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
            return None, f"unreadable: {e}"
        if not isinstance(r, dict) or set(r) != set(self.cols):
            return None, "not a row of this campaign's table (other columns)"
        if r["run"] != index or r["status"] not in ("ok", "failed") or not isinstance(r["passed"], bool):
            return None, f"not run {index}'s row (run {r['run']!r}, status {r['status']!r})"
        return r, ""

    def done(self, index):
        return self._read(index)[0] is not None

    def bad(self, runs):
        """[(index, why), ...] of the runs whose row.json is not a valid row."""
        return [(i, why) for i, why in ((i, self._read(i)[1]) for i in range(runs)) if why]

    def set_aside_bad(self, runs):
        """Every invalid row.json renamed row.json.bad (kept as it was; that run is flown again):
        [(index, why), ...]."""
        out = self.bad(runs)
        for i, _ in out:
            path = os.path.join(self.run_dir(i), "row.json")
            os.replace(path, _free_name(path + ".bad"))
        return out

    def check_inputs(self, index, files):
        """StoreError unless run index's scenario files, where written before, are `files`."""
        for name, text in files.items():
            path = os.path.join(self.run_dir(index), name)
            if os.path.exists(path):
                with open(path) as f:
                    if f.read() != text:
                        raise StoreError(f"{path} differs from this run's inputs now: the base scenario or its "
                                         "paper file changed since the campaign started; give a new --out")

    def check_base(self, campaign):
        """Before anything flies: the first run whose inputs were written gets the same files now
        (run files depend only on the campaign, the base scenario and its paper file, and the
        campaign file is the same: a changed base shows in every run's files)."""
        import draws
        for i in range(campaign["runs"]):
            if os.path.exists(os.path.join(self.run_dir(i), "scenario.toml")):
                self.check_inputs(i, draws.scenario_files(campaign, draws.draw(campaign, i)))
                return

    def write_inputs(self, index, drawn, files):
        d = self.run_dir(index)
        os.makedirs(d, exist_ok=True)
        self.check_inputs(index, files)
        for name, text in files.items():
            path = os.path.join(d, name)
            if not os.path.exists(path):
                atomic_write(path, text)
        atomic_write(os.path.join(d, "inputs.json"), json.dumps({"run": index, **drawn}, indent=1) + "\n")

    def write_result(self, index, result, row):
        d = self.run_dir(index)
        for name, text in result.get("files", {}).items():
            atomic_write(os.path.join(d, name), text)
        if result.get("stderr"):
            atomic_write(os.path.join(d, "fly.err"), result["stderr"])
        atomic_write(os.path.join(d, "row.json"), json.dumps(row, indent=1) + "\n", sync=True)

    def row(self, index):
        return self._read(index)[0]

    def rows(self, runs):
        """The valid rows of runs 0..runs-1, in run order (an invalid one is left out)."""
        return [r for r in (self.row(i) for i in range(runs)) if r is not None]

    def write_table(self, cols, rows, path=None):
        path = path or os.path.join(self.out, "results.csv")
        tmp = f"{path}.tmp{os.getpid()}"
        with open(tmp, "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(cols)
            for r in rows:
                w.writerow([_cell(r.get(c)) for c in cols])
        os.replace(tmp, path)
        return path


def read_table(path):
    """The results table back as a list of dicts of strings."""
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
