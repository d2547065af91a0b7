"""``python -m examples.delivery``: the delivery robot's story."""

import sys

from . import main

sys.exit(main())
