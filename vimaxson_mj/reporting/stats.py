"""Summary statistics for the experiment's tables: means, 95% intervals, and how they print.

Intervals of a mean use Student's t (two-sided 95%, `scipy.stats.t`); intervals of a
ratio of two means use a percentile bootstrap over runs (`scipy.stats.bootstrap`),
seeded so tables are reproducible.
"""

import numpy as np

CONFIDENCE = 0.95


def _scipy_stats():
  """scipy.stats, imported when an interval is first needed (it takes a second or two)."""
  from scipy import stats
  return stats


def t95(dof):
  """The two-sided 95% t critical value for `dof` degrees of freedom."""
  if dof < 1:
    raise ValueError(f'need at least 1 degree of freedom, got {dof}')
  return float(_scipy_stats().t.ppf(0.5 + CONFIDENCE / 2, dof))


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
  half = t95(len(x) - 1) * _scipy_stats().sem(x)
  return float(x.mean()), float(x.mean() - half), float(x.mean() + half)


def ratio_ci(numerator, denominator, n_boot=4000, seed=0):
  """(ratio of means, low, high): percentile bootstrap 95% interval over runs.

  A side with one value is not resampled (scipy needs two); with one value each side
  the interval is the ratio itself.
  """
  a, b = finished(numerator), finished(denominator)
  if len(a) == 0 or len(b) == 0:
    return (float('nan'),) * 3
  ratio = float(a.mean() / b.mean())
  resampled = tuple(x for x in (a, b) if len(x) > 1)
  if not resampled:
    return ratio, ratio, ratio

  def ratio_of_means(*samples, axis=-1):
    """mean(numerator) / mean(denominator) of one resample (or a batch of them)."""
    drawn = iter(samples)
    top, bottom = (next(drawn) if len(x) > 1 else x for x in (a, b))
    return np.mean(top, axis=axis) / np.mean(bottom, axis=axis)

  interval = _scipy_stats().bootstrap(
      resampled, ratio_of_means, n_resamples=n_boot, confidence_level=CONFIDENCE,
      method='percentile', vectorized=True,
      rng=np.random.default_rng(seed)).confidence_interval
  return ratio, float(interval.low), float(interval.high)


def finite(x):
  """`x`, or None where it is NaN (JSON has no NaN)."""
  return None if isinstance(x, float) and np.isnan(x) else x


def mean(values):
  """Mean of the values that are not None, or None."""
  values = [v for v in values if v is not None]
  return float(np.mean(values)) if values else None


def fmt(x, digits=0):
  """A number for a table with `digits` decimals, '-' for NaN or None."""
  if x is None or (isinstance(x, float) and np.isnan(x)):
    return '-'
  return f'{x:.{digits}f}'
