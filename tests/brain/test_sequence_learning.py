"""Goal-sequence learning from one observed pass (Algorithm 1, docs/model.md)."""

import numpy as np

import streams
from vimaxson_mj import contract
from vimaxson_mj import vocabulary
from vimaxson_mj import brain

V = vocabulary.Vocabulary()
V3 = vocabulary.Vocabulary(n_agents=3)
WALL_TABLE = (                      # event, Sequence row, Interaction, Value colour
    ('pick_up', 'Null', ('Touching_Red', 'Pick_Up'), 'red'),
    ('colour_brown', 'Holding_Red', ('Carry_Bump_Brown', 'Colour_Brown'), 'brown'),
    ('colour_green', 'Holding_Brown', ('Carry_Bump_Green', 'Colour_Green'), 'green'),
    ('drop', 'Carry_Bump_Green', ('Holding_Green', 'Drop'), 'green'),
)


def feed(learner, frames):
  """Feeds observation frames to `learner`; returns the learning goal before each event."""
  fallen = []
  row = contract.agent_row(learner.vocabulary.n_agents, learner.index, learner.teacher)
  for obs in frames:
    goal = learner.state_summary()['learning_goal']
    learner.act(obs)
    if obs['events'][row].any() and learner.state_summary()['learning_goal'] != goal:
      fallen.append(goal)
  return fallen


def assert_wall_table(learner, goals, initial_policy):
  """The learner's networks are exactly the Figure 7 table, with the given goal names."""
  n = learner.networks
  assert sorted(n.sequence.nonzero()) == sorted(
      (row, g, 1.0) for (_, row, _, _), g in zip(WALL_TABLE, goals))
  assert sorted(n.interaction.nonzero()) == sorted(
      inter + (1.0,) for _, _, inter, _ in WALL_TABLE)
  expected_value = sorted(
      (g, f'R_{code}', 1.0) for (*_, colour), g in zip(WALL_TABLE, goals)
      for code in V.vision_codes[V.vision_slice(colour)])
  assert sorted(n.value.nonzero()) == expected_value
  np.testing.assert_array_equal(n.policy.weights, initial_policy)


def test_one_scripted_wall_pass_gives_exactly_the_table():
  learner = brain.make_learner(V, np.random.default_rng(3))
  policy = learner.networks.policy.weights.copy()
  goals = feed(learner, streams.wall_stream(V))
  assert len(goals) == 4 and len(set(goals)) == 4
  assert_wall_table(learner, goals, policy)
  # including the paper's "unexpected" weight
  assert learner.networks.sequence.table.get('Carry_Bump_Green', goals[3]) == 1.0


def test_teacher_built_from_wall_data_performs_the_pass_and_teaches_it():
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, V, np.random.default_rng(0))
  learner = brain.make_learner(V, np.random.default_rng(1))
  policy = learner.networks.policy.weights.copy()
  world = streams.SymbolicWorld(V, teacher)
  seen, goals = [], []
  while not any(e[0] == 'drop' for e in seen):
    goals += feed(learner, [world.learner_observation()])
    seen += world.step()
    assert len(seen) <= 4
  goals += feed(learner, [world.learner_observation()])
  assert seen == [('pick_up', 'red'), ('colour_brown', 'brown'), ('colour_green', 'green'),
                  ('drop', 'green')]
  assert_wall_table(learner, goals, policy)


def test_teacher_networks_are_the_sequence_data():
  teacher = brain.make_teacher(brain.WALL_SEQUENCE, V, np.random.default_rng(0))
  n = teacher.networks
  assert sorted(n.sequence.nonzero()) == sorted([
      ('Null', 'Approach_Red', 1.0), ('Holding_Red', 'Approach_Brown', 1.0),
      ('Holding_Brown', 'Approach_Green', 1.0)])
  assert sorted(n.interaction.nonzero()) == sorted(
      inter + (1.0,) for _, _, inter, _ in WALL_TABLE)
  assert n.value.valued_types('Approach_Brown') == ('brown',)
  assert teacher.mode == 'perform'


