"""The effect catalogue: physical effects declared as data (``potentials/effects/*.yaml``), not code.

An effect file (see docs/howto_effect.md) declares::

    name: rolling_resistance            # unique; the file name is NAME.yaml
    title: one line
    description: what the physics is
    parameters:                         # one or more
      - name: mu_r                      # used as {mu_r} in the hooks
        default: 0.1                    # start / probe value of diagnose and calibrate
        off_value: 0.0                  # the value at which the effect does nothing (optional)
        range: [0.01, 0.5]              # bounds of the fit
        log: true                       # fit in log space
        fit: true                       # false: held at the default (not identifiable from strength data)
        probes: [0.05, 0.4]             # optional: the screening values of diagnose (default: 35 % and
                                        # 80 % of the way from `off` (or the bound nearest it) to the far bound)
        unit: ""                        # text for reports
    hooks:                              # deck variables of the templates that switch it on
      contact_extra: "rolling {mu_r}"   # a `*_extra` hook is appended (several effects: joined with spaces)
      flaw_mode: filled                 # any other variable is set (two effects may not set it differently)
    requires: {flaw: true}              # optional: only tests with a flaw (or of `kinds: [...]`) feel it
    signature:                          # what it is expected to move (used in reports, not in the fit)
      - {observable: peak_strength, direction: up, note: ...}
    separating_tests:                   # extra tests that tell it from look-alikes (diagnose simulates them)
      - {id: short_ucs, kind: ucs, specimen: {width_mm: 50, height_mm: 50}, note: ...}
    docs: docs/effect_rolling_resistance.md

Values in hooks are formatted with ``{name}`` (plain SI numbers); ``{name:.3g}`` works as in Python.
"""
from __future__ import annotations

import glob
import math
import os

import yaml

from .paths import EFFECTS
from .units import fmt, si

HOOK_APPEND_SUFFIX = "_extra"


class EffectError(ValueError):
    pass


class Param:
    def __init__(self, d, effect):
        try:
            self.name = str(d["name"])
            lo, hi = d["range"]
            self.lo, self.hi = si(lo, f"{effect}.{self.name}.range"), si(hi, f"{effect}.{self.name}.range")
            self.default = si(d.get("default", 0.5 * (self.lo + self.hi)), f"{effect}.{self.name}.default")
        except (KeyError, TypeError) as e:
            raise EffectError(f"effect {effect}: parameter entry {d!r} needs name, range [lo, hi] ({e})")
        if "off" in d or False in d:
            raise EffectError(f"effect {effect}: parameter {self.name}: write `off_value:` (YAML reads a bare "
                              "`off:` key as the boolean false)")
        self.off = None if d.get("off_value") is None else si(d["off_value"], f"{effect}.{self.name}.off_value")
        self.log = bool(d.get("log", False))
        self.unit = str(d.get("unit", ""))
        self.description = str(d.get("description", ""))
        self.identifiable_hint = d.get("identifiable")
        self.fit = bool(d.get("fit", True))  # false: held at its default by diagnose and calibrate
        self.probes = [si(x, f"{effect}.{self.name}.probes") for x in (d.get("probes") or [])]
        if not self.lo < self.hi:
            raise EffectError(f"effect {effect}: parameter {self.name}: range must be [lo, hi] with lo < hi")
        if self.log and self.lo <= 0:
            raise EffectError(f"effect {effect}: parameter {self.name}: a log-scale range must be positive")
        if not self.lo <= self.default <= self.hi:
            raise EffectError(f"effect {effect}: parameter {self.name}: default {self.default} outside its range")

    def z_off(self):
        """Normalised coordinate of the `off_value` (clipped to the range; the bound nearest the default when
        no `off` is given)."""
        if self.off is None:
            return 0.0
        return min(max(to_unit(self.off, self.lo, self.hi, self.log) if (self.off > 0 or not self.log) else -1.0,
                       0.0), 1.0)

    def active_end(self):
        """The bound on the other side of the range from `off`: 1.0 or 0.0 (normalised)."""
        return 1.0 if self.z_off() < 0.5 else 0.0

    def u_to_value(self, u):
        """u in [0, 1]: the fraction of the way from `off` to the far bound (normalised coordinates)."""
        z0, z1 = self.z_off(), self.active_end()
        return from_unit(z0 + u * (z1 - z0), self.lo, self.hi, self.log)

    def value_to_u(self, v):
        z0, z1 = self.z_off(), self.active_end()
        z = to_unit(min(max(v, self.lo), self.hi), self.lo, self.hi, self.log)
        return (z - z0) / (z1 - z0) if z1 != z0 else 0.0

    def probe_values(self):
        return list(self.probes) if self.probes else [self.u_to_value(0.35), self.u_to_value(0.8)]

    def as_dict(self):
        return {"name": self.name, "default": self.default, "off_value": self.off, "range": [self.lo, self.hi],
                "log": self.log, "unit": self.unit}


