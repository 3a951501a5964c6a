"""``chutedyn derive``: the dumbbell's equations of motion by Kane's method (Eqs. 13-32)."""

from __future__ import annotations

from chutedyn.model.choices import DEFAULT_EQUATION_FORMAT, EQUATION_FORMATS


def register(sub):
    p = sub.add_parser("derive", help="equations of motion derived symbolically (Kane's method)",
                       description="Derive the dumbbell's equations of motion with "
                                   "sympy.physics.mechanics (Kane's method) and print "
                                   "Eq. 13 (n1, n3), Eq. 16, Eq. 29 and its b and omega_n^2 "
                                   "(Eqs. 31-32).")
    p.add_argument("--format", choices=EQUATION_FORMATS, default=DEFAULT_EQUATION_FORMAT,
                   help="text: plain text, one line per equation; latex: LaTeX (default: text)")
    p.set_defaults(func=run)


def run(args):
    # sympy is imported only when this command runs, not by the rest of the CLI
    from chutedyn.simulation.symbolic import render_equations

    print(render_equations(args.format))
    return 0
