"""Matching and unification of terms, and the canonical form of a goal pattern."""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator

from .terms import (
    AndOr,
    App,
    Constant,
    Not,
    Term,
    TermSet,
    Variable,
    app,
    neg,
    substitute,
    var,
    variables,
)

__all__ = [
    "Subst", "canonical", "distinct", "has_set_pattern", "literal_args", "match", "match_args",
    "match_literal", "match_subsets", "resolve", "unify", "unify_linear",
]

Subst = dict[Variable, Term]


def match(pattern: Term, t: Term, s: Subst) -> Subst | None:
    """Extend ``s`` so that ``pattern`` instantiated by it is ``t``.

    One-way matching; ``t`` has no variables of the pattern. Returns None when impossible.
    """
    if pattern is t:
        return s
    if isinstance(pattern, Variable):
        bound = s.get(pattern)
        if bound is None:
            s = dict(s)
            s[pattern] = t
            return s
        return s if bound is t else None
    if isinstance(pattern, App):
        if (
            not isinstance(t, App)
            or t.functor != pattern.functor
            or len(t.args) != len(pattern.args)
        ):
            return None
        for p, a in zip(pattern.args, t.args):  # noqa: B905 (lengths checked above)
            out = match(p, a, s)
            if out is None:
                return None
            s = out
        return s
    if isinstance(pattern, Not):
        return match(pattern.arg, t.arg, s) if isinstance(t, Not) else None
    if isinstance(pattern, AndOr):  # a conjunction with variables (a withall's condition)
        if not isinstance(t, AndOr) or (t.lo, t.hi) != (pattern.lo, pattern.hi):
            return None
        return _match_unordered(sorted(pattern.args, key=str), sorted(t.args, key=str), s)
    if isinstance(pattern, TermSet):
        if not isinstance(t, TermSet):
            return None
        return _match_unordered(list(pattern), list(t), s)
    return None


def _match_unordered(pats: list[Term], items: list[Term], s: Subst) -> Subst | None:
    """Match the members of a set (or a connective's arguments) in some order.

    The first permutation of ``items`` that ``pats`` match (sets of up to 6 members).
    """
    if len(items) != len(pats) or len(items) > 6:
        return None
    for perm in itertools.permutations(items):
        out: Subst | None = s
        for p, a in zip(pats, perm):  # noqa: B905 (lengths checked above)
            out = match(p, a, out) if out is not None else None
        if out is not None:
            return out
    return None


def match_literal(pattern: Term, t: Term, s: Subst) -> Subst | None:
    """:func:`match` for a believed literal.

    A variable standing for a whole argument does not match a set there (the set's members
    are believed one by one instead, by reduction inference), unless ``s`` already binds it
    to that set; another argument of the same literal binding it to the set inside a
    functional term does not count (``P(f(x), x)`` does not match ``P(f({a, b}), {a, b})``):
    a literal's own variables take no set for a whole argument, whatever the order of its
    arguments.
    """
    atom = t.arg if isinstance(t, Not) else t
    patom = pattern.arg if isinstance(pattern, Not) else pattern
    if isinstance(atom, App) and isinstance(patom, App):
        for p, a in zip(patom.args, atom.args, strict=False):
            if isinstance(a, TermSet) and isinstance(p, Variable) and p not in s:
                return None
    return match(pattern, t, s)


_LITERAL_ARGS: dict[Term, tuple[Term, ...] | None] = {}


def literal_args(pattern: Term) -> tuple[Term, ...] | None:
    """The arguments of a literal pattern's atom, for :func:`match_args`; None for a constant.

    (Remembered: terms are interned and immutable.)
    """
    try:
        return _LITERAL_ARGS[pattern]
    except KeyError:
        pass
    atom = pattern.arg if type(pattern) is Not else pattern
    found = atom.args if type(atom) is App else None
    if len(_LITERAL_ARGS) < 100_000:
        _LITERAL_ARGS[pattern] = found
    return found


def match_args(pargs: tuple[Term, ...], t: Term, s: Subst) -> Subst | None:
    """:func:`match_literal` of a pattern of arguments ``pargs`` (:func:`literal_args`).

    Against ``t``, a literal of the pattern's sign, functor and arity (what the knowledge
    base's indexes give for it), argument by argument: a variable is bound, a ground argument
    is the same term (terms are interned), anything else is matched.

    A variable for a whole argument matches a set there only if ``s`` binds it to that set,
    as in :func:`match_literal`: whether or not another argument, before or after it, binds
    it to the set inside a functional term (``P(f(x), x)`` and ``P(x, f(x))`` alike do not
    match ``P(f({a, b}), {a, b})``), so the order of the arguments does not matter.
    """
    out = dict(s)
    atom = t.arg if type(t) is Not else t
    for pa, ca in zip(pargs, atom.args):  # type: ignore[attr-defined]  # noqa: B905 (one arity)
        if pa is ca:
            continue
        k = type(pa)
        if k is Variable:
            prev = out.get(pa)  # type: ignore[call-overload]
            if prev is None:
                if type(ca) is TermSet:
                    return None  # (a variable for a whole argument does not match a set)
                out[pa] = ca  # type: ignore[index]
            elif prev is not ca or (type(ca) is TermSet and pa not in s):
                return None  # (nor a set an earlier argument bound it to)
        elif pa._ground or (pa._ground is None and pa.is_ground):
            return None
        elif k is App and type(ca) is App and pa.functor == ca.functor:  # type: ignore[attr-defined]
            found = _match_inner(pa.args, ca.args, out)  # type: ignore[attr-defined]
            if found is None:
                return None
            out = found
        else:
            found = match(pa, ca, out)
            if found is None:
                return None
            out = found
    return out


