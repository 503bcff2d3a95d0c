"""Measurement manifests and study files (formats: docs/study.md).

A **measurement manifest** lists lab tests::

    material: red sandstone
    tests:
      - id: ucs_intact
        kind: ucs                                   # ucs | brazilian
        specimen: {width_mm: 50, height_mm: 100}    # brazilian: {diameter_mm: 50}
        flaw: none                                  # or {angle_deg: 45, length_mm: 15, width_mm: 1}
        loading: {strain_rate_per_s: 1.0e-5}        # optional
        curve: ucs_intact.csv                       # optional: axial_strain, axial_stress_MPa[, lateral_strain]
                                                    #   [, cracks (cumulative acoustic-emission / crack count)]
        results:                                    # optional scalars, each a number or {value, std}
          peak_strength_MPa: {value: 80.43, std: 2.0}
          E_GPa: {value: 5.02, std: 0.3}
          poisson_ratio: {value: 0.20, std: 0.02}
      - id: brazilian
        kind: brazilian
        specimen: {diameter_mm: 50}
        results: {tensile_strength_MPa: {value: 4.75, std: 0.3}}

A **study file** ties it to a model (templates, parameter set, free parameters, effects on).
"""
from __future__ import annotations

import math
import os

import numpy as np
import yaml

from . import effects as fx
from .paths import POTENTIALS, TEMPLATES
from .units import parse, si

KINDS = ("ucs", "brazilian")

# manifest scalar name -> (observable, factor to its unit)
SCALARS = {
    "peak_strength_MPa": ("peak_strength", 1.0),
    "ucs_MPa": ("peak_strength", 1.0),
    "peak_strain": ("peak_strain", 100.0),          # fraction -> percent
    "peak_strain_percent": ("peak_strain", 1.0),
    "E_GPa": ("E_t50", 1.0),                         # `method: secant` -> E_s50, `peak_secant` -> E_sc
    "youngs_modulus_GPa": ("E_t50", 1.0),
    "poisson_ratio": ("poisson", 1.0),
    "tensile_strength_MPa": ("tensile_strength", 1.0),
    "cc_ratio": ("cc_ratio", 1.0), "ci_ratio": ("ci_ratio", 1.0), "cd_ratio": ("cd_ratio", 1.0),
    "sigma_cc_MPa": ("cc_ratio", None), "sigma_ci_MPa": ("ci_ratio", None), "sigma_cd_MPa": ("cd_ratio", None),
    "post_peak_drop": ("post_peak_drop", 1.0),
}
E_METHODS = {"tangent": "E_t50", "t50": "E_t50", "secant": "E_s50", "s50": "E_s50", "peak_secant": "E_sc",
             "sc": "E_sc"}


class StudyError(ValueError):
    pass


def _length(d, key, default=None, where=""):
    """A length from a map: KEY_mm (a number in mm), KEY_m (a number in m) or KEY (a length, SI or with a
    length suffix)."""
    if d is None:
        return default
    if f"{key}_mm" in d:
        return parse(d[f"{key}_mm"], "number", f"{where}{key}_mm") * 1e-3
    if f"{key}_m" in d:
        return parse(d[f"{key}_m"], "number", f"{where}{key}_m")
    if key in d:
        return parse(d[key], "length", f"{where}{key}")
    return default


