"""Tests of racketopt.config: the paper config, and one-line errors with file, line and key.

Each bad config is written out in full; the line the error must name is marked in the
text with ``#<-`` and found from that mark (not from the code's own answer).
"""

from __future__ import annotations

import dataclasses
import textwrap
from pathlib import Path

import pytest
import yaml

from racketopt.config import Config, ConfigError, from_dict, load, loads
from racketopt.config import ModelSpec
from racketopt.config import Params
from racketopt.config import SimSettings

BASE = textwrap.dedent("""\
    name: test_racket
    model:
      formulation: paper
      contact: linear
      params:
        m1: 0.05
        m2: 0.12
        m3: 0.24
        I: 0.04
        k1: 8.0e+4
        k2: 2.8e+5
        k3: 6.0e+4
        c: 20.0
        l1: 0.2
        l2: 0.2
        v0: 30.0
    simulation:
      duration: 0.03
      samples: 3001
      window: 0.005
      p: 0.125
    sweep:
      p_min: -0.2
      p_max: 0.2
      points: 41
    """)

DESIGN = textwrap.dedent("""\
    design:
      variables:
        k1: [5.0e+4, 9.0e+4]
        m2: {lower: 0.1, upper: 0.2, start: 0.12}
      objective:
        name: wide_sweet_spot
        zone: [0.05, 0.15]
      constraints:
        total_mass: fixed
      solver:
        starts: 2
    """)


def edit(old: str, new: str, text: str = BASE) -> str:
    assert text.count(old) == 1, old
    return text.replace(old, new)


def marked_line(text: str) -> int:
    lines = [i + 1 for i, line in enumerate(text.splitlines()) if "#<-" in line]
    assert len(lines) == 1
    return lines[0]


# (case, text, dotted key) -- the line is the one marked #<-
BAD = [
    ("unknown top-level key", BASE + "extra: 1  #<-\n", "extra"),
    ("unknown key in model.params", edit("    v0: 30.0\n", "    v0: 30.0\n    k4: 1.0  #<-\n"),
     "model.params.k4"),
    ("zero stiffness", edit("    k2: 2.8e+5\n", "    k2: 0  #<-\n"), "model.params.k2"),
    ("negative stiffness", edit("    k3: 6.0e+4\n", "    k3: -6.0e+4  #<-\n"), "model.params.k3"),
    ("negative damping", edit("    c: 20.0\n", "    c: -1.0  #<-\n"), "model.params.c"),
    ("text for a number", edit("    m2: 0.12\n", "    m2: heavy  #<-\n"), "model.params.m2"),
    ("text for a simulation number", edit("  duration: 0.03\n", "  duration: long  #<-\n"),
     "simulation.duration"),
    ("boolean for a number", edit("    k1: 8.0e+4\n", "    k1: yes  #<-\n"), "model.params.k1"),
    ("impact point outside the rod", edit("  p: 0.125\n", "  p: 0.3  #<-\n"), "simulation.p"),
    ("window longer than duration", edit("  window: 0.005\n", "  window: 0.05  #<-\n"),
     "simulation.window"),
    ("duplicate key", edit("    m3: 0.24\n", "    m3: 0.24\n    m3: 0.25  #<-\n"), "model.params.m3"),
    ("unknown formulation", edit("  formulation: paper\n", "  formulation: mirrored  #<-\n"),
     "model.formulation"),
    ("sweep p_min outside the rod", edit("  p_min: -0.2\n", "  p_min: -0.3  #<-\n"), "sweep.p_min"),
    ("lower > upper", BASE + edit("    k1: [5.0e+4, 9.0e+4]\n", "    k1: [9.0e+4, 5.0e+4]  #<-\n", DESIGN),
     "design.variables.k1"),
    ("variable that is not a parameter",
     BASE + edit("    k1: [5.0e+4, 9.0e+4]\n", "    k9: [1.0, 2.0]  #<-\n", DESIGN), "design.variables.k9"),
    ("variable bounds not valid for the parameter",
     BASE + edit("    k1: [5.0e+4, 9.0e+4]\n", "    k1: [-1.0, 9.0e+4]  #<-\n", DESIGN), "design.variables.k1"),
    ("start outside the bounds",
     BASE + edit("start: 0.12}\n", "start: 0.3}  #<-\n", DESIGN), "design.variables.m2.start"),
    ("zone outside the rod", BASE + edit("    zone: [0.05, 0.15]\n", "    zone: [0.05, 0.3]  #<-\n", DESIGN),
     "design.objective.zone[1]"),
    ("rebound_speed on linear contact",
     BASE + edit("    total_mass: fixed\n", "    total_mass: fixed\n    rebound_speed: {min: 10.0}  #<-\n",
                 DESIGN), "design.constraints.rebound_speed"),
    ("unknown objective name",
     BASE + edit("    name: wide_sweet_spot\n", "    name: max_fun  #<-\n", DESIGN), "design.objective.name"),
    ("negative screen", BASE + edit("    starts: 2\n", "    starts: 2\n    screen: -1  #<-\n", DESIGN),
     "design.solver.screen"),
    ("fractional screen", BASE + edit("    starts: 2\n", "    starts: 2\n    screen: 2.5  #<-\n", DESIGN),
     "design.solver.screen"),
    ("screen beyond its size limit",
     BASE + edit("    starts: 2\n", "    starts: 2\n    screen: 1000000  #<-\n", DESIGN), "design.solver.screen"),
    ("screen smaller than the random starts",
     BASE + edit("    starts: 2\n", "    starts: 6\n    screen: 3  #<-\n", DESIGN), "design.solver.screen"),
]


