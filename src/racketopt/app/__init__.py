"""The explorer layer: a live view of a design in the browser (``racketopt explore``).

:mod:`~racketopt.app.session` computes what is shown of a lumped config and
:mod:`~racketopt.app.frame_session` of a frame config (no web framework);
:mod:`~racketopt.app.page` and :mod:`~racketopt.app.frame_page` lay them out with Bokeh;
:mod:`~racketopt.app.server` serves them. Bokeh is an optional dependency
(``pip install -e ".[app]"``): import the page and server modules only where they are needed.
"""

from pathlib import Path

from .frame_session import FrameExplorerSession, FrameViews
from .session import ExplorerSession, Views

#: The explorer's session of each model kind (the one place the explorer dispatches on it).
SESSIONS = {"lumped": ExplorerSession, "frame": FrameExplorerSession}


def open_session(path: str | Path | None, workdir: str | Path | None = None):
    """The explorer's session of a config file (None: the paper's racket), of its model's kind."""
    from ..config import from_dict, load

    cfg = load(path) if path else from_dict({"name": "paper_racket"})
    return SESSIONS[cfg.kind](cfg, workdir)


__all__ = ["ExplorerSession", "FrameExplorerSession", "FrameViews", "SESSIONS", "Views", "open_session"]
