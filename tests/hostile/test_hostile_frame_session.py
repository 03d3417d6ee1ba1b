"""The frame explorer's session under hostile knobs: every value is validated as the config's value;
a bad one is its one-line message naming the key, nothing is applied and the last good views stay."""

from __future__ import annotations

import math

import pytest

from racketopt.app import FrameExplorerSession
from racketopt.app.frame_session import FRAME_KNOBS

SMALL = {"model.frame.elements": 16, "model.frame.bending_modes": 4, "model.frame.window_ms": 20,
         "model.frame.samples": 100}
NUMBERS = [None, True, "abc", "1:30", float("nan"), float("inf"), 1e308, 10 ** 400, -1]
HOSTILE = ([(name, value) for name in ("tension_lb", "v0", "mass_g", "balance_cm", "swingweight_kgcm2", "ra")
            for value in NUMBERS]
           + [("tension_lb", 200), ("v0", 0.5), ("v0", 100), ("ra", 5), ("balance_cm", 80),
              ("swingweight_kgcm2", 50), ("hand", "left"), ("hand", None), ("hand", 1), ("hand", True),
              ("frequency_hz", 150), ("elements", 10)])


@pytest.fixture(scope="module")
def session(frame_config):
    return FrameExplorerSession(frame_config(SMALL))


@pytest.mark.parametrize("name, value", HOSTILE)
def test_a_hostile_knob_value_is_its_message_and_nothing_is_applied(session, name, value):
    before = session.current_views
    ok, message = session.set_knob(name, value)
    assert not ok and message and "\n" not in message and len(message) < 400, message
    key = FRAME_KNOBS[name][0] if name in FRAME_KNOBS else name
    assert message.startswith(key), message
    assert session.current_views is before and session.current is session.baseline
    assert all(math.isfinite(v) for _label, _b, v, _unit in session.number_rows())


@pytest.mark.parametrize("value", [None, "x", float("nan"), float("inf"), -5, 80, True])
def test_a_hostile_impact_point_is_its_message(session, value):
    before, point = session.current_views, session.point_cm
    ok, message = session.choose_point(value)
    assert not ok and message.startswith("impact point") and "\n" not in message, message
    assert session.current_views is before and session.point_cm == point
