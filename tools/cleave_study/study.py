"""Measurement manifests and study files (formats: docs/study.md).

A **measurement manifest** lists lab tests::

    material: red sandstone
    tests:
      - id: ucs_intact
        kind: ucs                                   # ucs | brazilian
        specimen: {width_mm: 50, height_mm: 100}    # brazilian: {diameter_mm: 50}
        flaw: none                                  # or {angle_deg: 45, length_mm: 15, width_mm: 1}
        loading: {strain_rate_per_s: 1.0e-5}        # optional
        curve: ucs_intact.csv                       # optional: axial_strain, axial_stress_MPa[, lateral_strain]
                                                    #   [, cracks (cumulative acoustic-emission / crack count)]
        results:                                    # optional scalars, each a number or {value, std}
          peak_strength_MPa: {value: 80.43, std: 2.0}
          E_GPa: {value: 5.02, std: 0.3}
          poisson_ratio: {value: 0.20, std: 0.02}
      - id: brazilian
        kind: brazilian
        specimen: {diameter_mm: 50}
        results: {tensile_strength_MPa: {value: 4.75, std: 0.3}}

A **study file** ties it to a model (templates, parameter set, free parameters, effects on).

Both are YAML read through a SafeLoader that keeps the node of every key and value: each problem of a
study file, a manifest, a parameter set or a curve is a StudyError ``file:line: message`` (then the line
as read and a caret under a wrong value), duplicate and unknown keys included (docs/study.md, Errors).
"""
from __future__ import annotations

import difflib
import math
import os
import re

import numpy as np
import yaml

from . import effects as fx
from .paths import POTENTIALS, TEMPLATES
from .units import parse, si

KINDS = ("ucs", "brazilian")

# manifest scalar name -> (observable, factor to its unit)
SCALARS = {
    "peak_strength_MPa": ("peak_strength", 1.0),
    "ucs_MPa": ("peak_strength", 1.0),
    "peak_strain": ("peak_strain", 100.0),          # fraction -> percent
    "peak_strain_percent": ("peak_strain", 1.0),
    "E_GPa": ("E_t50", 1.0),                         # `method: secant` -> E_s50, `peak_secant` -> E_sc
    "youngs_modulus_GPa": ("E_t50", 1.0),
    "poisson_ratio": ("poisson", 1.0),
    "tensile_strength_MPa": ("tensile_strength", 1.0),
    "cc_ratio": ("cc_ratio", 1.0), "ci_ratio": ("ci_ratio", 1.0), "cd_ratio": ("cd_ratio", 1.0),
    "sigma_cc_MPa": ("cc_ratio", None), "sigma_ci_MPa": ("ci_ratio", None), "sigma_cd_MPa": ("cd_ratio", None),
    "post_peak_drop": ("post_peak_drop", 1.0),
}
E_METHODS = {"tangent": "E_t50", "t50": "E_t50", "secant": "E_s50", "s50": "E_s50", "peak_secant": "E_sc",
             "sc": "E_sc"}


MAX_BYTES = 16 << 20   # read at most this much of a file (a manifest is a few kB, a curve a few MB)
MAX_DEPTH = 64         # nesting of maps and lists (a manifest nests four levels)


class StudyError(ValueError):
    """A problem of a study file, a measurement manifest, a parameter set or a curve file. ``file`` and
    ``line`` (1-based) locate it, ``column`` (0-based) when known; str() is ``file:line: message``, then,
    with a column, the line as read and a caret under the offending text (as the engine's deck errors)."""

    def __init__(self, message, file=None, line=None, column=None, source=None, length=1):
        self.message, self.file, self.line, self.column = message, file, line, column
        text = message
        if file is not None:
            text = f"{file}:{line}: {message}" if line else f"{file}: {message}"
            if line and column is not None and source is not None and column < len(source):
                length = max(1, min(length, len(source) - column))
                text += f"\n{line:>6} | {source.replace(chr(9), ' ')}\n{'':>6} | {' ' * column}{'^' * length}"
        super().__init__(text)


def _shown(path):
    """A file as its errors name it: relative to the working directory when it is below it."""
    try:
        rel = os.path.relpath(path)
    except (ValueError, OSError):  # another drive, no working directory
        return path
    return path if rel == os.pardir or rel.startswith(os.pardir + os.sep) else rel


def _did_you_mean(name, known):
    close = difflib.get_close_matches(str(name), [str(k) for k in known], n=1)
    return f"; did you mean {close[0]}?" if close else ""


def _read_text(path, what, opened_at=None, where=""):
    """The text of a file: at most MAX_BYTES, UTF-8 (a byte-order mark is dropped), no NUL byte. A file that
    cannot be opened is an error at ``opened_at`` (doc, map, key: where its name is written) when given;
    ``where`` begins that message."""
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_BYTES + 1)
    except OSError as e:
        msg = f"{where}cannot open {what} '{_shown(path)}': {e.strerror or e}"
        if opened_at:
            opened_at[0].fail(msg, *opened_at[1:])
        raise StudyError(msg) from None
    name = _shown(path)
    if len(data) > MAX_BYTES:
        raise StudyError(f"the {what} is more than {MAX_BYTES} bytes long; at most {MAX_BYTES} are read", name, 1)

    def at_byte(i, msg):
        start = data.rfind(b"\n", 0, i) + 1
        end = data.find(b"\n", i)
        src = data[start:end if end >= 0 else len(data)].decode("utf-8", "replace").rstrip("\r")
        col = len(data[start:i].decode("utf-8", "replace"))
        return StudyError(msg, name, data.count(b"\n", 0, i) + 1, col, src.replace("\0", " "))

    if b"\0" in data:
        raise at_byte(data.index(b"\0"), f"NUL byte in the {what} (is it a binary file?)")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise at_byte(e.start, f"byte 0x{data[e.start]:02x} is not UTF-8 (the {what} must be UTF-8 text)") from None
    return text[1:] if text.startswith("\ufeff") else text


