"""The one place that decides which of the lumped model's numbers carry a caveat, and its words.

The docs call two groups of the lumped model's numbers not physical or not validated
(docs/racket.md, sections 7 and 8; the README's "Real rackets: validation"):

- **power on the paper formulation** (the power sweet spot, e_A, the rebound speed): its
  stiffness matrix is not symmetric, so the ball's torque on the rod does no consistent work
  and e_A grows toward both ends of the rod (:data:`PAPER_POWER`);
- **the lumped model's sweet spots on a real frame** (a config with a ``racket`` section):
  the vibration spot lies in the throat, 12-14 cm from the frame's node, and e_A is
  0.05-0.12 above the published figures, because the lumped racket has no rigid-body
  rotation (:data:`FRAME_CAVEATS`).

Every writer (terminal tables, JSON, CSV, figures, HTML, the explorer) asks :func:`caveats`
or :func:`quantity_caveat` and shows the text beside the number, or leaves the number out;
:func:`off_strings` flags a sweet spot that lies off the strung face. The frame model
(``model.kind: frame``) has none of these caveats.
"""

from __future__ import annotations

import re

from .racket import FRAME_AT_TIP, face_centre_from_tip

#: The kinds of number a caveat belongs to: the three measures (and their sweet spots).
KINDS = ("vibration", "shock", "power")
#: Power (e_A, rebound speed, the power sweet spot) with the paper formulation.
PAPER_POWER = ("not physical with the paper formulation: the ball's torque on the rod does no consistent work in "
               "equation (3) as printed, so e_A and the rebound speed grow toward the ends of the rod; use "
               "model.formulation: reciprocal for power (docs/racket.md, section 7)")
#: The lumped model's measures on a real frame, by kind.
FRAME_CAVEATS = {
    "vibration": ("not validated on a real frame: the lumped model's vibration sweet spot lies in the throat, "
                  "12-14 cm from the frame's node near the centre of the strings (docs/racket.md, section 8); "
                  "model.kind: frame for a real frame"),
    "shock": ("not validated on a real frame: the lumped racket has no rigid-body rotation (docs/racket.md, "
              "section 8); model.kind: frame for a real frame"),
    "power": ("not validated on a real frame: the lumped model's e_A at the centre of the strings is 0.05-0.12 above "
              "the published figures, its racket having no rigid-body rotation (docs/racket.md, section 8)"),
}
#: Short tags of the texts above, for table cells.
TAGS = {PAPER_POWER: "not physical (paper)", **{text: "not validated on a frame" for text in FRAME_CAVEATS.values()}}
#: The kind of each quantity name the writers use (columns, constraints, bounds, criteria).
QUANTITY_KIND = {
    "vibration": "vibration", "peak_to_peak": "vibration", "min_peak": "vibration", "wide_sweet_spot": "vibration",
    "sweet_spot": "vibration",
    "shock": "shock", "hand_force": "shock", "hand_force_peak": "shock", "hand_force_max": "shock",
    "power": "power", "rebound_speed": "power", "rebound_speed_min": "power", "e_apparent": "power",
    "e_apparent_min": "power",
}


def caveats(cfg) -> dict[str, str]:
    """The caveat of each kind of number of a config (only the kinds that have one).

    Parameters
    ----------
    cfg : Config

    Returns
    -------
    dict
        ``{kind: text}`` for kinds of :data:`KINDS`: ``power`` with the paper formulation
        (:data:`PAPER_POWER`, which says more than the frame's caveat); every kind with a
        racket section on the lumped model (:data:`FRAME_CAVEATS`).
    """
    if getattr(cfg, "kind", "lumped") != "lumped":
        return {}
    out = dict(FRAME_CAVEATS) if cfg.racket is not None else {}
    if cfg.spec.formulation == "paper":
        out["power"] = PAPER_POWER
    return out


#: Patterns of output and constraint names whose kind is in the name (batch columns, solve constraints):
#: ``sweet_spot_window_2_power``, ``robust_1_rebound_speed``, ``shock_sweet_spot_from_tip_cm``, ...
_NAME_KINDS = (
    (re.compile(r"sweet_spot_window_\d+_(vibration|shock|power)"), lambda m: m.group(1)),
    (re.compile(r"robust_\d+_(\w+)"), lambda m: QUANTITY_KIND.get(m.group(1))),
    (re.compile(r"(shock|power)_sweet_spot(_location|_from_tip_cm)?"), lambda m: m.group(1)),
    (re.compile(r"sweet_spot(_location|_from_tip_cm|_baseline|_optimum|_target)?"), lambda m: "vibration"),
    (re.compile(r"(min_peak_to_peak|alpha_(max|min)|t_alpha_(max|min)|width(_level|_baseline|_optimum)?|level"
                r"|interval_(low|high)|clipped_(low|high))"),
     lambda m: "vibration"),
    (re.compile(r"min_hand_force_peak|hand_force(_peak)?"), lambda m: "shock"),
    (re.compile(r"max_rebound_speed|rebound_speed|e_apparent"), lambda m: "power"),
)


