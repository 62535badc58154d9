"""The wall-building experiment of section 5, end to end.

    python -m tasks.wall --render out.mp4                 # case B, seed 0, as a video
    python -m tasks.wall --case all --runs 10 --out results/   # the paper's table, figures

A run is one episode of a case (A: teacher alone; B: learner observes one pass, then
teacher and learner build; C: learner observes one pass, then builds alone); its time to
build is the control steps from the episode's start until the wall is complete. Runs of
several seeds go to worker processes; the rendered runs (the first seed of each case)
run in this process and are written to one video. Ctrl-C (or SIGTERM) stops at once
and writes the runs finished so far to --json, marked incomplete (exit status 130, or
143 for SIGTERM); a second signal while they are written is ignored. A run that fails
(or runs past --time-limit) is an error row in --json (``errors``: its case, seed and
error) and the others go on; the exit status is then 1.
"""

import argparse
import json
import os
import signal
import sys
import time

import vimaxson_mj  # noqa: F401  (chooses the GL backend before dm_control loads)

from vimaxson_mj.infra import command
from vimaxson_mj.infra import executor
from vimaxson_mj.experiments import presets
from vimaxson_mj.infra import interrupts
from vimaxson_mj.experiments import wall as experiment
from vimaxson_mj.infra import outputs
from vimaxson_mj.reporting import wall_report


# ---- command line -------------------------------------------------------------------

JSON_HELP = ("write the results as JSON ('-': to standard output, the table and messages "
             'then to standard error)')


def add_settings_flags(p, default=presets.DEFAULT, what='the model'):
  """Adds --preset and --set (the settings of the experiment: `what`) to parser `p`."""
  p.add_argument('--preset', default=default, choices=tuple(presets.PRESETS),
                 metavar='NAME',
                 help=f'a named variant of {what} (docs/presets.md): '
                      f'{", ".join(presets.PRESETS)} (default %(default)s)')
  p.add_argument('--set', dest='assignments', action='append', default=[],
                 type=_assignment, metavar='FIELD=VALUE',
                 help='set one settings field over the preset, typed and checked '
                      '(repeatable; e.g. --set closest=each-half --set scenario=stray-green)')


def _assignment(text):
  """An argparse type for FIELD=VALUE (the field and value are checked once the
  settings are built)."""
  try:
    presets.parse_assignment(text)
  except ValueError as e:
    raise argparse.ArgumentTypeError(str(e)) from None
  return text


def settings_of(parser, args, base, shorthands=()):
  """`base` with the preset and the --set fields of `args` (the `shorthands`, 'FIELD=VALUE'
  texts of the command's own flags, first, then the retired flags in ``args.retired``);
  a bad one is the parser's error (exit 2)."""
  retired = retired_assignments(parser, getattr(args, 'retired', []), base)
  try:
    return presets.from_command_line(base, args.preset,
                                     [*shorthands, *retired, *args.assignments])
  except ValueError as e:
    parser.error(str(e))


def parse_with_retired(parser, argv):
  """`parser.parse_args(argv)`, keeping the arguments it does not know in ``retired``
  (the one-flag-per-field options of earlier releases, read by `retired_assignments`)."""
  args, args.retired = parser.parse_known_args(argv)
  return args


def retired_assignments(parser, words, base):
  """The 'FIELD=VALUE' texts of the retired flags `words` (``--closest each-half``,
  ``--no-bilateral``, ``--value-gated``: one per settings field of `base`), each with a
  note on standard error naming its --set; anything else is the parser's error."""
  known = presets.fields(base)
  out, k = [], 0
  while k < len(words):
    word = words[k]
    flag, _, value = word.partition('=')
    name = flag[2:].replace('-', '_') if flag.startswith('--') else None
    negated = name is not None and name.startswith('no_') and name[3:] in known
    if name in known and known[name].type is bool and not value:
      out.append(f'{name}=true')
    elif negated and known[name[3:]].type is bool and not value:
      out.append(f'{name[3:]}=false')
    elif name in known and not value and (k + 1 == len(words)
                                          or words[k + 1].startswith('--')):
      parser.error(f'{flag} needs a value (it is --set {name}=VALUE now)')
    elif name in known:
      if not value:
        k += 1
        value = words[k]
      out.append(f'{name}={value}')
    else:
      parser.error(f'unrecognized arguments: {" ".join(words[k:])}')
    sys.stderr.write(f'note: {word}{" " + value if value and "=" not in word else ""} '
                     f'is --set {out[-1]} now (docs/presets.md)\n')
    k += 1
  return out


