"""``racketopt pareto``: compute a config's front and write it (split from :mod:`.commands` to keep each short).

The front is computed by :mod:`racketopt.fronts` (:func:`~racketopt.fronts.pareto_front` for a
lumped config, :func:`~racketopt.fronts.frame.frame_front` for a frame config: the one place the
command picks the model) and written by :mod:`racketopt.report.fronts`. On Ctrl-C the points
finished by then are written to front.json and the command stops with them.
"""

from __future__ import annotations

import time

from ..errors import Interrupted


def pareto_and_write(cfg, out, log=print):
    """Compute the front of ``cfg`` and write front.csv, front.json, front.png and designs.png to ``out``.

    Returns
    -------
    Front
        The computed front (:class:`racketopt.fronts.Front`).
    """
    from ..fronts import pareto_front
    from ..report.fronts import front_heading, write_front, write_interrupted

    log(front_heading(cfg))
    t0 = time.perf_counter()
    try:
        front = pareto_front(cfg, log=log)
    except KeyboardInterrupt as exc:
        points = exc.partial if isinstance(getattr(exc, "partial", None), list) else []
        raise Interrupted(points, write_interrupted(cfg, points, time.perf_counter() - t0, out)) from None
    write_front(front, out, log)
    return front
