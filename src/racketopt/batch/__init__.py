"""Batch studies: one base config run under many factor values, locally or on a cluster.

A *study* (a YAML file, or built in code) names a base config, what each case runs
(``simulate``, ``sweep`` or ``solve``) and a design of cases (``grid``, ``list``, ``lhs``,
``centred``: :mod:`.designs`) over factors: dotted config keys (``model.params.k2``,
``design.objective.p``, ``simulation.p``, ...) or bare model parameter names (``k2``). The
whole study is validated before anything runs (:mod:`.study`). A study whose base is a frame
config (``model.kind: frame``) varies the bench's keys (the racket section, ``v0``,
``model.frame.*``, ``simulation.from_tip_cm``: :mod:`.frame_rules`) and runs the frame's
simulate, sweep and solve (:mod:`.frame_worker`), its outputs in bench units.

Cases run (:mod:`.run`) on a process pool (``workers``, default the number of cores), on any
:class:`concurrent.futures.Executor` given by the caller, or on a Dask cluster
(``scheduler``) (:mod:`.executors`); each worker runs :func:`run_case` (:mod:`.worker`) on
plain data. Every finished case is appended at once to ``results.jsonl`` (:mod:`.journal`);
at the end ``results.csv``, ``summary.png`` and ``study.json`` are written (:mod:`.outputs`).
A resumed study skips exactly the cases already in ``results.jsonl``.

Python use::

    from racketopt.batch import load_study, run_study
    study = load_study("configs/studies/sweetspot_map.yaml")
    result = run_study(study, workers=2)
    table = result.table()                  # columns and rows, as in results.csv
    table.column("sweet_spot")              # numpy array, case order
"""

from .designs import DESIGN_KINDS, lhs_unit
from .executors import StudyInterrupted, mp_context
from .factors import CONFIG_SECTIONS, resolve_factor
from .journal import ResultLog, read_results
from .outputs import (
    DEFAULT_PLOT, RESULTS_CSV, RESULTS_JSONL, STUDY_JSON, SUMMARY_PNG, WORKER_LOG, summary_data, summary_figure,
)
from .results import CaseResult, StudyResult, Table
from .run import Progress, run_study
from .study import OUTPUTS, RUNS, STUDY_KEYS, Case, Study, case_id, load_study, loads_study, make_study
from .worker import compute_outputs, run_case

__all__ = ["CONFIG_SECTIONS", "DEFAULT_PLOT", "DESIGN_KINDS", "OUTPUTS", "RESULTS_CSV", "RESULTS_JSONL", "RUNS",
           "STUDY_JSON", "STUDY_KEYS", "SUMMARY_PNG", "WORKER_LOG", "Case", "CaseResult", "Progress", "ResultLog",
           "Study", "StudyInterrupted", "StudyResult", "Table", "case_id", "compute_outputs", "lhs_unit",
           "load_study", "loads_study", "make_study", "mp_context", "read_results", "resolve_factor", "run_case",
           "run_study", "summary_data", "summary_figure"]
