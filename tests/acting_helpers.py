"""A small harness: a knowledge base in SNePSLOG, a scripted body, and the executive."""

from __future__ import annotations

from typing import Any

import simpy

from sneps.acting.executive import Executive
from sneps.acting.scripted import ActScript, ScriptedBody
from sneps.inference import Reasoner
from sneps.snepslog import parse, parse_term


class Agent:
    """A reasoner told ``kb``, an executive over a scripted body, and the records they emit."""

    def __init__(self, kb: str, acts: dict[str, ActScript], seed: int = 0) -> None:
        self.env = simpy.Environment()
        self.body = ScriptedBody(self.env, acts)
        self.records: list[dict[str, Any]] = []
        self.reasoner = Reasoner(
            on_warning=lambda m: self.records.append({"type": "warning", "message": m})
        )
        for c in parse(kb):
            assert c.term is not None and c.kind in ("assert", "assert-forward"), c
            self.reasoner.tell(c.term, forward=c.kind == "assert-forward")
        self.ex = Executive(self.reasoner, self.body, emit=self._emit, seed=seed)
        self.body.executive = self.ex

    def _emit(self, r: dict[str, Any]) -> None:
        self.records.append({**r, "t": self.env.now})

    def perform(self, act: str, settle: bool = True) -> None:
        """Give the executive the act written ``act`` (SNePSLOG)."""
        self.ex.perform(parse_term(act), settle=settle)

    def run(self, until: float | None = None) -> None:
        """Run the simulation, until ``until`` or until nothing more happens."""
        self.body.run(until)

    def acts(self, *phases: str) -> list[tuple[str, str]]:
        """(phase, act) of the body's log, for the given phases."""
        return [(p, a) for _, p, a in self.body.log if not phases or p in phases]

    def decisions(self) -> list[dict[str, Any]]:
        """The ``decision`` records, in order."""
        return [r for r in self.records if r["type"] == "decision"]

    def warnings(self) -> list[str]:
        """The messages of the ``warning`` records, in order."""
        return [r["message"] for r in self.records if r["type"] == "warning"]
