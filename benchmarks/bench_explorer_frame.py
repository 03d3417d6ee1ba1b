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

    python benchmarks/bench_explorer_frame.py [FRAME_CONFIG] [--moves 20]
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


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("config", nargs="?", default=str(ROOT / "configs" / "frame_worst_vibration_pure_drive.yaml"))
    ap.add_argument("--moves", type=int, default=20)
    args = ap.parse_args()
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
              f"x{p90 / l90:.1f} the lumped explorer's (server compute median "
              f"{statistics.median(r['compute_ms']):.0f} ms, p90 {percentile(r['compute_ms'], 0.9):.0f} ms; "
              f"the last change arrived after median {statistics.median(r['arrival_ms']):.0f} ms)")
        if r["settled_ms"]:
            print(f"  sweet spots refined to the 81-point sweep's after p50 {statistics.median(r['settled_ms']):.0f} "
                  f"ms, p90 {percentile(r['settled_ms'], 0.9):.0f} ms")
    print(f"worst frame p90 {worst:.0f} ms against the aim of {AIM_P90_MS:.0f} ms: "
          + ("met" if worst <= AIM_P90_MS else "missed"))
    print(f"load average after: {' '.join(f'{v:.1f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
