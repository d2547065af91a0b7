"""The peers: the same workloads in the systems a user would pick instead of ours.

Each peer is optional (``pip install -e '.[bench]'`` installs them all); :func:`available`
says whether one can be imported, and every function here imports its peer only when
called. All times are CPU seconds (``time.process_time``).

- ``py_trees`` (behaviour trees): :func:`pytrees_preempt`, the durative 4-step task
  interrupted by an alarm, with the "pick up where you left off" idiom (or restarting);
  :func:`pytrees_selector_tick`, one tick of a Selector over N prioritized branches.
- ``agentspeak`` (python-agentspeak, a BDI interpreter): :func:`agentspeak_count`, the
  recursive counting agent of its own benchmark.
- ``pyDatalog``: :func:`datalog_chain`, the chain of N rules, and :func:`datalog_facts`,
  grandparents over a tree of N ``parent`` facts.
"""

from __future__ import annotations

import gc
import importlib.util
import io
import operator
import time
from dataclasses import dataclass, field
from typing import Any

__all__ = [
    "PEERS",
    "agentspeak_count",
    "available",
    "datalog_chain",
    "datalog_facts",
    "pytrees_preempt",
    "pytrees_selector_tick",
    "version",
]

PEERS = {"py-trees": "py_trees", "agentspeak": "agentspeak", "pyDatalog": "pyDatalog"}
"""Distribution name -> module name."""


def available(module: str) -> bool:
    """Can ``module`` (``py_trees``, ``agentspeak``, ``pyDatalog``, ``matplotlib``) be imported?"""
    return importlib.util.find_spec(module) is not None


