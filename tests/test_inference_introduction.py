"""Rule introduction, and a conjunction as an antecedent.

SNePS 2.8 manual, Rules of Inference: ``v=>``- and ``&=>``-Introduction, which operate
during backward chaining. ``andor(n,n)``-Introduction during backward chaining.
"""

from __future__ import annotations

from sneps.inference import Reasoner
from sneps.terms import app, conj, entail, sym

from conftest import Runner


def listed(kb: Runner) -> list[str]:
    return [str(p) for p in kb.session.kb.beliefs()]


def test_an_entailment_asked_is_proved_by_assuming_its_antecedent(kb: Runner) -> None:
    kb("Cat(tom) => Mammal(tom). Mammal(tom) => Animal(tom).")
    assert kb.ask("Cat(tom) => Animal(tom)?") == ["Cat(tom) => Animal(tom)"]
    assert "Cat(tom) => Animal(tom)" in listed(kb)


def test_the_assumed_antecedents_are_not_left_believed(kb: Runner) -> None:
    kb("Cat(tom) => Mammal(tom). Mammal(tom) => Animal(tom).")
    kb.ask("Cat(tom) => Animal(tom)?")
    assert kb.ask("Cat(tom)?") == []
    assert kb.ask("Animal(tom)?") == []
    assert listed(kb) == [
        "Cat(tom) => Mammal(tom)",
        "Mammal(tom) => Animal(tom)",
        "Cat(tom) => Animal(tom)",
    ]


def test_an_introduced_rule_is_derived_and_rests_on_the_rules_that_proved_it() -> None:
    r = Reasoner()
    cat, mammal, animal = (app(f, sym("tom")) for f in ("Cat", "Mammal", "Animal"))
    first, second = entail([cat], [mammal]), entail([mammal], [animal])
    r.tell(first)
    r.tell(second)
    goal = entail([cat], [animal])
    assert r.ask(goal) == [goal]
    assert not r.kb.is_hypothesis(goal)
    assert r.kb.support(goal) == {first, second}
    r.untell(first)
    assert not r.kb.believes(goal)


def test_an_and_entailment_is_proved_when_its_antecedents_together_give_each_consequent(
    kb: Runner,
) -> None:
    kb(
        "Cat(tom) => Pet(tom). Kitten(tom) or Grown(tom). "
        "{Pet(tom), Grown(tom)} &=> {Fed(tom), Vaccinated(tom)}."
    )
    q = "{Cat(tom), ~Kitten(tom)} &=> {Fed(tom), Vaccinated(tom)}?"
    assert kb.ask(q) == ["{Cat(tom), ~Kitten(tom)} &=> {Fed(tom), Vaccinated(tom)}"]
    assert kb.ask("Grown(tom)?") == []


def test_an_and_entailment_one_of_whose_consequents_does_not_follow_is_not_proved(
    kb: Runner,
) -> None:
    kb("Cat(tom) => Pet(tom). {Pet(tom), Grown(tom)} &=> Fed(tom).")
    assert kb.ask("{Cat(tom), Grown(tom)} &=> {Fed(tom), Vaccinated(tom)}?") == []
    assert kb.ask("{Cat(tom), Grown(tom)} &=> Fed(tom)?") == ["{Cat(tom), Grown(tom)} &=> Fed(tom)"]


def test_an_or_entailment_of_several_antecedents_is_not_introduced_as_in_sneps(kb: Runner) -> None:
    kb("Cat(tom) => Mammal(tom). Mammal(tom) => Pet(tom). Dog(tom) => Pet(tom).")
    assert kb.ask("{Cat(tom), Dog(tom)} v=> Pet(tom)?") == []
    assert kb.ask("{Cat(tom)} v=> Pet(tom)?") == ["Cat(tom) => Pet(tom)"]


def test_an_entailment_with_free_variables_or_a_quantified_one_is_not_introduced(
    kb: Runner,
) -> None:
    kb("all(x)(Cat(x) => Pet(x)). all(x)(Pet(x) => Fed(x)).")
    assert kb.ask("all(x)(Cat(x) => Fed(x))?") == []
    assert kb.ask("Cat(tom) => Fed(tom)?") == ["Cat(tom) => Fed(tom)"]


def test_an_entailment_of_zero_argument_propositions_is_introduced() -> None:
    r = Reasoner()
    robin, bird, animal = app("robin"), app("bird"), app("animal")
    r.tell(entail([robin], [bird]))
    r.tell(entail([bird], [animal]))
    assert r.ask(entail([robin], [animal])) == [entail([robin], [animal])]
    assert r.ask(entail([animal], [robin])) == []


