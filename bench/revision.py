"""Belief revision's speed: a culprit found among 10,000 hypotheses (goal: under 50 ms).

The knowledge base holds 10,000 told facts ``F(ai)``, the rule ``all(x)(F(x) => G(x))`` and
every ``G(ai)`` derived from them; then ``~G(a5000)`` is told. SNeBR recognises the
contradiction, finds its nogood (``{F(a5000), the rule, ~G(a5000)}``), orders its hypotheses
(``null-order``, and ``explicit``, which asks ``IsLessEntrenched`` of each pair by inference),
removes the culprit with what rested on it, and believes its negation. The time is that of
``settle()``: detection is a listener, nothing is walked. Run with ``python -m bench revision``.
"""

from __future__ import annotations

import time

from sneps.inference import Reasoner
from sneps.snebr import BeliefRevision
from sneps.snepslog import parse_term
from sneps.terms import app, neg, sym

N = 10_000
GOAL_MS = 50.0


def setup(order: str) -> tuple[Reasoner, BeliefRevision]:
    """A reasoner with many hypotheses and a rule, and its belief revision."""
    r = Reasoner()
    br = BeliefRevision(r.kb, holds=r.holds, ask=r.ask, mode="auto", tie_mode="auto", order=order)
    rule = parse_term("all(x)(F(x) => G(x))")
    for i in range(N):
        r.kb.assert_hypothesis(app("F", sym(f"a{i}")))
    r.tell(rule, forward=True)
    return r, br


def once(order: str, rule_least: bool = False) -> tuple[float, float]:
    """(ms to find the culprit, ms for the whole revision) for one contradiction."""
    r, br = setup(order)
    bad = neg(app("G", sym(f"a{N // 2}")))
    if rule_least:  # the rule goes, and with it the 10,000 beliefs derived from it
        rule = parse_term("all(x)(F(x) => G(x))")
        r.tell(app("IsLessEntrenched", rule, app("F", sym(f"a{N // 2}"))))
        r.tell(app("IsLessEntrenched", rule, bad))
    r.tell(bad)
    kb = r.kb
    removing = kb.remove_from_context
    spent: list[float] = []

    def timed(name: str, ps: object) -> list[object]:
        t = time.perf_counter()
        out = removing(name, ps)  # type: ignore[arg-type]
        spent.append(time.perf_counter() - t)
        return out  # type: ignore[return-value]

    kb.remove_from_context = timed  # type: ignore[assignment,method-assign]
    t0 = time.perf_counter()
    done = br.settle()
    total = time.perf_counter() - t0
    assert len(done) == 1 and len(done[0].culprits) == 1
    return (total - sum(spent)) * 1000, total * 1000


def main() -> None:
    """Time each entrenchment order's revision and print the figures."""
    print(f"Belief revision: a culprit among {N:,} hypotheses (goal: under {GOAL_MS:.0f} ms)")
    for order, rule_least, what in (
        ("null-order", False, "culprit F(a5000), 1 belief withdrawn"),
        ("explicit", False, "culprit F(a5000), 1 belief withdrawn"),
        ("explicit", True, "culprit the rule, 10,000 beliefs withdrawn"),
    ):
        runs = [once(order, rule_least) for _ in range(3)]
        find, total = min(f for f, _ in runs), min(t for _, t in runs)
        verdict = "ok" if find < GOAL_MS else "SLOW"
        print(f"  set-order {order:<10} culprit found {find:7.2f} ms {verdict:<4}"
              f" revised (withdrawals included) {total:8.2f} ms  ({what})")
