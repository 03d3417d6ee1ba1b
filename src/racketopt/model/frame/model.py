"""The frame model of one racket: its distributions, modes, hand, ball and bed, built from a config.

:class:`FrameModel` answers the frame's own questions: its rigid-body numbers (mass,
balance, swingweight, recoilweight, centre of percussion), its free and hand-held modes,
the RA of its simulated test, and the equations of an impact (:mod:`.dynamics`). Lead tape
enters as point masses on the beam, so every rigid-body number it changes is the
parallel-axis theorem's exactly.
"""

from __future__ import annotations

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
        """The node of bending mode ``mode`` in the head nearest the tip, from the tip [m]."""
        nodes = self.modes.nodes(mode)
        return float(self.sheet.length - nodes.max())

    def held_modes(self) -> tuple[np.ndarray, np.ndarray]:
        """Frequencies [Hz] and damping ratios of the hand-held frame's bending modes, ascending.

        The eigenvalues ``lambda = -zeta omega ± i omega sqrt(1 - zeta²)`` of the modal system
        with the hand's springs and dashpots (and the frame's own damping). The hand also turns
        the rigid motions into slow, heavily damped modes of the racket on the hand; a mode
        counts as a bending mode when its bending coordinates carry most of its (mass-normalised)
        displacement. The frame is the strung one at rest (the bed's mass riding at the centre
        of the strings), as for the free frequencies beside them.
        """
        dyn = build_dynamics(self.modes, self.setup.damping_ratio, self.grip, HAND_POINT, self.ball, self.bed)
        n = dyn.n
        a = np.block([[np.zeros((n, n)), np.eye(n)], [-dyn.stiffness, -dyn.damping]])
        lam, vec = np.linalg.eig(a)
        up = lam.imag > 1e-6
        lam, vec = lam[up], vec[:n, up]
        bending = np.sum(np.abs(vec[2:]) ** 2, axis=0) / np.sum(np.abs(vec) ** 2, axis=0)
        keep = bending > 0.5
        lam = lam[keep]
        wn = np.abs(lam)
        order = np.argsort(wn)
        return wn[order] / (2 * np.pi), -lam.real[order] / wn[order]


def build_frame(sheet: FrameSheet, setup: FrameSetup, ball: BallLaw = BALL,
                ra_line: tuple[float, float] = RA_CALIBRATION) -> FrameModel:
    """The frame of a spec sheet: density fitted to mass, balance and swingweight, EI to frequency or RA.

    ``ra_line`` is the RA test's calibration ``(a, b)`` used when the sheet gives an RA.

    Raises
    ------
    ParameterError
        When the sheet needs a negative density, or its RA cannot be read by any frame.
    """
    bed_linear = string_bed_stiffness(sheet.tension_lb, sheet.head_size_in2, sheet.mains, sheet.crosses)
    bed = bed_of(bed_linear, cubic_for(sheet.head_size_in2, sheet.mains, sheet.crosses), sheet.head_size_in2)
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
