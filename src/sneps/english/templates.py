"""Templates: a lexicon's phrases as words and slots for a term's arguments.

A template is written as plain text in which ``{0}``, ``{1}``... stand for the arguments
of the term, in the order their variables first occur in the entry's pattern; an argument
of kind ``act`` may carry a form: ``{0:progressive}``, ``{0:past}``, ``{0:base}`` (the
default). The format is described in ``docs/lexicon.md``.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

__all__ = ["ACT_FORMS", "ACT_KIND", "NUMBER_KIND", "ROLE_KIND", "Form", "Slot", "Template"]


class Form(StrEnum):
    """A form an act is said in: "going to Z1", "going to Z1", "went to Z1", "go to Z1"."""

    PROGRESSIVE = "progressive"
    GERUND = "gerund"
    PAST = "past"
    BASE = "base"


#: The forms an act can be described in.
ACT_FORMS: tuple[str, ...] = tuple(f.value for f in Form)

ACT_KIND = "act"
"""The kind of an argument that is itself an act (``Failed(Goto(Z3))``)."""

NUMBER_KIND = "number"
"""The kind of an argument said as a number of digits (``Wait(10)``: "wait 10 seconds")."""

ROLE_KIND = "role"
"""The kind of the roles of ``[roles]`` as arguments (``At(drop-off)``)."""


@dataclass(frozen=True)
class Slot:
    """A hole in a template: the ``index``-th argument, in ``form`` when it is an act."""

    index: int
    form: str | None = None


Template = tuple[str | Slot, ...]
"""A template: words (as written) and slots."""
