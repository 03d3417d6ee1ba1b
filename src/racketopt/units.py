"""The one table of units and labels of racketopt.

Every quantity racketopt reads or writes has its SI unit here, and every quantity a
figure or a table shows has its label here; modules look them up instead of keeping
tables of their own. Also here: the one number formatter of tables and texts.
"""

from __future__ import annotations

import math

import numpy as np

#: Model parameters (and the impact point ``p``).
PARAMETERS: dict[str, str] = {
    "m1": "kg", "m2": "kg", "m3": "kg", "I": "kg m^2",
    "k1": "N/m", "k2": "N/m", "k3": "N/m", "c": "N s/m",
    "l1": "m", "l2": "m", "v0": "m/s", "p": "m",
}

#: One-line meaning of each parameter.
DESCRIPTIONS: dict[str, str] = {
    "m1": "ball and string mass",
    "m2": "partial racket mass of the rod (centre of gravity G)",
    "m3": "partial racket mass at the grip",
    "I": "moment of inertia of the rod about G",
    "k1": "stiffness of strings and ball",
    "k2": "strong stiffness joining rod and grip mass (joint at -l1)",
    "k3": "weak stiffness joining rod and grip mass (joint at +l2)",
    "c": "viscosity of the hand at the grip",
    "l1": "distance from the k2 joint to G",
    "l2": "distance from the k3 joint to G",
    "v0": "ball speed at impact, dx1/dt(0)",
    "p": "impact point: distance from G along the rod",
}

#: States of the model, in order: positions then velocities.
STATES: dict[str, str] = {"x1": "m", "x2": "m", "theta": "rad", "x3": "m",
                          "v1": "m/s", "v2": "m/s", "omega": "rad/s", "v3": "m/s"}

#: Outputs of the model along an impact.
OUTPUTS: dict[str, str] = {"alpha": "rad/s^2", "alpha_dot": "rad/s^3", "alpha_ddot": "rad/s^4",
                           "contact_force": "N", "hand_force": "N", "delta1": "m", "energy": "J",
                           "shaft_moment": "N m"}

#: Numbers of one impact (``impact_summary``) and of a sweet-spot curve.
SUMMARY: dict[str, str] = {
    "p": "m", "peak_to_peak": "rad/s^2", "alpha_max": "rad/s^2", "alpha_min": "rad/s^2",
    "t_alpha_max": "s", "t_alpha_min": "s", "window": "s", "spectrum_peaks_hz": "Hz",
    "spectrum_highest_peak_hz": "Hz", "hand_force_peak": "N", "contact_time": "s",
    "rebound_speed": "m/s", "e_apparent": "", "peak_contact_force": "N"}

#: Flat outputs of batch cases.
STUDY_OUTPUTS: dict[str, str] = {
    **{k: v for k, v in SUMMARY.items() if k != "spectrum_peaks_hz"},
    "contacts": "", "sweet_spot": "m", "min_peak_to_peak": "rad/s^2", "width": "m", "level": "rad/s^2",
    "released": "", "contact_message": "", "impact_message": "",
    "interval_low": "m", "interval_high": "m", "sweet_spot_baseline": "m", "sweet_spot_optimum": "m",
    "sweet_spot_target": "m", "width_level": "rad/s^2", "width_baseline": "m", "width_optimum": "m",
    "iterations": "", "solver_wall_time_s": "s", "wall_time_s": "s",
    "sweet_spot_from_tip_cm": "cm", "shock_sweet_spot": "m", "shock_sweet_spot_from_tip_cm": "cm",
    "min_hand_force_peak": "N", "power_sweet_spot": "m", "power_sweet_spot_from_tip_cm": "cm",
    "max_rebound_speed": "m/s", "sweet_spots_message": "",
}

