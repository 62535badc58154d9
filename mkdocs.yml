# MkDocs with Material: markdown pages that also read on GitHub, a strict build that fails on
# a broken link or reference, and API pages from the docstrings by mkdocstrings.
site_name: vimaxson-mj
site_description: VI-MAXSON goal-sequence learning animats in a physical MuJoCo DiscoTech
docs_dir: docs
strict: true
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
hooks:
  - docs/hooks.py
exclude_docs: |
  hooks.py
validation:
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            members_order: source
            heading_level: 2
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The model: model.md
  - Replication report: replication.md
  - Studies:
      - studies/index.md
      - Teacher: studies/teacher.md
      - Exploration: studies/exploration.md
      - Learner noise: studies/learner-noise.md
      - Closest: studies/closest.md
      - Vision: studies/vision.md
      - Conjunctive: studies/conjunctive.md
      - Arena: studies/arena.md
      - Laid friction: studies/laid-friction.md
  - Experiments:
      - Survival: experiments/survival.md
      - Any goal sequence: experiments/imitate.md
      - Learned networks (future work): learned-networks.md
  - Presets: presets.md
  - Environments:
      - environments/index.md
      - Wall: environments/wall.md
      - Wall solo: environments/wall-solo.md
      - Wall survival: environments/wall-survival.md
      - Forage: environments/forage.md
      - Learning benchmark: environments/benchmark.md
  - Benchmarks: benchmarks.md
  - API reference: api.md
