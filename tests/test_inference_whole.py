"""The whole question in one step (issue 17, :mod:`sneps.whole`): the same as without it.

A question whose template is one activation of a one-antecedent rule is answered in one
step; every observable (answers, supports, wonders, beliefs announced in order) is what
the general path gives, which ``Reasoner.whole_step = False`` keeps to.
"""

from __future__ import annotations

import itertools

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from sneps.chaining import Chaining
from sneps.inference import Reasoner
from sneps.snepslog import parse, parse_term
from sneps.terms import Term

RULES = [
    "all(x, y)(WhP(x, y) => WhQ(whf(x), whf(y))).",  # (one activation: the step)
    "all(x, y)(WhP(x, y) => WhP(y, x)).",  # (it triggers itself)
    "all(x, y)(WhR(x, y) => WhQ(whf(x), whg(y))).",  # (a second rule concluding WhQ)
    "all(x, y)({WhP(x, y), WhR(y, x)} &=> WhS(x, y)).",  # (two antecedents)
    "all(x, y)(WhR(x, y) => WhT(x, y)).",
    "all(x)(WhT(x, wha0) => WhP(x, wha1)).",  # (a chain: WhT's question reaches WhP)
    "all(x, y)(WhS(x, y) => ~WhT(y, x)).",
]
ATOMS = [f"wha{i}" for i in range(8)]


def _run(
    whole: bool, rules: list[int], facts: list[tuple[str, int, int]],
    asks: list[tuple[int, int]], untell: int | None, react: bool = False,
) -> list[object]:
    r = Reasoner()
    r.whole_step = whole
    seen: list[object] = []
    r.on_wonder(lambda g: seen.append(("wonder", str(g))))
    r.kb.on_believe(lambda p: seen.append(("believed", str(p))))
    def reacting(p: Term) -> None:  # (a listener believing what the rule is triggered by)
        text = str(p)
        if react and text.startswith("WhQ(whf("):
            late = parse_term(f"WhP({text[8:text.index(')')]}, wha7)")
            if not r.kb.believes(late):
                r.tell(late)

    r.kb.on_believe(reacting)
    told: list[Term] = []
    for i in sorted(set(rules)):
        (c,) = parse(RULES[i])
        assert c.term is not None
        r.tell(c.term)
    for pred, a, b in facts:
        t = parse_term(f"{pred}({ATOMS[a]}, {ATOMS[b]})")
        told.append(t)
        r.tell(t)
    questions = ["WhQ(whf({a}), ?z)", "WhP({a}, ?z)", "WhT({a}, ?z)", "WhS({a}, ?z)"]
    for n, (which, a) in enumerate(asks):
        if untell is not None and n == len(asks) // 2 and told:
            seen.append(("untold", [str(t) for t in r.untell(told[untell % len(told)])]))
        q = parse_term(questions[which].format(a=ATOMS[a]))
        answers = r.ask(q)
        seen.append(("answers", [str(t) for t in answers]))
        for p in answers:
            js = r.kb.justifications(p)
            why = sorted((str(j.rule), [str(x) for x in j.premises]) for j in js)
            sets = [(tag, sorted(map(str, hs))) for tag, hs in r.kb.origin_sets(p)]
            seen.append(("support", str(p), why, sets))
    return seen


@settings(max_examples=60)
@given(
    rules=st.lists(st.sampled_from([0, 0, 0, 0, 0, 0, *range(1, len(RULES))]), min_size=1,
                   max_size=3),
    facts=st.lists(
        st.tuples(st.sampled_from(["WhP", "WhR"]), st.integers(0, 7), st.integers(0, 7)),
        max_size=16,
    ),
    asks=st.lists(
        st.tuples(st.sampled_from([0, 0, 0, 1, 2, 3]), st.integers(0, 7)), min_size=1,
        max_size=14,
    ),
    untell=st.none() | st.integers(0, 9),
    react=st.booleans(),
)
def test_questions_answered_in_one_step_observe_what_the_general_path_does(
    rules: list[int], facts: list[tuple[str, int, int]], asks: list[tuple[int, int]],
    untell: int | None, react: bool,
) -> None:
    assert _run(True, rules, facts, asks, untell, react) == _run(
        False, rules, facts, asks, untell, react
    )


def _counting(n: int) -> tuple[Reasoner, list[Term]]:
    r = Reasoner()
    (c,) = parse("all(x, y)(WhSucc(x, y) => WhPlan(whc(x), whc(y))).")
    assert c.term is not None
    r.tell(c.term)
    ns = [parse_term(f"whn{i}") for i in range(n)]
    for a, b in itertools.pairwise(ns):
        r.tell(parse_term(f"WhSucc({a}, {b})"))
    return r, ns


