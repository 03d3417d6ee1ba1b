"""Ctrl-C through compiled code (racketopt.simulation.interrupts): raised where it was lost, at the latest
at the next compiled call; never raised twice, and never where a worker ignores it."""

from __future__ import annotations

import signal

import pytest

from racketopt.simulation.interrupts import interruptible


@pytest.fixture(autouse=True)
def default_ctrl_c():
    """Ctrl-C with Python's default handler, as a command starts with it (whatever ran before in this process)."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def _ctrl_c():
    """Ctrl-C as Python delivers it: the SIGINT handler in force, called in the main thread (the OS's delivery
    is a real signal in the IPOPT test below)."""
    handler = signal.getsignal(signal.SIGINT)
    if callable(handler):
        handler(signal.SIGINT, None)


def _swallowed():
    """Compiled code that caught the Ctrl-C and returned as if nothing happened (IPOPT's way)."""
    try:
        _ctrl_c()
    except KeyboardInterrupt:
        pass


def test_a_ctrl_c_swallowed_inside_a_block_is_raised_when_it_ends():
    with pytest.raises(KeyboardInterrupt):
        with interruptible():
            _swallowed()


def test_a_ctrl_c_lost_outside_any_compiled_call_is_raised_at_the_next():
    ran = []
    with pytest.raises(KeyboardInterrupt):
        with interruptible():  # the command
            _swallowed()      # lost in plain code between compiled calls (it ran on to the starts)
            ran.append("between")
            with interruptible():  # the next compiled call
                ran.append("inside")
    assert ran == ["between"]


def test_an_error_left_by_a_swallowed_ctrl_c_becomes_the_interrupt():
    def casadi_like():
        _swallowed()
        raise RuntimeError("KeyboardInterruptException")

    with pytest.raises(KeyboardInterrupt):
        with interruptible():
            casadi_like()


def test_a_ctrl_c_that_reached_the_caller_is_not_raised_again():
    """A run that caught it keeps what it learned, evaluating as it does so."""
    kept = []
    with interruptible():
        try:
            with interruptible():
                _ctrl_c()
        except KeyboardInterrupt:
            with interruptible():  # the partial result's own compiled calls
                kept.append("partial")
        with interruptible():
            kept.append("after")
    assert kept == ["partial", "after"]


def test_the_handler_is_restored_and_the_flag_starts_clear():
    before = signal.getsignal(signal.SIGINT)
    with pytest.raises(KeyboardInterrupt):
        with interruptible():
            _swallowed()
    assert signal.getsignal(signal.SIGINT) is before
    from racketopt.simulation import interrupts

    interrupts._pending.set()  # a Ctrl-C left over from an earlier run in this process
    with interruptible():  # a new command: the old Ctrl-C is not its
        with interruptible():
            pass


def test_a_second_ctrl_c_swallowed_while_the_first_is_handled_is_raised():
    """The exemption for the Ctrl-C being handled is for a block's start only: one lost inside the block that
    makes the first's partial result is a new one."""
    with pytest.raises(KeyboardInterrupt):
        with interruptible():
            try:
                with interruptible():
                    _ctrl_c()
            except KeyboardInterrupt:
                with interruptible():  # the partial result's evaluation, where IPOPT swallows the second
                    _swallowed()


def test_a_worker_that_ignores_ctrl_c_keeps_ignoring_it():
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        with interruptible():
            _ctrl_c()  # ignored: nothing raised
            assert signal.getsignal(signal.SIGINT) is signal.SIG_IGN
    finally:
        signal.signal(signal.SIGINT, previous)


def test_a_real_ipopt_solve_stopped_by_ctrl_c_raises():
    """CasADi ends the solve with NonIpopt_Exception_Thrown and returns: the block raises."""
    import threading
    import time

    import casadi as ca

    from racketopt.simulation.numeric import native_call

    x = ca.MX.sym("x", 200)
    solver = ca.nlpsol("s", "ipopt", {"x": x, "f": ca.sumsqr(ca.sin(x) - 0.3) + ca.sum1(x ** 4)},
                       {"print_time": False, "ipopt": {"print_level": 0, "max_iter": 100000, "tol": 1e-300}})
    def real_ctrl_c():  # a real SIGINT, raised in a thread that does not block it; Python runs the handler in main
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
        signal.raise_signal(signal.SIGINT)

    threading.Timer(0.3, real_ctrl_c).start()
    t0 = time.perf_counter()
    with pytest.raises(KeyboardInterrupt):
        while time.perf_counter() - t0 < 60:  # each solve short; the Ctrl-C lands inside one of them
            native_call(solver, x0=[1.0] * 200)
