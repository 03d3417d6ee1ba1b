"""Cases per second of a 200-case sweep study, 1 and 2 worker processes side by side.

The study: the paper racket (``configs/paper_baseline.yaml``), ``run: sweep`` (each case a
whole sweet-spot curve: 81 impact points over [-0.2, 0.2] m, refined minimum and width),
a 20 x 10 grid over k2 in [1.4e5, 4.2e5] N/m and k3 in [3e4, 1.2e5] N/m. It is run with
``racketopt.batch.run_study`` into a fresh temporary folder each time, so every run pays for
starting its worker processes (forkserver) and building their CasADi functions, as a user's
``racketopt batch`` does. ``summary.png`` is not drawn (``plot=False``); results.jsonl
(fsync per case) and results.csv are written as usual.

Rows: the default process pool with 1 and 2 workers, and ``workers=0`` (the cases one by
one in this process, no pool) for reference. Columns: wall time, cases/s over the whole
run, time to the first finished case (pool start-up and the first CasADi build), cases/s
after that (steady state), and the mean wall time of one case inside its worker. The
ratio 2 workers / 1 worker is printed at the end, and the three tables are checked to be
equal (timings aside).

Run: ``python benchmarks/bench_batch.py [--repeat N] [--json PATH]``. No assertions.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

from racketopt.batch import make_study, run_study  # noqa: E402
from racketopt.config import load  # noqa: E402

N_K2, N_K3 = 20, 10


def build_study():
    base = load(ROOT / "configs" / "paper_baseline.yaml")
    design = {"grid": {"k2": {"from": 1.4e5, "to": 4.2e5, "points": N_K2},
                       "k3": {"from": 3.0e4, "to": 1.2e5, "points": N_K3}}}
    return make_study(base, "sweep", design, name="bench_batch")


class _Watch(threading.Thread):
    """Times when results.jsonl gets its first and its last line."""

    def __init__(self, path: Path, total: int):
        super().__init__(daemon=True)
        self.path, self.total = path, total
        self.first = self.last = None
        self.stop = threading.Event()

    def run(self):
        while not self.stop.is_set():
            try:
                n = self.path.read_bytes().count(b"\n")
            except FileNotFoundError:
                n = 0
            now = time.perf_counter()
            if n >= 1 and self.first is None:
                self.first = now
            if n >= self.total:
                self.last = now
                return
            time.sleep(0.002)


def one_run(study, workers: int) -> dict:
    with tempfile.TemporaryDirectory(prefix="bench_batch_") as tmp:
        out = Path(tmp) / "out"
        watch = _Watch(out / "results.jsonl", len(study.cases))
        t0 = time.perf_counter()
        watch.start()
        result = run_study(study, out, workers=workers, progress=False, plot=False, log=lambda *a: None)
        wall = time.perf_counter() - t0
        watch.stop.set()
        watch.join()
        with open(out / "results.csv", newline="") as fh:
            rows = [{k: v for k, v in r.items() if k != "wall_time_s"} for r in csv.DictReader(fh)]
    assert result.complete and not result.failed, "benchmark study had failures"
    first = (watch.first - t0) if watch.first else float("nan")
    last = (watch.last - t0) if watch.last else wall
    n = len(study.cases)
    return {"workers": workers, "wall_s": wall, "cases_per_s": n / wall, "first_case_s": first,
            "steady_cases_per_s": (n - 1) / (last - first) if last > first else float("nan"),
            "mean_case_s": statistics.fmean(c.wall_time_s for c in result.cases), "rows": rows}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=1, help="runs per row; the best is shown (default 1)")
    ap.add_argument("--json", type=Path, default=None, help="save the figures to this JSON file")
    args = ap.parse_args(argv)
    study = build_study()
    print(f"Batch benchmark: {len(study.cases)} sweep cases (paper racket, {N_K2} k2 x {N_K3} k3 grid, "
          f"81-point sweet-spot curve each, simulation.threads = {study.threads} per case)")
    print(f"machine: os.cpu_count {os.cpu_count()}, python {sys.version.split()[0]}; best of {args.repeat} "
          "run(s) per row, each in a fresh folder with fresh worker processes")
    print()
    results = {}
    for workers in (1, 2, 0):
        runs = [one_run(study, workers) for _ in range(args.repeat)]
        results[workers] = min(runs, key=lambda r: r["wall_s"])
    header = (f"{'executor':<28} {'wall s':>8} {'cases/s':>9} {'first case s':>13} {'steady cases/s':>15} "
              f"{'mean case ms':>13}")
    print(header)
    print("-" * len(header))
    labels = {1: "process pool, 1 worker", 2: "process pool, 2 workers", 0: "in this process (workers=0)"}
    for workers in (1, 2, 0):
        r = results[workers]
        print(f"{labels[workers]:<28} {r['wall_s']:8.2f} {r['cases_per_s']:9.1f} {r['first_case_s']:13.2f} "
              f"{r['steady_cases_per_s']:15.1f} {r['mean_case_s'] * 1e3:13.1f}")
    same = results[1]["rows"] == results[2]["rows"] == results[0]["rows"]
    ratio = results[2]["cases_per_s"] / results[1]["cases_per_s"]
    steady = results[2]["steady_cases_per_s"] / results[1]["steady_cases_per_s"]
    print()
    print(f"2 workers / 1 worker: {ratio:.2f}x cases per second over the whole run, {steady:.2f}x in the steady state")
    print(f"tables of the three runs identical (timings aside): {'yes' if same else 'NO'}")
    if args.json is not None:
        payload = {"cases": len(study.cases), "cpu_count": os.cpu_count(),
                   "rows": {labels[w]: {k: v for k, v in r.items() if k != "rows"} for w, r in results.items()},
                   "ratio_2_over_1": ratio, "steady_ratio_2_over_1": steady, "tables_identical": same}
        args.json.parent.mkdir(parents=True, exist_ok=True)
        tmp = args.json.with_suffix(args.json.suffix + ".tmp")
        tmp.write_text(json.dumps(payload, indent=2))
        os.replace(tmp, args.json)
        print(f"figures saved to {args.json}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