@pytest.mark.parametrize("case, text, key", BAD, ids=[c[0] for c in BAD])
def test_bad_config_names_file_line_and_key(tmp_path, case, text, key):
    path = tmp_path / "bad_racket.yaml"
    path.write_text(text)
    line = marked_line(text)
    with pytest.raises(ConfigError) as info:
        load(path)
    err = info.value
    msg = str(err)
    assert "\n" not in msg
    assert str(path) in msg
    assert f"{path}:{line}:" in msg, (msg, line)
    assert key in msg
    assert err.line == line and err.key == key and err.source == str(path)


@pytest.mark.parametrize("case, text", [
    ("mapping value on a scalar line", edit("    k1: 8.0e+4\n", "    k1: 8.0e+4: 5  #<-\n")),
    ("bad indentation", edit("    m3: 0.24\n", "      m3: 0.24  #<-\n")),
    ("tab indentation", edit("    m1: 0.05\n", "\tm1: 0.05  #<-\n")),
])
def test_invalid_yaml_syntax(tmp_path, case, text):
    path = tmp_path / "broken.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        load(path)
    msg = str(info.value)
    assert "\n" not in msg and "Traceback" not in msg
    assert f"{path}:{marked_line(text)}:" in msg
    assert "YAML" in msg


def test_missing_and_non_mapping_files(tmp_path):
    with pytest.raises(ConfigError) as info:
        load(tmp_path / "nope.yaml")
    assert str(tmp_path / "nope.yaml") in str(info.value)
    path = tmp_path / "list.yaml"
    path.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError) as info:
        load(path)
    assert str(path) in str(info.value)


def _tagged(marker: Path) -> dict[str, str]:
    cmd = f'!!python/object/apply:os.system ["touch {marker}"]'
    return {
        "scalar position": edit("    m2: 0.12\n", f"    m2: {cmd}  #<-\n"),
        "name tag": edit("    m2: 0.12\n", "    m2: !!python/name:os.system  #<-\n"),
        "mapping tag": edit("  params:\n", "  params: !!python/object:racketopt.config.params.Params  #<-\n"),
        "list position": BASE + edit("    k1: [5.0e+4, 9.0e+4]\n",
                                     '    k1: !!python/object/apply:os.system [5.0e+4, 9.0e+4]  #<-\n',
                                     DESIGN),
        "whole document": "--- !!python/object/new:dict  #<-\n" + BASE,
    }


TAG_CASES = ["scalar position", "name tag", "mapping tag", "list position", "whole document"]


@pytest.mark.parametrize("case", TAG_CASES)
def test_python_tags_are_never_constructed(tmp_path, case):
    marker = tmp_path / "pwned"
    path = tmp_path / "tagged.yaml"
    path.write_text(_tagged(marker)[case])
    try:
        load(path)
    except ConfigError:
        pass
    assert not marker.exists()


@pytest.mark.parametrize("case", [
    "scalar position", "name tag",
    "mapping tag",
    "list position",
    "whole document",
])
def test_python_tags_are_rejected(tmp_path, case):
    path = tmp_path / "tagged.yaml"
    text = _tagged(tmp_path / "pwned")[case]
    path.write_text(text)
    with pytest.raises(ConfigError) as info:
        load(path)
    assert f"{path}:{marked_line(text)}:" in str(info.value)


def test_python_tag_error_names_the_key(tmp_path):
    path = tmp_path / "tagged.yaml"
    path.write_text(_tagged(tmp_path / "pwned")["name tag"])
    with pytest.raises(ConfigError) as info:
        load(path)
    assert "model.params.m2" in str(info.value)