class _Fail(Exception):
    def __init__(self, mark, message):
        super().__init__(message)
        self.mark, self.message = mark, message


class _Loader(yaml.SafeLoader):
    """SafeLoader that records, for every map and list it builds, the node of each entry (so that an error
    names the line of the offending key or value), and refuses duplicate keys, keys that are maps or lists
    and nesting deeper than MAX_DEPTH."""

    def __init__(self, text, doc):
        super().__init__(text)
        self.doc, self.depth, self.alias_marks = doc, 0, {}

    def compose_node(self, parent, index):
        alias = self.check_event(yaml.AliasEvent) and self.peek_event().start_mark
        self.depth += 1
        try:
            if self.depth > MAX_DEPTH:
                raise _Fail(self.peek_event().start_mark, f"nested more than {MAX_DEPTH} levels deep")
            node = super().compose_node(parent, index)
        finally:
            self.depth -= 1
        if alias and parent is not None:  # where the alias is written, not its anchor
            self.alias_marks[id(parent), index if isinstance(index, int) else id(index)] = alias
        return node

    def construct_object(self, node, deep=False):
        try:
            return super().construct_object(node, deep)
        except (ValueError, TypeError, AttributeError, OverflowError, IndexError, KeyError) as e:  # `!!int x`
            raise _Fail(node.start_mark, f"'{node.value}' cannot be read as {node.tag.rsplit(':', 1)[-1]} ({e})")

    def _key(self, node):
        key = self.construct_object(node)
        try:
            hash(key)
        except TypeError:  # `!!set name:`
            raise _Fail(node.start_mark, f"keys must be names, not {_kind(key)}") from None
        return key

    def _entry(self, parent, index, node):
        return node, self.alias_marks.get((id(parent), index if isinstance(index, int) else id(index)),
                                          node.start_mark)

    def _map(self, node):
        if not isinstance(node, yaml.MappingNode):
            raise _Fail(node.start_mark, "a map tag on a value that is not a map")
        data = {}
        yield data
        first = {}
        for k, _ in node.value:
            if k.tag == "tag:yaml.org,2002:merge":
                continue
            if not isinstance(k, yaml.ScalarNode):
                raise _Fail(k.start_mark, f"keys must be names, not {'a list' if isinstance(k, yaml.SequenceNode) else 'a map'}")
            key = self._key(k)
            if key in first:
                raise _Fail(k.start_mark, f"key '{k.value}' given twice (first on line {first[key]})")
            first[key] = k.start_mark.line + 1
        self.flatten_mapping(node)
        entries = {}
        for k, v in node.value:
            if not isinstance(k, yaml.ScalarNode):
                raise _Fail(k.start_mark, "keys must be names, not a list or a map")
            key = self._key(k)
            data[key] = self.construct_object(v)
            entries[key] = (k, self._entry(node, k, v))
        self.doc.where[id(data)] = (data, node, entries)

    def _seq(self, node):
        if not isinstance(node, yaml.SequenceNode):
            raise _Fail(node.start_mark, "a list tag on a value that is not a list")
        data = []
        yield data
        data.extend(self.construct_object(c) for c in node.value)
        self.doc.where[id(data)] = (data, node, [self._entry(node, i, c) for i, c in enumerate(node.value)])


_Loader.add_constructor("tag:yaml.org,2002:map", _Loader._map)
_Loader.add_constructor("tag:yaml.org,2002:seq", _Loader._seq)

_SELF = object()
_LINE_BREAK = re.compile("\r\n|[\r\n\x85\u2028\u2029]")


def _kind(v, text=None):
    if v is None:
        return "nothing"
    if isinstance(v, (dict, set)):
        return "a map"
    if isinstance(v, (list, tuple)):
        return "a list"
    return f"'{v if text is None else text}'"


