"""The figures of ``tools/cleave_plot.py`` (matplotlib, Agg backend; each writes one PNG at 120 dpi).

Lengths in dumps are metres (cleave works in SI) and are drawn in millimetres; stresses in Pa are drawn in
MPa by the default ``scale_y = 1e-6``; strains (fractions) in percent by ``scale_x = 100``.
"""
from __future__ import annotations

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

from . import dump as dumpmod  # noqa: E402
from . import observables as obs  # noqa: E402
from .logfile import find_column, read_log, thermo, LogError  # noqa: E402

DPI = 120
MM = 1e3  # metres -> millimetres
TENSILE, SHEAR = "#d62728", "black"
GREY_FACE, GREY_EDGE = "#e3e3e3", "#c4c4c4"

plt.rcParams.update({
    "figure.figsize": (6.4, 4.8), "font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10,
    "legend.fontsize": 8.5, "legend.framealpha": 0.9, "axes.grid": True, "grid.alpha": 0.3,
    "grid.linewidth": 0.6, "axes.spines.top": False, "axes.spines.right": False, "savefig.dpi": DPI,
})


class PlotError(ValueError):
    """Input that cannot be plotted (missing columns, empty data)."""


def save(fig, out):
    """Write ``fig`` to ``out`` (PNG, 120 dpi, tight bounding box), creating the folder; returns ``out``."""
    d = os.path.dirname(os.path.abspath(out))
    os.makedirs(d, exist_ok=True)
    fig.savefig(out, dpi=DPI, bbox_inches="tight")
    plt.close(fig)
    return out


def unit_label(scale, base):
    """Unit text for a quantity in ``base`` units multiplied by ``scale`` (1e-6 Pa -> MPa, 100 -> %)."""
    if base == "Pa":
        return {1.0: "Pa", 1e-3: "kPa", 1e-6: "MPa", 1e-9: "GPa"}.get(scale, f"Pa x {scale:g}")
    if base == "strain":
        return {1.0: "-", 100.0: "%", 1e3: "10$^{-3}$", 1e6: "µε"}.get(scale, f"x {scale:g}")
    return base


def default_label(path):
    """Curve label of a log: its folder name for ``.../NAME/log.cleave``, else the file name."""
    p = os.path.abspath(path)
    base = os.path.basename(p)
    if base.startswith("log"):
        parent = os.path.basename(os.path.dirname(p))
        return parent or base
    return os.path.splitext(base)[0]


# --------------------------------------------------------------------------------------------------------
# stress-strain (Fig. 4 of the reference study)

STAGE_STYLE = [("sigma_cc", "eps_cc", r"$\sigma_{cc}$", "v"), ("sigma_ci", "eps_ci", r"$\sigma_{ci}$", "s"),
               ("sigma_cd", "eps_cd", r"$\sigma_{cd}$", "D"), ("sigma_c", "eps_c", r"$\sigma_c$", "*")]


def crack_series(t, name):
    """A crack-count column of a thermo dict: ``name``, or ``a+b`` summing two columns."""
    parts = name.split("+")
    return sum(np.asarray(t[p], float) for p in parts)


