"""Sequence imitation: sequence files checked before simulating, the pass predicted on
paper, a new sequence learned from one pass in the physical world, the wall file as the
wall, and python -m tasks.imitate."""

import vimaxson_mj  # noqa: F401

import dataclasses
import glob
import json
import os

import numpy as np
import pytest

from tasks import imitate
from vimaxson_mj import brain
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.experiments import generations
from vimaxson_mj.experiments import imitation
from vimaxson_mj.experiments import protocol
from vimaxson_mj.experiments import sequence_file as sequence_spec
from vimaxson_mj.brain import observed_pass

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SEQUENCES = os.path.join(ROOT, 'tasks', 'sequences')
FETCH = os.path.join(SEQUENCES, 'fetch.toml')
WALL = os.path.join(SEQUENCES, 'wall.toml')


# ---- on paper ------------------------------------------------------------------------

def test_the_wall_pass_predicts_figure7():
  events = observed_pass.trace(brain.WALL_SEQUENCE, {'red', 'brown', 'green'}, {'red'})
  assert [(e.previous.name, e.state.name, e.interaction, e.disc_type) for e in events] == [
      ('Null', 'Touching_Red', 'pick_up', 'red'),
      ('Holding_Red', 'Carry_Bump_Brown', 'colour_brown', 'brown'),
      ('Holding_Brown', 'Carry_Bump_Green', 'colour_green', 'green'),
      ('Carry_Bump_Green', 'Holding_Green', 'drop', 'green')]
  assert observed_pass.predicted(events) == experiment.figure7_networks()
  conjunctive = brain.Nodes(experiment.Run('A', 0).task.layout.vocabulary, conjunctive=True)
  assert observed_pass.predicted(events, True) == experiment.figure7_networks(conjunctive)


@pytest.mark.parametrize('path', sorted(glob.glob(os.path.join(SEQUENCES, '*.toml'))))
def test_every_shipped_sequence_loads(path):
  spec = sequence_spec.load(path)
  assert spec.events[-1].interaction == 'drop'
  assert imitation.describe_predicted(spec)[0].startswith(f'one pass of {spec.name}')


def test_the_wall_file_is_the_wall_scene():
  spec = sequence_spec.load(WALL)
  assert spec.sequence == brain.WALL_SEQUENCE
  for n_agents in (1, 2):
    mine = spec.layout(n_agents)
    wall = experiment.scene_layout(experiment.Settings(), n_agents)
    # The corridor's far edge is 1.9 in the file, 1.6 + 0.3 = 1.9000000000000001 in
    # wall_layout: both beyond where any disc or agent may be placed (1.72).
    assert dataclasses.replace(mine, keep_out=wall.keep_out) == wall
    assert np.allclose(mine.keep_out, wall.keep_out)


# ---- bad input -----------------------------------------------------------------------

FETCH_TEXT = open(FETCH).read()


def _load(tmp_path, text):
  path = tmp_path / 'seq.toml'
  path.write_text(text)
  return str(path), lambda: sequence_spec.load(str(path))


