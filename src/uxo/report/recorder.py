"""What the inspector needs beyond the event log, recorded as a mission runs.

The default event log says what the agent did and believed; it does not say where the robot
was, what the map looks like, or what the executive's act stack held at a decision. An
:class:`InspectorRecorder` installed on a :class:`~uxo.mission.Mission` adds new record types
to the mission's records (``docs/inspector.md``):

- ``scene``: once, at the start: the map (bounds, zones, objects), the robot, the blast
  radius, and the beliefs held when the run began (the knowledge's and the body's, which the
  log does not otherwise say);
- ``pose``: the robot (position, heading, battery, what it holds, charges, motors) each time
  it changes how it moves; while it drives, ``to`` and ``until`` say where to and till when,
  so that its position at any time is known exactly;
- ``object``: an object that changed (examined, picked up, dropped, destroyed);
- ``charge``: a charge armed; ``blast``: a charge that went off (or, ``dud``, did not);
- ``mind``: after each ``decision`` record, what went into it: Σ (the acts on the stack), Π
  (the acts on-going), the priorities deduced at NOW and those the executive added ("ready
  first"), for each stopped act the pairs that put a top act above it, and what each act was
  done for.

The records only read the world (its public reads: ``World.peek``, ``motion``, ``turn``,
``held``, ``ground_counts``, never what would change it) and observe the
executive (``Executive.observe_decisions``): a run with them does the same as one without, and
the records the log has anyway are the same, byte for byte. They are written only when asked
for (``--inspect``, or the live page of ``--web``).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from sneps.acting.decision import Decided
from sneps.terms import Term, is_rule

if TYPE_CHECKING:
    from uxo.mission import Mission

__all__ = ["INSPECTOR_TYPES", "InspectorRecorder", "POLICY_FUNCTORS", "Sink", "is_policy"]

INSPECTOR_TYPES = frozenset({"scene", "pose", "object", "charge", "blast", "mind"})
"""The record types the recorder adds (the default event log has none of them)."""

Sink = Callable[[dict[str, Any]], None]

POLICY_FUNCTORS = frozenset({"whendo", "wheneverdo", "ifdo"})
"""The functors of SNeRE's policies: a belief of one of these is a policy adopted."""

PLACES = 4  # decimals of positions, headings and battery levels in the records


def _r(x: float) -> float:
    return round(float(x), PLACES)


def _pt(p: tuple[float, float]) -> list[float]:
    return [_r(p[0]), _r(p[1])]


