"""The fuzz suite of ``racketopt fit``: generated, mutated and hostile measurement files and CSVs.

Properties, for every generated input run through ``racketopt.cli.main(["fit", ...])`` in
this process:

- the exit code is 0, 2 or 3 (never 1: nothing unexpected);
- exit 2 prints one line naming the file (the measurement file, its CSV or its template, and
  the line where there is one), writes nothing and takes no time;
- a run stays within a time budget (``fit.starts: 1`` and a few iterations);
- fit.json holds no nan or infinity, and every null sits in a record with a ``message``
  saying why (or is a documented optional value); signal_N.csv and fitted.yaml hold no nan
  or inf.

The CI profile runs a bounded number of examples; ``HYPOTHESIS_PROFILE=long`` (see
tests/conftest.py) runs many more, by hand::

    HYPOTHESIS_PROFILE=long python -m pytest -q tests/hostile -k fuzz_calibrate
"""

from __future__ import annotations

import copy
import json
import re
import time
from pathlib import Path

import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from racketopt.calibrate import loads_measurements
from racketopt.cli import main
from racketopt.config import PARAM_NAMES
from racketopt.errors import ConfigError, ParameterError
from test_hostile_calibrate import NOT_FINITE, finite_or_flagged  # the checks of written results

ROOT = Path(__file__).resolve().parents[2]
MEASUREMENTS = ROOT / "configs" / "measurements"
CSV_TEXT = (MEASUREMENTS / "synthetic_timeseries.csv").read_text()
CSV_NAME = "synthetic_timeseries.csv"
#: Seconds one validation (and so one refusal, exit 2) may take.
VALIDATE_BUDGET = 3.0
#: Seconds one small fit may take (one start, a few iterations; generous for a loaded machine).
RUN_BUDGET = 60.0
#: Examples of the tests that run fits: a third of the profile's (ci 8, long 500).
RUN_EXAMPLES = max(8, settings.default.max_examples // 3)
HEALTH = [HealthCheck.too_slow, HealthCheck.function_scoped_fixture]


def _shipped(name: str) -> dict:
    """A shipped measurement file as data: one start, few iterations, no template."""
    raw = yaml.safe_load((MEASUREMENTS / f"{name}.yaml").read_text())
    raw.pop("template", None)
    raw["fit"].update({"starts": 1, "max_iter": 4})
    return raw


SMALL = {
    "name": "small",
    "model": {"formulation": "paper", "contact": "unilateral", "contact_smoothing": 1.0e-5},
    "fit": {"parameters": {"k1": {"lower": 3.0e+4, "upper": 3.0e+5, "start": 8.0e+4}}, "starts": 1, "max_iter": 6},
    "measurements": {"frequencies": [{"value": 220.0, "sigma": 10.0, "p": -0.15}],
                     "contact_time": {"value": 2.145e-3, "sigma": 1.65e-4, "p": 0.125, "v0": 25.0}},
}
BASES = {"small": SMALL, "paper_reported": _shipped("paper_reported"),
         "synthetic_timeseries": _shipped("synthetic_timeseries")}

HOSTILE_SCALARS = st.one_of(
    st.none(), st.booleans(), st.integers(min_value=-10**400, max_value=10**400),
    st.floats(allow_nan=True, allow_infinity=True), st.text(max_size=30),
    st.sampled_from(["1e-8", "nan", "inf", "-inf", "1e999", "1e300", "-1e300", "1e-300", "0", "-0", "free",
                     "unassigned", "..", "../../x", "/dev/zero", "/abs", "\x00", "alpha", "shaft_moment",
                     "linear", "log", "bdf", "limited-memory", CSV_NAME, "time", "signal"]),
)
HOSTILE_VALUES = st.recursive(HOSTILE_SCALARS, lambda inner: st.one_of(
    st.lists(inner, max_size=3), st.dictionaries(st.text(max_size=8), inner, max_size=3)), max_leaves=8)
#: Numbers at the edges: huge and tiny, negative, 400-digit integers, not finite.
EDGE_NUMBERS = st.one_of(
    st.sampled_from([0, -1, 1e-300, 1e300, -1e300, 10**400, -10**400, float("nan"), float("inf"), 1e-30, 1e30,
                     5e-324, 1.7976931348623157e308]),
    st.floats(allow_nan=False, allow_infinity=False).map(lambda x: x if x != 0 else 1e-9),
    st.integers(min_value=-10**30, max_value=10**30))


def _paths(data, prefix: str = "") -> list[str]:
    """Every dotted key (and ``[i]`` of lists) of nested data."""
    items = data.items() if isinstance(data, dict) else enumerate(data) if isinstance(data, list) else ()
    out = []
    for k, v in items:
        key = f"{prefix}[{k}]" if isinstance(data, list) else f"{prefix}.{k}" if prefix else k
        out += [key, *_paths(v, key)]
    return out


_PART = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def _set(raw: dict, dotted: str, value) -> dict:
    """A copy of ``raw`` with ``dotted`` set to ``value`` (missing mappings created)."""
    out = copy.deepcopy(raw)
    parts = [(m.group(1), m.group(2)) for m in _PART.finditer(dotted)]
    node = out
    for (name, index), nxt in zip(parts[:-1], parts[1:]):
        key = int(index) if index is not None else name
        child = node[key] if isinstance(node, (dict, list)) and _has(node, key) else None
        if not isinstance(child, (dict, list)):
            child = [] if nxt[1] is not None else {}
            if isinstance(node, dict):
                node[key] = child
            else:
                return out
        node = child
    name, index = parts[-1]
    key = int(index) if index is not None else name
    if isinstance(node, dict) and index is None:
        node[key] = value
    elif isinstance(node, list) and index is not None and key < len(node):
        node[key] = value
    return out


def _has(node, key) -> bool:
    return key in node if isinstance(node, dict) else isinstance(key, int) and key < len(node)


EXTRA_KEYS = ["name", "description", "model.contact", "model.formulation", "model.contact_smoothing",
              *(f"model.params.{n}" for n in PARAM_NAMES), "fit.seed", "fit.tol", "fit.hessian", "fit.rtol",
              "fit.atol", "fit.method", "fit.parameters.k2", "fit.parameters.v0", "fit.parameters.c",
              "measurements.total_mass", "measurements.rebound_speed", "measurements.e_apparent",
              "measurements.frequencies[0].mode", "measurements.frequencies[0].label"]
#: Keys of the sizes of a fit: valid large values make legitimately long runs, so they are
#: fuzzed by validation only (which must refuse what is beyond the limits at once).
SIZE_KEYS = ("fit.starts", "fit.max_iter", "fit.dt", "fit.contact_horizon")


def _is_size_key(key: str) -> bool:
    return key in SIZE_KEYS or "time_shift" in key


ALL_KEYS = {name: sorted(set(_paths(base)) | set(EXTRA_KEYS)) for name, base in BASES.items()}
RUN_KEYS = {name: [k for k in keys if not _is_size_key(k)] for name, keys in ALL_KEYS.items()}


@st.composite
def mutated(draw, keys=RUN_KEYS, values=HOSTILE_VALUES):
    name = draw(st.sampled_from(sorted(BASES)))
    raw = copy.deepcopy(BASES[name])
    for _ in range(draw(st.integers(1, 3))):
        raw = _set(raw, draw(st.sampled_from(keys[name])), draw(values))
    return raw


@st.composite
def valid_measurements(draw):
    """Measurement files within every range: one or two fitted parameters, a few measurements."""
    names = draw(st.lists(st.sampled_from(["k1", "k2", "I", "m2"]), min_size=1, max_size=2, unique=True))
    defaults = {"k1": 8.0e4, "k2": 2.8e5, "I": 0.04, "m2": 0.12}
    parameters = {n: {"lower": defaults[n] / draw(st.floats(1.5, 4.0)),
                      "upper": defaults[n] * draw(st.floats(1.5, 4.0))} for n in names}
    p = draw(st.floats(-0.15, 0.19))
    meas = {"frequencies": [{"value": draw(st.floats(40.0, 400.0)), "sigma": draw(st.floats(0.5, 20.0)), "p": p,
                             **({"mode": draw(st.integers(1, 3))} if draw(st.booleans()) else {})}]}
    contact = draw(st.sampled_from(["linear", "unilateral"]))
    if contact == "unilateral" and draw(st.booleans()):
        meas["contact_time"] = {"value": draw(st.floats(1.0e-3, 4.0e-3)), "sigma": draw(st.floats(5e-5, 5e-4)),
                                "p": p, "v0": draw(st.floats(5.0, 40.0))}
    if draw(st.booleans()):
        meas["total_mass"] = {"value": draw(st.floats(0.2, 0.5)), "sigma": draw(st.floats(1e-3, 0.05))}
    return {"name": "valid", "model": {"formulation": draw(st.sampled_from(["paper", "reciprocal"])),
                                       "contact": contact},
            "fit": {"parameters": parameters, "starts": 1, "max_iter": draw(st.integers(1, 8)),
                    "seed": draw(st.integers(0, 2**32 - 1))},
            "measurements": meas}


def _dump(raw: dict) -> str | None:
    try:
        return yaml.safe_dump(raw, allow_unicode=True, sort_keys=False)
    except (yaml.YAMLError, UnicodeEncodeError, OverflowError, RecursionError):
        return None


def _check_fit(folder: Path, path: Path, capsys, files: list[Path]) -> int:
    """Run ``racketopt fit PATH --out folder/out`` and check every property; returns the exit code."""
    out = folder / "out"
    before = sorted(p.name for p in folder.iterdir())
    t0 = time.perf_counter()
    code = main(["fit", str(path), "--out", str(out)])
    elapsed = time.perf_counter() - t0
    stdout, err = capsys.readouterr()
    event(f"exit {code}")
    assert code in (0, 2, 3), err
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and "Traceback" not in err, err
        named = [f for f in files if str(f) in lines[0] or str(f.resolve()) in lines[0]]
        assert named, lines[0]
        match = re.match(r"racketopt: error: (.+?):(\d+): ", lines[0])
        if match and named:
            assert int(match.group(2)) <= max(len(named[0].read_text(errors="replace").splitlines()), 1) + 1
        assert stdout == "" and not out.exists() and sorted(p.name for p in folder.iterdir()) == before
        assert elapsed < VALIDATE_BUDGET, (elapsed, lines[0])
        return code
    assert elapsed < RUN_BUDGET, elapsed
    result = json.loads((out / "fit.json").read_text())
    finite_or_flagged(result)
    assert result["status"] == "converged" if code == 0 else result["status"] != "converged"
    assert result["status"] in ("converged", "converged_with_misfit", "not_converged", "failed")
    for written in out.iterdir():
        if written.suffix in (".csv", ".yaml", ".md"):
            assert not NOT_FINITE.search(written.read_text()), written.name
    return code


def _folder(tmp_path_factory, name: str) -> Path:
    folder = tmp_path_factory.mktemp(name)
    (folder / CSV_NAME).write_text(CSV_TEXT)
    return folder


@settings(max_examples=2 * RUN_EXAMPLES, deadline=None, suppress_health_check=HEALTH)
@given(raw=st.one_of(valid_measurements(), mutated(), mutated(values=EDGE_NUMBERS)))
def test_fuzz_fit_of_valid_mutated_and_extreme_measurement_files(tmp_path_factory, capsys, raw):
    """Valid files, hostile values at any key, and numbers at the edges (400 digits, 1e300, nan, ...)."""
    text = _dump(raw)
    if text is None:
        return
    folder = _folder(tmp_path_factory, "m")
    path = folder / "fuzz.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    _check_fit(folder, path, capsys, [path, folder / CSV_NAME])


@settings(deadline=None, suppress_health_check=HEALTH)
@given(raw=mutated(keys=ALL_KEYS), big=st.sampled_from([None, 10**7, 10**12, 1e-12, 1e300]),
       key=st.sampled_from(["fit.starts", "fit.max_iter", "fit.dt", "fit.contact_horizon",
                            "measurements.time_series.time_shift.upper", "measurements.time_series.t_max"]))
def test_fuzz_validation_of_sizes_is_fast_and_one_error(tmp_path_factory, raw, big, key):
    """Every key, sizes included: a set or one ConfigError, within the validation budget."""
    if big is not None:
        raw = _set(raw, key, big)
    folder = _folder(tmp_path_factory, "v")
    text = _dump(raw)
    if text is None:
        return
    t0 = time.perf_counter()
    try:
        ms = loads_measurements(text, "fuzz.yaml", folder)
    except (ConfigError, ParameterError) as exc:
        assert "\n" not in str(exc) and (str(exc).startswith("fuzz.yaml") or str(folder) in str(exc)), str(exc)
    else:
        assert ms.name and "/" not in ms.name and ms.settings.starts <= 1000 and ms.settings.max_iter <= 100_000
    assert time.perf_counter() - t0 < VALIDATE_BUDGET


TEXT_EDITS = st.lists(st.tuples(st.integers(0, 10**6), st.sampled_from(
    ["", ":", "- ", "  ", "\n", "[", "]", "{", "}", "&a ", "*a", "!!python/object:os.system ", "<<: ", "\t",
     "'", '"', "#", "1e999", "9" * 400, "\x00", "\ufeff", "? ", "---\n", "nan", "-", "e300"])), min_size=1, max_size=5)


@settings(max_examples=RUN_EXAMPLES, deadline=None, suppress_health_check=HEALTH)
@given(name=st.sampled_from(["paper_reported", "synthetic_timeseries"]), edits=TEXT_EDITS)
def test_fuzz_fit_of_mangled_measurement_text(tmp_path_factory, capsys, name, edits):
    text = yaml.safe_dump(BASES[name], sort_keys=False)
    for position, insert in edits:
        i = position % (len(text) + 1)
        text = text[:i] + insert + text[i + (1 if insert == "" else 0):]
    folder = _folder(tmp_path_factory, "t")
    path = folder / "mangled.yaml"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    _check_fit(folder, path, capsys, [path, folder / CSV_NAME])


CELLS = st.one_of(st.sampled_from(["nan", "NaN", "inf", "-inf", "1e300", "-1e31", "1e-320", "", " ", "1_0", "0x10",
                                   "\ufeff1", "\u200b", "1,2", '"3"', '"', "9" * 400, "1e999", "--1", "١٢"]),
                  st.floats(allow_nan=True, allow_infinity=True).map(repr), st.text(max_size=8))


@st.composite
def hostile_csvs(draw) -> bytes:
    lines = CSV_TEXT.splitlines()
    header = next(i for i, line in enumerate(lines) if line.startswith("time,"))
    for _ in range(draw(st.integers(0, 4))):
        if len(lines) <= header + 1:  # an earlier "delete" left no data rows to edit
            break
        kind = draw(st.sampled_from(["cell", "time", "delete", "duplicate", "header", "column", "swap", "long"]))
        row = draw(st.integers(header + 1, len(lines) - 1))
        t, _, y = lines[row].partition(",")
        if kind == "cell":
            lines[row] = f"{t},{draw(CELLS)}"
        elif kind == "time":
            lines[row] = f"{draw(CELLS)},{y}"
        elif kind == "delete":
            del lines[header + 1:draw(st.integers(header + 1, len(lines)))]
        elif kind == "duplicate":
            lines.insert(row, lines[row])
        elif kind == "header":
            lines[header] = draw(st.sampled_from(["time,signal,signal", "signal,time", "\ufefftime,signal", "t,s",
                                                  "time;signal", "time,\u200bsignal", ""]))
        elif kind == "column":
            lines = [line + ",x" if i >= header else line for i, line in enumerate(lines)]
        elif kind == "swap" and row + 1 < len(lines):
            lines[row], lines[row + 1] = lines[row + 1], lines[row]
        elif kind == "long":
            lines[row] = f"{t}," + "9" * draw(st.sampled_from([1000, 200_000]))
        if not lines:
            break
    data = ("\n".join(lines) + "\n").encode("utf-8", "surrogatepass")
    return (b"\xef\xbb\xbf" if draw(st.booleans()) else b"") + data


@settings(max_examples=RUN_EXAMPLES, deadline=None, suppress_health_check=HEALTH)
@given(csv_bytes=hostile_csvs())
def test_fuzz_fit_of_hostile_csvs(tmp_path_factory, capsys, csv_bytes):
    folder = _folder(tmp_path_factory, "c")
    (folder / CSV_NAME).write_bytes(csv_bytes)
    path = folder / "series.yaml"
    path.write_text(yaml.safe_dump(BASES["synthetic_timeseries"], sort_keys=False))
    _check_fit(folder, path, capsys, [path, folder / CSV_NAME])
