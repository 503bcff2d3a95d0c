"""Bounded Levenberg-Marquardt on normalised parameters, with finite-difference Jacobians refreshed by
Broyden rank-one updates (every run counts: a DEM run of a small specimen costs seconds).

Every fitted quantity (a free base parameter, an effect's parameter) is mapped to z in [0, 1] over its
bounds (linearly, or in log space for `log: true`). The residual vector is the objective's weighted one, so
the sum of squares is error^2. A Jacobian column is a forward difference of step ``h`` in z (backward at
the upper bound). A step solves (J'J + lambda diag(J'J)) dz = -J'r, is limited to ``max_step`` in every
coordinate and kept inside [0, 1] (coordinates pushed against a bound are held there and the rest solved
again). Each step tries ``trials`` damping levels (lambda, 8 lambda) in one batch; the best trial that
lowers the error is taken and lambda falls (/3), otherwise lambda grows (x8); every trial point gives the Jacobian a
Broyden update (on the rows where both points gave a value: an observable that could not be extracted, r =
PENALTY, carries no slope). After two failed steps in a row, or a step below 0.002 in every coordinate, on a
Broyden-updated Jacobian, the Jacobian is recomputed by finite differences at the current point (one
batch of runs) and the damping reset. A fit stops after three failed steps in a row on a fresh Jacobian,
after two steps gaining less than ``tol`` (1 %), or when the step of a fresh Jacobian is below 0.002 in
every coordinate. :class:`LM` advances one fit step by step, so
that :func:`run_lms` can send the trial points of several fits to the pool in one batch.

Hand-written, not scipy.optimize.least_squares: that evaluates one point at a time and estimates a new
Jacobian by finite differences on every step, whereas each evaluation here is a set of DEM runs: the trial
points of several fits and of two damping levels go to the pool of cleave runs in one batch, and the
Jacobian is kept current by Broyden updates from runs already made. The linear algebra is numpy's.
"""
from __future__ import annotations

import math

import numpy as np

from . import effects as fx
from .objective import PENALTY


def valid(*rs):
    """Rows whose residual is a real number in every one of ``rs`` (not the PENALTY of an observable that
    could not be extracted: a failed extraction is a jump, it carries no slope)."""
    m = np.ones(len(rs[0]), bool)
    for r in rs:
        m &= np.asarray(r) != PENALTY
    return m


def broyden(J, drw, dz, mask=None):
    """Rank-one (Broyden) update of J from a step dz that changed the weighted residuals by drw, on the rows
    of ``mask`` only (the others keep their slopes)."""
    J = J.copy()
    m = slice(None) if mask is None else mask
    J[m] = J[m] + np.outer(drw[m] - J[m] @ dz, dz) / float(dz @ dz)
    return J


def fd_column(rw1, rw0, step, mask=None):
    """Finite-difference column (rw1 - rw0) / step, zero on the rows outside ``mask``."""
    col = (rw1 - rw0) / step
    if mask is not None:
        col[~mask] = 0.0
    return col


class Coord:
    def __init__(self, kind, name, lo, hi, log, effect=None, unit=""):
        self.kind, self.name, self.lo, self.hi, self.log, self.effect, self.unit = kind, name, lo, hi, log, effect, unit

    @property
    def label(self):
        return self.name if self.kind == "base" else f"{self.effect}.{self.name}"


class Space:
    """The fitted coordinates of a model state; everything else comes from ``fixed`` (a state)."""

    def __init__(self, study, fixed, base=True, effect_params=()):
        self.study = study
        self.fixed = fixed
        self.coords = []
        if base:
            for f in study.free:
                self.coords.append(Coord("base", f.name, f.lo, f.hi, f.log, unit=f.unit))
        for eff, pname in effect_params:
            p = study.catalogue[eff].param(pname)
            self.coords.append(Coord("effect", pname, p.lo, p.hi, p.log, effect=eff, unit=p.unit))

    def __len__(self):
        return len(self.coords)

    def value(self, st, c):
        if c.kind == "base":
            return float(st["base"].get(c.name, self.study.start_values()[c.name]))
        return float(st["effects"][c.effect][c.name])

    def to_z(self, st):
        return np.array([fx.to_unit(min(max(self.value(st, c), c.lo), c.hi), c.lo, c.hi, c.log) for c in self.coords])

    def to_state(self, z):
        st = {"base": dict(self.fixed["base"]), "effects": {k: dict(v) for k, v in self.fixed["effects"].items()}}
        for zi, c in zip(z, self.coords):
            v = fx.from_unit(float(zi), c.lo, c.hi, c.log)
            if c.kind == "base":
                st["base"][c.name] = v
            else:
                st["effects"].setdefault(c.effect, self.study.catalogue[c.effect].defaults())[c.name] = v
        return st

    def values(self, z):
        return {c.label: fx.from_unit(float(zi), c.lo, c.hi, c.log) for zi, c in zip(z, self.coords)}