# ------------------------------------------------------------------------- good configs

def test_paper_baseline_has_the_paper_values(paper_config_path):
    cfg = load(paper_config_path)
    assert isinstance(cfg, Config)
    assert cfg.name == "paper_baseline"
    assert cfg.source == str(paper_config_path)
    assert cfg.spec.formulation == "paper" and cfg.spec.contact == "linear"
    # docs/model.md
    paper = {"m1": 0.05, "m2": 0.12, "m3": 0.24, "I": 0.04, "k1": 8.0e4, "k2": 2.8e5, "k3": 6.0e4,
             "c": 20.0, "l1": 0.2, "l2": 0.2, "v0": 30.0}
    assert cfg.params.as_dict() == paper
    s = cfg.settings
    assert (s.duration, s.samples, s.window, s.rtol, s.atol, s.method) == (0.03, 3001, 0.005, 1e-8, 1e-10, "adams")
    assert s.dt == pytest.approx(1e-5)
    assert cfg.p == 0.125
    assert (cfg.sweep.p_min, cfg.sweep.p_max, cfg.sweep.points, cfg.sweep.level, cfg.sweep.level_factor) == (
        -0.2, 0.2, 81, None, 1.5)
    assert cfg.design is None


def test_design_section_parsed():
    cfg = loads(BASE + DESIGN, "d.yaml")
    d = cfg.design
    assert [(v.name, v.lower, v.upper, v.start) for v in d.variables] == [
        ("k1", 5e4, 9e4, None), ("m2", 0.1, 0.2, 0.12)]
    assert d.objective.name == "wide_sweet_spot" and d.objective.zone == (0.05, 0.15)
    assert d.constraints.total_mass == pytest.approx(0.12 + 0.24)
    assert d.solver.starts == 2
    assert d.solver.screen == 0  # no screen unless asked for
    screened = loads(BASE + edit("    starts: 2\n", "    starts: 2\n    screen: 64\n", DESIGN), "d.yaml")
    assert screened.design.solver.screen == 64


def test_numbers_that_yaml_reads_as_text_are_accepted():
    text = edit("    k1: 8.0e+4\n", "    k1: 8e4\n")
    text = edit("  duration: 0.03\n", "  duration: 3e-2\n  rtol: 1e-8\n  atol: 1e-10\n", text)
    raw = yaml.safe_load(text)
    assert isinstance(raw["model"]["params"]["k1"], str)  # YAML 1.1: text, not a number
    assert isinstance(raw["simulation"]["rtol"], str)
    cfg = loads(text, "sci.yaml")
    assert cfg.params.k1 == 8e4
    assert cfg.settings.rtol == 1e-8 and cfg.settings.atol == 1e-10 and cfg.settings.duration == 0.03


def test_empty_sections_take_defaults():
    cfg = loads("name: bare\n", "bare.yaml")
    assert cfg.params == Params()
    assert cfg.spec == ModelSpec()
    assert cfg.settings == SimSettings()
    assert cfg.design is None


def test_zero_ball_speed_rejected():
    with pytest.raises(ConfigError) as info:
        loads(edit("    v0: 30.0\n", "    v0: 0.0\n"), "v0.yaml")
    assert "model.params.v0" in str(info.value)


# ------------------------------------------------------------------ edits and round trip

def test_with_changes_revalidates(paper_config_path):
    cfg = load(paper_config_path)
    new = cfg.with_changes({"model.params.k1": 5e4})
    assert new.params.k1 == 5e4
    assert cfg.params.k1 == 8e4  # the original is untouched
    assert new.params == cfg.params.replace(k1=5e4)
    assert (new.spec, new.settings, new.p, new.sweep, new.name) == (cfg.spec, cfg.settings, cfg.p, cfg.sweep,
                                                                     cfg.name)
    both = cfg.with_changes({"model.formulation": "reciprocal", "simulation.p": -0.1})
    assert both.spec.formulation == "reciprocal" and both.p == -0.1
    with_design = loads(BASE + DESIGN, "d.yaml").with_changes({"design.objective.zone": [0.0, 0.1]})
    assert with_design.design.objective.zone == (0.0, 0.1)

    for change, key in [({"model.params.k1": -1.0}, "model.params.k1"),
                        ({"model.params.k9": 1.0}, "model.params.k9"),
                        ({"simulation.p": 0.3}, "simulation.p"),
                        ({"model.params.k1.x": 1.0}, "model.params.k1.x"),
                        ({"model.contact": "sticky"}, "model.contact")]:
        with pytest.raises(ConfigError) as info:
            cfg.with_changes(change)
        assert key in str(info.value) and info.value.key == key


