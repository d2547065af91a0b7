"""The public API: every name ``sneps`` lists is importable from it, documented and typed."""

from __future__ import annotations

import inspect
import subprocess
import sys

import pytest

import sneps


@pytest.mark.parametrize("name", sneps.__all__)
def test_every_public_name_is_importable_from_sneps_and_documented(name: str) -> None:
    value = getattr(sneps, name)
    assert inspect.getdoc(value), f"sneps.{name} has no docstring"


def test_the_public_names_are_the_objects_of_the_modules_that_define_them() -> None:
    from sneps.acting.executive import Executive
    from sneps.agent import Agent
    from sneps.inference import Reasoner

    assert sneps.Executive is Executive and sneps.Agent is Agent and sneps.Reasoner is Reasoner


def test_an_unknown_name_is_an_attribute_error() -> None:
    with pytest.raises(AttributeError, match="no attribute 'Nothing'"):
        _ = sneps.Nothing  # type: ignore[attr-defined]


def test_importing_sneps_loads_no_parser_nor_executive_until_a_name_is_used() -> None:
    code = ("import sys, sneps; "
            "print(any(m in sys.modules for m in ('lark', 'sneps.acting.executive', 'simpy')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("module", ["sneps.walks", "sneps.terms", "sneps.inference",
                                    "sneps.acting.executive", "sneps.english", "sneps.agent",
                                    "sneps.knowledge", "sneps.records"])
def test_each_module_can_be_imported_first_in_a_fresh_process(module: str) -> None:
    subprocess.run([sys.executable, "-c", f"import {module}"], check=True)


def test_the_agent_modules_names_stay_importable_from_sneps_agent_after_the_split() -> None:
    import sneps.agent
    import sneps.knowledge
    import sneps.records

    for name in sneps.agent.__all__:
        assert hasattr(sneps.agent, name), name
    assert sneps.agent.load_knowledge is sneps.knowledge.load_knowledge
    assert sneps.agent.JsonLines is sneps.records.JsonLines
    assert sneps.agent.transcript is sneps.records.transcript
