"""The fuzz suite of the newer surfaces: hits files, robust objectives, ``pareto`` sections, lead and
spec constraints, match flags and the explorer session's calls (issue 23).

Generated, mutated and hostile values at the keys of the shipped files, for every input:

- a file or a config either gives a valid object or one :class:`ConfigError` line that names the
  file and the key, in a moment; the CLI exits 0, 2 or 3 (never 1), exit 2 with one line and
  nothing written;
- what validates places on the racket: quadrature nodes finite, probability weights finite and
  summing to 1 (a spread the rule cannot resolve is a point), sweep values finite;
- match flags are refused at once or reach the run with finite values in range and each
  position once (the run itself is stubbed: its numbers are tests/optimize's);
- no explorer session call raises: each returns (ok, one line), and the views and numbers stay
  finite; a save is refused or writes a config that loads, inside the session's folder.

Profiles: see tests/conftest.py ("ci" by default; ``HYPOTHESIS_PROFILE=long python -m pytest -q
tests/hostile -k fuzz``). The checks take four times the profile's examples, the runs (compare,
the session's views) a quarter.
"""

from __future__ import annotations

import copy
import json
import math
import time
from pathlib import Path
from unittest import mock

import numpy as np
import yaml
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from racketopt.analysis.hits import hit_rule
from racketopt.app import ExplorerSession
from racketopt.cli import main
from racketopt.config import from_dict, load
from racketopt.config.hits import loads_hits
from racketopt.errors import BadInput, ConfigError, ParameterError
from racketopt.optimize.robust import check_robust, robust_nodes

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
FRAME = CONFIGS / "rackets" / "babolat_pure_drive_2021.yaml"
REFERENCE = CONFIGS / "rackets" / "wilson_pro_staff_97_v14.yaml"
LEAD = load(CONFIGS / "customise" / "pure_drive_lead.yaml").raw
FRONT = load(CONFIGS / "pareto_vibration_power.yaml").raw
FRAME_RAW = load(FRAME).raw
FRAME_CFG = load(FRAME)
HITS = yaml.safe_load((CONFIGS / "compare" / "tip_hitter.yaml").read_text())
#: Seconds a check may take; seconds one small compare may take.
CHECK_BUDGET, RUN_BUDGET = 3.0, 60.0
FUZZ = settings(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
#: The checks (milliseconds each) take four times the profile's examples, the runs a quarter (at least 4).
CHECKS = settings(FUZZ, max_examples=4 * settings().max_examples)
RUNS = settings(FUZZ, max_examples=max(4, settings().max_examples // 4))

NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-10 ** 30, 10 ** 30),
    st.sampled_from([0, -0.0, 1e-300, 1e-6, 1e-154, 5e-324, 1e308, -1e308, 1e30, 3.0, 17.0, 25.0, 0.05, 0.5, 0.99,
                     "1e-8", "1_000", "1:30", "nan", "-inf", "best", "0x10", ""]),
    st.builds(lambda a, b: f"{a}:{b:02d}", st.integers(0, 99), st.integers(0, 59)))
HOSTILE = st.one_of(NUMBERS, st.none(), st.booleans(), st.text(max_size=12),
                    st.lists(NUMBERS, max_size=3), st.dictionaries(st.sampled_from(["mean", "sd", "uniform", "max",
                                                                                    "min", "values"]),
                                                                   NUMBERS, max_size=3))


def _set(raw: dict, dotted: str, value) -> dict:
    out = copy.deepcopy(raw)
    node = out
    parts = dotted.split(".")
    for part in parts[:-1]:
        child = node.get(part) if isinstance(node, dict) else None
        if not isinstance(child, dict):
            child = node[part] = {}
        node = child
    node[parts[-1]] = value
    return out


def _get(raw: dict, dotted: str):
    node = raw
    for part in dotted.split("."):
        node = node.get(part) if isinstance(node, dict) else None
    return node


def _mutated(raw: dict, keys: list[str]):
    """``raw`` with one to three keys given a hostile value, or their own number scaled (a near-valid input)."""
    @st.composite
    def strategy(draw):
        out = raw
        for _ in range(draw(st.integers(1, 3))):
            key = draw(st.sampled_from(keys))
            own = _get(out, key)
            if isinstance(own, (int, float)) and not isinstance(own, bool) and not draw(st.booleans()):
                value = own * draw(st.sampled_from([0.99, 1.01, 0.5, 2.0, 0.1, 10.0, 0.0, 1e-12, 1e-6, 1e6, -1.0]))
            else:
                value = draw(HOSTILE)
            out = _set(out, key, value)
        return out
    return strategy()


def _one_config_error(exc: Exception, source: str) -> None:
    event("refused")
    text = str(exc)
    assert "\n" not in text and text.startswith(source) and len(text) < 2000, text


def _rule_is_sane(nodes, weights) -> None:
    nodes, weights = np.asarray(nodes, dtype=float), np.asarray(weights, dtype=float)
    assert nodes.size >= 1 and np.isfinite(nodes).all() and np.isfinite(weights).all()
    assert (weights >= 0).all() and abs(weights.sum() - 1) < 1e-9, weights


# ----------------------------------------------------------------------------- hits files

HIT_KEYS = ["hits.relative_to", "hits.from_tip_cm.mean", "hits.from_tip_cm.sd", "hits.from_tip_cm.uniform",
            "hits.from_tip_cm", "hits.across_cm.sd", "hits.ball_speed", "hits.ball_speed.mean", "hits.ball_speed.sd",
            "hits.ball_speed.values", "hits.ball_speed.weights", "name", "description"]


@CHECKS
@given(raw=_mutated(HITS, HIT_KEYS), points=st.sampled_from([3, 5, 81, 2001]))
def test_fuzz_hits_files_give_a_distribution_that_places_or_one_line(raw, points):
    t0 = time.perf_counter()
    try:
        text = yaml.safe_dump(raw, allow_unicode=True)
    except (yaml.YAMLError, OverflowError):
        return
    try:
        hits = loads_hits(text, "fuzz.yaml")
        rule = hit_rule(hits, FRAME_CFG, points)
    except ConfigError as exc:
        _one_config_error(exc, "fuzz.yaml")
    else:
        event("placed: a point" if rule.position.point else "placed")
        _rule_is_sane(rule.position.nodes, rule.position.weights)
        _rule_is_sane(rule.speed.nodes, rule.speed.weights)
        assert np.isfinite(rule.p).all() and rule.p.size == rule.position.nodes.size
        lo, hi = FRAME_CFG.params.rod_range
        assert ((rule.p >= lo - 1e-9) & (rule.p <= hi + 1e-9)).all()
        assert math.isfinite(rule.percentile(np.ones((rule.speed.nodes.size, rule.p.size))))
    assert time.perf_counter() - t0 < CHECK_BUDGET


@RUNS
@given(raw=_mutated(HITS, HIT_KEYS))
def test_fuzz_compare_with_hostile_hits_files(tmp_path_factory, capsys, yaml_file, raw):
    folder = tmp_path_factory.mktemp("h")
    path = yaml_file(folder / "hits.yaml", raw)
    if path is None:
        return
    out = folder / "out"
    t0 = time.perf_counter()
    code = main(["compare", str(FRAME), "--hits", str(path), "--points", "3", "--out", str(out)])
    _out, err = capsys.readouterr()
    assert code in (0, 2, 3), err
    event(f"exit {code}")
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and "hits.yaml" in lines[0] and not out.exists(), err
        assert time.perf_counter() - t0 < CHECK_BUDGET
        return
    assert time.perf_counter() - t0 < RUN_BUDGET
    data = json.loads((out / "compare.json").read_text())  # allow_nan is off in the writer: no nan reached it
    for racket in data["rackets"]:
        assert racket["status"] == ("ok" if code == 0 else "failed") or code == 3


# ------------------------------------------------------------------- robust objectives

ROBUST = {**FRAME_RAW, "design": {"variables": {"k2": [1e5, 4e5]}, "objective": {
    "name": "robust", "quantity": "vibration", "statistic": "cvar", "level": 0.9, "points": 5,
    "hits": {"relative_to": "face_centre", "from_tip_cm": {"mean": -2.0, "sd": 3.0},
             "ball_speed": {"mean": 25.0, "sd": 3.0}}}}}
ROBUST_KEYS = [f"design.objective.{k}" for k in (
    "quantity", "statistic", "level", "points", "speed_points", "hits", "p_m", "p_m.mean", "p_m.sd", "p_m.uniform",
    "hits.relative_to", "hits.from_tip_cm.mean", "hits.from_tip_cm.sd", "hits.from_tip_cm.uniform",
    "hits.ball_speed", "hits.ball_speed.sd", "hits.ball_speed.mean", "hits.ball_speed.values")] + [
    "design.constraints.robust", "model.contact"]


@CHECKS
@given(raw=_mutated(ROBUST, ROBUST_KEYS), without_racket=st.booleans())
def test_fuzz_robust_objectives_validate_and_place_or_one_line(raw, without_racket):
    if without_racket:  # p_m along the rod instead
        raw = {k: v for k, v in raw.items() if k != "racket"}
    t0 = time.perf_counter()
    try:
        cfg = from_dict(raw, source="fuzz.yaml")
        check_robust(cfg)
    except (ConfigError, ParameterError) as exc:
        _one_config_error(exc, "fuzz.yaml")
    else:
        event("valid" if cfg.design.objective.robust is not None else "valid, not robust")
        if cfg.design.objective.robust is not None:
            for verification in (False, True):
                nodes = robust_nodes(cfg, verification)
                _rule_is_sane(nodes.p, nodes.w_p)
                _rule_is_sane(nodes.speeds, nodes.w_s)
    assert time.perf_counter() - t0 < CHECK_BUDGET


# ---------------------------------------------------------------------- pareto sections

PARETO_KEYS = ["pareto.bound", "pareto.from", "pareto.to", "pareto.points", "pareto.spacing", "pareto.levels",
               "pareto.levels.bound", "pareto.levels.from", "pareto.levels.to", "pareto.levels.points", "pareto"]


@CHECKS
@given(raw=_mutated(FRONT, PARETO_KEYS))
def test_fuzz_pareto_sections_give_finite_sweeps_or_one_line(tmp_path_factory, capsys, raw):
    t0 = time.perf_counter()
    try:
        cfg = from_dict(raw, source="fuzz.yaml")
    except (ConfigError, ParameterError) as exc:
        _one_config_error(exc, "fuzz.yaml")
    else:
        event("valid" if cfg.pareto is not None else "valid, no front")
        if cfg.pareto is not None:
            assert all(math.isfinite(v) for v in (*cfg.pareto.values, *cfg.pareto.level_values))
            assert 2 <= cfg.pareto.points <= 201 and cfg.pareto.size <= 201
            if not cfg.pareto.to_best:
                assert all(math.isfinite(v) for v in cfg.pareto.sweep_to(cfg.pareto.values[-1]))
    assert time.perf_counter() - t0 < CHECK_BUDGET


FRAME_FRONT = load(CONFIGS / "pareto_frame_pure_drive.yaml").raw
FRAME_PARETO_KEYS = ["pareto.bound", "pareto.from", "pareto.to", "pareto.points", "pareto.spacing", "pareto.levels",
                     "pareto", "design.constraints", "design.constraints.swingweight_kgcm2",
                     "design.constraints.balance_cm"]


@CHECKS
@given(raw=_mutated(FRAME_FRONT, FRAME_PARETO_KEYS))
def test_fuzz_frame_pareto_sections_give_sweeps_inside_their_range_or_one_line(raw):
    t0 = time.perf_counter()
    try:
        cfg = from_dict(raw, source="fuzz.yaml")
    except (ConfigError, ParameterError) as exc:
        _one_config_error(exc, "fuzz.yaml")
    else:
        event("valid" if cfg.pareto is not None else "valid, no front")
        if cfg.pareto is not None:
            s = cfg.pareto
            name, _, side = s.bound.rpartition("_")
            lower, upper = cfg.frame_design.constraints[name]
            assert side in ("min", "max") and s.level_bound is None and s.spacing == "even" and not s.to_best
            assert 2 <= s.points == len(s.values) <= 201
            assert all(math.isfinite(v) and 0 <= v <= 1e4 for v in s.values)
            assert all(v < upper for v in s.values) if side == "min" else all(v > lower for v in s.values)
    assert time.perf_counter() - t0 < CHECK_BUDGET


# ------------------------------------------------------------- lead and spec constraints

LEAD_KEYS = ["design.variables.lead_g", "design.variables.lead_g.12_oclock", "design.variables.lead_g.throat",
             "design.variables.lead_g.bumper", "design.variables.string_tension_lb", "design.constraints.lead_total_g",
             "design.constraints.lead_total_g.max", "design.constraints.spec", "design.constraints.spec.mass_g",
             "design.constraints.spec.swingweight_kgcm2.max", "design.constraints.spec.balance_cm",
             "design.constraints.spec.ra", "design.recipe.resolution_g", "design.recipe.tension_resolution_lb",
             "racket.lead_positions_cm", "racket.lead_positions_cm.bumper", "racket.lead_positions_cm.throat",
             "racket.spec.swingweight_kgcm2", "racket.string_tension_lb"]


@CHECKS
@given(raw=_mutated(LEAD, LEAD_KEYS))
def test_fuzz_lead_and_spec_constraints_validate_or_one_line(tmp_path_factory, capsys, yaml_file, raw):
    folder = tmp_path_factory.mktemp("l")
    path = yaml_file(folder / "lead.yaml", raw)
    if path is None:
        return
    t0 = time.perf_counter()
    code = main(["validate", str(path)])
    _out, err = capsys.readouterr()
    assert time.perf_counter() - t0 < CHECK_BUDGET
    assert code in (0, 2), err
    event(f"exit {code}")
    if code == 2:
        lines = err.strip().splitlines()
        assert len(lines) == 1 and str(path) in lines[0] and "Traceback" not in err, err
    else:
        cfg = load(path)
        own = dict(cfg.racket.lead_positions_cm) if cfg.racket else {}
        assert not set(own) & {"12_oclock", "10_2_oclock", "3_9_oclock", "4_8_oclock", "throat", "handle", "butt_cap"}
        for v in cfg.design.variables:
            assert math.isfinite(v.lower) and math.isfinite(v.upper) and v.lower <= v.upper
    assert sorted(p.name for p in folder.iterdir()) == ["lead.yaml"]


# ------------------------------------------------------------------------ match flags

FLAG_VALUES = st.one_of(st.sampled_from(["0", "-1", "nan", "inf", "1e308", "1e-300", "5e-324", "0.001", "0.5", "20",
                                         "100", "100.5", "1000", "1e3", "abc", "", "1_000"]),
                        st.floats(allow_nan=True, allow_infinity=True).map(repr))
POSITIONS = st.lists(st.sampled_from(["12_oclock", "3_9_oclock", "throat", "handle", "butt_cap", "bumper", "",
                                      " throat ", "THROAT", "../x"]), max_size=9).map(",".join)


@CHECKS
@given(flags=st.dictionaries(st.sampled_from(["--max-g", "--tol-mass-g", "--tol-balance-cm", "--tol-swingweight",
                                              "--resolution-g"]), FLAG_VALUES, max_size=5),
       positions=st.one_of(st.none(), POSITIONS))
def test_fuzz_match_flags_are_refused_at_once_or_reach_the_run_in_range(tmp_path_factory, capsys, flags, positions):
    out = tmp_path_factory.mktemp("m") / "out"
    argv = ["match", str(REFERENCE), str(FRAME), "--out", str(out)]
    for flag, value in flags.items():
        argv += [f"{flag}={value}"]
    if positions is not None:
        argv += [f"--positions={positions}"]
    calls = []

    def run(reference, target, out_, positions_, max_g, tolerances, resolution_g, max_places=3):
        calls.append((positions_, max_g, tolerances, resolution_g))
        return mock.Mock(status="matched")

    t0 = time.perf_counter()
    with mock.patch("racketopt.report.match.match_and_write", run):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse: a value that is not a number
            code = exc.code
    _stdout, err = capsys.readouterr()
    assert time.perf_counter() - t0 < CHECK_BUDGET
    assert code in (0, 2), err
    event(f"exit {code}")
    if code == 2:
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err and not calls, err
        return
    (names, max_g, tolerances, resolution_g), = calls
    assert 0 < max_g <= 100 and 1e-3 <= resolution_g <= 20
    assert all(1e-3 <= t <= 1e3 for t in tolerances.values())
    assert 1 <= len(names) <= 7 and len(set(names)) == len(names)


# ------------------------------------------------------------- the explorer's session

KNOB_VALUES = st.one_of(
    st.floats(0.5, 2.0),  # a factor of the knob's current value (a real design)
    st.sampled_from([None, True, "abc", "1_000", "", "nan", "-inf", "1e308", [1.0], {"a": 1}, 0, -1.0, float("nan"),
                     float("inf"), 1e30, 1e100, 1e308, -1e308, 10 ** 400, 5e-324]))
CALLS = st.lists(st.one_of(
    st.tuples(st.just("set_parameter"), st.sampled_from(["m1", "m2", "m3", "I", "k1", "k2", "k3", "c", "l1", "l2",
                                                         "v0", "x"]), KNOB_VALUES),
    st.tuples(st.just("set_custom"), st.sampled_from(["lead_g.12_oclock", "lead_g.throat", "string_tension_lb",
                                                      "lead_g.moon"]), KNOB_VALUES),
    st.tuples(st.just("choose_point"), st.just(""), KNOB_VALUES),
    st.tuples(st.just("load_design"), st.sampled_from(["k1", "lead_g.butt_cap", "string_tension_lb", "zz"]),
              KNOB_VALUES),
    st.tuples(st.just("change"), st.sampled_from(["model.params.k2", "model.formulation", "model.contact",
                                                  "simulation.window", "racket.spec.mass_g"]), KNOB_VALUES),
    st.tuples(st.just("save"), st.sampled_from(["explored.yaml", "../../escaped.yaml", "a/b/c.yaml", "results/x.yml",
                                                "/proc/x.yaml", "x.txt", "", " ", "results", "e\u0301.yaml",
                                                "\U0001F3BE" * 70 + ".yaml", "x\udc80.yaml"]), st.booleans())),
    min_size=1, max_size=4)

_SESSION: dict = {}


def _session(tmp: Path) -> ExplorerSession:
    """One session of the Pure Drive for every example (its views take a moment), reset to the baseline."""
    if "s" not in _SESSION:
        _SESSION["s"] = ExplorerSession(FRAME_CFG)
    s = _SESSION["s"]
    s.reset()
    s.impact_point = 0.0
    s.workdir = tmp.resolve()
    return s


@RUNS
@given(calls=CALLS)
def test_fuzz_the_explorer_session_never_raises_and_shows_finite_numbers(tmp_path_factory, calls):
    tmp = tmp_path_factory.mktemp("s")
    s = _session(tmp)
    for method, name, value in calls:
        if isinstance(value, float) and 0.5 <= value <= 2.0 and method != "save":
            knobs = {**s.knobs(), **s.customisation_knobs()}
            value = knobs.get(name.rpartition(".")[2] if method == "change" else name, 0.0) * value
        if method == "save":
            try:
                path = s.save(name, overwrite=value)
            except BadInput as exc:
                assert "\n" not in str(exc)
            else:
                assert tmp.resolve() in path.parents  # never outside the working folder, absolute or not
                assert load(path).params == s.effective().params or s.custom
            continue
        t0 = time.perf_counter()
        if method == "choose_point":
            ok, message = s.choose_point(value)
        elif method == "load_design":
            ok, message = s.load_design({name: value})
        elif method == "change":
            ok, message = s.change({name: value})
        else:
            ok, message = getattr(s, method)(name, value)
        assert time.perf_counter() - t0 < RUN_BUDGET
        assert isinstance(ok, bool) and isinstance(message, str) and "\n" not in message
        assert ok or message
        event(f"{method}: {'changed' if ok else 'a message'}")
        v = s.current_views
        assert np.isfinite(v.peak_to_peak).all() and np.isfinite(v.alpha).all()
        assert all(math.isfinite(cur) for _label, _base, cur, _unit in s.number_rows())
    assert not (tmp.parent / "escaped.yaml").exists()
