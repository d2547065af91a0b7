"""Beyond the paper: the open problems of its Section 6, each shown by a shipped scenario."""

from __future__ import annotations

import random
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mission_helpers import run
from sneps.acting.executive import MAX_RETRIES
from sneps.acting.scripted import ActScript
from sneps.english import Tell, understand
from sneps.snepslog import parse_term
from uxo.mission import load_lexicon
from uxo.world import builtin_scenario
from uxo.world.geometry import Rect
from uxo.world.scenario import Fault, ObjectSpec, RobotSpec, Scenario, Zone

from acting_helpers import Agent

Events = list[dict[str, Any]]


def acts(events: Events, phase: str | None = None) -> list[tuple[float, str, str]]:
    """The body's acts (those with a modality): (time, act, phase)."""
    return [(e["t"], e["act"], e["phase"]) for e in events
            if e["type"] == "act" and "modality" in e and (phase is None or e["phase"] == phase)]


def no_act_twice_at_once(events: Events) -> None:
    """Each act runs once at a time, and each modality runs one act at a time."""
    running: dict[str, str] = {}  # modality -> act
    for e in events:
        if e["type"] != "act" or "modality" not in e:
            continue
        m, a = e["modality"], e["act"]
        if e["phase"] == "start":
            assert m not in running, f"{a} started while {running.get(m)} runs on {m}"
            running[m] = a
        elif running.get(m) == a:
            del running[m]


# ------------------------------------------------------------------ 1. abort instead of resume


def test_a_motor_fault_makes_the_agent_abandon_its_task_and_put_the_uxo_down_safely() -> None:
    text, events = run("motor-fault")
    aborted = acts(events, "abort")
    assert [a for _, a, _ in aborted] == ["Goto(Z4)"]
    t_abort = aborted[0][0]
    # Nothing of the task resumes: after the abort, only what a disabled robot does.
    later = [a for t, a, p in acts(events, "start") if t >= t_abort]
    assert later == ["Put-down"]
    assert "I gave up going to Z4." in text
    i = text.index("A motor needs service.")  # what it sensed, said once
    assert text[i + 1] == "I am giving up what I was doing."
    assert not [line for line in text if "could not go to Z4" in line]  # it gave that up
    assert "I put the UXO down where I am; it is safe there." in text
    beliefs = {e["prop"] for e in events if e["type"] == "belief" and e["op"] == "assert"}
    assert "Aborted(Goto(Z4))" in beliefs
    end = events[-1]
    assert end["status"] == "aborted" and end["uxo"]["held"] == 0


def test_which_interruptions_mean_abort_can_be_told_in_english() -> None:
    said = understand("If a motor needs service, abort what you are doing.", load_lexicon())
    assert isinstance(said, Tell)
    assert said.terms == (parse_term("Motor-fault => Holds(abandon(everything), NOW)"),)


# ------------------------------------------------------------------ 2. resume at the right level


def test_after_recharging_it_searches_again_instead_of_picking_up_that_uxo() -> None:
    _text, events = run("resume-pick-up")
    aborted = [e for e in events if e["type"] == "act" and e["phase"] == "abort"]
    assert [e["act"] for e in aborted] == ["Pick-up"]
    # Resumed at the whole cycle: as written, or with Search's precondition steps expanded
    # into it (when the cycle was started by a decision rather than performed at once).
    assert aborted[0]["reason"] in (
        "resumed at cascade(Search, Pick-up, Drop)",
        "resumed at cascade(cascade(cascade(Turn-to(Z1), Goto(Z1)), Search), Pick-up, Drop)",
    )
    starts = [a for _, a, _ in acts(events, "start")]
    recharge = starts.index("Recharge-battery")
    assert starts[recharge + 1: recharge + 4] == ["Turn-to(Z1)", "Goto(Z1)", "Search"]
    assert "Pick-up" not in starts[:recharge]  # it never tried to pick up from afar
    assert events[-1]["uxo"]["in_dropoff"] == 2


def test_the_same_holds_for_placing_a_charge() -> None:
    _, events = run("resume-place-charge")
    aborted = [e for e in events if e["type"] == "act" and e["phase"] == "abort"]
    assert [e["act"] for e in aborted] == ["Place-charge"]
    starts = [a for _, a, _ in acts(events, "start")]
    recharge = starts.index("Recharge-battery")
    assert "Place-charge" not in starts[:recharge]
    assert "Search" in starts[recharge:] and "Place-charge" in starts[recharge:]
    assert events[-1]["uxo"]["destroyed"] == 1


# ------------------------------------------------------------------ 3. real concurrency


