"""How the lumped model sits on a real racket, and the racket bench's numbers of a design.

The model's rod (mass m2, centre of gravity G, moment of inertia I about G, joints at
-l1 and +l2) and grip mass m3 are placed along a real frame of length L (distances from
the butt, SI inside, bench units at the edges):

- ``tip_end`` says which joint end of the rod faces the tip. For the ``paper`` formulation
  it is the k2 end (p < 0 toward the tip): the paper measured the largest shaft vibration
  near the tip and a smaller one near the grip, and the model's curve is highest at
  p = -l1 and lower at +l2; for ``reciprocal`` (the mirror image) it is the k3 end.
- G sits at ``g_from_butt`` (default: the rod's tip-side joint at the tip, so that the rod
  covers the head and the throat);
- the grip mass m3 sits at ``grip_from_butt`` (default: half way between the butt and the
  rod's lower joint, the middle of the handle and throat the rod does not cover); the hand
  holds the racket at ``hand_from_butt`` (default 7 cm).

The racket's mass is m2 + m3, its balance and moments of inertia follow from the two masses
and I by the parallel-axis theorem (:func:`mass_properties`). A spec sheet (mass, balance,
swingweight, frame frequency or RA, stringing) is turned into lumped parameters in closed
form by :func:`params_from_spec`; docs/racket.md gives every formula and its source.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from .params import Params

IN = 0.0254            #: m per inch
LB = 4.4482216152605   #: N per pound-force
POINT = IN / 8         #: m per point of balance (1/8 in)
G_ACCEL = 9.80665      #: m/s^2
SWING_AXIS = 0.10      #: m, the swingweight axis from the butt
TIP_ENDS = ("k2", "k3")

#: The tennis ball (ITF: 56.0-59.4 g): its mass is the model's m1 for a real racket [kg].
BALL_MASS = 0.0575
#: Dynamic stiffness of the ball in series with the string bed [N/m] (an assumption: see docs/racket.md).
BALL_STIFFNESS = 80_000.0
#: Fraction of the stringing tension lost soon after stringing (Cross and Bower: about 30 %).
TENSION_LOSS = 0.30
#: Radius of the area over which the ball presses on the string bed [m] (an assumption).
CONTACT_RADIUS = 0.025
#: Length-to-width ratio of the head (oval) used to place the centre of the face.
HEAD_ASPECT = 1.3
#: Frame width at the tip [m]: the strung area starts this far below the tip.
FRAME_AT_TIP = 0.010
#: RA -> first free frame frequency [Hz]: f = a RA + b (regression over 263 frames, r = 0.88).
RA_TO_HZ = (2.69, -27.7)


@dataclass(frozen=True)
class RacketGeometry:
    """Where the model sits along a real frame (SI: metres from the butt).

    Attributes
    ----------
    length : float
        Butt to tip [m].
    tip_end : str
        ``k2`` or ``k3``: the joint end of the rod that faces the tip.
    g_from_butt, grip_from_butt, hand_from_butt : float
        G, the grip mass m3 and the hand's pivot [m from the butt].
    """

    length: float
    tip_end: str
    g_from_butt: float
    grip_from_butt: float
    hand_from_butt: float

    def from_butt(self, p):
        """Impact point(s) ``p`` [m from G along the rod] as distance from the butt [m]."""
        sign = -1.0 if self.tip_end == "k2" else 1.0
        return self.g_from_butt + sign * np.asarray(p, dtype=float)

    def from_tip(self, p):
        """Impact point(s) ``p`` [m] as distance from the tip [m]."""
        return self.length - self.from_butt(p)

    def p_of(self, from_butt):
        """The impact point p [m] at a distance from the butt [m]."""
        sign = -1.0 if self.tip_end == "k2" else 1.0
        return sign * (np.asarray(from_butt, dtype=float) - self.g_from_butt)

    def place(self, p: float) -> dict:
        """``{p_m, from_tip_cm, from_butt_cm}`` of one impact point (for result files)."""
        return {"p_m": float(p), "from_tip_cm": float(self.from_tip(p)) * 100,
                "from_butt_cm": float(self.from_butt(p)) * 100}


def default_geometry(params: Params, formulation: str, length: float = 27 * IN, tip_end: str | None = None,
                     g_from_butt: float | None = None, grip_from_butt: float | None = None,
                     hand_from_butt: float = 0.07) -> RacketGeometry:
    """The documented defaults for whatever is not given (see the module docstring)."""
    tip_end = tip_end or ("k2" if formulation == "paper" else "k3")
    tip_side = params.l1 if tip_end == "k2" else params.l2
    low_side = params.l2 if tip_end == "k2" else params.l1
    if g_from_butt is None:
        g_from_butt = length - tip_side
    if grip_from_butt is None:
        grip_from_butt = 0.5 * (g_from_butt - low_side)
    return RacketGeometry(length, tip_end, g_from_butt, grip_from_butt, hand_from_butt)


def check_geometry(geometry: RacketGeometry, params: Params) -> None:
    """The rod must lie on the frame and the grip mass below G; else :class:`ParameterError`."""
    ends = geometry.from_butt([-params.l1, params.l2])
    if min(ends) < -1e-9 or max(ends) > geometry.length + 1e-9:
        raise ParameterError("g_from_butt_cm", f"the rod would span {min(ends) * 100:.1f} to {max(ends) * 100:.1f} "
                             f"cm from the butt, beyond the {geometry.length * 100:.1f} cm frame")
    if not 0 <= geometry.grip_from_butt < geometry.g_from_butt:
        raise ParameterError("grip_from_butt_cm", f"the grip mass must sit between the butt and G "
                             f"({geometry.g_from_butt * 100:.1f} cm from the butt)")
    if not 0 <= geometry.hand_from_butt < geometry.length:
        raise ParameterError("hand_from_butt_cm", "the hand must hold the racket between butt and tip")


# ------------------------------------------------------------------------- rigid body

@dataclass(frozen=True)
class MassProperties:
    """Rigid-body numbers of a racket (SI).

    Attributes
    ----------
    mass : float
        m2 + m3 [kg].
    balance : float
        Centre of mass [m from the butt].
    inertia_cm : float
        Moment of inertia about the centre of mass [kg m^2] (the recoilweight).
    """

    mass: float
    balance: float
    inertia_cm: float

    def inertia_about(self, axis: float) -> float:
        """Moment of inertia [kg m^2] about an axis ``axis`` [m from the butt] (parallel-axis theorem)."""
        return self.inertia_cm + self.mass * (self.balance - axis) ** 2

    def percussion_centre(self, pivot: float) -> float:
        """Centre of percussion [m from the butt] for a pivot at ``pivot`` [m from the butt].

        For a rigid racket about the pivot the COP is ``q = I_pivot / (m (b - pivot))``
        beyond it: an impact there gives no reaction at the pivot.
        """
        return pivot + self.inertia_about(pivot) / (self.mass * (self.balance - pivot))

    def effective_mass(self, from_butt):
        """Hitting weight [kg]: the rigid free racket's effective mass at a point [m from the butt].

        ``1 / M_e = 1 / m + s^2 / I_cm`` with s the distance from the centre of mass.
        """
        s = np.asarray(from_butt, dtype=float) - self.balance
        return 1.0 / (1.0 / self.mass + s ** 2 / self.inertia_cm)

    def rigid_e_apparent(self, from_butt, restitution: float, ball_mass: float = BALL_MASS):
        """Apparent restitution e_A of a free rigid racket at a point [m from the butt].

        A ball of mass ``ball_mass`` [kg] meets the effective mass M_e of the racket at rest
        with the restitution ``restitution`` (ball on the strings of a clamped racket):
        ``e_A = (e - m_b / M_e) / (1 + m_b / M_e)``.
        """
        ratio = ball_mass / self.effective_mass(from_butt)
        return (restitution - ratio) / (1.0 + ratio)

    def mgr_over_i(self) -> float:
        """``m g b / I_butt`` [1/s^2], the pendulum "feel" index about the butt (20-21.5 is usual)."""
        return self.mass * G_ACCEL * self.balance / self.inertia_about(0.0)


def mass_properties(params: Params, geometry: RacketGeometry) -> MassProperties:
    """Mass, balance and moment of inertia about the centre of mass of the racket (rod + grip mass)."""
    m2, m3 = params.m2, params.m3
    x2, x3 = geometry.g_from_butt, geometry.grip_from_butt
    mass = m2 + m3
    balance = (m2 * x2 + m3 * x3) / mass
    inertia = params.I + m2 * (x2 - balance) ** 2 + m3 * (x3 - balance) ** 2
    return MassProperties(mass, balance, inertia)


def free_modes(params: Params) -> tuple[np.ndarray, np.ndarray]:
    """Undamped vibration modes of the racket alone (ball gone, c = 0), ascending in frequency.

    Rod and grip mass on the springs k2 and k3: the eigenvectors of ``M^-1 K`` for the
    coordinates (x2, theta, x3), without the rigid-body translation. The rod point at p
    moves as ``x2 + p theta``, so a mode's node on the rod is at ``p = -x2 / theta``.

    Returns
    -------
    frequencies : ndarray
        The two vibration frequencies [Hz].
    shapes : ndarray
        Their mode shapes, one column each (x2 [m], theta [rad], x3 [m]), largest entry 1.
    """
    d2 = np.array([1.0, -params.l1, -1.0])
    d3 = np.array([1.0, params.l2, -1.0])
    stiffness = params.k2 * np.outer(d2, d2) + params.k3 * np.outer(d3, d3)
    mass = np.diag([params.m2, params.I, params.m3])
    lam, vectors = np.linalg.eig(np.linalg.solve(mass, stiffness))
    lam, vectors = np.real(lam), np.real(vectors)
    order = np.argsort(lam)
    lam, vectors = lam[order], vectors[:, order]
    keep = lam > 1e-6 * lam.max()
    shapes = vectors[:, keep]
    shapes = shapes / shapes[np.argmax(np.abs(shapes), axis=0), np.arange(shapes.shape[1])]
    return np.sqrt(lam[keep]) / (2 * np.pi), shapes


def free_frequencies(params: Params) -> np.ndarray:
    """Undamped natural frequencies [Hz] of the racket alone (ball gone, c = 0), ascending
    (the frequencies of :func:`free_modes`)."""
    return free_modes(params)[0]


# ------------------------------------------------------------------------- strings

def string_bed_stiffness(tension_lb: float, head_size_in2: float, mains: int, crosses: int) -> float:
    """Static stiffness of the string bed at its centre [N/m]: a membrane under a disc load.

    ``k = 2 pi N / ln(R / a)`` with the tension per unit width ``N = (1 - loss) T / s``
    (s the mean string spacing ``sqrt(A / (mains crosses))``), R the radius of a circle of
    the head's area and a the radius over which the ball presses (:data:`CONTACT_RADIUS`).
    """
    area = head_size_in2 * IN ** 2
    spacing = math.sqrt(area / (mains * crosses))
    per_width = (1 - TENSION_LOSS) * tension_lb * LB / spacing
    return 2 * math.pi * per_width / math.log(math.sqrt(area / math.pi) / CONTACT_RADIUS)


def k1_from_stringing(tension_lb: float, head_size_in2: float, mains: int, crosses: int,
                      ball_stiffness: float = BALL_STIFFNESS) -> float:
    """The model's k1 [N/m]: ball and string bed in series, ``1/k1 = 1/k_ball + 1/k_bed``."""
    bed = string_bed_stiffness(tension_lb, head_size_in2, mains, crosses)
    return 1.0 / (1.0 / ball_stiffness + 1.0 / bed)


