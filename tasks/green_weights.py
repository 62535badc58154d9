"""What a learner alone (case C) ends with for approaching green: its 12 Policy weights.

Run: python -m tasks.green_weights [--seed 0] [--runs 10] [--preset earlier-learning]
     [--set FIELD=VALUE ...]

For each seed, runs case C to its end and prints the learner's Policy weights from the
green sensors through the goal that learned to approach green (Figure 8's order), the
crossed distance weights (GDR->TL, GDL->TR: a disc on one side driving the other turn)
and the mean signed offset of the learner's drops from the end-to-end line (agent
diameters). A diagnostic of the replication report's Figure 10 row (docs/replication.md).
"""

import numpy as np

from tasks import diagnostics
from vimaxson_mj.experiments import wall as experiment

#: Figure 8's order of the 12 weights (sensor -> output).
NAMES = [f'G{s}->{o}' for o in ('TL', 'MF', 'TR') for s in ('AL', 'DL', 'AR', 'DR')]


def green_weights(seed, settings):
  """(steps or None, the 12 weights, mean signed drop offset) of case C at `seed`."""
  run = experiment.Run('C', seed, settings)
  result = run.run()
  goal = experiment.goal_valuing(run.learner, 'green')
  weights = np.asarray(run.learner.figure8(goal, 'green'))
  offsets = [d[3] for d in result.drops if d[1] == experiment.LEARNER]
  return result.steps, weights, float(np.mean(offsets)) if offsets else float('nan')


def main(argv=None):
  """Parses the flags, runs the seeds one after the other, prints one line each."""
  args, settings = diagnostics.parse(
      diagnostics.parser('python -m tasks.green_weights', __doc__), argv)
  print('seed steps ' + ' '.join(NAMES) + ' drop-offset')
  for seed in range(args.seed, args.seed + args.runs):
    steps, w, offset = green_weights(seed, settings)
    print(seed, steps, ' '.join(f'{x:+.2f}' for x in w), f'{offset:+.2f}', flush=True)


if __name__ == '__main__':
  main()
