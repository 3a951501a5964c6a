"""``chutedyn reproduce``: every table and figure of the paper's Sec. IV, one command.

Writes Table 3 (CSV and Markdown), Figs. 4-10 (closed form, Sec. IV.A), Figs. 11-12
(dumbbell and multibody simulations, Sec. IV.B) as PNG, and ``report.md``/``report.html``.
"""

from __future__ import annotations

import time

from chutedyn.app.choices import REPRODUCE_T_END
from chutedyn.base.progress import Progress, no_progress

NOTES = [
    "**Gravity.** Table 2 does not state g. The printed L_L of every case and R_L = 114.43 ft "
    "are reproduced to two decimals only for 32.16999 ≤ g ≤ 32.17243 ft/s²; the standard "
    "32.174 ft/s² would print 174.03 and 135.53 ft for cases b and f. chutedyn's presets use "
    "g = 32.17 ft/s².",
    "**Dynamic pressure.** Our q∞ follows from equilibrium, W_tot = 2 q∞ S_ref C_A "
    "(Sec. III.E): 1.196 lbf/ft² for C_A = 0.85 and 2.391 lbf/ft² for C_A = 0.425. The paper's "
    "printed q∞ for case f agrees; for cases a-e it differs by -0.5 % to +1.6 % and varies with "
    "C_Nα, which no equation of the paper does: those values presumably come from the "
    "simulations of Sec. IV.B. q∞ does not enter Eq. 41, so L_L is unaffected; chutedyn keeps "
    "the equilibrium value, which is the one the analysis (Eqs. 27-28) uses.",
    "**Figures 4-10.** θ0 = 0, θ̇0 = 0.0873 rad/s, r(0) = −(10 n1 + 4270 n3) ft, "
    "v(0) = −20 n1 + 20 n3 ft/s; the paper does not print its time span, we show 0-60 s "
    "(four to five periods). θ, θ̇, θ̈ from the closed form (Eqs. 33, 44, 29); "
    "A_x = W_tot, A_z from Eq. 26.",
    "**Figures 11-12.** The Sec. IV.B start: r(0) = −4500 n3 ft, θ0 = 0, θ̇0 = 0.02 rad/s, "
    "v_B*(0) = −5.94 n1 + 33.67 n3 ft/s (−8.3351 n1 + 47.27 n3 for case f), constant density "
    "ρ = 2q∞/V∞², no wind, linear C_N about α0 = 10°. Black: the paper's dumbbell (Eq. 29 with "
    "Eq. 13, A_x = W_tot, A_z from Eq. 26). Blue: chutedyn's multibody model in place of "
    "CAPDYN and FAST (particle capsule, two canopies on elastic tension-only risers, 10° "
    "flyout; docs/multibody.md). Grey: the nonlinear dumbbell (Eqs. 13, 16 with α from Eq. 22 "
    "at the instantaneous state). All run until the multibody capsule lands.",
]


def _section_4a(out, t_end: float, progress) -> tuple[dict, list]:
    """Sec. IV.A, in the second process of :func:`reproduce`: the closed-form responses,
    Figs. 4-10 (``progress("Fig. N")`` before each) and the findings of Sec. IV.A;
    ``({num: path}, [Finding, ...])``."""
    from chutedyn.app.reproduce.figures_sec4a import FIGURES
    from chutedyn.app.reproduce.findings_sec4a import findings
    from chutedyn.app.reproduce.sec4a import sec4a_responses
    from chutedyn.base.units import ureg
    from chutedyn.linear.analysis import analyze
    from chutedyn.model.presets import preset

    responses = sec4a_responses(t_end)
    figures = {}
    for num, draw in FIGURES.items():
        progress(f"Fig. {num}")
        figures[num] = draw(responses, out / f"fig{num:02d}.png")
    L_ft = ureg.Quantity(preset("a").system.riser_length, "m").to("ft").magnitude
    L_L = {c: float(analyze(preset(c)).value("L_L", "us")) for c in responses}
    return figures, findings(responses, L_L, L_ft)


