"""Explorer latency, measured in the browser: from a slider change to the updated views.

Starts ``racketopt explore`` on a free port, drives headless Chromium (system package) with
Playwright, moves the k1 slider (``--knob``: another) one step at a time and measures, per move, the wall time
from the key press until the page shows the new views (the sweet-spot line carries the
time the server took to compute them, so a changed line means new views arrived). Prints
the median and 90th percentile beside the server's own compute time.

    python benchmarks/bench_explorer.py [CONFIG] [--moves 20] [--knob k1]
"""

from __future__ import annotations

import argparse
import shutil
import socket
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("config", nargs="?", default=str(ROOT / "configs" / "paper_baseline.yaml"))
    ap.add_argument("--moves", type=int, default=20)
    ap.add_argument("--knob", default="k1", help="the slider moved (a model parameter, or lead_g-12_oclock, ...)")
    args = ap.parse_args()
    from playwright.sync_api import sync_playwright

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = subprocess.Popen([sys.executable, "-m", "racketopt", "explore", args.config, "--port", str(port),
                               "--no-browser"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(300):
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.1)
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=shutil.which("chromium"),
                                        args=["--no-sandbox", "--disable-gpu", "--disable-background-networking"])
            page = browser.new_page(viewport={"width": 1250, "height": 1400})
            t0 = time.perf_counter()
            page.goto(f"http://127.0.0.1:{port}/")
            page.wait_for_selector("#spot", timeout=60_000)
            load = time.perf_counter() - t0
            def state():
                return page.locator("#spot").inner_text(), page.locator("#views-ms").inner_text()

            handle = page.locator(f".knob-{args.knob} .noUi-handle")
            handle.focus()
            latencies, computes = [], []
            for i in range(args.moves):
                before = state()
                t0 = time.perf_counter()
                page.keyboard.press("ArrowLeft" if i % 2 == 0 else "ArrowRight")
                now = before
                while now == before and time.perf_counter() - t0 < 10:
                    page.wait_for_timeout(2)
                    now = state()
                latencies.append(time.perf_counter() - t0)
                computes.append(float(now[1]))
                page.wait_for_timeout(300)
            browser.close()
    finally:
        server.terminate()
    ms = sorted(x * 1e3 for x in latencies)
    print(f"explorer of {args.config}: page loaded in {load:.2f} s")
    print(f"slider change -> updated views, {len(ms)} moves: median {statistics.median(ms):.0f} ms, "
          f"90th percentile {ms[int(0.9 * (len(ms) - 1))]:.0f} ms, max {ms[-1]:.0f} ms")
    if computes:
        print(f"  of which the server computed the views in median {statistics.median(computes):.0f} ms")


if __name__ == "__main__":
    main()
