"""Numbers with cleave's unit suffixes (``0.2mm``, ``35GPa``, ``0.1mm/s``) to SI floats, as the engine reads
them (src/core/units.cpp). A plain number is returned as is."""
from __future__ import annotations

import math
import re

_SUFFIX = {
    "km": 1e3, "cm": 1e-2, "mm": 1e-3, "um": 1e-6, "nm": 1e-9, "m": 1.0,
    "GPa": 1e9, "MPa": 1e6, "kPa": 1e3, "Pa": 1.0,
    "ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0,
    "mm/s": 1e-3, "m/s": 1.0, "mm/min": 1e-3 / 60.0,
    "kg/m3": 1.0, "g/cm3": 1e3,
    "MN": 1e6, "kN": 1e3, "N": 1.0,
    "N/m": 1.0, "kN/m": 1e3, "MN/m": 1e6,
    "deg": 1.0,
}
_NUM = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([A-Za-z/0-9]*)\s*$")


def si(value, what="value"):
    """SI float of a number or a string with a unit suffix; raises ValueError otherwise."""
    if isinstance(value, bool):
        raise ValueError(f"{what}: expected a number, not {value!r}")
    if isinstance(value, (int, float)):
        return float(value)
    m = _NUM.match(str(value))
    if not m:
        raise ValueError(f"{what}: '{value}' is not a number (optionally with a unit suffix such as mm, MPa, GPa)")
    x, suf = float(m.group(1)), m.group(2)
    if suf == "":
        return x
    if suf not in _SUFFIX:
        raise ValueError(f"{what}: unknown unit suffix '{suf}' in '{value}' (known: {', '.join(sorted(_SUFFIX))})")
    return x * _SUFFIX[suf]


def is_number(value):
    try:
        si(value)
        return True
    except ValueError:
        return False


def fmt(x):
    """A float as the shortest text that reads back to (nearly) the same value, for -var."""
    if isinstance(x, str):
        return x
    if x == 0 or not math.isfinite(x):
        return repr(float(x))
    return f"{x:.10g}"
