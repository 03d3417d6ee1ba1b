"""What the explorer shows, computed from the lower layers (no web framework here).

An :class:`ExplorerSession` holds the config as loaded (the baseline, kept on screen) and the
current design: a set of changes to the config's plain data (dotted keys). Every change is
validated by the configuration layer first; an invalid one is reported as its one-line
message and the last good views stay. The views of a design (:class:`Views`) are computed in
one place: the sweet-spot curve, alpha(t) and its spectrum at a chosen impact point, the
modes with their shapes along the rod, and the key numbers (with the spec sheet when the
config places the model on a racket).
"""

from __future__ import annotations

import copy
import dataclasses
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from ..analysis.contact import contact_summary, impact_peak_to_peak
from ..analysis.modal import free_racket_frequencies, modes
from ..analysis.spectra import spectrum
from ..analysis.sweetspots import three_sweet_spots
from ..config import Config, from_dict, load, loads
from ..config.caveats import caveats
from ..config.customise import (LEAD_PREFIX, MAX_LEAD_G, TENSION, lead_positions, params_of_design,
                                variable_baseline)
from ..config.derived import config_text, derived_config
from ..config.params import PARAM_NAMES
from ..config.racket import default_geometry, mass_properties
from ..config.settings import SimSettings
from ..config.unit_slips import TENSION_RANGE_LB
from ..config.yamltree import Tree, number
from ..errors import BadInput, ConfigError, IntegrationError, ParameterError, printable
from ..io.files import NAME_MAX, write_text
from ..simulation.impacts import simulate
from ..units import DESCRIPTIONS, KG_PER_LB, PARAMETERS, frequency_label

#: Highest frequency of the spectrum view [Hz] (the model's modes lie below it).
SPECTRUM_MAX_HZ = 600.0
#: About the samples of the alpha(t) view: every k-th of the run, k = samples // ALPHA_SAMPLES (601 of the
#: default 3001; a 640-px figure shows the same line, and the browser has less to apply per move).
#: The spectrum uses every sample.
ALPHA_SAMPLES = 600

#: Slider ranges of the model parameters [their SI unit]: wide enough for real frames and the paper's racket.
RANGES: dict[str, tuple[float, float]] = {
    "m1": (0.02, 0.1), "m2": (0.03, 0.5), "m3": (0.03, 0.6), "I": (0.001, 0.08), "k1": (5e3, 2.5e5),
    "k2": (2e4, 1.5e6), "k3": (5e3, 5e5), "c": (0.0, 100.0), "l1": (0.08, 0.3), "l2": (0.08, 0.3),
    "v0": (5.0, 60.0)}
#: Slider range of a lead knob [g] (typed values up to the config's most lead at one position are taken;
#: the tension's slider spans the config's stringing range, :data:`racketopt.config.unit_slips.TENSION_RANGE_LB`).
LEAD_RANGE_G = (0.0, 20.0)
#: What a saved config may be called.
SAVE_SUFFIXES = (".yaml", ".yml")
#: What a design's computation may raise besides a bad config: the values are beyond what the model
#: can compute (an overflow, a nan, an array too large for memory). Each is a message beside the knob.
COMPUTE_ERRORS = (IntegrationError, ArithmeticError, ValueError, MemoryError)


def _cannot(exc: BaseException) -> str:
    """The one-line message of a design that cannot be computed."""
    if isinstance(exc, IntegrationError):
        return f"this design cannot be simulated: {exc}"
    if isinstance(exc, MemoryError):
        return ("this design cannot be simulated: it needs more memory than there is (its stiffnesses or masses "
                "are far from a racket's)")
    return f"this design cannot be simulated: its values are beyond what the model can compute ({exc})"


