"""The agent's step: modes, adapter, follow and wander, emotes, inspection."""

import numpy as np
import pytest

import streams
from vimaxson_mj import contract
from vimaxson_mj import vocabulary
from vimaxson_mj import brain
from vimaxson_mj.brain import adapter
from vimaxson_mj.brain.innate import follow

V = vocabulary.Vocabulary()
A = V.action_index


def obs_for(index=1, **arrays):
  """An empty observation of agent `index` with some arrays' entries set (agent rows
  given in agent order, then put in the observer's order as the world does)."""
  obs = contract.to_agent_order(adapter.empty_observation(V, index), index)
  for key, entries in arrays.items():
    for where, value in entries:
      obs[key][where] = value
  return contract.to_observer(obs, index)


def test_action_layout_and_ranges():
  learner = brain.make_learner(V, np.random.default_rng(0), mode='imitate')
  learner.networks.sequence.table.set('Null', 'g1', 1.0)
  obs = obs_for(vision=[(V.vision_slice('red'), 0.5)])
  for _ in range(20):
    act = learner.act(obs)
    assert act.shape == (len(V.actions),)
    assert np.all((act[:3] >= 0) & (act[:3] <= 4))
    assert set(np.unique(act[3:])) <= {0.0, 1.0}


def test_adapter_rejects_bad_observations_by_name():
  learner = brain.make_learner(V, np.random.default_rng(0))
  obs = adapter.empty_observation(V, 1)
  del obs['body']
  with pytest.raises(ValueError, match="'body'"):
    learner.act(obs)
  obs = adapter.empty_observation(V, 1)
  obs['vision'] = np.zeros(10)
  with pytest.raises(ValueError, match=r"'vision'.*\(10,\).*\(36,\)"):
    learner.act(obs)
  with pytest.raises(ValueError, match='dict'):
    learner.act([obs])
  with pytest.raises(ValueError, match='events'):
    learner.act(adapter.empty_observation(vocabulary.Vocabulary(n_agents=3), 1))


def test_bad_construction_is_rejected():
  with pytest.raises(ValueError, match='mode'):
    brain.make_learner(V, np.random.default_rng(0), mode='dream')
  with pytest.raises(ValueError, match='teacher'):
    brain.make_learner(V, np.random.default_rng(0), teacher=None)
  with pytest.raises(ValueError, match='teacher index'):
    brain.make_learner(V, np.random.default_rng(0), teacher=1)
  with pytest.raises(ValueError, match='Generator'):
    brain.make_learner(V, 0)
  with pytest.raises(ValueError, match='at least 8'):
    brain.make_learner(V, np.random.default_rng(0), n_unused=3)


def test_an_agent_with_no_active_goal_wanders():
  learner = brain.make_learner(V, np.random.default_rng(0), mode='imitate')
  headings = []
  for _ in range(50):
    act = learner.act(obs_for(vision=[(V.vision_slice('red'), 0.8)]))
    assert learner.state_summary()['motion'] == 'wander'
    assert learner.state_summary()['goal'] is None
    assert act[A('move_forward')] > 0
    headings.append(act[0] - act[1])
  assert np.std(headings) > 0.1                        # random turns, not a fixed path
  before = learner.networks.policy.weights.copy()
  learner.act(obs_for())
  np.testing.assert_array_equal(learner.networks.policy.weights, before)


def test_a_teacher_wanders_when_its_target_is_out_of_view_and_pursues_it_in_view():
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, V, np.random.default_rng(0))
  teacher.act(obs_for(index=0))
  assert teacher.state_summary()['motion'] == 'wander'
  assert teacher.state_summary()['goal'] == 'Approach_Red'
  red = V.vision_slice('red').start
  act = teacher.act(obs_for(index=0, vision=[(red + 0, 0.5), (red + 1, 0.6)]))  # left
  assert teacher.state_summary()['motion'] == 'policy'
  assert act[A('turn_left')] > act[A('turn_right')] + 1.0


def test_teacher_interactions_follow_its_detection_state():
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, V, np.random.default_rng(0))
  ti = V.sense_type_index
  act = teacher.act(obs_for(index=0, touching=[(ti('red'), 1.0)]))
  assert act[A('pick_up')] == 1.0 and act[3:].sum() == 1.0
  act = teacher.act(obs_for(index=0, holding=[(ti('red'), 1.0)],
                            carry_bump=[(ti('brown'), 1.0)]))
  assert act[A('colour_brown')] == 1.0 and act[3:].sum() == 1.0
  act = teacher.act(obs_for(index=0, holding=[(ti('green'), 1.0)]))
  assert act[A('drop')] == 1.0


