"""The world's own speed: a scripted controller (no reasoning) clears a generated field.

``python bench/world.py [N]`` (default N = 1000 objects, about 30 % of them UXOs). Prints
the wall-clock and CPU time of the simulation (best of a few runs), the simulated time,
and the number of SimPy events, world lines and percepts. The target (issue 4) is under a
second of wall time for 1,000 objects: the floor against which the agent's reasoning
overhead is measured later.
"""

from __future__ import annotations

import sys
import time
from typing import Any


def run_once(n: int, seed: int = 1) -> dict[str, Any]:
    """Clear a generated field of ``n`` objects; the figures of that one run."""
    import simpy

    from uxo.world.controller import clear_field
    from uxo.world.generate import generate_field
    from uxo.world.world import World

    scenario = generate_field(n, seed=seed)
    counts = {"lines": 0, "percepts": 0}

    def on_line(t: float, s: str) -> None:
        counts["lines"] += 1

    def on_percept(t: float, k: str, d: dict[str, Any]) -> None:
        counts["percepts"] += 1

    wall0, cpu0 = time.perf_counter(), time.process_time()
    env = simpy.Environment()
    world = World(scenario, env, on_line, on_percept)
    proc = env.process(clear_field(world))
    events = 0
    while env.peek() != float("inf"):
        env.step()
        events += 1
    wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
    report = proc.value
    snap = world.snapshot()
    assert snap["uxo"]["in_field"] == 0 and snap["uxo"]["held"] == 0, snap["uxo"]
    assert not world.check_invariants()
    return {
        "wall": wall, "cpu": cpu, "sim": env.now, "events": events, **counts,
        "uxo": snap["uxo"]["total"], "delivered": report.uxo_delivered,
        "recharges": report.recharges, "battery_min": snap["battery_min"],
    }


def best_of(n: int, repeat: int = 3) -> dict[str, Any]:
    """The run of least wall time among ``repeat`` runs on ``n`` objects."""
    return min((run_once(n) for _ in range(repeat)), key=lambda r: r["wall"])


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its figures."""
    args = sys.argv[1:] if argv is None else argv
    n = int(args[0]) if args else 1000
    repeat = 3
    best = best_of(n, repeat)
    target = 1.0
    print(f"world: scripted clearing of a generated field of {n} objects "
          f"({best['uxo']} UXOs, {best['delivered']} delivered, {best['recharges']} recharges)")
    print(f"  simulated {best['sim']:.0f} s in {best['events']} SimPy events, "
          f"{best['lines']} world lines, {best['percepts']} percepts")
    print(f"  wall {best['wall']:.3f} s, CPU {best['cpu']:.3f} s (best of {repeat}); "
          f"target under {target:.1f} s: {best['wall'] / target:.2f} of it; "
          f"{best['events'] / best['wall']:,.0f} events/s")
    half, double = best_of(n // 2, repeat), best_of(n * 2, repeat)
    print(f"  growth, measured in this run: {n // 2} objects {half['wall'] / best['wall']:.2f}x, "
          f"{n} 1.00x, {n * 2} {double['wall'] / best['wall']:.2f}x the time of {n}")
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parent.parent / "src"))
    raise SystemExit(main())
