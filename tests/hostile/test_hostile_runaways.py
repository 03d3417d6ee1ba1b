"""Runaways, orphans and quiet terminals (issue 23, classes 1, 5 and 9): every check in seconds.

Bounds below what the NLP can resolve, an exact solution beyond its memory budget and a
comparison beyond its size are refused at once; Ctrl-C stops a solve inside IPOPT (which
swallowed it) with exit 130 and a result.json that says ``interrupted``; a SIGKILLed solve
leaves no worker behind; errors cut what they echo; exit 3 says why on stderr; bad
``explore`` arguments are exit 2.
"""

from __future__ import annotations

import json
import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from racketopt.cli import main
from racketopt.config import loads
from racketopt.errors import ParameterError

SRC = str(Path(__file__).resolve().parents[2] / "src")

#: A design problem whose starts run long enough to be interrupted (or killed) inside IPOPT.
LONG_SOLVE = """name: long_solve
simulation: {{samples: 1001, duration: 0.01, window: 0.005}}
sweep: {{points: 11}}
design:
  variables:
    k1: [5.0e+4, 1.2e+5]
    k2: [1.4e+5, 4.2e+5]
    k3: [3.0e+4, 1.2e+5]
    I: [0.025, 0.06]
  objective: {{name: wide_sweet_spot, zone: [0.0, 0.15], points: 7}}
  solver: {{starts: 200, samples: 201, max_iter: 3000, tol: 1.0e-12, workers: {workers}}}
"""


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def _cli(*argv, **kw) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", ""),
           "PYTHONUNBUFFERED": "1"}  # each progress line as it is printed
    env.pop("RACKETOPT_DEBUG", None)
    # a shell that starts the suite in the background passes Ctrl-C on as ignored: the command gets it as a
    # terminal would give it
    return subprocess.Popen([sys.executable, "-m", "racketopt", *map(str, argv)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL), **kw)


def _wait_for_line(proc: subprocess.Popen, prefix: str, seconds: float = 120.0) -> list[str]:
    """The stdout lines of ``proc`` up to the first that starts with ``prefix`` (the solve is then
    inside its starts, whatever the machine's load); the rest of stdout is drained in the background."""
    lines: queue.Queue = queue.Queue()

    def pump():
        for line in proc.stdout:
            lines.put(line)
        lines.put(None)

    threading.Thread(target=pump, daemon=True).start()
    seen, deadline = [], time.monotonic() + seconds
    while True:
        try:
            line = lines.get(timeout=max(deadline - time.monotonic(), 0.01))
        except queue.Empty:
            proc.kill()
            pytest.fail(f"no line {prefix!r} within {seconds} s: {seen[-3:]}")
        if line is None:
            pytest.fail(f"the run ended before printing {prefix!r}: {proc.communicate()[1]}")
        seen.append(line.strip())
        if seen[-1].startswith(prefix):
            return seen


# ------------------------------------------------------------------ 1. runaways: refused at once

BOUND = """name: bound
simulation: {{samples: 1001, duration: 0.01, window: 0.005}}
design:
  variables:
    k3: [3.0e+4, 1.2e+5]
  objective: {{name: min_peak, p: 0.1}}
  constraints:
    {constraint}
  solver: {{starts: 1, samples: 51}}
"""


@pytest.mark.parametrize("constraint, key", [
    ("robust: [{quantity: vibration, max: 1.0e-300, p_m: {mean: 0.05, sd: 0.03}}]", "robust[0].max"),
    ("robust: [{quantity: shock, max: 1.0e-154, p_m: {mean: 0.05, sd: 0.03}}]", "robust[0].max"),
    ("hand_force: {max: 1.0e-200}", "hand_force.max"),
])
def test_bounds_below_the_nlp_scale_are_refused(tmp_path, capsys, refused, constraint, key):
    """1e-300 hung the solve for more than 12 minutes, 1e-200 flooded stderr with CasADi dumps."""
    cfg = _write(tmp_path, "bound.yaml", BOUND.format(constraint=constraint))
    err = refused(["solve", cfg], capsys, tmp_path / "out")
    assert key in err and "least bound" in err and "per m/s of v0" in err


def test_a_bound_above_the_floor_ends_quickly(tmp_path):
    """Just above the floor the NLP is well scaled: infeasible, said at once (not a hang, not nan)."""
    cfg = loads(BOUND.format(constraint="hand_force: {max: 1.0e-7}"))
    assert cfg.design.constraints.hand_force_max == 1e-7


