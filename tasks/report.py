"""Regenerates every table and number of the README and the docs site from the records in results/.

Run: python -m tasks.report            (rewrite the generated parts)
     python -m tasks.report --check    (exit 1, naming each file that differs)

Two kinds of generated text. A *block* sits between a marker line
``<!-- generated: NAME ARG... -->`` and ``<!-- end generated -->`` in README.md or any
page under docs/; NAME is one of `BLOCKS`, its arguments name the records it reads, and
the text between the markers is rewritten from them (the prose around it states no
figure). A *page* is a whole file: docs/studies/<study>.md from the study file and the
rows of its record, and results/INDEX.md, the list of every file in results/ with what
its record says of its command, code, platform and date. `--check` rewrites nothing; it exits 1 when any of them
differs from what the records give.
"""

import argparse
import collections
import csv
import json
import os
import re
import sys

from vimaxson_mj.reporting import stats

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

#: The wall records of this release, pooled for every headline figure (seeds 0-29).
WALL_RECORDS = ('results/current/results.json', 'results/current/seeds-10-19.json',
                'results/current/seeds-20-29.json')

BLOCK = re.compile(r'(?P<open><!-- generated: (?P<spec>[^\n]*?) -->\n)(?P<body>.*?)'
                   r'(?P<close><!-- end generated -->)', re.S)

#: The study reports shown one page each (folder under results/current/studies/).
STUDIES_DIR = 'results/current/studies'


# ---------------------------------------------------------------------------- records

def _load(root, path):
  with open(os.path.join(root, path)) as f:
    return json.load(f)


def _read(root, path):
  with open(os.path.join(root, path)) as f:
    return f.read()


def pooled(root, paths):
  """{case: [run details]} over the wall records `paths` (their seeds must not overlap)."""
  runs = {}
  for path in paths:
    for case, summary in _load(root, path)['cases'].items():
      seen = {r['seed'] for r in runs.get(case, [])}
      detail = summary['runs_detail']
      if seen & {r['seed'] for r in detail}:
        raise ValueError(f'{path}: case {case} repeats seeds of an earlier record')
      runs.setdefault(case, []).extend(detail)
  return runs


def _steps(detail):
  return [r['steps'] for r in detail]


def _seeds(detail):
  seeds = sorted(r['seed'] for r in detail)
  return f'{seeds[0]}-{seeds[-1]}' if seeds == list(range(seeds[0], seeds[-1] + 1)) else \
      ', '.join(map(str, seeds))


def _ci(mean, low, high, digits=0):
  return f'{stats.fmt(mean, digits)} [{stats.fmt(low, digits)}, {stats.fmt(high, digits)}]'


def _straightness(detail):
  return stats.mean_ci([r['straightness'] for r in detail if r.get('straightness') is not None])


def _platform_line(root, paths):
  """Where the records were made, from their own "platform" entries."""
  seen = []
  for path in paths:
    doc = _load(root, path)
    for start in doc.get('made_by', [doc]):       # a study's provenance.json: each start
      platform = start.get('platform')
      if platform not in seen:
        seen.append(platform)
  if None in seen:
    return 'platform: not recorded in every record'
  parts = [f"{p['cpu']} (numpy SIMD: {', '.join(s for s in p['simd'] if s.startswith('AVX')) or 'no AVX'}), "
           f"Python {p['python']}, numpy {p['numpy']}, MuJoCo {p['mujoco']}, "
           f"dm_control {p['dm_control']}" for p in seen]
  return 'platform: ' + '; '.join(parts)


def ratio(runs, num, den='A'):
  """(ratio, low, high) of mean time to build, bootstrap 95% interval (`stats.ratio_ci`)."""
  return stats.ratio_ci(_steps(runs[num]), _steps(runs[den]))


def paper_means(root, path):
  doc = _load(root, path)
  return {case: summary['paper_mean_steps'] for case, summary in doc['cases'].items()}


# ---------------------------------------------------------------------------- blocks

def block_wall_headline(root, *paths):
  """The headline table: the wall records pooled, per case, then B/A and C/A."""
  paths = paths or WALL_RECORDS
  runs = pooled(root, paths)
  paper = paper_means(root, paths[0])
  out = ['| case | seeds | complete walls | mean time to build, steps [95% CI] | paper | '
         'straightness, agent diameters [95% CI] | misplaced drops (all runs) |',
         '|---|---|---|---|---|---|---|']
  for case in ('A', 'B', 'C'):
    detail = runs[case]
    done = stats.finished(_steps(detail))
    out.append(f'| {case} | {_seeds(detail)} | {len(done)}/{len(detail)} | '
               f'{_ci(*stats.mean_ci(done))} | {stats.fmt(paper[case], 1)} | '
               f'{_ci(*_straightness(detail), digits=2)} | '
               f'{sum(r["misplaced_drops"] for r in detail)} |')
  out.append('')
  for case in ('B', 'C'):
    r, low, high = ratio(runs, case)
    out.append(f'- {case}/A: **{r:.2f}** [95% CI {low:.2f}, {high:.2f}] '
               f'(paper {paper[case] / paper["A"]:.2f})')
  first = {c: sum(bool(r.get('figure7_first_pass')) for r in runs[c]) for c in ('B', 'C')}
  out.append(f'- Figure 7 networks after the first observed pass: B {first["B"]}/{len(runs["B"])}, '
             f'C {first["C"]}/{len(runs["C"])}')
  out.append(f'- {_platform_line(root, paths)}')
  out.append('- records: ' + ', '.join(f'`{p}`' for p in paths) + '; pooled by '
             '`python -m tasks.pool ' + ' '.join(paths) + '`')
  return '\n'.join(out)