class _Doc:
    """A YAML file with the position of each of its maps and lists and their entries: ``fail`` raises a
    StudyError at the line (and column) of an object of the file, of one of its keys or values."""

    def __init__(self, path, what, opened_at=None):
        self.what, self.name, self.where, self.lines = what, None, {}, []
        self.root = None
        if path is None:  # objects that come from no file (built in a program): errors without a line
            return
        self.name = _shown(path)
        text = _read_text(path, what, opened_at)
        self.lines = _LINE_BREAK.split(text)  # the lines as YAML counts them
        loader = None
        try:
            loader = _Loader(text, self)  # (the reader checks the characters here)
            self.root = loader.get_single_data()
        except _Fail as e:
            self._fail(e.mark, e.message)
        except yaml.MarkedYAMLError as e:
            self._fail(e.problem_mark or e.context_mark,
                       "not valid YAML: " + ", ".join(str(x) for x in (e.context, e.problem) if x))
        except yaml.reader.ReaderError as e:
            pos = e.position if isinstance(e.position, int) else 0
            line = text.count("\n", 0, pos)
            self._fail(yaml.Mark(self.name, pos, line, pos - (text.rfind("\n", 0, pos) + 1), None, None),
                       f"not valid YAML: character #x{e.character:04x}: {e.reason}")
        except yaml.YAMLError as e:
            self._fail(None, f"not valid YAML: {e}")
        finally:
            if loader is not None:
                loader.dispose()

    def _fail(self, mark, message, length=1):
        if self.name is None:
            raise StudyError(message)
        if mark is None:
            raise StudyError(message, self.name, 1)
        src = self.lines[mark.line] if 0 <= mark.line < len(self.lines) else None
        raise StudyError(message, self.name, mark.line + 1, mark.column, src, length)

    def node(self, obj, key=_SELF, at_key=False):
        """(node, mark) of ``obj`` (a map or list of this file) or of its entry ``key`` (the value, or the key
        with ``at_key``); the object's own when the entry has none (added by a program); None for an
        object of no file."""
        w = self.where.get(id(obj))
        if w is None or w[0] is not obj:
            return None
        own = (w[1], w[1].start_mark)
        if key is _SELF:
            return own
        if isinstance(obj, dict):
            if key not in w[2]:
                return own
            k, v = w[2][key]
            return (k, k.start_mark) if at_key else v
        return w[2][key] if isinstance(key, int) and 0 <= key < len(w[2]) else own

    def line(self, obj, key=_SELF):
        n = self.node(obj, key)
        return n[1].line + 1 if n else None

    def source(self, obj, key):
        """The text of a scalar value as written (``.nan``, ``-50mm``), else str() of the value."""
        n = self.node(obj, key)
        if n and isinstance(n[0], yaml.ScalarNode):
            return n[0].value
        return str(obj[key])

    def kind(self, obj, key):
        """What the value at obj[key] is, for a message: nothing, a map, a list or its text in quotes."""
        return _kind(obj[key], self.source(obj, key))

    def fail(self, message, obj=None, key=_SELF, at_key=False):
        n = None if obj is None else self.node(obj, key, at_key)
        if n is None:
            self._fail(None, message)
        node, mark = n
        scalar = isinstance(node, yaml.ScalarNode) and node.start_mark is mark
        length = node.end_mark.column - mark.column if scalar and node.end_mark.line == mark.line else 1
        self._fail(mark if scalar else yaml.Mark(mark.name, mark.index, mark.line, None, None, None), message, length)


class _Map:
    """A map of a _Doc, its keys checked against ``known`` (None: any name), with accessors that check the
    type of a value and fail at it; ``where`` begins the messages (``test 'a' specimen``)."""

    def __init__(self, doc, d, where, known):
        self.doc, self.d, self.where = doc, d, where
        for k in d:
            if not isinstance(k, str):
                doc.fail(f"{where}: keys must be names, not {k!r}", d, k, at_key=True)
            if known is not None and k not in known:
                doc.fail(f"{where}: unknown key '{k}' (known: {', '.join(known)}){_did_you_mean(k, known)}", d, k,
                         at_key=True)

    def __contains__(self, key):
        return key in self.d

    def given(self, key):
        return self.d.get(key) is not None

    def fail(self, message, key=_SELF, at_key=False):
        self.doc.fail(message, self.d, key, at_key)

    def src(self, key):
        return self.doc.source(self.d, key)

    def value(self, key, what):
        """A single value (not a map, a list or nothing)."""
        v = self.d[key]
        if v is None or isinstance(v, (dict, list, set, tuple)):
            self.fail(f"{what} must be a single value, not {self.doc.kind(self.d, key)}", key)
        return v

    def text(self, key, what):
        v = self.value(key, what)
        return v if isinstance(v, str) else self.src(key)

    def number(self, key, what, quantity="number", factor=1.0, convert=None):
        """A finite float: a number, or text with a unit suffix of ``quantity`` (units.parse; ``convert``
        another reader such as units.si), times ``factor``."""
        v = self.value(key, what)
        try:
            x = (convert(v, what) if convert else parse(v, quantity, what)) * factor
        except ValueError as e:
            self.fail(str(e), key)
        if not math.isfinite(x):
            self.fail(f"{what} = {self.src(key)} must be a finite number", key)
        return x

    def positive(self, key, what, quantity="number", factor=1.0):
        x = self.number(key, what, quantity, factor)
        if not x > 0:
            self.fail(f"{what} = {self.src(key)} must be positive", key)
        return x

    def length(self, key):
        """A length given as KEY (with a length suffix; a bare number is metres), KEY_mm or KEY_m: positive,
        in m; None when absent."""
        given = [k for k in (key, f"{key}_mm", f"{key}_m") if k in self.d]
        if len(given) > 1:
            self.fail(f"{self.where}: give {key} once (as {key}, {key}_mm or {key}_m)", given[1], at_key=True)
        if not given:
            return None
        k = given[0]
        if k == key:
            return self.positive(k, f"{self.where} {k}", "length")
        return self.positive(k, f"{self.where} {k}", "number", 1e-3 if k.endswith("_mm") else 1.0)

    def map(self, key, what, known, example):
        """The map at ``key`` as a _Map (``what`` begins its messages); ``example`` shows its form."""
        v = self.d[key]
        if not isinstance(v, dict):
            self.fail(f"{self.where}: {key} must be {example}, not {self.doc.kind(self.d, key)}", key)
        return _Map(self.doc, v, what, known)

    def optional_map(self, key, what, known=None, example="a map"):
        """The map at ``key``, {} when absent or empty."""
        return self.map(key, what, known, example).d if self.given(key) else {}

    def names(self, key, what):
        """A name or a list of names (``tie: [a, b]``, ``catalogue: dir/``)."""
        v = self.d[key]
        if isinstance(v, str):
            return [v]
        if not isinstance(v, list):
            self.fail(f"{what} must be a name or a list of names, not {self.doc.kind(self.d, key)}", key)
        for i, x in enumerate(v):
            if x is None or isinstance(x, (dict, list, set, tuple, bool)):
                self.doc.fail(f"{what}: entry {i + 1} must be a name, not {self.doc.kind(v, i)}", v, i)
        return [x if isinstance(x, str) else self.doc.source(v, i) for x in v]


