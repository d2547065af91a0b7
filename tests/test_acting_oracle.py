"""Every decision of the executive, checked against an oracle written from Definitions 4.1-4.4.

Random knowledge: a command whose plan nests cascades and snsequences of primitive and
complex acts, preconditions achieved by GoalPlans, ``wheneverdo`` policies on percepts the
scripted body delivers at random times (or perceives as an act ends), "Stop." at a random
time, and priorities ``Holds(p-higher(a, b), NOW)`` between acts of every level, complex acts
included. Every act name is used once, so what each act is done for is known from the
knowledge alone: the act
whose plan it is part of, the act whose precondition it achieves, up to the command or
policy. The oracle below knows nothing of the executive (it does not import
``sneps.acting.priority``); it reads the paper:

- Definition 4.4: the set decided over holds the on-going acts (Σ ∪ Π);
- Definition 4.1: ``a1 >p a2`` iff an act on the chain of first elements of ``a1``, or an
  act one of those is done for (an act done for another stands for it), is p-higher than
  such an act of ``a2``;
- Definition 4.2: the top acts A_T (clause 1 for a cascade p-higher than every other act,
  clause 2 for acts nothing is above, clause 3 the first element of a cascade nothing is
  above);
- Definition 4.3 and the revised p-do-all: an on-going act is stopped exactly when it falls
  in the rest A_⊥.

Two documented choices of the executive are taken as given: priorities that form a cycle
among acts of a decision are ignored among those acts (``docs/acting.md``), and the "ready
first" pairs the executive adds between acts no priority ranks (beyond the paper) are read
from the decision as observed.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any

import pytest
import simpy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sneps.acting.executive import Decided, Executive
from sneps.acting.scripted import ActScript, ScriptedBody
from sneps.inference import Reasoner
from sneps.snepslog import parse, parse_term
from sneps.terms import App, Term

MODALITIES = ["arm", "wheels", "speech"]


@dataclass
class World:
    """Random knowledge, a body's script, percepts, and what each act is done for."""

    kb: list[str] = field(default_factory=list)
    acts: dict[str, ActScript] = field(default_factory=dict)
    parent: dict[str, str] = field(default_factory=dict)  # a term -> the act it is done for
    named: list[str] = field(default_factory=list)  # the acts priorities may name
    percepts: list[tuple[int, str]] = field(default_factory=list)
    command: str = ""
    pairs: list[tuple[str, str]] = field(default_factory=list)
    stop_at: int | None = None  # the user says "Stop."

    def text(self) -> str:
        return "\n".join(self.kb) + "\n"


def _canon(text: str) -> str:
    return str(parse_term(text))


@st.composite
def worlds(draw: Any) -> World:
    w = World()
    counter = itertools.count()
    events = [f"E{i}" for i in range(draw(st.integers(0, 3)))]

    def primitive(with_pre: bool = True) -> str:
        name = f"P{next(counter)}"
        then = [draw(st.sampled_from(events))] if events and draw(st.integers(0, 4)) == 0 else []
        w.acts[name] = ActScript(
            draw(st.sampled_from(MODALITIES)), draw(st.integers(1, 4)), then=then
        )
        w.named.append(name)
        if with_pre:
            precondition(name)
        return name

    def precondition(name: str) -> None:
        if draw(st.integers(0, 3)) != 0:
            return
        p = f"Ready-{name}"
        step = primitive(with_pre=False)
        w.acts[step].then.append(p)
        w.kb.append(f"Precondition({name}, {p}).")
        w.kb.append(f"GoalPlan({p}, {step}).")
        if draw(st.booleans()):
            w.kb.append(f"Goal({step}, {p}).")
        w.parent[step] = name

    def act(depth: int) -> str:
        if depth <= 0 or draw(st.integers(0, 2)) == 0:
            return primitive()
        return complex_act(depth)

    def complex_act(depth: int) -> str:
        name = f"C{next(counter)}"
        w.named.append(name)
        parts = [act(depth - 1) for _ in range(draw(st.integers(1, 3)))]
        control = draw(st.sampled_from(["cascade", "snsequence"]))
        plan = _canon(f"{control}({', '.join(parts)})")
        w.kb.append(f"ActPlan({name}, {plan}).")
        w.parent[plan] = name
        for i in range(1, len(parts)):  # the rests of the plan are parts of it
            w.parent[_canon(f"{control}({', '.join(parts[i:])})")] = plan
        for part in parts:
            w.parent[part] = plan
        precondition(name)
        return name

    w.command = complex_act(draw(st.integers(1, 3)))
    for e in events:
        w.kb.append(f"wheneverdo({e}, {act(draw(st.integers(0, 1)))}).")
        for _ in range(draw(st.integers(0, 2))):
            w.percepts.append((draw(st.integers(0, 20)), e))
    names = w.named
    w.pairs = draw(st.lists(
        st.tuples(st.sampled_from(names), st.sampled_from(names)).filter(lambda p: p[0] != p[1]),
        max_size=8, unique=True))
    for a, b in w.pairs:
        w.kb.append(f"Holds(p-higher({a}, {b}), NOW).")
    w.stop_at = draw(st.none() | st.integers(1, 20))
    return w


# ---------------------------------------------------------------------- the oracle


def _is_cascade(a: Term) -> bool:
    return isinstance(a, App) and a.functor == "cascade" and len(a.args) > 0


def _heads(a: Term) -> list[Term]:
    """``a``, its first element if it is a cascade, that one's first element, ..."""
    out = [a]
    while _is_cascade(out[-1]):
        head = out[-1]
        assert isinstance(head, App)
        out.append(head.args[0])
    return out


