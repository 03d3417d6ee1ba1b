"""Side-by-side design solve: racketopt (IPOPT around CVODES) vs a Nelder-Mead baseline.

The case: ``configs/wide_sweetspot.yaml``. Paper formulation
(s = -1), unilateral contact (contact force ``k1 max(d1, 0)``), six design variables k1,
k2, k3, m2, m3, I between their bounds; minimise the worst first peak-to-peak of alpha
over 7 impact points of the zone [0, 0.15] m (5 ms window); constraints m2 + m3 = 0.36 kg,
mode-1 natural frequency >= 60 Hz at the zone centre, rebound speed -v1(5 ms) >= 19 m/s
at every zone point.

Three solves:

1. racketopt, single start: ``solve(cfg.with_changes({'design.solver.starts': 1}))``, the
   baseline design as its only start (run first, so it also pays for building the CasADi
   functions).
2. racketopt as configured: ``solve(cfg)``, 3 seeded starts, the baseline first (the CVODES
   functions are then cached from run 1; IPOPT is rebuilt).
3. The derivative-free baseline a user would otherwise write: ``scipy.optimize.minimize``
   with ``method='Nelder-Mead'`` over the same variables scaled to [0, 1] between their
   bounds, started from the baseline design (racketopt's first start). m3 = 0.36 - m2 is
   eliminated (5 variables); each objective evaluation loops over the 7 zone points, each a
   ``solve_ivp`` (DOP853, rtol 1e-8, atol 1e-10) of the model written here in numpy, with
   ``t_eval`` the 251 samples of ``design.solver.samples`` over the 5 ms window; the
   objective is ``max_j (max alpha_j - min alpha_j)`` over the samples (np.ptp), scaled by
   its value at the start. The frequency and rebound constraints and the bounds (the model
   is evaluated at the clipped point) enter as a quadratic penalty
   ``mu * sum(relative violation^2)``. Budget: ``--maxfev`` objective evaluations and a
   ``--time-cap`` wall time; the best point evaluated so far is kept when the cap stops it.

Both final designs then go through the same referee, ``racketopt.optimize.verify``
(2x finer samples, 100x tighter tolerances, exact contact law, racketopt's refined
peak-to-peak): verified worst peak-to-peak over the zone and every constraint.

racketopt's objective evaluations come from IPOPT's statistics (``nlpsol.stats()``):
the benchmark wraps the solver object that ``build_problem`` returns to read them after
every start, without changing what ``solve`` does.

Rows 1 and 2 run their starts one after the other in this process (``design.solver.workers:
1``), as before parallel starts, so that IPOPT's statistics can be read.

Parallel starts (``--parallel N``, or ``--only-parallel``): 4 starts of the config with
``design.solver.workers`` 1 (serial) and 2, N times each, alternating, with the default
``simulation.threads`` (one per core) and with ``simulation.threads: 1``; median wall times,
their ratio, and whether the two results are identical (every number of ``result.json`` but
the wall time).

Run: ``python benchmarks/bench_solve.py [--maxfev N] [--time-cap S] [--penalty MU]
[--parallel N] [--only-parallel] [--json PATH]``. No assertions. One run of each (a solve is
minutes, not milliseconds); timings on a shared 2-core machine vary by tens of percent from run
to run.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import minimize

ROOT = Path(__file__).resolve().parents[1]
for path in (ROOT, ROOT / "benchmarks"):
    if str(path) not in sys.path:
        sys.path.insert(0, str(path))

from bench_sweep import machine_info  # noqa: E402
from tests.reference import state_matrix  # noqa: E402

import racketopt.optimize as optimize  # noqa: E402
import racketopt.optimize.solver as solve_module  # noqa: E402
from racketopt.config import objective_points, reference_point  # noqa: E402
from racketopt.config import load  # noqa: E402
from racketopt.config import FORMULATIONS  # noqa: E402

CONFIG = ROOT / "configs" / "wide_sweetspot.yaml"
RTOL, ATOL = 1e-8, 1e-10  # the baseline's solve_ivp tolerances (the config's, too)


# --------------------------------------------------------------------------- racketopt

class _CountingSolver:
    """Stands in for the IPOPT ``nlpsol``: calls it and keeps its stats after every call."""

    def __init__(self, inner):
        self.inner = inner
        self.calls: list[dict] = []

    def __call__(self, **kwargs):
        t0 = time.perf_counter()
        try:
            return self.inner(**kwargs)
        finally:
            try:
                stats = dict(self.inner.stats())
            except Exception:  # noqa: BLE001 - information only
                stats = {}
            stats["_wall_s"] = time.perf_counter() - t0
            self.calls.append(stats)

    def stats(self):
        return self.inner.stats()


def run_racketopt(cfg, label: str) -> dict:
    """``optimize.solve(cfg)`` with IPOPT's statistics recorded per start."""
    captured: list[_CountingSolver] = []
    original = solve_module.build_problem

    def build_and_count(cfg_, scale):
        problem = original(cfg_, scale)
        problem.nlp_solver = _CountingSolver(problem.nlp_solver)
        captured.append(problem.nlp_solver)
        return problem

    solve_module.build_problem = build_and_count
    try:
        result = optimize.solve(cfg, log=lambda msg: print(f"  [{label}] {msg}", flush=True))
    finally:
        solve_module.build_problem = original
    calls = [c for s in captured for c in s.calls]
    counts: dict[str, int] = {}
    for c in calls:
        for k, v in c.items():
            if k.startswith("n_call_") and isinstance(v, (int, float)):
                counts[k[len("n_call_"):]] = counts.get(k[len("n_call_"):], 0) + int(v)
    return {"label": label, "result": result, "wall_s": result.wall_time_s,
            "nlp_wall_s": sum(c["_wall_s"] for c in calls), "iterations": result.iterations,
            "counts": counts, "starts": result.starts, "params": result.optimum}


