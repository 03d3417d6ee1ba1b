"""What a worker runs: one case from plain data, to one flat record.

:func:`run_case` is what every executor (process pool, thread pool, Dask) calls; it is a
top-level function of an importable module so that spawn and forkserver workers can find it
by name. Workers receive plain data only (the base config's raw mapping and the case's
changes) and build, and cache per process, their own CasADi functions. A case runs on its
config's model (:data:`MODELS`: the lumped runs here, the frame's in :mod:`.frame_worker`).
"""

from __future__ import annotations

import copy
import os
import re
import socket
import threading
import time
import traceback
from collections.abc import Sequence

from ..analysis import curve_for_config, impact_summary
from ..analysis.sweetspots import three_sweet_spots
from ..config import Config, from_dict
from ..config.caveats import with_caveats
from ..io import plain
from ..optimize import solve
from ..simulation import simulate
from .frame_worker import compute_frame_outputs, select_frame
from .study import digest

_BASE_CACHE: dict[str, Config] = {}
_RUN_LOCK = threading.Lock()  # one case at a time per process: CasADi's nlpsol is not thread-safe


def _base_config(base: dict) -> Config:
    """The base config of a task, built once per process (a few recent ones are kept)."""
    key = digest(base)
    cfg = _BASE_CACHE.get(key)
    if cfg is None:
        if len(_BASE_CACHE) > 8:
            _BASE_CACHE.clear()
        cfg = _BASE_CACHE[key] = from_dict(copy.deepcopy(base["raw"]), source=base["source"], name=base["name"])
    return cfg


def _flatten_simulate(summary: dict) -> dict:
    """The outputs of one impact: the summary's ``message`` (why one of its numbers is None) as
    ``impact_message``, the contact's as ``contact_message``."""
    out = {k: v for k, v in summary.items() if k not in ("spectrum_peaks_hz", "contact", "message")}
    out["impact_message"] = summary.get("message")
    for i, f in enumerate(summary.get("spectrum_peaks_hz") or []):
        out[f"spectrum_peak_{i + 1}_hz"] = f
    contact = summary.get("contact")
    if contact:
        out.update({k: v for k, v in contact.items() if k != "message"})
        out["contact_message"] = contact.get("message")
    return out


def _solve_outputs(result) -> dict:
    """The outputs of one solve; a design whose verification failed has None for its verified values
    (``solve_status`` is then ``failed`` and ``solve_message`` says why)."""
    d = result.as_dict()
    ss = d["sweet_spot"]
    out = {"solve_status": result.status, "solve_message": result.message,
           "objective_baseline": d["objective"]["baseline"], "objective_optimum": d["objective"]["optimum"],
           "sweet_spot_baseline": ss["baseline"], "sweet_spot_optimum": ss["optimum"],
           "sweet_spot_target": ss["target"], "width_level": ss["width_level"],
           "width_baseline": ss["width_baseline"], "width_optimum": ss["width_optimum"]}
    for v in d["variables"]:
        out[f"optimum_{v['name']}"] = v["optimum"]
    for c in d["constraints"]:
        if not c["name"].startswith("bounds_"):
            out[f"constraint_{c['name']}"] = c["value"]
    out["violated"] = (None if result.optimum_verified is None  # unknown: the optimum could not be verified
                       else ", ".join(c["name"] for c in d["constraints"] if not c["holds"]))
    out["iterations"] = d["solver"]["iterations"]
    out["solver_wall_time_s"] = result.wall_time_s
    return out


def _select(outputs: dict, names: Sequence[str] | None, run: str) -> dict:
    """Keep the outputs a study asks for (families by their name: spectrum_peaks_hz, optimum, constraint).

    ``solve_status`` is always kept, ``released`` and ``contact_message`` with any contact number, and
    ``impact_message`` with the spectrum peaks.
    """
    if not names:
        return outputs
    keep = set(names) | ({"solve_status"} if run == "solve" else set())
    if keep & {"contact_time", "rebound_speed", "e_apparent"}:
        keep |= {"released", "contact_message"}  # a missing number comes with why
    if keep & {"spectrum_highest_peak_hz", "spectrum_peaks_hz"}:
        keep.add("impact_message")
    if keep & set(SPOT_OUTPUTS):
        keep.add("sweet_spots_message")
    prefixes = tuple(prefix for family, prefix in (("spectrum_peaks_hz", "spectrum_peak_"), ("optimum", "optimum_"),
                                                   ("constraint", "constraint_")) if family in keep)
    return {k: v for k, v in outputs.items() if k in keep or (prefixes and k.startswith(prefixes))}


#: Outputs of ``sweep`` that need the shock and power curves: they are computed only when a study asks
#: for one of these (or for every output).
SPOT_OUTPUTS = ("shock_sweet_spot", "shock_sweet_spot_from_tip_cm", "min_hand_force_peak", "power_sweet_spot",
                "power_sweet_spot_from_tip_cm", "max_rebound_speed", "sweet_spots_message")


