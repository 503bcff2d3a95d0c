"""A small bonded specimen compressed to failure (the parallel-bond model).

Checks, on a 2D specimen of about 600 parallel-bonded disks loaded by two platens past its peak:
  * energy balance: boundary work = stored strain + kinetic + dissipated + released, within 1 % of the
    boundary work at every thermo output once the platens have done measurable work;
  * the crack dump lists exactly `nbroken` cracks, and its tensile/shear counts equal ntensile/nshear;
  * bonds did break, the specimen passed its peak, and tensile cracks outnumber shear cracks.
Run: PYTHONPATH=tools /usr/bin/python3 -m pytest -q tests/decks/test_bonded_specimen.py --cleave build/cleave
"""
import os
import subprocess

import numpy as np
import pytest

from cleave_post import dump, logfile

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


@pytest.fixture(scope="module")
def run(cleave, workdir):
    """The specimen run once for the module: (thermo of its loading block, the crack dump's last frame)."""
    with open(os.path.join(workdir, "in.spec"), "w") as f:
        f.write(DECK)
    r = subprocess.run([cleave, "-in", "in.spec", "-screen", "none"], cwd=workdir, capture_output=True, text=True,
                       timeout=800)
    assert r.returncode == 0, r.stderr
    t = logfile.thermo(os.path.join(workdir, "log.cleave"), ["v_stress", "ebalance"], block=0)
    frames = dump.read_dump(os.path.join(workdir, "cracks.dump"))
    return t, frames


def test_energy_balance_within_1_percent_at_every_output(run):
    t, _ = run
    wb = t["ebound"]
    worst = 0.0
    for i in range(len(wb)):
        if wb[i] > 1e-3 * max(wb):
            worst = max(worst, abs(t["ebalance"][i]) / wb[i])
    assert worst < 0.01, f"worst |ebalance|/ebound = {worst:.4f}"


def test_specimen_failed_past_its_peak(run):
    t, _ = run
    assert t["v_stress"][-1] < 0.6 * max(t["v_stress"]), \
        f"final {t['v_stress'][-1]:.3g} vs peak {max(t['v_stress']):.3g}"


def test_bonds_broke(run):
    t, _ = run
    assert int(t["nbroken"][-1]) > 10, f"nbroken = {int(t['nbroken'][-1])}"


def test_tensile_cracks_outnumber_shear_cracks(run):
    t, _ = run
    nt, ns = int(t["ntensile"][-1]), int(t["nshear"][-1])
    assert nt > ns, f"{nt} tensile vs {ns} shear"


def _modes(frames):
    return frames[-1]["mode"] if frames and frames[-1].n else np.zeros(0)


def test_crack_dump_lists_exactly_nbroken_cracks(run):
    t, frames = run
    mode, nbroken = _modes(frames), int(t["nbroken"][-1])
    assert len(mode) == nbroken, f"{len(mode)} rows vs {nbroken}"


def test_crack_modes_match_ntensile_nshear(run):
    t, frames = run
    mode = _modes(frames)
    nt, ns = int(t["ntensile"][-1]), int(t["nshear"][-1])
    got = (int((mode == 1).sum()), int((mode == 2).sum()))
    assert got == (nt, ns), f"dump {got} vs thermo {(nt, ns)}"
