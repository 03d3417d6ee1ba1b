"""Typed results of a study: one :class:`CaseResult` per case, the :class:`Table` of results.csv."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..io import write_csv
from .study import Case, Study


#: Solve statuses that count as solved: ``acceptable`` is the frame solve's IPOPT "solved to acceptable level"
#: with every constraint holding as written (``racketopt solve`` exits 0 on it).
SOLVED = ("optimal", "acceptable")


@dataclass(frozen=True)
class CaseResult:
    """The result of one case (typed view of a results.jsonl line).

    Attributes
    ----------
    index : int
    case_id : str
    inputs : dict
        Factor values.
    outputs : dict
        Flat outputs of the run (see :data:`racketopt.batch.study.OUTPUTS`), SI units
        (:data:`racketopt.units.STUDY_OUTPUTS`).
    status : str
        ``ok`` or ``failed``.
    error : str or None
    wall_time_s : float
    """

    index: int
    case_id: str
    inputs: dict
    outputs: dict
    status: str
    error: str | None
    wall_time_s: float

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @classmethod
    def from_record(cls, record: dict, case: Case | None = None) -> CaseResult:
        return cls(case.index if case else int(record.get("index", -1)), record["case_id"],
                   dict(case.inputs) if case else dict(record.get("inputs") or {}),
                   dict(record.get("outputs") or {}), record.get("status", "failed"), record.get("error"),
                   float(record.get("wall_time_s") or 0.0))


@dataclass(frozen=True)
class Table:
    """A study's table: the rows of results.csv in case order."""

    columns: tuple[str, ...]
    rows: tuple[tuple, ...]

    def column(self, name: str) -> np.ndarray:
        """One column, as floats where every value is a number (None -> nan), else objects."""
        j = self.columns.index(name)
        values = [r[j] for r in self.rows]
        if all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)) for v in values):
            return np.array([np.nan if v is None else float(v) for v in values])
        return np.array(values, dtype=object)

    def records(self) -> list[dict]:
        """Rows as dicts (``pandas.DataFrame(table.records())`` makes a data frame)."""
        return [dict(zip(self.columns, r)) for r in self.rows]


@dataclass
class StudyResult:
    """What a study produced.

    Attributes
    ----------
    study : Study
    cases : list of CaseResult
        In case order; after an interruption only the finished ones.
    out : Path or None
        Output folder (None when run without one).
    wall_time_s : float
        Wall time of this run (not of resumed earlier runs).
    ran : int
        Cases run by this call (the others were resumed from results.jsonl).
    """

    study: Study
    cases: list[CaseResult]
    out: Path | None
    wall_time_s: float
    ran: int

    @property
    def failed(self) -> list[CaseResult]:
        return [c for c in self.cases if not c.ok]

    @property
    def complete(self) -> bool:
        return len(self.cases) == len(self.study.cases)

    @property
    def not_optimal(self) -> list[CaseResult]:
        """Solve cases that ran but whose solve did not end solved (:data:`SOLVED`)."""
        return [c for c in self.cases if c.ok and c.outputs.get("solve_status", "optimal") not in SOLVED]

    def table(self) -> Table:
        """Columns: case (1-based), case_id, the factors, status, the outputs, error, wall_time_s."""
        out_cols: list[str] = []
        seen = set()
        for c in self.cases:
            for k in c.outputs:
                if k not in seen:
                    seen.add(k)
                    out_cols.append(k)
        columns = ("case", "case_id", *self.study.factors, "status", *out_cols, "error", "wall_time_s")
        rows = []
        for c in self.cases:
            rows.append((c.index + 1, c.case_id, *[c.inputs.get(f) for f in self.study.factors], c.status,
                         *[c.outputs.get(k) for k in out_cols], c.error, c.wall_time_s))
        return Table(columns, tuple(rows))

    def to_csv(self, path) -> Path:
        """Write the table as CSV atomically (lists as JSON text, None and non-finite numbers as empty)."""
        table = self.table()

        def cell(v):
            if v is None or (isinstance(v, float) and not math.isfinite(v)):
                return ""
            if isinstance(v, (list, dict)):
                return json.dumps(v)
            return v

        return write_csv(path, table.columns, ([cell(v) for v in r] for r in table.rows))
