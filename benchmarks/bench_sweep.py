"""Side-by-side timing of one sweet-spot curve: racketopt (CVODES) vs scipy vs exact.

The case: the paper's racket ``Params()``,
``ModelSpec('paper', 'linear')``, 81 impact points over [-0.2, 0.2] m, a 5 ms window with
501 output samples (dt = 10 us), rtol 1e-8, atol 1e-10.

Three ways to get the first peak-to-peak of alpha at every point:

1. racketopt: ``peak_to_peak_at`` (one CVODES integrator mapped over the points); also
   ``alpha_samples`` alone with 1 and 2 threads and with the BDF method.
2. The scipy baseline a user would write: a Python loop over the points, each one
   ``solve_ivp`` of ``y' = A y`` (A built once per point) with ``t_eval`` the same 501
   times, ``alpha = (A @ y)[6]``, peak-to-peak = ``np.ptp`` of the samples. DOP853, and
   RK45 / LSODA for information.
3. The exact solution ``tests/reference.exact_alpha`` (matrix exponential), vectorised
   over the points, with racketopt's refined peak-to-peak.

Every figure is best-of-N and median wall time after one warm-up call (the warm-up of
racketopt includes building the CasADi functions; it is reported separately). Accuracy is
``max |pp - pp_exact| / pp_exact`` over the 81 points, where ``pp_exact`` is the exact
alpha with the refined peak-to-peak (``racketopt.metrics.first_peak_to_peak``). For the
scipy baseline the error of its own ``np.ptp`` is shown and, in the last column, the error
of the refined metric applied to its samples (integrator error alone).

A second table times one ``sweep`` case: the curve alone against the curve with its refined
sweet spot and width, refined three ways -- racketopt's batched refinement
(``racketopt.analysis.refinement``), plain zooming (17 points per round, five rounds for the
minimum and for each end of the width: racketopt's refinement before the batched one), and the
scipy alternative a user would write (``minimize_scalar`` bounded between the grid neighbours of
the curve's best point, ``xatol`` 1e-7 m, and ``brentq`` for each end, ``xtol`` 1e-9 m, each
evaluation one integration) -- with the number of integrations, the ratio to the curve alone
and the differences from zooming. ``--study N`` also times ``racketopt batch
configs/studies/sweetspot_map.yaml`` (400 such cases) N times, median wall time.

Run: ``python benchmarks/bench_sweep.py [--repeat N] [--study N] [--json PATH]``. No assertions.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi
import numpy as np
import scipy
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from tests.reference import exact_alpha, state_matrix, zoom_crossing  # noqa: E402

from racketopt.analysis import first_peak_to_peak  # noqa: E402
from racketopt.config import ModelSpec  # noqa: E402
from racketopt.config import Params  # noqa: E402
from racketopt.config import SimSettings  # noqa: E402
from racketopt.simulation import alpha_samples  # noqa: E402
from racketopt.analysis import peak_to_peak_at  # noqa: E402
from racketopt.analysis.refinement import refine  # noqa: E402
from racketopt.analysis.sweetspot import zoom_minimum  # noqa: E402

N_POINTS = 81
P_MIN, P_MAX = -0.2, 0.2
WINDOW = 0.005
N_SAMPLES = 501
RTOL, ATOL = 1e-8, 1e-10


def timed(fn, repeat: int) -> dict:
    """One warm-up call, then ``repeat`` timed calls: best, median, warm-up [s], result."""
    t0 = time.perf_counter()
    result = fn()
    warmup = time.perf_counter() - t0
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return {"best": min(times), "median": statistics.median(times), "warmup": warmup,
            "repeat": repeat, "result": result}


def scipy_sweep(params: Params, ps: np.ndarray, t: np.ndarray, method: str, formulation: str,
                refined: bool = False):
    """The user's loop: solve_ivp per point, alpha = (A y)[6], np.ptp over the samples."""
    y0 = np.zeros(8)
    y0[4] = params.v0
    alphas = np.empty((ps.size, t.size))
    for i, p in enumerate(ps):
        A = state_matrix(params, p, formulation)
        sol = solve_ivp(lambda _t, y: A @ y, (t[0], t[-1]), y0, method=method, t_eval=t,
                        rtol=RTOL, atol=ATOL)
        if not sol.success:
            raise RuntimeError(f"solve_ivp {method} failed at p = {p}: {sol.message}")
        alphas[i] = (A @ sol.y)[6]
    return alphas, np.ptp(alphas, axis=1)