#: Outputs of a batch study on a frame base (``model.kind: frame``), in the bench's units: positions in cm
#: from the tip, the contact time in ms (``optimum_<variable>`` and ``constraint_<name>`` take the frame
#: design's units, :mod:`racketopt.config.frame_design`).
FRAME_STUDY_OUTPUTS: dict[str, str] = {
    "impact_from_tip_cm": "cm", "contact_time_ms": "ms", "e_apparent": "", "rebound_speed_m_s": "m/s",
    "peak_force_N": "N", "handle_vibration_rms_m_s": "m/s", "shock_m_s2": "m/s^2", "released": "",
    "impact_message": "",
    "vibration_sweet_spot_from_tip_cm": "cm", "shock_sweet_spot_from_tip_cm": "cm",
    "power_sweet_spot_from_tip_cm": "cm", "min_handle_vibration_rms_m_s": "m/s", "min_shock_m_s2": "m/s^2",
    "max_e_apparent": "", "node_from_tip_cm": "cm", "percussion_centre_from_tip_cm": "cm", "e_apparent_centre": "",
    "sweep_points": "", "sweet_spots_message": "",
    "solve_status": "", "ipopt_status": "", "objective_baseline": "m/s", "objective_optimum": "m/s",
    "objective_nlp": "m/s", "violated": "", "recipe_lead_total_g": "g", "recipe_objective": "m/s",
    "recipe_violated": "", "iterations": "", "solver_wall_time_s": "s", "wall_time_s": "s",
}

#: Measured quantities of a calibration.
MEASUREMENTS: dict[str, str] = {"frequency": "Hz", "contact_time": "s", "rebound_speed": "m/s",
                                "e_apparent": "", "total_mass": "kg", "time_series": "",
                                "time_shift": "s"}

#: Readable names of quantities, for figure axes and tables.
LABELS: dict[str, str] = {
    "sweet_spot": "sweet spot", "min_peak_to_peak": "minimum first peak-to-peak", "width": "sweet-spot width",
    "peak_to_peak": "first peak-to-peak", "spectrum_highest_peak_hz": "highest spectrum peak",
    "hand_force_peak": "peak hand force", "contact_time": "contact time", "e_apparent": "apparent COR e_A",
    "rebound_speed": "rebound speed", "sweet_spot_optimum": "verified sweet spot of the optimum",
    "objective_optimum": "verified objective of the optimum", "width_optimum": "sweet-spot width of the optimum",
    "level": "width level L", "interval_low": "low end of the sweet-spot interval",
    "interval_high": "high end of the sweet-spot interval", "objective_baseline": "verified objective of the baseline",
    "sweet_spot_baseline": "sweet spot of the baseline", "width_baseline": "sweet-spot width of the baseline",
    "iterations": "IPOPT iterations", "solver_wall_time_s": "solve time", "alpha_max": "largest alpha",
    "alpha_min": "smallest alpha",
    "design.objective.p": "target sweet spot p*", "simulation.p": "impact point p", "v0": "ball speed v0",
    "simulation.p_from_tip_cm": "impact point, from the tip",
    "alpha": "angular acceleration α", "shaft_moment": "shaft bending moment",
    "sweet_spot_from_tip_cm": "vibration sweet spot from the tip", "shock_sweet_spot": "shock sweet spot",
    "shock_sweet_spot_from_tip_cm": "shock sweet spot from the tip", "power_sweet_spot": "power sweet spot",
    "power_sweet_spot_from_tip_cm": "power sweet spot from the tip", "min_hand_force_peak": "least peak hand force",
    "max_rebound_speed": "largest rebound speed",
    # a frame base's outputs and factors (docs/frame.md)
    "impact_from_tip_cm": "impact point, from the tip", "contact_time_ms": "contact time",
    "rebound_speed_m_s": "rebound speed", "peak_force_N": "peak contact force",
    "handle_vibration_rms_m_s": "handle vibration (RMS)", "shock_m_s2": "initial shock at the hand",
    "vibration_sweet_spot_from_tip_cm": "vibration sweet spot, from the tip",
    "node_from_tip_cm": "node of mode 1, from the tip", "e_apparent_centre": "e_A at the centre of the strings",
    "percussion_centre_from_tip_cm": "centre of percussion for the hand, from the tip",
    "min_handle_vibration_rms_m_s": "least handle vibration (RMS)", "min_shock_m_s2": "least initial shock",
    "max_e_apparent": "largest e_A", "objective_nlp": "worst vibration of the optimum, NLP",
    "racket.string_tension_lb": "string tension", "racket.spec.ra": "RA", "racket.spec.frequency_hz": "frame frequency",
    "racket.spec.swingweight_kgcm2": "swingweight", "racket.spec.mass_g": "mass", "racket.spec.balance_cm": "balance",
    "racket.head_size_in2": "head size", "simulation.from_tip_cm": "impact point, from the tip",
    "model.params.v0": "ball speed v0", "model.frame.damping_ratio": "frame damping ratio",
}


