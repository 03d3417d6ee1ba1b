"""The points of a front and the front itself: plain data, and the one-line text of a point.

A :class:`FrontPoint` is one verified (or failed) design of the epsilon-constraint sweep; a
:class:`Front` is the points with how they were made. Every module of :mod:`racketopt.fronts`
builds on these; they import nothing of the package.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..config.params import Params
from ..config.schema import Config


@dataclass
class FrontPoint:
    """One point of a front.

    Attributes
    ----------
    bound : float
        The swept bound's value [its unit].
    status : str
        ``optimal`` (IPOPT succeeded and the verified design holds every constraint),
        ``unverified`` (IPOPT succeeded, the verification found a violation or could not run)
        or ``failed`` (IPOPT did not succeed).
    values : dict
        The design variables.
    params : Params
    objective : float or None
        Verified objective [its unit].
    quantity : float or None
        Verified value of the bounded quantity [its unit].
    slope : float or None
        ``d objective / d bound`` from IPOPT's multiplier of the bound.
    iterations : int
    dominated : bool
    knee : bool
    message : str
    slope_fd : float or None
        ``d objective / d bound`` by central differences of the verified points.
    level : float or None
        Three objectives: the second swept bound's value [its unit] (None for two).
    level_quantity : float or None
        Verified value of the quantity the second bound limits [its unit].
    level_slope, level_slope_fd : float or None
        ``d objective / d level`` from IPOPT's multiplier of the second bound, and by central
        differences across the levels at the same ``bound``.
    """

    bound: float
    status: str
    values: dict
    params: Params
    objective: float | None
    quantity: float | None
    slope: float | None
    iterations: int
    dominated: bool = False
    knee: bool = False
    message: str = ""
    slope_fd: float | None = None
    level: float | None = None
    level_quantity: float | None = None
    level_slope: float | None = None
    level_slope_fd: float | None = None
    #: The NLP solution (for a warm start from this point); not written to files.
    run: object = field(default=None, repr=False, compare=False)


@dataclass
class Front:
    """A computed front and how it was made.

    ``bound``, ``quantity``, ``better`` (``"max"`` when more of the quantity is better) and
    ``quantity_unit`` describe the swept bound; the ``level_*`` attributes the second swept bound
    of a front of three objectives (None for two); ``nlp_settings`` how a frame front's NLP integrated
    (:func:`racketopt.optimize.frame_nlp.nlp_settings`; empty for the lumped model's).
    """

    cfg: Config
    bound: str
    quantity: str
    better: str
    points: list[FrontPoint]
    baseline_objective: float | None
    baseline_quantity: float | None
    objective_unit: str
    quantity_unit: str
    wall_time_s: float
    notes: list[str] = field(default_factory=list)
    level_bound: str | None = None
    level_quantity: str | None = None
    level_better: str | None = None
    level_quantity_unit: str = ""
    baseline_level_quantity: float | None = None
    nlp_settings: dict = field(default_factory=dict)

    def verified(self) -> list[FrontPoint]:
        """The points with status optimal."""
        return [p for p in self.points if p.status == "optimal"]


def _record(verified, name: str):
    for r in verified.constraints:
        if r["name"] == name:
            return r
    return None


def cell_of(cfg: Config, point: FrontPoint) -> dict[str, float]:
    """The values of the swept bounds at a point, ``{bound: value}`` in the order of ``cfg.pareto.bounds``."""
    values = (point.bound, point.level)
    return dict(zip(cfg.pareto.bounds, values))


def point_text(p: FrontPoint, record_name: str, level_record: str | None = None) -> str:
    """The log line's end of a point: its status, objective and verified quantities."""
    if p.status == "failed":
        return "failed"
    level = f", {level_record} {_short(p.level_quantity)}" if level_record else ""
    return (f"{p.status}, objective {_short(p.objective)}, {record_name} {_short(p.quantity)}{level}, "
            f"{p.iterations} iterations")


def _short(x) -> str:
    return "-" if x is None else f"{x:.6g}"