class LabTest:
    """One lab test of a measurement set (lengths in m, stresses of the curve in Pa)."""

    def __init__(self, d, base_dir, index):
        if not isinstance(d, dict):
            raise StudyError(f"test #{index + 1}: a test is a map")
        self.id = str(d.get("id", f"test{index + 1}"))
        w = f"test {self.id}: "
        self.kind = str(d.get("kind", "ucs"))
        if self.kind not in KINDS:
            raise StudyError(f"{w}kind must be one of {', '.join(KINDS)}, not '{self.kind}'")
        sp = d.get("specimen") or {}
        self.width = _length(sp, "width", None, w)
        self.height = _length(sp, "height", None, w)
        self.diameter = _length(sp, "diameter", None, w)
        self.thickness = _length(sp, "thickness", None, w)
        if self.kind == "ucs":
            if self.width is None and self.diameter is not None:
                self.width = self.diameter  # a cylinder: its 2D section is the diameter x height rectangle
            if self.width is None or self.height is None:
                raise StudyError(f"{w}a ucs specimen needs width (or diameter) and height")
        else:
            if self.diameter is None:
                raise StudyError(f"{w}a brazilian specimen needs a diameter")
        fl = d.get("flaw")
        if fl in (None, "none", False, "intact"):
            self.flaw = None
        else:
            if not isinstance(fl, dict):
                raise StudyError(f"{w}flaw must be none or a map with angle_deg, length_mm, width_mm")
            self.flaw = {"angle": parse(fl.get("angle_deg", fl.get("angle", 0)), "angle", w + "flaw angle"),
                         "length": _length(fl, "length", None, w), "width": _length(fl, "width", None, w),
                         "mode": str(fl.get("mode", "open"))}
            if self.flaw["length"] is None or self.flaw["width"] is None:
                raise StudyError(f"{w}flaw needs length and width")
        ld = d.get("loading") or {}
        self.strain_rate = None
        for k in ("strain_rate_per_s", "strain_rate"):
            if k in ld:
                self.strain_rate = parse(ld[k], "number", w + k)
        self.platen_speed = parse(ld["platen_speed_m_s"], "number", w + "platen_speed_m_s") \
            if "platen_speed_m_s" in ld else None
        self.loading_text = ld.get("note") or ld.get("text")
        self.vars = {str(k): v for k, v in (d.get("vars") or {}).items()}  # extra -var for this test's runs
        self.note = d.get("note", "")
        # curve
        self.curve = None
        self.curve_file = None
        cv = d.get("curve")
        if cv:
            f = cv if isinstance(cv, str) else cv.get("file")
            path = f if os.path.isabs(f) else os.path.join(base_dir, f)
            self.curve_file = path
            self.curve = read_curve(path, w)
        # scalars
        self.scalars = {}
        res = d.get("results") or {}
        for k, v in res.items():
            if k not in SCALARS:
                raise StudyError(f"{w}unknown result '{k}' (known: {', '.join(SCALARS)})")
            obs, factor = SCALARS[k]
            if isinstance(v, dict):
                val, std = v.get("value"), v.get("std")
                if k in ("E_GPa", "youngs_modulus_GPa") and v.get("method"):
                    m = str(v["method"])
                    if m not in E_METHODS:
                        raise StudyError(f"{w}E_GPa method must be one of {', '.join(E_METHODS)}")
                    obs = E_METHODS[m]
            else:
                val, std = v, None
            if val is None:
                raise StudyError(f"{w}result {k} has no value")
            val = float(val)
            std = None if std is None else float(std)
            if factor is None:  # stage stress -> ratio to the peak
                pk = res.get("peak_strength_MPa") or res.get("ucs_MPa")
                if pk is None:
                    raise StudyError(f"{w}{k} needs peak_strength_MPa in the same results")
                pk = float(pk["value"] if isinstance(pk, dict) else pk)
                val, std = val / pk, (None if std is None else std / pk)
            else:
                val, std = val * factor, (None if std is None else std * factor)
            self.scalars[obs] = (val, std)
        if self.curve is None and not self.scalars:
            raise StudyError(f"{w}needs a curve or results")
        if self.kind == "brazilian" and self.curve is None and "tensile_strength" not in self.scalars:
            raise StudyError(f"{w}a brazilian test needs tensile_strength_MPa (or a curve)")

    @property
    def has_flaw(self):
        return self.flaw is not None

    @property
    def angle_label(self):
        return "intact" if self.flaw is None else f"{self.flaw['angle']:g}"

    def describe(self):
        if self.kind == "brazilian":
            g = f"disc D = {self.diameter * 1e3:g} mm"
        else:
            g = f"{self.width * 1e3:g} x {self.height * 1e3:g} mm"
            g += ", intact" if self.flaw is None else (
                f", flaw {self.flaw['length'] * 1e3:g} x {self.flaw['width'] * 1e3:g} mm at {self.flaw['angle']:g} deg"
                + (" (filled)" if self.flaw.get("mode") == "filled" else ""))
        if self.strain_rate:
            g += f", strain rate {self.strain_rate:g}/s"
        return f"{self.kind} {g}"


