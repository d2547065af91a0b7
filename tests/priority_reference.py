"""The decision functions of :mod:`sneps.acting.priority` before issue 17's seventh session.

Kept verbatim as the oracle of ``test_acting_decide_same``.
"""

from __future__ import annotations

from collections.abc import Iterable

from sneps.acting.priority import ANYTHING, Decision, _heads, first, is_cascade, tail
from sneps.terms import App, Term, TermSet, members


def expand(acts: Iterable[Term]) -> list[Term]:
    """The heads of a set of acts (Definition 4.4).

    The acts with nested ``p-do-all`` sets spliced in, and a ``do-all`` or ``p-do-all`` of a
    single act replaced by the act. Order is kept, duplicates dropped.
    """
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
    edges = _domination(acts_t, pairs, al)
    cycles = _cycles(len(acts_t), edges)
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
    top, rest, promoted, performs, blockers = _split(acts_t, pairs, edges)
    _block(acts_t, edges, performs, blockers)
    top_u = tuple(dict.fromkeys(top))
    rest_u = tuple(dict.fromkeys(rest))
    groups = tuple(tuple(sorted((acts_t[i] for i in g), key=str)) for g in cycles)
    waits = {a: top_u if (b := blockers.get(a)) is None else tuple(dict.fromkeys(b))
             if len(b) > 1 else (b[0],) for a in rest_u}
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
) -> dict[int, set[int]]:
    """Domination edges between acts of A (Definition 4.1), from the priority pairs only."""
    owners = _owners(acts_t, aliases)
    edges: dict[int, set[int]] = {}
    wild: list[int] = []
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
) -> tuple[
    list[Term], list[Term], dict[Term, Term | None], dict[int, Term], dict[Term, list[Term]]
]:
    """The top acts and the rest (Definitions 4.2 and 4.3).

    Also the promoted cascades and their tails, the act performed for each top act of A,
    and the first act each tail waits for.
    """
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
    at least one.
    """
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


def _acyclic(n: int, edges: dict[int, set[int]]) -> bool:
    """Is the graph of ``n`` acts without a cycle?

    (Kahn: every act with an edge out can be taken off in turn.)
    """
    into = [0] * n
    for js in edges.values():
        for j in js:
            into[j] += 1
    free = [i for i in edges if not into[i]]
    left = len(edges)  # (an act with no edge out is on no cycle)
    while free:
        left -= 1
        for j in edges[free.pop()]:
            into[j] -= 1
            if not into[j] and j in edges:
                free.append(j)
    return not left


def _cycles(n: int, edges: dict[int, set[int]]) -> list[list[int]]:
    """Strongly connected components of more than one act (Tarjan, iterative)."""
    if _acyclic(n, edges):
        return []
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
