"""What the explorer shows of a frame config (``model.kind: frame``), computed from the analysis layer.

A :class:`FrameExplorerSession` holds the config as loaded (the baseline) and the current one;
its knobs are config values (the string tension, the spec sheet's values, the ball's speed,
the hand) and the impact point in cm from the tip. Every change is validated as the config's
value first (its one-line message, nothing applied, the last good views kept), then the views
are computed: the three measures along the strung face and their sweet spots
(:func:`racketopt.analysis.frame_study.live_sweep`: the 81-point sweep's sweet spots from
about 20 impacts), the node of mode 1 and the centre of percussion, the free and hand-held mode
shapes, the handle's vibration at the chosen point, and the spec sheet's numbers.

What is kept between changes: the frame (built once per sheet and setup:
:func:`~racketopt.analysis.frame_study.frame_of`) with its modes, shapes and spec sheet, so a new
ball speed runs only the impacts and a new impact point only its own.
"""

from __future__ import annotations

import copy
import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..analysis.frame_measures import MEASURES, measures
from ..analysis.frame_outputs import frame_spec
from ..analysis.frame_study import frame_impact, frame_of, live_sweep, strung_face
from ..config import Config, from_dict, load
from ..config.frame_section import HANDS
from ..config.unit_slips import TENSION_RANGE_LB
from ..errors import ConfigError, ParameterError
from ..model.frame.model import crossings
from ..units import KG_PER_LB
from .session import COMPUTE_ERRORS, _cannot, _drop, _set, knob_number

#: The knobs of a frame config: name -> (its config key, label). The spec sheet's are shown where the
#: config gives them (RA or the frame frequency).
FRAME_KNOBS = {
    "tension_lb": ("racket.string_tension_lb", "string tension [lb]"),
    "v0": ("model.params.v0", "ball speed v0 [m/s]"),
    "hand": ("model.frame.hand", "the racket"),
    "mass_g": ("racket.spec.mass_g", "mass [g]"),
    "balance_cm": ("racket.spec.balance_cm", "balance [cm from the butt]"),
    "swingweight_kgcm2": ("racket.spec.swingweight_kgcm2", "swingweight [kg cm²]"),
    "ra": ("racket.spec.ra", "RA stiffness rating [-]"),
    "frequency_hz": ("racket.spec.frequency_hz", "frame frequency [Hz]"),
}
#: Slider ranges of the numeric knobs (typed values beyond them are taken when the config takes them); the
#: tension's is the config's stringing range.
FRAME_RANGES = {"tension_lb": TENSION_RANGE_LB, "v0": (5.0, 50.0)}
#: Points along the frame of the mode-shape view (5 mm apart on a 68.6 cm frame: the nodes marked on it
#: to 0.02 mm, :func:`racketopt.model.frame.model.crossings`).
SHAPE_POINTS = 138
#: Modes shown.
SHOWN_MODES = 3
#: About the samples of the time-history view: every k-th of the run, k = samples // HISTORY_SAMPLES (751 of
#: the default 1501: 8 a period of the 6th mode at 3 kHz; the browser has less to apply per update).
HISTORY_SAMPLES = 600


#: The contact phase's integrator of the explorer's runs, unless the config names one: an update runs a
#: handful of impacts (12 for a ball speed, 1 for a point), where CVODES mapped over both cores is
#: faster than the collocation, whose numpy steps cost about the same for 1 impact as for 12 (1 impact:
#: 8 against 39 ms; 12: 46 against 53; 81: 330 against 110). The two agree within 2e-7 (docs/frame.md,
#: section 4): the curves are the same to the eye.
LIVE_CONTACT = "cvodes"


def live_contact(cfg: Config) -> Config:
    """``cfg`` with :data:`LIVE_CONTACT` as its ``model.frame.contact``, unless it names one itself."""
    frame = ((cfg.raw.get("model") or {}).get("frame")) or {}
    if "contact" in frame:
        return cfg
    raw = copy.deepcopy(cfg.raw)
    raw.setdefault("model", {})
    raw["model"]["frame"] = {**frame, "contact": LIVE_CONTACT}
    return from_dict(raw, source=cfg.source, name=cfg.name)


