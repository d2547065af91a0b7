"""The constructors of SNePS's connectives and quantifiers: andor, thresh, =>, all, nexists.

Each builds its term interned, as every constructor of :mod:`sneps.terms` does, after
checking its numbers; ``and``, ``or`` and the others are :func:`andor` and :func:`thresh`
of given bounds (:func:`conj`, :func:`disj`). Their names are importable from
:mod:`sneps.terms` too.
"""

from __future__ import annotations

from collections.abc import Iterable

from .terms import All, AndOr, Entail, NExists, Term, Thresh, Variable, members, neg

__all__ = ["andor", "conj", "disj", "entail", "forall", "nexists", "thresh"]


def _flat(args: Iterable[Term]) -> frozenset[Term]:
    out: set[Term] = set()
    for a in args:
        out.update(members(a))
    return frozenset(out)


def andor(lo: int, hi: int, args: Iterable[Term]) -> Term:
    """``andor(lo, hi){args}``.

    ``andor(0, 0){P}`` is ``~P`` and ``andor(1, 1){P}`` is ``P``. Sets among ``args`` are
    spliced in (once).
    """
    return _andor(lo, hi, _flat(args))


def _andor(lo: int, hi: int, frozen: frozenset[Term]) -> Term:
    n = len(frozen)
    if not 0 <= lo <= hi <= n:
        raise ValueError(f"andor({lo}, {hi}) needs 0 <= {lo} <= {hi} <= {n} arguments")
    if n == 1:
        (only,) = frozen
        if lo == 0 and hi == 0:
            return neg(only)
        if lo == 1:
            return only
    result: AndOr = AndOr._intern(("ao", lo, hi, frozen), lo=lo, hi=hi, args=frozen)
    return result


def thresh(lo: int, hi: int, args: Iterable[Term]) -> Term:
    """``thresh(lo, hi){args}``.

    ``hi`` defaults (by the parser) to ``n - 1``. Sets among ``args`` are spliced in (once).
    """
    return _thresh(lo, hi, _flat(args))


def _thresh(lo: int, hi: int, frozen: frozenset[Term]) -> Term:
    n = len(frozen)
    if not 0 <= lo <= hi <= n:
        raise ValueError(f"thresh({lo}, {hi}) needs 0 <= {lo} <= {hi} <= {n} arguments")
    if n == 1 and lo == 0 and hi == 0:
        (only,) = frozen
        return only
    if n == 1 and lo == 1 and hi == 1:
        (only,) = frozen
        return neg(only)
    # Where it is an andor, it is that andor (one term for one proposition, so that
    # ``~and{P, Q}`` is ``nand{P, Q}`` and ``~or{P, Q}`` is ``nor{P, Q}``): "fewer than lo true"
    # is andor(0, lo - 1), "more than hi true" is andor(hi + 1, n).
    if hi == n and lo >= 1:
        return _andor(0, lo - 1, frozen)
    if lo == 0 and hi < n:
        return _andor(hi + 1, n, frozen)
    result: Thresh = Thresh._intern(("th", lo, hi, frozen), lo=lo, hi=hi, args=frozen)
    return result


def conj(args: Iterable[Term]) -> Term:
    """``and{args}``."""
    frozen = _flat(args)
    return _andor(len(frozen), len(frozen), frozen)


def disj(args: Iterable[Term]) -> Term:
    """``or{args}``."""
    frozen = _flat(args)
    return _andor(1, len(frozen), frozen)


def entail(
    ants: Iterable[Term], cqs: Iterable[Term], kind: str = "or", threshold: int | None = None
) -> Term:
    """An entailment. ``kind`` is ``"or"``, ``"and"`` or ``"num"`` (with ``threshold``)."""
    a = _flat(ants)
    c = _flat(cqs)
    if not a or not c:
        raise ValueError("an entailment needs antecedents and consequents")
    if kind == "or":
        threshold = 1
    elif kind == "and":
        threshold = len(a)
    elif kind == "num":
        if threshold is None or not 0 < threshold <= len(a):
            raise ValueError(f"{threshold}=> needs between 1 and {len(a)} antecedents")
        if threshold == 1:
            kind = "or"
        elif threshold == len(a):
            kind = "and"
    else:
        raise ValueError(f"unknown entailment {kind!r}")
    if kind == "and" and len(a) == 1:
        kind = "or"
    assert threshold is not None
    result: Entail = Entail._intern(
        ("e", kind, threshold, a, c), kind=kind, threshold=threshold, ants=a, cqs=c
    )
    return result


def forall(vs: Iterable[Variable], body: Term) -> Term:
    """``all(vs)(body)``; with no variables, the body itself."""
    vt = tuple(vs)
    if not vt:
        return body
    result: All = All._intern(("all", vt, body), vars=vt, body=body)
    return result


def nexists(
    lo: int | None, hi: int | None, total: int | None, vs: Iterable[Variable],
    ants: Iterable[Term], cqs: Iterable[Term],
) -> Term:
    """``nexists(lo, hi, total)(vs)({ants}: {cqs})``."""
    vt = tuple(vs)
    a = _flat(ants)
    c = _flat(cqs)
    if not vt:
        raise ValueError("nexists needs at least one variable")
    if not a or not c:
        raise ValueError("nexists needs restrictions and a consequent")
    for n in (lo, hi, total):
        if n is not None and n < 0:
            raise ValueError("nexists numbers must not be negative")
    if lo is not None and hi is not None and lo > hi:
        raise ValueError(f"nexists({lo}, {hi}, ...) needs {lo} <= {hi}")
    for name, n in (("i", lo), ("j", hi)):
        if n is not None and total is not None and n > total:
            raise ValueError(f"nexists(i, j, k) needs {name} <= k: {n} > {total}")
    result: NExists = NExists._intern(
        ("nx", lo, hi, total, vt, a, c), lo=lo, hi=hi, total=total, vars=vt, ants=a, cqs=c
    )
    return result
