"""``chutedyn explore``: the pendulum of one scenario in the browser (Panel, Bokeh).

A Panel application: the scenario's inputs as fields with units, the linear analysis
(:func:`chutedyn.analyze`) with the coupled pendulum mode (:func:`chutedyn.modal_analysis`)
and the paper's Table 3 beside it, the closed-form response of Sec. IV.A
(:func:`chutedyn.linear.response.closed_form_response`) with a swinging sketch of the system, a
multibody run against the dumbbell on demand (:func:`chutedyn.simulate`) and downloads of
the scenario (TOML) and the plotted data (CSV). Every number comes from those functions; a
field's input is checked by :func:`chutedyn.model.config.scenario_from_dict`, whose message is
shown beside it. Needs the ``explore`` extra (Panel).
"""

from __future__ import annotations

import asyncio
import html
import io
import math
import time
import tomllib
import warnings

import numpy as np

from chutedyn.base.errors import ChutedynError, ChutedynWarning
from chutedyn.base.limits import check_duration
from chutedyn.base.units import format_si, from_si, parse_quantity
from chutedyn.linear.analysis import analyze
from chutedyn.linear.response import closed_form_response
from chutedyn.model.config import scenario_from_dict, scenario_to_toml
from chutedyn.model.options import InitialCondition
from chutedyn.model.presets import CASES, TABLE3, preset
from chutedyn.simulation.simulate import simulate
from chutedyn.stability.modes import modal_analysis

#: The fields of the page: ``(section, key, label)``; the unit is the scenario file's.
FIELDS = (
    ("system", "parachute_count", "N_p, parachute count"),
    ("system", "reference_area", "S_ref, reference area"),
    ("system", "riser_length", "L, riser length"),
    ("system", "capsule_weight", "W_L, capsule weight"),
    ("system", "parachute_dry_weight", "W_C, parachute weight"),
    ("system", "parachute_mass", "m_C, parachute mass"),
    ("aero", "axial_force_coefficient", "C_A"),
    ("aero", "normal_force_slope", "C_N_alpha"),
    ("aero", "damping_total", "(C_N_alpha_dot)_tot"),
    ("aero", "trim_angle", "alpha_0, trim angle"),
    ("flight", "airspeed", "V_inf, airspeed"),
    ("cluster", "flyout_angle", "psi, flyout angle"),
)

#: Rows of the analysis table (keys of ``LinearAnalysis.to_dict``).
ROWS = ("L_L", "R_L", "R_C", "omega_n", "b", "zeta", "omega_d", "period", "q_inf")

#: Acceleration columns of Figs. 4-9.
ACCELERATIONS = ("a_Q_b1", "a_Q_b3", "a_PL_b1", "a_PL_b3", "a_PC_b1", "a_PC_b3")

#: Points whose trajectories Fig. 10 draws.
POINTS = ("PL", "Q", "PC")

#: Line colours: Okabe and Ito's colour-blind-safe set (blue, vermillion, bluish green,
#: orange, reddish purple, black), no two alike.
COLORS = ("#0072B2", "#D55E00", "#009E73", "#E69F00", "#CC79A7", "#000000")

#: The multibody run's status once the inputs have changed since the run.
EARLIER = ("<span class='mb-earlier'>the plots are of a run of earlier inputs: run again for "
           "these</span>")

#: The multibody run's status while an input is invalid.
NOT_RUN = "<span class='mb-invalid'>an input is invalid: not run</span>"

#: Start altitude of the multibody run [m] (4500 ft, the shipped Monte Carlo example's).
START_ALTITUDE = 1371.6


def _split(raw):
    """``"235 ft"`` -> ``("235", "ft")``; a bare number -> ``(str(number), "")``."""
    text = str(raw).strip()
    number, _, unit = text.partition(" ")
    return number, unit.strip()


