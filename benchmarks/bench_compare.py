"""Timing of ``racketopt compare``: the criteria from one pass over the hits against the three passes before.

The case: three catalogue frames (``configs/rackets``: Pure Drive, Blade 98, Clash 100L) and the player
of ``configs/compare/tip_hitter.yaml`` (normal along the frame, normal ball speed: 5 speed nodes),
``--points`` position nodes (default 81, the command's default).

**Lumped model** (``compare_rackets`` on the configs as they are), interleaved repetitions of:

1. **before** (three passes): the node values as ``compare`` computed them before the single
   pass, per ball-speed node ``peak_to_peak_at``, ``hand_force_peaks`` and ``rebound_speeds``:
   three integrations (the vibration and shock ones over the same window);
2. **after** (one pass over the window): ``racketopt.analysis.compare.node_values``: the
   vibration and shock from one window run, the rebound speed from its own run (another
   contact law over the whole run): two integrations per speed node.

Both the node values alone and the whole ``compare_rackets`` (spec sheets and the three curves
included, the part the single pass does not touch) are timed; the numbers of both are checked
equal. ``--before-src PATH`` also times, in a separate process, ``compare_rackets`` of another
source tree (e.g. ``/work/main/src``, main before this change) on the same case.

**Frame model** (``model.kind: frame``, ``--frame-points`` nodes, default 21): one run of the
frame per racket (the sweep and every node: ``analysis.frame_study.sweep_and_impacts``) against
the runs a per-speed path would make: the sweep, then one ``run_frame`` per speed node.

Run: ``python benchmarks/bench_compare.py [--repeat N] [--points N] [--frame-points N]
[--before-src PATH] [--json PATH]``. Best and median wall times [s]; no assertions beyond the
numbers' equality.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

RACKETS = ("babolat_pure_drive_2021", "wilson_blade_98_16x19_v8", "wilson_clash_100l")
HITS = ROOT / "configs" / "compare" / "tip_hitter.yaml"

#: The script a ``--before-src`` process runs: the best of ``repeat`` compare_rackets [s] as JSON.
BEFORE = """
import json, sys, time
from racketopt.analysis.compare import compare_rackets
from racketopt.config import load
from racketopt.config.hits import load_hits
paths, hits, points, repeat = json.loads(sys.argv[1])
cfgs = [load(p) for p in paths]
hits = load_hits(hits)
times = []
for _ in range(repeat + 1):
    t0 = time.perf_counter()
    compare_rackets(cfgs, hits, points)
    times.append(time.perf_counter() - t0)