def tension_from_k1(k1: float, head_size_in2: float, mains: int, crosses: int,
                    ball_stiffness: float = BALL_STIFFNESS) -> float:
    """The stringing tension [lb] that gives ``k1`` [N/m] (inverse of :func:`k1_from_stringing`)."""
    if not k1 < ball_stiffness:
        return math.inf
    bed = 1.0 / (1.0 / k1 - 1.0 / ball_stiffness)
    return tension_lb_per_bed(head_size_in2, mains, crosses) * bed


def tension_lb_per_bed(head_size_in2: float, mains: int, crosses: int) -> float:
    """Tension [lb] per N/m of string-bed stiffness (the bed is linear in the tension)."""
    return 1.0 / string_bed_stiffness(1.0, head_size_in2, mains, crosses)


def face_centre_from_tip(head_size_in2: float) -> float:
    """Distance [m] of the centre of the strings from the tip: half the length of an oval head plus the frame."""
    area = head_size_in2 * IN ** 2
    return math.sqrt(HEAD_ASPECT * area / math.pi) + FRAME_AT_TIP


def frequency_from_ra(ra: float) -> float:
    """First free frame frequency [Hz] estimated from an RA stiffness rating."""
    a, b = RA_TO_HZ
    return a * ra + b


def ra_from_frequency(frequency_hz: float) -> float:
    """The RA stiffness rating of a first free frame frequency [Hz]: the inverse of :func:`frequency_from_ra`."""
    a, b = RA_TO_HZ
    return (frequency_hz - b) / a


