"""One run's inputs, derived from the campaign's master seed and the run index alone.

numpy's SeedSequence(master, spawn_key=(index, stream)) gives every run independent streams that
do not depend on how many runs there are, which worker flies them or in which order:
  stream 0: the plant's sensor-noise seed ([sil].seed of the run's scenario)
  stream 1: the dispersions, drawn in the sorted order of their names
So run k of a campaign can be re-flown alone and gets the same scenario files, byte for byte.
"""
import json
import math
import os
import tomllib

import numpy as np

import campaign_file

MAX_REJECTIONS = 10000  # truncated normal: redraws of one component (P(|z| > 0.5) < 0.62)


def rng_for(master, index, stream):
    return np.random.Generator(np.random.PCG64(np.random.SeedSequence(master, spawn_key=(index, stream))))


def noise_seed(master, index):
    ss = np.random.SeedSequence(master, spawn_key=(index, 0))
    return int(ss.generate_state(1, np.uint64)[0] >> np.uint64(1))  # the scenario accepts [0, 2^63)


def draw_one(rng, d):
    """One dispersion's offsets: a list of d['n'] floats."""
    out = []
    for i in range(d["n"]):
        if d["dist"] == "uniform":
            w = d["half_width"][i]
            out.append(d["mean"][i] + float(rng.uniform(-w, w)) if w > 0 else d["mean"][i])
            continue
        z = float(rng.standard_normal())
        for _ in range(MAX_REJECTIONS):
            if abs(z) <= d["bound"]:
                break
            z = float(rng.standard_normal())
        else:
            raise RuntimeError("truncated normal: no draw inside the bound")
        out.append(d["mean"][i] + d["sigma"][i] * z)
    return out


def draw(campaign, index):
    """{'seed': noise seed, 'values': {name: [offsets]}} of run `index`."""
    rng = rng_for(campaign["seed"], index, 1)
    values = {name: draw_one(rng, d) for name, d in campaign["dispersions"].items()}
    return {"seed": noise_seed(campaign["seed"], index), "values": values}


def flat_values(values):
    """{'position_error_hill_x': ..., 'mass_error': ...}: the table's columns of the dispersions."""
    out = {}
    for name, v in values.items():
        if len(v) == 1:
            out[name] = v[0]
        else:
            for axis, x in zip("xyz" if len(v) == 3 else range(len(v)), v):
                out[f"{name}_{axis}"] = x
    return out


# --- scenario files --------------------------------------------------------------------------

def quat_mult(a, b):
    """Hamilton product, scalar first."""
    a0, a1, a2, a3 = a
    b0, b1, b2, b3 = b
    return [a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
            a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
            a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0]


def rotate_quaternion(u, theta):
    """u followed by the rotation of rotation vector theta (rad) about body axes: u (x) dq. A
    unit dq keeps |u| (e4 of the paper starts where the paper's u puts it)."""
    angle = math.sqrt(sum(t * t for t in theta))
    if angle == 0.0:
        return list(u)
    s = math.sin(angle / 2) / angle
    dq = [math.cos(angle / 2), theta[0] * s, theta[1] * s, theta[2] * s]
    return quat_mult(u, dq)


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"not a finite number: {v}")
        return repr(v)  # shortest text that reads back to the same double
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def dump_toml(d, prefix=""):
    """The tables of a parsed scenario file back as TOML (scalars and arrays, nested tables)."""
    lines, subs = [], []
    for k, v in d.items():
        (subs if isinstance(v, dict) else lines).append((k, v))
    text = ""
    if prefix and lines:
        text += f"[{prefix}]\n"
    text += "".join(f"{k} = {_toml_value(v)}\n" for k, v in lines)
    for k, v in subs:
        name = f"{prefix}.{k}" if prefix else k
        text += ("\n" if text else "") + dump_toml(v, name)
    return text


def _load(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def _float_list(v):
    return [float(x) for x in v]


def scenario_files(campaign, drawn):
    """{'scenario.toml': text, 'paper.toml': text} of one run: the base SIL scenario and its paper
    file with the campaign's overrides and the run's dispersed values. The SIL file names the paper
    file next to it."""
    sil = _load(campaign["scenario"])
    base_dir = os.path.dirname(campaign["scenario"])
    scen = sil.setdefault("scenario", {})
    if scen.get("kind", "cho2013") != "cho2013":
        raise campaign_file.CampaignError(f"{campaign['scenario']}: only formation-keeping (cho2013) "
                                          "scenarios can be dispersed so far")
    paper = _load(os.path.join(base_dir, scen.get("paper", "cho2013.toml")))
    scen["paper"] = "paper.toml"
    s = sil.setdefault("sil", {})
    s["seed"] = drawn["seed"]
    if campaign["duration_periods"] is not None:
        s["duration_periods"] = campaign["duration_periods"]
    if campaign["step_timeout_ms"] is not None:
        s["step_timeout_ms"] = campaign["step_timeout_ms"]
    if campaign["disturbance"] is not None:
        s["disturbance"] = campaign["disturbance"]
    sil.setdefault("sensors", {}).update(campaign["sensors"])

    v = drawn["values"]
    form, fol = paper["formation"], paper["follower"]
    for key in ("position_error_hill", "velocity_error_hill"):
        if key in v:
            form[key] = [a + b for a, b in zip(_float_list(form[key]), v[key])]
    if "attitude_error" in v:
        paper["attitude"]["u"] = rotate_quaternion(_float_list(paper["attitude"]["u"]), v["attitude_error"])
    # Knowledge errors: the fsw flies on [fsw].mass/inertia (the base values, filled in from the
    # paper file where the scenario leaves them out); the plant's truth is dispersed.
    f = sil.setdefault("fsw", {})
    f.setdefault("mass", float(fol["mass"]))
    f.setdefault("inertia", _float_list(fol["inertia"]))
    if "mass_error" in v:
        fol["mass"] = float(fol["mass"]) * (1.0 + v["mass_error"][0])
    if "inertia_error" in v:
        fol["inertia"] = [j * (1.0 + e) for j, e in zip(_float_list(fol["inertia"]), v["inertia_error"])]
    if "thrust_scale_error" in v:  # the plant's; the fsw allocates as if every thruster were exact
        sil.setdefault("thrusters", {})["scale_error"] = list(v["thrust_scale_error"])
    if "thrust_misalignment" in v:  # the plant's; the fsw allocates with the nominal directions
        m = list(v["thrust_misalignment"])
        sil.setdefault("thrusters", {}).update(misalignment_a_rad=m[:12], misalignment_b_rad=m[12:])
    return {"scenario.toml": dump_toml(sil), "paper.toml": dump_toml(paper)}
