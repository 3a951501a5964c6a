"""``chutedyn reproduce``: Table 3, the figures of Sec. IV and a report, in one command."""

from __future__ import annotations

import time


def register(sub):
    p = sub.add_parser("reproduce", help="reproduce the paper's Table 3 and figures",
                       description="Write table3.csv/.md, the figures of Sec. IV (PNG) and "
                                   "report.md/report.html into DIR.")
    p.add_argument("--out", default="report", metavar="DIR",
                   help="output folder, created if needed (default: report)")
    p.add_argument("--t-end", type=float, default=60.0, metavar="SECONDS",
                   help="time span of Figs. 4-10 [s] (default 60; Figs. 11-12 run to the "
                        "ground)")
    p.set_defaults(func=run)


def run(args):
    from ..files import output_folder
    from ..limits import check_duration
    from ..reproduce import reproduce

    check_duration("--t-end", args.t_end)
    output_folder(args.out, "--out")
    start = time.perf_counter()
    paths = reproduce(args.out, t_end=args.t_end)
    for f in paths["findings"]:
        print(f"Fig. {f.figure}: {'shows' if f.holds else 'DOES NOT show'} the paper's claim")
    print(f"wrote {paths['report_md']} and {paths['report_html']} "
          f"({len(paths['figures'])} figures) in {time.perf_counter() - start:.1f} s")
    return 0
