"""``chutedyn reproduce``: Table 3, the figures of Sec. IV and a report, in one command."""

from __future__ import annotations

import os
import time

from chutedyn.app.choices import REPRODUCE_T_END
from chutedyn.app.cli.common import (
    add_quiet_option,
    given,
    print_written,
    progress_printer,
    showing_defaults,
    value_shown,
)


def register(sub):
    p = sub.add_parser("reproduce", help="reproduce the paper's Table 3 and figures",
                       description="Write table3.csv/.md, the figures of Sec. IV (PNG) and "
                                   "report.md/report.html into DIR; print each of the paper's "
                                   "claims about a figure with whether the reproduction shows "
                                   "it. A claim not shown is a finding, not an error: the exit "
                                   "code is 0.",
                       formatter_class=showing_defaults(
                           t_end=value_shown(REPRODUCE_T_END)))
    p.add_argument("--out", default="report", metavar="DIR",
                   help="output folder, created if needed (default: report)")
    p.add_argument("--t-end", type=float, metavar="SECONDS",
                   help="time span of Figs. 4-10 [s]; Figs. 11-12 run to the ground")
    add_quiet_option(p)
    p.set_defaults(func=run)


def finding_line(finding, report) -> str:
    """One line: the figure, the paper's claim in its words, the verdict, the report section.

    Parameters
    ----------
    finding : chutedyn.app.reproduce.report.Finding
        The claim and what the reproduction measures.
    report : path
        The ``report.html`` the line points to.

    Returns
    -------
    str
        E.g. ``Fig. 4: "Oscillations in cases a, b and c are undamped; ..." - shown;
        see report.html#fig-4 (section "Figure 4")``.
    """
    from chutedyn.app.reproduce.report import figure_anchor

    verdict = "shown" if finding.holds else \
        f"not shown: {finding.gist or 'numbers in the report'}"
    return (f'Fig. {finding.figure}: "{finding.claim}" - {verdict}; see '
            f'{report}#{figure_anchor(finding.figure)} (section "Figure {finding.figure}")')


def run(args):
    # OpenBLAS's threads wait for work spinning: beside the second process that draws
    # Figs. 4-10 they would take its core (the periodogram of the Sec. IV.B fits, a
    # 1400 x 550 product, costs 2.5 times the CPU time with two of them); NumPy is not
    # imported yet, so this sets its threads
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from chutedyn.app.reproduce import reproduce
    from chutedyn.base.files import output_folder
    from chutedyn.base.limits import check_duration

    if args.t_end is not None:
        check_duration("--t-end", args.t_end)
    output_folder(args.out, "--out", create=False)
    start = time.perf_counter()
    paths = reproduce(args.out, progress=progress_printer(args), **given(args, t_end="t_end"))
    found = paths["findings"]
    for f in found:
        print(finding_line(f, paths["report_html"]))
    shown = sum(f.holds for f in found)
    missed = len(found) - shown
    summary = f"{len(found)} claims of the paper: {shown} shown, {missed} not shown"
    if missed:
        summary += (" (a claim not shown is a finding of the reproduction, not an error; "
                    "the report gives the numbers)")
    print(summary)
    print_written([paths["table3_csv"], paths["table3_md"], *paths["figures"].values(),
                   paths["report_md"], paths["report_html"]])
    print(f"reproduced in {time.perf_counter() - start:.1f} s")
    return 0
