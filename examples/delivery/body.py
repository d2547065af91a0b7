"""The delivery robot's body, on :class:`sneps.simbody.SimBody`: a table of acts, a
generator for each, and what the robot senses of the house."""

from __future__ import annotations

from typing import Any

import simpy

from sneps.simbody import Act, ActFailed, ActProcess, SimBody
from sneps.terms import Term

from .world import House, WorldError

__all__ = ["DeliveryBody"]


class DeliveryBody(SimBody):
    """Wheels (going, and charging at the dock, where the robot cannot drive), an arm
    (parcels and the front door; it works only while the wheels stand still)."""

    acts = {
        "Go": Act("wheels"),
        "Charge": Act("wheels"),
        "Pick-up": Act("arm", also_uses=("wheels",)),
        "Hand-over": Act("arm", also_uses=("wheels",)),
        "Answer-door": Act("arm", also_uses=("wheels",)),
    }

    def __init__(self, house: House, env: simpy.Environment) -> None:
        super().__init__(env)
        self.house = house
        self._known = {p.name for p in house.spec.parcels}  # the parcels it knows of
        house.on_percept = self.percept

    # ------------------------------------------------------------------ what it senses

    def initial_beliefs(self) -> list[Term | str]:
        h = self.house
        out: list[Term | str] = [f"Room({r})" for r in h.spec.rooms]
        here = h.room()
        if here is not None:
            out.append(f"In({here})")
        for name, where in sorted(h.parcels.items()):
            out += [f"Parcel({name})", f"Lies({name}, {where})", f"Addressed({name}, {h.addressed[name]})"]
        out.append("Battery-low" if h.is_low else "~Battery-low")
        if h.battery >= 100.0:
            out.append("Battery-full")
        return out

    def percept(self, kind: str, data: dict[str, Any]) -> None:
        """What the house lets the robot sense, as beliefs."""
        if kind == "battery-low":
            self.sense(kind, ["Battery-low"], ["~Battery-low", "Battery-full"])
        elif kind == "battery-ok":
            self.sense(kind, ["~Battery-low"], ["Battery-low"])
        elif kind == "doorbell":
            self.sense(kind, ["Doorbell"])

    def on_start(self, act: Term) -> None:
        self.house.notify_start(str(act))

    # ------------------------------------------------------------------ the acts

    def do_go(self, act: Term, room: str) -> ActProcess:
        left = self.house.room()
        if left is not None and left != room:
            self.sense("left", retract=[f"In({left})"])
        try:
            yield from self.house.go(room)
        except WorldError as err:
            raise ActFailed(str(err)) from None
        self.sense("arrived", [f"In({room})"])

    def do_charge(self, act: Term) -> ActProcess:
        try:
            yield from self.house.charge()
        except WorldError as err:
            raise ActFailed(str(err)) from None
        self.sense("battery-full", ["Battery-full"])

    def do_pick_up(self, act: Term, parcel: str) -> ActProcess:
        where = self.house.parcels.get(parcel)
        try:
            yield from self.house.pick_up(parcel)
        except WorldError as err:
            raise ActFailed(str(err)) from None
        self.sense("holding", [f"Holding({parcel})"], [f"Lies({parcel}, {where})"])

    def do_hand_over(self, act: Term, parcel: str) -> ActProcess:
        try:
            yield from self.house.hand_over(parcel)
        except WorldError as err:
            raise ActFailed(str(err)) from None
        self.sense("delivered", [f"Delivered({parcel})"], [f"Holding({parcel})"])

    def do_answer_door(self, act: Term) -> ActProcess:
        try:
            yield from self.house.answer_door()
        except WorldError as err:
            raise ActFailed(str(err)) from None
        new = [p for p in self.house.parcels if p not in self._known]
        beliefs: list[Term | str] = []
        for p in new:
            self._known.add(p)
            beliefs += [f"Parcel({p})", f"Lies({p}, {self.house.parcels[p]})",
                        f"Addressed({p}, {self.house.addressed[p]})"]
        retract = [] if self.house.waiting else ["Doorbell"]
        self.sense("parcel", beliefs, retract)
