"""An act performed without end in one instant is given up.

A loop that changes nothing is given up as it comes round again; one whose rounds change
beliefs, at the bound on the acts of one instant. A loop that acts runs in constant memory.
"""

from __future__ import annotations

import time
import tracemalloc
from typing import Any

import pytest

from sneps.acting.executive import MAX_STEPS, Executive
from sneps.inference import Reasoner
from sneps.session import Record, Session
from sneps.snepslog import parse, parse_term


def _executive(text: str, **options: Any) -> tuple[Executive, list[dict[str, Any]]]:
    reasoner = Reasoner()
    for c in parse(text):
        assert c.term is not None
        reasoner.tell(c.term)
    records: list[dict[str, Any]] = []
    ex = Executive(
        reasoner, emit=lambda r: records.append(r) if r["type"] == "warning" else None, **options
    )
    return ex, records


def _peak(text: str, max_steps: int) -> tuple[int, list[str]]:
    ex, records = _executive(text, max_steps=max_steps)
    tracemalloc.start()
    try:
        ex.perform(parse_term("A"))
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    return peak, [r["message"] for r in records if r["type"] == "warning"]


@pytest.mark.timeout(60)
def test_a_plan_that_performs_itself_without_acting_is_given_up_with_a_warning_and_the_script_goes_on() -> None:  # noqa: E501 - the test name is its sentence
    records: list[Record] = []
    session = Session(records.append)
    started = time.process_time()
    session.run_text(
        'ActPlan(A, snsequence(A, A)).\nperform A\nperform say("after")\n', "loop.snepslog"
    )
    assert time.process_time() - started < 30  # it used to run until the machine killed it
    warnings = [r for r in records if r.type == "warning"]
    assert len(warnings) == 1 and warnings[0].line == 2
    assert (warnings[0].message or "").startswith("gave up A: its plan performs it again")
    assert [r.text for r in records if r.type == "say"] == ["after"]


TOGGLE = "snif(if(On, disbelieve(On)), else(believe(On)))"
"""An act that changes a belief each time: a loop doing it makes progress of a kind."""


# Slow: the plan runs until the bound of acts in one instant (MAX_STEPS of them).
@pytest.mark.slow
@pytest.mark.timeout(60)
def test_a_plan_that_performs_itself_changing_beliefs_is_given_up_at_the_bound() -> None:
    records: list[Record] = []
    session = Session(records.append)
    session.run_text(f"ActPlan(A, snsequence({TOGGLE}, A, A)).\nperform A\n", "loop.snepslog")
    warnings = [r.message or "" for r in records if r.type == "warning"]
    assert len(warnings) == 1 and f"{MAX_STEPS} acts were performed in one instant" in warnings[0]


def test_a_recursing_plan_is_stopped_within_the_bound_in_bounded_memory() -> None:
    peak, warnings = _peak(f"ActPlan(A, snsequence({TOGGLE}, A, A)).", max_steps=5_000)
    assert len(warnings) == 1 and "5000 acts were performed in one instant" in warnings[0]
    assert peak < 20_000_000


def test_the_bound_on_acts_in_one_instant_is_counted_afresh_at_every_event() -> None:
    ex, records = _executive("ActPlan(Count, snsequence(say(tick), say(tock))).", max_steps=5)
    for _ in range(5):
        ex.perform(parse_term("Count"))  # five acts each time: never over the bound
    assert not [r for r in records if r["type"] == "warning"]


# Slow: 2,000 then 20,000 acts of a loop, traced by tracemalloc, to see its memory flat.
@pytest.mark.slow
def test_a_loop_that_acts_runs_in_constant_memory() -> None:
    loop = f"ActPlan(A, snsequence(say(x), {TOGGLE}, A))."
    small, warnings_small = _peak(loop, max_steps=2_000)
    large, warnings_large = _peak(loop, max_steps=20_000)
    assert len(warnings_small) == len(warnings_large) == 1
    # 4,500 more rounds of the loop: it used to cost 1.2 KB a round (5 MB here).
    assert large - small < 100_000, (small, large)


def test_a_loop_written_with_cascade_runs_in_constant_memory() -> None:
    loop = "ActPlan(A, cascade(believe(P), disbelieve(P), A))."
    small, warnings_small = _peak(loop, max_steps=2_000)
    large, warnings_large = _peak(loop, max_steps=20_000)
    assert len(warnings_small) == len(warnings_large) == 1
    # 6,000 more rounds: each used to keep its cascade's continuations (about 270 bytes).
    assert large - small < 100_000, (small, large)


def test_a_loop_through_two_acts_written_with_cascade_runs_in_constant_memory() -> None:
    loop = ("ActPlan(A, cascade(believe(P), B)).\n"
            "ActPlan(B, cascade(disbelieve(P), say(x), A)).")
    small, warnings_small = _peak(loop, max_steps=2_000)
    large, warnings_large = _peak(loop, max_steps=20_000)
    assert len(warnings_small) == len(warnings_large) == 1
    assert large - small < 100_000, (small, large)