MANIFEST_KEYS = ("material", "source", "note", "description", "tests")
TEST_KEYS = ("id", "kind", "specimen", "flaw", "loading", "curve", "results", "vars", "note")
SPECIMEN_KEYS = tuple(k + s for k in ("width", "height", "thickness", "diameter") for s in ("", "_mm", "_m"))
FLAW_KEYS = ("angle_deg", "angle") + tuple(k + s for k in ("length", "width") for s in ("", "_mm", "_m")) + ("mode",)
LOADING_KEYS = ("strain_rate_per_s", "strain_rate", "platen_speed_m_s", "note", "text")
RESULT_KEYS = ("value", "std", "method", "note")


class LabTest:
    """One lab test of a measurement set (lengths in m, stresses of the curve in Pa). ``d`` is the test's
    map, ``doc`` the manifest it comes from (a _Doc: errors name its file and line)."""

    def __init__(self, d, base_dir, index, doc=None):
        doc = doc or _Doc(None, "measurement manifest")
        w = f"test #{index + 1}"
        if not isinstance(d, dict):
            raise StudyError(f"{w} must be a map (id, kind, specimen, ...), not {d!r}")
        self.line = doc.line(d)
        m = _Map(doc, d, w, TEST_KEYS)
        if not m.given("id"):
            m.fail(f"{w}: missing `id:`", "id")
        self.id = m.text("id", f"{w} id")
        if not self.id.strip():
            m.fail(f"{w}: the id is empty", "id")
        w = m.where = f"test '{self.id}'"
        if not m.given("kind"):
            m.fail(f"{w}: missing `kind:` (ucs or brazilian)", "kind")
        self.kind = m.text("kind", f"{w} kind")
        if self.kind not in KINDS:
            m.fail(f"{w}: kind must be ucs or brazilian, not '{self.kind}'{_did_you_mean(self.kind, KINDS)}", "kind")
        if "specimen" not in m:
            m.fail(f"{w}: missing `specimen:`")
        sp = m.map("specimen", f"{w} specimen", SPECIMEN_KEYS, "a map such as {width_mm: 50, height_mm: 100}")
        self.width, self.height = sp.length("width"), sp.length("height")
        self.diameter, self.thickness = sp.length("diameter"), sp.length("thickness")
        if self.kind == "ucs":
            if self.width is None and self.diameter is not None:
                self.width = self.diameter  # a cylinder: its 2D section is the diameter x height rectangle
            if self.width is None or self.height is None:
                sp.fail(f"{w}: a ucs specimen needs width (or diameter) and height")
        elif self.diameter is None:
            sp.fail(f"{w}: a brazilian specimen needs a diameter")
        self.flaw = self._flaw(m, w)
        self.strain_rate = self.platen_speed = self.loading_text = None
        if m.given("loading"):
            ld = m.map("loading", f"{w} loading", LOADING_KEYS, "a map such as {strain_rate_per_s: 1.0e-5}")
            rates = [k for k in ("strain_rate_per_s", "strain_rate") if k in ld]
            if len(rates) > 1:
                ld.fail(f"{w} loading: give the strain rate once (strain_rate_per_s)", rates[1], at_key=True)
            if rates:
                self.strain_rate = ld.positive(rates[0], f"{w} loading {rates[0]}")
            if "platen_speed_m_s" in ld:
                self.platen_speed = ld.positive("platen_speed_m_s", f"{w} loading platen_speed_m_s")
            for k in ("note", "text"):
                if ld.given(k):
                    self.loading_text = self.loading_text or ld.text(k, f"{w} loading {k}")
        vs = m.map("vars", f"{w} vars", None, "a map of deck variables such as {rmin: 0.6mm}") \
            if m.given("vars") else None
        self.vars = {k: vs.value(k, f"{w} vars {k}") for k in vs.d} if vs else {}  # extra -var of its runs
        self.note = m.text("note", f"{w} note") if m.given("note") else ""
        # curve
        self.curve = self.curve_file = None
        if m.given("curve"):
            at = (d, "curve")
            if isinstance(d["curve"], dict):
                cm = m.map("curve", f"{w} curve", ("file",), "a file name")
                if not cm.given("file"):
                    cm.fail(f"{w} curve: missing file")
                f, at = cm.text("file", f"{w} curve file"), (d["curve"], "file")
            else:
                f = m.text("curve", f"{w} curve")
            if not f.strip():
                doc.fail(f"{w}: the curve file name is empty", *at)
            path = f if os.path.isabs(f) else os.path.join(base_dir, f)
            self.curve_file = path
            self.curve = read_curve(path, f"{w}: ", (doc,) + at)
        # scalars
        self.scalars = {}
        if m.given("results"):
            res = m.map("results", f"{w} results", tuple(SCALARS), "a map of name: {value: X, std: Y}")
            given = {k: self._result(res, k, w) for k in res.d}
            peak = given.get("peak_strength_MPa") or given.get("ucs_MPa")
            for k, (val, std, obs) in given.items():
                factor = SCALARS[k][1]
                if factor is None:  # stage stress -> ratio to the peak
                    if peak is None:
                        res.fail(f"{w}: {k} needs peak_strength_MPa in the same results", k, at_key=True)
                    val, std = val / peak[0], (None if std is None else std / peak[0])
                else:
                    val, std = val * factor, (None if std is None else std * factor)
                self.scalars[obs] = (val, std)
        if self.curve is None and not self.scalars:
            m.fail(f"{w}: needs a curve or results (nothing to compare with)")
        if self.kind == "brazilian" and self.curve is None and "tensile_strength" not in self.scalars:
            m.fail(f"{w}: a brazilian test needs tensile_strength_MPa (or a curve)")

    def _flaw(self, m, w):
        """The flaw of a test: None (none, intact, false) or {angle (deg), length, width (m), mode}."""
        fl = m.d.get("flaw")
        if fl is None or fl is False or fl in ("none", "intact"):
            return None
        if not isinstance(fl, dict):
            m.fail(f"{w}: flaw must be none or {{angle_deg: A, length_mm: L, width_mm: W}}, not "
                   f"{m.doc.kind(m.d, 'flaw')}", "flaw")
        f = _Map(m.doc, fl, f"{w} flaw", FLAW_KEYS)
        angles = [k for k in ("angle_deg", "angle") if k in f]
        if len(angles) > 1:
            f.fail(f"{w} flaw: give the angle once (angle_deg)", angles[1], at_key=True)
        if not angles:
            f.fail(f"{w} flaw: missing angle_deg")
        a = f.number(angles[0], f"{w} flaw {angles[0]}", "angle")
        if not 0 <= a <= 180:
            f.fail(f"{w} flaw {angles[0]} = {f.src(angles[0])} must be between 0 and 180 degrees", angles[0])
        length, width = f.length("length"), f.length("width")
        if length is None or width is None:
            f.fail(f"{w} flaw: needs length and width")
        if width > length:
            f.fail(f"{w} flaw: width {width:g} m is larger than its length {length:g} m")
        size = max(self.width, self.height) if self.kind == "ucs" else self.diameter
        if length >= size:
            f.fail(f"{w} flaw: length {length:g} m does not fit in the specimen ({size:g} m)")
        mode = f.text("mode", f"{w} flaw mode") if f.given("mode") else "open"
        if mode not in ("open", "filled"):
            f.fail(f"{w} flaw mode must be open or filled, not '{mode}'", "mode")
        return {"angle": a, "length": length, "width": width, "mode": mode}

    @staticmethod
    def _result(res, name, w):
        """(value, std or None, observable) of the scalar result ``name``, as written (before unit factors)."""
        what = f"{w} result {name}"
        obs, std = SCALARS[name][0], None
        v = res.d[name]
        if isinstance(v, dict):
            r = _Map(res.doc, v, what, RESULT_KEYS)
            if not r.given("value"):
                r.fail(f"{what} has no value (write {{value: X, std: Y}})")
            if r.given("std"):
                std = r.number("std", f"{what} std")
                if std < 0:
                    r.fail(f"{what} std = {r.src('std')} must not be negative", "std")
            if r.given("method"):
                if name not in ("E_GPa", "youngs_modulus_GPa"):
                    r.fail(f"{what}: only E_GPa takes a method", "method", at_key=True)
                method = r.text("method", f"{what} method")
                if method not in E_METHODS:
                    r.fail(f"{what} method must be one of {', '.join(E_METHODS)}, not '{method}'", "method")
                obs = E_METHODS[method]
            at, key = r, "value"
        elif v is None or isinstance(v, (list, set, tuple)):
            res.fail(f"{what} must be a number or {{value: X, std: Y}}, not {res.doc.kind(res.d, name)}", name)
        else:
            at, key = res, name
        val = at.number(key, what)
        if name == "poisson_ratio" and not -1 < val < 0.5:
            at.fail(f"{what} = {at.src(key)} must be in (-1, 0.5)", key)
        if name not in ("poisson_ratio", "post_peak_drop") and not val > 0:
            at.fail(f"{what} = {at.src(key)} must be positive", key)
        return val, std, obs

    @property
    def has_flaw(self):
        return self.flaw is not None

    @property
    def angle_label(self):
        return "intact" if self.flaw is None else f"{self.flaw['angle']:g}"

    def describe(self):
        if self.kind == "brazilian":
            g = f"disc D = {self.diameter * 1e3:g} mm"
        else:
            g = f"{self.width * 1e3:g} x {self.height * 1e3:g} mm"
            g += ", intact" if self.flaw is None else (
                f", flaw {self.flaw['length'] * 1e3:g} x {self.flaw['width'] * 1e3:g} mm at {self.flaw['angle']:g} deg"
                + (" (filled)" if self.flaw.get("mode") == "filled" else ""))
        if self.strain_rate:
            g += f", strain rate {self.strain_rate:g}/s"
        return f"{self.kind} {g}"


