"""Campaigns: run() and what it gives back, as numpy arrays under samples.csv's column names."""
import functools
import json
import os

import numpy as np

from . import _core
from ._case import Case


def _table(names, values):
    """An (rows, columns) float64 table as a structured array with one field per column (no copy)."""
    dtype = np.dtype([(str(n), np.float64) for n in names])
    return values.view(dtype).reshape(values.shape[0])


class Result:
    """What a campaign gave. Attributes:

    samples       dict: samples.csv's column name -> numpy array, one value per sample, bit for bit
                  what samples.csv holds: "sample" int64, each varied key float64, "status" str
                  ("crossed", "impact", ...), "t" ... "mass" float64, one bool array per target,
                  "reason" str ("" unless failed).
    footprint     dict: footprint.csv's column name -> float64 array ("y_m", "probability", ...);
                  None without a stop plane.
    trajectories  list: one structured array per recorded trajectory (output.trajectories, the
                  first samples in order: trajectories[k] is sample k), fields named as the
                  trajectory CSV columns (t, x, ..., alpha_deg, ...).
    summary       dict: summary.json's content.
    """

    def __init__(self, impl):
        self._impl = impl
        self.samples = self._samples()

    def _samples(self):
        impl = self._impl
        names = list(impl.columns)
        status = names.index("status")
        targets = set(names[status + 11:-1])  # after status and its ten numbers; reason is last
        cols = {}
        for name in names:
            if name == "reason":
                cols[name] = np.array(impl.reasons(), dtype=str)
            elif name == "status":
                codes = impl.column(name).astype(np.int64)
                cols[name] = np.array(_core.STATUS_NAMES, dtype=str)[codes]
            elif name == "sample":
                cols[name] = impl.column(name).astype(np.int64)
            elif name in targets:
                cols[name] = impl.column(name) != 0
            else:
                cols[name] = impl.column(name)
        return cols

    @property
    def sample_count(self):
        return self._impl.sample_count

    def probability(self, target):
        """A target's hit probability and its 95% Wilson interval: (p, low, high)."""
        return self._impl.probability(target)

    @functools.cached_property
    def footprint(self):
        table = self._impl.footprint()
        if table is None:
            return None
        names, values = table
        return {n: values[:, k].copy() for k, n in enumerate(names)}

    @functools.cached_property
    def trajectories(self):
        return [_table(names, values) for _, (names, values) in self._impl.trajectories()]

    @functools.cached_property
    def summary(self):
        return json.loads(self._impl.summary_json)

    def to_pandas(self):
        """samples as a pandas DataFrame (needs pandas)."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("Result.to_pandas needs pandas (apt-get install python3-pandas)") from e
        return pandas.DataFrame(self.samples)

    def __repr__(self):
        return f"<icetraj.Result {self.sample_count} samples, columns {list(self.samples)}>"


def run(case, threads=None, out=None, quiet=True):
    """Runs a case's trajectory or Monte Carlo campaign (the GIL released meanwhile).

    case     a Case, or the path of a case file
    threads  OpenMP threads (None: set_threads()'s count, else OpenMP's default)
    out      a folder to write what icetraj-batch writes (samples.csv, summary.json, ...; never the
             plots); None writes nothing
    quiet    no progress or load notes on stderr
    Every sample is bit for bit what icetraj-batch writes for the same case and seed.
    """
    if isinstance(case, (str, os.PathLike)):
        case = Case.load(case)
    if not isinstance(case, Case):
        raise TypeError(f"case: expected an icetraj.Case or a case file's path, got {type(case).__name__}")
    if threads is not None and (not isinstance(threads, (int, np.integer)) or isinstance(threads, bool)):
        raise _core.InputError(f"threads: expected an int or None, got {threads!r}")
    return Result(_core.run(case._impl, None if out is None else os.fspath(out),
                            0 if threads is None else int(threads), bool(quiet)))
