"""What a body's tests stand in for the executive with: each call written down with its step."""

from __future__ import annotations

from typing import Any

import simpy

from sneps.terms import Term


class _Kb:
    def is_hypothesis(self, t: Term) -> bool:
        return False

    def candidates(self, pattern: Term) -> list[Term]:
        return []


class StepLog:
    """What the body calls (``ended``, ``perceive``), written down with the SimPy step it came in.

    ``steps[0]`` is the step :func:`run_steps` is at; ``kb`` answers that nothing is believed.
    """

    def __init__(self, log: list[tuple[Any, ...]], steps: list[int]) -> None:
        self.kb = _Kb()
        self.log = log
        self.steps = steps

    def ended(self, act: Term, phase: str, reason: str | None = None) -> None:
        """The act ended (``phase``): noted."""
        self.log.append(("ended", str(act), phase, self.steps[0]))

    def perceive(self, beliefs: Any, retractions: Any, settle: bool) -> None:
        """Percepts came: the beliefs noted."""
        self.log.append(("perceive", [str(b) for b in beliefs], settle, self.steps[0]))


def run_steps(env: simpy.Environment, steps: list[int], limit: int = 100) -> None:
    """Step ``env`` until nothing is left or ``limit`` steps, counting them in ``steps[0]``."""
    while env.peek() < float("inf") and steps[0] < limit:
        steps[0] += 1
        env.step()
