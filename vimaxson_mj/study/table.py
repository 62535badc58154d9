"""A study's results.csv: one typed row per run, appended as runs finish.

The file is written with the csv module, a cell per column of `columns.COLUMNS`, and
read back typed by each column's `columns.Kind` (through the csv module's own line
splitting, so a cell holding a form feed or a line separator reads back as it was
written). A row cut short by a kill, a row whose cells are not of their column's type,
a row whose case, seed and parameters do not hash to its run_id (a corrupted cell), and
a second row of a run are left out on reading. Every error names the file.
"""

import csv
import io
import os

from vimaxson_mj.infra import outputs
from vimaxson_mj.study import columns

RESULTS_CSV = 'results.csv'


def check_columns(folder):
  """Raises ValueError if `folder`/results.csv exists with other columns than these."""
  path = os.path.join(folder, RESULTS_CSV)
  if not os.path.exists(path):
    return
  try:
    with open(path, newline='', encoding='utf-8') as f:
      header = next(csv.reader(f), None)
  except (OSError, UnicodeDecodeError, csv.Error) as e:
    raise ValueError(f'{path}: cannot read the study table ({e}); move it aside or choose '
                     'another output folder') from None
  if header is not None and tuple(header) != columns.COLUMNS:
    missing = [c for c in columns.COLUMNS if c not in header]
    extra = [c for c in header if c not in columns.COLUMNS]
    raise ValueError(f'{path} was written by a version with other columns (missing '
                     f'{missing or "none"}, extra {extra or "none"}); move it aside or '
                     'choose another output folder')


class Table:
  """The study's results.csv: appended one row at a time, read back typed."""

  def __init__(self, folder, read_only=False):
    """Opens (creating) `folder`/results.csv, repairing a row cut short by a kill;
    ValueError naming the file when it cannot be read. `read_only`: only reads the rows
    (a report of a committed record), changing nothing on disk."""
    self.path = os.path.join(folder, RESULTS_CSV)
    if read_only:
      self.rows = self._read() if os.path.exists(self.path) else []
      return
    os.makedirs(folder, exist_ok=True)
    self.rows = self._read() if os.path.exists(self.path) else []
    self._rewrite()

  def _read(self):
    """The complete, distinct rows in the file (first occurrence of each run_id)."""
    check_columns(os.path.dirname(self.path))
    try:
      with open(self.path, newline='', encoding='utf-8') as f:
        text = f.read()
      if text and not text.endswith('\n'):
        text = text[:text.rfind('\n') + 1]       # the last row was cut short
      # csv splits the lines itself: str.splitlines would also split at a form feed or
      # a line separator inside a cell.
      lines = list(csv.reader(io.StringIO(text, newline='')))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
      raise ValueError(f'{self.path}: cannot read the study table ({e}); move it aside or '
                       'choose another output folder') from None
    if not lines:
      return []
    rows, seen = [], set()
    for cells in lines[1:]:
      row = _typed(cells)
      if row is not None and row['run_id'] not in seen and _identified(row):
        seen.add(row['run_id'])
        rows.append(row)
    return rows

  def _rewrite(self):
    """Writes the header and the rows afresh (atomically)."""
    with outputs.atomic(self.path, newline='', what='study table') as f:
      writer = csv.writer(f)
      writer.writerow(columns.COLUMNS)
      writer.writerows(_cells(row) for row in self.rows)

  @property
  def done_ids(self):
    """run_ids with a row."""
    return {r['run_id'] for r in self.rows}

  def drop_failed(self):
    """Removes the rows of crashed runs (so they run again)."""
    self._keep(lambda r: not r['error'])

  def drop_stale(self, version):
    """Removes the rows made by another code version (so they run again)."""
    self._keep(lambda r: r['code_version'] == version)

  def keep_only(self, run_ids):
    """Removes the rows of runs not in `run_ids` (runs no longer in the study)."""
    self._keep(lambda r: r['run_id'] in run_ids)

  def _keep(self, wanted):
    """Keeps the rows for which `wanted(row)` is true, in the file too."""
    self.rows = [r for r in self.rows if wanted(r)]
    self._rewrite()

  def append(self, row):
    """Adds one row and makes it durable before returning."""
    try:
      with open(self.path, 'a', newline='', encoding='utf-8') as f:
        csv.writer(f).writerow(_cells(row))
        f.flush()
        os.fsync(f.fileno())
    except OSError as e:              # a full disk, say: a row cut short is left out on reading
      raise outputs.OutputError(f'cannot write the study table {self.path}: '
                                f'{e.strerror or e} (the rows before are kept)') from None
    self.rows.append(row)


def _cells(row):
  """The CSV cells of `row` in column order (a missing column is empty)."""
  return [columns.to_text(row.get(c)) for c in columns.COLUMNS]


def _typed(cells):
  """The row of one CSV line, or None when it is short or a cell is not of its type."""
  if len(cells) != len(columns.COLUMNS):
    return None
  try:
    return {c: columns.from_text(t, columns.COLUMN_KINDS[c])
            for c, t in zip(columns.COLUMNS, cells)}
  except ValueError:
    return None


def _identified(row):
  """Whether the row's case, seed and parameters hash to its run_id (`spec.Job.run_id`):
  a corrupted cell must not pass for a done run of other parameters."""
  from vimaxson_mj.study import spec
  job = spec.Job(row['case'], row['seed'], tuple((k, row[k]) for k in columns.PARAMETERS))
  return job.run_id == row['run_id']


def comparable(rows):
  """Rows without timing columns, sorted by run_id: equal for equal runs."""
  return sorted(({k: v for k, v in r.items() if k not in columns.TIMING_COLUMNS}
                 for r in rows), key=lambda r: r['run_id'])


def write_parquet(rows, path):
  """Writes the rows as Parquet with typed columns; False when pyarrow is missing."""
  try:
    import pyarrow as pa
    import pyarrow.parquet as pq
  except ImportError:
    return False
  types = {int: pa.int64(), float: pa.float64(), bool: pa.bool_(), str: pa.string()}
  schema = pa.schema([(c, types[k.type]) for c, k in columns.COLUMN_KINDS.items()])
  table = pa.table({c: [r.get(c) for r in rows] for c in columns.COLUMNS}, schema=schema)
  with outputs.atomic_path(path) as partial:
    pq.write_table(table, partial)
  return True
