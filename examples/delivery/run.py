"""``python examples/delivery/run.py``: the delivery robot's story (the same as
``python -m examples.delivery``, from any directory)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from examples.delivery import main  # noqa: E402

sys.exit(main())