def grid_run(p, values, p_star, level):
    """Grid indices (j, k) of the run of grid points <= level around the sweet spot."""
    i = int(np.clip(np.searchsorted(p, p_star), 0, p.size - 1))
    if values[i] > level:
        i = int(np.argmin(values))
    j = k = i
    while j > 0 and values[j - 1] <= level:
        j -= 1
    while k < p.size - 1 and values[k + 1] <= level:
        k += 1
    return j, k


def refine_zooming(f, p, values, factor=1.5):
    """Sweet spot, minimum and width by plain zooming (racketopt's refinement before the batched one)."""
    i = int(np.argmin(values))
    p_star, v_star = zoom_minimum(f, float(p[0]), float(p[-1]), float(p[i]), float(values[i]), float(p[1] - p[0]))
    level = factor * v_star
    j, k = grid_run(p, values, p_star, level)
    lo = float(p[0]) if j == 0 else zoom_crossing(f, float(p[j]), float(p[j - 1]), level)
    hi = float(p[-1]) if k == p.size - 1 else zoom_crossing(f, float(p[k]), float(p[k + 1]), level)
    return p_star, v_star, (lo, hi)


def refine_scipy(f, p, values, factor=1.5):
    """The scipy alternative: bounded Brent minimisation and Brent root finding, one point per integration."""
    def one(x):
        return float(f(np.array([x]))[0])

    i = int(np.argmin(values))
    a, b = float(p[max(i - 1, 0)]), float(p[min(i + 1, p.size - 1)])
    r = minimize_scalar(one, bounds=(a, b), method="bounded", options={"xatol": 1e-7})
    p_star, v_star = (float(r.x), float(r.fun)) if r.fun < values[i] else (float(p[i]), float(values[i]))
    level = factor * v_star
    j, k = grid_run(p, values, p_star, level)
    lo = float(p[0]) if j == 0 else brentq(lambda x: one(x) - level, float(p[j - 1]), float(p[j]), xtol=1e-9)
    hi = float(p[-1]) if k == p.size - 1 else brentq(lambda x: one(x) - level, float(p[k]), float(p[k + 1]),
                                                    xtol=1e-9)
    return p_star, v_star, (lo, hi)


def refinement_table(repeat: int, threads: int) -> list[dict]:
    """One sweep case (paper racket, config settings with ``threads``): the curve alone and three refinements."""
    params, spec = Params(), ModelSpec("paper", "linear")
    settings = SimSettings(rtol=RTOL, atol=ATOL, threads=threads)
    ps = np.linspace(P_MIN, P_MAX, N_POINTS)
    calls = []

    def f(x):
        calls.append(np.size(x))
        return peak_to_peak_at(params, x, spec, settings)

    def f_one_stack(x):  # what refine_curve integrates with: one stacked system per call
        calls.append(np.size(x))
        return peak_to_peak_at(params, x, spec, SimSettings(rtol=RTOL, atol=ATOL, threads=1))

    def case(method):
        calls.clear()
        values = peak_to_peak_at(params, ps, spec, settings)
        if method == "batched":
            r = refine(f_one_stack, ps, values)
            return r.p_min, r.value_min, r.interval, len(calls), sum(calls)
        out = (refine_zooming if method == "zooming" else refine_scipy)(f, ps, values)
        return (*out, len(calls), sum(calls))

    methods = {"curve": lambda: peak_to_peak_at(params, ps, spec, settings),
               "batched": lambda: case("batched"), "zooming": lambda: case("zooming"), "scipy": lambda: case("scipy")}
    results = {name: fn() for name, fn in methods.items()}  # warm-up (builds the CasADi functions)
    times: dict[str, list[float]] = {name: [] for name in methods}
    for k in range(repeat):  # interleaved, so that a change of the machine's load hits every method alike
        for name, fn in methods.items():
            if name == "scipy" and k % 3:
                continue
            t0 = time.perf_counter()
            results[name] = fn()
            times[name].append(time.perf_counter() - t0)
    timing = {name: {"best": min(x), "median": statistics.median(x), "repeat": len(x)} for name, x in times.items()}
    curve = timing["curve"]
    rows = [{"method": f"curve alone ({N_POINTS} points)", "timing": curve, "calls": 0, "points": 0}]
    for method in ("batched", "zooming", "scipy"):
        p_star, v_star, interval, n_calls, n_points = results[method]
        rows.append({"method": {"batched": "curve + batched refinement", "zooming": "curve + zooming (before)",
                                "scipy": "curve + scipy Brent (bounded) + brentq"}[method],
                     "timing": timing[method], "calls": n_calls, "points": n_points, "sweet_spot": p_star,
                     "min_peak_to_peak": v_star, "interval": list(interval)})
    zoom = rows[2]
    for row in rows:
        row["ratio_to_curve"] = row["timing"]["median"] / curve["median"]
        if "sweet_spot" in row:
            row["d_sweet_spot_m"] = row["sweet_spot"] - zoom["sweet_spot"]
            row["d_min_rel"] = row["min_peak_to_peak"] / zoom["min_peak_to_peak"] - 1
            row["d_edges_m"] = max(abs(a - b) for a, b in zip(row["interval"], zoom["interval"]))
    return rows


