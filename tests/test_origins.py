"""Origin sets: their cost is in proportion to their own size, not to the hypotheses told."""

from __future__ import annotations

import random
import tracemalloc
from collections.abc import Callable
from functools import partial

from sneps.inference import Reasoner
from sneps.kb import KnowledgeBase
from sneps.origins import DENSE, SMALL, Origin
from sneps.snebr import BeliefRevision
from sneps.snepslog import parse_term
from sneps.terms import Term, app, neg, sym

RULE = "all(x)(F(x) => G(x))"


def premises(n: int) -> Reasoner:
    """``n`` told ``F(ai)`` and the rule, every ``G(ai)`` derived by forward inference."""
    r = Reasoner()
    for i in range(n):
        r.kb.assert_hypothesis(app("F", sym(f"a{i}")))
    r.tell(parse_term(RULE), forward=True)
    return r


def peak_bytes(job: Callable[[], object]) -> int:
    """The peak of the memory allocated while ``job()`` runs (deterministic: no timing)."""
    tracemalloc.start()
    try:
        job()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_the_origin_sets_of_n_premises_take_memory_in_proportion_to_n() -> None:
    # With one bit per hypothesis in every origin set, the set of G(ai) was i bits wide:
    # the memory of N premises grew as N^2 (2.7 times more a premise at 4,000 than at 500).
    per: dict[int, float] = {}
    for n in (500, 4_000):
        r = premises(n)
        g = app("G", sym("a0"))
        per[n] = peak_bytes(partial(r.kb.holds_in, g, ())) / n  # (forces every origin set)
        assert r.kb.origin_sets(app("G", sym(f"a{n - 1}"))) == [
            ("der", frozenset({parse_term(RULE), app("F", sym(f"a{n - 1}"))}))
        ]
    assert per[4_000] < 1.3 * per[500], per


def test_reading_one_beliefs_support_computes_only_what_it_rests_on() -> None:
    r = premises(4_000)
    g = app("G", sym("a17"))
    got: list[object] = []
    cost = peak_bytes(lambda: got.append(r.kb.origin_sets(g)))
    assert got == [[("der", frozenset({parse_term(RULE), app("F", sym("a17"))}))]]
    assert cost < 20_000  # (every deferred origin set computed: over 1 MB)


def test_a_culprit_with_one_belief_on_it_is_removed_without_computing_every_origin_set() -> None:
    r = premises(4_000)
    br = BeliefRevision(r.kb, holds=r.holds, ask=r.ask, mode="auto", tie_mode="auto")
    r.tell(neg(app("G", sym("a9"))))
    done: list[object] = []
    cost = peak_bytes(lambda: done.extend(br.settle()))
    assert len(done) == 1
    assert not r.kb.believes(app("G", sym("a9"))) or not r.kb.believes(neg(app("G", sym("a9"))))
    assert r.kb.believes(app("G", sym("a10")))
    assert cost < 100_000  # (every deferred origin set computed: over 1 MB)


def test_unions_and_subsets_of_origin_sets_in_either_form_are_those_of_their_hypotheses() -> None:
    kb = KnowledgeBase()
    hyps: list[Term] = [sym(f"h{i}") for i in range(3 * DENSE * SMALL)]
    for h in hyps:
        kb.assert_hypothesis(h)
    rng = random.Random(7)

    def some() -> tuple[Origin, frozenset[Term]]:
        k = rng.choice([1, 2, SMALL, SMALL + 1, 3 * SMALL, 5 * DENSE])
        lo = rng.randrange(len(hyps) - k + 1)
        pool = hyps[lo:lo + k] if rng.random() < 0.5 else hyps
        s = frozenset(rng.sample(pool, min(k, len(pool))))
        m: Origin = frozenset()
        for h in s:
            m = kb.union(m, frozenset((h,)))
        return m, s

    kinds: set[type] = set()
    for _ in range(400):
        (a, sa), (b, sb) = some(), some()
        kinds.update((type(a), type(b)))
        assert kb.hypotheses_of(a) == sa and kb.hypotheses_of(b) == sb
        u = kb.union(a, b)
        assert kb.hypotheses_of(u) == sa | sb
        assert kb.within(a, u) and kb.within(b, u)
        assert kb.within(a, b) == (sa <= sb)
        assert kb.union(a, b) == kb.union(b, a)  # (one form for one set of hypotheses)
    assert kinds == {int, frozenset}  # (both forms were met)