def _batched(method):
    """Run a callback with the page's document unlocked and its changes sent together (the
    plots' Bokeh data sources are changed from Panel callbacks)."""
    import functools

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        from panel.io.document import unlocked

        with unlocked():
            return method(self, *args, **kwargs)
    return wrapper


def _fmt(value) -> str:
    """A number to five significant digits, or a dash where there is none."""
    try:
        value = float(value)
    except (TypeError, ValueError):
        return "\u2014"
    return f"{value:.5g}" if math.isfinite(value) else "\u2014"


class Explorer:
    """One open page (a browser tab) of ``chutedyn explore``.

    Parameters
    ----------
    scenario : Scenario
        The starting scenario (what Reset goes back to).
    case : str, optional
        The preset it is, for the Table 3 column and the preset picker.
    units : {"us", "si"}
        The starting unit system.
    """

    def __init__(self, scenario, case=None, units="us"):
        import panel as pn

        self.pn = pn
        self.start, self.start_case = scenario, case
        self.units = units
        self.scenario, self.case = scenario, case
        self.doc = self._document(scenario)
        self.multibody = None
        self.valid = True
        self._build()
        self._load(scenario, case)

    # --- the scenario ------------------------------------------------------------------
    def _document(self, scenario) -> dict:
        return tomllib.loads(scenario_to_toml(scenario, self.units))

    def _read_fields(self):
        """The scenario of the fields (validated), or ``None`` with the message shown beside
        the field and the results cleared (:meth:`_show_invalid`). Plausibility warnings
        (:class:`~chutedyn.base.errors.ChutedynWarning`) are shown beside their fields."""
        doc = {sec: dict(table) for sec, table in self.doc.items()}
        empty = None
        for (sec, key, _), (inp, unit, _) in zip(FIELDS, self.widgets, strict=True):
            if sec in doc:
                text = inp.value.strip()
                doc[sec][key] = f"{text} {unit}" if unit else text
                if not text and empty is None:
                    empty = (f"explore: {sec}.{key} = {text!r} ({self._label(sec, key, unit)}) "
                             f"is empty: enter a number" + (f" in {unit}" if unit else ""))
        for _, _, err in self.widgets:
            err.object = ""
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", ChutedynWarning)
            try:
                if empty:
                    raise ChutedynError(empty)
                scenario = scenario_from_dict(doc, source="explore", name=self.scenario.name)
            except ChutedynError as exc:
                message = str(exc)
                shown = html.escape(message, quote=False)
                self.status.object = (
                    "<span class='invalid-status' style='color: #b00020'>an input is invalid"
                    " (its message is beside it)</span>" if self._beside_field(message, shown)
                    else shown)
                self._show_invalid(message)
                return None
        for w in caught:
            if issubclass(w.category, ChutedynWarning):
                text = str(w.message)
                self._beside_field(text, f"<span class='field-warning' style='color: #8a5a00'>"
                                         f"warning: {html.escape(text, quote=False)}</span>")
        return scenario

    def _beside_field(self, message: str, shown: str) -> bool:
        """Show ``shown`` beside the field(s) that ``message`` names; whether one did."""
        found = False
        for (sec, key, _), (_, _, err) in zip(FIELDS, self.widgets, strict=True):
            if message.startswith(f"{sec}.{key} ") or f": {sec}.{key} " in message:
                err.object = shown if not err.object else f"{err.object}<br>{shown}"
                found = True
        return found

    def _show_invalid(self, message: str):
        """Clear every result: none is for the fields as they stand (``message`` says why),
        until a valid value is entered (:meth:`_redraw` draws them again)."""
        self.valid = False
        self.analysis.object = (
            "<div class='invalid' style='color: #b00020'><b>No results</b> for these inputs: "
            f"{html.escape(message, quote=False)}.<br>Correct the field to see the results "
            "again.</div>")
        self.src_theta.data = {"t": [], "theta": []}
        self.src_acc.data = {"t": [], **{c: [] for c in ACCELERATIONS}}
        self.src_traj.data = {k: [] for k in self.src_traj.data}
        self.src_sketch.data = {"x": [], "z": []}
        self.src_points.data = {k: [] for k in self.src_points.data}
        self.time_text.object = ""
        for w in (self.download_toml, self.download_csv, self.mb_button):
            w.disabled = True
        self.mb_status.object = NOT_RUN

    def _load(self, scenario, case):
        """Show ``scenario`` in the fields and redraw everything."""
        self.scenario, self.case = scenario, case
        if case:
            self._preset_case, self._preset_toml = case, scenario_to_toml(preset(case), "si")
        elif not hasattr(self, "_preset_case"):
            self._preset_case, self._preset_toml = None, ""
        self.doc = self._document(scenario)
        self._quiet = True
        widgets = []
        for (sec, key, _), (inp, _, err) in zip(FIELDS, self.widgets, strict=True):
            present = sec in self.doc
            number, unit = _split(self.doc[sec][key]) if present else ("", "")
            inp.value = number
            inp.disabled = not present
            inp.label = self._label(sec, key, unit)
            err.object = ""
            widgets.append((inp, unit, err))
        self.widgets = widgets
        self.cna_slider.value = min(max(float(scenario.aero.normal_force_slope), 0.0), 2.0)
        self.preset_select.value = case or "custom"
        self._quiet = False
        self._redraw()

    def _label(self, sec, key, unit):
        label = dict(((s, k), lab) for s, k, lab in FIELDS)[(sec, key)]
        return f"{label} [{unit}]" if unit else label

    # --- the page ------------------------------------------------------------------------
    def _build(self):
        pn = self.pn
        self.widgets = []
        rows = []
        for _sec, key, label in FIELDS:
            inp = pn.widgets.TextInput(label=label, width=170,
                                       css_classes=["field", f"field-{key}"])
            err = pn.pane.HTML("", css_classes=["field-error", f"error-{key}"],
                               styles={"color": "#b00020", "font-size": "12px"},
                               sizing_mode="stretch_width")
            inp.param.watch(self._on_field, "value")
            self.widgets.append((inp, "", err))
            rows.append(pn.Row(inp, err, sizing_mode="stretch_width"))
        self.cna_slider = pn.widgets.FloatSlider(
            label="C_N_alpha [1/rad]", start=0.0, end=2.0, step=0.01, value=0.3, width=330,
            css_classes=["cna-slider"])
        self.cna_slider.param.watch(self._on_slider, "value")
        self.units_switch = pn.widgets.RadioButtonGroup(
            options={"US (ft, lbf, slug)": "us", "SI (m, N, kg)": "si"}, value=self.units,
            color="primary", variant="outline", css_classes=["units"])
        self.units_switch.param.watch(self._on_units, "value")
        self.preset_select = pn.widgets.Select(
            label="Preset (Table 3 case)", options=["custom", *CASES], value="custom",
            width=170, css_classes=["preset"])
        self.preset_select.param.watch(self._on_preset, "value")
        self.reset_button = pn.widgets.Button(label="Reset", css_classes=["reset"], width=80)
        self.reset_button.on_click(self._on_reset)
        # fixed sizes: new text in them does not lay the page out again
        self.status = pn.pane.HTML("", css_classes=["status"], width=520, height=40)
        self.analysis = pn.pane.HTML("", css_classes=["analysis"], width=520, height=275)

        from bokeh.models import ColumnDataSource, Range1d
        from bokeh.plotting import figure

        def fig(title, x, y, **kw):
            f = figure(title=title, x_axis_label=x, y_axis_label=y, height=260, width=460,
                       tools="pan,wheel_zoom,box_zoom,reset,save", **kw)
            return f

        self.src_theta = ColumnDataSource({"t": [], "theta": []})
        self.fig_theta = fig("theta(t), Sec. IV.A", "t [s]", "theta [deg]")
        self.fig_theta.line("t", "theta", source=self.src_theta, line_width=2)
        self.src_acc = ColumnDataSource({"t": [], **{c: [] for c in ACCELERATIONS}})
        self.fig_acc = fig("Point accelerations (Figs. 4-9)", "t [s]", "acceleration")
        for c, color in zip(ACCELERATIONS, COLORS, strict=False):  # b3 also dashed
            self.fig_acc.line("t", c, source=self.src_acc, color=color, legend_label=c,
                              line_dash="dashed" if c.endswith("b3") else "solid")
        self.fig_acc.legend.label_text_font_size = "9px"
        self.fig_acc.legend.click_policy = "hide"
        self.src_traj = ColumnDataSource({f"{p}_{a}": [] for p in POINTS for a in "xz"})
        self.fig_traj = fig("Trajectories (Fig. 10)", "r_n1", "r_n3 (down)")
        self.fig_traj.y_range.flipped = True
        for p, color in zip(POINTS, COLORS, strict=False):
            self.fig_traj.line(f"{p}_x", f"{p}_z", source=self.src_traj, color=color,
                               legend_label=p)
        self.src_sketch = ColumnDataSource({"x": [], "z": []})
        self.src_points = ColumnDataSource({"x": [], "z": [], "name": [], "size": []})
        self.fig_sketch = fig("The system about Q", "x", "z (down)")
        self.fig_sketch.height = 320
        self.fig_sketch.width = 320
        self.fig_sketch.line("x", "z", source=self.src_sketch, line_width=2, color="#555")
        self.fig_sketch.scatter("x", "z", source=self.src_points, size="size", color="color",
                                legend_field="name")
        self.fig_sketch.legend.label_text_font_size = "9px"
        self.fig_sketch.y_range = Range1d(1, -1)  # start > end: z down
        self.fig_sketch.x_range = Range1d(-1, 1)
        self.player = pn.widgets.Player(label="time", start=0, end=1, value=0, step=1,
                                        interval=60, loop_policy="loop", width=300,
                                        css_classes=["player"])
        self.player.param.watch(self._on_time, "value")
        self.time_text = pn.pane.HTML("", css_classes=["time"], width=200, height=24)

        # multibody on demand
        self.mb_until = pn.widgets.TextInput(label="until [s] or ground", value="30",
                                             width=140, css_classes=["mb-until"])
        self.mb_altitude = pn.widgets.TextInput(
            label="start altitude", value=format_si(START_ALTITUDE, "length", self.units),
            width=140, css_classes=["mb-altitude"])
        self.mb_button = pn.widgets.Button(label="Run multibody", color="primary",
                                           css_classes=["run-multibody"])
        self.mb_button.on_click(self._on_run)
        self.mb_busy = pn.indicators.LoadingSpinner(value=False, width=28, height=28,
                                                    css_classes=["busy"])
        self.mb_status = pn.pane.HTML("not run yet", css_classes=["mb-status"], width=420,
                                      height=50)
        self.src_mb = {name: ColumnDataSource({"t": [], "y": []}, name=f"src-{name}")
                       for name in
                       ("swing_mb", "swing_db", "v1_mb", "v3_mb", "v1_db", "v3_db")}
        self.fig_swing = fig("Swing angle: multibody and dumbbell", "t [s]", "swing [deg]")
        self.fig_swing.line("t", "y", source=self.src_mb["swing_mb"], legend_label="multibody")
        self.fig_swing.line("t", "y", source=self.src_mb["swing_db"], color=COLORS[1],
                            line_dash="dashed", legend_label="dumbbell")
        self.fig_speed = fig("Capsule velocity P_L in N", "t [s]", "velocity")
        for name, color, dash in (("v1_mb", COLORS[0], "solid"), ("v3_mb", COLORS[2], "solid"),
                                  ("v1_db", COLORS[0], "dashed"),
                                  ("v3_db", COLORS[2], "dashed")):
            label = ("v_PL_n1" if "v1" in name else "v_PL_n3") + (
                " multibody" if "mb" in name else " dumbbell")
            self.fig_speed.line("t", "y", source=self.src_mb[name], color=color,
                                line_dash=dash, legend_label=label)
        self.src_tension = ColumnDataSource({"t": [], "T_1": []}, name="src-tension")
        self.fig_tension = fig("Riser tensions (multibody)", "t [s]", "tension")
        self.fig_tension.line("t", "T_1", source=self.src_tension, legend_label="T_1")
        self._tension_lines = {"T_1"}
        for f in (self.fig_swing, self.fig_speed):
            f.legend.label_text_font_size = "9px"
        # legends beside the plots (below the sketch), never over the data
        for f in (self.fig_acc, self.fig_traj, self.fig_swing, self.fig_speed,
                  self.fig_tension):
            f.add_layout(f.legend[0], "right")
        self.fig_sketch.legend.orientation = "horizontal"
        self.fig_sketch.add_layout(self.fig_sketch.legend[0], "below")

        download = pn.widgets.FileDownload
        self.download_toml = download(
            callback=self._toml_file, filename="scenario.toml",
            label="Scenario (TOML)", css_classes=["download-toml"], color="light")
        self.download_csv = download(
            callback=self._csv_file, filename="response.csv",
            label="Plotted data (CSV)", css_classes=["download-csv"], color="light")
        self.download_mb = download(
            callback=self._mb_csv_file, filename="multibody.csv",
            label="Multibody run (CSV)", css_classes=["download-multibody"], color="light",
            disabled=True)

        controls = pn.Column(
            pn.pane.Markdown("### Scenario"),
            pn.Row(self.preset_select, self.reset_button),
            self.units_switch, *rows, self.cna_slider,
            pn.Row(self.download_toml, self.download_csv), width=560)
        mb = pn.Column(
            pn.pane.Markdown("### Multibody run"),
            pn.Row(self.mb_until, self.mb_altitude),
            pn.Row(self.mb_button, self.mb_busy, self.mb_status),
            self.download_mb,
            pn.Row(pn.pane.Bokeh(self.fig_swing), pn.pane.Bokeh(self.fig_speed)),
            pn.pane.Bokeh(self.fig_tension), css_classes=["multibody"])
        results = pn.Column(
            pn.pane.Markdown("### Linear analysis"), self.status, self.analysis,
            pn.Row(pn.Column(pn.pane.Bokeh(self.fig_sketch), self.player, self.time_text),
                   pn.Column(pn.pane.Bokeh(self.fig_theta))),
            pn.Row(pn.pane.Bokeh(self.fig_acc), pn.pane.Bokeh(self.fig_traj)),
            mb)
        self.page = pn.Row(controls, results, css_classes=["explorer"])

    # --- callbacks -----------------------------------------------------------------------
    @_batched
    def _on_field(self, _event):
        if self._quiet:
            return
        scenario = self._read_fields()
        if scenario is None:
            return
        if self.multibody is not None and not self.mb_busy.value:
            self.mb_status.object = EARLIER
        same = scenario_to_toml(scenario, "si") == self._preset_toml
        self.case = self._preset_case if same else None
        self.scenario = scenario
        self.doc = self._document(scenario)
        self._quiet = True
        self.cna_slider.value = min(max(float(scenario.aero.normal_force_slope), 0.0), 2.0)
        self.preset_select.value = self.case or "custom"
        self._quiet = False
        self._redraw()

    @_batched
    def _on_slider(self, event):
        if self._quiet:
            return
        inp = self.widgets[[k for _, k, _ in FIELDS].index("normal_force_slope")][0]
        inp.value = f"{event.new:g}"

    @_batched
    def _on_units(self, event):
        self.units = event.new
        try:  # the start altitude in the new units
            altitude = parse_quantity(self.mb_altitude.value, "length")
            self.mb_altitude.value = format_si(altitude, "length", self.units)
        except (ChutedynError, ValueError):
            pass  # left as typed: the run says what is wrong with it
        self._load(self.scenario, self.case)

    @_batched
    def _on_reset(self, _event):
        self._load(self.start, self.start_case)

    @_batched
    def _on_preset(self, event):
        if self._quiet or event.new == "custom":
            return
        self._load(preset(event.new), event.new)

    @_batched
    def _on_time(self, event):
        if self.valid:
            self._draw_sketch(event.new)

    # --- drawing -------------------------------------------------------------------------
    def _redraw(self):
        tic = time.perf_counter()
        units = self.units
        la = analyze(self.scenario).to_dict(units)
        try:
            mode = modal_analysis(self.scenario).pendulum
        except ChutedynError:
            mode = None
        self.analysis.object = self._table(la, mode)
        period = la["period"]["value"]
        span = 60.0 if not (period and math.isfinite(period)) else max(60.0, 4 * period)
        t = np.linspace(0.0, span, 301)
        self.response = r = closed_form_response(self.scenario, t)
        self.src_theta.data = {"t": t, "theta": r.value("theta", units)}
        self.fig_theta.yaxis.axis_label = f"theta [{r.unit('theta', units)}]"
        self.src_acc.data = {"t": t, **{c: r.value(c, units) for c in ACCELERATIONS}}
        self.fig_acc.yaxis.axis_label = f"acceleration [{r.unit('a_Q_b3', units)}]"
        unit = r.unit("r_PL_n1", units)
        self.src_traj.data = {f"{p}_{a}": r.value(f"r_{p}_n{1 if a == 'x' else 3}", units)
                              for p in POINTS for a in "xz"}
        self.fig_traj.xaxis.axis_label = f"r_n1 [{unit}]"
        self.fig_traj.yaxis.axis_label = f"r_n3 (down) [{unit}]"
        self.fig_sketch.xaxis.axis_label = f"x [{unit}]"
        self.fig_sketch.yaxis.axis_label = f"z (down) [{unit}]"
        self.player.end = len(t) - 1
        self.player.value = min(self.player.value, len(t) - 1)
        self._draw_sketch(self.player.value)
        self.valid = True
        for w in (self.download_toml, self.download_csv):
            w.disabled = False
        if not self.mb_busy.value:
            self.mb_button.disabled = False
            if "mb-invalid" in self.mb_status.object:
                self.mb_status.object = "not run yet" if self.multibody is None else EARLIER
        self.status.object = (f"<span class='redraw'>updated in "
                              f"{1e3 * (time.perf_counter() - tic):.0f} ms</span>")

    def _draw_sketch(self, i):
        r, units = self.response, self.units
        q = (r.value("r_Q_n1", units)[i], r.value("r_Q_n3", units)[i])
        pl = (r.value("r_PL_n1", units)[i] - q[0], r.value("r_PL_n3", units)[i] - q[1])
        pc = (r.value("r_PC_n1", units)[i] - q[0], r.value("r_PC_n3", units)[i] - q[1])
        n = int(self.scenario.system.parachute_count)
        # the canopies drawn side by side across the riser's end, the size of a canopy
        ux, uz = pc[0] - pl[0], pc[1] - pl[1]
        length = math.hypot(ux, uz) or 1.0
        px, pz = -uz / length, ux / length
        spread = 0.25 * length
        offsets = np.linspace(-spread, spread, n) if n > 1 else np.zeros(1)
        xs, zs = [], []
        for k, o in enumerate(offsets):
            if k:
                xs.append(np.nan)
                zs.append(np.nan)
            xs += [pl[0], pc[0] + o * px]
            zs += [pl[1], pc[1] + o * pz]
        self.src_sketch.data = {"x": xs, "z": zs}
        self.src_points.data = {
            "x": [pl[0], 0.0, *(pc[0] + offsets * px)],
            "z": [pl[1], 0.0, *(pc[1] + offsets * pz)],
            "name": ["capsule P_L", "pivot Q", *(["canopy"] * n)],
            "size": [22, 12, *([30] * n)],
            "color": ["#444", "#d62728", *(["#ff7f0e"] * n)]}
        reach = 1.3 * max(math.hypot(*pl), math.hypot(*pc), 1e-6)
        if not 0.8 < reach / self.fig_sketch.x_range.end < 1.25:  # a new scenario's size
            self.fig_sketch.x_range.update(start=-reach, end=reach)
            self.fig_sketch.y_range.update(start=reach, end=-reach)
        self.time_text.object = f"t = {r.t[i]:.2f} s"

    def _table(self, la, mode) -> str:
        paper = {}
        if self.case in TABLE3:
            L_L = parse_quantity(f"{TABLE3[self.case]['L_L']} ft", "length")
            paper["L_L"] = from_si(L_L, "length", self.units)
            q_inf = parse_quantity(f"{TABLE3[self.case]['q_inf']} lbf/ft^2", "pressure")
            paper["q_inf"] = from_si(q_inf, "pressure", self.units)
        head = ("<tr><th>quantity</th><th>linear</th><th>unit</th><th>coupled mode</th>"
                f"<th>Table 3{f' ({self.case})' if paper else ''}</th></tr>")
        body = []
        for name in ROWS:
            q = la[name]
            coupled = ""
            if mode is not None and name in ("b", "omega_d"):
                coupled = _fmt(mode.b if name == "b" else mode.omega_d)
            body.append(f"<tr class='row-{name}'><td>{name}</td>"
                        f"<td class='value value-{name}'>{_fmt(q['value'])}</td>"
                        f"<td class='unit unit-{name}'>{q['unit']}</td>"
                        f"<td class='coupled coupled-{name}'>{coupled}</td>"
                        f"<td class='paper paper-{name}'>"
                        f"{_fmt(paper[name]) if name in paper else ''}</td></tr>")
        body.append(f"<tr class='row-regime'><td>regime</td>"
                    f"<td class='value value-regime' colspan='4'>{la['regime']}</td></tr>")
        return ("<style>.analysis-table td, .analysis-table th {padding: 1px 10px 1px 0; "
                "text-align: left}</style><table class='analysis-table'>"
                + head + "".join(body) + "</table>")

    # --- the multibody run ---------------------------------------------------------------
    async def _on_run(self, _event):
        scenario, units = self.scenario, self.units
        until_text = self.mb_until.value.strip()
        try:
            until = "ground" if until_text == "ground" else \
                check_duration("until", float(until_text))
        except ValueError:
            self.mb_status.object = (f"until = {until_text!r} is not allowed: must be a "
                                     f"number of seconds > 0 or 'ground'")
            return
        except ChutedynError as exc:
            self.mb_status.object = str(exc)
            return
        if not self.valid:
            self.mb_status.object = NOT_RUN
            return
        text = self.mb_altitude.value
        try:
            altitude = parse_quantity(text, "length")
            initial = InitialCondition.si(altitude=altitude)
        except (ChutedynError, ValueError) as exc:
            self.mb_status.object = html.escape(f"start altitude = {text!r}: {exc}", quote=False)
            return
        self.mb_button.disabled = True
        self.mb_busy.value = True
        self.mb_status.object = "running the multibody model and the dumbbell ..."
        tic = time.perf_counter()

        def work():
            mb = simulate(scenario, "multibody", until=until, initial=initial).series
            db = simulate(scenario, "dumbbell", until=until, initial=initial).series
            return mb, db

        try:
            mb, db = await asyncio.get_running_loop().run_in_executor(None, work)
        except ChutedynError as exc:
            self.mb_status.object = f"multibody run failed: {exc}"
            return
        finally:
            self.mb_button.disabled = not self.valid
            self.mb_busy.value = False
        self.multibody = mb
        self._show_runs(mb, db, units, tic)

    @_batched
    def _show_runs(self, mb, db, units, tic):
        for key, series in (("mb", mb), ("db", db)):
            self.src_mb[f"swing_{key}"].data = {"t": series.t,
                                                "y": series.value("swing", units)}
            self.src_mb[f"v1_{key}"].data = {"t": series.t, "y": series.value("v_PL_n1", units)}
            self.src_mb[f"v3_{key}"].data = {"t": series.t, "y": series.value("v_PL_n3", units)}
        self.fig_swing.yaxis.axis_label = f"swing [{mb.unit('swing', units)}]"
        self.fig_speed.yaxis.axis_label = f"velocity [{mb.unit('v_PL_n1', units)}]"
        tensions = [n for n in mb.names if n.startswith("T_")]
        self.src_tension.data = {"t": mb.t, **{n: mb.value(n, units) for n in tensions}}
        for k, n in enumerate(tensions):
            if n not in self._tension_lines:
                self.fig_tension.line("t", n, source=self.src_tension,
                                      color=COLORS[k % len(COLORS)], legend_label=n)
                self._tension_lines.add(n)
        if tensions:
            self.fig_tension.yaxis.axis_label = f"tension [{mb.unit(tensions[0], units)}]"
        self.download_mb.disabled = False
        self.mb_status.object = (f"<span class='mb-done'>multibody run done in "
                                 f"{time.perf_counter() - tic:.1f} s: {mb.t[-1]:.1f} s of "
                                 f"flight</span>")

    # --- downloads -----------------------------------------------------------------------
    def _toml_file(self):
        return io.StringIO(scenario_to_toml(self.scenario, self.units))

    def _csv_file(self):
        return io.StringIO(self.response.to_pandas(self.units).to_csv(index=False))

    def _mb_csv_file(self):
        if self.multibody is None:
            return io.StringIO("")
        return io.StringIO(self.multibody.to_pandas(self.units).to_csv(index=False))


