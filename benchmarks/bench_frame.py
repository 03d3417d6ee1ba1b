"""Side-by-side timing of the flexible-frame model's 81-point sweep over the strung face.

The case: the Babolat Pure Drive 2021 catalogue config
(``configs/rackets/babolat_pure_drive_2021.yaml``) with ``model.kind: frame`` and the
``model.frame`` defaults (hand held, 34 elements, 6 bending modes, a 30 ms window of 1500
intervals = 1501 samples, the contact phase by exponential collocation; CVODES's rtol 1e-7,
atol 1e-10), ball at the config's 25 m/s on a stationary racket, 81 points over the strung
face (``racketopt.analysis.frame_study.frame_sweep``).

1. **frame vs lumped**: the frame sweep (model and CasADi integrator built beforehand, their
   build times reported on their own, as is the first sweep) against the lumped model's
   81-point sweet-spot curve of the same catalogue config (``curve_for_config``, as
   ``bench_sweep.py`` times the lumped curve). The runs alternate, so a change of the
   machine's load hits both alike. The contact phase is timed alone too, by the collocation
   (``frame_contact.contact_states``) and by CVODES (``frame_runs._integrate``, the mapped
   integrator), and the whole sweep with ``model.frame.contact: cvodes``; both against CVODES at
   rtol 1e-11, atol 1e-14 over the 81 points.
2. **frame vs scipy**: what a user would write instead: the same modal equations in numpy
   (stiffness, damping and hand from ``FrameDynamics``, the bed's ``k x + k3 x^3 + c x'``, the
   ball's ``max(0, k d^n + c d^m d')``), ``solve_ivp`` (LSODA by default; rtol 1e-7,
   atol 1e-10, ``t_eval`` the same 1501 samples over 30 ms) looped over the 81 points, and
   the same measures (``racketopt.analysis.frame_measures.measures`` on the numpy states, so
   only the integration differs). First checked against ``run_frame`` on 2 points (e_A and
   contact time to 1e-5), then compared over all 81.
3. **truncation**: the sweep with ``model.frame.bending_modes`` 6 (default) against 30: time
   (the 30-mode integrator built beforehand) and the largest relative change of each measure.
4. **contact window**: the nonlinear model over the contact only, the exact linear solution after
   (``frame_runs.CONTACT_WINDOW`` = 6 ms, the default) against the nonlinear model over the whole
   window (``CONTACT_WINDOW = 1.0``: the collocation to the end): time and agreement.
5. **threads**: the sweep with 1 and 2 threads (``casadi.Function.map`` over threads: only the
   points CVODES integrates use them; the collocation is numpy's, one thread).

Every timing is best and median of ``--repeat`` calls (default 5) after one warm-up, alternating
with its reference (the 6-mode, 2-thread sweep) call for call, except the scipy loop and the
30-mode sweep (``--scipy-repeat``, ``--truncation-repeat``, default 1: 30-55 s a call on the
shared machine), whose reference is 2 sweeps just before and 2 just after them. Each ratio is
to its own reference, measured under about the same load. The script prints the load average
(``os.getloadavg``) at its start and end. About 2-3.5 minutes at the defaults.

Run: ``python benchmarks/bench_frame.py [--repeat N] [--scipy-method LSODA|BDF] [--json PATH]``.
No assertions.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

import casadi
import numpy as np
import scipy
from scipy.integrate import solve_ivp

import racketopt
from racketopt.analysis.frame_measures import measures
from racketopt.analysis.frame_study import frame_of, frame_sweep, strung_face
from racketopt.analysis.sweetspot import curve_for_config
from racketopt.simulation import frame_runs
from racketopt.model.frame.dynamics import OUTPUT_NAMES
from racketopt.simulation.frame_contact import contact_states
from racketopt.simulation.frame_runs import FrameRuns, run_frame

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "configs/rackets/babolat_pure_drive_2021.yaml"
POINTS = 81
THREADS = 2
MEASURE_NAMES = ("vibration", "shock", "e_apparent", "contact_time", "peak_force")


def load() -> str:
    return "load average " + ", ".join(f"{x:.2f}" for x in os.getloadavg())


def stats(times: list[float]) -> dict:
    return {"best": min(times), "median": statistics.median(times), "repeat": len(times), "all": times}


def interleaved(fns: dict, repeat: int) -> tuple[dict, dict]:
    """``repeat`` rounds, each calling every function once: timings and last results."""
    times = {k: [] for k in fns}
    results = {}
    for _ in range(repeat):
        for name, fn in fns.items():
            t0 = time.perf_counter()
            results[name] = fn()
            times[name].append(time.perf_counter() - t0)
    return {k: stats(v) for k, v in times.items()}, results


def once(fn) -> tuple[float, object]:
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def between(slow, reference, repeat: int, around: int = 2) -> tuple[dict, dict, object]:
    """``repeat`` calls of ``slow`` with ``around`` calls of ``reference`` before and after them.

    A slow case cannot be interleaved call for call; the reference sweeps just before and after
    it see about the same load. Returns the timings of slow and of reference, and slow's result.
    """
    ref_times, slow_times = [], []
    for _ in range(around):
        ref_times.append(once(reference)[0])
    for _ in range(repeat):
        t, out = once(slow)
        slow_times.append(t)
    for _ in range(around):
        ref_times.append(once(reference)[0])
    return stats(slow_times), stats(ref_times), out


def rel_change(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b| / |b| over the points where both are finite (b the reference)."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    ok = np.isfinite(a) & np.isfinite(b)
    return float(np.max(np.abs(a[ok] - b[ok]) / np.abs(b[ok]))) if np.any(ok) else float("nan")


def scaled_change(a: np.ndarray, b: np.ndarray) -> float:
    """max |a - b| / max |b| (b the reference): the change relative to the measure's scale over the face."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    ok = np.isfinite(a) & np.isfinite(b)
    return float(np.max(np.abs(a[ok] - b[ok])) / np.max(np.abs(b[ok]))) if np.any(ok) else float("nan")


