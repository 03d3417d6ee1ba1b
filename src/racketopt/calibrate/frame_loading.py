"""Reading a frame measurement file (``model.kind: frame``), with errors that name file, line and key.

The file has the lumped fit's sections (``name``, ``description``, ``model``, ``fit``,
``measurements``, ``template``) in bench units::

    model:
      kind: frame
      frame: {hand: free, elements: 24}     # model.frame keys over the template's
    template: ../rackets/babolat_pure_drive_2021.yaml   # the racket (a spec-sheet config)
    fit:
      parameters:
        stiffness_scale: {lower: 0.3, upper: 3}
        damping_ratio: [0.001, 0.05]
    measurements:
      frequencies: [{value: 132, sigma: 3, mode: 1, hand: free}]
      contact_time: [{value: 3.8, sigma: 0.3, v0: 20, from_tip_cm: 17}]     # ms

Every check is made here, before any work (the template's frame is built, a few ms, because
a sheet no frame can have is refused only by building it).
"""

from __future__ import annotations

from pathlib import Path

from ..analysis.frame_study import frame_of, strung_face
from ..config import ConfigError, ParameterError, load as load_config
from ..config.frame_section import FRAME_V0, HANDS, REGIONS
from ..config.limits import MAX_MEASUREMENTS, MAX_STARTS
from ..config.racket import face_centre_from_tip
from ..config.yamltree import Tree, choice, number
from .frame_measurements import (FRAME_FITTABLE, FRAME_IMPACTS, FRAME_KINDS, FrameFitSettings, FrameMeasurement,
                                 FrameMeasurementSet)
from .loading import _check_keys, _items, _label, _path, _sigma
from .measurements import FitParameter
from ..model.frame.hand import GRIP_END

_MODEL = ("kind", "frame")
_FIT = ("parameters", "starts", "seed", "tol", "max_iter", "rtol", "atol", "diff_step")
_ITEM = {"frequencies": ("value", "sigma", "mode", "hand", "label"),
         "decay_time": ("value", "sigma", "mode", "hand", "label"),
         **{k: ("value", "sigma", "v0", "from_tip_cm", "hand", "label") for k in FRAME_IMPACTS}}
_LUMPED_ONLY = {"time_series": "the frame fit takes no signal records yet (frequencies, decay_time, contact_time, "
                               "rebound_speed, e_apparent)",
                "total_mass": "the frame's mass is its spec sheet's (the template's racket.spec), exactly: not fitted"}


def _within(tree: Tree, key: str, value, low: float, high: float, what: str, unit: str) -> float:
    """A number within [low, high], else one line saying the model's range."""
    x = float(number(tree, key, value))
    if not low <= x <= high:
        raise tree.error(key, f"{what} from {low:g} to {high:g}{'' if unit == '-' else ' ' + unit} (got {x:g})")
    return x


def _template(tree: Tree, base_dir: Path, frame_keys: dict):
    """The template config on the frame model, the file's ``model.frame`` keys over its own."""
    value = tree.data.get("template")
    if value is None:
        raise tree.error("template", "is required with model.kind: frame: the config of the racket whose frame is "
                         "fitted (a racket section with its spec sheet)")
    if not isinstance(value, str) or not value.strip():
        raise tree.error("template", "give the path of a config (relative to the measurement file)")
    path = _path(tree, "template", value, base_dir)
    template = load_config(path)  # its own errors name the template file
    if template.racket is None or template.racket.spec is None:
        raise tree.error("template", f"{path.name} gives no racket spec sheet (racket.spec): the frame model needs one")
    own = (template.raw.get("model") or {}).get("frame") or {}
    try:
        cfg = template.with_changes({"model.kind": "frame", "model.frame": {**own, **frame_keys}})
    except ConfigError as exc:
        key = exc.key if exc.key.startswith("model.frame") and exc.key.rpartition(".")[2] in frame_keys \
            else "template"
        raise tree.error(key, exc.message if key != "template" else f"{exc.key}: {exc.message}") from None
    if strung_face(cfg)[0] < GRIP_END:
        raise tree.error("template", f"racket.head_size_in2: a {cfg.racket.head_size_in2:g} in^2 head reaches below "
                         f"the hand, {GRIP_END * 100:g} cm from the butt")
    try:
        frame_of(cfg)
    except ParameterError as exc:
        raise tree.error("template", f"no frame has this spec sheet: {exc}") from None
    return cfg, str(path)


