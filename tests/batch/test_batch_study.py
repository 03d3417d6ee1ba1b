"""Studies: parsing and validation of study files, studies built in code."""

from __future__ import annotations

from pathlib import Path

import pytest

import racketopt as ro
from racketopt import batch
from racketopt.cli import main

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "configs" / "paper_baseline.yaml"


def test_make_study_in_code_matches_file(tmp_path):
    cfg = ro.load_config(PAPER).with_changes({"sweep.points": 41})
    study = batch.make_study(cfg, "sweep", {"list": [{"k2": 2.8e5}, {"k2": 1.4e5}]}, name="code")
    assert [c.inputs["k2"] for c in study.cases] == [2.8e5, 1.4e5]
    result = batch.run_study(study, tmp_path / "code", workers=0, progress=False, plot=False, log=lambda *a: None)
    assert result.table().column("sweet_spot")[0] == pytest.approx(0.1284, abs=2e-3)
    # a case id depends only on the factor values, not on the order or on how it was written
    assert study.cases[0].id == batch.case_id({"model.params.k2": 280000})



def test_the_shipped_sweetspot_map_uses_the_exact_solution_and_agrees_with_cvodes():
    from racketopt.batch.worker import run_case

    study = batch.load_study(ROOT / "configs" / "studies" / "sweetspot_map.yaml")
    picks = [study.cases[0], study.cases[210], study.cases[-1]]  # two corners of the grid and a cell inside
    for case in picks:
        exact = run_case(study.task(case))
        task = study.task(case)
        task["changes"] = {**task["changes"], "simulation.integrator": "cvodes"}
        cvodes = run_case(task)
        assert exact["status"] == cvodes["status"] == "ok"
        a, b = exact["outputs"], cvodes["outputs"]
        assert a["sweet_spot"] == pytest.approx(b["sweet_spot"], abs=5e-7)  # [m]: CVODES' error at rtol 1e-8
        for name in ("min_peak_to_peak", "width", "level"):
            assert a[name] == pytest.approx(b[name], rel=5e-6, abs=5e-7)
        assert (a["clipped_low"], a["clipped_high"]) == (b["clipped_low"], b["clipped_high"])
    assert ro.load_config(ROOT / "configs" / "paper_baseline.yaml").settings.integrator == "cvodes"
    assert all(c.changes["simulation.integrator"] == "exact" for c in study.cases)  # the study chooses it


# ---------------------------------------------------------------------- bad study files

BAD = {
    "unknown_factor": ("design:\n  grid:\n    k9: [1, 2]\n", 8, "design.grid.k9", "unknown factor"),
    "bad_value": ("design:\n  grid:\n    k2: [2.8e+5,\n         -1.0]\n", 9, "design.grid.k2[1]",
                  "must be positive"),
    "bad_dotted_key": ("design:\n  grid:\n    model.params.k2: [2.8e+5]\n    sweep.pointz: [5]\n", 9,
                       "design.grid.sweep.pointz[0]", "unknown key"),
    "bad_run": ("design:\n  grid:\n    k2: [2.8e+5]\n", 4, "run", "must be one of"),
    "lhs_bounds": ("design:\n  lhs:\n    samples: 4\n    seed: 0\n    factors:\n      k1: [5.0e+4, 4.0e+4]\n", 11,
                   "design.lhs.factors.k1", "not below"),
    "duplicate_case": ("design:\n  list:\n    - {k1: 5.0e+4}\n    - {k1: 6.0e+4}\n    - {k1: 5.0e+4}\n", 10,
                       "design.list[2].k1", "repeats case 1"),
    "no_design_to_solve": ("design:\n  grid:\n    k2: [2.8e+5]\n", 4, "run", "needs a design section"),
    "bad_output": ("design:\n  grid:\n    k2: [2.8e+5]\noutputs: [sweet_spot, colour]\n", 9, "outputs[1]",
                   "not an output of sweep"),
    "unknown_key": ("design:\n  grid:\n    k2: [2.8e+5]\nworkers: 4\n", 9, "workers", "unknown key"),
    "two_designs": ("design:\n  grid:\n    k2: [2.8e+5]\n  list:\n    - {k1: 5.0e+4}\n", 6, "design",
                    "exactly one design"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_study_files_exit_2_with_one_line_and_write_nothing(tmp_path, capsys, case, write_study):
    body, line, key, message = BAD[case]
    run = {"bad_run": "simulat", "no_design_to_solve": "solve"}.get(case, "sweep")
    path = write_study(tmp_path, f"name: bad\nbase: BASE\n\nrun: {run}\n\n{body}")
    out = tmp_path / "out"
    assert main(["batch", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1, err
    assert err.startswith(f"racketopt: error: {path}:{line}: {key}: "), err
    assert message in err
    assert not out.exists()


def test_bad_factor_value_in_a_solve_study_names_the_line(tmp_path, capsys, write_study):
    path = write_study(tmp_path, """name: targets
base: MOVE
run: solve
design:
  grid:
    design.objective.p: [0.08,
                         0.5]
""")
    assert main(["batch", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"racketopt: error: {path}:7: design.grid.design.objective.p[1]: "), err
    assert "rod" in err and not (tmp_path / "out").exists()


def test_missing_files_and_bad_yaml(tmp_path, capsys, write_study):
    assert main(["batch", str(tmp_path / "none.yaml")]) == 2
    assert "no such file" in capsys.readouterr().err
    path = write_study(tmp_path, "name: x\nbase: nowhere.yaml\nrun: sweep\ndesign:\n  grid: {k1: [1]}\n")
    assert main(["batch", str(path)]) == 2
    assert f"{path}:2: base: no such config file" in capsys.readouterr().err
    path = write_study(tmp_path, "name: x\nbase: BASE\nrun: [sweep\n", "broken.yaml")
    assert main(["batch", str(path)]) == 2
    assert "invalid YAML" in capsys.readouterr().err
    path = write_study(tmp_path, "name: x\nbase: BASE\nrun: sweep\ndesign: !!python/object:os.system {}\n", "tag.yaml")
    assert main(["batch", str(path)]) == 2
    assert "not allowed" in capsys.readouterr().err


