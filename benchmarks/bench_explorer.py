"""Explorer latency, measured in the browser: from a slider change to the updated views.

Starts ``racketopt explore`` on a free port, drives headless Chromium (system package) with
Playwright, moves the k1 slider (``--knob``: another) one step at a time with the keyboard and
measures, per move, inside the page: from the key press to the frame painted after the last
change of that update arrived (the server sends the sweet-spot line last, with a counter in
it, so its change means every view has arrived; two animation frames later the page has
painted them). The page is not polled from outside while it works: Playwright's DOM queries
walk Bokeh's shadow roots on the page's main thread and themselves added tens of ms per move.
Prints the median and 90th percentile beside the server's own compute time, and the part of the
latency from the key press until that last change arrived (server and network).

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
#: In-page probe: the time of the key press, of the arrival of an update's last change (the
#: sweet-spot line, model name ``sweet_spot``) and of the frame painted after it [ms, page clock].
PROBE = """() => {
  const probe = window.__probe = {key: 0, arrived: 0, painted: 0, n: 0};
  document.addEventListener('keydown', () => {
    probe.key = performance.now(); probe.arrived = 0; probe.painted = 0; }, true);
  Bokeh.documents[0].on_change((event) => {
    if (!probe.key || !event.model || event.model.name !== 'sweet_spot') return;
    probe.arrived = performance.now(); probe.painted = 0;
    requestAnimationFrame(() => requestAnimationFrame(() => { probe.painted = performance.now(); probe.n++; }));
  });
}"""


def measure(config: str, knob: str = "k1", moves: int = 20) -> dict:
    """Serve ``config``, move ``knob``'s slider ``moves`` times; the page's load time [s] and per move the
    latency to the painted views, to the arrival of the last change, and the server's compute [ms]; on a
    page that refines its first update (the frame explorer) also until the refined one is there
    (``settled_ms``, read by polling after the first: an upper bound)."""
    from playwright.sync_api import sync_playwright

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = subprocess.Popen([sys.executable, "-m", "racketopt", "explore", config, "--port", str(port),
                               "--no-browser"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(600):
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
            page.wait_for_selector("#spot", timeout=120_000)
            load = time.perf_counter() - t0
            page.evaluate(PROBE)
            handle = page.locator(f".knob-{knob} .noUi-handle")
            handle.focus()
            latencies, arrivals, computes, settled = [], [], [], []
            exact = page.locator("#views-exact").count() > 0  # a page that refines after its first update
            for i in range(moves):
                n = page.evaluate("() => window.__probe.n")
                page.keyboard.press("ArrowRight" if i % 2 == 0 else "ArrowLeft")  # right first: lead starts at 0
                page.wait_for_function(f"() => window.__probe.n > {n} && window.__probe.painted > 0",
                                       polling="raf", timeout=60_000)
                probe = page.evaluate("() => window.__probe")
                latencies.append(probe["painted"] - probe["key"])
                arrivals.append(probe["arrived"] - probe["key"])
                computes.append(float(page.locator("#views-ms").inner_text()))
                if exact:  # wait for the refined update before the next move (it would be taken for the next's)
                    page.locator("#views-exact:text-is('1')").wait_for(state="attached", timeout=60_000)
                    settled.append(page.evaluate("() => performance.now()") - probe["key"])
                page.wait_for_timeout(300)
            browser.close()
    finally:
        server.terminate()
    return {"load_s": load, "latency_ms": latencies, "arrival_ms": arrivals, "compute_ms": computes,
            "settled_ms": settled}


def percentile(values, q: float) -> float:
    """The ``q``-quantile (0-1) of ``values`` as the benchmarks read it: the sorted value at ``q (n - 1)``."""
    ordered = sorted(values)
    return ordered[int(q * (len(ordered) - 1))]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("config", nargs="?", default=str(ROOT / "configs" / "paper_baseline.yaml"))
    ap.add_argument("--moves", type=int, default=20)
    ap.add_argument("--knob", default="k1", help="the slider moved (a model parameter, or lead_g-12_oclock, ...)")
    args = ap.parse_args()
    r = measure(args.config, args.knob, args.moves)
    ms, arrivals, computes = sorted(r["latency_ms"]), r["arrival_ms"], r["compute_ms"]
    print(f"explorer of {args.config}: page loaded in {r['load_s']:.2f} s")
    print(f"slider change -> updated views, {len(ms)} moves: median {statistics.median(ms):.0f} ms, "
          f"90th percentile {percentile(ms, 0.9):.0f} ms, max {ms[-1]:.0f} ms")
    if computes:
        print(f"  the last change arrived after median {statistics.median(arrivals):.0f} ms "
              f"(90th percentile {percentile(arrivals, 0.9):.0f} ms); "
              f"the server computed the views in median {statistics.median(computes):.0f} ms")


if __name__ == "__main__":
    main()
