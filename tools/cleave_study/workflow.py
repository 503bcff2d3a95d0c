"""compare, diagnose and calibrate (docs/study.md for what each does and how)."""
from __future__ import annotations

import copy
import math
import os
import time

import numpy as np

from . import effects as fx
from . import extract
from .objective import Evaluator, Objective
from .optimize import Space, jacobian, levenberg_marquardt, uncertainty
from .runner import Runner, state
from .study import LabTest, Study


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
                "jobs": self.runner.jobs}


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


def _amplitude_map(eff):
    """Screening: the effect's change of the residuals is taken proportional to a = (v - off)/(default - off)
    of its first fitted parameter v (value space); returns (a_max, a -> value)."""
    p = eff.fitted()[0]
    off = p.off if p.off is not None else None
    if off is None or off == p.default:
        lo_a, hi_a = 0.0, 2.0
        return lo_a, hi_a, (lambda a: min(max(p.default * a if a > 0 else p.lo, p.lo), p.hi))
    span = p.default - off
    ends = [(p.lo - off) / span, (p.hi - off) / span]
    hi_a = max(ends)
    return 0.0, hi_a, (lambda a: min(max(off + a * span, p.lo), p.hi))


def _bounded_ls_with_amplitude(J, rw, zb, delta, a_hi, n_grid=41):
    """min over dz (base, bounded to [0,1]) and a in [0, a_hi] of |rw + J dz + a delta|: scan a, solve dz."""
    from .optimize import _solve
    best = (float(np.linalg.norm(rw)), 0.0, np.zeros(len(zb)))
    for a in np.linspace(0.0, a_hi, n_grid):
        base = rw + a * delta
        if J is not None and J.shape[1]:
            dz = _solve(J, base, zb, 1e-3, 0.5)
            val = float(np.linalg.norm(base + J @ dz))
        else:
            dz = np.zeros(0)
            val = float(np.linalg.norm(base))
        if val < best[0]:
            best = (val, float(a), dz)
    return best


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


