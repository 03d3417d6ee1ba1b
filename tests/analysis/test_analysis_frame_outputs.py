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


def test_modes_png_lists_each_mode_s_nodes_from_the_tip_as_the_terminal_does(frame_config, tmp_path, monkeypatch):
    """modes.png's legend gave the nodes from the butt end first (53.2, 15.4 cm), the terminal from the tip."""
    from racketopt.analysis.frame_outputs import frame_modes_lines, write_frame_modes_figure
    from racketopt.plots import frame as frame_plots

    cfg = frame_config({"model.frame.elements": 16})
    seen = {}
    real = frame_plots.frame_modes_figure

    def spy(from_tip_cm, shapes, frequencies_hz, nodes_cm, title):
        seen["nodes"] = nodes_cm
        return real(from_tip_cm, shapes, frequencies_hz, nodes_cm, title)

    monkeypatch.setattr(frame_plots, "frame_modes_figure", spy)
    write_frame_modes_figure(cfg, tmp_path / "modes.png")
    rows = frame_modes_lines(cfg)[1:]
    assert [len(n) for n in seen["nodes"]] == [2, 3, 4]                  # mode k of a free beam: k + 1 nodes
    for nodes, row in zip(seen["nodes"], rows):
        assert list(nodes) == sorted(nodes)
        assert row.split("  ")[-1] == ", ".join(f"{n:.1f}" for n in nodes)
    assert (tmp_path / "modes.png").stat().st_size > 0
