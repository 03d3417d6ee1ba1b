"""The three sweet spots in design problems: ``design.objective.kind`` and ``sweet_spot_window``, parsed and refused."""

from __future__ import annotations

import pytest

from racketopt.config import ConfigError, load, loads
from racketopt.config.design import SpotWindow

HEAD = """model:
  contact: unilateral
design:
  variables:
    k3: [3.0e+4, 1.2e+5]
"""


def _design(body: str, head: str = HEAD) -> str:
    return head + body


def test_kind_defaults_to_vibration_and_existing_configs_stay(paper_config_path):
    cfg = load(paper_config_path.parent / "move_sweetspot.yaml")
    assert cfg.design.objective.kind == "vibration"
    assert cfg.design.constraints.sweet_spot_windows == ()


def test_kind_and_windows_are_parsed():
    cfg = loads(_design("""  objective: {name: place_sweet_spot, p: 0.08, kind: shock}
  constraints:
    sweet_spot_window:
      - {kind: shock, p: 0.08, within: 0.01}
      - {kind: power, p: -0.05, within: 0.02}
"""))
    assert cfg.design.objective.kind == "shock"
    assert cfg.design.constraints.sweet_spot_windows == (SpotWindow("shock", 0.08, 0.01),
                                                         SpotWindow("power", -0.05, 0.02))
    assert cfg.design.constraints.sweet_spot_windows[1].interval == pytest.approx((-0.07, -0.03))


BAD = {
    # name: (design body, head, key, line)
    "kind_of_min_peak": ("  objective: {name: min_peak, p: 0.08, kind: shock}\n", HEAD,
                         "design.objective.kind", 6),
    "unknown_kind": ("  objective: {name: place_sweet_spot, p: 0.08, kind: comfort}\n", HEAD,
                     "design.objective.kind", 6),
    "power_needs_unilateral": ("  objective: {name: place_sweet_spot, p: 0.08, kind: power}\n",
                               HEAD.replace("unilateral", "linear"), "design.objective.kind", 6),
    "window_not_a_list": ("  objective: {name: min_peak, p: 0.08}\n  constraints:\n    sweet_spot_window: 0.08\n",
                          HEAD, "design.constraints.sweet_spot_window", 8),
    "window_unknown_key": ("  objective: {name: min_peak, p: 0.08}\n  constraints:\n    sweet_spot_window:\n"
                           "      - {kind: shock, p: 0.08, width: 0.01}\n", HEAD,
                           "design.constraints.sweet_spot_window[0].width", 9),
    "window_missing_within": ("  objective: {name: min_peak, p: 0.08}\n  constraints:\n    sweet_spot_window:\n"
                              "      - {kind: shock, p: 0.08}\n", HEAD, "design.constraints.sweet_spot_window[0]", 9),
    "window_off_the_rod": ("  objective: {name: min_peak, p: 0.08}\n  constraints:\n    sweet_spot_window:\n"
                           "      - {kind: shock, p: 0.3, within: 0.01}\n", HEAD,
                           "design.constraints.sweet_spot_window[0].p", 9),
    "window_covers_the_rod": ("  objective: {name: min_peak, p: 0.08}\n  constraints:\n    sweet_spot_window:\n"
                              "      - {kind: vibration, p: 0.0, within: 0.19}\n", HEAD,
                              "design.constraints.sweet_spot_window[0].within", 9),
    "window_power_linear": ("  objective: {name: min_peak, p: 0.08}\n  constraints:\n    sweet_spot_window:\n"
                            "      - {kind: power, p: 0.0, within: 0.01}\n", HEAD.replace("unilateral", "linear"),
                            "design.constraints.sweet_spot_window[0].kind", 9),
    "window_outside_sweep": ("  objective: {name: min_peak, p: 0.08}\n  constraints:\n    sweet_spot_window:\n"
                             "      - {kind: shock, p: -0.15, within: 0.01}\nsweep: {p_min: 0.0, p_max: 0.2}\n", HEAD,
                             "design.constraints.sweet_spot_window[0].p", 9),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_kinds_and_windows_name_the_line_and_key(case):
    body, head, key, line = BAD[case]
    with pytest.raises(ConfigError) as info:
        loads(_design(body, head), "bad.yaml")
    assert info.value.key == key, str(info.value)
    assert info.value.line == line, str(info.value)
    assert str(info.value).startswith(f"bad.yaml:{line}: {key}: ")


def test_a_window_in_cm_from_the_tip_is_the_window_in_m_on_the_frame():
    import yaml
    from pathlib import Path

    from racketopt.config import ConfigError, loads

    root = Path(__file__).resolve().parents[2]
    data = yaml.safe_load((root / "configs" / "rackets" / "babolat_pure_drive_2021.yaml").read_text())
    data["model"]["kind"] = "lumped"  # the lumped model's design problem (the catalogue says kind: frame)
    data["design"] = {"variables": {"k2": [1e5, 4e5]}, "objective": {"name": "min_peak", "p": 0.0},
                      "constraints": {"sweet_spot_window": [{"kind": "vibration", "from_tip_cm": 20.0,
                                                             "within_cm": 2.0}]}}
    cfg = loads(yaml.safe_dump(data))
    w = cfg.design.constraints.sweet_spot_windows[0]
    g = cfg.racket.geometry
    assert float(g.from_tip(w.p)) * 100 == pytest.approx(20.0) and w.within == pytest.approx(0.02)
    data["design"]["constraints"]["sweet_spot_window"][0]["from_tip_cm"] = 69.0
    with pytest.raises(ConfigError, match=r"sweet_spot_window\[0\]\.from_tip_cm"):
        loads(yaml.safe_dump(data))
    data.pop("racket")
    data["model"]["params"] = {"v0": 25.0}
    data["design"]["constraints"]["sweet_spot_window"][0]["from_tip_cm"] = 20.0
    with pytest.raises(ConfigError, match="need a racket section"):
        loads(yaml.safe_dump(data))