def stress_strain(logs, out, x="v_strain", y="v_stress", scale_x=100.0, scale_y=1e-6, labels=None, block=None,
                  mark_stages=False, cracks=None, lateral=None, xlabel=None, ylabel=None, title=None):
    """Stress against strain of one or more logs in one axes; returns ``(out, [observables per log])``.

    ``mark_stages``: mark sigma_cc, sigma_ci, sigma_cd and sigma_c (:func:`observables.stages`, with the
    ``cracks`` column(s) for sigma_ci and the ``lateral`` column for sigma_cd when given); with one curve
    the markers are also labelled, coinciding stages sharing a label ("sigma_cd = sigma_c").
    """
    labels = list(labels or [])
    if labels and len(labels) != len(logs):
        raise PlotError(f"{len(labels)} --label for {len(logs)} logs")
    fig, ax = plt.subplots()
    colors = plt.cm.tab10.colors if len(logs) <= 10 else plt.cm.viridis(np.linspace(0, 0.95, len(logs)))
    results = []
    for k, path in enumerate(logs):
        need = [x, y] + ([c for c in cracks.split("+")] if cracks else []) + ([lateral] if lateral else [])
        t = thermo(path, need, block=block)
        e, s = np.asarray(t[x], float), np.asarray(t[y], float)
        lab = labels[k] if labels else default_label(path)
        col = colors[k % len(colors)]
        ax.plot(e * scale_x, s * scale_y, color=col, lw=1.6, label=lab)
        try:
            r = obs.stages(e, s, lateral=t[lateral] if lateral else None,
                           cracks=crack_series(t, cracks) if cracks else None)
        except ValueError as err:  # too short a curve for the stages: still plotted
            r = {"error": str(err)}
        r["label"] = lab
        results.append(r)
        if mark_stages:
            placed = []  # [(x, y, [names])]: coinciding stages share one label, "σcd = σc"
            for ks, ke, name, m in STAGE_STYLE:
                if r.get(ks) is None or not math.isfinite(r[ks]):
                    continue
                px, py = r[ke] * scale_x, r[ks] * scale_y
                ax.plot(px, py, m, color=col, mec="black", mew=0.6, ms=9 if m == "*" else 6, zorder=5)
                for q in placed:
                    if abs(q[0] - px) <= 0.005 * abs(np.nanmax(e) * scale_x) and \
                            abs(q[1] - py) <= 0.005 * abs(np.nanmax(s) * scale_y):
                        q[2].append(name)
                        break
                else:
                    placed.append((px, py, [name]))
            if len(logs) == 1:  # with several curves the legend explains the markers
                for px, py, names in placed:
                    ax.annotate(" = ".join(names), (px, py), xytext=(-6, 6), textcoords="offset points",
                                ha="right", fontsize=9)
    if mark_stages:
        handles, lbls = ax.get_legend_handles_labels()
        for _, _, name, m in STAGE_STYLE:
            handles.append(Line2D([], [], ls="", marker=m, color="white", mec="black", ms=7))
            lbls.append(name)
        ax.legend(handles, lbls, loc="best")
    else:
        ax.legend(loc="best")
    ax.set_xlabel(xlabel or f"axial strain ({unit_label(scale_x, 'strain')})")
    ax.set_ylabel(ylabel or f"axial stress ({unit_label(scale_y, 'Pa')})")
    ax.set_xlim(left=min(0.0, ax.get_xlim()[0]))
    lo, hi = ax.get_ylim()
    ax.set_ylim(min(0.0, lo), hi + (0.05 * (hi - lo) if mark_stages else 0.0))  # room for the labels
    ax.set_title(title or "Stress-strain curves")
    return save(fig, out), results


# --------------------------------------------------------------------------------------------------------
# particles underneath

def _xy(frame):
    if not frame.has("x", "y"):
        raise PlotError(f"{frame.path}: particle dump needs x y columns (has {' '.join(frame.columns)})")
    return np.asarray(frame["x"], float), np.asarray(frame["y"], float)


def _radius(frame):
    if "radius" in frame:
        return np.asarray(frame["radius"], float)
    if "diameter" in frame:
        return 0.5 * np.asarray(frame["diameter"], float)
    x, y = _xy(frame)
    area = max(np.ptp(x) * np.ptp(y), 1e-300)
    return np.full(len(x), 0.5 * math.sqrt(area / max(len(x), 1)))  # no radius column: a uniform guess


def draw_particles(ax, frame, face=GREY_FACE, edge=GREY_EDGE, values=None, cmap=None, norm=None, lw=0.25):
    """Disks of the true radii (data units, mm) under the other layers; coloured by ``values`` if given."""
    x, y = _xy(frame)
    d = 2 * _radius(frame) * MM
    coll = EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=np.column_stack([x, y]) * MM,
                             offset_transform=ax.transData, facecolors=face, edgecolors=edge, linewidths=lw,
                             zorder=1)
    if values is not None:
        coll.set_array(np.asarray(values))
        coll.set_cmap(cmap)
        coll.set_norm(norm)
    ax.add_collection(coll)
    return coll


