"""Fuzzing ``uxo run``: the event log's invariants, and no internal error.

The ``ci`` profile of ``tests/fuzz``; ``python -m tests.fuzz`` runs the long one. Generated
scenarios run and keep the event log's invariants (JSON Lines, one ``end`` record and it is last,
time never goes back, every UXO accounted for, the same log on a replay); mutated scenarios, English
and knowledge exit 0 or 2 with a located message, never an internal error or a traceback, in bounded
time and memory.
"""

from __future__ import annotations

import pytest

from fuzz.suite import PROPERTIES


# Slow: whole missions on generated scenarios, each replayed to compare its log.
@pytest.mark.slow
def test_uxo_run_of_a_scenario_the_schema_allows_runs_and_keeps_its_event_log() -> None:
    PROPERTIES["uxo-scenarios"].test()()


def test_uxo_run_of_a_mutated_scenario_exits_0_or_2_with_a_located_message() -> None:
    PROPERTIES["uxo-mutated"].test()()


def test_uxo_run_of_english_and_odd_text_keeps_its_log_and_prints_no_raw_control_character() -> None:  # noqa: E501 - the test name is its sentence
    PROPERTIES["uxo-english"].test()()


def test_uxo_run_with_generated_knowledge_exits_0_or_2_with_a_located_message() -> None:
    PROPERTIES["uxo-kb"].test()()


# Slow: each example is a uxo process of its own, under its time and memory limits.
@pytest.mark.slow
def test_uxo_run_stays_within_its_time_and_memory_in_a_child_process() -> None:
    PROPERTIES["uxo-bounded"].test()()
