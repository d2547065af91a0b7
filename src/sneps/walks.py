"""What a term is and holds: literal or rule, its free variables, substitution in it."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator

from .formulas import _andor, _thresh, entail, forall, nexists
from .terms import (
    _APPS,
    All,
    AndOr,
    App,
    Constant,
    Entail,
    NExists,
    Not,
    Term,
    TermSet,
    Thresh,
    Variable,
    app,
    app0,
    neg,
    parts,
    tset,
)

__all__ = [
    "act_name", "atom_of", "instantiator", "is_literal", "is_rule", "rebuild", "substitute",
    "subterms", "variables",
]


# --------------------------------------------------------------------------- queries


def is_literal(t: Term) -> bool:
    """An atomic proposition or the negation of one (what the belief indexes hold)."""
    if isinstance(t, Not):
        t = t.arg
    return isinstance(t, (App, Constant))


def is_rule(t: Term) -> bool:
    """A connective or quantified proposition, which inference uses as a rule."""
    return isinstance(t, (AndOr, Thresh, Entail, All, NExists)) or (
        isinstance(t, Not) and not is_literal(t)
    )


def act_name(t: Term) -> str:
    """The name of an act or predicate: ``Goto`` for ``Goto(Z4)``, ``Search`` for ``Search``."""
    if isinstance(t, App):
        return t.functor
    if isinstance(t, Constant):
        return t.name
    return str(t)


def atom_of(t: Term) -> Term:
    """The atom of a literal: ``P`` for both ``P`` and ``~P``."""
    return t.arg if isinstance(t, Not) else t


def subterms(terms: Iterable[Term]) -> Iterator[Term]:
    """``terms`` and every term inside them, at any depth, each once (an iterative walk)."""
    seen: set[Term] = set()
    stack = list(terms)
    while stack:
        u = stack.pop()
        if u in seen:
            continue
        seen.add(u)
        yield u
        stack.extend(parts(u))


def variables(t: Term) -> Iterator[Variable]:
    """The free variables of ``t``, each once, in order of first occurrence."""
    return _walk(t, frozenset(), set())


def _walk(u: Term, bound: frozenset[Term], seen: set[Term]) -> Iterator[Variable]:
    """:func:`variables` of ``u`` not in ``bound`` nor ``seen``, added to ``seen``.

    (A function of the module, not a closure referring to itself: a walk leaves no cycle
    for the collector.)
    """
    if isinstance(u, Variable):
        if u not in bound and u not in seen:
            seen.add(u)
            yield u
        return
    children, binds = _scoped_parts(u)
    inner = bound | binds if binds else bound
    for c in children:
        yield from _walk(c, inner, seen)


def _scoped_parts(u: Term) -> tuple[Iterable[Term], frozenset[Term]]:
    """The parts of ``u`` in the order their variables are listed, and the variables it binds.

    The variables are those ``u`` binds in the parts.
    """
    if isinstance(u, App):
        return u.args, frozenset()
    if isinstance(u, TermSet):
        return list(u), frozenset()
    if isinstance(u, Not):
        return (u.arg,), frozenset()
    if isinstance(u, (AndOr, Thresh)):
        return sorted(u.args, key=str), frozenset()
    if isinstance(u, Entail):
        return [*sorted(u.ants, key=str), *sorted(u.cqs, key=str)], frozenset()
    if isinstance(u, All):
        return (u.body,), frozenset(u.vars)
    if isinstance(u, NExists):
        return [*sorted(u.ants, key=str), *sorted(u.cqs, key=str)], frozenset(u.vars)
    return (), frozenset()


def substitute(t: Term, s: dict[Variable, Term]) -> Term:
    """``t`` with each free variable in ``s`` replaced by its value."""
    if not s:
        return t
    cls = type(t)
    if cls is Variable:
        assert isinstance(t, Variable)
        return s.get(t, t)
    if cls is Constant or t._ground or (t._ground is None and t.is_ground):
        return t
    if cls is App:
        args = t.args  # type: ignore[attr-defined]
        new = [
            a if (k := type(a)) is Constant else s.get(a, a) if k is Variable
            else substitute(a, s)
            for a in args
        ]
        for x, y in zip(new, args):  # noqa: B905 (new: one term per argument)
            if x is not y:
                return app(t.functor, *new)  # type: ignore[attr-defined]
        return t
    if isinstance(t, (All, NExists)):
        inner = {k: v for k, v in s.items() if k not in t.vars}
        return rebuild(t, lambda a: substitute(a, inner))
    return rebuild(t, lambda a: substitute(a, s))


def rebuild(t: Term, f: Callable[[Term], Term]) -> Term:
    """``t`` with each of its parts ``p`` replaced by ``f(p)``, one level down.

    A term of the same kind (an ``all``'s or ``nexists``'s variables kept), ``t`` itself when
    it has no parts (a constant or a variable). The walks that replace leaves are written
    with it: :func:`substitute`, and :meth:`sneps.wffnames.WffTable.resolve`.
    """
    if isinstance(t, App):
        args = [f(a) for a in t.args]
        if all(x is y for x, y in zip(args, t.args)):  # noqa: B905 (one per argument)
            return t
        return app(t.functor, *args) if args else app0(t.functor)
    if isinstance(t, TermSet):
        return tset(f(a) for a in t.items)
    if isinstance(t, Not):
        return neg(f(t.arg))
    if isinstance(t, AndOr):
        return _andor(t.lo, t.hi, frozenset(f(a) for a in t.args))
    if isinstance(t, Thresh):
        return _thresh(t.lo, t.hi, frozenset(f(a) for a in t.args))
    if isinstance(t, Entail):
        return entail([f(a) for a in t.ants], [f(a) for a in t.cqs], t.kind, t.threshold)
    if isinstance(t, All):
        return forall(t.vars, f(t.body))
    if isinstance(t, NExists):
        return nexists(
            t.lo, t.hi, t.total, t.vars, [f(a) for a in t.ants], [f(a) for a in t.cqs]
        )
    if isinstance(t, (Constant, Variable)):
        return t
    raise TypeError(f"not a term: {t!r}")  # pragma: no cover


Instantiate = Callable[[dict[Variable, Term]], Term]
_INSTANTIATORS: dict[Term, Instantiate] = {}


def instantiator(t: Term) -> Instantiate:
    """A function of ``s`` giving :func:`substitute` ``(t, s)``, made once per term.

    For a functional term (or the negation of one) whose arguments are variables, ground
    terms or such terms in turn, it takes each argument from ``s`` with one look-up and
    builds the term with one constructor call per level, instead of walking it.
    (Remembered: terms are interned and immutable.)
    """
    found = _INSTANTIATORS.get(t)
    if found is None:
        found = _instantiator(t)
        if len(_INSTANTIATORS) < 100_000:
            _INSTANTIATORS[t] = found
    return found


def _instantiator(t: Term) -> Instantiate:
    if t.is_ground:
        return lambda s: t
    if type(t) is Not:
        inner = _instantiator(t.arg)
        return lambda s: neg(inner(s))
    if type(t) is not App:
        return lambda s: substitute(t, s)
    functor, args = t.functor, t.args
    # (the functor's table of terms, where app finds a term that exists: once made, a
    # functional term stays there)
    table = _APPS.setdefault(functor, {})
    nested = [(i, a) for i, a in enumerate(args) if type(a) is not Variable and not a.is_ground]
    if not nested:
        if len(args) == 1:
            (only,) = args

            def one(s: dict[Variable, Term]) -> Term:
                x = s.get(only, only)  # type: ignore[call-overload]
                found = table.get((x,))
                return found if found is not None else app(functor, x)

            return one
        if len(args) == 2:
            first, second = args

            def pair(s: dict[Variable, Term]) -> Term:
                # (two look-ups: cheaper than a tuple of a map over the arguments)
                new = (s.get(first, first), s.get(second, second))  # type: ignore[call-overload]
                found = table.get(new)
                return found if found is not None else app(functor, *new)

            return pair

        def flat(s: dict[Variable, Term]) -> Term:
            # (a ground argument, or a variable s does not bind, is its own value)
            new: tuple[Term, ...] = tuple(map(s.get, args, args))  # type: ignore[arg-type]
            found = table.get(new)
            return found if found is not None else app(functor, *new)

        return flat
    parts = [(i, _instantiator(a)) for i, a in nested]
    if len(args) <= 2:
        return _few(functor, args, dict(parts), table)

    def build(s: dict[Variable, Term]) -> Term:
        new: list[Term] = list(map(s.get, args, args))  # type: ignore[arg-type]
        for i, part in parts:
            new[i] = part(s)
        key = tuple(new)
        found = table.get(key)
        return found if found is not None else app(functor, *key)

    return build


def _few(
    functor: str, args: tuple[Term, ...], parts: dict[int, Instantiate],
    table: dict[tuple[Term, ...], App],
) -> Instantiate:
    """The instantiator of ``functor(args)``, of one or two arguments, some made by ``parts``.

    (Each argument is made by its part, or is its value in ``s``, or is itself: no list.)
    """
    if len(args) == 1:
        part = parts[0]

        def one(s: dict[Variable, Term]) -> Term:
            x = part(s)
            found = table.get((x,))
            return found if found is not None else app(functor, x)

        return one
    a, b = args
    pa, pb = parts.get(0), parts.get(1)

    def two(s: dict[Variable, Term]) -> Term:
        key = (
            pa(s) if pa is not None else s.get(a, a),  # type: ignore[call-overload]
            pb(s) if pb is not None else s.get(b, b),  # type: ignore[call-overload]
        )
        found = table.get(key)
        return found if found is not None else app(functor, *key)

    return two