def compare(m, ref) -> dict:
    """Largest relative change of each measure of ``m`` from ``ref`` (ImpactMeasures), point by point and scaled."""
    out = {name: rel_change(getattr(m, name), getattr(ref, name)) for name in MEASURE_NAMES}
    out["scaled"] = {name: scaled_change(getattr(m, name), getattr(ref, name)) for name in MEASURE_NAMES}
    out["released_same"] = bool(np.array_equal(m.released, ref.released))
    return out


def spot_shift_cm(s, ref) -> dict:
    """Shift of each sweet spot [cm] and relative change of its value."""
    return {k: {"shift_cm": (s.spots[k][0] - ref.spots[k][0]) * 100,
                "value_rel": s.spots[k][1] / ref.spots[k][1] - 1} for k in ref.spots}


# ---------------------------------------------------------------- the baseline a user would write

def numpy_rhs(model):
    """``f(t, y, phi_p)`` of the modal equations, from the FrameDynamics matrices (numpy)."""
    dyn = model.dynamics
    n = dyn.n
    kk, cc = dyn.stiffness, dyn.damping
    kb, k3, cb, ms = model.bed.stiffness, model.bed.cubic, model.bed.damping, model.bed.mass
    law = model.ball
    k, ne, c, me, mb = law.stiffness, law.exponent, law.damping, law.damping_exponent, law.mass

    def f(t, y, phi):
        eta, eta_d = y[:n], y[n:2 * n]
        zs, vs, zb, vb = y[2 * n], y[2 * n + 1], y[2 * n + 2], y[2 * n + 3]
        x = zs - phi @ eta                                  # bed deflection relative to the frame
        fs = kb * x + k3 * x ** 3 + cb * (vs - phi @ eta_d)
        d = zb - zs                                         # ball compression
        dp = d if d > 0.0 else 0.0
        fb = max(0.0, k * dp ** ne + c * dp ** me * (vb - vs))
        out = np.empty_like(y)
        out[:n] = eta_d
        out[n:2 * n] = -kk @ eta - cc @ eta_d + phi * fs
        out[2 * n] = vs
        out[2 * n + 1] = (fb - fs) / ms
        out[2 * n + 2] = vb
        out[2 * n + 3] = -fb / mb
        return out

    return f


