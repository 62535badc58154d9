"""One control step in composer's order, without composer's costs at every substep.

``composer.Environment.step`` calls the substep hooks, ``physics.step()`` (with its
invalid-state check) and the observation updater once per physics substep. When no
substep hook does anything and every observable is read once per control step
(composer's defaults: update interval 1, no delay, a buffer of one, no aggregator), the
same control step is: the before-step hooks, one ``physics.step(n)`` (bit-identical to n
single steps: MuJoCo's ``mj_step`` is ``mj_step1`` then ``mj_step2``), the after-step
hooks, one read of every observable (of a batch of them at once, `Updater`). Otherwise
each part runs as composer runs it.
"""

import mujoco
import numpy as np
from absl import logging
from dm_control import composer
from dm_control.mujoco import engine
from dm_control.rl import control

SUBSTEP_HOOKS = ('before_substep', 'after_substep')


def _overrides(obj, base, name):
  """Whether `obj`'s class defines method `name` other than `base`'s."""
  return getattr(type(obj), name) is not getattr(base, name)


def acts_per_substep(task):
  """Whether `task` or any of its entities does something at each physics substep.

  A task may say so itself with an ``acts_per_substep`` attribute (the DiscoTech tasks
  do: only 'ideal' mode imposes velocities between substeps); otherwise any override of
  a substep hook counts.
  """
  own = getattr(task, 'acts_per_substep', None)
  if own is None:
    own = any(_overrides(task, composer.Task, name) for name in SUBSTEP_HOOKS)
  return own or any(_overrides(entity, composer.Entity, name)
                    for entity in task.root_entity.iter_entities()
                    for name in SUBSTEP_HOOKS)


def physics_step(physics, nstep):
  """``physics.step(nstep)`` of a dm_control Physics: the same MuJoCo calls (``mj_step2``,
  ``mj_step(nstep - 1)``, ``mj_step1`` in its legacy step) and the same invalid-state check
  (a warning counter that grew raises `control.PhysicsError`, or only logs inside
  ``suppress_physics_errors``), without its context manager and wrapper look-ups."""
  model, data, warnings = physics.model.ptr, physics.data.ptr, physics._warnings
  before = warnings.tolist()
  if not physics.legacy_step or model.opt.integrator == mujoco.mjtIntegrator.mjINT_RK4:
    mujoco.mj_step(model, data, nstep)
  else:
    mujoco.mj_step2(model, data)
    if nstep > 1:
      mujoco.mj_step(model, data, nstep - 1)
  if physics.legacy_step:
    mujoco.mj_step1(model, data)
  after = warnings.tolist()
  if after == before:                     # the common case: no counter moved
    return
  new = [now > then for now, then in zip(after, before)]
  if any(new):
    message = engine._INVALID_PHYSICS_STATE.format(warning_names=', '.join(
        np.compress(new, list(mujoco.mjtWarning.__members__))))
    if physics._warnings_cause_exception:
      raise control.PhysicsError(message)
    logging.warning(message)


def _is_plain(obs):
  """Whether observable `obs` is read once, at the end of the control step, unbuffered."""
  return ((obs.update_interval or 1) == 1 and not obs.delay
          and (obs.buffer_size or 1) == 1 and obs.aggregator is None)


class Updater:
  """composer's observation Updater, or, when every enabled observable is plain, one read
  of each at the end of the control step (the same values, without the buffers).

  An observable may carry ``batch = (reader, row, index)``: its value is then
  ``reader.read(physics)[row][index]``, each reader being read once per control step
  for all its observables (`agent_observations.Batch`), unless a corruptor acts on it.
  """

  def __init__(self, observables, composer_updater):
    """`observables`: the task's (a dict, or a list of dicts); `composer_updater` theirs."""
    self._observables = observables
    self._composer = composer_updater
    self._nested = isinstance(observables, (list, tuple))
    self._callables = None
    self._observation = None
    self._physics, self._readers = None, []

  @property
  def composer(self):
    """composer's own updater, which this one falls back on."""
    return self._composer

  @property
  def plain(self):
    """Whether the observables are read once per control step, without composer's updater."""
    return self._callables is not None

  def reset(self, physics, random_state):
    """Resets composer's updater (it gives the specs) and takes the first observation."""
    self._composer.reset(physics, random_state)
    dicts = self._observables if self._nested else [self._observables]
    enabled = [[(name, obs) for name, obs in d.items() if obs.enabled] for d in dicts]
    self._callables = None
    if all(_is_plain(obs) for items in enabled for _, obs in items):
      self._physics, self._readers = physics, []
      self._callables = [(type(d), self._plan(items, physics, random_state))
                         for d, items in zip(dicts, enabled)]
      self.read()

  def _plan(self, items, physics, random_state):
    """How one dict's enabled `items` are read: (names, (reader slot, row)) when they are
    a batch row's first entries in order, else (name, slot, row, index, callable) each."""
    plan = []
    for name, obs in items:
      batch = None if obs.corruptor else getattr(obs, 'batch', None)
      if batch is None:
        plan.append((name, None, None, None, obs.observation_callable(physics, random_state)))
        continue
      reader, row, index = batch
      if reader not in self._readers:
        self._readers.append(reader)
      plan.append((name, self._readers.index(reader), row, index, None))
    rows = {(slot, row) for _, slot, row, _, _ in plan}
    if (len(rows) == 1 and plan[0][1] is not None
        and [index for _, _, _, index, _ in plan] == list(range(len(plan)))):
      return [name for name, *_ in plan], rows.pop()
    return plan, None

  def observation_spec(self):
    """composer's observation spec."""
    return self._composer.observation_spec()

  def prepare_for_next_control_step(self):
    """Plans composer's updates of the coming control step (nothing to plan when plain)."""
    if not self.plain:
      self._composer.prepare_for_next_control_step()

  def substep_update(self):
    """composer's update after a substep before the last (none when plain)."""
    if not self.plain:
      self._composer.update()

  def read(self):
    """The update at the end of the control step: every plain observable read once (a
    batch once for all its observables)."""
    if not self.plain:
      self._composer.update()
      return
    batches = [reader.read(self._physics) for reader in self._readers]
    out = []
    for kind, (plan, whole) in self._callables:
      if whole is not None:
        slot, row = whole
        out.append(kind(zip(plan, batches[slot][row])))
      else:
        out.append(kind([(name, np.array(read()) if read else batches[slot][row][index])
                         for name, slot, row, index, read in plan]))
    self._observation = (type(self._observables)(out) if self._nested else out[0])

  def get_observation(self):
    """The observation of the last update."""
    if not self.plain:
      return self._composer.get_observation()
    return self._observation
