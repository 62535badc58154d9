"""What the experiments' records become for a reader: tables, figures, plots and video.

* `stats`: means, 95% intervals and how they print; `wall_report`: the wall's JSON
  summary and tables;
* `figures`, `weight_figures`, `figure_checks`: the paper's Figures 7-10;
* `plots`: the learner's networks and the studies' bar charts;
* `overlay`, `video`: name tags and panels over the offscreen frames
  (`environments.render`), the mp4.
"""
