"""The allowed range of a bench number, and a hint for one given in the wrong unit: ``balance_cm: 330``
("mm? give cm: 330 mm is 33 cm").

:func:`bench_range` says what a racket's mass [g], balance [cm from the butt], swingweight [kg cm²]
and stringing tension [lb] may be, and what that range is (the frame's length, the range of
rackets); :func:`racketopt.config.yamltree.bench_number` checks a value against it wherever such a
number is read: a racket's spec sheet, the spec-sheet constraints of a design (lumped and frame)
and ``racketopt match --target-*``. :func:`slip_hint` is asked by
:func:`racketopt.config.yamltree.number` whenever a value is out of its range, by the key's last
part (``balance_cm``, ``mass_g``, ``swingweight_kgcm2``, ``string_tension_lb``). A hint is given
only when the value in the other unit is one a racket has (:attr:`BenchRange.plausible`): 75 mm
is 7.5 cm, no racket's balance, so ``balance_cm: 75`` gets the range and no hint.
"""

from __future__ import annotations

from dataclasses import dataclass

from .racket import POINT

#: One pound-force [N] and one kilogram [lb].
N_PER_LBF = 4.4482216152605
LB_PER_KG = 1 / 0.45359237
#: Stringing tensions a racket takes [lb] (machines string 30 to 90 lb; most rackets 40 to 65).
TENSION_RANGE_LB = (30.0, 90.0)
#: Masses of rackets racketopt takes [g].
MASS_RANGE_G = (100.0, 1000.0)
#: The most swingweight racketopt takes [kg cm²], and where rackets' swingweights lie (the unit hints' range).
MAX_SWINGWEIGHT = 1000.0
RACKET_SWINGWEIGHTS = (250.0, 400.0)
#: A racket's balance is within this many points (1/8 in each) of its frame's middle (the unit hints' range).
BALANCE_POINTS = 40

#: Per key: (other unit, factor to the key's unit, the key's unit), tried in order.
SLIPS = {
    "balance_cm": (("mm", 0.1, "cm"), ("m", 100.0, "cm")),
    "mass_g": (("kg", 1000.0, "g"),),
    "swingweight_kgcm2": (("kg mm²", 0.01, "kg cm²"), ("g cm²", 0.001, "kg cm²"), ("kg m²", 1e4, "kg cm²")),
    "string_tension_lb": (("N", 1 / N_PER_LBF, "lb"), ("kg", LB_PER_KG, "lb")),
}
#: The bench numbers :func:`bench_range` knows.
BENCH_QUANTITIES = tuple(SLIPS)


@dataclass(frozen=True)
class BenchRange:
    """The allowed values of a bench number and what they are.

    Attributes
    ----------
    positive : bool
        The value must be above 0.
    minimum, maximum : float or None
        Its least and largest allowed values, in the number's unit.
    limit : str
        What the range is, for the error (``"the frame's length, 68.58 cm (racket.length_cm)"``).
    plausible : tuple of float
        Where a racket's value lies, in the number's unit: a unit hint is given only when the
        value in the other unit lands here.
    """

    positive: bool
    minimum: float | None
    maximum: float | None
    limit: str
    plausible: tuple[float, float]


#: The last parts of a bound's key (``design.constraints.spec.balance_cm.target``) that name no quantity.
BOUND_PARTS = ("min", "max", "target")


def quantity_of(key: str) -> str:
    """The quantity a dotted key names: its last part without an index, or the part before a bound's
    ``min``, ``max`` or ``target`` (``design.constraints.balance_cm[0]`` and
    ``design.constraints.spec.balance_cm.target`` are ``balance_cm``)."""
    parts = key.split(".")
    if len(parts) > 1 and parts[-1] in BOUND_PARTS:
        parts.pop()
    return parts[-1].split("[", 1)[0]


def bench_range(name: str, length_cm: float | None = None, length_key: str = "racket.length_cm") -> BenchRange:
    """The allowed range of a bench number.

    Parameters
    ----------
    name : str
        ``mass_g``, ``balance_cm``, ``swingweight_kgcm2`` or ``string_tension_lb``.
    length_cm : float, optional
        The frame's length [cm]: a balance [cm from the butt] lies on it (needed for ``balance_cm``).
    length_key : str
        Where that length comes from, named in the error.
    """
    if name == "mass_g":
        lo, hi = MASS_RANGE_G
        return BenchRange(False, lo, hi, f"the range of rackets racketopt takes, {lo:g} to {hi:g} g", MASS_RANGE_G)
    if name == "balance_cm":
        if length_cm is None:
            raise ValueError("a balance needs the frame's length")
        half, reach = length_cm / 2, BALANCE_POINTS * POINT * 100
        return BenchRange(True, None, length_cm, f"the frame's length, {length_cm:g} cm ({length_key})",
                          (half - reach, half + reach))
    if name == "swingweight_kgcm2":
        lo, hi = RACKET_SWINGWEIGHTS
        return BenchRange(True, None, MAX_SWINGWEIGHT, f"the most racketopt takes, {MAX_SWINGWEIGHT:g} kg cm² "
                          f"(rackets: {lo:g}-{hi:g})", RACKET_SWINGWEIGHTS)
    if name == "string_tension_lb":
        lo, hi = TENSION_RANGE_LB
        return BenchRange(False, lo, hi, f"stringing tensions, {lo:g} to {hi:g} lb", TENSION_RANGE_LB)
    raise ValueError(f"{name!r} is not a bench number")


def slip_hint(key: str, value: float, lo: float | None, hi: float | None) -> str:
    """``"; mm? give cm: 330 mm is 33 cm"`` for an out-of-range value of a bench key, or ``""``.

    Parameters
    ----------
    key : str
        The dotted key (its last part, without an index ``[0]``, chooses the hints).
    value : float
        The value given, in the key's unit.
    lo, hi : float or None
        Where the value in the other unit must land for a hint, in the key's unit (a racket's
        values, :attr:`BenchRange.plausible`).
    """
    for other, factor, unit in SLIPS.get(quantity_of(key), ()):
        converted = value * factor
        if (lo is None or converted >= lo) and (hi is None or converted <= hi):
            return f"; {other}? give {unit}: {value:,g} {other} is {converted:,.4g} {unit}"
    return ""