def block_wall_seed_sets(root, *paths):
  """One row per wall record (seed set), then the pooled row."""
  paths = paths or WALL_RECORDS
  out = ['| seeds | A | B | C | straightness A / B / C | B/A [95% CI] | C/A [95% CI] |',
         '|---|---|---|---|---|---|---|']
  rows = [(p, pooled(root, [p])) for p in paths] + [('pooled', pooled(root, paths))]
  for name, runs in rows:
    cells = []
    for case in ('A', 'B', 'C'):
      done = stats.finished(_steps(runs[case]))
      cells.append(f'{stats.fmt(stats.mean(done))}, {len(done)}/{len(runs[case])}')
    straight = ' / '.join(stats.fmt(_straightness(runs[c])[0], 2) for c in 'ABC')
    ratios = ['{:.2f} [{:.2f}, {:.2f}]'.format(*ratio(runs, c)) for c in 'BC']
    label = _seeds(runs['A']) + (' pooled' if name == 'pooled' else '')
    out.append(f'| {label} | ' + ' | '.join(cells) + f' | {straight} | ' + ' | '.join(ratios) + ' |')
  return '\n'.join(out)


def block_printed(root, path):
  """What a `tasks.survival` or `tasks.imitate` record's command printed of its results,
  made again from the record by the command's own table functions."""
  from vimaxson_mj.reporting import tables
  doc = _load(root, path)
  if 'groups' in doc:
    lines = [tables.survival_table(doc)]
  elif 'pass' in doc:
    lines = tables.imitation_header(doc) + [''] + tables.imitation_results(doc)
  else:
    raise ValueError(f'{path}: neither a tasks.survival nor a tasks.imitate record')
  made = f'`{doc["command"]}`' if doc.get('command') else 'its command (not recorded)'
  text = '\n'.join(lines).rstrip()
  return f'`{path}`, as {made} printed it:\n\n```\n{text}\n```'


def block_figure7_table_md(root, path):
  """The Figures 8-9 lines of a wall command's table.md, as a list."""
  text = _read(root, path)
  start = text.index('Figures 8-9')
  lines = text[start:].strip().splitlines()
  return f'{lines[0]} (`{path}`)\n\n' + '\n'.join(lines[1:])


def _study_rows(root, name):
  """The rows of a study's record, as CSV text cells."""
  with open(os.path.join(root, STUDIES_DIR, name, 'results.csv'), newline='') as f:
    return list(csv.DictReader(f))


def _trace_summary(root, path):
  """{case: complete, runs, misplaced, red_greened} of a `tasks.stray_trace` record."""
  out = {}
  for r in _load(root, path)['runs']:
    case = out.setdefault(r['case'], dict(complete=0, runs=0, misplaced=0, red_greened=0))
    case['runs'] += 1
    case['complete'] += r['steps'] is not None
    case['misplaced'] += r['misplaced']
    case['red_greened'] += r['greened'].get('red', 0)
  return out


def _survival(root, path):
  return _load(root, path)['groups']


def _mean_ci_dict(entry, digits=0):
  return f'{_ci(entry["mean"], *entry["ci95"], digits=digits)} (n {entry["n"]})'


