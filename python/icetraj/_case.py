"""Cases: a case file (or a dict shaped like one) checked by the engine, and keys set on it."""
import json
import os
import re
from collections.abc import Mapping

import numpy as np

from . import _core
from ._core import InputError

_STEP = re.compile(r"([^.\[\]]+)((?:\[\d+\])*)")


def _plain(v):
    """numpy scalars and arrays inside v as Python numbers and lists (for json)."""
    if isinstance(v, np.ndarray):
        return v.tolist()
    if isinstance(v, np.generic):
        return v.item()
    if isinstance(v, Mapping):
        return {str(k): _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


def _value_text(value):
    """A value as case-file YAML text: a str as it is (a case file's text after the colon, "0.3 in",
    "[1 ft, 2 ft, 0]"); numbers, booleans, None, lists and dicts as JSON, which YAML reads (a bare
    number then takes the case's unit system, as in the file)."""
    if isinstance(value, str):
        return value
    return json.dumps(_plain(value), allow_nan=True)


def _steps(key):
    """"targets[0].circle.diameter" -> ["targets", 0, "circle", "diameter"]."""
    steps = []
    for part in key.split("."):
        m = _STEP.fullmatch(part)
        if not m:
            raise KeyError(key)
        steps.append(m.group(1))
        steps.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group(2)))
    return steps


class Case:
    """A checked case (docs/case_files.md) and the keys set on it.

    case[key] = value sets a key by its case-file path ("fragment.thickness",
    "release.position[1]", "targets[0].name") and checks the whole case again at once, with the
    case file's messages (InputError, naming the override); on an error the case is unchanged.
    case[key] reads the resolved value back, in SI units (the summary.json "case" echo).
    """

    def __init__(self, impl, text=None):
        self._impl = impl
        self._text = text

    @classmethod
    def load(cls, path):
        """Reads and checks a case file (the files it names must exist)."""
        return cls(_core.Case.load(os.fspath(path)))

    @classmethod
    def from_yaml(cls, text, base_dir=None):
        """A case from case-file text; relative paths in it start from base_dir (default: the
        working folder)."""
        return cls(_core.Case.from_yaml(text, os.path.abspath(base_dir or os.getcwd())), text)

    @classmethod
    def from_dict(cls, d, base_dir=None):
        """A case from a dict shaped as a case file's YAML ({"model": "3dof", "flowfield": {...}}),
        values as a case file writes them ("5.13 in", 0.0166, [0, -32.174, 0]). Messages give lines
        of Case.text, the dict as the JSON text the engine reads."""
        if not isinstance(d, Mapping):
            raise InputError(f"d: expected a dict of case-file sections, got {type(d).__name__}")
        return cls.from_yaml(json.dumps(_plain(d), indent=2, allow_nan=True), base_dir)

    @property
    def text(self):
        """The YAML text of a case made from text or a dict (None for a case file)."""
        return self._text

    def set(self, key, value):
        """case[key] = value."""
        if not isinstance(key, str):
            raise InputError(f"key: expected a case-file key path (str), got {type(key).__name__}")
        self._impl.set(key, _value_text(value))

    def __setitem__(self, key, value):
        self.set(key, value)

    @property
    def resolved(self):
        """The resolved case as a dict (SI units), as summary.json's "case" member holds it."""
        return json.loads(self._impl.json())

    def __getitem__(self, key):
        if not isinstance(key, str):
            raise KeyError(key)
        v = self.resolved
        for s in _steps(key):
            try:
                v = v[s]
            except (KeyError, IndexError, TypeError):
                raise KeyError(f"{key}: not in the resolved case (case.resolved holds its keys)") from None
        return v

    def __contains__(self, key):
        try:
            self[key]
        except KeyError:
            return False
        return True

    @property
    def overrides(self):
        """The keys set so far, as (key path, value text) pairs in the order they apply."""
        return list(self._impl.overrides)

    def __repr__(self):
        r = self.resolved
        return f"<icetraj.Case {r.get('name') or ''!r} model={r.get('model')} overrides={len(self.overrides)}>"


def load_case(path):
    """Reads and checks a case file: Case.load(path)."""
    return Case.load(path)

