#!/usr/bin/python3
"""Time per particle-step against system size (issue 6: constant within 15 % from 2,000 to 200,000
disks in 2D and from 10,000 to 1,000,000 spheres in 3D).

    /usr/bin/python3 bench/scaling.py [--cleave build/cleave] [--steps 200] [--threads 1] [--only 2d|3d]

Each system is a lattice (hex in 2D, fcc in 3D) of touching particles (radius 0.5005 x spacing, so
every nearest-neighbour pair is a contact), linear contacts, parallel bonds on every touching pair in
2D (the bonded case) and unbonded in 3D (the granular case), a small random-free shear velocity so that
the contacts slide, local damping, fixed box; the rate is cleave's own "particle-steps/s" over the run
loop. Prints one row per size and the spread of the time per particle-step relative to the median.
"""
import argparse
import math
import os
import re
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def deck(dim, n, steps):
    s = 1e-3  # lattice spacing (m)
    if dim == 2:
        # hex lattice: rows s apart in x, s*sqrt(3)/2 in y
        area = n * s * s * math.sqrt(3) / 2
        side = math.sqrt(area)
        lat = "hex"
        zlo, zhi = "-0.5", "0.5"
        bonds = ("bond_style parallel emod 1e8 kratio 2 tensile 1e15 0 shear 1e15 0\n"
                 "create_bonds all gap 0.01mm\n")
        vel = "velocity all set 0.001 0 0\n"
    else:
        vol = n * s ** 3 / math.sqrt(2) / 1.0  # fcc of nearest-neighbour distance s: s^3/sqrt(2) per site
        side = vol ** (1 / 3)
        lat = "fcc"
        zlo, zhi = f"{-side / 2:.6g}", f"{side / 2:.6g}"
        bonds = ""
        vel = "velocity all set 0.001 0 0\n"
    h = side / 2
    # fcc in cleave: SPACING is the cubic cell; nearest neighbours at SPACING/sqrt(2)
    spacing = s if dim == 2 else s * math.sqrt(2)
    return f"""units si
dimension {dim}
boundary f f {'p' if dim == 2 else 'f'}
region box block {-h - 2 * s:.6g} {h + 2 * s:.6g} {-h - 2 * s:.6g} {h + 2 * s:.6g} {zlo if dim == 2 else f'{-h - 2 * s:.6g}'} {zhi if dim == 2 else f'{h + 2 * s:.6g}'}
create_box 1 box
region spec block {-h:.6g} {h:.6g} {-h:.6g} {h:.6g} {zlo if dim == 2 else f'{-h:.6g}'} {zhi if dim == 2 else f'{h:.6g}'}
create_particles 1 lattice {lat} {spacing:.6g} region spec radius {0.5005 * s:.6g} density 2500
contact_style linear kn 1e6 ks 5e5 friction 0.4
{bonds}{vel}fix nve all nve/sphere damp/local 0.3
timestep auto 0.5
thermo {steps}
thermo_style custom step atoms ncontact nbond
thermo_modify progress no
run {steps}
"""


def run(binary, dim, n, steps, threads):
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, "in.scale"), "w") as f:
            f.write(deck(dim, n, steps))
        r = subprocess.run([binary, "-in", "in.scale", "-threads", str(threads), "-log", "log.txt", "-screen", "none"],
                           cwd=d, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(r.stderr[-2000:] + r.stdout[-2000:])
        log = open(os.path.join(d, "log.txt")).read()
    m = re.search(r"([0-9.e+]+) particle-steps/s", log)
    atoms = re.findall(r"^\s+\d+\s+(\d+)\s+(\d+)\s+(\d+)\s*$", log, re.M)
    return float(m.group(1)), atoms[-1] if atoms else ("?", "?", "?")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cleave", default=os.path.join(ROOT, "build", "cleave"))
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--only", choices=["2d", "3d"])
    a = ap.parse_args()
    cases = []
    if a.only in (None, "2d"):
        cases += [(2, n) for n in (2000, 20000, 200000)]
    if a.only in (None, "3d"):
        cases += [(3, n) for n in (10000, 100000, 1000000)]
    rows = {}
    print(f"{'dim':>3} {'target N':>9} {'atoms':>9} {'contacts':>9} {'bonds':>9} {'particle-steps/s':>17} {'ns/particle-step':>17}")
    for dim, n in cases:
        rate, (atoms, nc, nb) = run(a.cleave, dim, n, a.steps, a.threads)
        rows.setdefault(dim, []).append(1e9 / rate)
        print(f"{dim:>3} {n:>9} {atoms:>9} {nc:>9} {nb:>9} {rate:>17.3e} {1e9 / rate:>17.1f}", flush=True)
    for dim, ts in rows.items():
        med = sorted(ts)[len(ts) // 2]
        print(f"{dim}D: time per particle-step from {min(ts):.1f} to {max(ts):.1f} ns, spread "
              f"{100 * (max(ts) - min(ts)) / med:.0f} % of the median (target: within 15 %)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
