"""Dip-angle sweep figures (Figs. 5-8 of the reference study) from a results table.

The results CSV (one row per run; several rows of one angle are averaged, with the spread as error bars)::

    dip_angle_deg,peak_strength_MPa,peak_strain_percent,E_GPa,n_cracks,n_tensile,n_shear,n_bonds,n_broken,damage_D
    0,45.1,0.95,4.1,3100,2500,600,56000,480,0.0086
    ...
    intact,78.0,1.80,4.4,8800,7000,1800,57000,4900,0.086

Lines starting with ``#`` are comments; ``dip_angle_deg`` is a number or ``intact``; an empty field is
missing. The paper's table (``examples/ucs_flaw/reference/pfc2d_results.csv``) has the same layout with
``n_microcracks``/``n_broken_bonds`` and no modulus; its modulus is drawn as the peak secant
sigma_c / eps_c. The laboratory YAML (``lab_properties.yaml``) gives the intact UCS and modulus
(``intact.ucs_MPa``, ``intact.youngs_modulus_GPa``) and the measured damage coefficients
(``damage_coefficient.mean_at_<angle>_deg``), from which the measured flawed strengths follow:
sigma_c = UCS * (1 - Kd).

Damage coefficient (eq. 1 of the paper): ``Kd = (sigma_intact - sigma_c) / sigma_intact``, each data set
against its own intact strength.
"""
from __future__ import annotations

import csv
import math
import os
import re

import numpy as np

from .plots import plt, save, PlotError

__all__ = ["read_table", "read_lab", "sweep"]

CLEAVE, PAPER, LAB = "#1f77b4", "#ff7f0e", "#2ca02c"


def _num(v):
    v = (v or "").strip()
    if not v:
        return math.nan
    try:
        return float(v)
    except ValueError:
        return math.nan