def _sweep_outputs(cfg: Config, names: Sequence[str] | None = None) -> dict:
    """The outputs of one sweep: the vibration curve's, and the shock and power sweet spots (m, and cm from
    the tip with a racket section); ``sweet_spots_message`` says why a spot is missing (else None)."""
    spots = three_sweet_spots(cfg) if not names or set(names) & set(SPOT_OUTPUTS) else None
    s = curve_for_config(cfg) if spots is None else spots.vibration
    out = {"sweet_spot": s.sweet_spot, "min_peak_to_peak": s.min_peak_to_peak, "width": s.width,
           "level": s.level, "interval_low": s.interval[0], "interval_high": s.interval[1],
           "clipped_low": bool(s.clipped[0]), "clipped_high": bool(s.clipped[1])}
    geometry = None if cfg.racket is None else cfg.racket.geometry
    if geometry is not None:
        out["sweet_spot_from_tip_cm"] = float(geometry.from_tip(s.sweet_spot)) * 100
    if spots is not None:
        for kind in ("shock", "power"):
            spot = getattr(spots, kind).spot
            out[f"{kind}_sweet_spot"] = spot
            if geometry is not None:
                out[f"{kind}_sweet_spot_from_tip_cm"] = None if spot is None else float(geometry.from_tip(spot)) * 100
        out["min_hand_force_peak"], out["max_rebound_speed"] = spots.shock.best, spots.power.best
        out["sweet_spots_message"] = "; ".join(f"{c.kind}: {c.message}" for c in (spots.shock, spots.power)
                                               if c.message) or None
    return out


def _lumped_outputs(cfg: Config, run: str, names: Sequence[str] | None = None) -> dict:
    """The lumped model's outputs of one case (:func:`compute_outputs`)."""
    if run == "simulate":
        return _flatten_simulate(impact_summary(simulate(cfg.params, cfg.p, cfg.spec, cfg.settings)))
    if run == "sweep":
        return _sweep_outputs(cfg, names)
    if run == "solve":
        return _solve_outputs(solve(cfg, log=lambda *a, **k: None))
    raise ValueError(f"unknown run {run!r}")


#: Per model kind: (a case's outputs, the outputs a study keeps).
MODELS = {"lumped": (_lumped_outputs, _select), "frame": (compute_frame_outputs, select_frame)}


def compute_outputs(cfg: Config, run: str, names: Sequence[str] | None = None) -> dict:
    """Run one case's config on its model and return its flat outputs (numbers and short text).

    Parameters
    ----------
    cfg : Config
        The case's validated config.
    run : str
        ``simulate`` (one impact), ``sweep`` (sweet-spot curves) or ``solve`` (design problem).
    names : sequence of str, optional
        The outputs the study asks for (default all): a sweep computes the shock and power
        curves only when one of :data:`SPOT_OUTPUTS` is asked for.

    Returns
    -------
    dict
        Output name -> value: on the lumped model in SI units (:data:`racketopt.units.STUDY_OUTPUTS`), on
        the frame in the bench's (:data:`racketopt.units.FRAME_STUDY_OUTPUTS`).
    """
    return MODELS[cfg.kind][0](cfg, run, names)


def _error_text(exc: BaseException) -> str:
    lines = [ln.strip() for ln in str(exc).splitlines() if ln.strip()]
    if len(lines) > 1 and lines[0].startswith("Error in Function::"):  # CasADi: the cause is last
        m = re.search(r"for '([^']+)'", lines[0])
        text = lines[-1].replace(".../", "") + (f" (in {m.group(1)})" if m else "")
    else:
        text = " ".join(lines)
    return f"{type(exc).__name__}: {text}"[:500]


def run_case(task: dict) -> dict:
    """Run one case from plain data (see :meth:`Study.task`) and return its record.

    Never raises for a failing case: the record then has ``status: failed`` and the error.
    This is what every worker (process, thread or Dask) executes. Within one process the
    cases run one at a time (a lock: CasADi's nlpsol and the shared function caches are not
    thread-safe), so threads give no speed-up: the parallelism is across processes.
    """
    case = task["case"]
    t0 = time.perf_counter()
    status, error, tb, outputs = "ok", None, None, {}
    with _RUN_LOCK:
        try:
            cfg = _base_config(task["base"]).with_changes(task["changes"])
            names = task.get("outputs")
            outputs = MODELS[cfg.kind][1](compute_outputs(cfg, task["run"], names), names, task["run"])
            outputs = with_caveats(cfg, outputs)  # each caveated number's text beside it (results.csv)
        except Exception as exc:  # noqa: BLE001 - a failing case is recorded, the study goes on
            status, error, tb = "failed", _error_text(exc), traceback.format_exc(limit=6)
    record = {"case_id": case["id"], "index": case["index"], "inputs": case["inputs"], "status": status,
              "model": (task["base"]["raw"].get("model") or {}).get("kind", "lumped"),
              "outputs": outputs, "error": error, "wall_time_s": time.perf_counter() - t0,
              "study": task.get("study"), "worker": f"{socket.gethostname()}:{os.getpid()}",
              "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    if tb:
        record["traceback"] = tb
    return plain(record)
