"""cleave's files read by the programs they are meant for.

Usage: PYTHONPATH=tools /usr/bin/python3 -m pytest -q tests/decks/test_formats.py --cleave build/cleave

Runs a small bonded 3D compression (bonds break, contacts carry shear) and a periodic deck in a
temporary directory, then reads what they wrote with the external readers:
  - ASE (python3-ase): the custom dump with ase.io.read(format='lammps-dump-text', index=':');
  - LAMMPS's python module (python3-lammps): log.cleave with lammps.formats.LogFile;
  - Debian's LAMMPS (`lmp`, package lammps): read_data of write_data's files (atom style sphere,
    and hybrid sphere bond with the bonds) and read_dump of the custom dump, written back with
    write_dump and compared with cleave's own numbers; image flags through a periodic box;
  - h5py (python3-h5py) and MDAnalysis's H5MDReader (python3-mdanalysis): the H5MD file;
  - VTK (python3-vtk9): the .vtp files (vtkXMLPolyDataReader); the .pvd series with xml.etree.
tools/setup.sh installs every reader: one that does not import, or a missing `lmp`, fails its tests.
The two decks run once for the module (fixture `runs`).
"""
import importlib
import os
import re
import shutil
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

CLEAVE = None
TMP = None
RUN = {}


def need(module):
    try:
        return importlib.import_module(module)
    except Exception as e:  # not installed, or broken: a broken install
        pytest.fail(f"python module '{module}' does not import ({e.__class__.__name__}: {e}); "
                    f"tools/setup.sh installs it")


def run_cleave(deck, name):
    path = os.path.join(TMP, name + ".in")
    with open(path, "w") as f:
        f.write(deck)
    r = subprocess.run([CLEAVE, "-in", path, "-log", os.path.join(TMP, name + ".log"), "-screen", "none"],
                       cwd=TMP, capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise AssertionError(f"cleave failed on {name}.in:\n{r.stderr}")


def lmp(deck, name):
    exe = shutil.which("lmp") or shutil.which("lmp_serial")
    assert exe, "Debian's LAMMPS (`lmp`, apt package lammps) is not installed; tools/setup.sh installs it"
    path = os.path.join(TMP, name + ".lmp")
    with open(path, "w") as f:
        f.write(deck)
    r = subprocess.run([exe, "-in", path, "-log", os.path.join(TMP, name + ".lmplog"), "-screen", "none"],
                       cwd=TMP, capture_output=True, text=True, timeout=600)
    log = open(os.path.join(TMP, name + ".lmplog")).read() if os.path.exists(os.path.join(TMP, name + ".lmplog")) else ""
    if r.returncode != 0 or "ERROR" in log:
        raise AssertionError(f"LAMMPS failed on {name}.lmp:\n{r.stdout}\n{r.stderr}\n{log[-3000:]}")
    return log


# ------------------------------------------------------------------ our own readers (the reference)

def read_text_dump(path):
    """{step: (columns, rows as float array, box lines)} of a LAMMPS text dump written by cleave."""
    out = {}
    with open(path) as f:
        lines = f.read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i] != "ITEM: TIMESTEP":
            i += 1
            continue
        step = int(lines[i + 1])
        assert lines[i + 2] in ("ITEM: NUMBER OF ATOMS", "ITEM: NUMBER OF ENTRIES"), lines[i + 2]
        n = int(lines[i + 3])
        assert lines[i + 4].startswith("ITEM: BOX BOUNDS "), lines[i + 4]
        box = [tuple(map(float, lines[i + 5 + k].split())) for k in range(3)]
        cols = lines[i + 8].split()[2:]
        rows = np.array([[float(t) for t in lines[i + 9 + k].split()] for k in range(n)]).reshape(n, len(cols))
        out[step] = (cols, rows, box, lines[i + 4])
        i += 9 + n
    return out


def col(snap, name):
    return snap[1][:, snap[0].index(name)]


# ------------------------------------------------------------------ the decks

SPECIMEN = """units si
dimension 3
boundary f f f
region box block 0 0.012 0 0.012 0 0.024
create_box 2 box
create_particles 1 region box radius uniform 1.2mm 1.8mm density 2650 porosity 0.5 seed 5
region top block INF INF INF INF 0.02 INF
group top region top
contact_style linear kn 1e6 ks 5e5 friction 0.5
bond_style parallel emod 10GPa kratio 2 tensile 2MPa 0.5MPa shear 4MPa 1MPa seed 3
create_bonds all gap 0.05mm
fix int all nve/sphere damp/local 0.3
fix top all wall_move plane z $(bound(all,zmax)+0.0012) hi velocity 0 0 -1 kn 1e5
fix bot all wall_move plane z $(bound(all,zmin)-0.0012) lo kn 1e5
timestep 1e-7
thermo 100
thermo_style custom step time atoms ke nbond nbroken ncontact ebound
dump a all custom 100 dump.atoms id type x y z vx vy vz fx fy fz radius mass ix iy iz
dump h all h5md 100 traj.h5 position image velocity force radius species id
dump v all vtk 100 vtk/grains_*.vtp cracks yes
dump b all local 100 bonds.local bonds
dump k all local 100 cracks.local cracks
run 600
write_data data.sphere bonds no
write_data data.hybrid style hybrid
"""

