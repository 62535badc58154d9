"""Sequence imitation: a teacher demonstrates a goal sequence file, a learner learns it
from one pass, cases A, B and C of section 5.

    python -m tasks.imitate tasks/sequences/fetch.toml --case all --runs 10
    python -m tasks.imitate tasks/sequences/wall.toml --case B --render out.mp4
    python -m tasks.imitate tasks/sequences/fetch.toml --generations 5 --runs 10

The file gives the layout, the teacher's goal sequence and the completion rule
(`vimaxson_mj.experiments.sequence_file`). Before any simulation the command checks it whole and
prints the teacher's pass and the networks Algorithm 1 should give the learner from one
pass of it; after each pass it checks the learner's networks against them. Time to
complete counts control steps from the episode's start until the rule holds. Runs go to
worker processes, the rendered ones (the first seed of each case) run here. Ctrl-C (or
SIGTERM) stops at once and writes the runs finished so far to --json, marked incomplete
(exit 130, 143 for SIGTERM). A run that fails is an error row (``errors``) and the
others go on; the exit status is then 1.

With --generations N each seed runs a chain of learners (`vimaxson_mj.experiments.generations`):
generation 1 is case C, and each generation's learner then teaches the next, in case C
again; the table says per generation how often the sequence survived intact (the
learner's networks equal the predicted ones) and the time to complete. --render shows
the first seed's chain, the generation in the overlay.
"""

import argparse
import os
import sys
import time

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

from tasks import wall as wall_cli
from vimaxson_mj.infra import command
from vimaxson_mj.infra import executor
from vimaxson_mj.infra import interrupts
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.experiments import generations
from vimaxson_mj.experiments import imitation
from vimaxson_mj.experiments import presets
from vimaxson_mj.infra import outputs
from vimaxson_mj.experiments import sequence_file as sequence_spec
from vimaxson_mj.reporting import tables


def build_parser():
  """The command line of sequence imitation."""
  positive = wall_cli._positive
  p = argparse.ArgumentParser(prog='python -m tasks.imitate',
                              description=__doc__.split('\n\n')[0],
                              formatter_class=argparse.RawDescriptionHelpFormatter)
  p.add_argument('spec', metavar='SPEC.toml', help='the sequence file')
  p.add_argument('--case', default=None, type=str.upper, choices=('A', 'B', 'C', 'ALL'),
                 help='A: teacher alone; B: teacher and learner; C: learner alone after '
                      'observing; all: A, B and C (default: B; C with --generations)')
  p.add_argument('--generations', type=positive('--generations'), default=None,
                 help='run chains of learners of this many generations (case C each)')
  p.add_argument('--teacher-mode', default='learning',
                 choices=tuple(generations.TEACHER_MODES),
                 help="with --generations: a learned teacher goes on learning from its own "
                      "acts as it did while building, or is frozen (default %(default)s)")
  p.add_argument('--seed', type=positive('--seed', 0), default=0, help='first seed')
  p.add_argument('--runs', type=positive('--runs', maximum=wall_cli.MAX_RUNS), default=1,
                 help='runs per case, seeds seed..seed+runs-1 (default 1)')
  p.add_argument('--max-steps', type=positive('--max-steps'), default=None,
                 help="control steps before a run is cut short (--set max_steps; default: "
                      "the file's settings, else %d)" % experiment.Settings.max_steps)
  wall_cli.add_settings_flags(p, default=None, what="the model (default: the file's "
                                                     'preset)')
  p.add_argument('--check', action='store_true',
                 help='check the file and print the predicted networks; run nothing')
  wall_cli.add_run_flags(p, wall_cli.JSON_HELP)
  return p


def parse_args(argv=None):
  """Parses the flags and loads the sequence file (checked whole) before any simulation."""
  parser = build_parser()
  args = parser.parse_args(argv)
  try:
    outputs.check_video_and_json(args.render, args.json)
    args.loaded = sequence_spec.load(args.spec)
  except ValueError as e:
    parser.error(str(e))
  args.preset = args.preset or args.loaded.preset
  shorthands = [] if args.max_steps is None else [f'max_steps={args.max_steps}']
  # The preset, the file's fields over it, then --max-steps and --set over those.
  try:
    args.settings = presets.from_command_line(args.loaded.settings_with(args.preset),
                                              presets.DEFAULT,
                                              [*shorthands, *args.assignments])
  except ValueError as e:
    parser.error(str(e))
  if args.teacher_mode != 'learning' and not args.generations:
    parser.error('--teacher-mode applies to chains of learners: give --generations')
  if args.generations and args.case not in (None, 'C'):
    parser.error(f'--generations runs case C in every generation, not {args.case}')
  args.case = args.case or ('C' if args.generations else 'B')
  args.cases = list(experiment.CASES) if args.case == 'ALL' else [args.case]
  args.seeds = list(range(args.seed, args.seed + args.runs))
  return args


