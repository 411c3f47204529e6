"""`python -m afms_cli` runs the command line."""

from afms_cli.cli import main

main()