def version(distribution: str) -> str | None:
    """The installed version of a distribution, or None."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as _version

    try:
        return _version(distribution)
    except PackageNotFoundError:
        return None


# --------------------------------------------------------------------------- py-trees


@dataclass
class _World:
    """The simulated clock and the acts under way, shared by the behaviours of the tree.

    The tree only decides; acts take time in the world, as with our body.
    """

    now: int = 0
    ends: dict[str, int] = field(default_factory=dict)  # act -> when it will be done
    done: set[str] = field(default_factory=set)
    log: list[tuple[int, str, str]] = field(default_factory=list)

    def start(self, act: str, duration: int) -> None:
        self.done.discard(act)
        self.ends[act] = self.now + duration
        self.log.append((self.now, "start", act))

    def stop(self, act: str) -> None:
        self.done.discard(act)
        if self.ends.pop(act, None) is not None:
            self.log.append((self.now, "stop", act))

    def advance(self, to: int) -> list[str]:
        """Move the clock to ``to``; the acts that ended meanwhile, in order."""
        self.now = to
        ended = sorted((t, a) for a, t in self.ends.items() if t <= to)
        for _, a in ended:
            del self.ends[a]
            self.done.add(a)
            self.log.append((to, "end", a))
        return [a for _, a in ended]

    def next_end(self) -> int | None:
        return min(self.ends.values()) if self.ends else None


def _durative(world: _World, name: str, duration: int) -> Any:
    """A leaf that starts a durative act in the world and is RUNNING until it is done."""
    import py_trees

    class Durative(py_trees.behaviour.Behaviour):
        def initialise(self) -> None:
            world.start(self.name, duration)

        def update(self) -> py_trees.common.Status:
            if self.name in world.done:
                world.done.discard(self.name)
                return py_trees.common.Status.SUCCESS
            return py_trees.common.Status.RUNNING

        def terminate(self, new_status: py_trees.common.Status) -> None:
            if new_status == py_trees.common.Status.INVALID:
                world.stop(self.name)  # preempted: the act is stopped

    return Durative(name=name)


def pytrees_preempt(
    alarms: int = 2_000, resume: bool = True, every_second: bool = True
) -> dict[str, Any]:
    """The scenario of ``bench.acting.preempt_and_resume`` as a behaviour tree.

    A task of four 3-second steps, repeated for ever, and an alarm every 5 seconds whose
    handler (1 second, after which the alarm is over) has priority: the root is a
    ``Selector`` (no memory) over ``[Sequence(Alarm?, Handle), task]``. With ``resume`` the
    task is ``py_trees.idioms.pick_up_where_you_left_off`` (done steps are skipped; the
    interrupted one starts again, as in our executive); without, a plain ``Sequence`` that
    restarts from Step1 after each interrupt. With ``every_second`` the tree is ticked once
    per simulated second (the usual fixed-rate loop, 1 s being the resolution the scenario
    needs); otherwise only when something happens (an alarm, an act's end), the fewest
    ticks that play the same timeline. Returns the ticks, CPU time, tasks completed.
    """
    import py_trees

    py_trees.blackboard.Blackboard.clear()
    world = _World()
    steps = [_durative(world, f"Step{i}", 3) for i in range(1, 5)]
    if resume:
        task = py_trees.idioms.pick_up_where_you_left_off(name="Task", tasks=steps)
    else:
        task = py_trees.composites.Sequence(name="Task", memory=True, children=steps)
    alarm = py_trees.behaviours.CheckBlackboardVariableValue(
        name="Alarm?",
        check=py_trees.common.ComparisonExpression(
            variable="alarm", value=True, operator=operator.eq
        ),
    )
    handler = py_trees.composites.Sequence(
        name="Handler", memory=False, children=[alarm, _durative(world, "Handle", 1)]
    )
    root = py_trees.composites.Selector(name="Root", memory=False, children=[handler, task])
    tree = py_trees.trees.BehaviourTree(root)
    board = py_trees.blackboard.Client(name="world")
    board.register_key(key="alarm", access=py_trees.common.Access.WRITE)
    board.alarm = False

    end = alarms * 5 + 1
    next_alarm = 5
    ticks = 0
    t0 = time.process_time()
    now = 0
    while now < end:
        for act in world.advance(now):
            if act == "Handle":
                board.alarm = False  # the handler's effect: the alarm is over
        if next_alarm <= now and next_alarm <= alarms * 5:
            board.alarm = True
            next_alarm += 5
        tree.tick()
        ticks += 1
        if every_second:
            now += 1
        elif root.status == py_trees.common.Status.SUCCESS:
            continue  # the task is over: it starts again at once, as ours does
        else:
            nxt = world.next_end()
            candidates = [
                t for t in (nxt, next_alarm if next_alarm <= alarms * 5 else None) if t is not None
            ]
            now = min(candidates) if candidates else end
    cpu = time.process_time() - t0
    tasks = sum(1 for _, phase, a in world.log if phase == "end" and a == "Step4")
    stops = sum(1 for _, phase, _ in world.log if phase == "stop")
    return {
        "ticks": ticks,
        "cpu": cpu,
        "tasks": tasks,
        "stops": stops,
        "alarms": alarms,
        "sim": end,
    }


def pytrees_selector_tick(n: int, last: bool = True, ticks: int = 200) -> float:
    """CPU seconds of one tick of a ``Selector`` (no memory) over ``n`` branches.

    Each branch is ``Sequence(Guard_i, Act_i)``, the priority being the order of the branches. With
    ``last`` only the lowest-priority guard holds (every guard is checked, the worst case); else the
    first one does (the best case). Best of three batches of ``ticks`` ticks.
    """
    import py_trees

    status = py_trees.common.Status

    class Guard(py_trees.behaviour.Behaviour):
        def __init__(self, name: str, ok: bool) -> None:
            super().__init__(name=name)
            self.ok = ok

        def update(self) -> py_trees.common.Status:
            return status.SUCCESS if self.ok else status.FAILURE

    class Running(py_trees.behaviour.Behaviour):
        def update(self) -> py_trees.common.Status:
            return status.RUNNING

    branches = []
    for i in range(n):
        ok = (i == n - 1) if last else (i == 0)
        branches.append(
            py_trees.composites.Sequence(
                name=f"B{i}", memory=False, children=[Guard(f"G{i}", ok), Running(f"A{i}")]
            )
        )
    tree = py_trees.trees.BehaviourTree(
        py_trees.composites.Selector(name="Root", memory=False, children=branches)
    )
    tree.tick()
    best = float("inf")
    for _ in range(3):
        t0 = time.process_time()
        for _ in range(ticks):
            tree.tick()
        best = min(best, (time.process_time() - t0) / ticks)
    return best


# --------------------------------------------------------------------------- agentspeak

COUNT_ASL = """
!count(0).
+!count(X) : X < {n} <- !count(X + 1).
+!count(X) <- +counted(X).
"""
"""python-agentspeak's counting benchmark: each goal ``!count(X)`` posts ``!count(X + 1)``
as a subgoal until ``n``; the last one believes ``counted(n)`` (checked)."""


def agentspeak_count(n: int) -> dict[str, Any]:
    """Count to ``n`` by subgoals in python-agentspeak.

    ``cpu`` excludes building the agent (parsing the program), as our figure excludes loading the
    knowledge base.
    """
    import agentspeak.runtime  # type: ignore[import-untyped, import-not-found, unused-ignore]
    import agentspeak.stdlib  # type: ignore[import-untyped, import-not-found, unused-ignore]

    source = io.StringIO(COUNT_ASL.format(n=n))
    source.name = "count"  # type: ignore[attr-defined, unused-ignore]
    env = agentspeak.runtime.Environment()
    agent = env.build_agent(source, agentspeak.stdlib.actions)
    t0 = time.process_time()
    env.run()
    cpu = time.process_time() - t0
    counted = [str(b) for bs in agent.beliefs.values() for b in bs]
    assert counted == [f"counted({n})"], counted
    return {"goals": n + 1, "cpu": cpu}


# --------------------------------------------------------------------------- pyDatalog


def datalog_chain(n: int, repeat: int = 3) -> float:
    """CPU seconds for pyDatalog to answer ``p{n+1}('a')`` through a chain of ``n`` rules.

    The chain is ``p{i+1}(X) <= p{i}(X)``, i = 1..n, from ``+ p1('a')`` (best of ``repeat``, each on
    a fresh program; loading the program is not counted).
    """
    from pyDatalog import pyDatalog  # type: ignore[import-untyped, import-not-found, unused-ignore]

    program = "\n".join(f"p{i + 1}(X) <= p{i}(X)" for i in range(1, n + 1)) + "\n+ p1('a')\n"
    best = float("inf")
    for _ in range(repeat):
        pyDatalog.clear()
        pyDatalog.load(program)
        t0 = time.process_time()
        answer = pyDatalog.ask(f"p{n + 1}('a')")
        best = min(best, time.process_time() - t0)
        assert answer is not None and answer.answers == [()], answer
    pyDatalog.clear()
    return best


def tree_edges(n: int) -> list[tuple[int, int]]:
    """``n`` parent edges of a binary tree: ``i // 2 -> i + 1``.

    Node k's children are 2k + 1 and 2k + 2.
    """
    return [(i // 2, i + 1) for i in range(n)]


def grandparents(n: int) -> int:
    """How many grandparent pairs :func:`tree_edges` ``(n)`` has."""
    children: dict[int, int] = {}
    for p, _ in tree_edges(n):
        children[p] = children.get(p, 0) + 1
    return sum(children.get(c, 0) for _, c in tree_edges(n))


def datalog_facts(n: int, queries: int = 1_000) -> dict[str, float]:
    """Grandparents over ``n`` facts ``parent(pi, pj)`` (a binary tree) in pyDatalog.

    ``load`` asserts the facts, ``ground`` answers ``queries`` questions ``grand('pk', Z)``, ``all``
    answers ``grand(X, Z)`` (every pair).
    """
    from pyDatalog import pyDatalog  # type: ignore[import-untyped, import-not-found, unused-ignore]

    pyDatalog.clear()
    edges = tree_edges(n)
    t0 = time.process_time()
    for p, c in edges:
        pyDatalog.assert_fact("parent", f"p{p}", f"p{c}")
    load = time.process_time() - t0
    pyDatalog.load("grand(X, Z) <= parent(X, Y) & parent(Y, Z)")
    queries = max(1, min(queries, n // 4))
    step = max(1, (n // 4) // queries)
    gc.collect()  # (as for ours: bench.ours.facts)
    t0 = time.process_time()
    for k in range(queries):
        pyDatalog.ask(f"grand('p{k * step}', Z)")
    ground = time.process_time() - t0
    t0 = time.process_time()
    answer = pyDatalog.ask("grand(X, Z)")
    every = time.process_time() - t0
    found = len(answer.answers) if answer is not None else 0
    assert found == grandparents(n), (found, grandparents(n))
    pyDatalog.clear()
    return {"load": load, "ground": ground / queries, "all": every, "answers": found}