CURVE_OPTIONAL = ("lateral_strain", "cracks", "ae_count")   # may be empty or nan on a row


def read_curve(path, where="", opened_at=None):
    """A measured curve (CSV): a header naming the columns (axial_strain (fraction), axial_stress_MPa, optional
    lateral_strain and cracks or ae_count; others are ignored), then one row of numbers per line; ``#`` lines
    are comments. Errors are ``file.csv:LINE: ...``; a file that cannot be opened is an error at
    ``opened_at`` (doc, map, key: the manifest's line naming it) when given; ``where`` begins that message."""
    text = _read_text(path, "curve file", opened_at, where)
    name = _shown(path)
    lines = [ln.rstrip("\r") for ln in text.split("\n")]

    def fail(n, message, col=None, length=1):
        raise StudyError(message, name, n + 1, col, lines[n] if col is not None else None, length)

    def fields(n):
        """(text, column) of each comma-separated field of line n, trimmed."""
        out, start = [], 0
        for part in lines[n].split(","):
            lead = len(part) - len(part.lstrip(" \t"))
            out.append((part.strip(" \t"), start + lead))
            start += len(part) + 1
        return out

    rows = [n for n, ln in enumerate(lines) if ln.strip(" \t") and not ln.lstrip(" \t").startswith("#")]
    if not rows:
        fail(0, "the curve file is empty (expected a header: axial_strain,axial_stress_MPa)")
    hl = rows[0]
    head = fields(hl)
    col = {}
    for k, (h, c) in enumerate(head):
        if not h:
            fail(hl, f"column {k + 1} of the header has no name", c)
        if h in col:
            fail(hl, f"column '{h}' appears twice in the header", c, len(h))
        col[h] = k
    for need in ("axial_strain", "axial_stress_MPa"):
        if need not in col:
            fail(hl, f"the header has no column '{need}' (columns: {', '.join(h for h, _ in head)})")
    used = [h for h in ("axial_strain", "axial_stress_MPa") + CURVE_OPTIONAL if h in col]
    data = {h: [] for h in used}
    for n in rows[1:]:
        f = fields(n)
        if len(f) != len(head):
            fail(n, f"{len(f)} values on this row, the header has {len(head)} columns")
        for h in used:
            s, c = f[col[h]]
            if h in CURVE_OPTIONAL and s in ("", "nan", "NaN"):
                data[h].append(math.nan)
                continue
            try:
                x = float(s)
            except ValueError:
                x = math.nan
            if not math.isfinite(x):
                fail(n, f"{h} '{s}' is not a finite number", c, len(s))
            data[h].append(x)
    if len(rows) - 1 < 2:
        fail(hl, f"the curve has {len(rows) - 1} data rows; at least 2 are needed")
    a = {h: np.array(v, float) for h, v in data.items()}
    out = {"strain": a["axial_strain"], "stress": a["axial_stress_MPa"] * 1e6}
    if "lateral_strain" in a and np.isfinite(a["lateral_strain"]).any():
        out["lateral"] = a["lateral_strain"]
    for h in ("cracks", "ae_count"):
        if h in a and np.isfinite(a[h]).any():
            out["cracks"] = a[h]
    return out