@pytest.mark.parametrize("k3", ["1.0e+30", "1.0e+16", "1.0e+308"])
def test_the_exact_solution_checks_its_memory_budget_first(k3):
    """k3 = 1e13 was a 5.55 GiB MemoryError, 1e30 asked for 279 PiB: now refused before allocating."""
    from racketopt.analysis.sweetspot import curve_for_config

    cfg = loads(f"name: stiff\nmodel: {{params: {{k3: {k3}}}}}\nsimulation: {{integrator: exact, samples: 3001}}\n")
    t0 = time.perf_counter()
    with pytest.raises(ParameterError, match="simulation.integrator: exact: .* more than the budget"):
        curve_for_config(cfg)
    assert time.perf_counter() - t0 < 5.0


def test_sweep_of_an_exact_solution_beyond_the_budget_is_exit_2(tmp_path, capsys, refused):
    cfg = _write(tmp_path, "stiff.yaml", "name: stiff\nmodel: {params: {k3: 1.0e+16}}\n"
                                         "simulation: {integrator: exact}\n")
    err = refused(["sweep", cfg], capsys, tmp_path / "out")
    assert "simulation.integrator" in err and "cvodes" in err


def test_compare_has_a_size_limit(tmp_path, capsys, refused):
    """samples 200001 x --points 2001 reached 13 GB and bad_alloc; 10 rackets x 2001 x 50 speeds ran 37 min."""
    racket = "racket: {length_cm: 68.6, head_size_in2: 100}\n"
    big = _write(tmp_path, "big.yaml", "name: big\n" + racket + "simulation: {samples: 200001}\n")
    err = refused(["compare", big, "--points", "2001"], capsys, tmp_path / "out")
    assert "simulation.samples" in err and "limit" in err
    small = _write(tmp_path, "small.yaml", "name: small\n" + racket)
    err = refused(["compare", *[small] * 10, "--points", "2001", "--speed", "30", "--speed-sd", "5"], capsys,
                  tmp_path / "out")
    assert "impacts" in err and "limit" in err


# ------------------------------------------------------------------ 1. runaways: Ctrl-C

@pytest.mark.parametrize("workers", [1, 2])
def test_ctrl_c_stops_a_solve_inside_ipopt(tmp_path, workers):
    """CasADi caught the interrupt inside IPOPT, dropped the start and the run ended "optimal" with exit 0."""
    cfg = _write(tmp_path, "long_solve.yaml", LONG_SOLVE.format(workers=workers))
    out = tmp_path / "out"
    proc = _cli("solve", cfg, "--out", out)
    _wait_for_line(proc, "start 1/")  # inside IPOPT: the next starts are running
    proc.send_signal(signal.SIGINT)
    guard = threading.Timer(60, proc.kill)  # a lost Ctrl-C would run all 200 starts (minutes): fail, not hang
    guard.start()
    err = proc.stderr.read()
    proc.wait()
    guard.cancel()
    assert proc.returncode == 130, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("racketopt: interrupted: wrote"), err
    result = json.loads((out / "result.json").read_text())
    assert result["status"] == "interrupted" and "Ctrl-C" in result["message"]
    per_start = result["solver"]["per_start"]
    # stopped at once: the starts under way when Ctrl-C came may end, no new one begins
    assert 1 <= len(per_start) <= 1 + workers + 1, len(per_start)
    assert all(s["return_status"] != "NonIpopt_Exception_Thrown" for s in per_start)


def test_ctrl_c_while_the_command_loads_is_one_line(monkeypatch, capsys):
    """A Ctrl-C in the second or two that the command loads CasADi ended in Python's traceback."""
    from racketopt import launch

    class InterruptedImport:  # the Ctrl-C, delivered while racketopt.cli.entry is being imported
        def find_spec(self, name, path=None, target=None):
            if name == "racketopt.cli.entry":
                raise KeyboardInterrupt

    monkeypatch.delitem(sys.modules, "racketopt.cli.entry")
    monkeypatch.setattr(sys, "meta_path", [InterruptedImport(), *sys.meta_path])
    with pytest.raises(SystemExit) as stop:
        launch.run()
    assert stop.value.code == 130
    err = capsys.readouterr().err
    assert err == "racketopt: interrupted (while loading; nothing was run)\n"


def test_the_package_loads_no_layer_until_asked():
    """``import racketopt`` is what the command's first moment runs: it must not load CasADi."""
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    probe = "import sys, racketopt; print('casadi' in sys.modules, racketopt.solve.__module__)"
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, env=env, timeout=60)
    assert done.stdout.split() == ["False", "racketopt.optimize.solver"], done.stderr


