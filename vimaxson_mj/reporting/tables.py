"""The survival and imitation experiments' results as documents: JSON summaries and tables.

Beside `wall_report` (the wall's): everything here is drawn from the runs' result dicts;
nothing simulates again. Each document names its preset and every settings field
(`experiments.presets.record`).
"""

import dataclasses

from vimaxson_mj.experiments import imitation
from vimaxson_mj.experiments import presets
from vimaxson_mj.reporting import stats

# ---- survival (tasks.survival) -------------------------------------------------------

#: The table's rows per survival experiment: (result key, label, decimals).
VICARIOUS_ROWS = (('first_meal', 'steps to first meal', 0),
                  ('felt_to_meal', 'first meal after hunger felt', 0),
                  ('sated_food_steps', 'steps touching food, sated', 0),
                  ('meals', 'meals', 1),
                  ('pain_taken', 'pain taken (sum of rises)', 2),
                  ('sharp_steps', 'steps touching sharp', 0),
                  ('sharp_pick_ups', 'sharp pick-ups', 1))
BUILD_ROWS = (('steps', 'time to build (steps)', 0), ('meals', 'meals (all agents)', 1),
              ('high_drive_steps', 'steps with a drive > 0.8', 0),
              ('starvations', 'starvations', 2), ('interruptions', 'interruptions', 1))
INTERRUPTED_ROWS = (('observe_steps', 'steps to end observation', 0),
                    ('passes', 'passes watched', 1),
                    ('departures', 'times it left the teacher', 1),
                    ('away_steps', 'steps away from the teacher', 0),
                    ('meals', 'learner meals', 1), ('starvations', 'learner starvations', 2),
                    ('steps', 'time to build (steps)', 0))
ROWS = {'vicarious': VICARIOUS_ROWS, 'build': BUILD_ROWS, 'interrupted': INTERRUPTED_ROWS}
#: Counted rows per experiment: (result key, label), runs whose value is true.
COUNTS = {'interrupted': (('figure7', 'networks equal Figure 7'),
                          ('figure7_first_pass', 'first pass alone: Figure 7'),
                          ('out_of_order', 'saw the sequence out of order'),
                          ('observe_steps', 'ended observation itself'))}


def _value(result, key):
  """A result's value for a table row: per-agent lists summed (None stays None)."""
  v = result.get(key)
  return sum(v) if isinstance(v, list) else v


def survival_summary(experiment, seeds, settings, preset, results):
  """The JSON document of a survival experiment: its settings (repr, preset and every
  field), per-group summaries (mean, 95% CI, n) and the runs ({group: [result or None]})."""
  rows = ROWS[experiment]
  doc = {'experiment': experiment, 'seeds': seeds, 'settings': repr(settings),
         **presets.record(settings, preset), 'groups': {}}
  for group, runs in results.items():
    runs = [r for r in runs if r is not None]
    summary = {'runs': len(runs)}
    for key, _, _ in rows:
      values = [_value(r, key) for r in runs]
      m, lo, hi = stats.mean_ci(values)
      summary[key] = {'mean': stats.finite(m), 'ci95': [stats.finite(lo), stats.finite(hi)],
                      'n': int(sum(v is not None for v in values))}
    for key, _ in COUNTS.get(experiment, ()):
      summary[f'{key}_count'] = sum(bool(r[key]) for r in runs)
    if experiment == 'vicarious':
      for t in ('food', 'sharp'):
        values = [r[f'vicarious_{t}'] for r in runs]
        summary[f'vicarious_{t}'] = {str(k): values.count(k) for k in (-1, 0, 1)}
    doc['groups'][group] = dict(summary, results=runs)
  return doc


def survival_table(doc):
  """The text table: one column per condition or case, mean [95% CI] (n) per row."""
  rows = ROWS[doc['experiment']]
  groups = doc['groups']
  width = 26
  lines = [f'{"":30}' + ''.join(f'{g:>{width}}' for g in groups),
           f'{"runs":30}' + ''.join(f'{s["runs"]:>{width}}' for s in groups.values())]
  for key, label, digits in rows:
    cells = []
    for s in groups.values():
      c = s[key]
      lo, hi = c['ci95']
      cells.append(f'{stats.fmt(c["mean"], digits)} [{stats.fmt(lo, digits)}, '
                   f'{stats.fmt(hi, digits)}] ({c["n"]})')
    lines.append(f'{label:30}' + ''.join(f'{c:>{width}}' for c in cells))
  for key, label in COUNTS.get(doc['experiment'], ()):
    cells = [f'{s[key + "_count"]} of {s["runs"]}' for s in groups.values()]
    lines.append(f'{label:30}' + ''.join(f'{c:>{width}}' for c in cells))
  if doc['experiment'] == 'vicarious':
    for t in ('food', 'sharp'):
      cells = ['  '.join(f'{sign}:{s[f"vicarious_{t}"][k]}'
                         for sign, k in (('+', '1'), ('0', '0'), ('-', '-1')))
               for s in groups.values()]
      lines.append(f'{"Vicarious Value, " + t:30}' + ''.join(f'{c:>{width}}' for c in cells))
  lines.append('mean [95% CI] (n: runs with a value; first meal: runs that ate, time to '
               'build: runs that finished)')
  if doc['experiment'] == 'vicarious':
    lines.append('Vicarious Value: runs whose learner valued the type +, 0 or - after '
                 'the watch')
  if doc['experiment'] == 'interrupted':
    lines.append('steps to end observation: runs whose learner ended it; passes: until '
                 'it did (or the run ended); networks: when it did')
  return '\n'.join(lines)


