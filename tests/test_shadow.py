"""Inference foreseen in a shadow nobody hears changes nothing anyone sees (sneps.shadow).

A question foreseen between events is answered, when asked in that situation, by replaying
what the shadow's inference did: the same answers, the same beliefs derived and announced
in the same order with the same justifications and supports, the same goals wondered
about, as the inference asked afresh would give. Each run here is done twice, with the
shadow off (``sneps.shadow.ENABLED``) and on, and compared.
"""

from __future__ import annotations

import io
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reasoner_helpers import counting_drains
from sneps import shadow
from sneps.inference import Reasoner
from sneps.shadow import Shadow
from sneps.snepslog import parse_term
from sneps.terms import Term

ROOT = Path(__file__).resolve().parents[1]


def t(text: str) -> Term:
    return parse_term(text)


FIELD = ("all(z, r)({Role(z, r), In(z)} &=> At(r))",
         "At(field) => Holds(p-higher(Search, Recharge), NOW)",
         "At(dock) => Holds(p-higher(Recharge, Talk), NOW)",
         "Role(Z1, field)", "Role(Z2, dock)", "In(Z1)")


def _field(heard: list[str]) -> Reasoner:
    r = Reasoner()
    for text in FIELD:
        r.tell(t(text))
    kb = r.kb
    kb.on_believe(lambda p: heard.append(
        f"+{p} {kb.justifications(p)} {sorted(map(str, kb.support(p)))}"))
    kb.on_disbelieve(lambda p: heard.append(f"-{p}"))
    return r


def test_a_question_foreseen_is_answered_by_a_replay_that_derives_what_inference_would(
) -> None:
    q = t("Holds(p-higher(?a, ?b), NOW)")
    heard_off: list[str] = []
    off = _field(heard_off)
    off.prepare(q)
    answers_off = off.ask(q)
    heard_on: list[str] = []
    on = _field(heard_on)
    on.prepare(q)
    ahead = Shadow(on)
    assert ahead.foresee(q)
    assert heard_on == [] and on.kb.derived == {}  # nothing derived or heard ahead
    assert not ahead.foresee(q)  # (the situation now is foreseen already)
    drains = counting_drains(on)
    assert on.ask(q) == answers_off == [t("Holds(p-higher(Search, Recharge), NOW)")]
    assert drains[0] == 0  # replayed: nothing inferred in the latency window
    assert heard_on == heard_off
    assert heard_on[0].startswith("+At(field) ")


def test_a_situation_changed_after_it_was_foreseen_is_inferred_afresh() -> None:
    q = t("At(?r)")
    heard: list[str] = []
    r = _field(heard)
    r.prepare(q)
    assert Shadow(r).foresee(q)
    r.untell(t("In(Z1)"))
    r.tell(t("In(Z2)"))
    drains = counting_drains(r)
    assert [str(a) for a in r.ask(q)] == ["At(dock)"]
    assert drains[0] == 1


def test_a_question_not_prepared_or_whose_answer_stands_is_not_foreseen() -> None:
    r = _field([])
    ahead = Shadow(r)
    q = t("At(?r)")
    assert not ahead.foresee(q)  # (not prepared: no activation of these rules)
    r.prepare(q)
    r.ask(q)
    r.ask(q)
    assert not ahead.foresee(q)  # (its answer is remembered and stands)
    assert not ahead.foresee(t("Role(?z, ?r)"))  # (no rule concludes it)


def test_an_inference_that_fails_in_the_shadow_is_inferred_when_asked_as_without_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    heard: list[str] = []
    r = _field(heard)
    q = t("At(?r)")
    r.prepare(q)
    ahead = Shadow(r)

    def fail(self: Reasoner, p: Term, infer: bool = True) -> list[Term]:
        raise RecursionError("too deep")

    real_ask = Reasoner.ask
    monkeypatch.setattr(Reasoner, "ask", fail)
    assert not ahead.foresee(q)
    monkeypatch.setattr(Reasoner, "ask", real_ask)
    assert [str(a) for a in r.ask(q)] == ["At(field)"]
    assert heard[0].startswith("+At(field) ")
    assert ahead.foresee(t("Holds(p-higher(?a, ?b), NOW)")) is False  # (not prepared)
    r.prepare(t("Holds(p-higher(?a, ?b), NOW)"))
    assert ahead.foresee(t("Holds(p-higher(?a, ?b), NOW)"))  # (a new shadow, made again)


