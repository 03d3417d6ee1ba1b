"""The model families: what each command does on a lumped config and on a frame config.

The command line (:mod:`racketopt.cli`) never asks which model a config runs on: it asks the
config's family (:func:`family_of`) and calls the same methods on either. Each family is one
class over its own model's layers (:mod:`.lumped`: the paper's model; :mod:`.frame`: the
flexible frame, docs/frame.md), and the two never import each other (an import-linter contract).
:func:`family_of` is where a command's ``model.kind`` chooses its code; what the layers below still
choose by kind themselves is listed in docs/architecture.md.

Every method checks its input before any work and raises :class:`racketopt.errors.BadInput`
(exit 2). ``simulate``, ``sweep`` and ``spec`` return the lines to print; ``modes`` and a
:class:`Plan`'s run hand them to ``say`` as they go (a table before its figure, a heading before
the work), and a plan returns the reason it failed (exit 3) or None.
"""

from __future__ import annotations

from ..config import Config
from .interface import Family, Fitting, Plan


def _families() -> dict:
    from .frame import FrameFamily
    from .lumped import LumpedFamily

    return {"lumped": LumpedFamily, "frame": FrameFamily}


def family_of(cfg: Config) -> Family:
    """The family of ``cfg``'s model (``cfg.kind``), its :meth:`Family.check` passed."""
    family = _families()[cfg.kind](cfg)
    family.check()
    return family


def fitting_of(kind: str) -> Fitting:
    """The calibration of the model ``kind`` (a measurement file's ``model.kind``)."""
    return _families()[kind].fitting()


__all__ = ["Family", "Fitting", "Plan", "family_of", "fitting_of"]
