"""Forward and backward inference with every connective and quantifier of SNePSLOG."""

from __future__ import annotations

import pytest

from conftest import Runner


def test_a_syllogism_is_answered_by_backward_inference(kb: Runner) -> None:
    kb("all(x)(Man(x) => Mortal(x)). Man(Socrates).")
    assert kb.ask("Mortal(Socrates)?") == ["Mortal(Socrates)"]


def test_a_query_with_a_variable_prints_every_derivable_instance_once(kb: Runner) -> None:
    kb(
        "all(x)(Man(x) => Mortal(x)). all(x)(Greek(x) => Man(x)). Man(Plato). Greek(Plato). "
        "Greek(Zeno)."
    )
    assert kb.ask("Mortal(?x)?") == ["Mortal(Plato)", "Mortal(Zeno)"]


def test_nothing_is_answered_when_nothing_follows(kb: Runner) -> None:
    kb("all(x)(Man(x) => Mortal(x)). Man(Socrates).")
    assert kb.ask("Mortal(Zeus)?") == []


def test_a_set_argument_holds_of_each_member(kb: Runner) -> None:
    kb("Person({Stu, Bill}).")
    assert kb.ask("Person(Stu)?") == ["Person(Stu)"]
    assert kb.ask("Person(?x)?") == ["Person(Bill)", "Person(Stu)"]


def test_rules_apply_through_sets_in_premises_and_conclusions(kb: Runner) -> None:
    kb("Dog({Fido, Rover}). all(x)(Dog(x) => Isa(x, {animal, pet})).")
    assert kb.ask("Isa(Rover, ?c)?") == ["Isa(Rover, animal)", "Isa(Rover, pet)"]


def test_a_derived_negation_is_printed_for_a_positive_question(kb: Runner) -> None:
    kb("all(x)(Mortal(x) => ~God(x)). Mortal(Plato).")
    assert kb.ask("God(Plato)?") == ["~God(Plato)"]


def test_negation_is_derived_not_assumed_from_failure(kb: Runner) -> None:
    kb("Man(Socrates).")
    assert kb.ask("God(Socrates)?") == []
    assert kb.ask("~God(Socrates)?") == []


def test_entailment_has_no_contraposition_as_in_sneps(kb: Runner) -> None:
    kb("P => Q. ~Q.")
    assert kb.ask("P?") == []


def test_and_entailment_needs_every_antecedent(kb: Runner) -> None:
    kb("{A, B} &=> C. A.")
    assert kb.ask("C?") == []
    kb("B.")
    assert kb.ask("C?") == ["C"]


def test_or_entailment_needs_any_antecedent(kb: Runner) -> None:
    kb("{A, B} v=> {C, D}. B.")
    assert kb.ask("C?") == ["C"]
    assert kb.ask("D?") == ["D"]


def test_numerical_entailment_needs_its_number_of_antecedents(kb: Runner) -> None:
    kb("{A, B, C} 2=> D. A.")
    assert kb.ask("D?") == []
    kb("C.")
    assert kb.ask("D?") == ["D"]


def test_andor_concludes_the_rest_false_when_its_maximum_is_reached(kb: Runner) -> None:
    kb("andor(1, 1){A, B, C}. B.")
    assert kb.ask("A?") == ["~A"]
    assert kb.ask("C?") == ["~C"]


def test_andor_concludes_the_rest_true_when_its_minimum_needs_them(kb: Runner) -> None:
    kb("andor(2, 3){A, B, C}. ~A.")
    assert kb.ask("B?") == ["B"]
    assert kb.ask("C?") == ["C"]


def test_xor_nand_nor_and_or_are_andors(kb: Runner) -> None:
    kb("xor{A, B}. ~A. nand{C, D}. C. nor{E, F}. or{G, H}. ~G. and{I, J}.")
    assert kb.ask("B?") == ["B"]
    assert kb.ask("D?") == ["~D"]
    assert kb.ask("F?") == ["~F"]
    assert kb.ask("H?") == ["H"]
    assert kb.ask("J?") == ["J"]


def test_infix_and_or_are_conjunction_and_disjunction(kb: Runner) -> None:
    kb("A and B. C or D. ~C.")
    assert kb.ask("B?") == ["B"]
    assert kb.ask("D?") == ["D"]


def test_thresh_is_equivalence_in_both_directions(kb: Runner) -> None:
    kb("thresh(1){A, B}. A. iff{C, D}. ~D. E <=> F. E.")
    assert kb.ask("B?") == ["B"]
    assert kb.ask("C?") == ["~C"]
    assert kb.ask("F?") == ["F"]


