"""The fuzz suite of batch studies and reports: generated, mutated and hostile inputs through the CLI.

Studies are the shipped ones (configs/studies/) made tiny (few cases, 10 ms impacts, coarse
sweeps) with keys replaced by hostile values, or their text mangled; result.json files are
those of a real small solve, mutated. For every generated input:

- ``racketopt batch`` / ``racketopt report`` (run in this process) exits 0, 2 or 3, never 1;
- exit 2 prints one line naming the file (with the line, and the key where there is one),
  writes nothing and takes no time;
- a run stays within a time budget (a valid study is run only while it stays tiny);
- no written JSON holds a NaN or an infinity, and a missing value comes with a flag saying
  why (a failed case, a solve status, a contact message).

The report fuzz does not draw its figures (the slow part: laying out and rendering computed
data); the reports of tests/hostile/test_hostile_report.py and tests/report do. Profiles: see
tests/conftest.py ("ci" by default; ``HYPOTHESIS_PROFILE=long python -m pytest -q tests/hostile -k fuzz``).
"""

from __future__ import annotations

import copy
import csv
import json
import shutil
import time
from pathlib import Path
from unittest import mock

import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from racketopt.batch import load_study
from racketopt.cli import main
from racketopt.errors import ConfigError
from racketopt.report import sensitivity_report

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
FUZZ = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

#: Seconds a refused input may take (study validation, result checks).
REFUSE_BUDGET = 3.0
#: Seconds a tiny study or a report may take.
RUN_BUDGET = 30.0
#: Changes that make every case of a study tiny (10 ms impacts, 11-point sweeps, one start).
TINY_CHANGES = {"simulation.duration": 0.01, "simulation.samples": 1001, "simulation.window": 0.005,
                "sweep.points": 11, "design.solver.starts": 1, "design.solver.samples": 51}


def _tiny_design(design: dict) -> dict:
    """The same kind of design over the same factors, with two or three cases."""
    kind, spec = next(iter(design.items()))
    if kind == "grid":
        return {"grid": {f: ({**v, "points": 2} if isinstance(v, dict) else v[:1]) for f, v in spec.items()}}
    if kind == "lhs":
        return {"lhs": {**spec, "samples": 2}}
    if kind in ("centred", "centered"):
        first = next(iter(spec["factors"]))
        return {kind: {**spec, "factors": {first: spec["factors"][first]}}}
    return {kind: spec[:2]}


#: The same on a frame base (model.kind: frame), whose factors are the bench's: a coarse frame, 5-point sweeps.
TINY_FRAME_CHANGES = {"model.frame.elements": 12, "model.frame.samples": 200, "model.frame.window_ms": 20,
                      "sweep.points": 5}


def _tiny_study(path: Path) -> dict:
    raw = yaml.safe_load(path.read_text())
    raw["base"] = str((path.parent / raw["base"]).resolve())
    raw["design"] = _tiny_design(raw["design"])
    frame = (yaml.safe_load(Path(raw["base"]).read_text()).get("model") or {}).get("kind") == "frame"
    tiny = TINY_FRAME_CHANGES if frame else TINY_CHANGES
    changes = {k: v for k, v in tiny.items() if raw["run"] == "solve" or not k.startswith("design.")}
    raw["changes"] = {**changes, **(raw.get("changes") or {})}
    return raw


SHIPPED = sorted((CONFIGS / "studies").glob("*.yaml"))
TINY = {p.stem: _tiny_study(p) for p in SHIPPED}
TINY["tiny_list"] = {"name": "tiny_list", "base": str(CONFIGS / "paper_baseline.yaml"), "run": "simulate",
                     "changes": {k: v for k, v in TINY_CHANGES.items() if not k.startswith(("design.", "sweep."))},
                     "design": {"list": [{"v0": 20.0, "k1": 6.0e4}, {"v0": 30.0}]}}


def _paths(data, prefix: tuple = ()) -> list[tuple]:
    """Every path (keys and list indices) into nested data."""
    out = []
    items = data.items() if isinstance(data, dict) else enumerate(data) if isinstance(data, list) else ()
    for k, v in items:
        out.append((*prefix, k))
        out.extend(_paths(v, (*prefix, k)))
    return out


HOSTILE = st.one_of(
    st.sampled_from([None, True, "", "..", ".", "../../x", "/abs/path", "a\x00b", "a\nb", " pad ", "nan", "inf",
                     "-inf", "1e9", float("nan"), float("inf"), -float("inf"), 10**400, -(10**400), 1e9, 1e300,
                     -1, 0, 1, 2, 0.5, "grid", "lhs", "list", "centred", "simulate", "sweep", "solve", "base",
                     [], {}, [1e9], {"from": 1, "to": 2, "points": 1e9}, {"samples": 1e9}, [{"k2": 1}, {"k2": 1}],
                     "model.params.k1", "k1", "k9", "design.objective.p", "simulation.max_num_steps",
                     str(CONFIGS / "min_peak.yaml"), "/dev/zero", "x" * 5000]),
    st.text(max_size=12), st.floats(allow_nan=True, allow_infinity=True),
    st.lists(st.sampled_from([1.0e5, -1.0, "x", None]), max_size=3),
    st.dictionaries(st.sampled_from(["k1", "from", "to", "points", "samples", "factors", "v0", "x"]),
                    st.sampled_from([1.0, 2, 1e9, "x", None, [1, 2]]), max_size=3),
)