def print_refinement(rows, threads):
    print(f"One sweep case: {N_POINTS}-point curve, refined sweet spot and width (level 1.5 x minimum), "
          f"simulation.threads = {threads}; median of N interleaved runs after one warm-up (scipy: every third)")
    header = (f"{'case':<40} {'median ms':>10} {'best ms':>8} {'x curve':>8} {'integrations':>12} "
              f"{'points':>7} {'d spot m':>9} {'d min rel':>9} {'d edges m':>9}")
    print(header)
    print("-" * len(header))
    for row in rows:
        tm = row["timing"]
        extra = ""
        if "d_sweet_spot_m" in row:
            extra = f" {row['d_sweet_spot_m']:9.1e} {row['d_min_rel']:9.1e} {row['d_edges_m']:9.1e}"
        print(f"{row['method']:<40} {tm['median'] * 1e3:10.2f} {tm['best'] * 1e3:8.2f} {row['ratio_to_curve']:8.2f} "
              f"{row['calls']:12d} {row['points']:7d}{extra}")
    print("(d = difference from zooming; integrations and points: of the refinement, besides the curve's)")


def study_times(runs: int) -> list[float]:
    """Wall times [s] of ``racketopt batch configs/studies/sweetspot_map.yaml`` into fresh folders."""
    times = []
    for _ in range(runs):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            study = str(ROOT / "configs/studies/sweetspot_map.yaml")
            subprocess.run([sys.executable, "-m", "racketopt", "batch", study, "--out", str(Path(tmp) / "out")],
                           check=True, capture_output=True,
                           env={**os.environ, "MPLBACKEND": "Agg"})
            times.append(time.perf_counter() - t0)
    return times


