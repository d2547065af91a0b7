"""Injected faults: when the scenario's faults fire, and what each does to the world.

A fault fires at its time (``at``), or at the ``nth`` start or end of an act whose term
contains its text (``on``), ``after`` seconds later: the body tells the world of every start
and end (:meth:`uxo.world.World.notify_act`, which calls :meth:`FaultSchedule.notify`).
What a fault does is :func:`fire`.
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import simpy

from uxo.world import records as rec
from uxo.world.act_match import act_matches
from uxo.world.geometry import fmt_point
from uxo.world.records import PerceptKind
from uxo.world.spec import Fault

if TYPE_CHECKING:
    from uxo.world.world import World


class ActPhase(enum.StrEnum):
    """The phases of an act the body tells the world of (a fault's ``on`` names one)."""

    START = "start"
    END = "end"


def _matches(f: Fault, phase: str, term: str) -> bool:
    """Is the fault ``f`` set on this phase of the act whose SNePSLOG term is ``term``?"""
    return f.phase == phase and f.pattern is not None and act_matches(f.pattern, term)


class FaultSchedule:
    """The scenario's faults waiting to fire: at their time, or on their act's nth phase."""

    def __init__(
        self, faults: Sequence[Fault], env: simpy.Environment, fire: Callable[[Fault], None]
    ) -> None:
        """Wait for ``faults`` in ``env``; ``fire`` is called with each fault when it fires."""
        self.env = env
        self._fire = fire
        self._on: list[Fault] = [f for f in faults if f.on is not None]
        self._counts = [0] * len(self._on)
        self.due = 0  # faults set to fire at a later time
        for f in faults:
            if f.at is not None:
                self.fire_later(f.at - env.now, f)

    @property
    def watches_acts(self) -> bool:
        """Does a fault wait for an act to start or end (an ``on``)?"""
        return bool(self._on)

    def notify(self, phase: str, act_term: str) -> None:
        """An act started or ended: the faults ``on`` its nth such phase fire.

        Now, or ``after`` seconds; other phases are ignored.
        """
        if not self._on:
            return  # no fault waits for an act (the body tells of every start and end)
        try:
            p = ActPhase(phase.strip().lower())
        except ValueError:
            return
        for i, f in enumerate(self._on):
            if _matches(f, p, act_term):
                self._counts[i] += 1
                if self._counts[i] == f.nth:
                    if f.after > 0:
                        self.fire_later(f.after, f)
                    else:
                        self._fire(f)

    def fire_later(self, delay: float, f: Fault) -> None:
        """Make the fault ``f`` happen ``delay`` seconds from now; till then it is due."""
        self.due += 1

        def fire(_e: object) -> None:
            self.due -= 1
            self._fire(f)

        self.env.timeout(max(delay, 0.0)).callbacks.append(fire)


def fire(w: World, f: Fault) -> None:
    """What the fault ``f`` does to the world ``w``, now."""
    w._catch_up()
    kind = f.kind
    if kind == "battery-low":
        w._battery.drain_to_low()
    elif kind == "false-battery-low":
        w._battery.full = False  # read low: full no more, until a recharge senses it full
        w._line("<<<THE BATTERY IS LOW>>>.")
        w._percept(PerceptKind.BATTERY_LOW, rec.misread_level(w.spec.battery_low))
    elif kind == "motor-fault":
        w._motor_fault("a motor needs service")
    elif kind == "motor-repair":
        if not w._robot.motor_ok:
            w._robot.motor_ok = True
            w._line("<<<THE MOTORS ARE SERVICED>>>.")
            w._percept(PerceptKind.MOTOR_OK, rec.nothing())
    elif kind == "obstacle":
        if w._loco is not None:
            w._line(f"The robot is blocked by an obstacle at: {fmt_point(w._robot.at)}.")
            w._percept(PerceptKind.OBSTACLE, rec.at(w._robot.at))
            w._interrupt(w._loco, "an obstacle blocks the way")
        else:
            w._obstacle_owed = True
    elif kind == "dud-charge":
        live = [c for c in w.armed if not c.dud]
        if live:
            min(live, key=lambda c: c.explodes).dud = True
        else:
            w._duds_owed += 1
    else:  # pragma: no cover - the scenario loader refuses other kinds
        raise ValueError(f"unknown fault kind {kind!r}")