class Effect:
    def __init__(self, d, path=None):
        if not isinstance(d, dict) or "name" not in d:
            raise EffectError(f"{path}: an effect file is a map with at least name, parameters and hooks")
        self.name = str(d["name"])
        self.path = path
        self.title = str(d.get("title", self.name))
        self.description = str(d.get("description", "")).strip()
        ps = d.get("parameters") or []
        if not isinstance(ps, list) or not ps:
            raise EffectError(f"effect {self.name}: `parameters:` must be a non-empty list")
        self.params = [Param(p, self.name) for p in ps]
        self.hooks = d.get("hooks") or {}
        if not isinstance(self.hooks, dict) or not self.hooks:
            raise EffectError(f"effect {self.name}: `hooks:` must map deck variables to text")
        self.requires = d.get("requires") or {}
        self.signature = d.get("signature") or []
        self.separating_tests = d.get("separating_tests") or []
        self.docs = d.get("docs")
        self.physics = str(d.get("physics", "")).strip()
        names = [p.name for p in self.params]
        if len(set(names)) != len(names):
            raise EffectError(f"effect {self.name}: parameter names must be unique")
        # check the hooks format with the defaults
        self.hook_values(self.defaults())

    def param(self, name):
        for p in self.params:
            if p.name == name:
                return p
        raise EffectError(f"effect {self.name} has no parameter '{name}' (has: {', '.join(p.name for p in self.params)})")

    def fitted(self):
        return [p for p in self.params if p.fit]

    def defaults(self):
        return {p.name: p.default for p in self.params}

    def hook_values(self, values):
        """Deck variables (name -> text) that switch the effect on with ``values`` (param -> float)."""
        full = self.defaults()
        for k, v in (values or {}).items():
            self.param(k)
            full[k] = float(v)
        out = {}

        class _F(dict):
            def __missing__(s, key):
                raise EffectError(f"effect {self.name}: hook uses {{{key}}}, which is not one of its parameters")

        fmtd = _F({k: _Num(v) for k, v in full.items()})
        for var, text in self.hooks.items():
            try:
                out[str(var)] = str(text).format_map(fmtd)
            except (ValueError, IndexError) as e:
                raise EffectError(f"effect {self.name}: hook {var}: {e}")
        return out

    def applies_to(self, test):
        """Whether a test can feel this effect (``requires:``)."""
        r = self.requires
        if r.get("flaw") and not test.has_flaw:
            return False
        kinds = r.get("kinds")
        if kinds and test.kind not in kinds:
            return False
        return True

    def as_dict(self):
        return {"name": self.name, "title": self.title, "parameters": [p.as_dict() for p in self.params],
                "hooks": dict(self.hooks)}


class _Num(float):
    """A float that formats as plain SI text by default (``{x}``) and as Python formats otherwise."""

    def __format__(self, spec):
        return fmt(float(self)) if not spec else format(float(self), spec)


def default_catalogue_dirs():
    return [EFFECTS]


def load_catalogue(paths=None):
    """Effects from the YAML files in ``paths`` (folders or files; default potentials/effects/)."""
    files = []
    for p in (paths or default_catalogue_dirs()):
        if os.path.isdir(p):
            files += sorted(glob.glob(os.path.join(p, "*.yaml")) + glob.glob(os.path.join(p, "*.yml")))
        elif os.path.isfile(p):
            files.append(p)
        else:
            raise EffectError(f"effect catalogue: no such file or folder '{p}'")
    cat = {}
    for f in files:
        with open(f) as fh:
            try:
                d = yaml.safe_load(fh)
            except yaml.YAMLError as e:
                raise EffectError(f"{f}: not valid YAML: {e}")
        e = Effect(d, f)
        if e.name in cat:
            raise EffectError(f"effect '{e.name}' declared twice ({cat[e.name].path} and {f})")
        cat[e.name] = e
    return cat


def combine_hooks(effects_on, catalogue):
    """Deck variables of a set of effects ``{name: {param: value}}``: `*_extra` hooks joined with spaces,
    the others set (a conflict is an error)."""
    out = {}
    for name in sorted(effects_on):
        if name not in catalogue:
            raise EffectError(f"unknown effect '{name}' (catalogue: {', '.join(sorted(catalogue))})")
        for var, text in catalogue[name].hook_values(effects_on[name]).items():
            if var.endswith(HOOK_APPEND_SUFFIX):
                out[var] = (out[var] + " " + text).strip() if var in out else text
            elif var in out and out[var] != text:
                raise EffectError(f"effects set deck variable '{var}' differently ('{out[var]}' vs '{text}')")
            else:
                out[var] = text
    return out


# ---- normalised coordinates of a bounded parameter ----

def to_unit(v, lo, hi, log):
    if log:
        return (math.log(v) - math.log(lo)) / (math.log(hi) - math.log(lo))
    return (v - lo) / (hi - lo)


def from_unit(z, lo, hi, log):
    z = min(max(z, 0.0), 1.0)
    if log:
        return math.exp(math.log(lo) + z * (math.log(hi) - math.log(lo)))
    return lo + z * (hi - lo)
