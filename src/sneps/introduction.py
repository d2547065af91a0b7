"""Introduction, as SNIP does it in backward inference: of rules, and of conjunctions.

:class:`Introduction` is the layer of :class:`~sneps.inference.Reasoner` that proves a
ground entailment asked about by assuming its antecedents (rule introduction), answers a
conjunction asked about by joining its parts' answers, and believes ``and{...}`` and
``nor{...}`` when all their parts hold (and- and ``andor(0,0)``-introduction).
"""

from __future__ import annotations

from collections import deque

from .chaining import Chaining
from .kb import Justification
from .matching import Subst, distinct, match
from .terms import AndOr, Entail, Term, complement, neg, substitute, variables

__all__ = ["Introduction"]


class Introduction(Chaining):
    """Rule, and- and nor-introduction (a layer of :class:`~sneps.inference.Reasoner`)."""

    _introducing: set[Term]
    _new: list[Term] | None

    def ask(self, p: Term, infer: bool = True) -> list[Term]:
        """The answers to ``p`` (see :meth:`sneps.inference.Reasoner.ask`)."""
        raise NotImplementedError

    def _introduce(self, goal: Term) -> bool:
        """Rule introduction, as SNIP does it during backward inference.

        The ground entailment ``goal`` (``=>``/``v=>`` with one antecedent, or ``&=>``) is
        proved by assuming its antecedents and deriving every consequent from them; it is
        then believed as derived, resting on the hypotheses the consequents rest on, but the
        antecedents (their origin set less the assumptions, in SNePS's terms). Not for an
        or-entailment of several antecedents, nor a numerical one, nor one with free
        variables (no ``all``-introduction), as in SNePS 2.8. Returns whether ``goal`` is
        believed.

        The assumptions are made with the knowledge base's own operations and withdrawn
        afterwards, with whatever rested on them: a hypothetical context, in one place.
        """
        kb = self.kb
        if kb.believes(goal):
            return True
        if not isinstance(goal, Entail) or not goal.is_ground or goal in self._introducing:
            return False
        if goal.kind == "num" or (goal.kind == "or" and len(goal.ants) != 1):
            return False
        ants = sorted(goal.ants, key=str)
        if any(kb.believes(complement(a)) for a in ants):
            return False  # (assuming them would be assuming a contradiction)
        assumed = [a for a in ants if not kb.believes(a)]
        support: set[Term] = set()
        proved = True
        outer = (self._agenda, self._forward, self._query, self._new)
        self._introducing.add(goal)
        self._agenda, self._forward, self._query, self._new = deque(), False, None, None
        try:
            for a in assumed:
                kb.assert_hypothesis(a)
            for c in sorted(goal.cqs, key=str):
                if not (kb.believes(c) or c in self.ask(c)):
                    proved = False
                    break
                support |= kb.support(c)
        finally:
            for a in reversed(assumed):
                kb.unassert(a)
            self._agenda, self._forward, self._query, self._new = outer
            self._introducing.discard(goal)
        if not proved:
            return False
        premises = tuple(sorted(support.difference(ants), key=str))
        if not all(kb.believes(t) for t in premises):
            return False
        kb.add_derived(goal, Justification(None, premises))
        return kb.believes(goal)

    def _conjunction(self, c: AndOr, parts: list[Term]) -> list[Term]:
        """The answers to a conjunction ``c`` or to its negation.

        ``c`` is ``and{...}``, or ``nor{...}``: the conjunction of the complements. The
        answers are the instances of ``c`` that hold (its parts' answers joined:
        ``and{Parent(homer, ?k), Female(?k)}``), and the instances of its negation
        (``nand{...}``, ``or{...}``) that hold because one part's complement does, or
        because they are believed as such. Each once, sorted, as for a literal.
        """
        kb = self.kb
        out: set[Term] = set()
        for inst in (c, neg(c)):
            if inst.is_ground:
                if kb.believes(inst):
                    out.add(inst)
            else:  # a told connective of this form (every told connective is a rule)
                for t in self.rules:
                    if isinstance(t, AndOr) and match(inst, t, {}) is not None:
                        out.add(t)
        for joined in self._join(parts):
            inst = substitute(c, joined)
            out.add(inst)
            if inst.is_ground and not kb.believes(inst):
                self._introduce_conjunction(inst, [substitute(x, joined) for x in parts])
        for part in parts:
            against = complement(part)
            for answer in self.ask(part):
                s = match(against, answer, {})
                if s is not None and distinct(s, s) and (inst := substitute(c, s)).is_ground:
                    out.add(neg(inst))
        return sorted(out, key=str)

    def _introduce_conjunction(self, c: Term, parts: list[Term]) -> None:
        """And-introduction and ``andor(0,0)``-introduction, as SNIP does in backward chaining.

        With ``andor(n,n)``, ``P1, ..., Pn`` give ``and{P1, ..., Pn}``; ``~P1, ..., ~Pn``
        give ``nor{P1, ..., Pn}``. The ground conjunction ``c`` whose ``parts`` all hold is
        believed as derived from the beliefs they hold by (its origin sets are theirs,
        joined); it is withdrawn with them.
        """
        held = [self._held(x) for x in parts]
        premises = tuple(h for h in held if h is not None)
        if len(premises) == len(parts):
            self.kb.add_derived(c, Justification(None, premises))

    def _join(self, parts: list[Term]) -> list[Subst]:
        """The bindings under which every part follows.

        The parts' answers joined, the part with the fewest unbound variables first.
        """
        bindings: list[Subst] = [{}]
        todo = list(parts)
        while todo and bindings:
            unbound = [sum(1 for v in variables(c) if v not in bindings[0]) for c in todo]
            c = todo.pop(unbound.index(min(unbound)))
            step: list[Subst] = []
            for s in bindings:
                q = substitute(c, s)
                for answer in self.ask(q):
                    s2 = match(q, answer, dict(s))
                    # Distinct variables stand for distinct terms (the unique variable
                    # binding rule, as in rules): and{P(?x, b), P(?y, b)} needs two Ps.
                    if s2 is not None and distinct(s2, s2):
                        step.append(s2)
            bindings = step
        return bindings