def _plans_asked(r: Reasoner, ns: list[Term]) -> list[str]:
    """The answers to ``WhPlan(whc(n), ?x)`` for each of ``ns``, in turn."""
    return [str(a) for n in ns for a in r.ask(parse_term(f"WhPlan(whc({n}), ?x)"))]


@pytest.mark.parametrize("whole", [True, False])
def test_a_new_numbers_question_of_a_known_shape_drains_no_agenda_unless_turned_off(
    whole: bool, monkeypatch: pytest.MonkeyPatch,
) -> None:
    r, ns = _counting(8)
    r.whole_step = whole
    drained: list[object] = []
    original = Chaining._drain_agenda

    def counted(self: Chaining, q: object) -> None:
        drained.append(q)
        original(self, q)  # type: ignore[arg-type]

    monkeypatch.setattr(Chaining, "_drain_agenda", counted)
    for i in range(6):
        assert [str(a) for a in r.ask(parse_term(f"WhPlan(whc({ns[i]}), ?x)"))] == [
            f"WhPlan(whc({ns[i]}), whc({ns[i + 1]}))"
        ]
    # the first two make the shape's template; the others take the one step
    assert len(drained) == (2 if whole else 6)


def test_a_rule_told_by_a_wonder_listener_is_activated_as_in_the_general_path() -> None:
    def run(whole: bool) -> list[str]:
        r, ns = _counting(6)
        r.whole_step = whole
        extra = parse("all(x, y)(WhSucc(y, x) => WhPlan(whc(x), whback(y))).")[0].term
        assert extra is not None

        def tell_rule(g: Term) -> None:
            if str(g).startswith("WhSucc(whn3") and extra not in r.kb.hypotheses:
                r.tell(extra)

        r.on_wonder(tell_rule)
        return _plans_asked(r, ns[:5])

    got = run(True)
    assert got == run(False)
    assert "WhPlan(whc(whn3), whback(whn2))" in got


def test_a_belief_a_listener_adds_while_deriving_is_drained_as_in_the_general_path() -> None:
    def run(whole: bool) -> list[str]:
        r, ns = _counting(6)
        r.whole_step = whole

        def more(p: Term) -> None:  # (what the rule is triggered by, told as it concludes)
            late = parse_term("WhSucc(whn3, whextra)")
            if str(p).startswith("WhPlan(whc(whn3)") and not r.kb.believes(late):
                r.tell(late)

        r.kb.on_believe(more)
        return _plans_asked(r, ns[:5])

    got = run(True)
    assert got == run(False)
    assert "WhPlan(whc(whn3), whc(whextra))" in got


LOOKUPS = [
    "all(x, y, z)(WhX(x, y, z) => WhW(x, y, whf(z))).",  # (two ground places of three)
    "all(x, y)(~WhN(x, y) => WhV(whf(x), whg(y))).",  # (a negated antecedent)
    "all(x, y, z)(WhX(x, y, z) => WhV(whf(x), whg(z))).",
    "all(x, y)(WhX(x, y, wha0) => WhW(y, x, wha1)).",  # (all bound: not one step)
]
FACTS = [
    "WhX({a}, {b}, {c})", "~WhN({a}, {b})", "WhN({a}, {b})", "WhX({a}, {b}, wha0)",
    "~WhW({a}, {b}, whf({c}))", "WhW({a}, {b}, whf({c}))", "WhV(whf({a}), whg({b}))",
    "WhX({{{a}, {b}}}, {c}, {b})", "~WhV(whf({a}), {b})",
]
QUESTIONS = [
    "WhW({a}, {b}, ?z)", "WhW({a}, ?y, ?z)", "WhV(whf({a}), ?z)", "WhW(?x, {a}, whf(?z))",
    "WhW({a}, {a}, ?z)", "WhV(?x, whg({a}))", "~WhW({a}, {b}, ?z)",
]


def _looked_up(
    whole: bool, rules: list[int], facts: list[tuple[int, int, int, int]],
    asks: list[tuple[int, int, int]], untell: int | None,
) -> list[object]:
    r = Reasoner()
    r.whole_step = whole
    seen: list[object] = []
    r.on_wonder(lambda g: seen.append(("wonder", str(g))))
    r.kb.on_believe(lambda p: seen.append(("believed", str(p))))
    for i in sorted(set(rules)):
        (c,) = parse(LOOKUPS[i])
        assert c.term is not None
        r.tell(c.term)
    told: list[Term] = []
    for which, a, b, c in facts:
        t = parse_term(FACTS[which].format(a=ATOMS[a], b=ATOMS[b], c=ATOMS[c]))
        told.append(t)
        r.tell(t)
    for n, (which, a, b) in enumerate(asks):
        if untell is not None and n == len(asks) // 2 and told:
            seen.append(("untold", [str(t) for t in r.untell(told[untell % len(told)])]))
        answers = r.ask(parse_term(QUESTIONS[which].format(a=ATOMS[a], b=ATOMS[b])))
        seen.append(("answers", [str(t) for t in answers]))
        for p in answers:
            why = sorted((str(j.rule), [str(x) for x in j.premises])
                         for j in r.kb.justifications(p))
            sets = [(tag, sorted(map(str, hs))) for tag, hs in r.kb.origin_sets(p)]
            seen.append(("support", str(p), why, sets))
    return seen


