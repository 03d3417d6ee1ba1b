"""racketopt: tennis-racket design by optimisation of a racket-ball impact vibration model.

The model (four masses, three springs, the hand as a damper) is written in CasADi,
integrated with CVODES, and nested in IPOPT design problems. Quick use::

    import racketopt as ro
    cfg = ro.load_config("configs/paper_baseline.yaml")
    curve = ro.sweet_spot_curve(cfg.params, cfg.spec, cfg.settings)
    print(curve.sweet_spot)

The package is layered, one layer per folder (see ``docs/architecture.md``): ``config`` →
``model`` → ``simulation`` → ``analysis`` → ``optimize`` / ``calibrate`` → ``batch`` →
``report`` → ``cli``, over ``plots``, ``io``, ``errors`` and ``units``. This module only
gathers the names most scripts need.
"""

from importlib import import_module

from .version import __version__

#: Where each public name lives: imported on first use (PEP 562), so that ``import racketopt``
#: (and the command's start, which a Ctrl-C may interrupt) does not load CasADi and every layer.
_WHERE = {
    "contact_summary": "analysis", "curve_for_config": "analysis", "first_peak_to_peak": "analysis",
    "impact_summary": "analysis", "modes": "analysis", "peak_to_peak_at": "analysis", "spectrum": "analysis",
    "sweet_spot_curve": "analysis",
    "PAPER": "config", "Config": "config", "ConfigError": "config", "ModelSpec": "config",
    "ParameterError": "config", "Params": "config", "SimSettings": "config", "from_dict": "config",
    "load_config": "config",
    "SolveResult": "optimize", "solve": "optimize", "verify": "optimize",
    "alpha_samples": "simulation", "simulate": "simulation", "simulate_many": "simulation",
}
_RENAMED = {"load_config": "load"}


def __getattr__(name: str):
    """A public name of :data:`__all__`, from its layer (imported now if it is not yet)."""
    layer = _WHERE.get(name)
    if layer is None:
        raise AttributeError(f"module 'racketopt' has no attribute {name!r}")
    value = getattr(import_module(f".{layer}", __name__), _RENAMED.get(name, name))
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_WHERE))


__all__ = [
    "Config", "ConfigError", "ModelSpec", "PAPER", "ParameterError", "Params", "SimSettings", "SolveResult",
    "alpha_samples", "contact_summary", "curve_for_config", "first_peak_to_peak", "from_dict", "impact_summary",
    "load_config", "modes", "peak_to_peak_at", "simulate", "simulate_many", "solve", "spectrum",
    "sweet_spot_curve", "verify", "__version__",
]
