"""The interface every model family implements (:class:`Family`), and the plain records it returns."""

from __future__ import annotations

from pathlib import Path
from typing import Callable, NamedTuple, Protocol

from ..config import Config

#: The files ``solve`` writes on either model, and those ``--report`` (and ``report``) add.
SOLVE_FILES = ("result.json", "curves.csv", "sweet_spot.png", "recipe.md", "customised.yaml")
REPORT_FILES = ("report.html", "report.md", "sensitivity.csv")


class Fitting(NamedTuple):
    """A model's calibration: ``fit(measurements)``, ``summary_table(result)`` and
    ``write_outputs(result, out) -> file names``."""

    fit: Callable
    summary_table: Callable
    write_outputs: Callable


class Plan(NamedTuple):
    """A run whose input is checked: the files it will write (checked before the work) and
    ``run(out, say) -> failure reason or None``, which tells ``say(line)`` what to print as it goes."""

    files: tuple[str, ...]
    run: Callable[[Path, Callable[[str], None]], str | None]


class Family(Protocol):
    """What every command asks of a config's model (one class per model, :func:`family_of`)."""

    cfg: Config
    #: The model's name in words ("lumped model", "frame model").
    model_name: str

    def check(self) -> None:
        """Refuse (BadInput) what the model cannot run, once the config is loaded."""

    def describe(self) -> list[str]:
        """``validate``'s words for how the model is set up (formulation and contact, or hand)."""

    def impact_point(self, p: float | None, from_tip_cm: float | None) -> float:
        """The impact point of ``--p`` [m] or ``--from-tip-cm``, else the config's, in the model's coordinate."""

    def simulate(self, point: float, out: Path) -> list[str]:
        """One impact written into ``out``; the lines to print."""

    def sweep(self, out: Path) -> tuple[list[str], tuple[str, ...]]:
        """The sweet-spot curve written into ``out``; the lines to print and the files written."""

    def modes(self, p: float | None, out: str | None, say: Callable[[str], None]) -> None:
        """The natural frequencies told to ``say`` (and with ``out``, where the model draws them, then
        the mode shapes: the table comes first, whatever happens to the figure)."""

    def spec(self) -> tuple[dict, list[str], str | None]:
        """The spec sheet as JSON, as lines, and the reason its sweet spots failed (or None)."""

    def solve_plan(self, report: bool) -> Plan:
        """The design problem's solve (with ``report``, its sensitivity report too)."""

    def front_job(self) -> tuple[Callable, Callable, str | None]:
        """The front's computation ``compute(log)``, its writer ``write(front, out, log)`` and its method's
        words (None: the pareto section's), its design space checked before any work."""

    def report_plan(self, stored: dict | None) -> Plan:
        """The sensitivity report of the config (or of the solve in ``stored``, its result.json)."""


def report_plan_of(write: Callable, files: tuple[str, ...]) -> Plan:
    """The plan of a sensitivity report: ``write(out, log) -> path of report.html`` into ``files``,
    its progress indented under the command's heading."""

    def run(out: Path, say) -> str | None:
        path = write(out, lambda m: say(f"  {m}"))
        say(f"wrote {path.parent}/report.html, report.md, sensitivity.csv and the figures report_*.png")
        return None

    return Plan(files, run)
