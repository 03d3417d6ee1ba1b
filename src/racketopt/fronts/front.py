"""One name for the front of a lumped config's design problem: :func:`pareto_front`.

It picks how the front is made from the ``pareto`` section: a grid of two swept bounds
(:func:`.grid.grid_front`), a front solved from its ends (``to: best`` or ``spacing:
adaptive``; :func:`.adaptive.front_from_ends`) or evenly spaced chains
(:func:`.chains.even_front`). The top of the package's lumped side: nothing in it imports this.
"""

from __future__ import annotations

from ..config.schema import Config
from ..errors import SolveError
from .adaptive import front_from_ends
from .chains import even_front
from .grid import grid_front
from .points import Front


def pareto_front(cfg: Config, log=print) -> Front:
    """The front of ``cfg``'s objective against its ``pareto.bound`` (:mod:`racketopt.fronts`).

    With a second swept bound (``pareto.levels``) the front has three objectives
    (:func:`~racketopt.fronts.grid.grid_front`); with ``pareto.to: best`` or ``spacing:
    adaptive`` it is solved from its ends (:func:`~racketopt.fronts.adaptive.front_from_ends`);
    otherwise it is two chains of warm starts, one from each end toward the middle
    (:func:`~racketopt.fronts.chains.even_front`).

    Raises
    ------
    SolveError
        When the config has no ``pareto`` section or its baseline cannot be simulated.
    """
    if cfg.pareto is None or cfg.design is None:
        raise SolveError("the config has no pareto section (pareto: {bound, from, to, points})")
    if cfg.pareto.level_bound is not None:
        return grid_front(cfg, log)
    if cfg.pareto.spacing == "adaptive" or cfg.pareto.to_best:
        return front_from_ends(cfg, log)
    return even_front(cfg, log)
