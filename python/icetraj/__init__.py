"""icetraj: ice-fragment trajectories and Monte Carlo campaigns, from Python.

    import icetraj
    case = icetraj.load_case("cases/uniform_2d_square_mc.yaml")
    case["monte_carlo.samples"] = 5000
    case["fragment.thickness"] = "0.3 in"
    result = icetraj.run(case)
    p, low, high = result.probability("engine_inlet")

Cases and campaigns (Case, load_case, run, Result), flowfields (Flowfield: read from a CFD file or
built from arrays, sampled, given new velocities in place) and batches of fragments stepped to a
host's times (Batch). SI units throughout. Bad input raises InputError (a ValueError) with the
messages icetraj-batch prints. Reference: docs/api.md, "Python".
"""
from ._core import Error, InputError, __version__, set_threads, threads
from ._case import Case, load_case
from ._result import Result, run
from ._field import Flowfield
from ._batch import Batch

__all__ = ["Batch", "Case", "Error", "Flowfield", "InputError", "Result", "load_case", "run", "set_threads",
           "threads", "__version__"]
