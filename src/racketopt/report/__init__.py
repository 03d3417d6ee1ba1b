"""The report layer: documents for people (sensitivity reports, the paper's claims).

A sensitivity report is made in steps, one module each: :mod:`.target` reads and checks what
the report is pointed at, :mod:`.assemble` computes everything it shows (:func:`analyse`),
:mod:`.wording` puts the numbers in sentences, :mod:`.document` renders Markdown and HTML, and
:mod:`.sensitivity_report` builds the sections and writes the files (:func:`write_report`).
:mod:`.reproduce` makes the paper's Figures 5-7 again and checks its claims. A frame config's
report (``model.kind: frame``: what a lb, an RA point, a swingweight point and a gram of lead at
each place do to its answers) is :mod:`.frame_report`'s, written to the same three files.
"""

from .assemble import analyse
from .sensitivity_report import build_report, write_report
from .target import Target, load_target

__all__ = ["Target", "analyse", "build_report", "load_target", "write_report"]
