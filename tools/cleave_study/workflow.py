"""compare, diagnose and calibrate (docs/study.md for what each does and how)."""
from __future__ import annotations

import copy
import math
import os
import time

import numpy as np

from . import effects as fx
from . import extract
from .objective import Evaluator, Objective, f_test
from .optimize import LM, Space, broyden, fd_column, jacobian, levenberg_marquardt, run_lms, uncertainty, valid
from .runner import Runner, state
from .study import Study


class Session:
    def __init__(self, study_path, jobs=1, outdir="report", binary=None, cache_dir=None, progress=True,
                 log=None, study=None):
        self.t0 = time.time()
        self.study = study or Study(study_path)
        self.obj = Objective(self.study)
        self.outdir = os.path.abspath(outdir)
        os.makedirs(self.outdir, exist_ok=True)
        cache_dir = cache_dir or os.environ.get("CLEAVE_STUDY_CACHE") or os.path.join(self.outdir, "runs")
        self.log = log or (lambda m: print(m, flush=True))
        self.runner = Runner(self.study, binary, jobs, cache_dir, progress)
        self.ev = Evaluator(self.study, self.runner, self.obj)
        cfg = self.study.calibration_cfg
        self.h = float(cfg.get("step", 0.08))
        self.max_iter = int(cfg.get("max_iter", 5))
        self.max_step = float(cfg.get("max_step", 0.3))

    def start_state(self):
        return state(self.study.start_values(), self.study.effects_on)

    def record(self, st, out):
        r, sim, res = out
        return {"state": copy.deepcopy(st), "r": r, "sim": sim, "results": res, "error": self.obj.error(r)}

    def evaluate(self, st, label):
        return self.record(st, self.ev.evaluate([st], label)[0])

    def fit(self, st0, effect_params=(), base=True, J0=None, r0=None, label="calibration", max_iter=None):
        space = Space(self.study, st0, base=base, effect_params=effect_params)
        z0 = space.to_z(st0)
        fr = levenberg_marquardt(self.ev, space, z0, r0=r0, J0=J0, max_iter=max_iter or self.max_iter, h=self.h,
                                 max_step=self.max_step, label=label, log=self.log)
        best = space.to_state(fr.z)
        rec = {"state": best, "r": fr.r, "sim": fr.sim, "results": fr.results, "error": fr.error}
        return rec, fr, space

    def timing(self):
        return {"wall_seconds": round(time.time() - self.t0, 1), "runs_executed": self.runner.n_run,
                "runs_cached": self.runner.n_cached, "cpu_seconds_in_runs": round(self.runner.cpu_seconds, 1),
                "wall_seconds_in_runs": round(self.runner.wall_in_runs, 1), "jobs": self.runner.jobs}


# --------------------------------------------------------------------------------------------------------
def compare(sess):
    st = sess.start_state()
    sess.runner.phase = "compare"
    rec = sess.evaluate(st, "compare")
    return {"command": "compare", "final": rec, "start": rec}


def calibrate_base(sess, start_rec):
    """Fit the free base parameters from the start state. Returns (record, FitResult, space)."""
    if not sess.study.free:
        return start_rec, None, None
    sess.runner.phase = "base calibration"
    st = start_rec["state"]
    rec, fr, space = sess.fit(st, (), True, r0=(start_rec["r"], start_rec["sim"], start_rec["results"]),
                              label="base calibration")
    return rec, fr, space


def _fitted_params(eff):
    return [(eff.name, p.name) for p in eff.fitted()]


def _fixes(obj, r_before, r_after, top=4):
    """The observables (test/obs) whose |residual| fell most: what an effect fixes."""
    out = []
    for i, (tid, o, _v, _u, _w) in enumerate(obj.entries):
        d = abs(r_before[i]) - abs(r_after[i])
        out.append((d, tid, o, float(r_before[i]), float(r_after[i])))
    out.sort(reverse=True)
    return [{"test": t, "observable": o, "stage": extract.STAGE.get(o, ""), "residual_before": round(a, 2),
             "residual_after": round(b, 2)} for d, t, o, a, b in out[:top] if d > 0.3]


def _residual_summary(obj, r, top=6, threshold=2.0):
    """Where a residual is large: entries with |r| above threshold, largest first."""
    idx = np.argsort(-np.abs(r))
    out = []
    for i in idx[:top]:
        if abs(r[i]) < threshold:
            break
        tid, o, v, u, w = obj.entries[i]
        out.append({"test": tid, "observable": o, "stage": extract.STAGE.get(o, ""), "residual": round(float(r[i]), 2),
                    "measured": v, "direction": "model too high" if r[i] > 0 else "model too low"})
    return out


