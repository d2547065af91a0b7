"""The work inference does grows with what it has to derive, not with its cube.

Work is counted as look-ups of a belief (``KnowledgeBase.believes``): no timing.
"""

from __future__ import annotations

from collections.abc import Callable

from sneps.inference import Reasoner
from sneps.snepslog import parse
from sneps.terms import Term, complement


def _counted(r: Reasoner) -> list[int]:
    calls = [0]
    real: Callable[[Term], bool] = r.kb.believes

    def believes(p: Term) -> bool:
        calls[0] += 1
        return real(p)

    r.kb.believes = believes  # type: ignore[method-assign]
    return calls


def _term(text: str) -> Term:
    (c,) = parse(text)
    assert c.term is not None
    return c.term


def _xor_work(n: int) -> int:
    """Look-ups to tell xor{p0, ..., pn-1}, forward-chain p0 and ask about p1."""
    r = Reasoner()
    calls = _counted(r)
    r.tell(_term("xor{" + ", ".join(f"p{i}" for i in range(n)) + "}."))
    r.tell(_term("p0!"), forward=True)
    assert [str(a) for a in r.ask(_term("p1?"))] == ["~p1"]
    work = calls[0]
    assert all(r.kb.believes(complement(_term(f"p{i}?"))) for i in range(1, n))
    return work


def test_an_xor_over_four_times_the_members_costs_about_four_times_the_work() -> None:
    small, large = _xor_work(50), _xor_work(200)
    assert large < 6 * small, (small, large)  # was 64 times: n**3


def test_an_andor_concludes_the_same_whether_small_or_large() -> None:
    # With 3 and with 30 members (a tally from 16 on): the same conclusions, withdrawn
    # with what they rest on, and derived again when it comes back.
    for n in (3, 30):
        r = Reasoner()
        r.tell(_term("andor(1, 2){" + ", ".join(f"q{i}" for i in range(n)) + "}."))
        r.tell(_term("q0!"), forward=True)
        r.tell(_term("q1!"), forward=True)
        for i in range(2, n):
            assert [str(a) for a in r.ask(_term(f"q{i}?"))] == [f"~q{i}"]
        r.untell(_term("q1."))
        assert r.ask(_term(f"q{n - 1}?")) == []
        r.tell(_term("q1!"), forward=True)
        assert [str(a) for a in r.ask(_term(f"q{n - 1}?"))] == [f"~q{n - 1}"]
