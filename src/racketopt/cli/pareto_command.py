"""``racketopt pareto``: compute a config's front and write it (split from :mod:`.commands` to keep each short).

The front is computed by :mod:`racketopt.fronts` (:func:`~racketopt.fronts.pareto_front` for a
lumped config, :func:`~racketopt.fronts.frame.frame_front` for a frame config: the one place the
command picks the model) and written by :mod:`racketopt.report.fronts` (a frame front by
:mod:`racketopt.report.frame_fronts`). On Ctrl-C the points finished by then are written to
front.json and the command stops with them.
"""

from __future__ import annotations

import time

from ..errors import Interrupted


def front_job(cfg):
    """The front's computation (``compute(log)``), its writer and its method's words (None: the lumped
    section's) for ``cfg``'s model; a frame config's design space is built and checked here (exit 2 on
    bounds that exclude the racket as it is), before any work."""
    if cfg.kind == "frame":
        from ..fronts.frame import frame_front
        from ..optimize.frame_solve import check_design
        from ..report.frame_fronts import METHOD, write_frame_front

        space = check_design(cfg)

        return (lambda log: frame_front(cfg, log, space)), write_frame_front, METHOD
    from ..fronts import pareto_front
    from ..report.fronts import write_front

    return (lambda log: pareto_front(cfg, log=log)), write_front, None


def pareto_and_write(cfg, out, log=print, job=None):
    """Compute the front of ``cfg`` and write front.csv, front.json, front.png and designs.png to ``out``.

    ``job``: what :func:`front_job` gave for ``cfg`` (else made here).

    Returns
    -------
    Front
        The computed front (:class:`racketopt.fronts.Front`).
    """
    from ..report.fronts import front_heading, write_interrupted

    compute, write, method = front_job(cfg) if job is None else job
    log(front_heading(cfg))
    t0 = time.perf_counter()
    try:
        front = compute(log)
    except KeyboardInterrupt as exc:
        points = exc.partial if isinstance(getattr(exc, "partial", None), list) else []
        raise Interrupted(points, write_interrupted(cfg, points, time.perf_counter() - t0, out, method)) from None
    write(front, out, log)
    return front