def test_follow_the_teacher():
  out = np.zeros(3)
  follow.follow([0.2, 0.7, 0.0, 0.0], out)               # far, on the left
  assert out[0] > 0.5 and out[1] == 0 and out[2] > 0
  follow.follow([0.0, 0.0, 0.9, 0.95], out)              # near, almost ahead, right
  assert out[1] > 0 and out[0] == 0 and out[2] == 0
  follow.follow([0.0, 0.0, 0.0, 0.0], out)               # not in view: look for it
  assert out[0] == 1.0 and out[2] == 0


def test_observing_learner_follows_and_does_not_interact():
  learner = brain.make_learner(V, np.random.default_rng(0))
  a = V.vision_slice('agent').start
  obs = streams.frame(V, 1, 0, touching=('red',))
  obs['vision'][a:a + 2] = [0.3, 0.8]
  obs['touching'][V.sense_type_index('red')] = 1.0       # the learner touches red itself
  act = learner.act(obs)
  assert learner.state_summary()['motion'] == 'follow'
  assert learner.state_summary()['detection'] == 'Touching_Red'   # the teacher's state
  assert act[A('turn_left')] > 0 and not act[3:].any()


def test_imitate_mode_does_not_learn_sequences():
  learner = brain.make_learner(V, np.random.default_rng(0), mode='imitate')
  for obs in streams.wall_stream(V):
    learner.act(obs)
  n = learner.networks
  assert not (n.sequence.weights.any() or n.interaction.weights.any() or n.value.weights.any())


def test_mode_switch_keeps_the_learned_sequence_and_uses_it():
  learner = brain.make_learner(V, np.random.default_rng(0))
  for obs in streams.wall_stream(V):
    learner.act(obs)
  learner.mode = 'imitate'
  assert learner.state_summary()['learning_goal'] is None
  ti = V.sense_type_index
  learner.act(obs_for(touching=[(ti('red'), 1.0)]))
  assert learner.state_summary()['goal'] is None                  # Touching_Red: no goal
  act = learner.act(obs_for(touching=[(ti('red'), 1.0)]))
  assert act[A('pick_up')] == 1.0
  learner.act(obs_for(holding=[(ti('red'), 1.0)]))
  goal = learner.state_summary()['goal']
  assert learner.networks.value.valued_types(goal) == ('brown',)


def test_eating_sets_hunger_value_and_grins():
  learner = brain.make_learner(V, np.random.default_rng(0), mode='imitate')
  food = V.sense_type_index('food')
  learner.act(obs_for(body=[(0, 0.8)]))
  act = learner.act(obs_for(body=[(0, 0.3)],
                            events=[((1, V.interactions.index('eat'), food), 1.0)]))
  assert act[A('grin')] == 1.0 and act[A('grimace')] == 0.0
  assert learner.networks.value.valued_types('Hunger') == ('food',)
  assert learner.networks.value.table.get('Hunger', 'R_FAL') == 1.0
  assert sorted({g for g, _, _ in learner.networks.value.nonzero()}) == ['Hunger']


def test_picking_up_a_sharp_object_sets_negative_pain_value_and_grimaces():
  learner = brain.make_learner(V, np.random.default_rng(0), mode='imitate')
  sharp = V.sense_type_index('sharp')
  learner.act(obs_for())
  act = learner.act(obs_for(body=[(2, 0.6)],
                            events=[((1, V.interactions.index('pick_up'), sharp), 1.0)]))
  assert act[A('grimace')] == 1.0 and act[A('grin')] == 0.0
  assert learner.networks.value.table.get('Pain', 'R_SDR') == -1.0
  # a drive change without an own event is no emote and no learning
  act = learner.act(obs_for(body=[(2, 0.0)]))
  assert act[A('grin')] == 0.0 and learner.networks.value.table.get('Pain', 'R_SDR') == -1.0


def test_vicarious_learning_from_a_seen_grin_and_grimace():
  learner = brain.make_learner(V, np.random.default_rng(0), mode='imitate')
  food, sharp = V.sense_type_index('food'), V.sense_type_index('sharp')
  eat, pick = V.interactions.index('eat'), V.interactions.index('pick_up')
  learner.act(obs_for())
  learner.act(obs_for(events=[((0, eat, food), 1.0)]))             # teacher eats
  assert not learner.networks.value.weights.any()
  learner.act(obs_for(emotes=[((0, 0), 1.0)]))                      # then grins
  assert learner.networks.value.valued_types('Vicarious') == ('food',)
  assert learner.networks.value.table.get('Vicarious', 'R_FDL') == 1.0
  learner.act(obs_for())
  learner.act(obs_for(events=[((0, pick, sharp), 1.0)], emotes=[((0, 1), 1.0)]))
  assert learner.networks.value.table.get('Vicarious', 'R_SAL') == -1.0
  assert learner.networks.value.table.get('Vicarious', 'R_FDL') == 1.0


