"""How a term is printed: its canonical SNePSLOG text, made once and kept on the term.

A name is quoted (``|a b|``) when it is not an identifier or is a keyword of SNePSLOG; an
infix term (an entailment) is parenthesised as an argument; a set is printed sorted. The
functions here are :mod:`sneps.terms`'s (its terms' ``__str__`` and ``_render``).
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from .terms import All, AndOr, App, Entail, NExists, Not, Term, TermSet, Thresh, _set_text

_IDENT = re.compile(r"(?:[^\W\d]|\*)[\w\-*]*\Z")
_RESERVED = frozenset(
    {
        "and", "or", "nand", "nor", "xor", "iff", "andor", "thresh", "all", "nexists",
        "clearkb", "clear-infer", "perform", "define-frame", "list-asserted-wffs", "list-wffs",
        "set-mode-1", "set-mode-2", "set-mode-3",
        # SNePS 2.8's other command keywords (issue 15): a symbol so named is quoted
        "expert", "normal", "unlabeled", "copyright", "resetnet", "trace", "untrace",
        "describe-terms", "list-terms", "beliefs-about", "undefine-frame", "ask", "askifnot",
        "askwh", "askwhnot", "activate", "demo", "attach-primaction",
    }
)


def parts(t: Term) -> tuple[Term, ...]:
    """The terms ``t`` is made of, one level down (what its text is made of)."""
    if isinstance(t, (App, AndOr, Thresh)):
        return tuple(t.args)
    if isinstance(t, Not):
        return (t.arg,)
    if isinstance(t, TermSet):
        return tuple(t.items)
    if isinstance(t, Entail):
        return (*t.ants, *t.cqs)
    if isinstance(t, All):
        return (*t.vars, t.body)
    if isinstance(t, NExists):
        return (*t.vars, *t.ants, *t.cqs)
    return ()


_NAMES: dict[str, str] = {}


def _name(functor: str) -> str:
    found = _NAMES.get(functor)
    if found is not None:
        return found
    if _IDENT.match(functor) and functor not in _RESERVED:
        found = functor
    else:
        escaped = functor.replace("\\", "\\\\").replace("|", "\\|")
        found = f"|{escaped}|"
    if len(_NAMES) < 100_000:
        _NAMES[functor] = found
    return found


def _app_text(t: App, depth: int) -> str | None:
    """Render (and keep) the text of ``t``, and of the functional terms in it ``depth`` deep.

    What ``str`` gives, without its stack: most terms are a few applications of constants.
    None when a functional term deeper than that is not rendered yet (``str`` then renders
    with its stack).
    """
    args = t.args
    if len(args) == 2:  # (the commonest: two arguments, neither infix)
        a, b = args
        x, y = a._text, b._text
        if x is None and type(a) is App:
            inner = a.args
            if len(inner) == 2:  # (its text made here when its arguments have theirs)
                c, d = inner
                u, v = c._text, d._text
                if (u is not None and v is not None and type(c) is not Entail
                        and type(d) is not Entail):
                    x = f"{_NAMES.get(a.functor) or _name(a.functor)}({u}, {v})"
                    _set_text(a, x)
            if x is None:
                x = _app_text(a, depth - 1) if depth else None
                if x is None:
                    return None
        if y is None and type(b) is App:
            y = _app_text(b, depth - 1) if depth else None
            if y is None:
                return None
        if x is not None and y is not None and type(a) is not Entail and type(b) is not Entail:
            text = f"{_NAMES.get(t.functor) or _name(t.functor)}({x}, {y})"
            _set_text(t, text)
            return text
    texts = []
    for a in args:
        x = a._text
        if x is None:
            if type(a) is App:
                x = _app_text(a, depth - 1) if depth else None
                if x is None:
                    return None
            else:
                x = str(a)
        texts.append(f"({x})" if type(a) is Entail else x)
    name = _NAMES.get(t.functor) or _name(t.functor)
    text = f"{name}({', '.join(texts)})"
    _set_text(t, text)
    return text


def _is_infix(t: Term) -> bool:
    return isinstance(t, Entail)


def _arg(t: Term) -> str:
    return f"({t})" if _is_infix(t) else str(t)


def _tight(t: Term) -> str:
    return f"({t})" if _is_infix(t) else str(t)


def _side(items: frozenset[Term]) -> str:
    if len(items) == 1:
        (only,) = items
        return _tight(only)
    return _braces(items)


def andor_word(lo: int, hi: int, n: int) -> str:
    """How ``andor(lo, hi)`` of ``n`` members is written (``and``, ``or``, ``nor``, ...)."""
    if lo == n and hi == n:
        return "and"
    if lo == 1 and hi == n:
        return "or"
    if lo == 0 and hi == 0:
        return "nor"
    if lo == 1 and hi == 1:
        return "xor"
    if lo == 0 and hi == n - 1:
        return "nand"
    return f"andor({lo}, {hi})"


def _braces(items: Iterable[Term]) -> str:
    return "{" + ", ".join(_arg(a) for a in sorted(items, key=str)) + "}"
