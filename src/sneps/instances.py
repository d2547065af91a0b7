"""The believed instances of a literal question, as :meth:`Reasoner.ask` lists them.

Each believed literal of the question's predicate that it matches (or its complement's),
sorted by text. A question of ground terms, variables each once and functional terms of
those (``Holds(p-higher(?a, ?b), NOW)``) is tested against each candidate by a compiled
test of identities and functors (:func:`args_test`), without building a substitution.
"""

from __future__ import annotations

from collections.abc import Callable

from .chaining import loose
from .kb import Key, KnowledgeBase, literal_key
from .matching import literal_args, match_args, match_literal, match_subsets
from .terms import App, Not, Term, TermSet, Variable, complement, substitute

__all__ = ["args_test", "instances"]

ArgsTest = Callable[[tuple[Term, ...]], bool]

_TESTS: dict[tuple[Term, ...], ArgsTest | None] = {}
_UNKNOWN: ArgsTest = lambda args: False  # noqa: E731 (not a test: what the table lacks)


def args_test(pargs: tuple[Term, ...]) -> ArgsTest | None:
    """A test of ``match_args(pargs, t, {}) is not None`` on the arguments of ``t``.

    For patterns of ground terms, variables and functional terms of ground terms and
    variables, no variable twice; None for any other (remembered: terms are interned).
    """
    found = _TESTS.get(pargs, _UNKNOWN)
    if found is _UNKNOWN:
        found = _compile(pargs)
        if len(_TESTS) < 100_000:
            _TESTS[pargs] = found
    return found


def _is_ground(t: Term) -> bool:
    g = t._ground
    return g if g is not None else t.is_ground


def _compile(pargs: tuple[Term, ...]) -> ArgsTest | None:
    grounds: list[tuple[int, Term]] = []  # (place, the term it must be)
    tops: list[int] = []  # places of a variable: anything but a set
    apps: list[_AppTest] = []
    seen: set[Term] = set()
    for i, pa in enumerate(pargs):
        k = type(pa)
        if k is Variable:
            if pa in seen:
                return None
            seen.add(pa)
            tops.append(i)
        elif _is_ground(pa):
            grounds.append((i, pa))
        elif k is App:
            inner = _inner(pa.args, seen)  # type: ignore[attr-defined]
            if inner is None:
                return None
            apps.append((i, pa.functor, len(pa.args), inner))  # type: ignore[attr-defined]
        else:
            return None
    return _test(tuple(grounds), tuple(tops), tuple(apps))


_AppTest = tuple[int, str, int, tuple[tuple[int, Term], ...]]
"""A functional term's place, functor, arity and (place, term) of its ground arguments."""


def _inner(args: tuple[Term, ...], seen: set[Term]) -> tuple[tuple[int, Term], ...] | None:
    """The ground arguments of a functional term of a pattern; None if not that simple."""
    inner: list[tuple[int, Term]] = []
    for j, qa in enumerate(args):
        if type(qa) is Variable:
            if qa in seen:
                return None
            seen.add(qa)
        elif _is_ground(qa):
            inner.append((j, qa))
        else:
            return None
    return tuple(inner)


def _test(
    grounds: tuple[tuple[int, Term], ...], tops: tuple[int, ...], apps: tuple[_AppTest, ...]
) -> ArgsTest:
    def test(args: tuple[Term, ...]) -> bool:
        for i, g in grounds:
            if args[i] is not g:
                return False
        for i in tops:
            if type(args[i]) is TermSet:
                return False  # (a variable for a whole argument does not match a set)
        for i, functor, n, inner_grounds in apps:
            a = args[i]
            if type(a) is not App or a.functor != functor or len(a.args) != n:
                return False
            for j, g in inner_grounds:
                if a.args[j] is not g:
                    return False
        return True

    return test


def instances(kb: KnowledgeBase, p: Term) -> list[Term]:
    """The believed instances of the literal ``p`` or of its complement, sorted by text."""
    if type(p) is App:
        f, n = p.functor, len(p.args)
        if not kb.with_sets.get(key := (False, f, n)) and not kb._by_key.get((True, f, n)):
            found = _plain(kb, p, key)
            if found is not None:
                return found
    return _general(kb, p)


def _general(kb: KnowledgeBase, p: Term) -> list[Term]:
    out: set[Term] = set()
    # (no negated literal of its predicate believed: ~p has no instance to look for)
    alone = type(p) is App and not kb._by_key.get((True, p.functor, len(p.args)))
    for pat in (p,) if alone else (p, complement(p)):
        kb.reduce(pat)  # the members of believed sets it matches (when asked)
        atom = pat.arg if isinstance(pat, Not) else pat
        if (isinstance(atom, App) and all(type(a) is Variable for a in atom.args)
                and len(set(atom.args)) == len(atom.args)):
            # P(?x, ?y): every believed literal of the predicate is an instance, but for
            # a set in an argument place (its members are the instances).
            if (pkey := literal_key(pat)) is not None and not kb.with_sets.get(pkey):
                out.update(kb.candidates(pat))
                continue
            for cand in kb.candidates(pat):
                c = cand.arg if isinstance(cand, Not) else cand
                if isinstance(c, App) and TermSet not in map(type, c.args):
                    out.add(cand)
            continue
        if isinstance(atom, App) and TermSet in map(type, atom.args):
            # reduction inference: P({a, b}) holds where P({a, b, c}) is believed
            for cand in kb.candidates(loose(pat)):
                for s in match_subsets(pat, cand, {}):
                    out.add(substitute(pat, s))
            continue
        pargs = literal_args(pat)
        cands = kb.candidates(pat)
        # (a test is compiled for two candidates or more: one is matched as it is)
        test = None if pargs is None or len(cands) < 2 else args_test(pargs)  # type: ignore[arg-type]
        if test is not None:
            for cand in cands:
                if test((cand.arg if type(cand) is Not else cand).args):  # type: ignore[attr-defined]
                    out.add(cand)
            continue
        for cand in cands:
            if (match_literal(pat, cand, {}) if pargs is None
                    else match_args(pargs, cand, {})) is not None:
                out.add(cand)
    if len(out) < 2:
        return list(out)  # (one answer: no text to render for a sort)
    return sorted(out, key=str)


def _plain(kb: KnowledgeBase, p: App, key: Key) -> list[Term] | None:
    """:func:`instances` of ``p``, an atom of ``key``, when it is simple; else None.

    No believed literal of ``key`` is negated or has a set in an argument place: there is
    no complement to look for and nothing to reduce. None when ``p`` has a set in an
    argument place itself.
    """
    args = p.args
    for a in args:
        if type(a) is not Variable:
            break
    else:
        if len(set(args)) == len(args):  # (P(?x, ?y): every belief of the key)
            out = list(kb._by_key.get(key, ()))
            return out if len(out) < 2 else sorted(out, key=str)
    n = len(args)  # (a set among two arguments found without a map to search)
    if TermSet in ((type(args[0]), type(args[-1])) if 0 < n < 3 else map(type, args)):
        return None
    cands = kb.candidates(p)
    # (a test is compiled for two candidates or more: one is matched as it is)
    test = None if len(cands) < 2 else args_test(args)  # type: ignore[arg-type]
    if test is not None:
        out = [c for c in cands if test(c.args)]  # type: ignore[attr-defined]
    else:
        out = [c for c in cands if match_args(args, c, {}) is not None]
    return out if len(out) < 2 else sorted(out, key=str)