def test_vicarious_node_drives_the_policy_once_it_values_something():
  learner = brain.make_learner(V, np.random.default_rng(0), mode='imitate')
  learner.act(obs_for(vision=[(V.vision_slice('food'), 0.5)]))
  assert learner.state_summary()['goal'] is None
  learner.networks.value.set_type('Vicarious', 'food', 1.0)
  learner.act(obs_for(vision=[(V.vision_slice('food'), 0.5)]))
  assert learner.state_summary()['goal'] == 'Vicarious'
  assert learner.state_summary()['motion'] == 'policy'


def test_inspection_prints_weights_by_name():
  learner = brain.make_learner(V, np.random.default_rng(0))
  for obs in streams.wall_stream(V):
    learner.act(obs)
  text = learner.networks.describe()
  assert 'Touching_Red -> Pick_Up: +1.000' in text
  assert 'Carry_Bump_Green -> g' in text and 'R_GAL' in text
  goal = learner.networks.sequence.nonzero()[0][1]
  rows = learner.networks.policy.nonzero(goal)
  assert len(rows) == len(V.vision_codes) * 3 and rows[0][:3] == ('RDL', goal, 'Turn_Left')
  assert 'Seen_Pick_Up -> Pick_Up' in learner.networks.interaction_model.describe()
  assert ('Teacher_Null', 'Null', 1.0) in learner.networks.detection_model.nonzero()
  assert dict(learner.networks)['detection'].describe().startswith('Detection (innate)')
  assert set(learner.state_summary()) == {'mode', 'detection', 'own_detection', 'goal',
                                          'learning_goal', 'motion'}


def test_the_brain_imports_no_physics():
  import subprocess
  import sys
  code = ('import sys; import vimaxson_mj.brain; '
          'bad = [m for m in sys.modules if m.split(".")[0] in ("mujoco", "dm_control")]; '
          'assert not bad, bad')
  root = __import__('pathlib').Path(__file__).resolve().parents[2]
  subprocess.run([sys.executable, '-c', code], check=True, cwd=root)


def test_an_urgent_drive_takes_control_from_a_sequence_goal_and_gives_it_back():
  learner = brain.make_learner(V, np.random.default_rng(0), mode='imitate')
  learner.networks.sequence.table.set('Null', 'g1', 1.0)
  red = [(V.vision_slice('red'), 0.5)]
  learner.act(obs_for(body=[(0, 0.59)], vision=red))
  assert learner.state_summary()['goal'] == 'g1'            # below DRIVE_URGENT: building
  learner.act(obs_for(body=[(0, 0.6)], vision=red))
  assert learner.state_summary()['goal'] == 'Hunger'        # at it: the need wins the tie
  learner.act(obs_for(body=[(0, 0.1)], vision=red))
  assert learner.state_summary()['goal'] == 'g1'            # after a meal: building again
  learner.networks.sequence.table.set('Null', 'g1', 0.0)
  learner.act(obs_for(body=[(0, 0.3)], vision=red))
  assert learner.state_summary()['goal'] == 'Hunger'        # nothing else to do


def test_reflexes_eat_and_drink_what_the_body_touches_and_drop_for_an_urgent_need():
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, V, np.random.default_rng(0))
  ti = V.sense_type_index
  act = teacher.act(obs_for(touching=[(ti('food'), 1.0)], body=[(0, 0.3)]))
  assert act[A('eat')] == 1.0 and act[A('drink')] == 0.0
  act = teacher.act(obs_for(touching=[(ti('food'), 1.0)], body=[(0, 0.29)]))
  assert act[A('eat')] == 0.0                                # sated: leaves the food
  act = teacher.act(obs_for(touching=[(ti('water'), 1.0)], holding=[(ti('red'), 1.0)],
                            body=[(1, 0.4)]))
  assert act[A('drink')] == 1.0 and act[A('drop')] == 0.0   # thirsty, not urgent
  act = teacher.act(obs_for(holding=[(ti('red'), 1.0)], body=[(1, 0.7)]))
  assert teacher.state_summary()['goal'] == 'Thirst' and act[A('drop')] == 1.0
  act = teacher.act(obs_for(holding=[(ti('red'), 1.0)], body=[(1, 0.3)]))
  assert teacher.state_summary()['goal'] == 'Approach_Brown' and act[A('drop')] == 0.0
  # Where the sequence gives no goal a weak need is the most active goal, and steers,
  # but it has not taken control: the held disc stays held.
  act = teacher.act(obs_for(carry_bump=[(ti('green'), 1.0)], holding=[(ti('red'), 1.0)],
                            body=[(0, 0.3)]))
  assert teacher.state_summary()['goal'] == 'Hunger' and act[A('drop')] == 0.0
  assert not any(c in ('Eat', 'Drink') for _, c, _ in teacher.networks.interaction.nonzero())