LEVEL_OBS = ("peak_strength", "tensile_strength", "E_t50")


def rec_error(rec):
    return rec["error"]


def base_jacobian(sess, base, bspace):
    """Fresh finite-difference Jacobian of the base parameters at the calibrated point (the start of every
    effect's fit)."""
    rw_b = sess.obj.weighted(base["r"])
    if bspace is None:
        return np.zeros((len(rw_b), 0)), np.zeros(0)
    zb = bspace.to_z(base["state"])
    sess.runner.phase = "base sensitivities"
    Jb, _ = jacobian(sess.ev, bspace, zb, rw_b, sess.h, "base sensitivities", r0=base["r"])
    return Jb, zb


def prepare_fits(sess, base, Jb, zb, groups, probe_u=(0.3, 0.6, 0.9), trials=2):
    """For each group of effects: switch them on at probe values on the calibrated base (a one-effect group:
    its first fitted parameter at each fraction `probe_u` of the way from off to its far bound, or at each of
    its `probes:` values; a group of several effects: each at the middle fraction; the other parameters at
    their defaults), run them, adapt the base to each probe (below), keep the best probe of each group as the
    start of its fit, take finite differences of every effect parameter there (all groups in one batch per
    stage), and set up an LM fit of the base and effect parameters. Several probes per effect because the
    error is not convex in an effect's parameter: a strong effect (a wide Weibull tail, many microcracks)
    and a mild one lie in different valleys of the base parameters, and a local fit from a single probe
    stays in the valley it starts in. Returns, per group, a dict with `probe` (record of the start),
    `probes` (every probe's record), `lm` (or None) and `failed` (text or None)."""
    s = sess.study
    us = [probe_u] if isinstance(probe_u, (int, float)) else list(probe_u)
    states, owner = [], []
    for gi, g in enumerate(groups):
        for k in range(len(us) if len(g) == 1 else 1):
            st = copy.deepcopy(base["state"])
            for name in g:
                eff = s.catalogue[name]
                p0 = eff.fitted()[0]
                vals = eff.defaults()
                if len(g) == 1:
                    vals[p0.name] = p0.probes[k] if p0.probes and k < len(p0.probes) else p0.u_to_value(us[k])
                else:
                    vals[p0.name] = p0.probes[0] if p0.probes else p0.u_to_value(us[len(us) // 2])
                st["effects"][name] = vals
            states.append(st)
            owner.append(gi)
        g0 = s.catalogue[g[0]].fitted()[0]
        if len(g) == 1 and g0.probes and len(g0.probes) > len(us):
            for v in g0.probes[len(us):]:
                st = copy.deepcopy(base["state"])
                vals = s.catalogue[g[0]].defaults()
                vals[g0.name] = v
                st["effects"][g[0]] = vals
                states.append(st)
                owner.append(gi)
    sess.runner.phase = "probes"
    outs = sess.ev.evaluate(states, "probes") if states else []
    recs = [sess.record(st, out) for st, out in zip(states, outs)]
    nb = len(zb)
    # level adaptation: an effect that moves the overall strength or stiffness a lot (microcracks, a weak
    # tail of strengths) needs the base to follow before its shape can be judged: `level_steps` (3)
    # Gauss-Newton steps of the base parameters on the "level" observables only (peak and tensile
    # strengths, E_t50) with the base Jacobian's rows (Broyden-updated), all probes in one batch per step;
    # a step is kept when it lowers the probe's error.
    level = np.array([o in LEVEL_OBS for _t, o, _v, _u, _w in sess.obj.entries])
    adapt = int(s.diagnose_cfg.get("level_steps", 3))
    Js = [Jb.copy() for _ in recs]
    if nb and level.any() and adapt > 0:
        from .optimize import _solve
        space_b = Space(s, base["state"], base=True)
        for step in range(adapt):
            todo, new_states = [], []
            for k, rec in enumerate(recs):
                if any(not x.get("ok") for r in rec["results"] for x in r):
                    continue
                rw = sess.obj.weighted(rec["r"])
                zc = space_b.to_z(rec["state"])
                dz = _solve(Js[k][level], rw[level], zc, 1e-3, 0.5)
                if np.max(np.abs(dz)) < 0.005:
                    continue
                st = copy.deepcopy(rec["state"])
                st["base"] = space_b.to_state(np.clip(zc + dz, 0, 1))["base"]
                todo.append((k, dz, rw))
                new_states.append(st)
            if not new_states:
                break
            sess.runner.phase = "probes, base adapted"
            outs2 = sess.ev.evaluate(new_states, f"probes, base adapted ({step + 1})")
            for (k, dz, rw), st, out in zip(todo, new_states, outs2):
                nrec = sess.record(st, out)
                rwn = sess.obj.weighted(nrec["r"])
                Js[k] = broyden(Js[k], rwn - rw, dz, valid(nrec["r"], rec["r"]))
                if nrec["error"] < rec_error(recs[k]):
                    recs[k] = nrec
    # the best probe of each group (runs that failed count last)
    def _rank(k):
        bad = any(not x.get("ok") for r in recs[k]["results"] for x in r)
        return (bad, recs[k]["error"])
    res = []
    for gi, g in enumerate(groups):
        ks = [k for k in range(len(recs)) if owner[k] == gi]
        k = min(ks, key=_rank)
        rec = recs[k]
        st = rec["state"]
        item = {"group": g, "probe": rec, "probes": [recs[j] for j in ks], "lm": None, "failed": None}
        bad = [x.get("error") for r in rec["results"] for x in r if not x.get("ok")]
        if bad:
            item["failed"] = (bad[0] or "run failed")[:400]
        else:
            eparams = [ep for name in g for ep in _fitted_params(s.catalogue[name])]
            space = Space(s, st, base=bool(s.free), effect_params=eparams)
            z0 = space.to_z(st)
            J0 = np.zeros((len(rec["r"]), len(z0)))
            if nb:
                J0[:, :nb] = Js[k]
            item["lm"] = LM(sess.ev, space, z0, (rec["r"], rec["sim"], rec["results"]), J0, sess.h, sess.max_step,
                            0.01, "fit " + "+".join(g), sess.log, trials=trials)
        res.append(item)
    fd = [(item["lm"], j) for item in res if item["lm"] is not None for j in range(nb, len(item["lm"].z))]
    if fd:
        sess.runner.phase = "effect sensitivities"
        pts = []
        for lm, j in fd:
            zz = lm.z.copy()
            hj = sess.h if zz[j] + sess.h <= 1 else -sess.h
            zz[j] += hj
            pts.append((lm.space.to_state(zz), hj))
        outs = sess.ev.evaluate([p[0] for p in pts], "effect sensitivities")
        for (lm, j), (st, hj), out in zip(fd, pts, outs):
            lm.J[:, j] = fd_column(sess.obj.weighted(out[0]), lm.rw, hj, valid(out[0], lm.r))
    return res


def probe_fractions(cfg):
    """The probe fractions of diagnose/calibrate: `diagnose: probes: [..]` (default 0.3, 0.6, 0.9 of the way
    from an effect's off value to its far bound), or a single `probe:`."""
    if "probes" in cfg:
        return [float(u) for u in cfg["probes"]]
    if "probe" in cfg:
        return [float(cfg["probe"])]
    return [0.3, 0.6, 0.9]


def diagnose(sess):
    """Base calibration, then for every catalogued effect that is off: a probe run and a local fit of the
    effect's parameters with the base ones (all effects' fits advanced together), ranked by the share of
    the base-calibrated error they remove (docs/study.md)."""
    s = sess.study
    cfg = s.diagnose_cfg
    refine_iter = int(cfg.get("fit_iter", 8))
    keep_after = int(cfg.get("keep_after", 2))   # from this iteration on, stalled fits are stopped
    min_explained = float(cfg.get("min_explained", 0.5))
    significance = float(cfg.get("min_delta_chi2", 9.0))   # used only when no degree of freedom is left
    alpha = float(cfg.get("significance", 0.003))            # p-value of the F test (about 3 sigma)
    probe_u = probe_fractions(cfg)
    sess.runner.phase = "base model"
    start = sess.evaluate(sess.start_state(), "base model")
    sess.log(f"base model: error {start['error']:.3f}")
    base, fr, bspace = calibrate_base(sess, start)
    sess.log(f"base calibrated: error {base['error']:.3f}  {fmt_state(base['state'])}")
    Eb = max(base["error"], 1e-12)
    Jb, zb = base_jacobian(sess, base, bspace)
    # candidates
    cands, skipped = [], []
    for name, eff in sorted(s.catalogue.items()):
        if name in s.effects_on:
            continue
        if not any(eff.applies_to(t) for t in s.tests):
            skipped.append({"effect": name, "reason": f"no test of the set can feel it (requires {eff.requires})"})
            continue
        if not eff.fitted():
            skipped.append({"effect": name, "reason": "no fitted parameter"})
            continue
        cands.append(eff)
    fits = prepare_fits(sess, base, Jb, zb, [[eff.name] for eff in cands], probe_u)
    entries, lms = {}, []
    for eff, item in zip(cands, fits):
        rec = item["probe"]
        p0 = eff.fitted()[0]
        e = {"effect": eff.name, "probe": rec, "p0": p0.name, "best": base, "explained": 0.0}
        entries[eff.name] = e
        if item["failed"]:
            e.update(error_text=item["failed"], method="failed")
            sess.log(f"  {eff.name}: runs failed ({e['error_text'][:200]})")
            continue
        sess.log(f"  probes {eff.name}: " + ", ".join(f"{p0.name} = {pr['state']['effects'][eff.name][p0.name]:.4g}: "
                                                     f"error {pr['error']:.3f}" for pr in item["probes"])
                 + f"; fit from {p0.name} = {rec['state']['effects'][eff.name][p0.name]:.4g}")
        e["probes"] = [{"value": float(f"{pr['state']['effects'][eff.name][p0.name]:.5g}"),
                        "error": round(float(pr["error"]), 4)} for pr in item["probes"]]
        e["method"] = "local fit"
        e["space"] = item["lm"].space
        lms.append((e, item["lm"]))
    def prune(fits, it):
        # from iteration `keep_after` on, stop the fits that have stalled without beating the base model (the
        # error fell by less than 3 % over the last two iterations and is not below 97 % of the base error)
        # and the hopeless ones (still above 1.5 x the base error, less than 15 % gained over two iterations)
        if it < keep_after:
            return
        for lm in fits:
            if lm.done:
                continue
            g = lm.last_gain(2)
            if (g < 0.03 and lm.err >= 0.97 * Eb) or (lm.err > 1.5 * Eb and g < 0.15):
                lm.done = True
                sess.log(f"  {lm.label}: stopped (error {lm.err:.3f}, {100 * g:.0f} % gained in two steps)")

    run_lms(sess.ev, [lm for _, lm in lms], refine_iter, "effect fits", prune)
    for e, lm in lms:
        f = lm.result()
        rec = {"state": lm.space.to_state(f.z), "r": f.r, "sim": f.sim, "results": f.results, "error": f.error}
        e["fit"] = rec
        e["best"] = rec if rec["error"] < Eb else base
        e["explained"] = max(0.0, 1 - (e["best"]["error"] / Eb) ** 2)
        e["J"] = f.J
        e["z"] = f.z
        unc, _ = uncertainty(f.J, f.error, lm.space.coords, f.z, [x[4] for x in sess.obj.entries])
        e["uncertainty"] = [u for u in unc if u["name"].startswith(e["effect"] + ".")]
        e["fit_history"] = [round(h[1], 4) for h in f.history]
        sess.log(f"  {e['effect']}: fitted error {rec['error']:.3f}, explained {e['explained']:.2f}")
    # --- ranking
    ranking = []
    for e in sorted(entries.values(), key=lambda x: -x["explained"]):
        eff = s.catalogue[e["effect"]]
        st = e.get("fit", e["probe"])["state"]
        params = dict(st["effects"].get(eff.name, eff.defaults()))
        item = {"effect": eff.name, "explained": round(float(e["explained"]), 4), "parameters": _round(params),
                "error": round(float(e.get("fit", e["probe"])["error"]), 4), "method": e["method"]}
        item["probe_error"] = round(float(e["probe"]["error"]), 4)
        if e.get("probes"):
            item["probes"] = e["probes"]
        if e["method"] == "local fit":
            item["fixes"] = _fixes(sess.obj, base["r"], e["fit"]["r"])
            item["base_parameters"] = _round(e["fit"]["state"]["base"])
            item["identifiable"] = {u["name"].split(".", 1)[1]: bool(u["rel_std"] < 0.1 and not u["at_bound"])
                                    for u in e["uncertainty"]}
            item["uncertainty"] = {u["name"].split(".", 1)[1]: {"rel_std": round(u["rel_std"], 3),
                                                                "at_bound": u["at_bound"]} for u in e["uncertainty"]}
        if e["method"] == "failed":
            item["failed"] = e["error_text"]
        n_eff = sess.obj.n_eff
        chi2_b, chi2_e = n_eff * Eb ** 2, n_eff * float(e["best"]["error"]) ** 2
        dchi2 = chi2_b - chi2_e
        item["delta_chi2"] = round(dchi2, 2)
        # significance: the effect's fit against the base calibration, the noise level estimated from the
        # fit's own residual when that is below the stated uncertainties (F test), else the stated ones (chi^2
        # test; objective.f_test); with no degree of freedom left, the chi^2 drop in the stated uncertainties
        if e["method"] == "local fit":
            k = len(e["space"].coords)
            p = sum(1 for c in e["space"].coords if c.kind == "effect")
            nu = n_eff - k
        else:
            p, nu = 0, 0
        F, pval, noise = f_test(chi2_b, chi2_e, p, nu)
        if nu >= 1 and p >= 1:
            item["f_test"] = {"F": round(F, 3) if math.isfinite(F) else None, "dof": [p, round(nu, 1)],
                              "p_value": float(f"{pval:.3g}"), "noise_variance": round(noise, 4)}
            significant = pval <= alpha
        else:
            significant = dchi2 >= significance
        item["significant"] = bool(significant)
        item["blamed"] = bool(e["explained"] >= min_explained and significant)
        ranking.append(item)
    blamed = [x["effect"] for x in ranking if x["blamed"]]
    # --- can the leaders be told apart?
    ambiguous = []
    fitted = sorted([e for e in entries.values() if e["method"] == "local fit"], key=lambda x: -x["explained"])
    if len(fitted) >= 2 and fitted[0]["explained"] >= 0.3:
        a, b = fitted[0], fitted[1]
        if b["explained"] >= 0.3 and (a["explained"] - b["explained"]) < float(cfg.get("ambiguity", 0.15)):
            sess.runner.phase = "separating tests"
            sep = separating_tests(sess, a, b)
            ambiguous.append({"effects": [a["effect"], b["effect"]],
                              "explained": [round(a["explained"], 3), round(b["explained"], 3)],
                              "note": (f"{a['effect']} and {b['effect']} remove about the same share of the error "
                                       "with the given tests: they cannot be told apart"), "separating_tests": sep})
    leader = ranking[0] if ranking else None
    left_rec = entries[leader["effect"]]["best"] if leader and leader["blamed"] else base
    unexplained = _residual_summary(sess.obj, left_rec["r"])
    return {"command": "diagnose", "start": start, "base": base, "final": base, "ranking": ranking,
            "blamed": blamed, "ambiguous": ambiguous, "skipped": skipped, "unexplained": unexplained,
            "entries": entries, "significance": significance, "alpha": alpha, "min_explained": min_explained,
            "base_fit": fr, "leader_record": left_rec}


def separating_tests(sess, a, b):
    """Simulate candidate extra tests with each effect's fitted model; rank by how differently they come out
    (RMS over the test's observables of the difference divided by the error floors)."""
    s = sess.study
    cands = []
    seen = set()
    for e in (a, b):
        for spec in s.catalogue[e["effect"]].separating_tests:
            t = make_test(s, spec)
            if t is None or spec.get("name") in seen:
                continue
            seen.add(spec.get("name"))
            cands.append((spec, t))
    if not cands:
        return []
    states = [a["best"]["state"], b["best"]["state"]]
    jobs = [(t, st) for _, t in cands for st in states]
    res = sess.runner.run_many(jobs, "separating tests")
    out = []
    for k, (spec, t) in enumerate(cands):
        oa = sess.obj.sim_observables([res[2 * k]], [t])[t.id]
        ob_ = sess.obj.sim_observables([res[2 * k + 1]], [t])[t.id]
        diffs = {}
        for o in set(oa) & set(ob_):
            x, y = oa[o], ob_[o]
            if not (math.isfinite(x) and math.isfinite(y)) or sess.obj.weights.get(o, 0) <= 0:
                continue
            rel, ab = sess.obj.floors.get(o, (0.05, 0.0))
            u = max(rel * abs(0.5 * (x + y)), ab, 1e-12)
            diffs[o] = (x - y) / u
        score = math.sqrt(sum(v * v for v in diffs.values()) / len(diffs)) if diffs else 0.0
        top = sorted(diffs.items(), key=lambda kv: -abs(kv[1]))[:3]
        out.append({"test": spec.get("name"), "kind": spec.get("kind"), "note": spec.get("note", ""),
                    "separation": round(score, 2),
                    "predicted": {o: {a["effect"]: round(oa[o], 4), b["effect"]: round(ob_[o], 4)} for o, _ in top}})
    out.sort(key=lambda x: -x["separation"])
    return out


def make_test(study, spec):
    """A LabTest for a separating-test spec of an effect file, built from a test of the study."""
    base = spec.get("base", "any")
    kind = spec.get("kind", "ucs")
    pool = [t for t in study.tests if t.kind == "ucs"] or list(study.tests)
    if base == "intact":
        pool = [t for t in pool if t.flaw is None] or pool
    elif base == "flawed":
        pool = [t for t in pool if t.flaw is not None]
        if not pool:
            return None
    src = pool[0]
    t = copy.copy(src)
    t.id = "sep:" + str(spec.get("name", kind))
    t.kind = kind
    t.curve = None
    t.scalars = {}
    t.force_lateral = True  # a proposed test records the full curve with lateral gauges
    ch = spec.get("change") or {}
    if kind == "brazilian":
        if any(x.kind == "brazilian" for x in study.tests):
            return None  # already in the set
        t.diameter = src.diameter or src.width
        t.flaw = None
    else:
        if t.width is None:
            t.width, t.height = src.diameter, 2 * src.diameter
        if ch.get("height") == "width":
            t.height = t.width
        if "flaw_angle" in ch and t.flaw is not None:
            t.flaw = dict(t.flaw)
            t.flaw["angle"] = float(ch["flaw_angle"])
            if any(x.flaw is not None and abs(x.flaw["angle"] - t.flaw["angle"]) < 1 for x in study.tests):
                return None
        if "strain_rate_factor" in ch:
            ref = src.strain_rate or study.reference_rate
            t.platen_speed = None
            if ref and study.reference_rate and study.reference_speed:
                t.strain_rate = ref * float(ch["strain_rate_factor"])
            else:
                sp = study.reference_speed or si_var(study, "platen_speed")
                t.strain_rate = None
                t.platen_speed = sp * float(ch["strain_rate_factor"])
    return t


def si_var(study, name):
    from .units import si
    return si(study.fixed_vars.get(name, study.file_params.get(name)), name)


def calibrate(sess, with_effects):
    """Base calibration, then the effects added (at their probe values, the base as calibrated) and the base
    and effect parameters fitted together. The first steps are those of diagnose's fit of the same effect
    (so a diagnose in the same cache makes them free); the fit then goes on for `calibration: max_iter_effects`
    iterations (default 10, two damping levels per step)."""
    s = sess.study
    for e in with_effects:
        if e not in s.catalogue:
            raise ValueError(f"unknown effect '{e}' (catalogue: {', '.join(sorted(s.catalogue))})")
        if e in s.effects_on:
            raise ValueError(f"effect '{e}' is already on in the study")
        if not s.catalogue[e].fitted():
            raise ValueError(f"effect '{e}' has no fitted parameter")
    history = []
    sess.runner.phase = "base model"
    start = sess.evaluate(sess.start_state(), "base model")
    history.append({"stage": "base model", "error": start["error"], "state": start["state"]})
    sess.log(f"base model: error {start['error']:.3f}")
    base, fr, bspace = calibrate_base(sess, start)
    history.append({"stage": "base calibrated", "error": base["error"], "state": base["state"]})
    sess.log(f"base calibrated: error {base['error']:.3f}  {fmt_state(base['state'])}")
    Jb, zb = base_jacobian(sess, base, bspace)
    probe_u = probe_fractions(s.diagnose_cfg)
    item = prepare_fits(sess, base, Jb, zb, [list(with_effects)], probe_u)[0]
    if item["failed"]:
        raise RuntimeError(f"runs with {', '.join(with_effects)} on fail: {item['failed']}")
    added = item["probe"]
    history.append({"stage": "+ " + ", ".join(with_effects) + " (added)", "error": added["error"],
                    "state": added["state"]})
    sess.log(f"+ {', '.join(with_effects)}: error {added['error']:.3f}")
    lm = item["lm"]
    # the same steps as diagnose's fit of the effect (cached when diagnose ran in the same cache), continued
    sess.runner.phase = "calibration"
    n_total = int(s.calibration_cfg.get("max_iter_effects", 10))
    run_lms(sess.ev, [lm], n_total, "calibration")
    f = lm.result()
    final = {"state": lm.space.to_state(f.z), "r": f.r, "sim": f.sim, "results": f.results, "error": f.error}
    if final["error"] > base["error"]:
        sess.log("the fit with the effects did not beat the base calibration")
    history.append({"stage": "calibrated (base + " + ", ".join(with_effects) + ")", "error": final["error"],
                    "state": final["state"]})
    sess.log(f"calibrated: error {final['error']:.3f}  {fmt_state(final['state'])}")
    unc, corr = uncertainty(f.J, f.error, lm.space.coords, f.z, [x[4] for x in sess.obj.entries])
    for u in unc:
        u["identifiable"] = bool(u["rel_std"] < 0.1 and not u["at_bound"])
        u["method"] = "linearised (Jacobian)"
    tol = float(s.calibration_cfg.get("identifiable_within", 0.2))
    prof = profile_check(sess, lm, final, tol)
    for u in unc:
        if u["name"] in prof:
            u.update(prof[u["name"]])
    return {"command": "calibrate", "start": start, "base": base, "final": final, "history": history,
            "uncertainty": unc, "correlation": corr.tolist(), "coords": [c.label for c in lm.space.coords],
            "with": list(with_effects), "unexplained": _residual_summary(sess.obj, final["r"]),
            "fit_history": [round(h[1], 4) for h in f.history]}


def profile_check(sess, lm, final, tol=0.2):
    """Identifiability of each fitted effect parameter at +-tol (20 %): runs with the parameter x (1 + tol)
    and x / (1 + tol) (the rest as fitted), the base parameters re-adapted along the fit's Jacobian (the
    linearised profile). Identifiable when both profile errors exceed the fit's by 2 sigma
    (E_p^2 - E^2 >= 4 / n_eff) and neither run fits better, and the value is not at a bound."""
    sp = lm.space
    nb = sum(1 for c in sp.coords if c.kind == "base")
    jobs = []
    for j, c in enumerate(sp.coords):
        if c.kind != "effect":
            continue
        v = fx.from_unit(float(lm.fr.z[j]), c.lo, c.hi, c.log)
        for fac in (1 + tol, 1 / (1 + tol)):
            st = copy.deepcopy(final["state"])
            vv = min(max(v * fac, c.lo), c.hi)
            st["effects"][c.effect][c.name] = vv
            jobs.append((c, fac, vv, st))
    if not jobs:
        return {}
    sess.runner.phase = "identifiability"
    outs = sess.ev.evaluate([j[3] for j in jobs], "identifiability (+-%d %%)" % round(100 * tol))
    Jb = lm.fr.J[:, :nb]
    z_base = lm.fr.z[:nb]
    E2 = final["error"] ** 2
    need = 4.0 / sess.obj.n_eff
    out = {}
    from .optimize import _solve
    for (c, fac, vv, st), o in zip(jobs, outs):
        rw = sess.obj.weighted(o[0])
        raw = float(np.linalg.norm(rw))
        if nb:
            dz = _solve(Jb, rw, z_base, 1e-3, 0.3)
            prof = float(np.linalg.norm(rw + Jb @ dz))
        else:
            prof = raw
        prof = min(prof, raw)
        d = out.setdefault(c.label, {"profile": [], "identifiable_profile": True})
        d["profile"].append({"value": float(f"{vv:.5g}"), "error_raw": round(raw, 4), "error_profile": round(prof, 4)})
        if raw < final["error"] or prof ** 2 - E2 < need or vv in (c.lo, c.hi):
            d["identifiable_profile"] = False
    for k, d in out.items():
        d["identifiable"] = d["identifiable_profile"]
        d["method"] = f"profile at +-{100 * tol:.0f} % (base re-adapted linearly); 2 sigma = E^2 + {need:.3f}"
    return out


def fmt_state(st):
    parts = [f"{k}={v:.4g}" for k, v in st["base"].items()]
    for e, ps in st["effects"].items():
        parts.append(e + "(" + ", ".join(f"{k}={v:.4g}" for k, v in ps.items()) + ")")
    return " ".join(parts)


def _round(d):
    return {k: float(f"{v:.5g}") for k, v in d.items()}
