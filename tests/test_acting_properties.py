"""Property tests of the executive on random act sets, priorities and arrival times."""

from __future__ import annotations

from typing import Any

import simpy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sneps.acting.executive import Executive
from sneps.acting.scripted import ActScript, ScriptedBody
from sneps.inference import Reasoner
from sneps.terms import app, sym, tset

MODALITIES = ["locomotion", "manipulation", "speech"]


@st.composite
def situations(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(2, 6))
    names = [f"A{i}" for i in range(n)]
    acts = {
        name: ActScript(draw(st.sampled_from(MODALITIES)), draw(st.integers(1, 6)))
        for name in names
    }
    order = draw(st.permutations(names))
    rank = {name: i for i, name in enumerate(order)}
    pairs = draw(
        st.sets(st.tuples(st.sampled_from(names), st.sampled_from(names)).filter(
            lambda p: rank[p[0]] < rank[p[1]]), max_size=10)
    )
    arrivals = {name: draw(st.integers(0, 12)) for name in names}
    together = draw(st.booleans())
    return {"acts": acts, "pairs": pairs, "arrivals": arrivals, "together": together}


def run(situation: dict[str, Any]) -> tuple[list[tuple[float, str, str]], list[dict[str, Any]]]:
    env = simpy.Environment()
    body = ScriptedBody(env, situation["acts"])
    reasoner = Reasoner()
    for a, b in situation["pairs"]:
        reasoner.tell(app("Holds", app("p-higher", sym(a), sym(b)), sym("NOW")))
    records: list[dict[str, Any]] = []
    ex = Executive(reasoner, body, emit=records.append, seed=1)
    body.executive = ex
    if situation["together"]:
        ex.perform(app("p-do-all", tset(sym(n) for n in situation["acts"])))
    else:
        for name, t in situation["arrivals"].items():
            def arrive(name: str = name, t: float = t) -> Any:
                yield env.timeout(t)
                ex.perform(sym(name))
            env.process(arrive())
    env.run(until=10_000)
    assert ex.idle()
    return body.log, records


def intervals(log: list[tuple[float, str, str]]) -> list[tuple[str, float, float]]:
    open_: dict[str, float] = {}
    out = []
    for t, phase, act in log:
        if phase == "start":
            assert act not in open_, f"{act} started twice at once"
            open_[act] = t
        elif phase in ("end", "stop", "fail"):
            out.append((act, open_.pop(act), t))
    assert not open_
    return out


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(situations())
def test_every_act_is_performed_or_stopped_and_resumed_and_none_runs_twice_at_once(
    situation: dict[str, Any],
) -> None:
    log, _ = run(situation)
    ends = [a for _, p, a in log if p == "end"]
    assert sorted(ends) == sorted(situation["acts"])
    intervals(log)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(situations())
def test_each_modality_runs_one_act_at_a_time(situation: dict[str, Any]) -> None:
    log, _ = run(situation)
    spans = intervals(log)
    for i, (a, s1, e1) in enumerate(spans):
        for b, s2, e2 in spans[i + 1:]:
            if situation["acts"][a].modality == situation["acts"][b].modality:
                assert max(s1, s2) >= min(e1, e2), (a, b, spans)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(situations())
def test_a_higher_act_never_runs_beside_a_lower_one(situation: dict[str, Any]) -> None:
    log, _ = run(situation)
    spans = intervals(log)
    higher = situation["pairs"]
    for a, s1, e1 in spans:
        for b, s2, e2 in spans:
            if (a, b) in higher:
                assert max(s1, s2) >= min(e1, e2), (a, b, spans)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(situations())
def test_the_same_situation_and_seed_give_the_same_run(situation: dict[str, Any]) -> None:
    assert run(situation) == run(situation)