@pytest.mark.parametrize('old,new,named', [
    ('name = "fetch"', 'name = "fetch"\ncolour = "red"', "the file: unknown key(s) ['colour']"),
    ('kind = "material"', 'kind = "material"\nshape = "round"', "group[1]: unknown key(s) ['shape']"),
    ('count = 12', 'count = 12\ncolor = "red"', "group[1]: unknown key(s) ['color']"),
    ('colour = "red"\ncount', 'colour = "mauve"\ncount', "group[1].colour: 'mauve' is not in the palette"),
    ('["Holding_Red", "blue"]', '["Holding_Mauve", "blue"]',
     "sequence.goals[1]: unknown detection state 'Holding_Mauve'"),
    ('["Holding_Red", "blue"]', '["Holding_Red", "blue"], ["Holding_Red", "red"]',
     'sequence.goals[2]: Holding_Red already has'),
    ('"colour_blue"]', '"paint_blue"]', "sequence.interactions[1]: unknown interaction 'paint_blue'"),
    ('"colour_blue"]', '"colour_green"]', "sequence.interactions[1]: unknown interaction 'colour_green'"),
    ('["Holding_Red", "blue"]', '["Holding_Red", "food"]',
     'sequence: Holding_Red approaches food, but the layout has no food disc'),
    ('["Holding_Red", "blue"]', '["Holding_Red", "red"]',
     'sequence: Holding_Red approaches red while holding a red disc'),
    ('  ["Holding_Blue", "drop"],\n', '', 'sequence: the pass stops at Holding_Blue'),
    ('["Carry_Bump_Blue", "colour_blue"],\n  ["Holding_Blue", "drop"]', '["Carry_Bump_Blue", "drop"]',
     'sequence: Holding_Red approaches blue, but a learner cannot learn that'),
    ('["Holding_Red", "blue"]', '["Holding_Red", "blue"], ["Touching_Blue", "red"]',
     'sequence.goals[2]: Touching_Blue -> red is never used in one pass (the pass never enters'),
    ('marker = "blue"', 'marker = "red"', 'completion: no red marker in the layout'),
    ('colour = "blue"\nmarker', 'colour = "red"\nmarker', 'completion: the pass drops a blue disc, '
                                                       'but the rule counts red discs'),
    ('count = 5', 'count = 13', 'completion: 13 discs are to be gathered, but the layout has only 12'),
    ('rule = "near"', 'rule = "heap"', "completion.rule: must be one of ['near', 'chain']"),
    ('max_steps = 30000', 'max_steps = 30000\nn_red = 3', "settings: unknown key(s) ['n_red']"),
    ('max_steps = 30000', 'max_steps = "long"', 'settings.max_steps: max_steps must be an integer'),
])
def test_bad_sequence_files_are_named(tmp_path, old, new, named):
  assert old in FETCH_TEXT
  path, load = _load(tmp_path, FETCH_TEXT.replace(old, new, 1))
  with pytest.raises(ValueError) as e:
    load()
  assert str(e.value).startswith(f'{path}: ')
  assert named in str(e.value)


def test_the_settings_of_the_layout_reach_the_scene(tmp_path):
  # What the body feels and how it sees are Settings fields the sequence's own layout
  # must carry, not drop.
  # The file's fields go over its preset.
  text = FETCH_TEXT.replace('preset = "earlier-vision"', 'preset = "earlier-vision"\n'
                            'closest = "whole-field"\nocclusion = true\n'
                            'felt_walls = "immovable"', 1)
  assert text != FETCH_TEXT
  _, load = _load(tmp_path, text)
  lay = load().layout(2)
  assert (lay.closest, lay.occlusion, lay.felt_walls) == ('whole-field', True, 'immovable')
  # fetch keeps the vision and exploration its table was measured with.
  shipped = sequence_spec.load(FETCH)
  default = shipped.layout(2)
  assert (default.closest, default.occlusion, default.felt_walls) == ('each-half', False,
                                                                       'reach')
  assert (shipped.settings.exploration, shipped.settings.noise_centred) == ('turns', False)
  assert shipped.preset == 'earlier-vision'


def test_malformed_toml_is_named(tmp_path):
  path, load = _load(tmp_path, FETCH_TEXT.replace('count = 5', 'count = = 5'))
  with pytest.raises(ValueError, match=f'{path}: not valid TOML'):
    load()


def test_a_pass_that_loops_is_refused():
  loop = brain.GoalSequence(goals=(('Null', 'red'), ('Holding_Red', 'blue'),
                                   ('Holding_Blue', 'red')),
                            interactions=(('Touching_Red', 'pick_up'),
                                          ('Carry_Bump_Blue', 'colour_blue'),
                                          ('Carry_Bump_Red', 'colour_red')))
  with pytest.raises(observed_pass.PassError, match='comes back to Holding_Red'):
    observed_pass.trace(loop, {'red', 'blue'}, {'red'})


def test_the_command_fails_before_simulating(tmp_path, capsys):
  path, _ = _load(tmp_path, FETCH_TEXT.replace('colour = "red"\ncount', 'colour = "mauve"\ncount'))
  with pytest.raises(SystemExit) as e:
    imitate.parse_args([path])
  assert e.value.code == 2
  assert f"{path}: group[1].colour: 'mauve' is not in the palette" in capsys.readouterr().err
  with pytest.raises(SystemExit):
    imitate.parse_args([str(tmp_path / 'none.toml')])
  assert 'no such sequence file' in capsys.readouterr().err


# ---- in the physical world -----------------------------------------------------------

