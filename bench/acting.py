"""The executive's speed: one p-do-all decision over N acts, and a preempt-and-resume run.

- decision: N acts ``A1..AN`` whose priorities are deduced from a rule,
  ``all(x, y)(Before(x, y) => Holds(p-higher(x, y), NOW))``, with ``Before(Ai, Ai+1)``: one
  query finds the N-1 priorities, then Definitions 4.1 to 4.4 split the set. Cold is the
  first decision (the priorities are derived), warm a later one (they are believed).
- run: a durative 4-step task, ``cascade(Step1, ..., Step4)``, repeatedly interrupted by an
  alarm whose handler has higher priority (deduced from a rule), then resumed. Reports
  decisions per second of CPU time and tasks completed.
"""

from __future__ import annotations

import itertools
import time
from typing import Any

import simpy

from sneps.acting.executive import Executive
from sneps.acting.scripted import ActScript, ScriptedBody
from sneps.inference import Reasoner
from sneps.snepslog import parse
from sneps.terms import Term, app, sym


def load(r: Reasoner, text: str) -> None:
    """Tell ``r`` every command of the SNePSLOG ``text``."""
    for c in parse(text):
        assert c.term is not None
        r.tell(c.term)


def decision(n: int, repeat: int = 5) -> tuple[float, float]:
    """Seconds for the first decision over n acts and for a later one."""
    r = Reasoner()
    load(r, "all(x, y)(Before(x, y) => Holds(p-higher(x, y), NOW)).")
    acts: list[Term] = [sym(f"A{i}") for i in range(n)]
    for a, b in itertools.pairwise(acts):
        r.tell(app("Before", a, b))
    ex = Executive(r)
    t0 = time.process_time()
    d = ex.prioritize(acts)
    cold = time.process_time() - t0
    assert d.top == (acts[0],)
    warm = float("inf")
    for _ in range(repeat):
        t0 = time.process_time()
        ex.prioritize(acts)
        warm = min(warm, time.process_time() - t0)
    return cold, warm


TASK = """
wheneverdo(Alarm, Handle).
all(s)(Step(s) => Holds(p-higher(Handle, s), NOW)).
Step({Step1, Step2, Step3, Step4}).
ActPlan(Task, cascade(Step1, Step2, Step3, Step4, Task)).
"""


def preempt_and_resume(alarms: int = 2_000) -> dict[str, Any]:
    """A task of four 3-second steps, with an alarm every 5 seconds handled in 1 second."""
    env = simpy.Environment()
    steps = {f"Step{i}": ActScript("locomotion", 3) for i in range(1, 5)}
    body = ScriptedBody(env, {**steps, "Handle": ActScript("speech", 1, unless=["Alarm"])})
    r = Reasoner()
    load(r, TASK)
    ex = Executive(r, body)
    body.executive = ex
    alarm = app("Alarm")

    def alarms_proc() -> Any:
        for _ in range(alarms):
            yield env.timeout(5)
            ex.perceive([alarm])

    env.process(alarms_proc())
    ex.perform(sym("Task"))
    t0 = time.process_time()
    env.run(until=alarms * 5 + 1)
    cpu = time.process_time() - t0
    completed = sum(1 for _, p, a in body.log if p == "end" and a == "Step4")
    stops = sum(1 for _, p, _ in body.log if p == "stop")
    return {
        "decisions": ex.decisions,
        "cpu": cpu,
        "tasks": completed,
        "stops": stops,
        "alarms": alarms,
    }


def main() -> None:
    """Print the acting benchmarks: the decision over N acts, then preempt-and-resume."""
    print("Acting: one p-do-all decision over N acts, priorities deduced from a rule (CPU ms)")
    print(f"{'N':>6} {'cold':>9} {'warm':>9} {'warm/N us':>10}")
    for n in (10, 100, 1_000):
        cold, warm = decision(n)
        print(f"{n:>6} {cold * 1e3:>9.3f} {warm * 1e3:>9.3f} {warm / n * 1e6:>10.2f}")
    run = preempt_and_resume()
    rate = run["decisions"] / run["cpu"] if run["cpu"] else float("inf")
    print(
        f"preempt-and-resume: {run['alarms']} alarms, {run['decisions']} decisions, "
        f"{run['stops']} stops, {run['tasks']} tasks completed; "
        f"{rate:,.0f} decisions per CPU second"
    )
