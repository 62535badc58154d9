"""The package list of pyproject.toml names every package, so `pip install .` (the README's
first command, not an editable install) ships all of them."""

import pathlib

import pytest

tomllib = pytest.importorskip('tomllib')     # Python 3.11+

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_every_package_folder_is_listed():
  listed = set(tomllib.loads((ROOT / 'pyproject.toml').read_text())['tool']['setuptools']
               ['packages'])
  for top in ('vimaxson_mj', 'tasks'):
    for init in (ROOT / top).rglob('__init__.py'):
      name = '.'.join(init.parent.relative_to(ROOT).parts)
      assert name in listed, f'{name} is missing from [tool.setuptools] packages'
