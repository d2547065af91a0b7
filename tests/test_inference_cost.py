"""Inference does no work nobody asked for.

No origin set built before it is needed, no negation built to be looked up, no cyclic
collection in the middle of a question.

Work is observed, not timed: what the knowledge base holds, which terms exist, what the
garbage collector reports.
"""

from __future__ import annotations

import gc
from collections.abc import Callable

from sneps.inference import Reasoner
from sneps.terms import Term, Variable, app, entail, forall, sym, var

x = var("x")


def _chain(n: int, v: Variable = x) -> tuple[Reasoner, list[Term], list[Term]]:
    """A reasoner told ``all(x)(Pi(x) => Pi+1(x))``, i = 1..n; its rules and atoms.

    The atoms are ``Pi(c)`` for a constant of its own (so that no other test built them).
    """
    r = Reasoner()
    rules = [
        forall([v], entail([app(f"Cost{i}", v)], [app(f"Cost{i + 1}", v)]))
        for i in range(1, n + 1)
    ]
    for rule in rules:
        r.tell(rule)
    c = sym(f"cost-{n}-{id(r)}")
    return r, rules, [app(f"Cost{i}", c) for i in range(1, n + 2)]


def test_a_forward_chain_computes_no_origin_set_until_one_is_asked_for() -> None:
    r, rules, atoms = _chain(300)
    r.tell(atoms[0], forward=True)
    assert r.kb.believes(atoms[-1])
    assert not any(a in r.kb._origins for a in atoms[1:])  # deferred, not built
    (support,) = r.kb.origin_sets(atoms[-1])
    assert support == ("der", frozenset([atoms[0], *rules]))
    (middle,) = r.kb.origin_sets(atoms[150])
    assert middle == ("der", frozenset([atoms[0], *rules[:150]]))


def test_a_deferred_origin_set_still_decides_what_a_smaller_context_keeps() -> None:
    r, rules, atoms = _chain(5)
    r.tell(atoms[0], forward=True)
    gone = r.kb.remove_from_context(r.kb.current_context, [rules[2]])
    assert gone == [rules[2], *atoms[3:]]
    assert all(r.kb.believes(a) for a in atoms[:3])
    assert not any(r.kb.believes(a) for a in atoms[3:])


def test_withdrawing_a_rule_of_a_deferred_chain_withdraws_what_rested_on_it() -> None:
    r, rules, atoms = _chain(6)
    r.tell(atoms[0], forward=True)
    assert r.kb.unassert(rules[3]) == [rules[3], *atoms[4:]]
    assert r.kb.believes(atoms[3]) and not r.kb.believes(atoms[4])
    (support,) = r.kb.origin_sets(atoms[3])
    assert support == ("der", frozenset([atoms[0], *rules[:3]]))


def test_a_second_derivation_of_a_deferred_belief_keeps_both_origin_sets() -> None:
    r, rules, atoms = _chain(3)
    r.tell(atoms[0], forward=True)
    shortcut = forall([x], entail([app("Cost1", x)], [app("Cost4", x)]))
    r.tell(shortcut, forward=True)
    r.forward([atoms[0]])
    sets = sorted(r.kb.origin_sets(atoms[3]), key=lambda s: len(s[1]))
    assert sets == [
        ("der", frozenset([atoms[0], shortcut])),
        ("der", frozenset([atoms[0], *rules])),
    ]


def test_deriving_a_belief_does_not_build_its_negation_to_look_it_up() -> None:
    r, _, atoms = _chain(3)
    r.tell(atoms[0], forward=True)
    assert r.kb.believes(atoms[-1])
    assert all(("n", a) not in Term._table for a in atoms)


def test_a_backward_chain_runs_no_cyclic_collection_while_it_is_answered() -> None:
    r, _, atoms = _chain(3_000, var("y"))
    r.tell(atoms[0])
    runs: list[int] = []  # the generations collected

    def heard(phase: str, info: dict[str, int]) -> None:
        if phase == "start":
            runs.append(info["generation"])

    gc.collect()
    gc.callbacks.append(heard)
    try:
        assert r.ask(atoms[-1]) == [atoms[-1]]
    finally:
        gc.callbacks.remove(heard)
    assert len(runs) <= 1, runs  # (at most the one put off until the answer)


def test_forward_chaining_through_a_rule_of_several_antecedents_leaves_no_cyclic_garbage(
) -> None:
    from sneps.snepslog import parse_term

    from conftest import tell_all

    r = tell_all("all(z, r)({Role(z, r), In(z)} &=> At(r)).\nRole(a, field). Role(b, dump).\n")
    told = [parse_term(f"In({room})") for room in ("a", "b")]
    gc.collect()
    gc.disable()
    gc.set_debug(gc.DEBUG_SAVEALL)
    try:
        for p in told * 20:
            r.tell(p, forward=True)  # (At(r) derived: the rule's variables bound by a walk)
            assert r.kb.believes(parse_term("At(field)" if p == told[0] else "At(dump)"))
            r.untell(p)
        gc.collect()
        left = [getattr(o, "__qualname__", "") for o in gc.garbage]
    finally:
        gc.set_debug(0)
        gc.garbage.clear()
        gc.enable()
    assert not [q for q in left if "_bindings" in q]  # (freed as each is done with)


def _cyclic_garbage(job: Callable[[], object]) -> list[str]:
    """The qualified names of the functions ``job`` leaves to the cyclic collector."""
    gc.collect()
    gc.disable()
    gc.set_debug(gc.DEBUG_SAVEALL)
    try:
        job()
        gc.collect()
        return [getattr(o, "__qualname__", "") for o in gc.garbage if callable(o)]
    finally:
        gc.set_debug(0)
        gc.garbage.clear()
        gc.enable()


def test_listing_the_variables_of_a_term_leaves_no_cyclic_garbage() -> None:
    from sneps.snepslog import parse_term
    from sneps.walks import variables

    t = parse_term("all(x, y)({P(x, y), Q(y)} &=> R(x, f(y)))")
    assert _cyclic_garbage(lambda: [list(variables(t)) for _ in range(20)]) == []


def test_finding_the_rankings_of_a_belief_and_a_cycle_leaves_no_cyclic_garbage() -> None:
    from sneps.acting.priority import closing_cycle, rankings
    from sneps.snepslog import parse_term

    def job() -> None:
        for _ in range(20):
            known = rankings(parse_term("Low => Holds(p-higher(Search, Recharge), NOW)"))
            told = rankings(parse_term("Holds(p-higher(Recharge, Search), NOW)"))
            assert closing_cycle(told, known) is not None

    assert _cyclic_garbage(job) == []
