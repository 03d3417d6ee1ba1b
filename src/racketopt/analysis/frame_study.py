"""A frame config's impacts and sweeps: the strung face, the sweep over it, the three sweet spots.

The sweep runs over the strung face (its top 1 cm below the tip, its length that of an oval
head of the config's area: docs/racket.md) at one ball speed against a stationary racket,
and reads the three measures of :mod:`.frame_measures` at every point. :func:`live_sweep`
finds the same sweet spots from a quarter of the impacts (the explorer's).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..config.frame_section import MAX_FRAME_STATE_SAMPLES
from ..config.racket import FRAME_AT_TIP, HEAD_ASPECT, IN
from ..config.schema import Config
from ..model.frame.model import FrameModel, build_frame, restrung, sheet_of
from ..simulation.frame_runs import FrameRuns, run_frame
from .frame_measures import MEASURES, ImpactMeasures, measures, refined_extremum, sweet_spots

#: Sweep points over the strung face (odd: one at its centre).
SWEEP_POINTS = 81
#: Points of :func:`live_sweep`'s first pass (every 8th of the 81: 3.3 cm apart on a 100 in² head).
LIVE_POINTS = 11
#: Passes of :func:`live_sweep` after its first (each adds the points it still lacks; two suffice almost always).
LIVE_PASSES = 5


#: The last frame built of each sheet at any tension and setup (:func:`_frame` strings it again).
_UNSTRUNG: dict = {}


@lru_cache(maxsize=32)
def _frame(sheet, setup) -> FrameModel:
    key = (dataclasses.replace(sheet, tension_lb=0.0), setup)
    known = _UNSTRUNG.get(key)
    model = restrung(known, sheet.tension_lb) if known is not None else build_frame(sheet, setup)
    if len(_UNSTRUNG) >= 32:
        _UNSTRUNG.clear()
    _UNSTRUNG[key] = model
    return model


def frame_of(cfg: Config) -> FrameModel:
    """The frame model of a ``model.kind: frame`` config (built once per sheet and setup; a sheet that
    differs from one built only in its tension is that frame strung again, :func:`restrung`)."""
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
    exact : bool
        Whether the sweet spots are those of the full grid (False: :func:`live_sweep`'s first pass alone).
    """

    model: FrameModel
    v0: float
    measures: ImpactMeasures
    spots: dict
    node: float
    percussion_centre: float
    exact: bool = True

    def from_tip(self, x):
        """Positions [m from the butt] as cm from the tip."""
        return (self.model.sheet.length - np.asarray(x, dtype=float)) * 100


def sweep_points(cfg: Config) -> int:
    """Points of a frame config's sweep over the strung face: ``sweep.points`` if the config gives it, else 81."""
    given = (cfg.raw.get("sweep") or {}).get("points")
    return SWEEP_POINTS if given is None else int(cfg.sweep.points)


def impact_from_butt(cfg: Config) -> float:
    """A frame config's impact point [m from the butt]: ``simulation.from_tip_cm``, else the centre of the strings."""
    from ..config.racket import face_centre_from_tip

    length = cfg.racket.geometry.length
    cm = (cfg.raw.get("simulation") or {}).get("from_tip_cm")
    return length - (face_centre_from_tip(cfg.racket.head_size_in2) if cm is None else float(cm) / 100)


def frame_sweep(cfg: Config, v0: float | None = None, points: int | None = None, threads: int = 2) -> FrameSweep:
    """The sweep of a frame config at ``v0`` [m/s] (default: the config's ``model.params.v0``) over ``points``
    points (default :func:`sweep_points`: the config's ``sweep.points``, else 81)."""
    return sweep_model(frame_of(cfg), strung_face(cfg), cfg.params.v0 if v0 is None else float(v0),
                       sweep_points(cfg) if points is None else points, threads)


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


def _joined(parts: list[ImpactMeasures]) -> ImpactMeasures:
    """The measures of several runs as one, sorted by position."""
    fields = {name: np.concatenate([getattr(p, name) for p in parts]) for name in ImpactMeasures.__dataclass_fields__}
    order = np.argsort(fields["positions"])
    return ImpactMeasures(**{name: values[order] for name, values in fields.items()})


def _row(m: ImpactMeasures, r: int) -> ImpactMeasures:
    """Row ``r`` of ``m`` as measures of one point."""
    return ImpactMeasures(**{name: getattr(m, name)[r:r + 1] for name in ImpactMeasures.__dataclass_fields__})