def _solve(J, rw, z, lam, max_step):
    """The damped step of the module doc: clipped to ``max_step`` per coordinate, the coordinates it pushes
    past a bound held there and the rest solved again. Not scipy.optimize.lsq_linear, which solves the
    box-constrained problem exactly: a different step, and the calibrations of the study tests were
    validated with this one."""
    p = J.shape[1]
    free = np.ones(p, bool)
    dz = np.zeros(p)
    for _ in range(p + 1):
        A = J[:, free].T @ J[:, free]
        g = J[:, free].T @ (rw + J[:, ~free] @ dz[~free])
        D = np.diag(np.maximum(np.diag(A), 1e-12))
        try:
            d = -np.linalg.solve(A + lam * D + 1e-12 * np.eye(len(A)), g)
        except np.linalg.LinAlgError:
            d = -g / (np.diag(A) + 1e-9)
        d = np.clip(d, -max_step, max_step)
        dz[free] = d
        znew = z + dz
        out = free & ((znew < 0) | (znew > 1))
        if not out.any():
            break
        for i in np.nonzero(out)[0]:
            dz[i] = (0.0 if znew[i] < 0 else 1.0) - z[i]
            free[i] = False
        if not free.any():
            break
    return np.clip(z + dz, 0.0, 1.0) - z


class FitResult:
    def __init__(self):
        self.z = None
        self.r = None
        self.error = math.inf
        self.J = None
        self.history = []  # (n_evals, error)
        self.evals = 0
        self.sim = None
        self.results = None


def jacobian(ev, space, z, rw, h=0.08, label="jacobian", cols=None, r0=None):
    """Forward-difference Jacobian of the weighted residuals (columns ``cols``, default all); ``r0``, the
    unweighted residuals at z, marks the rows without slope (see :func:`valid`)."""
    cols = list(range(len(z))) if cols is None else list(cols)
    pts, steps = [], []
    for j in cols:
        hj = h if z[j] + h <= 1.0 else -h
        zz = z.copy()
        zz[j] += hj
        pts.append(space.to_state(zz))
        steps.append(hj)
    out = ev.evaluate(pts, label) if pts else []
    J = np.zeros((len(rw), len(z)))
    extra = []
    for k, j in enumerate(cols):
        rwj = ev.obj.weighted(out[k][0])
        J[:, j] = fd_column(rwj, rw, steps[k], valid(out[k][0]) if r0 is None else valid(out[k][0], r0))
        extra.append((pts[k], out[k]))
    return J, extra


