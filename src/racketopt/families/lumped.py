"""The lumped family: the commands on the paper's model (docs/model.md).

Each method is what its command did before the families: the same calls, files and lines.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..config import Config
from ..errors import BadInput, ParameterError, printable
from .interface import REPORT_FILES, SOLVE_FILES, Fitting, Plan, report_plan_of


class LumpedFamily:
    """The paper's four masses and three springs (``model.kind: lumped``)."""

    model_name = "lumped model"

    def __init__(self, cfg: Config):
        self.cfg = cfg

    def check(self) -> None:
        """Nothing beyond the config's own checks."""

    def describe(self) -> list[str]:
        return [f"{self.cfg.spec.formulation} formulation", f"{self.cfg.spec.contact} contact"]

    def impact_point(self, p: float | None, from_tip_cm: float | None) -> float:
        """``p`` [m on the rod], or ``from_tip_cm`` on a racket section, else the config's ``simulation.p``."""
        cfg = self.cfg
        if from_tip_cm is not None:
            if cfg.racket is None:
                raise BadInput(f"{cfg.source}: --from-tip-cm needs a racket section (the model's p is in m on the rod)")
            g = cfg.racket.geometry
            if not np.isfinite(from_tip_cm):
                raise BadInput(f"{cfg.source}: --from-tip-cm: {from_tip_cm!r} is not a number")
            try:
                return cfg.params.check_impact_point(float(g.p_of(g.length - from_tip_cm / 100)), "--from-tip-cm")
            except ParameterError as exc:
                raise BadInput(f"{cfg.source}: --from-tip-cm {from_tip_cm:g}: {str(exc).partition(': ')[2]}") from None
        if p is None:
            return cfg.p
        try:
            return cfg.params.check_impact_point(p, "--p")
        except ParameterError as exc:
            raise BadInput(f"{cfg.source}: {exc}") from None

    def simulate(self, point: float, out: Path) -> list[str]:
        from ..analysis.outputs import simulation_lines, write_simulation

        return simulation_lines(self.cfg, write_simulation(self.cfg, point, out))

    def sweep(self, out: Path) -> tuple[list[str], tuple[str, ...]]:
        from ..analysis.outputs import sweep_lines, write_sweep

        spots = write_sweep(self.cfg, out)
        return sweep_lines(spots, self.cfg), ("sweep.csv", "summary.json", "sweep.png", "sweet_spots.png")

    def modes(self, p: float | None, out: str | None, say) -> None:
        """The modes with the ball on the strings at the impact point, the nodes in cm from the tip
        on a racket, and the frequencies of the racket alone, free and in the hand."""
        from ..analysis.modal import free_racket_frequencies, modes
        from ..analysis.specsheet import from_tip_text
        from ..units import FREQUENCY_NAMES

        cfg = self.cfg
        if out is not None:
            raise BadInput(f"{cfg.source}: --out: only the frame model draws its modes (modes.png)")
        point = self.impact_point(p, None)
        m = modes(cfg.params, point, cfg.spec)
        lines = [f"modes at p = {point:+.4f} m ({from_tip_text(cfg, point)}{cfg.spec.formulation} formulation, "
                 f"{FREQUENCY_NAMES['ball']})", m.table()]
        if cfg.racket is not None:
            g = cfg.racket.geometry
            lines.append("node(s) in cm from the tip: " + "; ".join(
                f"mode {i + 1}: " + (", ".join(f"{g.from_tip(r) * 100:.1f}" for r in nodes) if len(nodes)
                                     else "none on rod")
                for i, nodes in enumerate(m.nodes)))
        for which, hand in (("free", False), ("hand", True)):  # the frame without the ball, as `spec` names it
            f = free_racket_frequencies(cfg.params, cfg.spec, hand=hand)
            listed = ", ".join(f"mode {i + 1} {x:.1f} Hz" for i, x in enumerate(f))
            lines.append(f"{FREQUENCY_NAMES[which]} (ball gone): {listed or 'no vibration mode'}")
        for line in lines:
            say(line)

    def spec(self) -> tuple[dict, list[str], str | None]:
        from ..analysis.specsheet import spec_sheet, spec_sheet_lines

        view = spec_sheet(self.cfg)
        return view.as_json(), spec_sheet_lines(view), printable(view.failure) if view.failure else None

    def solve_plan(self, report: bool) -> Plan:
        """Exit 3 unless optimal with a recipe to build (the files say why)."""
        cfg = self.cfg
        if cfg.design is None:
            raise BadInput(f"{cfg.source}: design: a solve needs a design section (variables, objective)")
        if report:
            from ..report.target import check_reportable

            check_reportable(cfg)

        def run(out: Path, say) -> str | None:
            from ..customise.match import explain_design
            from ..optimize import solve_and_write

            result = solve_and_write(cfg, out, explain=explain_design)
            if report:
                from ..report import write_report

                write_report(cfg, out, result=result)
                say(f"wrote {out}/report.html, report.md, sensitivity.csv")
            if result.status != "optimal":
                return f"solve {result.status}: {result.message}"
            if result.no_recipe:  # an optimum on the continuous variables, but no step of the bench's holds it
                return f"solve optimal, but there is no recipe to build: {result.no_recipe}"
            return None

        return Plan(SOLVE_FILES + (REPORT_FILES if report else ()), run)

    def front_job(self):
        from ..fronts import pareto_front
        from ..report.fronts import write_front

        return (lambda log: pareto_front(self.cfg, log=log)), write_front, None

    def report_plan(self, stored: dict | None) -> Plan:
        from ..report import write_report

        return report_plan_of(lambda out, log: write_report(self.cfg, out, stored=stored, log=log), REPORT_FILES)

    @staticmethod
    def fitting() -> Fitting:
        from ..calibrate import fit, summary_table, write_outputs

        return Fitting(fit, summary_table, write_outputs)