def test_an_entailment_that_is_the_antecedent_of_a_quantified_rule_is_proved_as_a_subgoal(
    kb: Runner,
) -> None:
    kb("Cat(tom) => Pet(tom). Kitten(tom) or Grown(tom). {Pet(tom), Grown(tom)} &=> Fed(tom).")
    kb("all(x)(({Cat(x), Grown(x)} &=> Fed(x)) => CaredFor(x)).")
    assert kb.ask("CaredFor(tom)?") == ["CaredFor(tom)"]
    assert "{Cat(tom), Grown(tom)} &=> Fed(tom)" in listed(kb)


def test_a_rule_subgoal_with_an_unbound_variable_is_not_introduced(kb: Runner) -> None:
    kb("Cat(tom) => Mammal(tom). Mammal(tom) => Pet(tom). all(x)((Cat(x) => Pet(x)) => Tame(x)).")
    assert kb.ask("Tame(?who)?") == []
    assert kb.ask("Tame(tom)?") == ["Tame(tom)"]


def test_a_conjunction_as_antecedent_is_proved_part_by_part_backward(kb: Runner) -> None:
    kb(
        "all(x)(Seed(x) => Wet(x)). all(x)(Seed(x) => Warm(x)). "
        "all(x)((Wet(x) and Warm(x)) => Sprouts(x)). Seed(s1)."
    )
    assert kb.ask("Sprouts(?what)?") == ["Sprouts(s1)"]
    assert "and{Warm(s1), Wet(s1)}" in listed(kb)


def test_a_conjunction_as_antecedent_fires_on_forward_inference(kb: Runner) -> None:
    kb("all(x)((Wet(x) and Warm(x)) => Sprouts(x)). Wet(s1).")
    kb("Warm(s1)!")
    assert kb.ask("Sprouts(s1)??") == ["Sprouts(s1)"]
    kb("Warm(s2)!")
    assert kb.ask("Sprouts(s2)??") == []


def test_a_rule_between_predicates_of_no_arguments_is_introduced(kb: Runner) -> None:
    kb("robin() => bird(). bird() => animal().")
    assert kb.ask("robin() => animal()?") == ["robin() => animal()"]


# andor(n,n)-Introduction and andor(0,0)-Introduction (manual, Rules of Inference: "operates
# during backward chaining"): a conjunction asked whose parts hold becomes a derived belief.


def test_a_conjunction_asked_becomes_believed_once_its_parts_are(kb: Runner) -> None:
    kb("Hungry(rex).")
    assert kb.ask("Hungry(rex) and Tired(rex)?") == []
    assert listed(kb) == ["Hungry(rex)"]
    kb("Tired(rex).")
    assert kb.ask("Hungry(rex) and Tired(rex)?") == ["and{Hungry(rex), Tired(rex)}"]
    assert "and{Hungry(rex), Tired(rex)}" in listed(kb)


def test_an_introduced_conjunction_rests_on_its_parts_and_goes_with_them() -> None:
    r = Reasoner()
    hungry, tired = app("Hungry", sym("rex")), app("Tired", sym("rex"))
    r.tell(hungry)
    r.tell(tired)
    both = conj([hungry, tired])
    assert r.ask(both) == [both]
    assert r.kb.believes(both) and not r.kb.is_hypothesis(both)
    assert r.kb.origin_sets(both) == [("der", frozenset({hungry, tired}))]
    r.untell(tired)
    assert not r.kb.believes(both)


def test_a_conjunction_whose_part_is_derived_is_introduced_and_rests_on_its_hypotheses() -> None:
    r = Reasoner()
    dog, animal, hungry = (app(f, sym("rex")) for f in ("Dog", "Animal", "Hungry"))
    rule = entail([dog], [animal])
    for p in (dog, rule, hungry):
        r.tell(p)
    both = conj([animal, hungry])
    assert r.ask(both) == [both]
    assert r.kb.origin_sets(both) == [("der", frozenset({dog, rule, hungry}))]
    r.untell(dog)
    assert not r.kb.believes(both)


def test_each_instance_of_an_open_conjunction_asked_is_introduced(kb: Runner) -> None:
    kb("Dog(rex). Dog(fido). Hungry(rex). Hungry(fido). Dog(tom).")
    assert kb.ask("and{Dog(?x), Hungry(?x)}?") == [
        "and{Dog(fido), Hungry(fido)}",
        "and{Dog(rex), Hungry(rex)}",
    ]
    assert {"and{Dog(fido), Hungry(fido)}", "and{Dog(rex), Hungry(rex)}"} <= set(listed(kb))


def test_a_nor_asked_becomes_believed_once_each_part_is_denied(kb: Runner) -> None:
    kb("~Flies(rex).")
    assert kb.ask("nor{Flies(rex), Swims(rex)}?") == []
    assert listed(kb) == ["~Flies(rex)"]
    kb("~Swims(rex).")
    assert kb.ask("nor{Flies(rex), Swims(rex)}?") == ["nor{Flies(rex), Swims(rex)}"]
    assert "nor{Flies(rex), Swims(rex)}" in listed(kb)
