"""Interrupt latency in the UXO agent: a battery-low percept to the stop of Search, CPU.

The whole agent (:class:`uxo.mission.Mission`) clears generated fields whose robot drains
its battery fast, so that the battery goes low many times while the robot is searching.
Each time, the knowledge's policy on ``Battery-low`` makes the executive stop ``Search``
(a recharge has the higher priority). The latency measured is the CPU time
(``time.process_time``) from the moment the body delivers the instant's percepts holding
``Battery-low`` to the executive (:meth:`Executive.perceive`) to the moment the executive
tells the body to stop ``Search`` (:meth:`RobotBody.stop`): forward inference on the
percept, the policies it triggers, the decision among the acts, the stop. Reported as
p50, p99 and max over all the interrupts (the first of each field, whose questions are
asked afresh, included; the p99 of the others is shown too); the goal is a p99 under 0.3 ms.

``python -m bench latency``, or ``python -m bench.latency [--missions N] [--objects N]
[--calls]``; with ``--calls``, the Python calls of the first interrupt of each field and the
median of the others are printed too (:func:`calls`: a measure the machine's load does not
change).
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from typing import Any

from sneps.terms import Term, act_name, sym

__all__ = ["GOAL_P99", "calls", "interrupts", "main", "measure", "percentile", "section"]

GOAL_P99 = 0.3e-3
"""The goal of issue 17: p99 of the latency under 0.3 ms of CPU."""

BATTERY_LOW = sym("Battery-low")


def _scenario(objects: int, seed: int) -> Any:
    """A generated field whose robot's battery goes low every few minutes of searching."""
    from uxo.world import RobotSpec
    from uxo.world.generate import generate_field

    size = 300.0
    robot = RobotSpec(
        start=(size / 2, -12.5), speed=2.0, turn_rate=180.0, battery=100.0, battery_low=30.0,
        drain_per_metre=0.04, drain_per_second=0.02, recharge_rate=5.0,
    )
    return generate_field(objects, seed=seed, size=size, robot=robot)


def interrupts(objects: int = 600, seed: int = 1) -> dict[str, Any]:
    """Clear one field; the latency of each battery-low that stopped a Search (seconds).

    Also the low readings that came while no Search was on-going (not counted).
    """
    from uxo.mission import Mission

    m = Mission(_scenario(objects, seed))
    ex, body = m.executive, m.body
    assert body is not None
    clock = time.process_time
    started: list[float] = []
    latencies: list[float] = []
    other = 0
    perceive, stop = ex.perceive, body.stop

    def timed_perceive(
        beliefs: Any = (), retractions: Any = (), settle: bool = True
    ) -> None:
        nonlocal other
        beliefs = list(beliefs)
        if BATTERY_LOW in beliefs:
            if any(act_name(a) == "Search" for a in ex.ongoing()):
                started.append(clock())
            else:
                other += 1
        try:
            perceive(beliefs, retractions, settle)
        finally:
            started.clear()

    def timed_stop(act: Term) -> None:
        if started and act_name(act) == "Search":
            latencies.append(clock() - started.pop())
        stop(act)

    ex.perceive = timed_perceive  # type: ignore[method-assign]
    body.stop = timed_stop  # type: ignore[method-assign]
    status = m.run(["Clear the field."])
    assert status == "done", status
    return {"latencies": latencies, "other": other, "sim": float(m.env.now)}


def calls(objects: int = 300, seed: int = 1) -> list[int]:
    """The Python calls made from each battery-low percept to the stop of Search.

    A measure of the work of an interrupt that does not depend on the machine's load (the
    same code gives the same counts).
    """
    from uxo.mission import Mission

    m = Mission(_scenario(objects, seed))
    ex, body = m.executive, m.body
    assert body is not None
    counts: list[int] = []
    n = [0]
    on = [False]

    def count(frame: Any, event: str, arg: Any) -> None:
        if event in ("call", "c_call"):
            n[0] += 1

    perceive, stop = ex.perceive, body.stop

    def counted_perceive(beliefs: Any = (), retractions: Any = (), settle: bool = True) -> None:
        beliefs = list(beliefs)
        if BATTERY_LOW in beliefs and any(act_name(a) == "Search" for a in ex.ongoing()):
            n[0], on[0] = 0, True
            sys.setprofile(count)
        try:
            perceive(beliefs, retractions, settle)
        finally:
            if on[0]:
                sys.setprofile(None)
                on[0] = False

    def counted_stop(act: Term) -> None:
        if on[0] and act_name(act) == "Search":
            sys.setprofile(None)
            on[0] = False
            counts.append(n[0])
        stop(act)

    ex.perceive = counted_perceive  # type: ignore[method-assign]
    body.stop = counted_stop  # type: ignore[method-assign]
    assert m.run(["Clear the field."]) == "done"
    return counts


