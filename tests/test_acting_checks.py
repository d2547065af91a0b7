"""Mistakes in knowledge added to an agent's, refused before anything runs.

They are refused by sneps.acting.checks, with the file, line and column of the command.
"""

from __future__ import annotations

import pytest

from sneps.acting.checks import check_knowledge
from sneps.errors import SnepsError
from sneps.snepslog import parse

OWN = """
Holds(p-higher(Recharge-battery, Search), NOW).
Goal(Search, Near(UXO)).
all(z)(Zone(z) => ActPlan(Park, Goto(z))).
wheneverdo(Battery-low, Recharge-battery).
"""
PRIMITIVE = {"Search", "Recharge-battery", "Goto", "Talk-to", "Drop", "Hide"}


def check(extra: str) -> None:
    check_knowledge(
        [
            ("own.snepslog", parse(OWN, file="own.snepslog")),
            ("extra.snepslog", parse(extra, file="extra.snepslog")),
        ],
        primitive=lambda name: name in PRIMITIVE,
        checked=lambda file: file != "own.snepslog",
    )


def refused(extra: str) -> SnepsError:
    with pytest.raises(SnepsError) as info:
        check(extra)
    return info.value


@pytest.mark.parametrize(
    "extra",
    [
        'wheneverdo(Near(UXO), say("found one")).',
        "whendo(Holding(UXO), snsequence(Talk-to(you), Park)).",
        "Battery-low => Holds(abandon(Search), NOW).",
        "Holds(p-higher(Talk-to(you), Recharge-battery), NOW).",
        "At(drop-off) => Holds(p-higher(Drop, Talk-to(you)), NOW).",  # a condition, no cycle
        "ActPlan(Dance, cascade(Goto(Z1), Talk-to(you))). wheneverdo(Near(UXO), Dance).",
        "all(x)(Urgent(x) => Holds(p-higher(x, anything), NOW)).",
        "Holds(keep(Search), NOW). all(a)(Blocked => Holds(retry(a), NOW)).",
    ],
)
def test_knowledge_a_user_may_add_is_taken(extra: str) -> None:
    check(extra)


def test_an_act_with_no_plan_that_is_not_primitive_is_refused_where_it_is_written() -> None:
    err = refused("; a policy\n  wheneverdo(Near(UXO), snif({if(Armed, Hide), else(Dance)})).\n")
    assert (err.file, err.line, err.column) == ("extra.snepslog", 2, 3)
    assert "Dance" in err.message and err.format().startswith("extra.snepslog:2:3: error: ")


def test_priorities_told_both_ways_are_refused_as_a_cycle() -> None:
    err = refused(
        "Holds(p-higher(Talk-to(you), Search), NOW).\nHolds(p-higher(Search, Talk-to(you)), NOW).\n"
    )
    assert (err.line, err.column) == (2, 1) and "cycle" in err.message
    assert (
        "cycle" in refused("Holds(p-higher(Search, Recharge-battery), NOW).").message
    )  # with the agent's own


def test_a_rule_that_closes_a_priority_cycle_when_its_condition_holds_is_refused() -> None:
    err = refused("; when low\nBattery-low => Holds(p-higher(Search, Recharge-battery), NOW).")
    assert (err.line, err.column) == (2, 1)
    assert err.message == (
        "a priority cycle when Battery-low: Search would be higher than "
        "Recharge-battery, which is higher than Search: none of them could go first"
    )


def test_a_cycle_closed_through_two_rules_of_the_added_file_is_refused_at_the_second() -> None:
    err = refused("Armed => Holds(p-higher(Talk-to(you), Hide), NOW).\n"
                  "Holds(p-higher(Search, Talk-to(you)), NOW).\n"
                  "Armed => Holds(p-higher(Hide, Search), NOW).\n")
    assert err.line == 3 and err.message.startswith("a priority cycle when Armed: ")


def test_an_act_told_over_itself_is_refused() -> None:
    assert "itself" in refused("Holds(p-higher(Search, Search), NOW).").message


def test_a_proposition_told_whose_negation_is_told_is_refused_as_a_contradiction() -> None:
    err = refused("\n~Goal(Search, Near(UXO)).")
    assert err.line == 2 and "contradicts" in err.message and "own.snepslog:3" in err.message


def test_the_knowledge_added_to_is_not_blamed_for_its_own_acts() -> None:
    check_knowledge(
        [("own.snepslog", parse("wheneverdo(P, Undefined-here).", file="own.snepslog"))],
        primitive=lambda name: False,
        checked=lambda file: file != "own.snepslog",
    )
