"""What a demanding user of SNePS 2.8 found wrong, and is right now: each test is a script
that went wrong (a hang, a wrong answer, a traceback) before its fix."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from conftest import Runner


def says(kb: Runner, text: str) -> list[str]:
    return [r.text or "" for r in kb(text) if r.type == "say"]


def test_a_goalplan_that_does_not_achieve_a_precondition_is_tried_three_times_then_warned(kb: Runner) -> None:
    # The achieving plan says something, which moves NOW: it used to be tried for ever.
    kb('Precondition(fly, HasWings). GoalPlan(HasWings, say("trying to grow wings")).'
       ' ActPlan(fly, say("flying")).')
    assert says(kb, "perform fly") == ["trying to grow wings"] * 3
    assert any("preconditions HasWings were not achieved" in w for w in kb.warnings())
    assert says(kb, 'perform say("next")') == ["next"]


def test_a_policy_acts_as_soon_as_a_forward_assertion_makes_its_condition_true(kb: Runner) -> None:
    kb('all(x)(wheneverdo(Arrived(x), say("welcome", x))).')
    assert says(kb, "Arrived(cy)!") == ["welcome cy"]
    kb("Sunny.")
    assert says(kb, 'whendo(Sunny, say("sunny already")).') == ["sunny already"]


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


def test_effects_and_preconditions_apply_to_say_and_to_control_acts(kb: Runner) -> None:
    kb('Effect(say("x"), Said).')
    assert says(kb, 'perform say("x")') == ["x"]
    assert kb.ask("Said?") == ["Said"]
    kb('Precondition(say("secret"), Allowed).'
       ' GoalPlan(Allowed, snsequence(say("getting permission"), believe(Allowed))).')
    assert says(kb, 'perform say("secret")') == ["getting permission", "secret"]
    kb('Effect(snsequence(say("a"), say("b")), DidAB).')
    assert says(kb, 'perform snsequence(say("a"), say("b"))') == ["a", "b"]
    assert kb.ask("DidAB?") == ["DidAB"]


def test_withsome_matches_a_negated_condition(kb: Runner) -> None:
    kb("all(x)(Stone(x) => ~Alive(x)). Stone(r).")
    assert says(kb, 'perform withsome(?x, ~Alive(?x), say("dead:", ?x), say("none"))') == ["dead: r"]
    assert says(kb, 'perform withall(?x, Alive(?x), say("alive:", ?x), say("none"))') == ["none"]


def test_withall_takes_a_set_of_variables_and_binds_every_variable_of_its_condition(kb: Runner) -> None:
    kb("Pair(a, b). Pair(c, d).")
    assert says(kb, 'perform withall({?x, ?y}, Pair(?x, ?y), say(?x, "-", ?y), say("none"))') == ["a - b", "c - d"]
    assert says(kb, 'perform withall(?x, Pair(?x, ?y), say(?x, ?y))') == ["a b", "c d"]


def test_a_quantified_whendo_fires_once_for_each_instance_and_stays(kb: Runner) -> None:
    kb('all(x)(whendo(P(x), say("once for", x))).')
    assert says(kb, "perform believe(P(a))") == ["once for a"]
    assert says(kb, "perform believe(P(b))") == ["once for b"]
    assert says(kb, "perform disbelieve(P(a)) perform believe(P(a))") == []
    assert kb.ask('all(x)(whendo(P(x), say("once for", x)))?') != []


def _sneps(*args: str, stdin: str | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "sneps", *args], input=stdin,
                          capture_output=True, text=True, timeout=120, check=False)


def test_a_term_nested_thousands_deep_is_printed_without_a_traceback(tmp_path: Path) -> None:
    n = 3000
    f = tmp_path / "deep.snepslog"
    f.write_text("P(" + "f(" * n + "a" + ")" * n + ").\nP(?x)?\n", encoding="utf-8")
    done = _sneps("run", str(f))
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    assert done.stdout.strip() == "P(" + "f(" * n + "a" + ")" * n + ")"


def test_the_prompt_reports_an_error_at_the_line_it_is_on() -> None:
    done = _sneps(stdin="a.\nb.\nc.\nfoo(.\nd?\n")
    assert "<stdin>:4:5: error:" in done.stderr
    done = _sneps(stdin="a.\nfoo(a,\n b.\n")
    assert "<stdin>:3:3: error:" in done.stderr


def test_nexists_with_more_than_its_total_is_refused_where_it_is_written(tmp_path: Path) -> None:
    f = tmp_path / "bad.snepslog"
    f.write_text("a.\nnexists(1, 2, 1)(x)({P(x)}: {Q(x)}).\n", encoding="utf-8")
    done = _sneps("run", str(f))
    assert done.returncode == 2
    assert f"{f}:2:" in done.stderr and "j <= k" in done.stderr


def test_a_quantified_whendo_adopted_again_fires_again_for_each_instance(kb: Runner) -> None:
    kb('P(a).')
    policy = 'all(x)(whendo(P(x), say("for", x)))'
    assert says(kb, f"perform adopt({policy})") == ["for a"]
    assert says(kb, f"perform unadopt({policy})") == []
    assert says(kb, f"perform adopt({policy})") == ["for a"]


def test_an_andor_whose_arguments_are_all_believed_still_concludes_and_reports_the_broken_constraint(kb: Runner) -> None:
    kb("xor{Alive(cat), Dead(cat)}. Alive(cat). Dead(cat).")
    assert kb.ask("~Dead(cat)?") == ["Dead(cat)", "~Dead(cat)"]
    assert any("contradiction" in w and "Dead(cat)" in w for w in kb.warnings())
    kb("iff{Hot(s), Dry(s)}. Hot(s). ~Dry(s).")
    assert kb.ask("Dry(s)?") == ["Dry(s)", "~Dry(s)"]


def test_an_andor_with_a_consistent_knowledge_base_concludes_nothing_new_about_what_is_believed(kb: Runner) -> None:
    kb("xor{Alive(cat), Dead(cat)}. Alive(cat). ~Dead(cat). andor(1, 2){p, q, r}. p. q.")
    assert kb.ask("Dead(cat)?") == ["~Dead(cat)"]
    assert kb.ask("r?") == ["~r"]
    assert not [w for w in kb.warnings() if "contradiction" in w]


def test_an_nexists_whose_rows_are_all_believed_reports_the_broken_constraint(kb: Runner) -> None:
    kb("Runner({ann, bob, cal}). nexists(1, 1, 3)(x)({Runner(x)}: {Winner(x)}). Winner(ann). Winner(bob).")
    assert kb.ask("~Winner(bob)?") == ["Winner(bob)", "~Winner(bob)"]
    assert any("contradiction" in w and "Winner(bob)" in w for w in kb.warnings())


def test_an_nexists_with_one_row_believed_true_makes_the_others_false_without_contradiction(kb: Runner) -> None:
    kb("Runner({ann, bob, cal}). nexists(1, 1, 3)(x)({Runner(x)}: {Winner(x)}). Winner(ann).")
    assert kb.ask("Winner(cal)?") == ["~Winner(cal)"]
    assert not [w for w in kb.warnings() if "contradiction" in w]


def test_a_believed_ground_question_also_finds_its_derivable_negation_the_first_time(kb: Runner) -> None:
    kb("Mortal(zeus). all(x)(God(x) => ~Mortal(x)). God(zeus).")
    assert kb.ask("Mortal(zeus)?") == ["Mortal(zeus)", "~Mortal(zeus)"]


def test_each_top_level_perform_gets_its_own_three_tries_at_its_preconditions(kb: Runner) -> None:
    kb('ActPlan(fly, say("flying")). Precondition(fly, HasWings(me)).')
    kb("perform fly")  # no GoalPlan yet: one try, and a warning
    kb('GoalPlan(HasWings(me), say("flapping arms")).')
    assert says(kb, "perform fly") == ["flapping arms"] * 3


def test_mental_acts_on_what_is_not_a_proposition_or_not_a_policy_are_refused_with_a_warning(kb: Runner) -> None:
    kb("Man(socrates). all(x)(Man(x) => Mortal(x)).")
    kb("Mortal(socrates)?")
    kb("perform disbelieve(Mortal(socrates))")
    assert any("derived, not told" in w for w in kb.warnings())
    kb("perform believe(?z)")
    kb('perform adopt(say("x"))')
    listed = [w for r in kb("list-asserted-wffs") for w in (r.wffs or ())]
    assert "?z" not in listed and 'say("x")' not in listed
    assert any("unbound variable" in w for w in kb.warnings())
    assert any("not a policy" in w for w in kb.warnings())


def test_a_command_too_deeply_nested_is_given_up_on_its_line_and_the_script_goes_on(tmp_path: Path) -> None:
    plan = 'say("x")'
    for i in range(1000):
        plan = f'snsequence({plan}, say("{i}"))'
    script = tmp_path / "deep.snepslog"
    script.write_text(f'perform say("before")\nperform {plan}\nperform say("after")\n')
    done = _sneps("run", str(script))
    assert done.returncode == 0
    assert done.stdout.splitlines() == ["before", "after"]
    assert f"{script}:2: warning:" in done.stderr and "nested too deeply" in done.stderr


def test_the_prompt_reports_a_command_left_unfinished_at_the_end_of_its_input() -> None:
    done = _sneps(stdin="P(a).\nR(a\n")
    assert "<stdin>:2:4: error: unexpected end of input" in done.stderr


def test_the_prompt_takes_the_trace_and_jsonl_options_of_run() -> None:
    done = _sneps("--trace", stdin="P(a)!\n")
    assert done.returncode == 0 and "; told: P(a)" in done.stdout
    done = _sneps("repl", "--jsonl", stdin="P(a). P(a)?\n")
    assert '{"type": "answer", "line": 1, "query": "P(a)?", "answers": ["P(a)"]}' in done.stdout


def test_identifiers_may_have_letters_of_any_alphabet(kb: Runner) -> None:
    kb("Stadt(München). Stadt(Zürich). Café(Zoë_2).")
    assert kb.ask("Stadt(?straße)?") == ["Stadt(München)", "Stadt(Zürich)"]
    assert kb.ask("Café(?x)?") == ["Café(Zoë_2)"]


def test_a_conjunction_with_variables_is_answered_by_joining_its_conjuncts(kb: Runner) -> None:
    kb("Parent(homer, bart). Parent(homer, lisa). Parent(homer, maggie). Female(lisa). Female(maggie).")
    assert kb.ask("and{Parent(homer, ?k), Female(?k)}?") == [
        "and{Female(lisa), Parent(homer, lisa)}", "and{Female(maggie), Parent(homer, maggie)}"]
    assert says(kb, 'perform withall(?k, and{Parent(homer, ?k), Female(?k)}, say("daughter", ?k),'
                    ' say("no daughters"))') in (["daughter lisa", "daughter maggie"],
                                                 ["daughter maggie", "daughter lisa"])


def test_a_withsome_work_list_loop_takes_every_item_once(kb: Runner) -> None:
    kb(" ".join(f"Todo(t{i})." for i in range(50)) + " Busy(me).")
    said = says(kb, 'perform sniterate({if(Busy(me), withsome(?w, Todo(?w), snsequence(say("doing", ?w),'
                    ' disbelieve(Todo(?w))), snsequence(say("no more"), disbelieve(Busy(me)))))},'
                    ' else(say("all done")))')
    assert sorted(said[:-2]) == sorted(f"doing t{i}" for i in range(50))
    assert said[-2:] == ["no more", "all done"]


def test_a_conjunction_whose_parts_could_become_one_term_binds_distinct_variables_to_distinct_terms(kb: Runner) -> None:
    kb("P(a, b). P(c, b). P(d, e).")
    assert kb.ask("and{P(?x, b), P(?y, b)}?") == ["and{P(a, b), P(c, b)}"]
    assert kb.ask("and{P(?x, e), P(?y, e)}?") == []  # one P: no two distinct ?x and ?y
    assert says(kb, 'perform withall(?x, and{P(?x, e), P(?y, e)}, say("pair"), say("none"))') == ["none"]


def test_mental_acts_refuse_numbers_strings_and_terms_with_unbound_variables(kb: Runner) -> None:
    for act in ("believe(~?z)", "believe(P(?z))", "believe(3)", 'believe("str")',
                'adopt(wheneverdo(Q(?x), say("ready", ?x)))'):
        kb(f"perform {act}")
    listed = [w for r in kb("list-asserted-wffs") for w in (r.wffs or ())]
    assert listed == []
    assert len(kb.warnings()) == 5
    kb('perform adopt(all(x)(wheneverdo(R(x), say("r", x))))')
    assert says(kb, "R(b)!") == ["r b"]  # a quantified policy is no open term


def test_a_question_too_deeply_nested_still_gets_its_empty_answer_record(tmp_path: Path) -> None:
    deep = "P(" + "f(" * 3000 + "a" + ")" * 3000 + ")"
    script = tmp_path / "deepq.snepslog"
    script.write_text(f"{deep}?\nQ(b).\nQ(?x)?\n")
    done = _sneps("run", "--jsonl", str(script))
    assert done.returncode == 0, done.stderr
    answers = [line for line in done.stdout.splitlines() if '"type": "answer"' in line]
    assert len(answers) == 2 and '"line": 1' in answers[0] and '"answers": ["Q(b)"]' in answers[1]


def test_a_rule_that_ranks_an_act_over_every_act_orders_p_do_all(kb: Runner) -> None:
    kb('all(a)(Holds(p-higher(say("zz first"), a), NOW)).')
    assert says(kb, 'perform p-do-all({say("b"), say("zz first"), say("a")})')[0] == "zz first"
    kb('all(a)(Holds(p-higher(a, say("a last")), NOW)).')
    assert says(kb, 'perform p-do-all({say("a last"), say("c"), say("b")})')[-1] == "a last"


def test_a_conditional_priority_over_every_act_holds_when_its_condition_does(kb: Runner) -> None:
    kb('ActPlan(fight-fire, say("fighting fire")). ActPlan(eat, say("eating")).'
       " all(x)(Emergency => Holds(p-higher(fight-fire, x), NOW)).")
    assert says(kb, "perform p-do-all({eat, fight-fire})")[0] in ("eating", "fighting fire")
    kb("Emergency.")
    for _ in range(3):
        assert says(kb, "perform p-do-all({eat, fight-fire})") == ["fighting fire", "eating"]
    assert not kb.warnings()  # fight-fire over fight-fire is no cycle
