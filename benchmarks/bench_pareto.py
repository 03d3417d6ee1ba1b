"""A vibration/power front: racketopt's epsilon-constraint front vs pymoo's NSGA-II.

The case: ``configs/pareto_vibration_power.yaml`` (the paper racket, ``wide_sweetspot.yaml``'s
problem: six variables k1, k2, k3, m2, m3, I; worst first peak-to-peak of alpha over 7 zone
points; m2 + m3 = 0.36 kg; mode 1 >= 60 Hz at the zone centre), its least rebound speed over
the zone swept from 19.9 m/s to the most rebound any allowed design reaches (``to: best``), 15
points placed along the front (``spacing: adaptive``).

1. **racketopt**: ``pareto_front(cfg)`` (the ends first, then warm-started IPOPT solves placed
   along the front, each point verified).
2. **NSGA-II** (pymoo, population 100, its default operators, seed 0) on the same two
   objectives: minimise the worst peak-to-peak over the zone and maximise the least rebound
   speed over it, each evaluation racketopt's own mapped CVODES integration of the 7 points
   (``peak_to_peak_at`` with the NLP's samples and tolerances, ``rebound_speeds``); m3 is
   eliminated (m3 = 0.36 - m2; its bounds become a constraint) and mode 1 >= 60 Hz is a
   constraint (the closed-form frequencies the NLP uses).

The hypervolume of each front (pymoo's ``HV`` indicator; objectives (worst peak-to-peak,
minus the least rebound speed), reference point (the baseline's worst peak-to-peak, minus
19.0 m/s), both objectives divided by the reference's magnitudes) is printed for racketopt's
verified points and for NSGA-II's non-dominated feasible points after racketopt's wall time
and after ``--factor`` (default 10) times it. NSGA-II's values are those of its own evaluations
(what its user would get); racketopt's are its verified values (finer samples, tighter
tolerances, exact contact law). For a like-for-like figure, NSGA-II's non-dominated feasible
points at the end are also re-verified the way racketopt verifies its points, and the
hypervolume of those verified values printed beside.

Run: ``python benchmarks/bench_pareto.py [--factor F] [--json PATH]`` (needs ``pip install -e
".[bench]"`` for pymoo). No assertions; one run of each.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
for path in (ROOT, ROOT / "benchmarks"):
    if str(path) not in sys.path:
        sys.path.insert(0, str(path))

from bench_sweep import machine_info  # noqa: E402
from pymoo.algorithms.moo.nsga2 import NSGA2  # noqa: E402
from pymoo.core.problem import Problem  # noqa: E402
from pymoo.indicators.hv import HV  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402
from pymoo.termination import get_termination  # noqa: E402

from racketopt.analysis import peak_to_peak_at  # noqa: E402
from racketopt.simulation.impacts import simulate_many  # noqa: E402
from racketopt.config import load, objective_points, reference_point  # noqa: E402
from racketopt.config.params import PARAM_NAMES  # noqa: E402
from racketopt.model.frequencies import natural_frequencies_expr  # noqa: E402
from racketopt.optimize.nlp import settings_for_nlp  # noqa: E402
from racketopt.optimize import verify  # noqa: E402
from racketopt.fronts import pareto_front  # noqa: E402

CONFIG = ROOT / "configs" / "pareto_vibration_power.yaml"
REBOUND_REF = 19.0  # m/s, the hypervolume's reference on the rebound axis


class RacketFront(Problem):
    """The two objectives over (k1, k2, k3, m2, I) with m3 = total - m2, on racketopt's integration."""

    def __init__(self, cfg, log):
        import casadi as ca

        self.cfg, self.log = cfg, log
        v = {x.name: x for x in cfg.design.variables}
        self.names = ["k1", "k2", "k3", "m2", "I"]
        self.total = cfg.design.constraints.total_mass
        self.m3_bounds = (v["m3"].lower, v["m3"].upper)
        self.points = objective_points(cfg)
        self.settings = settings_for_nlp(cfg)
        theta = ca.SX.sym("theta", len(PARAM_NAMES))
        spec = cfg.spec
        self.freq = ca.Function("f", [theta], [natural_frequencies_expr(theta, reference_point(cfg),
                                                                         spec.torque_sign)])
        self.evaluations = 0
        self.history = []
        self.t0 = time.perf_counter()
        super().__init__(n_var=5, n_obj=2, n_ieq_constr=3, xl=np.array([v[n].lower for n in self.names]),
                         xu=np.array([v[n].upper for n in self.names]))

    def _evaluate(self, X, out, *args, **kwargs):
        F, G = [], []
        for x in X:
            values = dict(zip(self.names, x))
            values["m3"] = self.total - values["m2"]
            m3 = values["m3"]
            params = self.cfg.params.replace(**{**values, "m3": min(max(m3, 1e-3), 10.0)})
            ptp = peak_to_peak_at(params, self.points, self.cfg.spec, self.settings)
            impacts = simulate_many(params, self.points, self.cfg.spec, self.settings, t_end=self.settings.window)
            rebound = np.array([-imp.state("v1")[-1] for imp in impacts])
            worst, least = float(np.max(ptp)), float(np.min(rebound))
            f1 = float(np.asarray(self.freq(params.as_list())).ravel()[0])
            F.append([worst, -least])
            G.append([self.m3_bounds[0] - m3, m3 - self.m3_bounds[1], 60.0 - f1])
            self.evaluations += 1
        out["F"], out["G"] = np.array(F), np.array(G)
        # the feasible non-dominated set so far (for the hypervolume at racketopt's time)
        self.history.append((time.perf_counter() - self.t0, np.array(F), np.array(G), np.array(X)))

    def verified(self, X: np.ndarray) -> np.ndarray:
        """The objectives (worst peak-to-peak, minus the least rebound) of designs X as racketopt verifies them."""
        out = []
        for x in X:
            values = dict(zip(self.names, x))
            values["m3"] = self.total - values["m2"]
            ver = verify(self.cfg, self.cfg.params.replace(**values), values=values, locate=False)
            rebound = next(r["value"] for r in ver.constraints if r["name"] == "rebound_speed")
            out.append([ver.objective, -rebound])
        return np.array(out)