def diagnose(sess):
    s = sess.study
    cfg = s.diagnose_cfg
    refine_top = int(cfg.get("refine_top", 3))
    refine_iter = int(cfg.get("refine_iter", 2))
    min_explained = float(cfg.get("min_explained", 0.5))
    significance = float(cfg.get("significance", 1.5))
    sess.runner.phase = "base model"
    start = sess.evaluate(sess.start_state(), "base model")
    sess.log(f"base model: error {start['error']:.3f}")
    base, fr, bspace = calibrate_base(sess, start)
    sess.log(f"base calibrated: error {base['error']:.3f}  {fmt_state(base['state'])}")
    Jb = fr.J if fr is not None else np.zeros((len(start['r']), 0))
    zb = bspace.to_z(base["state"]) if bspace is not None else np.zeros(0)
    rw_b = sess.obj.weighted(base["r"])
    Eb = base["error"]
    # --- screening probes
    cands = []
    skipped = []
    for name, eff in sorted(s.catalogue.items()):
        if name in s.effects_on:
            continue
        if not any(eff.applies_to(t) for t in s.tests):
            skipped.append({"effect": name, "reason": "no test of the set can feel it (requires: "
                            f"{eff.requires})"})
            continue
        if not eff.fitted():
            skipped.append({"effect": name, "reason": "no fitted parameter"})
            continue
        cands.append(eff)
    sess.runner.phase = "screening"
    probe_states = []
    for eff in cands:
        st = copy.deepcopy(base["state"])
        st["effects"][eff.name] = eff.defaults()
        probe_states.append(st)
    probes = sess.ev.evaluate(probe_states, "screening") if probe_states else []
    entries = {}
    for eff, st, out in zip(cands, probe_states, probes):
        prec = sess.record(st, out)
        failed = [t.id for t, res in zip(s.tests, out[2]) if not any(x.get("ok") for x in res)]
        e = {"effect": eff.name, "probe": prec, "failed_tests": failed}
        if failed:
            errs = [x.get("error") for res in out[2] for x in res if not x.get("ok")]
            e["error_text"] = (errs[0] or "")[:400]
            e["explained"] = 0.0
            e["method"] = "failed"
            e["best"] = prec
            entries[eff.name] = e
            sess.log(f"  {eff.name}: runs failed ({e['error_text'][:160]})")
            continue
        delta = sess.obj.weighted(prec["r"]) - rw_b
        lo_a, hi_a, a_to_v = _amplitude_map(eff)
        val, a, dz = _bounded_ls_with_amplitude(Jb, rw_b, zb, delta, hi_a)
        pred = 1.0 - (val / Eb) ** 2 if Eb > 0 else 0.0
        p0 = eff.fitted()[0]
        e.update(delta=delta, amplitude=a, screen_value=a_to_v(a), screen_dz=dz, predicted=max(pred, 0.0),
                 probe_explained=max(0.0, 1 - (prec["error"] / Eb) ** 2) if Eb > 0 else 0.0, p0=p0.name)
        e["best"] = prec if prec["error"] < Eb else base
        e["explained"] = max(e["predicted"], e["probe_explained"])
        e["method"] = "screening"
        entries[eff.name] = e
        sess.log(f"  screening {eff.name}: probe error {prec['error']:.3f}, predicted explained {pred:.2f} "
                 f"at {p0.name} = {e['screen_value']:.4g}")
    # --- local fits of the most promising effects
    order = sorted([e for e in entries.values() if e["method"] == "screening"], key=lambda e: -e["explained"])
    to_refine = [e for e in order[:refine_top] if e["explained"] >= 0.05]
    for e in to_refine:
        eff = s.catalogue[e["effect"]]
        sess.runner.phase = f"fit {eff.name}"
        st0 = copy.deepcopy(base["state"])
        vals = eff.defaults()
        vals[e["p0"]] = e["screen_value"]
        st0["effects"][eff.name] = vals
        if bspace is not None:
            zstart = np.clip(zb + e["screen_dz"], 0, 1)
            st0["base"] = bspace.to_state(zstart)["base"]
        eparams = _fitted_params(eff)
        space = Space(s, st0, base=bool(s.free), effect_params=eparams)
        z0 = space.to_z(st0)
        first = sess.ev.evaluate([st0], f"fit {eff.name}: start")[0]
        rw0 = sess.obj.weighted(first[0])
        # initial Jacobian: base columns from the base calibration, the effect's first parameter from the
        # screening probe (the residual change per unit of z), the others by finite differences
        nb = len(zb)
        J0 = np.zeros((len(rw0), len(z0)))
        if nb:
            J0[:, :nb] = Jb
        p = eff.fitted()[0]
        v = e["screen_value"]
        _, _, _ = _amplitude_map(eff)
        off = p.off if p.off is not None else 0.0
        span = (p.default - off) if p.default != off else p.default
        dv_dz = (v * (math.log(p.hi) - math.log(p.lo))) if p.log else (p.hi - p.lo)
        J0[:, nb] = e["delta"] * dv_dz / span
        if len(eparams) > 1:
            Jx, _ = jacobian(sess.ev, space, z0, rw0, sess.h, f"fit {eff.name}: sensitivities",
                             cols=range(nb + 1, len(z0)))
            J0[:, nb + 1:] = Jx[:, nb + 1:]
        fr2 = levenberg_marquardt(sess.ev, space, z0, r0=first, J0=J0, max_iter=refine_iter, h=sess.h,
                                  max_step=sess.max_step, label=f"fit {eff.name}", log=sess.log)
        rec = {"state": space.to_state(fr2.z), "r": fr2.r, "sim": fr2.sim, "results": fr2.results,
               "error": fr2.error}
        best = min([rec, e["probe"]], key=lambda x: x["error"])
        if best["error"] < e["best"]["error"]:
            e["best"] = best
        e["explained"] = max(0.0, 1 - (e["best"]["error"] / Eb) ** 2) if Eb > 0 else 0.0
        e["method"] = "local fit"
        e["J"] = fr2.J
        e["space"] = space
        e["z"] = fr2.z
        unc, corr = uncertainty(fr2.J, fr2.error, space.coords, fr2.z, [x[4] for x in sess.obj.entries])
        e["uncertainty"] = [u for u in unc if u["name"].startswith(eff.name + ".")]
        sess.log(f"  {eff.name}: fitted error {e['best']['error']:.3f}, explained {e['explained']:.2f}")
    # --- ranking
    ranking = []
    for e in sorted(entries.values(), key=lambda x: -x["explained"]):
        eff = s.catalogue[e["effect"]]
        params = dict(e["best"]["state"]["effects"].get(eff.name, eff.defaults())) if e["method"] != "screening" \
            else {**eff.defaults(), e.get("p0", eff.params[0].name): e.get("screen_value", eff.params[0].default)}
        item = {"effect": eff.name, "explained": round(float(e["explained"]), 4), "parameters": _round(params),
                "method": e["method"], "error": round(float(e["best"]["error"]), 4)}
        if e["method"] in ("local fit", "screening") and "best" in e:
            item["fixes"] = _fixes(sess.obj, base["r"], e["best"]["r"]) if e["method"] == "local fit" else \
                _fixes(sess.obj, base["r"], e["probe"]["r"])
        if "uncertainty" in e:
            item["identifiable"] = {u["name"].split(".", 1)[1]: bool(u["rel_std"] < 0.1 and not u["at_bound"])
                                    for u in e["uncertainty"]}
            item["uncertainty"] = {u["name"].split(".", 1)[1]: {"rel_std": round(u["rel_std"], 3),
                                                                "at_bound": u["at_bound"]} for u in e["uncertainty"]}
        if e.get("failed_tests"):
            item["failed"] = e["error_text"]
        item["blamed"] = bool(e["explained"] >= min_explained and Eb >= significance)
        ranking.append(item)
    blamed = [x["effect"] for x in ranking if x["blamed"]]
    # --- can the leaders be told apart?
    ambiguous = []
    fitted = [e for e in entries.values() if e["method"] == "local fit"]
    fitted.sort(key=lambda x: -x["explained"])
    if len(fitted) >= 2 and fitted[0]["explained"] >= 0.3:
        a, b = fitted[0], fitted[1]
        close = b["explained"] >= 0.3 and (a["explained"] - b["explained"]) < float(cfg.get("ambiguity", 0.15))
        if close:
            sess.runner.phase = "separating tests"
            sep = separating_tests(sess, a, b)
            ambiguous.append({"effects": [a["effect"], b["effect"]],
                              "explained": [round(a["explained"], 3), round(b["explained"], 3)],
                              "note": (f"{a['effect']} and {b['effect']} explain about the same share of the error "
                                       f"with the given tests: they cannot be told apart"), "separating_tests": sep})
    # --- what is left
    leader = ranking[0] if ranking else None
    left_rec = entries[leader["effect"]]["best"] if leader and leader["blamed"] else base
    unexplained = _residual_summary(sess.obj, left_rec["r"])
    return {"command": "diagnose", "start": start, "base": base, "final": base, "ranking": ranking,
            "blamed": blamed, "ambiguous": ambiguous, "skipped": skipped, "unexplained": unexplained,
            "entries": entries, "significance": significance, "min_explained": min_explained,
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
        oa = sess.obj.sim_observables([res[2 * k]])[t.id]
        ob_ = sess.obj.sim_observables([res[2 * k + 1]])[t.id]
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
    s = sess.study
    for e in with_effects:
        if e not in s.catalogue:
            raise ValueError(f"unknown effect '{e}' (catalogue: {', '.join(sorted(s.catalogue))})")
    history = []
    sess.runner.phase = "base model"
    start = sess.evaluate(sess.start_state(), "base model")
    history.append({"stage": "base model", "error": start["error"], "state": start["state"]})
    sess.log(f"base model: error {start['error']:.3f}")
    base, fr, bspace = calibrate_base(sess, start)
    history.append({"stage": "base calibrated", "error": base["error"], "state": base["state"]})
    sess.log(f"base calibrated: error {base['error']:.3f}  {fmt_state(base['state'])}")
    Jb = fr.J if fr is not None else None
    zb = bspace.to_z(base["state"]) if bspace is not None else np.zeros(0)
    rw_b = sess.obj.weighted(base["r"])
    cur = base
    eparams = []
    # add the effects one by one: at their defaults, then at the amplitude of the first parameter (and the
    # base shift) that the linearised model predicts best (the start of the joint fit)
    for name in with_effects:
        eff = s.catalogue[name]
        sess.runner.phase = f"+ {name}"
        st = copy.deepcopy(cur["state"])
        st["effects"][name] = eff.defaults()
        added = sess.evaluate(st, f"+ {name}")
        sess.log(f"+ {name} at its defaults: error {added['error']:.3f}")
        ok = all(any(x.get("ok") for x in res) for res in added["results"])
        if not ok:
            errs = [x.get("error") for res in added["results"] for x in res if not x.get("ok")]
            raise RuntimeError(f"runs with {name} on fail: {(errs[0] or '')[:600]}")
        if eff.fitted() and Jb is not None:
            rw_c = sess.obj.weighted(cur["r"])
            delta = sess.obj.weighted(added["r"]) - rw_c
            _, hi_a, a_to_v = _amplitude_map(eff)
            zc = bspace.to_z(cur["state"])
            val, a, dz = _bounded_ls_with_amplitude(Jb, rw_c, zc, delta, hi_a)
            st2 = copy.deepcopy(st)
            st2["effects"][name][eff.fitted()[0].name] = a_to_v(a)
            st2["base"] = bspace.to_state(np.clip(zc + dz, 0, 1))["base"]
            sess.log(f"  start from the sensitivity: {eff.fitted()[0].name} = {a_to_v(a):.4g} "
                     f"(predicted error {val:.3f})")
            added2 = sess.evaluate(st2, f"+ {name}")
            if added2["error"] < added["error"]:
                added = added2
        history.append({"stage": f"+ {name}", "error": added["error"], "state": added["state"]})
        cur = added
        eparams += _fitted_params(eff)
    # joint fit: base + all added effect parameters
    sess.runner.phase = "calibration"
    space = Space(s, cur["state"], base=bool(s.free), effect_params=eparams)
    z0 = space.to_z(cur["state"])
    first = (cur["r"], cur["sim"], cur["results"])
    rw0 = sess.obj.weighted(first[0])
    nb = len(zb)
    J0 = np.zeros((len(rw0), len(z0)))
    if nb and Jb is not None:
        J0[:, :nb] = Jb
    Jx, _ = jacobian(sess.ev, space, z0, rw0, sess.h, "calibration: sensitivities", cols=range(nb, len(z0)))
    J0[:, nb:] = Jx[:, nb:]
    fr2 = levenberg_marquardt(sess.ev, space, z0, r0=first, J0=J0,
                              max_iter=int(s.calibration_cfg.get("max_iter_effects", self_default(s))),
                              h=sess.h, max_step=sess.max_step, label="calibration", log=sess.log)
    final = {"state": space.to_state(fr2.z), "r": fr2.r, "sim": fr2.sim, "results": fr2.results,
             "error": fr2.error}
    if base["error"] < final["error"]:
        sess.log("calibration with the effects did not beat the base calibration")
    history.append({"stage": "calibrated (base + " + ", ".join(with_effects) + ")", "error": final["error"],
                    "state": final["state"]})
    sess.log(f"calibrated: error {final['error']:.3f}  {fmt_state(final['state'])}")
    unc, corr = uncertainty(fr2.J, fr2.error, space.coords, fr2.z, [x[4] for x in sess.obj.entries])
    for u in unc:
        u["identifiable"] = bool(u["rel_std"] < 0.1 and not u["at_bound"])
    return {"command": "calibrate", "start": start, "base": base, "final": final, "history": history,
            "uncertainty": unc, "correlation": corr.tolist(), "coords": [c.label for c in space.coords],
            "with": list(with_effects), "unexplained": _residual_summary(sess.obj, final["r"])}


def self_default(s):
    return int(s.calibration_cfg.get("max_iter", 5)) + 1


def fmt_state(st):
    parts = [f"{k}={v:.4g}" for k, v in st["base"].items()]
    for e, ps in st["effects"].items():
        parts.append(e + "(" + ", ".join(f"{k}={v:.4g}" for k, v in ps.items()) + ")")
    return " ".join(parts)


def _round(d):
    return {k: float(f"{v:.5g}") for k, v in d.items()}