def test_a_new_sequence_is_learned_from_one_pass(seeds):
  """In every one of 2 seeds (conftest's `seeds`) the learner learns the fetch sequence's
  networks from the teacher's first pass."""
  spec = sequence_spec.load(FETCH)
  for seed in seeds(2):
    run = experiment.Run('C', seed, spec.settings, imitation.Construction(spec))
    while run.phase is not protocol.Phase.BUILD and run.step_count < 3000:
      run.step()
    assert run.phase is protocol.Phase.BUILD, f'seed {seed}: the learner never stopped observing'
    assert run.protocol.demonstrations == 1 and run.protocol.figure7_first_pass
    assert int(run.learner.learner.consumed.sum()) == 3      # the pass's three events
    per_goal, interaction = experiment.canonical_networks(run.learner)
    assert per_goal == [(('Carry_Bump_Blue',), ('blue',)), (('Holding_Red',), ('blue',)),
                        (('Null',), ('red',))]
    assert ('Carry_Bump_Blue', 'Colour_Blue') in interaction


def test_the_wall_file_runs_as_the_wall():
  spec = sequence_spec.load(WALL)
  settings = dataclasses.replace(spec.settings, max_steps=1500)
  mine = experiment.Run('B', 3, settings, imitation.Construction(spec))
  wall = experiment.Run('B', 3, settings)
  mine.run(), wall.run()
  assert np.array_equal(mine.world.positions(mine.env.physics),
                        wall.world.positions(wall.env.physics))
  assert mine.learner.networks.describe() == wall.learner.networks.describe()


def test_the_command_runs_and_writes_json(tmp_path, capsys):
  path = tmp_path / 'r.json'
  doc = imitate.main([FETCH, '--case', 'B', '--max-steps', '2500', '--quiet', '--workers',
                      '1', '--json', str(path)])
  out = capsys.readouterr().out
  assert 'Interaction Carry_Bump_Blue -> Colour_Blue' in out
  assert "case B: the learner's networks equal the predicted ones after the first pass in 1 of 1" in out
  saved = json.loads(path.read_text())
  assert saved['spec'] == imitate.spec_path(FETCH) and not os.path.isabs(saved['spec'])
  assert saved['cases']['B']['as_predicted'] == 1 == doc['cases']['B']['as_predicted']
  run, = saved['cases']['B']['runs_detail']
  assert run['complete'] == (run['steps'] is not None)


def test_check_runs_nothing(capsys):
  assert imitate.main([FETCH, '--check']) is None
  assert 'g2: Sequence Holding_Red -> g2; Value g2 <-> blue sensors' in capsys.readouterr().out


def test_one_generation_of_the_chain_teaches_the_next():
  spec = sequence_spec.load(FETCH)
  settings = dataclasses.replace(spec.settings, max_steps=4000)
  runs, at_start = [], []

  def watch(k, run):
    runs.append(run)
    at_start.append({name: getattr(run.teacher.networks, name).weights.copy()
                     for name in generations.NETWORKS})
  first, second = generations.chain(imitation.Construction(spec), 4, 2, settings, watch)
  assert first.complete and first.as_predicted_first_pass
  teacher = runs[1].teacher
  # No hand-set networks: the teacher is generation 1's learner, its weights as learned.
  assert not any(g.startswith('Approach_') for g in teacher.nodes.goals)
  for name in generations.NETWORKS:
    assert np.array_equal(at_start[1][name], getattr(runs[0].learner.networks, name).weights)
  # It goes on learning as it demonstrates (the default teacher mode): its Policy moved.
  assert teacher.mode == 'imitate' and teacher.index == experiment.TEACHER
  assert not np.array_equal(teacher.networks.policy.weights, at_start[1]['policy'])
  assert second.as_predicted_first_pass, 'generation 2 did not learn the sequence intact'


def test_a_frozen_teacher_keeps_its_weights():
  spec = sequence_spec.load(FETCH)
  settings = dataclasses.replace(spec.settings, max_steps=1500)
  runs = []
  generations.chain(imitation.Construction(spec), 4, 2, settings,
                    lambda k, run: runs.append(run), teacher_mode='frozen')
  teacher = runs[1].teacher
  assert teacher.mode == 'perform'
  assert np.array_equal(teacher.networks.policy.weights,
                        runs[0].learner.networks.policy.weights)


def test_bad_teacher_mode_is_refused_before_running(capsys):
  with pytest.raises(ValueError, match="unknown teacher mode 'sleepy'"):
    generations.chain(None, 0, 2, None, teacher_mode='sleepy')
  with pytest.raises(SystemExit):
    imitate.parse_args([FETCH, '--teacher-mode', 'frozen'])
  assert '--teacher-mode applies to chains of learners' in capsys.readouterr().err