def _parameters(tree: Tree, fit: dict, cfg, held: bool) -> tuple[FitParameter, ...]:
    raw = fit.get("parameters")
    if not isinstance(raw, dict) or not raw:
        raise tree.error("fit.parameters", "give a mapping {name: {lower, upper, start}} of the frame's parameters "
                         f"({', '.join(FRAME_FITTABLE)})")
    setup = cfg.frame
    starts = {"stiffness_scale": 1.0, **{f"stiffness_{r}": setup.stiffness_factors[i] for i, r in enumerate(REGIONS)},
              "damping_ratio": setup.damping_ratio, "hand_stiffness": setup.hand_stiffness,
              "hand_damping": setup.hand_damping}
    out = []
    for name, value in raw.items():
        key = f"fit.parameters.{name}"
        if name not in FRAME_FITTABLE:
            raise tree.error(key, f"is not a frame parameter (fittable: {', '.join(FRAME_FITTABLE)})")
        if name.startswith("hand_") and not held:
            raise tree.error(key, "no measurement is of the hand-held frame (hand: held): the hand has no effect")
        if isinstance(value, list):
            if len(value) != 2:
                raise tree.error(key, "give [lower, upper] or {lower, upper, start}")
            value = {"lower": value[0], "upper": value[1]}
        if not isinstance(value, dict):
            raise tree.error(key, "give {lower, upper, start}")
        _check_keys(tree, key, value, ("lower", "upper", "start", "scale"), ("lower", "upper"))
        unit, (low, high) = FRAME_FITTABLE[name]
        lower, upper = (_within(tree, f"{key}.{end}", value[end], low, high, f"the frame model takes {name}",
                                unit) for end in ("lower", "upper"))
        if not lower < upper:
            raise tree.error(f"{key}.lower", f"lower bound {lower:g} is not below upper bound {upper:g}")
        scale = choice(tree, f"{key}.scale", value.get("scale", "log" if lower > 0 else "linear"), ("log", "linear"))
        if scale == "log" and lower <= 0:
            raise tree.error(f"{key}.scale", "log scaling needs a positive lower bound")
        if "start" in value:
            start = float(number(tree, f"{key}.start", value["start"]))
            if not lower <= start <= upper:
                raise tree.error(f"{key}.start", f"start {start:g} is outside [{lower:g}, {upper:g}]")
        else:
            start = min(max(starts[name], lower), upper)
        out.append(FitParameter(name, lower, upper, start, scale == "log"))
    return tuple(out)


def _settings(tree: Tree, fit: dict) -> FrameFitSettings:
    d = FrameFitSettings()
    return FrameFitSettings(
        starts=int(number(tree, "fit.starts", fit.get("starts", d.starts), integer=True, minimum=1,
                          maximum=MAX_STARTS)),
        seed=int(number(tree, "fit.seed", fit.get("seed", d.seed), integer=True, minimum=0, maximum=2**32 - 1)),
        tol=float(number(tree, "fit.tol", fit.get("tol", d.tol), positive=True, maximum=1e-2)),
        max_iter=int(number(tree, "fit.max_iter", fit.get("max_iter", d.max_iter), integer=True, minimum=1,
                            maximum=1000)),
        rtol=float(number(tree, "fit.rtol", fit.get("rtol", d.rtol), minimum=1e-13, maximum=1e-5)),
        atol=float(number(tree, "fit.atol", fit.get("atol", d.atol), minimum=1e-16, maximum=1e-6)),
        diff_step=float(number(tree, "fit.diff_step", fit.get("diff_step", d.diff_step), minimum=1e-6,
                               maximum=0.1)))


