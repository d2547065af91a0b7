"""The robot's body: the perceptuo-motor level (PML) between the executive and the world.

Downwards, a primitive act of the knowledge level (``Goto(Z4)``, ``Pick-up``...) becomes a
process of the world on one of the body's modalities; stopping the act interrupts the
process, which leaves the world consistent. Upwards, what the world lets the robot sense
becomes beliefs, asserted with forward inference so that the policies they trigger reach the
executive (prioritized forward inference). The body asserts what it perceived during an act
before it reports the act's end, and lets everything that happened in one instant of
simulated time settle together, so that "I am in Z4 and the battery is low" is one situation.

The table :data:`~uxo.percepts.PERCEPTS` says which belief each percept of the world becomes
(and which beliefs it ends). It is the body's sensing, not the agent's knowledge: what the
agent does about a percept is in its knowledge base.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping
from typing import Any

import simpy

from sneps.acting.executive import Executive
from sneps.simbody import ends_alone, park
from sneps.simstarts import Starts
from sneps.terms import Term, act_name, app, neg, sym
from uxo.percepts import (
    ENDED_BY_START,
    KEPT_BY_START,
    PERCEPTS,
    Percept,
    StartPlan,
    _any_pattern,
    _fits,
    _kept,
    _start_plan,
    _term,
    _wildcard,
)
from uxo.world import ActFailed, Outcome, World
from uxo.world.faults import ActPhase
from uxo.world.geometry import distance, heading_to

__all__ = ["ENDED_BY_START", "KEPT_BY_START", "MODALITIES", "PERCEPTS", "Body", "Percept",
           "RobotBody"]

MODALITIES: dict[str, str] = {
    "Goto": "locomotion", "Turn-to": "locomotion", "Search": "locomotion", "Hide": "locomotion",
    "Recharge-battery": "locomotion",  # docked: the robot cannot drive while charging
    "Wait": "locomotion",
    "Stay-clear": "locomotion",  # keeps the robot where it is until the blast
    "Pick-up": "manipulation",
    "Drop": "manipulation",
    "Place-charge": "manipulation",
    "Put-down": "manipulation",
    "Talk-to": "speech",
}
"""The body's primitive acts, by functor, and the modality each runs on."""




# How long after sensing "battery low" the body reads the battery again; a reading that the
# battery is in fact above its low mark corrects the first one (a false battery-low), unless
# the robot has been recharging in between (one of the CHARGING acts has started, or was
# on-going when the low reading came).
RECHECK_AFTER = 10.0
CHARGING = frozenset({"Recharge-battery"})

# What the robot senses of its task getting on: an object found and examined, a UXO taken
# or dropped, a zone found clear, a charge placed or going off (or not). A battery that goes
# from full to low SHORT_AFTER times in a row with none of these in between cannot take the
# robot to its task and back: going on would only be going back and forth for ever between
# the station and the place the battery goes low (the world is the same each time).
PROGRESS = frozenset({"near-object", "holding", "empty-handed", "zone-clear", "charge-placed",
                      "explosion", "dud-charge"})
SHORT_AFTER = 2
# A run counts only if the acts drew the fall from full to the low mark, to this fraction.
DRAWN_TOL = 0.01

# How long an event percept (an explosion, an obstacle) stays believed: the instant it
# happens, and not one moment more.
EVENT_LASTS = 1e-6

Log = Callable[[dict[str, Any]], None]


