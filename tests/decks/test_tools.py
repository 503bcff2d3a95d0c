"""Tests of tools/cleave_post (log and dump readers, observables) and of every tools/cleave_plot.py command.

Usage: PYTHONPATH=tools /usr/bin/python3 -m pytest -q tests/decks/test_tools.py --cleave build/cleave

Synthetic curves with known answers check the observables; small synthetic logs and dumps written here
check the readers and that each plotting command writes a non-empty PNG. With the cleave binary, a tiny
deck that needs no style checks the reader on a real log, and a tiny 2D compression deck (with a custom
dump and the local crack and contact dumps) the plots of real output: a style it lacks, or a deck line the
binary refuses, is a failure. Set CLEAVE_KEEP_TEST_OUTPUT=DIR to keep the files and PNGs in DIR/test_tools.
"""
import math
import os
import subprocess

import numpy as np
import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOLS = os.path.join(ROOT, "tools")
PLOT = os.path.join(TOOLS, "cleave_plot.py")
REFERENCE = os.path.join(ROOT, "examples", "ucs_flaw", "reference")

from cleave_post import dump as dp
from cleave_post import logfile as lf
from cleave_post import observables as ob

PY = "/usr/bin/python3"
TMP = None


@pytest.fixture(scope="module", autouse=True)
def _tmp(workdir):
    """The module's folder (conftest workdir) for tmpdir()."""
    global TMP
    TMP = workdir


def close(a, b, rel, what=""):
    assert math.isfinite(a) and abs(a - b) <= rel * abs(b), f"{what}: {a:.6g} vs expected {b:.6g} (tol {rel:.1%})"


# ----------------------------------------------------------------------------------------------------------
# synthetic data


def curve_linear_softening(n=600, E=30e9, e1=0.01, post=True):
    """sigma = E eps up to eps1, then a parabola to the peak 1.3 E eps1 at 1.6 eps1, then a linear drop to
    10 % of the peak. Tangent modulus on the parabola: E (1 - (eps - eps1) / (0.6 eps1))."""
    b = E / (1.2 * e1)
    ep = 1.6 * e1
    e = np.linspace(0, ep, n)
    s = np.where(e < e1, E * e, E * e1 + E * (e - e1) - b * (e - e1) ** 2)
    if post:
        e2 = np.linspace(ep, ep + 0.4 * e1, 60)[1:]
        s2 = s.max() * (1 - 0.9 * (e2 - ep) / (0.4 * e1))
        e, s = np.r_[e, e2], np.r_[s, s2]
    return e, s


def curve_concave(n=800, a=1e12, ej=0.003, e2=0.01):
    """sigma = a eps^2 up to eps_j (concave start), the tangent line 2 a eps_j up to eps2, then a parabola
    whose tangent modulus falls linearly to 0 at the peak (at eps2 + 0.6 eps2)."""
    Ej, sj = 2 * a * ej, a * ej * ej
    s2 = sj + Ej * (e2 - ej)
    b = Ej / (1.2 * e2)
    ep = e2 + Ej / (2 * b)
    e = np.linspace(0, ep, n)
    s = np.where(e < ej, a * e * e, np.where(e < e2, sj + Ej * (e - ej), s2 + Ej * (e - e2) - b * (e - e2) ** 2))
    return e, s, dict(Ej=Ej, sj=sj, ej=ej, s2=s2, e2=e2, ep=ep)


LOG_COLUMNS = ["Step", "Time", "v_strain", "v_stress", "nbond", "nbroken", "ntensile", "nshear", "damage",
               "ebound", "estrain", "ekin", "eslip", "edamp", "ebroken", "ebalance"]


def thermo_rows(e, s, step0=0, every=500, nbond=1000):
    """Rows of LOG_COLUMNS for a curve: cracks grow after 60 % of the peak, energies consistent-ish."""
    n = len(e)
    sc = s.max()
    ip = int(np.argmax(s))
    frac = np.clip((s / sc - 0.6) / 0.4, 0, 1)
    frac[ip:] = 1 + np.linspace(0, 1, n - ip)
    broken = np.rint(60 * frac ** 2).astype(int)
    nt = np.rint(0.8 * broken).astype(int)
    ns = broken - nt
    work = np.concatenate([[0], np.cumsum(0.5 * (s[1:] + s[:-1]) * np.diff(e))]) * 0.005
    strain_e = 0.5 * s * s / 30e9 * 0.005
    ebroken = work * 0.02 * frac
    eslip = np.maximum(work - strain_e - ebroken, 0) * 0.7
    edamp = np.maximum(work - strain_e - ebroken - eslip, 0) * 0.9
    ekin = np.maximum(work - strain_e - ebroken - eslip - edamp, 0)
    rows = []
    for i in range(n):
        step = step0 + i * every
        rows.append([step, step * 1e-8, e[i], s[i], nbond - broken[i], broken[i], nt[i], ns[i],
                     broken[i] / nbond, work[i], strain_e[i], ekin[i], eslip[i], edamp[i], ebroken[i], 0.0])
    return rows


def write_log(path, blocks, warning_in_block=True, truncate_last=False):
    """A log in cleave's (LAMMPS's) layout: messages, memory line, header, rows, Loop time."""
    with open(path, "w") as f:
        f.write("cleave 0.1.0 (SI units)\nCreated box (-0.03 -0.06 -0.5) to (0.03 0.06 0.5) m\n")
        for bi, (cols, rows) in enumerate(blocks):
            f.write("Per MPI rank memory allocation (min/avg/max) = 4.4 | 4.4 | 4.4 Mbytes\n")
            f.write("".join(f"{c:>14} " for c in cols).rstrip() + "\n")
            for ri, r in enumerate(rows):
                f.write(" ".join(f"{v:14.8g}" if isinstance(v, float) else f"{v:>14}" for v in r) + "\n")
                if warning_in_block and ri == len(rows) // 2:
                    f.write("WARNING: 3 bonds broke in one step (step 1234)\n")
            last = bi == len(blocks) - 1
            if truncate_last and last:
                f.write(" ".join(f"{v:14.8g}" for v in rows[-1][:3]) + "\n")  # a half-written row
                break
            f.write(f"Loop time of 1.25 on 4 procs for {len(rows) * 500} steps with 2000 atoms\n\n")
            f.write("Performance: 8000 steps/s, 1.6e+07 particle-steps/s\n\n")
            f.write(f"print: run {bi} done\n")