def _frame_limits(ax, xs, ys, pad=0.03):
    xs, ys = np.asarray(xs) * MM, np.asarray(ys) * MM
    if xs.size == 0:
        return
    dx, dy = np.ptp(xs) or 1.0, np.ptp(ys) or 1.0
    ax.set_xlim(xs.min() - pad * dx, xs.max() + pad * dx)
    ax.set_ylim(ys.min() - pad * dy, ys.max() + pad * dy)


def _map_axes(title, n=0, extent=None):
    """Equal-aspect axes in mm for a specimen map. The figure grows with the number of particles or
    contacts ``n`` (up to twice the default size at 16000 and more) so that each keeps a few pixels; its
    shape follows the ``extent`` (x range, y range) when given."""
    grow = float(np.clip(math.sqrt(max(n, 1) / 4000.0), 1.0, 2.0))
    w, h = 5.2, 7.6
    if extent is not None:
        dx, dy = (max(float(np.ptp(v)), 1e-300) for v in extent)
        h = float(np.clip(4.6 * dy / dx, 3.5, 9.0)) + 1.4
    fig, ax = plt.subplots(figsize=(w * grow, h * grow))
    ax.cleave_grow = grow  # read by _legend_below
    fs = plt.rcParams["font.size"] * math.sqrt(grow)
    ax.tick_params(labelsize=fs)
    ax.xaxis.label.set_size(fs)
    ax.yaxis.label.set_size(fs)
    ax.set_aspect("equal")
    ax.grid(False)
    for side in ("top", "right"):
        ax.spines[side].set_visible(True)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(title, fontsize=fs * 1.1)
    return fig, ax


def _legend_below(ax, handles, title=None):
    grow = getattr(ax, "cleave_grow", 1.0)
    fs = 8 * math.sqrt(grow)
    h_in = ax.get_position().height * ax.figure.get_figheight()  # axes height, inches
    below = 0.5 * math.sqrt(grow) / h_in  # clear of the tick labels and the x label
    ax.legend(handles=handles, title=title, loc="upper center", bbox_to_anchor=(0.5, -below),
              ncol=min(len(handles), 4), fontsize=fs, title_fontsize=fs, frameon=False)


def _particles_at(path, step):
    return dumpmod.read_frame(path, step) if path else None


def _particle_extent(frame):
    x, y = _xy(frame)
    r = _radius(frame)
    return np.r_[x - r, x + r], np.r_[y - r, y + r]


# --------------------------------------------------------------------------------------------------------
# crack map (Fig. 12b)

def crack_segments(c):
    """Segments (N x 2 x 2, metres) of a crack table: centred at (x, y), perpendicular to the bond normal
    (nx, ny), of length 2 * radius (the bond's width: the crack cuts the bond across)."""
    for col in ("x", "y", "nx", "ny"):
        if col not in c:
            raise PlotError(f"crack dump needs a '{col}' column (has {' '.join(c)})")
    x, y = np.asarray(c["x"], float), np.asarray(c["y"], float)
    nx, ny = np.asarray(c["nx"], float), np.asarray(c["ny"], float)
    norm = np.hypot(nx, ny)
    norm[norm == 0] = 1.0
    tx, ty = -ny / norm, nx / norm
    half = np.asarray(c["radius"], float) if "radius" in c else np.full(len(x), 1e-4)
    p0 = np.column_stack([x - half * tx, y - half * ty])
    p1 = np.column_stack([x + half * tx, y + half * ty])
    return np.stack([p0, p1], axis=1)


