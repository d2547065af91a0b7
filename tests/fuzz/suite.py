"""The fuzz properties, each a strategy and a check.

They are run by pytest (``tests/test_fuzz_*.py``, the ``ci`` profile) and by ``python -m
tests.fuzz`` (random seeds until time is up).

Profiles (hypothesis settings, registered here and used only by these properties, so the
rest of the suite keeps its own): ``ci`` (deterministic: ``derandomize=True``, few examples,
the whole fuzz part of ``pytest`` in about 20 s), ``dev`` (random, four times as many), and
``long`` (the runner's). ``FUZZ_PROFILE=dev pytest tests/test_fuzz_*.py`` picks one.
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from . import english, scenarios, snepslog
from .properties import (
    Case,
    Limits,
    about,
    check_printable,
    exits_cleanly,
    keeps_its_log,
    runs,
    sneps_case,
    stays_bounded,
    uxo_case,
)

ROOT = Path(__file__).resolve().parents[2]
GATHER = (ROOT / "src" / "uxo" / "scenarios" / "appendix-a-gather.toml").read_bytes()

_COMMON: dict[str, Any] = dict(
    deadline=None,
    database=None,
    print_blob=False,
    report_multiple_bugs=False,
    suppress_health_check=list(HealthCheck),
)
settings.register_profile("ci", derandomize=True, **_COMMON)
settings.register_profile("dev", derandomize=False, **_COMMON)
settings.register_profile("long", derandomize=False, **_COMMON)
SCALE = {"ci": 1, "dev": 4, "long": 1}
LIMITS = {
    "ci": Limits(seconds=20.0, subprocess_seconds=90.0, memory_mib=600),
    "dev": Limits(seconds=20.0, subprocess_seconds=60.0, memory_mib=600),
    "long": Limits(seconds=30.0, subprocess_seconds=120.0, memory_mib=600),
}


def profile() -> str:
    """The profile named by ``FUZZ_PROFILE`` (default ``ci``)."""
    name = os.environ.get("FUZZ_PROFILE", "ci")
    if name not in SCALE:
        raise ValueError(f"FUZZ_PROFILE={name!r}: the profiles are {', '.join(SCALE)}")
    return name


Check = Callable[[Any, Limits], Case]


@dataclass(frozen=True)
class Property:
    """A property: the input strategy, the check and its number of examples in CI.

    The check returns the case it ran, and raises a ``PropertyFailed`` when the run breaks a
    promise.
    """

    name: str
    strategy: Callable[[bool], st.SearchStrategy[Any]]  # huge: the long profile's inputs
    check: Check
    ci_examples: int
    doc: str
    examples: tuple[Any, ...] = ()  # tried first in every profile

    def test(self, name: str | None = None) -> Callable[[], None]:
        """The property as a test function under the current profile."""
        prof = profile()
        limits = LIMITS[prof]
        check = self.check

        @settings(settings.get_profile(prof), max_examples=self.ci_examples * SCALE[prof])
        @given(self.strategy(False))
        def run(value: Any) -> None:
            check(value, limits)

        for value in self.examples:
            run = example(value)(run)

        run.__name__ = name or self.name
        return run


# ------------------------------------------------------------------ the checks


def _sneps(value: tuple[bytes | str, bool, bool], limits: Limits) -> Case:
    case = sneps_case(*value)
    exits_cleanly(case, limits)
    return case


def _sneps_bounded(value: tuple[bytes | str, bool, bool], limits: Limits) -> Case:
    case = sneps_case(*value)
    stays_bounded(case, limits)
    return case


def _uxo_valid(doc: dict[str, Any], limits: Limits) -> Case:
    case = uxo_case(scenarios.to_toml(doc))
    runs(case, scenarios.uxo_count(doc), limits)
    return case


def _count(data: bytes, known: int) -> int:
    """The scenario's UXOs: ``known``, or (for a mutated text) as uxo's own loader reads it.

    That loader takes some texts that ``tomllib`` refuses, such as a lone carriage return.
    """
    if known >= 0:
        return known
    try:
        return scenarios.uxo_count(tomllib.loads(data.decode("utf-8")))
    except (ValueError, UnicodeDecodeError):
        pass
    import tempfile

    from uxo.world import load_scenario

    with tempfile.TemporaryDirectory(prefix="fuzz-count-") as d:
        path = Path(d) / "scenario.toml"
        path.write_bytes(data)
        try:
            return sum(1 for o in load_scenario(path).objects if o.kind == "uxo")
        except Exception:
            return -1


def _uxo_mutated(value: tuple[tuple[bytes, int], int | None], limits: Limits) -> Case:
    (data, uxos), seed = value
    case = uxo_case(data, seed=seed)
    keeps_its_log(case, _count(data, uxos), limits, replay=False)
    return case


def _uxo_english(say: list[str], limits: Limits) -> Case:
    case = uxo_case(GATHER, say=say)
    o = keeps_its_log(case, 2, limits)
    with about(case):
        check_printable(o)
    return case


def _uxo_kb(kb: bytes | str, limits: Limits) -> Case:
    data = kb.encode("utf-8") if isinstance(kb, str) else kb
    case = uxo_case(GATHER, kb=data, say=["Clear the field."])
    keeps_its_log(case, 2, limits, replay=False)
    return case


def _uxo_bounded(value: tuple[bytes, int], limits: Limits) -> Case:
    data, _ = value
    case = uxo_case(data)
    stays_bounded(case, limits)
    return case


def _sneps_inputs(huge: bool) -> st.SearchStrategy[tuple[bytes | str, bool, bool]]:
    text: st.SearchStrategy[bytes | str] = st.one_of(
        snepslog.scripts(), snepslog.mutated_scripts(huge))
    return st.tuples(text, st.booleans(), st.booleans())


def _bounded_scenarios(huge: bool) -> st.SearchStrategy[tuple[bytes, int]]:
    valid = scenarios.scenarios().map(lambda d: (scenarios.to_toml(d).encode(), 0))
    return st.one_of(valid, scenarios.mutated_scenarios(huge))


PROPERTIES: dict[str, Property] = {p.name: p for p in (
    Property("sneps-scripts",
             lambda huge: st.tuples(snepslog.scripts(), st.booleans(), st.booleans()),
             _sneps, 40, "sneps run of a well-formed script (every construct) exits cleanly"),
    Property("sneps-grammar",
             lambda huge: st.tuples(snepslog.grammar_scripts(), st.booleans(), st.just(False)),
             _sneps, 20, "sneps run of a script drawn from snepslog.lark exits cleanly"),
    Property("sneps-mutated",
             lambda huge: st.tuples(snepslog.mutated_scripts(huge), st.booleans(), st.just(False)),
             _sneps, 40, "sneps run of a mutated script exits cleanly"),
    Property("sneps-bounded", _sneps_inputs, _sneps_bounded, 2,
             "sneps run in a child process: in time and memory, exits cleanly"),
    Property("uxo-scenarios", lambda huge: scenarios.scenarios(), _uxo_valid, 4,
             "uxo run of a valid scenario runs and keeps its event log (and replays it)"),
    Property("uxo-mutated",
             lambda huge: st.tuples(scenarios.mutated_scenarios(huge),
                                    st.none() | st.integers(-(2**70), 2**70)),
             _uxo_mutated, 20, "uxo run of a mutated scenario exits cleanly, keeps its log"),
    Property("uxo-english", lambda huge: english.says(), _uxo_english, 5,
             "uxo run --say of English and odd text keeps its log and prints no raw control",
             examples=(["\x1b[2J\x1b[HClear the field."],)),
    Property("uxo-kb", lambda huge: st.one_of(snepslog.scripts(4), snepslog.mutated_scripts(huge)),
             _uxo_kb, 4, "uxo run --kb of generated SNePSLOG exits cleanly"),
    Property("uxo-bounded", _bounded_scenarios, _uxo_bounded, 1,
             "uxo run in a child process: in time and memory, exits cleanly"),
)}
