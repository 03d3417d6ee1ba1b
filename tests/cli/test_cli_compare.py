"""``racketopt compare`` refuses bad input at once: one line, exit code 2, nothing written, no simulation."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
import yaml

from racketopt.calibrate.template import config_data
from racketopt.cli import main
from racketopt.config import ModelSpec, Params

ROOT = Path(__file__).resolve().parents[2]
FRAME = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"
CLASH = ROOT / "configs" / "rackets" / "wilson_clash_100l.yaml"
EXAMPLE = ROOT / "configs" / "compare" / "tip_hitter.yaml"


def refused(argv, capsys, out: Path) -> str:
    """Run ``racketopt ARGV --out OUT``: exit 2, one line on stderr, nothing written, in a moment; the line."""
    t0 = time.perf_counter()
    code = main([str(a) for a in argv] + ["--out", str(out)])
    elapsed = time.perf_counter() - t0
    err = capsys.readouterr().err.strip()
    assert code == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert not out.exists()
    assert elapsed < 10, "refused only after simulating?"
    return err


def test_a_bad_hits_file_names_its_line_and_key(tmp_path, capsys):
    hits = tmp_path / "hits.yaml"
    hits.write_text("hits:\n  from_tip_cm:\n    mean: 16\n    sd: -3\n")
    err = refused(["compare", FRAME, "--hits", hits], capsys, tmp_path / "out")
    assert f"{hits}:4: hits.from_tip_cm.sd: must be positive" in err


def test_a_bad_racket_config_is_refused(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("racket: {spec: {mass_g: 318, balance_cm: 33, swingweight_kgcm2: 100, ra: 70}, "
                   "string_tension_lb: 55}\n")
    err = refused(["compare", FRAME, bad], capsys, tmp_path / "out")
    assert "bad.yaml" in err and "racket.spec.swingweight_kgcm2" in err


def test_a_config_without_racket_section_is_refused(tmp_path, capsys):
    err = refused(["compare", FRAME, ROOT / "configs" / "paper_baseline.yaml"], capsys, tmp_path / "out")
    assert "paper_baseline.yaml: racket:" in err and "racket section" in err


def test_a_fitted_yaml_without_racket_section_says_how_to_place_it(tmp_path, capsys):
    fitted = tmp_path / "fitted.yaml"
    fitted.write_text(yaml.safe_dump(config_data(None, "x_fitted", "fitted", ModelSpec("paper", "unilateral"),
                                                 1e-5, Params())))
    err = refused(["compare", FRAME, fitted], capsys, tmp_path / "out")
    assert "fitted.yaml: racket:" in err and "length_cm" in err and "head_size_in2" in err


def test_a_mean_off_the_strings_is_refused_at_its_key(tmp_path, capsys):
    hits = tmp_path / "hits.yaml"
    hits.write_text("hits:\n  from_tip_cm: {mean: 38, sd: 3}\n")
    err = refused(["compare", FRAME, CLASH, "--hits", hits], capsys, tmp_path / "out")
    assert f"{hits}:2: hits.from_tip_cm.mean:" in err and "babolat_pure_drive_2021" in err and "off the strings" in err
    err = refused(["compare", FRAME, "--uniform-cm", "0.1", "20"], capsys, tmp_path / "out")
    assert "--uniform-cm" in err and "leaves the strings" in err


@pytest.mark.parametrize("argv, words", [
    (["--hits", EXAMPLE, "--mean-cm", "15"], "not both"),
    (["--points", "10"], "--points 10"),
    (["--points", "9999"], "--points 9999"),
    (["--sd-cm", "-1"], "--sd-cm"),
    (["--speed-sd", "2"], "--speed-sd"),
    (["--relative-to", "tip"], "--relative-to"),
    (["--hits", ROOT / "configs" / "none.yaml"], "no such file"),
    (["--hits", FRAME], "unknown section"),  # a config is not a hits file
])
def test_bad_arguments(tmp_path, capsys, argv, words):
    err = refused(["compare", FRAME, *argv], capsys, tmp_path / "out")
    assert words in err


@pytest.mark.parametrize("argv", [["--mean-cm", "150"], ["--uniform-cm", "50", "250"], ["--sd-cm", "300"]])
def test_a_position_beyond_any_frame_names_the_limit(tmp_path, capsys, argv):
    """Issue 22, item 9: the limit is the longest frame racketopt takes (racket.length_cm: 30 to 120 cm), not
    'the size limit of racketopt'."""
    err = refused(["compare", FRAME, *argv], capsys, tmp_path / "out")
    assert argv[0] in err and "the longest frame racketopt takes, 120 cm" in err and "size limit" not in err


def test_an_output_folder_that_is_a_file(tmp_path, capsys):
    target = tmp_path / "file"
    target.write_text("x")
    code = main(["compare", str(FRAME), "--out", str(target)])
    assert code == 2 and "is a file" in capsys.readouterr().err
    assert target.read_text() == "x"


def test_compare_answers_help(capsys):
    with pytest.raises(SystemExit) as stop:
        main(["compare", "--help"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    assert "RACKET" in out and "--hits" in out and "--mean-cm" in out and "--speed" in out


def test_rackets_on_different_models_are_refused(tmp_path, capsys):
    """A lumped and a frame config side by side: their criteria are different quantities, so one line naming the
    odd file and how to put them on one model."""
    on_frame = ROOT / "configs" / "frame_worst_vibration_pure_drive.yaml"
    data = yaml.safe_load(FRAME.read_text())
    data["model"]["kind"] = "lumped"  # the catalogue frame on the lumped model (the file says kind: frame)
    lumped = tmp_path / "lumped.yaml"
    lumped.write_text(yaml.safe_dump(data))
    err = refused(["compare", lumped, on_frame, "--speed", "25"], capsys, tmp_path / "out")
    assert f"{on_frame}: model.kind: frame, but {lumped} is lumped" in err and "--model frame" in err


def test_model_frame_needs_every_racket_to_have_a_spec_sheet(tmp_path, capsys):
    fitted = tmp_path / "fitted.yaml"
    data = config_data(None, "fitted", "a fitted model", ModelSpec("reciprocal", "unilateral"), 1e-5, Params())
    data["racket"] = {"length_cm": 68.58, "head_size_in2": 100}
    fitted.write_text(yaml.safe_dump(data))
    err = refused(["compare", FRAME, fitted, "--model", "frame"], capsys, tmp_path / "out")
    assert str(fitted) in err and "--model" in err


def test_the_heading_names_the_hit_flags_or_the_hits_file(tmp_path, capsys, monkeypatch):
    """The heading said "for the hits of command line" when the hits came from the flags."""
    from racketopt.analysis import compare
    from racketopt.errors import BadInput

    def stop(*args, **kwargs):
        raise BadInput("stopped after the heading")

    monkeypatch.setattr(compare, "compare_rackets", stop)
    main(["compare", str(FRAME), "--mean-cm", "15", "--out", str(tmp_path / "flags")])
    assert "comparing 1 racket(s) for the hits of the hit flags\n" in capsys.readouterr().out
    main(["compare", str(FRAME), "--hits", str(EXAMPLE), "--out", str(tmp_path / "file")])
    assert f"for the hits of {EXAMPLE}" in capsys.readouterr().out