# ------------------------------------------------------------------------- inverse

@dataclass(frozen=True)
class SpecSheet:
    """A racket given by its spec sheet (bench units, strung).

    Attributes
    ----------
    mass_g, balance_cm, swingweight_kgcm2 : float
        Mass [g], balance [cm from the butt], swingweight [kg cm^2] (10 cm axis).
    frequency_hz : float
        First free frame frequency [Hz] (given, or from an RA rating).
    tension_lb, head_size_in2 : float
        Stringing tension [lb] and head size [in^2].
    mains, crosses : int
        String pattern.
    ra : float or None
        The RA rating when the sheet gave one (``frequency_hz`` then is the lumped model's
        regression estimate; the frame model simulates the RA test instead).
    """

    mass_g: float
    balance_cm: float
    swingweight_kgcm2: float
    frequency_hz: float
    tension_lb: float
    head_size_in2: float
    mains: int
    crosses: int
    ra: float | None = None


#: What a spec sheet determines, and what keeps its assumed value.
DETERMINED = {"m2": "mass and balance", "m3": "mass and balance", "I": "swingweight",
              "k2": "frame frequency (k2/k3 kept at the base design's ratio)",
              "k3": "frame frequency (k2/k3 kept at the base design's ratio)",
              "k1": "string tension, head size and pattern (ball and string bed in series)",
              "m1": "the ball's mass"}
