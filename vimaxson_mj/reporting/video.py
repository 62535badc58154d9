"""The experiment's video: top-down frames of runs with name tags, the networks panel
and a status box, written to one mp4 (``python -m tasks.wall --render``).

Drawn to be read at a glance: each agent's name tag sits beside it on the side that
covers the least of the agents, discs and rings; the wall's end markers are ringed as in
Figure 10, so they are told apart from laid discs; the networks panel marks, each frame,
the shown agent's active detection node, its goal and the last interaction it
performed; the status box keeps one width.

A `Recorder` sends a copy of each frame's MuJoCo state (the arrays the picture reads),
with the frame's text, to a drawing process, which renders, overlays and encodes it
while the run goes on: the pictures are the ones the run's own process would draw (the
same model, state, camera and overlay code), and on a second core the run no longer
waits for them.
"""

import contextlib
from multiprocessing import connection
import os
import pickle
import queue
import subprocess
import sys
import threading
import traceback

import numpy as np

from vimaxson_mj.infra import outputs

VIDEO_SIZE = 480
PANEL_WIDTH = 320
STATUS_HEIGHT = 84
FPS = 25
AGENT_NAMES = ('teacher', 'learner')
TAG_SIZE = 13
#: An end marker's ring radius in disc radii (as `figures.MARKER_RING`) and its width.
RING = 1.6
RING_WIDTH = 3
#: The networks panel's mark of an active node (RGB) and how strongly it tints.
HIGHLIGHT, HIGHLIGHT_ALPHA = (255, 196, 0), 0.5
#: The model arrays the picture reads that a run may change (a disc painted), sent with
#: each frame.
MODEL_FIELDS = ('geom_rgba', 'geom_size', 'geom_matid', 'geom_group', 'mat_rgba')
#: The data arrays ``mjv_updateScene`` reads for this scene (geoms, bodies, cameras and
#: lights; no contacts, tendons, flexes or skins are drawn), sent with each frame.
DATA_FIELDS = ('qpos', 'mocap_pos', 'mocap_quat', 'xpos', 'xquat', 'xmat', 'xipos',
               'ximat', 'geom_xpos', 'geom_xmat', 'site_xpos', 'site_xmat', 'cam_xpos',
               'cam_xmat', 'light_xpos', 'light_xdir', 'subtree_com')
#: Frames waiting to be sent before the run waits for the drawing process (a frame's
#: message is about 40 kB).
QUEUED_FRAMES = 64


class Recorder:
  """Renders every k-th control step of runs, with an overlay, into one mp4 (drawn by
  a second process, `serve`)."""

  def __init__(self, path, every, lines=None):
    """`lines(run)`: the status box's text (default: the wall run's `overlay_lines`)."""
    from vimaxson_mj.environments import render
    self.path = render.check_video_path(path, FPS)
    self.every = every
    self.frames = 0
    self._lines = lines or overlay_lines
    self._panel_key = None
    self._who = self._names = self._last = None
    self._failure = None
    self._process, self._conn = _start_drawing(self.path)
    self._outbox = queue.Queue(QUEUED_FRAMES)
    self._sender = threading.Thread(target=self._send_all, daemon=True)
    self._sender.start()

  def watch(self, run):
    """Starts recording `run` (a new renderer for its physics)."""
    world = run.world
    markers = np.zeros(world.n_objects, bool)
    markers[:world.n_discs] = world.objects.of_kind('marker')
    self._who = (run.learner or run.teacher).index      # the agent the panel shows
    self._names, self._last = world.vocabulary.interactions, None
    self._post('watch', run.env.physics.model.ptr, np.array(world.radius, float), markers,
               world.n_discs)
    self.frame(run)

  def __call__(self, run):
    """The on_step hook: notes the shown agent's interactions; a frame every `every`
    steps and at the end."""
    for event in run.world.events:
      if event.actor == self._who:
        self._last = self._names[event.interaction]
    if run.step_count % self.every == 0 or run.done:
      self.frame(run)

  def frame(self, run):
    """Sends one annotated frame of `run` to be drawn: its state, tags, panel, text."""
    physics, world = run.env.physics, run.world
    xy = np.array(world.positions(physics))
    self._post('frame', _arrays(physics.model.ptr, MODEL_FIELDS),
               _arrays(physics.data.ptr, DATA_FIELDS), xy, np.array(world.active),
               list(self._lines(run)), self._panel(run), self._marks(run))
    self.frames += 1

  def _marks(self, run):
    """(detection node, goal, interaction) the panel marks: the shown agent's."""
    brain = run.learner or run.teacher
    s = brain.state_summary()
    if s['mode'] == 'observe':         # what it sees the teacher in, the goal it learns
      return s['detection'], s['learning_goal'], self._last
    return s['own_detection'], s['goal'], self._last

  def _panel(self, run):
    """The networks panel's arguments when what it shows changed, else None."""
    brain = run.learner or run.teacher
    net = brain.networks
    sequence, interaction = net.sequence.nonzero(), net.interaction.nonzero()
    key = (run.learner is not None, tuple(sequence), tuple(interaction))
    if key == self._panel_key:         # the networks change a few times a run
      return None
    self._panel_key = key
    return sequence, interaction, 'Learner networks' if run.learner else 'Teacher networks'

  def _post(self, kind, *args):
    """Queues one message for the drawing process; raises if it has failed."""
    self._check()
    self._outbox.put(pickle.dumps((kind,) + args, pickle.HIGHEST_PROTOCOL))

  def _send_all(self):
    """The sending thread: each queued message to the drawing process, in order."""
    while (message := self._outbox.get()) is not None:
      try:
        self._conn.send_bytes(message)
      except OSError as e:             # the drawing process is gone
        self._failure = self._failure or f'the drawing process is gone ({e})'

  def _check(self):
    """Raises OutputError when the drawing process reported a failure."""
    if self._failure is None and self._conn.poll():
      self._failure = _receive(self._conn)[1]
    if self._failure is not None:
      raise outputs.OutputError(f'video {self.path}: {_one_line(self._failure)}')

  def failed(self):
    """Whether the drawing process has reported a failure (the video cannot go on)."""
    return self._failure is not None

  def close(self, keep=True):
    """Finishes the video (renamed to its path; with `keep` false, removed)."""
    if self._process is None:
      return
    if not keep:
      _drain(self._outbox)
    self._outbox.put(pickle.dumps(('close', keep)))
    self._outbox.put(None)
    self._sender.join()
    failure = self._failure
    while True:
      kind, text = _receive(self._conn)
      failure = failure or text
      if kind != 'failed':
        break
    self._process.wait()
    self._conn.close()
    self._process = None
    if keep and failure is not None:
      failure = _one_line(failure)
      raise outputs.OutputError(failure if failure.startswith('video ')
                                else f'video {self.path} not written: {failure}')


