"""Terms are interned; the knowledge base keeps hypotheses apart from derived beliefs."""

from __future__ import annotations

from sneps.inference import Reasoner
from sneps.kb import KnowledgeBase
from sneps.terms import andor, app, conj, entail, forall, neg, num, string, sym, thresh, tset, var

x = var("x")


def mortal_rule() -> object:
    return forall([x], entail([app("Man", x)], [app("Mortal", x)]))


def test_building_the_same_term_twice_gives_the_same_object() -> None:
    assert app("P", sym("a"), tset([sym("b"), sym("c")])) is app(
        "P", sym("a"), tset([sym("c"), sym("b")])
    )
    assert neg(app("P", sym("a"))) is neg(app("P", sym("a")))
    assert num(2) is num("2") is num(2.0)
    assert string("a") is not sym("a")


def test_sets_are_unordered_and_duplicate_free() -> None:
    assert tset([sym("a"), sym("b"), sym("a")]) is tset([sym("b"), sym("a")])
    assert str(tset([sym("b"), sym("a")])) == "{a, b}"
    assert tset([sym("a")]) is sym("a")


def test_connectives_print_in_their_canonical_snepslog_form() -> None:
    p, q = app("P", sym("a")), app("Q", sym("b"))
    assert str(conj([q, p])) == "and{P(a), Q(b)}"
    assert str(neg(conj([p, q]))) == "nand{P(a), Q(b)}"  # the thresh that is an andor is it
    assert str(mortal_rule()) == "all(x)(Man(x) => Mortal(x))"


def test_a_negated_connective_that_is_an_andor_is_the_same_term_as_that_andor() -> None:
    p, q, r = app("P", sym("a")), app("Q", sym("b")), app("R", sym("c"))
    assert neg(conj([p, q])) is andor(0, 1, [p, q])  # ~and is nand
    assert neg(andor(1, 2, [p, q])) is andor(0, 0, [p, q])  # ~or is nor
    assert neg(neg(conj([p, q]))) is conj([p, q])
    assert thresh(0, 1, [p, q, r]) is andor(2, 3, [p, q, r])  # more than one is true
    assert str(neg(andor(1, 1, [p, q]))) == "iff{P(a), Q(b)}"  # ~xor: a thresh proper


def test_told_and_derived_beliefs_are_kept_apart() -> None:
    r = Reasoner()
    r.tell(mortal_rule())
    r.tell(app("Man", sym("Socrates")), forward=True)
    mortal = app("Mortal", sym("Socrates"))
    assert r.kb.believes(mortal)
    assert not r.kb.is_hypothesis(mortal)
    assert r.kb.support(mortal) == {mortal_rule(), app("Man", sym("Socrates"))}
    (why,) = r.kb.justifications(mortal)
    assert why.rule is mortal_rule()


def test_withdrawing_a_hypothesis_withdraws_what_was_derived_from_it_and_nothing_else() -> None:
    r = Reasoner()
    r.tell(mortal_rule())
    for name in ("Socrates", "Plato"):
        r.tell(app("Man", sym(name)), forward=True)
    gone = r.untell(app("Man", sym("Socrates")))
    assert gone == [app("Man", sym("Socrates")), app("Mortal", sym("Socrates"))]
    assert r.kb.believes(app("Mortal", sym("Plato")))
    assert r.kb.believes(mortal_rule())


def test_a_belief_with_another_support_survives_the_withdrawal_of_one() -> None:
    r = Reasoner()
    a, b, c = sym("A"), sym("B"), sym("C")
    r.tell(entail([a], [c]))
    r.tell(entail([b], [c]))
    r.tell(a, forward=True)
    r.tell(b, forward=True)
    assert r.untell(a) == [a]
    assert r.kb.believes(c)
    assert r.untell(b) == [b, c]


def test_circular_support_does_not_keep_a_belief_alive() -> None:
    r = Reasoner()
    a, p, q = sym("A"), sym("P"), sym("Q")
    r.tell(entail([a], [p]))
    r.tell(entail([p], [q]))
    r.tell(entail([q], [p]))
    r.tell(a, forward=True)
    assert r.kb.believes(q)
    assert set(r.untell(a)) == {a, p, q}


def test_withdrawing_a_rule_withdraws_its_conclusions() -> None:
    r = Reasoner()
    r.tell(mortal_rule())
    r.tell(app("Man", sym("Socrates")), forward=True)
    r.untell(mortal_rule())
    assert not r.kb.believes(app("Mortal", sym("Socrates")))
    assert r.ask(app("Mortal", sym("Socrates"))) == []


def test_a_told_proposition_that_is_also_derived_stays_when_untold() -> None:
    r = Reasoner()
    r.tell(mortal_rule())
    r.tell(app("Man", sym("Socrates")), forward=True)
    mortal = app("Mortal", sym("Socrates"))
    r.tell(mortal)
    assert r.untell(mortal) == []
    assert r.kb.believes(mortal)


def test_listeners_hear_of_beliefs_coming_and_going() -> None:
    kb = KnowledgeBase()
    came: list[str] = []
    went: list[str] = []
    kb.on_believe(lambda p: came.append(str(p)))
    kb.on_disbelieve(lambda p: went.append(str(p)))
    r = Reasoner(kb)
    r.tell(mortal_rule())
    r.tell(app("Man", sym("Socrates")), forward=True)
    r.untell(app("Man", sym("Socrates")))
    assert came == [str(mortal_rule()), "Man(Socrates)", "Mortal(Socrates)"]
    assert went == ["Man(Socrates)", "Mortal(Socrates)"]


def test_a_ground_question_is_answered_from_the_index() -> None:
    r = Reasoner()
    for i in range(1000):
        r.tell(app("F", sym(f"a{i}")))
    assert list(r.kb.candidates(app("F", sym("a7")))) == [app("F", sym("a7"))]
    assert r.ask(app("F", var("?x")))[:2] == [app("F", sym("a0")), app("F", sym("a1"))]
