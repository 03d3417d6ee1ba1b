"""The explorer driven in a real browser (headless Chromium from the system's packages).

Skipped, with the reason, where no browser can be had: Bokeh or Playwright not installed
(``pip install -e ".[app,test]"``), or no Chromium (``apt-get install chromium``; .ci/run
installs it).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run", "--disable-quic"]

bokeh = pytest.importorskip("bokeh", reason="the explorer needs Bokeh: pip install -e '.[app]'")
sync_api = pytest.importorskip("playwright.sync_api", reason="browser tests need Playwright: pip install playwright")
if CHROMIUM is None:
    pytest.skip("no Chromium on this machine (apt-get install chromium): browser tests skipped",
                allow_module_level=True)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _serve(config: Path):
    port = _free_port()
    log = tempfile.TemporaryFile("w+")  # not a pipe: a server that logs much would block on a full one
    proc = subprocess.Popen([sys.executable, "-m", "racketopt", "explore", str(config),
                             "--port", str(port), "--no-browser"], stdout=log, stderr=subprocess.STDOUT,
                            text=True, cwd=ROOT)
    deadline = time.time() + 60
    while time.time() < deadline:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                break
        time.sleep(0.2)
    else:
        proc.kill()
        log.seek(0)
        pytest.fail(f"the explorer did not start: {log.read()}")
    try:
        yield f"http://127.0.0.1:{port}/"
    finally:  # also when the generator is closed early
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
        log.close()


@pytest.fixture(scope="module")
def server():
    yield from _serve(ROOT / "configs" / "min_peak.yaml")


@pytest.fixture(scope="module")
def browser():
    with sync_api.sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield browser
        browser.close()


def _open(browser, url):
    page = browser.new_page(viewport={"width": 1250, "height": 1400})
    page.goto(url)
    page.wait_for_selector("#spot", timeout=60_000)
    yield page
    page.close()


@pytest.fixture(scope="module")
def page(browser, server):
    yield from _open(browser, server)


RACKET = ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml"


@pytest.fixture(scope="module")
def racket_page(browser, tmp_path_factory):
    """The lumped model's page of the catalogue frame (the file says kind: frame: a copy says lumped)."""
    import yaml

    data = yaml.safe_load(RACKET.read_text())
    data["model"]["kind"] = "lumped"
    lumped = tmp_path_factory.mktemp("lumped") / RACKET.name
    lumped.write_text(yaml.safe_dump(data, sort_keys=False))
    with contextlib.closing(_serve(lumped)) as served:  # the server stops with the fixture
        yield from _open(browser, next(served))


def _spot(page) -> str:
    return page.locator("#spot").inner_text()


def _type(box, text: str) -> None:
    """Type ``text`` into a box and press Enter, as a user does."""
    box.fill(text)
    box.press("Enter")


def _message(page, note_css: str):
    """The message under a box (its note's ``msg`` span), once it has arrived."""
    note = page.locator(f"{note_css} .msg")
    note.wait_for(timeout=30_000)
    return note


def _wait_change(page, read, before, timeout=30.0):
    deadline = time.time() + timeout
    while time.time() < deadline:
        now = read()
        if now != before:
            return now
        page.wait_for_timeout(50)
    raise AssertionError(f"nothing changed within {timeout} s (still {before!r})")


def _settle(page, quiet=2.0, timeout=60.0) -> str:
    """The sweet-spot text once it has not changed for ``quiet`` seconds (queued moves done)."""
    last, since, deadline = _spot(page), time.time(), time.time() + timeout
    while time.time() < deadline:
        page.wait_for_timeout(200)
        now = _spot(page)
        if now != last:
            last, since = now, time.time()
        elif time.time() - since > quiet:
            return now
    return last


def test_load_shows_the_sweet_spot_and_the_curves(page):
    import racketopt as ro

    expected = ro.curve_for_config(ro.load_config(ROOT / "configs" / "min_peak.yaml")).sweet_spot
    assert float(_spot(page)) == pytest.approx(expected, abs=1e-4)  # shown to 4 significant digits
    assert page.locator("text=spectrum and modes").count() == 1  # the tabs of the views
    assert page.locator("canvas").count() >= 2


def test_moving_a_slider_changes_the_curve_and_the_sweet_spot(page):
    before = _spot(page)
    page.locator(".knob-k2 .noUi-handle").focus()
    for _ in range(40):
        page.keyboard.press("ArrowLeft")  # a softer strong joint
    _wait_change(page, lambda: _spot(page), before)
    after = _settle(page)
    k2 = float(page.locator(".entry-k2 input").input_value())
    assert k2 < 280000 and after != before
    import racketopt as ro

    cfg = ro.load_config(ROOT / "configs" / "min_peak.yaml")
    expected = ro.curve_for_config(cfg, cfg.params.replace(k2=k2)).sweet_spot
    assert float(after) == pytest.approx(expected, abs=1e-4)  # the page shows the library's answer


