"""The believed instances of a question (:mod:`sneps.instances`): its shortcut is exact.

A question none of whose predicate's believed literals is negated or has a set in an
argument place is answered from the index by place, without the complement or reduction
inference; what it answers is what the general walk answers, in the same order.
"""

from __future__ import annotations

from hypothesis import example, given, settings
from hypothesis import strategies as st

from sneps.instances import _general, instances
from sneps.kb import KnowledgeBase
from sneps.snepslog import parse_term

ARGS = ["ina", "inb", "inc", "inf(ina)", "inf(inb)", "{ina, inb}", "ing(ina, inb)"]
PATTERNS = [
    "InP(?x, ?y)", "InP(?x, ?x)", "InP(ina, ?y)", "InP(?x, inb)", "InP(inf(?x), ?y)",
    "InP({ina, inb}, ?y)", "InP(ina, inb)", "InP(ing(?x, ?y), ?z)", "InP(?x, inf(?x))",
    "InQ(?x)", "InQ(inf(?y))",
]


@settings(max_examples=150)
@given(
    beliefs=st.lists(
        st.tuples(st.booleans(), st.sampled_from(ARGS), st.sampled_from(ARGS), st.booleans()),
        max_size=12,
    ),
    pattern=st.sampled_from(PATTERNS),
)
@example(beliefs=[(False, "ina", "inb", False), (False, "inb", "inb", False)],
         pattern="InP(?x, ?x)")
@example(beliefs=[(False, "inf(ina)", "inb", False), (False, "ina", "inb", False)],
         pattern="InP(inf(?x), ?y)")
def test_the_shortcut_answers_what_the_general_walk_of_the_index_answers(
    beliefs: list[tuple[bool, str, str, bool]], pattern: str,
) -> None:
    kb = KnowledgeBase()
    for negated, a, b, unary in beliefs:
        text = f"InQ({a})" if unary else f"InP({a}, {b})"
        kb.assert_hypothesis(parse_term(f"~{text}" if negated else text))
        p = parse_term(pattern)
        assert instances(kb, p) == _general(kb, p)
