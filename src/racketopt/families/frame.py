"""The frame family: the commands on the flexible frame (``model.kind: frame``, docs/frame.md)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..config import Config
from ..errors import BadInput
from ..io.files import check_output_folder
from ..io.lock import run_lock
from .interface import REPORT_FILES as COMMON_REPORT_FILES
from .interface import SOLVE_FILES, Fitting, Plan, report_plan_of

#: A frame report's files: the common three and the figure of the bench knobs' sensitivities.
REPORT_FILES = COMMON_REPORT_FILES + ("report_frame_sensitivity.png",)


class FrameFamily:
    """The free–free flexible frame with a lossy ball and a hand (``model.kind: frame``)."""

    model_name = "frame model"

    def __init__(self, cfg: Config):
        self.cfg = cfg

    def check(self) -> None:
        """The strung face must lie above the hand (a sweep starts at its bottom)."""
        from ..analysis.frame_study import strung_face
        from ..model.frame.hand import GRIP_END

        cfg = self.cfg
        if strung_face(cfg)[0] < GRIP_END:
            raise BadInput(f"{cfg.source}: racket.head_size_in2: a {cfg.racket.head_size_in2:g} in^2 head reaches "
                           f"below the hand, {GRIP_END * 100:g} cm from the butt: a smaller head, a longer frame")

    def describe(self) -> list[str]:
        return [f"racket {self.cfg.frame.hand}"]

    def impact_point(self, p: float | None, from_tip_cm: float | None) -> float:
        """The impact [m from the butt]: ``from_tip_cm``, else the config's point; ``p`` is refused."""
        from ..analysis.frame_study import impact_from_butt

        cfg = self.cfg
        if p is not None:
            raise BadInput(f"{cfg.source}: --p: the frame model places the impact by --from-tip-cm")
        length = cfg.racket.geometry.length
        cm = (length - impact_from_butt(cfg)) * 100 if from_tip_cm is None else from_tip_cm
        if not (np.isfinite(cm) and 0 <= cm <= length * 100):
            raise BadInput(f"{cfg.source}: --from-tip-cm: {cm!r} is not on the frame (0 to {length * 100:.1f} cm)")
        return length - cm / 100

    def simulate(self, point: float, out: Path) -> list[str]:
        from ..analysis.frame_outputs import frame_simulation_lines, write_frame_simulation

        return frame_simulation_lines(write_frame_simulation(self.cfg, point, out))

    def sweep(self, out: Path) -> tuple[list[str], tuple[str, ...]]:
        from ..analysis.frame_outputs import frame_sweep_lines, write_frame_sweep

        return frame_sweep_lines(write_frame_sweep(self.cfg, out)), ("sweep.csv", "summary.json", "sweet_spots.png")

    def modes(self, p: float | None, out: str | None, say) -> None:
        """The free and hand-held modes, and with ``out`` then their shapes (modes.png)."""
        from ..analysis.frame_outputs import frame_modes_lines, write_frame_modes_figure

        cfg = self.cfg
        if p is not None:
            raise BadInput(f"{cfg.source}: --p: the frame's modes (free, and in the hand) take no impact point")
        folder = None if out is None else check_output_folder(out, files=("modes.png",))
        for line in (f"{cfg.name}: bending modes, free frame and hand-held frame", *frame_modes_lines(cfg)):
            say(line)
        if folder is not None:
            with run_lock(folder):
                write_frame_modes_figure(cfg, folder / "modes.png")
            say(f"wrote {folder}/modes.png")

    def spec(self) -> tuple[dict, list[str], str | None]:
        from ..analysis.frame_outputs import frame_spec, frame_spec_lines

        sheet = frame_spec(self.cfg)
        return sheet, frame_spec_lines(sheet), None

    def solve_plan(self, report: bool) -> Plan:
        """Exit 0 optimal (constraints holding as written) with a recipe to build, 3 otherwise."""
        from ..optimize.frame_solve import check_design

        cfg = self.cfg
        if cfg.frame_design is None:
            raise BadInput(f"{cfg.source}: design: a solve needs a design section (objective, variables)")
        space = check_design(cfg)                      # bad bounds refused before any work

        def run(out: Path, say) -> str | None:
            from ..customise.match import explain_design
            from ..optimize.frame_outputs import frame_solve_lines, write_frame_solve
            from ..optimize.frame_solve import solve_frame

            result = solve_frame(cfg, space)
            record = write_frame_solve(cfg, result, out, explain=explain_design)
            for line in frame_solve_lines(record):
                say(line)
            say(f"wrote {out}/{', '.join(record['written'])}")
            if report:
                from ..report.frame_report import write_frame_report

                write_frame_report(cfg, out, result, record, log=lambda m: say(f"  {m}"))
                say(f"wrote {out}/report.html, report.md, sensitivity.csv, report_frame_sensitivity.png")
            return _solve_failure(record)

        return Plan(SOLVE_FILES + (REPORT_FILES if report else ()), run)

    def front_job(self):
        from ..fronts.frame import frame_front
        from ..optimize.frame_solve import check_design
        from ..report.frame_fronts import METHOD, write_frame_front

        cfg, space = self.cfg, check_design(self.cfg)
        return (lambda log: frame_front(cfg, log, space)), write_frame_front, METHOD

    def report_plan(self, stored: dict | None) -> Plan:
        from ..report.frame_report import write_frame_report

        return report_plan_of(lambda out, log: write_frame_report(self.cfg, out, record=stored, log=log), REPORT_FILES)

    @staticmethod
    def fitting() -> Fitting:
        from ..calibrate.frame_fit import fit_frame
        from ..calibrate.frame_outputs import frame_summary_table, write_frame_outputs

        return Fitting(fit_frame, frame_summary_table, write_frame_outputs)


def _solve_failure(record: dict) -> str | None:
    """Why a frame solve's record is not a design to build (exit 3), or None."""
    if record["status"] == "failed" and record.get("unreachable"):
        return (f"solve failed: no lead reaches the spec-sheet bounds: {'; '.join(record['unreachable']['reasons'])}"
                f" (IPOPT {record['ipopt_status']})")
    if record["status"] == "failed":
        return f"solve failed: IPOPT {record['ipopt_status']}, or a constraint does not hold as written"
    recipe = record.get("recipe") or {}
    if recipe and not recipe.get("usable", True):  # as on the lumped model: nothing to build, nothing to act on
        return f"solve optimal, but there is no recipe to build: {recipe.get('not_usable_because')}"
    return None
