"""The explorer's page: Bokeh widgets and figures over an :class:`ExplorerSession`.

Every knob change goes to the session, which validates it and computes the views; this
module only moves numbers into the page's data sources (nothing here computes physics).
"""

from __future__ import annotations

import html
import threading
from pathlib import Path

import numpy as np
from bokeh.layouts import column, row
from bokeh.models import (Button, ColumnDataSource, CustomJS, Div, Select, Slider, Span, TabPanel, Tabs,
                          TapTool, TextInput)
from bokeh.plotting import figure

from ..config.params import PARAM_NAMES
from ..config.racket import DETERMINED
from ..config.spec import CONTACTS, FORMULATIONS
from ..units import fmt
from ..config.customise import LEAD_PREFIX, TENSION, lead_positions
from .session import LEAD_RANGE_G, RANGES, TENSION_RANGE_LB, ExplorerSession, Views, parameter_label

#: Spec-sheet knobs of a racket given by its spec sheet: (key under racket.spec, label).
SPEC_KNOBS = (("mass_g", "mass [g]"), ("balance_cm", "balance [cm from the butt]"),
              ("swingweight_kgcm2", "swingweight [kg cm²]"), ("ra", "RA stiffness rating [-]"),
              ("frequency_hz", "frame frequency [Hz]"))
CURRENT, BASELINE = "#1f77b4", "#999999"
#: The tab of the shock and power curves (its data are sent only while it is shown).
SHOCK_TAB = 2
TD = " style='border-bottom:1px solid #ddd;padding:2px 10px;text-align:left'"


def _curve_data(v: Views) -> dict:
    return {"axis": v.axis, "p": v.p, "ptp": v.peak_to_peak / 1e3}


def _other_data(v: Views) -> dict:
    """Shock [N] and power [m/s] curves (nan where not computed: Bokeh leaves a gap)."""
    nan = np.full(v.p.size, np.nan)
    return {"axis": v.axis, "shock": v.shock if v.shock is not None else nan,
            "power": v.power if v.power is not None else nan}


def _spot_marks(v: Views) -> dict:
    def at(values, spot):
        if spot is None or values is None:
            return [], []
        return [spot], [float(np.interp(spot, v.axis, values) if v.axis[0] < v.axis[-1]
                              else np.interp(spot, v.axis[::-1], values[::-1]))]

    sx, sy = at(v.shock, v.shock_spot)
    px, py = at(v.power, v.power_spot)
    return {"shock": {"axis": sx, "y": sy}, "power": {"axis": px, "y": py}}


def _numbers_html(rows) -> str:
    cells = []
    for label, base, cur, unit in rows:
        change = "" if not (np.isfinite(base) and np.isfinite(cur) and base != 0) else \
            f"{(cur - base) / abs(base) * 100:+.1f} %"
        cells.append(f"<tr><td{TD}>{label}</td><td{TD}>{fmt(base, 5)}</td><td{TD}><b>{fmt(cur, 5)}</b></td>"
                     f"<td{TD}>{change}</td><td{TD}>{unit}</td></tr>")
    head = "".join(f"<th{TD}>{h}</th>" for h in ("quantity", "baseline", "current", "change", "unit"))
    return (f"<table style='border-collapse:collapse;font-size:95%'><tr>{head}</tr>" + "".join(cells)
            + "</table>")


