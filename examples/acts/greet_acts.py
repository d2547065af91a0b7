"""Primitive acts for greet.snepslog, in Python: ``sneps run greet.snepslog --acts greet_acts.py``.

Each function is called with the act being performed (a term) and the acting executive;
``ACTS`` maps the names ``attach-primaction`` uses to them. This file is your own code,
named on the command line: ``sneps`` imports it; nothing in a SNePSLOG file is evaluated.
"""

from __future__ import annotations

from sneps.acting.executive import Executive
from sneps.terms import App, Term


def _words(act: Term) -> list[str]:
    args = act.args if isinstance(act, App) else ()
    return [getattr(a, "name", str(a)) for a in args]


def exclaim(act: Term, executive: Executive) -> None:
    """Print the act's arguments followed by an exclamation mark."""
    executive.emit({"type": "say", "text": " ".join(_words(act)) + "!"})


ACTS = {"exclaimfun": exclaim}
