"""The control acts withsome and withall: what they bind and how often they act."""

from __future__ import annotations

from conftest import Runner, says


def test_withsome_matches_a_negated_condition(kb: Runner) -> None:
    kb("all(x)(Stone(x) => ~Alive(x)). Stone(r).")
    assert says(kb, 'perform withsome(?x, ~Alive(?x), say("dead:", ?x), say("none"))') == [
        "dead: r"
    ]
    assert says(kb, 'perform withall(?x, Alive(?x), say("alive:", ?x), say("none"))') == ["none"]


def test_withall_takes_a_set_of_variables_and_binds_every_variable_of_its_condition(
    kb: Runner,
) -> None:
    kb("Pair(a, b). Pair(c, d).")
    assert says(kb, 'perform withall({?x, ?y}, Pair(?x, ?y), say(?x, "-", ?y), say("none"))') == [
        "a - b",
        "c - d",
    ]
    assert says(kb, 'perform withall(?x, Pair(?x, ?y), say(?x, ?y))') == ["a b", "c d"]


def test_a_withsome_work_list_loop_takes_every_item_once(kb: Runner) -> None:
    kb(" ".join(f"Todo(t{i})." for i in range(50)) + " Busy(me).")
    said = says(
        kb,
        'perform sniterate({if(Busy(me), withsome(?w, Todo(?w), snsequence(say("doing", ?w),'
        ' disbelieve(Todo(?w))), snsequence(say("no more"), disbelieve(Busy(me)))))},'
        ' else(say("all done")))',
    )
    assert sorted(said[:-2]) == sorted(f"doing t{i}" for i in range(50))
    assert said[-2:] == ["no more", "all done"]
