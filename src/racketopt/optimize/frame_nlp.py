"""The frame's design NLP: the worst handle vibration over a hitting zone, CVODES inside IPOPT.

The design changes the frame's stiffness by region, its mass distribution (at the same mass),
the string tension and lead tape at named positions (point masses: ``m N(x)^T N(x)``, linear
in the grams). Its equations are written on a fixed reduced basis, the baseline
frame's free modes (two rigid motions and :data:`BASIS_MODES` bending modes): the mass and
stiffness matrices are linear in the design variables (EI region by region, the density's
Legendre coefficients), so their reduced forms ``Phi^T M(z) Phi`` and ``Phi^T K(z) Phi`` are
too, and CasADi differentiates the whole simulation exactly (CVODES' forward sensitivities
through the impact at every zone point). A basis of the baseline's modes represents the
changed frame's low modes closely but not exactly (a Ritz approximation): the optimum is
verified on the changed frame's own modes, and both numbers are reported.

The handle's vibration is the velocity at the hand's pivot less its rigid-body part: the
projection on the rigid motions in the changed mass matrix's inner product. The objective is
``t >= Q_i / Q_0`` at every zone point, Q_i the integral of the squared vibration over the window
(the square of its RMS times the window), Q_0 the baseline's worst.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cached_property

import casadi as ca
import numpy as np

from ..config.frame_design import FrameDesign
from ..config.racket import string_bed_stiffness
from ..model.frame.ball import BED_RESTITUTION, bed_of, damping_ratio
from ..model.frame.beam import assemble, mass_moments
from ..model.frame.model import HAND_POINT, FrameModel
from ..model.frame.modes import free_modes
from ..model.frame.template import RA_CALIBRATION, RA_LOAD, RA_SUPPORTS, SWING_AXIS, FrameShape
from ..simulation.frame_runs import CONTACT_WINDOW, run_frame
from .frame_tail import balance, doublings, linear_system, tail_integral

#: Bending modes of the baseline kept in the reduced basis of the NLP.
BASIS_MODES = 8
#: CVODES' tolerances inside the NLP (the verification uses the config's).
NLP_RTOL, NLP_ATOL = 1e-6, 1e-9
#: CVODES' method inside the NLP: Adams-Moulton with fixed-point ("functional") iteration, the
#: SUNDIALS guide's choice for a non-stiff system, which the reduced impact is at these tolerances
#: (its steps are set by accuracy on the top basis mode, not by stability). Against the default BDF
#: with Newton iteration (benchmarks/README.md, run 7): one evaluation of the zone's integrals and their
#: Jacobian 1.33 -> 0.89 s, equal to 2.5e-7 (relative) and 9e-7 of the Jacobian's largest entry; the
#: shipped frame solve 20.0 -> 15.1 s, the same 12 IPOPT iterations and optimum to 1e-7.
NLP_METHOD = {"linear_multistep_method": "adams", "nonlinear_solver_iteration": "functional"}


def nlp_settings(split: bool = True) -> dict:
    """How the NLP integrates, for a result's provenance: the basis, CVODES' method and tolerances, and how
    the window after the contact is integrated (``split``: :meth:`FrameSpace.split_at`)."""
    after = (f"closed form from {CONTACT_WINDOW * 1e3:g} ms (the linear tail's Gramian)" if split
             else "CVODES to the window's end")
    return {"basis_bending_modes": BASIS_MODES, "cvodes_method": NLP_METHOD["linear_multistep_method"],
            "cvodes_iteration": NLP_METHOD["nonlinear_solver_iteration"], "rtol": NLP_RTOL, "atol": NLP_ATOL,
            "after_contact": after}


REGION_NAMES = ("stiffness_handle", "stiffness_throat", "stiffness_head")
#: Least line density anywhere, in mean densities (as the template's own check).
DENSITY_FLOOR = 0.05
#: Widths of the smooth positive parts of the contact inside the NLP: the ball's compression
#: [m] and its force [N]. The exact law's corners (first touch, release) have no derivative
#: there, and CVODES' sensitivities fail to converge across them; the verification uses the
#: exact law. Both are far below the contact's scales (compressions of cm, forces of 100s of N).
SMOOTH_DEFLECTION = 1e-6
SMOOTH_FORCE = 1e-2


def smooth_plus(x, width: float):
    """``max(x, 0)`` smoothed over ``width``: ``(x + sqrt(x² + width²)) / 2`` (CasADi expressions)."""
    return 0.5 * (x + ca.sqrt(x * x + width * width))


@dataclass(frozen=True)
class FrameDesignPoint:
    """One design: region factors, density coefficients (c1, c2), tension [lb] and added lead
    ``((kg, m from the butt), ...)``."""

    factors: tuple[float, float, float]
    tilt: float
    ends: float
    tension_lb: float
    lead: tuple[tuple[float, float], ...] = ()


class FrameSpace:
    """The design space of a frame around its baseline, and the reduced matrices of the NLP."""

    def __init__(self, base: FrameModel, design: FrameDesign):
        self.base, self.design = base, design
        shape = base.shape
        self.names = tuple(design.variables)
        c0, c1, c2 = shape.density_coefficients
        self.baseline = FrameDesignPoint(shape.region_factors, c1, c2, base.sheet.tension_lb)
        nodes = base.frame_beam.nodes
        lead = tuple(base.sheet.lead)
        unit = shape.frame_mass / shape.length

        def density_of(k):
            def mu(x):
                u = 2.0 * np.asarray(x) / shape.length - 1.0
                return unit * (np.ones_like(u), u, 0.5 * (3 * u ** 2 - 1))[k]
            return mu

        zero = lambda x: np.zeros_like(np.asarray(x, dtype=float))  # noqa: E731
        self.mass_parts = [assemble(nodes, density_of(k), zero).mass for k in range(3)]
        ends = (0.0, *shape.region_ends, shape.length + 1.0)
        self.stiffness_parts = []
        for r in range(3):
            ei = (lambda lo, hi: lambda x: shape.stiffness_scale * ((np.asarray(x) >= lo) & (np.asarray(x) < hi)))(
                ends[r], ends[r + 1])
            self.stiffness_parts.append(assemble(nodes, lambda x: np.ones_like(x), ei).stiffness)
        lead_beam = assemble(nodes, zero, zero).with_point_masses(lead)
        self.lead_mass = lead_beam.mass
        self.modes = free_modes(base.frame_beam, BASIS_MODES)
        phi = self.modes.shapes
        self.m_parts = [phi.T @ m @ phi for m in self.mass_parts]
        self.m_lead = phi.T @ self.lead_mass @ phi
        self.k_parts = [phi.T @ k @ phi for k in self.stiffness_parts]
        grip = base.grip
        kh, ch = grip.matrices(base.frame_beam) if grip is not None else (np.zeros_like(self.lead_mass),) * 2
        self.k_hand, self.c_hand = phi.T @ kh @ phi, phi.T @ ch @ phi
        self.c_struct = np.diag(2 * base.setup.damping_ratio * self.modes.omega)
        self.hand_row = self.modes.at([HAND_POINT])[0]
        self._split: dict[float, bool] = {}
        self._zone_runs: dict[tuple[int, float], tuple[FrameModel, object]] = {}
        self.bed_per_lb = string_bed_stiffness(1.0, base.sheet.head_size_in2, base.sheet.mains, base.sheet.crosses)
        # rigid-body moments of each density part and of the lead (about the butt)
        self.moments = [mass_moments(assemble(nodes, density_of(k), zero)) for k in range(3)]
        self.lead_moments = (sum(m for m, _ in lead), sum(m * x for m, x in lead), sum(m * x * x for m, x in lead))
        # the lead variables: where each sits, and its reduced mass matrix per kg (Phi^T N^T N Phi)
        self.lead_at = {n: design.lead_at[n] for n in design.lead_names}
        self.m_lead_per_kg = {}
        for n, x in self.lead_at.items():
            row = base.frame_beam.shape_row(x) @ phi
            self.m_lead_per_kg[n] = np.outer(row, row)

    # ------------------------------------------------------------------ design <-> vector

    def point(self, values: dict) -> FrameDesignPoint:
        """The design point of ``{name: value}`` (the rest at the baseline)."""
        b = self.baseline
        f = list(b.factors)
        for i, n in enumerate(REGION_NAMES):
            if n in values:
                f[i] = float(values[n])
        lead = tuple((float(values[n]) / 1e3, x) for n, x in self.lead_at.items() if n in values and values[n] > 0)
        return FrameDesignPoint(tuple(f), float(values.get("mass_tilt", b.tilt)), float(values.get("mass_ends", b.ends)),
                                float(values.get("string_tension_lb", b.tension_lb)), lead)

    def added_lead(self, values: dict) -> list:
        """``[(kg, m from the butt)]`` of the lead variables in ``values`` (numbers, arrays or expressions)."""
        return [(values[n] / 1e3, x) for n, x in self.lead_at.items() if n in values]

    def values_of(self, z) -> dict:
        """``{name: expression}`` of a vector (the variables in :attr:`names` order)."""
        return {n: z[i] for i, n in enumerate(self.names)}

    # ------------------------------------------------------------------ closed forms

    def rigid_numbers(self, values: dict) -> dict:
        """Mass [kg], balance [m] and swingweight [kg m²] of a design, bed and lead included (expressions)."""
        b = self.baseline
        c = (1.0, values.get("mass_tilt", b.tilt), values.get("mass_ends", b.ends))
        m = sum(ck * mk[0] for ck, mk in zip(c, self.moments)) + self.lead_moments[0]
        s = sum(ck * mk[1] for ck, mk in zip(c, self.moments)) + self.lead_moments[1]
        j = sum(ck * mk[2] for ck, mk in zip(c, self.moments)) + self.lead_moments[2]
        for kg, x in self.added_lead(values):          # the parallel-axis theorem's point masses
            m, s, j = m + kg, s + kg * x, j + kg * x * x
        bed = self.base.bed.mass                     # the strings' effective mass: the tension does not change it
        xb = self.base.sheet.face_centre
        m, s, j = m + bed, s + bed * xb, j + bed * xb * xb
        return {"mass": m, "balance": s / m, "swingweight": j - 2 * SWING_AXIS * s + SWING_AXIS ** 2 * m}

    def density_floor_rows(self, values: dict, points: int = 41):
        """The density at a grid over the frame, in mean densities (expressions), for the floor constraint."""
        b = self.baseline
        c1, c2 = values.get("mass_tilt", b.tilt), values.get("mass_ends", b.ends)
        u = np.linspace(-1.0, 1.0, points)
        return [1.0 + c1 * ui + c2 * 0.5 * (3 * ui ** 2 - 1) for ui in u]

    # ------------------------------------------------------------------ the impact

    def reduced(self, values: dict):
        """``(M_r, K_r, k_bed, c_bed, m_bed)`` of a design (CasADi expressions); the damping is the
        baseline's (:attr:`c_struct` and the hand), which the design does not change."""
        b = self.baseline
        c = (1.0, values.get("mass_tilt", b.tilt), values.get("mass_ends", b.ends))
        f = [values.get(n, b.factors[i]) for i, n in enumerate(REGION_NAMES)]
        m_r = sum(ck * ca.DM(mk) for ck, mk in zip(c, self.m_parts)) + ca.DM(self.m_lead)
        for n in self.lead_at:
            if n in values:
                m_r = m_r + values[n] / 1e3 * ca.DM(self.m_lead_per_kg[n])
        k_r = sum(fk * ca.DM(kk) for fk, kk in zip(f, self.k_parts)) + ca.DM(self.k_hand)
        tension = values.get("string_tension_lb", b.tension_lb)
        k_bed = tension * self.bed_per_lb
        m_bed = self.base.bed.mass
        c_bed = 2 * damping_ratio(BED_RESTITUTION) * ca.sqrt(k_bed * self.base.ball.mass)
        return m_r, k_r, k_bed, c_bed, m_bed

    def split_at(self, v0: float) -> bool:
        """Whether the window splits at :data:`~racketopt.simulation.frame_runs.CONTACT_WINDOW` at ``v0`` [m/s]:
        CVODES while the ball is on the strings, the tail's closed form after (:mod:`.frame_tail`).

        As the simulation decides it (``run_frame``'s hand-over), on the baseline at the zone's points:
        the ball gone and the bed's cubic term below its tolerance at every one. Otherwise CVODES
        integrates the whole window. The verification runs the optimum's own frame either way.
        """
        if v0 not in self._split:
            runs = self.zone_runs(self.base, v0)
            self._split[v0] = bool(self.base.setup.window > CONTACT_WINDOW and not np.any(runs.integrated))
        return self._split[v0]

    def zone_runs(self, model: FrameModel, v0: float):
        """``run_frame`` of a frame of this space at the zone's points at ``v0`` [m/s], run once per frame: the
        split, the verification, its hand-over check and the baseline's numbers all read the same runs."""
        key = (id(model), v0)
        if key not in self._zone_runs:
            self._zone_runs[key] = (model, run_frame(model, self.zone(), v0))   # (the model kept: its id stays its)
        return self._zone_runs[key][1]

    def integrate_whole(self, v0: float) -> None:
        """Integrate the whole window by CVODES at ``v0`` [m/s] from now on (:meth:`split_at` False)."""
        self._split[v0] = False

    def _integrator(self, end: float) -> ca.Function:
        """``F(x0, p) -> xf, qf``: the states at ``end`` [s] and the integral of the squared handle
        vibration up to it.

        The design enters through ``p = [vec(M_r^-1); vec(K_r); k_bed; c_bed; m_bed; r; phi_p]``
        (:meth:`parameters`): the inverse of the reduced mass matrix is formed once per design
        outside the equations, which keeps their expression graph small (a symbolic inverse
        would not be); CasADi's forward sensitivities still follow the design's few directions.
        """
        n = self.modes.shapes.shape[1]
        p = ca.SX.sym("p", 2 * n * n + 3 + 2 * n)
        m_inv = ca.reshape(p[:n * n], n, n)
        k_r = ca.reshape(p[n * n:2 * n * n], n, n)
        k_bed, c_bed, m_bed = p[2 * n * n], p[2 * n * n + 1], p[2 * n * n + 2]
        row = p[2 * n * n + 3:2 * n * n + 3 + n]
        phi = p[2 * n * n + 3 + n:]
        y = ca.SX.sym("y", 2 * n + 4)
        q, qd = y[:n], y[n:2 * n]
        zs, vs, zb, vb = y[2 * n], y[2 * n + 1], y[2 * n + 2], y[2 * n + 3]
        x, xd = zs - ca.dot(phi, q), vs - ca.dot(phi, qd)
        fs = k_bed * x + self.base.bed.cubic * x ** 3 + c_bed * xd
        law = self.base.ball
        d, dd = zb - zs, vb - vs
        dp = smooth_plus(d, SMOOTH_DEFLECTION)
        fb = smooth_plus(law.stiffness * dp ** law.exponent + law.damping * dp ** law.damping_exponent * dd,
                         SMOOTH_FORCE)
        qdd = ca.mtimes(m_inv, -ca.mtimes(k_r, q) - ca.mtimes(ca.DM(self.c_struct + self.c_hand), qd) + phi * fs)
        rhs = ca.vertcat(qd, qdd, vs, (fb - fs) / m_bed, vb, -fb / law.mass)
        vib = ca.dot(row, qd)
        opts = {"abstol": NLP_ATOL, "reltol": NLP_RTOL, "max_num_steps": 200_000, **NLP_METHOD,
                "disable_internal_warnings": True, "show_eval_warnings": False}
        return ca.integrator("frame_design", "cvodes", {"x": y, "p": p, "ode": rhs, "quad": vib ** 2},
                             0.0, end, opts)

    @cached_property
    def integrator(self) -> ca.Function:
        """The integrals over the whole window (:meth:`_integrator`)."""
        return self._integrator(self.base.setup.window)

    @cached_property
    def contact_integrator(self) -> ca.Function:
        """The integrals over the contact window (:meth:`_integrator`), the tail in closed form after."""
        return self._integrator(CONTACT_WINDOW)

    @cached_property
    def tail(self) -> ca.Function:
        """``T(p, y) -> integral``: the squared handle vibration from the contact window's end to the
        window's, for the design parameters ``p`` (:meth:`parameters`, ``phi_p`` appended) and the state
        ``y`` there (:func:`.frame_tail.tail_integral`; the ball's two states unused)."""
        n = self.modes.shapes.shape[1]
        p = ca.MX.sym("p", 2 * n * n + 3 + 2 * n)
        y = ca.MX.sym("y", 2 * n + 4)
        m_inv = ca.reshape(p[:n * n], n, n)
        k_r = ca.reshape(p[n * n:2 * n * n], n, n)
        k_bed, c_bed, m_bed = p[2 * n * n], p[2 * n * n + 1], p[2 * n * n + 2]
        row, phi = p[2 * n * n + 3:2 * n * n + 3 + n], p[2 * n * n + 3 + n:]
        a = linear_system(m_inv, k_r, ca.DM(self.c_struct + self.c_hand), k_bed, c_bed, m_bed, phi)
        weight = ca.vertcat(ca.DM.zeros(n, 1), row, ca.DM.zeros(2, 1))
        tau = self.base.setup.window - CONTACT_WINDOW
        scale = float(self.modes.omega[-1])
        # the block matrix's norm at the baseline, with room for the design box's frames (tail_room); a
        # doubling more than needed costs three 22 x 22 products and no accuracy
        base_a = np.array(ca.Function("a", [p], [a])(self.parameters_at_baseline()))
        d = balance(n, scale)
        k = doublings(self.tail_room() * np.linalg.norm(base_a / d[:, None] * d[None, :], 1), tau)
        return ca.Function("frame_tail", [p, y], [tail_integral(a, weight, y[:2 * n + 2], tau, scale, k)])

    def tail_room(self) -> float:
        """How much larger the tail's balanced system may be in the design box than at the baseline.

        Its norm grows as the square of the frame's frequencies, which rise with EI and fall with the
        density: the largest EI factor of the box over the baseline's, over the least density the box's
        corners give anywhere (relative to the baseline's there), and the tension's bed (its mode as the
        square root of the tension); twice that, for room.
        """
        b, v = self.baseline, self.design.variables
        stiff = max([v[n][1] / b.factors[i] for i, n in enumerate(REGION_NAMES) if n in v] + [1.0])
        base = np.array(self.density_floor_rows({}))
        corners = [np.array(self.density_floor_rows({"mass_tilt": c1, "mass_ends": c2}))
                   for c1 in v.get("mass_tilt", (b.tilt,) * 2) for c2 in v.get("mass_ends", (b.ends,) * 2)]
        light = min(float(np.min(np.maximum(c, DENSITY_FLOOR) / base)) for c in corners)
        bed = max(1.0, v.get("string_tension_lb", (0.0, b.tension_lb))[1] / b.tension_lb)
        return 2.0 * max(stiff / light, bed)

    def parameters_at_baseline(self) -> np.ndarray:
        """:meth:`parameters` of the baseline with the zone's first point's ``phi_p`` (numbers)."""
        phi = self.modes.at(self.zone()[:1]).T
        return np.concatenate([np.array(self.parameters({})).ravel(), phi.ravel()])

    def parameters(self, values: dict):
        """The integrator's design parameters (without phi_p) of a design (MX or numbers)."""
        m_r, k_r, k_bed, c_bed, m_bed = self.reduced(values)
        n = self.modes.shapes.shape[1]
        m_inv = ca.inv(m_r)
        e = ca.DM.zeros(n, 2)
        e[0, 0] = e[1, 1] = 1.0
        # the handle's velocity less its rigid-body part: the M_r-orthogonal projection on the rigid motions
        projector = ca.mtimes([e, ca.inv(ca.mtimes([e.T, m_r, e])), e.T, m_r])
        h = ca.DM(self.hand_row)
        row = h - ca.mtimes(projector.T, h)
        return ca.vertcat(ca.vec(m_inv), ca.vec(k_r), k_bed, c_bed, m_bed, row)

    def ra(self, values: dict):
        """The RA the simulated test reads on a design (expression): ``a + b / deflection``.

        The static test on the full discretisation, K(z) linear in the region factors, the
        supports' constraints eliminated by a fixed null-space basis.
        """
        b = self.baseline
        f = [values.get(n, b.factors[i]) for i, n in enumerate(REGION_NAMES)]
        beam = self.base.frame_beam
        rows = beam.shape_rows([min(x, beam.length) for x in RA_SUPPORTS])
        _, sv, vt = np.linalg.svd(rows)
        basis = vt[int(np.sum(sv > 1e-12 * sv[0])):].T
        load = beam.shape_row(min(RA_LOAD, beam.length)) @ basis
        k = sum(fk * ca.DM(basis.T @ kk @ basis) for fk, kk in zip(f, self.stiffness_parts))
        deflection = ca.dot(ca.DM(load), ca.solve(k, ca.DM(load)))
        a, slope = RA_CALIBRATION
        return a + slope / deflection

    def zone(self) -> np.ndarray:
        """The zone's impact points [m from the butt]."""
        a, b = self.design.zone_from_tip_cm
        pts = self.design.points
        tip = np.array([0.5 * (a + b)]) if pts == 1 else np.linspace(a, b, pts)
        return self.base.sheet.length - tip / 100

    def vibration_integrals(self, z, v0: float):
        """The squared-vibration integrals [m²/s] at the zone points of design vector ``z`` (expression)."""
        xs = self.zone()
        phi = self.modes.at(xs).T                                   # (n, points)
        n = phi.shape[0]
        x0 = ca.DM.zeros(2 * n + 4)
        x0[-1] = v0
        design = self.parameters(self.values_of(z))
        p = ca.vertcat(ca.repmat(design, 1, len(xs)), ca.DM(phi))
        if not self.split_at(v0):
            mapped = self.integrator.map(len(xs), "thread", 2)
            return mapped(x0=ca.repmat(x0, 1, len(xs)), p=p)["qf"]
        out = self.contact_integrator.map(len(xs), "thread", 2)(x0=ca.repmat(x0, 1, len(xs)), p=p)
        return out["qf"] + self.tail.map(len(xs))(p, out["xf"])

    def model_at(self, values: dict) -> FrameModel:
        """The frame of a design with its own modes (for the verification)."""
        p = self.point(values)
        shape = self.base.shape
        new_shape = FrameShape(shape.length, (1.0, p.tilt, p.ends), shape.frame_mass, shape.stiffness_scale, p.factors,
                               shape.region_ends)
        # the sheet describes the racket without its lead (as a config's does): the design's
        # rigid numbers without the lead variables, the configured lead taken off too
        bare = {k: float(v) for k, v in self.rigid_numbers({n: v for n, v in values.items()
                                                             if n not in self.lead_at}).items()}
        lead = tuple(self.base.sheet.lead)
        mass = bare["mass"] - sum(m for m, _ in lead)
        balance = (bare["mass"] * bare["balance"] - sum(m * x for m, x in lead)) / mass
        swing = bare["swingweight"] - sum(m * (x - SWING_AXIS) ** 2 for m, x in lead)
        sheet = replace(self.base.sheet, mass=mass, balance=balance, swingweight=swing, tension_lb=p.tension_lb,
                        lead=lead + p.lead)
        s = self.base.sheet
        bed = bed_of(string_bed_stiffness(p.tension_lb, s.head_size_in2, s.mains, s.crosses), self.base.bed.cubic,
                     s.head_size_in2)
        return FrameModel(sheet, self.base.setup, new_shape, bed, self.base.ball)

