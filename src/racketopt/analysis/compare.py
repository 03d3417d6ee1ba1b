"""Several rackets side by side for one player: spec sheets, sweet spots and the player's expected numbers.

For each racket (a config with a ``racket`` section: impact points must be placed in cm from
the tip) :func:`compare_rackets` computes, on the config's model (all rackets on one model:
:func:`check_rackets` refuses a mix, whose numbers are different quantities),

- its spec sheet and its three sweet-spot curves at the hit distribution's mean ball speed;
- the three criteria **simulated directly at every quadrature node** of the hit
  distribution placed on that racket (:func:`racketopt.analysis.hits.hit_rule`);
- their expected values and 90th percentiles (:meth:`~racketopt.analysis.hits.HitRule.expected`,
  :meth:`~racketopt.analysis.hits.HitRule.percentile`), and a ranking per criterion by the
  expected value: lower vibration and shock, higher power is better; values within
  :data:`TIE_RELATIVE` of each other share a rank.

The criteria by model (:data:`MODEL_CRITERIA`), each racket's numbers from one function per
model (:data:`RACKET_NUMBERS`, the one place the model is chosen):

- **lumped** (:func:`lumped_racket`): vibration (first peak-to-peak of alpha [rad/s^2],
  :func:`~racketopt.analysis.sweetspot.peak_to_peak_at`) and hand shock (peak hand force [N],
  :func:`~racketopt.analysis.sweetspots.hand_force_peaks`) from one mapped run over the window
  per ball-speed node, and the rebound speed ([m/s], :func:`~racketopt.analysis.sweetspots.rebound_speeds`)
  from a second: it is another model (unilateral contact, unsmoothed, whatever the config's law,
  as the power sweet spot) over the whole run, so it cannot share the first;
- **frame** (:func:`racketopt.analysis.frame_compare.frame_racket`): the frame's RMS handle
  vibration [m/s], initial shock at the hand [m/s^2] and e_A [-], the sweep of the curves and
  every node (all speeds and positions) in one run of the frame per racket.

Nothing here words or draws anything (:mod:`racketopt.report.compare` does).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..config.caveats import caveats
from ..config.hits import HitDistribution
from ..config.limits import MAX_COMPARE_IMPACTS, MAX_COMPARE_VALUES
from ..errors import BadInput, IntegrationError
from ..io.record import provenance
from .frame_compare import FRAME_ADVICE, FRAME_CRITERIA, frame_racket
from .frame_outputs import frame_record
from .frame_study import frame_of
from .hits import POSITION_POINTS, SPEED_POINTS, HitRule, hit_rule
from .specsheet import SpecSheetView, spec_sheet
from .sweetspots import ThreeSweetSpots, window_run, rebound_speeds, three_sweet_spots

#: The criteria of the lumped model: (what, unit, which is better).
CRITERIA = {"vibration": ("first peak-to-peak of alpha", "rad/s^2", "lower"),
            "shock": ("peak hand force", "N", "lower"),
            "power": ("rebound speed", "m/s", "higher")}
#: The criteria by model (``model.kind``): the same three kinds, each model's own quantities.
MODEL_CRITERIA = {"lumped": CRITERIA, "frame": FRAME_CRITERIA}
#: What to change where a criterion has no value at some node, by model.
ADVICE = {"lumped": "increase simulation.duration", "frame": FRAME_ADVICE}
#: What each kind's caveat concerns here.
CAVEAT_WHAT = {"vibration": "vibration and its sweet spot", "shock": "hand shock and its sweet spot",
               "power": "rebound speed and the power sweet spot"}
#: Expected values closer than this (relative to the larger) share a rank.
TIE_RELATIVE = 1e-3
#: Most rackets of one comparison.
MAX_RACKETS = 10
#: The percentile reported beside the expected value.
QUANTILE = 0.9


@dataclass(frozen=True)
class CriterionStats:
    """One criterion of one racket over the hit distribution.

    Attributes
    ----------
    expected, p90 : float or None
        Expected value and 90th percentile [``unit``]; None when not every node has a value.
    lowest, highest : float or None
        Smallest and largest value at the nodes.
    unit : str
    message : str or None
        Why a value is missing.
    """

    expected: float | None
    p90: float | None
    lowest: float | None
    highest: float | None
    unit: str
    message: str | None = None


@dataclass(frozen=True)
class RacketResult:
    """One racket of a comparison.

    Attributes
    ----------
    label : str
        Its name in tables (the config's name, made unique).
    cfg : Config
    rule : HitRule
        The hit distribution on this racket.
    speed : float
        Ball speed of the curves and spots [m/s] (the distribution's mean speed).
    sheet : SpecSheetView or FrameSheetView or None
    spots : ThreeSweetSpots or FrameSpots or None
        The three curves at ``speed`` (None when the integration failed): ``spots.curves()``.
    values : dict
        Per criterion, the simulated values at the nodes, shape (speed nodes, position nodes).
    stats : dict
        Per criterion, its :class:`CriterionStats`.
    error : str or None
        Why the racket could not be simulated (the integration failed).
    wall_time_s : float
    record : dict
        How its numbers were made (:func:`racket_record`: the model kind and its settings).
    """

    label: str
    cfg: object
    rule: HitRule
    speed: float
    sheet: SpecSheetView | None = None
    spots: ThreeSweetSpots | None = None
    values: dict = field(default_factory=dict)
    stats: dict = field(default_factory=dict)
    error: str | None = None
    wall_time_s: float = 0.0
    record: dict = field(default_factory=dict)

    @property
    def model(self) -> str:
        """The racket's model (``lumped`` or ``frame``)."""
        return model_of(self.cfg)

    @property
    def how(self) -> dict:
        """How its numbers were simulated: ``model``, and ``formulation`` and ``contact`` (lumped) or ``hand``
        (frame); None where a key does not apply to the model."""
        m = self.record.get("model", {})
        return {"model": self.model, "formulation": m.get("formulation"), "contact": m.get("contact"),
                "hand": (m.get("setup") or {}).get("hand")}


@dataclass(frozen=True)
class Comparison:
    """Rackets side by side for one hit distribution.

    Attributes
    ----------
    rackets : list of RacketResult
    hits : HitDistribution
    ranks : dict
        Per criterion, the rank of each racket by expected value (1 is best; None: no value).
    ties : dict
        Per criterion, groups (lists of racket indices) that share a rank.
    notes : list of str
        Caveats that apply to the whole comparison.
    points, speed_points : int
        Position and (normal) ball-speed nodes of the quadrature.
    wall_time_s : float
    model : str
        The rackets' model (``lumped`` or ``frame``).
    """

    rackets: list
    hits: HitDistribution
    ranks: dict
    ties: dict
    notes: list
    points: int
    speed_points: int
    wall_time_s: float
    model: str = "lumped"

    @property
    def criteria(self) -> dict:
        """The criteria of the model: ``{kind: (what, unit, which is better)}``."""
        return MODEL_CRITERIA[self.model]

    @property
    def failed(self) -> list:
        """The rackets whose integration failed."""
        return [r for r in self.rackets if r.error is not None]

    def winners(self, kind: str) -> list[int]:
        """Indices of the rackets ranked first for ``kind`` (several when tied)."""
        return [i for i, r in enumerate(self.ranks[kind]) if r == 1]


def model_of(cfg) -> str:
    """A config's model: ``lumped`` or ``frame`` (``model.kind``)."""
    return getattr(cfg, "kind", "lumped")


def check_rackets(cfgs) -> list[str]:
    """Refuse, before any work, what cannot be compared; the labels of the rackets.

    Raises
    ------
    BadInput
        No racket, more than :data:`MAX_RACKETS`, a config without a ``racket`` section
        (naming its file), or rackets on different models: the lumped and the frame model's
        criteria are different quantities (rad/s^2 against m/s, ...) and cannot be ranked together.
    """
    if not cfgs:
        raise BadInput("compare needs at least one racket")
    if len(cfgs) > MAX_RACKETS:
        raise BadInput(f"{len(cfgs)} rackets: compare takes at most {MAX_RACKETS}")
    for cfg in cfgs:
        if cfg.racket is None:
            raise BadInput(f"{cfg.source}: racket: compare places the hits in cm from the tip, which needs a racket "
                           "section (a frame's spec sheet, or its geometry: e.g. racket: {length_cm: 68.6, "
                           "head_size_in2: 100}); a plain lumped config or a fitted.yaml has none")
    kinds = [model_of(c) for c in cfgs]
    if len(set(kinds)) > 1:
        odd = next(c for c, k in zip(cfgs, kinds) if k != kinds[0])
        raise BadInput(f"{odd.source}: model.kind: {model_of(odd)}, but {cfgs[0].source} is {kinds[0]}: compare ranks "
                       "rackets on one model (their criteria are different quantities); give them all on one, e.g. "
                       "--model frame")
    labels, seen = [], {}
    for cfg in cfgs:
        seen[cfg.name] = seen.get(cfg.name, 0) + 1
        labels.append(cfg.name if seen[cfg.name] == 1 else f"{cfg.name} #{seen[cfg.name]}")
    return labels


def hit_rules(cfgs, hits: HitDistribution, points: int = POSITION_POINTS,
              speed_points: int = SPEED_POINTS) -> list[HitRule]:
    """The hit distribution placed on every racket (before any simulation: its errors are bad input)."""
    check_rackets(cfgs)
    rules = [hit_rule(hits, cfg, points, speed_points) for cfg in cfgs]
    check_size(cfgs, rules)
    return rules


#: The key and value of each model's output samples per impact.
SAMPLES = {"lumped": lambda cfg: ("simulation.samples", cfg.settings.samples),
           "frame": lambda cfg: ("model.frame.samples", cfg.frame.samples)}


def check_size(cfgs, rules: list[HitRule]) -> None:
    """Refuse, before any work, a comparison beyond the limits of :mod:`racketopt.config.limits`: per racket,
    position nodes x ``simulation.samples`` (the arrays of one simulated speed), and over all rackets,
    rackets x speed nodes x position nodes (the impacts simulated).

    Raises
    ------
    BadInput
        Naming the racket's file, ``--points`` and ``simulation.samples``, or the counts and the limit.
    """
    for cfg, rule in zip(cfgs, rules):
        key, samples = SAMPLES[model_of(cfg)](cfg)
        values = rule.p.size * samples
        if values > MAX_COMPARE_VALUES:
            raise BadInput(f"{cfg.source}: {key}: {rule.p.size} position nodes (--points) x "
                           f"{samples} samples = {values:,} values per ball speed, more than the "
                           f"limit {MAX_COMPARE_VALUES:,}: fewer --points or samples")
    impacts = sum(rule.p.size * rule.speed.nodes.size for rule in rules)
    if impacts > MAX_COMPARE_IMPACTS:
        raise BadInput(f"{len(rules)} racket(s) x position nodes (--points) x ball-speed nodes = {impacts:,} impacts, "
                       f"more than the limit {MAX_COMPARE_IMPACTS:,}: fewer rackets, --points or listed speeds")


def node_values(cfg, rule: HitRule) -> dict[str, np.ndarray]:
    """The lumped model's three criteria simulated at every node: per criterion an array (speed nodes,
    position nodes).

    Per ball-speed node, the first peak-to-peak and the peak hand force come from one mapped run over
    the window (:func:`racketopt.analysis.sweetspots.window_run`: the peak-to-peak is
    :func:`~racketopt.analysis.sweetspot.peak_to_peak_at`'s), the rebound speed from the power run
    (:func:`~racketopt.analysis.sweetspots.rebound_speeds`). Rebound speeds are nan where the ball is
    still on the strings at the end of the run.
    """
    out = {kind: np.empty((rule.speed.nodes.size, rule.p.size)) for kind in CRITERIA}
    for j, v0 in enumerate(rule.speed.nodes):
        params = cfg.params.replace(v0=float(v0))
        out["vibration"][j], out["shock"][j] = window_run(params, rule.p, cfg.spec, cfg.settings)
        out["power"][j] = rebound_speeds(params, rule.p, cfg.spec, cfg.settings)
    return out


def lumped_racket(cfg, rule: HitRule, speed: float):
    """The lumped model's spec sheet, three curves at ``speed`` [m/s] and the criteria at every node.

    Returns
    -------
    (SpecSheetView, ThreeSweetSpots, dict)
        The dict as :func:`node_values`.
    """
    spots = three_sweet_spots(cfg, cfg.params.replace(v0=speed))
    return spec_sheet(cfg, sweet_spots=spots), spots, node_values(cfg, rule)


#: Each racket's numbers (sheet, curves, node values) by model: the one place the model is chosen.
RACKET_NUMBERS = {"lumped": lumped_racket, "frame": frame_racket}


def _lumped_record(cfg) -> dict:
    return provenance(cfg, model={"kind": "lumped", "formulation": cfg.spec.formulation, "contact": cfg.spec.contact})


def _frame_record(cfg) -> dict:
    return frame_record(cfg, frame_of(cfg))


#: How each model's numbers are recorded.
RACKET_RECORDS = {"lumped": _lumped_record, "frame": _frame_record}


def racket_record(cfg) -> dict:
    """How a racket's numbers are made (:func:`racketopt.io.record.provenance`), its ``model.kind`` in ``model``:
    the lumped model's formulation and contact law, or the frame's setup, ball, bed and hand
    (:func:`racketopt.analysis.frame_outputs.frame_record`)."""
    return RACKET_RECORDS[model_of(cfg)](cfg)


def criterion_stats(kind: str, values: np.ndarray, rule: HitRule, model: str = "lumped") -> CriterionStats:
    """Expected value, 90th percentile and range of one criterion's node values (``model``: whose criterion)."""
    what, unit, _better = MODEL_CRITERIA[model][kind]
    finite = np.isfinite(values)
    if not finite.all():
        message = (f"no {what} at {int((~finite).sum())} of {values.size} nodes (the ball is still "
                   f"on the strings at the end of the run): {ADVICE[model]}")
        return CriterionStats(None, None, None, None, unit, message)
    return CriterionStats(rule.expected(values), rule.percentile(values, QUANTILE), float(values.min()),
                          float(values.max()), unit)


def rank(values, better: str, tie: float = TIE_RELATIVE) -> tuple[list, list]:
    """Competition ranks (1 is best, equal values share a rank) and the tied groups.

    ``values`` may hold None (unranked). Values within ``tie`` of the first of their group
    (relative to the larger magnitude) are tied.
    """
    known = [(v, i) for i, v in enumerate(values) if v is not None]
    known.sort(key=lambda vi: vi[0] if better == "lower" else -vi[0])
    ranks: list = [None] * len(values)
    groups: list = []
    for n, (v, i) in enumerate(known):
        lead = groups[-1][0] if groups else None
        if lead is not None and abs(v - values[lead]) <= tie * max(abs(v), abs(values[lead])):
            groups[-1].append(i)
            ranks[i] = ranks[lead]
        else:
            groups.append([i])
            ranks[i] = n + 1
    return ranks, [g for g in groups if len(g) > 1]


def _notes(cfgs, hits: HitDistribution, rules=()) -> list[str]:
    notes = []
    points = [what for what, kind in (("positions along the face", "position"), ("ball speeds", "speed"))
              if any(getattr(r, kind).point and not (kind == "speed" and hits.speed.kind != "normal") for r in rules)]
    if points:
        notes.append(f"the spread of the {' and the '.join(points)} is below the quadrature's resolution (under half "
                     "the spacing of its nodes, or a billionth of its value): those hits are taken "
                     "at one point, the mean")
    if hits.speed.kind == "racket" and len({c.params.v0 for c in cfgs}) > 1:
        notes.append("no ball speed given and the rackets' own speeds (v0) differ: every response grows with "
                     "v0, so give hits.ball_speed to compare them at the same speed")
    notes += MODEL_NOTES[model_of(cfgs[0])](cfgs) if cfgs else []
    for kind, what in CAVEAT_WHAT.items():  # the caveats of racketopt.config.caveats, one note per text
        by_text: dict[str, list[str]] = {}
        for c in cfgs:
            if caveats(c).get(kind):
                by_text.setdefault(caveats(c)[kind], []).append(c.name)
        notes += [f"{what} ({', '.join(names)}): {text}" for text, names in by_text.items()]
    return notes


def _lumped_notes(cfgs) -> list[str]:
    notes = []
    if len({c.spec.formulation for c in cfgs}) > 1 or len({c.spec.contact for c in cfgs}) > 1:
        notes.append("the rackets use different formulations or contact laws: their numbers are not like for like")
    if len({c.settings.window for c in cfgs}) > 1:
        notes.append("the rackets' simulation windows differ: their first peak-to-peaks are over different windows")
    if any(c.spec.contact != "unilateral" for c in cfgs):
        notes.append("rebound speeds are simulated with unilateral contact (the ball must leave the strings), the "
                     "vibration and hand shock with each config's own contact law")
    return notes


def _frame_notes(cfgs) -> list[str]:
    notes = []
    if len({c.frame.hand for c in cfgs}) > 1:
        notes.append("some rackets are held by the model's hand and some hang free (model.frame.hand): their "
                     "numbers are not like for like")
    if len({(c.frame.window, c.frame.samples) for c in cfgs}) > 1:
        notes.append("the rackets' frame windows differ (model.frame.window, samples): their handle vibrations "
                     "are RMS values over different windows")
    if len({(c.frame.elements, c.frame.bending_modes) for c in cfgs}) > 1:
        notes.append("the rackets' frames are discretised differently (model.frame.elements, bending_modes)")
    return notes


#: The notes of each model on a set of its rackets.
MODEL_NOTES = {"lumped": _lumped_notes, "frame": _frame_notes}


def compare_rackets(cfgs, hits: HitDistribution, points: int = POSITION_POINTS, speed_points: int = SPEED_POINTS,
                    rules: list[HitRule] | None = None, log: Callable[[str], None] | None = None) -> Comparison:
    """Compare rackets for one hit distribution (see the module docstring).

    Parameters
    ----------
    cfgs : sequence of Config
        Each with a ``racket`` section.
    hits : HitDistribution
    points, speed_points : int
        Position nodes (odd: composite Simpson) and nodes of a normal ball speed.
    rules : list of HitRule, optional
        The distribution already placed on each racket (:func:`hit_rules`).
    log : callable, optional
        Called with one line per racket as it is done.

    Returns
    -------
    Comparison
        A racket whose integration failed has ``error`` set and no numbers; the others are complete.
    """
    start = time.perf_counter()
    labels = check_rackets(cfgs)
    rules = rules if rules is not None else hit_rules(cfgs, hits, points, speed_points)
    results = []
    for label, cfg, rule in zip(labels, cfgs, rules):
        t0 = time.perf_counter()
        speed = rule.speed.mean()
        try:
            sheet, spots, values = RACKET_NUMBERS[model_of(cfg)](cfg, rule, speed)
        except IntegrationError as exc:
            results.append(RacketResult(label, cfg, rule, speed, error=str(exc),
                                        wall_time_s=time.perf_counter() - t0, record=racket_record(cfg)))
            if log:
                log(f"{label}: {exc}")
            continue
        stats = {kind: criterion_stats(kind, v, rule, model_of(cfg)) for kind, v in values.items()}
        results.append(RacketResult(label, cfg, rule, speed, sheet, spots, values, stats,
                                    wall_time_s=time.perf_counter() - t0, record=racket_record(cfg)))
        if log:
            log(f"{label}: {rule.p.size} impact points x {rule.speed.nodes.size} ball speeds in "
                f"{time.perf_counter() - t0:.1f} s")
    ranks, ties = {}, {}
    model = model_of(cfgs[0])
    for kind, (_what, _unit, better) in MODEL_CRITERIA[model].items():
        expected = [r.stats[kind].expected if r.error is None else None for r in results]
        ranks[kind], ties[kind] = rank(expected, better)
    return Comparison(results, hits, ranks, ties, _notes(cfgs, hits, rules), points, speed_points,
                      time.perf_counter() - start, model)