def percentile(xs: list[float], p: float) -> float:
    """The ``p``-th percentile of ``xs`` (nearest rank)."""
    s = sorted(xs)
    k = max(0, min(len(s) - 1, math.ceil(p / 100 * len(s)) - 1))
    return s[k]


def measure(missions: int = 6, objects: int = 600) -> dict[str, Any]:
    """Run ``missions`` fields (seeds 1, 2, ...); p50, p99, max of every interrupt (seconds)."""
    lat: list[float] = []
    warm: list[float] = []  # but the first of each mission (its questions asked afresh)
    other = 0
    for seed in range(1, missions + 1):
        r = interrupts(objects, seed)
        lat.extend(r["latencies"])
        warm.extend(r["latencies"][1:])
        other += r["other"]
    assert lat, "no battery-low came during a Search"
    return {
        "n": len(lat), "p50": statistics.median(lat), "p99": percentile(lat, 99),
        "max": max(lat), "p99_warm": percentile(warm or lat, 99), "other": other,
        "missions": missions, "objects": objects,
    }


def _print(r: dict[str, Any]) -> None:
    verdict = "met" if r["p99"] < GOAL_P99 else "not met"
    print(
        f"Interrupt latency (battery-low percept to the stop of Search, CPU): {r['n']} "
        f"interrupts in {r['missions']} fields of {r['objects']} objects; "
        f"p50 {r['p50'] * 1e3:.3f} ms, p99 {r['p99'] * 1e3:.3f} ms, max {r['max'] * 1e3:.3f} ms "
        f"(goal p99 < {GOAL_P99 * 1e3:.1f} ms: {verdict}); p99 without the first interrupt of "
        f"each field {r['p99_warm'] * 1e3:.3f} ms",
        flush=True,
    )


def section(res: Any, sizes: Any) -> None:
    """The interrupt latency's row of the side-by-side table (``bench.report``)."""
    from bench.report import Ratio

    r = measure() if sizes.repeat > 1 else measure(1, 100)
    _print(r)
    res.figures["latency"] = r
    res.ratios.append(Ratio(
        "interrupt latency", "battery-low to the stop of Search, p99 CPU", "s", r["p99"],
        GOAL_P99, "the goal, 0.3 ms", GOAL_P99 / r["p99"], ">= 1",
        f"p50 {r['p50'] * 1e3:.3f} ms, max {r['max'] * 1e3:.3f} ms, {r['n']} interrupts",
    ))


def main(argv: list[str] | None = None) -> int:
    """Print the latency of the interrupts: p50, p99, max, and the goal."""
    ap = argparse.ArgumentParser(prog="python -m bench.latency", description=__doc__.split("\n")[0])
    ap.add_argument("--missions", type=int, default=6, help="fields cleared (default 6)")
    ap.add_argument("--objects", type=int, default=600, help="objects a field (default 600)")
    ap.add_argument("--calls", action="store_true",
                    help="also the calls of each field's first interrupt and of the others")
    args = ap.parse_args([] if argv is None else argv)
    _print(measure(args.missions, args.objects))
    if args.calls:
        for seed in range(1, args.missions + 1):
            c = calls(args.objects, seed)
            later = statistics.median(c[1:]) if len(c) > 1 else float("nan")
            print(f"field {seed}: {len(c)} interrupts; calls of the first {c[0]:,}, "
                  f"median of the others {later:,.0f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
