"""Primitive acts for primacts.snlog, named by its ``attach-primaction``s."""

from __future__ import annotations

from sneps.acting.executive import Executive
from sneps.terms import App, Term


def shout(act: Term, executive: Executive) -> None:
    """Print the act's argument followed by an exclamation mark."""
    arg = act.args[0] if isinstance(act, App) and act.args else act
    executive.emit({"type": "say", "text": f"{getattr(arg, 'name', arg)}!"})


def report(act: Term, executive: Executive) -> None:
    """Say where the agent is."""
    executive.emit({"type": "say", "text": "I'm here."})


ACTS = {"shoutAction": shout, "reportAction": report}