def replication_rows(root):
  """The replication report's claims: (claim, the paper, measured, verdict, why) each."""
  runs = pooled(root, WALL_RECORDS)
  paper = paper_means(root, WALL_RECORDS[0])
  n = {c: len(runs[c]) for c in 'ABC'}
  done = {c: stats.finished(_steps(runs[c])) for c in 'ABC'}
  wall_cmd = '`python -m tasks.wall --case all --runs 10 [--seed 10 / 20]`, pooled by `tasks.pool`'
  rows = []

  first = {c: sum(bool(r.get('figure7_first_pass')) for r in runs[c]) for c in 'BC'}
  ok = first['B'] == n['B'] and first['C'] == n['C']
  rows.append(('Figure 7 after one pass', 'the learner builds its Sequence and Interaction '
               'networks from a single observed pass',
               f'Figure 7\'s networks after the first pass: B {first["B"]}/{n["B"]}, '
               f'C {first["C"]}/{n["C"]} seeds; {wall_cmd}',
               'reproduced' if ok else 'partly',
               'every learner' if ok else 'some learners needed more than one pass'))

  b, bl, bh = ratio(runs, 'B')
  rows.append(('B < A', f'teacher and learner build faster than the teacher alone '
               f'(B/A {paper["B"] / paper["A"]:.2f})',
               f'B/A {b:.2f} [{bl:.2f}, {bh:.2f}]; A {_ci(*stats.mean_ci(done["A"]))}, '
               f'B {_ci(*stats.mean_ci(done["B"]))} steps; {wall_cmd}',
               'reproduced' if bh < 1 else 'not',
               'the interval lies below 1' + (
                   ' and holds the paper\'s ratio' if bl <= paper['B'] / paper['A'] <= bh
                   else f', the paper\'s {paper["B"] / paper["A"]:.2f} outside it')))

  c, cl, ch = ratio(runs, 'C')
  p = paper['C'] / paper['A']
  verdict = 'reproduced' if cl <= p <= ch else ('partly' if cl > 1 else 'not')
  rows.append(('A < C', f'the learner alone is slower than the teacher (C/A {p:.2f})',
               f'C/A {c:.2f} [{cl:.2f}, {ch:.2f}]; C {_ci(*stats.mean_ci(done["C"]))} steps; '
               f'{wall_cmd}', verdict,
               (f'the interval lies above 1 but well below the paper\'s {p:.2f}: the learner '
                'alone takes a little longer than the teacher, not half again'
                if verdict == 'partly' else
                'the interval holds the paper\'s ratio' if verdict == 'reproduced' else
                'the interval holds 1')))

  table_md = _read(root, 'results/current/table.md')
  m250 = re.search(r'step 250: .*? in (\d+) of (\d+) .*?medians BAL->TL ([\d.]+), '
                   r'BAR->TR ([\d.]+)', table_md)
  m1800 = re.search(r'step 1800: .*?both above 0.9 in (\d+) of (\d+)', table_md)
  mfwd = re.search(r'largest rise of a weight ([\d.]+); a weight above 0.5 at the end in '
                   r'(\d+) of (\d+)', table_md)
  held = (float(m250.group(3)) > 0.9 and m1800.group(1) == m1800.group(2)
          and mfwd.group(2) == '0')
  kinematic = _load(root, FIGURES89_RECORD)
  k, k_seeds = kinematic['learnings']['default']['all-centred'], kinematic['seeds']
  rows.append(('Figures 8 and 9', 'the angle weights BAL->TL, BAR->TR rise quickly; the '
               'distance weights rise to 1 more slowly; Move_Forward does not rise',
               f'step 250: medians {m250.group(3)} and {m250.group(4)}, the two largest in '
               f'{m250.group(1)} of {m250.group(2)}; step 1800: both distance weights above '
               f'0.9 in {m1800.group(1)} of {m1800.group(2)} learners that reach it; '
               f'Move_Forward: largest rise {mfwd.group(1)}, above 0.5 in {mfwd.group(2)} of '
               f'{mfwd.group(3)}; case C seeds 0-9, `results/current/table.md`. The Policy '
               f'rule alone in the kinematic world, today\'s learning, seeds '
               f'{k_seeds[0]}-{k_seeds[-1]}: the two largest at 250 in {k["angle_first_250"]} '
               f'of {len(k_seeds)}, both distance weights above 0.9 at 1800 in '
               f'{k["dist_both_above_0.9"]}, a Move_Forward weight above 0.5 in '
               f'{k["mf_above_0.5"]} (`{FIGURES89_RECORD}`)',
               'reproduced' if held else 'partly',
               'all three shapes hold; "both rise" is one finding under bilateral learning, '
               'and only 10 seeds carry the traces' if held else 'a shape does not hold'))

  straight = {c: _straightness(runs[c]) for c in 'ABC'}
  all_done = all(len(done[c]) == n[c] for c in 'ABC')
  learners_worse = all(straight[c][1] > straight['A'][2] for c in 'BC')
  rows.append(('Figure 10\'s completed walls', 'each case completes a wall joining the two '
               'ends',
               'complete walls ' + ', '.join(f'{c} {len(done[c])}/{n[c]}' for c in 'ABC') +
               '; straightness (agent diameters) ' +
               ', '.join(f'{c} {_ci(*straight[c], digits=2)}' for c in 'ABC') + f'; {wall_cmd}',
               'reproduced' if all_done and not learners_worse else 'partly',
               ('walls complete' if all_done else 'not every run completes its wall') +
               ('; the learners\' walls are less straight than the teacher\'s (intervals apart)'
                if learners_worse else '')))

  study = _study_rows(root, 'conjunctive')
  def point(scenario, conj):
    rows_ = [r for r in study if r['scenario'] == scenario and r['conjunctive'] == conj]
    return (sum(r['finished'] == 'True' for r in rows_), len(rows_),
            stats.mean([float(r['misplaced_drops']) for r in rows_]))
  stray, default = point('stray-green', 'none'), point('default', 'none')
  rows.append(('Section 6.1\'s failure', 'an agent carrying red that bumps a stray green '
               'disc colours its disc green and drops it in the wrong place',
               f'stray green 0.45 m before brown, simple detection: {stray[0]}/{stray[1]} walls, '
               f'{stray[2]:.1f} misplaced drops a run (default scene {default[0]}/{default[1]}, '
               f'{default[2]:.1f}); cases A-C seeds 0-4, '
               '`python -m tasks.fidelity tasks/studies/conjunctive.toml`',
               'reproduced' if stray[2] > 10 * max(default[2], 0.1) else 'partly',
               'the stray disc misplaces the drops as the paper says'))

  band_none = _trace_summary(root, 'results/stray-band/conjunctive-none.json')
  band_all = _trace_summary(root, 'results/stray-band/conjunctive-all.json')
  near = _trace_summary(root, 'results/stray-band/old-stray-green-conjunctive-all.json')
  greened_none = sum(v['red_greened'] for v in band_none.values())
  greened_all = sum(v['red_greened'] for v in band_all.values()) + \
      sum(v['red_greened'] for v in near.values())
  walls = lambda s: f'{sum(v["complete"] for v in s.values())}/{sum(v["runs"] for v in s.values())}'
  rows.append(('Future work: conjunctive detection (section 6.2)', 'detection nodes for '
               'conjunctions would stop the stray disc\'s wrong drops',
               f'red discs coloured green: {greened_none} with simple detection, '
               f'{greened_all} with conjunctions (stray on the carriers\' way and 0.45 m before '
               f'brown); walls completed beside the stray: {walls(band_all)} on the carriers\' '
               f'way, {walls(near)} 0.45 m before brown (simple detection {walls(band_none)}); '
               'seeds 0-4, `python -m tasks.stray_trace --case all --runs 5 --scenario '
               'stray-green[-band] --conjunctive all|none`',
               'reproduced' if greened_all == 0 else 'partly',
               'no red disc is coloured green at the stray, which is what conjunctions are '
               'for; walls beside the stray are still often not completed (measured, not '
               'forced)'))

  vic = _survival(root, 'results/current/survival/vicarious-30.json')
  food = {k: vic[k]['vicarious_food']['1'] for k in ('vicarious', 'naive')}
  sharp = {k: vic[k]['vicarious_sharp']['-1'] for k in ('vicarious', 'naive')}
  sooner = vic['vicarious']['felt_to_meal']['ci95'][1] < vic['naive']['felt_to_meal']['ci95'][0]
  rows.append(('Vicarious learning', 'an agent that sees another grin or grimace learns to '
               'value what that one touched',
               f'after watching: food valued + by {food["vicarious"]}/{vic["vicarious"]["runs"]} '
               f'(naive {food["naive"]}), sharp valued - by {sharp["vicarious"]}/'
               f'{vic["vicarious"]["runs"]} (naive {sharp["naive"]}); first meal after hunger '
               f'is felt {_mean_ci_dict(vic["vicarious"]["felt_to_meal"])} steps against naive '
               f'{_mean_ci_dict(vic["naive"]["felt_to_meal"])}; seeds 0-29, `python -m '
               'tasks.survival --experiment vicarious --runs 30`',
               'reproduced' if sooner and food['vicarious'] == vic['vicarious']['runs'] else 'partly',
               'the paper gives no figure; the values are learned in every run and the '
               'watchers eat sooner once hungry' if sooner else 'values learned, meals not sooner'))

  inter = _survival(root, 'results/current/survival/interrupted.json')
  parts = []
  for group, g in inter.items():
    parts.append(f'{group}: out of order in {g["out_of_order_count"]}/{g["runs"]}, '
                 f'Figure 7 at the end of observation {g["figure7_count"]}/{g["runs"]} '
                 f'(first pass alone {g["figure7_first_pass_count"]}/{g["runs"]})')
  late = [r for g in inter.values() for r in g['results'] if not r['figure7_first_pass']]
  late_ok = sum(bool(r['figure7']) for r in late)
  disorder = [r for g in inter.values() for r in g['results'] if r['out_of_order']]
  disorder_ok = sum(bool(r['figure7']) for r in disorder)
  complete = late_ok == len(late) and disorder_ok == len(disorder)
  rows.append(('Learning in any order', 'a learner interrupted while watching picks up the '
               'missed part later, out of order',
               '; '.join(parts) + '; seeds 0-19, small arena, `python -m tasks.survival '
               '--experiment interrupted --runs 20`', 'reproduced' if complete else 'partly',
               f'of the learners whose first pass fell short, {late_ok} of {len(late)} end '
               f'with Figure 7\'s networks from later passes; of those that saw the sequence '
               f'out of order, {disorder_ok} of {len(disorder)}'))

  build = _survival(root, 'results/current/survival/build.json')
  rows.append(('Future work built: survival while building', 'the agents are to build '
               '"while maintaining their survival" (section 1)',
               ', '.join(f'{c} {g["steps"]["n"]}/{g["runs"]} walls, starvations '
                         f'{g["starvations"]["mean"]:.2f}' for c, g in build.items()) +
               '; seeds 0-4, default arena, `python -m tasks.survival --experiment build --runs 5`',
               'built', 'an extension the paper motivates but does not measure'))

  seq = []
  for name in ('fetch', 'paint', 'relay'):
    doc = _load(root, f'results/current/imitate/{name}.json')
    cases = doc['cases']
    done = ', '.join(f'{c} {v["finished"]}/{v["runs"]}' for c, v in cases.items())
    predicted = ', '.join(f'{c} {v["as_predicted"]}/{v["runs"]}' for c, v in cases.items()
                          if 'as_predicted' in v)
    seq.append(f'{name}: completed {done}; networks as predicted after one pass {predicted}')
  rows.append(('Future work built: any goal sequence', 'goal sequence learning is not '
               'specific to walls (section 4)', '; '.join(seq) +
               '; seeds 0-9, `python -m tasks.imitate tasks/sequences/NAME.toml --case all --runs 10`',
               'built', 'an extension: each shipped sequence learned from one pass'))

  return rows


