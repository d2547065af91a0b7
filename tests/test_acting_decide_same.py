"""The decision functions decide as they did before they were made cheaper (issue 17).

The oracle is the former code, kept verbatim in ``tests/priority_reference.py``: a search
from each top act for the acts it blocks, a separate test for cycles, owners of every act
looked up through its chain. Random sets of acts (constants and cascades, nested, with
duplicates), priority pairs between acts on their chains (``anything`` included, cycles
included), aliases, acts contending for a modality and acts kept from a decision before.
"""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

import priority_reference as ref
from sneps.acting.priority import ANYTHING, Decision, _heads, decide, expand
from sneps.terms import Term, app, sym, tset

NAMES = [sym(f"A{i}") for i in range(6)]


def _act(depth: int) -> st.SearchStrategy[Term]:
    if depth == 0:
        return st.sampled_from(NAMES)
    return st.one_of(
        st.sampled_from(NAMES),
        st.lists(_act(depth - 1), min_size=1, max_size=3).map(lambda xs: app("cascade", *xs)),
    )


@st.composite
def situations(draw: st.DrawFn) -> dict[str, object]:
    acts = draw(st.lists(_act(2), min_size=0, max_size=7))
    chain = [h for a in acts for h in _heads(a)] + NAMES
    aliases: dict[Term, tuple[Term, ...]] = {}
    for a in acts:
        if draw(st.integers(0, 4)) == 0:
            aliases[a] = tuple(draw(st.lists(_act(1), min_size=1, max_size=2)))
    chain += [h for xs in aliases.values() for x in xs for h in _heads(x)]
    node = st.sampled_from(chain)
    higher = draw(st.lists(st.tuples(node, st.one_of(node, st.just(ANYTHING))), max_size=14))
    contend = draw(st.lists(st.tuples(st.sampled_from(acts or NAMES),
                                      st.sampled_from(acts or NAMES)), max_size=4))
    kept = draw(st.lists(node, max_size=2))
    return {"acts": acts, "higher": higher, "aliases": aliases or None,
            "contend": contend, "kept": kept}


@st.composite
def plain_situations(draw: st.DrawFn) -> dict[str, object]:
    """Acts that are each their own chain (constants, no aliases), the commonest decision."""
    acts = draw(st.lists(st.sampled_from([*NAMES, ANYTHING]), max_size=7))
    node = st.sampled_from([*NAMES, ANYTHING, sym("B0")])
    higher = draw(st.lists(st.tuples(node, node), max_size=12))
    return {"acts": acts, "higher": higher}


def _seen(d: Decision) -> tuple[object, ...]:
    return (d.acts, d.top, d.rest, list(d.promoted.items()), d.cycles,
            list(d.blockers.items()), d.chosen, d.ties)


@settings(max_examples=600, deadline=None)
@given(situations())
def test_a_decision_is_the_one_the_former_code_made(s: dict[str, object]) -> None:
    assert _seen(decide(**s)) == _seen(ref.decide(**s))  # type: ignore[arg-type]


@settings(max_examples=600, deadline=None)
@given(plain_situations())
def test_a_decision_among_acts_that_are_their_own_chains_is_the_one_made_before(
    s: dict[str, object],
) -> None:
    assert _seen(decide(**s)) == _seen(ref.decide(**s))  # type: ignore[arg-type]


def test_a_chain_of_priorities_over_a_thousand_acts_is_decided_as_before() -> None:
    acts = [sym(f"C{i}") for i in range(1_000)]
    higher = list(itertools.pairwise(acts))[::-1]
    assert _seen(decide(acts, higher)) == _seen(ref.decide(acts, higher))


def _nested(depth: int) -> st.SearchStrategy[Term]:
    if depth == 0:
        return _act(1)
    inner = st.lists(_nested(depth - 1), min_size=1, max_size=3)
    return st.one_of(
        _act(1),
        inner.map(lambda xs: tset(xs)),
        inner.map(lambda xs: app("p-do-all", tset(xs))),
        inner.map(lambda xs: app("do-all", tset(xs))),
        inner.map(lambda xs: app("p-do-all", *xs)),
    )


@settings(max_examples=300, deadline=None)
@given(st.lists(_nested(2), max_size=6))
def test_a_set_of_acts_expands_as_before(acts: list[Term]) -> None:
    assert expand(acts) == ref.expand(acts)