class RobotBody:
    """The robot's body in a :class:`~uxo.world.World`, for an :class:`Executive`.

    ``log`` receives ``percept`` and ``world``-independent records of the body (the event
    log's ``percept`` records).
    """

    def __init__(self, world: World, env: simpy.Environment, log: Log | None = None) -> None:
        self.world = world
        self.env = env
        self.executive: Executive | None = None
        self.log: Log = log if log is not None else (lambda r: None)
        self._hears: Callable[[str], bool] | None = getattr(log, "hears", None)  # (Heard)
        self._procs: dict[Term, Any] = {}
        self._started_at: dict[Term, float] = {}
        self._delivery_pending = False
        self._delivery_event: simpy.Event | None = None  # the delivery of this instant's percepts
        self._parked = env.event()  # never triggered: what processes over for the body wait on
        self.starts = Starts(env)  # act processes begun in an agent's step start after it
        self._events: list[Term] = []
        self._events_ending = False
        self._pending: tuple[list[Term], list[Term]] = ([], [])
        self._charged_since_low = False  # recharging since the last battery-low
        roles = [z.role for z in world.zones]
        self._multi_roles = sorted({r for r in roles if roles.count(r) > 1})
        self._nearest: dict[str, str] = {}
        self._cleared: set[str] = set()  # the zones sensed cleared (no longer nearest)
        self._cleared_seen = 0  # how many of them Nearest(role, z) takes into account
        self._endangered: list[Term] = []  # the Endangered(z) (and Search-endangered) believed
        # Since a recharge last made the battery full: "out" once the robot has left where it
        # was, "on" once the task has got on (None: no recharge since the last low reading).
        # And how many runs out from a recharge to a low reading in a row it did not get on.
        self._since_full: str | None = None
        self._short_runs = 0
        # What the robot has sensed of the UXOs, for its readings (never beliefs): those
        # found (by id), those disposed of (put in a drop-off zone or destroyed), and the
        # kind of the object in its gripper.
        self._uxos_found: set[int] = set()
        self._uxos_disposed = 0
        self._holding_kind: str | None = None
        # How each act the executive has started is started (see _start_plan), and whether
        # the world's faults wait for acts to start or end (it is told of them only then).
        self._plans: dict[Term, StartPlan] = {}
        self._modality: dict[Term, str | None] = {}  # of each act asked about
        self._acts_watched = world.watches_acts

    def bind(self, executive: Executive, log: Log | None = None) -> None:
        """Serve ``executive``.

        ``log`` receives the body's ``percept`` records (the :class:`~sneps.agent.Agent`
        binds its body so): a :class:`~sneps.records.Heard` one gets only what it hears.
        """
        self.executive = executive
        if log is not None:
            self.log = log
            self._hears = getattr(log, "hears", None)

    # ------------------------------------------------------------------ the start

    def initial_beliefs(self) -> list[Term]:
        """What the robot knows of its map and senses of itself at the start.

        Each zone and its role, the zones it is in and faces, its gripper and battery (full
        only at its capacity).
        """
        w = self.world
        out: list[Term] = []
        for z in w.zones:
            out.append(app("Zone", sym(z.name)))
            out.append(app("Role", sym(z.name), sym(z.role)))
        here = w.robot.at
        for z in w.zones_at():
            out.append(app("In", sym(z.name)))
        heading = w.robot.heading
        for z in w.zones:
            target = z.nearest(here)
            if (
                distance(here, target) > 1e-6
                and abs(_angle(heading_to(here, target) - heading)) < 1.0
            ):
                out.append(app("Facing", sym(z.name)))
        out.append(sym("Empty-handed"))
        if w.is_battery_full:
            out.append(sym("Battery-full"))
        else:
            out.append(neg(sym("Battery-full")))
            out.append(sym("Battery-low") if w.is_battery_low else neg(sym("Battery-low")))
        if w.battery <= 0:
            out.append(sym("Battery-flat"))  # it can do nothing that needs power
        self._nearest = self._nearest_zones()
        out.extend(app("Nearest", sym(role), sym(z)) for role, z in sorted(self._nearest.items()))
        return out

    def _nearest_zones(self) -> dict[str, str]:
        """For each role, the zone with that role nearest to the robot, not sensed cleared.

        The first in the map's order at equal distance; of several fields, the nearest still
        to search. A role all of whose zones are cleared has none.
        """
        w = self.world
        here = w.robot.at
        best: dict[str, tuple[float, str]] = {}
        for z in w.zones:
            if z.name in self._cleared:
                continue
            d = distance(here, z.nearest(here))
            if z.role not in best or d < best[z.role][0] - 1e-9:
                best[z.role] = (d, z.name)
        return {role: name for role, (_, name) in best.items()}

    def nearest_zones(self) -> dict[str, str]:
        """For each role, the zone of it the robot senses nearest (``Nearest(role, z)``)."""
        return dict(self._nearest)

    def _sense_danger(self) -> None:
        """Sense ``Endangered(z)``: the zones a trip to would take within an armed charge's blast.

        Only zones out of whose blast radius the robot is now (the knowledge makes such a
        trip wait for the blast), and ``Search-endangered`` for the object a search would go
        to. Withdrawn once no charge is armed.
        """
        w = self.world
        here = w.robot.at
        if not w.armed and not self._endangered:
            return  # nothing armed, nothing was endangered: nothing to sense
        now = [app("Endangered", sym(name)) for name in sorted(
            z.name for z in w.zones if w.endangered(z.nearest(here)))] if w.armed else []
        # A search goes to the next object it finds (it finds it before it moves): it is
        # endangered when a trip there would be.
        if w.armed:
            target = w.search_target(next(iter(self._search_field()), None))
            if target is not None and w.endangered(target):
                now.append(sym("Search-endangered"))
        self._sensed(self._endangered, now)
        self._endangered = now

    def _sense_nearest(self) -> None:
        """Sense ``Nearest(role, z)`` again where the robot has moved.

        Which zone of a role with several is nearest now, so that the knowledge goes to the
        nearest recharging station.
        """
        if not self._multi_roles and len(self._cleared) == self._cleared_seen:
            return  # one zone a role, and none newly cleared: nothing nearer
        self._cleared_seen = len(self._cleared)
        now = self._nearest_zones()
        self._sensed([app("Nearest", sym(r), sym(z)) for r, z in sorted(self._nearest.items())],
                     [app("Nearest", sym(r), sym(z)) for r, z in sorted(now.items())])
        self._nearest = now

    def _sensed(self, before: list[Term], now: list[Term]) -> None:
        """What the body keeps track of went from ``before`` to ``now``.

        What no longer holds is withdrawn and what now holds believed, with the percepts of
        the instant.
        """
        self._pending[1].extend(t for t in before if t not in now)
        self._pending[0].extend(t for t in now if t not in before)

    # ---------------------------------------------------------- sneps.acting's Body protocol

    def modality_of(self, act: Term) -> str | None:
        """The modality of one of the body's primitive acts, or None."""
        try:
            return self._modality[act]
        except KeyError:
            found = self._modality[act] = MODALITIES.get(act_name(act))
            return found

    def also_uses(self, act: Term) -> tuple[str, ...]:
        """The arm works only while the robot stands still.

        Manipulation needs locomotion to be free as well.
        """
        return ("locomotion",) if MODALITIES.get(act_name(act)) == "manipulation" else ()

    def start(self, act: Term) -> None:
        """Start the world process of ``act``."""
        plan = self._plans.get(act)
        if plan is None:
            plan = self._plans[act] = _start_plan(act)
        f, args, kept, ended, world_act = plan
        if f == "Search" and not args:
            args = self._search_field()
            kept = _kept(f, args)
        self._retract_patterns(ended, kept)
        if f in CHARGING:
            self._charged_since_low = True
        if self._acts_watched:
            self.world.notify_act(ActPhase.START, str(act))
        try:
            gen = self.world.act(world_act, *args)
        except (ValueError, TypeError, KeyError) as err:
            self.env.process(self._fail_soon(act, f"the world cannot {act}: {err}"))
            return
        proc = self.starts.process(self._run(act, gen))
        self._procs[act] = proc
        self._started_at[act] = self.env.now
        proc.callbacks.append(functools.partial(self._finished, act))

    def _run(self, act: Term, gen: Any) -> Any:
        """The process of ``act``: the world's act, whose end is reported as it comes.

        When nothing else is to happen in the instant the act ends, its end is reported
        there and then (what the process's end event would have done next, one SimPy step
        saved, and the percepts' own delivery with it), and the process is left waiting
        for nothing: it is over for the body. Otherwise the process ends, and its end event
        reports the act's end in its turn (:meth:`_finished`).
        """
        try:
            value = yield from gen
        except Exception as err:
            if not self._ends_alone():
                raise
            self._report_end(act, False, err)
        else:
            if not self._ends_alone():
                return value
            self._report_end(act, True, value)
        yield park(self._parked)  # never triggered: the body has let go of this process

    def _ends_alone(self) -> bool:
        """Is nothing but this instant's percept delivery left to happen in this instant?

        Then the act's end event would be the next event: reporting the end now is the same.
        The delivery is taken out of SimPy's queue (:func:`sneps.simbody.ends_alone`): with
        the act's process over, it would have done nothing (the percepts go with the end, see
        :meth:`_deliver_instant`).
        """
        if not ends_alone(self.env, self._delivery_event):
            return False
        if self._delivery_event is not None:
            self._delivery_pending = False
            self._delivery_event = None
        return True

    def _search_field(self) -> list[str]:
        """Where a ``Search`` searches: the field the agent came to search, if the robot is in it.

        Of the fields the robot is in, the nearest not sensed cleared (``Nearest(field,
        z)``, whose ``In(z)`` is the search's precondition). Fields may touch, overlap or
        lie one inside another: the robot on their common ground searches that one, not
        again one it has cleared. With none of them (no field, or the robot in none), the
        world's own choice.
        """
        target = self._nearest.get("field")
        if target is not None and any(z.name == target for z in self.world.zones_at()):
            return [target]
        return []

    def stop(self, act: Term) -> None:
        """Stop ``act``: interrupt its process.

        At once, or in the next instant when it was started in this very instant.
        """
        proc = self._procs.get(act)
        if proc is None or not proc.is_alive:
            return
        if self._started_at.get(act) == self.env.now:
            self.env.process(self._interrupt_soon(act, proc))
        else:
            proc.interrupt("stop")

    def busy(self) -> bool:
        """Are percepts of this instant still to be delivered (or events withdrawn)?"""
        return self._delivery_pending or self._events_ending

    # ------------------------------------------------------------------ percepts

    def percept(self, t: float, kind: str, data: dict[str, Any]) -> None:
        """A percept of the world: it becomes beliefs (see :data:`PERCEPTS`)."""
        key = kind
        if kind in ("near-object", "holding"):
            key = f"{kind}:{data.get('kind', 'uxo')}"
        spec = PERCEPTS.get(key)
        if spec is None:
            return
        fill = data  # the slots take its strings and numbers (see percepts._term)
        beliefs = [_term(b, fill) for b in spec.believe]
        retractions = [r for pat in spec.retract for r in self._matching(pat, fill)]
        # The percepts of one instant are delivered together, as if one after the other: a
        # later percept's retraction cancels a belief an earlier one left pending (the
        # battery full, then low: it is low, not both). A later belief wins over a pending
        # retraction as it is: the executive withdraws before it asserts, so the belief is
        # asserted again, and what it triggers is triggered again (a new low reading is
        # acted on even when the battery was low before it was full).
        self._battery_reading(kind)
        self._count_uxos(kind, data)
        pending, unpending = self._pending
        cancelled = [b for b in pending if any(_fits(b, pat, fill) for pat in spec.retract)
                     ] if pending and spec.retract else []
        if cancelled:
            pending[:] = [b for b in pending if b not in cancelled]
        hears = self._hears
        if hears is None or hears("percept"):
            for b in beliefs:
                self.log({"type": "percept", "percept": kind, "prop": str(b)})
            if not beliefs:
                ended = retractions + [b for b in cancelled if b not in retractions]
                self.log({"type": "percept", "percept": kind,
                          "prop": ", ".join(f"~{r}" for r in ended)})
        pending.extend(beliefs)
        unpending.extend(retractions)
        if spec.event:
            self._events.extend(beliefs)
        if kind == "zone-clear" and isinstance(data.get("zone"), str):
            self._cleared.add(data["zone"])
        if kind == "battery-low":
            # A low reading while a recharge is on-going is no false reading when the
            # battery is above the mark at the re-read: the recharge has raised it since.
            self._charged_since_low = self._charging()
            self.env.process(self._read_battery_again())
        self._schedule_delivery()

    def _count_uxos(self, kind: str, data: dict[str, Any]) -> None:
        """Count the UXOs sensed found and disposed of (for :meth:`reading`)."""
        if kind == "near-object" and data.get("kind") == "uxo" and isinstance(data.get("id"), int):
            self._uxos_found.add(data["id"])
        elif kind == "holding":
            self._holding_kind = str(data.get("kind", "uxo"))
        elif kind == "empty-handed":
            # one destroyed in the gripper is counted by the explosion's ``destroyed``
            if self._holding_kind == "uxo" and data.get("where") == "drop-off":
                self._uxos_disposed += 1
            self._holding_kind = None
        elif kind == "explosion" and isinstance(data.get("destroyed"), int):
            self._uxos_disposed += data["destroyed"]

    def reading(self, name: str) -> int | float | str | None:
        """A reading of the body, asked for by a question ("What is the battery level?").

        ``battery``: the level, in percent of the capacity; ``uxos-found``: the UXOs it has
        found; ``uxos-disposed``: those it has put in a drop-off zone or blown up;
        ``uxos-left``: those it has found and not disposed of (it knows no others: it sees
        only what it searches). None for any other name. Reading changes nothing.
        """
        if name == "battery":
            return round(100 * self.world.battery_now() / self.world.spec.battery)
        if name == "uxos-found":
            return len(self._uxos_found)
        if name == "uxos-disposed":
            return self._uxos_disposed
        if name == "uxos-left":
            return max(len(self._uxos_found) - self._uxos_disposed, 0)
        return None

    def _battery_reading(self, kind: str) -> None:
        """Count the runs out from a recharge to a low reading that did not get the task on.

        Getting on is a :data:`PROGRESS` percept; the SHORT_AFTER-th such run in a row is
        sensed as ``battery-short``. A low reading before the robot has left the station (a
        battery that failed there) is no such run, nor one found false after all, nor one
        whose fall the acts did not draw (a battery that failed on the way: recharged, it may
        well hold the next time).
        """
        if kind in PROGRESS:
            self._since_full = "on" if self._since_full is not None else None
            self._short_runs = 0
        elif kind == "battery-full":
            self._since_full = "full"
        elif kind == "left-zone" and self._since_full == "full":
            self._since_full = "out"
        elif kind == "battery-ok" and self._short_runs:
            self._short_runs -= 1
        elif kind == "battery-low" and self._since_full is not None:
            if self._since_full == "out" and self._drawn_to_low():
                self._short_runs += 1
            elif self._since_full == "on":
                self._short_runs = 0
            self._since_full = None
            if self._short_runs >= SHORT_AFTER:
                self._short_runs = 0
                self.percept(self.env.now, "battery-short", {"runs": SHORT_AFTER})

    def _drawn_to_low(self) -> bool:
        """Did the acts draw the battery from full down to its low mark (by the meter)?"""
        spec = self.world.spec
        return self.world.battery_drawn >= (spec.battery - spec.battery_low) * (1 - DRAWN_TOL)

    def _charging(self) -> bool:
        """Is one of the CHARGING acts on-going?"""
        return any(act_name(act) in CHARGING and proc.is_alive for act, proc in self._procs.items())

    def _read_battery_again(self) -> Any:
        """A second reading of the battery, to find a false low reading.

        If the level is above the low mark after all, the first reading was false and the
        body says so (percept ``battery-ok``).
        """
        yield self.env.timeout(RECHECK_AFTER)
        # Above the mark because the robot has been recharging since is no false reading.
        if not self._charged_since_low and self.world.battery > self.world.spec.battery_low:
            self.percept(self.env.now, "battery-ok", {"level": round(self.world.battery, 2)})

    def _deliver(self, settle: bool) -> None:
        beliefs, retractions = self._pending
        self._pending = ([], [])
        assert self.executive is not None
        if beliefs or retractions:
            self.executive.perceive(beliefs, retractions, settle=settle)

    def _schedule_delivery(self) -> None:
        if self._delivery_pending:
            return
        self._delivery_pending = True
        ev = self._delivery_event = self.env.timeout(0)
        ev.callbacks.append(lambda _: self._deliver_instant())

    def _deliver_instant(self) -> None:
        """Deliver the percepts of this instant, together, and let the executive decide."""
        self._delivery_pending = False
        self._delivery_event = None
        # An act whose process has just finished reports its end later in this same
        # instant (its end event is already scheduled): it delivers these percepts with the
        # end and settles then, so that the situation settles as one.
        if any(not proc.is_alive for proc in self._procs.values()):
            return
        self._deliver(settle=True)
        self._end_events()

    def _end_events(self) -> None:
        """An event (an explosion, an obstacle) is believed for the instant it happens.

        It is withdrawn just after, when everything of that instant has been dealt with.
        """
        if not self._events or self._events_ending:
            return
        self._events_ending = True
        ev = self.env.timeout(EVENT_LASTS)
        ev.callbacks.append(lambda _: self._withdraw_events())

    def _withdraw_events(self) -> None:
        self._events_ending = False
        events, self._events = self._events, []
        assert self.executive is not None
        self.executive.perceive((), events, settle=True)

    # ------------------------------------------------------------------ act ends

    def _finished(self, act: Term, event: Any) -> None:
        """The end event of ``act``'s process: its end is reported (unless it was already)."""
        ours: Any = self._procs.get(act)
        if ours is not event:
            return  # reported as the act ended (see _run)
        if not event.ok:
            event.defused = True
        self._report_end(act, event.ok, event.value)

    def _report_end(self, act: Term, ok: bool, value: Any) -> None:
        """``act`` is over: what the body senses after every act, then its end to the executive.

        ``ok`` and ``value`` as the process's: its outcome, or the exception it raised.
        """
        self._procs.pop(act, None)
        self._started_at.pop(act, None)
        self._sense_nearest()
        self._sense_danger()
        ex = self.executive
        assert ex is not None
        if not ok:
            reason = value.reason if isinstance(value, ActFailed) else str(value)
            if self._acts_watched:
                self.world.notify_act(ActPhase.END, str(act))
            self._deliver(settle=False)
            ex.ended(act, "fail", reason)
        elif value is Outcome.STOPPED:
            self._deliver(settle=False)
            ex.ended(act, "stop")
        else:
            if self._acts_watched:
                self.world.notify_act(ActPhase.END, str(act))
            self._deliver(settle=False)
            ex.ended(act, "end")
        self._end_events()

    def _fail_soon(self, act: Term, reason: str) -> Any:
        yield self.env.timeout(0)
        assert self.executive is not None
        self.executive.ended(act, "fail", reason)

    def _interrupt_soon(self, act: Term, proc: Any) -> Any:
        yield self.env.timeout(0)
        ours: Any = self._procs.get(act)
        if proc.is_alive and ours is proc:  # not over, even for the body
            proc.interrupt("stop")

    # ------------------------------------------------------------------ helpers

    def _matching(self, pattern: str, fill: Mapping[str, object] | None = None) -> list[Term]:
        """The believed hypotheses a retraction pattern names (``*`` for any argument)."""
        assert self.executive is not None
        kb = self.executive.kb
        wild = _wildcard(pattern)
        if wild is None:
            t = _term(pattern, fill or {})
            return [t] if kb.is_hypothesis(t) else []
        found = [p for p in kb.candidates(_any_pattern(*wild)) if kb.is_hypothesis(p)]
        return sorted(found, key=str) if len(found) > 1 else found

    def _retract_patterns(self, patterns: tuple[str, ...], kept: list[Term] | None = None) -> None:
        gone = [t for pat in patterns for t in self._matching(pat) if not kept or t not in kept]
        if gone:
            assert self.executive is not None
            self.executive.perceive((), gone, settle=False)


Body = RobotBody


def _angle(d: float) -> float:
    return (d + 180.0) % 360.0 - 180.0