class InspectorRecorder:
    """Adds the inspector's records to ``mission``'s, sending every record to ``sink``.

    Install it with :meth:`install` once the mission is built: the mission's sink becomes this
    recorder, which writes the ``scene`` record, then passes each record on (after the
    ``pose`` and ``object`` records of what changed before it).
    """

    def __init__(self, mission: Mission, sink: Sink) -> None:
        self.mission = mission
        self.sink = sink
        self.world = mission.world
        self._pose_key: tuple[Any, ...] | None = None
        self._objects: dict[int, tuple[Any, ...]] = {}
        self._object_sig: tuple[Any, ...] | None = None
        self._charges: dict[int, Any] = {}

    # ------------------------------------------------------------------ installing

    def install(self) -> None:
        """Make this recorder the mission's sink, write the scene, observe decisions and steps."""
        m = self.mission
        self._scene()
        m.sink = self
        m.executive.observe_decisions(self._decided)
        before = m.on_step

        def on_step() -> None:
            self._scan()
            if before is not None:
                before()

        m.on_step = on_step

    def _now(self) -> float:
        return round(float(self.mission.env.now), 6)

    def _emit(self, record: dict[str, Any]) -> None:
        self.sink({"t": self._now(), **record})

    def _scene(self) -> None:
        w = self.world
        s = w.scenario
        kb = self.mission.reasoner.kb
        b = w.bounds
        view = w.peek()
        self._emit({
            "type": "scene",
            "name": s.name,
            "bounds": [b.x0, b.y0, b.x1, b.y1],
            "zones": [{"name": z.name, "role": z.role,
                       "area": [z.area.x0, z.area.y0, z.area.x1, z.area.y1]} for z in w.zones],
            "objects": [{"id": o.id, "kind": o.kind, "at": _pt(o.at), "where": o.where}
                        for o in w.objects],
            "robot": {"at": _pt(view.at), "heading": _r(view.heading),
                      "battery": _r(view.battery), "capacity": w.spec.battery,
                      "battery_low": w.spec.battery_low, "charges": view.charges},
            "blast_radius": w.spec.blast_radius,
            "beliefs": [str(p) for p in kb.beliefs() if kb.is_hypothesis(p) and not is_rule(p)],
        })
        self._objects = {o.id: (o.where, o.at, o.examined) for o in w.objects}
        self._object_sig = self._signature()
        self._pose()

    # ------------------------------------------------------------------ the sink

    def __call__(self, record: dict[str, Any]) -> None:
        """A record of the mission: what changed in the world first, then the record."""
        kind = record.get("type")
        if kind in ("world", "percept", "act", "end"):
            self._scan()
        self.sink(record)

    # ------------------------------------------------------------------ the world

    def _scan(self) -> None:
        self._pose()
        self._charges_now()
        sig = self._signature()
        if sig != self._object_sig:
            self._object_sig = sig
            self._objects_now()

    def _pose(self) -> None:
        w = self.world
        view = w.peek()
        motion, turn = w.motion, w.turn
        at = _pt(view.at)
        key = (tuple(at), _r(view.heading), view.holding, view.charges, view.motor_ok,
               id(motion) if motion is not None else None, id(turn) if turn is not None else None)
        if key == self._pose_key:
            return
        self._pose_key = key
        rec: dict[str, Any] = {"type": "pose", "at": at, "heading": _r(view.heading),
                               "battery": _r(view.battery), "holding": view.holding,
                               "charges": view.charges, "motor_ok": view.motor_ok}
        if motion is not None and float(motion.t1) > float(w.env.now):
            rec["to"] = _pt(motion.p1)
            rec["until"] = round(float(motion.t1), 6)
        if turn is not None and float(turn.t1) > float(w.env.now):
            rec["turn_to"] = _r((turn.h0 + turn.dh) % 360.0)
            rec["until"] = round(float(turn.t1), 6)
        self._emit(rec)

    def _signature(self) -> tuple[Any, ...]:
        """What changes whenever an object does.

        The counts of the world's indexes of the objects on the ground and not yet examined,
        and what the robot holds.
        """
        w = self.world
        held = w.held
        return (*w.ground_counts(), None if held is None else held.id)

    def _objects_now(self) -> None:
        for o in self.world.objects:
            state = (o.where, o.at, o.examined)
            if self._objects.get(o.id) != state:
                self._objects[o.id] = state
                self._emit({"type": "object", "id": o.id, "kind": o.kind, "at": _pt(o.at),
                            "where": o.where, "examined": o.examined})

    def _charges_now(self) -> None:
        armed = {id(c): c for c in self.world.armed}
        if armed.keys() == self._charges.keys():
            return
        for key, c in self._charges.items():
            if key not in armed:
                self._emit(
                    {
                        "type": "blast",
                        "at": _pt(c.at),
                        "radius": self.world.spec.blast_radius,
                        "dud": bool(c.dud),
                    }
                )
        for key, c in armed.items():
            if key not in self._charges:
                self._emit({"type": "charge", "at": _pt(c.at), "explodes": round(c.explodes, 6)})
        self._charges = armed

    # ------------------------------------------------------------------ the mind

    def _decided(self, seen: Decided) -> None:
        d = seen.decision
        ongoing = set(seen.ongoing)
        higher = [*seen.deduced, *seen.ready_first]

        def names(a: Term) -> set[Term]:
            return {a, *seen.stands_for.get(a, ())}

        stopped_by: dict[str, list[str]] = {}
        for s in seen.stopped:
            below = names(s)
            pairs = sorted({f"{a} > {b}" for a, b in higher if b in below
                            and any(a in names(t) for t in d.top)})
            stopped_by[str(s)] = pairs
        record: dict[str, Any] = {
            "type": "mind",
            "sigma": [str(a) for a in d.acts if a not in ongoing],
            "pi": [str(a) for a in seen.ongoing],
            "priorities": sorted(f"{a} > {b}" for a, b in seen.deduced),
            "ready_first": sorted(f"{a} > {b}" for a, b in seen.ready_first),
            "stopped_by": stopped_by,
            "done_for": {str(a): [str(c) for c in chain[1:]]
                         for a, chain in seen.done_for.items() if len(chain) > 1},
        }
        self._emit(record)


def is_policy(prop: str) -> bool:
    """Whether a logged belief (its SNePSLOG text) is a policy (``whendo(...)``...)."""
    head = prop.split("(", 1)[0]
    return head in POLICY_FUNCTORS