def _match_inner(pargs: tuple[Term, ...], args: tuple[Term, ...], s: Subst) -> Subst | None:
    """:func:`match` of the arguments of a functional term, extending ``s`` in place."""
    if len(pargs) != len(args):
        return None
    for pa, ca in zip(pargs, args):  # noqa: B905 (lengths checked above)
        if pa is ca:
            continue
        if type(pa) is Variable:
            prev = s.get(pa)
            if prev is None:
                s[pa] = ca
            elif prev is not ca:
                return None
        else:
            found = match(pa, ca, s)
            if found is None:
                return None
            s = found
    return s


def has_set_pattern(pattern: Term) -> bool:
    """Does the literal ``pattern`` have a set with variables in an argument place?

    A pattern that matches subsets, :func:`match_subsets`.
    """
    atom = pattern.arg if isinstance(pattern, Not) else pattern
    return isinstance(atom, App) and any(type(a) is TermSet and not a.is_ground for a in atom.args)


def match_subsets(pattern: Term, t: Term, s: Subst) -> Iterator[Subst]:
    """Every extension of ``s`` under which ``pattern`` is ``t`` or follows from it.

    It follows by SNePS's reduction inference: a set in the pattern matches any subset of
    the set in the same place of ``t`` (``Brothers({b1, b2})`` matches ``Brothers({Bob, Joe,
    Harry})`` six ways), its members assigned to distinct members of ``t``'s set (the Unique
    Variable Binding Rule). A variable standing for a whole argument does not match a set
    there, as in :func:`match_literal`.
    """
    if isinstance(pattern, Not):
        if isinstance(t, Not):
            yield from match_subsets(pattern.arg, t.arg, s)
        return
    if not isinstance(pattern, App) or not isinstance(t, App):
        found = match(pattern, t, s)
        if found is not None:
            yield found
        return
    if t.functor != pattern.functor or len(t.args) != len(pattern.args):
        return
    for p, a in zip(pattern.args, t.args):  # noqa: B905 (lengths checked above)
        if isinstance(a, TermSet) and isinstance(p, Variable) and p not in s:
            return
    yield from _args_subsets(pattern.args, t.args, 0, s)


def _args_subsets(
    pats: tuple[Term, ...], items: tuple[Term, ...], i: int, s: Subst
) -> Iterator[Subst]:
    if i == len(pats):
        yield s
        return
    p, a = pats[i], items[i]
    if type(p) is TermSet and type(a) is TermSet:
        for s2 in _injections(sorted(p.items, key=str), sorted(a.items, key=str), s):
            yield from _args_subsets(pats, items, i + 1, s2)
        return
    found = match(p, a, s)
    if found is not None:
        yield from _args_subsets(pats, items, i + 1, found)


def _injections(pats: list[Term], items: list[Term], s: Subst) -> Iterator[Subst]:
    """Each assignment of the members ``pats`` to distinct members of ``items``, extending ``s``.

    Ground members first, so that they prune the search.
    """
    if len(pats) > len(items):
        return
    order = sorted(pats, key=lambda m: not m.is_ground)

    def rec(j: int, used: frozenset[Term], s: Subst) -> Iterator[Subst]:
        if j == len(order):
            yield s
            return
        for item in items:
            if item in used:
                continue
            s2 = match(order[j], item, s)
            if s2 is not None:
                yield from rec(j + 1, used | {item}, s2)

    yield from rec(0, frozenset(), s)


def _walk(t: Term, s: Subst) -> Term:
    while isinstance(t, Variable) and t in s:
        t = s[t]
    return t


def _occurs(v: Variable, t: Term, s: Subst) -> bool:
    """Does ``v`` occur in ``t``, a term other than a variable, the bindings of ``s`` followed?

    (The occurs check.) A ground part is not looked into.
    """
    if t._ground or (t._ground is None and t.is_ground):
        return False
    for u in t.args if type(t) is App else variables(t):
        while type(u) is Variable:
            if u is v:
                return True
            bound = s.get(u)
            if bound is None:
                break
            u = bound
        else:
            if not u._ground and _occurs(v, u, s):
                return True
    return False


