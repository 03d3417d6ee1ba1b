"""Sensitivities of a design: which knob matters, by how much.

Local sensitivities are exact derivatives through CVODES (forward sensitivities, second
order where needed) with respect to every model parameter:

- first peak-to-peak at impact points: the refined peak-to-peak is, for fixed sample
  indices of the maximum and minimum, a smooth function of the parameters (the parabola
  vertex through three samples), and that function is differentiated;
- worst peak-to-peak over a zone: the derivative at the worst point (Danskin);
- sweet-spot location: the curve's minimum is usually a kink where the extreme of alpha
  jumps from one oscillation to another. There the sweet spot is the root of
  ``g = f_left - f_right = 0`` (the two branches meeting), so ``ds/dθ = -g_θ / g_p``. Where
  the minimum is smooth, the implicit-function theorem on ``∂f/∂p = 0`` gives
  ``ds/dθ = -f_pθ / f_pp``;
- sweet-spot width: each edge solves ``f(e) = L``: ``de/dθ = -(f_θ(e) - dL/dθ) / f_p(e)``,
  with ``dL/dθ`` the derivative of the level (a multiple of the minimum, or constant);
- natural frequencies: the closed-form roots of the undamped characteristic cubic;
- rebound speed and e_A (unilateral contact): the ball's speed at the end of the window.

Post-optimal sensitivities of a solved design are in :mod:`racketopt.optimize.parametric`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..config.design import reference_point
from ..config.params import PARAM_NAMES, Params
from ..config.settings import SimSettings
from ..config.spec import ModelSpec
from ..model.equations import STATE_NAMES
from ..model.frequencies import natural_frequencies_expr
from ..simulation.integrators import alpha_samples, impacts_function
from ..simulation.numeric import evaluate
from ..units import PARAMETERS as UNITS
from .sweetspot import curve_for_config, peak_to_peak_at

#: Two sample indices closer than this belong to the same peak (same branch of the curve).
SAME_PEAK_SAMPLES = 2
#: Offset [m] either side of a sweet spot used to tell its two branches apart.
BRANCH_OFFSET = 2e-4


@dataclass(frozen=True)
class Sensitivity:
    """Derivatives of one quantity with respect to every model parameter.

    Attributes
    ----------
    quantity : str
        Short name, e.g. ``peak_to_peak@+0.050``.
    description : str
        What it is, in words.
    unit : str
        Unit of the quantity.
    value : float
        Its value at the design.
    derivative : dict
        ``dq/dθ`` per parameter [unit of q / unit of θ].
    per_percent : dict
        Change of q for a 1 % increase of each parameter [unit of q].
    elasticity : dict
        Percent change of q per percent change of θ (None where q is 0).
    """

    quantity: str
    description: str
    unit: str
    value: float
    derivative: dict
    per_percent: dict
    elasticity: dict

    @classmethod
    def make(cls, quantity, description, unit, value, gradient, params: Params):
        theta = params.as_dict()
        grad = {n: float(g) for n, g in zip(PARAM_NAMES, np.ravel(gradient))}
        per = {n: 0.01 * theta[n] * grad[n] for n in PARAM_NAMES}
        ela = {n: (100.0 * per[n] / value if value != 0 else None) for n in PARAM_NAMES}
        return cls(quantity, description, unit, float(value), grad, per, ela)


@dataclass
class LocalSensitivities:
    """All local sensitivities of one design."""

    params: Params
    items: list[Sensitivity] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def get(self, quantity: str) -> Sensitivity:
        """The sensitivity of a quantity by name."""
        for s in self.items:
            if s.quantity == quantity:
                return s
        raise KeyError(quantity)

    def rows(self):
        """Flat rows (quantity, unit, value, parameter, derivative, per_percent, elasticity)."""
        for s in self.items:
            for n in PARAM_NAMES:
                yield (s.quantity, s.unit, s.value, n, UNITS[n], s.derivative[n], s.per_percent[n],
                       s.elasticity[n])


ROW_COLUMNS = ("quantity", "unit", "value", "parameter", "parameter_unit", "derivative",
               "change_per_1pct", "elasticity")


# ------------------------------------------------------------------ branch functions

def _vertex(row, k: int, last: int):
    """Refined extreme value from samples k-1, k, k+1 of a row (the sample itself at an end)."""
    if k <= 0 or k >= last:
        return row[k]
    left, mid, right = row[k - 1], row[k], row[k + 1]
    return mid - (right - left) ** 2 / (8 * (left - 2 * mid + right))


def _peak_indices(t, alpha_row, window: float) -> tuple[int, int]:
    n = int(np.searchsorted(t, window * (1 + 1e-12), side="right"))
    return int(np.argmax(alpha_row[:n])), int(np.argmin(alpha_row[:n]))


@dataclass(frozen=True)
class _Branch:
    """Value and derivatives of the refined peak-to-peak with fixed peak samples."""

    value: float
    d_theta: np.ndarray  # (11,)
    d_p: float
    d_p_theta: np.ndarray  # (11,)
    d_pp: float


def _branch(spec: ModelSpec, settings: SimSettings, params: Params, p: float, kmax: int, kmin: int) -> _Branch:
    t = settings.grid(settings.window)
    f = impacts_function(spec, float(t[-1]), t.size - 1, settings, 1, False)
    theta = ca.MX.sym("theta", len(PARAM_NAMES))
    ps = ca.MX.sym("p")
    a = f.call([theta, ps])[0]  # alpha (unilateral contact also returns the compression)
    last = t.size - 1
    v = _vertex(a[0, :], kmax, last) - _vertex(a[0, :], kmin, last)
    vp = ca.jacobian(v, ps)
    fun = ca.Function("branch", [theta, ps], [v, ca.jacobian(v, theta), vp, ca.jacobian(vp, theta),
                                              ca.jacobian(vp, ps)])
    out = evaluate(fun, params.as_list(), [p])
    return _Branch(float(out[0][0, 0]), out[1].ravel(), float(out[2][0, 0]), out[3].ravel(), float(out[4][0, 0]))


def _branch_at(spec, settings, params, p) -> tuple[_Branch, tuple[int, int]]:
    t, a = alpha_samples(params, [p], spec, settings)
    idx = _peak_indices(t, a[0], settings.window)
    return _branch(spec, settings, params, p, *idx), idx


def _same_branch(i, j) -> bool:
    return abs(i[0] - j[0]) <= SAME_PEAK_SAMPLES and abs(i[1] - j[1]) <= SAME_PEAK_SAMPLES


# ------------------------------------------------------------------ the quantities

def peak_to_peak_sensitivity(params: Params, p: float, spec: ModelSpec, settings: SimSettings) -> Sensitivity:
    """Sensitivity of the first peak-to-peak [rad/s^2] at impact point ``p`` [m]."""
    b, _ = _branch_at(spec, settings, params, p)
    return Sensitivity.make(f"peak_to_peak@{p:+.3f}", f"first peak-to-peak of alpha at p = {p:+.3f} m",
                            "rad/s^2", b.value, b.d_theta, params)


def worst_sensitivity(params: Params, zone_points, spec: ModelSpec, settings: SimSettings) -> Sensitivity:
    """Sensitivity of the worst first peak-to-peak [rad/s^2] over zone points (at the worst one)."""

    values = peak_to_peak_at(params, zone_points, spec, settings)
    j = int(np.argmax(values))
    b, _ = _branch_at(spec, settings, params, float(zone_points[j]))
    return Sensitivity.make("worst_peak_to_peak", f"worst first peak-to-peak over the zone "
                            f"[{zone_points[0]:+.3f}, {zone_points[-1]:+.3f}] m (now at p = {zone_points[j]:+.3f} m)",
                            "rad/s^2", b.value, b.d_theta, params)


@dataclass(frozen=True)
class SweetSpotDerivatives:
    """Derivatives of the sweet spot and of the curve's minimum."""

    location: np.ndarray  # ds/dθ [m per unit]
    minimum: np.ndarray  # d f(s)/dθ [rad/s^2 per unit]
    kink: bool


