"""``python -m origaknit`` runs the command line."""

from .cli import main

main()