def write_atoms(path, step, cols, data, box, boundary="ff ff pp", mode="w"):
    with open(path, mode) as f:
        f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(data)}\nITEM: BOX BOUNDS {boundary}\n")
        for lo, hi in box:
            f.write(f"{lo:.8g} {hi:.8g}\n")
        f.write("ITEM: ATOMS " + " ".join(cols) + "\n")
        for r in data:
            f.write(" ".join(f"{v:.10g}" for v in r) + "\n")


def write_local(path, step, cols, data, box, mode="w"):
    with open(path, mode) as f:
        f.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n{len(data)}\nITEM: BOX BOUNDS ff ff pp\n")
        for lo, hi in box:
            f.write(f"{lo:.8g} {hi:.8g}\n")
        f.write("ITEM: ENTRIES " + " ".join(cols) + "\n")
        for r in data:
            f.write(" ".join(f"{v:.10g}" for v in r) + "\n")


BOX = [(-0.03, 0.03), (-0.06, 0.06), (-0.5, 0.5)]


def specimen(seed=3, r0=0.8e-3, alpha=45.0):
    """A jittered hexagonal packing of disks in the 50 mm x 100 mm specimen, minus a 15 mm x 1 mm flaw at
    ``alpha`` degrees: (ids, x, y, r)."""
    rng = np.random.default_rng(seed)
    d = 2 * r0
    xs, ys = [], []
    for j, y in enumerate(np.arange(-0.05 + r0, 0.05 - r0 + 1e-12, d * math.sqrt(3) / 2)):
        off = r0 if j % 2 else 0.0
        for x in np.arange(-0.025 + r0 + off, 0.025 - r0 + 1e-12, d):
            xs.append(x)
            ys.append(y)
    x, y = np.array(xs), np.array(ys)
    r = r0 * rng.uniform(0.85, 1.0, len(x))
    x += rng.uniform(-0.05, 0.05, len(x)) * r0
    y += rng.uniform(-0.05, 0.05, len(x)) * r0
    ca, sa = math.cos(math.radians(alpha)), math.sin(math.radians(alpha))
    u, v = x * ca + y * sa, -x * sa + y * ca
    keep = ~((np.abs(u) < 0.0075 + r) & (np.abs(v) < 0.0005 + r))
    x, y, r = x[keep], y[keep], r[keep]
    return np.arange(1, len(x) + 1), x, y, r


def neighbour_pairs(x, y, r, factor=1.25):
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    dist = np.hypot(dx, dy)
    i, j = np.nonzero(np.triu(dist < factor * (r[:, None] + r[None, :]), 1))
    return i, j


