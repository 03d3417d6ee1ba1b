"""What issue 23 had left (classes 1 and 6): Ctrl-C in fit, match and batch and in adaptive fronts, the bound
floor on a front's sweep, ``explore`` of a design beyond the exact solution's budget, Save outside the folder.
"""

from __future__ import annotations

from pathlib import Path

from racketopt.config import loads

import pytest

#: A front sweeping a bound the NLP divides by (the hand force) down to ``{to}``.
FRONT = """name: front
simulation: {{samples: 1001, duration: 0.01, window: 0.005}}
design:
  variables:
    k3: [3.0e+4, 1.2e+5]
  objective: {{name: min_peak, p: 0.1}}
  constraints: {{{constraint}}}
  solver: {{starts: 1, samples: 51}}
pareto: {{bound: {bound}, from: 150.0, to: {to}, points: 3{levels}}}
"""


@pytest.mark.parametrize("constraint, bound, to, levels, key", [
    ("hand_force: {max: 150.0}", "hand_force_max", "1.0e-300", "", "pareto.to"),
    ("hand_force: {max: 150.0}", "hand_force_max", "-5.0", "", "pareto.to"),
    ("robust: [{quantity: shock, max: 150.0, p_m: {mean: 0.05, sd: 0.03}}]", "robust_1_shock_max", "1.0e-200", "",
     "pareto.to"),
    ("hand_force: {max: 150.0}, frequencies: [{mode: 1, min: 10.0}]", "frequency_mode_1_min", "20.0",
     ", levels: {bound: hand_force_max, from: 1.0e-250, to: 150.0, points: 2}", "pareto.levels.from"),
])
def test_a_front_keeps_the_floor_of_the_bounds_the_nlp_divides_by(tmp_path, capsys, refused, constraint, bound, to,
                                                                   levels, key):
    """The bound's own floor held, but pareto.from/to swept it to 1e-300 (the NLP at inf and nan)."""
    cfg = tmp_path / "front.yaml"
    cfg.write_text(FRONT.format(constraint=constraint, bound=bound, to=to, levels=levels))
    err = refused(["pareto", cfg], capsys, tmp_path / "out")
    assert key in err and "least bound" in err and "per m/s of v0" in err, err


# ------------------------------------------------------------------ 6. the explorer's Save

@pytest.fixture
def explorer(tmp_path, monkeypatch):
    """A session of the paper's racket started in ``tmp_path`` (its working folder)."""
    from racketopt.app import ExplorerSession

    monkeypatch.chdir(tmp_path)
    return ExplorerSession.from_path(None)


@pytest.mark.parametrize("where", ["/dev/null.yaml", "/etc/racketopt_escape.yaml", "OUTSIDE", "LINK"])
def test_a_save_outside_the_working_folder_is_refused_even_when_absolute(explorer, tmp_path, where):
    """An absolute path was taken as given: a fuzz run wrote /dev/null.yaml as root."""
    from racketopt.errors import BadInput

    outside = tmp_path.parent / f"{tmp_path.name}_outside"
    outside.mkdir()
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "elsewhere").symlink_to(outside)
    path = {"OUTSIDE": str(outside / "x.yaml"), "LINK": str(tmp_path / "results" / "elsewhere" / "x.yaml")}.get(
        where, where)
    existed = Path(path).exists()
    # system paths through the check alone (save_path writes nothing, whatever the code under test does)
    call = explorer.save if where in ("OUTSIDE", "LINK") else explorer.save_path
    with pytest.raises(BadInput, match="outside the working folder") as caught:
        call(path, overwrite=True)
    assert "\n" not in str(caught.value)
    assert Path(path).exists() == existed and not any(outside.iterdir())


def test_an_absolute_path_inside_the_working_folder_saves(explorer, tmp_path):
    assert explorer.save(tmp_path.resolve() / "mine.yaml") == tmp_path.resolve() / "mine.yaml"


# ------------------------------------------------------------------ 1. explore beyond the exact solution's budget

#: A spec sheet that validates at the swingweight floor of its mass and balance: I = 6e-19 kg m^2, k2 = 6e-12 N/m.
AT_THE_FLOOR = """name: at_the_floor
model: {kind: lumped, formulation: paper, contact: unilateral, params: {v0: 25.0}}
racket:
  head_size_in2: 100
  pattern: 16x19
  string_tension_lb: 53
  spec: {mass_g: 297.7, points_head_light: 6, swingweight_kgcm2: 236.4145104749999, ra: 52}
"""


def test_explore_of_a_design_beyond_the_exact_solution_s_budget_is_exit_2_at_start(tmp_path, capsys, monkeypatch,
                                                                                    one_line):
    """It validates, but its exact solution asked for 3.50 EiB: a MemoryError at start."""
    import racketopt.app.server as server
    from racketopt.cli import main

    def no_server(*args, **kwargs):
        raise AssertionError("the server was started")

    monkeypatch.setattr(server, "Server", no_server)
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "floor.yaml"
    path.write_text(AT_THE_FLOOR)
    assert main(["validate", str(path)]) == 0
    capsys.readouterr()
    assert main(["explore", str(path), "--no-browser", "--port", "0"]) == 2
    line = one_line(capsys.readouterr().err)
    assert "the explorer (always the exact solution) cannot show" in line and "budget" in line
    assert "MemoryError" not in line and "cvodes" not in line
    assert list(tmp_path.iterdir()) == [path]


# ------------------------------------------------------------------ 1. Ctrl-C in fit, match, batch and adaptive fronts
# (the SIGINT arrives as KeyboardInterrupt where the run is; solve's subprocess test in test_hostile_runaways.py
# shows compiled code lets it through)

ROOT = Path(__file__).resolve().parents[2]
RACKETS = ROOT / "configs" / "rackets"