def _up(w: World, a: str) -> list[str]:
    """``a`` and every act it is done for, from the knowledge alone."""
    out = [a]
    while out[-1] in w.parent:
        out.append(w.parent[out[-1]])
    return out


def _stands(w: World, a: Term) -> set[str]:
    """What ``a`` is compared as.

    The acts of its chain of first elements and what they are done for (Definition 4.1, with
    an act done for another standing for it).
    """
    return {x for h in _heads(a) for x in _up(w, str(h))}


def _reach(edges: dict[int, set[int]], i: int) -> set[int]:
    seen: set[int] = set()
    stack = [i]
    while stack:
        for j in edges.get(stack.pop(), ()):
            if j not in seen:
                seen.add(j)
                stack.append(j)
    return seen


@dataclass(frozen=True)
class Expected:
    top: set[str]
    stopped: set[str]


def oracle(w: World, acts: tuple[Term, ...], ongoing: tuple[Term, ...],
           ready: tuple[tuple[Term, Term], ...],
           ties: tuple[tuple[Term, Term], ...] = ()) -> Expected:
    told = set(w.pairs)
    direct = told | {(str(a), str(b)) for a, b in ready}
    stands = [_stands(w, a) for a in acts]
    n = len(acts)
    # Definition 4.1 (the ready-first pairs rank the acts they name directly).
    edges: dict[int, set[int]] = {}
    for i, j in itertools.permutations(range(n), 2):
        if any((x, y) in told for x in stands[i] for y in stands[j]) or \
                (str(acts[i]), str(acts[j])) in direct:
            edges.setdefault(i, set()).add(j)
    # Acts whose priorities form a cycle are treated as equal among themselves.
    reach = {i: _reach(edges, i) for i in range(n)}
    for i in list(edges):
        edges[i] = {j for j in edges[i] if i not in reach[j]}
    # Beyond the paper: of acts of a cycle that need one modality, the one chosen in the
    # tie before goes first (the executive's ``ties``, as it gives the ready-first pairs).
    index = {str(a): i for i, a in enumerate(acts)}
    for a, b in ties:
        edges.setdefault(index[str(a)], set()).add(index[str(b)])
    dominated = {j for js in edges.values() for j in js}
    top: set[str] = set()
    for i, a in enumerate(acts):
        if _is_cascade(a) and n > 1 and all((str(a), str(d)) in direct for d in acts if d is not a):
            top.add(str(a))  # Definition 4.2, clause 1
        elif i in dominated:
            continue
        elif _is_cascade(a):
            assert isinstance(a, App)
            top.add(str(a.args[0]))  # clause 3
        else:
            top.add(str(a))  # clause 2
    # The revised p-do-all: an on-going act in the rest A_⊥ is stopped.
    stopped = {str(o) for o in ongoing if str(o) not in top}
    return Expected(top, stopped)


# ---------------------------------------------------------------------- running


def run(w: World) -> tuple[list[Decided], list[bool], Executive]:
    env = simpy.Environment()
    body = ScriptedBody(env, dict(w.acts))
    reasoner = Reasoner()
    for c in parse(w.text()):
        assert c.term is not None
        reasoner.tell(c.term, forward=c.kind == "assert-forward")
    ex = Executive(reasoner, body, seed=3)
    body.executive = ex
    seen: list[Decided] = []
    ex.observe_decisions(seen.append)
    results: list[bool] = []
    ex.perform(parse_term(w.command), results.append)
    for t, e in w.percepts:
        body.at(t, [e], [])
    if w.stop_at is not None:
        def stop(at: int = w.stop_at) -> Any:
            yield env.timeout(at)
            ex.stop_everything()
        env.process(stop())
    body.run(until=500)
    return seen, results, ex


# Slow: 150 random worlds, each run to its end and checked decision by decision.
@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(worlds())
def test_every_decision_stops_exactly_the_ongoing_acts_whose_purpose_falls_in_the_rest(
    w: World,
) -> None:
    seen, _results, _ex = run(w)
    for k, d in enumerate(seen):
        acts = d.decision.acts
        assert {str(o) for o in d.ongoing} <= {str(a) for a in acts}, f"decision {k}: Π ⊄ A"
        expected = oracle(w, acts, d.ongoing, d.ready_first, d.decision.ties)
        where = (f"decision {k} over {[str(a) for a in acts]} (on-going "
                 f"{[str(o) for o in d.ongoing]}):\n{w.text()}")
        assert {str(a) for a in d.decision.top} == expected.top, "top acts of " + where
        assert {str(a) for a in d.stopped} == expected.stopped, "stopped acts of " + where


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(worlds())
def test_an_ongoing_act_is_done_for_every_act_it_serves_in_the_knowledge(w: World) -> None:
    seen, _, _ = run(w)
    for k, d in enumerate(seen):
        for o in d.ongoing:
            missing = [a for a in _up(w, str(o)) if a in w.named and a not in
                       {str(x) for x in d.done_for.get(o, ())}]
            assert not missing, (f"decision {k}: {o} is not done for {missing} "
                                 f"(chain {[str(x) for x in d.done_for.get(o, ())]}):\n{w.text()}")


# Slow: 100 random worlds, each run to its end.
@pytest.mark.slow
@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(worlds())
def test_a_command_hears_of_its_end_once(w: World) -> None:
    _, results, ex = run(w)
    assert len(results) <= 1, f"told {results}:\n{w.text()}"
    if ex.idle():
        assert len(results) == 1, f"never told:\n{w.text()}"
