"""The explorer's plot data: one column table per tab of views, so that an update is one message.

Bokeh sends every changed data source to the browser as a message of its own, and the browser
may paint between two messages; with one source per tab a slider move sends one table (and
the texts). Columns of different lengths (the 81-point curve, 600 samples of alpha(t), one
sweet spot) share a table by padding with nan, which Bokeh neither draws nor hit-tests. This
module only arranges numbers the session computed.
"""

from __future__ import annotations

import numpy as np

from .session import Views

#: The tabs of views, in the order the page shows them.
SPOT_TAB, SPECTRUM_TAB, SHOCK_TAB = 0, 1, 2


def padded(columns: dict) -> dict:
    """Every column as a float array padded with nan to the longest one."""
    arrays = {k: np.asarray(v, dtype=float).ravel() for k, v in columns.items()}
    n = max(a.size for a in arrays.values())
    return {k: np.concatenate([a, np.full(n - a.size, np.nan)]) for k, a in arrays.items()}


def _at(axis: np.ndarray, values, spot) -> list[float]:
    """The curve's value at a sweet spot on the axis (empty without one)."""
    if spot is None or values is None:
        return []
    order = np.argsort(axis)
    return [float(np.interp(spot, axis[order], np.asarray(values)[order]))]


def spot_tab(v: Views, point_on_axis: float) -> dict:
    """Sweet-spot curve [10^3 rad/s^2], its sweet spot, alpha(t) [ms, 10^3 rad/s^2], the chosen point."""
    return padded({"axis": v.axis, "p": v.p, "ptp": v.peak_to_peak / 1e3,
                   "spot_axis": [v.spot_on_axis], "spot_ptp": [v.min_peak_to_peak / 1e3],
                   "t": v.t_ms, "alpha": v.alpha / 1e3, "point": [point_on_axis]})


def spectrum_tab(v: Views, rod_on_axis: np.ndarray) -> dict:
    """Spectrum of alpha [Hz, 10^3 rad/s^2], the first three mode frequencies [Hz], the mode shapes."""
    shapes = {f"m{i}": v.shapes[i] if i < len(v.shapes) else np.zeros_like(v.rod) for i in range(3)}
    return padded({"f": v.frequency, "a": v.amplitude / 1e3, "mode_f": np.asarray(v.mode_hz)[:3],
                   "rod": rod_on_axis, **shapes})


def shock_tab(v: Views) -> dict:
    """Shock [N] and power [m/s] curves with their sweet spots (nan where not computed)."""
    nan = np.full(v.p.size, np.nan)
    return padded({"axis": v.axis, "shock": v.shock if v.shock is not None else nan,
                   "power": v.power if v.power is not None else nan,
                   "shock_spot": [v.shock_spot] if v.shock is not None and v.shock_spot is not None else [],
                   "shock_y": _at(v.axis, v.shock, v.shock_spot),
                   "power_spot": [v.power_spot] if v.power is not None and v.power_spot is not None else [],
                   "power_y": _at(v.axis, v.power, v.power_spot)})