PERIODIC = """units si
dimension 3
boundary p p f
region box block 0 0.01 0 0.01 0 0.01
create_box 1 box
create_particles 1 single 0.009 0.005 0.005 radius 0.5mm density 2650
create_particles 1 single 0.001 0.002 0.005 radius 0.5mm density 2650
velocity all set 30 -25 0
fix int all nve/sphere
timestep 1e-6
dump a all custom 100 periodic.atoms id x y z ix iy iz xu yu zu
run 100
write_data periodic.data
"""


@pytest.fixture(scope="module")
def runs(cleave, workdir):
    """Both decks run once, in the module's folder; their text dumps read into RUN."""
    global CLEAVE, TMP
    CLEAVE, TMP = cleave, workdir
    deck = SPECIMEN
    os.makedirs(os.path.join(TMP, "vtk"), exist_ok=True)
    run_cleave(deck, "specimen")
    run_cleave(PERIODIC, "periodic")
    RUN["dump"] = read_text_dump(os.path.join(TMP, "dump.atoms"))
    RUN["bonds"] = read_text_dump(os.path.join(TMP, "bonds.local"))
    RUN["cracks"] = read_text_dump(os.path.join(TMP, "cracks.local"))
    RUN["periodic"] = read_text_dump(os.path.join(TMP, "periodic.atoms"))
    last = max(RUN["dump"])
    assert last == 600, f"last snapshot at {last}"
    assert len(col(RUN["cracks"][600], "id1")) > 0, "no bond broke: the deck should load the specimen harder"
    return RUN


def test_decks_run(runs):
    assert runs["dump"] and runs["periodic"]


# ------------------------------------------------------------------ ASE

def test_ase_reads_every_snapshot_of_the_custom_dump(runs):
    ase_io = need("ase.io")
    frames = ase_io.read(os.path.join(TMP, "dump.atoms"), format="lammps-dump-text", index=":")
    steps = sorted(RUN["dump"])
    assert len(frames) == len(steps), f"ASE read {len(frames)} frames, the dump has {len(steps)}"
    for atoms, step in zip(frames, steps):
        snap = RUN["dump"][step]
        pos = np.stack([col(snap, "x"), col(snap, "y"), col(snap, "z")], axis=1)
        assert len(atoms) == len(pos), f"step {step}: {len(atoms)} atoms vs {len(pos)}"
        # units='metal' (ASE's default) keeps lengths as written: exact.
        assert np.array_equal(atoms.get_positions(), pos), f"step {step}: positions differ"
        cell = atoms.get_cell().lengths()
        box = snap[2]
        assert np.allclose(cell, [b[1] - b[0] for b in box], rtol=1e-15, atol=0), f"cell {cell}"


# ------------------------------------------------------------------ LAMMPS's LogFile

def test_lammps_logfile_parses_the_thermo_output(runs):
    formats = need("lammps.formats")
    header = next((l for l in open(os.path.join(TMP, "specimen.log")) if "Step" in l), "")
    why = ("lammps.formats.LogFile takes only a line that starts with 'Step ' as the thermo header; "
           f"log.cleave's header is {header.rstrip()!r}")
    try:
        log = formats.LogFile(os.path.join(TMP, "specimen.log"))
    except UnboundLocalError as e:  # a 'Loop time' line before any header it recognised
        raise AssertionError(f"{why} ({e})") from None
    assert not log.errors, f"LogFile found errors: {log.errors}"
    assert log.runs, why
    run = log.runs[0]
    for key in ("Step", "Time", "Atoms", "KinEng", "nbond", "nbroken"):
        assert key in run, f"column {key} missing: {sorted(run)}"
    assert run["Step"] == [float(s) for s in range(0, 601, 100)], run["Step"]
    assert run["nbond"][0] > run["nbond"][-1], "nbond did not decrease"
    assert run["nbroken"][-1] == len(col(RUN["cracks"][600], "id1")), "nbroken != cracks in the dump"


# ------------------------------------------------------------------ Debian's LAMMPS

def lammps_dump(path):
    snaps = read_text_dump(path)
    return snaps[max(snaps)]