def write_curve(path, strain, stress_pa, lateral=None, header=None, cracks=None):
    with open(path, "w") as fh:
        if header:
            for h in header.splitlines():
                fh.write(f"# {h}\n")
        fh.write("axial_strain,axial_stress_MPa" + (",lateral_strain" if lateral is not None else "")
                 + (",cracks" if cracks is not None else "") + "\n")
        for i in range(len(strain)):
            row = f"{strain[i]:.7g},{stress_pa[i] / 1e6:.6g}"
            if lateral is not None:
                row += f",{lateral[i]:.7g}"
            if cracks is not None:
                row += f",{cracks[i]:.0f}"
            fh.write(row + "\n")


class Manifest:
    """A measurement manifest (docs/study.md). ``opened_at`` (doc, map, key): where a study file names it."""

    def __init__(self, path, opened_at=None):
        self.path = os.path.abspath(path)
        doc = _Doc(path, "measurement manifest", opened_at)
        d = doc.root
        if not isinstance(d, dict):
            doc.fail(f"a measurement manifest is a map with a `tests:` list, not {_kind(d)}")
        m = _Map(doc, d, "manifest", MANIFEST_KEYS)
        self.material = m.text("material", "material") if m.given("material") else ""
        self.source = m.text("source", "source") if m.given("source") else ""
        if "tests" not in m:
            doc.fail("missing `tests:` (the list of lab tests)")
        tests = d["tests"]
        if not isinstance(tests, list) or not tests:
            m.fail(f"tests must be a non-empty list (- id: ...), not {doc.kind(d, 'tests')}", "tests")
        base = os.path.dirname(self.path)
        self.tests, first = [], {}
        for i, t in enumerate(tests):
            if not isinstance(t, dict):
                doc.fail(f"test #{i + 1} must be a map (id, kind, specimen, ...), not {doc.kind(tests, i)}", tests, i)
            lt = LabTest(t, base, i, doc)
            if lt.id in first:
                doc.fail(f"test id '{lt.id}' is used twice (ids must be unique; the first is on line {first[lt.id]})",
                         tests, i)
            first[lt.id] = doc.line(tests, i)
            self.tests.append(lt)


FREE_KEYS = ("min", "max", "log", "start", "tie", "unit")


