"""Runs of the frame model: the contact phase while the ball is on the strings, the exact solution after.

While the ball presses on the strings the equations are nonlinear (the ball's law, the bed's
stretch): they are integrated from first touch over :data:`CONTACT_WINDOW` by exponential
collocation (:mod:`.frame_contact`), or with ``model.frame.contact: cvodes`` by CVODES, one
integrator per frame mapped over the impact points (``casadi.Function.map`` over threads; the
mode values at the point are a parameter). Once the ball has left, frame, hand and bed are
linear but for the bed's cubic term, whose share of the bed's force along that solution is
checked below :data:`LINEAR_TOLERANCE` (else the nonlinear model goes on to the end): the
rest of the window is the exact solution of the linear system, stepped by its matrix
exponential on the sample grid. A point the exact solution does not take over (a ball that would
touch the strings again, or the cubic term too large) is integrated on to the end by the contact
phase's integrator; one whose collocation step Newton could not solve, by CVODES over the whole
window.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import casadi as ca
import numpy as np
from scipy.linalg import expm

from ..errors import IntegrationError
from ..model.frame.dynamics import OUTPUT_NAMES
from ..model.frame.model import FrameModel
from .frame_contact import MAX_STEP, contact_states, free_systems
from .interrupts import interruptible
from .numeric import one_blas_thread, quiet_native_output

#: Impact points per mapped call (the rest go in further calls): a bound on memory.
CHUNK = 81
#: Time from first touch of the contact phase [s]: longer than the contacts at 5-60 m/s (a
#: ball still on the strings then is integrated on to the end).
CONTACT_WINDOW = 0.006
#: The largest share of the bed's force the cubic term may reach along the exact linear solution after the
#: hand-over (:func:`_linear_share`), else the point is integrated on to the end. The error it makes
#: is that of the measures, checked against CVODES over the whole window (the 8 catalogue frames x 15-40 m/s
#: x 41 points, docs/frame.md section 4): the vibration within 2e-3 point by point, below the modal
#: truncation's 4e-3; shock, e_A and contact time are the contact phase's, untouched. At 2 % (until run 7,
#: the share at the hand-over's instant) up to 15 of 81 points just above 25 m/s took CVODES to the end.
LINEAR_TOLERANCE = 5e-2


def integration_of(setup) -> str:
    """How :func:`run_frame` integrates with ``setup`` (a :class:`~racketopt.config.frame_section.FrameSetup`),
    in words for a result's provenance."""
    if setup.contact == "collocation":
        contact = (f"exponential collocation (nodes 0, 1/2, 1; steps of at most {MAX_STEP * 1e6:g} us, the first "
                   f"graded; the frame's modes exact)")
        rest = ("on to the end by the collocation (by cvodes over the whole window where a collocation step "
                "Newton could not solve)")
    else:
        contact = f"cvodes (rtol {setup.rtol:g}, atol {setup.atol:g})"
        rest = "by cvodes over the whole window"
    return (f"{contact} over the first {CONTACT_WINDOW * 1e3:g} ms from first touch, the exact linear solution after "
            f"(the bed's cubic term under {LINEAR_TOLERANCE:g} of its force); a point not handed over (a ball still "
            f"on the strings, a second touch, the cubic term above it) {rest}")


@dataclass(frozen=True)
class FrameRuns:
    """Sampled outputs of impacts at several points.

    Attributes
    ----------
    t : ndarray
        Sample times [s], from first touch.
    positions : ndarray
        Impact points [m from the butt].
    v0 : float or ndarray
        Ball speed [m/s] relative to the stationary racket: one for every point, or one per point.
    outputs : dict of str to ndarray
        Each of :data:`racketopt.model.frame.dynamics.OUTPUT_NAMES`: ``(points, samples)``.
    integrated : ndarray of bool
        Points not handed over to the exact linear solution, whose whole window is the nonlinear
        model's (a ball still on the strings at :data:`CONTACT_WINDOW`, a second touch, a bed too
        deflected for the linear solution): by the collocation on to the end, or by CVODES over the
        whole window with ``contact: cvodes`` or where a collocation step Newton could not solve.
    states : ndarray or None
        ``(points, states, samples)`` when asked for (``keep_states``), else None.
    """

    t: np.ndarray
    positions: np.ndarray
    v0: float | np.ndarray
    outputs: dict
    integrated: np.ndarray
    states: np.ndarray | None = None


