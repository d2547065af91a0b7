"""The whole question in one step, for a shape whose template is one activation (issue 17).

A question of a shape asked before (:mod:`sneps.shapes`) whose template activates one rule
of one literal antecedent, once, with nothing else to evaluate, and none of whose
conclusions triggers that rule again (``ActPlan(count(n5), ?x)`` against ``all(x, y)(Succ(x,
y) => ActPlan(count(x), count(y)))``), is answered without filling a :class:`Query` in nor
draining an agenda: its wonders are given, the antecedent's instance is looked up in the
index and each conclusion is derived as the agenda would (same rule, same order, same
justification), and nothing else happens, since nothing the conclusions trigger is
activated. Its answers are read from the index too, by the places the template knows.

What a listener does meanwhile is what could make it differ: a rule told while wondering or
deriving (which the question's activation would take up), a belief that triggers the rule.
Then the query is filled in from the template at that moment and the general path goes on
from there, as it would have. ``Reasoner.whole_step = False`` turns the step off.
"""

from __future__ import annotations

import gc
from collections import deque
from collections.abc import Iterable
from typing import TYPE_CHECKING

from .backward import Query, relevant_keys
from .chaining import _constants, _justification
from .instances import instances
from .kb import ChangeKey, Justification, Key, KnowledgeBase, literal_key
from .rules import Rule
from .shapes import Lookup, Template, _fill, complete, made, open_question, relevant
from .terms import App, Term, Variable

if TYPE_CHECKING:
    from .inference import Reasoner

__all__ = ["whole_ask"]

_MAX_ASKED = 100_000  # (Reasoner._asked's bound, as inference._MAX_CACHED)
_UNKEPT: frozenset[ChangeKey] = frozenset()


class _Lazy(Query):
    """The query of a question taken in one step: filled in from its template when needed.

    (Until then, its tables are not made: only a rule told meanwhile asks anything of it.)
    """

    def __init__(
        self, reasoner: Reasoner, t: Template, terms: list[Term], values: tuple[Term, ...],
    ) -> None:
        # (no Query.__init__ yet: its tables are made when it is filled in)
        self.reasoner = reasoner
        self.template = t
        self.terms = terms  # (the terms the step reads; the others made when needed)
        self.values = values
        self.filled = False
        self.fired = False  # (its one activation was evaluated: no longer pending)

    def fill(self) -> None:
        """Fill the query in, as activating its question did (what remains of it)."""
        if not self.filled:
            self.filled = True
            Query.__init__(self, self.reasoner)
            complete(self.template, self.terms, self.values)
            _fill(self.template, self, self.terms)
            if self.fired:
                self.pending.clear()

    def on_new_rule(self, rule: Rule) -> None:
        self.fill()
        super().on_new_rule(rule)


def whole_ask(
    r: Reasoner, p: Term, lkey: Key | None,
) -> tuple[frozenset[ChangeKey], list[Term]] | None:
    """Backward inference for the literal ``p`` in one step, when its shape allows; else None.

    What :meth:`Reasoner._backward` would return (the change keys the answers depend on),
    having done the same, and the answers (:func:`~sneps.instances.instances`). Only for a
    question not asked before (no watch, no replay), outside a watched inference, of a key
    (``lkey``) that a template at this version of the rules takes in one step. (The keys
    are worked out only if :meth:`Reasoner.ask` is to keep the answers: when the question
    was met meanwhile, by a listener; else they are an empty set, which it does not read.)
    """
    if r._whole_keys.get(lkey) != r._rules_version or r.kb.watched is not None or (
            p in r._asked or p in r._answers or p in r._situations):
        return None
    found = _template(r, p)
    if found is None:
        return None
    t, values = found
    terms = made(t, values, t.eager)
    key = terms[t.question]
    if key in r._activations or key in r._asked:
        return None  # (the general path would remember its activation)
    version = r._rules_version
    asked = r._asked  # (what Reasoner._again does for the activation: met once now)
    if len(asked) >= _MAX_ASKED:
        asked.clear()
    asked.add(key)
    q = _Lazy(r, t, terms, values)
    _step(r, t, terms, q)
    if p not in r._asked and p not in r._answers:
        keys = _UNKEPT  # (ask keeps no answers to a question asked once)
    elif r._rules_version == version and not (q.filled and q.grew) and (
            found_keys := relevant(t, values)) is not None:
        keys = found_keys
    else:
        q.fill()
        keys = relevant_keys(q)
    return keys, _answers(r.kb, t.answer, terms, p)


def _step(r: Reasoner, t: Template, terms: list[Term], q: _Lazy) -> None:
    """Wonder, and fire the template's one activation, as draining its query would."""
    kb = r.kb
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
                _fire(r, q, rule, dict(zip(vs, get(terms), strict=True)), a)
            if not q.filled and not _inert(r, rule, agenda):
                q.fill()
        if q.filled:
            r._drain(q)
    finally:
        r._agenda, r._forward, r._query = outer
        if collecting:
            gc.enable()


