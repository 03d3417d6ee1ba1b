"""The explorer's page: Bokeh widgets and figures over an :class:`ExplorerSession`.

Every knob change goes to the session, which validates it and computes the views; this
module only moves numbers into the page's data sources (nothing here computes physics).
"""

from __future__ import annotations

import html
import threading
from pathlib import Path

import numpy as np
from bokeh.core.templates import get_env
from bokeh.layouts import column, row
from bokeh.models import (Button, Checkbox, ColumnDataSource, CustomJS, Div, Range1d, Select, Slider, TabPanel, Tabs,
                          TapTool, TextInput)
from bokeh.plotting import figure

from ..config.design import objective_unit
from ..config.params import PARAM_NAMES
from ..config.racket import DETERMINED
from ..config.caveats import tag
from ..config.spec import CONTACTS, FORMULATIONS
from ..units import bench_value
from ..config.customise import LEAD_PREFIX, TENSION, is_customisation, lead_positions
from ..config.unit_slips import TENSION_RANGE_LB
from .sources import SHOCK_TAB, SPECTRUM_TAB, SPOT_TAB, shock_tab, spectrum_tab, spot_tab
from .session import LEAD_RANGE_G, RANGES, ExplorerSession, Views, parameter_label

#: Spec-sheet knobs of a racket given by its spec sheet: (key under racket.spec, label).
SPEC_KNOBS = (("mass_g", "mass [g]"), ("balance_cm", "balance [cm from the butt]"),
              ("swingweight_kgcm2", "swingweight [kg cm²]"), ("ra", "RA stiffness rating [-]"),
              ("frequency_hz", "frame frequency [Hz]"))
CURRENT, BASELINE = "#1f77b4", "#999999"
#: The style of a message beside its box.
NOTE = {"color": "#b00020", "font-size": "90%"}
#: The title of a slider's typed entry: a blank line while its value is applied (the box then lines up
#: with the slider's bar), this while it is not.
KNOB_ENTRY_TITLE, KNOB_NOT_APPLIED = "\u00a0", "not applied"
TD = " style='border-bottom:1px solid #ddd;padding:2px 10px;text-align:left'"
#: Margin around the data of a steady axis range, and the least share of the range the data may
#: fill before the range shrinks to it [-] (see :func:`steady_range`).
RANGE_MARGIN, RANGE_FILL = 0.05, 0.5
#: The page: the knobs on the left; the sweet-spot line, the views and actions, and the numbers
#: on the right (each a Bokeh root, see ExplorerPage.__init__).
PAGE_TEMPLATE = get_env().from_string("""{% extends base %}
{% block contents %}
<div style="display: grid; grid-template-columns: 480px auto; column-gap: 12px; align-items: start;
            font-family: sans-serif">
  <div>{% for root in roots %}{% if "left" in root.tags %}{{ embed(root) }}{% endif %}{% endfor %}</div>
  <div>{{ embed(roots.sweet_spot) }}{{ embed(roots.views) }}{{ embed(roots.numbers) }}</div>
</div>
{% endblock %}""")


def steady_range(axis_range: Range1d, *columns) -> None:
    """Fit an axis range to the finite values of ``columns``, moving it only when it must.

    The range is set to the data with a margin when the data leave it or fill less than
    :data:`RANGE_FILL` of it; otherwise it stays. So the axes hold still while a knob moves
    (the curve moves against them) and the browser neither measures new tick labels nor lays
    the figure out again on every move (an auto-ranging axis cost ~10-20 ms per move there).
    """
    values = np.concatenate([np.asarray(c, dtype=float).ravel() for c in columns])
    values = values[np.isfinite(values)]
    if values.size == 0:
        return
    lo, hi = float(values.min()), float(values.max())
    pad = RANGE_MARGIN * (hi - lo) if hi > lo else max(abs(hi), 1.0) * RANGE_MARGIN
    start, end = axis_range.start, axis_range.end
    unfitted = axis_range.reset_start is None  # a new Range1d holds (0, 1): fit it whatever the data
    if unfitted or lo < start or hi > end or (hi - lo) < RANGE_FILL * (end - start):
        axis_range.start, axis_range.end = lo - pad, hi + pad
        axis_range.reset_start, axis_range.reset_end = lo - pad, hi + pad  # the reset tool comes back here