def block_replication(root):
  """The replication report's claims table: paper, measured, verdict with its reason."""
  out = ['| claim | the paper | measured (95% CI; seeds pooled) | verdict | why |',
         '|---|---|---|---|---|']
  out += [f'| {a} | {b} | {c} | **{d}** | {e} |' for a, b, c, d, e in replication_rows(root)]
  out.append('')
  cited = list(WALL_RECORDS) + [f'{STUDIES_DIR}/conjunctive/provenance.json'] + [
      f'results/stray-band/{n}.json' for n in ('conjunctive-none', 'conjunctive-all',
                                               'old-stray-green-conjunctive-all')] + [
      f'results/current/survival/{n}.json' for n in ('vicarious-30', 'interrupted', 'build')
  ] + [f'results/current/imitate/{n}.json' for n in ('fetch', 'paint', 'relay')]
  out.append(f'{_platform_line(root, cited).replace("platform: ", "Platform of every record cited: ", 1)}'
             ' (`results/INDEX.md` gives each record\'s command, commit and date).')
  return '\n'.join(out)


def block_verdicts(root):
  """The replication report's verdicts, a line a claim (the README's summary)."""
  return '\n'.join(f'- **{claim}**: {verdict}; {why}.'
                   for claim, _, _, verdict, why in replication_rows(root))


