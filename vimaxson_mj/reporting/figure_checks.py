"""Checks of the figures' inputs: output paths and numbers from run records."""

import math
import numbers
import os

import numpy as np

from vimaxson_mj.infra import outputs


def png_path(path, what):
  """The absolute path of a writable .png file, or ValueError."""
  if not isinstance(path, (str, os.PathLike)):
    raise ValueError(f'{what} path must be a string, got {path!r}')
  path = os.fspath(path)
  if not path.lower().endswith('.png'):
    raise ValueError(f'{what} path must end in .png, got {path!r}')
  return outputs.check(path, what)


def is_int(value):
  """Whether `value` is an integer and not a bool."""
  return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def is_real(value):
  """Whether `value` is a finite real number and not a bool."""
  return (isinstance(value, numbers.Real) and not isinstance(value, bool)
          and math.isfinite(value))


def points(value, name, count=None):
  """`value` as a float array of shape (n, 2), or ValueError naming `name`."""
  try:
    array = np.asarray(value, dtype=float)
  except (TypeError, ValueError):
    raise ValueError(f'{name} must be a list of [x, y] pairs, got {value!r}') from None
  if array.size == 0 and count is None:
    return np.zeros((0, 2))
  if array.ndim != 2 or array.shape[1] != 2:
    raise ValueError(f'{name} must be a list of [x, y] pairs, got shape {array.shape}')
  if count is not None and len(array) != count:
    raise ValueError(f'{name} must hold {count} [x, y] pairs, got {len(array)}')
  if not np.all(np.isfinite(array)):
    raise ValueError(f'{name} holds a non-finite coordinate')
  return array
