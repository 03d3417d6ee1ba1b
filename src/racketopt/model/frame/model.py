"""The frame model of one racket: its distributions, modes, hand, ball and bed, built from a config.

:class:`FrameModel` answers the frame's own questions: its rigid-body numbers (mass,
balance, swingweight, recoilweight, centre of percussion), its free and hand-held modes,
the RA of its simulated test, and the equations of an impact (:mod:`.dynamics`). Lead tape
enters as point masses on the beam, so every rigid-body number it changes is the
parallel-axis theorem's exactly.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ...config.customise import lead_positions
from ...config.frame_section import FrameSetup
from ...config.racket import face_centre_from_tip, string_bed_stiffness
from ...errors import ParameterError
from .ball import BALL, BallLaw, Bed, bed_of, cubic_for
from .beam import Beam, mass_moments
from .dynamics import FrameDynamics, build_dynamics
from .hand import Grip
from .modes import FreeModes, free_modes
from .template import (RA_CALIBRATION, SWING_AXIS, FrameShape, ra_deflection, scale_for_frequency,
                       shape_from_sheet, with_scale)

#: The hand's pivot, where the handle's motion is read [m from the butt] (Kawazoe reads the
#: grip 70 mm from the butt; the lumped model's racket section uses the same default).
HAND_POINT = 0.07


@dataclass(frozen=True)
class FrameSheet:
    """What the frame is built from (SI): a strung racket's spec sheet and stringing.

    Attributes
    ----------
    length : float
        Butt to tip [m].
    mass, balance, swingweight : float
        [kg], [m from the butt], [kg m²] about the axis 10 cm from the butt.
    frequency_hz, ra : float or None
        The first free bending frequency [Hz] or the RA rating (one of them).
    tension_lb, head_size_in2 : float
        Stringing tension [lb] and head size [in²].
    mains, crosses : int
    lead : tuple
        Point masses ``((kg, m from the butt), ...)`` added to the racket of the sheet.
    """

    length: float
    mass: float
    balance: float
    swingweight: float
    frequency_hz: float | None
    ra: float | None
    tension_lb: float
    head_size_in2: float
    mains: int
    crosses: int
    lead: tuple[tuple[float, float], ...] = field(default=())

    @property
    def face_centre(self) -> float:
        """The centre of the strings [m from the butt]."""
        return self.length - face_centre_from_tip(self.head_size_in2)


def sheet_of(cfg) -> FrameSheet:
    """The frame sheet of a config with a racket spec sheet, its ``racket.lead_g`` as point masses."""
    r = cfg.racket
    s = r.spec
    places = lead_positions(r)
    lead = tuple((grams / 1e3, places[name].from_butt) for name, grams in r.lead_g if grams > 0)
    return FrameSheet(r.geometry.length, s.mass_g / 1e3, s.balance_cm / 100, s.swingweight_kgcm2 / 1e4,
                      None if s.ra is not None else s.frequency_hz, s.ra, s.tension_lb, s.head_size_in2, s.mains,
                      s.crosses, lead)


def stiffness_scale_for_ra(shape: FrameShape, ra: float, elements: int, point_masses=(),
                           line: tuple[float, float] = RA_CALIBRATION) -> float:
    """The stiffness scale [N m²] whose simulated RA test reads ``ra``: ``RA = a + b k_RA``, k_RA ∝ scale.

    ``line`` is ``(a, b)`` [-, m/N], by default the calibrated :data:`.template.RA_CALIBRATION`.
    """
    a, b = line
    if not b > 0:
        raise ParameterError("ra", "no RA calibration is available: give frequency_hz")
    k_unit = 1.0 / ra_deflection(with_scale(shape, 1.0), elements, point_masses)
    k_needed = (ra - a) / b
    if not k_needed > 0:
        raise ParameterError("ra", f"RA {ra:g} is below what any frame of this model reads ({a:.1f})")
    return k_needed / k_unit


@dataclass(frozen=True)
class FrameModel:
    """One racket as a flexible frame, ready to simulate.

    Attributes
    ----------
    sheet : FrameSheet
    setup : FrameSetup
    shape : FrameShape
        The fitted distributions (stiffness scale included).
    bed : Bed
    ball : BallLaw
    """

    sheet: FrameSheet
    setup: FrameSetup
    shape: FrameShape
    bed: Bed
    ball: BallLaw = BALL

    @cached_property
    def point_masses(self) -> tuple[tuple[float, float], ...]:
        """The strung racket's point masses (kg, m from the butt): the bed's effective mass at the centre, and lead."""
        return ((self.bed.mass, self.sheet.face_centre),) + tuple(self.sheet.lead)

    @cached_property
    def beam(self) -> Beam:
        """The strung racket at rest: the frame, its lead, and the bed's effective mass at the centre of the strings."""
        return self.shape.beam(self.setup.elements).with_point_masses(self.point_masses)

    @cached_property
    def frame_beam(self) -> Beam:
        """The frame and its lead without the bed, whose effective mass is a degree of freedom of the impact."""
        return self.shape.beam(self.setup.elements).with_point_masses(tuple(self.sheet.lead))

    @cached_property
    def modes(self) -> FreeModes:
        """The strung racket's free modes (the bed riding on the frame): the spec sheet's frequencies and nodes."""
        return free_modes(self.beam, self.setup.bending_modes)

    @cached_property
    def impact_modes(self) -> FreeModes:
        """The free modes of :attr:`frame_beam`, the basis of the impact equations."""
        return free_modes(self.frame_beam, self.setup.bending_modes)

    @cached_property
    def grip(self) -> Grip | None:
        """The hand, or None for a free racket."""
        if self.setup.hand != "held":
            return None
        return Grip(stiffness=self.setup.hand_stiffness, damping=self.setup.hand_damping)

    @cached_property
    def dynamics(self) -> FrameDynamics:
        """The impact equations in modal coordinates."""
        return build_dynamics(self.impact_modes, self.setup.damping_ratio, self.grip, HAND_POINT, self.ball, self.bed)

    # ------------------------------------------------------------------ rigid-body numbers

    def mass_properties(self) -> dict:
        """Mass [kg], balance [m from the butt], swingweight and recoilweight [kg m²] of the discretised racket."""
        m, s, j = mass_moments(self.beam)
        b = s / m
        i_cm = j - m * b ** 2
        return {"mass": m, "balance": b, "swingweight": i_cm + m * (b - SWING_AXIS) ** 2, "recoilweight": i_cm}

    def percussion_centre(self, pivot: float = HAND_POINT) -> float:
        """The rigid racket's centre of percussion for a pivot at ``pivot`` [m from the butt], from the butt [m]."""
        p = self.mass_properties()
        i_pivot = p["recoilweight"] + p["mass"] * (p["balance"] - pivot) ** 2
        return pivot + i_pivot / (p["mass"] * (p["balance"] - pivot))

    def ra(self) -> float:
        """The RA the simulated test reads on this frame (calibrated: :data:`.template.RA_CALIBRATION`)."""
        a, b = RA_CALIBRATION
        return a + b / ra_deflection(self.shape, self.setup.elements, self.point_masses)

    def node_from_tip(self, mode: int = 1) -> float:
        """The node of bending mode ``mode`` in the head nearest the tip, from the tip [m] (found once per
        frame: the explorer asks at every update)."""
        known = self.nodes_from_tip
        if mode not in known:
            known[mode] = float(self.sheet.length - self.modes.nodes(mode).max())
        return known[mode]

    @cached_property
    def nodes_from_tip(self) -> dict:
        """The nodes :meth:`node_from_tip` has found, by mode."""
        return {}

    def held_modes(self) -> tuple[np.ndarray, np.ndarray]:
        """Frequencies [Hz] and damping ratios of the hand-held frame's bending modes, ascending.

        The eigenvalues ``lambda = -zeta omega ± i omega sqrt(1 - zeta²)`` of the modal system
        with the hand's springs and dashpots (and the frame's own damping). The hand also turns
        the rigid motions into slow, heavily damped modes of the racket on the hand; a mode
        counts as a bending mode when its bending coordinates carry most of its (mass-normalised)
        displacement. The frame is the strung one at rest (the bed's mass riding at the centre
        of the strings), as for the free frequencies beside them.
        """
        lam, _ = self._held_eigen()
        wn = np.abs(lam)
        return wn / (2 * np.pi), -lam.real / wn

    def _held_eigen(self) -> tuple[np.ndarray, np.ndarray]:
        """The hand-held bending modes' eigenvalues (ascending in ``|lambda|``) and modal vectors ``(n, modes)``."""
        dyn = build_dynamics(self.modes, self.setup.damping_ratio, self.grip, HAND_POINT, self.ball, self.bed)
        n = dyn.n
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-dyn.stiffness, -dyn.damping]])
        lam, vec = np.linalg.eig(a)
        up = lam.imag > 1e-6
        lam, vec = lam[up], vec[:n, up]
        bending = np.sum(np.abs(vec[2:]) ** 2, axis=0) / np.sum(np.abs(vec) ** 2, axis=0)
        keep = bending > 0.5
        lam, vec = lam[keep], vec[:, keep]
        order = np.argsort(np.abs(lam))
        return lam[order], vec[:, order]

    def held_mode_shapes(self, x, count: int = 3) -> tuple[np.ndarray, list[np.ndarray]]:
        """The first ``count`` hand-held bending modes along the frame: shapes at ``x`` [m from the butt]
        ``(count, len(x))`` and each one's nodes [m from the butt].

        A damped mode's shape is complex (the hand's dashpot puts the frame's parts out of phase):
        shown is its real part once the mode is turned so that its largest displacement over
        ``x`` is real and positive, normalised to 1 there; the nodes are that curve's sign changes
        (linear between the points of ``x``). Frequencies and damping: :meth:`held_modes`. A free
        racket's (no hand) are its free modes.
        """
        x = np.asarray(x, dtype=float)
        _, vec = self._held_eigen()
        waves = self.modes.at(x) @ vec[:, :count]                      # (points, modes), complex
        top = waves[np.argmax(np.abs(waves), axis=0), np.arange(waves.shape[1])]
        shapes = (waves * (np.abs(top) / top)).real.T
        shapes = shapes / np.abs(shapes).max(axis=1, keepdims=True)
        return shapes, [crossings(x, w) for w in shapes]


