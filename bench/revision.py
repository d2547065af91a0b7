"""Belief revision's speed: a culprit found among 10,000 hypotheses (goal: under 50 ms).

The knowledge base holds 10,000 told facts ``F(ai)``, the rule ``all(x)(F(x) => G(x))`` and
every ``G(ai)`` derived from them; then ``~G(a5000)`` is told. SNeBR recognises the
contradiction, finds its nogood (``{F(a5000), the rule, ~G(a5000)}``), orders its hypotheses
(``null-order``, and ``explicit``, which asks ``IsLessEntrenched`` of each pair by inference),
removes the culprit with what rested on it, and believes its negation. The time is that of
``settle()``: detection is a listener, nothing is walked. Every run must meet the goal: the
median and the slowest of :data:`RUNS` are printed, and the verdict is the slowest's.

The memory rows hold N premises ``F(ai)`` with the rule, their N origin sets forced (as belief
revision or a listing forces them), for N = 10,000, 30,000 and 100,000, each in a process of
its own: the origin sets' own bytes per premise (deterministic), the process's maximum
resident set (and its growth while forcing), and the CPU time to compute them. All three
must grow linearly with N: origin sets as masks over one bit per hypothesis made them grow
as N^2 (59 MB at 10,000, 238 MB at 30,000). A last row forces the origin sets of a chain of
10,000 rules, the case where masks are cheaper (N^2/2 members in all). Run with
``python -m bench revision``.
"""

from __future__ import annotations

import gc
import json
import resource
import statistics
import subprocess
import sys
import time

from sneps.inference import Reasoner
from sneps.snebr import BeliefRevision
from sneps.snepslog import parse_term
from sneps.terms import Term, app, entail, forall, neg, sym, var

N = 10_000
GOAL_MS = 50.0
RUNS = 5
PREMISES = (10_000, 30_000, 100_000)  # the memory rows
BYTES_PER_PREMISE = 400  # the origin sets' own bytes allowed per premise, at any N
CHAIN = 10_000  # the rules of the chain whose origin sets are forced (dense masks)


def setup(order: str, n: int = N) -> tuple[Reasoner, BeliefRevision]:
    """A reasoner with many hypotheses and a rule, and its belief revision."""
    r = Reasoner()
    br = BeliefRevision(r.kb, holds=r.holds, ask=r.ask, mode="auto", tie_mode="auto", order=order)
    rule = parse_term("all(x)(F(x) => G(x))")
    for i in range(n):
        r.kb.assert_hypothesis(app("F", sym(f"a{i}")))
    r.tell(rule, forward=True)
    return r, br


def once(order: str, rule_least: bool = False) -> tuple[float, float]:
    """(CPU ms to find the culprit, CPU ms for the whole revision) for one contradiction."""
    r, br = setup(order)
    bad = neg(app("G", sym(f"a{N // 2}")))
    if rule_least:  # the rule goes, and with it the 10,000 beliefs derived from it
        rule = parse_term("all(x)(F(x) => G(x))")
        r.tell(app("IsLessEntrenched", rule, app("F", sym(f"a{N // 2}"))))
        r.tell(app("IsLessEntrenched", rule, bad))
    r.tell(bad)
    kb = r.kb
    removing = kb.remove_from_context
    spent: list[float] = []

    def timed(name: str, ps: object) -> list[object]:
        t = time.process_time()
        out = removing(name, ps)  # type: ignore[arg-type]
        spent.append(time.process_time() - t)
        return out  # type: ignore[return-value]

    kb.remove_from_context = timed  # type: ignore[assignment,method-assign]
    t0 = time.process_time()
    done = br.settle()
    total = time.process_time() - t0
    assert len(done) == 1 and len(done[0].culprits) == 1
    return (total - sum(spent)) * 1000, total * 1000


def forced(n: int) -> dict[str, float]:
    """N premises and the rule, their origin sets forced (see :func:`measured`)."""
    r, _ = setup("null-order", n)
    return measured(r, app("G", sym("a0")), n)


