"""The experiments: the paper's protocol run in the physical world, and what they record.

* `wall`: section 5's wall, cases A, B and C, one `Run` at a time (`Settings`);
* `presets`: the named variants of the model and ``--set FIELD=VALUE`` over one settings
  tree (the wall's `Settings`, held by the survival experiments' own);
* `protocol`: the experimenter's phase machine of cases B and C;
* `observers`, `records`: what a run records while it happens, and its record;
* `exhaustion`: when a run can build no more;
* `imitation`, `sequence_file`: cases A, B and C for any goal sequence read from a file;
* `generations`: chains of learners, each teaching the next;
* `learned_networks`: the paper's future work, Model Networks and a Detection Network
  learned before the demonstration;
* `survival/`: the experiments with the drives on (`building` while surviving, an
  `interrupted` demonstration, `vicarious` learning).
"""