def objective_kind(cfg) -> str | None:
    """The kind of number (:data:`KINDS`) a design problem's objective is, or None without a lumped design."""
    design = getattr(cfg, "design", None)
    if design is None:
        return None
    o = design.objective
    if o.name == "robust":
        return QUANTITY_KIND.get(o.robust.quantity)
    if o.name == "place_sweet_spot":
        return o.kind
    return QUANTITY_KIND.get(o.name, "vibration")


def kind_of(name: str, cfg=None) -> str | None:
    """The kind (:data:`KINDS`) of an output or constraint by its name, or None for numbers of no kind.

    Parameters
    ----------
    name : str
        A quantity (:data:`QUANTITY_KIND`), a study output (``power_sweet_spot_from_tip_cm``,
        ``constraint_rebound_speed``, ``objective_optimum``) or a verified constraint
        (``e_apparent``, ``sweet_spot_window_1_shock``, ``robust_2_hand_force_peak``).
        Rigid-body numbers, parameters and the spec sheet (``optimum_k1``, ``spec_balance_cm``,
        ``frequency_mode_1``, ``total_mass``) have none.
    cfg : Config, optional
        For ``objective_*``: the design problem whose objective it is.
    """
    bare = name.removeprefix("constraint_")
    if bare in QUANTITY_KIND:
        return QUANTITY_KIND[bare]
    if bare in ("objective_baseline", "objective_optimum"):
        return None if cfg is None else objective_kind(cfg)
    for pattern, kind in _NAME_KINDS:
        m = pattern.fullmatch(bare)
        if m:
            return kind(m)
    return None


def output_caveats(cfg, outputs) -> dict[str, str]:
    """The caveat of each output of a config that has one: ``{name: text}``.

    Parameters
    ----------
    cfg : Config
    outputs : mapping
        Output name -> value. A sweet spot in cm from the tip (``*sweet_spot_from_tip_cm``) is
        also flagged off the strings (:func:`spot_caveat`).

    Returns
    -------
    dict
        The batch's results.csv carries each as a column ``<name>_caveat`` beside the number.
    """
    out = {}
    for name, value in outputs.items():
        kind = kind_of(name, cfg)
        if kind and name.endswith("sweet_spot_from_tip_cm"):
            text = spot_caveat(cfg, kind, value if isinstance(value, (int, float)) else None)
        else:
            text = caveats(cfg).get(kind or "")
        if text:
            out[name] = text
    return out


def with_caveats(cfg, outputs: dict) -> dict:
    """``outputs`` with a ``<name>_caveat`` entry right after each number that has a caveat."""
    texts = output_caveats(cfg, outputs)
    out = {}
    for name, value in outputs.items():
        out[name] = value
        if name in texts:
            out[f"{name}_caveat"] = texts[name]
    return out


def quantity_caveat(cfg, name: str) -> str | None:
    """The caveat of a quantity by its name (``rebound_speed``, ``e_apparent_min``, ``hand_force_peak``), or None."""
    return caveats(cfg).get(QUANTITY_KIND.get(name, ""))


def tag(text: str | None) -> str:
    """The short tag of a caveat text for a table cell (``""`` without one)."""
    if not text:
        return ""
    return "; ".join(TAGS.get(part) or part.split(":")[0] for part in text.split(" | "))


def string_bed_cm(cfg) -> tuple[float, float] | None:
    """The strung face [cm from the tip] of the config's racket (an oval head), or None without a racket section."""
    if cfg.racket is None:
        return None
    centre = face_centre_from_tip(cfg.racket.head_size_in2)
    return FRAME_AT_TIP * 100, (2 * centre - FRAME_AT_TIP) * 100


def off_strings(cfg, from_tip_cm: float | None) -> str | None:
    """``"off the strings: ..."`` for a point [cm from the tip] outside the strung face; None on it (or no racket)."""
    bed = string_bed_cm(cfg)
    if bed is None or from_tip_cm is None:
        return None
    lo, hi = bed
    if lo <= from_tip_cm <= hi:
        return None
    return (f"off the strings: {from_tip_cm:.1f} cm from the tip, the strung face spans {lo:.1f}-{hi:.1f} cm "
            f"({'in the throat or handle' if from_tip_cm > hi else 'on the frame at the tip'})")


def spot_caveat(cfg, kind: str, from_tip_cm: float | None) -> str | None:
    """Every caveat of one sweet spot: its kind's (:func:`caveats`) and off the strings, joined by ``" | "``."""
    parts = [t for t in (off_strings(cfg, from_tip_cm), caveats(cfg).get(kind)) if t]
    return " | ".join(parts) or None