def _measurement(tree: Tree, kind: str, key: str, item: dict, index: int, cfg) -> FrameMeasurement:
    _check_keys(tree, key, item, _ITEM[kind], ("value", "sigma"))
    unit, (low, high) = FRAME_KINDS[kind]
    value = float(number(tree, f"{key}.value", item["value"], positive=True))
    if not low <= value <= high:
        hint = {"contact_time": " (contact times are in ms: 3.8, not 0.0038)",
                "decay_time": " (decay times are in ms)"}.get(kind, "")
        raise tree.error(f"{key}.value", f"{value:g} {unit} is outside {low:g}-{high:g} {unit}{hint}")
    sigma = _sigma(tree, key, item, value)
    hand = choice(tree, f"{key}.hand", item.get("hand", cfg.frame.hand), HANDS)
    what = {"frequencies": "frequency", "decay_time": "decay time", "e_apparent": "e_A"}.get(
        kind, kind.replace("_", " "))
    if kind in ("frequencies", "decay_time"):
        mode = int(number(tree, f"{key}.mode", item.get("mode", 1), integer=True, minimum=1))
        if mode > cfg.frame.bending_modes:
            raise tree.error(f"{key}.mode", f"the frame keeps {cfg.frame.bending_modes} bending modes "
                             "(model.frame.bending_modes)")
        label = _label(tree, key, item, f"{what} of mode {mode}, {hand} ({value:g} {unit})")
        return FrameMeasurement(kind, label, key, value, sigma, hand, mode=mode)
    if "v0" not in item:
        raise tree.error(key, "needs v0 (the ball's speed against the stationary frame, m/s)")
    v0 = _within(tree, f"{key}.v0", item["v0"], *FRAME_V0, "the frame model takes ball speeds", "m/s")
    length = cfg.racket.geometry.length * 100
    from_tip = float(number(tree, f"{key}.from_tip_cm", item.get(
        "from_tip_cm", round(face_centre_from_tip(cfg.racket.head_size_in2) * 100, 3)), non_negative=True))
    low_x, high_x = strung_face(cfg)
    top, bottom = length - high_x * 100, length - low_x * 100
    if not top - 1e-9 <= from_tip <= bottom + 1e-9:
        raise tree.error(f"{key}.from_tip_cm", f"{from_tip:g} cm from the tip is off the strung face ({top:.1f} to "
                         f"{bottom:.1f} cm from the tip)")
    shown = f"{value:g}" if unit == "-" else f"{value:g} {unit}"
    label = _label(tree, key, item, f"{what} {index + 1}, {v0:g} m/s at {from_tip:.1f} cm ({shown})")
    return FrameMeasurement(kind, label, key, value, sigma, hand, v0=v0, from_tip_cm=from_tip)


def _measurements(tree: Tree, cfg) -> tuple[FrameMeasurement, ...]:
    meas = tree.data.get("measurements")
    if not isinstance(meas, dict) or not meas:
        raise tree.error("measurements", "give at least one measurement (" + ", ".join(FRAME_KINDS) + ")")
    for k in meas:
        if k in _LUMPED_ONLY:
            raise tree.error(f"measurements.{k}", _LUMPED_ONLY[k])
    _check_keys(tree, "measurements", meas, tuple(FRAME_KINDS))
    count = sum(len(v) if isinstance(v, list) else 1 for v in meas.values() if v is not None)
    if count > MAX_MEASUREMENTS:
        raise tree.error("measurements", f"{count:,} measurements: more than the limit {MAX_MEASUREMENTS:,}")
    out = []
    for kind in FRAME_KINDS:
        for i, (key, item) in enumerate(_items(tree, meas, f"measurements.{kind}")):
            out.append(_measurement(tree, kind, key, item, i, cfg))
    if not out:
        raise tree.error("measurements", "give at least one measurement (" + ", ".join(FRAME_KINDS) + ")")
    seen: dict = {}
    for m in out:
        if m.mode is not None:
            ident = (m.kind, m.mode, m.hand)
            if ident in seen:
                raise tree.error(f"{m.key}.mode", f"mode {m.mode} ({m.hand}) is given twice (also {seen[ident]})")
            seen[ident] = m.key
    labels = [m.label for m in out]
    for m in out:
        if labels.count(m.label) > 1:
            raise tree.error(f"{m.key}.label", f"label {m.label!r} is used twice")
    return tuple(out)


def frame_measurements(tree: Tree, base_dir: Path, name: str, description: str) -> FrameMeasurementSet:
    """The :class:`FrameMeasurementSet` of a parsed file whose ``model.kind`` is ``frame``.

    Raises
    ------
    ConfigError
        On any problem, with file, line and key.
    """
    model = tree.data["model"]
    for k in model:
        if k not in _MODEL:
            raise tree.error(f"model.{k}", "belongs to the lumped model's fit; the frame fit's model section takes "
                             "kind and frame (the racket is the template's)")
    frame_keys = model.get("frame") or {}
    if not isinstance(frame_keys, dict):
        raise tree.error("model.frame", "must be a mapping of model.frame keys")
    cfg, template_path = _template(tree, base_dir, frame_keys)
    fit = tree.data.get("fit")
    if not isinstance(fit, dict):
        raise tree.error("fit", "is required (fit.parameters: the frame's parameters to fit)")
    _check_keys(tree, "fit", fit, _FIT)
    settings = _settings(tree, fit)
    measurements = _measurements(tree, cfg)
    parameters = _parameters(tree, fit, cfg, any(m.hand == "held" for m in measurements))
    return FrameMeasurementSet(name, description, tree.source, cfg, template_path, parameters, measurements,
                               settings, tree.data)