def _replace(raw: dict, path: tuple, value=None, remove: bool = False) -> dict:
    """``raw`` with the value at ``path`` replaced (a new key where it ends in a mapping), or removed."""
    out = copy.deepcopy(raw)
    node = out
    try:
        for part in path[:-1]:
            node = node[part]
        if remove:
            del node[path[-1]]
        else:
            node[path[-1]] = value
    except (KeyError, IndexError, TypeError):
        return raw  # the path went away with an earlier change
    return out


@st.composite
def hostile_studies(draw):
    name = draw(st.sampled_from(sorted(TINY)))
    raw = copy.deepcopy(TINY[name])
    for _ in range(draw(st.integers(0, 3))):
        keys = _paths(raw) + [("threads",), ("outputs",), ("workers",), ("design", "grid"),
                              ("changes", "simulation.threads"), ("changes", "model.params.k9")]
        path = draw(st.sampled_from(keys))
        if draw(st.integers(0, 4)) == 0:  # a new key of any text beside the chosen one
            path = (*path[:-1], draw(st.text(max_size=8)))
        raw = _replace(raw, path, draw(HOSTILE))
    return raw


def _no_constant(name):
    raise AssertionError(f"{name} in written JSON")


def _flagged_nones(record: dict):
    """Every None output of a case record comes with a flag saying why."""
    outputs = record["outputs"]
    if record["status"] == "failed":
        assert outputs == {} and record["error"], record
        return
    for key, value in outputs.items():
        if value is not None or key.endswith("_message") or key == "sweet_spot_target":
            continue
        flags = [v for k, v in outputs.items() if k.endswith("_message") and k != "solve_message"]
        flags.append(outputs.get("solve_status") not in (None, "optimal"))
        assert any(flags), f"{key} is None without a flag: {record}"


def _check_written(out: Path):
    """study.json and results.jsonl: no NaN or infinity, every missing number flagged."""
    json.loads((out / "study.json").read_text(), parse_constant=_no_constant)
    for line in (out / "results.jsonl").read_text().splitlines():
        _flagged_nones(json.loads(line, parse_constant=_no_constant))
    with open(out / "results.csv", newline="") as fh:
        cells = {cell.lower() for row in csv.reader(fh) for cell in row}
    assert not cells & {"nan", "inf", "-inf"}


def _cheap(study) -> bool:
    """Whether running the study stays within the time budget: a few tiny simulate or sweep cases."""
    if study.run == "solve" or len(study.cases) > 4:
        return False
    for case in study.cases:
        cfg = study.base.with_changes(case.changes)
        if cfg.kind == "frame":  # the frame's own sizes (its impacts ignore the lumped simulation settings)
            if cfg.frame.samples * cfg.frame.elements > 400 * 20 or cfg.sweep.points > 21:
                return False
            continue
        if cfg.settings.samples > 2001 or cfg.settings.duration > 0.05 or cfg.sweep.points > 21:
            return False
    return True


def _refused_by_the_cli(path: Path, out: Path, capsys, sources: tuple[str, ...]):
    """``racketopt batch`` of a bad study: exit 2 at once, one line naming its file, nothing written."""
    t0 = time.perf_counter()
    code = main(["batch", str(path), "--out", str(out), "--workers", "0"])
    stdout, err = capsys.readouterr()
    assert time.perf_counter() - t0 < REFUSE_BUDGET
    line = err.strip()
    assert code == 2 and stdout == "" and "\n" not in line and "Traceback" not in line, err
    assert line.startswith("racketopt: error: ") and any(s in line for s in sources), line
    assert not out.exists()


@FUZZ
@given(raw=hostile_studies())
def test_fuzz_hostile_studies_are_refused_in_one_line_or_run_cleanly(tmp_path_factory, capsys, raw):
    folder = tmp_path_factory.mktemp("study")
    path = folder / "fuzz.yaml"
    try:
        path.write_text(yaml.safe_dump(raw, allow_unicode=True), encoding="utf-8")
    except (yaml.YAMLError, UnicodeEncodeError):
        return
    out = folder / "out"
    t0 = time.perf_counter()
    try:
        study = load_study(path)
    except ConfigError as exc:
        assert "\n" not in str(exc) and time.perf_counter() - t0 < REFUSE_BUDGET, str(exc)
        _refused_by_the_cli(path, out, capsys, (str(path), str(raw.get("base"))))
        event("refused")
        return
    assert time.perf_counter() - t0 < REFUSE_BUDGET + 1e-3 * len(study.cases)  # within limits: ~0.1 ms a case
    assert "/" not in study.name and study.name not in (".", "..")
    if not _cheap(study):
        event("valid, not run")
        return
    t0 = time.perf_counter()
    code = main(["batch", str(path), "--out", str(out), "--workers", "0"])
    _stdout, err = capsys.readouterr()
    assert time.perf_counter() - t0 < RUN_BUDGET
    assert code in (0, 3), err
    event(f"ran: exit {code}")
    assert sorted(p.name for p in folder.iterdir()) == ["fuzz.yaml", "out"]  # nothing beside its folder
    _check_written(out)


