"""Parallel starts: a solve on several processes gives exactly the serial solve's result.

The reference is the same config solved with ``design.solver.workers: 1`` (every start one
after the other in this process): the parallel solve must agree with it bit for bit (designs,
objectives, statuses, iterations, multipliers, parameter sensitivities, verified values), also
when one process runs several starts in a row, and when the caller is a script read from stdin
without a ``__main__`` guard.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import pytest

from racketopt.config import ConfigError, from_dict, loads
from racketopt.optimize import solve
from racketopt.optimize.workers import available_cores, run_calls, worker_count, worker_pool

#: Two variables, one impact point, three starts: on two processes one of them runs two starts in a row.
PROBLEM = {
    "name": "parallel_starts",
    "model": {"formulation": "paper", "contact": "linear"},
    "design": {"variables": {"k2": [1.4e5, 4.2e5], "k3": [3.0e4, 1.2e5]},
               "objective": {"name": "min_peak", "p": 0.125},
               "solver": {"starts": 3, "seed": 0}},
}


def _config(workers: int):
    d = json.loads(json.dumps(PROBLEM))
    d["design"]["solver"]["workers"] = workers
    return from_dict(d)


def _comparable(result) -> dict:
    """Everything a solve reports, without its wall time (as exact JSON: floats round-trip)."""
    d = result.as_dict()
    d["solver"].pop("wall_time_s")
    return json.loads(json.dumps(d, default=str))


@pytest.fixture(scope="module")
def serial():
    return solve(_config(1), log=lambda *a: None)


def test_parallel_and_serial_solves_agree(serial):
    lines = []
    parallel = solve(_config(2), log=lines.append)
    assert any("3 starts on 2 processes" in line for line in lines)
    assert serial.status == parallel.status == "optimal", (serial.message, parallel.message)
    assert [s.__dict__ for s in parallel.starts] == [s.__dict__ for s in serial.starts]
    assert parallel.optimum == serial.optimum and parallel.values == serial.values
    assert parallel.nlp_objective == serial.nlp_objective
    assert parallel.multipliers == serial.multipliers and parallel.envelope == serial.envelope
    assert parallel.optimum_verified.objective == serial.optimum_verified.objective
    assert parallel.baseline_verified.objective == serial.baseline_verified.objective
    assert _comparable(parallel) == _comparable(serial)
    # the log gives the starts in start order, as the serial solve does
    assert [line.split(":")[0].strip() for line in lines if "start " in line and "/3" in line] == \
        ["start 1/3", "start 2/3", "start 3/3"]


STDIN_SCRIPT = """
import json
from racketopt.config import from_dict
from racketopt.optimize import solve
problem = json.loads({problem!r})
problem["design"]["solver"]["workers"] = 2
r = solve(from_dict(problem), log=lambda *a: None)
d = r.as_dict()
d["solver"].pop("wall_time_s")
print(json.dumps(d, default=str))
"""


def test_a_script_from_stdin_without_a_main_guard_solves_in_parallel(serial, tmp_path):
    """The workers must not run the caller's script again (it has no guard, and no file)."""
    script = STDIN_SCRIPT.format(problem=json.dumps(PROBLEM))
    out = subprocess.run([sys.executable, "-"], input=script, capture_output=True, text=True, timeout=300,
                         cwd=tmp_path, env={**os.environ, "MPLBACKEND": "Agg"}, check=False)
    assert out.returncode == 0, out.stderr[-2000:]
    assert json.loads(out.stdout.strip().splitlines()[-1]) == _comparable(serial)


def test_worker_count():
    cores = available_cores()
    assert worker_count(0, 100) == cores
    assert worker_count(0, 1) == 1
    assert worker_count(3, 2) == 2 and worker_count(1, 10) == 1 and worker_count(2, 10) == 2
    with worker_pool(1) as pool:  # inside a worker "all cores" means 1: the parallelism is across workers
        assert pool.submit(worker_count, 0, 100).result() == 1
        assert pool.submit(worker_count, 2, 100).result() == 2


def test_run_calls_keeps_the_order_and_uses_both_ends():
    calls = [(pow, (i, 2)) for i in range(7)] + [(os.getpid, ())] * 2
    seen = []
    with worker_pool(1) as pool:
        results = run_calls(pool, 1, calls, lambda i, r: seen.append(i))
    assert results[:7] == [i * i for i in range(7)]
    assert seen == list(range(len(calls)))
    assert results[-1] == os.getpid()  # the last call is this process's first


def test_run_calls_raises_the_first_failure():
    calls = [(math.sqrt, (4.0,)), (divmod, (1, 0)), (math.sqrt, (9.0,))]
    with pytest.raises(ZeroDivisionError), worker_pool(1) as pool:
        run_calls(pool, 1, calls)


@pytest.mark.parametrize("value, message", [("-1", "design.solver.workers"), ("1.5", "design.solver.workers"),
                                            ("300", "design.solver.workers")])
def test_workers_key_is_validated(tmp_path, value, message):
    text = ("name: w\nmodel: {formulation: paper, contact: linear}\n"
            "design:\n  variables: {k3: [3.0e+4, 1.2e+5]}\n  objective: {name: min_peak, p: 0.125}\n"
            f"  solver: {{workers: {value}}}\n")
    with pytest.raises(ConfigError, match=message):
        loads(text, str(tmp_path / "w.yaml"), "w")


def test_workers_default_is_all_cores(tmp_path):
    text = ("name: w\nmodel: {formulation: paper, contact: linear}\n"
            "design:\n  variables: {k3: [3.0e+4, 1.2e+5]}\n  objective: {name: min_peak, p: 0.125}\n")
    assert loads(text, str(tmp_path / "w.yaml"), "w").design.solver.workers == 0


def test_the_forkserver_starts_with_ctrl_c_ignored(monkeypatch):
    """A terminal's Ctrl-C (to the whole process group) while the forkserver imported its preload printed the
    server's traceback over the run's one line: the server is spawned with SIGINT ignored (inherited through its
    exec), and the caller's handler is back right after."""
    import multiprocessing.forkserver
    import signal

    from racketopt.optimize import workers

    seen = []
    monkeypatch.setattr(multiprocessing.forkserver, "ensure_running",
                        lambda: seen.append(signal.getsignal(signal.SIGINT)))
    before = signal.getsignal(signal.SIGINT)
    ctx = workers.mp_context()
    if ctx.get_start_method() != "forkserver":
        pytest.skip("no forkserver on this platform")
    assert seen == [signal.SIG_IGN] and signal.getsignal(signal.SIGINT) is before
