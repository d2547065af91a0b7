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
treated as equal) and is reported by naming the acts; the result is deterministic. Acts
that ``contend`` for a modality are not left to race for it: one is chosen, the one
``kept`` from an earlier decision when there is one, and the others wait for it.

Before anything is told, :func:`rankings` reads the priorities a belief can conclude (a
rule's antecedents are their conditions) and :func:`closing_cycle` finds a cycle of them
whose conditions can hold together: a priority that would make one is refused (both in
:mod:`sneps.acting.rankings`, importable from here).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from itertools import compress, repeat
from operator import is_, not_

from ..terms import (
    App,
    Term,
    TermSet,
    app,
    members,
    sym,
)

__all__ = [
    "ANYTHING", "Decision", "Ranking", "closing_cycle", "decide", "expand", "first", "heads_of",
    "is_cascade", "rankings", "tail",
]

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
    chain = [a]
    while type(a) is App and a.functor == "cascade":  # (is_cascade, first: inline)
        a = a.args[0]
        chain.append(a)
    return chain


_heads = heads_of


_SETS = frozenset(("p-do-all", "do-all"))


def expand(acts: Iterable[Term]) -> list[Term]:
    """The heads of a set of acts (Definition 4.4).

    The acts with nested ``p-do-all`` sets spliced in, and a ``do-all`` or ``p-do-all`` of a
    single act replaced by the act. Order is kept, duplicates dropped.
    """
    given = list(acts)
    kinds = set(map(type, given))
    if TermSet not in kinds and (App not in kinds or _SETS.isdisjoint(
            [a.functor for a in given if type(a) is App])):
        return list(dict.fromkeys(given))  # (nothing to splice in)
    out: dict[Term, None] = {}
    stack = given[::-1]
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
    or through other acts of the set (for the tail of a promoted cascade, its first act).
    """

    acts: tuple[Term, ...]
    top: tuple[Term, ...]
    rest: tuple[Term, ...]
    promoted: dict[Term, Term | None]
    cycles: tuple[tuple[Term, ...], ...]
    blockers: dict[Term, tuple[Term, ...]] = field(default_factory=dict)
    chosen: tuple[Term, ...] = ()
    """The acts of the cycles chosen to go first among those of their cycle that contend
    with them for a modality (see ``kept`` in :func:`decide`)."""
    ties: tuple[tuple[Term, Term], ...] = ()
    """The pairs ``(a, b)`` of a cycle that the choice ranked: ``b`` waits for ``a``."""


def decide(
    acts: Iterable[Term],
    higher: Iterable[tuple[Term, Term]],
    aliases: dict[Term, tuple[Term, ...]] | None = None,
    contend: Iterable[tuple[Term, Term]] = (),
    kept: Iterable[Term] = (),
) -> Decision:
    """Definitions 4.1 to 4.3 on the expanded set ``acts`` (already through :func:`expand`).

    ``aliases`` maps an act to the acts it stands for: an act expanded to achieve its
    preconditions first (``cascade(Goto(Z3), Recharge-battery)`` for ``Recharge-battery``),
    or done to achieve a precondition of another act (``Goto(Z3)`` for ``Recharge-battery``),
    is compared both as what it does first and as the acts it stands for.

    The acts of a cycle are equal, but for a modality: of those that ``contend`` for one
    (pairs of acts, either way round), the one standing for an act of ``kept`` (as itself,
    an act on its chain of first elements or an act it stands for) goes first, and the
    others wait for it; with none kept they are all top, and ``chosen`` is the first of
    them, the one that takes the modality when they are begun in order. Without that, each
    decision would let another
    one take the modality, and undo what the last one began (going back and forth between
    two zones).
    """
    acts_t = tuple(dict.fromkeys(acts))
    pairs = set(higher)
    al = aliases or {}
    n = len(acts_t)
    # (each act its own chain, standing for no other: the commonest)
    own = not al and (App not in set(map(type, acts_t))
                      or "cascade" not in {a.functor for a in acts_t if type(a) is App})
    edges, into = _own_domination(acts_t, pairs) if own else _domination(acts_t, pairs, al)
    masks = _order(edges, list(into))
    if own and masks is not None:
        return _own_decision(acts_t, into, masks)
    cycles = [] if masks is not None else _cycles(n, edges)
    chosen: list[Term] = []
    ties: list[tuple[Term, Term]] = []
    if cycles:
        members_of = {i: k for k, group in enumerate(cycles) for i in group}
        for i in list(edges):
            if i in members_of:
                edges[i] = {j for j in edges[i] if members_of.get(j) != members_of[i]}
        rivals = {frozenset(p) for p in contend}
        keep = set(kept)
        for group in cycles:
            first_, ranked = _tie_break(acts_t, group, rivals, keep, al)
            if first_ is None:
                continue
            chosen.append(acts_t[first_])
            for j in group if ranked else ():
                if j != first_ and frozenset((acts_t[first_], acts_t[j])) in rivals:
                    edges.setdefault(first_, set()).add(j)
                    ties.append((acts_t[first_], acts_t[j]))
        into = _into(n, edges)
    top, rest, promoted, performs, blockers = _split(acts_t, pairs, into)
    if cycles:
        # (set aside, the cycles leave a graph without one: each group's edges are a star;
        # with cycles, a cascade above every other act may be top without being a source)
        masks = _order(edges, list(into), performs)
    assert masks is not None
    _block(acts_t, performs, blockers, masks)
    top_u = tuple(dict.fromkeys(top))
    rest_u = tuple(dict.fromkeys(rest))
    groups = tuple(tuple(sorted((acts_t[i] for i in g), key=str)) for g in cycles)
    # (the tuple of each list of blockers, made once for the acts that share it)
    one: dict[int, tuple[Term, ...]] = {}
    waits: dict[Term, tuple[Term, ...]] = {}
    for a in rest_u:
        b = blockers.get(a)
        if b is None:
            waits[a] = top_u
            continue
        w = one.get(id(b))
        if w is None:
            w = one[id(b)] = tuple(dict.fromkeys(b)) if len(b) > 1 else (b[0],)
        waits[a] = w
    return Decision(acts_t, top_u, rest_u, promoted, groups, waits, tuple(chosen), tuple(ties))


def _tie_break(
    acts_t: tuple[Term, ...], group: list[int], rivals: set[frozenset[Term]], keep: set[Term],
    aliases: dict[Term, tuple[Term, ...]],
) -> tuple[int | None, bool]:
    """The act of a cycle that goes first on the modality it contends for.

    None when no two acts of the group contend. Also whether it is ranked over the others
    (it stands for what was kept): else it is only the first of them.
    """
    contending = [i for i in group
                  if any(j != i and frozenset((acts_t[i], acts_t[j])) in rivals for j in group)]
    if not contending:
        return None, False

    def stands_for(i: int) -> set[Term]:
        a = acts_t[i]
        return {*_heads(a), *(h for o in aliases.get(a, ()) for h in _heads(o))}

    marked = [i for i in contending if stands_for(i) & keep]
    unmarked = [i for i in contending if i not in marked]
    if marked and unmarked:
        return marked[0], True
    return contending[0], False


def _owners(
    acts_t: tuple[Term, ...], aliases: dict[Term, tuple[Term, ...]]
) -> dict[Term, list[int]]:
    """The acts of A each act is on the chain of (or on that of what it stands for)."""
    owners: dict[Term, list[int]] = {}
    for i, a in enumerate(acts_t):
        if (type(a) is not App or a.functor != "cascade") and a not in aliases:
            found = owners.get(a)  # (an act that is its own chain, and stands for no other)
            if found is None:
                owners[a] = [i]
            else:
                found.append(i)
            continue
        chain = _heads(a)
        for original in aliases.get(a, ()):
            chain += _heads(original)
        for h in dict.fromkeys(chain):
            owners.setdefault(h, []).append(i)
    return owners


def _domination(
    acts_t: tuple[Term, ...], pairs: set[tuple[Term, Term]], aliases: dict[Term, tuple[Term, ...]]
) -> tuple[dict[int, set[int]], list[int]]:
    """Domination edges between acts of A (Definition 4.1), from the priority pairs only.

    Also the number of edges into each act.
    """
    edges: dict[int, set[int]] = {}
    wild: list[int] = []
    owners = _owners(acts_t, aliases)
    for x, y in pairs:
        ox = owners.get(x)
        if not ox:
            continue
        if y is ANYTHING:
            wild.extend(ox)
            continue
        oy = owners.get(y)
        if not oy:
            continue
        for i in ox:
            for j in oy:
                if i != j:
                    found_j = edges.get(i)
                    if found_j is None:
                        edges[i] = {j}
                    else:
                        found_j.add(j)
    _above_anything(len(acts_t), edges, wild)
    return edges, _into(len(acts_t), edges)


def _own_domination(
    acts_t: tuple[Term, ...], pairs: set[tuple[Term, Term]]
) -> tuple[dict[int, set[int]], list[int]]:
    """:func:`_domination` where each act is its own chain and stands for no other.

    Each act is then the one owner of itself, and each pair makes one edge, its own.
    """
    edges: dict[int, set[int]] = {}
    n = len(acts_t)
    into = [0] * n
    if not pairs:
        return edges, into
    index = {a: i for i, a in enumerate(acts_t)}
    xs, ys = zip(*pairs, strict=True)
    if any(map(is_, ys, repeat(ANYTHING))):  # (by identity: ``in`` would compare as terms)
        wild = [i for x, y in pairs if y is ANYTHING and (i := index.get(x)) is not None]
        pairs = {(x, y) for x, y in pairs if y is not ANYTHING}
        edges, into = _own_domination(acts_t, pairs)
        _above_anything(n, edges, wild)
        return edges, _into(n, edges)
    get = index.get
    for i, j in zip(map(get, xs), map(get, ys), strict=True):
        if i is None or j is None or i == j:
            continue
        into[j] += 1
        found = edges.get(i)
        if found is None:
            edges[i] = {j}
        else:
            found.add(j)
    return edges, into


def _own_decision(acts_t: tuple[Term, ...], into: list[int], masks: list[int]) -> Decision:
    """:func:`decide` where each act is its own chain and stands for no other, with no cycle.

    The top acts are those nothing is above (clause 2), the rest the others, and each of
    them waits for the top acts it is reachable from (``masks``, from :func:`_order`).
    """
    top = tuple(compress(acts_t, map(not_, into)))
    rest = tuple(compress(acts_t, into))
    reached = list(compress(masks, into))
    known: dict[int, tuple[Term, ...]] = {}
    for m in set(reached):
        heads: list[Term] = []
        left = m
        while left:
            low = left & -left
            heads.append(acts_t[low.bit_length() - 1])
            left ^= low
        known[m] = tuple(heads) if heads else top
    return Decision(acts_t, top, rest, {}, (),
                    {a: known[m] for a, m in zip(rest, reached, strict=True)})


def _above_anything(n: int, edges: dict[int, set[int]], wild: list[int]) -> None:
    """``p-higher(a, anything)`` for each act ``a`` of ``wild``.

    It is above every other act, except those said explicitly to be above it.
    """
    for i in dict.fromkeys(wild):
        above = {j for j, js in edges.items() if i in js}
        for j in range(n):
            if j != i and j not in above:
                edges.setdefault(i, set()).add(j)


def _split(
    acts_t: tuple[Term, ...], pairs: set[tuple[Term, Term]], dominated: list[int]
) -> tuple[
    list[Term], list[Term], dict[Term, Term | None], dict[int, Term], dict[Term, list[Term]]
]:
    """The top acts and the rest (Definitions 4.2 and 4.3).

    Also the promoted cascades and their tails, the act performed for each top act of A,
    and the first act each tail waits for. ``dominated`` counts the edges into each act.
    """
    top: list[Term] = []
    rest: list[Term] = []
    promoted: dict[Term, Term | None] = {}
    performs: dict[int, Term] = {}  # index of a top act of A -> the act performed for it
    blockers: dict[Term, list[Term]] = {}
    n = len(acts_t)
    for i, a in enumerate(acts_t):
        if type(a) is not App or a.functor != "cascade":  # (what is_cascade says)
            if dominated[i]:
                rest.append(a)
            else:  # clause 2
                top.append(a)
                performs[i] = a
        elif n > 1 and sum(1 for d in acts_t if d is not a and (a, d) in pairs) == n - 1:
            top.append(a)  # clause 1: the whole cascade is top
            performs[i] = a
        elif not dominated[i]:  # clause 3: its first element is top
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
    acts_t: tuple[Term, ...], performs: dict[int, Term], blockers: dict[Term, list[Term]],
    masks: list[int],
) -> None:
    """Each dominated act waits for the top acts it is reachable from.

    ``masks`` holds, for each act, one bit for each act of ``performs`` it is reachable
    from or is (an act's bit is its index: see :func:`_order`). Each act's top acts are
    taken in the order of ``performs``, the acts' order, as a search from each top act in
    turn would find them; acts reached from the same ones share their tuple.
    """
    known: dict[int, list[Term]] = {}
    for w, m in enumerate(masks):
        if not m:
            continue
        if w in performs:
            m &= ~(1 << w)  # (not reached from itself: the graph has no cycle)
            if not m:
                continue
        heads = known.get(m)
        if heads is None:
            heads = known[m] = []
            rest = m
            while rest:
                low = rest & -rest
                heads.append(performs[low.bit_length() - 1])
                rest ^= low
        found = blockers.get(acts_t[w])
        if found is None:
            blockers[acts_t[w]] = heads
        else:
            blockers[acts_t[w]] = found + heads


def _into(n: int, edges: dict[int, set[int]]) -> list[int]:
    """The number of edges into each of the ``n`` acts."""
    into = [0] * n
    for js in edges.values():
        for j in js:
            into[j] += 1
    return into


def _order(
    edges: dict[int, set[int]], into: list[int], seeds: Iterable[int] | None = None
) -> list[int] | None:
    """Which of ``seeds`` reaches each act, or None when the acts with edges make a cycle.

    One bit per act of ``seeds`` (its index), each act's bit set for itself and for every act
    it reaches; ``seeds`` are by default the acts nothing is above. (Kahn: every act with an
    edge out can be taken off in turn, once all those above it are; ``into``, the edges into
    each act, is used up.)
    """
    masks = [0] * len(into)
    free = [i for i in edges if not into[i]]
    for i in free if seeds is None else seeds:
        masks[i] = 1 << i
    left = len(edges)
    while free:
        v = free.pop()
        left -= 1
        m = masks[v]
        for j in edges[v]:
            masks[j] |= m
            into[j] -= 1
            if not into[j] and j in edges:
                free.append(j)
    return None if left else masks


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


# The priorities a belief concludes, read before it is told (a module of their own), are
# importable from here as they always were.
from .rankings import Ranking, closing_cycle, rankings  # noqa: E402