def unify(a: Term, b: Term, s: Subst) -> Subst | None:
    """Two-way unification, with the occurs check.

    A variable is not bound to a term it occurs in, the bindings followed (``Q(f(y, y),
    f(y, y))`` and ``Q(#1, f(#1, #1))`` do not unify: the bindings would be cyclic).
    Sets and connectives unify when they are identical or still have variables (an
    over-approximation, used only to find which rules are relevant to a goal).
    """
    a = _walk(a, s)
    b = _walk(b, s)
    if a is b:
        return s
    if isinstance(a, Variable):
        if type(b) is not Variable and not b._ground and _occurs(a, b, s):
            return None
        s = dict(s)
        s[a] = b
        return s
    if isinstance(b, Variable):
        if not a._ground and _occurs(b, a, s):
            return None
        s = dict(s)
        s[b] = a
        return s
    if isinstance(a, App) and isinstance(b, App):
        if a.functor != b.functor or len(a.args) != len(b.args):
            return None
        for x, y in zip(a.args, b.args):  # noqa: B905 (lengths checked above)
            out = unify(x, y, s)
            if out is None:
                return None
            s = out
        return s
    if isinstance(a, Not) and isinstance(b, Not):
        return unify(a.arg, b.arg, s)
    if type(a) is type(b) and not isinstance(a, (Constant, App, Not)):
        return s if not (a.is_ground and b.is_ground) else None
    return None


_LINEAR: dict[Term, bool] = {}


def linear(t: Term) -> bool:
    """Is ``t`` built of functional terms, constants and variables, each variable once?

    (Remembered: terms are interned and immutable.)
    """
    found = _LINEAR.get(t)
    if found is not None:
        return found
    seen: set[Term] = set()
    stack = [t]
    found = True
    while stack and found:
        u = stack.pop()
        k = type(u)
        if k is App:
            stack.extend(u.args)  # type: ignore[attr-defined]
        elif k is Variable:
            found = u not in seen
            seen.add(u)
        elif k is not Constant:
            found = False
    if len(_LINEAR) < 1_000_000:
        _LINEAR[t] = found
    return found


def unify_linear(pattern: Term, goal: Term, want: tuple[Variable, ...]) -> Subst | None:
    """The ground values unifying ``pattern`` with ``goal`` gives the variables ``want``.

    Both are :func:`linear` and share no variable; None when they do not unify. What
    :func:`unify` then :func:`resolve` give: no variable occurs twice, so a variable of
    either side is bound to the other side's term there and to nothing else, and a
    variable of ``want`` has a ground value only where ``goal`` holds a ground term.
    """
    found: Subst = {}
    stack = [(pattern, goal)]
    while stack:
        p, g = stack.pop()
        if type(g) is Variable:
            continue
        k = type(p)
        if k is Variable:
            if g.is_ground:
                found[p] = g  # type: ignore[index]
        elif p is not g:
            if k is not App or type(g) is not App or p.functor != g.functor or (  # type: ignore[attr-defined]
                len(p.args) != len(g.args)  # type: ignore[attr-defined]
            ):
                return None
            stack.extend(zip(p.args, g.args))  # type: ignore[attr-defined]  # noqa: B905
    return {v: found[v] for v in want if v in found}


def resolve(t: Term, s: Subst) -> Term:
    """``t`` with the bindings of ``s`` followed all the way down."""
    t = _walk(t, s)
    if isinstance(t, App):
        return substitute(t, {v: resolve(v, s) for v in variables(t) if v in s})
    return t


_CANONICAL: dict[Term, Term] = {}
_RENAMED = tuple(var(f"#{i}") for i in range(8))  # (the first variables of canonical forms)


def canonical(pattern: Term) -> Term:
    """The pattern with its variables renamed ``#0``, ``#1``, ...

    In order: one goal per pattern up to renaming (memoized: terms are interned and
    immutable).
    """
    found = _CANONICAL.get(pattern)
    if found is not None:
        return found
    if pattern.is_ground:
        return pattern  # (not remembered: nothing to rename)
    atom = pattern.arg if type(pattern) is Not else pattern
    if type(atom) is App and all(type(a) is Variable or a.is_ground for a in atom.args):
        # (variables in argument places only: renamed in the order they occur, at once)
        renamed: dict[Term, Term] = {}
        for a in atom.args:
            if type(a) is Variable and a not in renamed:
                n = len(renamed)
                renamed[a] = _RENAMED[n] if n < len(_RENAMED) else var(f"#{n}")
        result = app(atom.functor, *map(renamed.get, atom.args, atom.args))
        result = neg(result) if atom is not pattern else result
        if len(_CANONICAL) < 1_000_000:
            _CANONICAL[pattern] = result
        return result
    vs = list(variables(pattern))
    result = pattern if not vs else substitute(pattern, {v: var(f"#{i}") for i, v in enumerate(vs)})
    if len(_CANONICAL) < 1_000_000:
        _CANONICAL[pattern] = result
    return result



def distinct(s: Subst, vs: Iterable[Variable]) -> bool:
    """SNePS's Unique Variable Binding Rule.

    The variables ``vs`` bound in ``s`` are bound to distinct terms.
    """
    if len(s) < 2:
        return True  # (one binding at most: nothing to tell apart)
    values = [s[v] for v in vs if v in s]
    return len(values) == len(set(values))
