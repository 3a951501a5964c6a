"""``python -m chutedyn`` runs the command line."""

from .cli import run

run()
