"""The explorer's page of a frame config: Bokeh widgets and figures over a :class:`FrameExplorerSession`.

Every knob goes to the session, which validates it as the config's value and computes the views;
this module only moves the session's numbers into the page's data sources (nothing here
computes physics). The layout, the one-message updates and the steady axes are the lumped
page's (:mod:`.page`).
"""

from __future__ import annotations

import numpy as np
from bokeh.layouts import column, row
from bokeh.models import Button, ColumnDataSource, CustomJS, Div, Range1d, Select, Slider, TabPanel, Tabs, TapTool
from bokeh.plotting import figure

from ..analysis.frame_outputs import LABELS
from ..config.frame_section import HANDS
from ..units import FREQUENCY_NAMES, bench_value
from .frame_session import FRAME_KNOBS, FRAME_RANGES, FrameExplorerSession, FrameViews
from .page import (BASELINE, CURRENT, NOTE, PAGE_TEMPLATE, Entry, _numbers_html, knob_entry, message_html, spec_entry,
                   steady_range)
from .sources import padded

#: The tabs of views, in the order the page shows them.
CURVES_TAB, MODES_TAB = 0, 1
#: How long a first pass waits for the browser to say it has painted it before its refinement runs anyway [ms]
#: (a tab in the background paints nothing and never says so).
REFINE_FALLBACK_MS = 1000
#: The page's word that it has painted an update: two animation frames after the sweet-spot line changed,
#: the update's number (its hidden ``views-n``) into the hidden ``painted`` Div, which the server hears.
PAINTED_JS = """
const n = cb_obj.text.match(/id='views-n' hidden>(\\d+)</);
requestAnimationFrame(() => requestAnimationFrame(() => { painted.text = n ? n[1] : ""; }));
"""
#: Colours of the three measures and of the modes.
MEASURE_COLORS = {"vibration": "#d62728", "shock": "#9467bd", "power": "#2ca02c"}
MODE_COLORS = ("#1f77b4", "#ff7f0e", "#2ca02c")


def curves_tab(v: FrameViews) -> dict:
    """Columns of the curves tab: the measures along the face [cm from the tip], their sweet spots,
    the node, the centre of percussion and the chosen point (a table of a few dozen rows: the time
    history has a source of its own, :func:`history_tab`)."""
    cols = {"axis": v.from_tip_cm, "vibration": v.vibration, "shock": v.shock / 1e3, "power": v.e_apparent,
            "node": [v.node_cm], "cop": [v.percussion_cm], "point": [v.point_cm]}
    for name, (cm, value) in v.spots.items():
        cols[f"{name}_spot"] = [cm]
        cols[f"{name}_y"] = [value / 1e3 if name == "shock" else value]
    return padded(cols)


def history_tab(v: FrameViews) -> dict:
    """The handle's vibration at the chosen point: time [ms], velocity [m/s]."""
    return {"t": np.asarray(v.t_ms, dtype=float), "handle": np.asarray(v.handle_vibration, dtype=float)}


def modes_tab(v: FrameViews) -> dict:
    """Columns of the modes tab: the free and hand-held shapes along the frame and their nodes [cm from the tip]."""
    cols = {"x": v.shape_cm}
    for i in range(3):
        cols[f"free{i}"] = v.free_shapes[i] if i < len(v.free_shapes) else np.zeros_like(v.shape_cm)
        held = v.held_shapes
        cols[f"held{i}"] = held[i] if held is not None and i < len(held) else np.full_like(v.shape_cm, np.nan)
    free_nodes = np.concatenate(v.free_nodes) if v.free_nodes else np.array([])
    held_nodes = np.concatenate(v.held_nodes) if v.held_nodes else np.array([])
    cols.update(free_nodes=free_nodes, free_zero=np.zeros_like(free_nodes), held_nodes=held_nodes,
                held_zero=np.zeros_like(held_nodes))
    return padded(cols)