@dataclass(frozen=True)
class Views:
    """Everything the explorer draws for one design (SI units unless named).

    Attributes
    ----------
    p, peak_to_peak : ndarray
        The sweet-spot curve [m], [rad/s^2].
    sweet_spot, min_peak_to_peak, width : float
        Its minimum [m], [rad/s^2] and width [m].
    axis, axis_label : ndarray, str
        The curve's x values as shown (cm from the tip with a racket, else p in m).
    spot_on_axis : float
        The sweet spot on that axis.
    impact_point : float
        The point of the alpha(t) view [m].
    t_ms, alpha : ndarray
        alpha(t) at the impact point [ms], [rad/s^2].
    frequency, amplitude : ndarray
        Its spectrum [Hz], [rad/s^2].
    mode_hz : ndarray
        Undamped natural frequencies, ball on the strings [Hz].
    rod, shapes : ndarray
        Rod positions [m] and the mode shapes' displacement ``x2 + r theta`` along it (normalised).
    numbers : dict
        Key numbers by label: (value, unit).
    compute_ms : float
        How long the views took to compute [ms].
    shock, power : ndarray or None
        Peak hand force [N] and rebound speed [m/s] along the curve's points (power only with
        unilateral contact and the reciprocal formulation, where it is physical).
    shock_spot, power_spot : float or None
        Their sweet spots on the shown axis.
    """

    p: np.ndarray
    peak_to_peak: np.ndarray
    sweet_spot: float
    min_peak_to_peak: float
    width: float
    axis: np.ndarray
    axis_label: str
    spot_on_axis: float
    impact_point: float
    t_ms: np.ndarray
    alpha: np.ndarray
    frequency: np.ndarray
    amplitude: np.ndarray
    mode_hz: np.ndarray
    rod: np.ndarray
    shapes: np.ndarray
    numbers: dict = field(default_factory=dict)
    compute_ms: float = 0.0
    shock: np.ndarray | None = None
    power: np.ndarray | None = None
    shock_spot: float | None = None
    power_spot: float | None = None


def _set(raw: dict, dotted: str, value) -> None:
    node = raw
    parts = dotted.split(".")
    for part in parts[:-1]:
        child = node.get(part)
        if not isinstance(child, dict):
            child = node[part] = {}
        node = child
    node[parts[-1]] = value


def _drop(raw: dict, dotted: str) -> None:
    node = raw
    parts = dotted.split(".")
    for part in parts[:-1]:
        node = node.get(part)
        if not isinstance(node, dict):
            return
    node.pop(parts[-1], None)


