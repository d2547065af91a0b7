"""A question asked again in a situation seen before: what inference did then is done again.

Every derived belief is still derived, and announced, as inference would derive it; nothing
else is done again (no activation, no matching, no join).
"""

from __future__ import annotations

import io
from typing import Any

import pytest

from reasoner_helpers import counting_drains
from sneps.connectives import TALLY_MIN
from sneps.inference import Reasoner
from sneps.snepslog import parse_term
from sneps.terms import Term


def t(text: str) -> Term:
    return parse_term(text)


def field_reasoner() -> tuple[Reasoner, list[str]]:
    r = Reasoner()
    for text in ("all(z, r)({Role(z, r), In(z)} &=> At(r))",
                 "At(field) => Holds(p-higher(Search, Recharge), NOW)",
                 "Role(Z1, field)", "Role(Z2, dock)"):
        r.tell(t(text))
    heard: list[str] = []
    r.kb.on_believe(lambda p: heard.append(str(p)))
    return r, heard


def move(r: Reasoner, frm: str, to: str) -> None:
    r.untell(t(f"In({frm})"))
    r.tell(t(f"In({to})"))


def test_a_question_asked_again_in_a_situation_seen_before_derives_the_same_without_inferring(
) -> None:
    r, heard = field_reasoner()
    q = t("Holds(p-higher(?a, ?b), NOW)")
    r.tell(t("In(Z1)"))
    first = r.ask(q)
    move(r, "Z1", "Z2")
    assert r.ask(q) == []
    move(r, "Z2", "Z1")
    again = r.ask(q)  # (watched: asked before)
    move(r, "Z1", "Z2")
    r.ask(q)
    move(r, "Z2", "Z1")
    heard.clear()
    drains = counting_drains(r)
    assert r.ask(q) == first == again == [t("Holds(p-higher(Search, Recharge), NOW)")]
    assert drains[0] == 0  # nothing inferred
    # ... and yet each belief was derived again, and every listener heard of it, in order
    assert heard == ["At(field)", "Holds(p-higher(Search, Recharge), NOW)"]
    assert r.kb.justifications(t("At(field)"))[0].premises == (t("In(Z1)"), t("Role(Z1, field)"))
    assert r.kb.support(t("Holds(p-higher(Search, Recharge), NOW)")) == frozenset(
        t(x) for x in ("all(z, r)({Role(z, r), In(z)} &=> At(r))", "Role(Z1, field)", "In(Z1)",
                       "At(field) => Holds(p-higher(Search, Recharge), NOW)"))


def test_a_situation_that_differs_in_one_literal_is_inferred_afresh() -> None:
    r, _ = field_reasoner()
    q = t("At(?r)")
    r.tell(t("In(Z1)"))
    for _ in range(2):
        r.ask(q)
        move(r, "Z1", "Z2")
        r.ask(q)
        move(r, "Z2", "Z1")
    drains = counting_drains(r)
    assert [str(a) for a in r.ask(q)] == ["At(field)"]
    assert drains[0] == 0
    move(r, "Z1", "Z2")
    move(r, "Z2", "Z1")
    r.tell(t("Role(Z1, parking)"))  # Z1 is now a parking zone too: not seen before
    assert [str(a) for a in r.ask(q)] == ["At(field)", "At(parking)"]
    assert drains[0] == 1


def test_the_order_beliefs_came_in_is_part_of_the_situation() -> None:
    r = Reasoner()
    r.tell(t("all(x)(P(x) => Q(x))"))
    heard: list[str] = []
    r.kb.on_believe(lambda p: heard.append(str(p)))
    q = t("Q(?x)")
    orders: list[list[str]] = []
    for _ in range(3):
        for first, second in (("a", "b"), ("b", "a")):
            r.tell(t(f"P({first})"))
            r.tell(t(f"P({second})"))
            heard.clear()
            r.ask(q)
            orders.append(list(heard))
            r.untell(t("P(a)"))
            r.untell(t("P(b)"))
    drains = counting_drains(r)
    r.tell(t("P(b)"))
    r.tell(t("P(a)"))
    heard.clear()
    r.ask(q)
    assert drains[0] == 0
    assert heard == ["P(b)", "P(a)", "Q(b)", "Q(a)"][2:]
    assert orders == [["Q(a)", "Q(b)"], ["Q(b)", "Q(a)"]] * 3


def test_a_question_whose_inference_wonders_is_wondered_about_again_when_replayed() -> None:
    r, _ = field_reasoner()
    wondered: list[str] = []
    r.on_wonder(lambda g: wondered.append(str(g)))
    q = t("At(?r)")
    r.tell(t("In(Z1)"))
    for _ in range(3):
        r.ask(q)
        move(r, "Z1", "Z2")
        r.ask(q)
        move(r, "Z2", "Z1")
    wondered.clear()
    drains = counting_drains(r)
    r.ask(q)
    assert drains[0] == 0
    assert wondered == ["At(?r)", "At(#0)", "Role(#0, #1)", "In(#0)"]


