"""Fuzzing ``sneps run``: exit 0, or 2 with a located message, never a traceback.

The ``ci`` profile of ``tests/fuzz``; ``python -m tests.fuzz`` runs the long one. Generated and
mutated SNePSLOG exits 0, or 2 with a located message, never an internal error or a traceback, in
bounded time and memory.
"""

from __future__ import annotations

from fuzz.suite import PROPERTIES


def test_sneps_run_of_a_well_formed_script_exits_0_or_2_with_a_located_message() -> None:
    PROPERTIES["sneps-scripts"].test()()


def test_sneps_run_of_any_script_the_grammar_allows_exits_0_or_2_with_a_located_message() -> None:
    PROPERTIES["sneps-grammar"].test()()


def test_sneps_run_of_a_mutated_script_exits_0_or_2_with_a_located_message() -> None:
    PROPERTIES["sneps-mutated"].test()()


def test_sneps_run_stays_within_its_time_and_memory_in_a_child_process() -> None:
    PROPERTIES["sneps-bounded"].test()()