class FreeParam:
    """A free base parameter: a deck variable of the parameter set, bounded, optionally in log space, with
    `tie`d variables scaled by the same factor (e.g. pb_shear with pb_tensile). ``d`` is its map of the study
    file ``doc``."""

    def __init__(self, name, d, doc=None):
        doc = doc or _Doc(None, "study file")
        self.name = name
        w = f"free parameter {name}"
        if not isinstance(d, dict):
            raise StudyError(f"{w}: must be a map such as {{min: 10GPa, max: 100GPa}}, not {_kind(d)}")
        f = _Map(doc, d, w, FREE_KEYS + ("name",))
        if not (f.given("min") and f.given("max")):
            f.fail(f"{w}: needs min and max")
        self.lo = f.number("min", f"free.{name}.min", convert=si)
        self.hi = f.number("max", f"free.{name}.max", convert=si)
        if not self.lo < self.hi:
            f.fail(f"{w}: min must be below max", "max")
        if f.given("log") and not isinstance(d["log"], bool):
            f.fail(f"{w}: log must be true or false, not {doc.kind(d, 'log')}", "log")
        self.log = bool(d.get("log", self.lo > 0 and self.hi / self.lo > 4))
        if self.log and self.lo <= 0:
            f.fail(f"{w}: log scale needs a positive range", "min")
        self.start = f.number("start", f"free.{name}.start", convert=si) if f.given("start") else None
        self.tie = f.names("tie", f"{w} tie") if f.given("tie") else []
        self.unit = f.text("unit", f"{w} unit") if f.given("unit") else ""


STUDY_KEYS = ("name", "measurements", "model", "free", "effects", "catalogue", "catalogue_only", "error",
              "calibration", "diagnose", "report")
MODEL_KEYS = ("params", "templates", "vars", "geometry_scale", "min_flaw_width", "loading", "seeds")


