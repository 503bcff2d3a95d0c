#!/usr/bin/python3
"""The shipped examples run (at quick resolution) and give well-formed, physically sane output.

ucs_flaw via tools/ucs_sweep.py for alpha = 0 and intact: results.csv has the documented columns,
tensile cracks outnumber shear cracks, the run passed its peak, and the energy balance closes to 1 %
of the boundary work. brazilian at quick resolution: the run stops at a split (not at the crushing of
the pole particles), with a tensile strength in a sane range and mostly tensile cracks. The intact
specimen must be the strongest of the three. Honest scope: the full dip-angle trend of the paper is
NOT asserted here, because the quick resolution does not resolve
the 1 mm flaw (see examples/ucs_flaw/README.md).
Run: /usr/bin/python3 tests/decks/test_examples.py path/to/cleave
"""
import csv
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "tools"))
from cleave_post import logfile  # noqa: E402

COLUMNS = ["dip_angle_deg", "peak_strength_MPa", "peak_strain_percent", "E_GPa", "n_cracks", "n_tensile",
           "n_shear", "n_bonds", "n_broken", "damage_D"]


def main():
    cleave = os.path.abspath(sys.argv[1])
    passed, failed = 0, []

    def check(name, ok, detail=""):
        nonlocal passed
        if ok:
            passed += 1
        else:
            failed.append(f"{name}: {detail}")

    with tempfile.TemporaryDirectory() as tmp:
        r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "ucs_sweep.py"), "--res", "quick",
                            "--angles", "0,90,intact", "-j", "2", "-o", tmp, "--cleave", cleave],
                           capture_output=True, text=True, timeout=1500)
        check("sweep tool runs", r.returncode == 0, r.stderr[-2000:])
        if r.returncode == 0:
            with open(os.path.join(tmp, "results.csv")) as f:
                rows = list(csv.DictReader(f))
            check("results.csv columns", rows and list(rows[0].keys()) == COLUMNS, str(rows[:1]))
            check("results.csv rows", [x["dip_angle_deg"] for x in rows] == ["0", "90", "intact"], str(rows))
            if len(rows) == 3:
                pk = {x["dip_angle_deg"]: float(x["peak_strength_MPa"]) for x in rows}
                check("peak strength rises from 0 to 90 degrees", pk["0"] < pk["90"], str(pk))
                check("the intact specimen is stronger than the 0-degree one", pk["intact"] > pk["0"], str(pk))
                # The flawed specimen closest to intact (flaw along the load) is still weaker: at the
                # quick resolution 69.6 against 75.0 MPa in results_quick_calibrated.csv.
                check("the intact specimen is stronger than the 90-degree one", pk["intact"] > pk["90"], str(pk))
            for row in rows:
                a = row["dip_angle_deg"]
                check(f"{a}: tensile cracks outnumber shear", int(row["n_tensile"]) > int(row["n_shear"]), str(row))
                check(f"{a}: cracks = broken bonds", int(row["n_cracks"]) == int(row["n_broken"]), str(row))
                check(f"{a}: peak strength positive", float(row["peak_strength_MPa"]) > 1, str(row))
                t = logfile.thermo(os.path.join(tmp, f"a{a}", "log.cleave"), ["v_stress", "ebalance"], block=0)
                wb = t["ebound"]
                worst = max(abs(t["ebalance"][i]) / wb[i] for i in range(len(wb)) if wb[i] > 1e-3 * max(wb))
                check(f"{a}: energy balance within 1 %", worst < 0.01, f"{worst:.4f}")
                check(f"{a}: run passed its peak", t["v_stress"][-1] < 0.7 * max(t["v_stress"]), "")
        # The time step: `timestep auto ${dt_safety}`, 0.8 of the critical one by default (the quick set),
        # 1.0 from red_sandstone_calibrated.yaml, and the command line wins over both.
        def dt_ratio(log_text):
            m = re.search(r"timestep auto: critical ([0-9.e+-]+) s, using ([0-9.e+-]+) s", log_text)
            return float(m.group(2)) / float(m.group(1)) if m else None
        if r.returncode == 0:
            check("quick set: timestep auto 0.8", abs(dt_ratio(open(os.path.join(tmp, "a0", "log.cleave")).read())
                                                      - 0.8) < 1e-5, "")
        short = os.path.join(ROOT, "examples", "ucs_flaw", "in.ucs")
        for extra, want in ((["-var", "params", "red_sandstone_calibrated.yaml"], 1.0),
                            (["-var", "params", "red_sandstone_calibrated.yaml", "-var", "dt_safety", "0.5"], 0.5)):
            d = tempfile.mkdtemp(dir=tmp)
            r2 = subprocess.run([cleave, "-in", short, "-var", "alpha", "intact", "-var", "res", "quick", "-var",
                                 "max_steps", "10", "-screen", "none"] + extra, cwd=d, capture_output=True, text=True, timeout=600,
                                env=dict(os.environ, OMP_NUM_THREADS="1"))
            got = dt_ratio(open(os.path.join(d, "log.cleave")).read()) if r2.returncode == 0 else None
            check(f"timestep auto {want} with {' '.join(extra)}", got is not None and abs(got - want) < 1e-5,
                  f"{got} {r2.stderr[-500:]}")
        bz = os.path.join(tmp, "brazilian")
        os.makedirs(bz)
        r = subprocess.run([cleave, "-in", os.path.join(ROOT, "examples", "brazilian", "in.brazilian"), "-var", "res",
                            "quick", "-screen", "none"], cwd=bz, capture_output=True, text=True, timeout=900,
                           env=dict(os.environ, OMP_NUM_THREADS="1"))
        check("brazilian runs", r.returncode == 0, r.stderr[-2000:])
        if r.returncode == 0:
            text = open(os.path.join(bz, "log.cleave")).read()
            st = [float(l.split()[1]) for l in text.splitlines() if l.startswith("tensile_strength_MPa")]
            check("brazilian: split detected", "split 1" in text, text[-500:])
            # A pole-crushing stop gives ~0.1 MPa; the split of the calibrated set ~18-20 MPa.
            check("brazilian: tensile strength in range", len(st) == 1 and 2 < st[0] < 60, str(st))
            t = logfile.thermo(os.path.join(bz, "log.cleave"), ["v_sigma_t", "ntensile", "nshear"], block=0)
            check("brazilian: tensile cracks outnumber shear", t["ntensile"][-1] > t["nshear"][-1], "")
    for f in failed:
        print("FAIL", f)
    print(f"{passed} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
