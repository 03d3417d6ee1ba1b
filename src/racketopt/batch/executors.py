"""Where the cases run: a process pool, this process, any executor, or a Dask cluster.

:func:`execute` submits the cases' tasks (at most a few per worker at a time) and yields each
record as its case finishes; a failure of the executor itself (a worker died, the cluster
went away) ends the study with :class:`StudyInterrupted`, the finished cases kept.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import os
import signal
import sys
from collections.abc import Iterator

from ..config import ConfigError
from ..optimize.workers import die_with_caller, mp_context as worker_context
from .worker import run_case


class StudyInterrupted(RuntimeError):
    """The executor failed (a worker died, the cluster went away): resume to go on."""


def mp_context():
    """Start method of the worker processes: forkserver where available, else spawn.

    Never fork: the parent may hold live threads (CasADi's thread maps, a Dask client,
    IPOPT) and CasADi objects that a forked child would inherit half-way; forkserver
    children start from a clean single-threaded server that has imported racketopt once.
    """
    return worker_context("racketopt.batch")  # the server started with Ctrl-C ignored while it imports


def init_worker(main_pid: int, log_path: str | None):
    """Process-pool worker start: ignore Ctrl-C (the main process handles it), send CasADi's
    diagnostics to the study's workers.log, and exit when the main process dies."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if log_path:
        fd = os.open(log_path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o666)
        os.dup2(fd, 1)
        os.dup2(fd, 2)
        os.close(fd)
    die_with_caller(main_pid)


def process_pool(workers: int, log_path: str) -> cf.ProcessPoolExecutor:
    """A pool of ``workers`` processes (forkserver or spawn) that print into ``log_path``."""
    return cf.ProcessPoolExecutor(workers, mp_context=mp_context(), initializer=init_worker,
                                  initargs=(os.getpid(), log_path))


class InlineExecutor(cf.Executor):
    """Run each case at submit time in this process (``workers=0``)."""

    def submit(self, fn, /, *args, **kwargs):
        fut: cf.Future = cf.Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001
            fut.set_exception(exc)
        return fut


def dask_executor(address: str):
    """(client, executor) of the Dask scheduler at ``address``; bad input when it cannot be used."""
    try:
        from dask.distributed import Client  # optional dependency: racketopt[dask]
    except ImportError:
        raise ConfigError("--scheduler", None, "", "Dask is not installed: pip install 'racketopt[dask]'") from None
    try:
        client = Client(address, timeout="20s")
    except Exception as exc:  # noqa: BLE001 - any failure to connect is bad input
        raise ConfigError("--scheduler", None, "", f"cannot reach the Dask scheduler at {address}: {exc}") from None
    return client, client.get_executor(pure=False)  # every case runs, even one Dask has seen


def capacity(executor, default: int) -> int:
    """How many cases the executor runs at once (Dask: its worker threads)."""
    client = getattr(executor, "_client", None)
    if client is not None:
        try:
            return max(1, sum(client.nthreads().values()))
        except Exception:  # noqa: BLE001
            return default
    return int(getattr(executor, "_max_workers", default) or default)


@contextlib.contextmanager
def _main_importable():
    """Hide a ``__main__.__file__`` that is no file (a script read from stdin) while worker
    processes start: spawn and forkserver children would try to run it and die."""
    main = sys.modules.get("__main__")
    path = getattr(main, "__file__", None)
    if path is None or getattr(main, "__spec__", None) is not None or os.path.isfile(path):
        yield
        return
    del main.__file__
    try:
        yield
    finally:
        main.__file__ = path


def execute(tasks: list[dict], executor: cf.Executor, in_flight_max: int) -> Iterator[dict]:
    """Records of the tasks as they finish; at most ``in_flight_max`` submitted at a time."""
    queue = iter(tasks)
    in_flight: dict[cf.Future, dict] = {}

    def fill():
        while len(in_flight) < in_flight_max:
            task = next(queue, None)
            if task is None:
                return
            with _main_importable():  # a process pool starts its workers in submit
                in_flight[executor.submit(run_case, task)] = task

    try:
        fill()
        while in_flight:
            done, _ = cf.wait(list(in_flight), return_when=cf.FIRST_COMPLETED)
            for fut in done:
                task = in_flight.pop(fut)
                try:
                    record = fut.result()
                except cf.CancelledError:
                    raise StudyInterrupted(f"case {task['case']['index'] + 1} was cancelled") from None
                except Exception as exc:  # noqa: BLE001 - the executor, not the case, failed
                    raise StudyInterrupted(f"the executor failed on case {task['case']['index'] + 1}: "
                                           f"{type(exc).__name__}: {exc}".splitlines()[0]) from None
                yield record
            fill()
    finally:
        for fut in in_flight:
            fut.cancel()


def shutdown(executor: cf.ProcessPoolExecutor, abort: bool):
    """Shut a process pool down; on ``abort`` without waiting for the cases in flight."""
    if not abort:
        executor.shutdown(wait=True)
        return
    processes = list((getattr(executor, "_processes", None) or {}).values())
    executor.shutdown(wait=False, cancel_futures=True)
    for p in processes:  # the cases in flight are not recorded: do not wait for them
        with contextlib.suppress(Exception):  # already gone
            p.terminate()