def test_a_question_is_inferred_in_the_shadow_a_bounded_number_of_times(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(shadow, "MAX_RUNS", 3)
    r = _field([])
    q = t("At(?r)")
    r.prepare(q)
    ahead = Shadow(r)
    made = []
    for i in range(5):  # (a new zone each time: a situation not seen before)
        r.tell(t(f"In(Y{i})"))
        made.append(ahead.foresee(q))
    assert made == [True, True, True, False, False]


def test_the_switch_turns_the_shadow_off_and_is_read_from_the_environment(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    r = _field([])
    q = t("At(?r)")
    r.prepare(q)
    monkeypatch.setattr(shadow, "ENABLED", False)
    assert not Shadow(r).foresee(q)
    monkeypatch.setattr(shadow, "ENABLED", True)
    assert Shadow(r).foresee(q)
    code = "import sneps.shadow as s; print(s.ENABLED)"
    for value, expected in (("0", "False"), ("1", "True")):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env={"SNEPS_SHADOW": value, "PATH": ""}, check=True,
                             cwd=ROOT).stdout.strip()
        assert out == expected


# ---------------------------------------------------------------- random knowledge, both ways

RULES = (
    "all(x)(P(x) => Q(x))",
    "all(x, y)({R(x, y), P(y)} &=> Q(x))",
    "all(x)(Q(x) => S(x))",
    "all(x)(P(x) => ~S(x))",
    "all(x)({Q(x), T(x)} &=> U(x))",
    "all(x)(andor(0, 1){P(x), T(x)})",
    "all(x)(thresh(1){Q(x), T(x)})",
    "all(x, y)({R(x, y), Q(y)} &=> Holds(p(x, y), NOW))",
    "all(x)(U(x) => Holds(p(x, x), NOW))",
)
LITERALS = tuple(
    [f"{p}({x})" for p in ("P", "T", "Q") for x in ("a", "b", "c")]
    + [f"R({x}, {y})" for x in ("a", "b") for y in ("b", "c")]
    + ["~S(a)", "~P(b)", "~T(c)"]
)
QUESTIONS = ("Q(?x)", "S(?x)", "~S(?x)", "U(?x)", "Holds(p(?a, ?b), NOW)", "S(b)", "U(a)",
             "~P(?x)", "Holds(p(a, ?b), NOW)")

_op = st.one_of(
    st.tuples(st.just("tell"), st.sampled_from(LITERALS)),
    st.tuples(st.just("untell"), st.sampled_from(LITERALS)),
    st.tuples(st.just("ask"), st.sampled_from(QUESTIONS)),
    st.tuples(st.just("foresee"), st.sampled_from(QUESTIONS)),
    st.tuples(st.just("foresee and ask"), st.sampled_from(QUESTIONS)),
    st.tuples(st.just("rule"), st.sampled_from(RULES)),
)


def _watched(rules: list[str]) -> tuple[Reasoner, list[str]]:
    """A reasoner told ``rules``, and what is seen of it.

    Beliefs heard with their justifications and supports, withdrawals, wonders, warnings.
    """
    seen: list[str] = []
    r = Reasoner(on_warning=lambda m: seen.append(f"! {m}"))
    kb = r.kb
    kb.on_believe(lambda p: seen.append(
        f"+{p} {kb.justifications(p)} {sorted(map(str, kb.support(p)))}"))
    kb.on_disbelieve(lambda p: seen.append(f"-{p}"))
    r.on_wonder(lambda g: seen.append(f"? {g}"))
    for text in rules:
        r.tell(t(text))
    return r, seen


def _ended(r: Reasoner, seen: list[str]) -> None:
    """What ``r`` believes at the end, each with its justifications and supports."""
    kb = r.kb
    for p in sorted(kb.beliefs(), key=str):
        seen.append(f"{p} {sorted(map(str, kb.justifications(p)))} "
                    f"{sorted(map(str, kb.support(p)))}")


def _run(rules: list[str], ops: list[tuple[str, str]], on: bool,
         drains: list[int] | None = None) -> tuple[list[str], int]:
    """What is seen of running ``ops``: answers, beliefs heard, wonders, warnings, supports.

    And how many situations were foreseen; ``drains`` (if given) gets the inferences made
    by the questions asked.
    """
    r, seen = _watched(rules)
    ahead = Shadow(r)
    foreseen = 0
    inferred = counting_drains(r)
    for kind, text in ops:
        p = t(text)
        if kind == "tell":
            r.tell(p)
        elif kind == "untell":
            r.untell(p)
        elif kind == "rule":
            r.tell(p)
        elif kind == "ask":
            before = inferred[0]
            seen.append(f"= {text}: {r.ask(p)}")
            if drains is not None:
                drains.append(inferred[0] - before)
        else:
            r.prepare(p)  # (both ways: it changes nothing seen)
            if on:
                foreseen += ahead.foresee(p)
            if kind == "foresee and ask":
                seen.append(f"= {text}: {r.ask(p)}")
    _ended(r, seen)
    return seen, foreseen


@settings(max_examples=150, deadline=None)
@given(rules=st.lists(st.sampled_from(RULES), min_size=1, max_size=6, unique=True),
       ops=st.lists(_op, min_size=1, max_size=40))
def test_random_knowledge_asked_with_questions_foreseen_is_seen_as_without(
    rules: list[str], ops: list[tuple[str, str]],
) -> None:
    off, _ = _run(rules, ops, on=False)
    on, _ = _run(rules, ops, on=True)
    assert on == off


def test_the_random_knowledge_does_foresee_situations_that_are_replayed() -> None:
    rules = list(RULES[:3]) + [RULES[7]]
    ops: list[tuple[str, str]] = [("tell", "P(a)"), ("tell", "R(a, b)"), ("tell", "P(b)")]
    for q in ("Q(?x)", "Holds(p(?a, ?b), NOW)"):
        ops += [("foresee", q), ("ask", q), ("untell", "P(b)"), ("foresee", q), ("ask", q),
                ("tell", "P(b)")]
    drains_off: list[int] = []
    drains_on: list[int] = []
    off, _ = _run(rules, ops, on=False, drains=drains_off)
    on, foreseen = _run(rules, ops, on=True, drains=drains_on)
    assert foreseen >= 3
    assert on == off
    assert sum(drains_on) < sum(drains_off)  # (what was foreseen was replayed, not inferred)


# ---------------------------------------------------------------- whole agents, both ways

def _mission(on: bool, monkeypatch: pytest.MonkeyPatch) -> tuple[str, list[str], int]:
    from uxo.mission import Mission
    from uxo.world import RobotSpec
    from uxo.world.generate import generate_field

    monkeypatch.setattr(shadow, "ENABLED", on)
    robot = RobotSpec(start=(150.0, -12.5), speed=2.0, turn_rate=180.0, battery=100.0,
                      battery_low=30.0, drain_per_metre=0.04, drain_per_second=0.02,
                      recharge_rate=5.0)
    events = io.StringIO()
    lines: list[str] = []
    m = Mission(generate_field(120, seed=3, size=300.0, robot=robot), events=events,
                line=lambda kind, text: lines.append(f"{kind}: {text}"), trace=True)
    kb = m.executive.reasoner.kb
    beliefs: list[str] = []
    kb.on_believe(lambda p: beliefs.append(
        f"+{p} {kb.justifications(p)} {sorted(map(str, kb.support(p)))}"))
    kb.on_disbelieve(lambda p: beliefs.append(f"-{p}"))
    m.executive.reasoner.on_wonder(lambda g: beliefs.append(f"? {g}"))
    assert m.run(["Clear the field."]) == "done"
    foresight = m.executive._foresight
    foreseen = foresight.shadow.foreseen if foresight is not None else 0
    return events.getvalue() + "\n".join(lines), beliefs, foreseen


def test_a_mission_with_its_questions_foreseen_does_exactly_what_it_does_without(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    log_off, beliefs_off, none = _mission(False, monkeypatch)
    log_on, beliefs_on, foreseen = _mission(True, monkeypatch)
    assert none == 0 and foreseen > 5
    assert beliefs_on == beliefs_off
    assert log_on == log_off


def test_an_executive_without_compiled_plans_foresees_nothing() -> None:
    from sneps.acting.executive import Executive

    assert Executive(Reasoner(), compiled=False)._foresight is None
    assert Executive(Reasoner(), compiled=True)._foresight is not None


def _delivery(on: bool, monkeypatch: pytest.MonkeyPatch, spec: Any = None,
              commands: tuple[str, ...] | None = None) -> list[dict[str, Any]]:
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    from examples.delivery import COMMANDS, SCENARIO, build

    monkeypatch.setattr(shadow, "ENABLED", on)
    records: list[dict[str, Any]] = []
    agent, _house = build(SCENARIO if spec is None else spec, events=records.append)
    agent.run(COMMANDS if commands is None else commands)
    return [{k: v for k, v in r.items() if not k.startswith("_")} for r in records]


def test_the_delivery_robot_records_the_same_story_with_the_shadow_on_and_off(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    off = _delivery(False, monkeypatch)
    on = _delivery(True, monkeypatch)
    assert any(r["type"] == "decision" and r["stopped"] for r in off)
    assert on == off


@settings(max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    battery=st.floats(min_value=20.0, max_value=100.0),
    ring=st.floats(min_value=0.0, max_value=80.0),
    delay=st.floats(min_value=0.0, max_value=10.0),
    to=st.sampled_from(["bedroom", "office", "kitchen"]),
)
def test_a_delivery_interrupted_at_any_moment_records_the_same_with_the_shadow_on_and_off(
    monkeypatch: pytest.MonkeyPatch, battery: float, ring: float, delay: float, to: str,
) -> None:
    from examples.delivery.world import Courier, HouseSpec, Parcel

    spec = HouseSpec(
        battery=battery,
        parcels=(Parcel("parcel", room="kitchen", to=to),),
        couriers=(Courier(Parcel("letter", room="hall", to="bedroom"), at=ring),
                  Courier(Parcel("box", room="hall", to="kitchen"), after="Go(bedroom)",
                          delay=delay)),
    )
    commands = ("Deliver the parcel.", "Deliver the letter.", "Deliver the box.")
    assert _delivery(True, monkeypatch, spec, commands) == _delivery(
        False, monkeypatch, spec, commands)


# ---------------------------------------------------------------- a Foresight between events

def _foreseen_run(rules: list[str], ops: list[tuple[str, str]], on: bool,
                  monkeypatch: pytest.MonkeyPatch) -> tuple[list[str], Any]:
    """``ops`` run with every question prepared and a Foresight foreseeing after each op.

    Every reading of a question's keys a Foresight knows without reading is read and
    checked (``CHECK_READINGS``).
    """
    from sneps.acting import ahead as ahead_mod

    monkeypatch.setattr(shadow, "ENABLED", on)
    monkeypatch.setattr(ahead_mod, "CHECK_READINGS", True)
    r, seen = _watched(rules)
    foresight = ahead_mod.Foresight(r)
    for text in QUESTIONS:
        ahead_mod.prepare(r, [t(text)], [], set(), foresight)
    foresight.foresee()
    for kind, text in ops:
        p = t(text)
        if kind in ("tell", "rule"):
            r.tell(p)
        elif kind == "untell":
            r.untell(p)
        else:
            seen.append(f"= {text}: {r.ask(p)}")
        if kind == "rule":
            for q in QUESTIONS:
                ahead_mod.prepare(r, [t(q)], [], set(), foresight)
        foresight.foresee()
    _ended(r, seen)
    return seen, foresight


_step = st.one_of(
    st.tuples(st.just("tell"), st.sampled_from(LITERALS)),
    st.tuples(st.just("untell"), st.sampled_from(LITERALS)),
    st.tuples(st.just("ask"), st.sampled_from(QUESTIONS)),
    st.tuples(st.just("rule"), st.sampled_from(RULES)),
)


@settings(max_examples=100, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(rules=st.lists(st.sampled_from(RULES), min_size=1, max_size=6, unique=True),
       ops=st.lists(_step, min_size=1, max_size=40))
def test_random_knowledge_foreseen_between_events_is_seen_as_without_and_read_right(
    rules: list[str], ops: list[tuple[str, str]], monkeypatch: pytest.MonkeyPatch,
) -> None:
    off, _ = _foreseen_run(rules, ops, False, monkeypatch)
    on, _ = _foreseen_run(rules, ops, True, monkeypatch)
    assert on == off


def test_a_situation_come_back_to_by_the_same_changes_is_known_without_reading_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sneps.acting import ahead as ahead_mod

    r = _field([])
    foresight = ahead_mod.Foresight(r)
    q = t("Holds(p-higher(?a, ?b), NOW)")
    ahead_mod.prepare(r, [q], [], set(), foresight)
    foresight.foresee()
    reads: list[int] = []
    for _ in range(6):  # (field -> dock -> field ...)
        for gone, come in (("In(Z1)", "In(Z2)"), ("In(Z2)", "In(Z1)")):
            r.untell(t(gone))
            r.tell(t(come))
            foresight.foresee()
            reads.append(foresight.read)
    assert foresight.shadow.foreseen == 2  # (the field, then the dock: each once)
    assert reads[-1] == reads[3]  # (after two trips, each change is known, not read)
    drains = counting_drains(r)
    r.ask(q)
    assert drains[0] == 0


def test_a_question_whose_activation_fires_no_rule_is_not_foreseen() -> None:
    r = Reasoner()
    for text in ("all(z)(Zone(z) => Goal(Goto(z), In(z)))", "Zone(Z1)"):
        r.tell(t(text))
    q = t("Goal(say(hello), ?x)")  # (a rule concludes Goal, none a Goal of say)
    r.prepare(q)
    ahead = Shadow(r)
    assert ahead.keys_of(q) is None
    assert not ahead.foresee(q)
    goto = t("Goal(Goto(?z), ?x)")
    r.prepare(goto)
    assert ahead.keys_of(goto) is not None and ahead.foresee(goto)


def test_a_mission_whose_readings_are_all_read_and_checked_does_what_it_does_without(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sneps.acting import ahead as ahead_mod

    log_off, beliefs_off, _ = _mission(False, monkeypatch)
    monkeypatch.setattr(ahead_mod, "CHECK_READINGS", True)  # (each known reading checked)
    log_on, beliefs_on, foreseen = _mission(True, monkeypatch)
    assert foreseen > 5
    assert (beliefs_on, log_on) == (beliefs_off, log_off)


def test_the_trips_of_a_mission_are_known_without_reading_the_questions_keys(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sneps.acting import ahead as ahead_mod

    made: list[ahead_mod.Foresight] = []
    init = ahead_mod.Foresight.__init__

    def noted(self: ahead_mod.Foresight, r: Reasoner) -> None:
        init(self, r)
        made.append(self)

    monkeypatch.setattr(ahead_mod.Foresight, "__init__", noted)
    _mission(True, monkeypatch)
    foresight = made[-1]
    assert foresight._leads and foresight.read < 100  # (read on every trip: hundreds)
