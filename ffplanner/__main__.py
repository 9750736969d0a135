"""``python -m ffplanner``: the command line."""

from ffplanner.cli import main

raise SystemExit(main())
