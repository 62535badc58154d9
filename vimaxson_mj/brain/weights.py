"""A first-order connection set: a weight array with the names of its rows and columns.

Each network of Figure 1 owns one (composition); this class only names, reads, sets and
prints weights. Row index = source bank, column index = target bank.
"""

import numpy as np

from vimaxson_mj.brain import nodes as nodes_lib


class WeightTable:
  """A 2-D weight array named by its row and column nodes."""

  def __init__(self, rows, cols, weights=None, name='weights'):
    """Builds a table over `rows` x `cols`, zero unless `weights` is given."""
    self.rows, self.cols, self.name = tuple(rows), tuple(cols), name
    shape = (len(self.rows), len(self.cols))
    if weights is None:
      self.weights = np.zeros(shape)
    else:
      weights = np.asarray(weights, dtype=float)
      if weights.shape != shape:
        raise ValueError(f'{name}: weights have shape {weights.shape}, expected {shape} '
                         f'({len(self.rows)} rows x {len(self.cols)} columns)')
      self.weights = weights.copy()

  def row(self, name):
    """Index of row node `name`."""
    return nodes_lib.index_of(self.rows, name, f'{self.name} row')

  def col(self, name):
    """Index of column node `name`."""
    return nodes_lib.index_of(self.cols, name, f'{self.name} column')

  def get(self, row, col):
    """Weight from row node `row` to column node `col`."""
    return float(self.weights[self.row(row), self.col(col)])

  def set(self, row, col, value):
    """Sets the weight from row node `row` to column node `col`."""
    self.weights[self.row(row), self.col(col)] = value

  def nonzero(self):
    """List of (row_name, col_name, weight) for every non-zero weight, row-major."""
    r, c = np.nonzero(self.weights)
    return [(self.rows[i], self.cols[j], float(self.weights[i, j])) for i, j in zip(r, c)]

  def describe(self):
    """Text listing of the non-zero weights, one ``row -> col: w`` per line."""
    lines = [f'{self.name}:']
    lines += [f'  {r} -> {c}: {w:+.3f}' for r, c, w in self.nonzero()] or ['  (all zero)']
    return '\n'.join(lines)


class DetectionNetwork:
  """A learned first-order network from the detection nodes (Sequence, Interaction)."""

  COLUMNS = None   # the name of the `nodes` bank the network drives
  NAME = None

  def __init__(self, nodes, weights=None):
    """Zero (or given) weights from the detection nodes to the COLUMNS bank."""
    self.nodes = nodes
    self.table = WeightTable(nodes.detection, getattr(nodes, self.COLUMNS), weights,
                             self.NAME)

  @property
  def weights(self):
    """The weight array [detection node, column node]."""
    return self.table.weights

  def forward(self, detection_index):
    """Column activations the (one-hot) detection state drives (a view)."""
    return self.table.weights[detection_index]

  def nonzero(self):
    """List of (detection node, column node, weight) for non-zero weights."""
    return self.table.nonzero()

  def describe(self):
    """Text listing of the non-zero weights."""
    return self.table.describe()