def test_exploration_must_be_a_known_rule():
  for bad in ('turn', 'ALL', None, 2):
    with pytest.raises(ValueError, match=r"exploration.*\['all', 'turns', 'none'\]"):
      brain.Params(exploration=bad)
  params = brain.Params()
  assert params.exploration == 'all'
  params.exploration = 'sideways'           # a later change is caught on the next step
  learner = brain.make_learner(V, np.random.default_rng(0), mode='imitate', params=params)
  learner.networks.sequence.table.set('Null', 'g1', 1.0)
  with pytest.raises(ValueError, match='sideways'):
    learner.act(obs_for(vision=[(V.vision_slice('red'), 0.5)]))


@pytest.mark.parametrize('exploration, noisy', [('all', (0, 1, 2)), ('turns', (0, 1)),
                                                ('none', ())])
def test_exploration_noise_goes_to_the_named_outputs(exploration, noisy):
  from vimaxson_mj.brain import agent as agent_lib
  params = brain.Params(noise=0.5, exploration=exploration, noise_centred=False)
  rng = np.random.default_rng(3)
  draws = np.array([agent_lib.explore(rng, np.zeros(3), params) for _ in range(500)])
  quiet = [k for k in range(3) if k not in noisy]
  assert np.all(draws[:, quiet] == 0.0)
  for k in noisy:
    assert 0.0 < draws[:, k].min() and draws[:, k].max() < 0.5
    assert 0.2 < draws[:, k].mean() < 0.3              # U(0, 0.5) alike on every output
  if not noisy:                                        # no noise draws no random numbers
    assert rng.random() == np.random.default_rng(3).random()


def test_centred_noise_credits_as_uncentred_noise_does_without_the_push():
  """U(-0.5, 0.5) x noise: the same draws shifted by 0.5, so the same output wins the
  credit, and the noise no longer adds on average half of itself to each output."""
  from vimaxson_mj.brain import agent as agent_lib
  out = np.random.default_rng(1).random((400, 3))
  plain = brain.Params(noise=1.0, noise_centred=False)
  centred = brain.Params(noise=1.0, noise_centred=True)
  a = [agent_lib.explore(np.random.default_rng(s), o.copy(), plain) for s, o in enumerate(out)]
  b = [agent_lib.explore(np.random.default_rng(s), o.copy(), centred)
       for s, o in enumerate(out)]
  a, b = np.array(a), np.array(b)
  np.testing.assert_allclose(a - b, 0.5)
  assert np.array_equal(a.argmax(axis=1), b.argmax(axis=1))
  assert abs((b - out).mean()) < 0.05 and abs((a - out).mean() - 0.5) < 0.05
  assert brain.Params().noise_centred                # the model's default: centred


@pytest.mark.parametrize('exploration, credited', [('all', {0, 1, 2}), ('turns', {0, 1})])
def test_any_explored_output_can_win_the_credit(exploration, credited):
  """Which outputs the max-output rule credits: with 'turns' never Move_Forward."""
  learner = brain.make_learner(V, np.random.default_rng(4), mode='imitate',
                               params=brain.Params(exploration=exploration,
                                                   noise_centred=False))
  learner.networks.sequence.table.set('Null', 'g1', 1.0)
  learner.networks.value.set_type('g1', 'red', 1.0)
  # Equal outputs: only the noise decides; uncentred, it never leaves an unexplored
  # output (0.05) on top.
  learner.networks.policy.weights[:] = 0.05
  seen = set()
  for _ in range(60):
    learner.act(obs_for(vision=[(V.vision_slice('red'), 0.5)]))
    seen.add(learner.credit[1])
  assert seen == credited


def test_teacher_explores_all_outputs_by_default():
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, V, np.random.default_rng(0))
  assert teacher.params.exploration == 'all'
  assert teacher.params.noise == 0.05
