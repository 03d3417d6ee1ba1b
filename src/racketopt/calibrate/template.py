"""A config from a model and a template: what ``fitted.yaml`` holds, and the check of ``template:``."""

from __future__ import annotations

from ..config import Config, ModelSpec, Params, from_dict
from ..config.derived import racket_section
from ..errors import ConfigError

#: Sections of the template copied into the fitted config.
TEMPLATE_SECTIONS = ("simulation", "sweep", "design")


def config_data(template: Config | None, name: str, description: str, spec: ModelSpec, smoothing: float,
                params: Params, with_design: bool = True) -> dict:
    """Plain config data: the model plus the template's simulation, sweep and design sections.

    A template with a racket section also gives the fitted racket its frame (geometry spelled
    out, without the spec sheet: the fitted parameters replace it), so that the fitted racket
    is placed in cm from the tip by ``spec`` and ``compare``; when the fitted rod no longer fits
    on that frame, the racket section is left out.

    Parameters
    ----------
    template : Config or None
        The template config (its sections and its ``contact_smoothing`` [m] are taken), or None.
    name, description : str
    spec : ModelSpec
        Formulation and contact law of the model.
    smoothing : float
        Softplus width [m] of unilateral contact, used when there is no template.
    params : Params
        All model parameters (SI units).
    with_design : bool
        False leaves the template's design section out.

    Returns
    -------
    dict
        Data that :func:`racketopt.config.from_dict` accepts.

    Raises
    ------
    ConfigError
        When the data do not make a valid config (e.g. the template's design does not fit).
    """
    model = {"formulation": spec.formulation, "contact": spec.contact}
    if spec.contact == "unilateral":
        # the softplus width is a setting of the design optimiser: the template's, if it has one
        model["contact_smoothing"] = template.contact_smoothing if template is not None else smoothing
    model["params"] = {k: float(v) for k, v in params.as_dict().items()}
    data = {"name": name, "description": description, "model": model}
    if template is not None:
        for section in TEMPLATE_SECTIONS:
            if section in template.raw and (section != "design" or with_design):
                data[section] = template.raw[section]
    if template is not None and template.racket is not None:
        with_racket = {**data, "racket": racket_section(template)}
        try:
            from_dict(with_racket, source="fitted config")
            return with_racket
        except ConfigError:
            pass  # the fitted rod leaves the frame: no racket section
    from_dict(data, source="fitted config")  # validate (raises ConfigError)
    return data