def machine_info() -> dict:
    info = {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "processor": platform.processor() or platform.machine(),
        "os.cpu_count": os.cpu_count(),
        "affinity": len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else None,
        "casadi": casadi.__version__,
        "scipy": scipy.__version__,
        "numpy": np.__version__,
        "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
        "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS"),
        "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS"),
    }
    try:  # optional: not a dependency of the project
        import threadpoolctl

        info["threadpools"] = [
            {k: d.get(k) for k in ("internal_api", "version", "num_threads", "architecture")}
            for d in threadpoolctl.threadpool_info()
        ]
    except ImportError:
        try:
            blas = np.__config__.CONFIG["Build Dependencies"]["blas"]
            info["numpy_blas"] = f"{blas.get('name')} {blas.get('version')}"
        except Exception:  # noqa: BLE001 - information only
            pass
    return info


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=10, help="timed calls per method (default 10)")
    ap.add_argument("--slow-repeat", type=int, default=None,
                    help="timed calls for the slow scipy methods RK45/LSODA (default repeat//3, >= 2)")
    ap.add_argument("--study", type=int, default=0,
                    help="also time racketopt batch configs/studies/sweetspot_map.yaml this many times")
    ap.add_argument("--json", type=Path, default=None, help="save the figures to this JSON file")
    args = ap.parse_args(argv)
    if args.repeat < 1:
        ap.error("--repeat must be >= 1")
    slow_repeat = args.slow_repeat or max(2, args.repeat // 3)

    params = Params()
    spec = ModelSpec("paper", "linear")
    formulation = spec.formulation
    ps = np.linspace(P_MIN, P_MAX, N_POINTS)
    base = SimSettings(rtol=RTOL, atol=ATOL)
    t = base.grid(base.window)
    assert base.window == WINDOW and t.size == N_SAMPLES, (base.window, t.size)

    # ---- reference curve (exact alpha, refined peak-to-peak)
    alpha_ex = exact_alpha(params, ps, t, formulation)
    pp_exact = first_peak_to_peak(t, alpha_ex, WINDOW).value

    rows = []  # (label, timing dict, pp curve, pp of refined metric on its samples or None)

    def add(label, timing, pp, pp_refined=None):
        rows.append({"label": label, "timing": timing, "pp": np.asarray(pp, dtype=float),
                     "pp_refined": None if pp_refined is None else np.asarray(pp_refined, dtype=float)})

    # ---- 1. racketopt
    r = timed(lambda: peak_to_peak_at(params, ps, spec, base), args.repeat)
    add(f"racketopt peak_to_peak_at (adams, {base.n_threads} thr)", r, r["result"])
    racketopt_best = r["best"]
    for label, settings in [
        ("racketopt alpha_samples adams 1 thr", SimSettings(rtol=RTOL, atol=ATOL, threads=1)),
        ("racketopt alpha_samples adams 2 thr", SimSettings(rtol=RTOL, atol=ATOL, threads=2)),
        ("racketopt alpha_samples bdf 2 thr", SimSettings(rtol=RTOL, atol=ATOL, threads=2, method="bdf")),
        ("racketopt alpha_samples bdf 1 thr", SimSettings(rtol=RTOL, atol=ATOL, threads=1, method="bdf")),
    ]:
        r = timed(lambda s=settings: alpha_samples(params, ps, spec, s)[1], args.repeat)
        add(label, r, first_peak_to_peak(t, r["result"], WINDOW).value)
    exact_settings = SimSettings(rtol=RTOL, atol=ATOL, integrator="exact")
    r = timed(lambda: peak_to_peak_at(params, ps, spec, exact_settings), args.repeat)
    add("racketopt peak_to_peak_at (simulation.integrator: exact)", r, r["result"])

    # ---- 2. scipy solve_ivp loop
    scipy_best = None
    for method, rep in [("DOP853", args.repeat), ("RK45", slow_repeat), ("LSODA", slow_repeat)]:
        r = timed(lambda m=method: scipy_sweep(params, ps, t, m, formulation), rep)
        alphas, pp = r["result"]
        add(f"scipy solve_ivp {method} loop", r, pp, first_peak_to_peak(t, alphas, WINDOW).value)
        if method == "DOP853":
            scipy_best = r["best"]

    # ---- 3. exact solution, vectorised over the points
    r = timed(lambda: first_peak_to_peak(t, exact_alpha(params, ps, t, formulation), WINDOW).value,
              args.repeat)
    add("exact expm (tests/reference)", r, r["result"])
    exact_best = r["best"]
    r_raw = timed(lambda: np.ptp(exact_alpha(params, ps, t, formulation), axis=1), args.repeat)
    add("exact expm, np.ptp of samples", r_raw, r_raw["result"])

    # ---- table
    def rel_err(pp):
        return float(np.max(np.abs(pp - pp_exact) / pp_exact))

    info = machine_info()
    print("Sweet-spot curve benchmark: racketopt vs scipy solve_ivp vs exact")
    print(f"case: Params() paper racket, ModelSpec('paper','linear'), {N_POINTS} points "
          f"[{P_MIN}, {P_MAX}] m, window {WINDOW * 1e3:g} ms, {N_SAMPLES} samples "
          f"(dt = {(t[1] - t[0]) * 1e6:g} us), rtol {RTOL:g}, atol {ATOL:g}")
    print(f"timing: best / median of N calls after one warm-up; N = {args.repeat} "
          f"(RK45, LSODA: {slow_repeat})")
    print("machine: " + ", ".join(f"{k} {v}" for k, v in info.items() if k != "threadpools"))
    for pool in info.get("threadpools", []):
        print(f"  threadpool: {pool}")
    print()
    header = (f"{'method':<42} {'best ms':>9} {'median ms':>10} {'x racketopt':>11} "
              f"{'max rel err':>11} {'sweet spot m':>12} {'err refined':>11}")
    print(header)
    print("-" * len(header))
    out_rows = []
    i_ex = int(np.argmin(pp_exact))
    for row in rows:
        tm = row["timing"]
        pp = row["pp"]
        err = rel_err(pp)
        err_ref = rel_err(row["pp_refined"]) if row["pp_refined"] is not None else None
        spot = float(ps[int(np.argmin(pp))])
        ratio = tm["best"] / racketopt_best
        print(f"{row['label']:<42} {tm['best'] * 1e3:9.2f} {tm['median'] * 1e3:10.2f} {ratio:11.2f} "
              f"{err:11.2e} {spot:12.4f} {'' if err_ref is None else f'{err_ref:.2e}':>11}")
        out_rows.append({"method": row["label"], "best_ms": tm["best"] * 1e3,
                         "median_ms": tm["median"] * 1e3, "warmup_ms": tm["warmup"] * 1e3,
                         "repeat": tm["repeat"], "ratio_to_racketopt": ratio,
                         "max_rel_err": err, "max_rel_err_refined_metric": err_ref,
                         "sweet_spot_grid_m": spot})
    print()
    print(f"exact curve: sweet spot on the grid p = {ps[i_ex]:.4f} m, "
          f"min peak-to-peak {pp_exact[i_ex]:.1f} rad/s^2, max {pp_exact.max():.1f} rad/s^2")
    print("racketopt first call (builds the CasADi integrator) "
          f"{rows[0]['timing']['warmup'] * 1e3:.0f} ms, not counted above")
    print("'max rel err' = max |pp - pp_exact| / pp_exact of the method's own peak-to-peak; "
          "'err refined' = scipy samples with racketopt's refined peak-to-peak")
    print()
    speedup = scipy_best / racketopt_best
    vs_exact = racketopt_best / exact_best
    print(f"racketopt vs solve_ivp: {speedup:.1f} times faster (aim >= 10)")
    print(f"racketopt vs exact: {vs_exact:.1f} times the exact solution's time (aim <= 5)")

    print()
    refinement = {}
    for threads in (1, base.n_threads):
        if threads in refinement:
            continue
        refinement[threads] = refinement_table(args.repeat, threads)
        print_refinement(refinement[threads], threads)
        print(f"one sweep case = {refinement[threads][1]['ratio_to_curve']:.2f} x the curve alone (aim <= 2; "
              f"threads {threads})")
        print()
    study = study_times(args.study) if args.study else []
    if study:
        print(f"racketopt batch configs/studies/sweetspot_map.yaml (400 cases, default workers): median "
              f"{statistics.median(study):.1f} s wall over {len(study)} runs ({', '.join(f'{x:.1f}' for x in study)})")

    if args.json is not None:
        payload = {"case": {"points": N_POINTS, "p_range": [P_MIN, P_MAX], "window_s": WINDOW,
                            "samples": N_SAMPLES, "rtol": RTOL, "atol": ATOL,
                            "formulation": spec.formulation, "contact": spec.contact},
                   "machine": info, "rows": out_rows,
                   "exact_sweet_spot_grid_m": float(ps[i_ex]),
                   "racketopt_vs_solve_ivp_speedup": speedup,
                   "racketopt_over_exact_time": vs_exact,
                   "sweep_case": {str(th): rows for th, rows in refinement.items()},
                   "study_wall_s": study}
        args.json.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.json.with_suffix(args.json.suffix + ".tmp")
        tmp.write_text(json.dumps(payload, indent=2))
        os.replace(tmp, args.json)
        print(f"figures saved to {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