def crossings(x: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Where the sampled curve ``w(x)`` changes sign, linear between its samples (a mode shape's nodes).

    On samples ``h`` apart the error is about ``h² |w''| / (8 |w'|)``: under 0.02 mm for a racket's
    first three modes on a 5 mm grid (:meth:`.modes.FreeModes.nodes` bisects to 1e-9 m, at 60
    evaluations a node).
    """
    i = np.flatnonzero(np.sign(w[:-1]) * np.sign(w[1:]) < 0)
    return x[i] + (x[i + 1] - x[i]) * w[i] / (w[i] - w[i + 1])


def build_frame(sheet: FrameSheet, setup: FrameSetup, ball: BallLaw = BALL,
                ra_line: tuple[float, float] = RA_CALIBRATION) -> FrameModel:
    """The frame of a spec sheet: density fitted to mass, balance and swingweight, EI to frequency or RA.

    ``ra_line`` is the RA test's calibration ``(a, b)`` used when the sheet gives an RA.

    Raises
    ------
    ParameterError
        When the sheet needs a negative density, or its RA cannot be read by any frame.
    """
    bed = bed_of_sheet(sheet)
    masses = ((bed.mass, sheet.face_centre),) + tuple(sheet.lead)
    # the sheet describes the racket without the lead: fit the beam to it, then add the lead
    try:
        shape = shape_from_sheet(sheet.length, sheet.mass, sheet.balance, sheet.swingweight, masses[:1],
                                 setup.stiffness_factors)
    except ValueError as exc:
        raise ParameterError("swingweight_kgcm2", str(exc)) from None
    if sheet.frequency_hz is not None:
        scale = scale_for_frequency(shape, sheet.frequency_hz, setup.elements, masses[:1])
    else:
        scale = stiffness_scale_for_ra(shape, sheet.ra, setup.elements, masses[:1], ra_line)
    if not (math.isfinite(scale) and scale > 0):
        raise ParameterError("ra", "no frame stiffness reproduces this sheet")
    return FrameModel(sheet, setup, with_scale(shape, scale), bed, ball)


def bed_of_sheet(sheet: FrameSheet) -> Bed:
    """The string bed of a sheet: its tension, head size and pattern."""
    linear = string_bed_stiffness(sheet.tension_lb, sheet.head_size_in2, sheet.mains, sheet.crosses)
    return bed_of(linear, cubic_for(sheet.head_size_in2, sheet.mains, sheet.crosses), sheet.head_size_in2)


#: What a frame keeps when it is strung again: none of it depends on the tension.
TENSION_FREE = ("point_masses", "beam", "frame_beam", "modes", "impact_modes", "nodes_from_tip")


def restrung(model: FrameModel, tension_lb: float) -> FrameModel:
    """``build_frame`` of the model's sheet at another tension [lb], without fitting and solving it again.

    The tension sets the bed's spring and dashpot; the bed's mass is the strings' (by the head's
    area, :func:`.ball.bed_mass`), so the fitted distributions, the beam, its free modes and its RA
    do not depend on it: they are carried over (the same objects; the explorer's tension knob
    spared the fit, two eigenproblems and the RA test), the bed and the impact equations are new.
    """
    sheet = dataclasses.replace(model.sheet, tension_lb=tension_lb)
    bed = bed_of_sheet(sheet)
    if bed.mass != model.bed.mass:                  # (never: but then the frame must be fitted again)
        return build_frame(sheet, model.setup, model.ball)
    new = FrameModel(sheet, model.setup, model.shape, bed, model.ball)
    for name in TENSION_FREE:
        if name in model.__dict__:
            new.__dict__[name] = model.__dict__[name]
    return new