def test_nexists_concludes_the_others_false_once_its_maximum_is_met(kb: Runner) -> None:
    kb("Person({Ann, Bob, Cy}). nexists(_, 1, _)(x)({Person(x)}: {Winner(x)}). Winner(Bob).")
    assert kb.ask("Winner(Ann)?") == ["~Winner(Ann)"]
    assert kb.ask("Winner(?x)?") == ["Winner(Bob)", "~Winner(Ann)", "~Winner(Cy)"]


def test_nexists_concludes_the_last_one_true_when_the_others_are_false(kb: Runner) -> None:
    kb(
        "Person({Ann, Bob, Cy}). nexists(1, 1, 3)(x)({Person(x)}: {Winner(x)}). ~Winner(Ann). "
        "~Winner(Cy)."
    )
    assert kb.ask("Winner(Bob)?") == ["Winner(Bob)"]


def test_distinct_variables_bind_distinct_terms(kb: Runner) -> None:
    kb("all(x, y)({Knows(x, y)} &=> Met(x, y)). Knows(a, a). Knows(a, b).")
    assert kb.ask("Met(?x, ?y)?") == ["Met(a, b)"]


def test_a_rule_may_conclude_a_rule(kb: Runner) -> None:
    kb("all(x)(Parent(x) => all(y)(Child(y, x) => Loves(x, y))). Parent(Ann). Child(Bo, Ann).")
    assert kb.ask("Loves(Ann, ?who)?") == ["Loves(Ann, Bo)"]


def test_cyclic_rules_terminate(kb: Runner) -> None:
    kb("all(x)(P(x) => Q(x)). all(x)(Q(x) => P(x)). all(x)(Q(x) => R(x)). P(a).")
    assert kb.ask("R(?x)?") == ["R(a)"]
    assert kb.ask("P(b)?") == []


def test_a_recursive_rule_computes_a_transitive_closure(kb: Runner) -> None:
    kb(
        "Parent(a, b). Parent(b, c). Parent(c, d)."
        "all(x, y)(Parent(x, y) => Ancestor(x, y))."
        "all(x, y, z)({Parent(x, y), Ancestor(y, z)} &=> Ancestor(x, z))."
    )
    assert kb.ask("Ancestor(a, ?z)?") == ["Ancestor(a, b)", "Ancestor(a, c)", "Ancestor(a, d)"]


def test_forward_inference_derives_consequences_of_a_new_fact(kb: Runner) -> None:
    kb("all(x)(Man(x) => Mortal(x)). all(x)(Mortal(x) => Buried(x)). Man(Socrates)!")
    assert kb.ask("Buried(Socrates)??") == ["Buried(Socrates)"]


def test_forward_inference_applies_a_new_rule_to_old_facts(kb: Runner) -> None:
    kb("Man(Socrates). all(x)(Man(x) => Mortal(x))!")
    assert kb.ask("Mortal(Socrates)??") == ["Mortal(Socrates)"]


def test_asking_without_inference_derives_nothing(kb: Runner) -> None:
    kb("all(x)(Man(x) => Mortal(x)). Man(Socrates).")
    assert kb.ask("Mortal(Socrates)??") == []


def test_a_conjunctive_question_is_answered_when_each_part_follows(kb: Runner) -> None:
    kb("A. B => C. B.")
    assert kb.ask("and{A, C}?") == ["and{A, C}"]


def test_a_contradiction_is_a_warning_naming_both_and_loses_nothing(paraconsistent: Runner) -> None:
    kb = paraconsistent
    kb("all(x)(Bird(x) => Flies(x)). Bird(Tweety). ~Flies(Tweety). Penguin(Tweety).")
    assert kb.ask("Flies(Tweety)?") == ["Flies(Tweety)", "~Flies(Tweety)"]
    assert kb.warnings() == ["contradiction: both Flies(Tweety) and ~Flies(Tweety) are believed"]
    assert kb.ask("Penguin(Tweety)?") == ["Penguin(Tweety)"]


def test_clear_infer_forgets_derived_beliefs_and_keeps_what_was_told(kb: Runner) -> None:
    kb("all(x)(Man(x) => Mortal(x)). Man({Socrates, Plato})!")
    assert kb.ask("Mortal(Plato)??") == ["Mortal(Plato)"]
    kb("clear-infer")
    assert kb.ask("Mortal(Plato)??") == []
    assert kb.ask("Man(Plato)??") == ["Man(Plato)"]
    assert kb.ask("Mortal(Plato)?") == ["Mortal(Plato)"]


