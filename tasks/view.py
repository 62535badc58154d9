"""Watch a DiscoTech task in the dm_control viewer, its agents driven by brains.

    python -m tasks.view                          # the wall, a teacher and a learner
    python -m tasks.view forage --policy random --seed 3

Needs an X display (the viewer is a GLFW window; ``pip install -e '.[viewer]'``). The
viewer starts running (space pauses it, backspace restarts the episode). Policies:
``teacher``: every agent a hand-set teacher of the wall sequence; ``learner``: agent 0 a
teacher, every other agent a learner watching it (a lone agent: a learner imitating, from
nothing learned); ``random``: uniform random motion, triggers at random. Every random
choice comes from ``--seed``.
"""

import argparse
import os
import sys

import vimaxson_mj  # noqa: F401  (leaves GLFW to the viewer when a display is set)

import numpy as np

from vimaxson_mj import brain
from vimaxson_mj.environments import suite
from tasks import wall as wall_cli

POLICIES = ('teacher', 'learner', 'random')
#: A random policy's chance of pulling each trigger at a step.
TRIGGER_RATE = 0.05


def build_parser():
  """The command line of the viewer."""
  p = argparse.ArgumentParser(prog='python -m tasks.view', description=__doc__.split('\n\n')[0])
  p.add_argument('task', nargs='?', default='wall',
                 choices=[t for _, t in suite.ALL_TASKS], help='the task (default: wall)')
  p.add_argument('--policy', default='learner', choices=POLICIES,
                 help='what drives the agents (default: learner)')
  p.add_argument('--seed', type=wall_cli._positive('--seed', 0), default=0,
                 help='seed of the scene and the brains')
  p.add_argument('--print-every', type=wall_cli._positive('--print-every', 0), default=0, metavar='K',
                 help='print the step count and rewards every K control steps (0: never)')
  return p


def make_brains(policy, vocabulary, rng):
  """Per-agent callables observation -> action for `policy` ('random' draws from `rng`)."""
  n = vocabulary.n_agents
  rngs = rng.spawn(n)
  if policy == 'random':
    return [_random_brain(vocabulary, r) for r in rngs]
  teacher = lambda a: brain.make_teacher(brain.WALL_SEQUENCE, vocabulary, rngs[a], index=a)
  if policy == 'teacher':
    return [teacher(a).act for a in range(n)]
  if n == 1:
    return [brain.make_learner(vocabulary, rngs[0], index=0, teacher=None,
                               mode='imitate').act]
  return [teacher(0).act] + [brain.make_learner(vocabulary, rngs[a], index=a, teacher=0).act
                             for a in range(1, n)]


def _random_brain(vocabulary, rng):
  """Uniform random motion, each trigger pulled with probability TRIGGER_RATE."""
  n_motion = 3

  def act(observation):
    del observation
    motion = rng.uniform(0.0, 4.0, n_motion)
    return np.r_[motion, rng.random(len(vocabulary.actions) - n_motion) < TRIGGER_RATE]
  return act


class Policy:
  """The viewer's policy: every agent's brain, rebuilt from the seed at each episode."""

  def __init__(self, env, policy, seed, print_every=0):
    self._task, self._policy, self._seed = env.task, policy, seed
    self._print_every = print_every
    self.steps = 0
    self.reset()

  def reset(self):
    """New brains for a new episode (the viewer calls this when it restarts)."""
    rng = np.random.default_rng(self._seed)
    self._brains = make_brains(self._policy, self._task.layout.vocabulary, rng)

  def __call__(self, timestep):
    if timestep.first():
      self.reset()
    elif self._print_every and self.steps % self._print_every == 0:
      print(f'step {self.steps}: reward {np.asarray(timestep.reward).tolist()}', flush=True)
    observations = self._task.per_agent(timestep.observation)
    self.steps += 1
    return self._task.in_form(b(o) for b, o in zip(self._brains, observations))


def display_problem(environ=None):
  """Why the viewer cannot open a window here (one line), or None: GLFW needs an X or
  Wayland display."""
  environ = os.environ if environ is None else environ
  if not (environ.get('DISPLAY') or environ.get('WAYLAND_DISPLAY')):
    return ('python -m tasks.view needs a display (a GLFW window): DISPLAY is not set; run '
            'it in a desktop session, over ssh -X, or under xvfb-run')
  return None


def main(argv=None):
  """Opens the viewer on the task; returns when its window is closed."""
  parser = build_parser()
  args = parser.parse_args(argv)
  problem = display_problem()
  if problem:
    parser.exit(2, f'error: {problem}\n')
  try:
    from dm_control.viewer import application   # imports GLFW: only when viewing
  except Exception as e:  # noqa: BLE001 - GLFW missing or unable to start: one line
    parser.exit(2, f'error: the viewer cannot start ({type(e).__name__}: {e}); '
                   "install it with pip install -e '.[viewer]'\n")

  env = suite.load('discotech', args.task, task_kwargs={'random': args.seed})
  policy = Policy(env, args.policy, args.seed, args.print_every)
  try:
    app = application.Application(title=f'vimaxson {args.task} ({args.policy})')
  except Exception as e:  # noqa: BLE001 - no window (the display refused GLFW): one line
    parser.exit(1, f'error: the viewer cannot open a window on display '
                   f'{os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")!r} '
                   f'({type(e).__name__}: {str(e).splitlines()[0] if str(e) else ""})\n')
  app._pause_subject.toggle()  # pylint: disable=protected-access  (start running)
  app.launch(environment_loader=env, policy=policy)
  return 0


if __name__ == '__main__':
  sys.exit(main())