# --------------------------------------------------------------------------- Nelder-Mead baseline

class _Budget(Exception):
    """The wall-time cap of the Nelder-Mead run was reached."""


def make_rhs(d: dict, p: float, s: float):
    """The model (docs/model.md) with unilateral contact, as a numpy right-hand side."""
    m1, m2, m3, I = d["m1"], d["m2"], d["m3"], d["I"]
    k1, k2, k3, c, l1, l2 = d["k1"], d["k2"], d["k3"], d["c"], d["l1"], d["l2"]

    def rhs(_t, y):
        x1, x2, th, x3, v1, v2, om, v3 = y
        d1 = x1 - x2 - p * th
        d2 = x2 - x3 - l1 * th
        d3 = x2 - x3 + l2 * th
        F = k1 * max(d1, 0.0)
        return [v1, v2, om, v3,
                -F / m1,
                (F - k2 * d2 - k3 * d3) / m2,
                (s * F * p + k2 * d2 * l1 - k3 * d3 * l2) / I,
                (-c * v3 + k2 * d2 + k3 * d3) / m3]

    def alpha(y):  # (8, nT) -> (nT,)
        x1, x2, th, x3 = y[0], y[1], y[2], y[3]
        d1 = x1 - x2 - p * th
        d2 = x2 - x3 - l1 * th
        d3 = x2 - x3 + l2 * th
        F = k1 * np.maximum(d1, 0.0)
        return (s * F * p + k2 * d2 * l1 - k3 * d3 * l2) / I

    return rhs, alpha


def simulate_zone(d: dict, points: np.ndarray, t: np.ndarray, s: float):
    """Peak-to-peak (np.ptp of the samples) and rebound speed -v1(t_end) at every point."""
    pp, rebound = np.empty(points.size), np.empty(points.size)
    y0 = np.zeros(8)
    y0[4] = d["v0"]
    for j, p in enumerate(points):
        rhs, alpha = make_rhs(d, float(p), s)
        sol = solve_ivp(rhs, (t[0], t[-1]), y0, method="DOP853", t_eval=t, rtol=RTOL, atol=ATOL)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed at p = {p}: {sol.message}")
        pp[j] = np.ptp(alpha(sol.y))
        rebound[j] = -sol.y[4, -1]
    return pp, rebound


def mode1_frequency(d: dict, p: float, formulation: str) -> float:
    """Lowest undamped natural frequency |lambda| / 2 pi [Hz] of the linear (in contact) model."""
    lam = np.linalg.eigvals(state_matrix(d, p, formulation))
    osc = lam[lam.imag > 1e-9 * np.abs(lam).max()]
    return float(np.min(np.abs(osc)) / (2 * np.pi))