def read_table(path):
    """A sweep CSV as ``{"angles": sorted array, column: mean array, column + "_sd": spread, "intact":
    {column: mean}}``. Column names are those of the header (``#`` lines skipped)."""
    with open(path, newline="") as f:
        lines = [ln for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    rows = list(csv.DictReader(lines))
    if not rows:
        raise PlotError(f"{path}: no data row")
    cols = [c.strip() for c in rows[0].keys() if c]
    angle_col = next((c for c in cols if c.lower().startswith("dip")), cols[0])
    groups, intact = {}, []
    for r in rows:
        r = {(k or "").strip(): v for k, v in r.items()}
        a = (r.get(angle_col) or "").strip()
        vals = {c: _num(r.get(c)) for c in cols if c != angle_col}
        if a.lower() == "intact":
            intact.append(vals)
        elif math.isfinite(_num(a)):
            groups.setdefault(_num(a), []).append(vals)
        else:
            raise PlotError(f"{path}: dip angle '{a}' is neither a number nor 'intact'")
    angles = np.array(sorted(groups))
    out = {"angles": angles, "columns": [c for c in cols if c != angle_col], "path": path}
    for c in out["columns"]:
        m = [np.array([g[c] for g in groups[a]]) for a in angles]
        out[c] = np.array([np.nanmean(v) if np.any(np.isfinite(v)) else math.nan for v in m])
        out[c + "_sd"] = np.array([np.nanstd(v) if np.sum(np.isfinite(v)) > 1 else 0.0 for v in m])
    out["intact"] = {c: float(np.nanmean([g[c] for g in intact])) if intact else math.nan
                     for c in out["columns"]}
    out["has_intact"] = bool(intact)
    return out


def read_lab(path):
    """Laboratory values: ``{"ucs": MPa, "E": GPa, "kd": {angle: Kd}}`` (missing entries are nan/empty)."""
    import yaml

    with open(path) as f:
        d = yaml.safe_load(f) or {}
    intact = d.get("intact", {}) or {}
    kd = {}
    for k, v in (d.get("damage_coefficient", {}) or {}).items():
        m = re.match(r"mean_at_(-?\d+(?:\.\d+)?)_deg$", str(k))
        if m and isinstance(v, (int, float)):
            kd[float(m.group(1))] = float(v)
    return {"ucs": float(intact.get("ucs_MPa", math.nan)), "E": float(intact.get("youngs_modulus_GPa", math.nan)),
            "kd": kd}


def _col(t, *names):
    for n in names:
        if n in t.get("columns", []):
            return n
    return None


def _series(ax, t, col, label, color, marker, ls="-"):
    y, sd = t[col], t[col + "_sd"]
    ok = np.isfinite(y)
    if not np.any(ok):
        return
    if np.any(sd[ok] > 0):
        ax.errorbar(t["angles"][ok], y[ok], yerr=sd[ok], color=color, marker=marker, ls=ls, lw=1.5, ms=6,
                    capsize=3, label=label)
    else:
        ax.plot(t["angles"][ok], y[ok], color=color, marker=marker, ls=ls, lw=1.5, ms=6, label=label)


def _intact_line(ax, value, label, color, ls):
    if math.isfinite(value):
        ax.axhline(value, color=color, ls=ls, lw=1.1, alpha=0.8, label=label)


def _axes(ylabel, title):
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    ax.set_xlabel(r"flaw dip angle $\alpha$ (°)")
    ax.set_ylabel(ylabel)
    ax.set_xticks(range(0, 91, 15))
    ax.set_xlim(-5, 95)
    ax.set_title(title)
    return fig, ax


def _from_zero(ax):
    """y from 0 to 8 % above the highest point of any line, intact lines included (axhline does not
    take part in autoscaling)."""
    top = 0.0
    for ln in ax.get_lines():
        y = np.asarray(ln.get_ydata(), float)
        if np.any(np.isfinite(y)):
            top = max(top, float(np.nanmax(y)))
    for c in ax.containers:  # error bars
        for part in getattr(c, "lines", ())[2:3]:
            for seg in part or ():
                for path in seg.get_segments():
                    top = max(top, float(np.nanmax(path[:, 1])))
    ax.set_ylim(0, top * 1.08 if top > 0 else 1.0)


def _legend(ax, loc):
    """Legend ordered cleave, paper, measured; each series before its intact line."""
    h, lab = ax.get_legend_handles_labels()
    rank = lambda s: (0 if s.startswith("cleave") else 1 if s.startswith("paper") else 2, "intact" in s)  # noqa
    order = sorted(range(len(lab)), key=lambda i: rank(lab[i]))
    if order:
        ax.legend([h[i] for i in order], [lab[i] for i in order], loc=loc)


def _kd(t, col):
    base = t["intact"].get(col, math.nan)
    if not math.isfinite(base) or base == 0:
        return None
    return (base - t[col]) / base, t[col + "_sd"] / base


def sweep(results, prefix, paper=None, lab=None):
    """Write ``PREFIX_strength.png`` (Figs. 5/6a), ``PREFIX_modulus.png`` (6b), ``PREFIX_strain.png``
    (peak strain, Fig. 7), ``PREFIX_kd.png`` (Fig. 8) and ``PREFIX_damage.png`` (cracks and D, Table 4).
    Returns the list of files written."""
    if prefix.endswith(".png"):
        prefix = prefix[:-4]
    r = read_table(results)
    p = read_table(paper) if paper else None
    lb = read_lab(lab) if lab else None
    name = "cleave"
    written = []

    # Peak strength.
    fig, ax = _axes("peak strength $\\sigma_c$ (MPa)", "Peak strength against flaw dip angle")
    _series(ax, r, "peak_strength_MPa", name, CLEAVE, "o")
    _intact_line(ax, r["intact"].get("peak_strength_MPa", math.nan), f"{name} intact", CLEAVE, "--")
    if p and _col(p, "peak_strength_MPa"):
        _series(ax, p, "peak_strength_MPa", "paper PFC2D", PAPER, "s", "--")
        _intact_line(ax, p["intact"].get("peak_strength_MPa", math.nan), "paper PFC2D intact", PAPER, ":")
    if lb and math.isfinite(lb["ucs"]):
        if lb["kd"]:
            a = np.array(sorted(lb["kd"]))
            ax.plot(a, [lb["ucs"] * (1 - lb["kd"][k]) for k in a], "^", color=LAB, ms=8, mec="black", mew=0.6,
                    label="measured (UCS x (1 - Kd))")
        _intact_line(ax, lb["ucs"], "measured intact UCS", LAB, "-.")
    _from_zero(ax)
    _legend(ax, "lower right")
    written.append(save(fig, prefix + "_strength.png"))

    # Modulus.
    fig, ax = _axes("elastic modulus E (GPa)", "Elastic modulus against flaw dip angle")
    if _col(r, "E_GPa"):
        _series(ax, r, "E_GPa", name, CLEAVE, "o")
        _intact_line(ax, r["intact"].get("E_GPa", math.nan), f"{name} intact", CLEAVE, "--")
    if p and _col(p, "peak_strength_MPa") and _col(p, "peak_strain_percent"):
        q = dict(p)
        q["E_GPa"] = p["peak_strength_MPa"] / p["peak_strain_percent"] / 10.0  # MPa / % -> GPa
        q["E_GPa_sd"] = np.zeros_like(q["E_GPa"])
        _series(ax, q, "E_GPa", r"paper PFC2D ($\sigma_c/\varepsilon_c$)", PAPER, "s", "--")
        pi = p["intact"]
        _intact_line(ax, pi.get("peak_strength_MPa", math.nan) / pi.get("peak_strain_percent", math.nan) / 10.0,
                     "paper PFC2D intact", PAPER, ":")
    if lb:
        _intact_line(ax, lb["E"], "measured intact E", LAB, "-.")
    _from_zero(ax)
    _legend(ax, "lower right")
    written.append(save(fig, prefix + "_modulus.png"))

    # Peak strain.
    fig, ax = _axes(r"peak strain $\varepsilon_c$ (%)", "Strain at peak against flaw dip angle")
    if _col(r, "peak_strain_percent"):
        _series(ax, r, "peak_strain_percent", name, CLEAVE, "o")
        _intact_line(ax, r["intact"].get("peak_strain_percent", math.nan), f"{name} intact", CLEAVE, "--")
    if p and _col(p, "peak_strain_percent"):
        _series(ax, p, "peak_strain_percent", "paper PFC2D", PAPER, "s", "--")
        _intact_line(ax, p["intact"].get("peak_strain_percent", math.nan), "paper PFC2D intact", PAPER, ":")
    _from_zero(ax)
    _legend(ax, "lower right")
    written.append(save(fig, prefix + "_strain.png"))

    # Damage coefficient.
    fig, ax = _axes(r"damage coefficient $K_d = (\sigma_{intact} - \sigma_c)/\sigma_{intact}$",
                    "Damage coefficient against flaw dip angle")
    kd = _kd(r, "peak_strength_MPa")
    if kd is not None:
        q = {"angles": r["angles"], "kd": kd[0], "kd_sd": kd[1]}
        _series(ax, q, "kd", name, CLEAVE, "o")
    else:
        ax.text(0.5, 0.95, f"{name}: no 'intact' row, Kd not computed", transform=ax.transAxes, ha="center",
                va="top", fontsize=8, color=CLEAVE)
    if p:
        kp = _kd(p, "peak_strength_MPa")
        if kp is not None:
            _series(ax, {"angles": p["angles"], "kd": kp[0], "kd_sd": np.zeros_like(kp[0])}, "kd",
                    "paper PFC2D", PAPER, "s", "--")
    if lb and lb["kd"]:
        a = np.array(sorted(lb["kd"]))
        ax.plot(a, [lb["kd"][k] for k in a], "^", color=LAB, ms=8, mec="black", mew=0.6, label="measured")
    ax.axhline(0, color="grey", lw=0.8)
    _legend(ax, "upper right")
    written.append(save(fig, prefix + "_kd.png"))

    # Cracks and damage D.
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.4))
    for a in (a1, a2):
        a.set_xlabel(r"flaw dip angle $\alpha$ (°)")
        a.set_xticks(range(0, 91, 15))
        a.set_xlim(-5, 95)
    for c, lab, col, m in (("n_cracks", f"{name} cracks", CLEAVE, "o"),
                           ("n_tensile", f"{name} tensile", "#d62728", "v"),
                           ("n_shear", f"{name} shear", "black", "x")):
        if _col(r, c):
            _series(a1, r, c, lab, col, m)
    if p:
        c = _col(p, "n_microcracks", "n_cracks")
        if c:
            _series(a1, p, c, "paper PFC2D microcracks", PAPER, "s", "--")
    a1.set_ylabel("number of cracks")
    _from_zero(a1)
    a1.set_title("Cracks at the end of the run")
    _legend(a1, "upper left")
    if _col(r, "damage_D"):
        _series(a2, r, "damage_D", name, CLEAVE, "o")
        _intact_line(a2, r["intact"].get("damage_D", math.nan), f"{name} intact", CLEAVE, "--")
    if p and _col(p, "damage_D"):
        _series(a2, p, "damage_D", "paper PFC2D", PAPER, "s", "--")
        _intact_line(a2, p["intact"].get("damage_D", math.nan), "paper PFC2D intact", PAPER, ":")
    a2.set_ylabel("damage D = broken bonds / bonds")
    _from_zero(a2)
    a2.set_title("Meso-damage variable")
    _legend(a2, "upper left")
    fig.tight_layout()
    written.append(save(fig, prefix + "_damage.png"))
    return [os.path.abspath(w) for w in written]
