"""Reading cleave's text dumps (LAMMPS dump format) into numpy arrays.

Two kinds of snapshot, both read by :func:`read_dump`:

* atom dumps (``dump ID GROUP custom N FILE id type x y ...``)::

      ITEM: TIMESTEP / ITEM: NUMBER OF ATOMS / ITEM: BOX BOUNDS ff ff pp (+3 lines) / ITEM: ATOMS id type x ...

* local dumps (cracks, contacts, bonds)::

      ITEM: TIMESTEP / ITEM: NUMBER OF ENTRIES / ITEM: BOX BOUNDS ... / ITEM: ENTRIES step time x y ...

Column names are always taken from the ``ITEM: ATOMS`` / ``ITEM: ENTRIES`` line. A file may hold several
snapshots; a name with ``*`` (``dump.ucs.*``) is a series of one-snapshot files, read in step order by
:func:`iter_dump` / :func:`read_series`.
"""
from __future__ import annotations

import glob
import gzip
import os
import re

import numpy as np

__all__ = ["Frame", "DumpError", "read_dump", "dump_files", "iter_dump", "read_series", "read_frame",
           "index_of_ids", "merge_local"]

# Columns stored as int64 (identifiers, types, counters); everything else is float64.
INTEGER_COLUMNS = {"id", "type", "mol", "proc", "id1", "id2", "mode", "step", "batom1", "batom2", "btype"}


class DumpError(ValueError):
    """A malformed or missing dump."""


class Frame(dict):
    """One snapshot: column name -> 1-D array (one entry per atom, or per local entry).

    Attributes: ``step`` (int), ``kind`` (``"atoms"`` or ``"local"``), ``columns`` (file order), ``box``
    (3 x 2 array of lo/hi; for a triclinic box the bounding box as written), ``tilt`` (xy xz yz or None),
    ``boundary`` (e.g. ``("ff", "ff", "pp")``), ``path`` (the file it came from).
    """

    def __init__(self, step, kind, columns, data, box, boundary, tilt=None, path=None):
        super().__init__()
        self.step, self.kind, self.columns = int(step), kind, list(columns)
        self.box, self.boundary, self.tilt, self.path = box, tuple(boundary), tilt, path
        for j, name in enumerate(self.columns):
            col = data[:, j]
            if name in INTEGER_COLUMNS and np.all(np.isfinite(col)):
                col = np.rint(col).astype(np.int64)
            self[name] = col

    @property
    def n(self):
        """Number of atoms / entries."""
        return len(self[self.columns[0]]) if self.columns else 0

    def has(self, *names):
        return all(n in self for n in names)

    def __repr__(self):
        return f"<Frame {self.kind} step {self.step}: {self.n} x {self.columns}>"


def _read_text(path):
    if str(path).endswith(".gz"):
        with gzip.open(path, "rt", errors="replace") as f:
            return f.read()
    with open(path, "r", errors="replace") as f:
        return f.read()


def read_dump(path):
    """Every snapshot in one dump file, as a list of :class:`Frame` in file order.

    Raises :class:`DumpError` (naming the file and line) on a truncated or malformed snapshot.
    """
    lines = _read_text(path).splitlines()
    frames = []
    i, nl = 0, len(lines)
    step = count = None
    box, boundary, tilt = np.zeros((3, 2)), ("pp", "pp", "pp"), None

    def fail(msg):
        raise DumpError(f"{path}:{i + 1}: {msg}")

    while i < nl:
        line = lines[i].strip()
        if not line:
            i += 1
            continue
        if not line.startswith("ITEM:"):
            fail(f"expected an 'ITEM:' line, got '{line[:60]}'")
        item = line[5:].strip()
        if item.startswith("TIMESTEP"):
            if i + 1 >= nl:
                fail("TIMESTEP without a value")
            step = int(float(lines[i + 1].split()[0]))
            i += 2
        elif item.startswith("NUMBER OF"):
            if i + 1 >= nl:
                fail(f"{item} without a value")
            count = int(float(lines[i + 1].split()[0]))
            i += 2
        elif item.startswith("BOX BOUNDS"):
            words = item.split()[2:]
            tilted = len(words) >= 3 and words[0] == "xy"
            boundary = tuple(words[3:6] if tilted else words[:3]) or ("pp", "pp", "pp")
            if i + 3 >= nl:
                fail("BOX BOUNDS needs 3 lines")
            rows = [[float(v) for v in lines[i + 1 + k].split()] for k in range(3)]
            box = np.array([r[:2] for r in rows])
            tilt = np.array([r[2] for r in rows]) if tilted and all(len(r) > 2 for r in rows) else None
            i += 4
        elif item.startswith("ATOMS") or item.startswith("ENTRIES"):
            kind = "atoms" if item.startswith("ATOMS") else "local"
            columns = item.split()[1:]
            if step is None or count is None:
                fail(f"ITEM: {item.split()[0]} before TIMESTEP / NUMBER OF")
            if i + 1 + count > nl:
                fail(f"snapshot at step {step} declares {count} rows but the file ends after {nl - i - 1}")
            body = " ".join(lines[i + 1:i + 1 + count]).split()
            if len(body) != count * len(columns):
                fail(f"snapshot at step {step}: {len(body)} values for {count} rows x {len(columns)} columns")
            try:
                data = np.array(body, dtype=float).reshape(count, len(columns))
            except ValueError as e:
                fail(f"snapshot at step {step}: non-numeric value ({e})")
            frames.append(Frame(step, kind, columns, data, box.copy(), boundary, tilt, path))
            i += 1 + count
            step = count = None
        else:
            # Unknown items (e.g. ITEM: UNITS, ITEM: TIME): skip the item and its one value line.
            i += 2
    return frames


