"""Prioritized acting: the paper's Definitions 4.1 to 4.4, as pure functions on act terms.

``higher`` is the set of pairs ``(a1, a2)`` for which ``Holds(p-higher(a1, a2), *NOW)`` was
deduced at this decision (found by one query, not one per pair). From it:

- Definition 4.1: ``a1 >p a2`` iff some act on the chain of first elements of ``a1``
  (``a1``, its first element if it is a cascade, that one's first element, ...) is
  p-higher than some act on the chain of ``a2``.
- Definition 4.2: the top acts ``A_T``: a cascade p-higher (directly) than every other act
  of A is top as a whole; any other act that nothing in A is ``>p`` is top, and for a
  cascade that means its first element is.
- Definition 4.3: the rest ``A_⊥``: what is not top, where a cascade whose first element was
  promoted is replaced by its tail (and an empty tail vanishes), so no act runs twice.
  Going beyond the paper (Section 6, point 3): each act of the rest waits only for the top
  acts that have priority over it (directly or through other acts of the set), not for
  unrelated top acts that run beside them.
- Definition 4.4: ``p-do-all`` members nested in the set are spliced in (recursively); a
  ``do-all`` or ``p-do-all`` of one act is that act.

Each of these is linear in the number of acts plus the number of priority pairs: ``>p`` is
never computed for all pairs. A cycle among the priorities of the acts (``a >p b >p a``) is
resolved by ignoring the priorities among the acts of the cycle for this decision (they are
treated as equal) and is reported by naming the acts; the result is deterministic.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from ..terms import App, Term, TermSet, app, members, sym

__all__ = ["ANYTHING", "Decision", "decide", "expand", "first", "heads_of", "is_cascade", "tail"]

ANYTHING = sym("anything")
"""``Holds(p-higher(a, anything), NOW)``: ``a`` has priority over every other act of a
decision, but those explicitly said to have priority over it."""


def is_cascade(a: Term) -> bool:
    """Is ``a`` a ``cascade(...)`` of one or more acts?"""
    return isinstance(a, App) and a.functor == "cascade"


def first(a: Term) -> Term:
    """The first act of a cascade."""
    assert isinstance(a, App)
    return a.args[0]


def tail(a: Term) -> Term | None:
    """The cascade of all but the first act, or None when nothing is left."""
    assert isinstance(a, App)
    rest = a.args[1:]
    return app("cascade", *rest) if rest else None


def heads_of(a: Term) -> list[Term]:
    """``a``, then its first element if it is a cascade, that one's first element, ..."""
    return _heads(a)


def _heads(a: Term) -> list[Term]:
    chain = [a]
    while is_cascade(chain[-1]):
        chain.append(first(chain[-1]))
    return chain


def expand(acts: Iterable[Term]) -> list[Term]:
    """Definition 4.4: the acts with nested ``p-do-all`` sets spliced in, and a ``do-all`` or
    ``p-do-all`` of a single act replaced by the act. Order is kept, duplicates dropped."""
    out: dict[Term, None] = {}
    stack = list(acts)[::-1]
    while stack:
        a = stack.pop()
        if isinstance(a, App) and a.functor in ("p-do-all", "do-all") and len(a.args) == 1:
            inner = members(a.args[0])
            if a.functor == "p-do-all" or len(inner) == 1:
                stack.extend(sorted(inner, key=str, reverse=True))
                continue
        if isinstance(a, TermSet):
            stack.extend(sorted(a.items, key=str, reverse=True))
            continue
        out.setdefault(a, None)
    return list(out)


@dataclass(frozen=True)
class Decision:
    """The outcome of prioritizing a set of acts.

    ``top`` are the acts to perform now (first elements of promoted cascades included);
    ``rest`` what to ``p-do-all`` once they are complete; ``promoted`` maps each cascade
    whose first element is in ``top`` to its tail (None when it has no tail);
    ``cycles`` lists the groups of acts whose priorities formed a cycle; ``blockers`` maps
    each act of the rest to the top acts it waits for: those with priority over it, directly
    or through other acts of the set (for the tail of a promoted cascade, its first act)."""

    acts: tuple[Term, ...]
    top: tuple[Term, ...]
    rest: tuple[Term, ...]
    promoted: dict[Term, Term | None]
    cycles: tuple[tuple[Term, ...], ...]
    blockers: dict[Term, tuple[Term, ...]] = field(default_factory=dict)


