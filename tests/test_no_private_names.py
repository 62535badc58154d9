"""No test reads a private name: every test file is parsed, and none reads an attribute,
or imports a name, that starts with a single underscore (dunders are Python's own).

A test that needs something inside the package asks it through a public helper (a
property, a pose setter on the world), so the package may change its insides freely.
The rule also holds for the tests' own helpers across objects: only ``self`` and
``cls`` may read their own underscored attributes.
"""

import ast
import pathlib

import pytest

TESTS = pathlib.Path(__file__).resolve().parent
#: getattr-like calls whose second argument names an attribute.
BY_NAME = ('getattr', 'setattr', 'hasattr', 'delattr')


def private(name):
  """Whether `name` is private: one leading underscore, not a dunder."""
  return name.startswith('_') and not (name.startswith('__') and name.endswith('__'))


def private_reads(source, filename='<test>'):
  """(line, what) of each private name `source` reads or imports."""
  found = []
  for node in ast.walk(ast.parse(source, filename)):
    if isinstance(node, ast.Attribute) and private(node.attr):
      if not (isinstance(node.value, ast.Name) and node.value.id in ('self', 'cls')):
        found.append((node.lineno, ast.unparse(node)))
    elif isinstance(node, ast.ImportFrom):
      parts = (node.module or '').split('.')
      found += [(node.lineno, f'from {node.module} import {alias.name}')
                for alias in node.names
                if private(alias.name) or any(private(p) for p in parts)]
    elif isinstance(node, ast.Import):
      found += [(node.lineno, f'import {alias.name}') for alias in node.names
                if any(private(p) for p in alias.name.split('.'))]
    elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
          and node.func.id in BY_NAME and len(node.args) >= 2
          and isinstance(node.args[1], ast.Constant) and isinstance(node.args[1].value, str)
          and private(node.args[1].value)):
      found.append((node.lineno, ast.unparse(node)))
  return sorted(found)


def test_the_checker_finds_each_kind_of_private_read():
  source = '\n'.join([
      'from vimaxson_mj.world import _hidden',            # 1: a private name imported
      'import vimaxson_mj._impl',                         # 2: a private module
      'w._agent_qpos[0] = 1',                             # 3: a private attribute
      "getattr(task, '_free')",                           # 4: by name
      'self._mine, cls._ours, x.__class__, x.public',     # 5: allowed
      'other._mine',                                      # 6: a helper's, across objects
      'from vimaxson_mj.world._private import name',      # 7: from a private module
  ])
  assert sorted(line for line, _ in private_reads(source)) == [1, 2, 3, 4, 6, 7]


@pytest.mark.parametrize('path', sorted(TESTS.rglob('*.py')), ids=lambda p: str(
    p.relative_to(TESTS)))
def test_no_test_file_reads_a_private_name(path):
  found = private_reads(path.read_text(), str(path))
  assert not found, f'{path.name} reads private names: {found}'
