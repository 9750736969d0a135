"""``python -m ffplanner.cli``: the command line, quiet on Ctrl-C from its first moment
(:mod:`ffplanner.output.startup`)."""

from ffplanner.output.startup import exit_quietly_on_signals

exit_quietly_on_signals()  # before the heavy imports: a Ctrl-C now is one line, exit 130

from ffplanner.cli import main  # noqa: E402 - after the signal handler, on purpose

raise SystemExit(main())
