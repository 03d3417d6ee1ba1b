"""``racketopt pareto``: compute a config's front and write it (split from :mod:`.commands` to keep each short).

The front is computed and written as the config's family says
(:meth:`racketopt.families.Family.front_job`: :func:`~racketopt.fronts.pareto_front` and
:mod:`racketopt.report.fronts` for a lumped config, :func:`~racketopt.fronts.frame.frame_front` and
:mod:`racketopt.report.frame_fronts` for a frame config). On Ctrl-C the points finished by then are written to
front.json and the command stops with them.
"""

from __future__ import annotations

import time

from ..errors import Interrupted


def pareto_and_write(cfg, out, log=print, job=None):
    """Compute the front of ``cfg`` and write front.csv, front.json, front.png and designs.png to ``out``.

    ``job``: what the family's :meth:`~racketopt.families.Family.front_job` gave for ``cfg`` (else made here).

    Returns
    -------
    Front
        The computed front (:class:`racketopt.fronts.Front`).
    """
    from ..families import family_of
    from ..report.fronts import front_heading, write_interrupted

    compute, write, method = family_of(cfg).front_job() if job is None else job
    log(front_heading(cfg))
    t0 = time.perf_counter()
    try:
        front = compute(log)
    except KeyboardInterrupt as exc:
        points = exc.partial if isinstance(getattr(exc, "partial", None), list) else []
        raise Interrupted(points, write_interrupted(cfg, points, time.perf_counter() - t0, out, method)) from None
    write(front, out, log)
    return front
