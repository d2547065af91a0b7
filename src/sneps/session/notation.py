"""Wffs as SNePS 2.8 prints them, where its printing differs from the engine's text.

What SNePS 2.8's transcripts show of its printer, kept where ``sneps`` prints a wff for the
user (``wffN!:  P`` lines):

- ``P and Q`` and ``P or Q``: a conjunction or disjunction of two is written infix, and so is
  an equivalence of two (``P <=> Q``); of more, ``and{...}``, ``or{...}``, ``iff{...}``.
- The members of a set, and the variables of a quantifier, newest first: SNePS keeps a set
  as a list with the node made last at its front (``xor{official(m), class(m), work(m),
  social(m)}`` prints as ``xor{social(m), work(m), class(m), official(m)}``; ``all(m1, m2,
  p)`` as ``all(p, m2, m1)``). A set with a member whose making is not known (an individual
  constant, or a term only inference made) keeps the engine's order.
- A side of an entailment that is a connective or a negation is in parentheses
  (``all(x)((b(x) and c(x)) => d(x))``, ``P(x) => (~Q(x))``); ``=>`` joins one antecedent
  and one consequent, and otherwise ``v=>`` sets in braces (``{a} v=> {b, c}``), as ``&=>``
  and ``i=>`` do even for one (``{a, b} &=> {c}``).

What ``sneps`` keeps on purpose: names as written (SNePS prints them in capitals), a blank
after each comma, ``nexists`` as it is written (SNePS prints its counts as Lisp symbols and
its body in brackets), and the engine's text (``str``) in JSON Lines records.
"""

from __future__ import annotations

from collections.abc import Callable, Collection

from ..printing import _name as _functor_text  # (a function symbol as the engine writes it)
from ..printing import andor_word
from ..terms import (
    All,
    AndOr,
    App,
    Constant,
    Entail,
    NExists,
    Not,
    Term,
    TermSet,
    Thresh,
    Variable,
)

__all__ = ["printed"]

Age = Callable[[Term], int | None]


def printed(t: Term, age: Age) -> str:
    """``t`` as SNePS 2.8 prints it; ``age(u)``: when ``u`` was made (None: not known)."""
    try:
        return _Printer(age).text(t)
    except RecursionError:  # (nested thousands deep: the engine's text, made with a stack)
        return str(t)


class _Printer:
    __slots__ = ("age", "memo")

    def __init__(self, age: Age) -> None:
        self.age = age
        self.memo: dict[Term, str] = {}

    def newest_first(self, items: Collection[Term]) -> list[Term]:
        """Newest first, when each was made is known; else in the engine's order."""
        known: list[tuple[int, Term]] = []
        for u in items:
            n = self.age(u)
            if n is None:
                return sorted(items, key=str)
            known.append((n, u))
        known.sort(key=lambda nu: -nu[0])
        return [u for _, u in known]

    def text(self, t: Term) -> str:
        if not _special(t):
            return str(t)
        found = self.memo.get(t)
        if found is None:
            found = self.memo[t] = self._text(t)
        return found

    def _text(self, t: Term) -> str:
        if isinstance(t, App):
            return f"{_functor_text(t.functor)}({', '.join(self.arg(a) for a in t.args)})"
        if isinstance(t, TermSet):
            return self.braces(t.items)
        if isinstance(t, Not):
            inner = self.text(t.arg)
            return f"~({inner})" if isinstance(t.arg, Entail) else f"~{inner}"
        if isinstance(t, AndOr):
            return self.andor(t)
        if isinstance(t, Thresh):
            n = len(t.args)
            if t.lo == 1 and t.hi == n - 1:
                if n == 2:
                    return " <=> ".join(self.tight(a) for a in self.newest_first(t.args))
                return "iff" + self.braces(t.args)
            return f"thresh({t.lo}, {t.hi}){self.braces(t.args)}"
        if isinstance(t, Entail):
            return self.entail(t)
        if isinstance(t, All):
            names = ", ".join(v.name for v in reversed(t.vars))
            return f"all({names})({self.text(t.body)})"
        if isinstance(t, NExists):
            head = str(t)[: str(t).index(")(") + 1]  # nexists(i, j, k), as the engine writes it
            names = ", ".join(v.name for v in reversed(t.vars))
            return f"{head}({names})({self.braces(t.ants)}: {self.braces(t.cqs)})"
        return str(t)  # pragma: no cover - every kind is above

    def andor(self, t: AndOr) -> str:
        n = len(t.args)
        if n == 2 and t.hi == 2 and t.lo in (1, 2):
            op = " and " if t.lo == 2 else " or "
            return op.join(self.tight(a) for a in self.newest_first(t.args))
        return andor_word(t.lo, t.hi, n) + self.braces(t.args)

    def entail(self, t: Entail) -> str:
        if t.kind == "or" and len(t.ants) == 1 and len(t.cqs) == 1:
            ((ant,), (cq,)) = (t.ants, t.cqs)
            return f"{self.side(ant)} => {self.side(cq)}"
        op = {"or": "v=>", "and": "&=>"}.get(t.kind, f"{t.threshold}=>")
        return f"{self.braces(t.ants)} {op} {self.braces(t.cqs)}"

    def side(self, t: Term) -> str:
        """A side of ``=>``: a connective, a negation or an entailment in parentheses."""
        text = self.text(t)
        return f"({text})" if isinstance(t, (AndOr, Thresh, Not, Entail, NExists)) else text

    def tight(self, t: Term) -> str:
        """An operand of an infix ``and``, ``or`` or ``<=>``."""
        text = self.text(t)
        return f"({text})" if isinstance(t, (AndOr, Thresh, Entail)) and " " in text else text

    def arg(self, t: Term) -> str:
        text = self.text(t)
        return f"({text})" if isinstance(t, Entail) else text

    def braces(self, items: Collection[Term]) -> str:
        return "{" + ", ".join(self.arg(a) for a in self.newest_first(items)) + "}"


def _special(t: Term) -> bool:
    """Whether SNePS 2.8 prints ``t`` otherwise than ``str`` does: sets, connectives, rules.

    Not a functional term of such terms, nor a rule ``all(x)(A => C)`` of one variable
    between two of them (the most common rule, printed alike).
    """
    k = type(t)
    if k is App:
        return any(_special(a) for a in t.args)  # type: ignore[attr-defined]
    if k is All and len(t.vars) == 1:  # type: ignore[attr-defined]
        t = t.body  # type: ignore[attr-defined]
        k = type(t)
    if k is Entail and t.kind == "or" and len(t.ants) == 1 and len(t.cqs) == 1:  # type: ignore[attr-defined]
        return any(type(u) is not App or _special(u) for u in (*t.ants, *t.cqs))  # type: ignore[attr-defined]
    return k is not Constant and k is not Variable
