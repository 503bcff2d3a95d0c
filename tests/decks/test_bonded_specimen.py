#!/usr/bin/python3
"""A small bonded specimen compressed to failure (issue: parallel-bond model).

Checks, on a 2D specimen of about 600 parallel-bonded disks loaded by two platens past its peak:
  * energy balance: boundary work = stored strain + kinetic + dissipated + released, within 1 % of the
    boundary work at every thermo output once the platens have done measurable work;
  * the crack dump lists exactly `nbroken` cracks, and its tensile/shear counts equal ntensile/nshear;
  * bonds did break, the specimen passed its peak, and tensile cracks outnumber shear cracks.
Run: /usr/bin/python3 tests/decks/test_bonded_specimen.py path/to/cleave
"""
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from cleave_post import dump, logfile  # noqa: E402

DECK = """
units si
dimension 2
boundary f f p
region box block -12mm 12mm -22mm 22mm -0.5 0.5
create_box 1 box
region spec block -10mm 10mm -20mm 20mm -0.5 0.5
create_particles 1 region spec radius uniform 0.5mm 0.75mm density 2400 porosity 0.2 seed 3
contact_style linear emod 10GPa kratio 1.5 friction 0.4
bond_style parallel emod 10GPa kratio 1.5 tensile 20MPa 4MPa shear 30MPa 6MPa seed 3
create_bonds all gap 0.05mm
fix top all wall_move plane y 20mm hi velocity 0 -0.05 0
fix bot all wall_move plane y -20mm lo velocity 0 0.05 0
fix nve all nve/sphere damp/local 0.7
timestep auto 0.8
variable stress equal (f_top[2]-f_bot[2])/2/0.02
fix pk all peak v_stress every 50
variable post equal (f_pk>1e5)*(v_stress<0.5*f_pk)
fix stop all halt 200 v_post > 0.5 error continue
thermo 500
thermo_style custom step v_stress nbond nbroken ntensile nshear ebound estrain ekin eslip edamp ebroken ebalance
thermo_modify progress no
run 400000
dump c all local 1 cracks.dump cracks
run 0
"""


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
        with open(os.path.join(tmp, "in.spec"), "w") as f:
            f.write(DECK)
        r = subprocess.run([cleave, "-in", "in.spec", "-screen", "none"], cwd=tmp, capture_output=True, text=True,
                           timeout=800)
        if r.returncode != 0:
            print(r.stderr)
            print("0 passed, 1 failed")
            return 1
        t = logfile.thermo(os.path.join(tmp, "log.cleave"), ["v_stress", "ebalance"], block=0)
        wb = t["ebound"]
        worst = 0.0
        for i in range(len(wb)):
            if wb[i] > 1e-3 * max(wb):
                worst = max(worst, abs(t["ebalance"][i]) / wb[i])
        check("energy balance within 1 % at every output", worst < 0.01, f"worst |ebalance|/ebound = {worst:.4f}")
        check("specimen failed past its peak", t["v_stress"][-1] < 0.6 * max(t["v_stress"]),
              f"final {t['v_stress'][-1]:.3g} vs peak {max(t['v_stress']):.3g}")
        nbroken, nt, ns = int(t["nbroken"][-1]), int(t["ntensile"][-1]), int(t["nshear"][-1])
        check("bonds broke", nbroken > 10, f"nbroken = {nbroken}")
        check("tensile cracks outnumber shear cracks", nt > ns, f"{nt} tensile vs {ns} shear")
        frames = dump.read_dump(os.path.join(tmp, "cracks.dump"))
        mode = frames[-1]["mode"] if frames and frames[-1].n else dump.np.zeros(0)
        check("crack dump lists exactly nbroken cracks", len(mode) == nbroken, f"{len(mode)} rows vs {nbroken}")
        check("crack modes match ntensile/nshear", (int((mode == 1).sum()), int((mode == 2).sum())) == (nt, ns),
              f"dump {(int((mode == 1).sum()), int((mode == 2).sum()))} vs thermo {(nt, ns)}")
    for f in failed:
        print("FAIL", f)
    print(f"{passed} passed, {len(failed)} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