def reproduce(out_dir, *, t_end: float = REPRODUCE_T_END, progress: Progress = no_progress) -> dict:
    """Write Table 3, Figs. 4-10 and the report into ``out_dir``; return the paths.

    Sec. IV.A (its closed-form responses and Figs. 4-10) is computed and drawn in a second
    process (:class:`chutedyn.base.background.Background`) while this one writes Table 3,
    runs the simulations of Sec. IV.B and draws Figs. 11-12. That process is started with
    multiprocessing's ``spawn``, which imports the main module: a script that calls this
    calls it under ``if __name__ == "__main__":`` (from its top level outside that block
    the call is refused, :mod:`chutedyn.base.spawning`).

    Parameters
    ----------
    out_dir : path
        Output folder (created if needed).
    t_end : float
        Time span of Figs. 4-10 [s].
    progress : Progress, optional
        ``progress(done, total, message)`` before each stage and each figure
        (:mod:`chutedyn.base.progress`), the message as ``"fig 7/9: Fig. 10"``; the command
        line prints it on standard error.

    Returns
    -------
    dict
        ``{"table3_csv", "table3_md", "figures": {num: path}, "report_md", "report_html",
        "findings"}``.
    """
    from chutedyn.base.background import Background
    from chutedyn.base.files import output_folder

    start = time.perf_counter()
    out = output_folder(out_dir)
    with Background(_section_4a, out, t_end, what="Sec. IV.A (Figs. 4-10)",
                    entry="chutedyn.app.reproduce.reproduce") as sec4a:
        return _beside_section_4a(out, sec4a, progress, start)


def _beside_section_4a(out, sec4a, progress, start: float) -> dict:
    """:func:`reproduce` while ``sec4a`` (a :class:`~chutedyn.base.background.Background`
    of :func:`_section_4a`) runs: Table 3, Sec. IV.B and the report."""
    # imported here, while the second process starts (it imports this package without them)
    from chutedyn.app.reproduce.figures_sec4a import CAPTIONS, FIGURES
    from chutedyn.app.reproduce.figures_sec4b import CAPTIONS as CAPTIONS_SEC4B
    from chutedyn.app.reproduce.figures_sec4b import FIGURES as FIGURES_SEC4B
    from chutedyn.app.reproduce.findings_sec4b import sec4b_findings
    from chutedyn.app.reproduce.report import write_report
    from chutedyn.app.reproduce.sec4b import sec4b_runs
    from chutedyn.app.reproduce.table3 import table3_markdown, table3_rows, write_table3_csv
    from chutedyn.base.files import write_text, written

    total = len(FIGURES) + len(FIGURES_SEC4B)
    count = iter(range(1, total + 1))
    steps = iter(range(total + 3))  # the figures, Sec. IV.A, Sec. IV.B and the report

    def say(message):
        progress(next(steps), total + 3, message)

    def figure(message):
        say(f"fig {next(count)}/{total}: {message}")

    say("Table 3 and the closed-form responses of cases a-e (Sec. IV.A)")
    rows = table3_rows()
    csv_path = out / "table3.csv"
    with written(csv_path) as tmp:
        write_table3_csv(rows, tmp)
    table_md = table3_markdown(rows)
    md_path = write_text(out / "table3.md", table_md + "\n")
    sec4a.relay(figure)
    say("simulations of Sec. IV.B (dumbbell, nonlinear dumbbell, multibody)")
    runs = sec4b_runs()
    figures_sec4b = {}
    for num, draw in FIGURES_SEC4B.items():
        sec4a.relay(figure)
        figure(f"Fig. {num}")
        figures_sec4b[num] = draw(runs, out / f"fig{num:02d}.png")
    found_sec4b = sec4b_findings(runs)
    figures, found = sec4a.result(figure)
    figures.update(figures_sec4b)
    found += found_sec4b
    say("report")
    report_md, report_html = write_report(
        out, table_md=table_md, figures=figures, captions={**CAPTIONS, **CAPTIONS_SEC4B},
        findings=found, notes=NOTES, elapsed_s=time.perf_counter() - start)
    return {"table3_csv": csv_path, "table3_md": md_path, "figures": figures,
            "report_md": report_md, "report_html": report_html, "findings": found}