def run_nelder_mead(cfg, maxfev: int, time_cap: float, mu: float, progress: int = 100) -> dict:
    d_cfg = cfg.design
    c = d_cfg.constraints
    formulation = cfg.spec.formulation
    s = FORMULATIONS[formulation]
    variables = {v.name: v for v in d_cfg.variables}
    free = [n for n in variables if n != "m3"]
    lo = np.array([variables[n].lower for n in free])
    hi = np.array([variables[n].upper for n in free])
    z_all = optimize.starting_points(cfg)[0]  # racketopt's first start: the baseline design
    z0 = np.array([z_all[list(variables).index(n)] for n in free])
    points = objective_points(cfg)
    p_ref = reference_point(cfg)
    t = np.linspace(0.0, cfg.settings.window, d_cfg.solver.samples)
    base = cfg.params.as_dict()
    m3_lo, m3_hi = variables["m3"].lower, variables["m3"].upper
    (f_min, _f_max), = [(lo_, hi_) for mode, lo_, hi_ in c.frequencies if mode == 1]

    def design(z):
        d = dict(base)
        d.update(zip(free, lo + (hi - lo) * z))
        d["m3"] = c.total_mass - d["m2"]
        return d

    scale = float(np.max(simulate_zone(design(z0), points, t, s)[0]))
    state = {"nfev": 0, "best": (np.inf, z0, None), "t0": time.perf_counter()}

    def penalised(z):
        if time.perf_counter() - state["t0"] > time_cap:
            raise _Budget
        state["nfev"] += 1
        zc = np.clip(z, 0.0, 1.0)
        d = design(zc)
        pen = float(np.sum((z - zc) ** 2)) + max(0.0, (m3_lo - d["m3"]) / (m3_hi - m3_lo)) ** 2 \
            + max(0.0, (d["m3"] - m3_hi) / (m3_hi - m3_lo)) ** 2
        try:
            pp, rebound = simulate_zone(d, points, t, s)
        except RuntimeError:
            return 1e6
        f1 = mode1_frequency(d, p_ref, formulation)
        pen += max(0.0, 1.0 - f1 / f_min) ** 2
        pen += float(np.sum(np.maximum(0.0, 1.0 - rebound / c.rebound_speed_min) ** 2))
        obj = float(np.max(pp)) / scale
        value = obj + mu * pen
        if value < state["best"][0]:
            state["best"] = (value, zc.copy(), {"objective": obj * scale, "penalty": pen, "f1": f1,
                                                "rebound_min": float(rebound.min())})
        if progress and state["nfev"] % progress == 0:
            print(f"  [Nelder-Mead] {state['nfev']} evaluations, {time.perf_counter() - state['t0']:.0f} s, "
                  f"best penalised {state['best'][0]:.6g}", flush=True)
        return value

    t0 = state["t0"] = time.perf_counter()
    try:
        res = minimize(penalised, z0, method="Nelder-Mead",
                       options={"maxfev": maxfev, "maxiter": 10 * maxfev, "xatol": 1e-4, "fatol": 1e-4})
        wall = time.perf_counter() - t0
        stopped = f"{res.message.rstrip('.')} ({res.nit} iterations)"
        z_final = np.clip(res.x, 0.0, 1.0)
    except _Budget:
        wall = time.perf_counter() - t0
        stopped = f"wall-time cap {time_cap:g} s reached (best point kept)"
        z_final = state["best"][1]
    d = design(z_final)
    params = cfg.params.replace(**{n: d[n] for n in variables})
    return {"label": "Nelder-Mead + solve_ivp", "wall_s": wall, "nfev": state["nfev"], "stopped": stopped,
            "params": params, "own": state["best"][2], "penalised": state["best"][0], "scale": scale,
            "mu": mu, "samples": t.size}


# --------------------------------------------------------------------------- parallel starts

def _comparable(result) -> str:
    d = result.as_dict()
    d["solver"].pop("wall_time_s")
    return json.dumps(d, sort_keys=True, default=str)