def _numbers_html(rows, notes=None) -> str:
    """The key numbers as the bench reads them (:func:`racketopt.units.bench_value`), each caveat's tag in its
    row and the caveats in full below the table."""
    notes = notes or {}
    cells = []
    for label, base, cur, unit in rows:
        change = "" if not (np.isfinite(base) and np.isfinite(cur) and base != 0) else \
            f"{(cur - base) / abs(base) * 100:+.1f} %"
        mark = f" <span style='color:#b00'>({tag(notes[label])})</span>" if label in notes else ""
        cells.append(f"<tr><td{TD}>{label}{mark}</td><td{TD}>{bench_value(base, unit)}</td>"
                     f"<td{TD}><b>{bench_value(cur, unit)}</b></td><td{TD}>{change}</td><td{TD}>{unit}</td></tr>")
    head = "".join(f"<th{TD}>{h}</th>" for h in ("quantity", "baseline", "current", "change", "unit"))
    texts = "".join(f"<li>{text}</li>" for text in dict.fromkeys(notes.values()))
    return (f"<table style='border-collapse:collapse;font-size:95%'><tr>{head}</tr>" + "".join(cells)
            + "</table>" + (f"<ul style='font-size:85%;color:#b00;margin:4px 0'>{texts}</ul>" if texts else ""))


def message_html(ok: bool, message: str) -> str:
    """A refused value's message as the page shows it (the ``msg`` span the tests look for), or "" when taken."""
    return "" if ok else f"<span class='msg'>{html.escape(message)}</span>"


class Entry:
    """A typed entry with its one-line message beside it: every typed box of the explorer's pages.

    A value the session refuses stays in the box, whose title then says it is not applied, and its
    message stands right under the box (issue 22, item 13); a value taken clears both. While a value
    is refused, the page's own updates leave the box alone (its text is the user's to correct).

    Parameters
    ----------
    key : str
        The knob it sets: the box is named ``entry_<key>`` (``spec_<key>`` on a spec sheet) with the CSS
        class ``entry-<css>`` (``spec-<css>``), its message ``note-<css>`` (``note-spec-<css>``), where
        ``css`` is the key with dots as dashes.
    value : str
        The box's first text.
    on_value : callable
        Called with the box's new text.
    title, refused : str
        The box's title while its value is applied and while it is not.
    width : int
        The box's width [px].
    spec : bool
        Whether it is a spec-sheet box (its names).
    """

    def __init__(self, key: str, value: str, on_value, *, title: str, refused: str, width: int,
                 spec: bool = False):
        kind, css = ("spec" if spec else "entry"), key.replace(".", "-")
        self.title, self.refused = title, refused
        self.box = TextInput(title=title, value=value, width=width, name=f"{kind}_{key}", css_classes=[f"{kind}-{css}"])
        # its height follows its text: a message of several lines pushes the next knob down rather than
        # lying over it (the text changes only when a value is refused or taken again, not on every move)
        self.note = Div(text="", name=f"note_{kind}_{key}", styles=NOTE, width=330, height=None,
                        css_classes=[f"note-spec-{css}" if spec else f"note-{css}"])
        self.box.on_change("value", lambda _a, _o, new: on_value(new))

    @property
    def not_applied(self) -> bool:
        """Whether the box holds a value the session refused."""
        return self.box.title == self.refused

    def report(self, ok: bool, message: str = "") -> None:
        """Show whether the box's value was taken: its title and, when it was not, its message."""
        title, text = (self.title if ok else self.refused), message_html(ok, message)
        if self.box.title != title:        # only what changed goes to the browser
            self.box.title = title
        if self.note.text != text:
            self.note.text = text

    def show(self, text: str) -> None:
        """Put the session's value in the box, unless it holds a refused value."""
        if not self.not_applied and self.box.value != text:
            self.box.value = text