def hypervolume(F: np.ndarray, ref: np.ndarray) -> float:
    """pymoo's HV of points F (minimised objectives), both scaled by |ref|."""
    if F.size == 0:
        return 0.0
    scale = np.abs(ref)
    return float(HV(ref_point=ref / scale)(F / scale))


def nsga_points_until(history, t: float, designs: bool = False) -> np.ndarray:
    """The feasible points NSGA-II evaluated up to time t (their objectives, or with ``designs`` their X)."""
    keep = [(X if designs else F)[np.all(G <= 0, axis=1)] for s, F, G, X in history if s <= t]
    return np.vstack(keep) if keep else np.zeros((0, 5 if designs else 2))


def non_dominated(F: np.ndarray) -> np.ndarray:
    """The indices of the rows of F (minimised objectives) that no other row dominates."""
    return np.array([i for i, f in enumerate(F) if not np.any(np.all(F <= f, axis=1) & np.any(F < f, axis=1))],
                    dtype=int)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--factor", type=float, default=10.0)
    ap.add_argument("--config", default=str(CONFIG), help="the front's config (default %(default)s)")
    ap.add_argument("--json")
    args = ap.parse_args(argv)
    cfg = load(args.config)
    t0 = time.perf_counter()
    front = pareto_front(cfg, log=lambda m: print(f"  [racketopt] {m}", flush=True))
    wall = time.perf_counter() - t0
    ours = np.array([[p.objective, -p.quantity] for p in front.points if p.status == "optimal"])
    ref = np.array([front.baseline_objective, -REBOUND_REF])
    hv_ours = hypervolume(ours, ref)
    print(f"racketopt: {len(ours)} verified points in {wall:.1f} s, hypervolume {hv_ours:.5f}", flush=True)
    problem = RacketFront(cfg, print)
    res = minimize(problem, NSGA2(pop_size=100), get_termination("time", args.factor * wall), seed=0,
                   verbose=False)
    at_ours = nsga_points_until(problem.history, wall)
    at_end = nsga_points_until(problem.history, np.inf)
    best = non_dominated(at_end)
    t_verify = time.perf_counter()
    verified_end = problem.verified(nsga_points_until(problem.history, np.inf, designs=True)[best])
    print(f"re-verified NSGA-II's {best.size} non-dominated points in {time.perf_counter() - t_verify:.1f} s", flush=True)
    rows = [("racketopt pareto (15 points, verified)", wall, hv_ours, len(ours), "-"),
            ("NSGA-II at racketopt's time", wall, hypervolume(at_ours, ref), len(at_ours), "-"),
            (f"NSGA-II at {args.factor:g}x the time", problem.history[-1][0] if problem.history else 0.0,
             hypervolume(at_end, ref), len(at_end), problem.evaluations),
            (f"NSGA-II at {args.factor:g}x, re-verified", problem.history[-1][0] if problem.history else 0.0,
             hypervolume(verified_end, ref), len(verified_end), "-")]
    print("")
    print(f"{'front':<40}{'wall [s]':>10}{'hypervolume':>14}{'vs racketopt':>14}{'points':>8}  evaluations")
    for label, t, hv, n, evals in rows:
        print(f"{label:<40}{t:>10.1f}{hv:>14.5f}{hv / hv_ours if hv_ours else float('nan'):>14.4f}{n:>8}  {evals}")
    print(f"\nreference point: worst peak-to-peak {ref[0]:.6g} rad/s^2 (the baseline's), rebound {REBOUND_REF} m/s; "
          "both objectives scaled by it")
    if args.json:
        Path(args.json).write_text(json.dumps({"machine": machine_info(), "rows": rows,
                                               "racketopt_front": ours.tolist(),
                                               "nsga_front": res.F.tolist() if res.F is not None else []},
                                              indent=2, default=str))


if __name__ == "__main__":
    main()
