"""The model families (racketopt.families): one interface, one class per model, chosen in one place.

Checked against the source and the configs themselves: every family has every method of the
interface with the interface's arguments; the family of a config is its model's; the command
line holds no branch on the model; and the two families give the command line the same kind of
answer (a point in the model's own coordinate that maps back to the same cm from the tip).
"""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import pytest

import racketopt as ro
from racketopt.errors import BadInput
from racketopt.families import family_of
from racketopt.families.frame import FrameFamily
from racketopt.families.interface import Family
from racketopt.families.lumped import LumpedFamily

ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "configs" / "paper_baseline.yaml"
PURE_DRIVE = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"
METHODS = sorted(name for name, value in vars(Family).items() if callable(value) and not name.startswith("_"))


def test_the_interface_names_the_questions_every_command_asks():
    assert {"check", "describe", "impact_point", "simulate", "sweep", "modes", "spec", "solve_plan",
            "front_job", "report_plan"} <= set(METHODS)


@pytest.mark.parametrize("family", [LumpedFamily, FrameFamily], ids=lambda f: f.__name__)
@pytest.mark.parametrize("name", METHODS)
def test_each_family_answers_every_question_with_the_interface_s_arguments(family, name):
    expected = list(inspect.signature(getattr(Family, name)).parameters)
    assert list(inspect.signature(getattr(family, name)).parameters) == expected
    assert isinstance(family.model_name, str) and family.model_name.endswith("model")


def test_a_config_gets_its_own_model_s_family():
    paper, frame = ro.load_config(PAPER), ro.load_config(PURE_DRIVE)
    assert (paper.kind, frame.kind) == ("lumped", "frame")
    assert isinstance(family_of(paper), LumpedFamily) and isinstance(family_of(frame), FrameFamily)
    assert isinstance(family_of(frame.with_changes({"model.kind": "lumped"})), LumpedFamily)


def test_the_frame_family_refuses_a_head_below_the_hand_when_chosen():
    cfg = ro.load_config(PURE_DRIVE)
    big = cfg.with_changes({"racket.length_cm": 57.0, "racket.head_size_in2": 200.0})
    with pytest.raises(BadInput, match="head reaches below the hand"):
        family_of(big)


def test_both_families_place_a_point_given_in_cm_from_the_tip_at_that_point():
    """The lumped family's p is on the rod, the frame's from the butt: each maps back to 12 cm from the tip."""
    frame = ro.load_config(PURE_DRIVE)
    lumped = frame.with_changes({"model.kind": "lumped"})
    g = frame.racket.geometry
    assert g.length - family_of(frame).impact_point(None, 12.0) == pytest.approx(0.12, abs=1e-12)
    assert g.from_tip(family_of(lumped).impact_point(None, 12.0)) == pytest.approx(0.12, abs=1e-9)
    with pytest.raises(BadInput, match="--p"):
        family_of(frame).impact_point(0.2, None)


def _kind_comparisons(path: Path) -> list[str]:
    """Every ``<x>.kind == / != / in`` comparison in a module, as source text."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Compare):
            sides = [node.left, *node.comparators]
            if any(isinstance(s, ast.Attribute) and s.attr == "kind" for s in sides):
                found.append(ast.unparse(node))
    return found


@pytest.mark.parametrize("path", sorted((ROOT / "src" / "racketopt" / "cli").glob("*.py")), ids=lambda p: p.name)
def test_the_command_line_never_branches_on_the_model(path):
    assert _kind_comparisons(path) == []


def test_the_check_finds_a_branch_on_the_model(tmp_path):
    """The check above can fail: a handler that branches on the kind is found."""
    module = tmp_path / "handler.py"
    module.write_text("def cmd(cfg):\n    if cfg.kind == 'frame':\n        return 1\n")
    assert _kind_comparisons(module) == ["cfg.kind == 'frame'"]


def test_the_frame_s_modes_table_is_printed_before_its_figure_is_drawn(tmp_path, capsys):
    """The table first, then modes.png: a folder another run holds still leaves the table on the screen."""
    from racketopt.cli import main
    from racketopt.io.lock import folder_lock

    out = tmp_path / "held"
    with folder_lock(out):
        assert main(["modes", str(PURE_DRIVE), "--out", str(out)]) == 2
    printed = capsys.readouterr()
    assert "nodes [cm from the tip]" in printed.out and "in use by another run" in printed.err
    assert not (out / "modes.png").exists()


def test_a_report_s_heading_waits_for_its_folder(tmp_path, capsys):
    """A report into a folder another run holds prints no heading, only the refusal."""
    from racketopt.cli import main
    from racketopt.io.lock import folder_lock

    out = tmp_path / "held"
    with folder_lock(out):
        assert main(["report", str(PAPER), "--out", str(out)]) == 2
    printed = capsys.readouterr()
    assert "sensitivity report of" not in printed.out and "in use by another run" in printed.err