def block_study_table(root, name):
  """A study's summary table (`study.report.summary_table`), with its record named."""
  from vimaxson_mj.study import report as study_report
  study, rows = study_record(root, name)
  return (study_report.summary_table(study, rows).rstrip() +
          f'\n\n(`{STUDIES_DIR}/{name}/results.csv`)')


def block_benchmarks(root, path):
  """The benchmark record: the fresh clone's times, then each bench's output."""
  doc = _load(root, path)
  p = doc['platform']
  out = [f'Recorded {doc["date"]} at commit `{doc["commit"][:10]}` on {p["cpu"]} '
         f'({doc["cores"]} cores), Python {p["python"]}, numpy {p["numpy"]}, MuJoCo '
         f'{p["mujoco"]}, dm_control {p["dm_control"]}; load average '
         f'{doc["load_before"][0]:.1f} before, {doc["load_after"][0]:.1f} after; '
         f'command `{doc["command"]}` (`{path}`).', '']
  fresh = doc.get('fresh_clone')
  if fresh:
    out += ['| a new user\'s step (fresh clone, fresh venv) | seconds | exit status |',
            '|---|---|---|']
    out += [f'| `{s["command"]}` | {s["seconds"]:.0f} | {s["exit_status"]} |'
            for s in fresh.values()]
    out.append('')
  for bench in doc['benches']:
    out += [f'**{bench["what"]}** (`{bench["command"]}`, {bench["seconds"]:.0f} s, exit '
            f'{bench["exit_status"]}):', '', '```', *bench['output'], '```', '']
  return '\n'.join(out).rstrip()


def block_first_run(root, path):
  """One sentence: how long the README's two steps took in a fresh clone, and where."""
  doc = _load(root, path)
  fresh = doc['fresh_clone']
  return (f'Measured in a fresh clone and venv on {doc["platform"]["cpu"]} '
          f'({doc["cores"]} cores, load {doc["load_before"][0]:.1f}, packages from the '
          f'machine\'s local index): install {fresh["install"]["seconds"]:.0f} s, then the '
          f'run {fresh["first_run"]["seconds"]:.0f} s (`{path}`).')


