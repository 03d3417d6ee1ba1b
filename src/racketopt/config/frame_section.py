"""``model.kind: frame`` and the ``model.frame`` section: how the flexible frame is set up.

The frame model needs a real racket: a ``racket`` section with a spec sheet (mass, balance,
swingweight, RA or frame frequency, stringing). Everything else has a documented default
(docs/frame.md):

=====================  =========================================================  ===========
key                    meaning                                                    default
=====================  =========================================================  ===========
``hand``               ``held`` (a grip over the handle) or ``free``              held
``elements``           beam elements along the frame                              34
``bending_modes``      bending modes kept in the modal model                      6
``damping_ratio``      structural damping of every bending mode of the frame      0.005
``stiffness_factors``  EI of the handle, throat and head relative to the scale   1, 1, 1
``window_ms``          the window over which the handle's vibration is read       30 ms
``samples``            output samples over the window                            1500
``rtol``, ``atol``     CVODES tolerances (atol in the states' SI units)           1e-7, 1e-10
``contact``            the contact phase's integrator: ``collocation`` (the      collocation
                       frame's modes exact, 20 µs steps) or ``cvodes``
``hand_stiffness``     the grip's total stiffness [N/m] (docs/frame.md, sec. 3)   2e4
``hand_damping``       the grip's total damping [N s/m]                           60
=====================  =========================================================  ===========

Beyond each key's range, these limits tie the keys to what a run needs and holds (each refused
at validation, naming its key):

- ``bending_modes`` at most ``elements``: the k-th mode of k elements is within 7 % (of 2k, 0.4 %);
  modes beyond the mesh are artefacts up to MHz that stall CVODES for minutes.
- ``model.params.v0`` of :data:`FRAME_V0` m/s: the fastest serve on record is 73 m/s (263 km/h);
  the ball law is fitted at 7-30 m/s, and below 1 m/s the contact outlasts any short window.
- ``window_ms`` of at least :data:`MIN_WINDOW_MS`: longer than the longest contact these inputs
  allow (about 10 ms: 1 m/s on a 30 lb, 200 in² bed; 8.1-9.9 ms on three catalogue frames, the
  Clash 100L held the longest), so a ball always leaves and e_A exists, and
  three periods of a 160 Hz first mode for the vibration's RMS.
- ``samples`` at least one per :data:`MAX_SAMPLE_INTERVAL_MS` (the shortest contact, 1.9 ms at
  80 m/s, gets 8 samples for its release time and peak), and at most
  ``(bending_modes + 4) * samples <=`` :data:`MAX_FRAME_STATE_SAMPLES`: a sweep holds the
  2 (bending_modes + 4) states of every sample at each of its 81 points, about 32 bytes per
  state and sample with the exact solution's complex intermediates, so 1 GB at the limit
  (20 000 samples with the default 6 modes, 5 882 with 30; 30 modes already need only 4 300
  for the Nyquist rate of their 72 kHz top mode over 30 ms).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from .design import OBJECTIVES as LUMPED_OBJECTIVES
from .params import PARAM_NAMES
from .yamltree import Tree, choice, number, section

KINDS = ("lumped", "frame")
HANDS = ("held", "free")
#: Integrators of the contact phase (docs/frame.md, section 4): exponential collocation, or CVODES.
CONTACT_INTEGRATORS = ("collocation", "cvodes")
FRAME_KEYS = ("hand", "elements", "bending_modes", "damping_ratio", "stiffness_factors", "window_ms", "samples",
              "rtol", "atol", "contact", "hand_stiffness", "hand_damping")
REGIONS = ("handle", "throat", "head")
#: Ball speeds [m/s] the frame model takes (the module's notes).
FRAME_V0 = (1.0, 80.0)
#: Shortest window [ms]: longer than any contact of the allowed inputs.
MIN_WINDOW_MS = 20.0
#: Longest sample interval [ms]: 8 samples over the shortest contact.
MAX_SAMPLE_INTERVAL_MS = 0.25
#: Most (bending_modes + 4) x samples: the states a sweep holds per point (1 GB over its 81 points).
MAX_FRAME_STATE_SAMPLES = 200_000
#: The grip's total stiffness [N/m] and damping [N s/m] (assumptions: docs/frame.md, section 3).
HAND_STIFFNESS = 2.0e4
HAND_DAMPING = 60.0
#: Their ranges: from a light touch to a grip far stiffer than a hand's tissue.
HAND_STIFFNESS_RANGE = (1.0e2, 1.0e6)
HAND_DAMPING_RANGE = (0.0, 1.0e4)


@dataclass(frozen=True)
class FrameSetup:
    """How a frame model is built and simulated (plain data; the model layer builds it).

    Attributes
    ----------
    hand : str
        ``held`` or ``free``.
    elements, bending_modes : int
        Beam elements and bending modes kept.
    damping_ratio : float
        Structural damping ratio of the free frame's bending modes [-].
    stiffness_factors : tuple of float
        EI factors of the handle, throat and head [-].
    window : float
        Simulated and analysed time [s].
    samples : int
        Output intervals over the window.
    rtol, atol : float
        CVODES tolerances (atol in the states' SI units).
    contact : str
        The contact phase's integrator, one of :data:`CONTACT_INTEGRATORS`.
    hand_stiffness, hand_damping : float
        The grip's total stiffness [N/m] and damping [N s/m] (used when ``hand`` is ``held``).
    """

    hand: str = "held"
    elements: int = 34
    bending_modes: int = 6
    damping_ratio: float = 0.005
    stiffness_factors: tuple[float, float, float] = (1.0, 1.0, 1.0)
    window: float = 0.030
    samples: int = 1500
    rtol: float = 1e-7
    atol: float = 1e-10
    contact: str = "collocation"
    hand_stiffness: float = HAND_STIFFNESS
    hand_damping: float = HAND_DAMPING


#: Keys of the ``model`` section that only the lumped model reads.
LUMPED_MODEL_KEYS = ("formulation", "contact", "contact_smoothing", "ball_restitution")


#: The keys of the ``simulation`` and ``sweep`` sections the frame model reads too (its impact point, its
#: sweep's points); their other keys are the lumped model's (its integrator, p in m, its sweep's range).
SHARED_SECTION_KEYS = {"simulation": ("from_tip_cm",), "sweep": ("points",)}


def lumped_mark(data: dict) -> str | None:
    """The first key of a config tree that only the lumped model reads (``model.formulation``,
    ``model.params.k1``, ``simulation.duration``, ``sweep.p_min``, a lumped design variable or
    objective), or None: a config that names one is written for the lumped model."""
    model = data.get("model") if isinstance(data.get("model"), dict) else {}
    for key in LUMPED_MODEL_KEYS:
        if key in model:
            return f"model.{key}"
    for name, shared in SHARED_SECTION_KEYS.items():
        block = data.get(name) if isinstance(data.get(name), dict) else {}
        for key in block:
            if key not in shared:
                return f"{name}.{key}"
    params = model.get("params") if isinstance(model.get("params"), dict) else {}
    for key in params:
        if key != "v0":
            return f"model.params.{key}"
    design = data.get("design") if isinstance(data.get("design"), dict) else {}
    variables = design.get("variables") if isinstance(design.get("variables"), dict) else {}
    for key in variables:
        if key in PARAM_NAMES:
            return f"design.variables.{key}"
    objective = design.get("objective") if isinstance(design.get("objective"), dict) else {}
    if objective.get("name") in LUMPED_OBJECTIVES:
        return "design.objective.name"
    return None


def kind_reason(data: dict, kind: str, has_sheet: bool) -> str:
    """Why a config runs on the model ``kind``, in words for ``validate`` (the rule of :func:`parse_kind`).

    Parameters
    ----------
    data : dict
        The config's tree as plain data (``Config.raw``).
    kind : str
        The model it runs on (``Config.kind``).
    has_sheet : bool
        Whether its racket is given by a spec sheet (``racket.spec``).
    """
    model = data.get("model") if isinstance(data.get("model"), dict) else {}
    if "kind" in model:
        return f"model.kind: {kind}"
    if kind == "frame":
        return "a spec sheet without model.kind"
    if not has_sheet:
        return "no spec sheet: the frame model needs racket.spec"
    return f"{lumped_mark(data)} is the lumped model's; model.kind: frame for the frame"


def parse_kind(tree: Tree, model: dict, has_sheet: bool) -> str:
    """``model.kind``: as given; else ``frame`` for a racket given by its spec sheet, unless the config
    names a key only the lumped model reads (:func:`lumped_mark`), and ``lumped`` otherwise."""
    if "kind" not in model:
        return "frame" if has_sheet and lumped_mark(tree.data) is None else "lumped"
    kind = choice(tree, "model.kind", model["kind"], KINDS)
    if kind == "frame" and not has_sheet:
        raise tree.error("model.kind", "the frame model needs a racket given by its spec sheet (racket.spec: mass_g, "
                         "balance_cm, swingweight_kgcm2, ra or frequency_hz, and racket.string_tension_lb)")
    return kind


def parse_frame(tree: Tree, model: dict, kind: str) -> FrameSetup | None:
    """The ``model.frame`` section (only with ``model.kind: frame``)."""
    if kind != "frame":
        if model.get("frame") is not None:
            raise tree.error("model.frame", "belongs to model.kind: frame")
        return None
    f = section(tree, model, "model.frame", FRAME_KEYS)
    d = FrameSetup()
    factors = d.stiffness_factors
    if "stiffness_factors" in f:
        raw: Any = f["stiffness_factors"]
        key = "model.frame.stiffness_factors"
        if not isinstance(raw, dict):
            raise tree.error(key, "give a factor per region, e.g. {handle: 1.0, throat: 1.2, head: 0.9}")
        unknown = sorted(set(raw) - set(REGIONS))
        if unknown:
            raise tree.error(f"{key}.{unknown[0]}", f"unknown region (regions: {', '.join(REGIONS)})")
        factors = tuple(number(tree, f"{key}.{r}", raw.get(r, 1.0), minimum=0.1, maximum=10.0) for r in REGIONS)
    window_ms = number(tree, "model.frame.window_ms", f.get("window_ms", d.window * 1e3), minimum=MIN_WINDOW_MS,
                       maximum=500.0)
    elements = int(number(tree, "model.frame.elements", f.get("elements", d.elements), integer=True, minimum=8,
                          maximum=200))
    modes = int(number(tree, "model.frame.bending_modes", f.get("bending_modes", d.bending_modes), integer=True,
                       minimum=1, maximum=30))
    if modes > elements:
        raise tree.error("model.frame.bending_modes", f"{modes} bending modes need at least as many elements (got "
                         f"{elements}): beyond that the mesh's modes are artefacts, up to MHz, that stall CVODES")
    samples = _samples(tree, f.get("samples", d.samples), window_ms, modes)
    _check_v0(tree, (model.get("params") or {}).get("v0"))
    return FrameSetup(
        hand=choice(tree, "model.frame.hand", f.get("hand", d.hand), HANDS),
        elements=elements,
        bending_modes=modes,
        damping_ratio=number(tree, "model.frame.damping_ratio", f.get("damping_ratio", d.damping_ratio),
                             minimum=0.0, maximum=0.5),
        stiffness_factors=factors,
        window=window_ms / 1e3,
        samples=samples,
        rtol=number(tree, "model.frame.rtol", f.get("rtol", d.rtol), minimum=1e-14, maximum=1e-2),
        atol=number(tree, "model.frame.atol", f.get("atol", d.atol), minimum=1e-16, maximum=1e-3),
        contact=choice(tree, "model.frame.contact", f.get("contact", d.contact), CONTACT_INTEGRATORS),
        hand_stiffness=number(tree, "model.frame.hand_stiffness", f.get("hand_stiffness", d.hand_stiffness),
                              minimum=HAND_STIFFNESS_RANGE[0], maximum=HAND_STIFFNESS_RANGE[1]),
        hand_damping=number(tree, "model.frame.hand_damping", f.get("hand_damping", d.hand_damping),
                            minimum=HAND_DAMPING_RANGE[0], maximum=HAND_DAMPING_RANGE[1]),
    )


def _samples(tree: Tree, value: Any, window_ms: float, modes: int) -> int:
    """``model.frame.samples``: fine enough for the shortest contact, few enough for memory (module notes)."""
    key = "model.frame.samples"
    samples = int(number(tree, key, value, integer=True, positive=True))
    least = math.ceil(window_ms / MAX_SAMPLE_INTERVAL_MS - 1e-9)
    if samples < least:
        raise tree.error(key, f"{samples:,} samples over {window_ms:g} ms are one every {window_ms / samples:.3g} ms: "
                         f"give at least {least:,} (one per {MAX_SAMPLE_INTERVAL_MS} ms, 8 over the shortest "
                         "contact)")
    most = MAX_FRAME_STATE_SAMPLES // (modes + 4)
    if samples > most:
        raise tree.error(key, f"must be at most {most:,} with {modes} bending modes (got {samples:,}): a sweep holds "
                         "2 (bending_modes + 4) states per sample at each of its 81 points, and (bending_modes + 4) x "
                         f"samples <= {MAX_FRAME_STATE_SAMPLES:,} keeps a sweep's memory near 1 GB")
    return samples


def _check_v0(tree: Tree, v0: Any):
    """``model.params.v0`` (already checked finite and positive) within :data:`FRAME_V0` for the frame model."""
    low, high = FRAME_V0
    if v0 is not None and not low <= float(v0) <= high:
        raise tree.error("model.params.v0", f"the frame model takes ball speeds of {low:g} to {high:g} m/s (got "
                         f"{float(v0):g}): its ball is fitted at 7-30 m/s, the fastest serve is 73 m/s")
