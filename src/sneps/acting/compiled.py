"""Compiled plans: what performing an act asks of the knowledge, kept until that changes.

The executive asks the same questions of the same acts round after round: a cycle of
Search, Pick-up and Drop asks each time for the goal, the preconditions, the effects of each
of its acts, and the plans that achieve their preconditions (``Goal(Search, ?x)``,
``Precondition(Search, ?x)``, ``GoalPlan(At(drop-off), ?x)``...). Those answers rest on
few predicates that seldom change (``Goal``, ``Zone``, ``Precondition``, ``Nearest``), while
the knowledge base changes at every percept. The reasoner's cached answers serve again
while they stand, but each must be checked (``Reasoner.stands``: a look at every change
key it rests on) at every question.

This module compiles them instead: :class:`CompiledFrames` keeps each answer with the
predicates it rests on (its *closure*: the question's predicate, and through every rule
that may conclude it, the predicates of that rule's literals, again and again), and forgets it
when a belief of one of those predicates comes or goes (the knowledge base's listeners say
so, with the change keys of :mod:`sneps.keys`) or any rule does. A compiled answer is then
served by one look-up, with nothing to check. It is the answer the general path would give:
the reasoner's answer depends on the beliefs of the closure only, so while none of them
changed, asking again would derive nothing new and answer the same; and whenever one may
have changed, the general path asks, as before, at the same point.

What is not compiled (falls back to the general path at once):
- a question asked while the executive is not reacting to an event (an ``ifdo`` may then
  wonder about it, and must hear of it), though a compiled answer serves then when no
  adopted ``ifdo`` has a condition of its predicate;
- a question whose closure cannot be known: a rule concludes something that is not a
  literal (a rule, a variable);
- an answer computed while some belief changed (it is not stored);
- a question asked for the first time (most are asked once only in a count by subgoals:
  keeping them would cost more than it saves).

The switch: ``Executive(compiled=False)``, or ``SNEPS_COMPILED=0`` in the environment, turns
compiled plans off, so that the general path can be compared with the compiled one (the
tests run the same agents both ways and compare their records). With it off, the
:class:`~.continuations.PlanLedger` is off too.
"""

from __future__ import annotations

import os
from collections.abc import Collection, Hashable, Iterable, Iterator
from typing import Any

from ..inference import Reasoner
from ..keys import change_keys, literal_key
from ..terms import App, Constant, Not, Term, TermSet, is_rule
from ..walks import subterms

__all__ = ["ENVIRONMENT", "CompiledFrames", "compiled_plans"]

ENVIRONMENT = "SNEPS_COMPILED"
"""The environment variable that turns compiled plans off when it is ``0``."""

MAX_COMPILED = 8_192
"""Answers kept before they are all forgotten (and compiled again as they are asked)."""

Pred = tuple[str, str]
"""A predicate as the change keys name it: ``(functor, arity)``."""


def compiled_plans() -> bool:
    """Are compiled plans on by default (``SNEPS_COMPILED`` is not ``0``)?"""
    return os.environ.get(ENVIRONMENT, "1").strip() not in ("0", "off", "no", "false")


def _predicate(t: Term) -> Pred | None:
    if isinstance(t, App):
        return (t.functor, str(len(t.args)))
    if isinstance(t, Constant):
        return (t.name, "0")
    return None


def _literals(parts: Iterable[Term]) -> Iterator[Pred]:
    """The predicates of the literals among ``parts`` (through negations and sets).

    The arguments of a literal are not literals (``Goal(Goto(z), In(z))`` is about
    ``Goal``); a rule among them is read whole, every term in it (what it may conclude
    cannot be told apart).
    """
    todo = list(parts)
    while todo:
        t = todo.pop()
        if isinstance(t, Not):
            todo.append(t.arg)
        elif isinstance(t, TermSet):
            todo.extend(t.items)
        elif is_rule(t):
            yield from (q for u in subterms([t]) if (q := _predicate(u)) is not None)
        elif (q := _predicate(t)) is not None:
            yield q


