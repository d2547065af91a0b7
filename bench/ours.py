"""Our side of the workloads of :mod:`bench.peers`.

Only those that :mod:`bench.acting` and :mod:`bench.inference` do not already have.

- :func:`count`: the recursive counting agent, by a recursive plan or by ``sniterate``;
- :func:`facts`: grandparents over a tree of N ``Parent`` facts, one rule;
- :func:`deep`: run a function in a thread with a deep stack (see :func:`count`).

All times are CPU seconds (``time.process_time``).
"""

from __future__ import annotations

import gc
import itertools
import sys
import threading
import time
from collections.abc import Callable
from typing import Any, TypeVar

from bench.peers import grandparents, tree_edges
from sneps.acting.executive import Executive
from sneps.inference import Reasoner
from sneps.snepslog import parse, parse_term
from sneps.terms import Term, app, entail, forall, sym, var

__all__ = ["ITERATIVE", "RECURSIVE", "count", "deep", "facts"]

T = TypeVar("T")

RECURSIVE = """
all(x, y)(Succ(x, y) => ActPlan(count(x), count(y))).
ActPlan(count(n{n}), believe(Counted(n{n}))).
"""
"""Counting by subgoals: the plan of ``count(x)`` is ``count(y)`` for the successor ``y`` of
``x`` (deduced from a rule and ``Succ(ni, ni+1)``), until ``n``. SNePS has no arithmetic:
the numbers are the individuals ``n0..nN`` and their order is N facts ``Succ``."""

ITERATIVE = """
Counter(n0). Counting.
all(x, y)(Succ(x, y) => ActPlan(step(x), snsequence(disbelieve(Counter(x)), believe(Counter(y))))).
ActPlan(step(n{n}), snsequence(disbelieve(Counting), believe(Counted(n{n})))).
"""
"""Counting by iteration: ``sniterate({if(Counting, withsome(?x, Counter(?x), step(?x)))})``;
each round is one goal (find the counter, plan its step, believe the next)."""

LOOP = "sniterate({if(Counting, withsome(?x, Counter(?x), step(?x)))})"


def deep(fn: Callable[..., T], *args: Any, stack_mb: int = 512) -> T:
    """Run ``fn(*args)`` in a thread with a big stack and a recursion limit of a million.

    The stack is ``stack_mb`` MiB. The executive's continuations unwind recursively when a nested
    act completes (each level of a recursive plan, each round of ``sniterate``): past a few hundred
    levels that exceeds Python's default limit of 1,000 frames.
    """
    out: dict[str, Any] = {}

    def run() -> None:
        try:
            out["value"] = fn(*args)
        except BaseException as err:  # re-raised in the caller's thread
            out["error"] = err

    limit = sys.getrecursionlimit()
    old = threading.stack_size(stack_mb * 1024 * 1024)
    sys.setrecursionlimit(1_000_000)
    try:
        t = threading.Thread(target=run, name="bench-deep")
        t.start()
    finally:
        threading.stack_size(old)
    t.join()
    sys.setrecursionlimit(limit)
    if "error" in out:
        raise out["error"]
    return out["value"]  # type: ignore[no-any-return]


def _load(r: Reasoner, text: str) -> None:
    for c in parse(text):
        assert c.term is not None
        r.tell(c.term)


def count(n: int, how: str = "recursive") -> dict[str, Any]:
    """Count to ``n`` by subgoals, ``how`` being ``recursive`` or ``sniterate``.

    ``setup`` is telling the numbers and the plans; ``cpu`` the counting (``goals`` performed).
    """
    t0 = time.process_time()
    r = Reasoner()
    numbers = [sym(f"n{i}") for i in range(n + 1)]
    for a, b in itertools.pairwise(numbers):
        r.tell(app("Succ", a, b))
    _load(r, (RECURSIVE if how == "recursive" else ITERATIVE).format(n=n))
    ex = Executive(r)
    act: Term = app("count", numbers[0]) if how == "recursive" else parse_term(LOOP)
    setup = time.process_time() - t0
    t0 = time.process_time()
    ex.perform(act)
    cpu = time.process_time() - t0
    assert r.kb.believes(app("Counted", numbers[n])), f"did not count to {n}"
    return {"goals": n + 1, "cpu": cpu, "setup": setup}


def facts(n: int, queries: int = 1_000) -> dict[str, float]:
    """Grandparents over ``n`` facts ``Parent(pi, pj)`` and one rule, four ways.

    The facts are the tree of :func:`bench.peers.tree_edges`, the rule ``all(x, y, z)({Parent(x, y),
    Parent(y, z)} &=> Grand(x, z))``: ``load`` tells the facts, ``ground`` answers ``queries``
    questions ``Grand(pk, ?z)`` (mean per question), ``all`` answers ``Grand(?x, ?z)``; ``forward``
    tells the rule first and the facts with forward inference (every Grand derived as the facts
    come).
    """
    people = [sym(f"p{i}") for i in range(n + 1)]
    edges = [app("Parent", people[p], people[c]) for p, c in tree_edges(n)]
    x, y, z = var("x"), var("y"), var("z")
    rule = forall(
        [x, y, z],
        entail([app("Parent", x, y), app("Parent", y, z)], [app("Grand", x, z)], kind="and"),
    )
    r = Reasoner()
    t0 = time.process_time()
    for e in edges:
        r.tell(e)
    load = time.process_time() - t0
    r.tell(rule)
    queries = max(1, min(queries, n // 4))
    step = max(1, (n // 4) // queries)
    qz = var("?z")
    gc.collect()  # (the load's garbage, so that where a full collection falls is not timed)
    t0 = time.process_time()
    for k in range(queries):
        r.ask(app("Grand", people[k * step], qz))
    ground = time.process_time() - t0
    t0 = time.process_time()
    answers = r.ask(app("Grand", var("?x"), qz))
    every = time.process_time() - t0
    assert len(answers) == grandparents(n), (len(answers), grandparents(n))
    r2 = Reasoner()
    r2.tell(rule)
    t0 = time.process_time()
    for e in edges:
        r2.tell(e, forward=True)
    forward = time.process_time() - t0
    return {
        "load": load,
        "ground": ground / queries,
        "all": every,
        "forward": forward,
        "answers": len(answers),
    }