def knob_entry(key: str, value: str, on_value) -> Entry:
    """The typed entry beside a slider."""
    return Entry(key, value, on_value, title=KNOB_ENTRY_TITLE, refused=KNOB_NOT_APPLIED, width=110)


def spec_entry(key: str, label: str, value: str, on_value) -> Entry:
    """A spec-sheet box: its label as its title, and while refused, that the views show the last good sheet."""
    return Entry(key, value, on_value, title=label, refused=f"{label} (not applied: the views show the last good sheet)",
                 width=200, spec=True)


class ExplorerPage:
    """The widgets, figures and callbacks of one browser session."""

    def __init__(self, session: ExplorerSession, doc):
        self.session, self.doc = session, doc
        v = session.current_views
        b = session.baseline_views
        # one data source per tab; a hidden tab's source is filled when the tab is shown
        self.tab_sources = [ColumnDataSource(data, name=name) for data, name in
                            ((self._tab_data(SPOT_TAB), "spot_views"), (self._tab_data(SPECTRUM_TAB), "spectrum_views"),
                             (self._tab_data(SHOCK_TAB), "shock_views"))]
        self._stale: set[int] = set()
        self.base_spot_views = ColumnDataSource(spot_tab(b, float("nan")))
        self.base_shock_views = ColumnDataSource(shock_tab(b))
        self._updates = 0  # refreshes sent: the spot line carries it, so every update changes that line
        # fixed sizes: a changed text then needs no new layout of the whole page
        # plain HTML (disable_math: BokehJS need not scan the text for TeX on every move)
        self.sweet_text = Div(text=self._spot_text(v), name="sweet_spot", css_classes=["sweet-spot"], width=760,
                              height=24, disable_math=True)
        self.numbers = Div(text=_numbers_html(session.number_rows(), session.number_caveats()), name="numbers",
                           width=640, height=470,
                           disable_math=True)
        self.message = Div(text="", name="message", styles={"color": "#b00020"})
        #: Knob name -> its slider.
        self.sliders: dict[str, Slider] = {}
        #: Every typed entry: a knob's name or a spec-sheet key (``racket.spec.mass_g``) -> its entry.
        self.entries: dict[str, Entry] = {}
        self._pending: dict[str, object] = {}
        self._scheduled = False
        self._refreshing = False
        # separate roots placed by the page's template: Bokeh lays out a changed widget again with
        # everything in its root, so every knob and the texts that change on every move are roots
        # of their own (one root for the whole page cost ~200 ms of layout per move in the browser)
        for root in self._layout():
            self.doc.add_root(root)
        self.doc.template = PAGE_TEMPLATE

    # ------------------------------------------------------------------ layout

    def _spot_text(self, v: Views) -> str:
        unit = "cm from the tip" if self.session.current.racket else "m"
        spot = bench_value(v.spot_on_axis, "cm" if self.session.current.racket else "m")
        return (f"<b>sweet spot: <span id='spot'>{spot}</span> {unit}</b>, least first "
                f"peak-to-peak {v.min_peak_to_peak:,.0f} rad/s² (views in <span id='views-ms'>{v.compute_ms:.1f}</span> ms, exact solution)"
                f"<span id='views-n' hidden>{self._updates}</span>")

    def _tab_data(self, tab: int) -> dict:
        """The columns of one tab's source for the current views."""
        v, cfg = self.session.current_views, self.session.current
        if tab == SPOT_TAB:
            return spot_tab(v, float(self.session.axis_of(cfg, [v.impact_point])[0][0]))
        if tab == SPECTRUM_TAB:
            return spectrum_tab(v, self.session.axis_of(cfg, v.rod)[0])
        return shock_tab(v)

    def _knob_value(self, name: str) -> float:
        return {**self.session.knobs(), **self.session.customisation_knobs()}[name]

    def _knob(self, name: str, label: str | None = None):
        """A slider with a typed entry and a message line; lead and tension knobs step in 0.1 g / 0.5 lb."""
        custom = name.startswith(LEAD_PREFIX) or name == TENSION
        lo, hi = LEAD_RANGE_G if name.startswith(LEAD_PREFIX) else TENSION_RANGE_LB if custom else RANGES[name]
        value = self._knob_value(name)
        lo, hi = min(lo, value), max(hi, value)
        step = (0.5 if name == TENSION else 0.1) if custom else (hi - lo) / 400
        slider = Slider(start=lo, end=hi, value=value, step=step, title=label or parameter_label(name),
                        format="0[.]0" if custom else "0[.]0000", width=330, name=f"slider_{name}",
                        css_classes=[f"knob-{name.replace('.', '-')}"])
        slider.on_change("value_throttled", lambda _a, _o, new, n=name: self._set(n, new))
        entry = knob_entry(name, f"{value:.6g}", lambda new, n=name: self._set(n, new))
        self.sliders[name], self.entries[name] = slider, entry
        return column(row(slider, entry.box), entry.note)

    def _layout(self):
        cfg = self.session.current
        knobs = [Div(text="<h3>Model</h3>")]
        formulation = Select(title="formulation", value=cfg.spec.formulation, options=list(FORMULATIONS),
                             name="formulation")
        contact = Select(title="contact law", value=cfg.spec.contact, options=list(CONTACTS), name="contact")
        formulation.on_change("value", lambda _a, _o, new: self._apply("model.formulation", new))
        contact.on_change("value", lambda _a, _o, new: self._apply("model.contact", new))
        knobs.append(row(formulation, contact))
        sheet = cfg.racket.spec if cfg.racket else None
        if sheet is not None:
            knobs.append(Div(text="<h3>Spec sheet</h3><p>the lumped parameters follow from these</p>"))
            spec_raw = (cfg.raw.get("racket") or {}).get("spec") or {}
            for key, label in SPEC_KNOBS:
                if key in spec_raw:
                    dotted = f"racket.spec.{key}"
                    entry = spec_entry(key, label, str(spec_raw[key]), lambda new, k=dotted: self._set(k, new))
                    self.entries[dotted] = entry
                    knobs.append(column(entry.box, entry.note))     # its message beside it, not at the column's end
            knobs.append(Div(text="<h3>Not set by the spec sheet</h3>"))
            knobs += [self._knob(n) for n in PARAM_NAMES if n not in DETERMINED]
        else:
            knobs.append(Div(text="<h3>Lumped parameters</h3>"))
            knobs += [self._knob(n) for n in PARAM_NAMES]
        if cfg.racket is not None:
            knobs.append(Div(text="<h3>Lead tape and strings</h3><p>grams added at each place (cm from the butt); "
                              "the lumped masses follow by the parallel-axis theorem</p>"))
            positions = lead_positions(cfg.racket)
            for name in self.session.customisation_knobs():
                if name == TENSION:
                    label = "string tension [lb]"
                else:
                    where = positions[name[len(LEAD_PREFIX):]]
                    label = f"lead {where.label} ({where.from_butt * 100:.1f} cm) [g]"
                knobs.append(self._knob(name, label))
        reset = Button(label="back to the baseline", name="reset")
        reset.on_click(self._reset)
        knobs += [reset, self.message]
        for item in knobs:  # each knob a root of its own: a moved knob is laid out again alone
            item.tags = [*item.tags, "left"]
        return (*knobs, self.sweet_text, column(self._figures(), self._actions(), name="views"), self.numbers)

    def _figures(self):
        v = self.session.current_views
        curve = figure(height=300, width=640, title="Sweet-spot curve (click to choose the impact point)",
                       x_axis_label=v.axis_label, y_axis_label="first peak-to-peak of α [10³ rad/s²]",
                       tools="tap,pan,wheel_zoom,reset", name="curve_figure", x_range=Range1d(),
                       y_range=Range1d())
        spot_src, spectrum_src = self.tab_sources[SPOT_TAB], self.tab_sources[SPECTRUM_TAB]
        curve.line("axis", "ptp", source=self.base_spot_views, color=BASELINE, line_dash="dashed", line_width=2,
                   legend_label="baseline")
        curve.line("axis", "ptp", source=spot_src, color=CURRENT, line_width=2, legend_label="current")
        points = curve.scatter("axis", "ptp", source=spot_src, size=6, color=CURRENT, alpha=0.25)
        curve.scatter("spot_axis", "spot_ptp", source=self.base_spot_views, size=10, color=BASELINE,
                      legend_label="baseline sweet spot")
        curve.scatter("spot_axis", "spot_ptp", source=spot_src, size=11, marker="diamond", color="#d62728",
                      legend_label="sweet spot")
        curve.vspan(x="point", source=spot_src, line_color="#2ca02c", line_dash="dotted", line_width=2)
        curve.legend.location = "top_right"
        curve.legend.background_fill_alpha = 0.6
        tap = curve.select_one(TapTool)
        tap.renderers = [points]
        spot_src.selected.on_change("indices", self._tapped)
        alpha = figure(height=250, width=640, title="α(t) at the chosen impact point",
                       x_axis_label="time after impact [ms]", y_axis_label="α [10³ rad/s²]", x_range=Range1d(),
                       y_range=Range1d())
        self.steady = [(curve.x_range, ("axis",), ("axis",)), (curve.y_range, ("ptp",), ("ptp",)),
                       (alpha.x_range, ("t",), ()), (alpha.y_range, ("alpha",), ())]
        self._fit_ranges()
        alpha.line("t", "alpha", source=spot_src, color=CURRENT)
        spec_fig = figure(height=250, width=640, title="Spectrum of α with the modes (ball on the strings)",
                          x_axis_label="frequency [Hz]", y_axis_label="amplitude [10³ rad/s²]", x_range=(0, 600))
        spec_fig.line("f", "a", source=spectrum_src, color=CURRENT)
        spec_fig.vspan(x="mode_f", source=spectrum_src, line_color="#888888", line_dash="dashed")
        shapes = figure(height=250, width=640, title="Mode shapes along the rod (displacement, normalised)",
                        x_axis_label=v.axis_label, y_axis_label="x2 + r θ [-]")
        for i, color in enumerate(("#1f77b4", "#ff7f0e", "#2ca02c")):
            shapes.line("rod", f"m{i}", source=spectrum_src, color=color, legend_label=f"mode {i + 1}")
        shapes.legend.location = "top_left"
        self.tabs = Tabs(tabs=[TabPanel(child=column(curve, alpha), title="sweet spot and α(t)"),
                               TabPanel(child=column(spec_fig, shapes), title="spectrum and modes"),
                               TabPanel(child=self._other_figures(v), title="shock and power")])
        self.tabs.on_change("active", lambda _a, _o, new: self._tab_shown(new))
        return self.tabs

    def _spot_figure(self, column_name: str, title: str, x_label: str, y_label: str, color: str,
                     legend_at: str):
        """One sweet-spot curve of the baseline (dashed) and the current design, with its sweet spot."""
        fig = figure(height=260, width=640, title=title, x_axis_label=x_label, y_axis_label=y_label,
                     name=f"{column_name}_figure")
        fig.line("axis", column_name, source=self.base_shock_views, color=BASELINE, line_dash="dashed", line_width=2,
                 legend_label="baseline")
        source = self.tab_sources[SHOCK_TAB]
        fig.line("axis", column_name, source=source, color=color, line_width=2, legend_label="current")
        fig.scatter(f"{column_name}_spot", f"{column_name}_y", source=source, size=11, marker="diamond", color=color,
                    legend_label=f"{column_name} sweet spot")
        fig.legend.location = legend_at
        fig.legend.background_fill_alpha = 0.6
        return fig

    def _other_figures(self, v: Views):
        """The shock (peak hand force) and power (rebound speed) curves with their sweet spots."""
        items = [self._spot_figure("shock", "Shock: peak hand force |c x3'| over the window", v.axis_label,
                                   "peak hand force [N]", "#d62728", "top_right")]
        if v.power is not None:
            items.append(self._spot_figure("power", "Power: rebound speed of the ball", v.axis_label,
                                           "rebound speed [m/s]", "#2ca02c", "bottom_right"))
        else:
            items.append(Div(text="<p>The power curve (rebound speed) is shown with unilateral contact and the "
                                  "reciprocal formulation; the paper formulation's rebound speeds are not "
                                  "physical.</p>", width=640))
        return column(*items)

    def _actions(self):
        default = Path("results") / self.session.baseline.name / "explored.yaml"
        self.save_path = TextInput(value=str(default), width=330, name="save_path", css_classes=["save-path"])
        save = Button(label="save as config", name="save", width=140)
        save.on_click(self._save)
        # an existing file is replaced only when this is ticked (it is unticked again after each save)
        self.overwrite = Checkbox(label="overwrite", active=False, name="overwrite", width=90)
        self.save_note = Div(text="", name="save_note")
        download = Button(label="download curves (CSV)", name="download", width=200)
        download.js_on_click(CustomJS(args={"src": self.tab_sources[SPOT_TAB]}, code="""
            const d = src.data; let lines = ['axis,p_m,peak_to_peak_1e3_rad_s2'];
            for (let i = 0; i < d.p.length; i++) if (!isNaN(d.p[i])) lines.push(d.axis[i] + ',' + d.p[i] + ',' + d.ptp[i]);
            const blob = new Blob([lines.join('\\n') + '\\n'], {type: 'text/csv'});
            const a = document.createElement('a'); a.href = URL.createObjectURL(blob);
            a.download = 'sweet_spot_curves.csv'; a.click();"""))
        widgets = [row(self.save_path, save, self.overwrite, download), self.save_note]
        if self.session.baseline.design is not None:
            self.solve_button = Button(label="solve the config's design problem", name="solve", width=260)
            self.solve_button.on_click(self._solve)
            self.solve_note = Div(text="", name="solve_note")
            widgets.append(row(self.solve_button, self.solve_note))
        return column(*widgets)

    # ------------------------------------------------------------------ callbacks

    def _set(self, name: str, value):
        """Record a knob's new value; one computation applies the latest values of all moved knobs.

        Events that arrive while the views are being computed only update the pending values,
        so a fast sequence of slider moves costs one computation, not one per move.
        """
        if self._refreshing:  # the page itself moved the knob to the session's value
            return
        self._pending[name] = value
        if not self._scheduled:
            self._scheduled = True
            self.doc.add_next_tick_callback(self._apply_pending)

    def _apply_pending(self):
        self._scheduled = False
        pending, self._pending = self._pending, {}
        for name, value in pending.items():
            self._apply(name, value)

    def _apply(self, name: str, value):
        """Give one knob's value to the session: a model parameter, a lead or the tension, or a dotted config
        key (a spec-sheet value, the formulation); its entry or the page's message line says how it went."""
        if is_customisation(name):
            ok, message = self.session.set_custom(name, value)
        elif name in PARAM_NAMES:
            ok, message = self.session.set_parameter(name, value)
        else:
            ok, message = self.session.change({name: value})
        if name in self.entries:
            self.entries[name].report(ok, message)
        else:
            self.message.text = message_html(ok, message)
        if ok:
            self.refresh()

    def _tapped(self, _attr, _old, new):
        if new:
            ok, message = self.session.choose_point(float(self.tab_sources[SPOT_TAB].data["p"][new[0]]))
            self.message.text = "" if ok else message
            self.refresh()

    def _fit_ranges(self):
        """The steady ranges of the sweet-spot tab, over the current and the baseline data."""
        current, base = self.tab_sources[SPOT_TAB].data, self.base_spot_views.data
        for axis_range, names, base_names in self.steady:
            steady_range(axis_range, *(current[n] for n in names), *(base[n] for n in base_names))

    def _tab_shown(self, tab: int):
        """A tab shown for the first time since the design changed gets its data."""
        if tab in self._stale:
            self._stale.discard(tab)
            self.tab_sources[tab].data = self._tab_data(tab)
            if tab == SPOT_TAB:
                self._fit_ranges()

    def _reset(self):
        self.session.reset()
        for entry in self.entries.values():
            entry.report(True)
        self.message.text = ""
        self.refresh()

    def refresh(self):
        """Move the session's current views into the page, as one message to the browser.

        Bokeh runs the widgets' change callbacks when the hold ends, so the page's own moves of
        the knobs (to the session's values) are ignored until then: otherwise the typed entry's
        callback would compute the same design a second time, from its 6-digit text.
        """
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
        if active == SPOT_TAB:
            self._fit_ranges()
        self._stale = {tab for tab in range(len(self.tab_sources)) if tab != active}
        self.numbers.text = _numbers_html(self.session.number_rows(), self.session.number_caveats())
        knobs = {**self.session.knobs(), **self.session.customisation_knobs()}
        for name, slider in self.sliders.items():
            value = knobs[name]
            if value < slider.start or value > slider.end:  # only what changed goes to the browser
                slider.start, slider.end = min(slider.start, value), max(slider.end, value)
            if slider.value != value:
                slider.value = value
        sheet = (self.session.current.raw.get("racket") or {}).get("spec") or {}
        for name, entry in self.entries.items():  # a knob's value, or a spec-sheet key's as the config gives it
            entry.show(f"{knobs[name]:.6g}" if name in knobs else str(sheet.get(name.rsplit(".", 1)[-1], "")))
        # last: the browser applies the changes in order, so a new sweet-spot line means every
        # view of this update has arrived (the benchmark and the browser tests wait for it)
        self._updates += 1
        self.sweet_text.text = self._spot_text(v)

    def _save(self):
        try:
            path = self.session.save(self.save_path.value, overwrite=self.overwrite.active)
        except Exception as exc:  # noqa: BLE001 - shown to the user, never a traceback
            self.save_note.text = f"<span style='color:#b00020'>not saved: {html.escape(str(exc))}</span>"
            return
        finally:
            self.overwrite.active = False
        self.save_note.text = f"saved <code>{path}</code> (racketopt validate, sweep and solve accept it)"

    def _solve(self):
        from ..optimize import solve  # heavy: only when asked

        self.solve_button.disabled = True
        cfg = self.session.current if self.session.current.design is not None else self.session.baseline
        starts = cfg.design.solver.starts
        self.solve_note.text = f"solving ({starts} starts) ..."

        def progress(message: str):
            text = message.strip()
            if text.startswith("start"):
                self.doc.add_next_tick_callback(lambda: setattr(self.solve_note, "text", f"solving: {text}"))

        def run():
            try:
                result = solve(cfg, log=progress)
            except Exception as exc:  # noqa: BLE001
                error = str(exc)
                self.doc.add_next_tick_callback(lambda: self._solved(None, error))
                return
            self.doc.add_next_tick_callback(lambda: self._solved(result, ""))

        threading.Thread(target=run, daemon=True).start()

    def _solved(self, result, error: str):
        self.solve_button.disabled = False
        if result is None:
            self.solve_note.text = f"<span style='color:#b00020'>the solve failed: {error}</span>"
            return
        values = dict(result.values)
        ok, message = self.session.load_design(values)
        self.solve_note.text = solve_note(result) + "; " + ("optimum loaded into the knobs" if ok else message)
        if ok:  # every box shows the loaded design: a refused value typed before is gone, as on a reset
            for entry in self.entries.values():
                entry.report(True)
            self.refresh()


def solve_note(result) -> str:
    """The explorer's line on a finished solve: its status and verified objective at the bench's
    resolution with its unit (``optimal: objective 9,642 rad/s² (baseline 11,957 rad/s²)``)."""
    unit = objective_unit(result.cfg.design.objective).replace("^2", "²")

    def value(verified):
        return "–" if verified is None else f"{bench_value(verified.objective, unit)} {unit}".rstrip()

    return f"{result.status}: objective {value(result.optimum_verified)} (baseline {value(result.baseline_verified)})"

