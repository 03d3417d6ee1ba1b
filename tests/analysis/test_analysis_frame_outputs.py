"""The frame's spec sheet says the lead it carries (``racket.lead_g``) beside the numbers it changes."""

import pytest

from racketopt.analysis.frame_outputs import frame_spec, frame_spec_lines


def test_the_spec_sheet_of_a_leaded_frame_lists_its_lead(frame_config):
    cfg = frame_config({"model.frame.elements": 16, "racket.lead_g": {"12_oclock": 3.0, "handle": 2.0}})
    spec = frame_spec(cfg, with_spots=False)
    assert spec["lead_total_g"] == 5.0
    assert [(i["position"], i["grams"]) for i in spec["lead"]] == [("12_oclock", 3.0), ("handle", 2.0)]
    assert spec["lead"][0]["from_butt_cm"] == pytest.approx(68.58 - 1.0)
    assert spec["mass_g"] == pytest.approx(318 + 5.0, rel=1e-12)      # the sheet is the frame before the lead
    lines = frame_spec_lines(spec)
    assert lines[1] == ("with 5.0 g of lead (racket.lead_g): 3.0 g at 12 o'clock (67.6 cm from the butt), "
                        "2.0 g under the grip (10.0 cm from the butt)")
    bare = frame_spec(frame_config({"model.frame.elements": 16}), with_spots=False)
    assert bare["lead"] == [] and bare["lead_total_g"] == 0
    assert not any("lead" in line for line in frame_spec_lines(bare))
