"""The explorer's page without a browser: one computation per move, one data source per tab."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("bokeh")
from bokeh.document import Document  # noqa: E402
from bokeh.models import Range1d  # noqa: E402

from racketopt.app import ExplorerSession  # noqa: E402
from racketopt.app.page import RANGE_FILL, ExplorerPage, steady_range  # noqa: E402
from racketopt.app.sources import SHOCK_TAB, SPECTRUM_TAB, SPOT_TAB, padded  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture()
def page():
    session = ExplorerSession.from_path(ROOT / "configs" / "paper_baseline.yaml")
    calls = []
    views = session.views

    def counted(cfg):
        calls.append(cfg)
        return views(cfg)

    session.views = counted
    page = ExplorerPage(session, Document())
    page.calls = calls
    return page


def _move(page, name: str, value: float):
    """What a slider release does: the browser's value_throttled arrives, Bokeh's next tick updates."""
    slider = page.sliders[name]
    slider.value = value
    slider.set_from_json("value_throttled", value)  # as the server applies the browser's patch
    assert page._scheduled  # the update waits for the next tick
    page._apply_pending()


def test_a_slider_move_computes_the_views_once(page):
    k1 = page.session.current.params.k1
    _move(page, "k1", k1 * 1.02)
    # the page moves the typed entry to the new value; that must not compute the design again
    assert len(page.calls) == 1 and not page._scheduled and not page._pending
    assert page.session.current.params.k1 == k1 * 1.02  # the slider's value, not the entry's 6-digit text
    assert page.entries["k1"].box.value == f"{k1 * 1.02:.6g}"


def test_only_the_shown_tab_gets_new_data_and_a_hidden_one_gets_it_when_shown(page):
    before = {tab: dict(source.data) for tab, source in enumerate(page.tab_sources)}
    _move(page, "k2", page.session.current.params.k2 * 0.9)
    spot = page.tab_sources[SPOT_TAB].data
    v = page.session.current_views
    assert np.array_equal(spot["ptp"][:v.p.size], v.peak_to_peak / 1e3)
    assert spot["spot_axis"][0] == v.spot_on_axis and np.isnan(spot["spot_axis"][1:]).all()
    for tab in (SPECTRUM_TAB, SHOCK_TAB):  # hidden: unchanged until shown
        assert np.array_equal(page.tab_sources[tab].data["axis" if tab == SHOCK_TAB else "f"],
                              before[tab]["axis" if tab == SHOCK_TAB else "f"], equal_nan=True)
    page.tabs.active = SPECTRUM_TAB
    spectrum = page.tab_sources[SPECTRUM_TAB].data
    assert np.array_equal(spectrum["a"][:v.amplitude.size], v.amplitude / 1e3)
    assert np.allclose(spectrum["mode_f"][:3], v.mode_hz[:3])


def test_padded_columns_share_one_length_and_keep_their_values():
    data = padded({"curve": np.arange(3.0), "spot": [7.0], "none": []})
    assert {k: v.size for k, v in data.items()} == {"curve": 3, "spot": 3, "none": 3}
    assert data["curve"].tolist() == [0.0, 1.0, 2.0] and data["spot"][0] == 7.0
    assert np.isnan(data["spot"][1:]).all() and np.isnan(data["none"]).all()


def test_a_steady_range_moves_only_when_the_data_leave_it_or_shrink_in_it():
    r = Range1d()
    steady_range(r, [1.0, 3.0], [np.nan, 2.0])
    assert (r.start, r.end) == pytest.approx((0.9, 3.1))  # the data with a 5 % margin; nan ignored
    steady_range(r, [1.2, 2.9])  # inside and filling most of it: the axes hold still
    assert (r.start, r.end) == pytest.approx((0.9, 3.1))
    steady_range(r, [1.0, 3.5])  # out at the top: fitted again
    assert (r.start, r.end) == pytest.approx((0.875, 3.625)) and r.reset_end == r.end
    steady_range(r, [2.0, 2.0 + RANGE_FILL * 2.75 * 0.9])  # less than RANGE_FILL of the range: shrinks
    assert r.end - r.start < 2.0
    steady_range(r, [np.nan])  # nothing finite: left alone
    assert r.end - r.start < 2.0
    fresh = Range1d()  # holds (0, 1) before its first fit: fitted even to data inside it
    steady_range(fresh, [0.2, 0.9])
    assert (fresh.start, fresh.end) == pytest.approx((0.165, 0.935))


def test_the_curve_and_alpha_axes_cover_current_and_baseline_after_a_move(page):
    _move(page, "k1", page.session.current.params.k1 * 0.5)
    cur, base = page.session.current_views, page.session.baseline_views
    for axis_range, values in ((page.steady[1][0], np.r_[cur.peak_to_peak, base.peak_to_peak] / 1e3),
                               (page.steady[3][0], cur.alpha / 1e3), (page.steady[0][0], cur.axis)):
        assert axis_range.start <= values.min() and values.max() <= axis_range.end


def test_a_bad_spec_sheet_entry_says_so_beside_its_box_and_is_not_applied():
    """Issue 22, item 13: the message of an invalid spec-sheet value stands beside the box that holds
    it (not at the end of the column), the box's title says it is not applied, and the views keep the
    last good sheet; a good value clears both."""
    session = ExplorerSession.from_path(ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml")
    page = ExplorerPage(session, Document())
    entry = page.entries["racket.spec.swingweight_kgcm2"]
    box, note, label = entry.box, entry.note, entry.title
    before = session.current_views.sweet_spot
    box.value = "-5"
    page._apply_pending()
    assert "racket.spec.swingweight_kgcm2" in note.text and "class='msg'" in note.text
    assert "not applied" in box.title and page.message.text == ""
    assert session.current_views.sweet_spot == before
    box.value = "325"
    page._apply_pending()
    assert note.text == "" and box.title == label


@pytest.fixture()
def racket_page():
    """The lumped page of the catalogue frame (the file says kind: frame), with its lead and tension knobs."""
    from racketopt.config import load

    cfg = load(ROOT / "configs" / "rackets" / "babolat_pure_drive_2021.yaml").with_changes({"model.kind": "lumped"})
    return ExplorerPage(ExplorerSession(cfg), Document())


@pytest.mark.parametrize("name, value, text", [("lead_g.12_oclock", "-5", "must be 0 to 100 g"),
                                               ("string_tension_lb", "500", "must be 30 to 90 lb"),
                                               ("c", "-5", "model.params.c: must not be negative")])
def test_a_bad_knob_entry_stays_in_its_box_which_says_it_is_not_applied(racket_page, name, value, text):
    """Issue 22, item 13 on the lumped page's typed entries: the bad value stays in the box, whose title
    says it is not applied, its message beside it; another knob's move leaves that box alone; a good
    value clears both."""
    page = racket_page
    entry, slider = page.entries[name], page.sliders[name]
    before, good = page.session.current_views.sweet_spot, slider.value
    entry.box.value = value
    page._apply_pending()
    assert text in entry.note.text and "class='msg'" in entry.note.text and page.message.text == ""
    assert entry.box.title == "not applied" and entry.box.value == value
    assert slider.value == good and page.session.current_views.sweet_spot == before
    page.entries["lead_g.handle"].box.value = "3"     # another knob: the page's update keeps the bad text
    page._apply_pending()
    assert entry.box.value == value and entry.box.title == "not applied"
    entry.box.value = f"{good:g}"
    page._apply_pending()
    assert entry.note.text == "" and entry.box.title == "\u00a0"


def test_the_tension_knob_spans_the_config_s_stringing_range(racket_page):
    """Issue 22, item 13: the explorer took 10 to 100 lb (its slider 30 to 75) where a config takes 30 to 90."""
    from racketopt.config.unit_slips import TENSION_RANGE_LB

    slider = racket_page.sliders["string_tension_lb"]
    assert (slider.start, slider.end) == TENSION_RANGE_LB == (30.0, 90.0)
    assert racket_page.session.set_custom("string_tension_lb", 20)[0] is False
    assert racket_page.session.set_custom("string_tension_lb", 85) == (True, "")


def test_back_to_the_baseline_clears_every_mark_and_puts_the_baseline_in_every_box(racket_page):
    page = racket_page
    sheet, lead = page.entries["racket.spec.mass_g"], page.entries["lead_g.handle"]
    baseline = sheet.box.value
    sheet.box.value = "330"
    lead.box.value = "-1"
    page._apply_pending()
    assert page.session.current.racket.spec.mass_g == 330 and lead.box.title == "not applied"
    page._reset()
    assert sheet.box.value == baseline and lead.box.value == "0" and lead.note.text == ""
    assert lead.box.title == "\u00a0"


def test_the_solve_note_reads_at_the_bench_s_resolution_with_its_unit():
    """Issue 22, item 14: the explorer's solve note said 9641.8 (five significant figures, no unit)."""
    from racketopt.app.page import solve_note
    from racketopt.config import load
    from racketopt.optimize.solver import SolveResult
    from racketopt.optimize.verification import Verified

    cfg = load(ROOT / "configs" / "wide_sweetspot.yaml")
    result = SolveResult("optimal", "", cfg, cfg.params, cfg.params, Verified(11956.7, [], None, [], True),
                         Verified(9641.8, [], None, [], True), [], 0.0, 0, 0.0)
    assert solve_note(result) == "optimal: objective 9,642 rad/s² (baseline 11,957 rad/s²)"
    failed = SolveResult("failed", "", cfg, cfg.params, cfg.params, None, None, [], 0.0, 0, 0.0)
    assert solve_note(failed) == "failed: objective – (baseline –)"


def test_a_loaded_optimum_clears_a_refused_box(racket_page, monkeypatch):
    """After a solve's optimum was loaded, a box still showing a refused value (and "not applied") contradicted
    its slider and the views: the loaded design is what every box shows, as after a reset."""
    from types import SimpleNamespace

    import racketopt.app.page as page_module

    page = racket_page
    entry = page.entries["string_tension_lb"]
    entry.box.value = "500"
    page._apply_pending()
    assert entry.box.title == "not applied"
    monkeypatch.setattr(page_module, "solve_note", lambda _result: "optimal")
    page.solve_button, page.solve_note = SimpleNamespace(disabled=True), SimpleNamespace(text="")  # (no design here)
    page._solved(SimpleNamespace(values={"string_tension_lb": 60.0}), "")
    assert page.session.custom["string_tension_lb"] == 60.0
    assert entry.box.title != "not applied" and entry.note.text == "" and float(entry.box.value) == 60.0
