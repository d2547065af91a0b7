"""A second agent on sneps: a delivery robot in a house (see docs/build-your-own-agent.md).

Run it with ``python -m examples.delivery`` (or ``python examples/delivery/run.py``) from
the repository's root. It uses only the public API of :mod:`sneps`: the agent runner
(:mod:`sneps.agent`), the SimPy body base (:mod:`sneps.simbody`) and the English layer
(:mod:`sneps.english`), with its own world (``world.py``), body (``body.py``), knowledge
(``robot.snepslog``) and words (``lexicon.toml``).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import IO, Any

import simpy

from sneps.agent import Agent, Line, Sink
from sneps.english import Lexicon

from .body import DeliveryBody
from .world import Courier, House, HouseSpec, Parcel

__all__ = ["COMMANDS", "HERE", "SCENARIO", "build", "main"]

HERE = Path(__file__).parent

SCENARIO = HouseSpec(
    battery=40.0,
    parcels=(Parcel("parcel", room="kitchen", to="office"),),
    couriers=(
        # Rings while the robot charges after its battery went low on the way to the office.
        Courier(Parcel("letter", room="hall", to="bedroom"), at=40.0),
        # Rings while it takes the letter to the bedroom.
        Courier(Parcel("box", room="hall", to="kitchen"), after="Go(bedroom)", delay=6.0),
    ),
)
"""The story of the transcript: three kinds of interrupt (see the README of the example)."""

COMMANDS = (
    "Deliver the parcel.",
    "Where are you?",
    "Answering the door has higher priority than delivering the letter.",
    "Deliver the letter.",
    "Deliver the box.",
    "Has the letter been delivered?",
)


def build(
    spec: HouseSpec = SCENARIO,
    *,
    line: Line | None = None,
    events: Sink | IO[str] | None = None,
    knowledge: Iterable[str | Path] = (),
) -> tuple[Agent, House]:
    """The robot in its house, ready to be told things. ``knowledge`` adds SNePSLOG files
    (checked: an act nothing can do is refused with its line)."""
    env = simpy.Environment()
    house = House(spec, env)
    body = DeliveryBody(house, env)
    base = HERE / "robot.snepslog"
    agent = Agent(
        [base, *knowledge],
        Lexicon.load(HERE / "lexicon.toml"),
        body,
        line=line,
        events=events,
        checked=lambda name: name != str(base),
        due=house.due,
        end_fields=house.snapshot,
    )
    house.on_line = agent.world_line
    return agent, house


def main(argv: list[str] | None = None) -> int:
    """Print the transcript of :data:`COMMANDS` in :data:`SCENARIO`."""
    import argparse
    import sys

    from sneps.agent import transcript
    from sneps.errors import SnepsError

    parser = argparse.ArgumentParser(prog="python -m examples.delivery",
                                     description="The delivery robot's story, in two voices.")
    parser.add_argument("--say", action="append", help="an English command (replaces the story's)")
    parser.add_argument("--events", help="write the event log (JSON Lines) to this file")
    parser.add_argument("--kb", action="append", default=[], help="more SNePSLOG knowledge")
    args = parser.parse_args(argv)
    out: Any = open(args.events, "w", encoding="utf-8") if args.events else None
    try:
        agent, _ = build(line=transcript(sys.stdout), events=out, knowledge=args.kb)
    except SnepsError as err:
        sys.stderr.write(err.format() + "\n")
        return 2
    try:
        status = agent.run(args.say or COMMANDS)
    finally:
        if out is not None:
            out.close()
    print(f"-- {status}: " + "; ".join(f"{t.text} {t.status}" for t in agent.tasks))
    return 0