def block_main_run(root, path='results/current/results.json'):
  """One sentence: when case B seed 0 completes its wall (the main command's run)."""
  detail = {r['seed']: r for r in _load(root, path)['cases']['B']['runs_detail']}[0]
  return (f'Case B seed 0 (the main command\'s run) completes its wall of '
          f'{detail["wall_discs"]} discs at step {detail["steps"]} with the pinned versions on '
          f'this release\'s machine (`{path}`).')


def block_record_commands(root, *paths):
  """The command lines the records name (the wall records by default), one a line."""
  out = ['```']
  for path in paths or WALL_RECORDS:
    command = _load(root, path).get('command')
    if not command:
      raise ValueError(f'{path}: the record names no command')
    out.append(command)
  return '\n'.join(out + ['```'])


def block_learned_networks(root, name):
  """A table of docs/learned-networks.md (`reporting.learned_networks.blocks`) from the
  records in results/learned-networks/."""
  from vimaxson_mj.reporting import learned_networks
  tables = learned_networks.blocks(os.path.join(root, 'results', 'learned-networks'))
  if name not in tables:
    raise ValueError(f'learned-networks {name}: no such table (known: '
                     f'{", ".join(sorted(tables))})')
  return tables[name]


#: The kinematic world's Figures 8-9 record (tests/brain/figures89.py --json).
FIGURES89_RECORD = 'results/current/brain/figures89.json'
#: The rows of the kinematic Figures 8-9 table: (label, how a rule's summary gives it).
FIGURES89_ROWS = (
    ('(a) BAL->TL, BAR->TR the two largest of 12 at 250', lambda m: m['angle_first_250']),
    ('the largest of 12 at 250 is BAL->TL or BAR->TR', lambda m: m['largest_is_angle_250']),
    ('both BAL->TL and BAR->TR above 0.5 at 250', lambda m: m['both_angle_above_0.5_250']),
    ('distance weight below the same side\'s angle weight at 250 (of 2 x seeds)',
     lambda m: m['dist_below_angle_250']),
    ('(b) BDL->TL at 1800: median / min',
     lambda m: f'{m["bdl_tl_median"]:.2f} / {m["bdl_tl_min"]:.2f}'),
    ('(b) BDR->TR at 1800: median / min',
     lambda m: f'{m["bdr_tr_median"]:.2f} / {m["bdr_tr_min"]:.2f}'),
    ('both distance weights above 0.9 at 1800', lambda m: m['dist_both_above_0.9']),
    ('(c) largest rise of a Move_Forward weight by 1800', lambda m: f'{m["mf_max_rise"]:.2f}'),
    ('(c) seeds with a Move_Forward weight above 0.5 at 1800', lambda m: m['mf_above_0.5']),
    ('discs reached in the run (median)', lambda m: f'{m["touches_median"]:g}'),
)
FIGURES89_RULES = {'all-centred': "'all', centred", 'all': "'all', uncentred",
                   'turns': "'turns'", 'none': "'none'"}


def block_figures89(root, path):
  """The kinematic world's Figures 8-9 figures, a table per learning (today's defaults,
  the earlier ones), a column per exploration rule, from `tests/brain/figures89.py`'s
  record."""
  doc = _load(root, path)
  seeds = doc['seeds']
  out = []
  for learning, title in (('default', 'today\'s learning (the model: bilateral, scaled '
                                      'turns, centred noise)'),
                          ('earlier', 'the earlier learning (one-sided, clipped turns, '
                                      'uncentred noise; what the tests assert)')):
    rules = doc['learnings'][learning]
    out += [f'Under {title}, seeds {seeds[0]}-{seeds[-1]}:', '',
            '| figure | ' + ' | '.join(FIGURES89_RULES[r] for r in rules) + ' |',
            '|---|' + '---|' * len(rules)]
    out += [f'| {label} | ' + ' | '.join(str(get(rules[r])) for r in rules) + ' |'
            for label, get in FIGURES89_ROWS]
    out.append('')
  p = doc['platform']
  out.append(f'Record `{path}`: `{doc["command"]}` at commit `{str(doc["commit"])[:10]}`, '
             f'{doc["date"]}, on {p["cpu"]} (numpy {p["numpy"]}).')
  return '\n'.join(out)


BLOCKS = {
    'wall-headline': block_wall_headline,
    'wall-seed-sets': block_wall_seed_sets,
    'printed': block_printed,
    'figures-8-9': block_figure7_table_md,
    'replication': block_replication,
    'verdicts': block_verdicts,
    'figures89': block_figures89,
    'learned-networks': block_learned_networks,
    'record-commands': block_record_commands,
    'study-table': block_study_table,
    'benchmarks': block_benchmarks,
    'first-run': block_first_run,
    'main-run': block_main_run,
}