def app(scenario, case=None, units="us"):
    """The page of one browser tab: a Panel layout.

    Parameters
    ----------
    scenario : Scenario
        The starting scenario.
    case : str, optional
        The preset ``scenario`` is (``"a"`` ... ``"f"``).
    units : {"us", "si"}
        The starting unit system.

    Returns
    -------
    panel.viewable.Viewable
    """
    import panel as pn

    explorer = Explorer(scenario, case, units)
    return pn.template.FastListTemplate(
        title=f"chutedyn explore: {scenario.name or 'scenario'}", main=[explorer.page],
        theme_toggle=False)


def serve(scenario, case=None, *, units="us", port=5006, host="127.0.0.1", show=True,
          allow_websocket_origin=()):
    """Serve the page on ``host:port`` until interrupted.

    Parameters
    ----------
    scenario : Scenario
        The starting scenario of every page.
    case : str, optional
        The preset ``scenario`` is.
    units : {"us", "si"}
        The starting unit system.
    port : int
        The port (0: a free one).
    host : str
        The address to bind; ``127.0.0.1`` (this machine only) unless told otherwise.
    show : bool
        Open the page in the browser.
    allow_websocket_origin : sequence of str
        Further ``host[:port]`` origins allowed to connect (behind a proxy).
    """
    import socket

    import panel as pn

    if port == 0:  # a free port, named in the allowed origins
        with socket.socket() as sock:
            sock.bind((host, 0))
            port = sock.getsockname()[1]
    origins = [f"{host}:{port}", f"localhost:{port}", f"127.0.0.1:{port}",
               *allow_websocket_origin]
    pn.serve(lambda: app(scenario, case, units), port=port, address=host, show=show,
             websocket_origin=origins, title="chutedyn explore", threaded=False,
             print_url=True)
