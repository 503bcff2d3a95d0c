"""Tests on data with a hidden effect: synthetic measurements from a 'true' model (base parameters moved,
one effect on, or a change the catalogue does not know), then diagnose and calibrate from the base model.
Used by tests/decks/test_study.py (small specimens) and bench/study/run_hidden.py (larger ones).

    res = run_scenario(name, outdir, binary, jobs=2, cache=..., size="small")

returns a dict with the ranking, blamed effects, error history, recovered parameters and timings, and the
report folders (OUT/NAME/diagnose, OUT/NAME/calibrate).
"""
from __future__ import annotations

import copy
import os
import subprocess
import sys
import time

import yaml

from . import synth
from .paths import POTENTIALS

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.dirname(HERE)

# the true base: pb_emod x 1.25, bond strengths x 0.85 from the starting model (red_sandstone.yaml)
TRUE_BASE = {"pb_emod": 43.75e9, "pb_tensile": 42.5e6, "pb_shear": 42.5e6, "pb_tensile_sd": 4.25e6,
             "pb_shear_sd": 4.25e6}

# hidden effect -> (catalogue effect or None, truth, the parameter to recover)
SCENARIOS = {
    "strength_heterogeneity": ({"strength_heterogeneity": {"weibull_shape": 2.0}}, {}, "weibull_shape"),
    "platen_friction": ({"platen_friction": {"mu": 0.5}}, {}, "mu"),
    "crack_closure": ({"crack_closure": {"fraction": 0.2, "aperture": 3e-7}}, {}, "fraction"),
    "rate_dependence": ({"rate_dependence": {"c": 0.2, "rate0": 1.0}}, {}, "c"),
    # a fill at 0.25 of the bond strength: half-way between the open flaw (0: about half the intact strength
    # of the campaign's flawed specimen) and no flaw (at 0.5 and above the filled flaw is nearly intact, the
    # strength saturates and fill_strength cannot be told from any larger value)
    "flaw_filling": ({"flaw_filling": {"fill_strength": 0.25, "fill_stiffness": 0.8}}, {}, "fill_strength"),
    "rolling_resistance": ({"rolling_resistance": {"mu_r": 0.5}}, {}, "mu_r"),
    "none": ({}, {}, None),
    # not in the catalogue: bond shear strength growing with the normal stress (a Coulomb friction angle of
    # the cement, `friction_angle` of bond_style parallel)
    "not_in_catalogue": ({}, {"bond_extra": "friction_angle 35"}, None),
}


# Extra tests of a scenario's campaign, for an effect whose signature the five common tests barely carry:
# test id -> changes to the intact test (a flaw at `flaw_angle_deg`, the common flaw's size).
#   rolling_resistance: a flaw inclined at 60 degrees. Rolling resistance acts once bonds have broken, on
#   the fragments that slide and roll past each other, and that is how an inclined flaw fails (shear along
#   the flaw and the wing cracks at its tips); the 0-degree flaw (tensile wing cracks from its tips) and the
#   Brazilian disc (bonds broken in tension) hardly feel it. Measured at the true base, mu_r 0 -> 0.5 raises
#   the 60-degree specimen's peak by 2.6 uncertainties and its strain at the peak by 2.2 (packing 7; 2.6
#   and 1.5 averaged over packings 7, 8, 9), where a 5 % stronger cement gives 1.5 and 0.7; the 0-degree
#   specimen's peak moves by 0.3. So the base calibration cannot absorb it: the signature of mu_r left after
#   the base calibration (the chi^2 drop of the true mu_r, linearised) grows from 3.6 to 10 (docs/study.md).
EXTRA_TESTS = {
    "rolling_resistance": {"ucs_flaw60": {"flaw_angle_deg": 60}},
}


def campaign(size="small", scenario=None):
    """The synthetic lab campaign: intact (with lateral gauges and a crack count), short (h = w), flawed at 0
    degrees, intact at a 4x faster loading rate, and a Brazilian disc; then the extra tests of `scenario`
    (EXTRA_TESTS). The flaw is 2.4 mm wide, more than a particle diameter (1.2-1.8 mm for rmin 0.6 mm): a
    1.2 mm slot deletes a broken row of particles that the packing bridges, and the 'open flaw' then weakens
    the specimen by only ~8 % (against about 55 % for the 2.4 mm slot, as the reference study's 0-degree
    flaw), which leaves a flaw filling nothing to change."""
    if size == "small":
        w, h, fl, fw, d = 16, 32, 8, 2.4, 20
    else:
        w, h, fl, fw, d = 25, 50, 12.5, 2.4, 30
    sp = {"width_mm": w, "height_mm": h}
    rate = 0.2 / (h * 1e-3)       # 0.1 m/s per platen
    tests = [
        {"id": "ucs_intact", "kind": "ucs", "specimen": sp, "loading": {"strain_rate_per_s": rate}},
        {"id": "ucs_short", "kind": "ucs", "specimen": {"width_mm": w, "height_mm": w},
         "loading": {"strain_rate_per_s": rate}},
        {"id": "ucs_flaw0", "kind": "ucs", "specimen": sp,
         "flaw": {"angle_deg": 0, "length_mm": fl, "width_mm": fw}, "loading": {"strain_rate_per_s": rate}},
        {"id": "ucs_fast", "kind": "ucs", "specimen": sp, "loading": {"strain_rate_per_s": 4 * rate}},
        {"id": "bz", "kind": "brazilian", "specimen": {"diameter_mm": d}, "loading": {"strain_rate_per_s": rate},
         "curve": False, "results": ["tensile_strength_MPa"]},
    ]
    for tid, ch in (EXTRA_TESTS.get(scenario) or {}).items():
        t = {"id": tid, "kind": "ucs", "specimen": sp, "loading": {"strain_rate_per_s": rate}}
        if "flaw_angle_deg" in ch:
            t["flaw"] = {"angle_deg": ch["flaw_angle_deg"], "length_mm": fl, "width_mm": fw}
        tests.append(t)
    return tests, rate


