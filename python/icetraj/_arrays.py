"""Arguments on their way to the engine: Python sequences become numpy arrays here; numpy arrays go
as they are, and the engine's side (python/arrays.cpp) checks their dtype, shape and layout, so that
a large array is never copied behind the caller's back."""
import numpy as np


def floats(x):
    """x as a float64 array: a numpy array as it is (checked by the engine), anything else converted."""
    return x if isinstance(x, np.ndarray) else np.asarray(x, dtype=np.float64)


def ints(x):
    """x as an integer array: a numpy array as it is (checked by the engine), anything else converted."""
    return x if isinstance(x, np.ndarray) else np.asarray(x, dtype=np.int64)


def column(x, n):
    """One value per lane: a number is repeated n times."""
    if np.isscalar(x):
        return np.full(n, float(x))
    return floats(x)
