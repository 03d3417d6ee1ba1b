"""Customisation solve: racketopt (IPOPT, exact derivatives) vs scipy's differential evolution.

The case: ``configs/customise/pure_drive_lead.yaml``. A Babolat Pure Drive given by its spec
sheet; six variables: lead at five places (12 o'clock 0-6 g, 3/9 o'clock, throat, handle,
butt cap 0-8 g each) and the string tension 48-62 lb; minimise the worst first peak-to-peak
of alpha over 7 impact points of the zone [-0.10, 0.05] m (10-25 cm from the tip), with at
most 10 g of lead and the swingweight at most 328 kg cm^2.

Two solvers, the same model:

1. **racketopt**: ``solve(cfg)`` as configured (3 seeded starts, the baseline first), which
   includes its own verification.
2. **differential evolution** a user would otherwise run:
   ``scipy.optimize.differential_evolution`` over the same six variables in their bench units
   and bounds, each evaluation racketopt's own mapped CVODES integration of the 7 zone points
   (``peak_to_peak_at`` with the NLP's samples and tolerances, on the lumped parameters of
   ``params_of_design``: the same model, so the comparison is of the optimisers). The lead
   budget and the swingweight cap are ``NonlinearConstraint``s (scipy's feasibility rules),
   ``polish=False`` (the trust-constr polish would add a gradient method), seed 0, default
   population (15 x 6). It runs until ``--factor`` times racketopt's wall time; the best
   feasible point is recorded after every generation.

Both designs then go through the same referee, ``racketopt.optimize.verify`` (finer samples,
100x tighter tolerances): the table gives the verified objective of racketopt's optimum, of
DE's best at racketopt's time and of DE's best at the end, with the evaluations each used.

Run: ``python benchmarks/bench_customise.py [--factor F] [--json PATH]``. No assertions; one
run of each (timings on a shared 2-core machine vary by tens of percent).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from scipy.optimize import NonlinearConstraint, differential_evolution

ROOT = Path(__file__).resolve().parents[1]
for path in (ROOT, ROOT / "benchmarks"):
    if str(path) not in sys.path:
        sys.path.insert(0, str(path))

from bench_sweep import machine_info  # noqa: E402

from racketopt.analysis import peak_to_peak_at  # noqa: E402
from racketopt.config import load, objective_points  # noqa: E402
from racketopt.config.customise import params_of_design  # noqa: E402
from racketopt.config.racket import mass_properties  # noqa: E402
from racketopt.optimize import solve, verify  # noqa: E402
from racketopt.optimize.nlp import settings_for_nlp  # noqa: E402

CONFIG = ROOT / "configs" / "customise" / "pure_drive_lead.yaml"


def run_de(cfg, seconds: float, checkpoint: float) -> dict:
    names = [v.name for v in cfg.design.variables]
    bounds = [(v.lower, v.upper) for v in cfg.design.variables]
    points = objective_points(cfg)
    settings = settings_for_nlp(cfg)
    lead = np.array([n.startswith("lead_g.") for n in names], dtype=float)
    geometry = cfg.racket.geometry
    evaluations = [0]

    def objective(x):
        evaluations[0] += 1
        params = params_of_design(cfg, dict(zip(names, x)))
        return float(np.max(peak_to_peak_at(params, points, cfg.spec, settings)))

    def swingweight(x):
        return mass_properties(params_of_design(cfg, dict(zip(names, x))), geometry).inertia_about(0.10) * 1e4

    constraints = [NonlinearConstraint(lambda x: float(lead @ x), -np.inf, cfg.design.constraints.lead_total_max_g),
                   NonlinearConstraint(swingweight, -np.inf, dict((n, hi) for n, _lo, hi in
                                                                  cfg.design.constraints.spec)["swingweight_kgcm2"])]
    history = []
    t0 = time.perf_counter()

    def feasible(x):
        return lead @ x <= cfg.design.constraints.lead_total_max_g + 1e-9 and swingweight(x) <= 328 + 1e-9

    def callback(intermediate_result):
        x = np.asarray(intermediate_result.x)
        history.append({"t_s": time.perf_counter() - t0, "x": x.tolist(), "f": float(intermediate_result.fun),
                        "feasible": bool(feasible(x)), "evaluations": evaluations[0]})
        return time.perf_counter() - t0 > seconds

    res = differential_evolution(objective, bounds, constraints=constraints, seed=0, polish=False, maxiter=100000,
                                 tol=0, atol=0, callback=callback, updating="deferred")
    at_check = [h for h in history if h["t_s"] <= checkpoint and h["feasible"]]
    return {"names": names, "history": history, "final": {"x": list(map(float, res.x)), "f": float(res.fun)},
            "at_racketopt_time": at_check[-1] if at_check else None, "wall_s": time.perf_counter() - t0,
            "evaluations": evaluations[0]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--factor", type=float, default=10.0, help="DE runs this many times racketopt's wall time")
    ap.add_argument("--json", help="save the figures here")
    args = ap.parse_args(argv)
    cfg = load(CONFIG)
    print(f"case: {CONFIG.relative_to(ROOT)}: {len(cfg.design.variables)} variables "
          f"({', '.join(v.name for v in cfg.design.variables)})", flush=True)
    t0 = time.perf_counter()
    result = solve(cfg, log=lambda m: print(f"  [racketopt] {m}", flush=True))
    wall = time.perf_counter() - t0
    level = result.baseline_verified.sweet_spot.level
    ours = result.optimum_verified.objective
    print(f"racketopt: {result.status}, {wall:.1f} s, verified worst peak-to-peak {ours:.6g} rad/s^2 "
          f"(baseline {result.baseline_verified.objective:.6g})", flush=True)
    de = run_de(cfg, args.factor * wall, wall)
    names = de["names"]

    def referee(x):
        values = dict(zip(names, x))
        return verify(cfg, params_of_design(cfg, values), level, values)

    rows = [("racketopt (IPOPT, 3 starts)", wall, ours, result.optimum_verified.feasible, "-")]
    check = de["at_racketopt_time"]
    if check is not None:
        v = referee(check["x"])
        rows.append((f"DE at racketopt's time", check["t_s"], v.objective, v.feasible, check["evaluations"]))
    else:
        rows.append(("DE at racketopt's time", wall, float("nan"), False, "no feasible point yet"))
    v_end = referee(de["final"]["x"])
    rows.append((f"DE at {args.factor:g}x the time", de["wall_s"], v_end.objective, v_end.feasible, de["evaluations"]))
    print("")
    print(f"{'solver':<32}{'wall [s]':>10}{'verified objective':>20}{'vs racketopt':>14}{'feasible':>10}  evaluations")
    for label, t, f, ok, n in rows:
        print(f"{label:<32}{t:>10.1f}{f:>20.6g}{f / ours:>14.4f}{str(ok):>10}  {n}")
    print("")
    print(f"racketopt's recipe: " + ", ".join(f"{n} {result.values[n]:.3g}" for n in names))
    print(f"DE's final design:  " + ", ".join(f"{n} {x:.3g}" for n, x in zip(names, de["final"]["x"])))
    if args.json:
        Path(args.json).write_text(json.dumps({"machine": machine_info(), "rows": rows, "de_history": de["history"],
                                               "racketopt_values": result.values}, indent=2, default=str))


if __name__ == "__main__":
    main()