def fill(text, root, name='<text>'):
  """`text` with every generated block rewritten from the records."""
  def one(m):
    spec = m.group('spec').split()
    if not spec or spec[0] not in BLOCKS:
      raise ValueError(f'{name}: unknown generated block {m.group("spec")!r} '
                       f'(known: {", ".join(sorted(BLOCKS))})')
    body = BLOCKS[spec[0]](root, *spec[1:])
    return m.group('open') + body.rstrip('\n') + '\n' + m.group('close')
  return BLOCK.sub(one, text)


# ---------------------------------------------------------------------------- pages

def study_record(root, name):
  """(Study, its rows) of results/current/studies/`name`: the study file
  tasks/studies/`name`.toml as it is now, the rows of its folder's results.csv."""
  from vimaxson_mj import study as study_lib
  spec = os.path.join(root, 'tasks', 'studies', f'{name}.toml')
  if not os.path.exists(spec):
    raise ValueError(f'{STUDIES_DIR}/{name}: no study file tasks/studies/{name}.toml')
  study = study_lib.load(spec)
  ids = {j.run_id for j in study.jobs}
  rows = [r for r in study_lib.Table(os.path.join(root, STUDIES_DIR, name), read_only=True).rows
          if r['run_id'] in ids]
  return study, rows


def study_page(root, name):
  """docs/studies/<name>.md: the study's report (`study.report.markdown`) made from the
  study file as it is now and the rows of its record, its plots shown from results/."""
  from vimaxson_mj.study import report as study_report
  folder = f'{STUDIES_DIR}/{name}'
  study, rows = study_record(root, name)
  plots = sorted(f for f in os.listdir(os.path.join(root, folder)) if f.endswith('.png'))
  text = study_report.markdown(study, rows, plots)
  # Its plots are listed as links to files beside it: shown here as images from results/.
  text = re.sub(r'^- \[([^\]]*)\]\(([^)/]+\.png)\)$', rf'![\1](../{folder}/\2)', text,
                flags=re.M)
  head = (f'<!-- Generated by python -m tasks.report from tasks/studies/{name}.toml and '
          f'{folder}/; edit the study, not this page. -->\n\n')
  command = (f'\n\nMade by `python -m tasks.fidelity tasks/studies/{name}.toml --out '
             f'{folder}`; its rows are `{folder}/results.csv` (each row names its '
             '`code_version`, a hash of the simulation code), and '
             f'`{folder}/provenance.json` names each start of the study with its commit, '
             'platform and date.\n')
  return head + text.rstrip() + command


#: The RL benchmark's record, and the page made from it.
RL_RECORD = 'results/rl-benchmark/record.json'


def rl_benchmark_page(root):
  """docs/environments/benchmark.md from the RL benchmark's record (`bench_rl.page`)."""
  import importlib.util
  spec = importlib.util.spec_from_file_location(
      'bench_rl', os.path.join(ROOT, 'benchmarks', 'bench_rl.py'))
  bench_rl = importlib.util.module_from_spec(spec)
  spec.loader.exec_module(bench_rl)
  return bench_rl.page(_load(root, RL_RECORD))


def studies(root):
  folder = os.path.join(root, STUDIES_DIR)
  return sorted(d for d in os.listdir(folder)
                if os.path.exists(os.path.join(folder, d, 'results.csv')))


NOT_RECORDED = 'not recorded'


def made_by(root):
  """{path under results/: the record (a JSON dict) that says what made it}: every JSON
  record itself, each file a record lists in its `outputs` (paths relative to the
  record's folder), and a study folder's files from its provenance.json."""
  results = os.path.join(root, 'results')
  found = {}
  for folder, dirs, names in os.walk(results):
    for name in names:
      if not name.endswith('.json'):
        continue
      path = os.path.join(folder, name)
      try:
        with open(path) as f:
          doc = json.load(f)
      except (OSError, ValueError):
        continue
      if not isinstance(doc, dict):
        continue
      if 'made_by' in doc:                       # a study folder's provenance.json
        doc = dict(doc['made_by'][-1], starts=doc['made_by']) if doc['made_by'] else {}
      rel = os.path.relpath(path, results)
      found[rel] = doc
      for out in doc.get('outputs', ()) if isinstance(doc.get('outputs'), list) else ():
        found.setdefault(os.path.normpath(os.path.relpath(os.path.join(folder, out),
                                                          results)), doc)
  for folder, dirs, names in os.walk(results):
    if 'provenance.json' in names:
      doc = found[os.path.relpath(os.path.join(folder, 'provenance.json'), results)]
      for name in names:
        found.setdefault(os.path.relpath(os.path.join(folder, name), results), doc)
  return found


