"""What ``racketopt pareto`` prints and writes: front.csv, front.json, front.png, designs.png."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io.files import write_csv, write_json
from ..io.record import provenance
from ..plots.pareto import designs_figure, front_figure
from ..plots.style import save_figure
from ..units import unit_of
from .pareto import Front, pareto_front


def _num(x):
    return None if x is None or not np.isfinite(x) else float(x)


def front_rows(front: Front) -> tuple[list[str], list[list]]:
    """Columns and rows of front.csv: the bound, both objectives, slopes, flags and every variable."""
    names = [v.name for v in front.cfg.design.variables]
    columns = [front.bound, "objective", front.quantity, "slope_multiplier", "slope_finite_difference", "status",
               "dominated", "knee", "iterations", *names, "message"]
    rows = []
    for p in front.points:
        rows.append([p.bound, _num(p.objective), _num(p.quantity), _num(p.slope), _num(p.slope_fd), p.status,
                     p.dominated, p.knee, p.iterations, *[p.values.get(n) for n in names], p.message])
    return columns, rows


def front_dict(front: Front) -> dict:
    """front.json (without provenance)."""
    columns, rows = front_rows(front)
    return {"bound": front.bound, "quantity": front.quantity, "better": front.better,
            "objective_unit": front.objective_unit, "quantity_unit": front.quantity_unit,
            "baseline": {"objective": front.baseline_objective, front.quantity: front.baseline_quantity},
            "points": [dict(zip(columns, row)) for row in rows],
            "knee": next((dict(zip(columns, row)) for row, p in zip(rows, front.points) if p.knee), None),
            "wall_time_s": front.wall_time_s,
            "method": "epsilon-constraint on the design problem's bound, warm-started from the neighbour, "
                      "each point verified as solve verifies; slope = -multiplier of the bound (envelope theorem)",
            "notes": front.notes}


def summary_lines(front: Front) -> list[str]:
    """The table the command prints."""
    lines = [f"front of {front.cfg.name}: objective ({front.objective_unit}) against {front.quantity} "
             f"({front.quantity_unit}), {front.bound} swept", "",
             f"{front.bound:>20}{'objective':>14}{front.quantity:>16}{'slope':>12}{'  status'}"]
    for p in front.points:
        flag = " dominated" if p.dominated else ""
        flag += " KNEE" if p.knee else ""
        lines.append(f"{p.bound:>20.5g}{_text(p.objective):>14}{_text(p.quantity):>16}{_text(p.slope):>12}"
                     f"  {p.status}{flag}")
    good = len(front.verified())
    lines += ["", f"{good} of {len(front.points)} points verified optimal, "
                  f"{sum(p.dominated for p in front.points)} dominated; {front.wall_time_s:.1f} s"]
    return lines


def _text(x) -> str:
    return "-" if x is None else f"{x:.6g}"


def pareto_and_write(cfg, out, log=print) -> Front:
    """Compute the front of ``cfg`` and write front.csv, front.json, front.png and designs.png to ``out``."""
    out = Path(out)
    log(f"front of {cfg.name}: {cfg.pareto.bound} from {cfg.pareto.values[0]:g} to {cfg.pareto.values[-1]:g} "
        f"({len(cfg.pareto.values)} points)")
    front = pareto_front(cfg, log=log)
    columns, rows = front_rows(front)
    write_csv(out / "front.csv", columns, rows)
    write_json(out / "front.json", {**front_dict(front), "provenance": provenance(cfg)})
    pts = front.points
    nan = float("nan")
    quantity = [nan if p.quantity is None else p.quantity for p in pts]
    objective = [nan if p.objective is None else p.objective for p in pts]
    in_krad = front.objective_unit == "rad/s^2"
    q_unit = front.quantity_unit
    labels = {"quantity": f"verified {front.quantity.replace('_', ' ')} [{q_unit}]",
              "objective": f"verified objective {cfg.design.objective.name.replace('_', ' ')} "
                           + ("[10³ rad/s²]" if in_krad else f"[{front.objective_unit}]"),
              "title": f"{cfg.name}: trade-off front", "objective_in_krad": in_krad,
              "bound": f"{front.bound.replace('_', ' ')} [{q_unit}]",
              "slope_unit": f"[10³ rad/s² per {q_unit}]" if in_krad else ""}
    slopes = ([p.bound for p in pts], [nan if p.slope is None else p.slope for p in pts],
              [nan if p.slope_fd is None else p.slope_fd for p in pts])
    save_figure(front_figure(quantity, objective, [p.status for p in pts], [p.dominated for p in pts],
                             [p.knee for p in pts], (front.baseline_quantity, front.baseline_objective), labels,
                             slopes), out / "front.png")
    designs = {f"{v.name} [{unit_of(v.name)}]": ([p.values.get(v.name, nan) for p in pts], v.lower, v.upper)
               for v in cfg.design.variables}
    save_figure(designs_figure(quantity, designs, [p.status for p in pts], f"{cfg.name}: the designs along the front",
                               labels["quantity"]), out / "designs.png")
    for line in summary_lines(front):
        log(line)
    log(f"wrote {out}/front.csv, front.json, front.png, designs.png")
    return front
