"""Ctrl-C through compiled code: a run stops at the next compiled call even where the key was lost.

CasADi checks for Ctrl-C inside IPOPT and CVODES and turns it into an error (IPOPT's
``NonIpopt_Exception_Thrown``, a ``RuntimeError``) that the caller may take for a failed start or
integration; under load a Ctrl-C has also been seen to vanish on the way into the starts, the
solve then running all its starts. :func:`interruptible` records every Ctrl-C in a flag as well
as raising it: a Ctrl-C that did not reach the caller as :class:`KeyboardInterrupt` is raised
when the compiled call it was lost in ends, or at the latest when the next one begins.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import threading

#: Ctrl-C seen by :func:`_record`, not yet known to have reached the caller.
_pending = threading.Event()


def _record(signum, frame):
    """The SIGINT handler of an :func:`interruptible` block: remember, then interrupt as Python does."""
    _pending.set()
    raise KeyboardInterrupt


def _raise_pending(entering: bool) -> None:
    """Raise the Ctrl-C the flag holds. On ``entering`` a block, not if it is the one being handled
    now (a run keeping what it learned after Ctrl-C may still evaluate: that Ctrl-C has reached it);
    at a block's end always (a second Ctrl-C, swallowed while the first's partial result is made)."""
    if _pending.is_set():
        _pending.clear()
        if not (entering and isinstance(sys.exc_info()[1], KeyboardInterrupt)):
            raise KeyboardInterrupt


@contextlib.contextmanager
def interruptible():
    """Let Ctrl-C stop compiled code that swallows it: raise :class:`KeyboardInterrupt` when the block ends.

    Inside this block a SIGINT is recorded (and raised as usual, so pure Python stops at once);
    when the block ends after one, however the compiled code ended (an error it raised included),
    :class:`KeyboardInterrupt` is raised, and a recorded Ctrl-C that never reached the caller is
    raised when the next block begins. The command line runs each command inside one block, so
    every compiled call of a run is such a point. Only in the main thread, and only where Ctrl-C
    has Python's default handler (or this one): a worker process that ignores it keeps ignoring it.
    """
    current = signal.getsignal(signal.SIGINT)
    if threading.current_thread() is not threading.main_thread() or \
            current not in (signal.default_int_handler, _record):
        yield
        return
    outer = current is not _record
    if outer:
        _pending.clear()
        signal.signal(signal.SIGINT, _record)
    else:
        _raise_pending(entering=True)
    try:
        yield
    except KeyboardInterrupt:
        _pending.clear()  # it reached the caller
        raise
    except Exception:  # the error a swallowed Ctrl-C left behind (e.g. "KeyboardInterruptException")
        if _pending.is_set():
            _pending.clear()
            raise KeyboardInterrupt from None
        raise
    finally:
        if outer:
            signal.signal(signal.SIGINT, current)
    _raise_pending(entering=False)
