"""What a believed connective (``andor``, ``thresh``, ``nexists``) concludes from its arguments.

An instance of the connective (its arguments with the rule's variables bound) is evaluated
each time one of its arguments, or an argument's complement, becomes believed. For each
argument, what the *other* arguments are says what it must be (see ``docs/reasoning.md``).

A connective of many arguments keeps a :class:`Tally` of which arguments are believed
true and false, updated as beliefs come and go, so that an evaluation costs what changed
since the last one, not a look at every argument: ``andor`` over ``n`` arguments is
evaluated ``n`` times as its arguments are decided, which would otherwise cost ``n**2``
look-ups (``n**3`` with the premises gathered for each argument).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from .kb import KnowledgeBase
from .matching import Subst, match_literal
from .terms import Term, Variable, complement, conj, neg, substitute

__all__ = ["TALLY_MIN", "Tally", "evaluate_connective", "evaluate_nexists"]

TALLY_MIN = 16  # arguments from which a connective's instance keeps a tally

Conclude = Callable[[Term, tuple[Term, ...]], None]
Vector = tuple[bool, ...]


@dataclass(eq=False)
class Tally:
    """Which arguments of one connective instance are believed true, and which false.

    ``places`` maps a term to the argument places where its belief counts: ``(i, True)``
    when it is argument ``i``, ``(i, False)`` when it is that argument's complement.
    ``changed`` holds the places whose class changed since the last evaluation; ``dirty``
    says that a belief was withdrawn since (the next evaluation looks at everything).
    """

    args: tuple[Term, ...]
    places: dict[Term, list[tuple[int, bool]]] = field(default_factory=dict)
    true: set[int] = field(default_factory=set)
    false: set[int] = field(default_factory=set)
    changed: set[int] = field(default_factory=set)
    dirty: bool = True
    last: Vector | None = None

    @classmethod
    def of(cls, args: Sequence[Term], kb: KnowledgeBase) -> Tally:
        """A tally of ``args``, counted from what ``kb`` believes now."""
        t = cls(tuple(args))
        for i, a in enumerate(t.args):
            t.places.setdefault(a, []).append((i, True))
            t.places.setdefault(complement(a), []).append((i, False))
            if kb.believes(a):
                t.true.add(i)
            if kb.believes(complement(a)):
                t.false.add(i)
        return t

    def believed(self, p: Term) -> None:
        """``p`` became believed."""
        for i, yes in self.places.get(p, ()):
            (self.true if yes else self.false).add(i)
            self.changed.add(i)

    def disbelieved(self, p: Term) -> None:
        """``p`` stopped being believed."""
        for i, yes in self.places.get(p, ()):
            (self.true if yes else self.false).discard(i)
            self.dirty = True


def _vector(kind: str, lo: int, hi: int, n: int, t: int, f: int) -> Vector:
    """Which conclusions the counts allow, for each class of argument.

    The classes are: neither true nor false, true, false, and both (in that order); the
    result says what an argument's own class changes.
    """
    out: list[bool] = []
    for ta, fa in ((t, f), (t - 1, f), (t, f - 1), (t - 1, f - 1)):
        if kind == "andor":
            out += [hi < n and ta >= hi, fa >= n - lo]
        else:
            out += [ta >= lo and fa >= n - hi - 1, lo >= 1 and ta >= lo - 1 and fa >= n - hi]
    return tuple(out)


def evaluate_connective(
    kb: KnowledgeBase, kind: str, lo: int, hi: int, args: Sequence[Term], conclude: Conclude,
    tally: Tally | None = None,
) -> None:
    """Conclude what ``andor(lo, hi)`` or ``thresh(lo, hi)`` of ``args`` says of each argument.

    ``kind`` is ``"andor"`` or ``"thresh"``; each argument is concluded about from the other
    arguments.

    An argument already believed is concluded about too, so that a knowledge base that
    breaks the constraint is seen to (``xor{A, D}``, ``A`` and ``D``: ``~D`` follows from
    ``A``, and the contradiction is reported); only what is not believed yet is concluded.
    With a ``tally``, only the arguments that can conclude something new are looked at.
    """
    n = len(args)
    if tally is None:
        true = {i for i, a in enumerate(args) if kb.believes(a)}
        false = {i for i, a in enumerate(args) if kb.believes(complement(a))}
        places: Sequence[int] = range(n)
    else:
        true, false = set(tally.true), set(tally.false)  # (conclusions change the tally)
        vec = _vector(kind, lo, hi, n, len(true), len(false))
        places = range(n) if tally.dirty or vec != tally.last else sorted(tally.changed)
        tally.changed = set()
        tally.dirty = False
        tally.last = vec
        if not any(vec):
            return
    ordered = _Ordered(args, true, false)
    for i in places:
        a = args[i]
        nt = len(true) - (i in true)
        nf = len(false) - (i in false)
        yes, no = a, complement(a)
        if kind == "andor":
            if hi < n and nt >= hi and not kb.believes(no):
                conclude(no, ordered.true_but(i, hi))
            if nf >= n - lo and not kb.believes(yes):
                conclude(yes, ordered.false_but(i, n - lo))
        else:
            if nt >= lo and nf >= n - hi - 1 and not kb.believes(yes):
                conclude(yes, ordered.true_but(i, lo) + ordered.false_but(i, n - hi - 1))
            if lo >= 1 and nt >= lo - 1 and nf >= n - hi and not kb.believes(no):
                conclude(no, ordered.true_but(i, lo - 1) + ordered.false_but(i, n - hi))


class _Ordered:
    """The premises of a conclusion.

    The first true (or false) arguments other than the one concluded about, in the
    arguments' order (sorted only when a conclusion asks).
    """

    def __init__(self, args: Sequence[Term], true: set[int], false: set[int]) -> None:
        self.args = args
        self.sets = (true, false)
        self.lists: list[list[int] | None] = [None, None]

    def _first(self, which: int, but: int, k: int) -> list[Term]:
        order = self.lists[which]
        if order is None:
            order = self.lists[which] = sorted(self.sets[which])
        if k < 0:  # (as a slice counts from the end: thresh(0, n) asks for n - n - 1)
            return [self.args[j] for j in order if j != but][:k]
        return [self.args[j] for j in order[: k + 1] if j != but][:k]

    def true_but(self, but: int, k: int) -> tuple[Term, ...]:
        """The first ``k`` arguments believed true, but argument ``but``."""
        return tuple(self._first(0, but, k))

    def false_but(self, but: int, k: int) -> tuple[Term, ...]:
        """The complements of the first ``k`` arguments believed false, but ``but``."""
        return tuple(complement(x) for x in self._first(1, but, k))


# --------------------------------------------------------------------------- nexists

Row = tuple[list[Term], list[Term]]  # an individual's restrictions and consequents


def _rows(
    kb: KnowledgeBase, ants: Sequence[Term], cqs: Sequence[Term], inner: Sequence[Variable],
    s: Subst,
) -> list[Row]:
    """The individuals that satisfy every restriction, each once.

    The restrictions are joined with believed literals; the individuals are distinct from
    each other's and from the outer variables' values.
    """
    outer_values = set(s.values())
    rows: list[Row] = []
    seen: set[tuple[Term, ...]] = set()

    def rec(i: int, b: Subst) -> None:
        if i == len(ants):
            if not all(v in b for v in inner):
                return
            values = tuple(b[v] for v in inner)
            if values in seen or outer_values & set(values) or len(set(values)) != len(values):
                return
            seen.add(values)
            rows.append(([substitute(a, b) for a in ants], [substitute(c, b) for c in cqs]))
            return
        pat = substitute(ants[i], b)
        kb.reduce(pat)
        for cand in list(kb.candidates(pat)):
            b2 = match_literal(pat, cand, b)
            if b2 is not None:
                rec(i + 1, b2)

    rec(0, dict(s))
    return rows


def _status(kb: KnowledgeBase, rows: list[Row]) -> list[tuple[str, list[Term]]]:
    """Each row's status, ``"t"``, ``"f"`` or ``"u"``, with the premises that make it so.

    Every consequent believed. A consequent's complement believed.
    """
    status: list[tuple[str, list[Term]]] = []
    for ants, cqs in rows:
        if all(kb.believes(c) for c in cqs):
            status.append(("t", ants + cqs))
        elif any(kb.believes(complement(c)) for c in cqs):
            status.append(
                ("f", ants + [next(complement(c) for c in cqs if kb.believes(complement(c)))])
            )
        else:
            status.append(("u", []))
    return status


def evaluate_nexists(
    kb: KnowledgeBase, ants: Sequence[Term], cqs: Sequence[Term], inner: Sequence[Variable],
    numbers: tuple[int | None, int | None, int | None], s: Subst, conclude: Conclude,
) -> None:
    """Conclude what a ``nexists`` rule says of each individual that satisfies its restrictions.

    The rule is ``nexists(lo, hi, total)(inner)({ants}: {cqs})``; each individual is
    concluded about from the *other* individuals.

    A row already believed is concluded about too (a broken constraint is reported as a
    contradiction); only what is not believed yet is concluded.
    """
    lo, hi, total = numbers
    rows = _rows(kb, ants, cqs, inner, s)
    status = _status(kb, rows)
    of_kind = {k: [j for j, (kind, _) in enumerate(status) if kind == k] for k in ("t", "f")}

    def others(kind: str, i: int, n: int) -> list[list[Term]] | None:
        """The premises of the first ``n`` rows of ``kind`` other than row ``i``.

        A look at ``n + 1`` rows, not at all of them. None when there are fewer.
        """
        rows_of = of_kind[kind]
        if len(rows_of) - (status[i][0] == kind) < n:
            return None
        return [status[j][1] for j in rows_of[: n + 1] if j != i][:n]

    for i, (row_ants, row_cqs) in enumerate(rows):
        if hi is not None and (t := others("t", i, hi)) is not None:
            concl = complement(row_cqs[0]) if len(row_cqs) == 1 else neg(conj(row_cqs))
            if not kb.believes(concl):
                conclude(concl, tuple(p for row in t for p in row) + tuple(row_ants))
        if lo is not None and total is not None and (f := others("f", i, total - lo)) is not None:
            premises = tuple(p for row in f for p in row)
            for c in row_cqs:
                if not kb.believes(c):
                    conclude(c, premises + tuple(row_ants))
