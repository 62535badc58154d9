"""Figures 8-9 in the kinematic test world: one learner's run and the 20-seed measurement.

``learn`` runs a fresh learner whose goal g1 values brown (on in Null) and returns its 12
Figure 8 weights at marks of *learning time*: steps on which brown was in view (the goal
is always active). ``measure`` summarises many seeds for one exploration rule, under the
brain's earlier learning (`MEASURED_WITH`, what the tests assert) or today's defaults; run

    python tests/brain/figures89.py [n_seeds [first_seed]] [--json PATH]

to print a row per learning and rule (seeds 0-19, a few minutes); --json writes the
record the model page's table is made from (results/current/brain/figures89.json).
"""

import argparse
import json
import pathlib
import sys
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2]))

import kinematic  # noqa: E402
from vimaxson_mj import brain  # noqa: E402
from vimaxson_mj import vocabulary  # noqa: E402

V = vocabulary.Vocabulary(n_agents=1)
TL_ANGLE, TR_ANGLE = 0, 10          # Figure 8: BAL->TL, BAR->TR
ANGLE_TURN = (TL_ANGLE, TR_ANGLE)
DISTANCE_TURN = (1, 11)             # BDL->TL, BDR->TR (same order: left, right)
MOVE_FORWARD = slice(4, 8)          # BAL, BDL, BAR, BDR -> MF
MARKS = (250, 1800)
#: The rules measured: brain.Params' exploration rules, and 'all' with centred noise.
EXPLORATIONS = ('all', 'all-centred', 'turns', 'none')


#: The brain's learning these figures were measured with (the brain's defaults before the
#: model's became them): uncentred noise, one-sided learning, each turn clipped.
MEASURED_WITH = dict(noise_centred=False, bilateral=False, turn_saturation='clip')


#: The learnings measured: the brain's earlier defaults (MEASURED_WITH) and today's.
LEARNINGS = {'earlier': MEASURED_WITH, 'default': {}}


def params_for(exploration, learning='earlier'):
  """brain.Params of a rule of EXPLORATIONS ('all': uncentred noise on all three outputs;
  'all-centred': centred), with the learning of LEARNINGS[learning] ('turns' and 'none'
  keep that learning's noise centring)."""
  base = dict(LEARNINGS[learning])
  if exploration in ('all', 'all-centred'):
    base['noise_centred'] = exploration == 'all-centred'
    return brain.Params(exploration='all', **base)
  return brain.Params(exploration=exploration, **base)


def brown_learner(seed, exploration='all', learning='earlier'):
  """A fresh learner (random Policy < 0.1) whose goal g1 values brown and is on in Null."""
  params = params_for(exploration, learning)
  learner = brain.make_learner(V, np.random.default_rng(seed), index=0, teacher=None,
                               mode='imitate', params=params)
  learner.networks.sequence.table.set('Null', 'g1', 1.0)
  learner.networks.value.set_type('g1', 'brown', 1.0)
  return learner


def learn(seed, marks=MARKS, exploration='all', learning='earlier'):
  """(start weights, {mark: weights}, touches) of one learner's run of max(marks) steps."""
  learner = brown_learner(seed, exploration, learning)
  world = kinematic.KinematicWorld(V, np.random.default_rng(seed + 100), spawn=(50, 200))
  start = learner.figure8('g1')
  seen, out = 0, {}
  for _ in range(20000):
    visible = world.sees('brown')
    world.step(learner.act(world.observation()))
    if visible:
      seen += 1
      if seen in marks:
        out[seen] = learner.figure8('g1')
        if seen == max(marks):
          return start, out, world.touches
  raise AssertionError(f'seed {seed}: brown was seen on only {seen} of 20000 steps')


def angle_first(early):
  """True when BAL->TL and BAR->TR are the two largest of the 12 weights."""
  return set(np.argsort(early)[-2:]) == {TL_ANGLE, TR_ANGLE}


