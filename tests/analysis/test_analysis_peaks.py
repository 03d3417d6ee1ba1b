"""Tests of racketopt.metrics against synthetic signals with known answers.

The reference extremes of a sum of sinusoids are found independently: on a grid 100 times
denser than the samples, then polished with a bounded scalar minimiser (scipy) around the
best dense point. For a component of angular frequency omega sampled every dt the raw
sample error of an extreme is about (omega dt)^2 / 8 of its amplitude; the parabolic
refinement claims (omega dt)^4.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from racketopt.analysis import contact_summary, first_peak_to_peak, hand_force_peak, spectrum
from racketopt.analysis.contact import contact_phases

TWO_PI = 2.0 * math.pi


def sines(t, comps):
    """sum of A sin(2 pi f t + phase) * exp(-t / tau) (tau None: no decay)."""
    t = np.asarray(t, dtype=float)
    out = np.zeros_like(t)
    for comp in comps:
        A, f, ph = comp[:3]
        tau = comp[3] if len(comp) > 3 else None
        env = 1.0 if tau is None else np.exp(-t / tau)
        out = out + A * env * np.sin(TWO_PI * f * t + ph)
    return out


def true_extremes(g, T, dt):
    """(max, t_max, min, t_min) of g over [0, T]: 100x denser grid + bounded polish."""
    n = int(round(T / dt)) * 100
    td = np.linspace(0.0, T, n + 1)
    x = g(td)
    h = td[1] - td[0]
    out = []
    for sign in (1.0, -1.0):
        k = int(np.argmax(sign * x))
        a, b = max(0.0, td[k] - h), min(T, td[k] + h)
        res = scipy.optimize.minimize_scalar(lambda s: -sign * g(np.array([s]))[0], bounds=(a, b),
                                             method="bounded", options={"xatol": 1e-14})
        best_t, best = (res.x, -sign * res.fun) if -res.fun >= sign * x[k] else (td[k], x[k])
        out += [float(best), float(best_t)]
    return out[0], out[1], out[2], out[3]


def grid(T, dt):
    return np.linspace(0.0, T, int(round(T / dt)) + 1)


# Signals whose extremes over [0, 5 ms] are interior (checked in the test).
INTERIOR_SIGNALS = {
    "358Hz decaying": [(1.0, 358.0, 0.3, 0.01)],
    "70+200+358Hz": [(3.0, 70.0, 1.0), (2.0, 200.0, 0.5), (1.0, 358.0, 0.0)],
    "decaying 200+358Hz": [(2.0, 200.0, 0.7, 0.004), (1.5, 358.0, 0.1, 0.01)],
    "350Hz+offset": [(1.0, 350.0, 1.0), (0.4, 73.0, 0.0)],
}


@pytest.mark.parametrize("dt", [1e-5, 2e-5, 5e-5])
@pytest.mark.parametrize("name", list(INTERIOR_SIGNALS))
def test_refined_peak_to_peak_accuracy(name, dt):
    comps = INTERIOR_SIGNALS[name]
    T = 0.005
    g = lambda s: sines(s, comps)  # noqa: E731
    t = grid(T, dt)
    x = g(t)
    vmax, tmax, vmin, tmin = true_extremes(g, T, dt)
    # the test is about interior extremes (ends are tested separately)
    assert 1.5 * dt < tmax < T - 1.5 * dt and 1.5 * dt < tmin < T - 1.5 * dt
    truth = vmax - vmin
    amp = sum(c[0] for c in comps)
    wdt = TWO_PI * max(c[1] for c in comps) * dt

    pk = first_peak_to_peak(t, x, T)
    err = abs(float(pk.value) - truth)
    raw_err = truth - np.ptp(x)
    assert err <= wdt**4 * amp, (err, wdt**4 * amp)
    assert abs(float(pk.max) - vmax) <= wdt**4 * amp
    assert abs(float(pk.min) - vmin) <= wdt**4 * amp
    # much better than the raw samples (whose error is of order (omega dt)^2 / 8)
    assert raw_err > 0
    assert err < 0.05 * raw_err, (err, raw_err)
    # times of the extremes: within a small fraction of a sample step
    assert abs(float(pk.t_max) - tmax) < 0.05 * dt
    assert abs(float(pk.t_min) - tmin) < 0.05 * dt
    assert float(pk.value) == pytest.approx(float(pk.max) - float(pk.min), abs=1e-12)


def test_extremes_exactly_at_the_window_ends():
    # a quarter period of 50 Hz fills the 5 ms window: min 0 at t = 0, max 1 at t = w
    dt, T = 1e-5, 0.005
    t = grid(T, dt)
    pk = first_peak_to_peak(t, np.sin(TWO_PI * 50.0 * t), T)
    assert float(pk.max) == pytest.approx(1.0, abs=1e-12)
    assert float(pk.min) == pytest.approx(0.0, abs=1e-12)
    assert float(pk.t_max) == pytest.approx(T)
    assert float(pk.t_min) == pytest.approx(0.0, abs=1e-15)
    assert float(pk.value) == pytest.approx(1.0, abs=1e-12)
    # and a falling signal: max at 0, min at the end
    pk = first_peak_to_peak(t, np.cos(TWO_PI * 50.0 * t), T)
    assert float(pk.max) == pytest.approx(1.0, abs=1e-12) and float(pk.t_max) == 0.0
    assert float(pk.min) == pytest.approx(0.0, abs=1e-12) and float(pk.t_min) == pytest.approx(T)


def _end_interval_signal(where: str, T: float, dt: float, f: float = 358.0, frac: float = 0.7):
    """A growing (or shrinking) sinusoid whose global max lies inside the last (first)
    sampling interval, 0.3 dt from the end sample."""
    tp = T - frac * dt if where == "end" else frac * dt
    ph = math.pi / 2 - TWO_PI * f * tp
    if where == "end":
        return lambda s: (1.0 + np.asarray(s) / T) * np.sin(TWO_PI * f * np.asarray(s) + ph)
    return lambda s: (2.0 - np.asarray(s) / T) * np.sin(TWO_PI * f * np.asarray(s) + ph)


@pytest.mark.parametrize("where", ["start", "end"])
def test_extreme_at_window_end_sample_is_close(where):
    """Extreme inside the first/last interval: at least as good as the raw samples."""
    dt, T = 5e-5, 0.005
    g = _end_interval_signal(where, T, dt)
    t = grid(T, dt)
    vmax, tmax, _, _ = true_extremes(g, T, dt)
    assert (tmax > T - dt) if where == "end" else (tmax < dt)
    pk = first_peak_to_peak(t, g(t), T)
    assert float(pk.max) <= vmax + 1e-12
    assert float(pk.max) >= g(t).max() - 1e-12
    wdt = TWO_PI * 358.0 * dt
    assert vmax - float(pk.max) <= 2 * wdt**2 / 8 * 2.0


@pytest.mark.parametrize("where", ["start", "end"])
def test_extreme_inside_first_or_last_interval_is_refined(where):
    """Found in review: the end intervals were once left unrefined ((omega dt)^2 error)."""
    dt, T = 5e-5, 0.005
    g = _end_interval_signal(where, T, dt)
    t = grid(T, dt)
    vmax, _, _, _ = true_extremes(g, T, dt)
    pk = first_peak_to_peak(t, g(t), T)
    wdt = TWO_PI * 358.0 * dt
    assert abs(float(pk.max) - vmax) <= wdt**4 * 2.0


def test_vectorised_over_leading_axes():
    dt, T = 2e-5, 0.005
    t = np.linspace(0.0, 0.008, int(round(0.008 / dt)) + 1)  # beyond the window too
    rng = np.random.default_rng(1)
    shape = (2, 3)
    alphas = np.empty(shape + (t.size,))
    for idx in np.ndindex(shape):
        comps = [(rng.uniform(0.5, 2), rng.uniform(60, 400), rng.uniform(0, TWO_PI)) for _ in range(2)]
        alphas[idx] = sines(t, comps)
    pk = first_peak_to_peak(t, alphas, T)
    for attr in ("value", "max", "min", "t_max", "t_min"):
        assert np.shape(getattr(pk, attr)) == shape
    for idx in np.ndindex(shape):
        one = first_peak_to_peak(t, alphas[idx], T)
        for attr in ("value", "max", "min", "t_max", "t_min"):
            assert float(getattr(pk, attr)[idx]) == float(getattr(one, attr))
        # and the 1-D answer only looks at t <= T
        inside = t <= T + 1e-15
        assert float(one.value) >= np.ptp(alphas[idx][inside]) - 1e-12
        assert float(one.t_max) <= T + 1e-15 and float(one.t_min) <= T + 1e-15


def test_samples_after_the_window_are_ignored_and_short_window_rejected():
    t = np.linspace(0.0, 0.01, 1001)
    x = np.sin(TWO_PI * 200.0 * t)
    x[t > 0.005] = 100.0  # a spike after the window
    pk = first_peak_to_peak(t, x, 0.005)
    assert float(pk.value) == pytest.approx(2.0, abs=1e-5)
    with pytest.raises(ValueError):
        first_peak_to_peak(t, x, 1.5e-5)  # only t = 0 and 1e-5 inside


comp = st.tuples(st.floats(0.1, 3.0), st.floats(40.0, 400.0), st.floats(0.0, TWO_PI))


@settings(max_examples=60, deadline=None)
@given(comps=st.lists(comp, min_size=1, max_size=3), dt=st.sampled_from([1e-5, 2e-5, 5e-5]))
def test_property_refined_between_raw_and_truth(comps, dt):
    T = 0.005
    t = grid(T, dt)
    x = sines(t, comps)
    g = lambda s: sines(s, comps)  # noqa: E731
    vmax, tmax, vmin, tmin = true_extremes(g, T, dt)
    truth = vmax - vmin
    assume(truth > 1e-3)
    amp = sum(c[0] for c in comps)
    wdt = TWO_PI * max(c[1] for c in comps) * dt
    pk = first_peak_to_peak(t, x, T)
    # vertex error ~ x'''^2 dt^4 / |x''|: (omega dt)^4 amp, with room for flat extremes
    tol = 10 * wdt**4 * amp + 1e-12
    assert float(pk.value) >= np.ptp(x) - 1e-12
    assert float(pk.value) <= truth + tol
    assert float(pk.max) <= vmax + tol and float(pk.min) >= vmin - tol
    interior = all(1.5 * dt < s < T - 1.5 * dt for s in (tmax, tmin))
    if interior:
        assert float(pk.value) >= truth - tol


# ------------------------------------------------------------------------------ spectrum

SPEC_DT, SPEC_N = 1e-5, 3001  # 30 ms at 10 us, as the paper runs


@pytest.mark.parametrize("comps, highest", [
    ([(3.0, 70.0, 0.1), (2.0, 200.0, 1.0), (1.0, 358.0, 2.0)], 70.0),
    ([(1.0, 73.0, 0.5), (2.0, 200.0, 1.0), (4.0, 350.0, 2.5)], 350.0),
    ([(1.0, 71.3, 2.0), (3.0, 211.7, 0.2), (2.0, 347.9, 4.0)], 211.7),
])
def test_spectrum_peaks_and_amplitudes(comps, highest):
    t = np.arange(SPEC_N) * SPEC_DT
    sp = spectrum(t, sines(t, comps) + 5.0)  # an offset must not matter
    assert len(sp.peaks_hz) == len(comps)
    assert np.all(np.diff(sp.peaks_hz) > 0)
    for (A, f, _), fp, ap in zip(sorted(comps, key=lambda c: c[1]), sp.peaks_hz, sp.peak_amplitudes):
        assert abs(fp - f) < 3.0, (fp, f)
        assert ap == pytest.approx(A, rel=0.10)
    assert abs(sp.highest_peak_hz - highest) < 3.0
    # the frequency axis: 0 ... Nyquist [Hz]
    assert sp.frequency[0] == 0.0
    assert sp.frequency[-1] == pytest.approx(0.5 / SPEC_DT)
    assert sp.amplitude.shape == sp.frequency.shape


def test_spectrum_small_components_and_peak_count():
    t = np.arange(SPEC_N) * SPEC_DT
    comps = [(1.0, 200.0, 0.0), (0.3, 358.0, 1.0), (0.04, 500.0, 0.0)]  # 4 % < min_relative 5 %
    sp = spectrum(t, sines(t, comps))
    assert np.allclose(sp.peaks_hz, [200.0, 358.0], atol=3.0)
    sp = spectrum(t, sines(t, comps), min_relative=0.035)
    assert np.allclose(sp.peaks_hz, [200.0, 358.0, 500.0], atol=3.0)
    many = [(1.0 + 0.1 * i, f, 0.3 * i) for i, f in enumerate((100.0, 300.0, 500.0, 700.0, 900.0))]
    sp = spectrum(t, sines(t, many), max_peaks=3)
    assert len(sp.peaks_hz) == 3
    assert np.allclose(np.sort(sp.peaks_hz), [500.0, 700.0, 900.0], atol=3.0)  # the 3 largest
    with pytest.raises(ValueError):
        spectrum(t, sines(t, comps), taper="blackman")


# --------------------------------------------------------------------- contact, hand force

@pytest.mark.parametrize("delta1, phases", [
    ([0.0, 0.0, 0.0], 0),
    ([-1.0, -2.0, -0.5], 0),
    ([1.0, 2.0, 3.0], 1),
    ([0.0, 1.0, 1.0, 0.0, 1.0], 2),
    ([1.0, 1.0, -1.0], 1),
    ([1.0, -1.0, 1.0, -1.0, 1.0], 3),
    ([0.0, 0.5, 0.0, 0.0, 2.0, 3.0, -1.0, 1e-9], 3),
])
def test_contact_phases(delta1, phases):
    assert contact_phases(np.array(delta1)) == phases


def test_hand_force_peak_and_linear_contact_summary():
    assert hand_force_peak(np.array([1.0, -3.5, 2.0])) == 3.5
    assert hand_force_peak([0.0, 0.25]) == 0.25

    class LinearImpact:  # contact_summary only looks at the contact law for linear contact
        class spec:
            contact = "linear"

    assert contact_summary(LinearImpact()) is None


def test_a_corner_is_not_smoothed_over():
    """With unilateral contact alpha has a corner at the release: the true maximum can sit on it.

    The signal is a smooth vibration plus a ramp that stops at t_c (alpha' jumps there), with
    its maximum exactly at the corner; a parabola across the corner misses it, the one-sided
    refinement does not.
    """
    dt, T, t_c = 1e-5, 0.005, 0.0031234
    slope = 4e6  # rad/s^3: alpha' jumps by this at the corner

    def g(s):
        s = np.asarray(s, dtype=float)
        return np.cos(TWO_PI * 150.0 * (s - t_c)) * 1e3 - slope * np.abs(s - t_c) * (s > t_c) \
            + slope * (s - t_c) * (s <= t_c) * 0.5

    t = grid(T, dt)
    truth = float(g(t_c))
    dense = g(np.linspace(0, T, 2_000_001)).max()
    assert dense == pytest.approx(truth, abs=1e-6)
    plain = float(first_peak_to_peak(t, g(t), T).max)
    cornered = float(first_peak_to_peak(t, g(t), T, corners=t_c).max)
    assert abs(cornered - truth) < 1e-3 * abs(plain - truth) + 1e-9 * truth
    assert abs(cornered - truth) <= 1e-6 * truth


def test_release_estimates_interpolate_the_first_release():
    from racketopt.analysis import release_estimates

    t = np.linspace(0.0, 1.0, 11)
    d1 = np.vstack([np.sin(np.pi * t / 0.45), -t, np.ones_like(t)])
    d1[0, 0] = 0.0
    est = release_estimates(t, d1)
    assert abs(est[0] - 0.45) < 0.02  # linear interpolation between the samples at 0.4 and 0.5
    assert np.isnan(est[1]) and np.isnan(est[2])  # never pressing / never released
    # a second contact after the first release does not move the estimate; no samples, no release
    twice = np.vstack([np.sin(np.pi * t / 0.45)])
    twice[0, 0], twice[0, -2:] = 0.0, 1.0
    assert release_estimates(t, twice)[0] == est[0]
    assert np.isnan(release_estimates(t[:0], np.zeros((2, 0)))).all()
