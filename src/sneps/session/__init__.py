"""Running SNePSLOG commands: the engine behind ``sneps run`` and the ``: `` prompt.

A :class:`Session` (:mod:`.core`) owns a knowledge base and its reasoner and carries out
parsed :class:`~sneps.snepslog.Command` objects one by one, each by the handler registered
for its kind (:mod:`.commands`, :mod:`.commands_snebr`). Everything it has to say goes out
as :class:`Record` objects (:mod:`.record`) through one callback; :mod:`.printing` prints
wffs as SNePS 2.8 does; :mod:`.acts` loads primitive acts written in Python.
"""

from __future__ import annotations

from .acts import BUILTIN_ACTS, PrimitiveAct, entry_point_acts, load_acts
from .commands import COMMANDS, COPYRIGHT, handles
from .core import Session
from .printing import origin_sets
from .record import Emit, Record

__all__ = [
    "BUILTIN_ACTS", "COMMANDS", "COPYRIGHT", "Emit", "PrimitiveAct", "Record", "Session",
    "entry_point_acts", "handles", "load_acts", "origin_sets",
]
