"""One run at a time per output folder: an exclusive lock on ``<out>/.lock``.

A study run holds the lock from before it reads ``results.jsonl`` until its last file is
written, so two runs on one folder (two ``racketopt batch ... --resume`` started at once)
cannot both run every case: the second is refused at once, as bad input, naming the process
that holds the folder. The lock is an ``flock`` on an open file: the kernel releases it when
its process ends, however it ends (even SIGKILL), so a killed run never blocks the next one.
The file itself stays (removing it while another run opens it would let two runs lock two
different files), except in a folder the run made itself and left empty, after a bad input or a
Ctrl-C (:func:`run_lock`): no folder holding only ``.lock`` is left behind.

Every command that writes an output folder (simulate, sweep, compare, solve, pareto, match,
report, fit, reproduce, batch) holds this lock while it runs.
"""

from __future__ import annotations

import contextlib
import os
import socket
from collections.abc import Iterator
from pathlib import Path

from ..errors import BAD_INPUT_ERRORS, ConfigError

try:
    import fcntl  # POSIX only: elsewhere runs are not locked
except ImportError:  # pragma: no cover - Windows
    fcntl = None

LOCK_FILE = ".lock"


def _holder(fd: int) -> str:
    """`` (pid N on HOST)`` of the run that holds the lock, as it wrote it ("" when unknown)."""
    try:
        text = os.pread(fd, 200, 0).decode("utf-8", "replace").split()
    except OSError:
        return ""
    return f" (pid {text[0]} on {text[1]})" if len(text) >= 2 else ""


@contextlib.contextmanager
def folder_lock(out: str | Path) -> Iterator[Path]:
    """Hold the lock of the output folder ``out`` (made if missing) for the ``with`` block.

    Yields
    ------
    Path
        The lock file; it holds ``<pid> <host>`` of the run that holds it.

    Raises
    ------
    ConfigError
        When another run holds the folder (it is not waited for), or the folder cannot be written.
    """
    out = Path(out)
    path = out / LOCK_FILE
    fd = _locked(out, path)
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()} {socket.gethostname()}\n".encode(), 0)
        yield path
    finally:
        os.close(fd)  # releases the lock


def _locked(out: Path, path: Path, tries: int = 3) -> int:
    """An open descriptor of ``path`` that holds its lock, and is still the file at ``path``: a run
    that removed its folder's lock file (:func:`run_lock`) while this one opened it is tried again."""
    for _ in range(tries):
        try:
            out.mkdir(parents=True, exist_ok=True)
            fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o666)
        except OSError as exc:
            raise ConfigError(str(out), None, "", f"cannot be written: {exc.strerror or exc}") from None
        if fcntl is None:
            return fd
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = _holder(fd)
            os.close(fd)
            raise ConfigError(str(out), None, "", f"is in use by another run{holder}: wait for it to "
                              "end, or give another --out") from None
        try:
            same = os.stat(path).st_ino == os.fstat(fd).st_ino
        except OSError:
            same = False
        if same:
            return fd
        os.close(fd)
    raise ConfigError(str(out), None, "", "its lock file keeps being removed by another run: give another --out")


@contextlib.contextmanager
def run_lock(out: str | Path) -> Iterator[Path]:
    """:func:`folder_lock` for one command's run: a bad input found, or a Ctrl-C, while it holds the
    lock, in a folder the run made and wrote nothing into, leaves no folder behind, nor the parents
    it made for it (bad input writes nothing; an interrupted run keeps what it wrote). The folders
    are removed while the lock is held.

    Yields
    ------
    Path
        The output folder.

    Raises
    ------
    ConfigError
        When another run holds the folder (it is not waited for), or the folder cannot be written.
    """
    out = Path(out)
    made = [folder for folder in (out, *out.parents) if not folder.exists()]   # deepest first
    with folder_lock(out):
        try:
            yield out
        except (*BAD_INPUT_ERRORS, KeyboardInterrupt):
            if made:
                _remove_if_only_lock(made)
            raise


def _remove_if_only_lock(made: list[Path]) -> None:
    """Remove the folders ``made`` (deepest first) if the deepest holds nothing but its lock file."""
    out = made[0]
    try:
        if [p.name for p in out.iterdir()] != [LOCK_FILE]:
            return
        (out / LOCK_FILE).unlink()
        for folder in made:
            folder.rmdir()           # only empty ones: a parent another run has written into stays
    except OSError:
        pass