def sweet_spot_derivatives(params: Params, s: float, spec: ModelSpec, settings: SimSettings) -> SweetSpotDerivatives:
    """ds/dθ and df(s)/dθ at a sweet spot ``s`` [m] (kink or smooth minimum, see module docs)."""
    lo, hi = params.rod_range
    left_p, right_p = max(lo, s - BRANCH_OFFSET), min(hi, s + BRANCH_OFFSET)
    _, idx_left = _branch_at(spec, settings, params, left_p)
    _, idx_right = _branch_at(spec, settings, params, right_p)
    if _same_branch(idx_left, idx_right):
        b = _branch(spec, settings, params, s, *idx_left)
        if b.d_pp <= 0:
            raise ValueError("the sweet-spot curve is not convex at its minimum")
        ds = -b.d_p_theta / b.d_pp
        return SweetSpotDerivatives(ds, b.d_theta, False)
    a = _branch(spec, settings, params, s, *idx_left)
    b = _branch(spec, settings, params, s, *idx_right)
    g_p = a.d_p - b.d_p
    if g_p == 0:
        raise ValueError("the two branches of the sweet-spot curve are parallel")
    ds = -(a.d_theta - b.d_theta) / g_p
    return SweetSpotDerivatives(ds, a.d_theta + a.d_p * ds, True)


def width_derivative(params: Params, curve, d_min: np.ndarray, level_is_relative: bool, level_factor: float,
                     spec: ModelSpec, settings: SimSettings) -> np.ndarray:
    """d(width)/dθ [m per unit] of a :class:`racketopt.sweetspot.SweetSpot` curve."""
    d_level = level_factor * d_min if level_is_relative else np.zeros(len(PARAM_NAMES))
    total = np.zeros(len(PARAM_NAMES))
    for edge, clipped, sign in ((curve.interval[0], curve.clipped[0], -1.0), (curve.interval[1], curve.clipped[1], 1.0)):
        if clipped or curve.width == 0:
            continue  # an edge at the end of the range does not move
        b, _ = _branch_at(spec, settings, params, edge)
        total += sign * (-(b.d_theta - d_level) / b.d_p)
    return total