def unit_of(name: str) -> str:
    """The unit of a named quantity, parameter or design variable ("" when dimensionless or unknown).

    Lead masses (``lead_g.<position>``) are in g and the string tension in lb: the bench's units.
    """
    if name.startswith("lead_g."):
        return "g"
    if name == "string_tension_lb":
        return "lb"
    for table in (PARAMETERS, SUMMARY, STUDY_OUTPUTS, OUTPUTS, STATES, MEASUREMENTS):
        if name in table:
            return table[name]
    return ""


def fmt(x, digits: int = 4, spec: str | None = None) -> str:
    """A number for people: ``digits`` significant digits, or the format ``spec`` (e.g. ``".1f"``).

    None and non-finite numbers give "–", booleans "yes"/"no", whole numbers their
    digits (without ``spec``), and text stays as it is.
    """
    if x is None:
        return "–"
    if isinstance(x, str):
        return x
    if isinstance(x, (bool, np.bool_)):
        return "yes" if x else "no"
    if isinstance(x, (int, np.integer)) and spec is None:
        return str(int(x))
    try:
        value = float(x)
    except (TypeError, ValueError):
        return str(x)
    if not math.isfinite(value):
        return "–"
    return format(value, spec) if spec is not None else f"{value:.{digits}g}"


#: The three frequencies of a racket, named the same in every output (docs/racket.md, "Frequencies: the words"):
#: the frame alone and undamped (ball gone, no hand), the frame with the hand's damper, and the frame
#: with the ball on the strings (the modes of an impact).
FREQUENCY_NAMES: dict[str, str] = {"free": "free frame", "hand": "hand-held frame",
                                   "ball": "with the ball on the strings"}


def frequency_label(which: str, mode: int = 1) -> str:
    """``"mode 1, free frame"``: a frequency's name (``which``: ``free``, ``hand`` or ``ball``) for tables."""
    return f"mode {mode}, {FREQUENCY_NAMES[which]}"


#: Digits after the point of a number shown on the bench, by its unit (the explorer's numbers).
BENCH_DECIMALS: dict[str, int] = {"cm": 1, "cm from the tip": 1, "cm from the butt": 2, "g": 1, "kg cm²": 1,
                                  "lb": 1, "kg": 1, "Hz": 1, "ms": 2, "rad/s²": 0, "N": 1, "m/s": 2, "-": 3,
                                  "m": 4, "rating": 1}


def bench_value(x, unit: str) -> str:
    """A number as the bench reads it: the decimals of :data:`BENCH_DECIMALS` for its unit, thousands separated
    (``27.5`` cm, ``9,642`` rad/s²); four significant digits for other units."""
    if unit not in BENCH_DECIMALS:
        return fmt(x)
    return fmt(x, spec=f",.{BENCH_DECIMALS[unit]}f")


#: One pound [kg] (the international avoirdupois pound): a tension of T lb is the weight of T * KG_PER_LB kg.
KG_PER_LB = 0.45359237


def tension_text(lb, digits: int = 1) -> str:
    """A string tension in lb with kg beside it: ``"55.0 lb (24.9 kg)"`` ("–" when missing)."""
    if lb is None or not math.isfinite(lb):
        return "–"
    return f"{lb:.{digits}f} lb ({lb * KG_PER_LB:.{digits}f} kg)"