def crack_map(crackdump, out, particles=None, step=None, title=None):
    """Crack map: tensile cracks red, shear black, over the particles in light grey when given.

    Every crack of the dump up to ``step`` (default: all) is drawn once, whether the snapshots are
    cumulative or list only new cracks (:func:`dump.merge_local`). Returns ``(out, n_tensile, n_shear)``.
    """
    frames = dumpmod.read_series(crackdump)
    if not frames:
        raise PlotError(f"{crackdump}: no snapshot")
    c = dumpmod.merge_local(frames, upto=step)
    last = max(f.step for f in frames) if step is None else step
    mode = np.asarray(c["mode"]) if "mode" in c else np.ones(len(c["x"]), int)
    nt, ns = int(np.sum(mode == 1)), int(np.sum(mode == 2))
    pf = _particles_at(particles, last) if particles else None
    fig, ax = _map_axes(title or f"Cracks at step {last}: {nt} tensile, {ns} shear",
                        max(pf.n if pf is not None else 0, len(mode)),
                        _particle_extent(pf) if pf is not None else None)
    if pf is not None:
        draw_particles(ax, pf)
        _frame_limits(ax, *_particle_extent(pf))
    seg = crack_segments(c) * MM
    width = 1.1 if len(mode) < 3000 else 0.7
    for m, color, z in ((2, SHEAR, 3), (1, TENSILE, 4)):
        sel = mode == m
        if np.any(sel):
            ax.add_collection(LineCollection(seg[sel], colors=color, linewidths=width, zorder=z,
                                             capstyle="round"))
    if pf is None:
        if len(seg):
            _frame_limits(ax, seg[:, :, 0].ravel() / MM, seg[:, :, 1].ravel() / MM, pad=0.05)
        else:
            b = frames[-1].box
            _frame_limits(ax, b[0], b[1])
    _legend_below(ax, [Line2D([], [], color=TENSILE, lw=2, label=f"tensile crack ({nt})"),
                       Line2D([], [], color=SHEAR, lw=2, label=f"shear crack ({ns})")])
    return save(fig, out), nt, ns


# --------------------------------------------------------------------------------------------------------
# contact-force chains (Fig. 12c)

def contact_segments(c, pframe=None):
    """Force-chain segments (N x 2 x 2, metres) of a contact table.

    With particles (``pframe``): from the centre of id1 to the centre of id2; for a contact whose id2 is not
    a particle (a wall), from the centre of id1 through the contact point to its mirror image. Without
    (or for a contact whose particles are missing): a segment centred on the contact point (x, y) along the
    contact normal (nx, ny columns when present, else the direction of the contact force (fx, fy), which
    leans from the normal by atan(|fs|/|fn|)), as long as the mean particle diameter estimated from the
    contact density, ``1.46 * sqrt(area / N)`` (disks at 84 % packing with 2 contacts each).
    """
    for col in ("x", "y"):
        if col not in c:
            raise PlotError(f"contact dump needs a '{col}' column (has {' '.join(c)})")
    cx, cy = np.asarray(c["x"], float), np.asarray(c["y"], float)
    n = len(cx)
    seg = np.full((n, 2, 2), np.nan)
    done = np.zeros(n, bool)
    if pframe is not None and "id1" in c and "id" in pframe:
        px, py = _xy(pframe)
        i1 = dumpmod.index_of_ids(pframe["id"], c["id1"])
        i2 = dumpmod.index_of_ids(pframe["id"], c["id2"]) if "id2" in c else np.full(n, -1)
        both = (i1 >= 0) & (i2 >= 0)
        seg[both, 0] = np.column_stack([px[i1[both]], py[i1[both]]])
        seg[both, 1] = np.column_stack([px[i2[both]], py[i2[both]]])
        wall = (i1 >= 0) & (i2 < 0)
        seg[wall, 0] = np.column_stack([px[i1[wall]], py[i1[wall]]])
        seg[wall, 1] = np.column_stack([2 * cx[wall] - px[i1[wall]], 2 * cy[wall] - py[i1[wall]]])
        done = both | wall
    rest = ~done
    if np.any(rest):
        if "nx" in c and "ny" in c:
            dx, dy = np.asarray(c["nx"], float), np.asarray(c["ny"], float)
        elif "fx" in c and "fy" in c:
            dx, dy = np.asarray(c["fx"], float), np.asarray(c["fy"], float)
        else:
            raise PlotError("contact dump needs nx ny or fx fy columns to draw without --particles")
        norm = np.hypot(dx, dy)
        ok = norm > 0
        dx, dy = np.where(ok, dx / np.where(ok, norm, 1), 1.0), np.where(ok, dy / np.where(ok, norm, 1), 0.0)
        area = max(np.ptp(cx) * np.ptp(cy), 1e-300)
        half = 0.5 * 1.46 * math.sqrt(area / max(n, 1))
        seg[rest, 0] = np.column_stack([cx[rest] - half * dx[rest], cy[rest] - half * dy[rest]])
        seg[rest, 1] = np.column_stack([cx[rest] + half * dx[rest], cy[rest] + half * dy[rest]])
    return seg