def frequency_sensitivities(params: Params, p: float, spec: ModelSpec) -> list[Sensitivity]:
    """Sensitivities of the three undamped natural frequencies [Hz] with the ball at ``p``."""

    theta = ca.MX.sym("theta", len(PARAM_NAMES))
    freqs = natural_frequencies_expr(theta, p, spec.torque_sign)
    f = ca.Function("freqs", [theta], [freqs, ca.jacobian(freqs, theta)])
    values, jac = evaluate(f, params.as_list())
    return [Sensitivity.make(f"frequency_mode_{i + 1}", f"undamped natural frequency of mode {i + 1} "
                             f"(ball at p = {p:+.3f} m)", "Hz", values[i, 0], jac[i], params) for i in range(3)]


def rebound_sensitivities(params: Params, p: float, spec: ModelSpec, settings: SimSettings) -> list[Sensitivity]:
    """Sensitivities of rebound speed [m/s] and e_A at the end of the window (unilateral contact)."""
    t = settings.grid(settings.window)
    f = impacts_function(spec, float(t[-1]), t.size - 1, settings, 1, True)
    theta = ca.MX.sym("theta", len(PARAM_NAMES))
    _alpha, Y, _O = f.call([theta, ca.DM([[p]])])
    speed = -Y[STATE_NAMES.index("v1"), -1]
    e_a = speed / theta[PARAM_NAMES.index("v0")]
    fun = ca.Function("rebound", [theta], [speed, ca.jacobian(speed, theta), e_a, ca.jacobian(e_a, theta)])
    v, dv, e, de = evaluate(fun, params.as_list())
    return [Sensitivity.make("rebound_speed", f"rebound speed of the ball (p = {p:+.3f} m)", "m/s", v[0, 0], dv,
                             params),
            Sensitivity.make("e_apparent", f"apparent coefficient of restitution e_A (p = {p:+.3f} m)", "",
                             e[0, 0], de, params)]


def local_sensitivities(cfg, params: Params | None = None, points=None, curve=None) -> LocalSensitivities:
    """Every local sensitivity of a design (the config's baseline unless ``params`` is given).

    Parameters
    ----------
    cfg : racketopt.config.Config
    params : Params, optional
        The design.
    points : sequence of float, optional
        Impact points [m] for peak-to-peak sensitivities (default: the objective's points
        or ``simulation.p``, plus the sweet spot).
    curve : racketopt.sweetspot.SweetSpot, optional
        The design's sweet-spot curve if already computed.
    """

    params = params or cfg.params
    spec = cfg.spec.exact()
    settings = cfg.settings
    curve = curve or curve_for_config(cfg, params)
    out = LocalSensitivities(params)
    zone = None
    if cfg.design is not None and cfg.design.objective.zone is not None:
        o = cfg.design.objective
        zone = np.linspace(o.zone[0], o.zone[1], o.points)
    if points is None:
        if cfg.design is not None and cfg.design.objective.p is not None:
            points = [cfg.design.objective.p]
        elif cfg.design is not None and cfg.design.objective.name == "robust":
            points = [reference_point(cfg)]
        elif zone is not None:
            points = [float(zone[0]), float(zone[-1])]
        else:
            points = [cfg.p]
    for p in points:
        out.items.append(peak_to_peak_sensitivity(params, float(p), spec, settings))
    if zone is not None:
        out.items.append(worst_sensitivity(params, zone, spec, settings))
    sd = sweet_spot_derivatives(params, curve.sweet_spot, spec, settings)
    out.items.append(Sensitivity.make("sweet_spot", "sweet-spot location (impact point of least vibration)", "m",
                                      curve.sweet_spot, sd.location, params))
    out.items.append(Sensitivity.make("min_peak_to_peak", "first peak-to-peak at the sweet spot", "rad/s^2",
                                      curve.min_peak_to_peak, sd.minimum, params))
    out.notes.append("the sweet spot is a kink of the curve (two oscillations give equal peaks there)"
                     if sd.kink else "the sweet spot is a smooth minimum of the curve")
    relative = cfg.sweep.level is None
    dw = width_derivative(params, curve, sd.minimum, relative, cfg.sweep.level_factor, spec, settings)
    out.items.append(Sensitivity.make("width", f"sweet-spot width at {'the level factor' if relative else 'level'} "
                                      f"{cfg.sweep.level_factor if relative else cfg.sweep.level:g}", "m",
                                      curve.width, dw, params))
    if any(curve.clipped):
        out.notes.append("the width reaches the end of the swept range on one side: that edge is held fixed")
    p_ref = points[0] if cfg.design is None else reference_point(cfg)
    out.items.extend(frequency_sensitivities(params, p_ref, spec))
    if spec.contact == "unilateral":
        out.items.extend(rebound_sensitivities(params, float(points[0]), spec, settings))
    return out



