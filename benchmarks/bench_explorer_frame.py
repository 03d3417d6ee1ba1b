"""The explorer's update on a frame config beside the lumped explorer's, in the browser, as ratios.

Runs :func:`bench_explorer.measure` (headless Chromium, a slider moved with the keyboard, timed
inside the page from the key press to the frame painted after the update's last change) on the
lumped explorer (the paper's racket, k1) and on a frame config for each of its knobs that need
different work: the impact point (one impact), the ball speed (the impacts of the live sweep on
the kept frame) and the string tension (a new frame: its fit, modes, runners and the impacts).
Prints p50 and p90 of each (key press to the redrawn curves: the live sweep's first pass) and
their ratio to the lumped explorer's, when the sweet spots had been refined to the 81-point
sweep's (the page's second update), and the load average (the machine's 2 cores are shared: a
busy machine slows every number here).

    python benchmarks/bench_explorer_frame.py [FRAME_CONFIG] [--moves 20] [--server-only]

``--server-only`` times the sessions alone (wall and CPU time per update, no browser).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_explorer import ROOT, measure, percentile  # noqa: E402

#: The frame knobs timed: slider name -> what an update of it computes.
FRAME_KNOBS = {"point_cm": "one impact at the new point",
               "v0": "the live sweep's impacts on the kept frame",
               "tension_lb": "a new frame (fit, modes, runners) and its impacts"}
#: The aim of issue 21: an update on a frame, p90 [ms].
AIM_P90_MS = 200.0


def server_side(config: str, moves: int) -> None:
    """The sessions alone (no browser): wall and CPU time of an update [ms], p50 and p90, frame beside lumped.

    CPU time (all threads) is what a busy machine changes least: on an idle one the wall time of the
    frame's impacts is about half of it (CasADi maps them over 2 threads)."""
    import time

    from racketopt.app import ExplorerSession, open_session

    def timed(step, n):
        wall, cpu = [], []
        for i in range(n):
            w, c = time.perf_counter(), time.process_time()
            step(i)
            wall.append((time.perf_counter() - w) * 1e3)
            cpu.append((time.process_time() - c) * 1e3)
        return wall, cpu

    lumped = ExplorerSession.from_path(ROOT / "configs" / "paper_baseline.yaml")
    k1 = lumped.current.params.k1
    base_wall, base_cpu = timed(lambda i: lumped.set_parameter("k1", k1 * (1.01 if i % 2 == 0 else 1.0)), moves)
    print(f"server side, lumped k1: wall p50 {statistics.median(base_wall):.0f} ms, p90 "
          f"{percentile(base_wall, 0.9):.0f} ms; CPU p50 {statistics.median(base_cpu):.0f} ms")
    frame = open_session(config)
    frame.progressive = True                         # as the page runs it: the first pass, then refine()
    point, v0, tension = frame.point_cm, frame.current.params.v0, frame.current.racket.spec.tension_lb
    steps = {"point_cm": lambda i: frame.choose_point(point + (0.5 if i % 2 == 0 else 0.0)),
             "v0": lambda i: frame.set_knob("v0", v0 + 0.5 * (i + 1)),
             "tension_lb": lambda i: frame.set_knob("tension_lb", tension + 0.5 * (i + 1))}
    for knob, step in steps.items():
        wall, cpu = timed(step, moves)
        line = (f"server side, frame {knob}: first update wall p50 {statistics.median(wall):.0f} ms, p90 "
                f"{percentile(wall, 0.9):.0f} ms (x{statistics.median(wall) / statistics.median(base_wall):.1f} the "
                f"lumped); CPU p50 {statistics.median(cpu):.0f} ms")
        if knob != "point_cm":
            rwall, rcpu = timed(lambda i: (step(i), frame.refine()), moves)
            line += (f"; with its refinement wall p50 {statistics.median(rwall):.0f} ms, p90 "
                     f"{percentile(rwall, 0.9):.0f} ms, CPU p50 {statistics.median(rcpu):.0f} ms")
        print(line)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("config", nargs="?", default=str(ROOT / "configs" / "frame_worst_vibration_pure_drive.yaml"))
    ap.add_argument("--moves", type=int, default=20)
    ap.add_argument("--server-only", action="store_true", help="time the sessions alone, without a browser")
    args = ap.parse_args()
    if args.server_only:
        print(f"load average before: {' '.join(f'{v:.1f}' for v in os.getloadavg())} (2 cores)")
        server_side(args.config, args.moves)
        print(f"load average after: {' '.join(f'{v:.1f}' for v in os.getloadavg())}")
        return
    print(f"load average before: {' '.join(f'{v:.1f}' for v in os.getloadavg())} (2 cores)")
    lumped = measure(str(ROOT / "configs" / "paper_baseline.yaml"), "k1", args.moves)
    l50, l90 = statistics.median(lumped["latency_ms"]), percentile(lumped["latency_ms"], 0.9)
    print(f"lumped explorer (paper_baseline, k1): p50 {l50:.0f} ms, p90 {l90:.0f} ms "
          f"(server compute median {statistics.median(lumped['compute_ms']):.0f} ms)")
    worst = 0.0
    for knob, what in FRAME_KNOBS.items():
        r = measure(args.config, knob, args.moves)
        p50, p90 = statistics.median(r["latency_ms"]), percentile(r["latency_ms"], 0.9)
        worst = max(worst, p90)
        print(f"frame explorer, {knob} ({what}): p50 {p50:.0f} ms, p90 {p90:.0f} ms; x{p50 / l50:.1f} and "
              f"x{p90 / l90:.1f} the lumped explorer's (the update's last change arrived after median "
              f"{statistics.median(r['arrival_ms']):.0f} ms; the server's compute: --server-only)")
        if r["settled_ms"]:
            print(f"  sweet spots refined to the 81-point sweep's after p50 {statistics.median(r['settled_ms']):.0f} "
                  f"ms, p90 {percentile(r['settled_ms'], 0.9):.0f} ms")
    print(f"worst frame p90 {worst:.0f} ms against the aim of {AIM_P90_MS:.0f} ms: "
          + ("met" if worst <= AIM_P90_MS else "missed"))
    print(f"load average after: {' '.join(f'{v:.1f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
