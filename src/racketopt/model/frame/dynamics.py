"""The impact on the frame in modal coordinates, as CasADi functions.

States ``y = [eta (n), eta' (n), z_s, z_s', z_b, z_b']``: the modal coordinates of the free
frame (two rigid motions, then the bending modes; mass-normalised, so in sqrt(kg) m), the
string bed's effective mass and the ball (positions [m] along the ball's path, positive in
the direction it comes in; the frame's displacement w is positive the same way). With the
modes phi(x), the frame's displacement is ``w(x) = phi(x) . eta`` and, for an impact at x_p,

    eta'' = -K eta - C eta' + phi(x_p) F_s          F_s = bed force of z_s - w_p (and its rate)
    m_s z_s'' = F_b - F_s                            F_b = ball force of d = z_b - z_s
    m_b z_b'' = -F_b

K = diag(omega²) + Phi^T K_h Phi and C = diag(2 zeta omega) + Phi^T C_h Phi: the free modes'
stiffness and structural damping, and the hand's grip projected on the modes. The ball
starts at z_b = 0 with speed v0 against a frame at rest (a stationary racket; a swinging
racket is the same impact seen from the racket's frame of reference, gravity and the swing's
own acceleration neglected over the few ms of contact).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from .ball import BallLaw, Bed, ball_force
from .hand import Grip
from .modes import FreeModes

#: Names of the outputs of :attr:`FrameDynamics.outputs`, in order.
OUTPUT_NAMES = ("contact_force", "release_function", "ball_velocity", "handle_vibration", "hand_rigid_acceleration",
                "hand_force", "bending_energy")


@dataclass(frozen=True)
class FrameDynamics:
    """The equations of one frame, ball, bed and hand.

    Attributes
    ----------
    modes : FreeModes
    stiffness, damping : ndarray
        Modal stiffness [1/s²] and damping [1/s] matrices, hand included.
    hand_point : float
        The hand's pivot [m from the butt], where the handle's motion is read.
    hand_rows : ndarray
        ``(2, n)``: the grip's total force per unit of eta and of eta' (hand force).
    ball : BallLaw
    bed : Bed
    """

    modes: FreeModes
    stiffness: np.ndarray
    damping: np.ndarray
    hand_point: float
    hand_rows: np.ndarray
    ball: BallLaw
    bed: Bed

    @property
    def n(self) -> int:
        """Number of modal coordinates (two rigid motions and the bending modes)."""
        return len(self.modes.omega)

    @property
    def n_states(self) -> int:
        """Number of states."""
        return 2 * self.n + 4

    def rhs(self, y, phi_p):
        """The time derivative of the states (CasADi) for an impact at the point of mode values ``phi_p``."""
        n = self.n
        eta, eta_d = y[:n], y[n:2 * n]
        zs, vs, zb, vb = y[2 * n], y[2 * n + 1], y[2 * n + 2], y[2 * n + 3]
        wp, wp_d = ca.dot(phi_p, eta), ca.dot(phi_p, eta_d)
        fs = self.bed.force(zs - wp, vs - wp_d)
        fb = ball_force(self.ball, zb - zs, vb - vs, ca.fmax)
        eta_dd = -ca.mtimes(ca.DM(self.stiffness), eta) - ca.mtimes(ca.DM(self.damping), eta_d) + phi_p * fs
        return ca.vertcat(eta_d, eta_dd, vs, (fb - fs) / self.bed.mass, vb, -fb / self.ball.mass)

    def outputs(self, y, phi_p):
        """The outputs of :data:`OUTPUT_NAMES` at one state (CasADi).

        - contact_force [N]: the ball's force on the strings, never negative;
        - release_function [N]: the same force before its clip (it crosses zero when the
          ball leaves, where the clipped force has a corner);
        - ball_velocity [m/s] (positive toward the racket);
        - handle_vibration [m/s]: the velocity of the frame's bending at the hand's pivot,
          the rigid motions left out;
        - hand_rigid_acceleration [m/s²]: the acceleration of the rigid motions at the pivot;
        - hand_force [N]: the grip's total force on the frame;
        - bending_energy [J]: kinetic and strain energy of the bending modes.
        """
        n = self.n
        eta, eta_d = y[:n], y[n:2 * n]
        zs, vs, zb, vb = y[2 * n], y[2 * n + 1], y[2 * n + 2], y[2 * n + 3]
        d, d_rate = zb - zs, vb - vs
        law = self.ball
        dp = ca.fmax(d, 0.0)
        unclipped = ca.if_else(d > 0, law.stiffness * dp ** law.exponent
                               + law.damping * dp ** law.damping_exponent * d_rate, d)
        eta_dd = self.rhs(y, phi_p)[n:2 * n]
        at_hand = self.modes.at([self.hand_point])[0]
        vib = ca.dot(ca.DM(at_hand[2:]), eta_d[2:])
        rigid_acc = ca.dot(ca.DM(at_hand[:2]), eta_dd[:2])
        hand = ca.dot(ca.DM(self.hand_rows[0]), eta) + ca.dot(ca.DM(self.hand_rows[1]), eta_d)
        om2 = ca.DM(self.modes.omega[2:] ** 2)
        energy = 0.5 * (ca.sumsqr(eta_d[2:]) + ca.dot(om2, eta[2:] ** 2))
        return ca.vertcat(ca.fmax(unclipped, 0.0), unclipped, vb, vib, rigid_acc, hand, energy)

    def sampled_outputs(self, states: np.ndarray, phi_p: np.ndarray) -> np.ndarray:
        """The outputs of :meth:`outputs` at many samples at once (numpy).

        ``states`` is ``(points, states, samples)``, ``phi_p`` ``(modes, points)``; returns
        ``(outputs, points, samples)``. The same formulas as :meth:`outputs` (the tests hold
        the two to each other), written on arrays: the CasADi version is for derivatives.
        """
        n = self.n
        eta, eta_d = states[:, :n], states[:, n:2 * n]
        zs, vs, zb, vb = (states[:, 2 * n + i] for i in range(4))
        law = self.ball
        d, d_rate = zb - zs, vb - vs
        dp = np.maximum(d, 0.0)
        unclipped = np.where(d > 0, law.stiffness * dp ** law.exponent
                             + law.damping * dp ** law.damping_exponent * d_rate, d)
        at_point = phi_p.T[:, None, :]                                # (points, 1, modes): matmul, not einsum
        wp, wp_d = (at_point @ eta)[:, 0], (at_point @ eta_d)[:, 0]
        fs = self.bed.force(zs - wp, vs - wp_d)
        # only the rigid motions' accelerations are read (the shock)
        rigid_dd = -(self.stiffness[:2] @ eta) - (self.damping[:2] @ eta_d) + phi_p.T[:, :2, None] * fs[:, None, :]
        at_hand = self.modes.at([self.hand_point])[0]
        vib = at_hand[2:] @ eta_d[:, 2:]
        rigid_acc = at_hand[:2] @ rigid_dd
        hand = self.hand_rows[0] @ eta + self.hand_rows[1] @ eta_d
        om2 = self.modes.omega[2:] ** 2
        energy = 0.5 * (np.sum(eta_d[:, 2:] ** 2, axis=1) + om2 @ eta[:, 2:] ** 2)
        return np.stack([np.maximum(unclipped, 0.0), unclipped, vb, vib, rigid_acc, hand, energy])

    def functions(self) -> tuple[ca.Function, ca.Function]:
        """``ode(y, phi_p) -> y'`` and ``out(y, phi_p) -> outputs`` as CasADi functions (SX)."""
        y = ca.SX.sym("y", self.n_states)
        phi = ca.SX.sym("phi_p", self.n)
        ode = ca.Function("frame_ode", [y, phi], [self.rhs(y, phi)])
        out = ca.Function("frame_outputs", [y, phi], [self.outputs(y, phi)])
        return ode, out

    def initial_state(self, v0: float) -> np.ndarray:
        """The state at first touch: everything at rest, the ball at ``v0`` [m/s]."""
        y = np.zeros(self.n_states)
        y[-1] = v0
        return y


def build_dynamics(modes: FreeModes, zeta: float, grip: Grip | None, hand_point: float, ball: BallLaw,
                   bed: Bed) -> FrameDynamics:
    """The modal system of a frame.

    Parameters
    ----------
    modes : FreeModes
    zeta : float
        Structural damping ratio of every bending mode of the free frame [-].
    grip : Grip or None
        The hand, or None for a free racket.
    hand_point : float
        The hand's pivot [m from the butt].
    ball : BallLaw
    bed : Bed
    """
    phi = modes.shapes
    omega = modes.omega
    k = np.diag(omega ** 2)
    c = np.diag(2 * zeta * omega)
    rows = np.zeros((2, len(omega)))
    if grip is not None:
        kh, ch = grip.matrices(modes.beam)
        k = k + phi.T @ kh @ phi
        c = c + phi.T @ ch @ phi
        t = np.zeros(modes.beam.dofs)
        t[0::2] = 1.0
        rows = np.stack([t @ kh @ phi, t @ ch @ phi])
    return FrameDynamics(modes, k, c, hand_point, rows, ball, bed)
