"""Settings of a simulation, a sweet-spot sweep and a sensitivity report (plain data)."""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

#: Linear multistep methods of CVODES.
METHODS = ("adams", "bdf")
#: How numeric runs (curves, impacts, verifications) are integrated: CVODES, or the exact
#: solution of the piecewise-linear model (racketopt.simulation.exact). The optimiser's NLP,
#: sensitivities and calibration always use CVODES (they need its derivatives).
INTEGRATORS = ("cvodes", "exact")


@dataclass(frozen=True)
class SimSettings:
    """How an impact is simulated.

    Attributes
    ----------
    duration : float
        Length of a single-impact run [s] (spectra use the whole run).
    samples : int
        Output samples over ``duration`` (including t = 0); the step ``dt`` is also used
        on the shorter sweep horizon.
    window : float
        Window ``[0, w]`` of the first peak-to-peak [s].
    rtol, atol : float
        CVODES relative and absolute tolerances.
    method : str
        Linear multistep method, ``"adams"`` (default: the model is not stiff) or ``"bdf"``.
    max_num_steps : int
        CVODES step limit between two output samples.
    threads : int
        Threads of the map over impact points (0 = number of cores).
    integrator : str
        ``"cvodes"`` (default) or ``"exact"`` for numeric runs (see :data:`INTEGRATORS`); with
        ``"exact"`` the tolerances, method and step limit play no role there.
    """

    duration: float = 0.03
    samples: int = 3001
    window: float = 0.005
    rtol: float = 1e-8
    atol: float = 1e-10
    method: str = "adams"
    max_num_steps: int = 100000
    threads: int = 0
    integrator: str = "cvodes"

    def __post_init__(self):
        checks = [
            ("duration", self.duration > 0, "must be positive [s]"),
            ("samples", isinstance(self.samples, int) and self.samples >= 3, "must be an integer >= 3"),
            ("window", 0 < self.window, "must be positive [s]"),
            ("rtol", 0 < self.rtol < 1, "must be in (0, 1)"),
            ("atol", self.atol > 0, "must be positive"),
            ("method", self.method in METHODS, f"must be one of {list(METHODS)}"),
            ("max_num_steps", isinstance(self.max_num_steps, int) and self.max_num_steps > 0,
             "must be a positive integer"),
            ("threads", isinstance(self.threads, int) and self.threads >= 0, "must be an integer >= 0"),
            ("integrator", self.integrator in INTEGRATORS, f"must be one of {list(INTEGRATORS)}"),
        ]
        for name, ok, message in checks:
            if not ok:
                raise ValueError(f"{name}: {message} (got {getattr(self, name)!r})")

    @property
    def dt(self) -> float:
        """Output step [s]."""
        return self.duration / (self.samples - 1)

    @property
    def n_threads(self) -> int:
        """Threads actually used by mapped integrations."""
        return self.threads or os.cpu_count() or 1

    def grid(self, t_end: float | None = None) -> np.ndarray:
        """Output times ``0, dt, ..., t_end`` [s] (``t_end`` defaults to ``duration``)."""
        t_end = self.duration if t_end is None else t_end
        n = max(2, int(round(t_end / self.dt)))
        return np.linspace(0.0, t_end, n + 1)

    def tighter(self, factor: float = 100.0, refine: int = 2) -> "SimSettings":
        """Settings for an independent re-check: tolerances / factor, samples * refine."""
        return SimSettings(self.duration, (self.samples - 1) * refine + 1, self.window,
                           self.rtol / factor, self.atol / factor, self.method,
                           self.max_num_steps, self.threads, self.integrator)

    def as_dict(self) -> dict:
        """Plain mapping for result files."""
        return {"duration": self.duration, "samples": self.samples, "dt": self.dt,
                "window": self.window, "rtol": self.rtol, "atol": self.atol,
                "method": self.method, "max_num_steps": self.max_num_steps, "integrator": self.integrator}


@dataclass(frozen=True)
class SweepSettings:
    """Range, resolution and width level of a sweet-spot curve.

    Attributes
    ----------
    p_min, p_max : float or None
        Range of impact points [m] (None: the end of the rod).
    points : int
        Grid points.
    level : float or None
        Absolute width level [rad/s^2] (None: use ``level_factor``).
    level_factor : float
        Width level as a multiple of the minimum.
    """

    p_min: float | None = None
    p_max: float | None = None
    points: int = 81
    level: float | None = None
    level_factor: float = 1.5


@dataclass(frozen=True)
class ReportSettings:
    """What the sensitivity report looks at.

    Attributes
    ----------
    points : tuple of float or None
        Impact points [m] for peak-to-peak sensitivities (None: the objective's points or
        ``simulation.p``).
    impact_mean, impact_std : float or None
        Normal distribution of the impact point [m] for the robust view, truncated to the
        rod (None: mean at p* or the zone centre or ``simulation.p``, spread 0.03 m).
    parametric : tuple of str or None
        Fixed parameters or bounds whose effect on a solved optimum is found by re-solving
        (None: ``v0``, ``c`` and the bounds of the design's constraints).
    """

    points: tuple[float, ...] | None = None
    impact_mean: float | None = None
    impact_std: float = 0.03
    parametric: tuple[str, ...] | None = None