def test_an_inference_a_listener_changes_the_situation_of_is_inferred_afresh() -> None:
    r, _ = field_reasoner()
    armed = [False]

    def tell_in_z1(goal: Term) -> None:
        if armed[0] and str(goal) == "In(#0)":
            armed[0] = False
            r.tell(t("In(Z1)"))  # (what the inference reads changes as it begins)

    r.on_wonder(tell_in_z1)
    q = t("At(?r)")
    r.tell(t("In(Z2)"))
    for _ in range(3):
        assert [str(a) for a in r.ask(q)] == ["At(dock)"]
        r.tell(t("In(Z3)"))
        r.untell(t("In(Z3)"))  # (the situation is the same again, but the answer is asked)
    drains = counting_drains(r)
    r.ask(q)
    assert drains[0] == 0
    r.tell(t("In(Z3)"))
    r.untell(t("In(Z3)"))
    armed[0] = True
    assert [str(a) for a in r.ask(q)] == ["At(dock)", "At(field)"]


@pytest.mark.parametrize("connective", ["andor(1, 1)", "andor(0, 1)"])
@pytest.mark.parametrize(("arguments", "inferred"), [(4, 0), (TALLY_MIN + 2, 1)])
def test_a_connective_of_many_arguments_whose_tally_firing_advances_is_inferred_again(
    connective: str, arguments: int, inferred: int,
) -> None:
    r = Reasoner()
    args = ", ".join(f"P{i}" for i in range(arguments))
    r.tell(t(f"{connective}{{{args}}}"))
    q = t("~P3")
    r.tell(t("P1"))
    for _ in range(3):
        r.ask(q)
        r.untell(t("P1"))
        r.ask(q)
        r.tell(t("P1"))
    drains = counting_drains(r)
    assert r.ask(q) == [q]
    assert drains[0] == inferred


def _mission_log(replaying: bool, monkeypatch: pytest.MonkeyPatch) -> tuple[str, list[str], int]:
    from uxo.mission import Mission
    from uxo.world import RobotSpec
    from uxo.world.generate import generate_field

    robot = RobotSpec(start=(150.0, -12.5), speed=2.0, turn_rate=180.0, battery=100.0,
                      battery_low=30.0, drain_per_metre=0.04, drain_per_second=0.02,
                      recharge_rate=5.0)
    replays = [0]
    replay = Reasoner._replay

    def counted(self: Reasoner, sit: Any) -> bool:
        if not replaying:
            return False
        replays[0] += 1
        return replay(self, sit)

    monkeypatch.setattr(Reasoner, "_replay", counted)
    events = io.StringIO()
    lines: list[str] = []
    m = Mission(generate_field(120, seed=3, size=300.0, robot=robot), events=events,
                line=lambda kind, text: lines.append(f"{kind}: {text}"), trace=True)
    beliefs: list[str] = []
    kb = m.executive.reasoner.kb
    kb.on_believe(lambda p: beliefs.append(f"+{p} {kb.justifications(p)}"))
    kb.on_disbelieve(lambda p: beliefs.append(f"-{p}"))
    assert m.run(["Clear the field."]) == "done"
    return events.getvalue() + "\n".join(lines), beliefs, replays[0]


def test_a_mission_replaying_situations_does_exactly_what_inferring_afresh_does(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    inferred, inferred_beliefs, _ = _mission_log(False, monkeypatch)
    replayed, replayed_beliefs, replays = _mission_log(True, monkeypatch)
    assert replays > 50
    assert replayed_beliefs == inferred_beliefs
    assert replayed == inferred


def test_what_is_believed_under_a_key_is_seen_anew_after_the_knowledge_base_is_cleared() -> None:
    r, _ = field_reasoner()
    r.tell(t("In(Z1)"))
    keys = (("In", "1"), ("Role", "2", "Z1"))
    assert r.kb.contents(keys) == ((t("In(Z1)"),), (t("Role(Z1, field)"),))
    r.kb.clear()
    assert r.kb.contents(keys) == ((), ())
    r.tell(t("~In(Z2)"))
    r.tell(t("In(Z3)"))
    assert r.kb.contents(keys) == ((t("In(Z3)"), t("~In(Z2)")), ())


def test_the_situations_of_a_question_are_matched_reading_what_is_believed_once() -> None:
    r, _ = field_reasoner()
    q = t("At(?r)")
    r.tell(t("In(Z1)"))
    here = "Z1"
    for z in ("Z2", "Z1", "Z3", "Z4", "Z2"):  # (four kept, the one of Z1 the oldest)
        move(r, here, z)
        r.ask(q)
        here = z
    kept = [s.before[1] for s in r._situations[q]]
    assert kept == [(t(f"In({z})"),) for z in ("Z1", "Z3", "Z4", "Z2")]
    move(r, "Z2", "Z1")
    reads = [0]
    contents = r.kb.contents

    def counted(*args: Any) -> Any:
        reads[0] += 1
        return contents(*args)

    r.kb.contents = counted  # type: ignore[method-assign]
    drains = counting_drains(r)
    assert [str(a) for a in r.ask(q)] == ["At(field)"]
    assert drains[0] == 0 and reads[0] == 1