class LM:
    """One Levenberg-Marquardt fit advanced step by step, so that the trial points of several fits (and the
    two damping levels tried per step) go to the pool in one batch. See the module doc."""

    def __init__(self, ev, space, z0, r0, J0, h=0.08, max_step=0.3, tol=0.01, label="fit", log=None, trials=1):
        self.ev, self.space, self.h, self.max_step, self.tol, self.label = ev, space, h, max_step, tol, label
        self.log = log or (lambda m: None)
        self.trials = max(1, int(trials))
        self.fr = FitResult()
        self.z = np.asarray(z0, float).copy()
        self.r, self.sim, self.res = r0
        self.rw = ev.obj.weighted(self.r)
        self.err = float(np.linalg.norm(self.rw))
        self.J = J0.copy()
        self.lam = 1e-2
        self.fails = 0
        self.small = 0
        self.it = 0
        self.done = len(self.z) == 0
        self._pending = []
        self._fd = None        # pending finite-difference steps (a Jacobian refresh), or None
        self._fresh = False    # J is a fresh finite-difference Jacobian at the current z
        self._want_fd = False
        self._save()

    def _save(self):
        f = self.fr
        f.z, f.r, f.error, f.sim, f.results, f.J = self.z.copy(), self.r, self.err, self.sim, self.res, self.J
        f.history.append((f.evals, self.err))

    def propose(self):
        """Trial states of the next step ([] when done)."""
        if self.done:
            return []
        if self._want_fd:
            return self._propose_fd()
        for _ in range(4):
            self._pending = []
            lams = [self.lam * (8.0 ** k) for k in range(self.trials)]
            for lam in lams:
                dz = _solve(self.J, self.rw, self.z, lam, self.max_step)
                if np.max(np.abs(dz)) < 2e-3:
                    continue
                if any(np.allclose(dz, p[0], atol=1e-4) for p in self._pending):
                    continue
                self._pending.append((dz, lam))
            if self._pending or self.lam <= 1e-2:
                break
            self.lam /= 16.0  # the steps are tiny because the damping grew after failures: relax it
        if not self._pending:
            if not self._fresh:
                # a stall of the Broyden-updated Jacobian is not a minimum: look again with fresh slopes
                self.log(f"  {self.label}: step below 0.002 in every coordinate, refreshing the Jacobian")
                return self._propose_fd()
            self.log(f"  {self.label}: step below 0.002 in every coordinate, stop")
            self.done = True
            return []
        return [self.space.to_state(self.z + dz) for dz, _ in self._pending]

    def _propose_fd(self):
        """States of a forward-difference Jacobian at the current z (backward at the upper bound)."""
        self._want_fd = False
        self._fd = [self.h if self.z[j] + self.h <= 1.0 else -self.h for j in range(len(self.z))]
        out = []
        for j, hj in enumerate(self._fd):
            zz = self.z.copy()
            zz[j] += hj
            out.append(self.space.to_state(zz))
        return out

    def _update_fd(self, outs):
        J = np.zeros_like(self.J)
        for j, (hj, out) in enumerate(zip(self._fd, outs)):
            J[:, j] = fd_column(self.ev.obj.weighted(out[0]), self.rw, hj, valid(out[0], self.r))
        self.J = J
        self._fd = None
        self._fresh = True
        self.lam = 1e-2
        self.fails = max(0, self.fails - 1)
        self.fr.J = self.J

    def update(self, outs):
        """Take the evaluations of the proposed states."""
        self.fr.evals += len(outs)
        if self._fd is not None:
            self._update_fd(outs)
            return
        self.it += 1
        best = None
        for (dz, lam), out in zip(self._pending, outs):
            rt = out[0]
            rwt = self.ev.obj.weighted(rt)
            errt = float(np.linalg.norm(rwt))
            # Broyden update from the current point along each trial step (rows where either point has an
            # observable that could not be extracted are left alone)
            self.J = broyden(self.J, rwt - self.rw, dz, valid(rt, self.r))
            if best is None or errt < best[0]:
                best = (errt, dz, lam, out, rwt)
        errt, dz, lam, out, rwt = best
        self.log(f"  {self.label}: iteration {self.it}: error {errt:.3f} (was {self.err:.3f})")
        if errt < self.err:
            rel = (self.err - errt) / self.err
            self.z = self.z + dz
            self.r, self.sim, self.res = out
            self.rw, self.err = rwt, errt
            self.lam = max(lam / 3, 1e-4)
            self.fails = 0
            self._fresh = False
            self.small = self.small + 1 if rel < self.tol else 0
            if self.small >= 2:
                self.done = True
        else:
            self.lam = self.lam * 8.0
            self.fails += 1
            if self.fails >= 2 and not self._fresh:
                # two failed steps in a row on a Broyden-updated Jacobian: refresh it by finite differences
                # at the current point before giving up (the next proposal is those runs)
                self._want_fd = True
            elif self.fails >= 3:
                self.done = True
        self._save()

    def result(self):
        return self.fr

    def predicted(self):
        """Error the linear model predicts after the next step (no run)."""
        if len(self.z) == 0:
            return self.err
        dz = _solve(self.J, self.rw, self.z, self.lam, self.max_step)
        return float(np.linalg.norm(self.rw + self.J @ dz))

    def last_gain(self, n=1):
        """Relative fall of the (best) error over the last ``n`` iterations."""
        h = self.fr.history
        if len(h) < n + 1 or h[-n - 1][1] <= 0:
            return 0.0
        return (h[-n - 1][1] - h[-1][1]) / h[-n - 1][1]