#: The most runs per case (or chains) a command takes: its seeds are listed up front
#: (ten billion used to exhaust the memory before any run).
MAX_RUNS = 100_000


def _positive(name, minimum=1, maximum=None):
  """An argparse type for integers >= `minimum` (and <= `maximum`, unless None)."""
  def parse(text):
    try:
      value = int(text)
    except ValueError:
      raise argparse.ArgumentTypeError(f'{name} must be an integer, got {text!r}') from None
    if value < minimum:
      raise argparse.ArgumentTypeError(f'{name} must be >= {minimum}, got {value}')
    if maximum is not None and value > maximum:
      raise argparse.ArgumentTypeError(f'{name} must be <= {maximum}, got {value}')
    return value
  return parse


def build_parser():
  """The command line of the experiment."""
  p = argparse.ArgumentParser(prog='python -m tasks.wall', description=__doc__.split('\n\n')[0],
                              formatter_class=argparse.RawDescriptionHelpFormatter)
  p.add_argument('--case', default='B', type=str.upper, choices=('A', 'B', 'C', 'ALL'),
                 help='A: teacher alone; B: teacher and learner; C: learner alone after '
                      'observing; all: A, B and C (default: B)')
  p.add_argument('--seed', type=_positive('--seed', 0), default=0, help='first seed')
  p.add_argument('--runs', type=_positive('--runs', maximum=MAX_RUNS), default=1,
                 help='runs per case, seeds seed..seed+runs-1 (default 1)')
  p.add_argument('--wall-length', type=_positive('--wall-length'), default=None,
                 help='stop when the wall holds this many discs (--set wall_length; short '
                      'runs; default: when the wall is complete, joining the two ends)')
  add_settings_flags(p)
  add_run_flags(p, JSON_HELP)
  p.add_argument('--out', metavar='DIR',
                 help="write the table, Figure 7, 8, 9 and 10 images and CSV into DIR")
  p.add_argument('--scheduler', metavar='tcp://HOST:PORT',
                 help='run on this Dask distributed scheduler instead of local processes '
                      '(a rendered run stays here)')
  executor.add_timeout_flag(p)
  return p


def _check_outputs(args):
  """ValueError unless every output can be written now, each to its own file."""
  named = {}
  if args.out:
    outputs.check_folder(args.out, '--out')
    named.update({f'--out {name}': os.path.join(args.out, name)
                  for name in wall_report.FIGURE_FILES})
  outputs.check_video_and_json(args.render, args.json, named)


def add_run_flags(parser, json_help):
  """The flags a run command shares: --render, --frame-every, --json (`json_help`),
  --workers, --quiet."""
  positive = _positive
  parser.add_argument('--render', metavar='PATH.mp4',
                      help='video of the first seed of each case (top-down, with overlay)')
  parser.add_argument('--frame-every', type=positive('--frame-every'), default=20,
                      help='take a video frame every K control steps (default 20)')
  parser.add_argument('--json', metavar='PATH', help=json_help)
  parser.add_argument('--workers', type=positive('--workers'),
                      default=os.cpu_count() or 1,
                      help='worker processes for independent runs (default: the cores)')
  parser.add_argument('--quiet', action='store_true', help='no progress bar')
  executor.add_time_limit_flag(parser)


def parse_args(argv=None):
  """Parses and checks every flag before any simulation starts."""
  parser = build_parser()
  args = parse_with_retired(parser, argv)
  try:
    _check_outputs(args)
  except ValueError as e:
    parser.error(str(e))
  if args.scheduler:
    try:
      executor.check_scheduler(args.scheduler)
    except ValueError as e:
      parser.error(str(e))
  args.cases = list(experiment.CASES) if args.case == 'ALL' else [args.case]
  args.seeds = list(range(args.seed, args.seed + args.runs))
  shorthands = [f'{name}={value}' for name, value in
                (('wall_length', args.wall_length),)
                if value is not None]
  args.settings = settings_of(parser, args, experiment.Settings(), shorthands)
  args.max_steps, args.wall_length = args.settings.max_steps, args.settings.wall_length
  return args


