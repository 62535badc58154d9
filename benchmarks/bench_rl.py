"""Learning benchmark: PPO on the dense tasks against a random and a zero-action policy,
and beside it VI-MAXSON's learner on the same wall.

Run (needs the ``[rl]`` extra, i.e. Stable-Baselines3 and PyTorch; about 15 CPU-minutes
with the defaults):

    nice -n 10 python benchmarks/bench_rl.py --out results/rl-benchmark

For each dense task (``vimaxson/WallSoloDense-v0`` in the small arena with 8 red discs,
``vimaxson/ForageDense-v0`` as registered; episodes of 1000 control steps) and each of
``--seeds``, PPO (SB3 defaults, ``MlpPolicy``, 1024 steps a rollout) trains for
``--timesteps`` steps; its training episodes' returns are the learning curve. Then the
trained policy (deterministic), a uniformly random policy and the zero action (the
task's: no motion, no trigger, i.e. -1 in every normalised coordinate) each play
``--eval-episodes`` episodes from the same seeds. Claims are over seeds: means with
95% Student-t intervals, and PPO minus random paired by seed.

VI-MAXSON's learner: case C of the wall experiment in the same small arena (8 red discs,
a wall of 2), one observed pass of the teacher (which lays the first disc), then the
learner alone; measured: control steps from the end of its observation to its first
disc joining the wall (None when none joined within ``--vimaxson-steps``).

Writes ``record.json`` (command, platform, date, every number), ``learning-curves.png``
and ``report.md`` (the tables, from the record; ``--report record.json`` writes it and
the figure again) to ``--out``.
"""

import argparse
import concurrent.futures
import json
import os
import sys
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TASKS = {'wall_solo_dense': 'vimaxson/WallSoloDense-v0',
         'forage_dense': 'vimaxson/ForageDense-v0'}
N_STEPS = 1024
EVAL_SEED = 10_000


def _task_kwargs(task):
  """The arena of each task: the wall's small one (as the VI-MAXSON runs), forage's own."""
  if task != 'wall_solo_dense':
    return {}
  from vimaxson_mj.experiments import wall
  from vimaxson_mj.world import layout as layout_lib
  return {'layout': layout_lib.wall_layout(n_agents=1, n_red=8, **wall.ARENAS['small'])}


def _make(task, seed):
  """The task's environment by its id, seeded, its episodes' returns and first laid
  disc tallied."""
  import gymnasium
  from stable_baselines3.common.monitor import Monitor
  env = gymnasium.make(TASKS[task], task_kwargs=dict(_task_kwargs(task), random=seed))
  return Monitor(env)


def _play(env, policy, episodes, seed):
  """Returns of `episodes` episodes from seeds seed, seed+1, ... under `policy(obs)`."""
  returns = []
  for e in range(episodes):
    obs, _ = env.reset(seed=seed + e)
    total, over = 0.0, False
    while not over:
      obs, reward, terminated, truncated, _ = env.step(policy(obs))
      total += reward
      over = terminated or truncated
    returns.append(total)
  return returns


def ppo_run(task, seed, timesteps, eval_episodes):
  """Trains PPO on `task` from `seed`; its learning curve and final evaluation."""
  import torch
  torch.set_num_threads(1)
  import vimaxson_mj  # noqa: F401  (the package first, as an RL user's script would)
  from stable_baselines3 import PPO
  start = time.process_time()
  env = _make(task, seed)
  model = PPO('MlpPolicy', env, n_steps=N_STEPS, seed=seed, verbose=0, device='cpu')
  model.learn(total_timesteps=timesteps)
  curve = list(zip(np.cumsum(env.get_episode_lengths()).tolist(),
                   env.get_episode_rewards()))
  final = _play(_make(task, seed), lambda o: model.predict(o, deterministic=True)[0],
                eval_episodes, EVAL_SEED)
  return {'task': task, 'seed': seed, 'curve': curve, 'final': final,
          'cpu_seconds': time.process_time() - start}