def _one_line(text):
  """The last non-empty line of `text` (a traceback's says what was raised)."""
  lines = [line for line in text.splitlines() if line.strip()]
  return lines[-1].strip() if lines else text


def _arrays(struct, fields):
  """Copies of the arrays `fields` of a MuJoCo model or data `struct`."""
  return [np.array(getattr(struct, name)) for name in fields]


def _start_drawing(path):
  """A started drawing process for the video at `path`: (process, connection to it).

  It runs `serve` in a fresh interpreter (no module of this one re-imported) in its own
  session, so Ctrl-C reaches this process only, which closes the video (kept or dropped);
  when this process is gone the drawing process drops the video and ends.
  """
  import vimaxson_mj
  child_reads, parent_writes = os.pipe()
  parent_reads, child_writes = os.pipe()
  env = dict(os.environ)
  root = os.path.dirname(os.path.dirname(os.path.abspath(vimaxson_mj.__file__)))
  env['PYTHONPATH'] = os.pathsep.join([root] + [p for p in [env.get('PYTHONPATH')] if p])
  code = 'import sys; from vimaxson_mj.reporting import video; video.serve(*sys.argv[1:])'
  try:
    process = subprocess.Popen(
        [sys.executable, '-c', code, str(child_reads), str(child_writes), path],
        pass_fds=(child_reads, child_writes), env=env, start_new_session=True)
  finally:
    os.close(child_reads)
    os.close(child_writes)
  return process, _Channel(parent_reads, parent_writes)


class _Channel:
  """Both ends of this process's side of the pipes to the drawing process."""

  def __init__(self, reading, writing):
    self._in = connection.Connection(reading, writable=False)
    self._out = connection.Connection(writing, readable=False)
    self.send_bytes, self.recv_bytes, self.poll = (self._out.send_bytes,
                                                   self._in.recv_bytes, self._in.poll)

  def close(self):
    """Closes both ends."""
    self._in.close()
    self._out.close()


def _receive(conn):
  """The next (kind, text) reply of the drawing process; ('gone', why) if it ended."""
  try:
    return pickle.loads(conn.recv_bytes())
  except (EOFError, OSError):
    return 'gone', 'the drawing process ended without closing the video'


def _drain(outbox):
  """Drops the messages not sent yet."""
  while True:
    try:
      outbox.get_nowait()
    except queue.Empty:
      return


