"""The three sweet spots in design problems: ``design.objective.kind`` and ``design.constraints.sweet_spot_window``.

``place_sweet_spot`` takes ``kind: vibration | shock | power`` (default vibration) for which
sweet spot goes to p*. ``sweet_spot_window`` is a list of windows ``{kind, p, within}``
[m]: the kind's sweet spot must lie within ``p +- within``. Two windows of different kinds
around the same point keep two sweet spots close: "the shock and vibration sweet spots
within 2 cm of each other, near 0.08 m" is

.. code-block:: yaml

    sweet_spot_window:
      - {kind: shock, p: 0.08, within: 0.01}
      - {kind: vibration, p: 0.08, within: 0.01}

(both spots in [0.07, 0.09] m, so at most 2 cm apart). The power sweet spot needs unilateral
contact (the ball must leave the strings to rebound).
"""

from __future__ import annotations

from typing import Any

from ..errors import ParameterError
from .design import SPOT_KINDS, SpotWindow
from .params import Params
from .spec import ModelSpec
from .yamltree import Tree, choice, number, unknown

#: Most sweet-spot windows of one design problem (each adds impact points to the NLP).
MAX_WINDOWS = 6
#: The keys of a window: kind, p and within [m], or kind, from_tip_cm and within_cm.
WINDOW_KEYS = ("kind", "p", "within", "from_tip_cm", "within_cm")
#: Least part of the rod a window must leave outside it, as a fraction of the rod's length: the
#: points the window's curve is compared with lie there.
MIN_OUTSIDE = 0.1


def spot_kind(tree: Tree, key: str, value: Any, spec: ModelSpec) -> str:
    """A sweet-spot kind (``vibration``, ``shock``, ``power``); power needs unilateral contact."""
    kind = choice(tree, key, value, SPOT_KINDS)
    if kind == "power" and spec.contact != "unilateral":
        raise tree.error(key, "the power sweet spot needs unilateral contact (model.contact: unilateral): "
                         "with linear contact the ball never leaves the strings")
    return kind


def _bench_window(tree: Tree, item: dict, item_key: str, geometry) -> tuple[float, float]:
    """``{from_tip_cm, within_cm}`` of a racket config as (p, within) [m]."""
    if geometry is None:
        raise tree.error(f"{item_key}.from_tip_cm", "cm from the tip need a racket section; give p and within in m")
    cm = number(tree, f"{item_key}.from_tip_cm", item["from_tip_cm"], minimum=0, maximum=geometry.length * 100)
    within = number(tree, f"{item_key}.within_cm", item["within_cm"], positive=True)
    return float(geometry.p_of(geometry.length - cm / 100)), within / 100


def parse_spot_windows(tree: Tree, value: Any, spec: ModelSpec, params: Params,
                       geometry=None) -> tuple[SpotWindow, ...]:
    """``design.constraints.sweet_spot_window``: a list of ``{kind, p, within}`` (m), or with a
    racket (``geometry``) ``{kind, from_tip_cm, within_cm}``."""
    key = "design.constraints.sweet_spot_window"
    if not isinstance(value, list) or not value:
        raise tree.error(key, "give a list of {kind: vibration|shock|power, p: M, within: M}")
    if len(value) > MAX_WINDOWS:
        raise tree.error(key, f"{len(value)} windows: more than the limit {MAX_WINDOWS}")
    lo, hi = params.rod_range
    sweep = tree.data.get("sweep") or {}
    s_lo, s_hi = sweep.get("p_min", lo), sweep.get("p_max", hi)
    windows = []
    for i, item in enumerate(value):
        item_key = f"{key}[{i}]"
        if not isinstance(item, dict):
            raise tree.error(item_key, "give {kind: vibration|shock|power, p: M, within: M}")
        for k in item:
            if k not in WINDOW_KEYS:
                raise tree.error(f"{item_key}.{k}", unknown(k, WINDOW_KEYS))
        if set(item) not in ({"kind", "p", "within"}, {"kind", "from_tip_cm", "within_cm"}):
            raise tree.error(item_key, "needs kind, p and within (m), or kind, from_tip_cm and within_cm")
        kind = spot_kind(tree, f"{item_key}.kind", item["kind"], spec)
        if "from_tip_cm" in item:
            p, within = _bench_window(tree, item, item_key, geometry)
        else:
            p = number(tree, f"{item_key}.p", item["p"])
            within = number(tree, f"{item_key}.within", item["within"], positive=True)
        where = f"{item_key}.from_tip_cm" if "from_tip_cm" in item else f"{item_key}.p"
        try:
            params.check_impact_point(p, "p")
        except ParameterError as exc:
            raise tree.error(where, str(exc).partition(": ")[2]) from None
        outside = max(0.0, (p - within) - lo) + max(0.0, hi - (p + within))
        if outside < MIN_OUTSIDE * (hi - lo):
            raise tree.error(f"{item_key}.within", f"the window [{p - within:g}, {p + within:g}] m leaves "
                             f"{outside:.3g} m of the rod [{lo:g}, {hi:g}] m outside it: at least "
                             f"{MIN_OUTSIDE * (hi - lo):.3g} m are needed to compare with")
        if p + within < float(s_lo) or p - within > float(s_hi):
            raise tree.error(f"{item_key}.p", f"the window [{p - within:g}, {p + within:g}] m lies outside the sweep "
                             f"range [{s_lo:g}, {s_hi:g}] m, where the verification locates the sweet spot")
        windows.append(SpotWindow(kind, p, within))
    return tuple(windows)
