"""``python -m uxo``: the same as the ``uxo`` command."""

from uxo.cli import main

raise SystemExit(main())
