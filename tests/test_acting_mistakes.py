"""Mistakes in acting knowledge that SNePS would take silently are warned of or refused.

An act told as a belief, a variable nothing binds, and an act loop that makes no progress in
one instant (issue 16, item 3).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from sneps.acting.checks import find_mistakes
from sneps.agent import Agent
from sneps.cli import main
from sneps.english import Lexicon
from sneps.errors import SnepsError
from sneps.session import Record, Session
from sneps.snepslog import parse

NO_WORDS = Lexicon.loads("[questions]\n")


def mistakes(text: str) -> list[str]:
    return [m.format() for m in find_mistakes("k.snepslog", parse(text, file="k.snepslog"))]


def session_run(text: str) -> list[Record]:
    records: list[Record] = []
    session = Session(records.append)
    session.run_text(text, "k.snepslog")
    return records


def warnings(records: list[Record]) -> list[str]:
    return [r.message or "" for r in records if r.type == "warning"]


# ---------------------------------------------------------------- seen before anything runs


def test_a_mental_act_told_without_perform_is_a_mistake_at_its_line_and_column() -> None:
    assert mistakes("Lit(hall).\n  disbelieve(Lit(hall)).") == [
        "k.snepslog:2:3: warning: disbelieve(Lit(hall)) is an act, told here as a belief: it "
        "is stored, not done (perform disbelieve(Lit(hall)) performs it)"]


def test_a_control_act_told_without_perform_is_a_mistake_too() -> None:
    assert mistakes('snsequence(say("a"), say("b")).')[0].startswith(
        'k.snepslog:1:1: warning: snsequence(say("a"), say("b")) is an act, told here as a belief')


def test_a_policy_whose_act_has_a_variable_not_in_its_condition_is_a_mistake_at_the_variable(
) -> None:
    assert mistakes("all(x)(wheneverdo(Lit, say(x))).") == [
        "k.snepslog:1:28: warning: the variable x of wheneverdo(Lit, say(x)) is not in its "
        "condition Lit: nothing binds it when the policy fires"]
    assert mistakes("all(x)(whendo(Lit, say(x))).")[0].startswith(
        "k.snepslog:1:24: warning: the variable x"
    )
    assert mistakes("all(x)(ifdo(Lit, say(x))).")[0].startswith(
        "k.snepslog:1:22: warning: the variable x"
    )


def test_a_plan_with_a_variable_its_act_does_not_have_is_a_mistake_on_the_line_of_the_variable(
) -> None:
    assert mistakes("all(r)(ActPlan(Clean,\n    snif(if(Dark(r), say(r))))).") == [
        "k.snepslog:2:18: warning: the variable r of the plan snif(if(Dark(r), say(r))) is not "
        "in the act Clean: no act binds it, and Clean has no plan"]


def test_a_performed_act_with_a_free_variable_in_its_condition_is_a_mistake() -> None:
    found = mistakes("perform sniterate(if(Dark(?r), disbelieve(Dark(?r))))")
    assert found == ["k.snepslog:1:27: warning: the variable ?r of Dark(?r) is bound to nothing "
                     "(only withsome and withall bind the variables of an act performed): "
                     "Dark(?r) never holds and is never done"]
    assert mistakes('perform adopt(wheneverdo(Lit(?r), say("lit")))')[0].startswith(
        "k.snepslog:1:30: warning: the variable ?r of Lit(?r) is bound to nothing")


def test_variables_bound_by_the_condition_withsome_withall_or_the_act_are_no_mistake() -> None:
    assert mistakes("""