def _frequencies_html(v: FrameViews) -> str:
    free = ", ".join(f"{f:.1f}" for f in v.free_hz)
    text = f"bending frequencies, free frame: {free} Hz"
    if v.held_hz is not None:
        text += "; hand-held: " + ", ".join(f"{f:.1f}" for f in v.held_hz) + " Hz"
    else:
        text += " (a free racket: no hand-held modes)"
    return f"<p style='font-size:90%'>{text}. Nodes marked on the axis (circles free, crosses hand-held).</p>"


class FramePage:
    """The widgets, figures and callbacks of one browser session on a frame config."""

    def __init__(self, session: FrameExplorerSession, doc):
        self.session, self.doc = session, doc
        session.progressive = True       # a knob draws the sweep's first pass at once, then its refined spots
        self.tab_sources = [ColumnDataSource(curves_tab(session.current_views), name="curve_views"),
                            ColumnDataSource(modes_tab(session.current_views), name="mode_views")]
        self.base_curves = ColumnDataSource(curves_tab(session.baseline_views))
        self.history = ColumnDataSource(history_tab(session.current_views), name="history_views")
        self._stale: set[int] = set()
        self._updates = 0
        self.sweet_text = Div(text=self._spot_text(session.current_views), name="sweet_spot",
                              css_classes=["sweet-spot"], width=760, height=24, disable_math=True)
        self.numbers = Div(text=_numbers_html(session.number_rows(), session.number_caveats()), name="numbers",
                           width=640, height=560, disable_math=True)
        self.frequencies = Div(text=_frequencies_html(session.current_views), width=640, disable_math=True)
        self.message = Div(text="", name="message", styles={"color": "#b00020"})
        # The browser says when it has painted an update (two animation frames after its last change, the
        # sweet-spot line, arrived): the first pass's refinement waits for that, so that its CasADi threads
        # do not take the cores from the browser while it draws the four figures (benchmarks/README.md)
        # (it reports the update's number, the sweet-spot line's hidden views-n, so that a late report of an
        # earlier update refines nothing)
        self.painted = Div(text="", visible=False, name="painted", tags=["left"])
        self.painted.on_change("text", lambda _a, _o, new: self._painted(new))
        self.sweet_text.js_on_change("text", CustomJS(args={"painted": self.painted}, code=PAINTED_JS))
        self._fallback = None                # the pending fallback's callback
        self._refined = -1                   # the update whose first pass the refinement last took up
        #: Knob name -> its slider.
        self.sliders: dict[str, Slider] = {}
        #: Knob name -> its typed entry (the sliders' and the spec sheet's).
        self.entries: dict[str, Entry] = {}
        self._pending: dict[str, object] = {}
        self._scheduled = False
        self._refreshing = False
        for root in self._layout():
            self.doc.add_root(root)
        self.doc.template = PAGE_TEMPLATE

    # ------------------------------------------------------------------ layout

    def _spot_text(self, v: FrameViews) -> str:
        spots = ", ".join(f"{name} {bench_value(cm, 'cm')}" for name, (cm, _v) in v.spots.items())
        state = "" if v.exact else " (refining to the 81-point sweep's)"
        return (f"<b>sweet spots (cm from the tip): <span id='spot'>{spots}</span></b>{state}; node of mode 1 "
                f"{bench_value(v.node_cm, 'cm')} (views in <span id='views-ms'>{v.compute_ms:.1f}</span> ms)"
                f"<span id='views-n' hidden>{self._updates}</span>"
                f"<span id='views-exact' hidden>{int(v.exact)}</span>")

    def _numeric_knob(self, name: str, label: str, lo: float, hi: float, step: float, value: float):
        """A slider with a typed entry and a message line."""
        lo, hi = min(lo, value), max(hi, value)
        slider = Slider(start=lo, end=hi, value=value, step=step, title=label, format="0[.]0", width=330,
                        name=f"slider_{name}", css_classes=[f"knob-{name}"])
        slider.on_change("value_throttled", lambda _a, _o, new, n=name: self._set(n, new))
        entry = knob_entry(name, _entry_text(name, value), lambda new, n=name: self._set(n, new))
        self.sliders[name], self.entries[name] = slider, entry
        return column(row(slider, entry.box), entry.note)

    def _layout(self):
        knobs = self.session.knobs()
        top, bottom = self.session.face_cm()
        items = [Div(text="<h3>Impact</h3><p>a ball at v0 on the stationary racket</p>"),
                 self._numeric_knob("point_cm", "impact point [cm from the tip]", round(top, 1), round(bottom, 1),
                                    0.1, self.session.point_cm)]
        lo, hi = FRAME_RANGES["v0"]
        items.append(self._numeric_knob("v0", FRAME_KNOBS["v0"][1], lo, hi, 0.5, float(knobs["v0"])))
        hand = Select(title=f"{FREQUENCY_NAMES['hand']} (held) or {FREQUENCY_NAMES['free']} (free)",
                      value=knobs["hand"], options=list(HANDS), name="hand",
                      css_classes=["select-hand"])
        self.hand, self.hand_note = hand, Div(text="", styles=NOTE, width=330, css_classes=["note-hand"])
        hand.on_change("value", lambda _a, _o, new: self._set("hand", new))
        items += [column(hand, self.hand_note), Div(text="<h3>Stringing</h3>")]
        lo, hi = FRAME_RANGES["tension_lb"]
        items.append(self._numeric_knob("tension_lb", FRAME_KNOBS["tension_lb"][1], lo, hi, 0.5,
                                        float(knobs["tension_lb"])))
        items.append(Div(text="<h3>Spec sheet</h3><p>the frame is fitted to these (docs/frame.md)</p>"))
        for name in ("mass_g", "balance_cm", "swingweight_kgcm2", "ra", "frequency_hz"):
            if name in knobs:
                entry = spec_entry(name, FRAME_KNOBS[name][1], f"{knobs[name]:g}", lambda new, n=name: self._set(n, new))
                self.entries[name] = entry
                items.append(column(entry.box, entry.note))     # its message beside it
        reset = Button(label="back to the baseline", name="reset")
        reset.on_click(self._reset)
        items += [reset, self.message]
        for item in items:  # each knob a root of its own (see page.py)
            item.tags = [*item.tags, "left"]
        return (*items, self.painted, self.sweet_text, column(self._figures(), name="views"), self.numbers)

    def _measure_figure(self, name: str, x_range, marks: tuple[str, str]):
        """One measure along the face: the baseline (dashed), the current curve, its sweet spot, a reference line."""
        src = self.tab_sources[CURVES_TAB]
        ylabel = "initial shock at the hand [10³ m/s²]" if name == "shock" else LABELS[name].replace("^2", "²")
        fig = figure(height=210, width=640, x_range=x_range, y_range=Range1d(), x_axis_label="impact point [cm from the tip]",
                     y_axis_label=ylabel, tools="tap,pan,wheel_zoom,reset", name=f"{name}_figure",
                     title={"vibration": "Handle vibration (RMS of the bending velocity at the hand)",
                            "shock": "Initial shock at the hand (peak rigid-body acceleration during contact)",
                            "power": "Power: apparent COR e_A (stationary racket)"}[name])
        color = MEASURE_COLORS[name]
        fig.line("axis", name, source=self.base_curves, color=BASELINE, line_dash="dashed", line_width=2,
                 legend_label="baseline")
        fig.line("axis", name, source=src, color=color, line_width=2, legend_label="current")
        points = fig.scatter("axis", name, source=src, size=5, color=color, alpha=0.4)
        fig.scatter(f"{name}_spot", f"{name}_y", source=src, size=12, marker="diamond", color="black",
                    legend_label=f"{name} sweet spot")
        column_name, label = marks
        fig.vspan(x=column_name, source=src, line_color="#555555", line_dash="dashed", legend_label=label)
        fig.vspan(x="point", source=src, line_color="#1f77b4", line_dash="dotted", line_width=2)
        # one row where the curve is not: above the V of vibration and shock, below the arch of e_A
        fig.legend.location = "bottom_center" if name == "power" else "top_center"
        fig.legend.orientation = "horizontal"
        fig.legend.label_text_font_size = "8pt"
        fig.legend.background_fill_alpha = 0.7
        fig.legend.padding = fig.legend.spacing = 2
        tap = fig.select_one(TapTool)
        tap.renderers = [points]
        self._steady.append((fig.y_range, (name,), (name,)))
        return fig

    def _figures(self):
        x_range = Range1d()
        self._steady = [(x_range, ("axis",), ("axis",))]
        curves = [self._measure_figure("vibration", x_range, ("node", "node of mode 1")),
                  self._measure_figure("shock", x_range, ("cop", "centre of percussion (hand)")),
                  self._measure_figure("power", x_range, ("node", "node of mode 1"))]
        self.tab_sources[CURVES_TAB].selected.on_change("indices", self._tapped)
        history = figure(height=220, width=640, title="Handle vibration at the chosen point (bending velocity at the "
                         "hand)", x_axis_label="time after first touch [ms]", y_axis_label="velocity [m/s]",
                         x_range=Range1d(), y_range=Range1d(), name="history_figure")
        history.line("t", "handle", source=self.history, color=CURRENT)
        self._history_ranges = (history.x_range, history.y_range)
        self._fit_ranges()
        shapes = figure(height=320, width=640, title="Mode shapes along the frame (solid: free; dashed: hand-held)",
                        x_axis_label="position [cm from the tip]", y_axis_label="displacement (normalised) [-]",
                        name="modes_figure")
        src = self.tab_sources[MODES_TAB]
        for i, color in enumerate(MODE_COLORS):
            shapes.line("x", f"free{i}", source=src, color=color, line_width=2, legend_label=f"mode {i + 1}")
            shapes.line("x", f"held{i}", source=src, color=color, line_dash="dashed", line_width=2)
        shapes.scatter("free_nodes", "free_zero", source=src, size=8, color="black", fill_color="white")
        shapes.scatter("held_nodes", "held_zero", source=src, size=9, marker="x", color="black")
        shapes.add_layout(shapes.legend[0], "right")
        self.tabs = Tabs(tabs=[TabPanel(child=column(*curves, history), title="sweet spots and the handle"),
                               TabPanel(child=column(shapes, self.frequencies), title="mode shapes")])
        self.tabs.on_change("active", lambda _a, _o, new: self._tab_shown(new))
        return self.tabs

    # ------------------------------------------------------------------ callbacks

    def _set(self, name: str, value):
        """Record a knob's new value; one computation applies the latest values of the moved knobs."""
        if self._refreshing:
            return
        self._pending[name] = value
        if not self._scheduled:
            self._scheduled = True
            self.doc.add_next_tick_callback(self._apply_pending)

    def _apply_pending(self):
        self._scheduled = False
        pending, self._pending = self._pending, {}
        changed = False
        for name, value in pending.items():
            if name == "point_cm":
                ok, message = self.session.choose_point(value)
            else:
                ok, message = self.session.set_knob(name, value)
            if name in self.entries:
                self.entries[name].report(ok, message)
            else:
                self.hand_note.text = message_html(ok, message)
            changed = changed or ok
        if changed:
            self.refresh()
            self._refine_later()

    def _refine_later(self):
        """Refine this update's first pass once the browser has painted it (:meth:`_painted`), or after
        :data:`REFINE_FALLBACK_MS` without word from it (the fallback of an earlier update is dropped)."""
        if self._fallback is not None:
            try:
                self.doc.remove_timeout_callback(self._fallback)
            except ValueError:                                  # it has run
                pass
            self._fallback = None
        if not self.session.current_views.exact:
            update = self._updates
            self._fallback = self.doc.add_timeout_callback(lambda: self._refine(update), REFINE_FALLBACK_MS)

    def _painted(self, reported: str):
        """The browser has painted update ``reported``: if it is the current first pass, it is refined now."""
        if reported == str(self._updates) and not self.session.current_views.exact:
            update = self._updates
            self.doc.add_next_tick_callback(lambda: self._refine(update))

    def _refine(self, update: int):
        """The sweep's remaining passes of update ``update``'s first pass, once: not for an earlier update, nor
        while a newer knob move is on its way (its own refinement follows), nor a second time (the browser's
        word and the fallback both call it, and a refinement that failed is not tried again)."""
        if self._pending or self._scheduled or update != self._updates or update == self._refined:
            return
        self._refined = update
        if self.session.refine():
            self.refresh()

    def _tapped(self, _attr, _old, new):
        if new:
            self._set("point_cm", float(self.tab_sources[CURVES_TAB].data["axis"][new[0]]))

    def _fit_ranges(self):
        current, base = self.tab_sources[CURVES_TAB].data, self.base_curves.data
        for axis_range, names, base_names in self._steady:
            steady_range(axis_range, *(current[n] for n in names), *(base[n] for n in base_names))
        for axis_range, name in zip(self._history_ranges, ("t", "handle")):
            steady_range(axis_range, self.history.data[name])

    def _tab_data(self, tab: int) -> dict:
        v = self.session.current_views
        return curves_tab(v) if tab == CURVES_TAB else modes_tab(v)

    def _tab_shown(self, tab: int):
        if tab in self._stale:
            self._stale.discard(tab)
            self.tab_sources[tab].data = self._tab_data(tab)
            if tab == CURVES_TAB:
                self.history.data = history_tab(self.session.current_views)
                self._fit_ranges()

    def _reset(self):
        self.session.reset()
        for entry in self.entries.values():
            entry.report(True)
        self.hand_note.text = ""
        self.refresh()
        self._refine_later()

    def refresh(self):
        """Move the session's current views into the page, as one message (see :meth:`.page.ExplorerPage.refresh`)."""
        self._refreshing = True
        self.doc.hold("combine")
        try:
            self._refresh()
        finally:
            self.doc.unhold()
            self._refreshing = False

    def _refresh(self):
        v = self.session.current_views
        active = self.tabs.active
        self.tab_sources[active].data = self._tab_data(active)
        if active == CURVES_TAB:
            history = self.history.data
            if not (np.array_equal(history["t"], v.t_ms) and np.array_equal(history["handle"], v.handle_vibration)):
                self.history.data = history_tab(v)      # (a refinement leaves the point's impact as it was)
            self._fit_ranges()
        self._stale = {tab for tab in range(len(self.tab_sources)) if tab != active}
        self.numbers.text = _numbers_html(self.session.number_rows(), self.session.number_caveats())
        text = _frequencies_html(v)
        if self.frequencies.text != text:
            self.frequencies.text = text
        values = {**self.session.knobs(), "point_cm": v.point_cm}
        for name, slider in self.sliders.items():
            value = values[name]
            if value < slider.start or value > slider.end:
                slider.start, slider.end = min(slider.start, value), max(slider.end, value)
            if slider.value != value:
                slider.value = value
        for name, entry in self.entries.items():
            entry.show(_entry_text(name, values[name]) if name in self.sliders else f"{values[name]:g}")
        if self.hand.value != values["hand"]:
            self.hand.value = values["hand"]
        self._updates += 1
        self.sweet_text.text = self._spot_text(v)  # last: its change means the whole update has arrived


#: The bench unit of each slider's typed entry (its decimals: :data:`racketopt.units.BENCH_DECIMALS`).
ENTRY_UNITS = {"point_cm": "cm", "v0": "m/s", "tension_lb": "lb"}


def _entry_text(name: str, value: float) -> str:
    """A slider's typed entry as the bench reads it (``17.3``, not ``17.3392``)."""
    return bench_value(value, ENTRY_UNITS[name]).replace(",", "") if name in ENTRY_UNITS else f"{value:.6g}"