class Study:
    def __init__(self, path, overrides=None):
        self.path = os.path.abspath(path)
        self.dir = os.path.dirname(self.path)
        doc = _Doc(path, "study file")
        d = doc.root
        if not isinstance(d, dict):
            doc.fail(f"a study file is a map (measurements, model, free, ...), not {_kind(d)}")
        d.update(overrides or {})
        self.raw = d
        s = _Map(doc, d, "study", STUDY_KEYS)
        self.name = s.text("name", "name") if s.given("name") else os.path.splitext(os.path.basename(path))[0]
        if not s.given("measurements"):
            s.fail("missing `measurements:` (a measurement manifest)", "measurements")
        self.manifest = Manifest(self._path(s.text("measurements", "measurements")), (doc, d, "measurements"))
        self.tests = self.manifest.tests
        if not s.given("model"):
            s.fail("missing `model:` with `params:` (a potentials/ parameter set)", "model")
        m = s.map("model", "model", MODEL_KEYS, "a map with params: (a potentials/ parameter set)")
        if not m.given("params"):
            m.fail("model: missing `params:` (a potentials/ parameter set)")
        p = m.text("params", "model params")
        cand = self._path(p)
        if not os.path.exists(cand):
            alt = os.path.join(POTENTIALS, p)
            cand = alt if os.path.exists(alt) else cand
        if not os.path.exists(cand):
            m.fail(f"model: parameter set '{p}' not found (not in {os.path.dirname(cand)} nor in {POTENTIALS})",
                   "params")
        self.params_file = cand
        pdoc = _Doc(cand, "parameter set", (doc, m.d, "params"))
        pd = pdoc.root
        if not isinstance(pd, dict) or not isinstance(pd.get("params"), dict):
            pdoc.fail("no `params:` map", *((pd, "params") if isinstance(pd, dict) and "params" in pd else ()))
        self.params_doc = pd
        self.file_params = flatten(pd["params"])
        self.templates = {}
        tm = m.map("templates", "model templates", KINDS, "a map such as {ucs: my_ucs.in}") \
            if m.given("templates") else None
        for kind in KINDS:
            t = tm.text(kind, f"model templates {kind}") if tm and tm.given(kind) else None
            self.templates[kind] = self._path(t) if t else os.path.join(TEMPLATES, f"{kind}.in")
            if t and not os.path.isfile(self.templates[kind]):
                tm.fail(f"model templates {kind}: template '{t}' not found", kind)
        vs = m.map("vars", "model vars", None, "a map of deck variables such as {rmin: 0.6mm}") \
            if m.given("vars") else None
        self.fixed_vars = {k: vs.value(k, f"model vars {k}") for k in vs.d} if vs else {}
        self.geometry_scale = m.positive("geometry_scale", "model geometry_scale") \
            if m.given("geometry_scale") else 1.0
        self.min_flaw_width = m.positive("min_flaw_width", "model.min_flaw_width", "length") \
            if m.given("min_flaw_width") else None
        lo = m.map("loading", "model loading", ("reference_strain_rate", "platen_speed"),
                   "a map such as {reference_strain_rate: 1.0e-5, platen_speed: 0.1}") \
            if m.given("loading") else _Map(doc, {}, "model loading", None)
        self.reference_rate = lo.positive("reference_strain_rate", "model.loading.reference_strain_rate") \
            if lo.given("reference_strain_rate") else None
        self.reference_speed = lo.positive("platen_speed", "model.loading.platen_speed", "velocity") \
            if lo.given("platen_speed") else None
        self.seeds = []
        if m.given("seeds"):
            seeds = m.d["seeds"]
            if not isinstance(seeds, list):
                m.fail(f"model seeds must be a list of integers such as [7, 8], not {doc.kind(m.d, 'seeds')}", "seeds")
            for i, x in enumerate(seeds):
                if isinstance(x, bool) or not isinstance(x, int):
                    doc.fail(f"model seeds: {doc.kind(seeds, i)} is not an integer", seeds, i)
            self.seeds = list(seeds)
        # free parameters: {NAME: {min, max, ...}} or a list of {name, min, max, ...}
        fr = d.get("free") or {}
        at = {}  # name -> where it is written (obj, key, at_key)
        if isinstance(fr, list):
            named = {}
            for i, e in enumerate(fr):
                if not isinstance(e, dict) or e.get("name") is None:
                    doc.fail(f"free: entry {i + 1} must be a map with name, min and max, not {doc.kind(fr, i)}", fr, i)
                nm = _Map(doc, e, f"free entry {i + 1}", None).text("name", f"free entry {i + 1} name")
                if nm in named:
                    doc.fail(f"free parameter {nm} is given twice", e, "name")
                named[nm], at[nm] = e, (e, "name", False)
            fr = named
        elif not isinstance(fr, dict):
            s.fail(f"free must be a map of parameter: {{min: X, max: Y}}, not {doc.kind(d, 'free')}", "free")
        else:
            at = {k: (fr, k, True) for k in fr}
        self.free = []
        for k, v in fr.items():
            if v is not None and not isinstance(v, dict):
                doc.fail(f"free parameter {k}: must be a map such as {{min: 10GPa, max: 100GPa}}, not "
                         f"{doc.kind(fr, k)}", fr, k)
            self.free.append(FreeParam(str(k), v or {}, doc))
        for f in self.free:
            tie = fr[f.name].get("tie") if isinstance(fr[f.name], dict) else None
            for n, where in [(f.name, at.get(f.name))] + [
                    (n, (tie, i, False) if isinstance(tie, list) else (fr[f.name], "tie", False)) for i, n in enumerate(f.tie)]:
                if n not in self.file_params and n not in self.fixed_vars:
                    doc.fail(f"free parameter {n}: not in the parameter set {os.path.basename(cand)}"
                             f"{_did_you_mean(n, self.file_params)}", *(where or (None,)))
        # effects
        cats = s.names("catalogue", "catalogue") if s.given("catalogue") else None
        paths = fx.default_catalogue_dirs() + [self._path(c) for c in (cats or [])] if cats is not None else None
        if d.get("catalogue_only"):
            paths = [self._path(c) for c in (cats or [])]
        self.catalogue = fx.load_catalogue(paths)
        eon = d.get("effects") or {}
        if isinstance(eon, list):
            names = s.names("effects", "effects")
            eat = {n: (eon, i, False) for i, n in enumerate(names)}
            eon = {n: {} for n in names}
        elif isinstance(eon, dict):
            eat = {n: (eon, n, True) for n in eon}
        else:
            s.fail(f"effects must be a map of effect: {{parameter: value}}, not {doc.kind(d, 'effects')}", "effects")
        self.effects_on = {}
        for name, vals in eon.items():
            if name not in self.catalogue:
                doc.fail(f"effect '{name}' is not in the catalogue ({', '.join(sorted(self.catalogue))})"
                         f"{_did_you_mean(name, self.catalogue)}", *eat[name])
            e = self.catalogue[name]
            v = e.defaults()
            if vals is not None and not isinstance(vals, dict):
                doc.fail(f"effects {name}: must be a map of parameter: value, not {doc.kind(eon, name)}", eon, name)
            em = _Map(doc, vals or {}, f"effects {name}", None)
            for k in em.d:
                try:
                    e.param(k)
                except fx.EffectError as err:
                    em.fail(str(err), k, at_key=True)
                v[k] = em.number(k, f"effects.{name}.{k}", convert=si)
            self.effects_on[name] = v
        self.error_cfg = s.optional_map("error", "error")
        self.calibration_cfg = s.optional_map("calibration", "calibration")
        self.diagnose_cfg = s.optional_map("diagnose", "diagnose")
        self.report_cfg = s.optional_map("report", "report")

    def _path(self, p):
        return p if os.path.isabs(p) else os.path.normpath(os.path.join(self.dir, p))

    def start_values(self):
        """Base values (SI) of the free parameters at the start: `start` or the parameter set's."""
        out = {}
        for f in self.free:
            v = f.start if f.start is not None else si(self.fixed_vars.get(f.name, self.file_params[f.name]), f.name)
            out[f.name] = min(max(v, f.lo), f.hi)
        return out


def flatten(d, prefix="", _inside=()):
    """The leaves of a nested parameter map as deck variable names (``{pb: {emod: 1}}`` -> ``pb_emod``). A map
    that contains itself (a recursive YAML alias) or more than 100000 leaves (aliases of aliases) is a
    StudyError."""
    out = {}
    inside = _inside + (id(d),)
    for k, v in d.items():
        name = f"{prefix}_{k}" if prefix else str(k)
        if isinstance(v, dict):
            if id(v) in inside:
                raise StudyError(f"parameter {name} contains itself (a recursive alias)")
            out.update(flatten(v, name, inside))
        else:
            out[name] = v
        if len(out) > 100000:
            raise StudyError(f"more than 100000 parameters under '{prefix or name}' (aliases of aliases?)")
    return out