def force_chains(contactdump, out, particles=None, step=None, max_width=3.0, title=None):
    """Contact-force chains: one line per contact, width proportional to |fn| (``max_width`` points at the
    largest), compression (fn > 0) black, tension (fn < 0) red. Returns ``(out, n_contacts)``."""
    f = dumpmod.read_frame(contactdump, step)
    c = {k: f[k] for k in f.columns}
    if "fn" not in c:
        raise PlotError(f"{contactdump}: contact dump needs an 'fn' column (has {' '.join(f.columns)})")
    pf = _particles_at(particles, f.step) if particles else None
    seg = contact_segments(c, pf) * MM
    fn = np.asarray(c["fn"], float)
    fmax = float(np.max(np.abs(fn))) if len(fn) else 0.0
    fig, ax = _map_axes(title or f"Contact forces at step {f.step}: {len(fn)} contacts",
                        pf.n if pf is not None else len(fn) // 2,
                        _particle_extent(pf) if pf is not None else None)
    if pf is not None:
        draw_particles(ax, pf, face="#f4f4f4", edge="#dddddd", lw=0.2)
        _frame_limits(ax, *_particle_extent(pf))
    elif len(seg):
        _frame_limits(ax, seg[:, :, 0].ravel() / MM, seg[:, :, 1].ravel() / MM, pad=0.04)
    if fmax > 0:
        q = np.abs(fn) / fmax
        w = max_width * q
        order = np.argsort(w)  # thick chains on top
        # Weak contacts fade towards light grey (light red in tension) so strong chains stand out.
        shade = 0.25 + 0.75 * np.sqrt(q[order])
        ink = np.where((fn[order] >= 0)[:, None], [[0.0, 0.0, 0.0]], [[0.84, 0.15, 0.16]])
        rgba = np.column_stack([1 - shade[:, None] * (1 - ink), np.ones(len(order))])
        ax.add_collection(LineCollection(seg[order], linewidths=np.maximum(w[order], 0.1), colors=rgba,
                                         capstyle="round", zorder=3))
        palette = np.array([[0.0, 0.0, 0.0, 1.0], [0.84, 0.15, 0.16, 1.0]])
        scale, unit = (1e-3, "kN") if fmax >= 1e3 else (1.0, "N")
        if fmax >= 1e6:
            scale, unit = 1e-6, "MN"
        handles = [Line2D([], [], color="black", lw=max_width * q, label=f"{q * fmax * scale:.3g} {unit}")
                   for q in (1.0, 0.5, 0.25)]
        if np.any(fn < 0):
            handles.append(Line2D([], [], color=palette[1], lw=max_width * 0.5, label="tension"))
        _legend_below(ax, handles, title="normal force $F_n$")
    return save(fig, out), len(fn)


# --------------------------------------------------------------------------------------------------------
# displacement field (Fig. 12d)