def serve(reading, writing, path):
  """The drawing process: draws each frame received until told to close (`reading`,
  `writing`: its pipes' file descriptors)."""
  conn = _Channel(int(reading), int(writing))
  failure, drawing = None, None
  try:
    drawing = _Drawing(path)
  except Exception as e:  # noqa: BLE001 - sent back to the recording process
    failure = _message(e)
    conn.send_bytes(pickle.dumps(('failed', failure)))
  while True:
    try:
      kind, *args = pickle.loads(conn.recv_bytes())
    except (EOFError, OSError):
      kind, args = 'close', [False]     # the recording process is gone: drop the video
    if kind == 'close':
      break
    if failure is None:
      try:
        getattr(drawing, kind)(*args)
      except Exception as e:  # noqa: BLE001 - sent back to the recording process
        failure = _message(e, os.path.dirname(os.path.abspath(path)))
        conn.send_bytes(pickle.dumps(('failed', failure)))
  keep = args[0] and failure is None
  if drawing is not None:
    try:
      drawing.close(keep)
    except Exception as e:  # noqa: BLE001 - sent back, one line for a known failure
      failure = failure or _message(e, os.path.dirname(os.path.abspath(path)))
  try:
    conn.send_bytes(pickle.dumps(('closed', failure)))
  except OSError:
    pass


def _message(error, drawing_folder=None):
  """What the drawing process sends back of `error`: an output's one line, else the
  traceback (a bug to read); `drawing_folder`: where the video is written."""
  from vimaxson_mj.infra import outputs
  if isinstance(error, outputs.OutputError):
    return str(error)
  if isinstance(error, OSError):
    # imageio-ffmpeg's message is many lines (the command, ffmpeg's output): the first
    # says what failed; a full disk is said outright.
    first = (error.strerror or str(error)).strip().splitlines()[0]
    full = ''
    with contextlib.suppress(OSError, AttributeError):
      free = os.statvfs(drawing_folder) if drawing_folder else None
      if free is not None and free.f_bavail * free.f_frsize < 65536:
        full = ': the disk is full'
    return f'cannot write the video ({first}){full}'
  return traceback.format_exc()


class _State:
  """A model and data, read as a physics is by `render.Renderer`."""

  def __init__(self, model, data):
    self.model, self.data = model, data


class _Drawing:
  """The drawing process's side: a renderer per run watched, the panel, the writer."""

  def __init__(self, path):
    # matplotlib (plots) is imported now, while the run is being built, not at the
    # first frame.
    from vimaxson_mj.reporting import overlay
    from vimaxson_mj.reporting import plots
    from vimaxson_mj.environments import render
    self._overlay, self._plots, self._render = overlay, plots, render
    self._writer = render.VideoWriter(path, fps=FPS)
    self._renderer = self._state = self._panel = None
    self._boxes, self._sides, self._rings = {}, {}, {}

  def watch(self, model, radius, markers, n_discs):
    """A renderer for `model`, the compiled model of the run now recorded; `radius` and
    `markers` per object (discs, then agents), `n_discs` of them discs."""
    if self._renderer is not None:
      self._renderer.close()
    import mujoco
    self._state = _State(model, mujoco.MjData(model))
    self._renderer = self._render.Renderer(self._state, VIDEO_SIZE, VIDEO_SIZE)
    self._radius, self._markers, self._n_discs = radius, markers, n_discs
    self._sides, self._rings = {}, {}

  def frame(self, model_arrays, data_arrays, xy, active, lines, panel, marks):
    """Draws and writes one frame: the state of `MODEL_FIELDS` and `DATA_FIELDS`, the
    objects at `xy` (agents tagged where `active`, end markers ringed), the status
    `lines`, the panel drawn again from `panel` unless None, with `marks` (detection,
    goal, interaction names) marked."""
    overlay = self._overlay
    state = self._state
    for struct, fields, arrays in ((state.model, MODEL_FIELDS, model_arrays),
                                   (state.data, DATA_FIELDS, data_arrays)):
      for name, array in zip(fields, arrays):
        getattr(struct, name)[...] = array
    image = self._renderer.render(state)
    image = self._annotate(image, xy, active)
    if panel is not None:
      sequence, interaction, title = panel
      self._panel, boxes = self._plots.network_panel_boxes(
          sequence, interaction, PANEL_WIDTH, VIDEO_SIZE - STATUS_HEIGHT, title=title)
      self._boxes = {(column, name.lower()): box for (column, name), box in boxes.items()}
    shown = self._panel
    for column, name in zip(('detection', 'goal', 'interaction'), marks):
      box = self._boxes.get((column, str(name).lower())) if name else None
      if box is not None:
        shown = overlay.highlight(shown, box, HIGHLIGHT, HIGHLIGHT_ALPHA)
    status = np.full((STATUS_HEIGHT, PANEL_WIDTH, 3), 255, np.uint8)
    status = overlay.text_block(status, lines, xy=(4, 4), size=12,
                                colour=(255, 255, 255), background=(40, 40, 60, 255),
                                width=PANEL_WIDTH - 8)
    self._writer.add(overlay.hstack_panel(image, np.concatenate([shown, status])))

  def _annotate(self, image, xy, active):
    """`image` with the end markers ringed and each active agent's tag beside it."""
    overlay, n = self._overlay, self._n_discs
    pixels = self._renderer.pixels(self._state, np.vstack([xy, xy[:1] + (1.0, 0.0)]))
    per_metre = float(np.hypot(*(pixels[-1] - pixels[0])))
    pixels, radius = pixels[:-1], self._radius * per_metre
    shown = np.ones(len(xy), bool)
    shown[n:] = active
    obstacles = [(x, y, r) for (x, y), r, s in zip(pixels, radius, shown) if s]
    image = image.copy()
    for i in np.flatnonzero(self._markers):
      x, y = pixels[i]
      key = (i, int(round(x)), int(round(y)))
      if key not in self._rings:          # a marker does not move: its ring is kept
        colour = image[int(np.clip(y, 0, VIDEO_SIZE - 1)), int(np.clip(x, 0, VIDEO_SIZE - 1))]
        self._rings[key] = overlay.ring_pixels(image.shape, (x, y), RING * radius[i],
                                               RING_WIDTH) + (colour.copy(),)
      rows, cols, colour = self._rings[key]
      image[rows, cols] = colour
      obstacles.append((x, y, RING * radius[i] + RING_WIDTH))
    taken = []
    for a in range(len(xy) - n):
      if not active[a]:
        continue
      size = overlay.tag_size(AGENT_NAMES[a], TAG_SIZE)
      rivals = [pixels[n + b] for b in range(len(xy) - n) if b != a and active[b]]
      left, top, side = overlay.place_tag(size, pixels[n + a], radius[n + a] + 3, obstacles,
                                          taken, (VIDEO_SIZE, VIDEO_SIZE),
                                          self._sides.get(a), rivals)
      self._sides[a] = side
      taken.append((left, top, left + size[0], top + size[1]))
      image = overlay.tag(image, AGENT_NAMES[a], (left, top), TAG_SIZE)
    return image

  def close(self, keep):
    """Frees the renderer and finishes the video (kept or removed)."""
    if self._renderer is not None:
      self._renderer.close()
    self._writer.close(keep)