@dataclass(frozen=True)
class FrameViews:
    """Everything the frame explorer draws for one design (positions in cm from the tip).

    Attributes
    ----------
    from_tip_cm : ndarray
        The impact points run [cm from the tip], descending toward the throat.
    vibration, shock, e_apparent : ndarray
        Their measures: handle vibration RMS [m/s], initial shock at the hand [m/s²], e_A [-]
        (nan where the ball had not left by the window's end).
    spots : dict
        ``{vibration|shock|power: (cm from the tip, value)}``.
    node_cm, percussion_cm : float
        The free frame's mode-1 node in the head and the rigid racket's centre of percussion for
        the hand [cm from the tip].
    point_cm : float
        The chosen impact point [cm from the tip].
    t_ms, handle_vibration, contact_force : ndarray
        The impact there: time [ms], the handle's bending velocity at the hand [m/s], the
        contact force [N] (every k-th sample: :data:`HISTORY_SAMPLES`).
    shape_cm : ndarray
        Positions of the mode shapes [cm from the tip].
    free_shapes, held_shapes : ndarray
        ``(modes, points)``, each normalised to 1 at its largest (held: None for a free racket).
    free_hz, held_hz : ndarray
        Their frequencies [Hz] (held: None for a free racket).
    free_nodes, held_nodes : list of ndarray
        Each mode's nodes [cm from the tip].
    numbers : dict
        Key numbers by label: (value, unit).
    compute_ms : float
        How long the views took [ms].
    exact : bool
        Whether the sweet spots are the 81-point sweep's (False: the first pass's, until :meth:`FrameExplorerSession.refine`).
    """

    from_tip_cm: np.ndarray
    vibration: np.ndarray
    shock: np.ndarray
    e_apparent: np.ndarray
    spots: dict
    node_cm: float
    percussion_cm: float
    point_cm: float
    t_ms: np.ndarray
    handle_vibration: np.ndarray
    contact_force: np.ndarray
    shape_cm: np.ndarray
    free_shapes: np.ndarray
    free_hz: np.ndarray
    free_nodes: list
    held_shapes: np.ndarray | None
    held_hz: np.ndarray | None
    held_nodes: list | None
    numbers: dict = field(default_factory=dict)
    compute_ms: float = 0.0
    exact: bool = True


