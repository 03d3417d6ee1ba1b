"""What a match's recipe does to a frame config (``model.kind: frame``): the frame before and after.

The recipe of ``racketopt match`` is rigid-body (mass, balance, swingweight: :mod:`.match`), the
same on both models. On a frame it also moves the frame's first free bending frequency, the node
of its first mode and the three sweet spots; each is read from the frame model with the lead on it
as point masses: the matched racket is the config ``matched.yaml`` holds (the target with the
recipe added to its ``racket.lead_g``), built and swept over the strung face as ``sweep`` does.
"""

from __future__ import annotations

from ..analysis.frame_study import frame_of, strung_face, sweep_model
from ..config.derived import with_lead
from ..config.schema import Config, from_dict
from ..optimize.frame_outputs import sheet_numbers


def frame_sheet(cfg: Config) -> dict:
    """A frame config's spec sheet in bench units, its free f1, node and three sweet spots [cm from the tip]."""
    model = frame_of(cfg)
    return sheet_numbers(model, sweep_model(model, strung_face(cfg), cfg.params.v0))


def matched_frame_config(target: Config, grams: dict, name: str, description: str) -> tuple[dict, Config]:
    """The matched racket's config data (``matched.yaml``) and the config it loads as."""
    data = with_lead(target, grams, None, name, description)
    return data, from_dict(data, source=f"{target.source} (matched)", name=name)


def frame_effect(reference, target: Config, matched: Config) -> dict:
    """``{target, matched[, reference]}``: :func:`frame_sheet` of each frame (the reference's when it is one)."""
    out = {"target": frame_sheet(target), "matched": frame_sheet(matched)}
    if isinstance(reference, Config) and reference.kind == "frame":
        out["reference"] = frame_sheet(reference)
    return out
