"""``python -m ffplanner.cli``: the command line."""

from ffplanner.cli import main

raise SystemExit(main())
