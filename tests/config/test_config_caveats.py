"""racketopt.config.caveats: the one place that decides which lumped-model numbers carry which caveat
(docs/racket.md, sections 7 and 8), and when a sweet spot is off the strings."""

from __future__ import annotations

import math

import pytest

from racketopt.config import loads
from racketopt.config.caveats import (FRAME_CAVEATS, PAPER_POWER, caveats, off_strings, quantity_caveat,
                                      spot_caveat, tag)

PAPER = "name: p\nmodel: {formulation: paper, contact: unilateral}\n"
RECIPROCAL = "name: r\nmodel: {formulation: reciprocal, contact: unilateral}\n"


def test_paper_power_is_not_physical_with_or_without_a_racket(pure_drive_yaml):
    assert caveats(loads(PAPER, "p.yaml")) == {"power": PAPER_POWER}
    on_frame = caveats(loads(pure_drive_yaml("paper"), "pd.yaml"))
    assert on_frame["power"] == PAPER_POWER  # says more than the frame's caveat
    assert "section 7" in PAPER_POWER and "not physical" in PAPER_POWER
    assert quantity_caveat(loads(PAPER, "p.yaml"), "e_apparent") == PAPER_POWER
    assert quantity_caveat(loads(PAPER, "p.yaml"), "rebound_speed_min") == PAPER_POWER
    assert quantity_caveat(loads(PAPER, "p.yaml"), "peak_to_peak") is None


def test_the_lumped_model_on_a_real_frame_is_not_validated(pure_drive_yaml):
    assert caveats(loads(RECIPROCAL, "r.yaml")) == {}  # the reciprocal rod, no frame: nothing to say
    on_frame = caveats(loads(pure_drive_yaml("reciprocal"), "pd.yaml"))
    assert on_frame == FRAME_CAVEATS
    assert all("not validated on a real frame" in t and "section 8" in t for t in on_frame.values())
    assert "12-14 cm" in on_frame["vibration"]  # the README's validation: 11.9-14.1 cm from the node
    assert "0.05-0.12" in on_frame["power"]  # the README's validation: e_A +0.052 ... +0.124
    assert caveats(loads(pure_drive_yaml("reciprocal"), "pd.yaml").with_changes({"model.kind": "frame"})) == {}


def test_off_the_strings_by_the_documented_face(pure_drive_yaml):
    cfg = loads(pure_drive_yaml("reciprocal"), "pd.yaml")
    # docs/racket.md section 1: an oval head of 100 in^2, length/width 1.3, its strung area from 1 cm below the tip
    half = math.sqrt(1.3 * 100 * 0.0254 ** 2 / math.pi) * 100
    lo, hi = 1.0, 1.0 + 2 * half
    assert hi == pytest.approx(33.6, abs=0.1)  # the face centre 17.3 cm from the tip, as the docs say
    assert off_strings(cfg, (lo + hi) / 2) is None and off_strings(cfg, lo + 0.01) is None
    assert off_strings(cfg, hi + 0.2).startswith("off the strings") and "throat" in off_strings(cfg, hi + 0.2)
    assert "at the tip" in off_strings(cfg, 0.5)
    assert off_strings(loads(RECIPROCAL, "r.yaml"), 50.0) is None  # no racket: no face to be off
    both = spot_caveat(cfg, "power", 40.0)
    assert tag(both) == "off the strings; not validated on a frame"


@pytest.mark.parametrize("name, kind", [
    ("e_apparent", "power"), ("rebound_speed", "power"), ("constraint_rebound_speed", "power"),
    ("max_rebound_speed", "power"), ("power_sweet_spot_from_tip_cm", "power"), ("power_sweet_spot", "power"),
    ("sweet_spot_window_2_power", "power"), ("robust_1_rebound_speed", "power"),
    ("hand_force", "shock"), ("constraint_hand_force", "shock"), ("min_hand_force_peak", "shock"),
    ("shock_sweet_spot_location", "shock"), ("sweet_spot_window_1_shock", "shock"),
    ("sweet_spot", "vibration"), ("sweet_spot_location", "vibration"), ("sweet_spot_optimum", "vibration"),
    ("min_peak_to_peak", "vibration"), ("width_optimum", "vibration"), ("interval_low", "vibration"),
    ("spec_balance_cm", None), ("optimum_k1", None), ("frequency_mode_1", None), ("total_mass", None),
    ("constraint_spec_swingweight_kgcm2", None), ("spectrum_peak_1_hz", None), ("contact_time", None),
    ("lead_total_g", None), ("solve_status", None),
])
def test_each_output_and_constraint_name_has_the_kind_its_number_is(name, kind):
    from racketopt.config.caveats import kind_of

    assert kind_of(name) == kind


def test_a_solve_s_objective_has_the_kind_of_what_it_optimises(pure_drive_yaml):
    from racketopt.config.caveats import kind_of

    cfg = loads(pure_drive_yaml("paper") + """
design:
  variables: {k3: [3.0e+4, 9.0e+4]}
  objective: {name: place_sweet_spot, kind: power, p: 0.0}
""", "pd.yaml")
    assert kind_of("objective_optimum", cfg) == "power"
    assert kind_of("objective_optimum") is None  # no design problem named: no kind to tell


def test_with_caveats_puts_each_text_right_after_its_number(pure_drive_yaml):
    from racketopt.config.caveats import with_caveats

    outputs = {"p": 0.0, "rebound_speed": 20.0, "hand_force_peak": 90.0, "contact_time": 0.004}
    assert list(with_caveats(loads(RECIPROCAL, "r.yaml"), outputs)) == list(outputs)  # nothing to say
    out = with_caveats(loads(PAPER, "p.yaml"), outputs)
    assert list(out) == ["p", "rebound_speed", "rebound_speed_caveat", "hand_force_peak", "contact_time"]
    assert out["rebound_speed_caveat"] == PAPER_POWER
    on_frame = with_caveats(loads(pure_drive_yaml("paper"), "pd.yaml"), outputs)
    assert on_frame["hand_force_peak_caveat"] == FRAME_CAVEATS["shock"]
    assert on_frame["rebound_speed_caveat"] == PAPER_POWER
