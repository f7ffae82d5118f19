"""A campaign's directory: every run's inputs and outputs as they finish, the results table.

    OUT/campaign.toml                the campaign file flown (a resume must name the same one)
    OUT/runs/NNNNN/inputs.json       run index, noise seed, dispersed values
    OUT/runs/NNNNN/scenario.toml     the run's SIL scenario and paper file
    OUT/runs/NNNNN/paper.toml
    OUT/runs/NNNNN/{summary,timing,exit}.json, fsw.log, sim.log (tails)
    OUT/runs/NNNNN/row.json          written last (atomically): the run is done
    OUT/results.csv                  one row per finished run, in run order
A run without row.json is flown again on resume; a run with one never is.
"""
import csv
import json
import math
import os


class StoreError(RuntimeError):
    pass


def _atomic_write(path, text, sync=False):
    """Written whole or not at all; sync: on the disk before the rename (row.json: the row itself
    and the marker that the run is done; the other outputs are its evidence, not needed to resume)."""
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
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


class Store:
    def __init__(self, out, campaign):
        self.out = os.path.abspath(out)
        self.runs_dir = os.path.join(self.out, "runs")
        with open(campaign["path"], "rb") as f:
            text = f.read()
        copy = os.path.join(self.out, "campaign.toml")
        if os.path.exists(copy):
            with open(copy, "rb") as f:
                if f.read() != text:
                    raise StoreError(f"{self.out} holds another campaign (its campaign.toml differs from "
                                     f"{campaign['path']}); give a new --out")
        else:
            os.makedirs(self.runs_dir, exist_ok=True)
            with open(copy, "wb") as f:
                f.write(text)
        os.makedirs(self.runs_dir, exist_ok=True)

    def run_dir(self, index):
        return os.path.join(self.runs_dir, f"{index:05d}")

    def done(self, index):
        return os.path.exists(os.path.join(self.run_dir(index), "row.json"))

    def write_inputs(self, index, drawn, files):
        d = self.run_dir(index)
        os.makedirs(d, exist_ok=True)
        for name, text in files.items():
            path = os.path.join(d, name)
            if os.path.exists(path):
                with open(path) as f:
                    if f.read() != text:  # the base scenario changed since the campaign started
                        raise StoreError(f"{path} differs from this run's inputs now: the base scenario "
                                         "changed; give a new --out")
            else:
                _atomic_write(path, text)
        _atomic_write(os.path.join(d, "inputs.json"), json.dumps({"run": index, **drawn}, indent=1) + "\n")

    def write_result(self, index, result, row):
        d = self.run_dir(index)
        for name, text in result.get("files", {}).items():
            _atomic_write(os.path.join(d, name), text)
        if result.get("stderr"):
            _atomic_write(os.path.join(d, "fly.err"), result["stderr"])
        _atomic_write(os.path.join(d, "row.json"), json.dumps(row, indent=1) + "\n", sync=True)

    def row(self, index):
        with open(os.path.join(self.run_dir(index), "row.json")) as f:
            return json.load(f)

    def rows(self, runs):
        return [self.row(i) for i in range(runs) if self.done(i)]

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
