"""The old name of :mod:`uxo.world.controller`: the controllers with no reasoning.

``sneps.acting.scripted`` is a scripted *body*; this was a scripted *controller*, so it is
called :mod:`uxo.world.controller` now. Import from there.
"""

from uxo.world.controller import ClearReport, blow_up, clear_field

__all__ = ["ClearReport", "blow_up", "clear_field"]