def test_lammps_read_data_of_the_sphere_data_file(runs):
    log = lmp("""units si
atom_style sphere
dimension 3
boundary f f f
read_data data.sphere
write_dump all custom lmp_data.atoms id type x y z vx vy vz radius mass omegax omegay omegaz modify sort id format float %.17g
""", "read_data")
    got = lammps_dump(os.path.join(TMP, "lmp_data.atoms"))
    ref = RUN["dump"][600]
    n = len(col(ref, "id"))
    assert re.search(rf"\b{n} atoms", log), "LAMMPS did not read every atom"
    assert np.array_equal(col(got, "id"), col(ref, "id"))
    assert np.array_equal(col(got, "type"), col(ref, "type"))
    for c in ("x", "y", "z", "vx", "vy", "vz"):
        # write_data writes %.17g; the custom dump %.17g positions and %.10g velocities
        tol = 0 if c in "xyz" else 1e-9
        assert np.allclose(col(got, c), col(ref, c), rtol=tol, atol=0), f"column {c} differs"
    assert np.allclose(col(got, "radius"), col(ref, "radius"), rtol=1e-9, atol=0)  # the dump's %.10g
    # 3D: LAMMPS's mass 4/3 pi r^3 density is cleave's (density written with 15 digits).
    assert np.allclose(col(got, "mass"), col(ref, "mass"), rtol=1e-9, atol=0), "masses differ"


def test_lammps_read_data_of_the_hybrid_file_keeps_the_bonds(runs):
    log = lmp("""units si
atom_style hybrid sphere bond
dimension 3
boundary f f f
read_data data.hybrid
""", "read_hybrid")
    nb = len(col(RUN["bonds"][600], "id1"))
    m = re.search(r"(\d+) bonds", log)
    assert m, "LAMMPS read no bonds"
    assert int(m.group(1)) == nb, f"LAMMPS read {m.group(1)} bonds, cleave had {nb} intact"


def test_lammps_read_dump_gives_the_same_positions(runs):
    lmp("""units si
atom_style sphere
dimension 3
boundary f f f
read_data data.sphere
read_dump dump.atoms 300 x y z vx vy vz box yes
write_dump all custom lmp_dump.atoms id x y z vx vy vz modify sort id format float %.17g
""", "read_dump")
    got = lammps_dump(os.path.join(TMP, "lmp_dump.atoms"))
    ref = RUN["dump"][300]
    assert np.array_equal(col(got, "id"), col(ref, "id"))
    for c in ("x", "y", "z"):
        assert np.array_equal(col(got, c), col(ref, c)), f"{c}: LAMMPS read_dump changed positions"
    for c in ("vx", "vy", "vz"):
        assert np.array_equal(col(got, c), col(ref, c)), f"{c}: LAMMPS read_dump changed velocities"


def test_lammps_agrees_on_image_flags_and_unwrapped_positions(runs):
    lmp("""units si
atom_style sphere
dimension 3
boundary p p f
read_data periodic.data
write_dump all custom lmp_pdata.atoms id x y z ix iy iz xu yu modify sort id format float %.17g
read_dump periodic.atoms 100 x y z ix iy iz box yes
write_dump all custom lmp_periodic.atoms id x y z ix iy iz xu yu modify sort id format float %.17g
""", "periodic")
    ref = RUN["periodic"][100]
    assert col(ref, "ix").tolist() == [1.0, 0.0] and col(ref, "iy").tolist() == [0.0, -1.0], \
        f"test deck: image flags {col(ref, 'ix')} {col(ref, 'iy')}"
    for name in ("lmp_periodic.atoms", "lmp_pdata.atoms"):
        got = lammps_dump(os.path.join(TMP, name))
        for c in ("x", "y", "ix", "iy"):
            assert np.allclose(col(got, c), col(ref, c), rtol=1e-15, atol=1e-18), f"{name}: {c}"
        for c in ("xu", "yu"):
            assert np.allclose(col(got, c), col(ref, c), rtol=1e-14, atol=0), f"{name}: {c}"


# ------------------------------------------------------------------ H5MD