# ---- sequence imitation (tasks.imitate) ----------------------------------------------

def imitation_summary(spec, spec_name, seeds, settings, preset, results):
  """The JSON document of a sequence file's runs ({case: [result dict or None]}): the
  file (`spec_name`, as the record names it), the predicted networks, the preset and
  every settings field, per-case runs and statistics."""
  cases = {}
  for case, runs in results.items():
    runs = [r for r in runs if r is not None]
    steps = [r['steps'] for r in runs]
    mean, lo, hi = stats.mean_ci(steps)
    entry = {'steps': steps, 'runs': len(runs),
             'finished': sum(s is not None for s in steps),
             'mean_steps': stats.finite(mean), 'ci95': [stats.finite(lo), stats.finite(hi)],
             'runs_detail': runs}
    if case != 'A':
      entry['as_predicted'] = sum(bool(r['as_predicted_first_pass']) for r in runs)
    cases[case] = entry
  return {'spec': spec_name, 'name': spec.name,
          'description': spec.description, 'rule': spec.rule.describe(),
          'pass': [[e.state.name, e.interaction] for e in spec.events],
          'predicted': imitation.network_lines(spec), 'seeds': seeds, 'preset': preset,
          'settings': dataclasses.asdict(settings), 'cases': cases}


def chains_summary(doc, chains, n_generations, teacher_mode):
  """`doc` (an `imitation_summary` of no runs) with the chains of learners (a list of
  per-generation result dicts per seed, None for a chain not finished) per generation."""
  done = [c for c in chains if c is not None]
  per = {}
  for k in range(n_generations):
    runs = [c[k] for c in done]
    steps = [r['steps'] for r in runs]
    mean, lo, hi = stats.mean_ci(steps)
    per[k + 1] = {'runs': len(runs), 'intact': sum(bool(r['as_predicted_first_pass'])
                                                   for r in runs),
                  'steps': steps, 'finished': sum(s is not None for s in steps),
                  'mean_steps': stats.finite(mean),
                  'ci95': [stats.finite(lo), stats.finite(hi)]}
  # A chain is intact up to generation k when every generation to k was.
  for k in range(n_generations):
    per[k + 1]['intact_so_far'] = sum(all(r['as_predicted_first_pass'] for r in c[:k + 1])
                                      for c in done)
  return dict(doc, generations=per, chains=done, teacher_mode=teacher_mode)


def chain_table(doc):
  """The per-generation table as markdown."""
  lines = ['| generation | sequence intact | intact in every generation so far | '
           'completed (case C) | mean time to complete (steps) | 95% CI |',
           '|---|---|---|---|---|---|']
  for k, e in doc['generations'].items():
    low, high = e['ci95']
    ci = '-' if low is None else f'{stats.fmt(low, 0)}-{stats.fmt(high, 0)}'
    lines.append(f'| {k} | {e["intact"]}/{e["runs"]} | {e["intact_so_far"]}/{e["runs"]} | '
                 f'{e["finished"]}/{e["runs"]} | {stats.fmt(e["mean_steps"], 1)} | {ci} |')
  return '\n'.join(lines)


def imitation_table(doc):
  """The per-case table as markdown."""
  lines = [f'| case | mean time to complete (steps) | 95% CI | completed | networks as '
           'predicted after one pass |', '|---|---|---|---|---|']
  for case, e in doc['cases'].items():
    low, high = e['ci95']
    ci = '-' if low is None else f'{stats.fmt(low, 0)}-{stats.fmt(high, 0)}'
    predicted = f'{e["as_predicted"]}/{e["runs"]}' if 'as_predicted' in e else '-'
    lines.append(f'| {case} | {stats.fmt(e["mean_steps"], 1)} | {ci} | '
                 f'{e["finished"]}/{e["runs"]} | {predicted} |')
  return '\n'.join(lines)


def imitation_header(doc):
  """The lines a `tasks.imitate` record's report opens with: the sequence file, its
  completion rule, the teacher's pass and the networks one pass should give."""
  return ([f"{doc['spec']}: {doc['description'] or doc['name']}",
           f"completion: {doc['rule']}",
           f"one pass of {doc['name']}: "
           + ' -> '.join(f'{state} [{interaction}]' for state, interaction in doc['pass']),
           'predicted networks (Algorithm 1, one pass; goal names up to renaming):']
          + [f'  {line}' for line in doc['predicted']])


def imitation_results(doc):
  """The lines `tasks.imitate` prints of its runs, from its record: the chains' table
  (--generations), or the cases' table, how many learners had the predicted networks
  after one pass, and the runs that did not complete."""
  if 'chains' in doc:
    return [chain_table(doc)]
  lines = [imitation_table(doc)]
  lines += [f"case {case}: the learner's networks equal the predicted ones after the "
            f'first pass in {e["as_predicted"]} of {e["runs"]} runs'
            for case, e in doc['cases'].items() if 'as_predicted' in e]
  return lines + unfinished_lines(doc, doc['settings']['max_steps'])


def unfinished_lines(doc, max_steps):
  """One line per imitation run that did not complete within `max_steps`."""
  return [f'case {case} seed {r["seed"]}: not complete in {max_steps} steps '
          f'({r["counted"]} discs counted, laid by agent {r["laid_by"]})'
          for case, e in doc['cases'].items() for r in e['runs_detail'] if r['steps'] is None]
