"""Observables of a test, extracted the same way from a measured and from a simulated curve.

Curve preparation (both curves, same rules; docs/study.md):

1. rows with a non-finite strain or stress are dropped;
2. **seating**: the rows before the stress first exceeds ``seat_fraction`` (1 %) of the peak are dropped
   but the last one, and strains (axial and lateral) are counted from that row: a platen closing the gap to
   the specimen (a simulated packing settling, a lab seating toe at zero load) is not loading;
3. **smoothing**: the stress (and lateral strain) is replaced by a centred moving average over
   ``smoothing`` rows (5; 1 = none; the window shrinks at the ends), so that a noisy lab record and a DEM
   curve with its own fluctuation are compared at the same resolution.

Then, for a ``ucs`` test, :func:`cleave_post.observables.stages` (the helper's module; stage rules in
tools/README.md) gives, in report units:

=================  =====================================================================================
peak_strength      sigma_c (MPa)
peak_strain        strain at the peak (%)
E_t50, E_s50       tangent modulus at 50 % of the peak, secant modulus to 50 % (GPa)
poisson            Poisson's ratio over 40-60 % of the peak (curves with a lateral strain only)
cc_ratio           sigma_cc / sigma_c, end of crack closure (stage 1, concave start)
ci_ratio           sigma_ci / sigma_c, crack initiation (stage 2 ends): when the measured curve has a
                   crack (acoustic-emission) count, the stress at which 5 % of the cracks formed up to the
                   peak have formed (the simulated curve uses its ntensile + nshear); else the first
                   departure from linearity of the curve
cd_ratio           sigma_cd / sigma_c, crack damage (stage 3 ends; volumetric-strain reversal with a
                   lateral strain, else E_t < E_linear / 2)
post_peak_drop     (sigma_c - sigma_end) / sigma_c (stage 5)
post80_strain      (eps_80 - eps_c) / eps_c, eps_80 the first post-peak strain where the stress is below
                   80 % of the peak: how brittle the post-peak is (small: sudden drop)
=================  =====================================================================================

A ``brazilian`` test gives ``tensile_strength`` (MPa), the peak of 2F/(pi D t).
"""
from __future__ import annotations

import math
import warnings

import numpy as np

from cleave_post import observables as ob

UNITS = {"peak_strength": "MPa", "peak_strain": "%", "E_t50": "GPa", "E_s50": "GPa", "E_sc": "GPa",
         "poisson": "-", "cc_ratio": "-", "ci_ratio": "-", "cd_ratio": "-", "post_peak_drop": "-",
         "post80_strain": "-", "tensile_strength": "MPa"}
LABELS = {"peak_strength": "peak strength σc", "peak_strain": "strain at peak εc", "E_t50": "tangent modulus E_t50",
          "E_s50": "secant modulus E_s50", "E_sc": "peak secant modulus", "poisson": "Poisson's ratio ν",
          "cc_ratio": "crack closure σcc/σc", "ci_ratio": "crack initiation σci/σc",
          "cd_ratio": "crack damage σcd/σc", "post_peak_drop": "post-peak drop",
          "post80_strain": "post-peak strain to 80 %", "tensile_strength": "tensile strength σt"}
# stage of the reference study that each observable belongs to (for "where the model fails")
STAGE = {"cc_ratio": "1 crack closure", "E_s50": "1 crack closure", "E_t50": "2 linear elastic",
         "poisson": "2 linear elastic", "ci_ratio": "2-3 crack initiation", "cd_ratio": "3 stable crack growth",
         "peak_strain": "4 unstable crack growth", "peak_strength": "4 peak", "E_sc": "4 peak",
         "post_peak_drop": "5 post-peak", "post80_strain": "5 post-peak", "tensile_strength": "tensile (Brazilian)"}
UCS_OBS = ["peak_strength", "peak_strain", "E_t50", "E_s50", "poisson", "cc_ratio", "ci_ratio", "cd_ratio",
           "post_peak_drop", "post80_strain"]
BZ_OBS = ["tensile_strength"]


