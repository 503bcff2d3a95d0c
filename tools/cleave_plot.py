#!/usr/bin/python3
"""cleave_plot: figures and observables from cleave output (log.cleave, text dumps, local dumps).

    cleave_plot.py stress-strain LOG... [-x v_strain] [-y v_stress] [--scale-y 1e-6] [--label L ...] -o out.png
    cleave_plot.py cracks CRACKDUMP [--particles DUMP] -o out.png
    cleave_plot.py forces CONTACTDUMP [--particles DUMP] -o out.png
    cleave_plot.py displacement DUMP -o out.png
    cleave_plot.py energy LOG [-x v_strain] -o out.png
    cleave_plot.py sweep RESULTS.csv [--paper pfc2d_results.csv] [--lab lab.yaml] -o PREFIX
    cleave_plot.py observables LOG [-x v_strain] [-y v_stress] [--json | --csv-row ANGLE]

Run with /usr/bin/python3 (Debian's numpy and matplotlib). `cleave_plot.py COMMAND -h` for the options;
tools/README.md documents each command and every observable.
"""
import argparse
import json
import math
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree

# tools/, this script's folder, is sys.path[0] when it runs as a script
from cleave_post import observables as obs  # noqa: E402
from cleave_post.dump import DumpError  # noqa: E402
from cleave_post.logfile import LogError, thermo  # noqa: E402


def _common_curve(p, y=True):
    p.add_argument("-x", default="v_strain", help="strain column (default v_strain)")
    if y:
        p.add_argument("-y", default="v_stress", help="stress column (default v_stress)")
    p.add_argument("--scale-x", type=float, default=100.0, help="strain multiplier (default 100: percent)")
    if y:
        p.add_argument("--scale-y", type=float, default=1e-6, help="stress multiplier (default 1e-6: Pa -> MPa)")
    p.add_argument("--block", type=int, default=None,
                   help="use only this thermo block (0-based, negative from the end) among those holding the "
                        "columns; default: all of them joined")


def _out(p, what="output PNG"):
    p.add_argument("-o", "--output", required=True, help=what)
    p.add_argument("--title", default=None, help="figure title")


