"""numpy ufuncs called without their Python wrappers, where a control step calls them.

``np.clip`` checks its bounds in Python and then calls the ``clip`` ufunc; with float
arrays and both bounds given, calling the ufunc itself gives the same values (the same
loop) for a fraction of the cost. Likewise ``ndarray.max()`` is the ``maximum`` ufunc's
reduce over every axis, and ``ndarray.any()`` is true when an entry is non-zero (NaN
included), which ``np.count_nonzero`` counts in C (its C function, without the
Python dispatcher in front of it).
"""

import numpy as np

#: The ufunc `np.clip` calls for float arrays with both bounds (`np.clip` where absent).
clip = getattr(getattr(np, '_core', None) and np._core.umath, 'clip', np.clip)
#: The C function `np.count_nonzero` calls when no axis is given (itself where absent).
_count_nonzero = getattr(getattr(np, '_core', None) and np._core.multiarray,
                         'count_nonzero', np.count_nonzero)


def max_of(values):
  """``values.max()`` (NaN if any is): the ``maximum`` reduce it calls, without its wrapper."""
  return np.maximum.reduce(values, axis=None)


def min_of(values):
  """``values.min()`` (NaN if any is): the ``minimum`` reduce, without its wrapper."""
  return np.minimum.reduce(values, axis=None)


def any_of(values):
  """``values.any()`` of a bool or numeric array, without its wrapper."""
  return _count_nonzero(values) != 0