def _options(model: FrameModel) -> dict:
    return {"abstol": model.setup.atol, "reltol": model.setup.rtol, "max_num_steps": 200_000,
            "disable_internal_warnings": True, "show_eval_warnings": False}


@lru_cache(maxsize=32)
def _runner(model: FrameModel, samples: int, threads: int, chunk: int = CHUNK) -> ca.Function:
    """``f(phi[n x chunk], v0[1 x chunk]) -> states`` over the first ``samples`` intervals of the grid."""
    dyn = model.dynamics
    ode, _ = dyn.functions()
    y = ca.SX.sym("y", dyn.n_states)
    phi = ca.SX.sym("phi", dyn.n)
    v0 = ca.SX.sym("v0")
    dt = model.setup.window / model.setup.samples
    grid = dt * np.arange(1, samples + 1)
    integ = ca.integrator("frame_impact", "cvodes", {"x": y, "p": phi, "ode": ode(y, phi)}, 0.0, grid, _options(model))
    y0 = ca.vertcat(ca.DM.zeros(dyn.n_states - 1), v0)
    states = ca.horzcat(y0, integ(x0=y0, p=phi)["xf"])
    return ca.Function("frame_run", [phi, v0], [states]).map(chunk, "thread", threads)


def _speeds_text(speeds: np.ndarray) -> str:
    """``"25 m/s"``, or ``"22-28 m/s"`` for several ball speeds."""
    return f"{speeds[0]:g} m/s" if np.ptp(speeds) == 0 else f"{speeds.min():g}-{speeds.max():g} m/s"


def _integrate(model: FrameModel, phi: np.ndarray, v0: np.ndarray, samples: int, threads: int) -> np.ndarray:
    """States ``(points, states, samples + 1)`` by CVODES, the points in chunks of at most :data:`CHUNK`;
    ``v0`` [m/s] one per point.

    Fewer points than a chunk are mapped as they are (one impact integrates once, not
    :data:`CHUNK` times); a last, shorter chunk of many is padded with copies of its last point.
    Every point is its own integrator (mapped), so a point's numbers do not depend on the others in its call.
    """
    size = min(CHUNK, phi.shape[1])
    runner = _runner(model, samples, max(1, int(threads)), size)
    ns = model.dynamics.n_states
    out = []
    for start in range(0, phi.shape[1], size):
        chunk = phi[:, start:start + size]
        speeds = v0[start:start + size]
        pad = size - chunk.shape[1]
        full = np.hstack([chunk, np.repeat(chunk[:, -1:], pad, axis=1)]) if pad else chunk
        speeds = np.concatenate([speeds, np.repeat(speeds[-1:], pad)]) if pad else speeds
        try:
            with interruptible(), quiet_native_output():          # Ctrl-C, and no CasADi dumps on a failure
                res = _call_into_numpy(runner, full, speeds, ns, samples)
        except RuntimeError as exc:
            raise IntegrationError("CV_FAILURE", "tighten model.frame.rtol/atol or shorten the window",
                                   f"a frame impact at v0 = {_speeds_text(speeds)} "
                                   f"({str(exc).splitlines()[-1][:120]})") from None
        out.append(res[:size - pad])
    return np.concatenate(out, axis=0)


def _call_into_numpy(runner: ca.Function, phi: np.ndarray, speeds: np.ndarray, ns: int, samples: int) -> np.ndarray:
    """``runner(phi, speeds)`` as states ``(points, states, samples + 1)``, written by CasADi straight into numpy.

    Through :meth:`casadi.Function.buffer` (CasADi reads and writes the arrays' memory, column-major)
    rather than a DM and its conversion: the conversion copied element by element, 34 ms of an
    81-point sweep's 487 000 numbers (a call of CasADi's own copying them took 1.2 ms).
    """
    points = phi.shape[1]
    args = [np.ascontiguousarray(phi.T).ravel(), np.ascontiguousarray(speeds, dtype=float)]   # column-major
    states = np.empty((points, samples + 1, ns))           # column-major (ns, points (samples + 1)), the map's layout
    buf, call = runner.buffer()
    for i, arg in enumerate(args):
        buf.set_arg(i, memoryview(arg))
    buf.set_res(0, memoryview(states.reshape(-1)))
    call()
    return states.transpose(0, 2, 1)