def canonical(learner):
  """The learned networks up to the names of the un-used goal nodes."""
  n = learner.networks
  goals = {g for _, g, _ in n.sequence.nonzero()} | {g for g, _, _ in n.value.nonzero()}
  per_goal = frozenset(
      (tuple(sorted(r for r, gg, _ in n.sequence.nonzero() if gg == g)),
       n.value.valued_types(g),
       tuple(sorted(w for r, gg, w in n.sequence.nonzero() if gg == g)))
      for g in goals)
  return per_goal, frozenset(n.interaction.nonzero()), len(goals)


def unrelated(n_frames=4):
  """Frames with the teacher out of view while agent 2 picks up and colours a blue disc."""
  frames = []
  for k in range(n_frames):
    obs = streams.frame(V3, 1, 0, visible=False)
    row = contract.agent_row(3, 1, 2)
    obs['others_visible'][row] = 1.0
    obs['others_holding'][row, V3.sense_type_index('blue')] = 1.0
    if k % 2:
      obs['events'][row, V3.interactions.index('pick_up'), V3.sense_type_index('blue')] = 1.0
      obs['events'][row, V3.interactions.index('colour_red'), V3.sense_type_index('red')] = 1.0
    frames.append(obs)
  return frames


def test_any_order_learning_gives_the_same_networks():
  in_order = brain.make_learner(V3, np.random.default_rng(5))
  feed(in_order, streams.wall_stream(V3))
  parts = streams.wall_pass(V3)
  for order in ((3, 1, 0, 2), (2, 3, 1, 0), (1, 0, 3, 2)):
    learner = brain.make_learner(V3, np.random.default_rng(11))
    frames = unrelated()
    for k in order:
      frames += parts[k] + unrelated()
    feed(learner, frames)
    assert canonical(learner) == canonical(in_order), order
  assert canonical(in_order)[2] == 4


def test_an_event_without_its_preceding_state_change_is_not_learned():
  learner = brain.make_learner(V, np.random.default_rng(0))
  goal = learner.state_summary()['learning_goal']
  part4 = streams.wall_pass(V)[3]
  feed(learner, part4[1:])                       # the colour-green event after a blank
  feed(learner, [streams.frame(V, 1, 0, visible=False)] + part4[2:])
  n = learner.networks
  assert not n.sequence.weights.any() and not n.interaction.weights.any()
  assert not n.value.weights.any()
  assert learner.state_summary()['learning_goal'] == goal


def test_other_agents_events_are_not_learned_as_the_teachers():
  learner = brain.make_learner(V3, np.random.default_rng(0))
  feed(learner, unrelated(10))
  n = learner.networks
  assert not (n.sequence.weights.any() or n.interaction.weights.any() or n.value.weights.any())


OTHER = brain.GoalSequence(
    goals=(('Null', 'yellow'), ('Holding_Yellow', 'blue')),
    interactions=(('Touching_Yellow', 'pick_up'), ('Carry_Bump_Blue', 'colour_blue'),
                  ('Holding_Blue', 'drop')))


def test_a_teacher_for_another_sequence_is_built_from_data_and_taught_in_one_pass():
  v = vocabulary.Vocabulary(palette=('yellow', 'blue', 'orange'))
  teacher = brain.make_teacher(OTHER, v, np.random.default_rng(0))
  learner = brain.make_learner(v, np.random.default_rng(2))
  world = streams.SymbolicWorld(v, teacher)
  seen, goals = [], []
  while not any(e[0] == 'drop' for e in seen):
    goals += feed(learner, [world.learner_observation()])
    seen += world.step()
    assert len(seen) <= 3
  goals += feed(learner, [world.learner_observation()])
  assert seen == [('pick_up', 'yellow'), ('colour_blue', 'blue'), ('drop', 'blue')]
  n = learner.networks
  assert sorted(n.sequence.nonzero()) == sorted([
      ('Null', goals[0], 1.0), ('Holding_Yellow', goals[1], 1.0),
      ('Carry_Bump_Blue', goals[2], 1.0)])
  assert sorted(n.interaction.nonzero()) == sorted([
      ('Touching_Yellow', 'Pick_Up', 1.0), ('Carry_Bump_Blue', 'Colour_Blue', 1.0),
      ('Holding_Blue', 'Drop', 1.0)])
  assert [n.value.valued_types(g) for g in goals] == [('yellow',), ('blue',), ('blue',)]


