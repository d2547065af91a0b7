"""Answers to questions, from the knowledge base, the on-going acts and the executive's
explanations: "I am in Z1.", "I am going to Z3 and talking to you.", "No, the battery is
full.", "I am going to Z3 to recharge the battery, because the battery is low, and recharging
the battery has higher priority than searching."
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

from sneps.english.grammar import Ask
from sneps.english.lexicon import Lexicon, join_and, sentence
from sneps.inference import Reasoner
from sneps.terms import Not, Term, neg

__all__ = ["HOWS", "Explanation", "Reasons", "answer"]

#: How an act came to be done (:attr:`Explanation.how`).
HOWS = ("precondition", "plan", "policy", "command", "priority")


@dataclass(frozen=True)
class Explanation:
    """Why the agent does ``act``, as the executive knows it.

    - ``purpose``: the act it is done for (``Recharge-battery`` for ``Goto(Z3)``), or None;
    - ``how``: how it came to be done: ``"precondition"`` (to achieve the precondition of
      ``purpose``), ``"plan"`` (a step of ``purpose``'s plan), ``"policy"`` (a policy
      triggered by ``trigger``), ``"command"`` (the user asked for it), ``"priority"``
      (it went first because of ``priorities``);
    - ``trigger``: the belief that triggered the policy (``Battery-low``), or None;
    - ``priorities``: the ``Holds(p-higher(a, b), NOW)`` beliefs that made it go first;
    - ``situation``: the beliefs those priorities rest on (``In(Z4)``, ``Battery-low``).
    """

    act: Term
    purpose: Term | None = None
    how: str = "command"
    trigger: Term | None = None
    priorities: tuple[Term, ...] = ()
    situation: tuple[Term, ...] = ()


class Reasons(Protocol):
    """What :func:`answer` reads of an explanation: an :class:`Explanation`, or any object
    with the same attributes (the executive's own record of why it does an act)."""

    @property
    def act(self) -> Term: ...
    @property
    def purpose(self) -> Term | None: ...
    @property
    def how(self) -> str: ...
    @property
    def trigger(self) -> Term | None: ...
    @property
    def priorities(self) -> tuple[Term, ...]: ...
    @property
    def situation(self) -> tuple[Term, ...]: ...


def answer(
    q: Ask,
    *,
    reasoner: Reasoner,
    ongoing: Sequence[Term],
    explain: Callable[[Term], Reasons | None],
    lexicon: Lexicon,
) -> str:
    """The agent's answer to ``q``, one or two sentences of English."""
    if q.kind == "where":
        return _where(reasoner, lexicon)
    if q.kind == "doing":
        return _doing(ongoing, lexicon)
    if q.kind == "yes-no" and q.term is not None:
        return _yes_no(q.term, reasoner, lexicon)
    if q.kind == "why" and q.term is not None:
        return _why(q.term, ongoing, explain, lexicon)
    return "I do not know how to answer that."


def _positive(answers: Sequence[Term]) -> list[Term]:
    return [a for a in answers if not isinstance(a, Not)]


def _where(reasoner: Reasoner, lexicon: Lexicon) -> str:
    entry = lexicon.state_named(lexicon.where) if lexicon.where else None
    if entry is None:
        return "I do not know where I am."
    clauses = [c for a in _positive(reasoner.ask(entry.pattern))
               if entry.match(a) is not None and (c := lexicon.describe_state(a)) is not None]
    if not clauses:
        return "I do not know where I am."
    return sentence(join_and(list(dict.fromkeys(clauses))))


def _doing(ongoing: Sequence[Term], lexicon: Lexicon) -> str:
    phrases = [d for a in ongoing if lexicon.is_reported(a)
               and (d := lexicon.describe_act(a, "progressive")) is not None]
    if not phrases:
        return "I am not doing anything."
    return sentence("I am " + join_and(list(dict.fromkeys(phrases))))


def _yes_no(p: Term, reasoner: Reasoner, lexicon: Lexicon) -> str:
    said = lexicon.describe_state(p) or str(p)
    answers = reasoner.ask(p)
    if p in answers:
        return "Yes, " + said + "."
    if neg(p) in answers:
        return "No, " + (lexicon.describe_negated_state(p) or f"it is not the case that {said}") + "."
    found = lexicon.state_entry(p)
    if found is not None:
        entry, _ = found
        others: list[Term] = []
        if entry.unique and entry.slots:  # in one zone at a time: "No, I am in Z3."
            others = [a for a in _positive(reasoner.ask(entry.pattern))
                      if a is not p and entry.match(a) is not None]
        for other in lexicon.excluded_by(entry.label):  # "No, the battery is full."
            if not other.slots and reasoner.holds(other.pattern):
                others.append(other.pattern)
        clauses = [c for a in others if (c := lexicon.describe_state(a)) is not None]
        if clauses:
            return "No, " + join_and(list(dict.fromkeys(clauses))) + "."
    return f"I do not know whether {said}."


def _why(
    act: Term,
    ongoing: Sequence[Term],
    explain: Callable[[Term], Reasons | None],
    lexicon: Lexicon,
) -> str:
    doing = lexicon.describe_act(act, "progressive") or f"doing {act}"
    why = explain(act)
    if why is None:
        if act in ongoing:
            return f"I am {doing}, but I do not know why."
        return f"I am not {doing}."
    text = f"I am {doing}"
    if why.purpose is not None:
        purpose = lexicon.describe_act(why.purpose, "base")
        if purpose is not None:
            text += f" to {purpose}"
    states: list[str] = []
    for p in (why.trigger, *why.situation):
        if p is not None and (c := lexicon.describe_state(p)) is not None and c not in states:
            states.append(c)
    priorities = lexicon.describe_priorities(why.priorities)
    reasons: list[str] = []
    if states:
        reasons.append(join_and(states))
    if priorities:
        reasons.append(join_and(priorities))
    if not reasons and why.how == "command":
        reasons.append("you told me to")
    if reasons:
        text += ", because " + ", and ".join(reasons)
    return text + "."
