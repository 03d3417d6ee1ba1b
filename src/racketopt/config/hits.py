"""A player's hit distribution: where on the face and how fast the ball arrives (plain, validated data).

A hits file (YAML) or command-line flags give it; every problem is one line
``FILE:LINE: KEY: what is wrong`` (:class:`~racketopt.errors.ConfigError`):

.. code-block:: yaml

    name: tip_hitter                  # optional (default: the file name)
    description: free text
    hits:
      relative_to: face_centre        # tip (default) | face_centre: where 0 cm is
      from_tip_cm: {mean: -2.0, sd: 3.0}   # normal, truncated to the strung face [cm]
      # from_tip_cm: {uniform: [-6.0, 4.0]}  # or uniform over a range [cm]
      across_cm: {sd: 3.0}            # optional: recorded only (the model is planar)
      ball_speed: {mean: 25.0, sd: 3.0}    # optional [m/s]: normal, truncated to mean +- 3 sd
      # ball_speed: {values: [20, 25, 30], weights: [1, 2, 1]}   # or given speeds and weights
      # ball_speed: 25                     # or one speed

Positions are along the racket's long axis in cm, measured like "cm from the tip" (growing
toward the butt). With ``relative_to: face_centre`` the origin moves to the centre of the
strings of each racket: ``mean: -2`` is 2 cm nearer the tip than the centre. Without
``ball_speed`` every racket is hit at its own ``model.params.v0``.

The model is planar (every impact point lies on the long axis), so a spread across the
face (``across_cm``) cannot change its numbers: it is kept and reported, nothing more.
Turning the distribution into quadrature nodes on a given racket is
:func:`racketopt.analysis.hits.hit_rule`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import ConfigError
from .yamltree import Tree, choice, load_tree, number, read_text, safe_name, section, unknown

#: Origins of the positions: the tip, or each racket's face centre.
ORIGINS = ("tip", "face_centre")
#: Largest |position| and spread along the frame [cm]: the longest frame racketopt takes (racket.length_cm),
#: and what that limit is, for the error.
MAX_CM = 120.0
CM_LIMIT = f"the longest frame racketopt takes, {MAX_CM:g} cm (racket.length_cm)"
#: Largest ball speed [m/s] and most listed speeds.
MAX_SPEED = 100.0
MAX_SPEEDS = 50
#: A normal ball speed is truncated to mean +- this many standard deviations.
SPEED_SDS = 3.0
#: The spread of :func:`default_hits` [cm] (the sensitivity report's default, 3 cm).
DEFAULT_SD_CM = 3.0

#: The flag that sets each key (for one-line errors about flags).
FLAGS = {"hits.from_tip_cm.mean": "--mean-cm", "hits.from_tip_cm.sd": "--sd-cm",
         "hits.from_tip_cm.uniform": "--uniform-cm", "hits.relative_to": "--relative-to",
         "hits.across_cm.sd": "--across-sd-cm", "hits.ball_speed.mean": "--speed", "hits.ball_speed.sd": "--speed-sd",
         "hits.ball_speed": "--speed"}


@dataclass(frozen=True)
class AlongFace:
    """Where along the racket's long axis the ball lands [cm, measured like cm from the tip].

    Attributes
    ----------
    kind : str
        ``normal`` (truncated to the strung face) or ``uniform``.
    relative_to : str
        ``tip`` (positions in cm from the tip) or ``face_centre`` (0 cm at each racket's
        centre of the strings, negative toward the tip).
    mean_cm, sd_cm : float or None
        Mean and standard deviation of the untruncated normal [cm].
    range_cm : (float, float) or None
        The uniform range [cm].
    """

    kind: str
    relative_to: str
    mean_cm: float | None = None
    sd_cm: float | None = None
    range_cm: tuple[float, float] | None = None

    def on_racket(self, face_centre_cm: float) -> AlongFace:
        """The same distribution in cm from the tip of a racket whose face centre is ``face_centre_cm``."""
        if self.relative_to == "tip":
            return self
        shift = face_centre_cm
        if self.kind == "normal":
            return AlongFace("normal", "tip", self.mean_cm + shift, self.sd_cm)
        return AlongFace("uniform", "tip", range_cm=(self.range_cm[0] + shift, self.range_cm[1] + shift))


@dataclass(frozen=True)
class BallSpeed:
    """The ball speed at impact [m/s].

    Attributes
    ----------
    kind : str
        ``racket`` (each racket's own ``v0``), ``normal`` (truncated to mean +- 3 sd) or ``values``.
    mean, sd : float or None
        Of the normal [m/s].
    values, weights : tuple of float
        The given speeds [m/s] and their (relative, non-negative) weights.
    """

    kind: str
    mean: float | None = None
    sd: float | None = None
    values: tuple[float, ...] = ()
    weights: tuple[float, ...] = ()

    @property
    def range(self) -> tuple[float, float] | None:
        """The speeds a normal covers after truncation [m/s] (None for the other kinds)."""
        if self.kind != "normal":
            return None
        return self.mean - SPEED_SDS * self.sd, self.mean + SPEED_SDS * self.sd


@dataclass(frozen=True)
class HitDistribution:
    """A player's hits: along the face, across it (recorded only) and the ball speed.

    Attributes
    ----------
    name : str
        Names the output folder (default: the file name, or ``flags``).
    source : str
        The file, or ``command line``.
    along : AlongFace
    speed : BallSpeed
    across_sd_cm : float or None
        Spread across the face [cm]: recorded only (the model is planar).
    description : str
    lines : dict
        Line of every dotted key in the file (for errors found on a racket).
    raw : dict
        The file as plain data (for provenance).
    prefix : str
        The keys' prefix in errors: ``design.objective.`` for the hits of a config's robust
        objective ("" for a hits file).
    """

    name: str
    source: str
    along: AlongFace
    speed: BallSpeed
    across_sd_cm: float | None = None
    description: str = ""
    lines: dict = field(default_factory=dict, repr=False, compare=False)
    raw: dict = field(default_factory=dict, repr=False, compare=False)
    prefix: str = field(default="", repr=False, compare=False)

    def error(self, key: str, message: str) -> ConfigError:
        """A :class:`ConfigError` at ``key`` of this distribution's file (or its flag), the key with its prefix."""
        if self.source == "command line":
            return ConfigError(self.source, None, FLAGS.get(key, key), message)
        return ConfigError(self.source, Tree(self.raw, self.lines, self.source).line(key), self.prefix + key, message)

    def as_dict(self) -> dict:
        """Plain data for result files."""
        a, s = self.along, self.speed
        return {"name": self.name, "source": self.source, "description": self.description,
                "along": {"kind": a.kind, "relative_to": a.relative_to, "mean_cm": a.mean_cm, "sd_cm": a.sd_cm,
                          "range_cm": None if a.range_cm is None else list(a.range_cm)},
                "across_sd_cm": self.across_sd_cm,
                "ball_speed": {"kind": s.kind, "mean": s.mean, "sd": s.sd, "values": list(s.values),
                               "weights": list(s.weights)}}


def _along(tree: Tree, h: dict) -> AlongFace:
    relative_to = choice(tree, "hits.relative_to", h.get("relative_to", "tip"), ORIGINS)
    key = "hits.from_tip_cm"
    a = section(tree, h, key, ("mean", "sd", "uniform"), required=True)
    if "uniform" in a:
        if "mean" in a or "sd" in a:
            raise tree.error(key, "give either mean and sd (a normal) or uniform: [a, b], not both")
        value = a["uniform"]
        if not isinstance(value, list) or len(value) != 2:
            raise tree.error(f"{key}.uniform", "give two numbers [a, b] in cm")
        lo, hi = (number(tree, f"{key}.uniform[{i}]", v, minimum=-MAX_CM, maximum=MAX_CM, limit=CM_LIMIT)
                  for i, v in enumerate(value))
        if not lo < hi:
            raise tree.error(f"{key}.uniform", f"the range must run from low to high (got [{lo}, {hi}])")
        return AlongFace("uniform", relative_to, range_cm=(float(lo), float(hi)))
    for k in ("mean", "sd"):
        if k not in a:
            raise tree.error(key, f"needs {k} (a normal) or uniform: [a, b]")
    mean = number(tree, f"{key}.mean", a["mean"], minimum=-MAX_CM, maximum=MAX_CM, limit=CM_LIMIT)
    sd = number(tree, f"{key}.sd", a["sd"], positive=True, maximum=MAX_CM, limit=CM_LIMIT)
    return AlongFace("normal", relative_to, float(mean), float(sd))


def _speed(tree: Tree, h: dict) -> BallSpeed:
    key = "hits.ball_speed"
    value = h.get("ball_speed")
    if value is None:
        return BallSpeed("racket")
    if not isinstance(value, dict):
        v = number(tree, key, value, positive=True, maximum=MAX_SPEED)
        return BallSpeed("values", values=(float(v),), weights=(1.0,))
    s = section(tree, h, key, ("mean", "sd", "values", "weights"))
    if "values" in s:
        if "mean" in s or "sd" in s:
            raise tree.error(key, "give either mean and sd (a normal) or values (and weights), not both")
        values = s["values"]
        if not isinstance(values, list) or not values:
            raise tree.error(f"{key}.values", "give a list of speeds in m/s")
        if len(values) > MAX_SPEEDS:
            raise tree.error(f"{key}.values", f"{len(values)} speeds: more than the limit {MAX_SPEEDS}")
        speeds = tuple(float(number(tree, f"{key}.values[{i}]", v, positive=True, maximum=MAX_SPEED))
                       for i, v in enumerate(values))
        weights = s.get("weights", [1.0] * len(speeds))
        if not isinstance(weights, list) or len(weights) != len(speeds):
            raise tree.error(f"{key}.weights", f"give one weight per speed ({len(speeds)})")
        weights = tuple(float(number(tree, f"{key}.weights[{i}]", w, non_negative=True, maximum=1e12))
                        for i, w in enumerate(weights))
        if not sum(weights) > 0:
            raise tree.error(f"{key}.weights", "at least one weight must be positive")
        return BallSpeed("values", values=speeds, weights=weights)
    if "weights" in s:
        raise tree.error(f"{key}.weights", "weights need values")
    for k in ("mean", "sd"):
        if k not in s:
            raise tree.error(key, f"needs {k} (a normal), or values (and weights)")
    mean = float(number(tree, f"{key}.mean", s["mean"], positive=True, maximum=MAX_SPEED))
    sd = float(number(tree, f"{key}.sd", s["sd"], positive=True, maximum=MAX_SPEED))
    if not mean - SPEED_SDS * sd > 0:
        raise tree.error(f"{key}.sd", f"the normal truncated to mean +- {SPEED_SDS:g} sd would reach "
                         f"{mean - SPEED_SDS * sd:g} m/s: the ball speed must stay positive (make sd at most "
                         f"{mean / SPEED_SDS:.3g} m/s)")
    return BallSpeed("normal", mean, sd)


def parse_hits(tree: Tree, name: str | None = None) -> HitDistribution:
    """A :class:`HitDistribution` from a parsed tree (a hits file's top level)."""
    for k in tree.data:
        if k not in ("name", "description", "hits"):
            raise tree.error(k, unknown(k, ("name", "description", "hits"), "section"))
    h = section(tree, tree.data, "hits", ("relative_to", "from_tip_cm", "across_cm", "ball_speed"), required=True)
    along = _along(tree, h)
    across = None
    if h.get("across_cm") is not None:
        c = section(tree, h, "hits.across_cm", ("sd",))
        if "sd" not in c:
            raise tree.error("hits.across_cm", "needs sd [cm]")
        across = float(number(tree, "hits.across_cm.sd", c["sd"], positive=True, maximum=MAX_CM, limit=CM_LIMIT))
    speed = _speed(tree, h)
    description = tree.data.get("description", "")
    if not isinstance(description, str):
        raise tree.error("description", "must be text")
    return HitDistribution(safe_name(tree, tree.data.get("name", name), default="hits"), tree.source, along, speed,
                           across, description, dict(tree.lines), tree.data)


def load_hits(path: str | Path) -> HitDistribution:
    """Load and validate a hits file (see the module docstring).

    Raises
    ------
    ConfigError
        On any problem, with file, line and key.
    """
    path = Path(path)
    return parse_hits(load_tree(read_text(path), str(path)), path.stem)


def loads_hits(text: str, source: str = "<string>", name: str | None = None) -> HitDistribution:
    """A :class:`HitDistribution` from YAML text."""
    return parse_hits(load_tree(text, source), name)


def default_hits() -> HitDistribution:
    """Hits around each racket's face centre with a spread of :data:`DEFAULT_SD_CM`, at each racket's v0."""
    return hits_from_flags()


def hits_from_flags(mean_cm: Any = None, sd_cm: Any = None, uniform_cm: Any = None, relative_to: Any = None,
                    across_sd_cm: Any = None, speed: Any = None, speed_sd: Any = None,
                    name: str = "flags") -> HitDistribution:
    """A :class:`HitDistribution` from command-line values (errors name the flag).

    Without ``mean_cm`` and ``uniform_cm`` the mean is each racket's face centre (and
    ``relative_to`` must not say otherwise); without ``sd_cm`` the spread is
    :data:`DEFAULT_SD_CM`. ``speed`` alone is one ball speed, with ``speed_sd`` a normal.
    """
    if mean_cm is None and uniform_cm is None:
        if relative_to == "tip":
            raise ConfigError("command line", None, "--relative-to", "tip needs --mean-cm or --uniform-cm")
        along: dict = {"mean": 0.0}
        relative_to = "face_centre"
    else:
        along = {"mean": mean_cm} if uniform_cm is None else {"uniform": list(uniform_cm)}
    if mean_cm is not None and uniform_cm is not None:
        raise ConfigError("command line", None, "--uniform-cm", "give either --mean-cm (and --sd-cm) or --uniform-cm")
    if uniform_cm is None:
        along["sd"] = DEFAULT_SD_CM if sd_cm is None else sd_cm
    elif sd_cm is not None:
        raise ConfigError("command line", None, "--sd-cm", "a uniform range (--uniform-cm) has no sd")
    hits: dict = {"relative_to": relative_to or "tip", "from_tip_cm": along}
    if across_sd_cm is not None:
        hits["across_cm"] = {"sd": across_sd_cm}
    if speed_sd is not None and speed is None:
        raise ConfigError("command line", None, "--speed-sd", "needs --speed (the mean ball speed)")
    if speed is not None:
        hits["ball_speed"] = speed if speed_sd is None else {"mean": speed, "sd": speed_sd}
    tree = Tree({"name": name, "hits": hits}, {}, "command line")
    try:
        return parse_hits(tree)
    except ConfigError as exc:
        key = exc.key.split("[")[0]
        raise ConfigError("command line", None, FLAGS.get(key, key), exc.message) from None