class FrameExplorerSession:
    """The baseline frame config and the design being explored.

    Parameters
    ----------
    cfg : Config
        A ``model.kind: frame`` config.
    workdir : str or Path, optional
        The working folder (kept for the page's messages; the frame explorer saves nothing).
    """

    kind = "frame"

    def __init__(self, cfg: Config, workdir: str | Path | None = None):
        cfg = live_contact(cfg)
        self.baseline = self.current = cfg
        self.workdir = Path(workdir or Path.cwd()).resolve()
        model = frame_of(cfg)
        #: The chosen impact point [cm from the tip]: the centre of the strings.
        self.point_cm = float((model.sheet.length - model.sheet.face_centre) * 100)
        self._frame_cache: tuple | None = None
        self._sweep_cache: tuple | None = None
        #: With ``progressive`` a change computes the first pass of the sweep only (its curves, the sweet
        #: spots of its samples) and :meth:`refine` completes it: the page draws the first at once.
        self.progressive = False
        self.baseline_views = self.current_views = self.views(cfg)

    @classmethod
    def from_path(cls, path: str | Path, workdir: str | Path | None = None) -> "FrameExplorerSession":
        """A session of a frame config file."""
        return cls(load(path), workdir)

    # ------------------------------------------------------------------- knobs

    def knobs(self) -> dict:
        """The current value of every knob the config has (the spec sheet's where it gives them)."""
        cfg = self.current
        sheet = (cfg.raw.get("racket") or {}).get("spec") or {}
        out = {"tension_lb": cfg.racket.spec.tension_lb, "v0": cfg.params.v0, "hand": cfg.frame.hand}
        out.update({k: getattr(cfg.racket.spec, k) for k in FRAME_KNOBS if k in sheet})
        return out

    def face_cm(self) -> tuple[float, float]:
        """The strung face [cm from the tip]: (its top, its bottom)."""
        lo, hi = strung_face(self.current)
        length = self.current.racket.geometry.length
        return (length - hi) * 100, (length - lo) * 100

    def set_knob(self, name: str, value) -> tuple[bool, str]:
        """Set a knob of :data:`FRAME_KNOBS` to ``value``, validated as its config key.

        Returns
        -------
        (bool, str)
            Whether the design changed, and the one-line message when it did not.
        """
        if name not in FRAME_KNOBS:
            return False, f"{name}: not a knob of a frame config ({', '.join(FRAME_KNOBS)})"
        key = FRAME_KNOBS[name][0]
        if name == "hand":
            if not isinstance(value, str):
                return False, f"{key}: give one of {', '.join(HANDS)} (got {value!r})"
        else:
            if name not in self.knobs():
                return False, f"{key}: the config's spec sheet does not give it"
            try:
                value = knob_number(key, value)
            except ConfigError as exc:
                return False, f"{exc.key}: {exc.message}"
        return self.change({key: value})

    def change(self, changes: dict) -> tuple[bool, str]:
        """Apply dotted-key changes to the config (None removes a key) if they validate and compute."""
        raw = copy.deepcopy(self.current.raw)
        for key, value in changes.items():
            if value is None:
                _drop(raw, key)
            else:
                _set(raw, key, value)
        try:
            cfg = from_dict(raw, source=self.baseline.source, name=self.baseline.name)
            if cfg.kind != "frame":
                return False, "model.kind: the frame explorer shows a frame config (start it on a lumped one)"
            views = self.views(cfg)
        except (ConfigError, ParameterError) as exc:
            return False, str(exc).replace(f"{self.baseline.source}: ", "")
        except COMPUTE_ERRORS as exc:
            return False, _cannot(exc)
        self.current, self.current_views = cfg, views
        return True, ""

    def choose_point(self, cm) -> tuple[bool, str]:
        """Choose the impact point of the time history [cm from the tip], on the strung face."""
        try:
            cm = knob_number("impact point [cm from the tip]", cm)
        except ConfigError as exc:
            return False, f"{exc.key}: {exc.message}"
        top, bottom = self.face_cm()
        if not top <= cm <= bottom:
            return False, (f"impact point: {cm:g} cm from the tip is off the strings (they lie {top:.1f} to "
                           f"{bottom:.1f} cm from the tip)")
        before, self.point_cm = self.point_cm, float(cm)
        try:
            self.current_views = self.views(self.current)
        except COMPUTE_ERRORS as exc:
            self.point_cm = before
            return False, _cannot(exc)
        return True, ""

    def reset(self) -> None:
        """Back to the baseline config (the impact point stays)."""
        self.current = self.baseline
        self.current_views = self.views(self.baseline)

    # ------------------------------------------------------------------- views

    def _frame_views(self, model) -> dict:
        """What depends on the frame alone (its modes and spec sheet), kept while only v0, the point or the
        tension change (a restrung frame keeps its modes, :func:`racketopt.model.frame.model.restrung`)."""
        if self._frame_cache is not None and self._frame_cache[0] is model.modes:
            return self._frame_cache[1]
        length = model.sheet.length
        x = np.linspace(0.0, length, SHAPE_POINTS)
        count = min(SHOWN_MODES, len(model.modes.frequencies_hz))
        free = model.modes.at(x)[:, 2:2 + count].T
        out = {"shape_cm": (length - x) * 100, "free_shapes": free / np.abs(free).max(axis=1, keepdims=True),
               "free_hz": np.asarray(model.modes.frequencies_hz[:count]),
               "free_nodes": [(length - crossings(x, w)) * 100 for w in free],
               "held_shapes": None, "held_hz": None, "held_nodes": None, "spec": None}
        if model.grip is not None:
            shapes, nodes = model.held_mode_shapes(x, count)
            out.update(held_shapes=shapes, held_hz=model.held_modes()[0][:count],
                       held_nodes=[(length - n) * 100 for n in nodes])
        self._frame_cache = (model.modes, out)
        return out

    def _sweep(self, cfg: Config, model, from_butt: float):
        """The live sweep at the config's v0 and the runs at the point; a new point alone runs only its impact."""
        v0 = cfg.params.v0
        cached = self._sweep_cache
        if cached is not None and cached[0] is model and cached[1] == v0:
            sweep, runs = cached[2], cached[3]
            if runs.positions[0] != from_butt:
                runs, _ = frame_impact(cfg, from_butt, v0)
                self._sweep_cache = (model, v0, sweep, runs)
            return sweep, runs
        sweep, runs = live_sweep(model, strung_face(cfg), v0, extra=[from_butt], refine=not self.progressive)
        self._sweep_cache = (model, v0, sweep, runs)
        return sweep, runs

    def refine(self) -> bool:
        """Complete the current views' sweep where it is the first pass alone; whether anything changed.

        The sweet spots become the 81-point sweep's (:func:`~racketopt.analysis.frame_study.live_sweep`
        goes on from the points run). A failure keeps the first pass's views (False).
        """
        cached = self._sweep_cache
        if cached is None or cached[2].exact or cached[0] is not frame_of(self.current) \
                or cached[1] != self.current.params.v0:
            return False
        model, v0, sweep, runs = cached
        t0 = time.perf_counter()
        try:
            full, _ = live_sweep(model, strung_face(self.current), v0, start=sweep)
        except COMPUTE_ERRORS:
            return False
        self._sweep_cache = (model, v0, full, runs)
        views = self.views(self.current)
        self.current_views = dataclasses.replace(views, compute_ms=(time.perf_counter() - t0) * 1e3)
        return True

    def views(self, cfg: Config) -> FrameViews:
        """Compute every view of a frame config at the chosen impact point."""
        t0 = time.perf_counter()
        model = frame_of(cfg)
        length = model.sheet.length
        top, bottom = strung_face(cfg)
        from_butt = float(np.clip(length - self.point_cm / 100, top, bottom))
        frame = self._frame_views(model)
        if frame["spec"] is None:
            frame["spec"] = frame_spec(cfg, with_spots=False)
        sweep, runs = self._sweep(cfg, model, from_butt)
        m, at = sweep.measures, measures(runs)
        spots = {name: ((length - x) * 100, value) for name, (x, value) in sweep.spots.items()}
        numbers = self._numbers(cfg, frame["spec"], spots, at)
        out = {k: v for k, v in frame.items() if k != "spec"}
        every = max(1, runs.t.size // HISTORY_SAMPLES)
        return FrameViews(sweep.from_tip(m.positions), m.vibration, m.shock, m.e_apparent, spots,
                          float(sweep.from_tip(sweep.node)), float(sweep.from_tip(sweep.percussion_centre)),
                          (length - from_butt) * 100, runs.t[::every] * 1e3,
                          runs.outputs["handle_vibration"][0, ::every], runs.outputs["contact_force"][0, ::every],
                          **out, numbers=numbers,
                          compute_ms=(time.perf_counter() - t0) * 1e3, exact=sweep.exact)

    @staticmethod
    def _numbers(cfg: Config, spec: dict, spots: dict, at) -> dict:
        """The key numbers: sweet spots, the impact at the point, the spec sheet of the frame."""
        out = {f"{name} sweet spot": (spots[name][0], "cm from the tip") for name in MEASURES}
        out["node of mode 1 (free)"] = (spec["node_from_tip_cm"], "cm from the tip")
        out["centre of percussion (hand)"] = (spec["percussion_centre_hand_from_tip_cm"], "cm from the tip")
        out["handle vibration at the point"] = (float(at.vibration[0]), "m/s")
        out["shock at the point"] = (float(at.shock[0]), "m/s²")
        if at.released[0]:
            out["e_A at the point"] = (float(at.e_apparent[0]), "-")
            out["contact time at the point"] = (float(at.contact_time[0]) * 1e3, "ms")
        out["mass"] = (spec["mass_g"], "g")
        out["balance"] = (spec["balance_cm"], "cm from the butt")
        out["swingweight"] = (spec["swingweight_kgcm2"], "kg cm²")
        out["RA (simulated test)"] = (spec["ra"], "rating")
        out["first frequency, free"] = (spec["frequencies_hz"][0], "Hz")
        if spec["frequencies_hand_held_hz"]:
            out["first frequency, hand-held"] = (spec["frequencies_hand_held_hz"][0], "Hz")
        out["string tension"] = (cfg.racket.spec.tension_lb, "lb")
        out["string tension, in kg"] = (cfg.racket.spec.tension_lb * KG_PER_LB, "kg")
        out["ball speed"] = (cfg.params.v0, "m/s")
        return out

    # ------------------------------------------------------------------- outputs

    def number_rows(self) -> list[tuple[str, float, float, str]]:
        """(label, baseline, current, unit) of every key number."""
        base, cur = self.baseline_views.numbers, self.current_views.numbers
        return [(k, base.get(k, (float("nan"), ""))[0], v, unit) for k, (v, unit) in cur.items()]

    def number_caveats(self) -> dict[str, str]:
        """Caveats of the key numbers (:mod:`racketopt.config.caveats`: none on the frame model today)."""
        from ..config.caveats import caveats

        notes = caveats(self.current)
        kinds = {"vibration sweet spot": "vibration", "shock sweet spot": "shock", "power sweet spot": "power",
                 "e_A at the point": "power"}
        return {label: notes[kind] for label, kind in kinds.items() if kind in notes}