# ---- running ------------------------------------------------------------------------

def run_job(job):
  """Worker: one (case, seed, settings) run; returns (its RunResult as a dict, its
  Figure 7 networks record)."""
  case, seed, settings = job
  run = experiment.Run(case, seed, settings)
  return run.run().as_dict(), run.figure7_networks.record


def run_all(args, progress):
  """Every (case, seed) run; rendered ones here, the rest in workers.

  Returns ({case: [result dict per seed]}, {(case, seed): Figure 7 networks record},
  interrupted, failures): after Ctrl-C the runs not finished are None and `interrupted`
  is true; a run that failed is None too, and in `failures` ([case, seed,
  executor.Failure], in the order they failed).
  """
  settings = args.settings
  results = {c: [None] * len(args.seeds) for c in args.cases}
  records, failures = {}, []
  rendered = [(c, args.seeds[0]) for c in args.cases] if args.render else []
  remote = [(c, s, settings) for c in args.cases for s in args.seeds
            if (c, s) not in rendered]
  unfinished = 0

  def record(case, seed, outcome):
    nonlocal unfinished
    if isinstance(outcome, executor.Failure):
      failures.append([case, seed, outcome])
    else:
      result, records[case, seed] = outcome
      results[case][args.seeds.index(seed)] = result
      unfinished += result['steps'] is None
    notes = [f'{n} {what}' for n, what in ((unfinished, 'not finished'),
                                           (len(failures), 'failed')) if n]
    if notes:
      progress.set_postfix_str(', '.join(notes), refresh=False)
    progress.update()

  try:
    with executor.mapped(run_job, remote, min(args.workers, len(remote)), args.scheduler,
                         on_error=executor.failure,
                         key=lambda job: f'wall-{job[0]}-{job[1]}',
                         scheduler_timeout=args.scheduler_timeout,
                         time_limit=args.time_limit) as finished:
      if rendered:
        render_video(args, rendered, record)
      for (case, seed, _), outcome in finished:
        record(case, seed, outcome)
  except KeyboardInterrupt:
    return results, records, True, failures
  return results, records, False, failures


def render_runs(args, rendered, record):
  """The `rendered` (case, seed) runs, here, into the video (which replaces the file at
  --render only once complete and verified); `record(case, seed, outcome)` takes each
  (a run that fails: an executor.Failure, the video going on to the next)."""
  from vimaxson_mj.reporting import video
  recorder = video.Recorder(args.render, args.frame_every)
  try:
    for case, seed in rendered:
      try:
        run = experiment.Run(case, seed, args.settings)
        recorder.watch(run)
        outcome = (run.run(on_step=recorder).as_dict(), run.figure7_networks.record)
      except Exception as e:  # noqa: BLE001 - a failed run is an error row
        if isinstance(e, outputs.OutputError) or recorder.failed():
          raise
        outcome = executor.Failure(f'{type(e).__name__}: {e}')
      record(case, seed, outcome)
  except BaseException:
    recorder.close(keep=False)
    raise
  recorder.close()


def render_video(args, rendered, record, render=None):
  """`render(args, rendered, record)` (default `render_runs`), a video that cannot be
  written said in one line and noted in ``args.video_error``, so the other runs go on and
  are kept."""
  args.video_error = None
  try:
    (render or render_runs)(args, rendered, record)
  except outputs.OutputError as e:
    args.video_error = str(e)
    sys.stderr.write(f'error: {e}\n')


def error_rows(failures):
  """The record's ``errors``: one row per failed run (its case, seed, error)."""
  return [{'case': case, 'seed': seed, 'error': f.error, 'timed_out': f.timed_out}
          for case, seed, f in failures]


def report_failures(failures, say):
  """One line per failed run on `say`."""
  for case, seed, f in failures:
    print(f'case {case} seed {seed}: {"timed out" if f.timed_out else "failed"}: '
          f'{f.error}', file=say)


def finished_only(results):
  """`results` without the runs that did not finish (cases with none left out)."""
  kept = {c: [r for r in runs if r is not None] for c, runs in results.items()}
  return {c: runs for c, runs in kept.items() if runs}


