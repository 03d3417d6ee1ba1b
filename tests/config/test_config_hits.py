"""Hit distributions (racketopt.config.hits): hits files and flags parsed, bad ones refused at FILE:LINE: KEY."""

from __future__ import annotations

from pathlib import Path

import pytest

from racketopt.config import ConfigError
from racketopt.config.hits import (DEFAULT_SD_CM, SPEED_SDS, AlongFace, default_hits, hits_from_flags, load_hits,
                                   loads_hits)

ROOT = Path(__file__).resolve().parents[2]


def test_the_shipped_example_is_a_player_who_hits_2_cm_toward_the_tip():
    hits = load_hits(ROOT / "configs" / "compare" / "tip_hitter.yaml")
    assert hits.name == "tip_hitter"
    assert hits.along == AlongFace("normal", "face_centre", -2.0, 3.0)
    assert hits.across_sd_cm == 3.0
    assert (hits.speed.kind, hits.speed.mean, hits.speed.sd) == ("normal", 25.0, 3.0)
    assert hits.speed.range == (25.0 - SPEED_SDS * 3.0, 25.0 + SPEED_SDS * 3.0)
    # on a racket whose face centre is 17.3 cm from the tip: 15.3 cm from the tip
    assert hits.along.on_racket(17.3) == AlongFace("normal", "tip", pytest.approx(15.3), 3.0)


def test_the_forms_of_a_hits_file():
    h = loads_hits("hits: {from_tip_cm: {uniform: [12, 20]}, ball_speed: {values: [20, 30], weights: [1, 3]}}",
                   name="u")
    assert h.name == "u" and h.along == AlongFace("uniform", "tip", range_cm=(12.0, 20.0))
    assert (h.speed.kind, h.speed.values, h.speed.weights) == ("values", (20.0, 30.0), (1.0, 3.0))
    assert h.along.on_racket(17.0) == h.along  # absolute positions do not move
    rel = loads_hits("hits: {relative_to: face_centre, from_tip_cm: {uniform: [-3, 1]}, ball_speed: '2.5e1'}")
    assert rel.along.on_racket(17.0).range_cm == (14.0, 18.0)
    assert (rel.speed.kind, rel.speed.values, rel.speed.weights) == ("values", (25.0,), (1.0,))
    plain = loads_hits("hits: {from_tip_cm: {mean: 16, sd: 2}}")
    assert plain.speed.kind == "racket" and plain.across_sd_cm is None and plain.along.relative_to == "tip"
    assert set(plain.as_dict()) == {"name", "source", "description", "along", "across_sd_cm", "ball_speed"}


BAD = {
    # name: (text, key, line)
    "no_hits": ("name: x\n", "hits", None),
    "unknown_top": ("hits:\n  from_tip_cm: {mean: 16, sd: 2}\nplayer: me\n", "player", 3),
    "unknown_key": ("hits:\n  from_tip_cm: {mean: 16, sd: 2}\n  spin: 3\n", "hits.spin", 3),
    "no_position": ("hits:\n  ball_speed: 25\n", "hits.from_tip_cm", 1),
    "sd_missing": ("hits:\n  from_tip_cm: {mean: 16}\n", "hits.from_tip_cm", 2),
    "sd_negative": ("hits:\n  from_tip_cm:\n    mean: 16\n    sd: -1\n", "hits.from_tip_cm.sd", 4),
    "both_forms": ("hits:\n  from_tip_cm: {mean: 16, sd: 2, uniform: [1, 2]}\n", "hits.from_tip_cm", 2),
    "uniform_reversed": ("hits:\n  from_tip_cm:\n    uniform: [20, 12]\n", "hits.from_tip_cm.uniform", 3),
    "uniform_one_number": ("hits:\n  from_tip_cm: {uniform: [20]}\n", "hits.from_tip_cm.uniform", 2),
    "mean_not_a_number": ("hits:\n  from_tip_cm: {mean: centre, sd: 2}\n", "hits.from_tip_cm.mean", 2),
    "origin": ("hits:\n  relative_to: butt\n  from_tip_cm: {mean: 16, sd: 2}\n", "hits.relative_to", 2),
    "across_without_sd": ("hits:\n  from_tip_cm: {mean: 16, sd: 2}\n  across_cm: {mean: 1}\n",
                          "hits.across_cm.mean", 3),
    "speed_reaches_zero": ("hits:\n  from_tip_cm: {mean: 16, sd: 2}\n  ball_speed:\n    mean: 20\n    sd: 7\n",
                           "hits.ball_speed.sd", 5),
    "speed_weights_count": (("hits:\n  from_tip_cm: {mean: 16, sd: 2}\n  ball_speed:\n    values: [20, 30]\n"
                             "    weights: [1]\n"), "hits.ball_speed.weights", 5),
    "speed_weights_zero": ("hits:\n  from_tip_cm: {mean: 16, sd: 2}\n  ball_speed: {values: [20], weights: [0]}\n",
                           "hits.ball_speed.weights", 3),
    "speed_negative": ("hits:\n  from_tip_cm: {mean: 16, sd: 2}\n  ball_speed: -3\n", "hits.ball_speed", 3),
    "too_many_speeds": ("hits:\n  from_tip_cm: {mean: 16, sd: 2}\n  ball_speed: {values: [" + ", ".join(["20"] * 51)
                        + "]}\n", "hits.ball_speed.values", 3),
    "bad_name": ("name: ../up\nhits:\n  from_tip_cm: {mean: 16, sd: 2}\n", "name", 1),
}