def _interrupted(code: int, err: str, one_line) -> str:
    line = one_line(err)
    assert code == 130 and line.startswith("racketopt: interrupted: wrote"), err
    return line


def test_ctrl_c_in_a_fit_writes_fit_json_interrupted(tmp_path, capsys, monkeypatch, one_line):
    """fit exited 130 and wrote nothing."""
    import json

    import racketopt.calibrate.fitting as fitting
    from racketopt.cli import main

    def stopped(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(fitting, "run_start", stopped)
    path = tmp_path / "m.yaml"
    path.write_text("name: freq\nmodel: {formulation: paper, contact: linear}\nfit:\n  parameters:\n"
                    "    k1: {lower: 3.0e+4, upper: 3.0e+5}\n  starts: 2\nmeasurements:\n  frequencies:\n"
                    "    - {value: 120.0, sigma: 1.0, p: 0.0, mode: 2}\n")
    out = tmp_path / "out"
    _interrupted(main(["fit", str(path), "--out", str(out)]), capsys.readouterr().err, one_line)
    data = json.loads((out / "fit.json").read_text())
    assert data["status"] == "interrupted" and "Ctrl-C" in data["message"] and not (out / "fitted.yaml").exists()
    assert "interrupted" in (out / "fit_report.md").read_text()


def test_ctrl_c_in_a_match_writes_match_json_interrupted(tmp_path, capsys, monkeypatch, one_line):
    import json

    import racketopt.report.match as match_outputs
    from racketopt.cli import main

    def stopped(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(match_outputs, "match", stopped)
    out = tmp_path / "out"
    argv = ["match", str(RACKETS / "wilson_pro_staff_97_v14.yaml"), str(RACKETS / "babolat_pure_drive_2021.yaml")]
    _interrupted(main([*argv, "--out", str(out)]), capsys.readouterr().err, one_line)
    data = json.loads((out / "match.json").read_text())
    assert data["status"] == "interrupted" and "Ctrl-C" in data["message"]
    assert sorted(p.name for p in out.iterdir() if not p.name.startswith(".")) == ["match.json"]


def test_ctrl_c_in_a_batch_writes_the_finished_cases_and_study_json_interrupted(tmp_path, capsys, monkeypatch,
                                                                                one_line):
    """batch exited 130 with results.jsonl only: no table, study.json without a word."""
    import json

    import racketopt.batch.run as run
    from racketopt.cli import main

    real = run.execute

    def two_then_stop(tasks, executor, cap):
        for i, record in enumerate(real(tasks, executor, cap)):
            yield record
            if i == 1:
                raise KeyboardInterrupt

    monkeypatch.setattr(run, "execute", two_then_stop)
    study = tmp_path / "tiny.yaml"
    study.write_text(f"name: tiny\nbase: {ROOT / 'configs' / 'paper_baseline.yaml'}\nrun: simulate\nchanges:\n"
                     "  simulation.duration: 0.01\n  simulation.samples: 1001\n  simulation.window: 0.005\n"
                     "design:\n  grid:\n    v0: [10.0, 20.0, 30.0]\n")
    out = tmp_path / "out"
    code = main(["batch", str(study), "--out", str(out), "--workers", "0"])
    line = _interrupted(code, capsys.readouterr().err.strip().splitlines()[-1], one_line)  # after the progress bar
    assert "2 of 3 cases" in line and "--resume" in line
    summary = json.loads((out / "study.json").read_text())
    assert summary["status"] == "interrupted" and summary["finished"] == 2
    assert len((out / "results.csv").read_text().strip().splitlines()) == 1 + 2
    assert len((out / "results.jsonl").read_text().strip().splitlines()) == 2
    assert main(["batch", str(study), "--out", str(out), "--workers", "0", "--resume"]) == 0
    assert json.loads((out / "study.json").read_text())["status"] == "complete"


@pytest.mark.parametrize("spacing, to_best", [("adaptive", False), ("adaptive", True), ("even", True)])
def test_an_interrupted_adaptive_or_to_best_front_keeps_its_verified_points(monkeypatch, spacing, to_best):
    """spacing: adaptive or to: best wrote 0 points after Ctrl-C: the ends already verified are kept."""
    import dataclasses

    import racketopt.fronts.adaptive as adaptive
    from racketopt.errors import Interrupted

    from types import SimpleNamespace

    first, last = SimpleNamespace(bound=150.0), SimpleNamespace(bound=140.0)
    pareto = dataclasses.replace(loads(FRONT.format(constraint="hand_force: {max: 150.0}", bound="hand_force_max",
                                                    to="140.0", levels="")).pareto, spacing=spacing, to_best=to_best)
    cfg = type("Cfg", (), {"pareto": pareto})()

    def stopped(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(adaptive, "baseline_of", lambda cfg: adaptive.Baseline(1.0, None, 1.0))
    monkeypatch.setattr(adaptive, "first_end", lambda *a: (first, [first]))
    monkeypatch.setattr(adaptive, "far_end", lambda *a: (140.0, last))
    monkeypatch.setattr(adaptive, "anchored_end", lambda *a: (140.0, None))
    monkeypatch.setattr(adaptive, "node_of", lambda point, *a, **k: adaptive.Node(point, 0.0, 0.0, False))
    monkeypatch.setattr(adaptive, "_bisections", stopped)
    monkeypatch.setattr(adaptive, "even_between", stopped)
    with pytest.raises(Interrupted) as caught:
        adaptive._nodes(cfg, None, 1, [], lambda *a: None)
    kept = caught.value.partial
    assert [p is first for p in kept] == ([True] if spacing == "adaptive" and to_best else [True, False])
    assert len(kept) == 1 or kept[1] is last
