"""Edits of a study's results.csv on disk, as a hand or another version of the code makes."""

import csv


def set_cell(path, row, column, value):
  """Writes `value` into `column` of data row `row` (0: the first after the header) of
  the CSV file at `path`, leaving the other cells as they are."""
  with open(path, newline='') as f:
    lines = list(csv.reader(f))
  lines[row + 1][lines[0].index(column)] = value
  with open(path, 'w', newline='') as f:
    csv.writer(f).writerows(lines)