def test_clearkb_forgets_everything(kb: Runner) -> None:
    kb("all(x)(Man(x) => Mortal(x)). Man(Socrates). clearkb")
    assert kb.ask("Mortal(Socrates)?") == []
    assert kb.ask("Man(Socrates)?") == []


def test_a_runaway_function_term_is_stopped_with_a_warning(kb: Runner) -> None:
    kb("all(x)(Nat(x) => Nat(s(x))). Nat(zero)!")
    assert any("deeper" in w for w in kb.warnings())


# Slow: a chain of 200 parents, long enough that deriving everyone's ancestry would show.
@pytest.mark.slow
@pytest.mark.parametrize(
    "recursion", ["{Parent(x, y), Ancestor(y, z)}", "{Ancestor(x, y), Parent(y, z)}"]
)
def test_an_ancestor_rule_asked_about_one_person_derives_only_that_persons_ancestry(
    recursion: str,
) -> None:
    # Right-recursive, the rule's Ancestor(y, z) is asked only for the y that Parent(a, y)
    # gives (sideways information passing), not for everyone: not the whole closure.
    run = Runner()
    n = 200
    run("\n".join(f"Parent(p{i}, p{i + 1})." for i in range(n)))
    run(f"all(x, y)(Parent(x, y) => Ancestor(x, y)). all(x, y, z)({recursion} &=> Ancestor(x, z)).")
    assert run.ask(f"Ancestor(p{n - 5}, ?w)?") == sorted(
        f"Ancestor(p{n - 5}, p{j})" for j in range(n - 4, n + 1)
    )
    derived = [p for p in run.session.kb.derived if str(p).startswith("Ancestor")]
    assert len(derived) <= 15  # 5 answers (and the 10 of the people after p195, at most)
    assert len(run.ask("Ancestor(?x, ?y)?")) == n * (n + 1) // 2
    assert run.ask("Ancestor(p3, p1)?") == []


def test_a_negated_conjunction_with_variables_is_answered_by_the_instances_a_part_of_which_is_false(
    kb: Runner,
) -> None:
    kb("P(a). Q(a). P(b). ~Q(b). P(c). ~(T(c) and U(c)).")
    both = [
        "and{P(a), Q(a)}",
        "nand{P(b), Q(b)}",
    ]  # as for a literal: the question and its negation
    assert kb.ask("~and{P(?x), Q(?x)}?") == both
    assert kb.ask("and{P(?x), Q(?x)}?") == both
    assert kb.ask("~and{P(a), Q(a)}?") == ["and{P(a), Q(a)}"]
    assert kb.ask("~and{T(?x), U(?x)}?") == ["nand{T(c), U(c)}"]  # told as such


def test_nand_and_a_negated_and_are_one_proposition(kb: Runner) -> None:
    kb("nand{P(a), Q(a)}. ~or{R(b), S(b)}.")
    assert kb.ask("~and{P(a), Q(a)}?") == ["nand{P(a), Q(a)}"]
    assert kb.ask("nor{R(b), S(b)}?") == ["nor{R(b), S(b)}"]


def test_a_disjunction_is_answered_when_one_of_its_parts_follows(kb: Runner) -> None:
    kb("A(d). ~A(e). ~B(e). all(x)(C(x) => B(x)). C(f).")
    assert kb.ask("or{A(?x), B(?x)}?") == ["nor{A(e), B(e)}", "or{A(d), B(d)}", "or{A(f), B(f)}"]


def test_an_open_question_lists_a_told_sets_members_not_the_set_as_sets_come_and_go(
    kb: Runner,
) -> None:
    kb("P(a).")
    assert kb.ask("P(?x)?") == ["P(a)"]
    kb("perform believe(P({b, c}))")
    assert kb.ask("P(?x)?") == ["P(a)", "P(b)", "P(c)"]
    kb("perform disbelieve(P({b, c}))")
    assert kb.ask("P(?x)?") == ["P(a)"]
    kb("perform believe(P({c, d}))")
    assert kb.ask("P(?x)?") == ["P(a)", "P(c)", "P(d)"]


def test_a_rule_whose_subgoals_nest_ever_deeper_is_cut_off_as_sneps_depth_cutoff_back(
    kb: Runner,
) -> None:
    kb("all(x)(Duck(motherOf(x)) => Duck(x)).")
    assert kb.ask("Duck(Donald)?") == []
    kb("Duck(motherOf(motherOf(Daisy))).")
    assert kb.ask("Duck(Daisy)?") == ["Duck(Daisy)"]
    assert kb.warnings() == []
