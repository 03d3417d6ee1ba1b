"""The frame explorer's page without a browser: a knob is one computation, its message stands beside it,
and the page's columns are the session's numbers."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("bokeh")
from bokeh.document import Document  # noqa: E402

from racketopt.app import FrameExplorerSession  # noqa: E402
from racketopt.app.frame_page import CURVES_TAB, MODES_TAB, FramePage  # noqa: E402
from racketopt.app.frame_session import FRAME_KNOBS  # noqa: E402

SMALL = {"model.frame.elements": 16, "model.frame.bending_modes": 4, "model.frame.window_ms": 20,
         "model.frame.samples": 100}


@pytest.fixture()
def page(frame_config):
    session = FrameExplorerSession(frame_config(SMALL))
    calls = []
    views = session.views
    session.views = lambda cfg: calls.append(cfg) or views(cfg)
    page = FramePage(session, Document())
    page.calls = calls
    return page


def _move(page, name: str, value):
    slider = page.sliders[name]
    slider.value = value
    slider.set_from_json("value_throttled", value)       # as the server applies the browser's patch
    page._apply_pending()


def test_a_knob_computes_once_and_the_page_shows_the_session_s_numbers(page):
    _move(page, "tension_lb", 48.5)
    assert len(page.calls) == 1 and not page._pending
    assert page.session.current.racket.spec.tension_lb == 48.5
    assert page.entries["tension_lb"].box.value == "48.5"
    v, data = page.session.current_views, page.tab_sources[CURVES_TAB].data
    n = v.from_tip_cm.size
    assert np.array_equal(data["axis"][:n], v.from_tip_cm) and np.isnan(data["axis"][n:]).all()
    assert np.array_equal(data["shock"][:n], v.shock / 1e3)
    assert data["vibration_spot"][0] == v.spots["vibration"][0]
    assert f"vibration {v.spots['vibration'][0]:.1f}" in page.sweet_text.text
    page.tabs.active = MODES_TAB                           # a hidden tab gets its data when shown
    modes = page.tab_sources[MODES_TAB].data
    assert np.array_equal(modes["free0"], v.free_shapes[0])


def test_a_bad_value_is_its_message_beside_the_knob_and_nothing_moves(page):
    before = page.sweet_text.text
    entry, note = page.entries["v0"].box, page.entries["v0"].note
    entry.value = "500"
    page._apply_pending()
    assert "model.params.v0" in note.text and "1 to 80 m/s" in note.text
    assert page.sweet_text.text == before and page.session.current is page.session.baseline
    ra, ra_note = page.entries["ra"].box, page.entries["ra"].note
    ra.value = "abc"
    page._apply_pending()
    assert "racket.spec.ra" in ra_note.text and page.session.current is page.session.baseline


@pytest.mark.parametrize("name, value", [("mass_g", "-5"), ("balance_cm", "330"), ("tension_lb", "500")])
def test_a_bad_entry_stays_in_its_box_which_says_it_is_not_applied(page, name, value):
    """Issue 22, item 13 on the frame page: the box keeps the bad value and its title says it is not applied,
    the message beside it; another knob's move leaves that box alone; a good value clears both."""
    entry, before = page.entries[name], page.sweet_text.text
    label, good = entry.box.title, entry.box.value
    entry.box.value = value
    page._apply_pending()
    assert FRAME_KNOBS[name][0] in entry.note.text and "class='msg'" in entry.note.text
    assert "not applied" in entry.box.title and entry.box.value == value
    assert page.sweet_text.text == before and page.session.current is page.session.baseline
    _move(page, "v0", 30.0)                                  # another knob: the page's update keeps the bad text
    assert entry.box.value == value and "not applied" in entry.box.title
    entry.box.value = good
    page._apply_pending()
    assert entry.note.text == "" and entry.box.title == label


def test_the_tension_slider_spans_the_config_s_stringing_range(page):
    from racketopt.config.unit_slips import TENSION_RANGE_LB

    slider = page.sliders["tension_lb"]
    assert (slider.start, slider.end) == TENSION_RANGE_LB == (30.0, 90.0)