def decide(
    acts: Iterable[Term],
    higher: Iterable[tuple[Term, Term]],
    aliases: dict[Term, tuple[Term, ...]] | None = None,
) -> Decision:
    """Definitions 4.1 to 4.3 on the expanded set ``acts`` (already through :func:`expand`).

    ``aliases`` maps an act to the acts it stands for: an act expanded to achieve its
    preconditions first (``cascade(Goto(Z3), Recharge-battery)`` for ``Recharge-battery``),
    or done to achieve a precondition of another act (``Goto(Z3)`` for ``Recharge-battery``),
    is compared both as what it does first and as the acts it stands for."""
    acts_t = tuple(dict.fromkeys(acts))
    pairs = set(higher)
    edges = _domination(acts_t, pairs, aliases or {})
    cycles = _cycles(len(acts_t), edges)
    if cycles:
        members_of = {i: k for k, group in enumerate(cycles) for i in group}
        for i in list(edges):
            if i in members_of:
                edges[i] = {j for j in edges[i] if members_of.get(j) != members_of[i]}
    top, rest, promoted, performs, blockers = _split(acts_t, pairs, edges)
    _block(acts_t, edges, performs, blockers)
    top_u = tuple(dict.fromkeys(top))
    rest_u = tuple(dict.fromkeys(rest))
    groups = tuple(tuple(sorted((acts_t[i] for i in g), key=str)) for g in cycles)
    waits = {a: tuple(dict.fromkeys(blockers.get(a, top_u))) for a in rest_u}
    return Decision(acts_t, top_u, rest_u, promoted, groups, waits)


def _domination(
    acts_t: tuple[Term, ...], pairs: set[tuple[Term, Term]], aliases: dict[Term, tuple[Term, ...]]
) -> dict[int, set[int]]:
    """Domination edges between acts of A (Definition 4.1), from the priority pairs only."""
    owners: dict[Term, list[int]] = {}
    for i, a in enumerate(acts_t):
        chain = _heads(a)
        for original in aliases.get(a, ()):
            chain += _heads(original)
        for h in dict.fromkeys(chain):
            owners.setdefault(h, []).append(i)
    edges: dict[int, set[int]] = {}
    wild: list[int] = []
    for x, y in pairs:
        ox = owners.get(x)
        if not ox:
            continue
        if y is ANYTHING:
            wild.extend(ox)
            continue
        for i in ox:
            for j in owners.get(y, ()):
                if i != j:
                    edges.setdefault(i, set()).add(j)
    # ``p-higher(a, anything)``: a is above every other act, except those said explicitly
    # to be above it.
    for i in dict.fromkeys(wild):
        above = {j for j, js in edges.items() if i in js}
        for j in range(len(acts_t)):
            if j != i and j not in above:
                edges.setdefault(i, set()).add(j)
    return edges


def _split(
    acts_t: tuple[Term, ...], pairs: set[tuple[Term, Term]], edges: dict[int, set[int]]
) -> tuple[list[Term], list[Term], dict[Term, Term | None], dict[int, Term], dict[Term, list[Term]]]:
    """The top acts and the rest (Definitions 4.2 and 4.3).

    Also the promoted cascades and their tails, the act performed for each top act of A,
    and the first act each tail waits for."""
    dominated = {j for js in edges.values() for j in js}
    top: list[Term] = []
    rest: list[Term] = []
    promoted: dict[Term, Term | None] = {}
    performs: dict[int, Term] = {}  # index of a top act of A -> the act performed for it
    blockers: dict[Term, list[Term]] = {}
    n = len(acts_t)
    for i, a in enumerate(acts_t):
        if i in dominated and not is_cascade(a):
            rest.append(a)
        elif not is_cascade(a):  # clause 2
            top.append(a)
            performs[i] = a
        elif n > 1 and sum(1 for d in acts_t if d is not a and (a, d) in pairs) == n - 1:
            top.append(a)  # clause 1: the whole cascade is top
            performs[i] = a
        elif i not in dominated:  # clause 3: its first element is top
            head = first(a)
            top.append(head)
            performs[i] = head
            t = promoted[a] = tail(a)
            if t is not None:
                rest.append(t)
                blockers.setdefault(t, []).append(head)
        else:
            rest.append(a)
    return top, rest, promoted, performs, blockers


def _block(
    acts_t: tuple[Term, ...], edges: dict[int, set[int]], performs: dict[int, Term],
    blockers: dict[Term, list[Term]],
) -> None:
    """Each dominated act waits for the top acts it is reachable from.

    The domination graph is acyclic once cycles are set aside, so every dominated act has
    at least one."""
    for i, head in performs.items():
        seen = {i}
        stack = [i]
        while stack:
            v = stack.pop()
            for w in edges.get(v, ()):
                if w not in seen:
                    seen.add(w)
                    stack.append(w)
                    blockers.setdefault(acts_t[w], []).append(head)


def _cycles(n: int, edges: dict[int, set[int]]) -> list[list[int]]:
    """Strongly connected components of more than one act (Tarjan, iterative)."""
    index_of: dict[int, int] = {}
    low: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[int] = []
    out: list[list[int]] = []
    counter = 0
    for root in range(n):
        if root in index_of or root not in edges:
            continue
        work = [(root, iter(sorted(edges.get(root, ()))))]
        index_of[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            v, it = work[-1]
            advanced = False
            for w in it:
                if w not in index_of:
                    index_of[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(edges.get(w, ())))))
                    advanced = True
                    break
                if w in on_stack:
                    low[v] = min(low[v], index_of[w])
            if advanced:
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[v])
            if low[v] == index_of[v]:
                group = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    group.append(w)
                    if w == v:
                        break
                if len(group) > 1:
                    out.append(sorted(group))
    return out