def _subset(runs: FrameRuns, rows: slice) -> FrameRuns:
    return FrameRuns(runs.t, runs.positions[rows], runs.v0, {k: v[rows] for k, v in runs.outputs.items()},
                     runs.integrated[rows])


def _missing(known: dict, grid: np.ndarray, name: str, largest: bool, predict: bool) -> set:
    """The grid indices still needed to refine ``name`` as on the full grid: the known extremum's two
    neighbours (with ``predict``, instead the three nearest the vertex of the coarse samples' parabola)."""
    index = np.array(sorted(known))
    values = np.array([known[i].of(name)[0] for i in index])
    if not np.any(np.isfinite(values)):
        return set()
    if predict:
        x, _ = refined_extremum(grid[index], values, largest)
        k = int(round((x - grid[0]) / (grid[1] - grid[0])))
        want = {k - 1, k, k + 1}
    else:
        j = index[int(np.nanargmax(values) if largest else np.nanargmin(values))]
        want = {j - 1, j + 1}
    return {i for i in want if 0 <= i < grid.size and i not in known}


def live_sweep(model: FrameModel, face: tuple[float, float], v0: float, extra=(), coarse: int = LIVE_POINTS,
               points: int = SWEEP_POINTS, threads: int = 2, refine: bool = True,
               start: FrameSweep | None = None) -> tuple[FrameSweep, FrameRuns | None]:
    """The sweet spots of :func:`sweep_model` from a few of its ``points`` impacts, for a live view.

    A first pass runs every k-th point of the ``points`` grid (``coarse`` of them, both ends
    included) and the ``extra`` positions [m from the butt] in the same call; then each measure's
    extremum is walked on the full grid: the points nearest the vertex of the coarse samples'
    parabola, then the missing neighbours of the known extremum, until the extremum and its two
    neighbours are known. Its refinement (:func:`.frame_measures.refined_extremum` through those
    three) is then the full sweep's, to rounding, wherever the measure has one extremum between
    the coarse samples beside the coarse extremum (a measure with two minima there can differ).

    With ``refine=False`` it stops after the first pass: the sweet spots are then the parabola's
    through the coarse samples (``exact`` False; up to 2 cm off for the V-shaped shock curve);
    ``start`` (such a sweep, of the same model, face and v0) goes on from its points.

    Returns
    -------
    (FrameSweep, FrameRuns or None)
        The sweep over the points run (sorted; the curve is drawn through them) and the runs at
        ``extra`` (None without, or with ``start``).
    """
    if (points - 1) % (coarse - 1):
        raise ValueError(f"{coarse} coarse points do not lie on a grid of {points}")
    grid = np.linspace(face[0], face[1], points)
    at_extra = None
    if start is None:
        extra = np.atleast_1d(np.asarray(extra, dtype=float))
        first = list(range(0, points, (points - 1) // (coarse - 1)))
        runs = run_frame(model, np.concatenate([grid[first], extra]), v0, threads)
        m = measures(runs)
        known = {i: _row(m, r) for r, i in enumerate(first)}
        at_extra = _subset(runs, slice(len(first), None)) if extra.size else None
        exact = False
    else:
        m = start.measures
        index = np.rint((m.positions - grid[0]) / (grid[1] - grid[0])).astype(int)
        known = {int(i): _row(m, r) for r, i in enumerate(index)}
        exact = start.exact
    for attempt in range(LIVE_PASSES if refine else 0):
        need = set().union(*(_missing(known, grid, name, more, attempt == 0 and not exact)
                             for name, (_, more) in MEASURES.items()))
        if not need:
            break
        index = sorted(need)
        m = measures(run_frame(model, grid[index], v0, threads))
        known.update({i: _row(m, r) for r, i in enumerate(index)})
    exact = exact or refine
    index = np.array(sorted(known))
    swept = _joined([known[i] for i in index])
    spots = {}
    for name, (_, more) in MEASURES.items():
        values = swept.of(name)
        j = int(np.nanargmax(values) if more else np.nanargmin(values))
        near = [k for k in (j - 1, j, j + 1) if 0 <= k < index.size and (not exact or abs(index[k] - index[j]) <= 1)]
        spots[name] = refined_extremum(swept.positions[near], values[near], more)
    node = model.sheet.length - model.node_from_tip()
    return FrameSweep(model, v0, swept, spots, node, model.percussion_centre(), exact), at_extra
