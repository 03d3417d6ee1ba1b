"""What ``racketopt pareto`` prints and writes of a computed front: front.csv, front.json, front.png, designs.png.

A front of two objectives (one swept bound) and of three (a second swept bound,
``pareto.levels``) are written alike; the three-objective files carry the second bound, its
verified quantity and its slopes beside the first's. The fronts are computed by
:mod:`racketopt.fronts`; nothing here computes (the command, :mod:`racketopt.cli.pareto_command`,
computes and then writes).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..config.caveats import caveats, quantity_caveat, tag
from ..config.design import bound_sense
from ..io.files import write_csv, write_json
from ..io.record import provenance
from ..units import unit_of
from ..fronts.ends import ANCHOR_MARGIN
from ..fronts.points import Front


def _num(x):
    return None if x is None or not np.isfinite(x) else float(x)


def _quantity_column(bound: str, quantity: str) -> str:
    """The column of a bounded quantity: its name, or ``verified_<name>`` where the bound has the same name."""
    return f"verified_{quantity}" if quantity == bound else quantity


def front_rows(front: Front) -> tuple[list[str], list[list]]:
    """Columns and rows of front.csv: the bounds, the objectives, slopes, flags and every variable."""
    names = [v.name for v in front.cfg.design.variables]
    qa = _quantity_column(front.bound, front.quantity)
    rows = []
    if front.level_bound is None:
        columns = [front.bound, "objective", qa, "slope_multiplier", "slope_finite_difference", "status",
                   "dominated", "knee", "iterations", *names, "message"]
        for p in front.points:
            rows.append([p.bound, _num(p.objective), _num(p.quantity), _num(p.slope), _num(p.slope_fd), p.status,
                         p.dominated, p.knee, p.iterations, *[p.values.get(n) for n in names], p.message])
        return columns, rows
    a, b = front.bound, front.level_bound
    qb = _quantity_column(b, front.level_quantity)
    columns = [a, b, "objective", qa, qb, f"slope_multiplier_{a}", f"slope_multiplier_{b}",
               f"slope_finite_difference_{a}", f"slope_finite_difference_{b}", "status", "dominated", "knee",
               "iterations", *names, "message"]
    for p in front.points:
        rows.append([p.bound, p.level, _num(p.objective), _num(p.quantity), _num(p.level_quantity), _num(p.slope),
                     _num(p.level_slope), _num(p.slope_fd), _num(p.level_slope_fd), p.status, p.dominated, p.knee,
                     p.iterations, *[p.values.get(n) for n in names], p.message])
    return columns, rows


METHOD = ("epsilon-constraint on the design problem's bound, warm-started from the neighbour, each point verified as "
          "solve verifies; slope = -multiplier of the bound (envelope theorem)")
METHOD_ENDS = ("epsilon-constraint on the design problem's bound, solved from its ends: a multi-start at pareto.from "
               "whose distinct local optima seed the far end{anchor}; the points between {spacing}; each point "
               "verified as solve verifies; slope = -multiplier of the bound (envelope theorem)")
METHOD_GRID = ("epsilon-constraint on a grid of two bounds of the design problem: per level of the second bound, "
               "chains of warm starts along the first from its two ends, each chain's first point warm-started from "
               "the neighbouring level's; every point verified as solve verifies; slopes = -multipliers of the two "
               "bounds (envelope theorem); dominance in the three objectives, each in its own sense; knee = the "
               "verified non-dominated point nearest the utopia point, every objective scaled to [0, 1]")


def objective_kind(objective) -> str:
    """The measure a design objective is made of (``vibration``, ``shock`` or ``power``)."""
    if objective.name == "robust":
        quantity = objective.robust.quantity
        return {"rebound_speed": "power", "e_apparent": "power"}.get(quantity, quantity)
    return objective.kind if objective.name == "place_sweet_spot" else "vibration"


def objective_words(cfg) -> str:
    """The design objective in words, for an axis: ``worst first peak-to-peak of α over the zone (10.0-25.0 cm
    from the tip)``."""
    o = cfg.design.objective
    g = None if cfg.racket is None else cfg.racket.geometry

    def where(*ps):
        return f"{'-'.join(f'{float(g.from_tip(p)) * 100:.1f}' for p in sorted(ps, reverse=True))} cm from the tip" \
            if g is not None else f"p = {' to '.join(f'{p:+.3f}' for p in ps)} m"

    if o.name == "wide_sweet_spot":
        return f"{o.measure} first peak-to-peak of α over the zone ({where(*o.zone)})"
    if o.name == "min_peak" or (o.name == "place_sweet_spot" and o.keep == "quiet"):
        return f"first peak-to-peak of α at {where(o.p)}"
    if o.name == "place_sweet_spot":
        return f"change of the design from the baseline ({o.kind} sweet spot at {where(o.p)})"
    return f"{o.robust.statistic} {o.robust.quantity.replace('_', ' ')} over the hits"


def front_caveats(front: Front) -> dict:
    """front.json's ``caveats``: per traded quantity (``objective`` and each bounded quantity) its caveat or None
    (:mod:`racketopt.config.caveats`): a front traded against such a number says so."""
    cfg = front.cfg
    out = {"objective": caveats(cfg).get(objective_kind(cfg.design.objective)),
           front.quantity: quantity_caveat(cfg, front.quantity)}
    if front.level_bound is not None:
        out[front.level_quantity] = quantity_caveat(cfg, front.level_quantity)
    return out


def caveat_lines(front: Front) -> list[str]:
    """The caveats of a front, one line per traded quantity that has one."""
    return [f"{name.replace('_', ' ')}: {text}" for name, text in front_caveats(front).items() if text]


def front_dict(front: Front) -> dict:
    """front.json (without provenance)."""
    columns, rows = front_rows(front)
    out = {"bound": front.bound, "quantity": front.quantity, "better": front.better,
           "objective_unit": front.objective_unit, "quantity_unit": front.quantity_unit,
           "baseline": {"objective": front.baseline_objective, front.quantity: front.baseline_quantity}}
    if front.level_bound is not None:
        s = front.cfg.pareto
        out.update({"level_bound": front.level_bound, "level_quantity": front.level_quantity,
                    "level_better": front.level_better, "level_quantity_unit": front.level_quantity_unit,
                    "grid": {front.bound: list(s.values), front.level_bound: list(s.level_values)}})
        out["baseline"][front.level_quantity] = front.baseline_level_quantity
    out.update({"points": [dict(zip(columns, row)) for row in rows],
                "knee": next((dict(zip(columns, row)) for row, p in zip(rows, front.points) if p.knee), None),
                "wall_time_s": front.wall_time_s, "method": method_of(front.cfg.pareto),
                "notes": front.notes, "caveats": front_caveats(front)})
    return out


def method_of(s) -> str:
    """How a front of the ``pareto`` section ``s`` is made (front.json's ``method``)."""
    if s.level_bound is not None:
        return METHOD_GRID
    if s.spacing == "even" and not s.to_best:
        return METHOD
    anchor = (" (to: best: the anchor, the best value of the bounded quantity reached from any seed with every other "
              f"constraint held, the sweep ending {ANCHOR_MARGIN:g} of its length inside it)" if s.to_best else "")
    spacing = ("bisect the widest gaps along the front (objective and quantity scaled to the front's range), "
               "warm-started between the two neighbours or from each (none from a neighbour whose bound is not "
               "active), the better kept" if s.spacing == "adaptive" else
               "evenly spaced: two chains of warm starts from the two ends, carried across the middle where better")
    return METHOD_ENDS.format(anchor=anchor, spacing=spacing)


def summary_lines(front: Front, caveats_of=None) -> list[str]:
    """The table the command prints; ``caveats_of(front)`` gives its caveat lines (default :func:`caveat_lines`)."""
    three = front.level_bound is not None
    against = f"{front.quantity} ({front.quantity_unit})"
    if three:
        against += f" and {front.level_quantity} ({front.level_quantity_unit})"
    swept = f"{front.bound} x {front.level_bound}" if three else front.bound
    lines = [f"front of {front.cfg.name}: objective ({front.objective_unit}) against {against}, {swept} swept", ""]
    head = f"{front.bound:>20}" + (f" {front.level_bound:>18}" if three else "") + f" {'objective':>13}"
    head += f" {front.quantity:>15}" + (f" {front.level_quantity:>15} {'slope A':>12} {'slope B':>12}" if three
                                         else f" {'slope':>11}")
    lines.append(head + "  status")
    for p in front.points:
        flag = (" dominated" if p.dominated else "") + (" KNEE" if p.knee else "")
        row = f"{p.bound:>20.5g}" + (f" {p.level:>18.5g}" if three else "") + f" {_text(p.objective):>13}"
        row += f" {_text(p.quantity):>15}"
        row += (f" {_text(p.level_quantity):>15} {_text(p.slope):>12} {_text(p.level_slope):>12}" if three
                else f" {_text(p.slope):>11}")
        lines.append(row + f"  {p.status}{flag}")
    good = len(front.verified())
    lines += ["", f"{good} of {len(front.points)} points verified optimal, "
                  f"{sum(p.dominated for p in front.points)} dominated; {front.wall_time_s:.1f} s"]
    if three:
        lines.append(f"slope A = d objective / d {front.bound}, slope B = d objective / d {front.level_bound} "
                     "(IPOPT's multipliers)")
    lines += [f"caveat: {line}" for line in (caveats_of or caveat_lines)(front)]
    return lines


def _text(x) -> str:
    return "-" if x is None else f"{x:.6g}"


def _per(unit: str, per: str) -> str:
    """``unit per per`` (just ``unit`` when ``per`` has none)."""
    return f"{unit} per {per}" if per else unit


def _labels(front: Front) -> dict:
    """Axis labels and units of the figures."""
    cfg = front.cfg
    in_krad = front.objective_unit == "rad/s^2"
    q_unit = front.quantity_unit
    marks = {name: f" — {tag(text)}" if text else "" for name, text in front_caveats(front).items()}
    labels = {"quantity": f"verified {front.quantity.replace('_', ' ')} [{q_unit}]{marks[front.quantity]}",
              "objective": (f"verified {objective_words(cfg)} ".replace(" over ", "\nover ", 1)
                            .replace(" at ", "\nat ", 1)
                            + ("[10³ rad/s²]" if in_krad else f"[{front.objective_unit}]") + marks["objective"]),
              "caveats": caveat_lines(front),
              "title": f"{cfg.name}: trade-off front", "objective_in_krad": in_krad,
              "bound": f"{front.bound.replace('_', ' ')} [{q_unit}]",
              "slope_unit": f"[10³ rad/s² per {q_unit}]" if in_krad else ""}
    if front.level_bound is not None:
        b_unit = front.level_quantity_unit
        f_unit = "10³ rad/s²" if in_krad else front.objective_unit
        side = "≥" if front.level_better == "max" else "≤"
        labels.update({"level": f"{front.level_quantity.replace('_', ' ')} {side}", "level_unit": b_unit,
                       "level_axis": f"{front.level_bound.replace('_', ' ')} [{b_unit}]",
                       "level_quantity": f"{front.level_quantity.replace('_', ' ')}".strip(),
                       "slope_a": f"d(objective)/d({front.bound}) [{_per(f_unit, q_unit)}]",
                       "slope_b": f"d(objective)/d({front.level_bound}) [{_per(f_unit, b_unit)}]",
                       "slope_a_title": f"Price of the {front.bound.replace('_', ' ')} bound",
                       "slope_b_title": f"Price of the {front.level_bound.replace('_', ' ')} bound",
                       "title": f"{cfg.name}: front of three objectives"})
    return labels


def jumps_to(front: Front) -> list[bool]:
    """Per point: its bound is not active (its verified quantity goes beyond the bound by more than 1e-3
    of the front's range of it), so the front reaches it by a jump from another branch, not along one."""
    q = [p.quantity for p in front.points if p.quantity is not None]
    tol = 1e-3 * ((max(q) - min(q)) if len(q) > 1 else 1.0)
    sign = bound_sense(front.bound)
    return [p.quantity is not None and sign * (p.quantity - p.bound) > tol for p in front.points]


def _figures(front: Front, out: Path) -> None:
    from ..plots.pareto import designs_figure, front_figure  # matplotlib only when a figure is drawn
    from ..plots.pareto_grid import grid_designs_figure, grid_front_figure
    from ..plots.style import save_figure

    cfg, pts, nan = front.cfg, front.points, float("nan")
    quantity = [nan if p.quantity is None else p.quantity for p in pts]
    objective = [nan if p.objective is None else p.objective for p in pts]
    labels = _labels(front)
    designs = {f"{v.name} [{unit_of(v.name)}]": ([p.values.get(v.name, nan) for p in pts], v.lower, v.upper)
               for v in cfg.design.variables}
    status = [p.status for p in pts]

    def num(x):
        return nan if x is None else x

    if front.level_bound is None:
        slopes = ([p.bound for p in pts], [num(p.slope) for p in pts], [num(p.slope_fd) for p in pts])
        save_figure(front_figure(quantity, objective, status, [p.dominated for p in pts], [p.knee for p in pts],
                                 (front.baseline_quantity, front.baseline_objective), labels, slopes),
                    out / "front.png")
        save_figure(designs_figure(quantity, designs, status, f"{cfg.name}: the designs along the front",
                                   labels["quantity"], jumps_to(front)), out / "designs.png")
        return
    level = [p.level for p in pts]
    slopes = ([p.bound for p in pts], [num(p.slope) for p in pts], [num(p.slope_fd) for p in pts],
              [num(p.level_slope) for p in pts], [num(p.level_slope_fd) for p in pts])
    baseline = (front.baseline_quantity, front.baseline_objective, front.baseline_level_quantity)
    save_figure(grid_front_figure(quantity, objective, level, status, [p.dominated for p in pts],
                                  [p.knee for p in pts], baseline, labels, slopes), out / "front.png")
    save_figure(grid_designs_figure(quantity, level, designs, status, f"{cfg.name}: the designs along the front",
                                    labels), out / "designs.png")


def write_front(front: Front, out, log=print) -> None:
    """Write front.csv, front.json (with provenance), front.png and designs.png of a computed front to ``out``."""
    out = Path(out)
    columns, rows = front_rows(front)
    write_csv(out / "front.csv", columns, rows)
    write_json(out / "front.json", {**front_dict(front), "provenance": provenance(front.cfg)})
    _figures(front, out)
    for line in summary_lines(front):
        log(line)
    log(f"wrote {out}/front.csv, front.json, front.png, designs.png")


def interrupted_front(cfg, points: list, wall_time_s: float) -> dict:
    """front.json of a front stopped by Ctrl-C: status ``interrupted`` and the points finished by then
    (the swept bounds, status, verified objective and quantities, the design, the message)."""
    s = cfg.pareto
    rows = [{**dict(zip(s.bounds, (p.bound, p.level))), "status": p.status, "objective": _num(p.objective),
             "quantity": _num(p.quantity), "level_quantity": _num(p.level_quantity), "iterations": p.iterations,
             **p.values, "message": p.message} for p in points]
    return {"status": "interrupted", "message": "stopped by Ctrl-C before the front was complete",
            "bound": s.bound, "level_bound": s.level_bound, "points": rows, "wall_time_s": wall_time_s,
            "method": method_of(s)}


def front_heading(cfg) -> str:
    """The line the command prints before the front: the config's name and its sweep."""
    s = cfg.pareto
    end = "the best value any allowed design reaches" if s.to_best else f"{s.values[-1]:g}"
    text = f"{s.bound} from {s.values[0]:g} to {end} ({s.points} points" + (
        ", placed along the front)" if s.spacing == "adaptive" else ")")
    if s.level_bound is not None:
        text += (f" at {len(s.level_values)} levels of {s.level_bound} from {s.level_values[0]:g} to "
                 f"{s.level_values[-1]:g}")
    return f"front of {cfg.name}: {text}"


def write_interrupted(cfg, points: list, wall_time_s: float, out, method: str | None = None) -> str:
    """Write front.json of a front stopped by Ctrl-C (:func:`interrupted_front`, with provenance; ``method``
    its words, default :func:`method_of` the config's); returns the line that says so."""
    record = interrupted_front(cfg, points, wall_time_s)
    if method is not None:
        record["method"] = method
    write_json(Path(out) / "front.json", {**record, "provenance": provenance(cfg)})
    return (f"wrote {out}/front.json (stopped by Ctrl-C; {len(points)} points finished in this process, not "
            "checked for dominance)")
