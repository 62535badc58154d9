"""Where the MJCF files live, in a source checkout and after ``pip install .``."""

import os

from dm_control import mjcf

# The package's folder (vimaxson_mj/), three levels above this file.
_PACKAGE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# A source checkout keeps assets/xml beside the package; a wheel carries it inside.
_CANDIDATES = (os.path.join(_PACKAGE, os.pardir, 'assets', 'xml'),
               os.path.join(_PACKAGE, 'assets', 'xml'))


def xml_dir():
  """The folder holding the scene's MJCF files."""
  for candidate in _CANDIDATES:
    if os.path.isfile(os.path.join(candidate, 'arena.xml')):
      return os.path.normpath(candidate)
  raise FileNotFoundError(
      'cannot find the DiscoTech MJCF files (assets/xml/arena.xml); looked in '
      + ', '.join(os.path.normpath(c) for c in _CANDIDATES))


def load(filename, directory=None):
  """Parses MJCF file `filename` with dm_control.mjcf, with errors that name the file."""
  path = os.path.join(directory or xml_dir(), filename)
  if not os.path.isfile(path):
    raise FileNotFoundError(f'MJCF file not found: {path}')
  try:
    return mjcf.from_path(path)
  except Exception as e:  # mjcf raises several types for malformed XML.
    raise ValueError(f'malformed MJCF file {path}: {e}') from e