def test_two_charges_armed_at_once_explode_while_the_robot_travels_and_it_talks_while_going() -> None:  # noqa: E501 - the test name is its sentence
    _, events = run("concurrency")
    armed, most = 0, 0
    for e in events:
        if e["type"] == "percept" and e["percept"] == "charge-placed" and e["prop"] == "Armed":
            armed += 1
            most = max(most, armed)
        elif e["type"] == "percept" and e["percept"] == "explosion" and e["prop"] == "Explosion":
            armed -= 1
    assert most >= 2
    # An explosion (its BANG!s) while a locomotion act is under way.
    moving = False
    bang_while_moving = False
    for e in events:
        if e["type"] == "act" and e.get("modality") == "locomotion":
            moving = e["phase"] == "start"
        if e["type"] == "world" and e["text"] == "BANG!" and moving:
            bang_while_moving = True
    assert bang_while_moving
    # Talking and moving at the same time, on two modalities.
    spans: dict[str, list[tuple[float, float]]] = {}
    open_: dict[str, float] = {}
    for t, a, p in acts(events):
        if p == "start":
            open_[a] = t
        elif a in open_:
            spans.setdefault(a.split("(")[0], []).append((open_.pop(a), t))
    talk = spans["Talk-to"]
    loco = [s for k in ("Goto", "Hide", "Search", "Turn-to") for s in spans.get(k, [])]
    assert any(max(a0, b0) < min(a1, b1) for a0, a1 in talk for b0, b1 in loco)
    no_act_twice_at_once(events)
    assert events[-1]["uxo"]["destroyed"] == 3


# ------------------------------------------------------------------ 4. more kinds of interrupt


def test_an_obstacle_is_gone_round_and_the_task_goes_on() -> None:
    text, events = run("obstacle")
    goto4 = [(p) for _, a, p in acts(events) if a == "Goto(Z4)"]
    assert goto4[:4] == ["start", "fail", "start", "end"]
    assert "Something blocks my way: I am going round it." in text
    assert events[-1]["uxo"]["in_dropoff"] == 2


def test_an_urgent_command_interrupts_the_task_which_resumes_after() -> None:
    text, events = run("user-command")
    i = text.index(": Go to Z3 now.")
    assert text[i + 1] == "I am going to Z3."
    phases = [(a, p) for t, a, p in acts(events) if t >= 100.0]
    assert phases[0] == ("Goto(Z4)", "stop")
    assert phases.index(("Goto(Z3)", "end")) < phases.index(("Goto(Z4)", "start"))
    assert events[-1]["uxo"]["in_dropoff"] == 2


def test_stop_gives_up_everything_at_once() -> None:
    text, events = run("stop")
    assert text[text.index(": Stop.") + 1] == "I stopped."
    after = [(a, p) for t, a, p in acts(events) if t >= 100.0]
    assert after and all(p == "abort" for _, p in after)
    assert events[-1]["status"] == "aborted"


def test_recharging_the_battery_on_command_is_prioritized_by_what_the_agent_knows() -> None:
    sc = builtin_scenario("appendix-a-gather")
    from dataclasses import replace

    sc = replace(sc, faults=(), commands=("Clear the field.", "@60 Recharge the battery."))
    _, events = run(sc)
    # Recharging is more important than searching (agent.snepslog): the search is stopped.
    phases = [(a, p) for t, a, p in acts(events) if t >= 60.0]
    assert phases[0] == ("Search", "stop")
    assert ("Recharge-battery", "end") in phases


def test_a_dud_charge_is_waited_for_then_approached_again() -> None:
    text, events = run("dud-charge")
    assert "**The charge did not go off.**" in text
    i = text.index("The charge did not go off.")  # the agent's report of what it sensed
    assert text[i + 1] == "I am waiting before I go back to the UXO."  # and not said twice
    assert text.count("The charge did not go off.") == 1
    assert [a for _, a, _ in acts(events, "end")].count("Place-charge") == 2
    assert events[-1]["uxo"]["destroyed"] == 1


def test_a_false_battery_low_reading_is_corrected_by_the_next_and_recharging_is_given_up() -> None:
    text, events = run("false-battery-low")
    assert "The battery is not low after all." in text
    assert "Recharge-battery" not in [a for _, a, _ in acts(events, "start")]
    assert acts(events, "abort")
    assert events[-1]["status"] == "done" and events[-1]["uxo"]["in_dropoff"] == 2


# ------------------------------------------------------------------ a scenario no one here wrote


