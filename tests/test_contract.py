"""The observation and action contract: the world fills it, the brain reads it, the
docs' tables name it."""

import vimaxson_mj  # noqa: F401

import os

import numpy as np
import pytest

from vimaxson_mj import brain
from vimaxson_mj import contract
from vimaxson_mj.world import layout as layout_lib
from vimaxson_mj.environments import suite


@pytest.mark.parametrize('domain,task', suite.ALL_TASKS)
def test_the_environment_observes_exactly_the_contract(domain, task):
  env = suite.load(domain, task, task_kwargs={'random': 0})
  vocab = env.task.layout.vocabulary
  shapes = contract.observation_shapes(vocab)
  for obs in env.task.per_agent(env.reset().observation):
    assert list(obs) == list(contract.OBSERVATION_KEYS)
    assert {k: v.shape for k, v in obs.items()} == shapes
  spec = env.task.per_agent(env.action_spec())[0]
  np.testing.assert_array_equal(spec.maximum, contract.action_maximum(vocab))
  assert spec.shape == (len(vocab.actions),)


def test_the_adapter_reads_the_contracts_keys():
  vocab = layout_lib.wall_layout().vocabulary
  adapter = brain.adapter.Adapter(vocab, 0)
  # A Percept takes exactly the contract's keys, by name, and keeps them in its order.
  named = brain.adapter.Percept(**{k: k for k in contract.PERCEPT_KEYS})
  assert tuple(named) == tuple(contract.PERCEPT_KEYS)
  assert list(adapter.shapes) == list(contract.PERCEPT_KEYS)
  empty = brain.adapter.empty_observation(vocab, 0)
  assert list(empty) == list(contract.OBSERVATION_KEYS)
  full = adapter.action(np.ones(3), np.ones(len(vocab.interactions)), 1, 1)
  np.testing.assert_array_equal(full, contract.action_maximum(vocab))


def test_the_docs_table_names_every_key():
  root = os.path.join(os.path.dirname(__file__), '..')
  pages = [os.path.join(root, 'README.md')] + [
      os.path.join(folder, name) for folder, _, names in os.walk(os.path.join(root, 'docs'))
      for name in names if name.endswith('.md')]
  table = []
  for path in pages:
    with open(path) as f:
      table += [line for line in f if line.startswith('| `')]
  for key in contract.OBSERVATION_KEYS:
    assert any(f'`{key}`' in line for line in table), key