ASSUMED = {"c": "hand viscosity (base design)", "l1": "rod geometry (base design)", "l2": "rod geometry (base design)",
           "v0": "ball speed (base design)"}


def params_from_spec(spec: SpecSheet, base: Params, geometry: RacketGeometry,
                     ball_stiffness: float = BALL_STIFFNESS) -> Params:
    """The lumped parameters of a spec sheet, in closed form.

    m2 and m3 from the mass and balance (the two masses at G and at the grip mass's place),
    I from the swingweight (parallel-axis theorem), k2 and k3 scaled together from the base
    design so that the first free frequency is the given one (frequencies scale with the
    square root of the stiffness), k1 from the stringing, m1 the ball. l1, l2, c and v0 keep
    the base design's values.

    Raises
    ------
    ParameterError
        With the spec-sheet key when no racket with this geometry can have the spec sheet.
    """
    mass = spec.mass_g / 1000
    b = spec.balance_cm / 100
    x2, x3 = geometry.g_from_butt, geometry.grip_from_butt
    if not x3 < b < x2:
        raise ParameterError("balance_cm", f"{spec.balance_cm:g} cm must lie between the grip mass "
                             f"({x3 * 100:.1f} cm) and G ({x2 * 100:.1f} cm from the butt)")
    m2 = mass * (b - x3) / (x2 - x3)
    m3 = mass - m2
    sw = spec.swingweight_kgcm2 * 1e-4
    floor_rigid = mass * (b - SWING_AXIS) ** 2
    if sw <= floor_rigid:
        raise ParameterError("swingweight_kgcm2", f"{spec.swingweight_kgcm2:g} kg cm^2 is not above m (b - 10 cm)^2 "
                             f"= {floor_rigid * 1e4:.1f}: no racket of this mass and balance has it "
                             "(its moment of inertia would be negative)")
    inertia = sw - m2 * (x2 - SWING_AXIS) ** 2 - m3 * (x3 - SWING_AXIS) ** 2
    if inertia <= 0:
        floor_model = (sw - inertia) * 1e4
        raise ParameterError("swingweight_kgcm2", f"{spec.swingweight_kgcm2:g} kg cm^2 is below {floor_model:.1f}, "
                             f"the least the model reaches with G at {x2 * 100:.1f} cm and the grip mass at "
                             f"{x3 * 100:.1f} cm from the butt (its rod inertia I would be negative): "
                             "move racket.g_from_butt_cm or racket.grip_from_butt_cm")
    trial = base.replace(m1=BALL_MASS, m2=m2, m3=m3, I=inertia)
    f0 = free_frequencies(trial)[0]
    scale = (spec.frequency_hz / f0) ** 2
    k1 = k1_from_stringing(spec.tension_lb, spec.head_size_in2, spec.mains, spec.crosses, ball_stiffness)
    return trial.replace(k2=base.k2 * scale, k3=base.k3 * scale, k1=k1)


@dataclass(frozen=True)
class Racket:
    """The ``racket`` section of a config: the frame the model sits on, and how it was given.

    Attributes
    ----------
    geometry : RacketGeometry
    head_size_in2 : float
        Head size [in^2] (the string bed, the centre of the face).
    mains, crosses : int
        String pattern.
    tension_lb : float or None
        Stringing tension [lb], when given.
    spec : SpecSheet or None
        The spec sheet the lumped parameters were computed from (None: given directly).
    ball_stiffness : float
        Dynamic stiffness of the ball in series with the string bed [N/m].
    source : str
        Where the numbers come from (free text, e.g. a spec-sheet page).
    lead_positions_cm : tuple
        The config's own lead positions ``(name, cm from the butt)`` beside the standard ones.
    lead_g : tuple
        Lead tape on the racket ``(position name, g)`` (``racket.lead_g``; the frame model's),
        added to the racket of the spec sheet.
    """

    geometry: RacketGeometry
    head_size_in2: float = 100.0
    mains: int = 16
    crosses: int = 19
    tension_lb: float | None = None
    spec: SpecSheet | None = None
    ball_stiffness: float = BALL_STIFFNESS
    source: str = ""
    lead_positions_cm: tuple[tuple[str, float], ...] = ()
    lead_g: tuple[tuple[str, float], ...] = ()

    def face_centre_p(self) -> float:
        """The impact point p [m] at the centre of the strings."""
        g = self.geometry
        return float(g.p_of(g.length - face_centre_from_tip(self.head_size_in2)))