def baseline_run(task, seed, eval_episodes):
  """The random and zero-action policies' returns on `task` (seed `seed` draws the
  random actions)."""
  import vimaxson_mj  # noqa: F401
  env = _make(task, seed)
  rng = np.random.default_rng(seed)
  shape = env.action_space.shape
  return {'task': task, 'seed': seed,
          'random': _play(env, lambda o: rng.uniform(-1, 1, shape).astype(np.float32),
                          eval_episodes, EVAL_SEED),
          'zero': _play(env, lambda o: -np.ones(shape, np.float32), eval_episodes,
                        EVAL_SEED)}


def vimaxson_run(seed, max_steps):
  """Case C in the small arena: steps from the learner's end of observation to its
  first disc joining the wall."""
  import vimaxson_mj  # noqa: F401
  from vimaxson_mj.experiments import wall
  settings = wall.Settings(arena='small', n_red=8, wall_length=2, max_steps=max_steps)
  result = wall.Run('C', seed, settings).run()
  laid = [d[0] for d in result.drops if d[1] == wall.LEARNER and d[4]]
  first = None
  if laid and result.observe_steps is not None:
    first = laid[0] - result.observe_steps
  return {'seed': seed, 'observe_steps': result.observe_steps, 'first_laid_after': first,
          'steps_run': result.steps_run}


def interval(values):
  """(mean, low, high): the mean and its 95% Student-t interval (None with one value)."""
  from scipy import stats
  values = np.asarray(values, float)
  mean = float(values.mean())
  if len(values) < 2:
    return mean, None, None
  if np.all(values == mean):                 # no spread (the zero action): a point
    return mean, mean, mean
  low, high = stats.t.interval(0.95, len(values) - 1, loc=mean, scale=stats.sem(values))
  return mean, float(low), float(high)


def summarise(ppo, baselines, seeds):
  """Per task: the per-seed mean returns of each policy, their intervals, and PPO minus
  random paired by seed."""
  summary = {}
  for task in TASKS:
    per_seed = {'ppo': {r['seed']: np.mean(r['final']) for r in ppo if r['task'] == task}}
    for policy in ('random', 'zero'):
      per_seed[policy] = {r['seed']: np.mean(r[policy]) for r in baselines
                          if r['task'] == task}
    diff = [per_seed['ppo'][s] - per_seed['random'][s] for s in seeds]
    summary[task] = {name: dict(zip(('mean', 'low', 'high'), interval(list(v.values()))))
                     for name, v in per_seed.items()}
    mean, low, high = interval(diff)
    summary[task]['ppo_minus_random'] = {'mean': mean, 'low': low, 'high': high}
    summary[task]['ppo_beats_random'] = bool(low is not None and low > 0)
  return summary


def figure(record, path):
  """The learning curves (each seed, and the baselines' intervals) of every task."""
  import matplotlib
  matplotlib.use('Agg')
  from matplotlib import pyplot as plt
  fig, axes = plt.subplots(1, len(TASKS), figsize=(6 * len(TASKS), 4))
  for ax, task in zip(axes, TASKS):
    for r in (r for r in record['ppo'] if r['task'] == task):
      steps, returns = zip(*r['curve']) if r['curve'] else ((), ())
      ax.plot(steps, returns, marker='.', alpha=0.8, label=f'PPO seed {r["seed"]}')
    s = record['summary'][task]
    for name, colour in (('random', 'tab:red'), ('zero', 'tab:grey')):
      ax.axhline(s[name]['mean'], color=colour, ls='--', label=f'{name} (mean, 95% CI)')
      if s[name]['low'] is not None:
        ax.axhspan(s[name]['low'], s[name]['high'], color=colour, alpha=0.15)
    ppo = s['ppo']
    ax.errorbar([record['timesteps']], [ppo['mean']],
                yerr=[[ppo['mean'] - (ppo['low'] or ppo['mean'])],
                      [(ppo['high'] or ppo['mean']) - ppo['mean']]],
                fmt='ks', capsize=4, label='PPO final, deterministic (95% CI)')
    ax.set(title=TASKS[task], xlabel='training steps', ylabel='episode return')
    ax.legend(fontsize=7)
  fig.suptitle(f'PPO ({record["timesteps"]} steps, {len(record["seeds"])} seeds) vs '
               f'random and zero action; {record["platform"]["cpu"]}', fontsize=9)
  fig.tight_layout()
  fig.savefig(path, dpi=100)


