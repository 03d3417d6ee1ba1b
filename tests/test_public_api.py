"""The public API keeps working: every documented name imports, every command answers --help."""

from __future__ import annotations

import subprocess
import sys

import pytest

import racketopt as ro
from racketopt.cli import COMMANDS, main

#: Names the README's Python API section uses, by module.
DOCUMENTED = {
    "racketopt.optimize": ("solve", "verify", "solve_and_write", "SolveResult", "parametric_sensitivity"),
    "racketopt.batch": ("load_study", "make_study", "run_study"),
    "racketopt.calibrate": ("fit", "load_measurements", "write_outputs", "synthetic_measurements"),
    "racketopt.report": ("load_target", "write_report"),
    "racketopt.config": ("Config", "load", "loads", "from_dict", "Params", "ModelSpec", "SimSettings"),
}

#: Every command of the README's command table.
README_COMMANDS = ("simulate", "sweep", "modes", "spec", "compare", "solve", "pareto", "match", "report", "batch",
                   "fit", "reproduce", "validate", "explore")


@pytest.mark.parametrize("name", ro.__all__)
def test_every_name_of_all_imports(name):
    assert getattr(ro, name) is not None


@pytest.mark.parametrize("module, names", DOCUMENTED.items())
def test_documented_names_import(module, names):
    mod = __import__(module, fromlist=list(names))
    for name in names:
        assert callable(getattr(mod, name)) or isinstance(getattr(mod, name), type), (module, name)


def test_simulate_is_the_function():
    """``ro.simulate`` is the function; the simulation layer is a package of its own."""
    import racketopt.simulation as sim

    assert callable(ro.simulate) and ro.simulate is sim.simulate


def test_the_command_table_holds_every_documented_command():
    assert tuple(c.name for c in COMMANDS) == README_COMMANDS


@pytest.mark.parametrize("command", README_COMMANDS)
def test_every_command_answers_help(command, capsys):
    with pytest.raises(SystemExit) as stop:
        main([command, "--help"])
    assert stop.value.code == 0
    out = capsys.readouterr().out
    assert out.startswith(f"usage: racketopt {command}")


def test_python_m_racketopt_help_lists_the_commands():
    proc = subprocess.run([sys.executable, "-m", "racketopt", "--help"], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0
    for command in README_COMMANDS:
        assert command in proc.stdout


def test_no_module_is_shadowed_by_a_name_of_its_package():
    """``import racketopt.x.y as m`` gives the module y, never a function its package exports."""
    import importlib
    import pkgutil
    import sys

    layers = [p.name for p in pkgutil.iter_modules(ro.__path__) if p.ispkg]
    for layer in layers:
        pkg = importlib.import_module(f"racketopt.{layer}")
        for sub in pkgutil.iter_modules(pkg.__path__):
            full = f"racketopt.{layer}.{sub.name}"
            importlib.import_module(full)
            assert getattr(pkg, sub.name) is sys.modules[full], full
