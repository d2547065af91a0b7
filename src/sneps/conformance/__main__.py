"""``python -m sneps.conformance``."""

from . import main

raise SystemExit(main())
