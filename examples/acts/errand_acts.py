"""The body of errand.snepslog: ``sneps run errand.snepslog --acts errand_acts.py``.

``BODY`` is a :class:`sneps.simbody.SimBody`: a table of primitive acts, each on a
modality, and a generator for each, run as a SimPy process in simulated time. This file
is your own code, named on the command line: ``sneps`` imports it; nothing in a SNePSLOG
file is evaluated.

The world: a corridor with the hall at 0 m, the kitchen at 4 m and the office at 8 m; the
robot walks a metre a second, and each metre costs 10% of its battery. At 30% it senses
``Battery-low``; charging adds 20% a second, up to 100%.
"""

from __future__ import annotations

import simpy

from sneps.simbody import Act, ActProcess, SimBody
from sneps.terms import Term

PLACES = {"hall": 0, "kitchen": 4, "office": 8}
LOW = 30


class ErrandBody(SimBody):
    """A robot with legs, a voice and a battery, in a corridor."""

    acts = {
        "Walk": Act("legs"),
        "Hum": Act("voice"),
        "Charge": Act("power", also_uses=("legs",)),  # it must stand still to charge
    }

    def __init__(self, env: simpy.Environment) -> None:
        super().__init__(env)
        self.at = 0  # metres along the corridor
        self.battery = 60

    def initial_beliefs(self) -> list[Term | str]:
        return ["In(hall)"]

    def say(self, text: str) -> None:
        self.world(f"{self.env.now:g} s: {text}")

    def on_end(self, act: Term, phase: str) -> None:
        if phase == "stop":
            self.say(f"{act} is stopped, at {self.at} m")

    def do_walk(self, act: Term, room: str) -> ActProcess:
        goal = PLACES[room]
        self.say(f"walking to the {room} ({self.at} m -> {goal} m, battery {self.battery}%)")
        if self.at != goal:
            self.sense("left", retract=[f"In({r})" for r, m in PLACES.items() if m == self.at])
        while self.at != goal:
            yield from self.work(act, 1.0)  # one metre; a stop keeps the part of it walked
            self.at += 1 if goal > self.at else -1
            self.battery -= 10
            if self.battery <= LOW:
                self.sense("battery", believe=["Battery-low"])
        self.say(f"in the {room}")
        self.sense("arrived", believe=[f"In({room})"])

    def do_hum(self, act: Term) -> ActProcess:
        self.say("humming")
        yield from self.work(act, 5.0)
        self.say("done humming")

    def do_charge(self, act: Term) -> ActProcess:
        self.say(f"charging from {self.battery}%")
        while self.battery < 100:
            yield from self.work(act, 1.0)
            self.battery = min(100, self.battery + 20)
        self.say("charged")
        self.sense("battery", retract=["Battery-low"])


BODY = ErrandBody
