"""Shared helpers: run SNePSLOG text in a fresh session and collect what it reports."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from sneps.session import Record, Session


class Runner:
    """A session whose records are kept; ``ask`` returns the answers of one query."""

    def __init__(self) -> None:
        self.records: list[Record] = []
        self.session = Session(self.records.append)

    def __call__(self, text: str) -> list[Record]:
        start = len(self.records)
        self.session.run_text(text, "<test>")
        return self.records[start:]

    def ask(self, query: str) -> list[str]:
        out = [r for r in self(query) if r.type == "answer"]
        assert len(out) == 1, out
        return out[0].answers or []

    def warnings(self) -> list[str]:
        return [r.message or "" for r in self.records if r.type == "warning"]


@pytest.fixture
def sneps() -> Callable[[], Runner]:
    return Runner


@pytest.fixture
def kb() -> Runner:
    return Runner()
