"""``python -m chutedyn`` runs the command line."""

from chutedyn.app.cli import run

run()
