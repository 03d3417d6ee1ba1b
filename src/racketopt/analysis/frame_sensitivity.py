"""Sensitivities of a frame's answers to the bench's knobs, by central differences on rebuilt frames.

The answers (:data:`ANSWERS`): the three sweet spots [cm from the tip], the free frame's first
bending frequency f1 [Hz] and its node, e_A at the centre of the strings, the worst handle
vibration over the design's zone [m/s] (a config with a ``design`` section), and the rigid
racket's mass, balance and swingweight. The knobs (:func:`knobs`), in bench units: the
stringing tension [lb], the RA [point], the swingweight [kg cm², at the same mass and balance]
and a gram of lead at each named place of the racket (``12_oclock``, ``3_9_oclock``, ... as
:func:`racketopt.config.customise.lead_positions` names them, the config's own places too).

**How.** Each knob changes one number of the frame's spec sheet, the others held (the RA
among them: a sheet given by its frame frequency is held at the RA its frame reads), and the
frame is built again from the sheet (:func:`racketopt.model.frame.model.build_frame`): the
density refitted, the stiffness refitted to the RA, the bed at the new tension. Lead is added
to the frame of the sheet, as a customiser adds it. The derivative is a difference of rebuilt
frames: central ``(f(+h) - f(-h)) / 2h`` for the tension, the RA and the swingweight; for lead,
which can only be added, the one-sided second-order ``(-3 f(0) + 4 f(h) - f(2h)) / 2h``. Both
are computed with the step :data:`STEPS` h and with h/2: the reported derivative is the h/2
one, its truncation error estimated as ``|D(h) - D(h/2)| / 3`` (both are second order).

**The sweet spots of a rebuilt frame.** A sweep's sweet spot is the vertex of the parabola
through its extreme sample and two neighbours (0.4 cm apart): good to a fraction of the grid,
but a function of the design that jumps as the extreme sample changes. The derivative needs a
location that is smooth in the design, so each spot is located on a fixed local stencil
around the baseline's:

- **vibration** (a smooth minimum: the RMS is the root of a sum of squares, each mode's share
  linear in the impact point near the node): the least-squares parabola through the squared
  RMS at 5 points 0.2 cm apart;
- **power** (a smooth, flat maximum of e_A): the least-squares parabola through 5 points
  0.4 cm apart;
- **shock** (a kink: the peak of |a| over the contact switches from one peak of the pivot's
  acceleration to another where it is least): on 17 points 0.05 cm apart around the baseline's
  kink, the crossing of the two branches, each the line through the two samples beside the
  least one (lines through samples further out miss the curved branch: 10 % on the derivative).

A stencil estimate that leaves its stencil (the step moved the spot too far) gives no
derivative and says so. A spot at the end of the strung face is no extremum and gets none.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..config.customise import lead_positions
from ..config.schema import Config
from ..errors import IntegrationError, ParameterError
from ..model.frame.model import FrameModel, FrameSheet, build_frame
from ..simulation.frame_runs import run_frame
from .frame_measures import measures
from .frame_study import FrameSweep, frame_of, strung_face, sweep_model

#: The answers: name -> (what it is, unit).
ANSWERS = {
    "vibration_spot_from_tip_cm": ("vibration sweet spot (least handle vibration)", "cm from the tip"),
    "shock_spot_from_tip_cm": ("shock sweet spot (least initial shock at the hand)", "cm from the tip"),
    "power_spot_from_tip_cm": ("power sweet spot (largest e_A)", "cm from the tip"),
    "frequency_free_hz": ("first bending frequency of the free frame f1", "Hz"),
    "node_from_tip_cm": ("node of mode 1 in the head", "cm from the tip"),
    "e_apparent_centre": ("e_A at the centre of the strings", "-"),
    "worst_vibration_m_s": ("worst handle vibration (RMS) over the design's zone", "m/s"),
    "mass_g": ("mass", "g"),
    "balance_cm": ("balance", "cm from the butt"),
    "swingweight_kgcm2": ("swingweight (axis 10 cm from the butt)", "kg cm^2"),
}
#: The larger step h of each kind of knob, in its bench unit (the derivative is the h/2 one).
STEPS = {"string_tension_lb": 2.0, "ra": 2.0, "swingweight_kgcm2": 2.0, "lead": 1.0}
#: Stencil spacing [cm] of each sweet spot's local location (module notes).
STENCIL_CM = {"vibration": 0.2, "shock": 0.05, "power": 0.4}
#: Relative size of a difference that is the rebuilt frames' rounding (a derivative below it is 0).
ROUNDING = 1e-11
#: The columns of sensitivity.csv for a frame (those of the lumped report's that fit, then the frame's own).
FRAME_ROW_COLUMNS = ("design", "quantity", "unit", "value", "parameter", "parameter_unit", "derivative",
                     "derivative_step_h", "step_h", "truncation_error", "note")


@dataclass(frozen=True)
class Knob:
    """One knob of the bench.

    Attributes
    ----------
    name : str
        ``string_tension_lb``, ``ra``, ``swingweight_kgcm2`` or ``lead_g.<place>``.
    label : str
        In words.
    unit : str
        Its bench unit (the derivatives are per one of it).
    step : float
        The larger step h [unit].
    one_sided : bool
        Lead: only added (one-sided second-order difference).
    from_butt : float or None
        Lead: where it sits [m from the butt].
    """

    name: str
    label: str
    unit: str
    step: float
    one_sided: bool = False
    from_butt: float | None = None


def knobs(cfg: Config) -> list[Knob]:
    """The knobs of a frame config: tension, RA, swingweight, and a gram of lead at each named place."""
    out = [Knob("string_tension_lb", "string tension", "lb", STEPS["string_tension_lb"]),
           Knob("ra", "RA (frame stiffness, simulated test)", "RA point", STEPS["ra"]),
           Knob("swingweight_kgcm2", "swingweight at the same mass and balance", "kg cm^2",
                STEPS["swingweight_kgcm2"])]
    length = cfg.racket.geometry.length
    for name, pos in lead_positions(cfg.racket).items():
        out.append(Knob(f"lead_g.{name}", f"lead {pos.label} ({(length - pos.from_butt) * 100:.1f} cm from the tip)",
                        "g", STEPS["lead"], True, pos.from_butt))
    return out


def knob_sheet(sheet: FrameSheet, knob: Knob, amount: float) -> FrameSheet:
    """The spec sheet with ``amount`` [the knob's unit] more of one knob (a sheet given by its RA)."""
    if knob.name == "string_tension_lb":
        return replace(sheet, tension_lb=sheet.tension_lb + amount)
    if knob.name == "ra":
        return replace(sheet, ra=sheet.ra + amount)
    if knob.name == "swingweight_kgcm2":
        return replace(sheet, swingweight=sheet.swingweight + amount / 1e4)
    return replace(sheet, lead=tuple(sheet.lead) + ((amount / 1e3, knob.from_butt),))


def held_sheet(model: FrameModel) -> FrameSheet:
    """The sheet a frame is rebuilt from: its own mass, balance and swingweight, its RA held (not its frequency).

    Lead already on the frame stays as its point masses (the sheet is of the racket without it).
    """
    return replace(model.sheet, frequency_hz=None, ra=float(model.ra()))


# ------------------------------------------------------------------ the answers of one frame

@dataclass(frozen=True)
class Plan:
    """Where every frame of one view is simulated (fixed, so that the answers are smooth in the knobs).

    Attributes
    ----------
    v0 : float
        Ball speed [m/s].
    stencils : dict
        ``{vibration|shock|power: positions [m from the butt]}`` (the clipped spots have none).
    centre : float
        The centre of the strings [m from the butt].
    zone : ndarray or None
        The design's zone points [m from the butt].
    """

    v0: float
    stencils: dict
    centre: float
    zone: np.ndarray | None

    def positions(self) -> np.ndarray:
        """Every impact point of one evaluation, in order: stencils, centre, zone."""
        parts = [self.stencils[k] for k in ("vibration", "shock", "power") if k in self.stencils]
        parts.append(np.array([self.centre]))
        if self.zone is not None:
            parts.append(self.zone)
        return np.concatenate(parts)


def _parabola_vertex(x, y, largest: bool) -> float | None:
    """The vertex of the least-squares parabola through the samples (None when it has the wrong curvature or
    lies outside them)."""
    a, b, _ = np.polyfit(x, y, 2)
    if (a >= 0 if largest else a <= 0) or not np.all(np.isfinite([a, b])):
        return None
    v = -b / (2 * a)
    return float(v) if x.min() <= v <= x.max() else None


def _kink(x, y) -> float | None:
    """The kink of a V sampled at ``x``: the crossing of the line through the two samples before the least and
    that through the two after it (None if the least is too near an end, or the lines make no V between its
    neighbours)."""
    i = int(np.argmin(y))
    if not 2 <= i <= len(x) - 3:
        return None
    s1 = (y[i - 1] - y[i - 2]) / (x[i - 1] - x[i - 2])
    s2 = (y[i + 2] - y[i + 1]) / (x[i + 2] - x[i + 1])
    if not s1 * s2 < 0:
        return None
    v = (y[i + 1] - y[i - 2] + s1 * x[i - 2] - s2 * x[i + 1]) / (s1 - s2)
    return float(v) if min(x[i - 1], x[i + 1]) <= v <= max(x[i - 1], x[i + 1]) else None


def answers(model: FrameModel, plan: Plan, threads: int = 2) -> dict:
    """Every answer of one frame [bench units], None where it is not defined (see the module notes).

    Raises
    ------
    IntegrationError
        When an impact cannot be integrated.
    """
    m = measures(run_frame(model, plan.positions(), plan.v0, threads))
    length = model.sheet.length
    out, i = {}, 0
    for kind in ("vibration", "shock", "power"):
        key = f"{kind}_spot_from_tip_cm"
        xs = plan.stencils.get(kind)
        if xs is None:
            out[key] = None
            continue
        y = m.of(kind)[i:i + len(xs)]
        i += len(xs)
        if kind == "shock":
            at = _kink(xs, y)
        else:
            at = _parabola_vertex(xs, y ** 2 if kind == "vibration" else y, kind == "power")
        out[key] = None if at is None else (length - at) * 100
    e_a = float(m.e_apparent[i])
    out["e_apparent_centre"] = e_a if np.isfinite(e_a) else None
    i += 1
    if plan.zone is not None:
        out["worst_vibration_m_s"] = float(np.max(m.vibration[i:]))
    p = model.mass_properties()
    out.update({"frequency_free_hz": float(model.modes.frequencies_hz[0]),
                "node_from_tip_cm": model.node_from_tip() * 100, "mass_g": p["mass"] * 1e3,
                "balance_cm": p["balance"] * 100, "swingweight_kgcm2": p["swingweight"] * 1e4})
    return out


def _stencils(model: FrameModel, sweep: FrameSweep, face: tuple[float, float], threads: int) -> tuple[dict, list]:
    """The local stencil of each sweet spot around the sweep's (module notes), and notes on the clipped ones."""
    stencils, notes = {}, []
    for kind in ("vibration", "shock", "power"):
        x = sweep.spots[kind][0]
        d = STENCIL_CM[kind] / 100
        if min(x - face[0], face[1] - x) < 1e-9:
            notes.append(f"the {kind} sweet spot lies at the end of the strung face: no extremum, no derivative")
            continue
        if kind != "shock":
            stencils[kind] = x + d * np.arange(-2, 3)
            continue
        scan = x + 0.1 / 100 * np.arange(-6, 7)           # the sweep's parabola misses a kink by up to 0.2 cm
        at = _kink(scan, measures(run_frame(model, scan, sweep.v0, threads)).shock)
        if at is None:
            notes.append("the shock sweet spot's kink could not be found within 0.4 cm of the sweep's: no derivative")
            continue
        stencils[kind] = at + d * np.arange(-8, 9)
    return stencils, notes


# ------------------------------------------------------------------ the derivatives

@dataclass(frozen=True)
class Derivative:
    """d(answer)/d(knob) [answer's unit per knob's unit] and its check by halving the step.

    Attributes
    ----------
    answer, knob : str
    value : float or None
        The derivative with the step h/2 (None where it is not defined: ``note`` says why).
    coarse : float or None
        The derivative with the step h.
    error : float or None
        The estimated truncation error ``|coarse - value| / 3``.
    note : str or None
    """

    answer: str
    knob: str
    value: float | None
    coarse: float | None
    error: float | None
    note: str | None = None


def _difference(f: dict, h: float, one_sided: bool, answer: str):
    """The difference quotient of the step ``h`` from the evaluations ``f`` (amount -> answers)."""
    if one_sided:
        vals = [f[a].get(answer) for a in (0.0, h, 2 * h)]
        return None if None in vals else (-3 * vals[0] + 4 * vals[1] - vals[2]) / (2 * h)
    vals = [f[a].get(answer) for a in (-h, h)]
    return None if None in vals else (vals[1] - vals[0]) / (2 * h)


def _amounts(knob: Knob) -> tuple[float, ...]:
    h = knob.step
    return (h / 2, h, 2 * h) if knob.one_sided else (-h, -h / 2, h / 2, h)


@dataclass
class FrameSensitivities:
    """The answers of one frame and their derivatives with respect to every knob.

    Attributes
    ----------
    label : str
        ``baseline`` or ``optimum``.
    model : FrameModel
    sweep : FrameSweep
        The frame's sweep (its sweet spots are the values shown).
    values : dict
        Answer -> value [bench units] (the sweet spots the sweep's; None where not defined).
    located : dict
        Answer -> the baseline's stencil location of each sweet spot [cm from the tip] (what is differentiated).
    knobs : list of Knob
    derivatives : list of Derivative
    notes : list of str
    seconds : float
        Wall time of the computation.
    """

    label: str
    model: FrameModel
    sweep: FrameSweep
    values: dict
    located: dict
    knobs: list
    derivatives: list = field(default_factory=list)
    notes: list = field(default_factory=list)
    seconds: float = 0.0

    def get(self, answer: str, knob: str) -> Derivative:
        """The derivative of one answer by one knob."""
        for d in self.derivatives:
            if d.answer == answer and d.knob == knob:
                return d
        raise KeyError((answer, knob))

    @property
    def answer_names(self) -> list[str]:
        """The answers this frame has (the worst vibration only with a design's zone)."""
        return [a for a in ANSWERS if a in self.values]


def zone_points(cfg: Config, length: float) -> np.ndarray | None:
    """The design's zone points [m from the butt] (None without a design section)."""
    d = cfg.frame_design
    if d is None:
        return None
    a, b = d.zone_from_tip_cm
    tip = np.array([0.5 * (a + b)]) if d.points == 1 else np.linspace(a, b, d.points)
    return length - tip / 100


def frame_sensitivities(cfg: Config, model: FrameModel | None = None, label: str = "baseline", threads: int = 2,
                        log=None) -> FrameSensitivities:
    """Every answer of a frame and its derivative by every knob (module notes).

    Parameters
    ----------
    cfg : Config
        A frame config (its setup, ball speed, racket, design zone).
    model : FrameModel, optional
        The frame (default: the config's); an optimum is rebuilt from its own spec sheet and region factors.
    label : str
        ``baseline`` or ``optimum``.
    threads : int
    log : callable, optional
        Progress messages.

    Raises
    ------
    IntegrationError
        When an impact of the frame itself cannot be integrated (a rebuilt frame's failure is a note).
    """
    log = log or (lambda *a: None)
    start = time.perf_counter()
    model = frame_of(cfg) if model is None else model
    setup = replace(model.setup, stiffness_factors=tuple(model.shape.region_factors))
    face = strung_face(cfg)
    v0 = cfg.params.v0
    sweep = sweep_model(model, face, v0, threads=threads)
    stencils, notes = _stencils(model, sweep, face, threads)
    plan = Plan(v0, stencils, model.sheet.face_centre, zone_points(cfg, model.sheet.length))
    base = answers(model, plan, threads)
    values = dict(base)
    for kind in ("vibration", "shock", "power"):
        values[f"{kind}_spot_from_tip_cm"] = float(sweep.from_tip(sweep.spots[kind][0]))
    located = {k: v for k, v in base.items() if k.endswith("_spot_from_tip_cm") and v is not None}
    view = FrameSensitivities(label, model, sweep, values, located, knobs(cfg), notes=notes)
    sheet = held_sheet(model)
    rebuilt = build_frame(sheet, setup, model.ball)
    drift = abs(rebuilt.modes.frequencies_hz[0] / model.modes.frequencies_hz[0] - 1)
    if drift > 1e-6:
        view.notes.append(f"the frame rebuilt from its own spec sheet differs from it (f1 by {drift:.1e}): the "
                          "derivatives are those of the rebuilt frame")
    for knob in view.knobs:
        log(f"{label}: {knob.name}")
        evaluations, failure = {0.0: base}, None
        for amount in _amounts(knob):
            try:
                evaluations[amount] = answers(build_frame(knob_sheet(sheet, knob, amount), setup, model.ball), plan,
                                              threads)
            except (ParameterError, IntegrationError) as exc:
                failure = f"the frame with {amount:+g} {knob.unit} could not be built or simulated: {exc}"
                break
        for answer in view.answer_names:
            view.derivatives.append(_derivative(evaluations, knob, answer, failure))
    view.seconds = time.perf_counter() - start
    return view


def _derivative(evaluations: dict, knob: Knob, answer: str, failure: str | None) -> Derivative:
    """One derivative and its truncation error, or why there is none."""
    if failure is not None:
        return Derivative(answer, knob.name, None, None, None, failure)
    h = knob.step
    fine, coarse = (_difference(evaluations, s, knob.one_sided, answer) for s in (h / 2, h))
    if fine is None or coarse is None:
        why = ("the ball did not leave the strings within the window" if answer == "e_apparent_centre" else
               "not located on its stencil (at the end of the face, or the step moved it beyond its stencil)")
        return Derivative(answer, knob.name, None, None, None, why)
    scale = ROUNDING * max(1.0, abs(evaluations[0.0].get(answer) or 0.0)) / h   # a difference of rounding is none
    fine, coarse = (0.0 if abs(d) < scale else float(d) for d in (fine, coarse))
    return Derivative(answer, knob.name, fine, coarse, abs(coarse - fine) / 3)