def read_curve(path, where=""):
    """A measured curve: columns axial_strain (fraction), axial_stress_MPa, optional lateral_strain."""
    if not os.path.exists(path):
        raise StudyError(f"{where}curve file '{path}' not found")
    with open(path) as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise StudyError(f"{where}curve file '{path}' is empty")
    head = [h.strip() for h in lines[0].split(",")]
    for need in ("axial_strain", "axial_stress_MPa"):
        if need not in head:
            raise StudyError(f"{where}curve file '{path}' has no column '{need}' (columns: {', '.join(head)})")
    rows = []
    for ln in lines[1:]:
        parts = [p.strip() for p in ln.split(",")]
        rows.append([float(p) if p not in ("", "nan") else math.nan for p in parts])
    a = np.array(rows, float)
    col = {h: a[:, i] for i, h in enumerate(head)}
    out = {"strain": col["axial_strain"], "stress": col["axial_stress_MPa"] * 1e6}
    if "lateral_strain" in col and np.isfinite(col["lateral_strain"]).any():
        out["lateral"] = col["lateral_strain"]
    for name in ("cracks", "ae_count"):
        if name in col and np.isfinite(col[name]).any():
            out["cracks"] = col[name]
    return out


def write_curve(path, strain, stress_pa, lateral=None, header=None, cracks=None):
    with open(path, "w") as fh:
        if header:
            for h in header.splitlines():
                fh.write(f"# {h}\n")
        fh.write("axial_strain,axial_stress_MPa" + (",lateral_strain" if lateral is not None else "")
                 + (",cracks" if cracks is not None else "") + "\n")
        for i in range(len(strain)):
            row = f"{strain[i]:.7g},{stress_pa[i] / 1e6:.6g}"
            if lateral is not None:
                row += f",{lateral[i]:.7g}"
            if cracks is not None:
                row += f",{cracks[i]:.0f}"
            fh.write(row + "\n")


class Manifest:
    def __init__(self, path):
        self.path = os.path.abspath(path)
        with open(path) as fh:
            try:
                d = yaml.safe_load(fh)
            except yaml.YAMLError as e:
                raise StudyError(f"{path}: not valid YAML: {e}")
        if not isinstance(d, dict) or not isinstance(d.get("tests"), list) or not d["tests"]:
            raise StudyError(f"{path}: a measurement manifest needs a non-empty `tests:` list")
        self.material = d.get("material", "")
        self.source = d.get("source", "")
        base = os.path.dirname(self.path)
        self.tests = [LabTest(t, base, i) for i, t in enumerate(d["tests"])]
        ids = [t.id for t in self.tests]
        if len(set(ids)) != len(ids):
            raise StudyError(f"{path}: test ids must be unique")


class FreeParam:
    """A free base parameter: a deck variable of the parameter set, bounded, optionally in log space, with
    `tie`d variables scaled by the same factor (e.g. pb_shear with pb_tensile)."""

    def __init__(self, name, d):
        self.name = name
        try:
            self.lo = si(d["min"], f"free.{name}.min")
            self.hi = si(d["max"], f"free.{name}.max")
        except KeyError:
            raise StudyError(f"free parameter {name}: needs min and max")
        if not self.lo < self.hi:
            raise StudyError(f"free parameter {name}: min must be below max")
        self.log = bool(d.get("log", self.lo > 0 and self.hi / self.lo > 4))
        if self.log and self.lo <= 0:
            raise StudyError(f"free parameter {name}: log scale needs a positive range")
        self.start = None if d.get("start") is None else si(d["start"], f"free.{name}.start")
        self.tie = [str(t) for t in (d.get("tie") or [])]
        self.unit = str(d.get("unit", ""))