def _step_in_name(path):
    m = re.findall(r"(\d+)", os.path.basename(path))
    return int(m[-1]) if m else None


def dump_files(spec):
    """(step, path) pairs of a dump specification, in step order.

    ``spec`` is a file name, a pattern with ``*`` (a series: the step is the number that replaced ``*``),
    or a list of either (what the shell makes of an unquoted ``dump.ucs.*``): a list of several files is
    ordered by the last number in each file name when every name has a distinct one, else kept in the
    given order with step None. A single file without ``*`` has step None. Raises :class:`DumpError` when
    nothing matches.
    """
    if isinstance(spec, (list, tuple)):
        if len(spec) == 1:
            return dump_files(spec[0])
        found = [f for s in spec for f in dump_files(s)]
        if not found:
            raise DumpError("no dump file given")
        steps = [s if s is not None else _step_in_name(p) for s, p in found]
        if all(s is not None for s in steps) and len(set(steps)) == len(steps):
            return sorted(zip(steps, (p for _, p in found)))
        return [(None, p) for _, p in found]
    pattern = str(spec)
    if "*" not in pattern:
        if not os.path.exists(pattern):
            raise DumpError(f"{pattern}: no such file")
        return [(None, pattern)]
    head, tail = pattern.split("*", 1)
    rx = re.compile(re.escape(head) + r"(-?\d+)" + re.escape(tail).replace(r"\*", r".*") + r"$")
    found = []
    for p in glob.glob(pattern):
        m = rx.match(p)
        if m:
            found.append((int(m.group(1)), p))
    if not found:
        raise DumpError(f"{pattern}: no file matches")
    return sorted(found)


def iter_dump(path_or_pattern):
    """Yield every snapshot of a file or of a ``*`` series, series files in step order."""
    for _, p in dump_files(path_or_pattern):
        yield from read_dump(p)


def read_series(path_or_pattern):
    """All snapshots of a file or a ``*`` series as a list, sorted by step (stable)."""
    frames = list(iter_dump(path_or_pattern))
    frames.sort(key=lambda f: f.step)
    return frames


def read_frame(path_or_pattern, step=None):
    """One snapshot: the last one (``step=None``), or the one at ``step``, else the last before it (the
    first one when all are later). For a series only the chosen file is parsed.
    """
    files = dump_files(path_or_pattern)
    if all(f[0] is not None for f in files):  # a series: parse only the chosen file
        if step is not None:
            before = [f for f in files if f[0] <= step]
            files = [before[-1]] if before else [files[0]]
        else:
            files = [files[-1]]
    frames = sorted((f for _, p in files for f in read_dump(p)), key=lambda f: f.step)
    if not frames:
        raise DumpError(f"{path_or_pattern}: no snapshot")
    if step is None:
        return frames[-1]
    before = [f for f in frames if f.step <= step]
    return before[-1] if before else frames[0]


def index_of_ids(frame_ids, wanted):
    """Row index in a frame (with ids ``frame_ids``) of each id in ``wanted``; -1 where absent."""
    frame_ids = np.asarray(frame_ids)
    wanted = np.asarray(wanted)
    if frame_ids.size == 0:
        return np.full(wanted.shape, -1, dtype=np.int64)
    order = np.argsort(frame_ids, kind="stable")
    sorted_ids = frame_ids[order]
    pos = np.clip(np.searchsorted(sorted_ids, wanted), 0, len(sorted_ids) - 1)
    idx = order[pos]
    return np.where(sorted_ids[pos] == wanted, idx, -1).astype(np.int64)


def merge_local(frames, key=("id1", "id2"), upto=None):
    """One dict of arrays from several local snapshots, each entry once.

    Works whether the snapshots are cumulative (each lists every crack so far) or incremental (each lists
    only the new ones): rows are deduplicated on the ``key`` columns (a bond breaks once), keeping the
    first occurrence. ``upto``: keep only snapshots with step <= upto, and, when a ``step`` column exists,
    only entries with step <= upto. Without the key columns, the last snapshot is returned as is.
    """
    frames = [f for f in frames if upto is None or f.step <= upto] or frames[:1]
    if not frames:
        raise DumpError("no local snapshot")
    columns = frames[-1].columns
    if not all(k in frames[-1] for k in key):
        out = {c: frames[-1][c] for c in columns}
    else:
        parts = {c: [f[c] for f in frames if c in f and f.n] for c in columns}
        out = {c: (np.concatenate(v) if v else frames[-1][c][:0]) for c, v in parts.items()}
        if len(out[key[0]]):
            a, b = (np.asarray(out[k]) for k in key)
            pairs = np.stack([np.minimum(a, b), np.maximum(a, b)], axis=1)
            _, first = np.unique(pairs, axis=0, return_index=True)
            first.sort()
            out = {c: v[first] for c, v in out.items()}
    if upto is not None and "step" in out:
        keep = out["step"] <= upto
        out = {c: v[keep] for c, v in out.items()}
    return out
