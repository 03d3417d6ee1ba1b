"""What a frame measurement file holds (``model.kind: frame``): the frame's fitted parameters, the
bench's measurements and the fit's settings.

Plain, frozen data in bench units (Hz, ms, m/s, cm from the tip, N/m); :mod:`.frame_loading`
builds them from a file. The frame itself (its spec sheet, stringing and ``model.frame`` setup)
is the template config's (:attr:`FrameMeasurementSet.cfg`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..config.frame_section import HAND_DAMPING_RANGE, HAND_STIFFNESS_RANGE, REGIONS
from .measurements import FitParameter

#: The frame's parameters a fit can estimate, with their units and the range the model takes.
#: ``stiffness_scale`` multiplies the template frame's EI everywhere (1: the frame its sheet gives,
#: its EI scale fitted to the sheet's RA or frequency); ``stiffness_<region>`` is the region's EI
#: factor (``model.frame.stiffness_factors``); the hand's totals are ``model.frame.hand_stiffness``
#: and ``hand_damping``.
FRAME_FITTABLE: dict[str, tuple[str, tuple[float, float]]] = {
    "stiffness_scale": ("-", (0.1, 10.0)),
    **{f"stiffness_{r}": ("-", (0.1, 10.0)) for r in REGIONS},
    "damping_ratio": ("-", (0.0, 0.5)),
    "hand_stiffness": ("N/m", HAND_STIFFNESS_RANGE),
    "hand_damping": ("N s/m", HAND_DAMPING_RANGE),
}
#: The measured kinds of a frame file, their units and the range of a plausible value.
FRAME_KINDS: dict[str, tuple[str, tuple[float, float]]] = {
    "frequencies": ("Hz", (20.0, 5000.0)),
    "decay_time": ("ms", (0.1, 10000.0)),
    "contact_time": ("ms", (0.5, 20.0)),
    "rebound_speed": ("m/s", (0.01, 100.0)),
    "e_apparent": ("-", (0.001, 1.5)),
}
#: The kinds measured in an impact (a ball at v0 on the stationary frame).
FRAME_IMPACTS = ("contact_time", "rebound_speed", "e_apparent")


@dataclass(frozen=True)
class FrameMeasurement:
    """One measured number of a frame.

    Attributes
    ----------
    kind : str
        One of :data:`FRAME_KINDS` (``frequencies`` is one natural frequency).
    label, key : str
        Its name in the tables, and its dotted key in the file.
    value, sigma : float
        The measurement and its standard uncertainty, in the kind's unit (Hz, ms, m/s, -).
    hand : str
        ``free`` (the frame hung or laid free) or ``held`` (in the model's hand).
    mode : int or None
        The bending mode (1 = first) of a frequency or decay time.
    v0 : float or None
        Ball speed against the stationary frame [m/s] of an impact.
    from_tip_cm : float or None
        Impact point [cm from the tip] of an impact.
    """

    kind: str
    label: str
    key: str
    value: float
    sigma: float
    hand: str
    mode: int | None = None
    v0: float | None = None
    from_tip_cm: float | None = None

    @property
    def unit(self) -> str:
        return FRAME_KINDS[self.kind][0]


@dataclass(frozen=True)
class FrameFitSettings:
    """Settings of a frame fit (``fit`` section).

    Attributes
    ----------
    starts, seed : int
        Starting points (the given start first, then seeded random ones) and their seed.
    tol : float
        scipy ``least_squares``' ftol, xtol and gtol.
    max_iter : int
        Iterations allowed per start (``max_nfev`` = max_iter x (parameters + 1)).
    rtol, atol : float
        CVODES tolerances of the impacts inside the fit (atol in the states' SI units).
    diff_step : float
        Forward-difference step of the solver's Jacobian, in the scaled variables ([0, 1]
        between the bounds, logarithmic for a positive lower bound).
    """

    starts: int = 2
    seed: int = 0
    tol: float = 1e-8
    max_iter: int = 30
    rtol: float = 1e-9
    atol: float = 1e-12
    diff_step: float = 1e-3


@dataclass(frozen=True, eq=False)
class FrameMeasurementSet:
    """A parsed frame measurement file.

    Attributes
    ----------
    cfg : racketopt.config.Config
        The frame config the fit starts from (the template with ``model.kind: frame`` and the
        file's ``model.frame`` keys).
    template_path : str
        The template's file.
    """

    name: str
    description: str
    source: str
    cfg: object
    template_path: str
    parameters: tuple[FitParameter, ...]
    measurements: tuple[FrameMeasurement, ...]
    settings: FrameFitSettings
    raw: dict = field(default_factory=dict, repr=False)

    kind = "frame"

    @property
    def n_data(self) -> int:
        """Number of residuals."""
        return len(self.measurements)

    @property
    def hands(self) -> tuple[str, ...]:
        """The hands the measurements were taken in, sorted."""
        return tuple(sorted({m.hand for m in self.measurements}))