def run_lms(ev, lms, max_iter, label="fit", prune=None):
    """Advance several LM fits together, one batch of trial points per iteration, each fit for at most
    ``max_iter`` steps (a batch that refreshes a fit's Jacobian is not a step). ``prune(lms, iteration)``
    may mark fits as done between iterations (to spend the runs on the promising ones)."""
    stop_at = {id(lm): lm.it + max_iter for lm in lms}
    for it in range(3 * max_iter + 3):
        if prune is not None and it > 0:
            prune(lms, it)
        props = [(lm, lm.propose()) for lm in lms if not lm.done and lm.it < stop_at[id(lm)]]
        props = [(lm, p) for lm, p in props if p]
        if not props:
            break
        states = [st for _, p in props for st in p]
        outs = ev.evaluate(states, f"{label}: iteration {max(lm.it for lm, _ in props) + 1}")
        k = 0
        for lm, p in props:
            lm.update(outs[k:k + len(p)])
            k += len(p)
    return [lm.result() for lm in lms]


def levenberg_marquardt(ev, space, z0, r0=None, J0=None, max_iter=5, h=0.08, max_step=0.3, tol=0.01,
                        label="fit", log=None, trials=2):
    """Minimise the error over the coordinates of ``space`` from z0 (see module doc). Returns a FitResult
    (best point seen, its residuals and the final Jacobian)."""
    z = np.asarray(z0, float).copy()
    evals = 0
    if r0 is None:
        r0 = ev.evaluate([space.to_state(z)], f"{label}: start")[0]
        evals += 1
    rw = ev.obj.weighted(r0[0])
    if len(z) == 0:
        fr = FitResult()
        fr.z, fr.r, fr.error, fr.sim, fr.results = z, r0[0], float(np.linalg.norm(rw)), r0[1], r0[2]
        fr.J = np.zeros((len(rw), 0))
        return fr
    fresh = J0 is None
    if fresh:
        J0, _ = jacobian(ev, space, z, rw, h, f"{label}: sensitivities", r0=r0[0])
        evals += len(z)
    lm = LM(ev, space, z, r0, J0, h, max_step, tol, label, log, trials)
    lm._fresh = fresh
    run_lms(ev, [lm], max_iter, label)
    fr = lm.result()
    fr.evals += evals
    return fr


def uncertainty(J, r_error, coords, z, weights):
    """Standard deviations (parameter units and relative) and correlations of the fitted coordinates.

    ``J`` is the Jacobian of the weighted residuals sqrt(w/W) r, ``weights`` the w of the entries. With
    r ~ N(0, 1) (each residual one standard uncertainty), the weighted least-squares estimate has the sandwich
    covariance (Jr' W Jr)^-1 (Jr' W^2 Jr) (Jr' W Jr)^-1, Jr = dr/dz; it is inflated by error^2 when the
    final error exceeds 1 (the model does not fit to within the uncertainties)."""
    p = J.shape[1]
    w = np.asarray(weights, float)
    W = w.sum()
    Jr = J / np.sqrt(w / W)[:, None]
    A = Jr.T @ (w[:, None] * Jr)
    B = Jr.T @ ((w ** 2)[:, None] * Jr)
    try:
        Ai = np.linalg.inv(A + 1e-12 * np.trace(A) * np.eye(p))
        C = Ai @ B @ Ai
    except np.linalg.LinAlgError:
        C = np.full((p, p), np.inf)
    C = C * max(1.0, r_error ** 2)
    out = []
    sd = np.sqrt(np.clip(np.diag(C), 0, np.inf))
    for i, c in enumerate(coords):
        v = fx.from_unit(float(z[i]), c.lo, c.hi, c.log)
        if c.log:
            rel = sd[i] * (math.log(c.hi) - math.log(c.lo))
            sdv = rel * v
        else:
            sdv = sd[i] * (c.hi - c.lo)
            rel = sdv / abs(v) if v != 0 else math.inf
        at_bound = bool(z[i] < 0.02 or z[i] > 0.98)
        out.append({"name": c.label, "value": v, "std": float(sdv), "rel_std": float(rel), "at_bound": at_bound})
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = C / np.outer(sd, sd)
    return out, np.nan_to_num(corr)
