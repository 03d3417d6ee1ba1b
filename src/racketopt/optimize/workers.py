"""Worker processes for independent runs of a design problem (the starts of a multi-start solve).

:func:`run_calls` spreads a list of calls over a pool of worker processes and this process:
the workers take calls from the front of the queue, this process from the back, and the
results come back in call order. A start is a call of plain data (config, scale, start point)
that builds its own fresh problem (:func:`racketopt.optimize.solver.fresh_problem`), so its
outcome is the same in whichever process it runs: IPOPT and CVODES are deterministic.

Processes start by forkserver where available, else spawn, never fork: the parent may hold
live threads (CasADi's thread maps, a web server) that a forked child would inherit half-way.
A worker ignores Ctrl-C (the caller handles it and stops the pool) and exits when the caller
dies, also while the caller is an unreaped zombie and while the worker is inside IPOPT
(:func:`die_with_caller`).
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import ctypes
import multiprocessing as mp
import multiprocessing.forkserver  # noqa: F401 - its alive pipe (die_with_caller)
import os
import signal
import sys
import threading
import time


def available_cores() -> int:
    """Cores this process may run on (its CPU affinity where the system tells it, else the CPU count)."""
    if hasattr(os, "sched_getaffinity"):
        return max(1, len(os.sched_getaffinity(0)))
    return os.cpu_count() or 1


def worker_count(requested: int, tasks: int) -> int:
    """Processes for ``tasks`` independent runs (this one included): ``requested`` (0 = one per core), at most
    one per task.

    Inside a process that is itself a worker of a pool (a batch case, a start), ``0`` means 1:
    the parallelism is already across those workers.
    """
    if requested == 0:
        requested = 1 if mp.parent_process() is not None else available_cores()
    return max(1, min(requested, tasks))


def mp_context(preload: str = "racketopt.optimize"):
    """Start method of the workers: forkserver where available (``preload`` imported in it, and the
    server started now, :func:`start_forkserver`), else spawn."""
    if "forkserver" in mp.get_all_start_methods():
        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload([preload])
        start_forkserver()
        return ctx
    return mp.get_context("spawn")


def start_forkserver() -> None:
    """Start the forkserver (if it is not running) with Ctrl-C ignored while it imports its preload.

    The server protects itself from Ctrl-C only after its imports (a second or two), and a terminal's
    Ctrl-C goes to the whole process group: one in that time printed the server's traceback over the
    run's one line. The ignored disposition is inherited through its exec; the caller's own handler
    is back as soon as the server is spawned (milliseconds).
    """
    if threading.current_thread() is not threading.main_thread():
        mp.forkserver.ensure_running()
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        mp.forkserver.ensure_running()
    finally:
        signal.signal(signal.SIGINT, previous)


def _die_with_parent() -> bool:
    """Linux: have the kernel kill this process (SIGKILL) when its parent dies; True when it will.

    The death signal needs no Python thread, so it works while compiled code (IPOPT, CVODES)
    holds the interpreter, and it fires for a parent that has died but not been reaped.
    """
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(1, int(signal.SIGKILL), 0, 0, 0) == 0  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        return False


def die_with_caller(caller: int) -> None:
    """In a pool worker: exit within seconds of the caller's death, even while it is unreaped.

    A forkserver worker's parent is the forkserver, which lives as long as anyone holds its
    "alive" pipe: the caller, and every worker it gave a copy to. Each worker closes its copy,
    so the caller's death (its file descriptors close even as a zombie) ends the forkserver,
    and the kernel's death signal (:func:`_die_with_parent`) ends the worker with it. Elsewhere
    a thread watches ``caller`` and the parent (it cannot see a zombie, nor run while compiled
    code holds the interpreter).
    """
    parent = os.getppid()
    server = getattr(mp.forkserver, "_forkserver", None) if hasattr(mp, "forkserver") else None
    fd = getattr(server, "_forkserver_alive_fd", None)
    if fd is not None:
        with contextlib.suppress(OSError):
            os.close(fd)
        server._forkserver_alive_fd = None
    if _die_with_parent():
        if os.getppid() != parent:  # the parent died before the death signal was set
            os._exit(0)
        return
    threading.Thread(target=_watch_caller, args=(caller, parent), daemon=True).start()


def _watch_caller(caller: int, parent: int):
    while True:
        time.sleep(0.5)
        try:
            os.kill(caller, 0)
            alive = os.getppid() == parent
        except OSError:
            alive = False
        if not alive:  # the caller died (or its forkserver did): do not linger as an orphan
            os._exit(0)


def _init_worker(caller: int) -> None:
    """Worker start: ignore Ctrl-C, exit when the caller ``caller`` (a pid) dies (:func:`die_with_caller`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    die_with_caller(caller)


@contextlib.contextmanager
def _without_main():
    """Hide the caller's ``__main__`` (its file and module name) while workers start.

    A spawn or forkserver child would otherwise run the caller's script again before its first
    task (a script without an ``if __name__ == "__main__":`` guard would start a solve in every
    worker, and a script read from stdin cannot be found); the workers run racketopt's
    functions only and need nothing from it.
    """
    main = sys.modules.get("__main__")
    if main is None:
        yield
        return
    saved = {name: main.__dict__[name] for name in ("__file__", "__spec__") if name in main.__dict__}
    main.__dict__.pop("__file__", None)
    main.__spec__ = None
    try:
        yield
    finally:
        main.__dict__.pop("__spec__", None)
        main.__dict__.update(saved)


@contextlib.contextmanager
def worker_pool(workers: int):
    """A pool of ``workers`` processes.

    Leaving the block normally waits for the pool; leaving it by an exception (Ctrl-C, a failed
    start) cancels what is queued and stops the workers without waiting for their runs.
    """
    pool = cf.ProcessPoolExecutor(workers, mp_context=mp_context(), initializer=_init_worker,
                                  initargs=(os.getpid(),))
    try:
        with _without_main():
            yield pool
    except BaseException:
        processes = list((getattr(pool, "_processes", None) or {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for p in processes:
            with contextlib.suppress(Exception):  # already gone
                p.terminate()
        raise
    pool.shutdown(wait=True)


def run_calls(pool: cf.Executor, workers: int, calls: list, done=None) -> list:
    """The results of ``calls`` (``(function, args)`` pairs), in order, run by ``pool`` and this process.

    ``workers`` threads of this process each hand the pool's workers one call at a time from the
    front of the list (so no worker holds a call it has not begun), while this process runs the
    calls from the back, until the two meet. ``done(i, result)`` is called here for each result in
    call order, as soon as it and all before it are known (also when this process is interrupted:
    those finished by then). The first exception of a call is raised here.
    """
    n = len(calls)
    lock = threading.Lock()
    ends = {"front": 0, "back": n - 1}  # the next call for the pool, for this process
    results: list = [None] * n
    ready = [threading.Event() for _ in range(n)]
    failures: list = []

    def take(end: str, step: int):
        with lock:
            if ends["front"] > ends["back"] or failures:
                return None
            i = ends[end]
            ends[end] += step
            return i

    def feed():
        while (i := take("front", 1)) is not None:
            fn, args = calls[i]
            try:
                results[i] = pool.submit(fn, *args).result()
            except BaseException as exc:  # noqa: BLE001 - raised in the caller's thread
                failures.append(exc)
            ready[i].set()

    feeders = [threading.Thread(target=feed, daemon=True) for _ in range(workers)]
    for th in feeders:
        th.start()
    reported = 0

    def report():
        nonlocal reported
        while reported < n and ready[reported].is_set():
            if failures:
                raise failures[0]
            if done is not None:
                done(reported, results[reported])
            reported += 1

    try:
        while (i := take("back", -1)) is not None:
            fn, args = calls[i]
            results[i] = fn(*args)
            ready[i].set()
            report()
        while reported < n:
            while not ready[reported].wait(0.2):  # a Ctrl-C delivered to another thread is seen here
                pass
            report()
    except BaseException:  # Ctrl-C: still report the calls that had finished, in order
        with contextlib.suppress(Exception):
            report()
        raise
    return results
