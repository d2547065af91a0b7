"""Compiled shortcuts of the executive: the same semantics, fewer steps.

The switch: ``Executive(compiled=False)``, or ``SNEPS_COMPILED=0`` in the environment, turns
every shortcut off, so that the general path can be compared with the compiled one (the
tests run the same agents both ways and compare their records).
"""

from __future__ import annotations

import os

__all__ = ["compiled_plans"]

ENVIRONMENT = "SNEPS_COMPILED"
"""The environment variable that turns compiled plans off when it is ``0``."""


def compiled_plans() -> bool:
    """Are compiled plans on by default (``SNEPS_COMPILED`` is not ``0``)?"""
    return os.environ.get(ENVIRONMENT, "1").strip() not in ("0", "off", "no", "false")
