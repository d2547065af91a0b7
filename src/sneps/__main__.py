"""``python -m sneps``: the same as the ``sneps`` command."""

from sneps.cli import main

raise SystemExit(main())