all(r)(wheneverdo(Dark(r), withsome(?s, Switch(r, ?s), Flip(?s)))).
all(r)(ActPlan(Clean(r), snif(if(Dark(r), say(r))))).
all(r)(GoalPlan(Lit(r), Switch-on(r))).
all(r)(Room(r) => ActPlan(Light(r), Switch-on(r))).
perform withsome(x, Dark(?x), say(?x))
perform withall(?x, Dark(?x), say(?x), say("none"))
Lit(hall).
""") == []


def test_the_examples_knowledge_has_none_of_these_mistakes() -> None:
    root = Path(__file__).parent.parent
    for path in [root / "src/uxo/agent.snepslog", *sorted((root / "examples").rglob("*.snepslog"))]:
        assert find_mistakes(str(path), parse(path.read_text(), file=str(path))) == [], path


def test_an_agent_refuses_knowledge_that_tells_an_act_as_a_belief_with_its_place() -> None:
    with pytest.raises(SnepsError) as err:
        Agent([("extra.snepslog", "Dark(hall).\ndisbelieve(Dark(hall)).")], NO_WORDS)
    assert str(err.value).startswith("extra.snepslog:2:1: error: disbelieve(Dark(hall)) is an act")


def test_an_agent_refuses_a_policy_with_a_variable_nothing_binds() -> None:
    with pytest.raises(SnepsError) as err:
        Agent([("extra.snepslog", "all(x)(wheneverdo(Dark, say(x))).")], NO_WORDS)
    assert str(err.value).startswith("extra.snepslog:1:29: error: the variable x of")


def test_sneps_run_warns_of_each_mistake_with_file_line_and_column_and_runs_the_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:
    f = tmp_path / "k.snepslog"
    f.write_text('all(x)(wheneverdo(Lit, say(x))).\ndisbelieve(Lit(hall)).\nperform say("ran")\n')
    assert main(["run", str(f)]) == 0
    out, err = capsys.readouterr()
    assert f"{f}:1:28: warning: the variable x of wheneverdo(Lit, say(x))" in err
    assert f"{f}:2:1: warning: disbelieve(Lit(hall)) is an act, told here as a belief" in err
    assert out.splitlines()[-1] == "ran"


def test_sneps_run_gives_a_mistakes_column_in_its_json_warning(
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:
    f = tmp_path / "k.snepslog"
    f.write_text("Lit(hall).\n  believe(Lit(kitchen)).\n")
    assert main(["run", str(f), "--jsonl"]) == 0
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith(
        '{"type": "warning", "line": 2, "message": "believe(Lit(kitchen)) is an act'
    )
    assert first.endswith('"column": 3}')


# ---------------------------------------------------------------- loops that make no progress


LOOP = "ActPlan(A, snsequence(A, A)).\nperform A\n"
ITERATE = (
    "Dark({kitchen, office}).\nperform sniterate(if(Dark(kitchen), disbelieve(Dark(kitchen))))\n"
)


def test_an_act_its_own_plan_performs_again_with_nothing_changed_is_given_up_at_once() -> None:
    # With the bound on acts in one instant at 50, a loop found only by the bound would say
    # "50 acts were performed in one instant"; found at once, it is named for what it is.
    records: list[Record] = []
    Session(records.append, max_steps=50).run_text(LOOP, "k.snepslog")
    assert warnings(records) == [
        "gave up A: its plan performs it again, in the same instant, with no belief "
        "changed since: it would go on for ever"
    ]


def test_a_sniterate_whose_round_cannot_withdraw_its_condition_is_given_up_after_one_round(
) -> None:
    found = warnings(session_run(ITERATE))
    assert found == [
        "disbelieve Dark(kitchen): it was derived, not told, and is still derivable; only what was "
        "told can be withdrawn",
        "gave up sniterate(if(Dark(kitchen), disbelieve(Dark(kitchen)))): its round performed "
        "disbelieve(Dark(kitchen)) and another would follow, in the same instant, with no belief "
        "changed since: it would go on for ever"]


def test_the_give_up_is_located_at_the_perform_in_sneps_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str],
) -> None:
    f = tmp_path / "loop.snepslog"
    f.write_text(LOOP)
    assert main(["run", str(f)]) == 0
    assert f"{f}:2: warning: gave up A: its plan performs it again" in capsys.readouterr().err


@pytest.mark.parametrize("text", [LOOP, ITERATE])
def test_an_agent_given_such_a_loop_fails_the_task_and_says_why(text: str) -> None:
    records: list[dict[str, Any]] = []
    knowledge, _, command = text.strip().rpartition("\n")
    agent = Agent([("k.snepslog", knowledge)], NO_WORDS, line=lambda kind, t: None,
                  events=records.append)
    task = agent.perform(command.removeprefix("perform "))
    assert task.status == "failed" and agent.run() == "incomplete"
    assert any("it would go on for ever" in r.get("message", "") for r in records)


def test_loops_that_change_beliefs_each_round_run_to_their_end() -> None:
    records = session_run("""
Left(a). Left(b). Left(c).
perform sniterate(if(Left(a), disbelieve(Left(a))), if(Left(b), disbelieve(Left(b))), """
"""if(Left(c), disbelieve(Left(c))))
More.
ActPlan(Count, snif(if(More, snsequence(say("tick"), disbelieve(More), Count)), else(say("done")))).
perform Count
""")
    assert warnings(records) == []
    assert [r.text for r in records if r.type == "say"] == ["tick", "done"]


def test_an_act_performed_twice_in_one_instant_not_by_itself_is_no_loop() -> None:
    records = session_run("""
ActPlan(Hello, say("hello")).
ActPlan(Twice, snsequence(Hello, Hello)).
perform do-all({Hello, Twice})
""")
    assert warnings(records) == []
    assert [r.text for r in records if r.type == "say"] == ["hello"] * 3


def test_the_json_records_of_sneps_run_are_unchanged_for_a_file_without_mistakes(
    capsys: pytest.CaptureFixture[str],
) -> None:
    root = Path(__file__).parent.parent
    assert main(["run", str(root / "examples/socrates.snepslog")]) == 0
    assert "warning" not in capsys.readouterr().err
