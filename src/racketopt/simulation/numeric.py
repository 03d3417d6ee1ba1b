"""Fast numeric evaluation of CasADi functions with numpy arrays.

Converting a large ``casadi.DM`` to numpy costs tens of nanoseconds per element, more than
the integration itself for a whole sweep. :func:`evaluate` calls a function through
CasADi's zero-copy buffer interface instead, writing straight into numpy arrays.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
import sys
import tempfile
import threading

import casadi as ca
import numpy as np
from threadpoolctl import ThreadpoolController

from ..errors import IntegrationError
from .interrupts import interruptible

_local = threading.local()
_blas: list = []                                    # the ThreadpoolController, made on first use (2 ms)
_blas_lock = threading.RLock()                      # one thread's one_blas_thread blocks at a time
_blas_depth: list = [0]                             # its blocks inside one another
_quiet_lock = threading.RLock()
_quiet_state = {"depth": 0, "file": None}

#: What to change when CVODES returns a flag, by flag.
CVODES_ADVICE = {
    "CV_TOO_MUCH_WORK": "more than simulation.max_num_steps steps between two output samples: raise "
                        "simulation.max_num_steps (or simulation.samples), or loosen rtol/atol",
    "CV_TOO_MUCH_ACC": "the tolerances ask for more accuracy than double precision has: raise simulation.rtol "
                       "(at least 1e-14) and simulation.atol",
    "CV_ERR_FAILURE": "the error test failed repeatedly: check the model parameters for extreme values, or try "
                      "simulation.method: bdf",
    "CV_CONV_FAILURE": "the corrector did not converge: check the model parameters for extreme values, or try "
                       "simulation.method: bdf",
    "CV_REPTD_RHSFUNC_ERR": "the equations gave values that are not finite: check the model parameters for "
                            "extreme values (e.g. a stiffness of 1e300 N/m)",
    "CV_RHSFUNC_FAIL": "the equations gave values that are not finite: check the model parameters for extreme "
                       "values",
    "CV_ILL_INPUT": "CVODES rejected its input: check simulation.rtol, simulation.atol and the time grid",
    "CV_MEM_FAIL": "out of memory: fewer samples or impact points",
}
_FLAG = re.compile(r"\b(CV_[A-Z_]+)\b")


@contextlib.contextmanager
def one_blas_thread():
    """A context in which numpy's BLAS (OpenBLAS) runs on one thread.

    The frame's runs are many small products (matrices of 20-26 rows, over the impact points): the
    second BLAS thread never helps them, and OpenBLAS keeps it spinning between calls, a whole core
    for nothing, which slowed the runs beside it (CVODES's map, the browser of the explorer). An
    81-point frame sweep took 0.16 s wall and 0.56 s of CPU with two BLAS threads, 0.15 s and 0.15 s
    with one (benchmarks/README.md, run 9). threadpoolctl (the well-kept library scikit-learn uses for
    this) sets it at run time, whatever was imported first; about 35 µs a use.

    The limit is the process's, and OpenBLAS (0.3.31 here) takes it back only from the thread that set
    it (set in one thread and restored in another, it stayed at one): blocks in several threads
    therefore take turns (they would share the two cores anyway), and a block nested in another of
    its thread leaves the limit to the outer one. The commands run their frames in the main thread.
    """
    with _blas_lock:
        if not _blas:
            _blas.append(ThreadpoolController())
        limiter = _blas[0].limit(limits=1, user_api="blas") if _blas_depth[0] == 0 else None
        _blas_depth[0] += 1
        try:
            yield
        finally:
            _blas_depth[0] -= 1
            if limiter is not None:
                limiter.restore_original_limits()


@contextlib.contextmanager
def quiet_native_output():
    """Keep CasADi's and SUNDIALS' own printing (written to file descriptor 2) off the terminal.

    Yields a file that receives it. With ``RACKETOPT_DEBUG=1`` nothing is redirected. Nested
    and concurrent uses share one redirection.
    """
    if os.environ.get("RACKETOPT_DEBUG"):
        yield None
        return
    with _quiet_lock:
        if _quiet_state["depth"] == 0:
            if _quiet_state["file"] is None:
                _quiet_state["file"] = tempfile.TemporaryFile()
            tmp = _quiet_state["file"]
            tmp.seek(0)
            tmp.truncate()
            sys.stderr.flush()
            _quiet_state["saved"] = os.dup(2)
            os.dup2(tmp.fileno(), 2)
            # CasADi's Python bindings may also write through sys.stderr (e.g. under pytest)
            _quiet_state["python_stderr"] = sys.stderr
            sys.stderr = _quiet_state["text"] = io.StringIO()
        _quiet_state["depth"] += 1
    try:
        yield _quiet_state["file"]
    finally:
        with _quiet_lock:
            _quiet_state["depth"] -= 1
            if _quiet_state["depth"] == 0:
                sys.stderr = _quiet_state["python_stderr"]
                os.dup2(_quiet_state["saved"], 2)
                os.close(_quiet_state["saved"])


def native_call(function, **kwargs):
    """``function(**kwargs)`` (an IPOPT solver) :func:`interruptible`, its native printing kept off the terminal
    (:func:`quiet_native_output`)."""
    with interruptible(), quiet_native_output():
        return function(**kwargs)


def _captured(tmp) -> str:
    if tmp is None:
        return ""
    tmp.flush()
    tmp.seek(0)
    text = _quiet_state.get("text")
    return tmp.read().decode("utf-8", "replace") + (text.getvalue() if text is not None else "")


def integration_error(exc: BaseException, captured: str = "", where: str = "") -> IntegrationError:
    """The :class:`~racketopt.errors.IntegrationError` of a failed CasADi evaluation."""
    match = _FLAG.search(f"{exc}\n{captured}")
    flag = match.group(1) if match else ""
    advice = CVODES_ADVICE.get(flag, "CVODES stopped" + (f" with {flag}" if flag else "")
                               + ": check the model parameters and simulation settings")
    return IntegrationError(flag, advice, where)


def _densified(f: ca.Function) -> ca.Function:
    """``f`` itself if its inputs and outputs are dense, else a wrapper that densifies them.

    The buffer interface reads and writes nonzeros only: a Jacobian with structural zeros
    would otherwise come back scrambled.
    """
    dense = all(f.sparsity_in(i).is_dense() for i in range(f.n_in())) and \
        all(f.sparsity_out(i).is_dense() for i in range(f.n_out()))
    if dense:
        return f
    args = [ca.MX.sym(f.name_in(i), f.size1_in(i), f.size2_in(i)) for i in range(f.n_in())]
    outs = f.call([ca.project(a, f.sparsity_in(i)) for i, a in enumerate(args)])
    return ca.Function(f"{f.name()}_dense", args, [ca.densify(o) for o in outs], f.name_in(), f.name_out())


def _buffer(f: ca.Function):
    cache = getattr(_local, "buffers", None)
    if cache is None:
        cache = _local.buffers = {}
    key = id(f)
    entry = cache.get(key)
    if entry is None or entry[0] is not f:
        buf, trigger = _densified(f).buffer()
        entry = cache[key] = (f, buf, trigger)
    return entry[1], entry[2]


def evaluate(f: ca.Function, *args) -> list[np.ndarray]:
    """Evaluate ``f`` numerically; every output comes back as a dense 2-D numpy array.

    Parameters
    ----------
    f : casadi.Function
        Any function; sparse inputs and outputs are densified.
    *args : array_like
        One value per input, reshaped (column-major) to the input's shape.

    Returns
    -------
    list of ndarray
        One array per output, shaped like the output.

    Raises
    ------
    IntegrationError
        When an integration inside ``f`` fails (with the CVODES flag and what to change), or
        its results are not finite. CasADi's own printing is kept off the terminal.
    """
    if len(args) != f.n_in():
        raise TypeError(f"{f.name()} takes {f.n_in()} inputs, got {len(args)}")
    buf, trigger = _buffer(f)
    keep = []
    for i, a in enumerate(args):
        rows, cols = f.size1_in(i), f.size2_in(i)
        arr = np.asarray(a, dtype=float)
        if arr.size != rows * cols:
            raise ValueError(f"input {f.name_in(i)} of {f.name()} needs {rows}x{cols} values, got {arr.shape}")
        # CasADi stores column-major: a C-ordered (cols, rows) array has the same memory layout
        arr = np.ascontiguousarray(arr.reshape(cols, rows) if arr.ndim < 2 else arr.T)
        keep.append(arr)
        buf.set_arg(i, memoryview(arr))
    outs = []
    for i in range(f.n_out()):
        out = np.empty((f.size2_out(i), f.size1_out(i)))
        outs.append(out)
        buf.set_res(i, memoryview(out))
    with interruptible(), quiet_native_output() as tmp:
        try:
            trigger()
        except RuntimeError as exc:
            raise integration_error(exc, _captured(tmp)) from None
        status = buf.ret()
        if status != 0:
            raise integration_error(RuntimeError(f"evaluation of {f.name()} failed (status {status})"),
                                    _captured(tmp))
    values = [o.T for o in outs]
    if not all(np.isfinite(v).all() for v in values):
        raise IntegrationError("", "the results are not finite: check the model parameters for extreme values")
    return values
