"""One racket of ``racketopt compare`` on the frame model: its spec sheet, sweet spots and node values.

The three criteria are the frame's own measures (:mod:`.frame_measures`, docs/frame.md section 4):
the RMS handle vibration [m/s], the initial shock at the hand [m/s²] and the apparent coefficient
of restitution e_A [-], each simulated at every quadrature node of the hit distribution
(positions in cm from the tip, ball speeds) against the stationary racket. The sweep of the
strung face at the distribution's mean ball speed (the curves and sweet spots) and every node
are one run of the frame (:func:`racketopt.analysis.frame_study.sweep_and_impacts`); each impact
is its own integration, so a node's numbers are those of
:func:`~racketopt.analysis.frame_study.frame_impact` at that point and speed (to ~1e-7).

:mod:`.compare` calls :func:`frame_racket` for a ``model.kind: frame`` config (and
its lumped counterpart for the others); nothing here words or draws anything.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..config.caveats import spot_caveat
from ..units import KG_PER_LB
from .frame_measures import MEASURES
from .frame_outputs import frame_spec, spots_dict
from .frame_study import SWEEP_POINTS, sweep_and_impacts
from .hits import HitRule
from .sweetspots import SpotCurve

#: The criteria on the frame: (what, unit, which is better), the frame's measures.
FRAME_CRITERIA = {"vibration": ("RMS handle vibration", "m/s", "lower"),
                  "shock": ("initial shock at the hand", "m/s^2", "lower"),
                  "power": ("apparent coefficient of restitution e_A", "-", "higher")}
#: What to change where a criterion has no value (the ball still on the strings at the window's end).
FRAME_ADVICE = "increase model.frame.window"


@dataclass(frozen=True)
class FrameSheetView:
    """The frame's spec sheet in a comparison (what the side-by-side table reads).

    Attributes
    ----------
    data : dict
        Bench units: ``mass_g``, ``balance_cm``, ``points_head_light``, ``swingweight_kgcm2``,
        ``recoilweight_kgcm2``, ``ra`` (the simulated RA test), ``frequency_hz`` (mode 1, free
        frame), ``frequency_hand_hz`` (mode 1, hand-held frame, None for a free racket),
        ``string_tension_lb``/``_kg``, ``node_from_tip_cm``,
        ``percussion_centre_hand_from_tip_cm``, the frame's ``frequencies_hz`` lists and
        ``sweet_spots`` (cm from the tip).
    caveats : dict
        ``{kind: text}`` of a sweet spot off the strings (the frame's measures carry no caveat).
    messages : tuple of str
    """

    data: dict
    caveats: dict = field(default_factory=dict)
    messages: tuple = ()

    def as_json(self) -> dict:
        """The sheet as compare.json holds it."""
        return dict(self.data)


@dataclass(frozen=True)
class FrameSpots:
    """The frame's three curves over the strung face (impact points as the racket's ``p`` [m], so that
    ``geometry.from_tip`` places them in cm from the tip as for the lumped curves)."""

    by_kind: dict

    def curves(self) -> dict[str, SpotCurve]:
        """The curves by kind."""
        return dict(self.by_kind)


def _sheet(cfg, sweep) -> FrameSheetView:
    spec = frame_spec(cfg, with_spots=False)
    tension = sweep.model.sheet.tension_lb                  # the tension the frame's string bed is built with
    held = spec["frequencies_hand_held_hz"]
    data = {**spec, "frequency_hz": spec["frequencies_hz"][0], "frequency_hand_hz": held[0] if held else None,
            "string_tension_lb": tension, "string_tension_kg": None if tension is None else tension * KG_PER_LB,
            "hand": cfg.frame.hand, "sweet_spots": spots_dict(sweep)}
    spots = data["sweet_spots"]
    caveats = {k: text for k in MEASURES if (text := spot_caveat(cfg, k, spots[k]["from_tip_cm"]))}
    return FrameSheetView(data, caveats)


def _spots(cfg, sweep) -> FrameSpots:
    g = cfg.racket.geometry
    p = np.asarray(g.p_of(sweep.measures.positions), dtype=float)
    curves = {}
    for kind, (unit, _more) in MEASURES.items():
        x, best = sweep.spots[kind]
        values = sweep.measures.of(kind)
        ok = np.isfinite(x) and np.isfinite(best)
        curves[kind] = SpotCurve(kind, p, values, unit, float(g.p_of(x)) if ok else None, float(best) if ok else None)
    return FrameSpots(curves)


def frame_racket(cfg, rule: HitRule, speed: float, points: int = SWEEP_POINTS):
    """The spec sheet, the three curves at ``speed`` [m/s] and the criteria at every node, from one frame run.

    Returns
    -------
    (FrameSheetView, FrameSpots, dict)
        The dict: per criterion the values, shape (speed nodes, position nodes); e_A is nan where
        the ball is still on the strings at the end of the window.
    """
    from_butt = cfg.racket.geometry.length - rule.position.nodes / 100
    ns, npos = rule.speed.nodes.size, from_butt.size
    sweep, m = sweep_and_impacts(cfg, speed, np.tile(from_butt, ns), np.repeat(rule.speed.nodes, npos), points)
    values = {kind: np.asarray(m.of(kind), dtype=float).reshape(ns, npos) for kind in FRAME_CRITERIA}
    return _sheet(cfg, sweep), _spots(cfg, sweep), values
