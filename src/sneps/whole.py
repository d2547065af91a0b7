"""The whole question in one step, for a shape whose template is one activation (issue 17).

A question of a shape asked before (:mod:`sneps.shapes`) whose template activates one rule
of one literal antecedent, once, with nothing else to evaluate, and none of whose
conclusions triggers that rule again (``ActPlan(count(n5), ?x)`` against ``all(x, y)(Succ(x,
y) => ActPlan(count(x), count(y)))``), is answered without filling a :class:`Query` in nor
draining an agenda: its wonders are given, the antecedent's instance is looked up in the
index and each conclusion is derived as the agenda would (same rule, same order, same
justification), and nothing else happens, since nothing the conclusions trigger is
activated.

What a listener does meanwhile is what could make it differ: a rule told while wondering or
deriving (which the question's activation would take up), a belief that triggers the rule.
Then the query is filled in from the template at that moment and the general path goes on
from there, as it would have. ``Reasoner.whole_step = False`` turns the step off.
"""

from __future__ import annotations

import gc
from collections import deque
from typing import TYPE_CHECKING

from .backward import Query, relevant_keys
from .kb import ChangeKey, literal_key
from .matching import canonical
from .rules import Rule
from .shapes import Template, _fill, made, relevant, shape_of
from .terms import Term

if TYPE_CHECKING:
    from .inference import Reasoner

__all__ = ["whole_step"]

_MAX_ASKED = 100_000  # (Reasoner._asked's bound, as inference._MAX_CACHED)


class _Lazy(Query):
    """The query of a question taken in one step: filled in from its template when needed."""

    def __init__(self, reasoner: Reasoner, t: Template, terms: list[Term]) -> None:
        super().__init__(reasoner)
        self.template = t
        self.terms = terms
        self.filled = False
        self.fired = False  # (its one activation was evaluated: no longer pending)

    def fill(self) -> None:
        """Fill the query in, as activating its question did (what remains of it)."""
        if not self.filled:
            self.filled = True
            _fill(self.template, self, self.terms)
            if self.fired:
                self.pending.clear()

    def on_new_rule(self, rule: Rule) -> None:
        self.fill()
        super().on_new_rule(rule)


def whole_step(r: Reasoner, goal: Term) -> frozenset[ChangeKey] | None:
    """Backward inference for ``goal`` in one step, when its shape allows; else None.

    What :meth:`Reasoner._backward` would return (the change keys the answers depend on),
    having done the same. ``goal`` was not asked before (no watch, no replay).
    """
    key = canonical(goal)
    found = _template(r, key)
    if found is None:
        return None
    t, values = found
    version = r._rules_version
    asked = r._asked  # (what Reasoner._again does for the activation: met once now)
    if len(asked) >= _MAX_ASKED:
        asked.clear()
    asked.add(key)
    terms = made(t, values)
    keys = relevant(t, values)
    kb = r.kb
    q = _Lazy(r, t, terms)
    outer = (r._agenda, r._forward, r._query)
    agenda: deque[Term | Rule] = deque()
    r._agenda, r._forward, r._query = agenda, False, q
    collecting = gc.isenabled()
    gc.disable()
    try:
        if r._wonder_listeners:
            before = kb.version
            for _, get in t.goals_by_key:  # (in activation order)
                for g in get(terms):
                    r._wonder(g)
            if kb.version != before:
                q.fill()  # (a listener changed what the agenda may do: the general path)
        if not q.filled:
            rule, (vs, get), a = t.pending[0]
            assert a is not None
            q.fired = True
            if rule.term in r.rules:
                r._fire_one(rule, dict(zip(vs, get(terms), strict=True)), None, terms[a])
            if not q.filled and not _inert(r, rule, agenda):
                q.fill()
        if q.filled:
            r._drain(q)
    finally:
        r._agenda, r._forward, r._query = outer
        if collecting:
            gc.enable()
    if r._rules_version != version or q.grew or keys is None:
        q.fill()
        return relevant_keys(q)
    return keys


def _template(r: Reasoner, key: Term) -> tuple[Template, tuple[Term, ...]] | None:
    """The template of one step for the canonical question ``key``, and its constants."""
    if key in r._activations or key in r._asked:
        return None  # (the general path would remember its activation)
    opened = shape_of(key)
    if opened is None:
        return None
    shape, values = opened
    known = r._shapes.get(shape)
    if known is None or known[0] != r._rules_version:
        return None
    t = known[1]
    if t is None or not t.whole or not t.consts.isdisjoint(values):
        return None
    return t, values


def _inert(r: Reasoner, rule: Rule, agenda: deque[Term | Rule]) -> bool:
    """Would draining ``agenda`` do nothing, ``rule`` being the one activated?"""
    by_trigger = r._by_trigger
    for item in agenda:
        if isinstance(item, Rule):
            return False
        k = literal_key(item)
        if k is not None and any(rr is rule for rr, _ in by_trigger.get(k, ())):
            return False
    return True