MANGLE = st.lists(st.tuples(st.integers(0, 10**6), st.sampled_from(
    ["", ":", "- ", "  ", "\n", "[", "]", "{", "}", "&a ", "*a ", "!!python/name:os.system ", "<<: ", "\t", "'",
     '"', "#", "1e9", "9" * 400, "\x00", "\ufeff", "..", "/", ".nan", "-", ",", "~", "? "])), min_size=1, max_size=6)


def _edited(text: str, edits) -> str:
    """``text`` with each (position, insert) applied in turn; an empty insert deletes a character."""
    for position, insert in edits:
        i = position % (len(text) + 1)
        text = text[:i] + insert + text[i + (1 if insert == "" else 0):]
    return text


@FUZZ
@given(source=st.sampled_from(SHIPPED), edits=MANGLE)
def test_fuzz_mangled_study_text_validates_or_is_refused_in_one_line(tmp_path_factory, capsys, source, edits):
    folder = tmp_path_factory.mktemp("mangled")
    path = folder / "mangled.yaml"
    text = _edited(source.read_text().replace("base: ../", f"base: {CONFIGS}/"), edits)
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    t0 = time.perf_counter()
    try:
        study = load_study(path)  # what `racketopt batch` validates first; a valid study is not run here
    except ConfigError as exc:
        assert "\n" not in str(exc) and time.perf_counter() - t0 < REFUSE_BUDGET, str(exc)
        _refused_by_the_cli(path, folder / "out", capsys, (str(path), str(CONFIGS)))
        event("refused")
        return
    event("valid")
    assert time.perf_counter() - t0 < REFUSE_BUDGET + 1e-3 * len(study.cases)
    assert "/" not in study.name and study.name not in (".", "..")


# ------------------------------------------------------------------------------ result.json

RESULT_VALUES = st.one_of(
    st.sampled_from([None, True, "", "optimal", "failed", "converged", "nan", float("nan"), float("inf"),
                     -float("inf"), 10**400, 10**30, -1.0, 0, 1e300, -1e300, [], {}, [None], {"optimum": None},
                     "x\ny", 1e7, 6.0e4, 3.0e4, 1.2e5, 2.5e5]),
    st.text(max_size=10),
)
#: Keys the report reads (mutated more often than the others).
READ_KEYS = [(k,) for k in ("status", "message", "design", "objective", "sweet_spot", "provenance", "constraints")] + [
    ("design", "k3"), ("design", "k1"), ("design", "m1"), ("design", "l1"), ("objective", "optimum"),
    ("sweet_spot", "optimum"), ("provenance", "config"), ("provenance", "config_name"),
    ("provenance", "config", "design", "variables", "k3"), ("provenance", "config", "design", "objective"),
    ("provenance", "config", "name"), ("provenance", "config", "simulation")]


@st.composite
def hostile_results(draw, data: dict):
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.one_of(st.sampled_from(READ_KEYS), st.sampled_from(_paths(data))))
        remove = draw(st.integers(0, 9)) == 0
        data = _replace(data, path, None if remove else draw(RESULT_VALUES), remove)
    return _edited(json.dumps(data, indent=1), draw(st.lists(st.tuples(st.integers(0, 10**6), st.sampled_from(
        ["", "{", "]", ",", '"', "NaN", "9" * 400, "\x00"])), max_size=2)))


@FUZZ
@given(data=st.data())
def test_fuzz_report_of_a_mutated_result_json(small_solve, tmp_path_factory, capsys, data):
    original = json.loads((small_solve / "result.json").read_text())
    text = data.draw(hostile_results(original))
    folder = tmp_path_factory.mktemp("report") / "solve"
    shutil.copytree(small_solve, folder)
    (folder / "result.json").write_text(text, encoding="utf-8", errors="surrogatepass")
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    t0 = time.perf_counter()
    with mock.patch.object(sensitivity_report, "_figures", lambda rep, analysis: None):  # figures: see above
        code = main(["report", str(folder)])
    elapsed = time.perf_counter() - t0
    _stdout, err = capsys.readouterr()
    assert code in (0, 2, 3), err
    event(f"exit {code}")
    assert elapsed < RUN_BUDGET
    if code in (2, 3):
        line = err.strip()
        assert "\n" not in line and "Traceback" not in line and line.startswith("racketopt: "), err
        assert {p.name: p.read_bytes() for p in folder.iterdir()} == before  # nothing written
    if code == 2:
        assert str(folder / "result.json") in line and elapsed < REFUSE_BUDGET, line
    if code == 0:
        with open(folder / "sensitivity.csv", newline="") as fh:
            cells = {cell.lower() for row in csv.reader(fh) for cell in row}
        assert not cells & {"nan", "inf", "-inf"} and (folder / "report.md").exists()