# ---- running ------------------------------------------------------------------------

def run_job(job):
  """Worker: one (spec, case, seed, settings) run; its ImitationResult as a dict."""
  spec, case, seed, settings = job
  return imitation.run(spec, case, seed, settings).as_dict()


def chain_job(job):
  """Worker: one (spec, seed, generations, settings, teacher mode) chain; its results as
  dicts."""
  spec, seed, n, settings, teacher_mode = job
  return [r.as_dict() for r in generations.chain(imitation.Construction(spec), seed, n,
                                                 settings, teacher_mode=teacher_mode)]


def run_chains(args, progress):
  """Every seed's chain of learners; the first one here when rendered, the rest in workers.

  Returns ([results per generation, per seed], interrupted), as `run_all`.
  """
  chains = [None] * len(args.seeds)
  rendered = args.seeds[:1] if args.render else []
  remote = [(args.loaded, s, args.generations, args.settings, args.teacher_mode)
            for s in args.seeds if s not in rendered]

  args.failures = []

  def record(seed, results):
    if isinstance(results, executor.Failure):
      args.failures.append(['C', seed, results])
    else:
      chains[args.seeds.index(seed)] = results
    progress.update()

  try:
    with executor.mapped(chain_job, remote, min(args.workers, len(remote)),
                         on_error=executor.failure, time_limit=args.time_limit,
                         key=lambda job: f'chain-{job[1]}') as finished:
      for seed in rendered:
        wall_cli.render_video(args, seed, record,
                              lambda a, s, r: r(s, render_chain(a, s)))
      for (_, seed, *_), results in finished:
        record(seed, results)
  except KeyboardInterrupt:
    return chains, True
  return chains, False


def render_chain(args, seed):
  """The chain of `seed`, here, into the video at --render (the generation overlaid)."""
  from vimaxson_mj.reporting import video
  generation = [0]
  lines = overlay_lines(args.loaded)
  recorder = video.Recorder(args.render, args.frame_every,
                            lines=lambda run: [f'generation {generation[0]}'] + lines(run))

  def watch(k, run):
    generation[0] = k
    recorder.watch(run)
    return recorder
  try:
    results = generations.chain(imitation.Construction(args.loaded), seed,
                                args.generations, args.settings, watch, args.teacher_mode)
  except BaseException:
    recorder.close(keep=False)
    raise
  recorder.close()
  return [r.as_dict() for r in results]


def run_all(args, progress):
  """Every (case, seed) run; rendered ones here, the rest in workers.

  Returns ({case: [result dict per seed]}, interrupted): after Ctrl-C the runs not
  finished are None and `interrupted` is true.
  """
  results = {c: [None] * len(args.seeds) for c in args.cases}
  rendered = [(c, args.seeds[0]) for c in args.cases] if args.render else []
  remote = [(args.loaded, c, s, args.settings) for c in args.cases for s in args.seeds
            if (c, s) not in rendered]

  args.failures = []

  def record(case, seed, result):
    if isinstance(result, executor.Failure):
      args.failures.append([case, seed, result])
    else:
      results[case][args.seeds.index(seed)] = result
    progress.update()

  try:
    with executor.mapped(run_job, remote, min(args.workers, len(remote)),
                         on_error=executor.failure, time_limit=args.time_limit,
                         key=lambda job: f'imitate-{job[1]}-{job[2]}') as finished:
      if rendered:
        wall_cli.render_video(args, rendered, record, render_runs)
      for (_, case, seed, _), result in finished:
        record(case, seed, result)
  except KeyboardInterrupt:
    return results, True
  return results, False


def render_runs(args, rendered, record):
  """The `rendered` (case, seed) runs, here, into the video at --render."""
  from vimaxson_mj.reporting import video
  recorder = video.Recorder(args.render, args.frame_every, lines=overlay_lines(args.loaded))
  try:
    for case, seed in rendered:
      try:
        run = experiment.Run(case, seed, args.settings, imitation.Construction(args.loaded))
        recorder.watch(run)
        outcome = run.run(on_step=recorder).as_dict()
      except Exception as e:  # noqa: BLE001 - a failed run is an error row
        if isinstance(e, outputs.OutputError) or recorder.failed():
          raise
        outcome = executor.Failure(f'{type(e).__name__}: {e}')
      record(case, seed, outcome)
  except BaseException:
    recorder.close(keep=False)
    raise
  recorder.close()


def overlay_lines(spec):
  """The video's status lines for runs of `spec`: case, step, the rule, the agents."""
  from vimaxson_mj.reporting import video

  def lines(run):
    counted = len(imitation.counted_discs(run.task))
    state = 'complete' if run.task.done() else f'{counted} counted'
    return ([f'{spec.name}: case {run.case}  seed {run.seed}  step {run.step_count}',
             f'{spec.rule.describe()}: {state}'] + video.agent_lines(run))
  return lines