@st.composite
def scenarios(draw: Any) -> Scenario:
    """A new map (zones in random places and sizes), a dozen objects, random faults."""
    rng = random.Random(draw(st.integers(0, 10**6)))
    w = rng.uniform(150.0, 300.0)
    h = rng.uniform(150.0, 350.0)
    field = Rect(0.0, 5.0, w, 5.0 + h)
    cuts = [rng.uniform(0.2, 0.4) * w, rng.uniform(0.6, 0.8) * w]  # three strips, none thin
    strips = [(0.0, cuts[0]), (cuts[0], cuts[1]), (cuts[1], w)]
    roles = ["drop-off", "recharge", "parking"]
    rng.shuffle(roles)
    names = rng.sample(["A", "B", "C", "Depot", "Dock", "Rest", "Q7"], 4)
    zones = [Zone(names[0], "field", field)] + [
        Zone(names[i + 1], role, Rect(x0 + 1.0, -30.0, x1 - 1.0, -2.0))
        for i, (role, (x0, x1)) in enumerate(zip(roles, strips, strict=True))
    ]
    objects = [
        ObjectSpec("uxo" if i < 4 or rng.random() < 0.4 else "clutter",
                   (round(rng.uniform(2.0, w - 2.0), 3), round(rng.uniform(7.0, 3.0 + h), 3)))
        for i in range(12)
    ]
    # At most three obstacles: a trip blocked four times running is given up (MAX_RETRIES),
    # and the field is then not cleared, rightly (four obstacles can all fall on one trip,
    # its retries being starts of Goto too).
    kinds = draw(
        st.lists(
            st.sampled_from(["battery-low", "obstacle", "false-battery-low"]), max_size=4
        ).filter(lambda ks: ks.count("obstacle") <= MAX_RETRIES)
    )
    acts_ = ["Goto", "Search", "Pick-up", "Drop", "Turn-to"]
    faults = []
    for kind in kinds:
        on = f"{rng.choice(['start', 'end'])}:{rng.choice(acts_)}"
        if kind == "obstacle":
            on = "start:Goto"
        faults.append(
            Fault(kind, on=on, nth=rng.randint(1, 4), after=5.0 if kind == "obstacle" else 0.0)
        )
    start = zones[roles.index("parking") + 1].area.nearest((w / 2, -16.0))
    robot = RobotSpec(start=start, speed=2.0, turn_rate=180.0, battery=100.0, battery_low=40.0,
                      drain_per_metre=0.04, drain_per_second=0.01, recharge_rate=5.0, talk_time=5.0)
    return Scenario("generated", robot, tuple(zones), tuple(objects), tuple(faults),
                    seed=draw(st.integers(0, 1000)), commands=("Clear the field.",))


# Slow: 12 whole missions on random maps with random faults.
@pytest.mark.slow
@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenarios())
def test_an_unseen_scenario_with_random_faults_still_ends_with_every_uxo_disposed_of(
    sc: Scenario,
) -> None:
    _, events = run(sc)
    end = events[-1]
    assert end["type"] == "end" and end["status"] == "done", end
    uxo = end["uxo"]
    assert uxo["in_dropoff"] + uxo["destroyed"] == uxo["total"], end
    assert not end["battery_dead"]
    assert end["battery_min"] > 0
    no_act_twice_at_once(events)


def test_an_interruption_told_in_english_to_mean_abort_makes_the_agent_give_up() -> None:
    from dataclasses import replace

    sc = replace(builtin_scenario("appendix-a-gather"),
                 commands=("If the battery is low, abort what you are doing.", "Clear the field."))
    text, events = run(sc)
    assert text[1] == "I understand."
    low = text.index("I am in Z4 and the battery is low.")
    assert "I dropped the UXO." not in text[low:]  # the drop, part of the task, is given up
    aborted = [e["act"] for e in events if e["type"] == "act" and e["phase"] == "abort"]
    assert any("Drop" in a for a in aborted), aborted
    # The recharge is the agent's own reaction, not part of the task: it is not given up
    # (the low battery is real, so its second reading does not say otherwise).
    assert not any("Recharge" in a for a in aborted), aborted
    assert "I recharged the battery." in text[low:]
    assert events[-1]["status"] == "aborted"


def test_an_act_that_comes_up_while_its_abandon_holds_is_given_up_not_performed() -> None:
    agent = Agent(
        "Low => Holds(abandon(Search), NOW).",
        {"Drop": ActScript("manipulation", 3), "Search": ActScript("locomotion", 10)},
    )
    agent.perform("cascade(Drop, Search)")
    agent.body.at(1, ["Low"])  # while dropping: nothing to give up yet
    agent.run()
    assert agent.acts("start", "end") == [("start", "Drop"), ("end", "Drop")]
    phases = [(r["phase"], r["act"]) for r in agent.records if r["type"] == "act"]
    assert ("abort", "Search") in phases
    assert agent.reasoner.holds(parse_term("Aborted(Search)"))
