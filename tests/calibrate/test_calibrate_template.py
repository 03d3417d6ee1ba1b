"""The fitted config's sections from its template: a racket template gives the fitted racket its frame."""

from __future__ import annotations

from pathlib import Path

import pytest

from racketopt.calibrate.template import config_data
from racketopt.config import from_dict, load

ROOT = Path(__file__).resolve().parents[2]
PURE_DRIVE = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"


def test_a_racket_template_gives_the_fitted_racket_its_frame_without_the_spec_sheet():
    template = load(PURE_DRIVE).with_changes({"model.kind": "lumped"})  # a lumped fit's template
    fitted_params = template.params.replace(k2=template.params.k2 * 1.1, c=15.0)
    data = config_data(template, "pd_fitted", "fitted", template.spec, 1e-5, fitted_params)
    assert "spec" not in data["racket"] and data["racket"]["head_size_in2"] == 100
    cfg = from_dict(data)
    assert cfg.params == fitted_params  # the fitted numbers, not the spec sheet's
    g, t = cfg.racket.geometry, template.racket.geometry
    assert g.tip_end == t.tip_end
    assert (g.g_from_butt, g.grip_from_butt, g.hand_from_butt) == pytest.approx(
        (t.g_from_butt, t.grip_from_butt, t.hand_from_butt), abs=1e-12)


def test_a_fitted_rod_that_leaves_the_frame_drops_the_racket_section():
    template = load(PURE_DRIVE).with_changes({"model.kind": "lumped"})  # a lumped fit's template
    longer = template.params.replace(l1=0.5)  # the rod would stick out beyond the tip
    data = config_data(template, "pd_fitted", "fitted", template.spec, 1e-5, longer)
    assert "racket" not in data
    from_dict(data)


def test_a_template_without_a_racket_section_gives_none():
    template = load(ROOT / "configs" / "wide_sweetspot.yaml")
    assert "racket" not in config_data(template, "x", "fitted", template.spec, 1e-5, template.params)
