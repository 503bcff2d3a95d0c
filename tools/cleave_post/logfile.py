"""Reading `log.cleave` (LAMMPS's log layout) into numpy arrays.

A thermo block is a header line whose first word is ``Step`` followed by purely numeric rows, closed by
``Loop time of T on P procs for M steps with K atoms``. A log holds one block per ``run``; messages,
warnings, ``print`` output and the ``Per MPI rank memory allocation`` line may appear between and inside
blocks and are skipped. Column names are taken from each header (thermo keywords, ``v_name``,
``f_ID[i]``, ``c_ID[i]``), never assumed.

>>> blocks = read_log("log.cleave")          # one ThermoBlock (a dict of arrays) per run
>>> blocks[-1]["v_stress"].max()
>>> t = thermo("log.cleave", ["v_strain", "v_stress"])   # all blocks holding both, concatenated
"""
from __future__ import annotations

import gzip
import math
import re

import numpy as np

__all__ = ["ThermoBlock", "read_log", "thermo", "find_column", "LogError"]

_LOOP = re.compile(r"^Loop time of\s+(\S+)\s+on\s+(\d+)\s+procs\s+for\s+(\d+)\s+steps\s+with\s+(\d+)\s+atoms")


class LogError(ValueError):
    """A log without the requested data (no thermo block, unknown column)."""


class ThermoBlock(dict):
    """One run's thermo output: column name -> 1-D float array (``Step`` as int64).

    Attributes: ``columns`` (header order), ``complete`` (closed by a ``Loop time`` line; False for a run
    that stopped early or is still running), ``loop_time`` (s), ``nprocs``, ``nsteps``, ``natoms`` (from
    the ``Loop time`` line, None when absent), ``line`` (1-based line number of the header).
    """

    def __init__(self, columns, rows, line=0):
        super().__init__()
        self.columns = list(columns)
        self.line = line
        self.complete = False
        self.loop_time = self.nprocs = self.nsteps = self.natoms = None
        data = np.array(rows, dtype=float).reshape(len(rows), len(self.columns))
        for j, name in enumerate(self.columns):
            col = data[:, j]
            if name == "Step" and np.all(np.isfinite(col)):
                col = col.astype(np.int64)
            self[name] = col

    @property
    def nrows(self):
        return len(self[self.columns[0]]) if self.columns else 0

    def __repr__(self):
        state = "complete" if self.complete else "incomplete"
        return f"<ThermoBlock line {self.line}: {self.nrows} rows x {self.columns} ({state})>"


def _open_text(path):
    if str(path).endswith(".gz"):
        return gzip.open(path, "rt", errors="replace")
    return open(path, "r", errors="replace")


def _numbers(tokens):
    try:
        return [float(t) for t in tokens]
    except ValueError:
        return None


def _is_header(tokens, lines, lineno):
    """A ``Step ...`` line is a header when none of its words is a number and the next non-blank line is a
    numeric row of as many fields (so a message that happens to start with "Step" is not)."""
    if any(_numbers([t]) is not None for t in tokens[1:]):
        return False
    for nxt in lines[lineno:lineno + 50]:
        words = nxt.split()
        if words:
            return len(words) == len(tokens) and _numbers(words) is not None
    return False


def read_log(path):
    """All thermo blocks of a log file, in order, as a list of :class:`ThermoBlock`.

    Robust to: text between blocks; non-numeric lines inside a block (warnings), which are skipped;
    rows with the wrong number of fields (a truncated last line), which are skipped; a block without its
    ``Loop time`` line (a crashed or running job: kept, ``complete = False``); ``nan``/``inf`` values;
    gzip-compressed logs (``.gz``). A header with no rows is dropped.
    """
    blocks = []
    header, rows, start = None, [], 0

    def close(complete=False, match=None):
        nonlocal header, rows
        if header is not None and rows:
            b = ThermoBlock(header, rows, start)
            b.complete = complete
            if match:
                b.loop_time = float(match.group(1))
                b.nprocs, b.nsteps, b.natoms = (int(match.group(i)) for i in (2, 3, 4))
            blocks.append(b)
        header, rows = None, []

    with _open_text(path) as f:
        lines = f.readlines()
    for lineno, line in enumerate(lines, 1):
        tokens = line.split()
        if not tokens:
            continue
        if tokens[0] == "Step" and _is_header(tokens, lines, lineno):
            close()
            header, rows, start = tokens, [], lineno
            continue
        if header is None:
            continue
        m = _LOOP.match(line.strip())
        if m:
            close(True, m)
            continue
        if len(tokens) == len(header):
            vals = _numbers(tokens)
            if vals is not None:
                rows.append(vals)
    close()
    return blocks


def find_column(block, name):
    """The header name in ``block`` that ``name`` refers to.

    Tries, in order: the exact name; a case-insensitive match (``step`` -> ``Step``); ``v_`` + name
    (``strain`` -> ``v_strain``). Raises :class:`LogError` listing the columns when none matches.
    """
    if name in block:
        return name
    low = {c.lower(): c for c in getattr(block, "columns", list(block))}
    for cand in (name.lower(), "v_" + name.lower()):
        if cand in low:
            return low[cand]
    raise LogError(f"no column '{name}' (columns: {' '.join(getattr(block, 'columns', list(block)))})")


def _has(block, name):
    try:
        find_column(block, name)
        return True
    except LogError:
        return False


def thermo(path_or_blocks, columns=(), block=None):
    """One dict of arrays from a log: the blocks that hold every column in ``columns``, concatenated.

    ``block``: None (default) joins all such blocks in order; an int picks one of them (0-based, negative
    from the end). When a block starts at the step where the previous one ended (LAMMPS repeats that
    row), the repeated row is dropped. Keys are the header names of the first selected block plus the
    requested ``columns`` as spelled by the caller (aliases resolved by :func:`find_column`); a column
    missing from a later block is filled with nan.
    """
    blocks = read_log(path_or_blocks) if isinstance(path_or_blocks, (str, bytes)) or hasattr(
        path_or_blocks, "__fspath__") else list(path_or_blocks)
    if not blocks:
        raise LogError(f"{path_or_blocks}: no thermo block (no header line starting with 'Step')")
    chosen = [b for b in blocks if all(_has(b, c) for c in columns)]
    if not chosen:
        avail = "; ".join(" ".join(b.columns) for b in blocks)
        raise LogError(f"no thermo block has all of {list(columns)} (blocks: {avail})")
    if block is not None:
        chosen = [chosen[block]]
    names = list(chosen[0].columns)
    for b in chosen[1:]:
        names += [c for c in b.columns if c not in names]
    out = {n: [] for n in names}
    last_step = None
    for b in chosen:
        keep = np.ones(b.nrows, bool)
        if last_step is not None and "Step" in b and b.nrows and b["Step"][0] == last_step:
            keep[0] = False
        for n in names:
            out[n].append(b[n][keep] if n in b else np.full(int(keep.sum()), math.nan))
        if "Step" in b and b.nrows:
            last_step = b["Step"][-1]
    res = {n: np.concatenate(v) for n, v in out.items()}
    for c in columns:
        res[c] = res[find_column(chosen[0], c)]
    return res