def _template(r: Reasoner, p: Term) -> tuple[Template, tuple[Term, ...]] | None:
    """The template of one step for the question ``p``, and its constants."""
    opened = open_question(p)
    if opened is None:
        return None
    shape, values = opened
    known = r._shapes.get(shape)
    if known is None or known[0] != r._rules_version:
        return None
    t = known[1]
    if t is None or not t.whole or t.question < 0 or not t.consts.isdisjoint(values):
        return None
    return t, values


def _bucket(
    kb: KnowledgeBase, look: Lookup, terms: list[Term], lit: Term | None,
) -> tuple[Iterable[Term] | None, tuple[tuple[int, int], ...]]:
    """The beliefs that may be like ``lit``, and the ground places left to check them for.

    (What ``kb.candidates`` gives, or as many.) Those of the first ground place indexed:
    every index of a key keeps its beliefs in the order they came, so any gives them in the
    same order. (None, when no place is indexed and ``lit`` is not given.)
    """
    key, grounds = look.key, look.grounds
    if not grounds:
        return kb._by_key.get(key, ()), ()
    places = kb._places.get(key)
    if places is not None:
        for n, (i, at) in enumerate(grounds):
            if i in places:
                return kb._by_arg.get((key, i, terms[at]), ()), look.rests[n]
    return (None if lit is None else kb.candidates(lit)), grounds


def _fire(r: Reasoner, q: _Lazy, rule: Rule, s0: dict[Variable, Term], a: int) -> None:
    """``r._fire_one(rule, s0, None, ant)``, by the places of the antecedent's instance.

    (Its number is ``a`` in the terms of ``q``.) When no belief has a set in an argument
    place: then a variable binds what is in its place, and a ground argument is the same
    term (the instance itself is not made).
    """
    kb = r.kb
    look, terms = q.template.fire, q.terms
    if look is None or kb._set_atoms or kb.with_sets.get(look.key):
        complete(q.template, terms, q.values)
        r._fire_one(rule, s0, None, terms[a])
        return
    found, rest = _bucket(kb, look, terms, None)
    if found is None:
        complete(q.template, terms, q.values)
        found = kb.candidates(terms[a])
    if not found:
        return
    cands = list(found)  # (what a listener believes meanwhile is not among them)
    frees, negated = look.frees, look.negated
    nwant = len(rule.vars)
    hyps, derived = kb.hypotheses, kb.derived
    makes = rule.cq_make
    shallow = r._shallow(rule)
    add = kb.add_derived
    for cand in cands:
        args = (cand.arg if negated else cand).args  # type: ignore[attr-defined, union-attr]
        if rest and any(args[i] is not terms[at] for i, at in rest):
            continue
        s = dict(s0)
        for i, v in frees:
            s[v] = args[i]
        if nwant > 1 and len(set(s.values())) != nwant:
            continue  # (SNePS's Unique Variable Binding Rule, as _fire_one has it)
        if not (cand in hyps or cand in derived or kb.believes(cand)):
            continue
        if shallow and _constants(s):
            why = _justification(Justification, (rule.term, (cand,), "der"))
            for make in makes:
                add(make(s), why)
        else:
            for make in makes:
                r._conclude(make(s), rule, (cand,))


def _answers(kb: KnowledgeBase, look: Lookup | None, terms: list[Term], p: Term) -> list[Term]:
    """``instances(kb, p)``, by the places of the question ``p`` (of lookup ``look``).

    When no belief of its predicate is negated nor has a set in an argument place, its
    instances are the beliefs with its ground arguments in their places.
    """
    if look is None or look.negated:
        return instances(kb, p)
    key = look.key
    if kb._by_key.get((True, key[1], key[2])) or kb.with_sets.get(key):
        return instances(kb, p)
    found, rest = _bucket(kb, look, terms, p)
    assert found is not None
    out = [c for c in found if not any(
        c.args[i] is not terms[at] for i, at in rest)] if rest else list(found)  # type: ignore[attr-defined]
    return out if len(out) < 2 else sorted(out, key=str)


def _inert(r: Reasoner, rule: Rule, agenda: deque[Term | Rule]) -> bool:
    """Would draining ``agenda`` do nothing, ``rule`` being the one activated?"""
    by_trigger = r._by_trigger
    for item in agenda:
        if type(item) is App:  # (what literal_key gives, at once)
            k: Key | None = (False, item.functor, len(item.args))
        elif isinstance(item, Rule):
            return False
        else:
            k = literal_key(item)
        if k is not None:
            for rr, _ in by_trigger.get(k, ()):
                if rr is rule:
                    return False
    return True

