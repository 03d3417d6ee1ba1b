"""Side-by-side design solve: the frame model's against the lumped model's, on the same job.

The job: the worst vibration over the hitting zone 12-22 cm from the tip (5 points) of the
Babolat Pure Drive, at its mass and with its swingweight held within 315-325 kg cm².

- **frame**: ``configs/frame_worst_vibration_pure_drive.yaml`` as shipped (IPOPT with L-BFGS on
  the frame's reduced modal NLP; variables stiffness of throat and head, the density's bend
  toward the ends, the string tension; the worst RMS handle vibration; verified on the
  optimum's own modes).
- **lumped**: ``configs/wide_sweetspot_pure_drive.yaml`` (the paper's model on the same spec
  sheet) with the frame job's zone and points (``zone_from_tip_cm: [12, 22]``, 5 points), its
  swingweight band as a spec constraint, one start (the frame solve has one), its other
  constraints as shipped; the worst first peak-to-peak of alpha.

Each is solved ``--repeat`` times after one warm-up solve (which pays for building the CasADi
functions); best and median wall time, IPOPT's iterations and status are printed with the
load average at the start and the end, and the ratio frame / lumped. No assertions.

Run: ``python benchmarks/bench_frame_solve.py [--repeat N]`` (about 3-6 minutes at the default).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from pathlib import Path

import racketopt as ro
from racketopt.config import loads
from racketopt.optimize import solve
from racketopt.optimize.frame_solve import check_design, solve_frame

ROOT = Path(__file__).resolve().parents[1]
FRAME = ROOT / "configs" / "frame_worst_vibration_pure_drive.yaml"
LUMPED = ROOT / "configs" / "wide_sweetspot_pure_drive.yaml"


def lumped_job():
    """The lumped model's config of the frame job (see the module docstring)."""
    import yaml

    data = yaml.safe_load(LUMPED.read_text())
    data["design"]["objective"] = {"name": "wide_sweet_spot", "zone_from_tip_cm": [12, 22], "points": 5,
                                   "measure": "worst"}
    data["design"]["constraints"]["spec"] = {"swingweight_kgcm2": {"min": 315, "max": 325}}
    data["design"]["solver"] = {**data["design"].get("solver", {}), "starts": 1, "workers": 1}
    return loads(yaml.safe_dump(data), str(LUMPED))


def timed(fn, repeat: int):
    fn()                                                     # warm-up: builds the CasADi functions
    times, last = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        last = fn()
        times.append(time.perf_counter() - t0)
    return times, last


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args(argv)
    print(f"Frame vs lumped design solve (load average {', '.join(f'{x:.2f}' for x in os.getloadavg())}; "
          f"{os.cpu_count()} cpus; racketopt {ro.__version__})")
    frame_cfg = ro.load_config(FRAME)
    space = check_design(frame_cfg)
    lumped_cfg = lumped_job()
    quiet = lambda *a, **k: None                              # noqa: E731
    tf, rf = timed(lambda: solve_frame(frame_cfg, space), args.repeat)
    tl, rl = timed(lambda: solve(lumped_cfg, log=quiet), args.repeat)
    rows = [("frame (frame_worst_vibration_pure_drive.yaml)", tf, rf.status, rf.iterations),
            ("lumped (the same job on the paper's model)", tl, rl.status, rl.iterations)]
    print(f"\n{'solve':<48}{'best s':>9}{'median s':>10}  status, IPOPT iterations")
    for name, t, status, its in rows:
        print(f"{name:<48}{min(t):>9.1f}{statistics.median(t):>10.1f}  {status}, {its}")
    print(f"\nframe / lumped: {min(tf) / min(tl):.1f} x (best; medians "
          f"{statistics.median(tf) / statistics.median(tl):.1f} x; aim <= 3)")
    print(f"load average {', '.join(f'{x:.2f}' for x in os.getloadavg())} at the end")
    return 0


if __name__ == "__main__":
    sys.exit(main())