class ExplorerSession:
    """The baseline config and the design being explored.

    Parameters
    ----------
    cfg : Config
        The config as loaded (its design problem, if any, can be solved in the background).
    """

    kind = "lumped"

    def __init__(self, cfg: Config, workdir: str | Path | None = None):
        self.baseline = cfg
        #: The working folder: relative save paths lie in it; bare file names go to ``results/<name>/``.
        self.workdir = Path(workdir or Path.cwd()).resolve()
        self.current = cfg
        #: Lead [g] by ``lead_g.<position>`` and the tension [lb] on top of the current config.
        self.custom: dict[str, float] = {}
        self.impact_point = float(cfg.p if cfg.design is None or cfg.design.objective.p is None
                                  else cfg.design.objective.p)
        self.baseline_views = self.views(cfg)
        self.current_views = self.baseline_views

    @classmethod
    def from_path(cls, path: str | Path | None, workdir: str | Path | None = None) -> "ExplorerSession":
        """A session of a config file (None: the paper's racket), saving in ``workdir`` (default: here)."""
        return cls(load(path) if path else from_dict({"name": "paper_racket"}), workdir)

    # ------------------------------------------------------------------- changes

    def knobs(self) -> dict[str, float]:
        """Current value of every model parameter [SI], before lead and tension."""
        return self.current.params.as_dict()

    def customisation_knobs(self) -> dict[str, float]:
        """Lead [g] at every position and the tension [lb] of the current design (racket configs only)."""
        if self.current.racket is None:
            return {}
        out = {LEAD_PREFIX + n: self.custom.get(LEAD_PREFIX + n, 0.0) for n in lead_positions(self.current.racket)}
        out[TENSION] = self.custom.get(TENSION, variable_baseline(self.current, TENSION))
        return out

    def effective(self, cfg: Config | None = None) -> Config:
        """The config with the lead and the tension applied to its lumped parameters."""
        cfg = cfg or self.current
        if not self.custom or cfg.racket is None:
            return cfg
        key = (id(cfg), tuple(sorted(self.custom.items())))
        cached = getattr(self, "_effective_cache", None)
        if cached is None or cached[0] != key:  # the same object while only the impact point moves
            self._effective_cache = (key, dataclasses.replace(cfg, params=params_of_design(cfg, self.custom)))
        return self._effective_cache[1]

    def _custom_value(self, name: str, value) -> tuple[float | None, str]:
        """A lead [g] or tension [lb] value checked as a config's number (None and the message if not)."""
        if self.current.racket is None:
            return None, "lead and tension need a racket section (the frame's geometry and strings)"
        if name not in self.customisation_knobs():
            return None, f"{name}: not a lead position or the tension"
        try:
            value = knob_number(name, value)
        except ConfigError as exc:
            return None, exc.message if not exc.key else f"{exc.key}: {exc.message}"
        lo, hi = TENSION_RANGE_LB if name == TENSION else (0.0, MAX_LEAD_G)  # the config's own ranges
        if not lo <= value <= hi:
            unit = "lb" if name == TENSION else "g"
            return None, f"{name}: must be {lo:g} to {hi:g} {unit} (got {value:g})"
        return value, ""

    def set_custom(self, name: str, value) -> tuple[bool, str]:
        """Set the lead [g] at a position (``lead_g.<position>``) or the tension [lb] (validated)."""
        value, message = self._custom_value(name, value)
        if value is None:
            return False, message
        before = self.custom
        self.custom = {**self.custom, name: value}
        try:
            views = self.views(self.effective())
        except ParameterError as exc:
            self.custom = before
            return False, f"{name}: this much lead leaves the model without a valid racket ({exc})"
        except COMPUTE_ERRORS as exc:
            self.custom = before
            return False, _cannot(exc)
        self.current_views = views
        return True, ""

    def change(self, changes: dict) -> tuple[bool, str]:
        """Apply dotted-key changes (``model.params.k1: 5e4``; None removes a key) if they validate.

        Returns
        -------
        (bool, str)
            Whether the design changed, and the one-line message when it did not.
        """
        raw = copy.deepcopy(self.current.raw)
        for key, value in changes.items():
            if value is None:
                _drop(raw, key)
            else:
                _set(raw, key, value)
        try:
            cfg = from_dict(raw, source=self.baseline.source, name=self.baseline.name)
            views = self.views(self.effective(cfg))
        except (ConfigError, ParameterError) as exc:
            return False, str(exc).replace(f"{self.baseline.source}: ", "")
        except COMPUTE_ERRORS as exc:
            return False, _cannot(exc)
        self.current, self.current_views = cfg, views
        return True, ""

    def set_parameter(self, name: str, value) -> tuple[bool, str]:
        """Change one model parameter [SI] (validated)."""
        if name not in PARAM_NAMES:
            return False, f"{name}: not a model parameter"
        try:
            value = knob_number(f"model.params.{name}", value)
        except ConfigError as exc:
            return False, f"{exc.key}: {exc.message}"
        return self.change({f"model.params.{name}": value})

    def choose_point(self, p: float) -> tuple[bool, str]:
        """Choose the impact point of the alpha(t) view [m] (clipped to the rod; a number, finite)."""
        try:
            p = knob_number("impact point", p)
        except ConfigError as exc:
            return False, f"{exc.key}: {exc.message}"
        lo, hi = self.current.params.rod_range
        before, self.impact_point = self.impact_point, float(min(max(p, lo), hi))
        try:
            self.current_views = self.views(self.effective())
        except COMPUTE_ERRORS as exc:
            self.impact_point = before
            return False, _cannot(exc)
        return True, ""

    def reset(self) -> None:
        """Back to the baseline design (no lead, the baseline tension)."""
        self.current, self.current_views, self.custom = self.baseline, self.baseline_views, {}

    def load_design(self, values: dict[str, float]) -> tuple[bool, str]:
        """Load design-variable values (e.g. an optimum: parameters, lead, tension) into the current design."""
        if not isinstance(values, dict):
            return False, f"a design is a mapping of values by name (got {type(values).__name__})"
        lumped = {k: v for k, v in values.items() if not (str(k).startswith(LEAD_PREFIX) or k == TENSION)}
        unknown = [k for k in lumped if k not in PARAM_NAMES]
        if unknown:
            return False, f"{unknown[0]}: not a model parameter, a lead position or the tension"
        try:
            lumped = {k: knob_number(f"model.params.{k}", v) for k, v in lumped.items()}
        except ConfigError as exc:
            return False, f"{exc.key}: {exc.message}"
        custom = {}
        for k in values:
            if k not in lumped:
                custom[k], message = self._custom_value(k, values[k])
                if custom[k] is None:
                    return False, message
        before = self.custom
        self.custom = {**self.custom, **custom}
        ok, message = self.change({f"model.params.{k}": v for k, v in lumped.items()})
        if not ok:
            self.custom = before
        return ok, message

    # ------------------------------------------------------------------- views

    def axis_of(self, cfg: Config, p):
        """Impact points as shown: cm from the tip with a racket section, else p [m]."""
        if cfg.racket is None:
            return np.asarray(p, dtype=float), "impact point p from G [m]"
        return np.asarray(cfg.racket.geometry.from_tip(p)) * 100, "impact point [cm from the tip]"

    def _curves(self, cfg: Config):
        """The sweet-spot curves of a design (vibration and shock from one run; power where it is
        physical), kept while only the impact point changes."""
        cached = getattr(self, "_curve_cache", None)
        if cached is None or cached[0] is not cfg:
            kinds = ("shock", "power") if power_shown(cfg) else ("shock",)
            # the shock and power sweet spots at the curve's grid points: no integration beyond the curves
            self._curve_cache = (cfg, three_sweet_spots(cfg, settings=views_settings(cfg), kinds=kinds,
                                                        refine_others=False))
        return self._curve_cache[1]

    def views(self, cfg: Config) -> Views:
        """Compute every view of a design (one sweep, one impact, modes, key numbers)."""
        t0 = time.perf_counter()
        spots = self._curves(cfg)
        curve = spots.vibration
        lo, hi = cfg.params.rod_range
        point = float(min(max(self.impact_point, lo), hi))
        imp = simulate(cfg.params, point, cfg.spec, views_settings(cfg))
        sp = spectrum(imp.t, imp.alpha)
        m = modes(cfg.params, point, cfg.spec)
        rod = np.linspace(lo, hi, 41)
        shapes = np.array([np.real(s[1] + rod * s[2]) for s in m.shapes])
        if shapes.size:
            shapes = shapes / np.maximum(np.abs(shapes).max(axis=1, keepdims=True), 1e-300)
        axis, label = self.axis_of(cfg, curve.p)
        spot_axis = float(self.axis_of(cfg, [curve.sweet_spot])[0][0])
        numbers = {
            "sweet spot": (spot_axis, "cm from the tip" if cfg.racket else "m"),
            "least first peak-to-peak": (curve.min_peak_to_peak, "rad/s²"),
            "sweet-spot width": (curve.width * (100 if cfg.racket else 1), "cm" if cfg.racket else "m"),
            "peak-to-peak at the chosen point": (float(impact_peak_to_peak(imp).value), "rad/s²"),
            frequency_label("ball"): (float(m.frequencies_hz[0]) if m.n_modes else float("nan"), "Hz"),
        }
        for which, hand in (("free", False), ("hand", True)):
            free = free_racket_frequencies(cfg.params, cfg.spec, hand=hand)
            if free.size:
                numbers[frequency_label(which)] = (float(free[0]), "Hz")
        contact = contact_summary(imp)
        if contact is not None and contact.e_apparent is not None and power_shown(cfg):  # paper: not physical
            numbers["e_A at the chosen point"] = (contact.e_apparent, "-")
            numbers["contact time"] = (contact.contact_time * 1e3, "ms")
        geometry = cfg.racket.geometry if cfg.racket else default_geometry(cfg.params, cfg.spec.formulation)
        mp = mass_properties(cfg.params, geometry)
        numbers["mass"] = (mp.mass * 1000, "g")
        numbers["balance"] = (mp.balance * 100, "cm from the butt")
        numbers["swingweight"] = (mp.inertia_about(0.1) * 1e4, "kg cm²")
        if cfg.racket is not None:
            numbers["lead added"] = (sum(v for k, v in self.custom.items() if k.startswith(LEAD_PREFIX)), "g")
            numbers["string tension"] = (variable_baseline(cfg, TENSION), "lb")
            numbers["string tension, in kg"] = (variable_baseline(cfg, TENSION) * KG_PER_LB, "kg")
        keep = sp.frequency <= SPECTRUM_MAX_HZ
        every = max(1, imp.t.size // ALPHA_SAMPLES)

        def on_axis(spot):
            return None if spot is None else float(self.axis_of(cfg, [spot])[0][0])

        shock, power = spots.shock, spots.power
        shown = (curve.peak_to_peak, imp.alpha, sp.amplitude, shock.values,
                 [v for k, (v, _u) in numbers.items() if k != frequency_label("ball")])
        if not all(np.isfinite(np.asarray(a, dtype=float)).all() for a in shown):
            raise IntegrationError("", "the design's numbers overflow (nan or infinity): bring its values "
                                   "(model.params) to physical ones")
        return Views(curve.p, curve.peak_to_peak, curve.sweet_spot, curve.min_peak_to_peak, curve.width, axis,
                     label, spot_axis, point, imp.t[::every] * 1e3, imp.alpha[::every], sp.frequency[keep],
                     sp.amplitude[keep],
                     np.asarray(m.frequencies_hz), rod, shapes, numbers, (time.perf_counter() - t0) * 1e3,
                     shock.values, None if power is None else power.values, on_axis(shock.spot),
                     None if power is None else on_axis(power.spot))

    # ------------------------------------------------------------------- outputs

    def number_caveats(self) -> dict[str, str]:
        """Per key number its caveat (:mod:`racketopt.config.caveats`): the sweet spot and its width on a real
        frame, e_A there (with the paper formulation e_A is not shown at all); numbers without one left out."""
        kinds = {"sweet spot": "vibration", "sweet-spot width": "vibration", "e_A at the chosen point": "power"}
        notes = caveats(self.current)
        return {label: notes[kind] for label, kind in kinds.items()
                if kind in notes and label in self.current_views.numbers}

    def number_rows(self) -> list[tuple[str, float, float, str]]:
        """(label, baseline, current, unit) of every key number."""
        base, cur = self.baseline_views.numbers, self.current_views.numbers
        return [(k, base.get(k, (float("nan"), ""))[0], v, unit) for k, (v, unit) in cur.items()]

    def config_text(self) -> str:
        """The current design as a config file (YAML) that every command accepts.

        With lead or a changed tension it is the customised racket (lumped parameters with the
        lead and tension in them, the frame's geometry spelled out, as ``solve`` writes
        ``customised.yaml``).
        """
        if self.custom:
            eff = self.effective()
            lead = {k[len(LEAD_PREFIX):]: v for k, v in self.custom.items() if k.startswith(LEAD_PREFIX) and v}
            tension = self.custom.get(TENSION)
            what = ", ".join(f"{v:g} g at {k}" for k, v in lead.items()) or "no lead"
            data = derived_config(self.current, eff.params, tension, f"{self.baseline.name}_explored",
                                  f"{self.baseline.name} explored: {what}"
                                  + (f", strung at {tension:g} lb" if tension else ""))
            steps = [f"  {v:g} g at {k}" for k, v in lead.items()] + ([f"  strung at {tension:g} lb"] if tension else [])
            return config_text(data, [f"saved by racketopt explore from {self.baseline.source}, with:", *steps])
        raw = copy.deepcopy(self.current.raw)
        raw.setdefault("model", {})["params"] = {
            **(raw.get("model", {}).get("params") or {}),
            **{k: v for k, v in self.current.params.as_dict().items()
               if not (self.current.racket and self.current.racket.spec)}}
        header = f"# saved by racketopt explore from {self.baseline.source}\n"
        return header + yaml.safe_dump(raw, sort_keys=False)

    def save_path(self, path: str | Path, overwrite: bool = False) -> Path:
        """Where :meth:`save` writes ``path``: checked, nothing written.

        A bare file name goes to ``results/<name>/`` of the working folder (made if missing); a
        relative or absolute path must lie in the working folder (``..`` or a link may not leave it:
        /dev/null.yaml, ~/.bashrc.yaml are refused) and its folder must exist, except under
        ``results/``, where folders are made. The name ends in
        ``.yaml`` or ``.yml``; an existing file is replaced only with ``overwrite``.

        Raises
        ------
        BadInput
            One line saying what is wrong.
        """
        text = str(path).strip()
        if not text:
            raise BadInput("give a file name (e.g. explored.yaml)")
        given = Path(text)
        if given.suffix.lower() not in SAVE_SUFFIXES:
            raise BadInput(f"{text}: a config's name ends in .yaml or .yml")
        if given.parent == Path("."):
            given = Path("results") / self.baseline.name / given
        try:
            return self._checked_target(text, given, overwrite)
        except OSError as exc:  # a name the file system refuses (too long, ...)
            raise BadInput(f"{printable(text)}: cannot be written: {exc.strerror or exc}") from None
        except UnicodeEncodeError:
            raise BadInput(f"{printable(text)}: is not UTF-8 text: give a name in UTF-8") from None

    def _checked_target(self, text: str, given: Path, overwrite: bool) -> Path:
        """The resolved file of :meth:`save_path` (see there); OSError where the file system refuses it."""
        text.encode("utf-8")
        if any(len(os.fsencode(part)) > NAME_MAX for part in given.parts):
            raise BadInput(f"{printable(text)[:80]}: a name longer than {NAME_MAX} bytes: the file system takes no more")
        target = (given if given.is_absolute() else self.workdir / given).resolve()
        if self.workdir not in target.parents:
            raise BadInput(f"{text}: lies outside the working folder {self.workdir}: give a path inside it")
        results = self.workdir / "results"
        if not target.parent.is_dir() and results not in target.parents:
            raise BadInput(f"{text}: the folder {target.parent} does not exist (only folders under {results} are "
                           "made)")
        if target.is_dir():
            raise BadInput(f"{text}: is a folder")
        if target.exists() and not overwrite:
            started = Path(self.baseline.source).resolve() == target
            raise BadInput(f"{text}: exists" + (" (the config the explorer was started with: its comments would "
                           "be lost)" if started else "") + ": tick 'overwrite' to replace it, or give another name")
        return target

    def save(self, path: str | Path, overwrite: bool = False) -> Path:
        """Write the current design as a config at :meth:`save_path` (``overwrite``: replace an
        existing file); it is loaded back (validated) before it is kept."""
        target = self.save_path(path, overwrite)
        text = self.config_text()
        loads(text, str(target))
        try:
            return write_text(target, text)
        except OSError as exc:
            raise BadInput(f"{path}: cannot be written: {exc.strerror or exc}") from None

    def curves_csv(self) -> str:
        """The current and baseline sweet-spot curves as CSV text."""
        cur, base = self.current_views, self.baseline_views
        lines = ["p_m,axis,peak_to_peak_current,peak_to_peak_baseline"]
        base_at = np.interp(cur.p, base.p, base.peak_to_peak, left=np.nan, right=np.nan)
        for p, a, v, b in zip(cur.p, cur.axis, cur.peak_to_peak, base_at):
            lines.append(f"{p:.6g},{a:.6g},{v:.8g},{'' if np.isnan(b) else format(b, '.8g')}")
        return "\n".join(lines) + "\n"


def knob_number(key: str, value) -> float:
    """A knob's value checked as a config's number (:func:`racketopt.config.yamltree.number`: numeric
    text accepted, finite), or a :class:`ConfigError` at ``key``."""
    return float(number(Tree({}, {}, "explorer"), key, value))


def views_settings(cfg: Config) -> SimSettings:
    """The config's simulation settings with the exact integrator: the explorer's curves and impacts
    are the exact solution of the (piecewise-linear) model, the same numbers as CVODES' to its
    tolerances; it halved the explorer's compute per move here (an 81-point curve alone: 26 ms
    against CVODES' 33 ms, benchmarks/bench_sweep.py)."""
    return dataclasses.replace(cfg.settings, integrator="exact")


def power_shown(cfg: Config) -> bool:
    """Whether the explorer shows the power curve: unilateral contact and the reciprocal formulation
    (the paper formulation's rebound speeds are not physical)."""
    return cfg.spec.contact == "unilateral" and cfg.spec.formulation == "reciprocal"


def parameter_label(name: str) -> str:
    """"k1 [N/m], strings and ball" for a knob: the name, its unit and a short meaning."""
    short = DESCRIPTIONS[name].split(" (")[0]
    short = short if len(short) <= 34 else short[:33] + "…"
    return f"{name} [{PARAMETERS[name]}], {short}"