class ExplorerPage:
    """The widgets, figures and callbacks of one browser session."""

    def __init__(self, session: ExplorerSession, doc):
        self.session, self.doc = session, doc
        v = session.current_views
        b = session.baseline_views
        self.curve = ColumnDataSource(_curve_data(v), name="curve")
        self.base_curve = ColumnDataSource(_curve_data(b))
        self.spot = ColumnDataSource({"axis": [v.spot_on_axis], "ptp": [v.min_peak_to_peak / 1e3]})
        self.base_spot = ColumnDataSource({"axis": [b.spot_on_axis], "ptp": [b.min_peak_to_peak / 1e3]})
        self.alpha = ColumnDataSource({"t": v.t_ms, "alpha": v.alpha / 1e3})
        self.spectrum = ColumnDataSource({"f": v.frequency, "a": v.amplitude / 1e3})
        self.shapes = ColumnDataSource(self._shape_data(v))
        self.others = ColumnDataSource(_other_data(v))
        self.base_others = ColumnDataSource(_other_data(b))
        marks = _spot_marks(v)
        self.shock_spot = ColumnDataSource(marks["shock"])
        self.power_spot = ColumnDataSource(marks["power"])
        # fixed sizes: a changed text then needs no new layout of the whole page
        self.sweet_text = Div(text=self._spot_text(v), name="sweet_spot", css_classes=["sweet-spot"], width=760,
                              height=24)
        self.numbers = Div(text=_numbers_html(session.number_rows()), name="numbers", width=640, height=330)
        self.message = Div(text="", name="message", styles={"color": "#b00020"})
        self.knob_widgets: dict[str, tuple[Slider, TextInput, Div]] = {}
        self._pending: dict[str, object] = {}
        self._scheduled = False
        self._refreshing = False
        self.doc.add_root(self._layout())

    # ------------------------------------------------------------------ layout

    def _spot_text(self, v: Views) -> str:
        unit = "cm from the tip" if self.session.current.racket else "m"
        return (f"<b>sweet spot: <span id='spot'>{v.spot_on_axis:.4g}</span> {unit}</b>, least first "
                f"peak-to-peak {v.min_peak_to_peak:,.0f} rad/s² (views in <span id='views-ms'>{v.compute_ms:.1f}</span> ms)")

    def _shape_data(self, v: Views) -> dict:
        data = {"rod": self.session.axis_of(self.session.current, v.rod)[0]}
        for i in range(3):
            data[f"m{i}"] = v.shapes[i] if i < len(v.shapes) else np.zeros_like(v.rod)
        return data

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
        css = name.replace(".", "-")
        entry = TextInput(value=f"{value:.6g}", width=110, name=f"entry_{name}", css_classes=[f"entry-{css}"])
        note = Div(text="", name=f"note_{name}", styles={"color": "#b00020", "font-size": "90%"}, width=330,
                   height=18, css_classes=[f"note-{css}"])
        slider.on_change("value_throttled", lambda _a, _o, new, n=name: self._set(n, new))
        entry.on_change("value", lambda _a, _o, new, n=name: self._set(n, new))
        self.knob_widgets[name] = (slider, entry, note)
        return column(row(slider, entry), note)

    def _layout(self):
        cfg = self.session.current
        knobs = [Div(text="<h3>Model</h3>")]
        formulation = Select(title="formulation", value=cfg.spec.formulation, options=list(FORMULATIONS),
                             name="formulation")
        contact = Select(title="contact law", value=cfg.spec.contact, options=list(CONTACTS), name="contact")
        formulation.on_change("value", lambda _a, _o, new: self._apply({"model.formulation": new}, None))
        contact.on_change("value", lambda _a, _o, new: self._apply({"model.contact": new}, None))
        knobs.append(row(formulation, contact))
        sheet = cfg.racket.spec if cfg.racket else None
        if sheet is not None:
            knobs.append(Div(text="<h3>Spec sheet</h3><p>the lumped parameters follow from these</p>"))
            spec_raw = (cfg.raw.get("racket") or {}).get("spec") or {}
            for key, label in SPEC_KNOBS:
                if key in spec_raw:
                    entry = TextInput(title=label, value=str(spec_raw[key]), width=200, name=f"spec_{key}")
                    entry.on_change("value", lambda _a, _o, new, k=key: self._apply({f"racket.spec.{k}": new}, None))
                    knobs.append(entry)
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
        return row(column(*knobs, width=470), column(self.sweet_text, self._figures(), self._actions(),
                                                     self.numbers))

    def _figures(self):
        v = self.session.current_views
        curve = figure(height=300, width=640, title="Sweet-spot curve (click to choose the impact point)",
                       x_axis_label=v.axis_label, y_axis_label="first peak-to-peak of α [10³ rad/s²]",
                       tools="tap,pan,wheel_zoom,reset", name="curve_figure")
        curve.line("axis", "ptp", source=self.base_curve, color=BASELINE, line_dash="dashed", line_width=2,
                   legend_label="baseline")
        curve.line("axis", "ptp", source=self.curve, color=CURRENT, line_width=2, legend_label="current")
        points = curve.scatter("axis", "ptp", source=self.curve, size=6, color=CURRENT, alpha=0.25)
        curve.scatter("axis", "ptp", source=self.base_spot, size=10, color=BASELINE, legend_label="baseline sweet spot")
        curve.scatter("axis", "ptp", source=self.spot, size=11, marker="diamond", color="#d62728",
                      legend_label="sweet spot")
        self.point_line = Span(location=float(self.session.axis_of(self.session.current, [v.impact_point])[0][0]),
                               dimension="height", line_color="#2ca02c", line_dash="dotted", line_width=2)
        curve.add_layout(self.point_line)
        curve.legend.location = "top_right"
        curve.legend.background_fill_alpha = 0.6
        if self.session.current.racket is not None:
            curve.x_range.flipped = False
        tap = curve.select_one(TapTool)
        tap.renderers = [points]
        self.curve.selected.on_change("indices", self._tapped)
        alpha = figure(height=250, width=640, title="α(t) at the chosen impact point",
                       x_axis_label="time after impact [ms]", y_axis_label="α [10³ rad/s²]")
        alpha.line("t", "alpha", source=self.alpha, color=CURRENT)
        spec_fig = figure(height=250, width=640, title="Spectrum of α with the modes (ball on the strings)",
                          x_axis_label="frequency [Hz]", y_axis_label="amplitude [10³ rad/s²]", x_range=(0, 600))
        spec_fig.line("f", "a", source=self.spectrum, color=CURRENT)
        self.mode_spans = [Span(location=float(f), dimension="height", line_color="#888888", line_dash="dashed")
                           for f in v.mode_hz[:3]]
        for span in self.mode_spans:
            spec_fig.add_layout(span)
        shapes = figure(height=250, width=640, title="Mode shapes along the rod (displacement, normalised)",
                        x_axis_label=v.axis_label, y_axis_label="x2 + r θ [-]")
        for i, color in enumerate(("#1f77b4", "#ff7f0e", "#2ca02c")):
            shapes.line("rod", f"m{i}", source=self.shapes, color=color, legend_label=f"mode {i + 1}")
        shapes.legend.location = "top_left"
        self.tabs = Tabs(tabs=[TabPanel(child=column(curve, alpha), title="sweet spot and α(t)"),
                               TabPanel(child=column(spec_fig, shapes), title="spectrum and modes"),
                               TabPanel(child=self._other_figures(v), title="shock and power")])
        self.tabs.on_change("active", lambda _a, _o, _n: self.refresh())
        return self.tabs

    def _spot_figure(self, column_name: str, title: str, x_label: str, y_label: str, spot, color: str,
                     legend_at: str):
        """One sweet-spot curve of the baseline (dashed) and the current design, with its sweet spot."""
        fig = figure(height=260, width=640, title=title, x_axis_label=x_label, y_axis_label=y_label,
                     name=f"{column_name}_figure")
        fig.line("axis", column_name, source=self.base_others, color=BASELINE, line_dash="dashed", line_width=2,
                 legend_label="baseline")
        fig.line("axis", column_name, source=self.others, color=color, line_width=2, legend_label="current")
        fig.scatter("axis", "y", source=spot, size=11, marker="diamond", color=color,
                    legend_label=f"{column_name} sweet spot")
        fig.legend.location = legend_at
        fig.legend.background_fill_alpha = 0.6
        return fig

    def _other_figures(self, v: Views):
        """The shock (peak hand force) and power (rebound speed) curves with their sweet spots."""
        items = [self._spot_figure("shock", "Shock: peak hand force |c x3'| over the window", v.axis_label,
                                   "peak hand force [N]", self.shock_spot, "#d62728", "top_right")]
        if v.power is not None:
            items.append(self._spot_figure("power", "Power: rebound speed of the ball", v.axis_label,
                                           "rebound speed [m/s]", self.power_spot, "#2ca02c", "bottom_right"))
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
        self.save_note = Div(text="", name="save_note")
        download = Button(label="download curves (CSV)", name="download", width=200)
        download.js_on_click(CustomJS(args={"src": self.curve}, code="""
            const d = src.data; let lines = ['axis,p_m,peak_to_peak_1e3_rad_s2'];
            for (let i = 0; i < d.p.length; i++) lines.push(d.axis[i] + ',' + d.p[i] + ',' + d.ptp[i]);
            const blob = new Blob([lines.join('\\n') + '\\n'], {type: 'text/csv'});
            const a = document.createElement('a'); a.href = URL.createObjectURL(blob);
            a.download = 'sweet_spot_curves.csv'; a.click();"""))
        widgets = [row(self.save_path, save, download), self.save_note]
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
            self._apply(None, name, value)

    def _apply(self, changes: dict | None, name: str | None, value=None):
        if name is not None and (name.startswith(LEAD_PREFIX) or name == TENSION):
            ok, message = self.session.set_custom(name, value)
        elif name is not None:
            ok, message = self.session.set_parameter(name, value)
        else:
            ok, message = self.session.change(changes)
        note = self.knob_widgets[name][2] if name in self.knob_widgets else self.message
        text = "" if ok else f"<span class='msg'>{html.escape(message)}</span>"
        note.text = text
        if name is None:
            self.message.text = text
        if ok:
            self.refresh()

    def _tapped(self, _attr, _old, new):
        if new:
            ok, message = self.session.choose_point(float(self.curve.data["p"][new[0]]))
            self.message.text = "" if ok else message
            self.refresh()

    def _reset(self):
        self.session.reset()
        self.refresh()

    def refresh(self):
        """Move the session's current views into the page, as one message to the browser."""
        self.doc.hold("combine")
        try:
            self._refresh()
        finally:
            self.doc.unhold()

    def _refresh(self):
        v = self.session.current_views
        self.curve.data = _curve_data(v)
        self.spot.data = {"axis": [v.spot_on_axis], "ptp": [v.min_peak_to_peak / 1e3]}
        self.alpha.data = {"t": v.t_ms, "alpha": v.alpha / 1e3}
        self.spectrum.data = {"f": v.frequency, "a": v.amplitude / 1e3}
        self.shapes.data = self._shape_data(v)
        if self.tabs.active == SHOCK_TAB:  # hidden figures get their data when their tab is shown
            self.others.data = _other_data(v)
            marks = _spot_marks(v)
            self.shock_spot.data, self.power_spot.data = marks["shock"], marks["power"]
        for span, f in zip(self.mode_spans, v.mode_hz[:3]):
            span.location = float(f)
        self.point_line.location = float(self.session.axis_of(self.session.current, [v.impact_point])[0][0])
        self.sweet_text.text = self._spot_text(v)
        self.numbers.text = _numbers_html(self.session.number_rows())
        knobs = {**self.session.knobs(), **self.session.customisation_knobs()}
        self._refreshing = True
        try:
            for name, (slider, entry, _note) in self.knob_widgets.items():
                value, text = knobs[name], f"{knobs[name]:.6g}"
                if value < slider.start or value > slider.end:  # only what changed goes to the browser
                    slider.start, slider.end = min(slider.start, value), max(slider.end, value)
                if slider.value != value:
                    slider.value = value
                if entry.value != text:
                    entry.value = text
        finally:
            self._refreshing = False

    def _save(self):
        try:
            path = self.session.save(self.save_path.value)
        except Exception as exc:  # noqa: BLE001 - shown to the user, never a traceback
            self.save_note.text = f"<span style='color:#b00020'>not saved: {exc}</span>"
            return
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
        self.solve_note.text = (f"{result.status}: objective {fmt(result.optimum_verified.objective if result.optimum_verified else None, 5)}"
                                f" (baseline {fmt(result.baseline_verified.objective if result.baseline_verified else None, 5)}); "
                                + ("optimum loaded into the knobs" if ok else message))
        if ok:
            self.refresh()