@pytest.mark.parametrize("name", BAD)
def test_bad_hits_files_name_file_line_and_key(name):
    text, key, line = BAD[name]
    with pytest.raises(ConfigError) as err:
        loads_hits(text, source="hits.yaml")
    exc = err.value
    assert (exc.source, exc.key) == ("hits.yaml", key), str(exc)
    if line is not None:
        assert exc.line == line, str(exc)
    assert str(exc).startswith("hits.yaml")


def test_missing_file_is_a_config_error(tmp_path):
    with pytest.raises(ConfigError, match="no such file"):
        load_hits(tmp_path / "none.yaml")


def test_flags_make_the_same_distribution_as_a_file():
    flags = hits_from_flags(mean_cm=-2, sd_cm=3, relative_to="face_centre", across_sd_cm=3, speed=25, speed_sd=3)
    file = load_hits(ROOT / "configs" / "compare" / "tip_hitter.yaml")
    assert (flags.along, flags.speed, flags.across_sd_cm) == (file.along, file.speed, file.across_sd_cm)
    assert flags.source == "command line" and flags.name == "flags"
    uniform = hits_from_flags(uniform_cm=[10, 20], speed=30)
    assert uniform.along == AlongFace("uniform", "tip", range_cm=(10.0, 20.0))
    assert uniform.speed.values == (30.0,)


def test_without_flags_the_hits_centre_on_each_face():
    d = default_hits()
    assert d.along == AlongFace("normal", "face_centre", 0.0, DEFAULT_SD_CM) and d.speed.kind == "racket"
    assert hits_from_flags(sd_cm=5).along == AlongFace("normal", "face_centre", 0.0, 5.0)


@pytest.mark.parametrize("flags, flag", [
    ({"mean_cm": 16, "sd_cm": -1}, "--sd-cm"),
    ({"mean_cm": 500}, "--mean-cm"),
    ({"uniform_cm": [20, 10]}, "--uniform-cm"),
    ({"uniform_cm": [10, 20], "sd_cm": 2}, "--sd-cm"),
    ({"uniform_cm": [10, 20], "mean_cm": 15}, "--uniform-cm"),
    ({"relative_to": "tip"}, "--relative-to"),
    ({"mean_cm": 16, "speed_sd": 2}, "--speed-sd"),
    ({"mean_cm": 16, "speed": 20, "speed_sd": 8}, "--speed-sd"),
    ({"mean_cm": 16, "speed": 0}, "--speed"),
    ({"mean_cm": 16, "across_sd_cm": 0}, "--across-sd-cm"),
])
def test_bad_flags_name_the_flag(flags, flag):
    with pytest.raises(ConfigError) as err:
        hits_from_flags(**flags)
    assert err.value.key == flag and str(err.value).startswith(f"command line: {flag}: "), str(err.value)


def test_an_error_found_on_a_racket_points_at_the_file_line(tmp_path):
    path = tmp_path / "h.yaml"
    path.write_text("name: h\nhits:\n  from_tip_cm:\n    mean: 80\n    sd: 2\n")
    exc = load_hits(path).error("hits.from_tip_cm.mean", "off the strings")
    assert str(exc) == f"{path}:4: hits.from_tip_cm.mean: off the strings"
    assert str(hits_from_flags(mean_cm=80).error("hits.from_tip_cm.mean", "off")) == "command line: --mean-cm: off"