# ---- reporting ----------------------------------------------------------------------

def summarize(args, results):
  """The JSON document of `results` (`tables.imitation_summary`)."""
  return tables.imitation_summary(args.loaded, spec_path(args.spec), args.seeds,
                                  args.settings, args.preset, results)


def spec_path(path):
  """The sequence file as the JSON names it: relative to the working directory when it
  lies inside it (so records do not depend on where the tree is), else absolute."""
  full = os.path.abspath(path)
  relative = os.path.relpath(full)
  return full if relative.startswith(os.pardir) else relative


def interrupted(args, results, start):
  """After Ctrl-C or SIGTERM: the finished runs to --json, marked incomplete (an earlier
  file is not replaced when none finished); one line on stderr. Returns the exit status."""
  planned = len(args.cases) * len(args.seeds)
  done = sum(r is not None for runs in results.values() for r in runs)
  where = 'nothing written (no --json)'
  if args.json and args.json != outputs.STDOUT and not done and os.path.exists(args.json):
    where = f'nothing finished, so {args.json} is left as it was'
  elif args.json:
    doc = summarize(args, results)
    doc['incomplete'] = {'runs_finished': done, 'runs_planned': planned,
                         'missing': [[c, s] for c, runs in results.items()
                                     for s, r in zip(args.seeds, runs) if r is None]}
    if args.failures:
      doc['errors'] = wall_cli.error_rows(args.failures)
    doc['wall_clock_seconds'] = round(time.time() - start, 1)
    wall_cli.write_json(args.json, doc)
    where = f'kept in {args.json} (marked incomplete)'
  sys.stderr.write(f'{wall_cli.signal_name()}: {done} of {planned} runs finished, '
                   f'{where}\n')
  return interrupts.status()


def main(argv=None):
  """Checks the file, prints the predicted networks, runs the cases, reports
  (`command.ending`: signals, output failures)."""
  with command.ending('python -m tasks.imitate', argv):
    return _main(argv)


def _finish(args, doc):
  """The exit after a batch: 1 with one line when runs failed or the video did."""
  if args.failures:
    sys.exit(f'{len(args.failures)} run(s) failed (the record lists them under "errors")')
  if getattr(args, 'video_error', None):
    sys.exit(1)
  return doc


def _main(argv):
  """main() within `command.ending`."""
  args = parse_args(argv)
  say = sys.stderr if args.json == outputs.STDOUT else sys.stdout
  spec = args.loaded
  print(f'{args.spec}: {spec.description or spec.name}', file=say)
  print(f'completion: {spec.rule.describe()}', file=say)
  for line in imitation.describe_predicted(spec, args.settings.conjunctive != 'none'):
    print(line, file=say)
  if args.check:
    return None
  start = time.time()
  if args.generations:
    return chains_main(args, say, start)
  progress = executor.progress(len(args.cases) * len(args.seeds), args.quiet)
  results, stopped = run_all(args, progress)
  with command.saving():
    progress.close()
    if stopped:
      sys.exit(interrupted(args, results, start))
    doc = summarize(args, results)
    if args.failures:
      doc['errors'] = wall_cli.error_rows(args.failures)
    doc['wall_clock_seconds'] = round(time.time() - start, 1)
    for line in tables.imitation_results(doc):
      print(line, file=say)
    wall_cli.report_failures(args.failures, say)
    if args.json:
      wall_cli.write_json(args.json, doc)
    wall_cli.say_done(args, start, say)
  return _finish(args, doc)


def chains_main(args, say, start):
  """Runs and reports the chains of learners (--generations)."""
  progress = executor.progress(len(args.seeds), args.quiet)
  chains, stopped = run_chains(args, progress)
  with command.saving():
    progress.close()
    doc = tables.chains_summary(summarize(args, {}), chains, args.generations,
                                args.teacher_mode)
    if args.failures:
      doc['errors'] = wall_cli.error_rows(args.failures)
    doc['wall_clock_seconds'] = round(time.time() - start, 1)
    if stopped:
      doc['incomplete'] = {'chains_finished': len(doc['chains']),
                           'chains_planned': len(args.seeds)}
    for line in tables.imitation_results(doc):
      print(line, file=say)
    keep = not (stopped and not doc['chains'] and args.json != outputs.STDOUT
                and args.json and os.path.exists(args.json))
    if args.json and keep:
      wall_cli.write_json(args.json, doc)
    if stopped:
      kept = (f', kept in {args.json}' if keep else
              f', so {args.json} is left as it was') if args.json else ''
      sys.stderr.write(f'{wall_cli.signal_name()}: {len(doc["chains"])} of '
                       f'{len(args.seeds)} chains finished{kept}\n')
      sys.exit(interrupts.status())
    wall_cli.say_done(args, start, say)
  return _finish(args, doc)


if __name__ == '__main__':
  main()
