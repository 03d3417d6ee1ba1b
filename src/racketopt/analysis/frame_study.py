"""A frame config's impacts and sweeps: the strung face, the sweep over it, the three sweet spots.

The sweep runs over the strung face (its top 1 cm below the tip, its length that of an oval
head of the config's area: docs/racket.md) at one ball speed against a stationary racket,
and reads the three measures of :mod:`.frame_measures` at every point.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..config.frame_section import MAX_FRAME_STATE_SAMPLES
from ..config.racket import FRAME_AT_TIP, HEAD_ASPECT, IN
from ..config.schema import Config
from ..model.frame.model import FrameModel, build_frame, sheet_of
from ..simulation.frame_runs import FrameRuns, run_frame
from .frame_measures import ImpactMeasures, measures, sweet_spots

#: Sweep points over the strung face (odd: one at its centre).
SWEEP_POINTS = 81


@lru_cache(maxsize=32)
def _frame(sheet, setup) -> FrameModel:
    return build_frame(sheet, setup)


def frame_of(cfg: Config) -> FrameModel:
    """The frame model of a ``model.kind: frame`` config (built once per sheet and setup)."""
    return _frame(sheet_of(cfg), cfg.frame)


def strung_face(cfg: Config) -> tuple[float, float]:
    """The strung face [m from the butt]: from the bottom of the head to 1 cm below the tip."""
    r = cfg.racket
    half = np.sqrt(HEAD_ASPECT * r.head_size_in2 * IN ** 2 / np.pi)
    top = r.geometry.length - FRAME_AT_TIP
    return float(top - 2 * half), float(top)


@dataclass(frozen=True)
class FrameSweep:
    """The measures over the strung face, the sweet spots and the frame's reference points.

    Attributes
    ----------
    model : FrameModel
    v0 : float
        Ball speed [m/s].
    measures : ImpactMeasures
    spots : dict
        ``{vibration|shock|power: (m from the butt, value)}``.
    node : float
        The first bending mode's node in the head [m from the butt].
    percussion_centre : float
        The rigid racket's centre of percussion for the hand's pivot [m from the butt].
    """

    model: FrameModel
    v0: float
    measures: ImpactMeasures
    spots: dict
    node: float
    percussion_centre: float

    def from_tip(self, x):
        """Positions [m from the butt] as cm from the tip."""
        return (self.model.sheet.length - np.asarray(x, dtype=float)) * 100


def frame_sweep(cfg: Config, v0: float | None = None, points: int = SWEEP_POINTS, threads: int = 2) -> FrameSweep:
    """The sweep of a frame config at ``v0`` [m/s] (default: the config's ``model.params.v0``)."""
    return sweep_model(frame_of(cfg), strung_face(cfg), cfg.params.v0 if v0 is None else float(v0), points, threads)


def sweep_model(model: FrameModel, face: tuple[float, float], v0: float, points: int = SWEEP_POINTS,
                threads: int = 2) -> FrameSweep:
    """The sweep of a frame over ``face`` [m from the butt] at ``v0`` [m/s]."""
    xs = np.linspace(face[0], face[1], points)
    return _sweep_of(model, v0, measures(run_frame(model, xs, v0, threads)))


def _sweep_of(model: FrameModel, v0: float, m: ImpactMeasures) -> FrameSweep:
    node = model.sheet.length - model.node_from_tip()
    return FrameSweep(model, v0, m, sweet_spots(m), node, model.percussion_centre())


def sweep_and_impacts(cfg: Config, v0: float, from_butt, speeds, points: int = SWEEP_POINTS,
                      threads: int = 2) -> tuple[FrameSweep, ImpactMeasures]:
    """The sweep of a frame config at ``v0`` [m/s] and impacts at ``from_butt`` [m] and ``speeds`` [m/s] (one
    speed per position), all in one run of the frame (:func:`racketopt.simulation.frame_runs.run_frame`).

    Each impact is its own integration, so the numbers are those of :func:`frame_sweep` and
    :func:`frame_impact` at the same points (to ~1e-7 of the largest: the outputs of a batch of another
    size differ in their last digits, tests/analysis/test_analysis_frame_compare.py).
    """
    model = frame_of(cfg)
    face = strung_face(cfg)
    xs = np.linspace(face[0], face[1], points)
    from_butt = np.atleast_1d(np.asarray(from_butt, dtype=float))
    positions = np.concatenate([xs, from_butt])
    v = np.concatenate([np.full(points, float(v0)), np.broadcast_to(np.asarray(speeds, dtype=float), from_butt.shape)])
    size = run_points(cfg)
    m = ImpactMeasures.joined([measures(run_frame(model, positions[i:i + size], v[i:i + size], threads))
                               for i in range(0, positions.size, size)])
    return _sweep_of(model, float(v0), m.take(slice(0, points))), m.take(slice(points, None))


def run_points(cfg: Config) -> int:
    """Most impact points of one run of the frame in :func:`sweep_and_impacts`: the memory of a sweep at
    the largest setup ``model.frame`` allows (:data:`racketopt.config.frame_section.MAX_FRAME_STATE_SAMPLES`
    state samples a point over :data:`SWEEP_POINTS` points, about 1 GB). At the default setup 1 079 points: a
    comparison's default 81 positions x 5 ball speeds and the sweep are one run."""
    per_point = (cfg.frame.bending_modes + 4) * (cfg.frame.samples + 1)
    return max(1, MAX_FRAME_STATE_SAMPLES * SWEEP_POINTS // per_point)


def frame_impact(cfg: Config, from_butt: float, v0: float | None = None) -> tuple[FrameRuns, ImpactMeasures]:
    """One impact at ``from_butt`` [m] at ``v0`` [m/s] (default the config's): the runs and their measures."""
    model = frame_of(cfg)
    runs = run_frame(model, [from_butt], cfg.params.v0 if v0 is None else float(v0))
    return runs, measures(runs)
