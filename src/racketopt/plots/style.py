"""The project's figure style and its one PNG renderer.

Figures are :class:`matplotlib.figure.Figure` objects with an Agg canvas of their own: no
pyplot state, no global backend switch, safe in threads and in worker processes.
"""

from __future__ import annotations

import io
import textwrap

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..io.files import write_bytes

#: rad/s^2 -> 10^3 rad/s^2, the unit of alpha on figure axes.
KRAD = 1e-3
#: Resolution of saved figures [dots per inch].
DPI = 130


def new_figure(figsize: tuple[float, float]) -> Figure:
    """An empty figure of ``figsize`` inches with its own Agg canvas."""
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig


def render_png(fig: Figure, dpi: int = DPI) -> bytes:
    """The figure as PNG bytes (tight bounding box)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    return buf.getvalue()


def save_figure(fig: Figure, path, dpi: int = DPI):
    """Render the figure and write it as a PNG file atomically; returns the path."""
    return write_bytes(path, render_png(fig, dpi))


def add_caveats(fig: Figure, lines) -> None:
    """Lay the figure out, with caveat lines (red, wrapped) below its panels when there are any."""
    text = "\n".join(textwrap.fill(f"Caveat: {line}", 160) for line in (lines or []))
    if not text:
        fig.tight_layout()
        return
    n = text.count("\n") + 1
    fig.set_figheight(fig.get_figheight() + 0.16 * n + 0.1)
    fig.text(0.01, 0.005, text, fontsize=7.5, va="bottom", color="C3")
    fig.tight_layout(rect=(0, (0.16 * n + 0.15) / fig.get_figheight(), 1, 1))