#: The documentation page (``--report RECORD --docs docs/environments``); {report} is
#: `report`'s tables. The reading below the tables is the author's, of that record.
DOCS_PAGE = """# Learning benchmark

`benchmarks/bench_rl.py` (not a test: it needs Stable-Baselines3 and PyTorch, the
`[rl]` extra, and about a quarter of an hour of CPU). PPO (SB3's defaults, `MlpPolicy`,
1024 steps a rollout) trains on each dense task for a fixed budget from each seed; then
its policy (deterministic), a uniformly random policy and the zero action (the task's:
no motion and no trigger, -1 in every normalised coordinate) play the same evaluation
episodes. The wall is the small arena (a 2.4 m square, 8 red discs), forage the
registered arena. Beside it, VI-MAXSON's learner on the same wall: case C of the
experiment, one observed pass of the teacher (which lays the first disc), then the
learner alone; measured: control steps from the end of its observation to its first
disc joining the wall. The record: `results/rl-benchmark/record.json`; this page is
written from it by `python -m tasks.report` (and by `python benchmarks/bench_rl.py
--report results/rl-benchmark/record.json --docs docs/environments`, which also draws the
figure).

{report}
![learning curves](learning-curves.png)

Each panel: the return of every training episode of each PPO seed against the
training steps, the final deterministic policy's mean (square, 95% interval), and the
random and zero-action policies' means with their intervals (bands).

## What it shows

{verdict} Why, as far as the record says:

- The budget is small for these tasks: {episodes} episodes a seed. {wall_returns}
- Potential-based shaping telescopes: an episode's shaping sums to `phi(last) -
  phi(first)`, so the dense wall's return measures only where the episode ended
  (holding a disc, how near its target), within about +-1, whatever happened on the
  way; it guides each step, but a return near 0 is what every policy that lays nothing
  earns on average.
- On forage, returns swing with picking up sharp objects (-0.5 pain each): PPO's
  training episodes fall far below the random policy's when its pick-up trigger stays
  on near sharp discs, and meals are rare in 1000 steps.
- {vimaxson}

A longer budget (and vectorised environments) is the next thing to try; this machine
(2 cores shared with other work) could not afford it.
"""


def _fmt(stat):
  """'mean [low, high]' of an interval dict."""
  if stat['low'] is None:
    return f"{stat['mean']:.3f}"
  return f"{stat['mean']:.3f} [{stat['low']:.3f}, {stat['high']:.3f}]"


