"""CVODES' named rows (racketopt.simulation.integrators.run_outputs) against the same integration returning every
state and output (run_impacts with its states): the same digits, in one stack and split into stacks."""

from __future__ import annotations

import numpy as np
import pytest

from racketopt.config import ModelSpec, Params, SimSettings
from racketopt.model.equations import N_STATES, OUTPUT_NAMES, STATE_NAMES
from racketopt.simulation.integrators import STACK_POINTS, run_impacts, run_outputs

SETTINGS = SimSettings(duration=0.005, samples=251, window=0.005)


@pytest.mark.parametrize("contact", ["linear", "unilateral"])
@pytest.mark.parametrize("points", [5, STACK_POINTS + 19])
def test_named_rows_are_the_rows_of_the_whole_run(contact, points):
    spec = ModelSpec("reciprocal", contact)
    ps = np.linspace(-0.18, 0.18, points)
    names = ("alpha", "hand_force", "delta1", "v1", "x2", "alpha")   # outputs, states, a name twice
    got = run_outputs(Params(), ps, spec, SETTINGS, 0.005, 250, names)
    _alpha, states, outputs = run_impacts(Params(), ps, spec, SETTINGS, 0.005, 250, with_states=True)
    for name in set(names):
        want = (outputs[OUTPUT_NAMES.index(name)::len(OUTPUT_NAMES)] if name in OUTPUT_NAMES
                else states[STATE_NAMES.index(name)::N_STATES])
        assert got[name].shape == (points, 251) and np.array_equal(got[name], want), name
