"""Shared test helpers: the independent exact solution (tests/reference.py) as a fixture."""

from __future__ import annotations

import importlib.util
import os
import sys
from pathlib import Path

import pytest
from hypothesis import settings

#: Hypothesis profiles of the fuzz suite: "ci" (default, bounded) and "long" (by hand:
#: HYPOTHESIS_PROFILE=long python -m pytest -q tests/hostile -k fuzz).
# the default profile is derandomized: the same examples on every run, so that CI is repeatable
# (HYPOTHESIS_PROFILE=long explores with fresh random examples)
settings.register_profile("ci", max_examples=25, deadline=None, print_blob=True, derandomize=True)
settings.register_profile("long", max_examples=1500, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))

TESTS = Path(__file__).resolve().parent
ROOT = TESTS.parent
PAPER_CONFIG = ROOT / "configs" / "paper_baseline.yaml"


def load_module(path: Path, name: str):
    """A Python file as a module (tests/ and benchmarks/ are not packages), loaded once."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


def load_reference():
    """tests/reference.py as a module, without needing tests/ to be a package."""
    return load_module(TESTS / "reference.py", "racketopt_tests_reference")


@pytest.fixture(scope="session")
def ref():
    """The exact matrix-exponential solution of the linear model (independent of racketopt)."""
    return load_reference()


@pytest.fixture(scope="session")
def paper_config_path() -> Path:
    return PAPER_CONFIG


#: A racket given by its spec sheet (a Babolat Pure Drive on a 27 in frame) on the lumped model, unilateral contact with
#: ball losses; ``{formulation}`` to fill in. Tests add their own sections after it.
PURE_DRIVE_YAML = """
name: pure_drive
model: {{kind: lumped, formulation: {formulation}, contact: unilateral, ball_restitution: 0.83}}
racket:
  head_size_in2: 100
  pattern: 16x19
  string_tension_lb: 55
  spec: {{mass_g: 318, balance_cm: 33.0, swingweight_kgcm2: 320, ra: 71}}
"""


@pytest.fixture(scope="session")
def pure_drive_yaml():
    """``pure_drive_yaml(formulation="reciprocal")``: the YAML text of :data:`PURE_DRIVE_YAML`."""
    return lambda formulation="reciprocal": PURE_DRIVE_YAML.format(formulation=formulation)


#: The shipped Pure Drive (RA 71) given to the frame model.
PURE_DRIVE_CONFIG = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"


def frame_config(changes: dict | None = None):
    """The shipped Pure Drive as a frame config, with dotted ``changes``."""
    import racketopt as ro
    return ro.load_config(PURE_DRIVE_CONFIG).with_changes({"model.kind": "frame", **(changes or {})})


@pytest.fixture(scope="session", name="frame_config")
def frame_config_fixture():
    """``frame_config(changes)``: the shipped Pure Drive as a frame config (a fixture: test files cannot
    import from conftest, whose module name the sub-folders' conftests share)."""
    return frame_config


@pytest.fixture(scope="session")
def load_script():
    """``load_script(path, name)``: a Python file (a benchmark script) as a module."""
    return load_module


@pytest.fixture(scope="session")
def frame_pure_drive():
    """The shipped Pure Drive as a hand-held frame model (default setup)."""
    from racketopt.model.frame.model import build_frame, sheet_of
    cfg = frame_config()
    return build_frame(sheet_of(cfg), cfg.frame)