print(json.dumps(times[1:]))
"""


def three_passes(cfg, rule) -> dict:
    """The node values as compare computed them before: three integrations per ball-speed node."""
    from racketopt.analysis.sweetspot import peak_to_peak_at
    from racketopt.analysis.sweetspots import hand_force_peaks, rebound_speeds

    out = {k: np.empty((rule.speed.nodes.size, rule.p.size)) for k in ("vibration", "shock", "power")}
    for j, v0 in enumerate(rule.speed.nodes):
        params = cfg.params.replace(v0=float(v0))
        out["vibration"][j] = peak_to_peak_at(params, rule.p, cfg.spec, cfg.settings)
        out["shock"][j] = hand_force_peaks(params, rule.p, cfg.spec, cfg.settings)
        out["power"][j] = rebound_speeds(params, rule.p, cfg.spec, cfg.settings)
    return out


def summary(times: list[float]) -> dict:
    return {"best_s": min(times), "median_s": statistics.median(times), "runs": len(times)}


def lumped_case(repeat: int, points: int) -> dict:
    from racketopt.analysis import compare
    from racketopt.config import load
    from racketopt.config.hits import load_hits

    cfgs = [load(ROOT / "configs" / "rackets" / f"{name}.yaml") for name in RACKETS]
    hits = load_hits(HITS)
    rules = compare.hit_rules(cfgs, hits, points)
    after_nodes, before_nodes, after_all, before_all = [], [], [], []
    single = compare.node_values
    for cfg, rule in zip(cfgs, rules):  # warm-up (CasADi functions) and the numbers' equality
        a, b = single(cfg, rule), three_passes(cfg, rule)
        for kind in a:
            assert np.array_equal(a[kind], b[kind], equal_nan=True), (cfg.name, kind)
    for _ in range(repeat):
        t0 = time.perf_counter()
        for cfg, rule in zip(cfgs, rules):
            three_passes(cfg, rule)
        before_nodes.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        for cfg, rule in zip(cfgs, rules):
            single(cfg, rule)
        after_nodes.append(time.perf_counter() - t0)
        compare.node_values = three_passes
        try:
            t0 = time.perf_counter()
            compare.compare_rackets(cfgs, hits, points, rules=rules)
            before_all.append(time.perf_counter() - t0)
        finally:
            compare.node_values = single
        t0 = time.perf_counter()
        compare.compare_rackets(cfgs, hits, points, rules=rules)
        after_all.append(time.perf_counter() - t0)
    impacts = sum(r.p.size * r.speed.nodes.size for r in rules)
    return {"rackets": list(RACKETS), "points": points, "impacts": impacts,
            "nodes_before": summary(before_nodes), "nodes_after": summary(after_nodes),
            "compare_before": summary(before_all), "compare_after": summary(after_all),
            "integrations_per_speed_node": {"before": 3, "after": 2}}


def before_src_case(src: str, repeat: int, points: int) -> dict:
    """compare_rackets of another source tree, in its own process (PYTHONPATH=src)."""
    paths = [str(ROOT / "configs" / "rackets" / f"{name}.yaml") for name in RACKETS]
    env = {**os.environ, "PYTHONPATH": src}
    res = subprocess.run([sys.executable, "-c", BEFORE, json.dumps([paths, str(HITS), points, repeat])],
                         capture_output=True, text=True, env=env, cwd=ROOT, check=True)
    return {"src": src, **summary(json.loads(res.stdout.strip().splitlines()[-1]))}


def frame_case(repeat: int, points: int) -> dict:
    from racketopt.analysis import frame_study
    from racketopt.analysis.frame_measures import measures
    from racketopt.analysis.hits import hit_rule
    from racketopt.config import load
    from racketopt.config.hits import load_hits
    from racketopt.simulation.frame_runs import run_frame

    cfgs = [load(ROOT / "configs" / "rackets" / f"{name}.yaml").with_changes({"model.kind": "frame"})
            for name in RACKETS]
    hits = load_hits(HITS)
    rules = [hit_rule(hits, cfg, points) for cfg in cfgs]
    one, per_speed = [], []

    def single_pass():
        for cfg, rule in zip(cfgs, rules):
            from_butt = cfg.racket.geometry.length - rule.position.nodes / 100
            n = rule.speed.nodes.size
            frame_study.sweep_and_impacts(cfg, rule.speed.mean(), np.tile(from_butt, n),
                                          np.repeat(rule.speed.nodes, from_butt.size))

    def speed_by_speed():
        for cfg, rule in zip(cfgs, rules):
            from_butt = cfg.racket.geometry.length - rule.position.nodes / 100
            frame_study.frame_sweep(cfg, rule.speed.mean())
            for v0 in rule.speed.nodes:
                measures(run_frame(frame_study.frame_of(cfg), from_butt, float(v0)))

    single_pass()  # warm-up: the frames and their integrators
    speed_by_speed()
    for _ in range(repeat):
        t0 = time.perf_counter()
        speed_by_speed()
        per_speed.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        single_pass()
        one.append(time.perf_counter() - t0)
    return {"rackets": list(RACKETS), "points": points,
            "impacts": sum(r.p.size * r.speed.nodes.size + frame_study.SWEEP_POINTS for r in rules),
            "one_run_per_racket": summary(one), "a_run_per_speed_node": summary(per_speed)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--points", type=int, default=81)
    ap.add_argument("--frame-points", type=int, default=21)
    ap.add_argument("--before-src", help="another source tree whose compare_rackets to time (e.g. /work/main/src)")
    ap.add_argument("--json", help="save every figure here")
    args = ap.parse_args()
    sys.path.insert(0, str(ROOT / "src"))
    out = {"machine": {"python": platform.python_version(), "cpu_count": os.cpu_count()},
           "load_start": os.getloadavg()}
    print("load average at the start: " + ", ".join(f"{x:.2f}" for x in out["load_start"]))
    lumped = out["lumped"] = lumped_case(args.repeat, args.points)
    print(f"lumped: {len(RACKETS)} rackets, {lumped['impacts']} impacts ({args.points} positions x speed nodes)")
    for what in ("nodes", "compare"):
        b, a = lumped[f"{what}_before"], lumped[f"{what}_after"]
        print(f"  {what + ' values' if what == 'nodes' else 'compare_rackets':<16} before {b['median_s']:6.2f} s "
              f"(best {b['best_s']:.2f})  after {a['median_s']:6.2f} s (best {a['best_s']:.2f})  "
              f"ratio {b['median_s'] / a['median_s']:.2f}")
    if args.before_src:
        other = out["before_src"] = before_src_case(args.before_src, args.repeat, args.points)
        print(f"  compare_rackets of {args.before_src}: {other['median_s']:.2f} s (best {other['best_s']:.2f}); "
              f"ratio to after {other['median_s'] / lumped['compare_after']['median_s']:.2f}")
    frame = out["frame"] = frame_case(args.repeat, args.frame_points)
    b, a = frame["a_run_per_speed_node"], frame["one_run_per_racket"]
    print(f"frame: {len(RACKETS)} rackets, {frame['impacts']} impacts ({args.frame_points} positions x speed nodes, "
          f"and the sweeps)")
    print(f"  a run per speed node {b['median_s']:6.2f} s  one run per racket {a['median_s']:6.2f} s  "
          f"ratio {b['median_s'] / a['median_s']:.2f}")
    out["load_end"] = os.getloadavg()
    print("load average at the end: " + ", ".join(f"{x:.2f}" for x in out["load_end"]))
    if args.json:
        Path(args.json).write_text(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