def parser():
    ap = argparse.ArgumentParser(prog="cleave_plot.py", description=__doc__.split("\n")[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    p = sub.add_parser("stress-strain", help="stress-strain curves of one or more logs (Fig. 4)")
    p.add_argument("logs", nargs="+", metavar="LOG")
    _common_curve(p)
    p.add_argument("--label", action="append", default=None, help="curve label, once per LOG (default: folder)")
    p.add_argument("--stages", action="store_true", help="mark sigma_cc, sigma_ci, sigma_cd, sigma_c")
    p.add_argument("--cracks", default=None, help="crack-count column(s) for sigma_ci, e.g. ntensile+nshear")
    p.add_argument("--lateral", default=None, help="lateral-strain column (Poisson, volumetric sigma_cd)")
    p.add_argument("--xlabel", default=None)
    p.add_argument("--ylabel", default=None)
    _out(p)

    p = sub.add_parser("cracks", help="crack map: tensile red, shear black (Fig. 12b)")
    p.add_argument("dump", nargs="+", metavar="CRACKDUMP", help="local crack dump (file, files or 'name.*' series)")
    p.add_argument("--particles", nargs="+", default=None, metavar="DUMP",
                   help="particle dump drawn underneath (file, files or 'dump.*' series)")
    p.add_argument("--step", type=int, default=None, help="cracks up to this step (default: all)")
    _out(p)

    p = sub.add_parser("forces", help="contact-force chains (Fig. 12c)")
    p.add_argument("dump", nargs="+", metavar="CONTACTDUMP", help="local contact dump (file, files or series)")
    p.add_argument("--particles", nargs="+", default=None, metavar="DUMP",
                   help="particle dump: chains between particle centres")
    p.add_argument("--step", type=int, default=None, help="snapshot (default: last)")
    p.add_argument("--max-width", type=float, default=3.0, help="line width (points) of the largest force")
    _out(p)

    p = sub.add_parser("displacement", help="displacement field (Fig. 12d)")
    p.add_argument("dump", nargs="+", metavar="DUMP",
                   help="particle dump (file with snapshots, files or 'dump.*' series)")
    p.add_argument("--step", type=int, default=None, help="snapshot (default: last)")
    p.add_argument("--ref-step", type=int, default=None, help="reference snapshot when no dx dy (default: first)")
    p.add_argument("--no-arrows", action="store_true", help="colour only")
    p.add_argument("--cmap", default="turbo")
    _out(p)

    p = sub.add_parser("energy", help="stress and energy terms against strain (Fig. 13)")
    p.add_argument("log", metavar="LOG")
    _common_curve(p)
    _out(p)

    p = sub.add_parser("sweep", help="strength, modulus, peak strain, Kd, damage against dip angle (Figs. 5-8)")
    p.add_argument("results", metavar="RESULTS.csv")
    p.add_argument("--paper", default=None, help="the paper's table (pfc2d_results.csv)")
    p.add_argument("--lab", default=None, help="laboratory values (lab_properties.yaml)")
    p.add_argument("-o", "--output", required=True,
                   help="prefix: writes PREFIX_{strength,modulus,strain,kd,damage}.png")

    p = sub.add_parser("observables", help="print peak, moduli and the five stages of a curve")
    p.add_argument("log", metavar="LOG")
    p.add_argument("-x", default="v_strain")
    p.add_argument("-y", default="v_stress")
    p.add_argument("--block", type=int, default=None)
    p.add_argument("--cracks", default=None, help="crack-count column(s) for sigma_ci, e.g. ntensile+nshear")
    p.add_argument("--lateral", default=None, help="lateral-strain column")
    p.add_argument("--dimension", type=int, default=2, choices=(2, 3), help="for the volumetric strain")
    p.add_argument("--lateral-sign", choices=("auto", "same", "opposite"), default="auto",
                   help="lateral strain convention against the axial one (default auto: the one giving nu >= 0)")
    p.add_argument("--cd-fraction", type=float, default=0.5, help="E_t / E_linear defining sigma_cd (default 0.5)")
    g = p.add_mutually_exclusive_group()
    g.add_argument("--json", action="store_true", help="print JSON")
    g.add_argument("--csv-row", metavar="ANGLE", default=None,
                   help="print one RESULTS.csv row for this dip angle (or 'intact')")
    p.add_argument("--csv-header", action="store_true", help="with --csv-row: print the header line first")
    p.add_argument("--modulus", choices=("t50", "s50", "sc", "linear"), default="t50",
                   help="E_GPa of --csv-row: tangent at 50 %% (default), secant at 50 %%, peak secant, linear stage")
    return ap


CSV_HEADER = ("dip_angle_deg,peak_strength_MPa,peak_strain_percent,E_GPa,n_cracks,n_tensile,n_shear,n_bonds,"
              "n_broken,damage_D")


def _last(t, *names):
    for n in names:
        for k in t:
            if k.lower() == n:
                v = [x for x in t[k] if math.isfinite(x)]
                if v:
                    return v[-1]
    return math.nan


def _fmt(v):
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def cmd_observables(a):
    need = [a.x, a.y] + (a.cracks.split("+") if a.cracks else []) + ([a.lateral] if a.lateral else [])
    t = thermo(a.log, need, block=a.block)
    cr = sum(t[c] for c in a.cracks.split("+")) if a.cracks else None
    r = obs.stages(t[a.x], t[a.y], lateral=t[a.lateral] if a.lateral else None, cracks=cr,
                   dimension=a.dimension, cd_fraction=a.cd_fraction, lateral_convention=a.lateral_sign)
    if a.csv_row is not None:
        E = {"t50": r["E_t50"], "s50": r["E_s50"], "sc": r["E_sc"], "linear": r["E_linear"]}[a.modulus]
        nt, ns = _last(t, "ntensile"), _last(t, "nshear")
        nb, nbr = _last(t, "nbond"), _last(t, "nbroken")
        ncr = nt + ns if math.isfinite(nt) and math.isfinite(ns) else nbr
        row = [a.csv_row, r["sigma_c"] * 1e-6, r["eps_c"] * 100, E * 1e-9, ncr, nt, ns,
               nb + nbr if math.isfinite(nbr) else nb, nbr, _last(t, "damage")]
        if a.csv_header:
            print(CSV_HEADER)
        print(",".join("" if isinstance(v, float) and not math.isfinite(v) else
                       (f"{v:.6g}" if isinstance(v, float) else str(v)) for v in row))
        return 0
    if a.json:
        print(json.dumps(r, indent=1, default=lambda o: list(o) if isinstance(o, tuple) else str(o)))
        return 0
    rows = [("peak strength sigma_c", "sigma_c"), ("strain at peak eps_c", "eps_c"),
            ("tangent modulus at 50 % E_t50", "E_t50"), ("secant modulus at 50 % E_s50", "E_s50"),
            ("peak secant modulus sigma_c/eps_c", "E_sc"), ("linear-stage modulus E_linear", "E_linear"),
            ("Poisson's ratio nu", "nu"), ("crack closure sigma_cc", "sigma_cc"), ("  at strain", "eps_cc"),
            ("crack initiation sigma_ci", "sigma_ci"), ("  at strain", "eps_ci"),
            ("crack damage sigma_cd", "sigma_cd"), ("  at strain", "eps_cd"),
            ("post-peak drop (sigma_c - sigma_end)/sigma_c", "post_peak_drop")]
    print(f"# {a.log}: {a.y} against {a.x} (units of the log)")
    for label, key in rows:
        print(f"{label:46s} {_fmt(r.get(key))}")
    for k, v in r["methods"].items():
        print(f"method {k:3s} {v}")
    for w in r["warnings"]:
        print(f"warning: {w}")
    return 0


def main(argv=None):
    a = parser().parse_args(argv)
    errors = (LogError, DumpError, OSError, ValueError)  # PlotError is a ValueError
    try:
        if a.command == "observables":  # no matplotlib needed
            return cmd_observables(a)
        from cleave_post import plots
        if a.command == "stress-strain":
            out, res = plots.stress_strain(a.logs, a.output, a.x, a.y, a.scale_x, a.scale_y, a.label, a.block,
                                           a.stages, a.cracks, a.lateral, a.xlabel, a.ylabel, a.title)
            for r in res:
                if "error" in r:
                    print(f"{r['label']}: {r['error']}")
                    continue
                print(f"{r['label']}: peak {r['sigma_c'] * a.scale_y:.4g} at strain {r['eps_c'] * a.scale_x:.4g} "
                      f"(plot units), E_t50 {r['E_t50']:.4g}, E_s50 {r['E_s50']:.4g} (log units)")
        elif a.command == "cracks":
            out, nt, ns = plots.crack_map(a.dump, a.output, a.particles, a.step, a.title)
            print(f"{nt} tensile, {ns} shear cracks")
        elif a.command == "forces":
            out, n = plots.force_chains(a.dump, a.output, a.particles, a.step, a.max_width, a.title)
            print(f"{n} contacts")
        elif a.command == "displacement":
            out, dmax = plots.displacement_field(a.dump, a.output, a.step, a.ref_step, not a.no_arrows, a.cmap,
                                                 a.title)
            print(f"max |d| = {dmax:.4g} m")
        elif a.command == "energy":
            out, labels = plots.energy(a.log, a.output, a.x, a.y, a.scale_x, a.scale_y, a.block, a.title)
        elif a.command == "sweep":
            from cleave_post.sweep import sweep

            for f in sweep(a.results, a.output, a.paper, a.lab):
                print(f"wrote {f}")
            return 0
    except errors as e:
        print(f"cleave_plot.py {a.command}: error: {e}", file=sys.stderr)
        return 1
    print(f"wrote {os.path.abspath(out)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
