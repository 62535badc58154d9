"""Physics-fidelity studies: a grid or random sample of parameters, run and tabulated.

A study is read from TOML (`load`, in `spec`): the cases, the seeds, fixed settings, and
either a ``[grid]`` (every combination of the listed values) or a ``[sample]`` (``n``
random points), each point checked as `experiment.Settings` before anything runs. Each
run (`runner.run_job`) becomes one row of a tidy table (`table.Table`, results.csv) whose
columns and types come from the dataclasses they hold (`columns`): every parameter,
then every metric. A run's identity (`Job.run_id`) is a hash of its case, seed and all
parameters, so a study that is started again skips the runs already in its table;
`report` writes the plots and report.md.
"""

from vimaxson_mj.study.columns import COLUMNS
from vimaxson_mj.study.columns import Metrics
from vimaxson_mj.study.columns import PARAMETERS
from vimaxson_mj.study.columns import TIMING_COLUMNS
from vimaxson_mj.study.columns import coerce
from vimaxson_mj.study.lock import LOCK_FILE
from vimaxson_mj.study.lock import Locked
from vimaxson_mj.study.lock import locked
from vimaxson_mj.study.report import finish
from vimaxson_mj.study.runner import code_version
from vimaxson_mj.study.runner import failed_row
from vimaxson_mj.study.runner import run
from vimaxson_mj.study.runner import run_job
from vimaxson_mj.study.spec import Job
from vimaxson_mj.study.spec import Study
from vimaxson_mj.study.spec import load
from vimaxson_mj.study.spec import parse
from vimaxson_mj.study.table import RESULTS_CSV
from vimaxson_mj.study.table import Table
from vimaxson_mj.study.table import check_columns
from vimaxson_mj.study.table import comparable
from vimaxson_mj.study.table import write_parquet
