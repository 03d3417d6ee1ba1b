"""What a measurement file holds: the fitted parameters, the measurements and the fit settings.

Plain, frozen data; :mod:`racketopt.calibrate.loading` builds them from a file.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from ..config import PARAM_NAMES, ModelSpec, Params, SimSettings

#: Model parameters that can be fitted (v0 is a property of each measurement).
FITTABLE: tuple[str, ...] = tuple(n for n in PARAM_NAMES if n != "v0")
#: Model quantities a measured signal can be proportional to.
QUANTITIES: tuple[str, ...] = ("alpha", "shaft_moment")
#: Hessians IPOPT can be given (``fit.hessian``).
HESSIANS: tuple[str, ...] = ("gauss-newton", "limited-memory")
#: Measured quantities of one impact.
IMPACT_KINDS: tuple[str, ...] = ("contact_time", "rebound_speed", "e_apparent")
#: Vibration modes of the model.
N_MODES = 3
#: Default bounds +- of a free time shift [s].
DEFAULT_SHIFT_RANGE = 1e-3
#: CVODES steps a fit allows per second of model time (an average step of 20 ns; at least 500
#: between two grid points): bounds that reach extreme stiffnesses fail fast (CV_TOO_MUCH_WORK)
#: instead of integrating for hours.
FIT_STEPS_PER_SECOND = 5e7


@dataclass(frozen=True)
class FitParameter:
    """A fitted model parameter: bounds and start [its unit], log or linear scaling."""

    name: str
    lower: float
    upper: float
    start: float
    log: bool

    @property
    def log_span(self) -> float:
        """``ln(upper / lower)``, without overflow (bounds 1e-300 and 1e300 are allowed)."""
        ratio = self.upper / self.lower
        return math.log(ratio) if math.isfinite(ratio) else math.log(self.upper) - math.log(self.lower)

    def to_unit(self, value: float) -> float:
        """The value as the NLP's scaled variable in [0, 1]."""
        if self.log:
            if not value > 0:  # nan, or outside a log-scaled box
                return math.nan
            ratio = value / self.lower
            log_ratio = math.log(ratio) if 0 < ratio < math.inf else math.log(value) - math.log(self.lower)
            return log_ratio / self.log_span
        return (value - self.lower) / (self.upper - self.lower)

    def from_unit(self, z):
        """Physical value of the scaled variable ``z`` (numbers or CasADi expressions)."""
        if self.log:
            exp = ca.exp if isinstance(z, ca.MX) else np.exp
            return self.lower * exp(z * self.log_span)
        return self.lower + (self.upper - self.lower) * z


@dataclass(frozen=True)
class Frequency:
    """A measured natural frequency [Hz] at impact point ``p`` [m]; ``mode`` None: unassigned."""

    label: str
    key: str
    value: float
    sigma: float
    p: float
    mode: int | None


@dataclass(frozen=True)
class ImpactQuantity:
    """A measured contact time [s], rebound speed [m/s] or e_A [-] of an impact at p [m], v0 [m/s]."""

    kind: str
    label: str
    key: str
    value: float
    sigma: float
    p: float
    v0: float


@dataclass(frozen=True)
class TotalMass:
    """The measured racket mass m2 + m3 [kg]."""

    label: str
    key: str
    value: float
    sigma: float


@dataclass(frozen=True, eq=False)
class TimeSeries:
    """A measured signal ``y(t) = scale * q(t - time_shift) + noise`` of an impact at p, v0.

    Attributes
    ----------
    t, y : ndarray
        Data times [s] and signal values [signal unit] (inside the chosen window).
    sigma : float
        Standard deviation of the noise of one sample [signal unit].
    quantity : str
        ``alpha`` (rad/s^2) or ``shaft_moment`` (N m) of the model.
    scale : float or None
        Signal units per model unit; None: free (estimated).
    shift : float or None
        Impact time in the data's time axis [s]; None: free within ``shift_bounds``.
    """

    label: str
    key: str
    path: Path
    t: np.ndarray
    y: np.ndarray
    sigma: float
    p: float
    v0: float
    quantity: str
    unit: str
    scale: float | None
    shift: float | None
    shift_bounds: tuple[float, float]
    shift_start: float | None


@dataclass(frozen=True)
class FitSettings:
    """Solver settings of a fit (``fit`` section): starts, IPOPT and CVODES tolerances, grid step [s]."""

    starts: int = 4
    seed: int = 0
    tol: float = 1e-8
    max_iter: int = 100
    hessian: str = "gauss-newton"
    rtol: float = 1e-10
    atol: float = 1e-12
    method: str = "adams"
    dt: float = 1e-5
    contact_horizon: float = 0.005

    def sim_settings(self, factor: float = 1.0) -> SimSettings:
        """Integrator settings (tolerances divided by ``factor``)."""
        return SimSettings(0.03, 3001, 0.005, self.rtol / factor, self.atol / factor, self.method, self.max_num_steps)

    @property
    def max_num_steps(self) -> int:
        """CVODES steps allowed between two grid points (:data:`FIT_STEPS_PER_SECOND`)."""
        return max(500, int(self.dt * FIT_STEPS_PER_SECOND))


@dataclass(frozen=True, eq=False)
class MeasurementSet:
    """A parsed measurement file."""

    name: str
    description: str
    source: str
    spec: ModelSpec
    smoothing: float
    params: Params
    parameters: tuple[FitParameter, ...]
    frequencies: tuple[Frequency, ...]
    impacts: tuple[ImpactQuantity, ...]
    masses: tuple[TotalMass, ...]
    series: tuple[TimeSeries, ...]
    settings: FitSettings
    template: Any = None  # racketopt.config.Config of the template, or None
    template_path: str | None = None
    raw: dict = field(default_factory=dict, repr=False)

    kind = "lumped"  # the model fitted (a frame file is a FrameMeasurementSet)

    @property
    def n_data(self) -> int:
        """Number of residuals."""
        return (len(self.frequencies) + len(self.impacts) + len(self.masses)
                + sum(s.t.size for s in self.series))

    @property
    def free_scales(self) -> list[TimeSeries]:
        """The series whose scale is estimated, in the order of their NLP variables."""
        return [s for s in self.series if s.scale is None]

    @property
    def free_shifts(self) -> list[TimeSeries]:
        """The series whose time shift is estimated, in the order of their NLP variables."""
        return [s for s in self.series if s.shift is None]

    def with_settings(self, **changes) -> "MeasurementSet":
        """A copy with some fit settings changed (e.g. ``starts=1``, ``rtol=1e-12``)."""
        return dataclasses.replace(self, settings=dataclasses.replace(self.settings, **changes))
