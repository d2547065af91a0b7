"""Literal keys: how a proposition is indexed and how its changes are counted.

:func:`literal_key` gives a literal's ``(negated, functor, arity)``, the key of the
knowledge base's indexes and of the rules' trigger and conclusion indexes;
:func:`change_keys` and :func:`dependency_key` the keys under which a change of a literal is
counted and a cached answer depends (see :class:`~sneps.kb.KnowledgeBase`'s ``changed``);
:func:`distribution` the atoms a set argument distributes to.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable
from typing import TypeVar

from .terms import App, Constant, Not, Term, TermSet, app

__all__ = [
    "ChangeKey", "Key", "change_keys", "count_change", "count_new_change", "dependency_key",
    "distribution", "literal_key",
]

Key = tuple[bool, str, int]
ChangeKey = tuple[str, ...]


V = TypeVar("V")
_MEMO_LIMIT = 1_000_000  # terms whose keys are remembered (terms are interned and immutable)
_LITERAL_KEYS: dict[Term, Key | None] = {}
_CHANGE_KEYS: dict[Term, tuple[ChangeKey, ...]] = {}


def _remember(table: dict[Term, V], compute: Callable[[Term], V], t: Term) -> V:
    """``compute(t)``, kept in ``table`` (while it is not too big)."""
    value = compute(t)
    if len(table) < _MEMO_LIMIT:
        table[t] = value
    return value


_UNKNOWN = ("?",)  # (not a key: what a table gives for a term not yet in it)


def literal_key(t: Term) -> Key | None:
    """``(negated, functor, arity)`` of a literal, or None for anything else."""
    k = type(t)
    if k is App:  # (made at once: cheaper than remembering it)
        return (False, t.functor, len(t.args))  # type: ignore[attr-defined]
    if k is Not and type(t.arg) is App:  # type: ignore[attr-defined]
        return (True, t.arg.functor, len(t.arg.args))  # type: ignore[attr-defined]
    found = _LITERAL_KEYS.get(t, _UNKNOWN)
    if found is _UNKNOWN:
        return _remember(_LITERAL_KEYS, _literal_key, t)
    return found  # type: ignore[return-value]


def _literal_key(t: Term) -> Key | None:
    negated = False
    if isinstance(t, Not):
        negated = True
        t = t.arg
    if isinstance(t, App):
        return (negated, t.functor, len(t.args))
    if isinstance(t, Constant):
        return (negated, t.name, 0)
    return None


def _head(t: Term) -> str | None:
    if isinstance(t, App):
        return t.functor
    if isinstance(t, Constant):
        return t.name
    return None


def change_keys(t: Term) -> tuple[ChangeKey, ...]:
    """The keys under which a change of the literal ``t`` is counted.

    Its predicate ``(functor, arity)`` and, when it has arguments, the predicate with the
    head of its first argument (``("Holds", "2", "abandon")`` for ``Holds(abandon(a),
    NOW)``), so that a cached answer about ``Holds(abandon(?x), NOW)`` outlives a change of
    ``Holds(p-higher(a, b), NOW)``. A set in first place counts under each of its members'
    heads. Nothing for a non-literal.
    """
    found = _CHANGE_KEYS.get(t)
    if found is None:  # (what _remember does, without its call)
        found = _change_keys(t)
        if len(_CHANGE_KEYS) < _MEMO_LIMIT:
            _CHANGE_KEYS[t] = found
    return found


_ARITIES = tuple(str(n) for n in range(16))  # (an arity's text, without a call to str)


def count_change(changed: dict[ChangeKey, int], t: Term, version: int) -> None:
    """Count a change of the literal ``t`` at ``version`` under each of its :func:`change_keys`.

    Those kept for it, when a question or a change asked for them before; else, for a
    literal whose first argument is a constant or a functional term (the commonest), its two
    keys made at once (and kept, as :func:`change_keys` keeps them), without its calls.
    """
    found = _CHANGE_KEYS.get(t)
    if found is None:
        count_new_change(changed, t, version)
    else:
        for key in found:
            changed[key] = version


def count_new_change(changed: dict[ChangeKey, int], t: Term, version: int) -> None:
    """:func:`count_change` for a literal none of whose keys are kept."""
    if type(t) is App:
        args = t.args
        n = len(args)
        first = args[0] if 0 < n < 16 else None
        k = type(first)
        if k is Constant or k is App:
            f, arity = t.functor, _ARITIES[n]
            pred = (f, arity)
            changed[pred] = version
            second = (f, arity, first.name if k is Constant else first.functor)  # type: ignore[union-attr]
            changed[second] = version
            if len(_CHANGE_KEYS) < _MEMO_LIMIT:
                _CHANGE_KEYS[t] = (pred, second)
            return
    for key in change_keys(t):
        changed[key] = version


def _change_keys(t: Term) -> tuple[ChangeKey, ...]:
    if type(t) is App:  # (the common case)
        args = t.args
        n = len(args)
        first = args[0] if args else None
        if first is None or type(first) is Constant:
            arity = _ARITIES[n] if n < 16 else str(n)
            pred = (t.functor, arity)
            return (pred,) if first is None else (pred, (t.functor, arity, first.name))
        if type(first) is App:
            arity = _ARITIES[n] if n < 16 else str(n)
            return ((t.functor, arity), (t.functor, arity, first.functor))
    if isinstance(t, Not):
        t = t.arg
    if isinstance(t, Constant):
        return ((t.name, "0"),)
    if not isinstance(t, App):
        return ()
    pred = (t.functor, str(len(t.args)))
    first = t.args[0] if t.args else None
    if isinstance(first, TermSet):
        heads = {h for m in first.items if (h := _head(m)) is not None}
        return (pred, *((*pred, h) for h in sorted(heads)))
    h = None if first is None else _head(first)
    return (pred,) if h is None else (pred, (*pred, h))


def dependency_key(pattern: Term) -> ChangeKey | None:
    """The change key an answer about the literal ``pattern`` depends on.

    The predicate with the head of its first argument when that is known (a constant, or a
    function term even with variables inside), else the predicate alone. None for a
    non-literal.
    """
    atom = pattern.arg if type(pattern) is Not else pattern
    keys = _CHANGE_KEYS.get(atom) or change_keys(atom)
    if not keys:
        return None
    if type(atom) is App and atom.args and type(atom.args[0]) is TermSet:
        return keys[0]
    return keys[-1]


def distribution(p: Term) -> list[Term]:
    """The atoms a set argument distributes to.

    ``P({a, b}, c)`` gives ``P(a, c)`` and ``P(b, c)``; an atom with no set argument gives
    nothing.
    """
    if type(p) is not App or TermSet not in map(type, p.args):
        return []
    choices = [sorted(a.items, key=str) if isinstance(a, TermSet) else [a] for a in p.args]
    return [app(p.functor, *combo) for combo in itertools.product(*choices)]
