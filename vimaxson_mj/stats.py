"""Summary statistics for the experiment's tables: means with 95% confidence intervals.

Intervals of a mean use Student's t (two-sided 95%); intervals of a ratio of two means
use a percentile bootstrap over runs, seeded so tables are reproducible.
"""

import numpy as np

# Two-sided 95% Student t critical values for 1..30 degrees of freedom.
_T95 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201,
        2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074,
        2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042)


def t95(dof):
  """The two-sided 95% t critical value for `dof` degrees of freedom."""
  if dof < 1:
    raise ValueError(f'need at least 1 degree of freedom, got {dof}')
  return _T95[dof - 1] if dof <= len(_T95) else 1.96


def finished(values):
  """The values that are not None, as a float array."""
  return np.array([v for v in values if v is not None], dtype=float)


def mean_ci(values):
  """(mean, low, high) of the finished values; NaNs when fewer than two."""
  x = finished(values)
  if len(x) == 0:
    return (float('nan'),) * 3
  if len(x) == 1:
    return float(x[0]), float('nan'), float('nan')
  half = t95(len(x) - 1) * x.std(ddof=1) / np.sqrt(len(x))
  return float(x.mean()), float(x.mean() - half), float(x.mean() + half)


def ratio_ci(numerator, denominator, n_boot=4000, seed=0):
  """(ratio of means, low, high): percentile bootstrap 95% interval over runs."""
  a, b = finished(numerator), finished(denominator)
  if len(a) == 0 or len(b) == 0:
    return (float('nan'),) * 3
  rng = np.random.default_rng(seed)
  boot = (rng.choice(a, (n_boot, len(a))).mean(axis=1)
          / rng.choice(b, (n_boot, len(b))).mean(axis=1))
  lo, hi = np.percentile(boot, [2.5, 97.5])
  return float(a.mean() / b.mean()), float(lo), float(hi)
