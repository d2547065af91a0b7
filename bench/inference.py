"""The knowledge level's speed: a chain of rules, forward and backward, and ground questions.

The chain is ``all(x)(Pi(x) => Pi+1(x))`` for i = 1..N with the fact ``P1(a)``.

- forward: time to forward-chain ``P1(a)!`` to ``PN+1(a)``;
- backward: time to answer ``PN+1(a)?`` from ``P1(a)`` alone;
- ground: time of a ground question against 100,000 facts ``F(ai, bi)``.

SNePS 2.8 under SBCL, measured on this machine (issue 2): 0.17 s CPU for the backward query
through 100 rules, 2.2 s to forward-chain them. The figures printed here are CPU seconds
(best of a few runs) and the ratio to the 100-rule figure, to show how the cost grows.
"""

from __future__ import annotations

import time
from collections.abc import Callable

from sneps.inference import Reasoner
from sneps.snepslog import parse
from sneps.terms import Term, app, entail, forall, sym, var

SNEPS28 = {"forward": 2.2, "backward": 0.17}  # seconds for the 100-rule chain


def chain(n: int) -> tuple[Reasoner, Term, Term]:
    """A reasoner holding the n-rule chain; returns it, P1(a) and Pn+1(a)."""
    x = var("x")
    r = Reasoner()
    for i in range(1, n + 1):
        r.tell(forall([x], entail([app(f"P{i}", x)], [app(f"P{i + 1}", x)])))
    a = sym("a")
    return r, app("P1", a), app(f"P{n + 1}", a)


def best(setup: Callable[[], Callable[[], object]], repeat: int = 3) -> float:
    """The smallest CPU time of ``repeat`` runs, each on a fresh ``setup()``."""
    times = []
    for _ in range(repeat):
        job = setup()
        t0 = time.process_time()
        job()
        times.append(time.process_time() - t0)
    return min(times)


def forward(n: int) -> float:
    """CPU seconds to derive the end of a chain of ``n`` rules by forward inference."""
    def setup() -> Callable[[], object]:
        r, first, last = chain(n)

        def job() -> None:
            r.tell(first, forward=True)
            assert r.kb.believes(last)

        return job

    return best(setup)


def backward(n: int) -> float:
    """CPU seconds to answer the end of a chain of ``n`` rules by backward inference."""
    def setup() -> Callable[[], object]:
        r, first, last = chain(n)
        r.tell(first)

        def job() -> None:
            assert r.ask(last) == [last]

        return job

    return best(setup)


def ground(facts: int = 100_000, queries: int = 20_000) -> tuple[float, float]:
    """Microseconds per ground question, believed and not believed, among ``facts`` facts."""
    r = Reasoner()
    for i in range(facts):
        r.tell(app("F", sym(f"a{i}"), sym(f"b{i}")))
    hits = [app("F", sym(f"a{i}"), sym(f"b{i}")) for i in range(0, facts, facts // 100)]
    misses = [app("F", sym(f"a{i}"), sym(f"c{i}")) for i in range(0, facts, facts // 100)]
    out = []
    for qs in (hits, misses):
        t0 = time.perf_counter()
        for k in range(queries):
            r.ask(qs[k % len(qs)])
        out.append((time.perf_counter() - t0) / queries * 1e6)
    return out[0], out[1]


def main() -> None:
    """Print the inference benchmarks: chains of rules, parsing, ground questions."""
    print("Inference: a chain of N rules all(x)(Pi(x) => Pi+1(x)), CPU seconds")
    print(
        f"{'N':>7} {'forward':>10} {'x N=100':>8} {'vs SNePS':>9} {'backward':>10} {'x N=100':>8} "
        f"{'vs SNePS':>9}"
    )
    base: dict[str, float] = {}
    for n in (100, 1_000, 10_000):
        f, b = forward(n), backward(n)
        base.setdefault("f", f)
        base.setdefault("b", b)
        vs_f = f"{SNEPS28['forward'] / f:8.0f}x" if n == 100 else ""
        vs_b = f"{SNEPS28['backward'] / b:8.0f}x" if n == 100 else ""
        print(
            f"{n:>7} {f:>10.4f} {f / base['f']:>8.1f} {vs_f:>9} {b:>10.4f} {b / base['b']:>8.1f} "
            f"{vs_b:>9}"
        )
    text = "\n".join(f"P{i}(a{i})." for i in range(10_000))
    parse("warm(up).")
    t0 = time.process_time()
    assert len(parse(text)) == 10_000
    print(
        f"parsing 10,000 facts of SNePSLOG: {time.process_time() - t0:.3f} s (goal: well under 2 s)"
    )
    hit, miss = ground()
    print(f"ground question among 100,000 facts: {hit:.2f} us believed, {miss:.2f} us not believed")
    print(
        "(goals: 1,000 rules forward < 0.2 s, backward < 0.05 s, linear growth; ground in "
        "microseconds)"
    )