def scipy_runs(model, positions, v0: float, method: str) -> FrameRuns:
    """solve_ivp looped over the points; the outputs and measures as racketopt computes them."""
    dyn = model.dynamics
    setup = model.setup
    positions = np.atleast_1d(np.asarray(positions, float))
    phi = model.impact_modes.at(positions).T                # (modes, points)
    t = np.linspace(0.0, setup.window, setup.samples + 1)
    f = numpy_rhs(model)
    y0 = dyn.initial_state(v0)
    states = np.empty((len(positions), dyn.n_states, t.size))
    for i in range(len(positions)):
        sol = solve_ivp(f, (0.0, t[-1]), y0, method=method, t_eval=t, rtol=setup.rtol, atol=setup.atol,
                        args=(phi[:, i],))
        if sol.status != 0:
            raise RuntimeError(f"solve_ivp {method} failed at {positions[i]:.4f} m: {sol.message}")
        states[i] = sol.y
    data = dyn.sampled_outputs(states, phi)
    return FrameRuns(t, positions, float(v0), {name: data[k] for k, name in enumerate(OUTPUT_NAMES)},
                     np.ones(len(positions), bool))


# ---------------------------------------------------------------- main

def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5, help="timed calls of the fast cases (default 5)")
    ap.add_argument("--scipy-method", default="LSODA", help="solve_ivp method of the baseline (default LSODA)")
    ap.add_argument("--scipy-repeat", type=int, default=1, help="timed 81-point scipy loops (default 1, ~80 s)")
    ap.add_argument("--truncation-modes", type=int, default=30, help="bending modes of the truncation check")
    ap.add_argument("--truncation-repeat", type=int, default=1, help="timed sweeps with them (default 1, ~40 s)")
    ap.add_argument("--json", type=Path, default=None, help="save the figures to this JSON file")
    args = ap.parse_args(argv)
    start = time.perf_counter()
    load_start = load()
    print(f"Frame-model sweep benchmark ({load_start}; {os.cpu_count()} cpus; casadi {casadi.__version__}, "
          f"scipy {scipy.__version__}, numpy {np.__version__})")

    lumped_cfg = racketopt.load_config(str(CONFIG))
    cfg = lumped_cfg.with_changes({"model.kind": "frame"})
    v0 = cfg.params.v0
    low, high = strung_face(cfg)
    xs = np.linspace(low, high, POINTS)
    fs = cfg.frame
    print(f"case: {CONFIG.name}, model.kind frame, hand {fs.hand}, {fs.elements} elements, {fs.bending_modes} "
          f"bending modes, v0 {v0:g} m/s, {POINTS} points over the strung face {low:.4f}-{high:.4f} m from the "
          f"butt, window {fs.window * 1e3:g} ms / {fs.samples + 1} samples, contact {fs.contact}, rtol {fs.rtol:g}, "
          f"atol {fs.atol:g}, "
          f"CONTACT_WINDOW {frame_runs.CONTACT_WINDOW * 1e3:g} ms, {THREADS} threads")
    ls = lumped_cfg.settings
    print(f"lumped: the same config's curve_for_config ({lumped_cfg.sweep.points} points, "
          f"{lumped_cfg.spec.formulation}/{lumped_cfg.spec.contact}, window {ls.window * 1e3:g} ms, rtol {ls.rtol:g})")
    print(f"timing: best / median of {args.repeat} calls after one warm-up, interleaved with their reference, "
          "unless said otherwise")
    print()
    rows = []                                              # (label, timing, note)
    fig: dict = {"load_start": load_start}

    # ---- 1. frame vs lumped
    dt = fs.window / fs.samples
    first = min(fs.samples, int(np.ceil(frame_runs.CONTACT_WINDOW / dt)))   # samples of the contact phase
    t_model, model = once(lambda: (lambda m: (m.dynamics, m.impact_modes, m))(frame_of(cfg))[2])
    t_casadi, _ = once(lambda: frame_runs._runner(model, first, THREADS))    # cached: the sweep reuses it
    t_first, ref = once(lambda: frame_sweep(cfg, v0, POINTS, THREADS))
    t_lumped_first, _ = once(lambda: curve_for_config(lumped_cfg))
    cfg_cv = cfg.with_changes({"model.frame.contact": "cvodes"})
    frame_sweep(cfg_cv, v0, POINTS, THREADS)                  # its model and integrator built
    phi = model.impact_modes.at(xs).T
    speeds = np.full(phi.shape[1], v0)
    timing, res = interleaved({
        "frame": lambda: frame_sweep(cfg, v0, POINTS, THREADS),
        "lumped": lambda: curve_for_config(lumped_cfg),
        "contact": lambda: contact_states(model, phi, speeds, first),
        "contact_cvodes": lambda: frame_runs._integrate(model, phi, speeds, first, THREADS),
        "frame_cvodes": lambda: frame_sweep(cfg_cv, v0, POINTS, THREADS),
    }, args.repeat)
    frame_t = timing["frame"]
    rows.append(("frame sweep (6 modes, 2 thr)", frame_t, frame_t, "the reference of the rows to the lumped"))
    rows.append(("  of which the contact phase", timing["contact"], frame_t,
                 f"collocation, the first {first} samples"))
    rows.append(("  the contact phase by CVODES", timing["contact_cvodes"], frame_t, "the mapped integrator"))
    rows.append(("frame sweep, contact: cvodes", timing["frame_cvodes"], frame_t, "interleaved"))
    rows.append(("lumped curve_for_config (81 pts)", timing["lumped"], frame_t, "interleaved with the frame sweep"))
    tight_cfg = cfg.with_changes({"model.frame.contact": "cvodes", "model.frame.rtol": 1e-11,
                                  "model.frame.atol": 1e-14})
    t_tight, tight = once(lambda: frame_sweep(tight_cfg, v0, POINTS, THREADS))
    tight_agree = {"collocation": compare(ref.measures, tight.measures),
                   "cvodes": compare(res["frame_cvodes"].measures, tight.measures)}
    fig["tight_reference_s"] = t_tight
    fig["frame_model_build_s"] = t_model
    fig["frame_casadi_build_s"] = t_casadi
    fig["frame_first_call_s"] = t_first
    fig["lumped_first_call_s"] = t_lumped_first

    # ---- 2. scipy baseline
    check_idx = [POINTS // 2, POINTS - 1]
    cvodes2 = measures(run_frame(model, xs[check_idx], v0, THREADS))
    sp2 = measures(scipy_runs(model, xs[check_idx], v0, args.scipy_method))
    check = {"points_m": xs[check_idx].tolist(),
             "e_A_cvodes": cvodes2.e_apparent.tolist(), "e_A_scipy": sp2.e_apparent.tolist(),
             "tc_ms_cvodes": (cvodes2.contact_time * 1e3).tolist(), "tc_ms_scipy": (sp2.contact_time * 1e3).tolist(),
             "e_A_rel": rel_change(sp2.e_apparent, cvodes2.e_apparent),
             "tc_rel": rel_change(sp2.contact_time, cvodes2.contact_time)}
    fig["scipy_check"] = check
    def sweep6():
        return frame_sweep(cfg, v0, POINTS, THREADS)

    sp_t, sp_ref, sp_m = between(lambda: measures(scipy_runs(model, xs, v0, args.scipy_method)), sweep6,
                                 args.scipy_repeat)
    sp_agree = compare(sp_m, ref.measures)
    rows.append((f"scipy solve_ivp {args.scipy_method} loop", sp_t, sp_ref,
                 f"{args.scipy_repeat} call(s), no warm-up; ref: 2 frame sweeps before, 2 after"))

    # ---- 3. truncation
    cfg_t = cfg.with_changes({"model.frame.bending_modes": args.truncation_modes})

    def build_truncated():
        m = frame_of(cfg_t)
        m.dynamics
        frame_runs._runner(m, first, THREADS)               # the CasADi integrator, cached for the sweep
        return m

    t_build_t, model_t = once(build_truncated)
    tr_t, tr_ref, sweep_t = between(lambda: frame_sweep(cfg_t, v0, POINTS, THREADS), sweep6, args.truncation_repeat)
    tr_change = compare(sweep_t.measures, ref.measures)
    tr_spots = spot_shift_cm(sweep_t, ref)
    f_top = model_t.impact_modes.omega.max() / (2 * np.pi)
    rows.append((f"frame sweep, {args.truncation_modes} bending modes", tr_t, tr_ref,
                 f"{args.truncation_repeat} call(s), built before ({t_build_t:.1f} s), ref as above; top mode "
                 f"{f_top / 1e3:.0f} kHz vs {model.impact_modes.omega.max() / (2 * np.pi) / 1e3:.1f}"))
    fig["truncation_build_s"] = t_build_t

    # ---- 4. contact window split vs CVODES over the whole window
    split_window = frame_runs.CONTACT_WINDOW
    frame_runs._runner.cache_clear()

    def with_window(w):
        def fn():
            frame_runs.CONTACT_WINDOW = w
            try:
                return frame_sweep(cfg, v0, POINTS, THREADS)
            finally:
                frame_runs.CONTACT_WINDOW = split_window
        return fn

    t_whole_first, _ = once(with_window(1.0))               # builds the whole-window integrator
    with_window(split_window)()                             # rebuilds the split one (cache cleared)
    timing_w, res_w = interleaved({"split": with_window(split_window), "whole": with_window(1.0)}, args.repeat)
    whole = res_w["whole"]
    cw_agree = compare(res_w["split"].measures, whole.measures)
    cw_spots = spot_shift_cm(res_w["split"], whole)
    sp_whole = compare(sp_m, whole.measures)
    rows.append(("frame sweep, split (CONTACT_WINDOW 6 ms)", timing_w["split"], timing_w["split"],
                 "the reference of the next"))
    rows.append(("frame sweep, nonlinear whole window", timing_w["whole"], timing_w["split"],
                 f"interleaved; first call {t_whole_first:.2f} s"))

    # ---- 5. threads
    frame_sweep(cfg, v0, POINTS, 1)                         # builds the 1-thread map
    timing_th, res_th = interleaved({"1": lambda: frame_sweep(cfg, v0, POINTS, 1),
                                     "2": lambda: frame_sweep(cfg, v0, POINTS, 2)}, args.repeat)
    th_same = max(float(np.nanmax(np.abs(getattr(res_th["1"].measures, k) - getattr(res_th["2"].measures, k))))
                  for k in MEASURE_NAMES)
    rows.append(("frame sweep, 2 threads", timing_th["2"], timing_th["2"], "the reference of the next"))
    rows.append(("frame sweep, 1 thread", timing_th["1"], timing_th["2"], "interleaved"))

    # ---- table
    header = f"{'case':<40} {'best s':>8} {'median s':>9} {'ref best':>8} {'x ref':>7}  note"
    print(header)
    print("-" * len(header))
    out_rows = []
    for label, tm, rt, note in rows:
        print(f"{label:<40} {tm['best']:8.3f} {tm['median']:9.3f} {rt['best']:8.3f} {tm['best'] / rt['best']:7.2f}  "
              f"{note}")
        out_rows.append({"case": label, "best_s": tm["best"], "median_s": tm["median"], "repeat": tm["repeat"],
                         "all_s": tm["all"], "reference_best_s": rt["best"], "reference_all_s": rt["all"],
                         "ratio_to_reference_best": tm["best"] / rt["best"], "note": note})
    print("(x ref = best / the best of the 6-mode, 2-thread frame sweep timed alongside: interleaved call for call, "
          "or, for the slow rows, 2 sweeps just before and 2 just after)")
    print()
    print(f"build (first call, not in the table): frame model (numpy: beam, modes, dynamics) {t_model:.2f} s + "
          f"CasADi integrator (the mapped CVODES function) {t_casadi:.2f} s = {t_model + t_casadi:.2f} s; the first "
          f"sweep after them {t_first:.2f} s; lumped first call (its build included) {t_lumped_first:.2f} s")
    print()
    print(f"scipy check on 2 points ({', '.join(f'{x:.4f}' for x in check['points_m'])} m from the butt, "
          f"{args.scipy_method} vs run_frame):")
    for k in range(2):
        print(f"  e_A {check['e_A_cvodes'][k]:.8f} vs {check['e_A_scipy'][k]:.8f}, contact time "
              f"{check['tc_ms_cvodes'][k]:.6f} vs {check['tc_ms_scipy'][k]:.6f} ms")
    ok = max(check["e_A_rel"], check["tc_rel"]) <= 1e-5
    print(f"  largest relative difference: e_A {check['e_A_rel']:.1e}, contact time {check['tc_rel']:.1e} "
          f"({'within' if ok else 'NOT within'} 1e-5)")

    def changes(d):
        return ", ".join(f"{k} {d[k]:.1e} ({d['scaled'][k]:.0e})" for k in MEASURE_NAMES) + (
            "" if d["released_same"] else ", released flags differ")

    def shifts(d):
        return ", ".join(f"{k} {v['shift_cm']:+.3f} cm ({v['value_rel']:+.1e})" for k, v in d.items())

    print("(each: max over the points of |change| / |value|, in brackets max |change| / max |value|)")
    print(f"scipy over all 81 points, max relative difference: {changes(sp_agree)}")
    print()
    print(f"truncation {fs.bending_modes} -> {args.truncation_modes} bending modes, max relative change over the "
          f"points: {changes(tr_change)}")
    print(f"  sweet spots ({fs.bending_modes} vs {args.truncation_modes}): {shifts(tr_spots)}")
    print(f"contact window split vs the nonlinear model over the whole window, max relative difference: "
          f"{changes(cw_agree)}")
    print(f"  sweet spots: {shifts(cw_spots)}")
    print(f"scipy vs the nonlinear model over the whole window: {changes(sp_whole)}")
    print(f"against CVODES at rtol 1e-11, atol 1e-14 ({t_tight:.1f} s): collocation "
          f"{changes(tight_agree['collocation'])}")
    print(f"  CVODES at rtol {fs.rtol:g}: {changes(tight_agree['cvodes'])}")
    print(f"threads 1 vs 2: largest absolute difference of any measure {th_same:.1e}")
    print()
    ratios = {
        "frame_over_lumped": frame_t["best"] / timing["lumped"]["best"],
        "frame_over_lumped_median": frame_t["median"] / timing["lumped"]["median"],
        "contact_cvodes_over_collocation": timing["contact_cvodes"]["best"] / timing["contact"]["best"],
        "sweep_cvodes_over_collocation": timing["frame_cvodes"]["best"] / frame_t["best"],
        "scipy_over_frame": sp_t["best"] / sp_ref["best"],
        "truncated_over_default": tr_t["best"] / tr_ref["best"],
        "whole_over_split": timing_w["whole"]["best"] / timing_w["split"]["best"],
        "threads_1_over_2": timing_th["1"]["best"] / timing_th["2"]["best"],
        "threads_1_over_2_median": timing_th["1"]["median"] / timing_th["2"]["median"],
    }
    print(f"frame / lumped: {ratios['frame_over_lumped']:.1f} x (best; medians {ratios['frame_over_lumped_median']:.1f}"
          f" x; aim <= 3)")
    print(f"contact phase, CVODES / collocation: {ratios['contact_cvodes_over_collocation']:.1f} x; the sweep "
          f"{ratios['sweep_cvodes_over_collocation']:.1f} x")
    print(f"frame vs scipy solve_ivp {args.scipy_method}: {ratios['scipy_over_frame']:.0f} times faster")
    print(f"{args.truncation_modes} / {fs.bending_modes} modes: {ratios['truncated_over_default']:.1f} x the time")
    print(f"nonlinear whole window / split: {ratios['whole_over_split']:.2f} x the time")
    print(f"1 thread / 2 threads: {ratios['threads_1_over_2']:.2f} "
          f"(best; medians {ratios['threads_1_over_2_median']:.2f})")
    load_end = load()
    total = time.perf_counter() - start
    print(f"{load_end} at the end; the script took {total:.0f} s")

    if args.json is not None:
        fig.update({"rows": out_rows, "ratios": ratios, "scipy_agreement": sp_agree, "truncation_change": tr_change,
                    "truncation_spots": tr_spots, "contact_window_agreement": cw_agree,
                    "scipy_vs_whole_window": sp_whole, "contact_window_spots": cw_spots,
                    "threads_max_abs_diff": th_same, "tight_agreement": tight_agree, "load_end": load_end, "total_s": total})
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(fig, indent=2))
        print(f"figures saved to {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