def write_specimen_files(d, alpha=45.0):
    """Particle dump series (steps 0, 5000, 20000, the last one with dx dy), a crack dump (2 snapshots,
    cumulative), a contact dump and a bond dump. Returns a dict of paths and expectations."""
    ids, x, y, r = specimen(alpha=alpha)
    n = len(ids)
    eps = 0.012
    # Uniaxial compression with lateral bulging, plus a shear offset across the flaw plane.
    ca, sa = math.cos(math.radians(alpha)), math.sin(math.radians(alpha))
    side = np.sign(-x * sa + y * ca)
    ux = 0.25 * eps * x + 0.15e-3 * side * ca
    uy = -eps * y + 0.15e-3 * side * sa
    cols = ["id", "type", "x", "y", "z", "radius", "vx", "vy", "fx", "fy"]
    for step, f in ((0, 0.0), (5000, 0.4), (20000, 1.0)):
        data = np.column_stack([ids, np.ones(n), x + f * ux, y + f * uy, np.zeros(n), r, np.zeros(n),
                                np.zeros(n), np.zeros(n), np.zeros(n)])
        write_atoms(os.path.join(d, f"dump.ucs.{step}"), step, cols, data, BOX)
    dcols = cols + ["dx", "dy"]
    data = np.column_stack([ids, np.ones(n), x + ux, y + uy, np.zeros(n), r, np.zeros(n), np.zeros(n),
                            np.zeros(n), np.zeros(n), ux, uy])
    write_atoms(os.path.join(d, "dump.dxdy"), 20000, dcols, data, BOX)
    xf, yf = x + ux, y + uy
    pi, pj = neighbour_pairs(x, y, r)
    # Cracks: bonds near the two flaw tips, along the loading direction (wing cracks), plus shear ones.
    tip = np.array([[0.0075 * ca, 0.0075 * sa], [-0.0075 * ca, -0.0075 * sa]])
    mx, my = 0.5 * (xf[pi] + xf[pj]), 0.5 * (yf[pi] + yf[pj])
    nx, ny = (xf[pj] - xf[pi]), (yf[pj] - yf[pi])
    ln = np.hypot(nx, ny)
    nx, ny = nx / ln, ny / ln
    near = np.zeros(len(pi), bool)
    mode = np.zeros(len(pi), int)
    for k, (tx, ty) in enumerate(tip):
        sgn = 1 if k == 0 else -1
        along = sgn * (my - ty)
        dist = np.abs(mx - tx - 0.15 * (my - ty))
        wing = (along > 0) & (along < 0.03) & (dist < 1.2e-3) & (np.abs(nx) > 0.5)
        near |= wing
        mode[wing] = 1
        sh = (np.hypot(mx - tx, my - ty) < 0.012) & (np.abs((mx - tx) * sa - (my - ty) * ca) < 0.8e-3)
        sh &= ~wing
        near |= sh
        mode[sh] = 2
    sel = np.nonzero(near)[0]
    rb = np.minimum(r[pi], r[pj])
    ccols = ["step", "time", "x", "y", "z", "nx", "ny", "nz", "radius", "mode", "id1", "id2", "energy"]
    crow = np.column_stack([np.linspace(8000, 19000, len(sel)).round(), np.linspace(8e-4, 1.9e-3, len(sel)),
                            mx[sel], my[sel], np.zeros(len(sel)), nx[sel], ny[sel], np.zeros(len(sel)), rb[sel],
                            mode[sel], ids[pi[sel]], ids[pj[sel]], np.full(len(sel), 1e-3)])
    cpath = os.path.join(d, "cracks.dump")
    write_local(cpath, 10000, ccols, crow[crow[:, 0] <= 10000], BOX)
    write_local(cpath, 20000, ccols, crow, BOX, mode="a")  # cumulative
    write_local(os.path.join(d, "cracks.empty"), 0, ccols, np.zeros((0, len(ccols))), BOX)
    # Contacts between touching neighbours: compression mostly vertical, weak across the flaw and cracks.
    touch = np.hypot(x[pi] - x[pj], y[pi] - y[pj]) < 1.15 * 0.8e-3 * 2  # the lattice neighbours
    ci, cj = pi[touch], pj[touch]
    cx = xf[ci] + (xf[cj] - xf[ci]) * r[ci] / (r[ci] + r[cj])
    cy = yf[ci] + (yf[cj] - yf[ci]) * r[ci] / (r[ci] + r[cj])
    ux_, uy_ = xf[cj] - xf[ci], yf[cj] - yf[ci]
    ln = np.hypot(ux_, uy_)
    ux_, uy_ = ux_ / ln, uy_ / ln
    rng = np.random.default_rng(5)
    fn = 2e4 * uy_ ** 2 * rng.lognormal(0, 0.5, len(ci))
    fn *= 1 - 0.9 * np.exp(-((cx * sa - cy * ca) ** 2) / (2 * 0.002 ** 2)) * (np.abs(cx * ca + cy * sa) < 0.012)
    fn[rng.random(len(ci)) < 0.03] *= -0.3  # a few bonded contacts in tension
    fs = 0.2 * fn * rng.uniform(-1, 1, len(ci))
    fx, fy = -(fn * ux_ - fs * uy_), -(fn * uy_ + fs * ux_)
    kcols = ["id1", "id2", "x", "y", "z", "fn", "fs", "fx", "fy", "fz"]
    krow = np.column_stack([ids[ci], ids[cj], cx, cy, np.zeros(len(ci)), fn, fs, fx, fy, np.zeros(len(ci))])
    write_local(os.path.join(d, "contacts.dump"), 20000, kcols, krow, BOX)
    bcols = ["id1", "id2", "x", "y", "z", "nx", "ny", "nz", "length"]
    brow = np.column_stack([ids[ci], ids[cj], cx, cy, np.zeros(len(ci)), ux_, uy_, np.zeros(len(ci)), ln])
    write_local(os.path.join(d, "bonds.dump"), 20000, bcols, brow, BOX)
    return dict(ncr=len(sel), nt=int(np.sum(mode[sel] == 1)), ns=int(np.sum(mode[sel] == 2)), nc=len(ci),
                n=n, dmax=float(np.max(np.hypot(ux, uy))), ncr10=int(np.sum(crow[:, 0] <= 10000)))