def test_a_knob_draws_the_first_pass_then_its_refined_sweet_spots(page):
    _move(page, "v0", 30.0)
    assert "refining" in page.sweet_text.text and not page.session.current_views.exact
    page._refine(page._updates)                               # what the page's word (or its fallback) calls
    v = page.session.current_views
    assert v.exact and "refining" not in page.sweet_text.text
    assert page.tab_sources[CURVES_TAB].data["vibration_spot"][0] == v.spots["vibration"][0]


def _callbacks(page, kind):
    from bokeh.server.callbacks import NextTickCallback, TimeoutCallback

    return [c for c in page.doc.session_callbacks if isinstance(c, {"tick": NextTickCallback,
                                                                    "timeout": TimeoutCallback}[kind])]


def test_the_refinement_waits_for_the_browser_to_have_painted_the_first_pass(page):
    """Its CasADi threads would take the cores from the browser drawing the first pass (v0's p90 309 -> 182 ms,
    benchmarks/README.md): it runs once the page says it has painted that update, or after the fallback."""
    from racketopt.app.frame_page import REFINE_FALLBACK_MS
    from racketopt.app.page import PAGE_TEMPLATE

    _move(page, "v0", 30.0)
    ticks = set(_callbacks(page, "tick"))                   # the slider's own
    (fallback,) = _callbacks(page, "timeout")
    assert fallback.timeout == REFINE_FALLBACK_MS and not page.session.current_views.exact
    page.painted.text = str(page._updates)                  # what the page's CustomJS writes after two frames
    (now,) = [c for c in _callbacks(page, "tick") if c not in ticks]
    now.callback()
    assert page.session.current_views.exact and "refining" not in page.sweet_text.text
    text = page.sweet_text.text
    fallback.callback()                                     # the fallback finds nothing left to do
    assert page.sweet_text.text == text
    js = page.sweet_text.js_property_callbacks["change:text"][0]
    assert js.args["painted"] is page.painted and "views-n" in js.code and "requestAnimationFrame" in js.code
    from bokeh.embed import file_html
    from bokeh.resources import CDN

    html = file_html(page.doc, CDN, template=PAGE_TEMPLATE)   # the page as the template lays it out
    assert f'data-root-id="{page.painted.id}"' in html          # embedded, so the browser has it to write


def test_a_late_word_or_timer_of_an_earlier_update_refines_nothing(page):
    """A move's report or fallback arriving after the next move's first pass leaves that pass for its own."""
    _move(page, "v0", 30.0)
    (first_fallback,) = _callbacks(page, "timeout")
    first = str(page._updates)
    _move(page, "v0", 31.0)
    assert first_fallback not in _callbacks(page, "timeout")   # dropped when the next move scheduled its own
    ticks = set(_callbacks(page, "tick"))
    page.painted.text = first                                # the first move's paint, reported late
    assert set(_callbacks(page, "tick")) == ticks
    first_fallback.callback()                                # had it fired anyway
    assert not page.session.current_views.exact and "refining" in page.sweet_text.text
    page.painted.text = str(page._updates)
    (now,) = [c for c in _callbacks(page, "tick") if c not in ticks]
    now.callback()
    assert page.session.current_views.exact


def test_the_entries_and_the_table_read_as_the_bench_does():
    """Issue 22, items 12 and 14 on the frame page: a typed entry at the bench's resolution (17.3 cm, not
    17.3392), RA to a tenth, and the tension in kg beside lb (1 lb = 0.45359237 kg)."""
    from racketopt.app.frame_page import _entry_text
    from racketopt.app.page import _numbers_html

    assert _entry_text("point_cm", 17.3392) == "17.3" and _entry_text("tension_lb", 40) == "40.0"
    assert _entry_text("v0", 25) == "25.00"
    html = _numbers_html([("RA (simulated test)", 71.0, 70.43, "rating"),
                          ("string tension, in kg", 55 * 0.45359237, 40 * 0.45359237, "kg")])
    assert ">71.0<" in html and ">70.4<" in html and ">24.9<" in html and ">18.1<" in html


def test_the_hand_knob_names_the_frames_as_spec_and_modes_do(page):
    """It read "the racket in the hand (held) or hanging free" (issue 22, item 10: one vocabulary)."""
    from bokeh.models import Select

    from racketopt.units import FREQUENCY_NAMES

    (hand,) = [m for root in page.doc.roots for m in root.select({"type": Select}) if m.name == "hand"]
    assert FREQUENCY_NAMES["hand"] in hand.title and FREQUENCY_NAMES["free"] in hand.title

