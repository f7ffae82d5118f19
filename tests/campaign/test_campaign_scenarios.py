#!/usr/bin/env python3
"""The scenario files a campaign writes for its runs are read by sim (with fsw/config, the
library the fsw uses) without an error: every example campaign's base scenario and the files of
its first and last runs. A file with a misspelt key is refused (the check can fail), and
`campaign.py run` refuses a campaign whose base scenario has one before anything flies.

  test_campaign_scenarios.py --bin BUILD/bin --work DIR"""
import argparse
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "sim", "campaign"))

import campaign_file  # noqa: E402
import draws  # noqa: E402
import flight  # noqa: E402

RESULTS = {"passed": 0, "failed": 0}
EXAMPLES = os.path.join(ROOT, "sim", "campaign", "examples")
SCENARIOS = os.path.join(ROOT, "sim", "scenarios")


def check(cond, what):
    RESULTS["passed" if cond else "failed"] += 1
    print(("ok   " if cond else "FAIL ") + what)


def write_run(work, campaign, index):
    d = os.path.join(work, f"{campaign['name']}-run{index}")
    os.makedirs(d, exist_ok=True)
    for name, text in draws.scenario_files(campaign, draws.draw(campaign, index)).items():
        with open(os.path.join(d, name), "w") as f:
            f.write(text)
    return os.path.join(d, "scenario.toml")


def test_written_scenarios_load(bin_dir, work):
    names = sorted(n for n in os.listdir(EXAMPLES) if n.endswith(".toml"))
    check(len(names) >= 2, f"example campaigns: {names}")
    for name in names:
        c = campaign_file.load(os.path.join(EXAMPLES, name))
        err = flight.scenario_error(bin_dir, c["scenario"])
        check(err == "", f"{name}: base scenario {os.path.basename(c['scenario'])} read by sim ({err or 'no error'})")
        for index in (0, 1, c["runs"] - 1):
            path = write_run(work, c, index)
            err = flight.scenario_error(bin_dir, path)
            check(err == "", f"{name}: run {index}'s scenario and paper file read by sim ({err or 'no error'})")


def test_misspelt_key_refused(bin_dir, work):
    c = campaign_file.load(os.path.join(EXAMPLES, "ci_smoke.toml"))
    path = write_run(work, c, 0)
    with open(path) as f:
        text = f.read()
    with open(path, "w") as f:
        f.write(text.replace("\nstale_limit = ", "\nstale_limt = ", 1))
    err = flight.scenario_error(bin_dir, path)
    want = f"sim: {path}: [fsw].stale_limt: unknown key (did you mean [fsw].stale_limit?) (line "
    check(err.startswith(want), f"a written scenario with [fsw].stale_limt refused: {err}")


def test_campaign_refuses_a_bad_base_scenario(bin_dir, work):
    d = os.path.join(work, "bad_base")
    os.makedirs(d, exist_ok=True)
    shutil.copy(os.path.join(SCENARIOS, "cho2013.toml"), d)
    with open(os.path.join(SCENARIOS, "cho2013_sil.toml")) as f:
        text = f.read()
    base = os.path.join(d, "cho2013_sil.toml")
    with open(base, "w") as f:
        f.write(text.replace("\n[sensors]\n", "\n[sensor]\n", 1))
    with open(os.path.join(EXAMPLES, "ci_smoke.toml")) as f:
        # One run: should the check let the file through, the test flies one run, not twenty.
        camp = f.read().replace('scenario = "../../scenarios/cho2013_sil.toml"', 'scenario = "cho2013_sil.toml"')
        camp = camp.replace("runs = 20", "runs = 1")
    camp_path = os.path.join(d, "campaign.toml")
    with open(camp_path, "w") as f:
        f.write(camp)
    out = os.path.join(d, "out")
    p = subprocess.run([sys.executable, os.path.join(ROOT, "sim", "campaign", "campaign.py"), "run", camp_path,
                        "--out", out, "--bin", bin_dir], capture_output=True, text=True, timeout=120)
    line = f"campaign: {camp_path}: [campaign].scenario: sim: {base}: [sensor]: unknown table (did you mean [sensors]?)"
    check(p.returncode == 2 and line in p.stderr, f"campaign.py run refuses the base scenario: exit {p.returncode}, "
          f"{p.stderr.strip().splitlines()[-1:] or 'no message'}")
    check(not os.path.exists(out), "... before it makes its output directory (nothing flown)")


def test_campaign_refuses_an_extreme_sim_refuses(bin_dir, work):
    """A dispersion whose run 0 sim accepts but whose largest value it refuses: refused before
    anything flies (else the runs drawn near that end would each fail alone)."""
    d = os.path.join(work, "extreme")
    os.makedirs(d, exist_ok=True)
    limit = 1e6 / 6.5 - 1.0  # mass_error at which 6.5 kg (1 + e) reaches the scenario's 1e6 kg
    body = '[campaign]\nname = "x"\nscenario = "{}"\nruns = 3\nseed = 13\n' \
           '[dispersions.mass_error]\ndist = "uniform"\nhalf_width = 0.5\nmean = {!r}\n'
    camp_path = os.path.join(d, "campaign.toml")
    with open(camp_path, "w") as f:
        f.write(body.format(os.path.join(SCENARIOS, "cho2013_sil.toml"), 0.0))
    u0 = draws.draw(campaign_file.load(camp_path), 0)["values"]["mass_error"][0]  # run 0's offset
    mean = limit - (u0 + 0.5) / 2  # run 0 below the limit, mean + half_width above it
    with open(camp_path, "w") as f:
        f.write(body.format(os.path.join(SCENARIOS, "cho2013_sil.toml"), mean))
    c = campaign_file.load(camp_path)
    path = write_run(work, c, 0)
    check(flight.scenario_error(bin_dir, path) == "", f"run 0 (mass_error {mean + u0:.9g}) is read by sim")
    out = os.path.join(d, "out")
    p = subprocess.run([sys.executable, os.path.join(ROOT, "sim", "campaign", "campaign.py"), "run", camp_path,
                        "--out", out, "--bin", bin_dir, "--workers", "1"], capture_output=True, text=True, timeout=120)
    want = f"campaign: {camp_path}: the scenario written with every dispersion at mean + its spread"
    check(p.returncode == 2 and want in p.stderr and "mass" in p.stderr,
          f"the largest mass_error (sim refuses it) stops the campaign: exit {p.returncode}, "
          f"{p.stderr.strip().splitlines()[-1:] or 'no message'}")
    check(not os.path.exists(out), "... before it makes its output directory (nothing flown)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    bin_dir = os.path.abspath(args.bin)
    test_written_scenarios_load(bin_dir, args.work)
    test_misspelt_key_refused(bin_dir, args.work)
    test_campaign_refuses_a_bad_base_scenario(bin_dir, args.work)
    test_campaign_refuses_an_extreme_sim_refuses(bin_dir, args.work)
    print(f"{RESULTS['passed']} passed, {RESULTS['failed']} failed")
    return 1 if RESULTS["failed"] else 0


if __name__ == "__main__":
    sys.exit(main())
