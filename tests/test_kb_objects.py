"""A derived belief keeps few objects alive: what the cyclic garbage collector walks.

A belief with one justification (most) keeps that justification without a list of its own;
a list is made from the second on. The justifications read back are the same either way.
A deferred origin set keeps the justification it is computed from, not a record of its own.
A belief that one derived belief rests on keeps it as its one dependent, not in a set of its
own (a set from the second on). A functional term is found by its functor and its own tuple
of arguments: no key of its own.
"""

from __future__ import annotations

import gc

from sneps.kb import Justification, KnowledgeBase
from sneps.terms import app, sym


def test_a_belief_with_one_justification_keeps_it_without_a_list_of_its_own() -> None:
    kb = KnowledgeBase()
    rule, a, b = sym("rule"), sym("a"), sym("b")
    for h in (rule, a, b):
        kb.assert_hypothesis(h)
    p = app("Q", sym("c"))
    first, second = Justification(rule, (a,)), Justification(rule, (b,))
    assert kb.add_derived(p, first)
    assert kb.derived[p] is first
    assert kb.justifications(p) == [first]
    assert not kb.add_derived(p, Justification(rule, (a,)))  # (the same one again)
    assert kb.derived[p] is first
    assert not kb.add_derived(p, second)
    assert kb.justifications(p) == [first, second]
    assert not kb.add_derived(p, second)
    assert kb.justifications(p) == [first, second]
    assert kb.unassert(a) == [a]  # (p still justified by b)
    assert kb.unassert(b) == [b, p]
    assert kb.justifications(p) == []


def test_a_derived_belief_in_a_chain_keeps_little_more_than_one_object_alive() -> None:
    kb = KnowledgeBase()
    start = app("P0", sym("a"))
    kb.assert_hypothesis(start)
    rules = [sym(f"r{i}") for i in range(200)]
    for r in rules:
        kb.assert_hypothesis(r)
    made = [app(f"P{i + 1}", sym("a")) for i in range(200)]  # (the terms, made beforehand)
    whys = [Justification(r, (p,)) for r, p in zip(rules, [start, *made], strict=False)]
    was = gc.isenabled()
    gc.disable()
    try:
        gc.collect()
        before = len(gc.get_objects())
        for p, why in zip(made, whys, strict=True):
            kb.add_derived(p, why)
        gc.collect()
        per_belief = (len(gc.get_objects()) - before) / len(made)
    finally:
        if was:
            gc.enable()
    assert kb.support(made[-1]) == frozenset({start, *rules})
    assert per_belief < 1.5


def test_a_functional_term_keeps_only_itself_and_its_arguments_alive() -> None:
    names = [sym(f"objects-c{i}") for i in range(100)]
    was = gc.isenabled()
    gc.disable()
    try:
        gc.collect()
        before = len(gc.get_objects())
        made = [app("ObjectsQ", c, c) for c in names]
        gc.collect()
        per_term = (len(gc.get_objects()) - before - 2) / len(made)  # (less list, functor)
    finally:
        if was:
            gc.enable()
    assert made == [app("ObjectsQ", c, c) for c in names]  # (interned: the same terms)
    assert app("ObjectsQ", names[0], names[1]) is not made[0]
    assert per_term == 2  # (the term and its tuple of arguments)