def report(record):
  """The benchmark's tables in markdown, every number from `record`."""
  p = record['platform']
  lines = [f"Measured {record['date']} by `{record['command']}` on {p['cpu']} (Python "
           f"{p['python']}, MuJoCo {p['mujoco']}, torch {p['torch']}, SB3 "
           f"{p['stable_baselines3']}); PPO {record['timesteps']} steps per run, seeds "
           f"{record['seeds']}, {record['eval_episodes']} evaluation episodes of "
           f"{record['episode_steps']} steps per policy and seed; PPO's CPU time "
           f"{record['ppo_cpu_seconds'] / 60:.1f} min in all.", '',
           '| task | PPO (final, deterministic) | random | zero action | PPO - random '
           '(paired by seed) | PPO above random? |', '|---|---|---|---|---|---|']
  for task, s in record['summary'].items():
    lines.append(f"| `{TASKS[task]}` | {_fmt(s['ppo'])} | {_fmt(s['random'])} | "
                 f"{_fmt(s['zero'])} | {_fmt(s['ppo_minus_random'])} | "
                 f"{'yes' if s['ppo_beats_random'] else 'no'} |")
  lines += ['', 'Means over seeds of each seed\'s mean episode return, with 95% '
            'Student-t intervals; "PPO above random" means the interval of the paired '
            'difference lies above 0.', '']
  runs = record['vimaxson']['runs']
  first = [r['first_laid_after'] for r in runs]
  laid = [f for f in first if f is not None]
  lines.append(f"VI-MAXSON's learner, case C, {record['vimaxson']['settings']}, seeds "
               f"{[r['seed'] for r in runs]}: observed the teacher's pass for "
               f"{[r['observe_steps'] for r in runs]} steps, then laid its first disc "
               f"{first} control steps later ({len(laid)} of {len(runs)} within the "
               f"run's budget).")
  if len(laid) >= 2:
    lines[-1] += f' Mean {_fmt(dict(zip(("mean", "low", "high"), interval(laid))))}.'
  return '\n'.join(lines) + '\n'


#: The most an episode's potential-based shaping can sum to on the dense wall in the small
#: arena: `phi(last) - phi(first)` with phi at most 0.4 (holding material of the wall's
#: colour, no gap) and at least -0.5 x the arena's diagonal over its side (-0.71);
#: docs/environments/wall-solo.md.
SHAPING_RANGE = 1.11


def page(record):
  """docs/environments/benchmark.md: the page around `report`, its verdicts from `record`."""
  summary = record['summary']
  beats = [f'`{TASKS[t]}`' for t, s in summary.items() if s['ppo_beats_random']]
  others = [f'`{TASKS[t]}`' for t, s in summary.items() if not s['ppo_beats_random']]
  if not beats:
    verdict = ('On neither dense task does PPO end above the random policy with an interval '
               "that excludes it, at this budget: no paired difference's interval lies above 0.")
  else:
    verdict = (f'PPO ends above the random policy on {", ".join(beats)}' +
               (f'; not on {", ".join(others)}.' if others else '.'))
  runs = record['vimaxson']['runs']
  laid = [r['first_laid_after'] for r in runs if r['first_laid_after'] is not None]
  vimaxson = (f"VI-MAXSON's learner, after one observed pass, laid a disc in {len(laid)} of "
              f"{len(runs)} seeds" + (f', {np.mean(laid):.0f} control steps after observing '
                                      'on average (an RL episode here is '
                                      f"{record['episode_steps']} steps), against "
                                      f"{record['timesteps']} steps of PPO training a seed."
                                      if laid else '.'))
  top = max(r for run in record['ppo'] if run['task'] == 'wall_solo_dense'
            for _, r in run['curve'])
  if top <= SHAPING_RANGE:
    wall_returns = ('On the wall, every training return stays within the range the shaping '
                    f'alone can give (the largest is {top:.2f}; the record does not count '
                    'laid discs per episode, so whether one ever joined the wall is not known '
                    'from it).')
  else:
    wall_returns = (f'On the wall, some training episodes return more than the shaping alone '
                    f'can give (the largest {top:.2f}, against at most {SHAPING_RANGE}), so they '
                    'earned the sparse reward of the wall at least in part, but the final '
                    'deterministic policy does not keep it.')
  return DOCS_PAGE.format(report=report(record), verdict=verdict, vimaxson=vimaxson,
                          episodes=record['timesteps'] // record['episode_steps'],
                          wall_returns=wall_returns)


