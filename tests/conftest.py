"""Shared fixtures for the world tests."""

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

import pytest

from world_scenes import Stage


@pytest.fixture
def make_scene():
  """Builds a `world_scenes.Stage` from a layout."""
  return Stage