def run_parallel(cfg, repeat: int, starts: int = 4) -> list[dict]:
    """Serial (workers 1) against 2 workers, ``repeat`` times each alternating, for two thread settings."""
    rows = []
    for threads in (0, 1):
        changes = {"design.solver.starts": starts, **({"simulation.threads": threads} if threads else {})}
        walls: dict[int, list[float]] = {1: [], 2: []}
        results: dict[int, str] = {}
        objective = {}
        for k in range(repeat):
            for workers in ((1, 2) if k % 2 == 0 else (2, 1)):
                c = cfg.with_changes({**changes, "design.solver.workers": workers})
                t0 = time.perf_counter()
                r = optimize.solve(c, log=lambda *a: None)
                walls[workers].append(time.perf_counter() - t0)
                text = _comparable(r)
                if workers in results and results[workers] != text:
                    raise RuntimeError(f"two solves with workers {workers} differ")
                results[workers] = text
                objective[workers] = (r.status, r.nlp_objective, r.optimum_verified.objective)
                print(f"  [parallel] threads {threads or 'default'}, workers {workers}: "
                      f"{walls[workers][-1]:.1f} s, {r.status}, objective {r.nlp_objective:.10g}", flush=True)
        rows.append({"threads": threads or cfg.settings.n_threads, "threads_setting": threads,
                     "serial_s": walls[1], "parallel_s": walls[2],
                     "ratio": statistics.median(walls[2]) / statistics.median(walls[1]),
                     "identical": results[1] == results[2], "objective": objective[1]})
    return rows


def print_parallel(rows, starts: int = 4):
    print(f"Parallel starts: {starts} starts of {CONFIG.relative_to(ROOT)}, design.solver.workers 1 (serial) "
          f"and 2; median wall time of {len(rows[0]['serial_s'])} runs each, alternating")
    header = f"{'simulation.threads':<22} {'serial s':>9} {'2 workers s':>12} {'ratio':>7} {'same result':>12}"
    print(header)
    print("-" * len(header))
    for row in rows:
        label = f"{row['threads']}" + (" (default)" if not row["threads_setting"] else "")
        print(f"{label:<22} {statistics.median(row['serial_s']):9.1f} {statistics.median(row['parallel_s']):12.1f} "
              f"{row['ratio']:7.2f} {'yes' if row['identical'] else 'NO':>12}")
    for row in rows:
        print(f"  threads {row['threads']}: serial {', '.join(f'{x:.1f}' for x in row['serial_s'])} s; "
              f"2 workers {', '.join(f'{x:.1f}' for x in row['parallel_s'])} s; status {row['objective'][0]}, "
              f"NLP objective {row['objective'][1]!r}, verified {row['objective'][2]!r}")
    for row in rows:
        print(f"2 workers / serial = {row['ratio']:.2f} (aim <= 0.6; simulation.threads {row['threads']}), "
              f"same optimum: {'yes' if row['identical'] else 'NO'}")


# --------------------------------------------------------------------------- report

