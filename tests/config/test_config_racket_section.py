"""``racket.lead_g``: lead on a frame config at the named positions of the customisation's vocabulary."""

import pytest

from racketopt.config.customise import lead_positions
from racketopt.errors import ConfigError

LENGTH = 0.6858                                       # 27 in [m]


def test_lead_is_read_in_grams_at_named_positions(frame_config):
    cfg = frame_config({"racket.lead_g": {"12_oclock": 2.5, "handle": 3}})
    assert cfg.racket.lead_g == (("12_oclock", 2.5), ("handle", 3.0))
    places = lead_positions(cfg.racket)
    assert places["12_oclock"].from_butt == pytest.approx(LENGTH - 0.01)   # inside the hoop at the tip
    assert places["handle"].from_butt == pytest.approx(0.10)


def test_own_positions_take_lead_too(frame_config):
    cfg = frame_config({"racket.lead_positions_cm": {"bumper": 66.5}, "racket.lead_g": {"bumper": 1.5}})
    assert cfg.racket.lead_g == (("bumper", 1.5),)


@pytest.mark.parametrize("lead, key", [({"hande": 2}, "racket.lead_g.hande"), ({"handle": -1}, "racket.lead_g.handle"),
                                       ({"handle": 101}, "racket.lead_g.handle"), ([2, 3], "racket.lead_g"),
                                       ({}, "racket.lead_g")])
def test_bad_lead_is_one_line_at_its_key(lead, key, frame_config):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        frame_config({"racket.lead_g": lead})


def test_the_lumped_model_refuses_it_and_says_where_its_lead_goes(frame_config):
    with pytest.raises(ConfigError, match=r"racket\.lead_g: .*design\.variables\.lead_g"):
        frame_config({"model.kind": "lumped", "racket.lead_g": {"handle": 2}})