@settings(max_examples=80)
@given(
    rules=st.lists(st.sampled_from([0, 0, 1, 1, 2, 3]), min_size=1, max_size=3),
    facts=st.lists(
        st.tuples(st.sampled_from([0, 0, 0, 1, 1, 2, 3, 4, 5, 6, 7, 8]), st.integers(0, 5),
                  st.integers(0, 5), st.integers(0, 5)),
        max_size=14,
    ),
    asks=st.lists(st.tuples(st.integers(0, len(QUESTIONS) - 1), st.integers(0, 5),
                            st.integers(0, 5)), min_size=1, max_size=14),
    untell=st.none() | st.integers(0, 9),
)
# (the third question of a shape takes the step: a belief of the antecedent's first place
# but not its second; a negated belief among the answers; a set in the antecedent's place)
@example(rules=[0], facts=[(0, 0, 1, 2), (0, 0, 3, 4)], asks=[(0, 0, 1), (0, 2, 3), (0, 0, 3)],
         untell=None)
@example(rules=[0], facts=[(4, 0, 1, 2)], asks=[(0, 3, 4), (0, 4, 5), (0, 0, 1)], untell=None)
@example(rules=[0], facts=[(7, 0, 1, 2)], asks=[(0, 3, 4), (0, 4, 5), (0, 0, 2)], untell=None)
def test_a_step_looking_beliefs_up_by_place_finds_what_the_general_path_finds(
    rules: list[int], facts: list[tuple[int, int, int, int]], asks: list[tuple[int, int, int]],
    untell: int | None,
) -> None:
    assert _looked_up(True, rules, facts, asks, untell) == _looked_up(
        False, rules, facts, asks, untell
    )


def test_a_question_a_listener_asks_again_meanwhile_keeps_answers_that_go_stale_as_before(
) -> None:
    def run(whole: bool) -> list[str]:
        r, ns = _counting(6)
        r.whole_step = whole
        inner = parse_term(f"WhPlan(whc({ns[3]}), ?x)")

        def again(g: Term) -> None:  # (the question itself, asked while it is taken up)
            if str(g).startswith(f"WhSucc({ns[3]}") and not asked:
                asked.append(r.ask(inner))

        asked: list[object] = []

        r.on_wonder(again)
        got = _plans_asked(r, ns[:5])
        r.tell(parse_term(f"WhSucc({ns[3]}, whextra)"))  # (the kept answers go stale)
        return got + [str(a) for a in r.ask(inner)]

    got = run(True)
    assert got == run(False)
    assert got[-2:] == ["WhPlan(whc(whn3), whc(whextra))", "WhPlan(whc(whn3), whc(whn4))"]


@pytest.mark.parametrize("whole", [True, False])
def test_a_step_reads_its_antecedent_and_answers_by_place_without_the_general_matchers(
    whole: bool, monkeypatch: pytest.MonkeyPatch,
) -> None:
    import sneps.inference
    import sneps.whole

    r, ns = _counting(8)
    r.whole_step = whole
    for n in ns[:2]:  # (the first two make the shape's template)
        r.ask(parse_term(f"WhPlan(whc({n}), ?x)"))
    general: list[str] = []
    fire_one = Chaining._fire_one

    def firing(self: Chaining, *args: object) -> None:
        general.append("fire")
        fire_one(self, *args)  # type: ignore[arg-type]

    def listing(name: str, found: object) -> object:
        def listed(*args: object) -> object:
            general.append(name)
            return found(*args)  # type: ignore[operator]

        return listed

    monkeypatch.setattr(Chaining, "_fire_one", firing)
    for module in (sneps.inference, sneps.whole):
        found = getattr(module, "instances", None)
        if found is not None:
            monkeypatch.setattr(module, "instances", listing("instances", found))
    for i in range(2, 6):
        assert [str(a) for a in r.ask(parse_term(f"WhPlan(whc({ns[i]}), ?x)"))] == [
            f"WhPlan(whc({ns[i]}), whc({ns[i + 1]}))"
        ]
    assert general == ([] if whole else ["fire", "instances"] * 4)