def forced_chain(n: int) -> dict[str, float]:
    """A chain of N rules forward-chained, its origin sets (1, 2, ... N rules) forced."""
    x = var("x")
    r = Reasoner()
    for i in range(1, n + 1):
        r.tell(forall([x], entail([app(f"P{i}", x)], [app(f"P{i + 1}", x)])))
    r.tell(app("P1", sym("a")), forward=True)
    return measured(r, app(f"P{n + 1}", sym("a")), n)


def measured(r: Reasoner, p: Term, n: int) -> dict[str, float]:
    """Force the origin sets of ``r``'s beliefs: their bytes, max RSS (and growth), CPU ms."""
    gc.collect()
    before = max_rss_mb()
    t0 = time.process_time()
    r.kb.holds_in(p, ())  # (forces every origin set, as a listing does)
    cpu = time.process_time() - t0
    after = max_rss_mb()
    return {"n": n, "bytes": r.kb.origin_set_bytes(), "rss_mb": after, "grew_mb": after - before,
            "cpu_ms": cpu * 1000}


def max_rss_mb() -> float:
    """This process's maximum resident set so far, in MiB.

    Linux's ``VmHWM``: ``ru_maxrss`` survives ``exec``, so a child would report its parent's.
    """
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            for line in status:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024
    except OSError:
        pass
    scale = 1 if sys.platform == "darwin" else 1024  # (ru_maxrss: bytes on macOS, else KiB)
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * scale / 2**20


def forced_apart(n: int, what: str = "forced") -> dict[str, float]:
    """:func:`forced` (or ``forced_chain``) in a process of its own (its own max RSS)."""
    done = subprocess.run([sys.executable, "-m", "bench.revision", what, str(n)],
                          capture_output=True, text=True, check=True)
    row: dict[str, float] = json.loads(done.stdout)
    return row


def main() -> None:
    """Time each entrenchment order's revision, measure the forced origin sets, print both."""
    print(f"Belief revision: a culprit among {N:,} hypotheses (goal: under {GOAL_MS:.0f} ms"
          f" in every run; CPU, median and slowest of {RUNS})")
    for order, rule_least, what in (
        ("null-order", False, "culprit F(a5000), 1 belief withdrawn"),
        ("explicit", False, "culprit F(a5000), 1 belief withdrawn"),
        ("explicit", True, "culprit the rule, 10,000 beliefs withdrawn"),
    ):
        runs = [once(order, rule_least) for _ in range(RUNS)]
        finds, totals = [f for f, _ in runs], [t for _, t in runs]
        verdict = "ok" if max(finds) < GOAL_MS else "SLOW"
        print(f"  set-order {order:<10} culprit found {statistics.median(finds):6.2f} ms"
              f" (slowest {max(finds):6.2f}) {verdict:<4} revised (withdrawals included)"
              f" {statistics.median(totals):7.2f} ms (slowest {max(totals):7.2f})  ({what})")
    print("Origin sets of N premises with a rule, forced (each N in a process of its own;"
          f" goal: linear, at most {BYTES_PER_PREMISE} bytes a premise)")
    for n in PREMISES:
        row = forced_apart(n)
        per = row["bytes"] / n
        verdict = "ok" if per <= BYTES_PER_PREMISE else "GROWS"
        print(f"  N = {n:>7,}  origin sets {row['bytes'] / 2**20:6.2f} MiB ({per:4.0f} B a premise)"
              f" {verdict:<5} max RSS {row['rss_mb']:6.1f} MiB (+{row['grew_mb']:5.1f})"
              f"  computed in {row['cpu_ms']:6.1f} ms CPU ({row['cpu_ms'] * 1000 / n:4.2f} us a"
              " premise)")
    row = forced_apart(CHAIN, "forced_chain")
    print(f"  a chain of {CHAIN:,} rules (sets of 1 to {CHAIN:,} rules, as dense masks):"
          f" {row['bytes'] / 2**20:6.2f} MiB, max RSS {row['rss_mb']:6.1f} MiB"
          f" (+{row['grew_mb']:5.1f}), computed in {row['cpu_ms']:6.1f} ms CPU")


if __name__ == "__main__":
    if sys.argv[1:2] == ["forced"]:
        print(json.dumps(forced(int(sys.argv[2]))))
    elif sys.argv[1:2] == ["forced_chain"]:
        print(json.dumps(forced_chain(int(sys.argv[2]))))
    else:
        main()