def study_doc(size="small"):
    tests, rate = campaign(size)
    rmin = 0.0006 if size == "small" else 0.0005
    return {
        "name": "hidden",
        "measurements": "measurements.yaml",
        "model": {"params": os.path.join(POTENTIALS, "red_sandstone.yaml"),
                  "vars": {"rmin": rmin, "porosity": 0.21},
                  "loading": {"reference_strain_rate": rate, "platen_speed": 0.1}},
        "free": {"pb_emod": {"min": "10GPa", "max": "100GPa", "log": True},
                 "pb_tensile": {"min": "8MPa", "max": "150MPa", "log": True,
                                "tie": ["pb_shear", "pb_tensile_sd", "pb_shear_sd"]}},
    }


def make(name, outdir, binary, jobs=2, cache=None, size="small", noise=0.02, seed=1):
    eff, extra_vars, _ = SCENARIOS[name]
    truth = {"base": dict(TRUE_BASE), "effects": copy.deepcopy(eff), "vars": dict(extra_vars)}
    tests, _ = campaign(size, name)
    sd = study_doc(size)
    os.makedirs(outdir, exist_ok=True)
    synth.make_synthetic(outdir, tests, sd, truth, noise, seed, binary, jobs, cache, progress=False, name=name)
    with open(os.path.join(outdir, "study.yaml"), "w") as fh:
        fh.write(f"# Hidden-effect test '{name}': synthetic measurements (measurements.yaml) from cleave with "
                 f"{synth.describe_truth(truth)}; the study starts from the base model.\n")
        yaml.safe_dump(sd, fh, sort_keys=False)
    return os.path.join(outdir, "study.yaml"), truth


def cli(args, binary, log=None):
    cmd = [sys.executable or "/usr/bin/python3", "-m", "cleave_study"] + args + ["--cleave", binary]
    t0 = time.time()
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(filter(None, [TOOLS, os.environ.get("PYTHONPATH")])))
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    if log:
        with open(log, "w") as fh:
            fh.write(" ".join(cmd) + "\n" + p.stdout + "\n--- stderr ---\n" + p.stderr)
    return p.returncode, p.stdout, p.stderr, time.time() - t0


def run_scenario(name, outdir, binary, jobs=2, cache=None, size="small", calibrate=True):
    d = os.path.join(outdir, name)
    t0 = time.time()
    study, truth = make(name, d, binary, jobs, cache, size)
    res = {"name": name, "truth": truth, "dir": d}
    cache_args = ["--cache", cache] if cache else []
    rc, out, err, dt = cli(["diagnose", study, "-j", str(jobs), "-o", os.path.join(d, "diagnose"), "--quiet"]
                           + cache_args, binary, os.path.join(d, "diagnose.log"))
    res["diagnose_rc"], res["diagnose_seconds"] = rc, dt
    if rc != 0:
        res["error"] = err.strip()[-800:]
        return res
    with open(os.path.join(d, "diagnose", "report.yaml")) as fh:
        res["diagnose"] = yaml.safe_load(fh)
    hidden = list(SCENARIOS[name][0])
    if calibrate and hidden:
        rc, out, err, dt = cli(["calibrate", study, "--with", ",".join(hidden), "-j", str(jobs), "-o",
                                os.path.join(d, "calibrate"), "--quiet"] + cache_args, binary,
                               os.path.join(d, "calibrate.log"))
        res["calibrate_rc"], res["calibrate_seconds"] = rc, dt
        if rc != 0:
            res["error"] = err.strip()[-800:]
            return res
        with open(os.path.join(d, "calibrate", "report.yaml")) as fh:
            res["calibrate"] = yaml.safe_load(fh)
    res["seconds"] = time.time() - t0
    return res


def summary(res):
    """One line per scenario: ranking head, explained, error history, parameter recovery."""
    name = res["name"]
    if "diagnose" not in res:
        return f"{name}: diagnose failed: {res.get('error', '')[:300]}"
    dg = res["diagnose"]
    rk = dg.get("ranking") or []
    head = ", ".join(f"{r['effect']} {r['explained']:.2f}" for r in rk[:3])
    line = f"{name}: base model {dg['errors']['base_model']:.3g} -> base calibrated {dg['error']:.3g}; ranking: {head}; blamed: {dg.get('blamed')}"
    cal = res.get("calibrate")
    if cal:
        line += "; error history " + " -> ".join(f"{h['error']:.3g}" for h in cal["error_history"])
        pname = SCENARIOS[name][2]
        eff = list(SCENARIOS[name][0])[0]
        true_v = SCENARIOS[name][0][eff][pname]
        got = cal["model"]["effects"].get(eff, {}).get(pname)
        ident = cal.get("identifiable", {}).get(f"{eff}.{pname}")
        if got is not None:
            line += f"; {pname} {got:.4g} (true {true_v:g}, {100 * (got / true_v - 1):+.0f} %, identifiable: {ident})"
    line += f"; {res.get('seconds', 0):.0f} s"
    return line