def test_h5py_reads_the_h5md_layout(runs):
    h5py = need("h5py")
    with h5py.File(os.path.join(TMP, "traj.h5"), "r") as f:
        assert list(f["h5md"].attrs["version"]) == [1, 1]
        assert f["h5md/creator"].attrs["name"] in (b"cleave", "cleave")
        assert "name" in f["h5md/author"].attrs
        g = f["particles/all"]
        assert g["box"].attrs["dimension"] == 3
        assert [b.decode() if isinstance(b, bytes) else b for b in g["box"].attrs["boundary"]] == ["none"] * 3
        steps = sorted(RUN["dump"])
        assert list(g["position/step"][:]) == steps, list(g["position/step"][:])
        for k, step in enumerate(steps):
            snap = RUN["dump"][step]
            pos = np.stack([col(snap, "x"), col(snap, "y"), col(snap, "z")], axis=1)
            assert np.array_equal(g["id/value"][k], col(snap, "id").astype(np.int64))
            assert np.array_equal(g["position/value"][k], pos), f"step {step}: positions differ"
            assert np.array_equal(g["species/value"][k], col(snap, "type").astype(np.int32))
            assert np.allclose(g["velocity/value"][k][:, 0], col(snap, "vx"), rtol=1e-9, atol=0)
            assert np.allclose(np.diag(g["box/edges/value"][k]), [0.012, 0.012, 0.024], rtol=1e-15)
        nb = len(col(RUN["bonds"][600], "id1"))
        assert f["connectivity/bonds"].shape == (nb, 2), f["connectivity/bonds"].shape
        assert f[f["connectivity/bonds"].attrs["particles_group"]].name == "/particles/all"
        ids = f["connectivity/cracks"][:]
        crk = RUN["cracks"][600]
        assert np.array_equal(ids[:, 0], col(crk, "id1")) and np.array_equal(ids[:, 1], col(crk, "id2"))
        assert np.array_equal(f["cracks/mode"][:], col(crk, "mode"))
        assert list(f["observables/nbroken/value"][:])[-1] == len(ids)


def test_mdanalysis_h5md_reader_gives_the_same_positions(runs):
    H5MD = need("MDAnalysis.coordinates.H5MD")
    # cleave writes no unit attributes by default (MDAnalysis 2.4 knows no "m"): convert_units=False.
    r = H5MD.H5MDReader(os.path.join(TMP, "traj.h5"), convert_units=False)
    steps = sorted(RUN["dump"])
    assert r.n_frames == len(steps), f"{r.n_frames} frames"
    for k, ts in enumerate(r):
        snap = RUN["dump"][steps[k]]
        pos = np.stack([col(snap, "x"), col(snap, "y"), col(snap, "z")], axis=1)
        # MDAnalysis keeps float32 coordinates.
        assert np.allclose(ts.positions, pos, rtol=1e-6, atol=0), f"frame {k}"
        assert ts.data["step"] == steps[k]
        assert np.allclose(ts.dimensions[:3], [0.012, 0.012, 0.024], rtol=1e-6)
        assert ts.has_forces and ts.has_velocities
    r.close()


# ------------------------------------------------------------------ VTK

def test_pvd_series_lists_every_vtp(runs):
    tree = ET.parse(os.path.join(TMP, "vtk", "grains.pvd"))
    root = tree.getroot()
    assert root.tag == "VTKFile" and root.attrib["type"] == "Collection"
    files = [d.attrib["file"] for d in root.iter("DataSet")]
    assert files == [f"grains_{s}.vtp" for s in sorted(RUN["dump"])], files
    times = [float(d.attrib["timestep"]) for d in root.iter("DataSet")]
    assert times == sorted(times) and abs(times[-1] - 600 * 1e-7) < 1e-15
    for f in files:
        ET.parse(os.path.join(TMP, "vtk", f))  # well-formed XML
    ET.parse(os.path.join(TMP, "vtk", "grains_cracks.pvd"))


def test_vtk_reads_points_bonds_and_cracks(runs):
    vtk = need("vtk")
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(TMP, "vtk", "grains_600.vtp"))
    r.Update()
    out = r.GetOutput()
    ref = RUN["dump"][600]
    n = len(col(ref, "id"))
    assert out.GetNumberOfPoints() == n, out.GetNumberOfPoints()
    assert out.GetNumberOfVerts() == n
    assert out.GetNumberOfLines() == len(col(RUN["bonds"][600], "id1")), out.GetNumberOfLines()
    pd = out.GetPointData()
    ids = vtk_to_numpy(pd.GetArray("id"))
    assert np.array_equal(ids, col(ref, "id"))
    pts = vtk_to_numpy(out.GetPoints().GetData())
    pos = np.stack([col(ref, "x"), col(ref, "y"), col(ref, "z")], axis=1)
    assert np.allclose(pts, pos, rtol=1e-14, atol=0)
    assert np.allclose(vtk_to_numpy(pd.GetArray("radius")), col(ref, "radius"), rtol=1e-9)
    assert vtk_to_numpy(pd.GetArray("velocity")).shape == (n, 3)
    c = vtk.vtkXMLPolyDataReader()
    c.SetFileName(os.path.join(TMP, "vtk", "grains_600_cracks.vtp"))
    c.Update()
    assert c.GetOutput().GetNumberOfPoints() == len(col(RUN["cracks"][600], "id1"))
