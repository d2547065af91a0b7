"""What both SNePSLOG parsers share: the connectives' terms, names as written, counts.

Nothing here imports lark: the hand-written parser (:mod:`sneps.snepslog.fast`) and the
grammar's callbacks (:mod:`sneps.snepslog.builder`) build the same terms with these.
"""

from __future__ import annotations

import re
from operator import itemgetter

from sneps.terms import AndOr, Not, Term, Thresh, andor, members, neg

__all__ = ["MAX_COUNT_DIGITS", "and_", "andor_term", "brief", "count", "count_value",
           "or_", "unquote"]

_ESCAPE = re.compile(r"\\(.)", re.S)
_ESCAPED = itemgetter(1)  # what an escape stands for (much faster than a template "\1")
_WHOLE = re.compile(r"-?[0-9]+")
MAX_COUNT_DIGITS = 18  # digits of a count (andor, thresh, nexists, i=>): more is refused


def unquote(text: str) -> str:
    r"""The body of a ``"string"`` or ``|identifier|``, with ``\c`` read as ``c``."""
    body = text[1:-1]
    return _ESCAPE.sub(_ESCAPED, body) if "\\" in body else body


def brief(text: str) -> str:
    """``text`` as quoted in a message: at most 24 characters."""
    return text if len(text) <= 24 else text[:21] + "..."


def count_value(value: str) -> int | str:
    """The whole number ``value`` denotes, a count of arguments; else why it is refused.

    The refusal is ``"whole"`` (not a whole number) or ``"digits"`` (more than
    :data:`MAX_COUNT_DIGITS` digits).
    """
    if not _WHOLE.fullmatch(value):
        return "whole"
    sign, digits = ("-", value[1:]) if value.startswith("-") else ("", value)
    digits = digits.lstrip("0") or "0"
    if len(digits) > MAX_COUNT_DIGITS:
        return "digits"
    return int(sign + digits)


def count(args: list[Term]) -> int:
    """The number of distinct members of a connective's arguments (sets flattened)."""
    out: set[Term] = set()
    for a in args:
        out.update(members(a))
    return len(out)


def andor_term(lo: int, hi: int, args: list[Term]) -> Term:
    """``andor(lo, hi){args}``, where ``andor(0, 0){P}`` is ``neg(P)``.

    For a connective P that is its dual (``~and{...}`` is ``thresh(n, n){...}``), as it
    reads back from str().
    """
    t = andor(lo, hi, args)
    if isinstance(t, Not) and isinstance(t.arg, (AndOr, Thresh)):
        return neg(t.arg)
    return t


def and_(args: list[Term]) -> Term:
    """``and{args}``."""
    n = count(args)
    return andor_term(n, n, args)


def or_(args: list[Term]) -> Term:
    """``or{args}``."""
    return andor_term(1, count(args), args)