def png_ok(path):
    assert os.path.exists(path), f"{path} not written"
    size = os.path.getsize(path)
    assert size > 2000, f"{path}: only {size} bytes"
    with open(path, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", f"{path}: not a PNG"
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    img = mpimg.imread(path)
    assert img.shape[0] > 200 and img.shape[1] > 200, f"{path}: {img.shape}"
    assert float(img[..., :3].std()) > 0.02, f"{path}: blank image"


def run_plot(*args, expect=0):
    r = subprocess.run([PY, PLOT] + [str(a) for a in args], capture_output=True, text=True, timeout=300)
    if r.returncode != expect:
        raise AssertionError(f"cleave_plot.py {' '.join(map(str, args))}: exit {r.returncode} (expected {expect})\n"
                             f"stdout: {r.stdout[-2000:]}\nstderr: {r.stderr[-3000:]}")
    return r


def tmpdir(name):
    d = os.path.join(TMP, name)
    os.makedirs(d, exist_ok=True)
    return d


# ----------------------------------------------------------------------------------------------------------
# observables on synthetic curves with known answers


def test_tangent_modulus_of_linear_then_softening():
    E = 30e9
    e, s = curve_linear_softening(E=E)
    close(ob.tangent_modulus(e, s), E, 0.01, "E_t50")
    close(ob.secant_modulus(e, s), E, 0.01, "E_s50")
    sc, ec, _ = ob.peak(e, s)
    close(sc, 1.3 * E * 0.01, 1e-3, "sigma_c")
    close(ec, 0.016, 0.005, "eps_c")
    close(ob.secant_modulus(e, s, 1.0), sc / ec, 1e-9, "peak secant")
    close(ob.post_peak_drop(e, s), 0.9, 1e-6, "post-peak drop")


def test_tangent_modulus_coarse_and_noisy():
    E = 30e9
    e, s = curve_linear_softening(n=40, E=E)  # coarse: only a few rows in the 40-60 % band
    close(ob.tangent_modulus(e, s), E, 0.01, "E_t50 coarse")
    rng = np.random.default_rng(0)
    e, s = curve_linear_softening(n=400, E=E)
    s = s + 0.003 * s.max() * rng.standard_normal(len(s))
    close(ob.tangent_modulus(e, s), E, 0.03, "E_t50 noisy")


def test_stages_of_linear_then_softening():
    E, e1 = 30e9, 0.01
    e, s = curve_linear_softening(E=E, e1=e1)
    r = ob.stages(e, s)
    assert r["eps_cc"] == 0.0 and "no concave" in r["methods"]["cc"], r["methods"]["cc"]
    close(r["sigma_ci"], E * e1, 0.01, "sigma_ci at the end of the linear part")
    # E_t = E (1 - (eps - e1)/(0.6 e1)) = E/2 at eps = 1.3 e1 -> sigma = 1.225 E e1
    close(r["eps_cd"], 1.3 * e1, 0.01, "eps_cd (E_t = E/2)")
    close(r["sigma_cd"], 1.225 * E * e1, 0.01, "sigma_cd")
    close(r["E_linear"], E, 0.005, "E_linear")
    close(r["post_peak_drop"], 0.9, 1e-6, "drop")
    assert not r["warnings"], r["warnings"]


def test_stages_of_concave_start():
    e, s, k = curve_concave()
    r = ob.stages(e, s)
    close(r["eps_cc"], k["ej"], 0.02, "eps_cc at the junction")
    close(r["sigma_cc"], k["sj"], 0.03, "sigma_cc at the junction")
    close(r["sigma_ci"], k["s2"], 0.01, "sigma_ci")
    close(r["eps_ci"], k["e2"], 0.01, "eps_ci")
    close(r["E_t50"], k["Ej"], 0.01, "E_t50 on the linear part")
    assert r["sigma_cc"] < r["sigma_ci"] < r["sigma_cd"] < r["sigma_c"]


def test_stages_of_concave_start_noisy():
    for seed in range(3):
        e, s, k = curve_concave(n=300)
        s = s + 0.003 * s.max() * np.random.default_rng(seed).standard_normal(len(s))
        r = ob.stages(e, s)
        close(r["eps_cc"], k["ej"], 0.10, f"eps_cc noisy seed {seed}")
        close(r["eps_ci"], k["e2"], 0.05, f"eps_ci noisy seed {seed}")
        close(r["eps_cd"], k["e2"] + 0.3 * k["e2"], 0.05, f"eps_cd noisy seed {seed}")


def test_stages_with_pre_peak_stress_drop():
    E, e1 = 30e9, 0.01
    e, s = curve_linear_softening(n=400, E=E, e1=e1)
    s = s.copy()
    notch = (e > 0.006) & (e < 0.0062)  # a sudden 3 % drop and recovery in the linear stage
    s[notch] -= 0.03 * s.max()
    r = ob.stages(e, s)
    close(r["E_linear"], E, 0.02, "E_linear despite the drop")
    close(r["sigma_ci"], E * e1, 0.03, "sigma_ci despite the drop")
    close(r["eps_cd"], 1.3 * e1, 0.03, "eps_cd despite the drop")
    assert r["sigma_ci"] < r["sigma_cd"] < r["sigma_c"], r


def test_crack_initiation_from_crack_count():
    E, e1 = 30e9, 0.01
    e, s = curve_linear_softening(E=E, e1=e1)
    cracks = np.where(e >= 0.008, np.floor((e - 0.008) * 1e5) + 1, 0)
    r = ob.stages(e, s, cracks=cracks)
    j = int(np.nonzero(cracks > 0)[0][0])
    assert r["eps_ci"] == e[j] and r["sigma_ci"] == s[j], (r["eps_ci"], e[j])
    assert r["methods"]["ci"] == "first crack"
    # crack_fraction: the row where 10 % of the pre-peak cracks have formed
    r = ob.stages(e, s, cracks=cracks, crack_fraction=0.1)
    ip = int(np.argmax(s))
    need = 0.1 * cracks[ip]
    j = int(np.nonzero(cracks >= need)[0][0])
    assert r["eps_ci"] == e[j], (r["eps_ci"], e[j])
    # no crack before the peak: falls back to linearity
    r = ob.stages(e, s, cracks=np.zeros_like(e))
    close(r["sigma_ci"], E * e1, 0.01, "fallback sigma_ci")
    assert r["warnings"]


def test_poisson_and_volumetric_reversal():
    E, e1, nu = 30e9, 0.01, 0.2
    e, s = curve_linear_softening(E=E, e1=e1)
    ed = 0.008
    # lateral = -nu eps, dilating after ed; 2D eps_v = eps (1 - nu) - c (eps - ed)^2 peaks at ed + (1-nu)/(2c)
    er = 0.012
    c = (1 - nu) / (2 * (er - ed))
    lat = -nu * e - c * np.maximum(e - ed, 0) ** 2
    close(ob.poisson_ratio(e, lat, s), nu, 0.01, "nu")
    r = ob.stages(e, s, lateral=lat, dimension=2)
    close(r["nu"], nu, 0.01, "nu in stages")
    close(r["eps_cd"], er, 0.01, "eps_cd at volumetric reversal")
    assert "reversal" in r["methods"]["cd"]
    # expansion counted positive (v_lateral of examples/ucs_flaw): detected, same answers
    assert ob.lateral_sign(e, -lat, s) == -1.0 and ob.lateral_sign(e, lat, s) == 1.0
    close(ob.poisson_ratio(e, -lat, s), nu, 0.01, "nu, expansion-positive lateral")
    rr = ob.stages(e, s, lateral=-lat)
    close(rr["eps_cd"], er, 0.01, "eps_cd, expansion-positive lateral")
    close(ob.stages(e, s, lateral=-lat, lateral_convention="opposite")["eps_cd"], er, 0.01, "explicit opposite")
    ev = ob.volumetric_strain(e, lat, 3)
    assert abs(ev[10] - (e[10] + 2 * lat[10])) < 1e-15
    # 3D: eps_v = eps (1 - 2 nu) - 2 c (eps - ed)^2 peaks at ed + (1 - 2 nu)/(4 c)
    r3 = ob.stages(e, s, lateral=lat, dimension=3)
    close(r3["eps_cd"], ed + (1 - 2 * nu) / (4 * c), 0.01, "3D eps_cd")


def test_observables_reject_bad_input():
    try:
        ob.stages([0, 1], [0, 1])
    except ValueError:
        pass
    else:
        raise AssertionError("2 points accepted")
    e, s = curve_linear_softening()
    s = s.copy()
    s[5] = np.nan  # non-finite rows are dropped
    close(ob.tangent_modulus(e, s), 30e9, 0.01, "E_t50 with a nan row")


# ----------------------------------------------------------------------------------------------------------
# readers


def test_log_reader_blocks_and_messages():
    d = tmpdir("log")
    e, s = curve_linear_softening(n=50)
    rows = thermo_rows(e, s)
    settle = [[i * 100, i * 1e-6, 0.0, 0.0] for i in range(5)]
    path = os.path.join(d, "log.cleave")
    write_log(path, [(["Step", "Time", "v_strain", "v_stress"], settle), (LOG_COLUMNS, rows[:30]),
                     (LOG_COLUMNS, rows[29:])], truncate_last=True)
    blocks = lf.read_log(path)
    assert len(blocks) == 3, blocks
    assert blocks[0].columns == ["Step", "Time", "v_strain", "v_stress"]
    assert blocks[1].columns == LOG_COLUMNS
    assert [b.nrows for b in blocks] == [5, 30, len(rows) - 29], [b.nrows for b in blocks]
    assert blocks[0].complete and blocks[1].complete and not blocks[2].complete
    assert blocks[1].loop_time == 1.25 and blocks[1].nprocs == 4 and blocks[1].natoms == 2000
    assert blocks[1]["Step"].dtype == np.int64
    assert abs(blocks[1]["v_stress"][3] - s[3]) < 1e-7 * s.max()
    t = lf.thermo(path, ["v_strain", "v_stress", "nbroken"])
    assert len(t["v_strain"]) == len(rows), len(t["v_strain"])  # blocks 2 and 3, the repeated step dropped
    assert np.all(np.diff(t["Step"]) > 0)
    t = lf.thermo(path, ["strain", "step"])  # aliases: v_ prefix, case
    assert len(t["strain"]) == len(rows) + 5 and np.array_equal(t["step"], t["Step"])
    t = lf.thermo(path, ["v_stress"], block=0)
    assert len(t["v_stress"]) == 5
    try:
        lf.thermo(path, ["v_nothing"])
    except lf.LogError as err:
        assert "v_nothing" in str(err)
    else:
        raise AssertionError("missing column accepted")


def test_log_reader_nan_and_gzip():
    import gzip
    d = tmpdir("log2")
    path = os.path.join(d, "log.gz")
    text = ("Per MPI rank memory allocation (min/avg/max) = 1 | 1 | 1 Mbytes\n"
            "      Step    v_a    v_b\n         0      1    nan\n        10      2   -inf\n"
            "Step 10: a message with Step first\n        20      3      4\n"
            "Loop time of 0.5 on 1 procs for 20 steps with 10 atoms\n")
    with gzip.open(path, "wt") as f:
        f.write(text)
    b = lf.read_log(path)
    assert len(b) == 1 and b[0].nrows == 3, b
    assert math.isnan(b[0]["v_b"][0]) and b[0]["v_b"][1] == -math.inf and b[0]["v_a"][2] == 3


def test_dump_reader_series_and_local():
    d = tmpdir("dump")
    cols = ["id", "type", "x", "y", "z", "radius"]
    for step in (10000, 500, 5000):  # numeric, not lexicographic, order
        data = np.array([[3, 1, step * 1e-6, 0, 0, 1e-3], [1, 1, 0.0, 1.0, 0, 2e-3]])
        write_atoms(os.path.join(d, f"dump.t.{step}"), step, cols, data, BOX)
    files = dp.dump_files(os.path.join(d, "dump.t.*"))
    assert [s for s, _ in files] == [500, 5000, 10000], files
    frames = dp.read_series(os.path.join(d, "dump.t.*"))
    assert [f.step for f in frames] == [500, 5000, 10000]
    f = frames[1]
    assert f.kind == "atoms" and f.columns == cols and f.n == 2 and f["id"].dtype == np.int64
    assert f.boundary == ("ff", "ff", "pp") and f.box[1, 1] == 0.06
    assert abs(f["x"][0] - 5000e-6) < 1e-15
    assert dp.read_frame(os.path.join(d, "dump.t.*")).step == 10000
    assert dp.read_frame(os.path.join(d, "dump.t.*"), step=7000).step == 5000
    # several snapshots in one file, a triclinic box
    p = os.path.join(d, "multi.dump")
    write_atoms(p, 0, cols, np.array([[1, 1, 0, 0, 0, 1e-3]]), BOX)
    with open(p, "a") as fh:
        fh.write("ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz ff ff pp\n"
                 "0 1 0.1\n0 1 0\n0 1 0\nITEM: ATOMS id type x y z radius\n1 1 0.5 0 0 0.001\n")
    fr = dp.read_dump(p)
    assert [x.step for x in fr] == [0, 100] and fr[1].tilt[0] == 0.1 and fr[1]["x"][0] == 0.5
    # local dumps: cumulative and incremental give the same merged table; empty snapshot
    cc = ["step", "time", "x", "y", "z", "nx", "ny", "nz", "radius", "mode", "id1", "id2", "energy"]
    rows = np.array([[10, 1e-6, 0, 0, 0, 1, 0, 0, 1e-4, 1, 1, 2, 0], [20, 2e-6, 1, 0, 0, 0, 1, 0, 1e-4, 2, 3, 2, 0],
                     [30, 3e-6, 2, 0, 0, 0, 1, 0, 1e-4, 1, 4, 5, 0]])
    write_local(os.path.join(d, "cum"), 20, cc, rows[:2], BOX)
    write_local(os.path.join(d, "cum"), 30, cc, rows, BOX, mode="a")
    write_local(os.path.join(d, "inc"), 20, cc, rows[:2], BOX)
    write_local(os.path.join(d, "inc"), 30, cc, rows[2:], BOX, mode="a")
    write_local(os.path.join(d, "inc"), 40, cc, np.zeros((0, 13)), BOX, mode="a")
    m1 = dp.merge_local(dp.read_series(os.path.join(d, "cum")))
    m2 = dp.merge_local(dp.read_series(os.path.join(d, "inc")))
    assert len(m1["x"]) == 3 and len(m2["x"]) == 3 and np.array_equal(m1["id1"], m2["id1"])
    assert m1["mode"].dtype == np.int64 and list(m1["mode"]) == [1, 2, 1]
    assert len(dp.merge_local(dp.read_series(os.path.join(d, "cum")), upto=25)["x"]) == 2
    fr = dp.read_dump(os.path.join(d, "inc"))
    assert fr[2].kind == "local" and fr[2].n == 0 and fr[2].columns == cc
    assert list(dp.index_of_ids(np.array([5, 3, 9]), np.array([9, 5, 4]))) == [2, 0, -1]


def test_dump_reader_errors():
    d = tmpdir("dumperr")
    p = os.path.join(d, "bad.dump")
    with open(p, "w") as fh:
        fh.write("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS ff ff pp\n0 1\n0 1\n0 1\n"
                 "ITEM: ATOMS id x\n1 0.5\n2 0.7\n")
    try:
        dp.read_dump(p)
    except dp.DumpError as err:
        assert "bad.dump" in str(err) and "3 rows" in str(err), err
    else:
        raise AssertionError("truncated dump accepted")
    try:
        dp.dump_files(os.path.join(d, "none.*"))
    except dp.DumpError:
        pass
    else:
        raise AssertionError("empty series accepted")


# ----------------------------------------------------------------------------------------------------------
# plotting commands


def test_plot_stress_strain():
    d = tmpdir("ss")
    logs = []
    for k, E in enumerate((20e9, 30e9)):
        e, s, _ = curve_concave(n=200, a=E / 0.006)
        os.makedirs(os.path.join(d, f"alpha{15 * k}"), exist_ok=True)
        p = os.path.join(d, f"alpha{15 * k}", "log.cleave")
        write_log(p, [(LOG_COLUMNS, thermo_rows(e, s))])
        logs.append(p)
    out = os.path.join(d, "ss.png")
    r = run_plot("stress-strain", *logs, "-o", out)
    png_ok(out)
    assert "alpha0" in r.stdout and "alpha15" in r.stdout, r.stdout
    out = os.path.join(d, "ss_stages.png")
    run_plot("stress-strain", *logs, "-x", "v_strain", "-y", "v_stress", "--scale-y", "1e-6", "--label", "0°",
             "--label", "15°", "--stages", "--cracks", "ntensile+nshear", "-o", out)
    png_ok(out)
    r = run_plot("stress-strain", logs[0], "-y", "v_nothing", "-o", os.path.join(d, "x.png"), expect=1)
    assert "v_nothing" in r.stderr, r.stderr


def test_plot_energy():
    d = tmpdir("energy")
    e, s = curve_linear_softening(n=200)
    p = os.path.join(d, "log.cleave")
    write_log(p, [(LOG_COLUMNS, thermo_rows(e, s))])
    out = os.path.join(d, "energy.png")
    run_plot("energy", p, "-x", "v_strain", "-o", out)
    png_ok(out)
    # ebond + econtact instead of estrain, no stress column
    cols = ["Step", "v_strain", "ebond", "econtact", "eslip"]
    rows = [[i, i * 1e-4, i * 1.0, i * 0.5, i * 0.1] for i in range(50)]
    p2 = os.path.join(d, "log2")
    write_log(p2, [(cols, rows)])
    out = os.path.join(d, "energy2.png")
    run_plot("energy", p2, "-o", out)
    png_ok(out)
    from cleave_post import plots
    series = plots.energy_columns(lf.thermo(p2, ["v_strain"]))
    assert len(series) == 2 and "ebond + econtact" in series[0][0], [x[0] for x in series]
    assert abs(series[0][1][10] - 15.0) < 1e-12
    run_plot("energy", os.path.join(d, "log2"), "-x", "v_none", "-o", out, expect=1)


def test_plot_cracks_forces_displacement():
    d = tmpdir("maps")
    k = write_specimen_files(d)
    out = os.path.join(d, "cracks.png")
    r = run_plot("cracks", os.path.join(d, "cracks.dump"), "--particles", os.path.join(d, "dump.ucs.*"), "-o", out)
    png_ok(out)
    assert f"{k['nt']} tensile, {k['ns']} shear" in r.stdout, (r.stdout, k)
    out = os.path.join(d, "cracks_bare.png")
    r = run_plot("cracks", os.path.join(d, "cracks.dump"), "--step", "10000", "-o", out)
    png_ok(out)
    nt, ns = (int(w) for w in r.stdout.split()[0:3:2])
    assert nt + ns == k["ncr10"], (r.stdout, k["ncr10"])
    out = os.path.join(d, "cracks_empty.png")
    run_plot("cracks", os.path.join(d, "cracks.empty"), "-o", out)
    assert os.path.getsize(out) > 1000
    out = os.path.join(d, "forces.png")
    r = run_plot("forces", os.path.join(d, "contacts.dump"), "--particles", os.path.join(d, "dump.ucs.*"), "-o", out)
    png_ok(out)
    assert f"{k['nc']} contacts" in r.stdout
    out = os.path.join(d, "forces_bare.png")
    run_plot("forces", os.path.join(d, "contacts.dump"), "-o", out)
    png_ok(out)
    out = os.path.join(d, "disp.png")
    r = run_plot("displacement", os.path.join(d, "dump.ucs.*"), "-o", out)
    png_ok(out)
    dmax = float(r.stdout.split("=")[1].split()[0])
    close(dmax, k["dmax"], 1e-4, "max |d| from x - x0")
    out = os.path.join(d, "disp_dxdy.png")
    r = run_plot("displacement", os.path.join(d, "dump.dxdy"), "--no-arrows", "-o", out)
    png_ok(out)
    close(float(r.stdout.split("=")[1].split()[0]), k["dmax"], 1e-4, "max |d| from dx dy")
    run_plot("displacement", os.path.join(d, "dump.ucs.0"), "-o", out, expect=1)  # no reference


def test_contact_segments_geometry():
    from cleave_post import plots
    p = dp.Frame(0, "atoms", ["id", "x", "y", "radius"], np.array([[1, 0, 0, 1.0], [2, 2, 0, 1.0]]),
                 np.zeros((3, 2)), ("ff",) * 3)
    c = {"id1": np.array([1, 1, 7]), "id2": np.array([2, 0, 8]), "x": np.array([1.0, 0.0, 5.0]),
         "y": np.array([0.0, -1.0, 5.0]), "fx": np.array([1.0, 0.0, 0.0]), "fy": np.array([0.0, 1.0, 2.0])}
    seg = plots.contact_segments(c, p)
    assert np.allclose(seg[0], [[0, 0], [2, 0]])     # centre to centre
    assert np.allclose(seg[1], [[0, 0], [0, -2]])    # wall: centre, through the contact point
    assert np.allclose(seg[2][:, 0], 5.0) and seg[2][0, 1] < 5 < seg[2][1, 1]  # unknown ids: along the force
    cr = {"x": np.array([0.0]), "y": np.array([0.0]), "nx": np.array([1.0]), "ny": np.array([0.0]),
          "radius": np.array([0.5])}
    assert np.allclose(plots.crack_segments(cr)[0], [[0, -0.5], [0, 0.5]])  # perpendicular, length 2 r


def write_sweep_inputs(d):
    res = os.path.join(d, "results.csv")
    with open(res, "w") as f:
        f.write("# cleave sweep\ndip_angle_deg,peak_strength_MPa,peak_strain_percent,E_GPa,n_cracks,n_tensile,"
                "n_shear,n_bonds,n_broken,damage_D\n")
        for a in (0, 15, 30, 45, 60, 75, 90):
            for seed in range(2):
                s = 45 + 0.3 * a + seed
                f.write(f"{a},{s},{0.95 + 0.004 * a},{3.9 + 0.006 * a},{3000 + 40 * a},{2400 + 30 * a},"
                        f"{600 + 10 * a},56000,{500 + 35 * a},{(500 + 35 * a) / 56000:.4f}\n")
        f.write("intact,80,1.8,4.4,8800,7000,1800,57000,4900,0.086\n")
    paper = os.path.join(REFERENCE, "pfc2d_results.csv")
    lab = os.path.join(REFERENCE, "lab_properties.yaml")
    assert os.path.exists(paper) and os.path.exists(lab), "examples/ucs_flaw/reference/ is part of the repository"
    return res, paper, lab


def test_plot_sweep():
    from cleave_post import sweep
    d = tmpdir("sweep")
    res, paper, lab = write_sweep_inputs(d)
    r = run_plot("sweep", res, "--paper", paper, "--lab", lab, "-o", os.path.join(d, "fig"))
    for name in ("strength", "modulus", "strain", "kd", "damage"):
        png_ok(os.path.join(d, f"fig_{name}.png"))
        assert f"fig_{name}.png" in r.stdout
    t = sweep.read_table(res)
    assert list(t["angles"]) == [0, 15, 30, 45, 60, 75, 90]
    close(t["peak_strength_MPa"][0], 45.5, 1e-12, "mean of two seeds")
    close(t["peak_strength_MPa_sd"][0], 0.5, 1e-12, "spread of two seeds")
    assert t["intact"]["peak_strength_MPa"] == 80.0
    lb = sweep.read_lab(lab)
    assert lb["kd"] == {0.0: 0.533, 90.0: 0.056} and lb["ucs"] == 80.43
    p = sweep.read_table(paper)
    assert p["intact"]["peak_strength_MPa"] == 78.73
    # Kd of the paper's 0-degree model: (78.73 - 46.54) / 78.73
    close(sweep._kd(p, "peak_strength_MPa")[0][0], (78.73 - 46.54) / 78.73, 1e-12, "paper Kd(0)")
    # without paper and lab, without an intact row
    res2 = os.path.join(d, "r2.csv")
    with open(res2, "w") as f:
        f.write("dip_angle_deg,peak_strength_MPa,peak_strain_percent,E_GPa\n0,40,1,4\n90,70,1.3,\n")
    run_plot("sweep", res2, "-o", os.path.join(d, "bare.png"))
    png_ok(os.path.join(d, "bare_kd.png"))


def test_observables_command():
    d = tmpdir("obs")
    e, s, k = curve_concave(n=400)
    p = os.path.join(d, "log.cleave")
    write_log(p, [(LOG_COLUMNS, thermo_rows(e, s))])
    r = run_plot("observables", p)
    assert "crack closure sigma_cc" in r.stdout and "method cc" in r.stdout, r.stdout
    r = run_plot("observables", p, "--json")
    import json
    j = json.loads(r.stdout)
    close(j["sigma_cc"], k["sj"], 0.03, "sigma_cc via CLI")
    r = run_plot("observables", p, "--csv-row", "45", "--csv-header")
    lines = r.stdout.strip().splitlines()
    assert lines[0].startswith("dip_angle_deg,peak_strength_MPa") and lines[1].startswith("45,"), lines
    row = lines[1].split(",")
    assert len(row) == 10
    close(float(row[1]), s.max() * 1e-6, 1e-5, "csv peak MPa")
    close(float(row[3]), k["Ej"] * 1e-9, 0.01, "csv E_GPa")


def test_help_lists_commands():
    r = run_plot("-h")
    for c in ("stress-strain", "cracks", "forces", "displacement", "energy", "sweep", "observables"):
        assert c in r.stdout, c
    run_plot("nonsense", expect=2)


# ----------------------------------------------------------------------------------------------------------
# real cleave output


def cleave_help(cleave):
    r = subprocess.run([cleave, "-h"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return r.stdout


def styles_of(help_text, kind):
    """Style names listed by `cleave -h` under '<Kind> styles:'."""
    names, inside = set(), False
    for line in help_text.splitlines():
        if line.strip().lower() == f"{kind} styles:":
            inside = True
            continue
        if inside:
            if not line.startswith(" ") or not line.strip():
                if line.strip():
                    break
                continue
            names.add(line.split()[0])
    return names


def test_real_log_from_cleave(cleave):
    cleave_help(cleave)
    d = tmpdir("real_log")
    deck = os.path.join(d, "in.log")
    with open(deck, "w") as f:
        f.write("units si\ndimension 2\nboundary f f p\nregion box block -3mm 3mm -6mm 6mm -0.5 0.5\n"
                "create_box 1 box\nregion spec block -2.5mm 2.5mm -5mm 5mm -0.5 0.5\n"
                "create_particles 1 lattice square 0.5mm region spec radius 0.25mm density 2400\n"
                "variable s equal step*2.0\nthermo 10\nthermo_style custom step time v_s atoms ke nbond\n"
                "timestep 1e-7\nrun 50\nprint \"between runs\"\nrun 30\n")
    log = os.path.join(d, "log.cleave")
    r = subprocess.run([cleave, "-in", deck, "-log", log, "-screen", "none"], capture_output=True, text=True,
                       timeout=120, cwd=d)
    assert r.returncode == 0, f"cleave could not run the style-free deck: {r.stderr.strip()[-300:]}"
    b = lf.read_log(log)
    assert len(b) == 2, b
    assert b[0].columns[0] == "Step" and "v_s" in b[0].columns, b[0].columns
    assert b[0].complete and b[1].complete and b[0].nsteps == 50 and b[1].nsteps == 30
    assert list(b[0]["Step"]) == [0, 10, 20, 30, 40, 50] and np.allclose(b[0]["v_s"], 2.0 * b[0]["Step"])
    t = lf.thermo(log, ["Step", "v_s"])
    assert len(t["v_s"]) == 9, len(t["v_s"])
    out = os.path.join(d, "real.png")
    run_plot("stress-strain", log, "-x", "Step", "-y", "v_s", "--scale-x", "1", "--scale-y", "1",
             "--xlabel", "step", "--ylabel", "v_s", "-o", out)
    png_ok(out)


UCS_DECK = """units        si
dimension    2
thickness    1.0
boundary     f f p
region       box block -30mm 30mm -7mm 7mm -0.5 0.5
create_box   1 box
region       spec block -2.5mm 2.5mm -5mm 5mm -0.5 0.5
create_particles 1 region spec radius uniform 0.2mm 0.3mm density 2400 porosity 0.2 seed 7
contact_style linear emod 35GPa kratio 1.5 friction 0.4
bond_style   parallel emod 35GPa kratio 1.5 tensile 50MPa 5MPa shear 50MPa 5MPa lambda 1.0
create_bonds all gap 2e-5
fix          top all wall_move plane y 5mm hi velocity 0 -0.1 0
fix          bot all wall_move plane y -5mm lo velocity 0 0.1 0
fix          nve all nve/sphere damp/local 0.7
timestep     auto 0.8
variable     strain equal (0.01-(f_top[4]-f_bot[4]))/0.01
variable     stress equal (f_top[2]-f_bot[2])/2/(0.005*1.0)
thermo       100
thermo_style custom step time v_strain v_stress nbond nbroken ntensile nshear damage {energy}
{dumps}
run          {steps}
"""


def run_deck(cleave, d, deck, name):
    with open(os.path.join(d, name), "w") as f:
        f.write(deck)
    log = os.path.join(d, "log." + name)
    r = subprocess.run([cleave, "-in", name, "-log", log, "-screen", "none"], capture_output=True, text=True,
                       timeout=600, cwd=d)
    return r, log


def test_real_compression_run(cleave):
    h = cleave_help(cleave)
    need = {"contact": {"linear"}, "bond": {"parallel"}, "fix": {"wall_move", "nve/sphere"}, "dump": {"custom"}}
    missing = [f"{k} {n}" for k, names in need.items() for n in sorted(names) if n not in styles_of(h, k)]
    assert not missing, "cleave lacks the styles of the compression deck: " + ", ".join(missing)
    d = tmpdir("real_ucs")
    dumps = styles_of(h, "dump")
    energy = "ebound estrain ekin eslip edamp ebroken"
    custom = "dump d all custom 4000 dump.ucs.* id type x y z radius vx vy fx fy"
    r, log = run_deck(cleave, d, UCS_DECK.format(energy=energy, dumps=custom, steps=16000), "in.ucs")
    assert r.returncode == 0, f"tiny compression deck (the README's deck, smaller) failed:\n{r.stderr[-2000:]}"
    t = lf.thermo(log, ["v_strain", "v_stress"])
    assert len(t["v_stress"]) > 10 and np.nanmax(t["v_stress"]) > 0, t["v_stress"]
    res = ob.stages(t["v_strain"], t["v_stress"])
    print(f"  real run: sigma_c {res['sigma_c']:.4g} Pa at strain {res['eps_c']:.4g}, E_t50 {res['E_t50']:.4g} Pa")
    assert res["sigma_c"] > 0
    for cmd, extra in (("stress-strain", ["--stages"]), ("energy", [])):
        out = os.path.join(d, cmd + ".png")
        run_plot(cmd, log, *extra, "-o", out)
        png_ok(out)
    out = os.path.join(d, "displacement.png")
    run_plot("displacement", os.path.join(d, "dump.ucs.*"), "-o", out)
    png_ok(out)
    part = ["--particles", os.path.join(d, "dump.ucs.*")]
    # Local dumps (`dump ID GROUP local N FILE cracks|contacts|bonds`, or a style of that name).
    for kind, cmd in (("cracks", "cracks"), ("contacts", "forces")):
        if "local" in dumps:
            line = f"dump loc all local 4000 {kind}.dump {kind}"
        else:
            assert kind in dumps, f"cleave has no local dump style for {cmd} (dump styles: {sorted(dumps)})"
            line = f"dump loc all {kind} 4000 {kind}.dump"
        r, _ = run_deck(cleave, d, UCS_DECK.format(energy="", dumps=f"{custom}\n{line}", steps=16000), f"in.{kind}")
        assert r.returncode == 0, (f"{cmd} on real output: the deck line '{line}' was refused: "
                                   f"{r.stderr.strip().splitlines()[-1] if r.stderr.strip() else r.returncode}")
        out = os.path.join(d, cmd + ".png")
        run_plot(cmd, os.path.join(d, f"{kind}.dump"), *part, "-o", out)
        png_ok(out)