def displacements(dump, step=None, ref_step=None):
    """(frame, dx, dy): displacement of each particle of the snapshot at ``step`` (default: last).

    From the ``dx dy`` columns when the dump has them; else ``x - x_ref`` matched by id against the
    reference snapshot (``ref_step``, default: the first of the file or series). Particles missing from
    the reference get nan.
    """
    cur = dumpmod.read_frame(dump, step)
    if cur.has("dx", "dy"):
        return cur, np.asarray(cur["dx"], float), np.asarray(cur["dy"], float)
    files = dumpmod.dump_files(dump)
    if ref_step is None:
        ref = dumpmod.read_dump(files[0][1])[0]
    else:
        ref = dumpmod.read_frame(dump, ref_step)
    if ref.step == cur.step and ref.path == cur.path:
        raise PlotError(f"{dump}: no dx dy columns and a single snapshot: no reference positions")
    x, y = _xy(cur)
    rx, ry = _xy(ref)
    if "id" in cur and "id" in ref:
        idx = dumpmod.index_of_ids(ref["id"], cur["id"])
    elif ref.n == cur.n:
        idx = np.arange(cur.n)
    else:
        raise PlotError("no id column and snapshots of different sizes: cannot match particles")
    ok = idx >= 0
    dx, dy = np.full(cur.n, np.nan), np.full(cur.n, np.nan)
    dx[ok], dy[ok] = x[ok] - rx[idx[ok]], y[ok] - ry[idx[ok]]
    return cur, dx, dy


def displacement_field(dump, out, step=None, ref_step=None, arrows=True, cmap="turbo", title=None):
    """Displacement field: particles coloured by |d| (mm), with arrows of the mean displacement on a coarse
    grid (about 14 cells across the specimen). Returns ``(out, max |d| in metres)``."""
    cur, dx, dy = displacements(dump, step, ref_step)
    mag = np.hypot(dx, dy)
    finite = np.isfinite(mag)
    dmax = float(np.nanmax(mag)) if np.any(finite) else 0.0
    fig, ax = _map_axes(title or f"Displacement at step {cur.step}", cur.n, _particle_extent(cur))
    norm = matplotlib.colors.Normalize(0.0, dmax * MM if dmax > 0 else 1.0)
    coll = draw_particles(ax, cur, values=np.where(finite, mag, 0.0) * MM, cmap=plt.get_cmap(cmap), norm=norm,
                          edge="face", lw=0.0)
    _frame_limits(ax, *_particle_extent(cur))
    cb = fig.colorbar(coll, ax=ax, shrink=0.8, pad=0.03)
    cb.set_label("displacement magnitude |d| (mm)")
    if arrows and dmax > 0:
        x, y = _xy(cur)
        ncx = 14
        w = max(np.ptp(x), 1e-300)
        ncy = max(1, int(round(ncx * np.ptp(y) / w)))
        ix = np.clip(((x - x.min()) / w * ncx).astype(int), 0, ncx - 1)
        iy = np.clip(((y - y.min()) / max(np.ptp(y), 1e-300) * ncy).astype(int), 0, ncy - 1)
        cell = ix * ncy + iy
        sel = finite
        cnt = np.bincount(cell[sel], minlength=ncx * ncy)
        has = cnt > 0
        mean = lambda v: np.bincount(cell[sel], weights=v[sel], minlength=ncx * ncy)[has] / cnt[has]  # noqa
        ax.quiver(mean(x) * MM, mean(y) * MM, mean(dx) * MM, mean(dy) * MM, color="black", angles="xy",
                  scale_units="xy", scale=dmax * MM / (0.9 * w * MM / ncx), width=0.004, zorder=4)
    return save(fig, out), dmax


# --------------------------------------------------------------------------------------------------------
# stress and energies (Fig. 13)

