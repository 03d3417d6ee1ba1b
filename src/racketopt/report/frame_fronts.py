"""What ``racketopt pareto`` prints and writes of a frame config's front (:func:`racketopt.fronts.frame.frame_front`).

The same four files as a lumped front, in the frame's bench units: front.csv (per point the
swept bound, the verified worst handle vibration [m/s RMS], the verified bounded quantity, the
slopes, flags and the design variables), front.json (with the frame's provenance), front.png
(the front and its slope) and designs.png (the variables along the front). Nothing here computes.
"""

from __future__ import annotations

from pathlib import Path

from ..analysis.frame_outputs import frame_record
from ..analysis.frame_study import frame_of
from ..config.caveats import caveats, quantity_caveat, tag
from ..config.frame_design import frame_variable
from ..fronts.points import Front
from ..io.files import plain, write_csv, write_json
from .fronts import _num, _quantity_column, jumps_to, summary_lines

#: How a frame front is made (front.json's ``method``).
METHOD = ("epsilon-constraint on one end of a constraint's range of the frame design problem (IPOPT's lbg/ubg of one "
          "built NLP on the baseline's reduced basis, smoothed contact): the first point from the baseline, each next "
          "one warm-started from its neighbour's primal-dual solution (from the baseline when that fails); each point "
          "verified as solve verifies a frame design (the design's own modes, exact contact); slope = IPOPT's "
          "multiplier of the swept row through the objective's square root (envelope theorem)")
#: The quantities' names on the axes.
WORDS = {"swingweight_kgcm2": "swingweight", "balance_cm": "balance", "ra": "RA", "mass_g": "mass",
         "lead_total_g": "lead over all positions"}
#: Axis units of the bounded quantities (bench units).
AXIS_UNITS = {"swingweight_kgcm2": "kg cm²", "balance_cm": "cm from the butt", "ra": "RA", "mass_g": "g",
              "lead_total_g": "g"}


def frame_front_rows(front: Front) -> tuple[list[str], list[list]]:
    """Columns and rows of a frame front's front.csv."""
    names = list(front.cfg.frame_design.variables)
    columns = [front.bound, "worst_vibration_ms", _quantity_column(front.bound, front.quantity), "slope_multiplier",
               "slope_finite_difference", "status", "dominated", "knee", "iterations", *names, "message"]
    rows = [[p.bound, _num(p.objective), _num(p.quantity), _num(p.slope), _num(p.slope_fd), p.status, p.dominated,
             p.knee, p.iterations, *[p.values.get(n) for n in names], p.message] for p in front.points]
    return columns, rows


def objective_words(cfg) -> str:
    """The frame objective in words, for an axis and front.json."""
    a, b = cfg.frame_design.zone_from_tip_cm
    return f"worst handle vibration over {a:g}-{b:g} cm from the tip"


def front_caveats(front: Front) -> dict:
    """Per traded quantity its caveat or None (:mod:`racketopt.config.caveats`: the frame model has none today)."""
    cfg = front.cfg
    return {"objective": caveats(cfg).get("vibration"), front.quantity: quantity_caveat(cfg, front.quantity)}


def frame_front_dict(front: Front) -> dict:
    """front.json of a frame front (with provenance)."""
    cfg = front.cfg
    columns, rows = frame_front_rows(front)
    knee = next((dict(zip(columns, row)) for row, p in zip(rows, front.points) if p.knee), None)
    return plain({
        "model": "frame", "bound": front.bound, "quantity": front.quantity, "better": front.better,
        "objective": {"name": "worst_vibration", "words": objective_words(cfg),
                      "zone_from_tip_cm": list(cfg.frame_design.zone_from_tip_cm), "points": cfg.frame_design.points},
        "objective_unit": f"{front.objective_unit} (RMS of the handle's bending velocity)",
        "quantity_unit": front.quantity_unit,
        "baseline": {"objective": front.baseline_objective, front.quantity: front.baseline_quantity},
        "points": [dict(zip(columns, row)) for row in rows], "knee": knee, "wall_time_s": front.wall_time_s,
        "method": METHOD, "notes": front.notes, "caveats": front_caveats(front),
        "provenance": frame_record(cfg, frame_of(cfg), nlp="reduced basis of the baseline's modes (Ritz), smoothed "
                                   "contact; each point verified on its design's own modes, exact contact",
                                   nlp_settings=front.nlp_settings)})


def frame_labels(front: Front) -> dict:
    """Axis labels of the figures, in bench units."""
    cfg = front.cfg
    words, unit = WORDS[front.quantity], AXIS_UNITS[front.quantity]
    marks = {name: f" — {tag(text)}" if text else "" for name, text in front_caveats(front).items()}
    return {"quantity": f"verified {words} [{unit}]{marks[front.quantity]}",
            "objective": (f"verified {objective_words(cfg)}\n[m/s RMS]{marks['objective']}"
                          .replace(" over ", "\nover ", 1)),
            "caveats": [f"{k}: {v}" for k, v in front_caveats(front).items() if v],
            "title": f"{cfg.name}: trade-off front (frame model)", "objective_in_krad": False,
            "bound": f"{words} {front.bound.rpartition('_')[2]} bound [{unit}]", "slope_unit": f"[m/s per {unit}]"}


def write_frame_front(front: Front, out, log=print) -> None:
    """Write front.csv, front.json, front.png and designs.png of a frame front to ``out``, and print its table."""
    from ..plots.pareto import designs_figure, front_figure  # matplotlib only when a figure is drawn
    from ..plots.style import save_figure

    out = Path(out)
    columns, rows = frame_front_rows(front)
    write_csv(out / "front.csv", columns, rows)
    write_json(out / "front.json", frame_front_dict(front))
    pts, nan = front.points, float("nan")

    def num(x):
        return nan if x is None else x

    labels = frame_labels(front)
    quantity, objective = [num(p.quantity) for p in pts], [num(p.objective) for p in pts]
    slopes = ([p.bound for p in pts], [num(p.slope) for p in pts], [num(p.slope_fd) for p in pts])
    status = [p.status for p in pts]
    save_figure(front_figure(quantity, objective, status, [p.dominated for p in pts], [p.knee for p in pts],
                             (front.baseline_quantity, front.baseline_objective), labels, slopes), out / "front.png")
    designs = {f"{n} [{frame_variable(n)[1]}]": ([p.values.get(n, nan) for p in pts], lo, hi)
               for n, (lo, hi) in front.cfg.frame_design.variables.items()}
    save_figure(designs_figure(quantity, designs, status, f"{front.cfg.name}: the designs along the front",
                               labels["quantity"], jumps_to(front)), out / "designs.png")
    for line in summary_lines(front, lambda f: labels["caveats"]):
        log(line)
    log(f"wrote {out}/front.csv, front.json, front.png, designs.png")