def test_with_changes_error_line_is_not_misleading(paper_config_path):
    cfg = load(paper_config_path)
    with pytest.raises(ConfigError) as info:
        cfg.with_changes({"model.params.k1": -1.0})
    file_line = next(i + 1 for i, line in enumerate(paper_config_path.read_text().splitlines())
                     if line.strip().startswith("k1:"))
    assert info.value.line in (None, file_line), (info.value.line, file_line)


def test_from_dict_round_trip(paper_config_path):
    cfg = load(paper_config_path)
    again = from_dict(cfg.raw)
    for f in dataclasses.fields(Config):
        if f.name != "source":
            assert getattr(again, f.name) == getattr(cfg, f.name), f.name
    designed = loads(BASE + DESIGN, "d.yaml")
    assert from_dict(designed.raw).design == designed.design

    plain = from_dict({"name": "script", "model": {"params": {"k1": 5e4}}, "simulation": {"p": -0.05}})
    assert plain.name == "script" and plain.params.k1 == 5e4 and plain.p == -0.05
    with pytest.raises(ConfigError) as info:
        from_dict({"model": {"params": {"k1": "stiff"}}})
    assert "model.params.k1" in str(info.value)


# ------------------------------------------------------------------ positions in cm from the tip (issue 21, item 5)

def _pure_drive_text(objective: str, simulation: str = "") -> str:
    """The shipped Pure Drive design problem with another objective (YAML flow text) and simulation section."""
    from pathlib import Path

    import yaml

    data = yaml.safe_load((Path(__file__).resolve().parents[2] / "configs" / "wide_sweetspot_pure_drive.yaml").read_text())
    data["design"]["objective"] = yaml.safe_load(objective)
    if simulation:
        data["simulation"] = {**data["simulation"], **yaml.safe_load(simulation)["simulation"]}
    return yaml.safe_dump(data)


def test_the_objective_zone_and_the_impact_point_may_be_given_in_cm_from_the_tip():
    """The config's own comment: on this frame p = from_tip_cm - 20 cm (tip toward the k2 end); the
    shipped zone [-0.10, 0.05] m is 10-25 cm from the tip."""
    from racketopt.config import loads

    in_m = loads(_pure_drive_text("{name: wide_sweet_spot, zone: [-0.10, 0.05], points: 7}"), "m.yaml")
    in_cm = loads(_pure_drive_text("{name: wide_sweet_spot, zone_from_tip_cm: [10, 25], points: 7}",
                                   "\nsimulation: {from_tip_cm: 17.5}\n"), "cm.yaml")
    assert in_cm.design.objective.zone == pytest.approx(in_m.design.objective.zone, abs=1e-12)
    assert in_cm.p == pytest.approx(-0.025, abs=1e-12)
    placed = loads(_pure_drive_text("{name: min_peak, from_tip_cm: 14}"), "p.yaml")
    assert placed.design.objective.p == pytest.approx(-0.06, abs=1e-12)


@pytest.mark.parametrize("objective, simulation, key, words", [
    ("{name: min_peak, from_tip_cm: 14, p: -0.06}", "", "design.objective.from_tip_cm", "not both"),
    ("{name: wide_sweet_spot, zone_from_tip_cm: [25, 10]}", "", "design.objective.zone_from_tip_cm", "not below"),
    ("{name: wide_sweet_spot, zone_from_tip_cm: [10, 250]}", "", "design.objective.zone_from_tip_cm[1]", "at most"),
    ("{name: wide_sweet_spot, zone_from_tip_cm: 10}", "", "design.objective.zone_from_tip_cm", "[a, b] in cm"),
    ("{name: min_peak}", "", "design.objective", "from_tip_cm (cm from the tip)"),
    ("{name: min_peak, p: 0.0}", "\nsimulation: {from_tip_cm: -3}\n", "simulation.from_tip_cm", "at least"),
])
def test_a_bad_position_in_cm_is_one_line_naming_its_key(objective, simulation, key, words):
    from racketopt.config import ConfigError, loads

    with pytest.raises(ConfigError) as err:
        loads(_pure_drive_text(objective, simulation), "bad.yaml")
    assert err.value.key == key and words in str(err.value), str(err.value)


def test_cm_from_the_tip_without_a_racket_section_say_what_to_give():
    from racketopt.config import ConfigError, loads

    with pytest.raises(ConfigError, match="need a racket section; give the position as p in m"):
        loads("name: x\nsimulation: {from_tip_cm: 20}\n", "x.yaml")
