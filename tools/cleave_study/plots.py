"""Figures of the study reports (matplotlib, Agg): overlays with the five stages shaded, residual against
strain, normalised error bars, strength against dip angle, error history, effect ranking."""
from __future__ import annotations

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import extract  # noqa: E402

DPI = 110
STAGE_COLORS = ["#d9ecff", "#e4f5e0", "#fff4d6", "#fde0dd", "#eeeeee"]
STAGE_NAMES = ["1 closure", "2 linear", "3 stable growth", "4 unstable growth", "5 post-peak"]


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return os.path.basename(path)


def _stage_strains(st):
    if not st or "eps_c" not in st:
        return None
    return [st.get("eps_cc"), st.get("eps_ci"), st.get("eps_cd"), st.get("eps_c")]


def sim_curves(obj, test, results):
    """Prepared simulated curves of a test (one per seed)."""
    out = []
    for r in results:
        if r.get("ok"):
            try:
                out.append(extract.sim_curve(r, obj.smoothing, obj.seat_fraction, extract.uses_lateral(test),
                                             extract.uses_cracks(test)))
            except ValueError:
                pass
    return out


def overlay(path, obj, test, curves, labels, measured_obs, sims_obs):
    """Measured curve (or scalar markers) against the simulated ones; the measured curve's five stages
    shaded (from its own extraction), the simulated stage points marked."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    mc = obj.curves.get(test.id)
    st = obj.stages.get(test.id)
    xmax = 0.0
    if mc is not None:
        e, s = mc["strain"] * 100, mc["stress"] / 1e6
        xmax = max(xmax, float(e.max()))
        stg = _stage_strains(st) if test.kind == "ucs" else None
        if stg and all(x is not None and math.isfinite(x) for x in stg):
            edges = [0.0] + [x * 100 for x in stg] + [float(e.max())]
            for k in range(5):
                if edges[k + 1] > edges[k]:
                    ax.axvspan(edges[k], edges[k + 1], color=STAGE_COLORS[k], alpha=0.8, lw=0,
                               label=STAGE_NAMES[k])
        ax.plot(e, s, "k-", lw=1.6, label="measured")
    colors = ["C3", "C0", "C2", "C1", "C4"]
    for k, (cs, lab) in enumerate(zip(curves, labels)):
        for j, c in enumerate(cs):
            e, s = c["strain"] * 100, c["stress"] / 1e6
            xmax = max(xmax, float(e.max()))
            ax.plot(e, s, "-", color=colors[k % len(colors)], lw=1.2, label=lab if j == 0 else None)
            if test.kind == "ucs":
                o, r = extract.ucs_observables(c)
                for key, mk in (("eps_cc", "o"), ("eps_ci", "s"), ("eps_cd", "^"), ("eps_c", "v")):
                    x = r.get(key)
                    if x is not None and math.isfinite(x):
                        ax.plot([x * 100], [np.interp(x, c["strain"], c["stress"]) / 1e6], mk,
                                color=colors[k % len(colors)], ms=5, mfc="white")
    # scalar results without a curve
    for o, (v, sd, src) in measured_obs.items():
        if src != "result":
            continue
        if o in ("peak_strength", "tensile_strength"):
            ax.axhline(v, color="k", ls="--", lw=1.0, label=f"measured {extract.LABELS[o]} {v:.3g} MPa")
    ax.set_xlabel("axial strain (%)" if test.kind == "ucs" else "platen displacement / D (%)")
    ax.set_ylabel("axial stress (MPa)" if test.kind == "ucs" else "2F/(πDt) (MPa)")
    ax.set_title(f"{test.id}: {test.describe()}", fontsize=9)
    ax.set_xlim(0, xmax * 1.05 if xmax > 0 else None)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7, loc="best")
    ax.grid(alpha=0.3)
    return _save(fig, path)


def residual_strain(path, obj, tests, sim_by_test):
    """Simulated minus measured stress against strain (measured strain grid), one line per curve test."""
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    n = 0
    for t in tests:
        mc = obj.curves.get(t.id)
        if mc is None or not sim_by_test.get(t.id):
            continue
        c = sim_by_test[t.id][0]
        em, sm = mc["strain"], mc["stress"]
        ip = int(np.argmax(sm))
        emax = min(float(em[-1]), float(c["strain"][-1]))
        sel = em <= emax
        ss = np.interp(em[sel], c["strain"], c["stress"])
        ax.plot(em[sel] * 100, (ss - sm[sel]) / 1e6, "-", lw=1.2, label=t.id)
        ax.axvline(em[ip] * 100, color=ax.lines[-1].get_color(), ls=":", lw=0.8)
        n += 1
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("simulated - measured stress (MPa)")
    ax.set_title("residual against strain (dotted: measured peak)", fontsize=9)
    if n:
        ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def error_bars(path, obj, r, title="normalised residuals"):
    """One bar per (test, observable): r = (sim - meas)/u; |r| > 2 in red."""
    labels = [f"{t}:{o}" for t, o, _v, _u, _w in obj.entries]
    fig, ax = plt.subplots(figsize=(7.0, max(3.0, 0.22 * len(labels) + 1.0)))
    y = np.arange(len(labels))
    cols = ["#c0392b" if abs(x) > 2 else "#2e86c1" for x in r]
    ax.barh(y, np.clip(r, -12, 12), color=cols)
    ax.set_yticks(y)
    ax.set_yticklabels(labels, fontsize=7)
    ax.invert_yaxis()
    ax.axvline(0, color="k", lw=0.8)
    for x in (-2, 2):
        ax.axvline(x, color="grey", ls="--", lw=0.7)
    ax.set_xlabel("(simulated - measured) / uncertainty")
    ax.set_title(title, fontsize=9)
    return _save(fig, path)


def strength_angle(path, obj, tests, sims):
    """Peak strength against flaw dip angle (ucs tests): measured and each model; intact at the right."""
    ucs = [t for t in tests if t.kind == "ucs"]
    if not ucs:
        return None
    fig, ax = plt.subplots(figsize=(6.0, 4.0))

    def xpos(t):
        return 105.0 if t.flaw is None else t.flaw["angle"]
    mx = [(xpos(t), obj.measured[t.id]["peak_strength"][0]) for t in ucs if "peak_strength" in obj.measured[t.id]]
    if mx:
        mx.sort()
        ax.plot([a for a, _ in mx], [b for _, b in mx], "ks", ms=7, label="measured")
    marks = ["o", "^", "D", "v"]
    for k, (lab, sim) in enumerate(sims):
        pts = sorted((xpos(t), sim.get(t.id, {}).get("peak_strength", math.nan)) for t in ucs)
        ax.plot([a for a, _ in pts], [b for _, b in pts], marks[k % 4] + "-", ms=5, lw=1, label=lab)
    ax.set_xlabel("flaw dip angle (degrees; 105 = intact)")
    ax.set_ylabel("peak strength (MPa)")
    ax.set_xlim(-5, 110)
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    ax.set_title("strength against dip angle", fontsize=9)
    return _save(fig, path)


def error_history(path, history):
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
    x = np.arange(len(history))
    e = [h["error"] for h in history]
    ax.plot(x, e, "o-", color="C3")
    for xi, ei in zip(x, e):
        ax.annotate(f"{ei:.2f}", (xi, ei), textcoords="offset points", xytext=(0, 6), ha="center", fontsize=8)
    ax.set_xticks(x)
    ax.set_xticklabels([h["stage"].replace(" (", "\n(") for h in history], fontsize=7)
    ax.set_ylabel("overall error (weighted RMS of r)")
    ax.set_yscale("log")
    ax.axhline(1.0, color="grey", ls="--", lw=0.8)
    ax.set_title("error history: the error falls", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    return _save(fig, path)


def ranking(path, ranking_list):
    fig, ax = plt.subplots(figsize=(6.0, max(2.5, 0.35 * len(ranking_list) + 1)))
    names = [r["effect"] for r in ranking_list]
    vals = [r["explained"] for r in ranking_list]
    y = np.arange(len(names))
    ax.barh(y, vals, color=["#c0392b" if r.get("blamed") else "#7f8c8d" for r in ranking_list])
    ax.set_yticks(y)
    ax.set_yticklabels(names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlim(0, 1)
    ax.set_xlabel("share of the base-calibrated error removed (1 - (E_effect/E_base)^2)")
    ax.set_title("which effect explains the remaining error (red: blamed)", fontsize=9)
    return _save(fig, path)
