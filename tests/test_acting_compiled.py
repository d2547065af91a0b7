"""The executive's compiled shortcuts change nothing it does or records (sneps.acting.compiled).

Each agent here is run twice, with the shortcuts off (``Executive(compiled=False)``, or
``SNEPS_COMPILED=0`` for a whole agent) and on, and the two runs' records compared: acts,
decisions, says, warnings, traces, percepts, beliefs, in the same order with the same times.
None of the agents is the UXO agent: a delivery robot with three kinds of interrupt, a lamp
robot whose preconditions fail and whose knowledge changes mid-plan, and loops and counts of
the executive alone.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sneps.acting import continuations
from sneps.acting.compiled import compiled_plans
from sneps.acting.executive import Executive
from sneps.inference import Reasoner
from sneps.snepslog import parse, parse_term
from sneps.terms import Term

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from examples.delivery import COMMANDS, SCENARIO, build  # noqa: E402
from examples.delivery.world import Courier, HouseSpec, Parcel  # noqa: E402


def _plain(records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The records as a log keeps them (no private ``_`` fields)."""
    return [{k: v for k, v in r.items() if not k.startswith("_")} for r in records]


def _delivery(monkeypatch: pytest.MonkeyPatch, compiled: bool, spec: HouseSpec,
              commands: tuple[str, ...]) -> list[dict[str, Any]]:
    monkeypatch.setenv("SNEPS_COMPILED", "1" if compiled else "0")
    records: list[dict[str, Any]] = []
    agent, _house = build(spec, events=records.append)
    assert agent.executive.compiled is compiled
    agent.run(commands)
    return _plain(records)


