"""The connectives in inference: conjunctions, negation, andor and nexists.

Each is answered and checked for broken constraints.
"""

from __future__ import annotations

from conftest import Runner, says


def test_a_rule_inside_a_conjunction_is_used_by_backward_inference(kb: Runner) -> None:
    kb("{m, n} <=> {o, s}. m. n.")
    assert kb.ask("o?") == ["o"]
    kb("all(x)(Man(x) => and{Mortal(x), all(y)(Child(y, x) => Mortal(y))}). Man(s). Child(c, s).")
    assert kb.ask("Mortal(c)?") == ["Mortal(c)"]
    kb("and{a => b, c}. a.")
    assert kb.ask("b?") == ["b"]


def test_a_double_negation_is_the_proposition_itself(kb: Runner) -> None:
    kb("~~a.")
    assert kb.ask("a?") == ["a"]
    assert kb.ask("~~a?") == ["a"]


def test_an_andor_whose_arguments_are_all_believed_still_concludes_and_reports_the_broken_constraint(  # noqa: E501 - the test name is its sentence
    paraconsistent: Runner,
) -> None:
    kb = paraconsistent
    kb("xor{Alive(cat), Dead(cat)}. Alive(cat). Dead(cat).")
    assert kb.ask("~Dead(cat)?") == ["Dead(cat)", "~Dead(cat)"]
    assert any("contradiction" in w and "Dead(cat)" in w for w in kb.warnings())
    kb("iff{Hot(s), Dry(s)}. Hot(s). ~Dry(s).")
    assert kb.ask("Dry(s)?") == ["Dry(s)", "~Dry(s)"]


def test_an_andor_with_a_consistent_knowledge_base_concludes_nothing_new_about_what_is_believed(
    kb: Runner,
) -> None:
    kb("xor{Alive(cat), Dead(cat)}. Alive(cat). ~Dead(cat). andor(1, 2){p, q, r}. p. q.")
    assert kb.ask("Dead(cat)?") == ["~Dead(cat)"]
    assert kb.ask("r?") == ["~r"]
    assert not [w for w in kb.warnings() if "contradiction" in w]


def test_an_nexists_whose_rows_are_all_believed_reports_the_broken_constraint(
    paraconsistent: Runner,
) -> None:
    kb = paraconsistent
    kb(
        "Runner({ann, bob, cal}). nexists(1, 1, 3)(x)({Runner(x)}: {Winner(x)}). Winner(ann). "
        "Winner(bob)."
    )
    assert kb.ask("~Winner(bob)?") == ["Winner(bob)", "~Winner(bob)"]
    assert any("contradiction" in w and "Winner(bob)" in w for w in kb.warnings())


def test_an_nexists_with_one_row_believed_true_makes_the_others_false_without_contradiction(
    kb: Runner,
) -> None:
    kb("Runner({ann, bob, cal}). nexists(1, 1, 3)(x)({Runner(x)}: {Winner(x)}). Winner(ann).")
    assert kb.ask("Winner(cal)?") == ["~Winner(cal)"]
    assert not [w for w in kb.warnings() if "contradiction" in w]


def test_a_believed_ground_question_also_finds_its_derivable_negation_the_first_time(
    paraconsistent: Runner,
) -> None:
    kb = paraconsistent
    kb("Mortal(zeus). all(x)(God(x) => ~Mortal(x)). God(zeus).")
    assert kb.ask("Mortal(zeus)?") == ["Mortal(zeus)", "~Mortal(zeus)"]


def test_a_conjunction_with_variables_is_answered_by_joining_its_conjuncts(kb: Runner) -> None:
    kb(
        "Parent(homer, bart). Parent(homer, lisa). Parent(homer, maggie). Female(lisa). "
        "Female(maggie)."
    )
    assert kb.ask("and{Parent(homer, ?k), Female(?k)}?") == [
        "and{Female(lisa), Parent(homer, lisa)}", "and{Female(maggie), Parent(homer, maggie)}"]
    assert says(kb, 'perform withall(?k, and{Parent(homer, ?k), Female(?k)}, say("daughter", ?k),'
                    ' say("no daughters"))') in (["daughter lisa", "daughter maggie"],
                                                 ["daughter maggie", "daughter lisa"])


def test_a_conjunction_whose_parts_could_become_one_term_binds_distinct_variables_to_distinct_terms(
    kb: Runner,
) -> None:
    kb("P(a, b). P(c, b). P(d, e).")
    assert kb.ask("and{P(?x, b), P(?y, b)}?") == ["and{P(a, b), P(c, b)}"]
    assert kb.ask("and{P(?x, e), P(?y, e)}?") == []  # one P: no two distinct ?x and ?y
    assert says(kb, 'perform withall(?x, and{P(?x, e), P(?y, e)}, say("pair"), say("none"))') == [
        "none"
    ]
