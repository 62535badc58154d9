"""The experiment's video: top-down frames of runs with name tags, the networks panel
and a status box, written to one mp4 (``python -m tasks.wall --render``)."""

import numpy as np

from vimaxson_mj import experiment

VIDEO_SIZE = 480
PANEL_WIDTH = 320
STATUS_HEIGHT = 84


class Recorder:
  """Renders every k-th control step of runs, with an overlay, into one mp4."""

  def __init__(self, path, every, lines=None):
    """`lines(run)`: the status box's text (default: the wall run's `overlay_lines`)."""
    from vimaxson_mj import render
    self._render = render
    self.writer = render.VideoWriter(path, fps=25)
    self.every = every
    self._lines = lines or overlay_lines
    self._renderer = None
    self._panel_key, self._panel = None, None

  def watch(self, run):
    """Starts recording `run` (a new renderer for its physics)."""
    if self._renderer is not None:
      self._renderer.close()
    self._renderer = self._render.Renderer(run.env.physics, VIDEO_SIZE, VIDEO_SIZE)
    self.frame(run)

  def __call__(self, run):
    """The on_step hook: a frame every `every` steps and at the end."""
    if run.step_count % self.every == 0 or run.done:
      self.frame(run)

  def frame(self, run):
    """Renders and writes one annotated frame of `run`."""
    from vimaxson_mj import overlay
    from vimaxson_mj import plots
    physics = run.env.physics
    image = self._renderer.render(physics)
    world = run.world
    names = ['teacher', 'learner']
    xy = world.positions(physics)[world.n_discs:]
    for a, (col, row) in enumerate(self._renderer.pixels(physics, xy)):
      if world.active[a]:
        image = overlay.label(image, names[a], (int(col), int(row) - 16))
    brain = run.learner or run.teacher
    net = brain.networks
    key = (run.learner is not None, tuple(net.sequence.nonzero()),
           tuple(net.interaction.nonzero()))
    if key != self._panel_key:         # the networks change a few times a run
      self._panel_key, self._panel = key, plots.network_panel(
          net.sequence.nonzero(), net.interaction.nonzero(), PANEL_WIDTH,
          VIDEO_SIZE - STATUS_HEIGHT,
          title='Learner networks' if run.learner else 'Teacher networks')
    panel = self._panel
    status = np.full((STATUS_HEIGHT, PANEL_WIDTH, 3), 255, np.uint8)
    status = overlay.text_block(status, self._lines(run), xy=(4, 4), size=12,
                                colour=(255, 255, 255), background=(40, 40, 60, 255))
    self.writer.add(overlay.hstack_panel(image, np.concatenate([panel, status])))

  def close(self, keep=True):
    """Finishes the video (renamed to its path; with `keep` false, removed)."""
    if self._renderer is not None:
      self._renderer.close()
    self.writer.close(keep)


def overlay_lines(run):
  """The overlay text: case, step, wall, and each agent's state and goal."""
  goal = ('complete' if run.task.complete else 'open') if run.settings.wall_length is None \
      else f'of {run.settings.wall_length}'
  return [f'case {run.case}  seed {run.seed}  step {run.step_count}',
          f'wall {len(run.task.wall)} discs ({goal})'] + agent_lines(run)


def agent_lines(run):
  """The overlay lines of the teacher's and the learner's state and goal."""
  lines = []
  t = run.teacher.state_summary()
  if run.world.active[experiment.TEACHER]:
    lines.append(f'teacher: {t["own_detection"]} -> {t["goal"] or "wander"}')
  else:
    lines.append('teacher: removed')
  if run.learner is not None:
    s = run.learner.state_summary()
    if s['mode'] == 'observe':
      lines.append(f'learner: observing (pass {run.protocol.demonstrations + 1}), '
                   f'goal {s["learning_goal"]}')
    else:
      lines.append(f'learner: {s["own_detection"]} -> {s["goal"] or "wander"}')
  return lines
