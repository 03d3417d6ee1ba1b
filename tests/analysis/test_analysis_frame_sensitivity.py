"""The frame's sensitivities (racketopt.analysis.frame_sensitivity) against estimates that do not come from them.

- the rigid-body rows per gram of lead: the lever and parallel-axis relations (balance moves by
  (x - b) / M, swingweight grows by (x - 10 cm)², mass by the gram);
- f1 per gram of lead: first-order eigenvalue perturbation, d(omega²)/dm = -omega² phi(x)² with the
  mass-normalised mode phi (a point mass m adds m phi(x)² to the modal mass);
- f1 per RA point: f1 grows with the square root of the stiffness scale, and the scale with
  k_RA = (RA - a) / b (docs/frame.md, section 1);
- the sweet spots, e_A at the centre and the worst vibration: the slope of a dense scan (five
  frames over a wider range of the knob, each sweet spot found on a 0.02 cm scan of its own, a
  quadratic fitted to the five), built in the test from the spec sheet with dataclasses.replace.

A small frame (16 elements, 300 samples) keeps the runs short; the checks hold for any mesh. The
sensitivities of one frame take about 20 s (10 knobs, 4 rebuilt frames each), the scans 5 s each: slow.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from racketopt.analysis.frame_measures import measures
from racketopt.analysis.frame_sensitivity import frame_sensitivities
from racketopt.model.frame.model import build_frame
from racketopt.model.frame.template import RA_CALIBRATION
from racketopt.simulation.frame_runs import run_frame

pytestmark = pytest.mark.slow

SMALL = {"model.frame.elements": 16, "model.frame.samples": 300}
ZONE = {"objective": {"name": "worst_vibration", "zone_from_tip_cm": [12, 22], "points": 3},
        "variables": {"string_tension_lb": [40, 65]}}


@pytest.fixture(scope="module")
def cfg(frame_config):
    return frame_config({**SMALL, "design": ZONE})


@pytest.fixture(scope="module")
def view(cfg):
    return frame_sensitivities(cfg)


def test_every_knob_of_the_bench_is_there(cfg, view):
    names = [k.name for k in view.knobs]
    assert names[:3] == ["string_tension_lb", "ra", "swingweight_kgcm2"]
    assert {"lead_g.12_oclock", "lead_g.3_9_oclock", "lead_g.throat", "lead_g.handle", "lead_g.butt_cap"} <= set(names)
    assert "worst_vibration_m_s" in view.answer_names   # the config has a design zone
    assert len(view.derivatives) == len(view.knobs) * len(view.answer_names)


def test_lead_moves_mass_balance_and_swingweight_by_the_lever_and_parallel_axis_relations(view):
    props = view.model.mass_properties()
    mass_g, balance_cm = props["mass"] * 1e3, props["balance"] * 100
    for knob in knobs_of(view, "lead_g."):
        x_cm = knob.from_butt * 100
        assert view.get("mass_g", knob.name).value == pytest.approx(1.0, rel=1e-9)
        assert view.get("balance_cm", knob.name).value == pytest.approx((x_cm - balance_cm) / mass_g, rel=1e-4)
        assert view.get("swingweight_kgcm2", knob.name).value == pytest.approx((x_cm - 10) ** 2 / 1000, rel=1e-6,
                                                                                abs=1e-9)


def test_the_rigid_body_numbers_do_not_move_with_tension_or_ra(view):
    for knob in ("string_tension_lb", "ra"):
        for answer in ("mass_g", "balance_cm", "swingweight_kgcm2"):
            assert view.get(answer, knob).value == 0.0
    assert view.get("swingweight_kgcm2", "swingweight_kgcm2").value == pytest.approx(1.0, rel=1e-9)
    assert view.get("balance_cm", "swingweight_kgcm2").value == 0.0


def test_f1_per_gram_of_lead_is_the_first_order_eigenvalue_perturbation(view):
    model = view.model
    f1 = model.modes.frequencies_hz[0]
    for knob in knobs_of(view, "lead_g."):
        phi = model.modes.at([knob.from_butt])[0, 2]          # mass-normalised bending mode 1 [1/sqrt(kg)]
        expected = -0.5 * f1 * phi ** 2 * 1e-3                 # Hz per g
        assert view.get("frequency_free_hz", knob.name).value == pytest.approx(expected, rel=2e-3, abs=1e-5)


def test_f1_per_ra_point_follows_the_square_root_of_the_stiffness(view):
    f1, ra = view.model.modes.frequencies_hz[0], view.model.ra()
    assert view.get("frequency_free_hz", "ra").value == pytest.approx(f1 / (2 * (ra - RA_CALIBRATION[0])), rel=1e-3)


def test_the_truncation_errors_are_small_beside_the_derivatives(view):
    # every answer is located (none at the end of the face) and the two steps agree, to 5 % or to the noise of
    # the integration (1e-5 of the answer per unit of the knob: e.g. the vibration spot per RA point, nearly 0)
    for d in view.derivatives:
        assert d.value is not None, (d.answer, d.knob, d.note)
        assert d.error <= 0.05 * abs(d.value) + 1e-5 * max(1.0, abs(view.values[d.answer])), d


def knobs_of(view, prefix):
    return [k for k in view.knobs if k.name.startswith(prefix)]


def _spot(model, centre_cm, kind, v0):
    """A sweet spot [cm from the tip] on a 0.02 cm scan of 61 points (the parabola through its extreme sample and
    two neighbours; at a kink the extreme sample itself)."""
    tips = centre_cm + 0.02 * np.arange(-30, 31)
    m = measures(run_frame(model, model.sheet.length - tips / 100, v0))
    y = m.of(kind)
    i = int(np.argmax(y) if kind == "power" else np.argmin(y))
    assert 0 < i < len(tips) - 1, f"the {kind} spot left its scan"
    if kind == "shock":
        return float(tips[i])
    a, b, _ = np.polyfit(tips[i - 1:i + 2], y[i - 1:i + 2], 2)
    return float(-b / (2 * a))


def _slope(amounts, values):
    """d(values)/d(amount) at 0: the linear coefficient of the quadratic through them."""
    return float(np.polyfit(amounts, values, 2)[1])


@pytest.mark.parametrize("knob, spread, answer, rel", [
    ("swingweight_kgcm2", 4.0, "vibration_spot_from_tip_cm", 0.01),
    ("swingweight_kgcm2", 4.0, "shock_spot_from_tip_cm", 0.03),      # the scan's 0.02 cm steps: 0.1 cm in 0.8
    ("ra", 4.0, "power_spot_from_tip_cm", 0.03),
    ("lead_g.12_oclock", 3.0, "vibration_spot_from_tip_cm", 0.01),
    ("string_tension_lb", 4.0, "e_apparent_centre", 0.03),           # e_A is most near 57 lb: its curvature
    ("swingweight_kgcm2", 4.0, "worst_vibration_m_s", 0.01),
])
def test_the_derivatives_are_the_slopes_of_dense_scans(cfg, view, knob, spread, answer, rel):
    sheet = replace(view.model.sheet, frequency_hz=None, ra=float(view.model.ra()))
    setup, v0 = view.model.setup, cfg.params.v0
    amounts = np.linspace(-spread, spread, 5) if not knob.startswith("lead") else np.linspace(0, spread, 5)
    x_lead = next((k.from_butt for k in view.knobs if k.name == knob), None)
    zone = view.model.sheet.length - np.linspace(12, 22, 3) / 100
    values = []
    for a in amounts:
        s = {"swingweight_kgcm2": lambda: replace(sheet, swingweight=sheet.swingweight + a / 1e4),
             "ra": lambda: replace(sheet, ra=sheet.ra + a),
             "string_tension_lb": lambda: replace(sheet, tension_lb=sheet.tension_lb + a)}.get(
            knob, lambda: replace(sheet, lead=((a / 1e3, x_lead),)))()
        model = build_frame(s, setup)
        if answer.endswith("_spot_from_tip_cm"):
            kind = answer.split("_")[0]
            values.append(_spot(model, view.values[answer], kind, v0))
        elif answer == "e_apparent_centre":
            values.append(float(measures(run_frame(model, [model.sheet.face_centre], v0)).e_apparent[0]))
        else:
            values.append(float(np.max(measures(run_frame(model, zone, v0)).vibration)))
    expected = _slope(amounts, values)
    assert view.get(answer, knob).value == pytest.approx(expected, rel=rel), (amounts, values)
