"""The three measures and their sweet spots on a frame, against closed forms."""

import numpy as np
import pytest

from racketopt.analysis.frame_measures import measures, refined_extremum, sweet_spots
from racketopt.model.frame.model import build_frame, sheet_of
from racketopt.simulation.frame_runs import run_frame


def test_refined_extremum_of_a_parabola_is_its_vertex():
    x = np.linspace(0, 1, 11)
    assert refined_extremum(x, 3 * (x - 0.437) ** 2 + 1, largest=False) == pytest.approx((0.437, 1.0), abs=1e-12)


def test_on_a_free_racket_the_shock_spot_is_the_centre_of_percussion(frame_config):
    cfg = frame_config({"model.frame": {"hand": "free"}})
    model = build_frame(sheet_of(cfg), cfg.frame)
    cop = model.percussion_centre()
    xs = np.linspace(cop - 0.04, cop + 0.04, 9)
    spot, value = sweet_spots(measures(run_frame(model, xs, 15.0)))["shock"]
    # the rigid motions' acceleration at the pivot is F (1/m - (x_p - b)(b - x_h)/I): zero at the COP
    assert spot == pytest.approx(cop, abs=1e-3)


def test_vibration_spot_lies_at_the_node_of_the_first_mode(frame_pure_drive):
    node = frame_pure_drive.sheet.length - frame_pure_drive.node_from_tip()
    xs = np.linspace(node - 0.05, node + 0.05, 21)
    spot, _ = sweet_spots(measures(run_frame(frame_pure_drive, xs, 15.0)))["vibration"]
    assert abs(spot - node) < 0.02


def test_refined_peak_of_a_sampled_sine_is_its_amplitude():
    """Never released (nan): the whole row's peak, refined."""
    from racketopt.analysis.frame_measures import peaks_until
    t = np.arange(0, 0.004, 2e-5)
    rows = np.array([np.sin(2 * np.pi * 160 * t + phase) * 3.0 for phase in (0.1, 0.7, 1.3)])
    assert np.allclose(peaks_until(t, rows, np.full(3, np.nan)), 3.0, rtol=2e-5)  # the samples alone miss by 2e-4


def test_a_peak_cut_off_by_the_release_is_the_value_at_the_release():
    """A row still rising when the span ends peaks at the end itself (linear: exact), not at the sample
    before it, nor at the vertex of a parabola through a sample past it (which overshot by up to 12 %)."""
    from racketopt.analysis.frame_measures import peaks_until

    t = np.arange(0, 0.006, 2e-5)
    rows = np.vstack([1e3 * t, 1e3 * t])
    until = np.array([0.0031234, np.nan])                             # released between samples; never released
    assert np.allclose(peaks_until(t, rows, until), [3.1234, 1e3 * t[-1]], rtol=1e-12)


def test_the_peak_over_the_contact_moves_smoothly_with_the_release_time():
    """As the release moves through sample intervals, the peak of a rising, curved row follows
    the row's own value at the release: no steps of the sample grid, no overshoot."""
    from racketopt.analysis.frame_measures import peaks_until

    t = np.arange(0, 0.006, 2e-5)
    row = np.sin(2 * np.pi * 100 * t)                                 # rising until 2.5 ms
    until = np.linspace(0.0011, 0.0019, 401)                          # 40 sample intervals, 2e-6 s apart
    peaks = peaks_until(t, np.repeat(row[None, :], until.size, axis=0), until)
    exact = np.sin(2 * np.pi * 100 * until)
    assert np.max(np.abs(peaks - exact)) < 2e-4 * exact.max()         # linear interpolation's error over 20 us
    assert np.all(peaks <= exact + 1e-12) and np.all(np.diff(peaks) > 0)


def test_an_interior_peak_is_refined_as_before():
    from racketopt.analysis.frame_measures import peaks_until

    t = np.arange(0, 0.004, 2e-5)
    rows = np.array([np.sin(2 * np.pi * 160 * t + phase) * 3.0 for phase in (0.1, 0.7, 1.3)])
    assert np.allclose(peaks_until(t, rows, np.full(3, 0.0035)), 3.0, rtol=2e-5)


def test_the_shock_curve_toward_the_throat_has_no_staircase(frame_pure_drive):
    """Beyond the centre of percussion the peak acceleration at the pivot comes at the release: the curve
    must follow it smoothly (it rose in steps of the 20 us sample grid, second differences 56 % of the
    first; now 5 %)."""
    length = frame_pure_drive.sheet.length
    xs = length - np.linspace(0.22, 0.33, 31)
    shock = measures(run_frame(frame_pure_drive, xs, 25.0)).shock
    first, second = np.diff(shock), np.diff(shock, 2)
    assert np.all(first > 0)                                          # rising toward the throat
    assert np.max(np.abs(second)) < 0.15 * np.mean(np.abs(first))


def test_a_peak_on_the_last_sample_before_the_release_is_refined_when_it_lies_before_it():
    """A peak between the last sample inside and the release is the parabola's vertex (as inside; the
    sample alone missed it by up to 2e-5); one beyond the release is the value at the release."""
    from racketopt.analysis.frame_measures import peaks_until

    t = np.arange(0, 0.004, 2e-5)
    peak_at = 0.0020013                                         # just after a sample
    row = np.cos(2 * np.pi * 160 * (t - peak_at))
    until = peak_at + np.linspace(-4e-5, 4e-5, 161)            # the release on either side of the peak
    got = peaks_until(t, np.repeat(row[None, :], until.size, axis=0), until)
    exact = np.where(until >= peak_at, 1.0, np.cos(2 * np.pi * 160 * (until - peak_at)))
    after = until >= peak_at
    assert np.max(np.abs(got[after] - 1.0)) < 1e-8                    # the vertex: (omega dt)^4 small
    assert np.max(np.abs(got[~after] - exact[~after])) < 1e-4         # the chord at the release: (omega dt)^2 / 8