def measure(seeds, exploration, learning='earlier'):
  """Dict of the Figures 8-9 figures over `seeds` for one exploration rule (`summarise`)."""
  return summarise([learn(s, exploration=exploration, learning=learning) for s in seeds],
                   exploration)


def summarise(runs, exploration='all'):
  """Figures of `learn` runs: angle_first_250 (seeds where BAL->TL, BAR->TR are the two
  largest at 250), largest_is_angle_250, both_angle_above_0.5_250, dist_below_angle_250
  (of 2 x seeds sides: the distance weight below the same side's angle weight at 250),
  the distance weights' median and min at 1800, dist_both_above_0.9 (seeds),
  mf_max_rise (largest rise of a Move_Forward weight), mf_above_0.5 (seeds with a
  Move_Forward weight above 0.5 at 1800), mf_max_1800, touches_median (discs reached)."""
  early = np.array([w[MARKS[0]] for _, w, _ in runs])
  late = np.array([w[MARKS[1]] for _, w, _ in runs])
  start = np.array([s for s, _, _ in runs])
  dist = late[:, list(DISTANCE_TURN)]
  mf_rise = late[:, MOVE_FORWARD] - start[:, MOVE_FORWARD]
  return {
      'exploration': exploration, 'seeds': len(runs),
      'angle_first_250': int(sum(angle_first(e) for e in early)),
      'largest_is_angle_250': int(sum(int(np.argmax(e)) in ANGLE_TURN for e in early)),
      'both_angle_above_0.5_250': int((early[:, list(ANGLE_TURN)].min(axis=1) > 0.5).sum()),
      'dist_below_angle_250': int((early[:, list(DISTANCE_TURN)]
                                   < early[:, list(ANGLE_TURN)]).sum()),
      'bdl_tl_median': float(np.median(dist[:, 0])), 'bdl_tl_min': float(dist[:, 0].min()),
      'bdr_tr_median': float(np.median(dist[:, 1])), 'bdr_tr_min': float(dist[:, 1].min()),
      'dist_both_above_0.9': int((dist.min(axis=1) > 0.9).sum()),
      'mf_max_rise': float(mf_rise.max()),
      'mf_above_0.5': int((late[:, MOVE_FORWARD].max(axis=1) > 0.5).sum()),
      'mf_max_1800': float(late[:, MOVE_FORWARD].max()),
      'touches_median': float(np.median([t for _, _, t in runs])),
  }


def main(argv=None):
  """Prints one row per learning and exploration rule over the seeds; --json: the record."""
  p = argparse.ArgumentParser(prog='python tests/brain/figures89.py',
                              description=__doc__.split('\n')[0])
  p.add_argument('n_seeds', nargs='?', type=int, default=20)
  p.add_argument('first', nargs='?', type=int, default=0)
  p.add_argument('--json', metavar='PATH', help='write the record here')
  args = p.parse_args(argv)
  if args.n_seeds < 2:
    p.error(f'n_seeds must be 2 or more, got {args.n_seeds}')
  from vimaxson_mj.infra import command
  from vimaxson_mj.infra import outputs
  from vimaxson_mj.infra import provenance
  if args.json:
    outputs.check(args.json, '--json')
  stamp = provenance.stamp(command.line('python tests/brain/figures89.py', argv))
  start = time.time()
  seeds = list(range(args.first, args.first + args.n_seeds))
  learnings = {}
  for learning in LEARNINGS:
    for exploration in EXPLORATIONS:
      m = measure(seeds, exploration, learning)
      learnings.setdefault(learning, {})[exploration] = m
      print(f'{learning}: ' + ' '.join(f'{k}={v:.3f}' if isinstance(v, float) else f'{k}={v}'
                                       for k, v in m.items()), flush=True)
  if args.json:
    doc = dict(stamp, seeds=seeds, marks=list(MARKS), learnings=learnings,
               learning_settings={k: dict(v) for k, v in LEARNINGS.items()},
               wall_clock_seconds=round(time.time() - start, 1))
    outputs.write_text(args.json, json.dumps(doc, indent=1) + '\n', what='--json')


if __name__ == '__main__':
  main()