def _platform_cell(p):
  return (f'{p.get("cpu")}, numpy {p.get("numpy")}, MuJoCo {p.get("mujoco")}'
          if isinstance(p, dict) else None)


def _provenance(records, rel):
  """(command, code, platform, date) of results/`rel` as its record says."""
  doc = records.get(rel) or {}
  starts = doc.get('starts') or [doc]
  def cell(values):
    values = list(dict.fromkeys(v for v in values if v))
    return '; '.join(values) if values else None
  commands = cell(f'`{s["command"]}`' for s in starts if s.get('command'))
  return (commands or NOT_RECORDED, cell(s.get('commit') for s in starts) or NOT_RECORDED,
          cell(_platform_cell(s.get('platform')) for s in starts) or NOT_RECORDED,
          cell(s.get('date') for s in starts) or NOT_RECORDED)


def index_page(root):
  """results/INDEX.md: every file under results/ with its provenance."""
  files = []
  for folder, dirs, names in os.walk(os.path.join(root, 'results')):
    dirs.sort()
    for name in sorted(names):
      files.append(os.path.relpath(os.path.join(folder, name), os.path.join(root, 'results')))
  files = sorted(set(files) | {'INDEX.md'})       # the index lists itself, written or not
  records = made_by(root)
  out = ['<!-- Generated by python -m tasks.report from the files in results/; do not edit. -->',
         '', '# results/: every file, and what made it', '',
         'The current record set is `results/current/`; `results/stray-band/` holds the '
         'stray-disc traces, `results/learned-networks/` the learned Model and Detection '
         'Networks and `results/rl-benchmark/` the RL baselines, all cited by the docs. Each '
         'row gives what the file\'s record says made it: a JSON record names its command, '
         'the git commit of the code (`+changes`: the tracked files differed from it) and '
         'the platform and date it started; a figure or table names the record that lists '
         'it among its `outputs`; a study folder\'s files take its `provenance.json`, which '
         'lists every start of the study (a resumed study has several). Where a record says '
         f'nothing, the cell says "{NOT_RECORDED}" rather than guess.', '',
         '| file | command | code | platform | date |', '|---|---|---|---|---|']
  for rel in files:
    if rel == 'INDEX.md':
      out.append('| `INDEX.md` | `python -m tasks.report` | - | - | - |')
      continue
    command, code, platform, date = _provenance(records, rel)
    out.append(f'| `{rel}` | {command} | {code} | {platform} | {date} |')
  return '\n'.join(out) + '\n'


# ---------------------------------------------------------------------------- files

def marked_files(root):
  """README.md and every markdown page under docs/ (relative paths)."""
  found = ['README.md']
  for folder, dirs, names in os.walk(os.path.join(root, 'docs')):
    dirs.sort()
    found += [os.path.relpath(os.path.join(folder, n), root) for n in sorted(names)
              if n.endswith('.md')]
  return found


def generated(root):
  """{relative path: the text the records give} for every generated file."""
  out = {}
  for rel in marked_files(root):
    if rel.startswith(os.path.join('docs', 'studies') + os.sep):
      continue
    text = _read(root, rel)
    if BLOCK.search(text):
      out[rel] = fill(text, root, rel)
  for study in studies(root):
    out[os.path.join('docs', 'studies', f'{study}.md')] = study_page(root, study)
  out[os.path.join('docs', 'environments', 'benchmark.md')] = rl_benchmark_page(root)
  out[os.path.join('results', 'INDEX.md')] = index_page(root)
  return out


def main(argv=None):
  p = argparse.ArgumentParser(prog='python -m tasks.report', description=__doc__.split('\n')[0])
  p.add_argument('--check', action='store_true',
                 help='change nothing; exit 1 naming each file that differs from the records')
  p.add_argument('--root', default=ROOT, help='the tree to regenerate (default: this one)')
  args = p.parse_args(argv)
  if not os.path.isdir(os.path.join(args.root, 'results')):
    p.exit(2, f'error: --root {args.root!r}: no results/ folder there\n')
  try:
    wanted = generated(args.root)
  except (OSError, ValueError, KeyError) as e:
    p.exit(2, f'error: {e}\n')
  stale = []
  for rel, text in wanted.items():
    path = os.path.join(args.root, rel)
    try:
      current = _read(args.root, rel)
    except OSError:
      current = None
    if current == text:
      continue
    stale.append(rel)
    if not args.check:
      os.makedirs(os.path.dirname(path) or '.', exist_ok=True)
      with open(path, 'w') as f:
        f.write(text)
  if args.check:
    for rel in stale:
      print(f'{rel}: differs from what the records give (run python -m tasks.report)',
            file=sys.stderr)
    return 1 if stale else 0
  for rel in stale:
    print(f'wrote {rel}')
  return 0


if __name__ == '__main__':
  sys.exit(main())