def test_an_invalid_value_shows_the_message_beside_the_knob(page):
    before = _settle(page)
    entry = page.locator(".entry-m2 input")
    _type(entry, "-1")
    note = _message(page, ".note-m2")
    assert "model.params.m2: must be positive" in note.inner_text()
    assert _spot(page) == before  # the last good views stay


def test_a_long_message_is_shown_whole_and_pushes_the_next_knob_down(page):
    """A message of several lines (a stiffness the exact solution cannot hold) overflowed its 18 px
    note onto the knob below: the note grows with its text, and the next slider moves down."""
    below = page.locator(".knob-k2").first
    top_before = below.bounding_box()["y"]
    entry = page.locator(".entry-k1 input")
    start = entry.input_value()
    _type(entry, "1e30")
    message = _message(page, ".note-k1")
    assert "simulation.integrator: exact" in message.inner_text()
    page.wait_for_timeout(300)
    box = message.bounding_box()
    assert box["height"] > 40                                                 # several lines, all of them
    assert below.bounding_box()["y"] >= box["y"] + box["height"] - 1          # below it, not under it
    assert below.bounding_box()["y"] > top_before
    _type(entry, start)                                                       # put the page back
    message.wait_for(state="detached", timeout=30_000)


def test_save_a_config_and_load_it_back(page, tmp_path):
    # a bare name goes to results/<config name>/ of the server's working folder (the repository):
    # the explorer saves nowhere outside it
    name = f"browser_saved_{os.getpid()}.yaml"
    target = ROOT / "results" / "min_peak" / name
    target.unlink(missing_ok=True)
    _type(page.locator(".entry-m2 input"), "0.15")
    path_box = page.locator(".save-path input")
    _type(path_box, name)
    page.get_by_role("button", name="save as config").click()
    deadline = time.time() + 30
    while time.time() < deadline and not target.exists():
        page.wait_for_timeout(100)
    assert target.exists()
    proc = subprocess.run([sys.executable, "-m", "racketopt", "validate", str(target)], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr
    import racketopt as ro

    assert ro.load_config(target).params.m2 == pytest.approx(0.15)
    target.unlink()


def test_screenshot_for_the_readme(page):
    """A picture of the page for people (docs/explorer.png is made from it by hand)."""
    out = Path(os.environ.get("RACKETOPT_SCREENSHOT", "")) if os.environ.get("RACKETOPT_SCREENSHOT") else None
    if out is None:
        pytest.skip("set RACKETOPT_SCREENSHOT=PATH to write a screenshot")
    page.screenshot(path=str(out), full_page=True)


def _number(page, label: str) -> tuple[float, float]:
    """(baseline, current) of a row of the key-numbers table."""
    cells = page.locator(f"tr:has(td:text-is('{label}')) td").all_inner_texts()
    return float(cells[1].replace(",", "")), float(cells[2].replace(",", ""))


def _beside_and_not_applied(page, box, note, label):
    """The message is inside the window as the page opens, right under its box, whose title says it is
    not applied (issue 22, item 13)."""
    where, size = note.bounding_box(), page.viewport_size
    assert 0 <= where["y"] and where["y"] + where["height"] <= size["height"]      # seen without scrolling
    box_where = box.bounding_box()
    assert abs(where["y"] - (box_where["y"] + box_where["height"])) < 60          # right under its box
    assert "not applied" in label.inner_text()


def test_lead_tape_changes_the_spec_sheet_as_the_parallel_axis_theorem_says(racket_page, tmp_path):
    import racketopt as ro
    from racketopt.config.customise import standard_positions

    page = racket_page
    base_sw, _ = _number(page, "swingweight")
    before = _spot(page)
    entry = page.locator(".entry-lead_g-12_oclock input")
    _type(entry, "5")
    _wait_change(page, lambda: _spot(page), before)
    cfg = ro.load_config(RACKET)
    x = standard_positions(cfg.racket)["12_oclock"].from_butt
    _, sw = _number(page, "swingweight")
    # shown at the bench's precision, 0.1 kg cm^2: both numbers are rounded to it
    assert sw == pytest.approx(base_sw + 5e-3 * (x - 0.10) ** 2 * 1e4, abs=0.1)
    assert _number(page, "lead added")[1] == pytest.approx(5.0)
    # a negative mass is a message beside the knob; the views stay
    settled = _settle(page)
    _type(entry, "-2")
    _message(page, ".note-lead_g-12_oclock")
    assert "must be 0 to 100 g" in page.locator(".note-lead_g-12_oclock .msg").inner_text()
    assert _spot(page) == settled
    _beside_and_not_applied(page, entry, page.locator(".note-lead_g-12_oclock .msg"),
                            page.locator(".entry-lead_g-12_oclock label"))
    assert entry.input_value() == "-2"                                   # the box keeps what was typed
    # saved (a bare name: results/<config name>/ of the server's working folder), the customised
    # racket validates and carries the lead
    name = f"browser_leaded_{os.getpid()}.yaml"
    target = ROOT / "results" / "babolat_pure_drive_2021" / name
    target.unlink(missing_ok=True)
    _type(page.locator(".save-path input"), name)
    page.get_by_role("button", name="save as config").click()
    deadline = time.time() + 30
    while time.time() < deadline and not target.exists():
        page.wait_for_timeout(100)
    proc = subprocess.run([sys.executable, "-m", "racketopt", "validate", str(target)], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    saved = ro.load_config(target)
    from racketopt.config.racket import mass_properties

    assert mass_properties(saved.params, saved.racket.geometry).mass == pytest.approx(0.318 + 0.005, rel=1e-9)
    target.unlink()


def test_a_bad_spec_sheet_value_shows_its_message_beside_the_box_without_scrolling(racket_page):
    """Issue 22, item 13: the one line stands next to the box that holds the bad value, inside the
    window as the page opens, and the box says it is not applied."""
    page = racket_page
    box = page.locator(".spec-swingweight_kgcm2 input")
    _type(box, "-5")
    note = _message(page, ".note-spec-swingweight_kgcm2")
    assert "racket.spec.swingweight_kgcm2" in note.inner_text()
    _beside_and_not_applied(page, box, note, page.locator(".spec-swingweight_kgcm2 label"))
    _type(box, "320")
    note.wait_for(state="detached", timeout=30_000)
    assert "not applied" not in page.locator(".spec-swingweight_kgcm2 label").inner_text()


FRAME = ROOT / "configs" / "frame_worst_vibration_pure_drive.yaml"


@pytest.fixture(scope="module")
def frame_page(browser):
    with contextlib.closing(_serve(FRAME)) as served:  # the server stops with the fixture
        yield from _open(browser, next(served))


def test_a_frame_config_s_page_renders_its_figures_and_follows_a_knob(frame_page):
    """The page arrives over Bokeh's websocket (``#spot`` is the document's text, rendered), draws the
    measures along the face and the handle's vibration, then the mode shapes when their tab is shown."""
    import racketopt as ro
    from racketopt.analysis.frame_study import frame_sweep

    sweep = frame_sweep(ro.load_config(FRAME))                  # the sweep command's 81 points
    expected = {name: (sweep.model.sheet.length - x) * 100 for name, (x, _v) in sweep.spots.items()}
    text = _spot(frame_page)
    for name, cm in expected.items():
        assert f"{name} {cm:.1f}" in text
    assert frame_page.locator("text=mode shapes").count() == 1
    assert frame_page.locator(".bk-Canvas").count() >= 4 or frame_page.locator("canvas").count() >= 4
    frame_page.get_by_text("mode shapes").click()
    frame_page.locator("text=bending frequencies, free frame").wait_for(timeout=30_000)
    frame_page.get_by_text("sweet spots and the handle").click()
    updates = lambda: frame_page.locator("#views-n").text_content()  # noqa: E731 - the page's update counter
    before = updates()
    entry = frame_page.locator(".entry-tension_lb input")
    _type(entry, "40")
    _wait_change(frame_page, updates, before, timeout=60.0)
    assert _number(frame_page, "string tension") == (55.0, 40.0)
    assert frame_page.locator(".note-tension_lb .msg").count() == 0


def test_a_bad_frame_spec_sheet_value_is_beside_its_box_which_says_it_is_not_applied(frame_page):
    """Issue 22, item 13 on the frame page: the spec sheet's box keeps the bad value and says it is not
    applied, its one line right under it and inside the window."""
    page = frame_page
    box = page.locator(".spec-mass_g input")
    good = box.input_value()
    _type(box, "-5")
    note = _message(page, ".note-spec-mass_g")
    assert "racket.spec.mass_g" in note.inner_text() and box.input_value() == "-5"
    _beside_and_not_applied(page, box, note, page.locator(".spec-mass_g label"))
    _type(box, good)
    note.wait_for(state="detached", timeout=60_000)        # (a CSS query of the document misses Bokeh's shadow DOM)
    assert "not applied" not in page.locator(".spec-mass_g label").inner_text()