def constraint_summary(verified) -> list[dict]:
    return [c for c in verified.constraints if not c["name"].startswith("bounds_")]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--maxfev", type=int, default=2000, help="Nelder-Mead objective evaluations (default 2000)")
    ap.add_argument("--time-cap", type=float, default=300.0, help="Nelder-Mead wall-time cap [s] (default 300)")
    ap.add_argument("--penalty", type=float, default=1e4,
                    help="quadratic penalty weight mu on relative violations (default 1e4)")
    ap.add_argument("--parallel", type=int, default=0,
                    help="also time 4 starts serial vs 2 workers, this many times each (default 0: not)")
    ap.add_argument("--only-parallel", action="store_true", help="only the parallel-starts timing (3 runs each "
                    "unless --parallel says otherwise)")
    ap.add_argument("--json", type=Path, default=None, help="save the figures to this JSON file")
    args = ap.parse_args(argv)

    cfg = load(CONFIG).with_changes({"design.solver.workers": 1})
    if args.only_parallel:
        rows = run_parallel(cfg, args.parallel or 3)
        print()
        print("machine: " + ", ".join(f"{k} {v}" for k, v in machine_info().items() if k != "threadpools"))
        print_parallel(rows)
        if args.json is not None:
            args.json.parent.mkdir(parents=True, exist_ok=True)
            args.json.write_text(json.dumps({"parallel": rows, "machine": machine_info()}, indent=2, default=float))
        return 0
    cfg1 = cfg.with_changes({"design.solver.starts": 1})
    print(f"racketopt single start ({CONFIG.relative_to(ROOT)}, starts = 1)", flush=True)
    r1 = run_racketopt(cfg1, "racketopt, 1 start")
    print(f"racketopt as configured (starts = {cfg.design.solver.starts})", flush=True)
    r3 = run_racketopt(cfg, f"racketopt, {cfg.design.solver.starts} starts")
    print(f"Nelder-Mead (maxfev {args.maxfev}, wall-time cap {args.time_cap:g} s, mu {args.penalty:g})",
          flush=True)
    nm = run_nelder_mead(cfg, args.maxfev, args.time_cap, args.penalty)

    print("referee: racketopt.optimize.verify on every design", flush=True)
    t0 = time.perf_counter()
    ver_base = optimize.verify(cfg, cfg.params)
    for row in (r1, r3, nm):
        row["verified"] = optimize.verify(cfg, row["params"])
    referee_s = time.perf_counter() - t0

    # ---- table
    info = machine_info()
    d = cfg.design
    print()
    print("Design-solve benchmark: racketopt (IPOPT + CVODES) vs Nelder-Mead (scipy solve_ivp)")
    print(f"case: {CONFIG.relative_to(ROOT)}: {cfg.spec.formulation} formulation, {cfg.spec.contact} contact, "
          f"{d.objective.measure} peak-to-peak over {d.objective.points} points of "
          f"[{d.objective.zone[0]:g}, {d.objective.zone[1]:g}] m, {cfg.settings.window * 1e3:g} ms window, "
          f"{d.solver.samples} samples in the optimiser, variables {', '.join(v.name for v in d.variables)}")
    print("machine: " + ", ".join(f"{k} {v}" for k, v in info.items() if k != "threadpools"))
    print()
    header = (f"{'method':<26} {'wall s':>8} {'evaluations':<44} {'verified obj':>13} {'x baseline':>10} "
              f"{'feasible':>8}")
    print(header)
    print("-" * len(header))
    print(f"{'baseline design':<26} {'':>8} {'':<44} {ver_base.objective:13.6g} {1.0:10.3f} "
          f"{'yes' if ver_base.feasible else 'NO':>8}")
    for r in (r3, r1):
        k = r["counts"]
        ev = f"{r['iterations']} IPOPT it; f {k.get('nlp_f', '?')}, g {k.get('nlp_g', '?')}, " \
             f"jac_g {k.get('nlp_jac_g', '?')}"
        v = r["verified"]
        print(f"{r['label']:<26} {r['wall_s']:8.1f} {ev:<44} {v.objective:13.6g} "
              f"{v.objective / ver_base.objective:10.3f} {'yes' if v.feasible else 'NO':>8}")
    v = nm["verified"]
    ev = f"{nm['nfev']} objective evals ({nm['nfev'] * d.objective.points} solve_ivp)"
    print(f"{nm['label']:<26} {nm['wall_s']:8.1f} {ev:<44} {v.objective:13.6g} "
          f"{v.objective / ver_base.objective:10.3f} {'yes' if v.feasible else 'NO':>8}")
    print()
    print("evaluations: IPOPT iterations and calls of the NLP functions summed over the starts "
          "(nlpsol stats; g and jac_g each run the mapped CVODES integration of the zone, "
          "jac_g with forward sensitivities)")
    for r in (r3, r1):
        extra = ", ".join(f"{k} {v}" for k, v in sorted(r["counts"].items()) if v)
        print(f"  {r['label']}: {extra}")
        print(f"    wall time {r['wall_s']:.1f} s = IPOPT {r['nlp_wall_s']:.1f} s + scaling, build and its own "
              f"verification {r['wall_s'] - r['nlp_wall_s']:.1f} s; status {r['result'].status}")
        for o in r["starts"]:
            print(f"    start {o.index + 1}: {o.return_status}, NLP objective {o.objective:.6g}, "
                  f"{o.iterations} iterations")
    own = nm["own"] or {}
    print(f"  Nelder-Mead stopped: {nm['stopped']}; its own (np.ptp, {nm['samples']} samples) worst "
          f"peak-to-peak {own.get('objective', float('nan')):.6g} rad/s^2, penalty term "
          f"{nm['mu'] * own.get('penalty', float('nan')):.3g} (mu {nm['mu']:g}), mode 1 "
          f"{own.get('f1', float('nan')):.4g} Hz, min rebound {own.get('rebound_min', float('nan')):.5g} m/s")
    print(f"  referee (verify, 4 designs): {referee_s:.1f} s, not counted")
    print()
    names = [v.name for v in d.variables]
    print(f"{'design':<26}" + "".join(f"{n:>12}" for n in names))
    for label, params in [("baseline", cfg.params), (r3["label"], r3["params"]), (r1["label"], r1["params"]),
                          (nm["label"], nm["params"])]:
        print(f"{label:<26}" + "".join(f"{getattr(params, n):12.6g}" for n in names))
    print()
    cons = constraint_summary(ver_base)
    print(f"{'verified constraint':<26}" + "".join(f"{c['name']:>22}" for c in cons))
    bounds = []
    for c in cons:
        lo_, hi_ = c["lower"], c["upper"]
        bounds.append("= " + format(lo_, "g") if lo_ == hi_ else (">= " + format(lo_, "g") if hi_ is None
                                                                   else "<= " + format(hi_, "g")))
    print(f"{'bound':<26}" + "".join(f"{b + ' ' + c['unit']:>22}" for b, c in zip(bounds, cons)))
    for label, ver in [("baseline", ver_base), (r3["label"], r3["verified"]), (r1["label"], r1["verified"]),
                       (nm["label"], nm["verified"])]:
        cells = [f"{c['value']:.6g} {'ok' if c['holds'] else 'VIOL'}" for c in constraint_summary(ver)]
        print(f"{label:<26}" + "".join(f"{x:>22}" for x in cells))
    print()

    speed3 = nm["wall_s"] / r3["wall_s"]
    speed1 = nm["wall_s"] / r1["wall_s"]
    obj3 = r3["verified"].objective / nm["verified"].objective
    obj1 = r1["verified"].objective / nm["verified"].objective
    print(f"racketopt {speed3:.1f} times faster than Nelder-Mead (aim >= 10)   "
          f"[{cfg.design.solver.starts} starts; wall time incl. build and verification]")
    print(f"objective racketopt / Nelder-Mead = {obj3:.3f} (aim <= 1)   [{cfg.design.solver.starts} starts]")
    print(f"racketopt {speed1:.1f} times faster than Nelder-Mead (aim >= 10)   [1 start, same start as Nelder-Mead]")
    print(f"objective racketopt / Nelder-Mead = {obj1:.3f} (aim <= 1)   [1 start]")
    parallel = run_parallel(cfg, args.parallel) if args.parallel else []
    if parallel:
        print()
        print_parallel(parallel)

    if args.json is not None:
        def row(r, extra):
            v = r["verified"]
            return {"method": r["label"], "wall_s": r["wall_s"], "verified_objective": v.objective,
                    "verified_peak_to_peak": v.peak_to_peak, "feasible": v.feasible,
                    "constraints": v.constraints, "design": r["params"].as_dict(), **extra}

        payload = {
            "case": {"config": str(CONFIG.relative_to(ROOT)), "samples": d.solver.samples,
                     "rtol": RTOL, "atol": ATOL},
            "machine": info,
            "baseline": {"verified_objective": ver_base.objective, "feasible": ver_base.feasible,
                         "constraints": ver_base.constraints},
            "rows": [row(r3, {"iterations": r3["iterations"], "counts": r3["counts"], "nlp_wall_s": r3["nlp_wall_s"],
                              "status": r3["result"].status}),
                     row(r1, {"iterations": r1["iterations"], "counts": r1["counts"], "nlp_wall_s": r1["nlp_wall_s"],
                              "status": r1["result"].status}),
                     row(nm, {"nfev": nm["nfev"], "stopped": nm["stopped"], "mu": nm["mu"], "own": nm["own"]})],
            "speedup": {"starts_configured": speed3, "one_start": speed1},
            "parallel": parallel,
            "objective_ratio": {"starts_configured": obj3, "one_start": obj1},
        }
        args.json.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.json.with_suffix(args.json.suffix + ".tmp")
        tmp.write_text(json.dumps(payload, indent=2, default=float))
        os.replace(tmp, args.json)
        print(f"figures saved to {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