def overlay_lines(run):
  """The overlay text: case, step, wall, and each agent's state and goal."""
  goal = ('complete' if run.task.complete else 'open') if run.settings.wall_length is None \
      else f'of {run.settings.wall_length}'
  return [f'case {run.case}  seed {run.seed}  step {run.step_count}',
          f'wall {len(run.task.wall)} discs ({goal})'] + agent_lines(run)


def agent_lines(run):
  """The overlay lines of the teacher's and the learner's state and goal."""
  from vimaxson_mj.experiments import wall as experiment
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


def interrupted_lines(run):
  """An interrupted run's (`experiments.interrupted.Run`) status text: the wall run's,
  plus the learner's departures and needs."""
  from vimaxson_mj.experiments.survival import interrupted
  lines = overlay_lines(run)
  hunger, thirst, _ = run.world.drives[interrupted.LEARNER]
  needs = f'hunger {hunger:.2f}, thirst {thirst:.2f}'
  if run.learner.mode == 'observe':
    doing = (f'away ({run.learner.motion_source})' if interrupted.is_away(run.learner)
             else 'following')
    needs = f'{doing}, left {run.watch.departures}x, {needs}'
  lines.append(f'learner {needs}')
  return lines


def vicarious_lines(run):
  """A vicarious run's (`experiments.vicarious.Run`) status text: condition, phase, step
  and the learner's state."""
  from vimaxson_mj.experiments.survival import vicarious
  e, s = run.episode, run.learner.state_summary()
  lines = [f'{run.condition}  seed {run.seed}  {e.phase} step {e.step_count}']
  if e.phase == 'watch':
    lines.append(f'seen: {run.seen["grins"]} grins, {run.seen["grimaces"]} grimaces')
    lines.append(f'Vicarious node {run.learner.vicarious.level:.1f}')
  else:
    r = run.record
    lines.append(f'meals {r.meals}  pain taken {r.pain_taken:.1f}')
    lines.append(f'learner: {s["own_detection"]} -> {s["goal"] or "wander"}')
  hunger, _, pain = run.world.drives[vicarious.LEARNER]
  lines.append(f'learner hunger {hunger:.2f}  pain {pain:.2f}')
  return lines