def smooth(y, k):
    """Centred moving average over ``k`` rows (``2 (k // 2) + 1``: an even ``k`` takes one row more), the
    window shrinking at the ends to the rows there are."""
    y = np.asarray(y, float)
    k = int(k)
    if k <= 1 or len(y) < 3:
        return y.copy()
    return ob.window_sum(y, k // 2) / ob.window_sum(np.ones(len(y)), k // 2)


def prepare(strain, stress, lateral=None, smoothing=5, seat_fraction=0.01, cracks=None):
    """Prepared curve (module doc): dict with strain, stress and (optional) lateral and crack-count arrays."""
    e = np.asarray(strain, float)
    s = np.asarray(stress, float)
    lat = None if lateral is None else np.asarray(lateral, float)
    cr = None if cracks is None else np.asarray(cracks, float)
    ok = np.isfinite(e) & np.isfinite(s)
    if lat is not None:
        ok &= np.isfinite(lat)
    if cr is not None:
        ok &= np.isfinite(cr)
    e, s = e[ok], s[ok]
    lat = None if lat is None else lat[ok]
    cr = None if cr is None else cr[ok]
    if len(e) < 3:
        raise ValueError("a curve needs at least 3 finite rows")
    pk = float(np.max(s))
    above = np.nonzero(s > seat_fraction * pk)[0]
    i0 = max(int(above[0]) - 1, 0) if len(above) else 0
    e, s = e[i0:] - e[i0], s[i0:]
    if lat is not None:
        lat = lat[i0:] - lat[i0]
    if cr is not None:
        cr = cr[i0:]
    s = smooth(s, smoothing)
    if lat is not None:
        lat = smooth(lat, smoothing)
    return {"strain": e, "stress": s, "lateral": lat, "cracks": cr}


def _post80(e, s):
    """(eps_80 - eps_c) / eps_c, eps_80 the first post-peak strain where the stress falls below 80 % of the
    peak (interpolated; a first crossing of a non-monotonic record, which np.interp cannot invert)."""
    ip = int(np.argmax(s))
    sc, ec = float(s[ip]), float(e[ip])
    if ec <= 0:
        return math.nan
    below = np.nonzero(s[ip:] < 0.8 * sc)[0]
    if len(below) == 0:
        return math.nan
    j = ip + int(below[0])
    f = (s[j - 1] - 0.8 * sc) / (s[j - 1] - s[j]) if s[j - 1] != s[j] else 0.0
    e80 = float(e[j - 1] + f * (e[j] - e[j - 1]))
    return (e80 - ec) / ec


CRACK_FRACTION = 0.05


def ucs_observables(curve, crack_fraction=CRACK_FRACTION):
    """Observables (report units) of a prepared uniaxial curve, and the stages dict for plots."""
    e, s, lat, cr = curve["strain"], curve["stress"], curve.get("lateral"), curve.get("cracks")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            r = ob.stages(e, s, lateral=lat, cracks=cr, dimension=2, crack_fraction=crack_fraction)
        except (ValueError, FloatingPointError, np.linalg.LinAlgError) as ex:
            return {k: math.nan for k in UCS_OBS}, {"error": str(ex)}
    sc = r["sigma_c"]

    def ratio(x):
        return float(x) / sc if (x is not None and sc and math.isfinite(float(x))) else math.nan

    o = {"peak_strength": sc / 1e6, "peak_strain": 100.0 * r["eps_c"],
         "E_t50": r["E_t50"] / 1e9, "E_s50": r["E_s50"] / 1e9,
         "cc_ratio": ratio(r["sigma_cc"]), "ci_ratio": ratio(r["sigma_ci"]), "cd_ratio": ratio(r["sigma_cd"]),
         "post_peak_drop": r["post_peak_drop"], "post80_strain": _post80(e, s)}
    o["poisson"] = float(r["nu"]) if r.get("nu") is not None else math.nan
    return {k: (float(v) if v is not None else math.nan) for k, v in o.items()}, r


def brazilian_observables(curve):
    s = curve["stress"]
    return {"tensile_strength": float(np.max(s)) / 1e6}, {}


def observables(kind, curve):
    return ucs_observables(curve) if kind == "ucs" else brazilian_observables(curve)


def uses_lateral(test):
    """Whether the lateral strain enters the extraction of a test (for its measured and its simulated
    curve alike): when the measured curve has one (or, without a curve, the results give a Poisson's ratio)
    and the specimen has no flaw (side gauges on a flawed specimen measure the opening of the flaw, not the
    Poisson effect)."""
    if test.flaw is not None:
        return False
    if getattr(test, "force_lateral", False):  # a proposed extra test (diagnose's separating tests)
        return True
    if test.curve is not None:
        return test.curve.get("lateral") is not None
    return "poisson" in test.scalars  # a measured Poisson's ratio without a curve: the model's from its gauges


def uses_cracks(test):
    """Whether crack counts enter the extraction (sigma_ci from the count, as acoustic emission gives it):
    when the measured curve has a `cracks` column."""
    return test.curve is not None and test.curve.get("cracks") is not None


def sim_curve(result, smoothing=5, seat_fraction=0.01, lateral=True, cracks=False):
    c = result["curve"]
    lat = c.get("v_lateral") if lateral else None
    cr = None
    if cracks:
        cr = c["ntensile"] + c["nshear"] if "ntensile" in c and "nshear" in c else c.get("nbroken")
    return prepare(c["v_strain"], c["v_stress"], lat, smoothing, seat_fraction, cr)


def measured_observables(test, smoothing=5, seat_fraction=0.01):
    """Observables of a lab test: {name: (value, std or None, source)} and the prepared curve (or None)."""
    out = {}
    curve = None
    stages = None
    if test.curve is not None:
        curve = prepare(test.curve["strain"], test.curve["stress"],
                        test.curve.get("lateral") if uses_lateral(test) else None, smoothing, seat_fraction,
                        test.curve.get("cracks"))
        o, stages = observables(test.kind, curve)
        for k, v in o.items():
            if math.isfinite(v):
                out[k] = (v, None, "curve")
        if test.kind == "ucs":
            # a record that stops at (or just after) its peak has no post-peak to compare
            if not (o.get("post_peak_drop", 0) >= 0.05):
                out.pop("post_peak_drop", None)
                out.pop("post80_strain", None)
    for k, (v, sd) in test.scalars.items():
        out[k] = (v, sd, "result")
    return out, curve, stages


def noise_level(curve_raw_stress, smoothing=5):
    """Relative high-frequency noise of a raw stress record: RMS of (raw - moving average) / the moving
    average over the rows above 10 % of the peak, corrected for the average's own share."""
    s = np.asarray(curve_raw_stress, float)
    s = s[np.isfinite(s)]
    k = max(int(smoothing), 3)
    if len(s) < 2 * k:
        return 0.0
    m = smooth(s, k)
    sel = m > 0.1 * np.max(m)
    if sel.sum() < k:
        return 0.0
    rel = (s[sel] - m[sel]) / m[sel]
    return float(np.sqrt(np.mean(rel ** 2) / max(1e-9, 1 - 1.0 / k)))


def bootstrap_uncertainty(test, smoothing=5, seat_fraction=0.01, n=16, seed=12345):
    """Standard deviation of each observable extracted from a measured curve, by re-extracting it from the
    smoothed record perturbed with noise of the record's own level (:func:`noise_level`), ``n`` times:
    how much the stage detection and the moduli move with the measurement noise. {} without a curve."""
    if test.curve is None or test.kind != "ucs" or n <= 1:
        return {}
    c = test.curve
    lev = noise_level(c["stress"], smoothing)
    if lev <= 1e-4:
        return {}
    base = smooth(np.asarray(c["stress"], float), max(int(smoothing), 3))
    rng = np.random.default_rng(seed)
    vals = []
    for _ in range(n):
        s = base * (1.0 + lev * rng.standard_normal(len(base)))
        cur = prepare(c["strain"], s, c.get("lateral") if uses_lateral(test) else None, smoothing, seat_fraction,
                      c.get("cracks"))
        o, _ = ucs_observables(cur)
        vals.append(o)
    out = {}
    for k in vals[0]:
        v = np.array([x[k] for x in vals], float)
        v = v[np.isfinite(v)]
        if len(v) >= 3:
            out[k] = float(np.std(v, ddof=1))
    return out