class CompiledFrames:
    """An act's answers (``frame(act, ?x)``), each kept until a belief it rests on changes."""

    def __init__(self, reasoner: Reasoner) -> None:
        self.reasoner = reasoner
        self.changes = 0
        """Beliefs come or gone so far: an answer computed while this moved is not kept."""
        self.rule_changes = 0
        """Rules come or gone so far (what is prepared ahead is for one version of them)."""
        self.answers: dict[Hashable, Any] = {}
        """The compiled answers, by question (read directly on the executive's hot path)."""
        self.seen: set[Hashable] = set()
        """The questions asked once (see :meth:`put`)."""
        self._watch: dict[Pred, list[Hashable]] = {}
        self._watched = 0  # entries of _watch (some stale): all is forgotten past a bound
        self._closures: dict[Pred, frozenset[Pred] | None] = {}
        self._rules: dict[Pred, list[frozenset[Pred]]] | None = None
        self._heads: dict[Pred, frozenset[str] | None] = {}  # (see never_concluded)
        self._rules_known = False  # _rules is up to date (None: a closure cannot be known)

    def get(self, key: Hashable) -> Any:
        """The compiled answer of the question ``key``, or None when there is none."""
        return self.answers.get(key)

    def first(self, key: Hashable) -> None:
        """The question ``key`` is asked for the first time: it is only noted.

        It is compiled (:meth:`put`) the second time: a question asked once only (each act
        of a count by subgoals) is not worth its upkeep.
        """
        if len(self.seen) >= MAX_COMPILED:
            self.seen.clear()
        self.seen.add(key)

    def put(self, key: Hashable, about: Term | Pred, answer: object, since: int) -> None:
        """Keep ``answer`` to the question ``key`` about ``about`` (a proposition, or a predicate).

        It was computed since :attr:`changes` was ``since``.
        """
        if since != self.changes:
            return  # a belief changed on the way: what it answered may already be stale
        pred = about if isinstance(about, tuple) else _predicate(
            about.arg if isinstance(about, Not) else about)
        closure = None if pred is None else self._closure(pred)
        if closure is not None:
            self._keep(key, answer, closure)

    def put_resting(self, key: Hashable, preds: Iterable[Pred], answer: object,
                    since: int) -> None:
        """Keep ``answer`` to the question ``key``, which rests on the beliefs of ``preds``.

        A question made of several (each predicate's closure counts), computed since
        :attr:`changes` was ``since``; not kept when a closure cannot be known.
        """
        if since != self.changes:
            return
        closure: set[Pred] = set()
        for pred in preds:
            found = self._closure(pred)
            if found is None:
                return
            closure |= found
        self._keep(key, answer, closure)

    def _keep(self, key: Hashable, answer: object, closure: Collection[Pred]) -> None:
        """Keep ``answer`` to ``key`` until a belief of a predicate of ``closure`` moves."""
        if len(self.answers) >= MAX_COMPILED or self._watched >= 8 * MAX_COMPILED:
            self._forget()
        self.answers[key] = answer
        watch = self._watch
        for q in closure:
            keys = watch.get(q)
            if keys is None:
                watch[q] = [key]
            else:
                keys.append(key)
        self._watched += len(closure)

    def changed(self, p: Term) -> None:
        """The belief ``p`` came or went: forget what rested on it (everything, for a rule)."""
        self.changes += 1
        if type(p) is not App and is_rule(p):
            self.rule_changes += 1
            self._forget()
            self._rules_known = False
            self._closures.clear()
            return
        if not self.answers:
            return
        keys = change_keys(p)  # (the first is the predicate; the others name its first argument)
        stale = self._watch.pop(keys[0], None) if keys else None  # type: ignore[arg-type]
        if stale:
            answers = self.answers
            for key in stale:
                answers.pop(key, None)

    def never_concluded(self, pred: Pred, head: str) -> bool:
        """Is no rule able to conclude a literal of ``pred`` whose first argument has ``head``?

        ``Precondition(Talk-to(you), ?x)`` when the only rule that concludes a precondition
        concludes ``Precondition(Search, In(z))``: the heads of the first arguments of the
        rules' conclusions are compared (a variable there could be anything).
        """
        if self._by_conclusion() is None:
            return False
        heads = self._heads.get(pred, frozenset())
        return heads is not None and head not in heads

    def _forget(self) -> None:
        self.answers.clear()
        self._watch.clear()
        self._watched = 0

    def _closure(self, pred: Pred) -> frozenset[Pred] | None:
        """``pred`` and every predicate a rule that may conclude it mentions, transitively.

        None when some rule concludes what is not a literal (its closure cannot be known).
        """
        if pred in self._closures:
            return self._closures[pred]
        rules = self._by_conclusion()
        found: frozenset[Pred] | None
        if rules is None:
            found = None
        else:
            seen = {pred}
            todo = [pred]
            while todo:
                for mentioned in rules.get(todo.pop(), ()):
                    for q in mentioned - seen:
                        seen.add(q)
                        todo.append(q)
            found = frozenset(seen)
        self._closures[pred] = found
        return found

    def _by_conclusion(self) -> dict[Pred, list[frozenset[Pred]]] | None:
        """For each predicate, what each rule that may conclude it mentions; None if unknown."""
        if self._rules_known:
            return self._rules
        self._rules_known = True
        self._rules = None
        self._heads = {}
        by: dict[Pred, list[frozenset[Pred]]] = {}
        heads: dict[Pred, set[str] | None] = {}
        for rule in self.reasoner.rules.values():
            mentioned = frozenset(_literals([*rule.args, *rule.cqs, *rule.conclusions]))
            for c in rule.conclusions:
                key = literal_key(c)
                if key is None:
                    return None
                pred = (key[1], str(key[2]))
                by.setdefault(pred, []).append(mentioned)
                atom = c.arg if isinstance(c, Not) else c
                first = atom.args[0] if isinstance(atom, App) and atom.args else None
                head = first.functor if isinstance(first, App) else (
                    first.name if isinstance(first, Constant) else None)
                known = heads.setdefault(pred, set())
                if head is None:
                    heads[pred] = None
                elif known is not None:
                    known.add(head)
        self._heads = {p: None if h is None else frozenset(h) for p, h in heads.items()}
        self._rules = by
        return by