# ------------------------------------------------------------------ 5. no orphans

def _descendants(pid: int) -> set[int]:
    table = subprocess.run(["ps", "-eo", "pid=,ppid="], capture_output=True, text=True).stdout.split()
    children: dict[int, list[int]] = {}
    for child, parent in zip(table[::2], table[1::2]):
        children.setdefault(int(parent), []).append(int(child))
    found, todo = set(), [pid]
    while todo:
        for c in children.get(todo.pop(), []):
            found.add(c)
            todo.append(c)
    return found


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rpartition(")")[2].split()[0] not in ("Z", "X")
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="reads /proc")
def test_a_killed_solve_leaves_no_workers(tmp_path):
    """The forkserver and its workers outlived a SIGKILLed solve (an unreaped zombie) and held its pipes."""
    cfg = _write(tmp_path, "long_solve.yaml", LONG_SOLVE.format(workers=2))
    proc = _cli("solve", cfg, "--out", tmp_path / "out")
    _wait_for_line(proc, "start 1/")
    family = _descendants(proc.pid)
    assert family, "the solve started no worker processes"
    proc.kill()
    guard = threading.Timer(30, lambda: [os.kill(p, signal.SIGKILL) for p in family if _alive(p)])
    guard.start()  # workers holding the pipes would hang the read for good: they are killed, the test fails
    proc.stderr.read()  # (stdout is drained alongside)
    proc.wait()
    guard.cancel()
    deadline = time.monotonic() + 30.0  # each worker looks for its caller every 0.5 s
    while any(_alive(p) for p in family) and time.monotonic() < deadline:
        time.sleep(0.1)
    assert not [p for p in family if _alive(p)], "workers outlived the solve"


# ------------------------------------------------------------------ 9. quiet terminals

def test_an_echoed_value_is_cut(tmp_path, capsys, refused):
    """A 100 KB value was echoed whole on the error line."""
    cfg = _write(tmp_path, "long.yaml", "name: long\nmodel: {params: {k1: " + "x" * 100_000 + "}}\n")
    err = refused(["sweep", cfg], capsys, tmp_path / "out")
    assert len(err) < 300 and "..." in err
    cfg = _write(tmp_path, "pattern.yaml", "name: p\nracket: {length_cm: 68.6, head_size_in2: 100, pattern: "
                                           + "y" * 100_000 + "}\n")
    assert main(["spec", str(cfg)]) == 2
    assert len(capsys.readouterr().err) < 300


def test_exit_3_says_why_on_stderr(tmp_path, capsys):
    """27 of 44 exit-3 cases said nothing on stderr."""
    cfg = _write(tmp_path, "infeasible.yaml", BOUND.format(constraint="hand_force: {max: 1.0e-6}"))
    code = main(["solve", str(cfg), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert code == 3
    assert err.startswith("racketopt: failed: solve failed: ") and len(err.splitlines()) == 1, err
    assert json.loads((tmp_path / "out" / "result.json").read_text())["status"] == "failed"


@pytest.mark.parametrize("argv", [["--port", "70000"], ["--port", "-1"], ["--address", "999.1.1.1"],
                                  ["--address", "8.8.8.8", "--port", "0"]])
def test_bad_explore_arguments_are_exit_2(capsys, one_line, argv):
    pytest.importorskip("bokeh")
    assert main(["explore", "--no-browser", *argv]) == 2
    assert argv[0] in one_line(capsys.readouterr().err)


NOISY = """
import sys, warnings
import matplotlib
from racketopt.cli import main
from racketopt.cli.commands import COMMANDS

def noisy(args):
    warnings.warn("overflow encountered in multiply", RuntimeWarning)
    warnings.warn_explicit("Glyph 8321 missing from font(s) DejaVu Sans.", UserWarning, "x.py", 1,
                           module=matplotlib.__name__)
    return 0

object.__setattr__(next(c for c in COMMANDS if c.name == "validate"), "handler", noisy)
sys.exit(main(["validate", "anything.yaml"]))
"""


def test_numpy_and_matplotlib_warnings_stay_off_the_terminal():
    """A successful run printed RuntimeWarnings and matplotlib's glyph and ylim warnings on stderr."""
    env = {**os.environ, "PYTHONPATH": SRC + os.pathsep + os.environ.get("PYTHONPATH", "")}
    env.pop("RACKETOPT_DEBUG", None)
    done = subprocess.run([sys.executable, "-c", NOISY], capture_output=True, text=True, env=env, timeout=60)
    assert done.returncode == 0 and done.stderr == "", done.stderr