class Study:
    def __init__(self, path, overrides=None):
        self.path = os.path.abspath(path)
        self.dir = os.path.dirname(self.path)
        with open(path) as fh:
            try:
                d = yaml.safe_load(fh)
            except yaml.YAMLError as e:
                raise StudyError(f"{path}: not valid YAML: {e}")
        if not isinstance(d, dict):
            raise StudyError(f"{path}: a study file is a map")
        d.update(overrides or {})
        self.raw = d
        self.name = str(d.get("name", os.path.splitext(os.path.basename(path))[0]))
        if "measurements" not in d:
            raise StudyError(f"{path}: needs `measurements:` (a measurement manifest)")
        self.manifest = Manifest(self._path(d["measurements"]))
        self.tests = self.manifest.tests
        m = d.get("model") or {}
        if "params" not in m:
            raise StudyError(f"{path}: needs `model: params:` (a potentials/ parameter set)")
        p = m["params"]
        cand = self._path(p)
        if not os.path.exists(cand):
            alt = os.path.join(POTENTIALS, p)
            cand = alt if os.path.exists(alt) else cand
        if not os.path.exists(cand):
            raise StudyError(f"{path}: parameter set '{p}' not found")
        self.params_file = cand
        with open(cand) as fh:
            pd = yaml.safe_load(fh)
        if not isinstance(pd, dict) or not isinstance(pd.get("params"), dict):
            raise StudyError(f"{cand}: no `params:` map")
        self.params_doc = pd
        self.file_params = flatten(pd["params"])
        self.templates = {}
        for kind in KINDS:
            t = (m.get("templates") or {}).get(kind)
            self.templates[kind] = self._path(t) if t else os.path.join(TEMPLATES, f"{kind}.in")
        self.fixed_vars = {str(k): v for k, v in (m.get("vars") or {}).items()}
        self.geometry_scale = float(m.get("geometry_scale", 1.0))
        self.min_flaw_width = parse(m["min_flaw_width"], "length", "model.min_flaw_width") \
            if "min_flaw_width" in m else None
        lo = m.get("loading") or {}
        self.reference_rate = parse(lo["reference_strain_rate"], "number",
                                    "model.loading.reference_strain_rate") if "reference_strain_rate" in lo else None
        self.reference_speed = parse(lo["platen_speed"], "velocity", "model.loading.platen_speed") \
            if "platen_speed" in lo else None
        self.seeds = [int(s) for s in (m.get("seeds") or [])]
        # free parameters
        fr = d.get("free") or {}
        if isinstance(fr, list):
            fr = {e["name"]: e for e in fr}
        self.free = [FreeParam(k, v or {}) for k, v in fr.items()]
        for f in self.free:
            for n in [f.name] + f.tie:
                if n not in self.file_params and n not in self.fixed_vars:
                    raise StudyError(f"free parameter {n}: not in the parameter set {os.path.basename(cand)}")
        # effects
        cats = d.get("catalogue")
        cats = [cats] if isinstance(cats, str) else cats
        paths = fx.default_catalogue_dirs() + [self._path(c) for c in (cats or [])] if cats is not None else None
        if d.get("catalogue_only"):
            paths = [self._path(c) for c in (cats or [])]
        self.catalogue = fx.load_catalogue(paths)
        eon = d.get("effects") or {}
        if isinstance(eon, list):
            eon = {e: {} for e in eon}
        self.effects_on = {}
        for name, vals in eon.items():
            if name not in self.catalogue:
                raise StudyError(f"effect '{name}' is not in the catalogue ({', '.join(sorted(self.catalogue))})")
            e = self.catalogue[name]
            v = e.defaults()
            for k, x in (vals or {}).items():
                e.param(k)
                v[k] = si(x, f"effects.{name}.{k}")
            self.effects_on[name] = v
        self.error_cfg = d.get("error") or {}
        self.calibration_cfg = d.get("calibration") or {}
        self.diagnose_cfg = d.get("diagnose") or {}
        self.report_cfg = d.get("report") or {}

    def _path(self, p):
        return p if os.path.isabs(p) else os.path.normpath(os.path.join(self.dir, p))

    def start_values(self):
        """Base values (SI) of the free parameters at the start: `start` or the parameter set's."""
        out = {}
        for f in self.free:
            v = f.start if f.start is not None else si(self.fixed_vars.get(f.name, self.file_params[f.name]), f.name)
            out[f.name] = min(max(v, f.lo), f.hi)
        return out


def flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        name = f"{prefix}_{k}" if prefix else str(k)
        if isinstance(v, dict):
            out.update(flatten(v, name))
        else:
            out[name] = v
    return out
