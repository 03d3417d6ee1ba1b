"""Hostile hits files and racket lists for ``racketopt compare``: refused at once with one line and exit 2,
nothing written, never a runaway."""

from __future__ import annotations

from pathlib import Path

import pytest

from racketopt.analysis.compare import MAX_RACKETS
from racketopt.cli import main

ROOT = Path(__file__).resolve().parents[2]
FRAME = ROOT / "configs" / "rackets" / "wilson_clash_100l.yaml"

ALIAS_BOMB = "a: &a [x, x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{n}: &{n} [{', '.join([f'*{p}'] * 10)}]\n" for p, n in zip("abcdefgh", "bcdefghi")) + "hits: *i\n"

HOSTILE = {
    "alias_bomb": (ALIAS_BOMB.encode(), "values"),
    "object_tag": (b"hits: !!python/object/apply:os.system [echo hi]\n", "not allowed"),
    "nul_bytes": (b"hits:\x00\n", "NUL"),
    "not_utf8": (b"hits: {from_tip_cm: {mean: \xff}}\n", "UTF-8"),
    "merge_key": (b"base: &b {mean: 16, sd: 3}\nhits:\n  from_tip_cm: {<<: *b}\n", "merge"),
    "huge_number": (b"hits: {from_tip_cm: {mean: 1" + b"0" * 400 + b", sd: 3}}\n", "out of range"),
    "nan_spread": (b"hits: {from_tip_cm: {mean: 16, sd: .nan}}\n", "finite"),
    "list_at_top": (b"- hits\n", "mapping"),
    "speeds_beyond_limit": (b"hits: {from_tip_cm: {mean: 16, sd: 3}, ball_speed: {values: ["
                            + b", ".join([b"20"] * 5000) + b"]}}\n", "limit"),
}


@pytest.mark.parametrize("name", HOSTILE)
def test_hostile_hits_files_are_refused_in_a_moment(tmp_path, capsys, name, refused):
    data, words = HOSTILE[name]
    path = tmp_path / f"{name}.yaml"
    path.write_bytes(data)
    err = refused(["compare", FRAME, "--hits", path], capsys, tmp_path / "out")
    assert words in err and f"{name}.yaml" in err


def test_a_folder_or_a_device_as_the_hits_file(tmp_path, capsys, refused):
    assert "is a folder" in refused(["compare", FRAME, "--hits", tmp_path], capsys, tmp_path / "out")
    assert "/dev/zero" in refused(["compare", FRAME, "--hits", "/dev/zero"], capsys, tmp_path / "out")


def test_too_many_rackets_are_refused_before_any_work(tmp_path, capsys, refused):
    err = refused(["compare", *[FRAME] * (MAX_RACKETS + 1)], capsys, tmp_path / "out")
    assert f"at most {MAX_RACKETS}" in err


def test_a_hostile_name_cannot_choose_the_output_folder(tmp_path, capsys, monkeypatch):
    path = tmp_path / "h.yaml"
    path.write_text("name: ../../escape\nhits: {from_tip_cm: {mean: 16, sd: 3}}\n")
    monkeypatch.chdir(tmp_path)
    code = main(["compare", str(FRAME), "--hits", str(path)])
    err = capsys.readouterr().err
    assert code == 2 and "h.yaml:1: name:" in err and not (tmp_path / "results").exists()