def test_a_food_sequence_uses_eat():
  seq = brain.GoalSequence(goals=(('Null', 'food'),), interactions=(('Touching_Food', 'eat'),))
  teacher = brain.make_teacher(seq, V, np.random.default_rng(0))
  learner = brain.make_learner(V, np.random.default_rng(2))
  world = streams.SymbolicWorld(V, teacher)
  seen, goals = [], []
  for _ in range(6):
    goals += feed(learner, [world.learner_observation()])
    seen += world.step()
  assert seen[0] == ('eat', 'food')
  n = learner.networks
  assert ('Touching_Food', 'Eat', 1.0) in n.interaction.nonzero()
  assert ('Null', goals[0], 1.0) in n.sequence.nonzero()
  assert n.value.valued_types(goals[0]) == ('food',)


def test_bad_sequences_are_rejected_with_the_name():
  import pytest
  bad = brain.GoalSequence(goals=(('Holding_Purple', 'red'),), interactions=())
  with pytest.raises(ValueError, match='Holding_Purple'):
    brain.make_teacher(bad, V, np.random.default_rng(0))
  bad = brain.GoalSequence(goals=(), interactions=(('Null', 'juggle'),))
  with pytest.raises(ValueError, match='juggle'):
    brain.make_teacher(bad, V, np.random.default_rng(0))
  with pytest.raises(ValueError, match='two goals'):
    brain.GoalSequence(goals=(('Null', 'red'), ('Null', 'green')), interactions=())


def judging_learner(seed):
  """A learner that judges its own observation (known steps, `seen_enough`)."""
  return brain.make_learner(V, np.random.default_rng(seed),
                            params=brain.agent.Params(judges_observation=True))


def test_a_judging_learner_pieces_the_pass_together_and_ends_observation_itself():
  parts = streams.wall_pass(V)
  null = [streams.frame(V, 1, 0) for _ in range(3)]
  gap = [streams.frame(V, 1, 0, visible=False)]
  in_order = brain.make_learner(V, np.random.default_rng(5))
  feed(in_order, streams.wall_stream(V))
  learner = judging_learner(7)
  feed(learner, null + parts[0] + gap + parts[3] + null)      # colour brown, green missed
  assert learner.mode == 'observe' and len(learner.learner.steps) == 2
  second = parts[0] + parts[1] + parts[2] + parts[3][2:] + null
  modes = []
  for obs in second:
    feed(learner, [obs])
    modes.append(learner.mode)
  # Yes at the drop: the brown and green steps now link the pass, and the first pass
  # showed Null after the drop.
  assert modes.index('imitate') == len(second) - len(null) - 1
  assert canonical(learner) == canonical(in_order)           # known steps not learned twice


def test_a_change_only_an_unseen_event_explains_breaks_the_chain():
  # The teacher stays in view but its drop is not seen: Holding_Green -> Touching_Green
  # with no event. The learner must not conclude that the pass has ended.
  parts = streams.wall_pass(V)
  null = [streams.frame(V, 1, 0) for _ in range(3)]
  unseen_drop = [streams.frame(V, 1, 0, touching=('green',))]
  learner = judging_learner(7)
  feed(learner, null + parts[0] + parts[1] + parts[2] + unseen_drop + null)
  assert learner.mode == 'observe' and len(learner.learner.steps) == 3
  assert not brain.seen_enough.takes_an_interaction(('not', 'green'), ('is', 'red'))
  assert brain.seen_enough.takes_an_interaction(('is', 'red'), ('is', 'brown'))