def _exp_grid(lam: np.ndarray, dt: float, steps: int) -> np.ndarray:
    """``exp(lam k dt)`` for ``k = 0 .. steps``, as ``(points, lin, steps + 1)``.

    Each as the product ``exp(lam j b dt) exp(lam i dt)`` with ``k = j b + i``, ``b`` about
    ``sqrt(steps)``: 2 sqrt(steps) complex exponentials instead of ``steps`` (they were most of the
    exact solution's time), to rounding the same numbers (a few 1e-14 of their size).
    """
    b = int(np.ceil(np.sqrt(steps + 1)))
    c = -(-(steps + 1) // b)
    fine = np.exp(lam[:, :, None] * (dt * np.arange(b)))
    coarse = np.exp(lam[:, :, None] * (dt * b * np.arange(c)))
    return (coarse[:, :, :, None] * fine[:, :, None, :]).reshape(*lam.shape, c * b)[:, :, :steps + 1]


def _one_of_each_pair(lam: np.ndarray, weights: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The eigenvalues with ``Im >= 0`` ``(points, k)`` and their weights ``(points, states, k)``, doubled when complex.

    A real system's eigenvalues come in conjugate pairs (LAPACK returns them exactly so), and so do
    their terms ``w exp(lam t)``: the real part of the sum is twice that of one of each pair, plus the
    real eigenvalues' own, which halves the exact solution's exponentials and products. Points with
    fewer kept eigenvalues are padded with a zero weight.
    """
    kept = lam.imag >= 0
    order = np.argsort(~kept, axis=1, kind="stable")[:, :int(kept.sum(axis=1).max())]
    factor = np.take_along_axis(np.where(lam.imag > 0, 2.0, 1.0) * kept, order, axis=1)
    return (np.take_along_axis(lam, order, axis=1),
            np.take_along_axis(weights, order[:, None, :], axis=2) * factor[:, None, :])


def _propagate(model: FrameModel, phi: np.ndarray, start: np.ndarray, steps: int,
               out: np.ndarray | None = None) -> np.ndarray:
    """The exact solution after the ball has left: states ``(points, states, steps + 1)`` from ``start``.

    With the hand the linear system has no zero eigenvalue and is diagonalised,
    ``y(t) = V exp(L t) V^-1 y(0)`` at every sample at once; a free racket's rigid motions make
    it defective, and it is stepped by the matrix exponential of one sample interval instead.
    """
    dyn = model.dynamics
    n = dyn.n
    dt = model.setup.window / model.setup.samples
    points = start.shape[0]
    lin = 2 * n + 2
    systems = free_systems(model, phi)
    full = np.empty((points, lin + 2, steps + 1)) if out is None else out
    y = full[:, :lin]
    y0 = start[:, :lin]
    if model.grip is not None:
        lam, vec = np.linalg.eig(systems)
        coef = np.linalg.solve(vec, y0[:, :, None].astype(complex))[:, :, 0]       # (points, lin)
        # Re((V diag(c)) exp(L t)) as two real batched products: the three-operand einsum took 4 ms a
        # point, a complex product as long again where OpenBLAS threads it on a busy machine
        lam, weights = _one_of_each_pair(lam, vec * coef[:, None, :])
        waves = _exp_grid(lam, dt, steps)
        np.matmul(weights.real, waves.real, out=y)
        y -= np.matmul(weights.imag, waves.imag)
    else:
        step = expm(systems * dt)
        y[:, :, 0] = y0
        for k in range(steps):
            y[:, :, k + 1] = np.einsum("pij,pj->pi", step, y[:, :, k])
    full[:, -1, :] = start[:, -1:]                                 # the ball in flight
    full[:, -2, :] = start[:, -2:-1] + start[:, -1:] * dt * np.arange(steps + 1)
    return full


def _linear_share(model: FrameModel, states: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """The cubic term's largest share of the bed's force over the samples of ``states`` ``(points, states, samples)``.

    ``k_3 max_t x(t)^2 / k_s``, x the bed's stretch against the frame, taken along the exact linear
    solution after the hand-over: energy the frame hands back to the bed can stretch it further after
    the hand-over than at it (on the catalogue at 40 m/s the share grew from 2.3 % at 6 ms to 4.6 %
    later), and a bed passing its rest position at the hand-over shows none at that instant.
    """
    n = model.dynamics.n
    x = states[:, 2 * n] - np.einsum("pis,ip->ps", states[:, :n], phi)
    return model.bed.cubic * np.max(x ** 2, axis=1) / model.bed.stiffness


def run_frame(model: FrameModel, positions, v0, threads: int = 2, keep_states: bool = False) -> FrameRuns:
    """Impacts of a ball at ``v0`` [m/s] at ``positions`` [m from the butt] on a stationary frame.

    ``v0``: one ball speed for every point, or one per point (e.g. a compare's quadrature nodes,
    every (speed, position) pair in one call). ``keep_states`` keeps the states of every sample
    (for checks; a sweep needs only the outputs).

    Raises
    ------
    IntegrationError
        When CVODES fails at any point, or a run is not finite.
    """
    with one_blas_thread():
        return _run_frame(model, positions, v0, threads, keep_states)


def _run_frame(model: FrameModel, positions, v0, threads: int, keep_states: bool) -> FrameRuns:
    """:func:`run_frame`'s work, BLAS on one thread."""
    positions = np.atleast_1d(np.asarray(positions, dtype=float))
    speeds = np.broadcast_to(np.asarray(v0, dtype=float), positions.shape).copy()
    setup = model.setup
    dyn = model.dynamics
    n = dyn.n
    phi = model.impact_modes.at(positions).T                        # (modes, points)
    total = setup.samples
    first = min(total, int(np.ceil(CONTACT_WINDOW / (setup.window / total))))
    if setup.contact == "cvodes":
        contact, failed = _integrate(model, phi, speeds, first, threads), np.zeros(len(positions), dtype=bool)
    else:
        contact, failed = contact_states(model, phi, speeds, first)
    integrated = failed.copy()
    states = contact
    if first < total:
        states = np.empty((len(positions), dyn.n_states, total + 1))
        states[:, :, :first + 1] = contact
        end = contact[:, :, -1]
        gap = end[:, -2] - end[:, 2 * n]                            # ball minus bed: < 0 once it has left
        # (a bed ringing faster than the ball leaves may be moving toward it then: the propagation says
        # whether it reaches the ball, below; that alone had sent a sixth of a face to CVODES to the end)
        ok = (gap < 0) & ~failed
        if np.any(ok):
            every = bool(np.all(ok))                                  # then the tail is written in place
            rest = _propagate(model, phi[:, ok], end[ok], total - first, states[:, :, first:] if every else None)
            if not every:
                states[ok, :, first:] = rest
            states[:, :, first] = end                                 # the hand-over's own state, not its rounding
            again = np.any(rest[:, -2, :] - rest[:, 2 * n, :] > 0, axis=1)         # the ball touched again
            stretched = _linear_share(model, rest, phi[:, ok]) >= LINEAR_TOLERANCE
            ok[np.flatnonzero(ok)[again | stretched]] = False
        bad = ~ok
        if np.any(bad):
            whole = bad                                              # by CVODES over the whole window
            if setup.contact == "collocation":
                # the collocation goes on from its state at the hand-over's time to the end of the window
                on = bad & ~failed
                if np.any(on):
                    rest, stuck = contact_states(model, phi[:, on], None, total - first, start=contact[on, :, -1])
                    states[on, :, first:] = rest
                    whole = failed.copy()
                    whole[np.flatnonzero(on)[stuck]] = True
            if np.any(whole):
                states[whole] = _integrate(model, phi[:, whole], speeds[whole], total, threads)
            integrated = bad
    elif np.any(failed):                                           # a window no longer than the contact phase
        states[failed] = _integrate(model, phi[:, failed], speeds[failed], total, threads)
    data = dyn.sampled_outputs(states, phi)
    if not np.all(np.isfinite(data)):
        raise IntegrationError("NaN", "the frame's run produced non-finite values", f"v0 = {_speeds_text(speeds)}")
    t = np.linspace(0.0, setup.window, total + 1)
    return FrameRuns(t, positions, float(v0) if np.ndim(v0) == 0 else speeds,
                     {name: data[k] for k, name in enumerate(OUTPUT_NAMES)}, integrated,
                     states if keep_states else None)