def write_json(path, doc):
  """Writes `doc` as JSON to `path` (atomically; '-': standard output), headed by what
  made it (`command.started`: the command line, code commit, date and platform)."""
  doc = {**command.started(), **doc}
  with outputs.atomic(path, what='--json') as f:
    json.dump(doc, f, indent=1)
    f.write('\n')


def interrupted(args, results, start, failures=()):
  """After Ctrl-C or SIGTERM: the finished runs to --json, marked incomplete (an earlier
  file is not replaced when none finished); one line on stderr. Returns the exit status."""
  planned = len(args.cases) * len(args.seeds)
  kept = finished_only(results)
  done = sum(len(runs) for runs in kept.values())
  where = 'nothing written (no --json)'
  if args.json and args.json != outputs.STDOUT and not done and os.path.exists(args.json):
    where = f'nothing finished, so {args.json} is left as it was'
  elif args.json:
    doc, _ = wall_report.summarize(kept, args.seeds, args.settings, args.preset)
    doc['incomplete'] = {
        'runs_finished': done, 'runs_planned': planned,
        'missing': [[c, s] for c, runs in results.items()
                    for s, r in zip(args.seeds, runs) if r is None]}
    if failures:
      doc['errors'] = error_rows(failures)
    doc['wall_clock_seconds'] = round(time.time() - start, 1)
    write_json(args.json, doc)
    where = (f'kept in {"standard output" if args.json == outputs.STDOUT else args.json}'
             ' (marked incomplete)')
  video = '; no video written' if args.render else ''
  failed = f', {len(failures)} failed' if failures else ''
  name = signal_name()
  sys.stderr.write(f'{name}: {done} of {planned} runs finished{failed}, {where}; '
                   f'{planned - done - len(failures)} dropped{video}\n')
  return interrupts.status()


def signal_name():
  """How the stop is named on stderr: 'interrupted' (SIGINT) or 'terminated' (SIGTERM)."""
  return 'terminated' if interrupts.received() == signal.SIGTERM else 'interrupted'


def say_done(args, start, say):
  """The last lines of a command: where the video went (or why it was not written), and
  how long it all took."""
  if args.render and not getattr(args, 'video_error', None):
    print(f'video written to {args.render}', file=say)
  print(f'done in {time.time() - start:.1f} s', file=say)


def main(argv=None):
  """Runs the experiment and writes what the flags ask for (`command.ending`: signals,
  output failures)."""
  with command.ending('python -m tasks.wall', argv):
    return _main(argv)


def _main(argv):
  """main() within `command.ending`."""
  args = parse_args(argv)
  say = sys.stderr if args.json == outputs.STDOUT else sys.stdout
  start = time.time()
  progress = executor.progress(len(args.cases) * len(args.seeds), args.quiet)
  try:
    results, records, stopped, failures = run_all(args, progress)
  except executor.SchedulerError as e:
    progress.close()
    sys.exit(f'error: {e}')
  with command.saving():
    progress.close()
    if stopped:
      sys.exit(interrupted(args, results, start, failures))
    doc, traces = wall_report.summarize(finished_only(results) if failures else results,
                                        args.seeds, args.settings, args.preset)
    if failures:
      doc['errors'] = error_rows(failures)
    doc['wall_clock_seconds'] = round(time.time() - start, 1)
    print(wall_report.table(doc), file=say)
    for line in wall_report.unfinished_lines(doc, args.max_steps, args.wall_length):
      print(line, file=say)
    report_failures(failures, say)
    if args.json:
      write_json(args.json, doc)
    if args.out:
      outputs.make_folder(args.out, '--out')
      summary = wall_report.write_figures(args.out, doc, traces, records)
      if summary:
        print(summary, file=say)
      print(f'figures and table written to {args.out}/', file=say)
      if args.json and args.json != outputs.STDOUT:
        # The record names the files made beside it, so results/INDEX.md can say what made
        # each of them.
        doc['outputs'] = outputs.relative(outputs.written(), args.json, drop=args.json)
        write_json(args.json, doc)
    say_done(args, start, say)
  if failures:
    sys.exit(f'{len(failures)} of {len(args.cases) * len(args.seeds)} runs failed '
             f'(the record lists them under "errors")')
  if getattr(args, 'video_error', None):
    sys.exit(1)
  return doc


if __name__ == '__main__':
  main()