ENERGY_TERMS = [  # (column, label, colour)
    ("ebound", r"boundary work $E_{bound}$", "#1f77b4"),
    ("estrain", r"elastic strain energy $W_e$", "#2ca02c"),
    ("eslip", r"slip energy $E_{slip}$", "#ff7f0e"),
    ("edamp", r"damping $E_{damp}$", "#9467bd"),
    ("ekin", r"kinetic energy $E_{kin}$", "#8c564b"),
    ("ebroken", r"released by broken bonds $E_{broken}$", "#d62728"),
]


def energy_columns(t):
    """The energy series of a thermo dict: [(label, values, colour)]. ``estrain`` when logged, else the sum
    of ``ebond``, ``econtact`` (and ``ewall``) that are; ``ekin`` when logged, else ``ke`` (+ ``erot``)."""
    cols = {c.lower(): c for c in t}
    series = []
    for key, label, color in ENERGY_TERMS:
        if key in cols:
            series.append((label, np.asarray(t[cols[key]], float), color))
        elif key == "estrain" and any(k in cols for k in ("ebond", "econtact")):
            parts = [k for k in ("ebond", "econtact", "ewall") if k in cols]
            series.append((label + " (" + " + ".join(parts) + ")",
                           sum(np.asarray(t[cols[k]], float) for k in parts), color))
        elif key == "ekin" and ("kineng" in cols or "ke" in cols):
            parts = [cols[k] for k in ("kineng", "ke", "erot") if k in cols]
            series.append((label, sum(np.asarray(t[p], float) for p in parts), color))
    return series


def energy(log, out, x="v_strain", y="v_stress", scale_x=100.0, scale_y=1e-6, block=None, title=None):
    """Stress (left axis) and the energy terms (right axis) against strain. Returns ``(out, labels)``."""
    blocks = read_log(log)
    t = thermo(blocks, [x], block=block)
    e = np.asarray(t[x], float) * scale_x
    series = energy_columns(t)
    if not series:
        raise PlotError(f"{log}: no energy column (ebound estrain ebond econtact eslip edamp ekin ebroken)")
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    ax2 = ax.twinx()
    ax2.grid(False)
    ax2.spines["right"].set_visible(True)
    emax = max(float(np.nanmax(np.abs(v))) if np.any(np.isfinite(v)) else 0.0 for _, v, _ in series)
    escale, eunit = 1.0, "J"
    for sc, un in ((1e-6, "MJ"), (1e-3, "kJ"), (1.0, "J"), (1e3, "mJ"), (1e6, "µJ")):
        if emax * sc >= 1.0:
            escale, eunit = sc, un
            break
    handles = []
    try:
        ycol = find_column(t, y)
    except LogError:
        ycol = None  # no stress column: energies only
    if ycol is not None:
        s = np.asarray(t[ycol], float)
        handles += ax.plot(e, s * scale_y, color="black", lw=2.0, label="axial stress")
        ip = int(np.nanargmax(s))
        ax.axvline(e[ip], color="grey", ls=":", lw=1.0)
        ax.set_ylabel(f"axial stress ({unit_label(scale_y, 'Pa')})")
        ax.set_ylim(bottom=0)
    else:
        ax.set_yticks([])
    for label, v, color in series:
        handles += ax2.plot(e, v * escale, color=color, lw=1.4, ls="--", label=label)
    ax2.set_ylabel(f"energy ({eunit})")
    lowest = min(float(np.nanmin(v)) if np.any(np.isfinite(v)) else 0.0 for _, v, _ in series) * escale
    top = ax2.get_ylim()[1]
    ax2.set_ylim(min(0.0, lowest - 0.03 * (top - lowest)) if lowest < 0 else 0.0, top)  # zero on both axes
    ax.set_xlabel(f"axial strain ({unit_label(scale_x, 'strain')})")
    ax.set_xlim(left=min(0.0, float(np.nanmin(e))))
    ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3, fontsize=8,
              frameon=False)  # below the axes: the curves stay clear
    ax.set_title(title or "Stress and energy against strain")
    return save(fig, out), [h.get_label() for h in handles]