def test_the_switch_is_read_from_the_environment_and_is_on_by_default(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.delenv("SNEPS_COMPILED", raising=False)
    assert compiled_plans()
    monkeypatch.setenv("SNEPS_COMPILED", "0")
    assert not compiled_plans()
    assert not Executive(Reasoner()).compiled
    assert Executive(Reasoner(), compiled=True).compiled


def test_the_delivery_robot_records_the_same_story_with_compiled_plans_on_and_off(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    off = _delivery(monkeypatch, False, SCENARIO, COMMANDS)
    on = _delivery(monkeypatch, True, SCENARIO, COMMANDS)
    assert any(r["type"] == "decision" and r["stopped"] for r in off)  # it was interrupted
    assert on == off


@settings(max_examples=12, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    battery=st.floats(min_value=20.0, max_value=100.0),
    ring=st.floats(min_value=0.0, max_value=80.0),
    delay=st.floats(min_value=0.0, max_value=10.0),
    to=st.sampled_from(["bedroom", "office", "kitchen"]),
)
def test_a_delivery_interrupted_at_any_moment_records_the_same_with_compiled_plans_on_and_off(
    monkeypatch: pytest.MonkeyPatch, battery: float, ring: float, delay: float, to: str,
) -> None:
    spec = HouseSpec(
        battery=battery,
        parcels=(Parcel("parcel", room="kitchen", to=to),),
        couriers=(Courier(Parcel("letter", room="hall", to="bedroom"), at=ring),
                  Courier(Parcel("box", room="hall", to="kitchen"), after="Go(bedroom)",
                          delay=delay)),
    )
    commands = ("Deliver the parcel.", "Deliver the letter.", "Deliver the box.")
    assert _delivery(monkeypatch, True, spec, commands) == _delivery(
        monkeypatch, False, spec, commands)


def _lamp(monkeypatch: pytest.MonkeyPatch, compiled: bool) -> list[dict[str, Any]]:
    from test_sneps_agent import lamp

    monkeypatch.setenv("SNEPS_COMPILED", "1" if compiled else "0")
    agent, out, records = lamp()
    agent.tell_snepslog("Room(attic).")
    agent.perform("Light(attic)")  # the walk there fails: its precondition is not achieved
    agent.run_until_quiet()
    agent.tell("Light the kitchen.")
    agent.advance(2.0)
    # Knowledge changed mid-plan: the switch of the kitchen now needs the hall lit first.
    agent.tell_snepslog("Precondition(Switch-on(kitchen), Lit(hall)).")
    agent.advance(1.0)
    agent.tell("Stop.")
    agent.run_until_quiet()
    agent.tell("Light the kitchen.")
    agent.run_until_quiet()
    return _plain(records) + [{"transcript": out.getvalue()}]


def test_a_lamp_robot_whose_preconditions_fail_and_knowledge_changes_mid_plan_records_the_same(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    off = _lamp(monkeypatch, False)
    assert any(r.get("phase") == "fail" for r in off)
    assert _lamp(monkeypatch, True) == off


LOOPS = """
Counter(n0).
Succ(n0, n1). Succ(n1, n2). Succ(n2, n3). Succ(n3, n4). Succ(n4, n5).
all(x, y)(Succ(x, y) => ActPlan(count(x), snsequence(say(x), count(y)))).
ActPlan(count(n5), believe(Counted(n5))).
all(x, y)(Succ(x, y) => ActPlan(tick(x), snsequence(disbelieve(Counter(x)), believe(Counter(y))))).
ActPlan(tick(n5), disbelieve(Going)).
ActPlan(loop, cascade(say(round), snif({if(Going, loop)}))).
ActPlan(loop2, cascade(say(round), change, snif({if(Going, loop2)}))).
Going.
"""


def _executive(compiled: bool, act: str, mid: str | None = None) -> list[dict[str, Any]]:
    r = Reasoner()
    for c in parse(LOOPS):
        assert c.term is not None
        r.tell(c.term)
    records: list[dict[str, Any]] = []
    ex = Executive(r, emit=records.append, trace=True, compiled=compiled)
    if mid is not None:
        told = parse_term(mid)

        def change(t: Term, e: Executive) -> None:
            e.reasoner.tell(told)

        ex.attach("change", change)
    ex.perform(parse_term(act))
    return _plain(records) + [{"beliefs": sorted(map(str, r.kb.beliefs()))}]


@pytest.mark.parametrize("act", [
    "count(n0)",
    "snsequence(count(n2), count(n0))",
    "sniterate({if(Going, withsome(?x, Counter(?x), tick(?x)))})",
    "loop",
    "do-all({loop, count(n1)})",
    "snsequence(count(n0), loop, count(n3))",
])
def test_loops_and_counts_of_the_executive_record_the_same_with_compiled_plans_on_and_off(
    act: str,
) -> None:
    assert _executive(True, act) == _executive(False, act)


def test_a_loop_whose_plan_changes_as_it_runs_records_the_same_with_compiled_plans_on_and_off(
) -> None:
    act = "loop2"  # its second round has two plans to choose from
    mid = "ActPlan(loop2, cascade(say(other), disbelieve(Going)))"
    off = _executive(False, act, mid)
    assert _executive(True, act, mid) == off
    assert "ActPlan(loop2, cascade(say(other), disbelieve(Going)))" in off[-1]["beliefs"]


def test_counting_by_subgoals_looks_for_no_loop_when_no_plan_of_the_act_waits(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    walks: list[Term] = []
    walk = continuations.loop_frames

    def counted(k: Any, act: Term) -> Any:
        walks.append(act)
        return walk(k, act)

    monkeypatch.setattr("sneps.acting.performing.loop_frames", counted)
    _executive(True, "count(n0)")
    assert walks == []  # no count(ni) had its plan's continuation waiting
    _executive(False, "count(n0)")
    assert len(walks) == 6


def test_a_continuation_called_twice_turns_the_ledgers_proof_off() -> None:
    ledger = continuations.PlanLedger()
    act = parse_term("a")
    planned = continuations.Planned(lambda t: True, act, lambda ok: None, None, ledger)
    assert not ledger.none_waiting(act)
    planned(True)
    assert ledger.none_waiting(act)
    planned(True)
    assert not ledger.none_waiting(act)



# ---------------------------------------------------------------- compiled answers

FRAMES = """
all(r)(Room(r) => Goal(Go(r), In(r))).
all(r)(Open(r) => Precondition(Go(r), Unlocked(r))).
all(r)(Room(r) => GoalPlan(Unlocked(r), unlock(r))).
Room(a). Room(b).
ActPlan(tour, snsequence(say(start), Go(a), change, Go(b), Go(a))).
"""


class _Rooms:
    """A body with one act, Go(r): it ends at once in r (the agent hears In(r))."""

    def __init__(self) -> None:
        self.executive: Executive | None = None

    def modality_of(self, act: Term) -> str | None:
        return "legs" if str(act).startswith("Go(") else None

    def start(self, act: Term) -> None:
        assert self.executive is not None
        ex = self.executive
        room = parse_term(str(act)[3:-1])
        ex.perceive([parse_term(f"In({room})")],
                    [p for p in ex.kb.beliefs() if str(p).startswith("In(")], settle=False)
        ex.ended(act, "end")

    def stop(self, act: Term) -> None:
        pass


def _rooms(compiled: bool, told: str) -> tuple[list[dict[str, Any]], Executive]:
    r = Reasoner()
    for c in parse(FRAMES):
        assert c.term is not None
        r.tell(c.term)
    records: list[dict[str, Any]] = []
    body = _Rooms()
    ex = Executive(r, body, emit=records.append, trace=True, compiled=compiled)
    body.executive = ex

    def change(t: Term, e: Executive) -> None:
        for c in parse(told):
            assert c.term is not None
            e.reasoner.tell(c.term)

    ex.attach("unlock", lambda t, e: e.reasoner.tell(parse_term(f"Unlocked({t.args[0]})")))
    ex.attach("change", change)
    ex.perform(parse_term("tour"))
    return _plain(records) + [{"beliefs": sorted(map(str, r.kb.beliefs()))}], ex


@pytest.mark.parametrize("told", [
    "Open(b).",  # a precondition of Go(b) now derivable, from a belief of its closure
    "Open(a).",  # the same of Go(a), compiled already (it was performed before)
    "all(r)(Room(r) => Precondition(Go(r), Unlocked(r))).",  # a rule: everything forgotten
    "Goal(Go(b), Near(b)).",  # a second goal of Go(b), told
    "Room(c).",
])
def test_knowledge_told_mid_plan_is_heeded_by_the_compiled_answers_as_by_the_general_path(
    told: str,
) -> None:
    off, _ = _rooms(False, told)
    on, ex = _rooms(True, told)
    assert on == off
    assert ex._frames is not None and ex._frames.answers  # some answers were compiled


def test_a_precondition_made_derivable_mid_plan_is_achieved_first_with_compiled_plans() -> None:
    records, _ = _rooms(True, "Open(a).")
    acts = [r["act"] for r in records if r.get("type") == "act" and r.get("phase") == "start"]
    # Go(a) was compiled with no precondition; Open(a) came: the second Go(a) unlocks a first.
    assert acts == ["say(start)", "Go(a)", "change", "Go(b)", "unlock(a)", "Go(a)"]


def test_the_closure_of_a_frame_is_its_rules_literals_not_their_arguments() -> None:
    from sneps.acting.compiled import CompiledFrames

    r = Reasoner()
    for c in parse(FRAMES):
        assert c.term is not None
        r.tell(c.term)
    frames = CompiledFrames(r)
    assert frames._closure(("Goal", "2")) == {("Goal", "2"), ("Room", "1")}
    assert frames._closure(("Precondition", "2")) == {("Precondition", "2"), ("Open", "1")}
    key = ("Goal", parse_term("Go(a)"))
    frames.put(key, ("Goal", "2"), (parse_term("In(a)"),), frames.changes)
    frames.changed(parse_term("In(a)"))  # not in the closure: the answer stands
    assert frames.get(key) == (parse_term("In(a)"),)
    frames.changed(parse_term("Room(c)"))
    assert frames.get(key) is None
    since = frames.changes
    frames.changed(parse_term("In(b)"))
    frames.put(key, ("Goal", "2"), (), since)  # computed while a belief changed: not kept
    assert frames.get(key) is None


def _activations_before_the_first_interrupt(
    monkeypatch: pytest.MonkeyPatch, compiled: bool
) -> tuple[list[str], list[dict[str, Any]]]:
    """The goals activated afresh from the percept of the first interrupt to its decision."""
    from sneps import backward

    monkeypatch.setenv("SNEPS_COMPILED", "1" if compiled else "0")
    records: list[dict[str, Any]] = []
    activate = backward.Query.activate_goal

    def noted(self: backward.Query, pattern: Term) -> None:
        records.append({"type": "activated", "goal": str(pattern)})
        activate(self, pattern)

    monkeypatch.setattr(backward.Query, "activate_goal", noted)
    agent, _house = build(SCENARIO, events=records.append)
    agent.run(COMMANDS)
    stop = next(i for i, r in enumerate(records) if r["type"] == "decision" and r["stopped"])
    percept = max(i for i, r in enumerate(records[:stop]) if r["type"] == "percept")
    fresh = [r["goal"] for r in records[percept:stop] if r["type"] == "activated"]
    return fresh, _plain([r for r in records if r["type"] != "activated"])


def test_the_first_interrupt_of_the_delivery_robot_takes_up_no_question_afresh(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # Its questions (every precondition, the priorities...) were prepared ahead, between
    # events (sneps.acting.ahead); the general path takes them up then, for the first time.
    fresh_off, off = _activations_before_the_first_interrupt(monkeypatch, False)
    fresh_on, on = _activations_before_the_first_interrupt(monkeypatch, True)
    assert "Holds(p-higher(?a, ?b), NOW)" in fresh_off
    assert fresh_on == []
    assert on == off


def test_a_frame_no_rule_can_conclude_of_such_an_act_is_not_asked_with_compiled_plans(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from conftest import tell_all

    for compiled in (False, True):
        r = tell_all("all(z)(Near(z) => Precondition(Search, In(z))).\nNear(a).\n"
                     "Precondition(Talk(you), Awake).\n")
        ex = Executive(r, compiled=compiled)
        asked: list[str] = []
        ask = r.ask

        def noted(p: Term, infer: bool = True, ask: Any = ask, asked: list[str] = asked) -> Any:
            asked.append(str(p))
            return ask(p, infer)

        monkeypatch.setattr(r, "ask", noted)
        # The rule concludes preconditions of Search only: none of Wave(me), ever.
        assert ex._about("Precondition", parse_term("Wave(me)")) == []
        assert ex._about("Precondition", parse_term("Talk(you)")) == [parse_term("Awake")]
        assert ex._about("Precondition", parse_term("Search")) == [parse_term("In(a)")]
        general = ["Precondition(Wave(me), ?x)", "Precondition(Talk(you), ?x)",
                   "Precondition(Search, ?x)"]
        assert asked == (general[1:] if compiled else general)


def test_a_proposition_asked_again_while_reacting_is_answered_by_its_compiled_answer(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from conftest import calls_of, tell_all

    seen = {}
    for compiled in (False, True):
        r = tell_all("all(z)(In(z) => At(z)).\nIn(a).\n")
        ex = Executive(r, compiled=compiled)
        holds, stands = calls_of(monkeypatch, r, "holds"), calls_of(monkeypatch, r, "stands")
        ex._draining = True  # (as while it reacts to an event: no ifdo hears a question then)
        answers = [ex._holds(parse_term("At(b)")) for _ in range(3)]
        counts = (len(holds), len(stands))
        r.tell(parse_term("In(b)"))  # what At(b) rests on changed: asked again
        answers.append(ex._holds(parse_term("At(b)")))
        assert answers == [False, False, False, True]
        seen[compiled] = counts
    assert seen == {False: (1, 2), True: (1, 1)}


def test_an_acts_goal_asked_again_between_reactions_is_answered_compiled_unless_an_ifdo_hears(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from conftest import calls_of, tell_all

    seen = {}
    for compiled, ifdo in ((False, False), (True, False), (True, True)):
        r = tell_all("all(z)(Room(z) => Goal(go(z), In(z))).\nRoom(a).\n")
        ex = Executive(r, compiled=compiled)
        if ifdo:  # (an ifdo about other goals: it must hear of every question about goals)
            r.tell(parse_term("ifdo(Goal(go(b), ?x), say(wondered))"))
        stands, asks = calls_of(monkeypatch, r, "stands"), calls_of(monkeypatch, r, "ask")
        ex._draining = True  # asked twice while reacting: compiled (when on)
        goals = [ex.goal_of(parse_term("go(a)")) for _ in range(2)]
        ex._draining = False  # then as the body reports an act's end
        before = len(stands) + len(asks)
        goals += [ex.goal_of(parse_term("go(a)")) for _ in range(2)]
        assert [str(g) for g in goals] == ["In(a)"] * 4
        seen[(compiled, ifdo)] = len(stands) + len(asks) - before
    assert seen == {(False, False): 2, (True, False): 0, (True, True): 2}


def test_an_atom_no_rule_concludes_is_held_from_the_knowledge_base_without_a_question(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from conftest import calls_of, tell_all

    seen = {}
    for compiled, ifdo in ((False, False), (True, False), (True, True)):
        r = tell_all("all(z)(In(z) => At(z)).\nIn({a, b}).\nFacing(c).\n")
        ex = Executive(r, compiled=compiled)
        if ifdo:  # (an ifdo about facing: it must hear of the question)
            r.tell(parse_term("ifdo(Facing(d), say(wondered))"))
        asks = calls_of(monkeypatch, r, "ask")
        held = [ex._holds(parse_term(p)) for p in ("Facing(c)", "Facing(d)", "In(a)", "In(e)")]
        assert held == [True, False, True, False]  # (In(a): a member of a believed set)
        assert ex._holds(parse_term("At(b)"))  # a rule concludes At: asked
        seen[(compiled, ifdo)] = [str(q[0]) for q in asks]  # type: ignore[index]
    assert seen == {
        (False, False): ["Facing(d)", "In(a)", "In(e)", "At(b)"],
        (True, False): ["At(b)"],
        (True, True): ["Facing(d)", "At(b)"],
    }


def test_a_question_of_acts_asked_again_while_reacting_is_answered_by_its_compiled_answer(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from conftest import calls_of, tell_all

    seen = {}
    for compiled in (False, True):
        r = tell_all("all(a)(Tired(a) => Holds(abandon(a), NOW)).\nTired(run).\nAwake(me).\n")
        ex = Executive(r, compiled=compiled)
        stands = calls_of(monkeypatch, r, "stands")
        ex._draining = True
        q = parse_term("Holds(abandon(?a), NOW)")
        answers = [ex._ask(q) for _ in range(3)]
        r.tell(parse_term("Awake(you)"))  # a belief the question does not rest on
        answers.append(ex._ask(q))
        counts = len(stands)
        r.tell(parse_term("Tired(walk)"))  # one it rests on: asked again
        answers.append(ex._ask(q))
        assert [sorted(map(str, a)) for a in answers] == [["Holds(abandon(run), NOW)"]] * 4 + [
            ["Holds(abandon(run), NOW)", "Holds(abandon(walk), NOW)"]]
        seen[compiled] = counts
    assert seen == {False: 2, True: 1}


# ---------------------------------------------------------------- steps chosen for a precondition

DESKS = """
all(z)({Desk(z), In(z)} &=> At(desk)).
all(z)(Nearest(z) => GoalPlan(At(desk), cascade(move-desk, Go(z)))).
Precondition(work, At(desk)).
Desk(a). Desk(b). Nearest(a). Room(c). In(c).
ActPlan(job, snsequence(say(start), work, say(done))).
"""


def _desks(compiled: bool) -> list[dict[str, Any]]:
    """The desk moves as the agent sets out for it: the step chosen to get there is stale."""
    from conftest import tell_all

    r = tell_all(DESKS)
    records: list[dict[str, Any]] = []
    body = _Rooms()
    ex = Executive(r, body, emit=records.append, trace=True, compiled=compiled)
    body.executive = ex

    def move(t: Term, e: Executive) -> None:
        if e.kb.believes(parse_term("Nearest(a)")):
            e.reasoner.untell(parse_term("Nearest(a)"))
            e.reasoner.tell(parse_term("Nearest(b)"))

    ex.attach("move-desk", move)
    ex.attach("work", lambda t, e: None)
    ex.perform(parse_term("job"))
    return _plain(records) + [{"beliefs": sorted(map(str, r.kb.beliefs()))}]


def test_a_step_for_a_precondition_made_stale_mid_way_is_skipped_the_same_compiled_or_not(
) -> None:
    off = _desks(False)
    assert any(str(r.get("text", "")).startswith("skipping cascade(Go(a))") for r in off)
    assert _desks(True) == off


def test_a_step_for_a_precondition_checked_again_asks_nothing_until_its_knowledge_changes(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from sneps.acting.provenance import How, Reason

    from conftest import calls_of, tell_all

    seen = {}
    for compiled in (False, True):
        r = tell_all(DESKS)
        ex = Executive(r, compiled=compiled)
        step, act = parse_term("cascade(move-desk, Go(a))"), parse_term("work")
        ex.prov.set_purpose(step, Reason(How.PRECONDITION, act))
        ex.prov.chosen_steps[step] = None
        stale = [ex._stale_step(step)]  # (it derives At's and GoalPlan's answers first)
        abouts = calls_of(monkeypatch, ex, "_about")
        stale += [ex._stale_step(step) for _ in range(3)]
        r.tell(parse_term("Awake(me)"))  # nothing the check rests on
        stale.append(ex._stale_step(step))
        counts = len(abouts)
        r.untell(parse_term("Nearest(a)"))  # what the plan of At(desk) rests on
        r.tell(parse_term("Nearest(b)"))
        stale.append(ex._stale_step(step))
        assert stale == [False] * 5 + [True]
        seen[compiled] = counts
    assert seen == {False: 8, True: 2}  # (Precondition(work, ?x), GoalPlan(At(desk), ?x))
