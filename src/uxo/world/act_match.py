"""Which acts a fault's ``on = "PHASE:PATTERN"`` names: matching on act terms, not text.

The PATTERN, read as a SNePSLOG term (``Goto(Z1)``) or a bare name (``Goto``, ``Hide``),
matches an act when it is the act's term or any sub-term of it, a function's name counting
as a sub-term, compared case-insensitively: ``Goto`` and ``goto(z1)`` match ``Goto(Z1)``, and
so does ``Z1``; ``Hide`` matches ``Hide`` but not ``Goto(Hide-out)``; ``to(Z1)`` matches
nothing (it is only a piece of the text ``Goto(Z1)``).

Everything here is a pure function of strings; parsing is cached, since the body asks at
every start and end of an act.
"""

from __future__ import annotations

import functools
import re

from sneps.errors import SnepsError
from sneps.terms import App, Term, parts

__all__ = ["act_matches", "pattern_key", "read_term", "sub_terms"]

# A bare name: what SNePSLOG reads as an identifier (a reserved word such as ``and`` too,
# which the term parser would refuse: as a bare name it is still a name).
_BARE = re.compile(r"(?:[^\W\d]|\*)[\w\-*]*\Z")


@functools.lru_cache(maxsize=1024)
def read_term(text: str) -> Term | None:
    """``text`` read as one SNePSLOG term, or ``None`` when it is not one."""
    from sneps.snepslog import parse

    try:
        commands = parse(f"{text}.", file="<act>")
    except (SnepsError, RecursionError, ValueError):
        return None
    if len(commands) != 1 or commands[0].kind != "assert" or commands[0].term is None:
        return None
    return commands[0].term


# A name inside a pattern, for quoting the ones SNePSLOG reserves (``and`` -> ``|and|``).
_NAME = re.compile(r"\|[^|]*\||(?:[^\W\d]|\*)[\w\-*]*")


def _quoted(text: str) -> str:
    """``text`` with every name that SNePSLOG prints quoted written quoted.

    ``Goto(and)`` is ``Goto(|and|)``, the way an act on a zone named ``and`` prints.
    """
    from sneps.terms import sym

    return _NAME.sub(lambda m: m[0] if m[0].startswith("|") else str(sym(m[0])), text)


@functools.lru_cache(maxsize=1024)
def pattern_key(pattern: str) -> str | None:
    """The pattern's canonical, lower-cased form (what sub-terms are compared with).

    ``None`` when it is neither a SNePSLOG term nor a bare name (it can match no act).

    Names are taken as written, reserved words too: ``Goto(and)`` and ``and`` name the act
    ``Goto(|and|)`` on a zone named ``and``.
    """
    text = pattern.strip()
    if not text:
        return None
    term = read_term(text)
    if term is None:
        term = read_term(_quoted(text))
    if term is not None:
        return _key(term)
    if _BARE.match(text):
        return text.lower()
    return None


def _key(t: Term) -> str:
    """``t`` printed, lower-cased, with SNePSLOG's quotes of reserved words left out.

    So ``GOTO(AND)`` compares equal to ``Goto(|and|)``.
    """
    return str(t).lower().replace("|", "")


@functools.lru_cache(maxsize=1024)
def sub_terms(act: str) -> frozenset[str]:
    """Every sub-term of the act term ``act``, canonical and lower-cased.

    Itself included, and the names of its functions; just ``act`` lower-cased when it does not
    parse.
    """
    term = read_term(act)
    if term is None:
        return frozenset({act.strip().lower().replace("|", "")})
    out: set[str] = set()
    todo = [term]
    while todo:
        t = todo.pop()
        out.add(_key(t))
        if isinstance(t, App):
            out.add(t.functor.lower())
        todo.extend(parts(t))
    return frozenset(out)


def act_matches(pattern: str, act: str) -> bool:
    """Whether the fault pattern ``pattern`` names the act whose SNePSLOG term is ``act``.

    The pattern is the text after ``start:`` or ``end:``; see the module's docstring.
    """
    key = pattern_key(pattern)
    return key is not None and key in sub_terms(act)