def main(argv=None):
  p = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
  p.add_argument('--timesteps', type=int, default=40 * N_STEPS)
  p.add_argument('--seeds', type=int, nargs='+', default=[0, 1, 2])
  p.add_argument('--eval-episodes', type=int, default=2)
  p.add_argument('--vimaxson-seeds', type=int, nargs='+', default=[0, 1, 2, 3, 4])
  p.add_argument('--vimaxson-steps', type=int, default=12000)
  p.add_argument('--workers', type=int, default=2)
  p.add_argument('--out', default=os.path.join(ROOT, 'results', 'rl-benchmark'))
  p.add_argument('--report', metavar='RECORD',
                 help='only write report.md and the figure again from this record.json')
  p.add_argument('--docs', metavar='DIR',
                 help='with --report: also write DIR/benchmark.md and its figure')
  args = p.parse_args(argv)
  if args.report:
    with open(args.report) as f:
      record = json.load(f)
    folders = [os.path.dirname(os.path.abspath(args.report))] + ([args.docs] if args.docs else [])
    for folder in folders:
      figure(record, os.path.join(folder, 'learning-curves.png'))
    with open(os.path.join(folders[0], 'report.md'), 'w') as f:
      f.write(report(record))
    if args.docs:
      with open(os.path.join(args.docs, 'benchmark.md'), 'w') as f:
        f.write(page(record))
    return
  for name in ('timesteps', 'eval_episodes', 'vimaxson_steps', 'workers'):
    if getattr(args, name) < 1:
      p.error(f'--{name.replace("_", "-")} must be >= 1, got {getattr(args, name)}')
  if len(args.seeds) < 2:
    p.error(f'--seeds needs 2 or more for an interval, got {args.seeds}')
  try:
    import stable_baselines3  # noqa: F401
  except ImportError:
    p.error("needs Stable-Baselines3 and PyTorch: pip install -e '.[rl]'")
  os.makedirs(args.out, exist_ok=True)
  import vimaxson_mj  # noqa: F401
  from vimaxson_mj.infra import provenance
  started = time.time()
  commit, date = provenance.commit(), provenance.now()     # the code as it starts
  with concurrent.futures.ProcessPoolExecutor(args.workers) as pool:
    ppo = [pool.submit(ppo_run, t, s, args.timesteps, args.eval_episodes)
           for t in TASKS for s in args.seeds]
    base = [pool.submit(baseline_run, t, s, args.eval_episodes)
            for t in TASKS for s in args.seeds]
    vim = [pool.submit(vimaxson_run, s, args.vimaxson_steps) for s in args.vimaxson_seeds]
    ppo, base, vim = ([f.result() for f in fs] for fs in (ppo, base, vim))
  import stable_baselines3
  import torch
  platform = dict(provenance.platform(), torch=torch.__version__,
                  stable_baselines3=stable_baselines3.__version__)
  record = {'command': ' '.join(['python', 'benchmarks/bench_rl.py'] + sys.argv[1:]),
            'commit': commit, 'date': date, 'platform': platform,
            'outputs': ['learning-curves.png', 'report.md'], 'timesteps': args.timesteps, 'seeds': args.seeds,
            'eval_episodes': args.eval_episodes, 'episode_steps': 1000,
            'wall_clock_seconds': time.time() - started,
            'ppo_cpu_seconds': sum(r['cpu_seconds'] for r in ppo),
            'ppo': ppo, 'baselines': base, 'summary': summarise(ppo, base, args.seeds),
            'vimaxson': {'settings': "Settings(arena='small', n_red=8, wall_length=2)",
                         'case': 'C', 'runs': vim}}
  with open(os.path.join(args.out, 'record.json'), 'w') as f:
    json.dump(record, f, indent=1)
  figure(record, os.path.join(args.out, 'learning-curves.png'))
  with open(os.path.join(args.out, 'report.md'), 'w') as f:
    f.write(report(record))
  for task, s in record['summary'].items():
    print(task, {k: (round(v['mean'], 3) if isinstance(v, dict) else v)
                 for k, v in s.items()})
  print('vimaxson first laid after', [r['first_laid_after'] for r in vim])


if __name__ == '__main__':
  main()
