"""Forward chaining: firing the rules a new belief triggers, and what they conclude.

Each newly believed proposition is matched against the rules that have an argument like it
(an index on predicates); the rest of a rule's variables are bound by joining with believed
literals (indexes on arguments), and each instance whose arguments are now decided is
concluded. Conclusions are believed with their justification and propagate in turn, until
nothing new follows. During a backward inference the same agenda runs, restricted to the
rules the question activated.
"""

from __future__ import annotations

import gc
from collections import deque
from collections.abc import Callable, Iterator

from .backward import MAX_DEPTH, Query
from .connectives import TALLY_MIN, Tally, evaluate_connective, evaluate_nexists
from .kb import Justification, Key, KnowledgeBase, distribution, literal_key
from .matching import Subst, distinct, literal_args, match_args, match_literal, match_subsets
from .rules import Rule
from .terms import App, Constant, Not, Term, TermSet, Variable, app, neg, substitute, var
from .walks import instantiator

__all__ = ["MAX_DEPTH", "Chaining"]


# Justification(rule, premises), without the named tuple's constructor in Python
_justification = tuple.__new__


_LOOSE: dict[Term, Term] = {}


def loose(pattern: Term) -> Term:
    """The literal ``pattern`` with a fresh variable for each set in an argument place.

    What to look up the beliefs it may be reduced from by (``P({a, b}, c)`` gives ``P(#s0,
    c)``).
    """
    found = _LOOSE.get(pattern)
    if found is not None:
        return found
    atom = pattern.arg if isinstance(pattern, Not) else pattern
    if not isinstance(atom, App):
        return pattern
    args = [var(f"#s{i}") if type(a) is TermSet else a for i, a in enumerate(atom.args)]
    result = app(atom.functor, *args)
    if isinstance(pattern, Not):
        result = neg(result)
    if len(_LOOSE) < 100_000:
        _LOOSE[pattern] = result
    return result


def _constants(s: Subst) -> bool:
    """Does ``s`` bind constants only?"""
    for t in s.values():  # noqa: SIM110 (a loop: cheaper than all() over a generator)
        if type(t) is not Constant:
            return False
    return True


def _setless(s: Subst) -> bool:
    """Does ``s`` bind no variable to a set?"""
    for t in s.values():  # noqa: SIM110 (a loop: cheaper than a map of type, or all())
        if type(t) is TermSet:
            return False
    return True


_CONSTANTS = (Constant, Constant)  # (the types of one or two arguments, constants)


def _spent(i: int, s: Subst, skips: int) -> Iterator[Subst]:
    """What a binding walk of :meth:`Chaining._bindings` is left as, once done with."""
    return iter(())


class Chaining:
    """The agenda of a :class:`~sneps.inference.Reasoner`: firing rules and concluding."""

    kb: KnowledgeBase
    on_warning: Callable[[str], None]
    rules: dict[Term, Rule]
    _by_trigger: dict[Key, list[tuple[Rule, Term]]]
    _agenda: deque[Term | Rule] | None
    _query: Query | None
    _forward: bool
    _warned: set[frozenset[Term]]
    _depths: dict[Term, int]
    _tallied: dict[Term, list[Tally]]
    # rules concluding a whendo or wheneverdo, by the key of the policy's condition
    _by_policy: dict[Key, list[tuple[Rule, Term, Term]]]
    # rules whose conclusions are shallow enough (Chaining._shallow), by rule
    _shallows: dict[Rule, bool]

    def _run_forward(self, start: Callable[[], object], seeds: list[Term]) -> None:
        outer = (self._agenda, self._forward, self._query)
        self._agenda = deque()
        self._forward = True
        self._query = None
        try:
            start()
            queued = set(self._agenda)
            for seed in seeds:
                if self.kb.believes(seed) and seed not in queued:
                    queued.add(seed)
                    self._agenda.append(seed)
            self._drain(None)
        finally:
            self._agenda, self._forward, self._query = outer


    def _drain(self, q: Query | None) -> None:
        # Inference makes many small, acyclic objects: the cyclic garbage collector only
        # costs time here, so it waits until the agenda is empty.
        was_enabled = gc.isenabled()
        gc.disable()
        try:
            self._drain_agenda(q)
        finally:
            if was_enabled:
                gc.enable()

    def _drain_agenda(self, q: Query | None) -> None:
        agenda = self._agenda
        assert agenda is not None
        while True:
            if q is not None and q.fresh:
                # subgoals put off for the seed's beliefs: those already believed bind them
                sw = q.fresh.pop()
                self.kb.reduce(sw.seed)
                for cand in list(self.kb.candidates(sw.seed)):
                    q.sideways_from(cand, sw)
                continue
            if q is not None and q.pending:
                rule, binding, ant = q.pending.popleft()
                if rule.one and len(binding) == len(rule.vars):
                    # (what _fire does, at once: an activated rule whose antecedent is not
                    # believed yet waits for it, and fires when it is, from the agenda)
                    if rule.term in self.rules:
                        assert ant is not None
                        kb = self.kb
                        if ant in kb.hypotheses or ant in kb.derived or kb.believes(ant):
                            for make in rule.cq_make:
                                self._conclude(make(binding), rule, (ant,))
                        elif _setless(binding):
                            # (a set bound to a variable: its antecedent's instance is not
                            # matched by a belief, the general path decides)
                            waiting = q.waiting.get(ant)
                            if waiting is None:
                                q.waiting[ant] = {rule: binding}
                            else:
                                waiting[rule] = binding
                    continue
                # (every extension of an activation's binding is allowed: no need to ask q)
                if ant is not None:  # (what _fire does, with the antecedent activation made)
                    if rule.term in self.rules:
                        self._fire_one(rule, binding, None, ant)
                    continue
                self._fire(rule, binding, None)
                continue
            if not agenda:
                break
            item = agenda.popleft()
            if isinstance(item, Rule):
                self._fire(item, {}, None)
            else:
                self._triggered(item, q)

    def _triggered(self, p: Term, q: Query | None) -> None:
        if type(p) is App:  # (what literal_key gives, at once)
            key: Key = (False, p.functor, len(p.args))
        else:
            found = literal_key(p)
            if found is None:
                return
            key = found
        if q is not None:
            self._triggered_in(p, key, q)
            return
        if type(p) is App and self.kb.with_sets.get(key) and distribution(p):
            # Forward inference from P({a, b}) derives its members (reduction inference),
            # which go on the agenda in turn.
            for member in distribution(p):
                self.kb.believes(member)
        for rule, pat in self._by_trigger.get(key, ()):
            if rule.one:
                self._one_triggered(rule, pat, p, None)
            else:
                self._rule_triggered(rule, pat, p, None)
        if self._by_policy:
            self._into_policies(p, key)

    def _triggered_in(self, p: Term, key: Key, q: Query) -> None:
        """:meth:`_triggered` during the backward inference ``q``: its activated rules only."""
        if q.sideways:
            q.sideways_from(p)
        waiting = q.waiting.get(p)
        activated = q.activations
        for rule, pat in self._by_trigger.get(key, ()):
            if rule not in activated:
                continue
            if not rule.one:
                self._rule_triggered(rule, pat, p, q)
                continue
            s = waiting.get(rule) if waiting is not None else None
            if s is None:
                self._one_triggered(rule, pat, p, q)
                continue
            # An activation waiting for p: p is its antecedent's instance, and what matching
            # p binds is its binding, allowed (what _one_triggered does, at once).
            kb = self.kb
            if rule.term in self.rules and (
                p in kb.hypotheses or p in kb.derived or kb.believes(p)
            ):
                for make in rule.cq_make:
                    self._conclude(make(s), rule, (p,))

    def _rule_triggered(self, rule: Rule, pat: Term, p: Term, q: Query | None) -> None:
        """What :meth:`_fire` does for ``rule`` (not ``one``) when ``p`` is like ``pat``."""
        if rule.set_pats and pat in rule.set_pats:
            self._set_triggered(rule, pat, p, q)
            return
        s = match_literal(pat, p, {})
        if s is None or not distinct(s, rule.vars + rule.inner if rule.inner else rule.vars):
            return
        if rule.kind == "nexists":
            s = {v: t for v, t in s.items() if v not in rule.inner}
        self._fire(rule, s, q)

    def _set_triggered(self, rule: Rule, pat: Term, p: Term, q: Query | None) -> None:
        """What :meth:`_fire` does for ``rule`` when ``p`` is like ``pat``, a set pattern."""
        for s1 in list(match_subsets(pat, p, {})):
            if distinct(s1, rule.vars + rule.inner if rule.inner else rule.vars):
                if rule.kind == "nexists":
                    s1 = {v: t for v, t in s1.items() if v not in rule.inner}
                self._fire(rule, s1, q)

    def _into_policies(self, p: Term, key: Key) -> None:
        """Forward inference into a policy a rule concludes.

        ``p`` is like the condition of a ``whendo`` or ``wheneverdo`` that a rule could
        conclude (``all(p)(Person(p) => whendo(Is(p, here), say(p)))`` and ``Is(Bill,
        here)``), so the policy's instance is asked for by backward inference; once
        believed, the executive adopts it, and it acts on ``p``.
        """
        for rule, concl, cond in list(self._by_policy.get(key, ())):
            if rule.term not in self.rules:
                continue
            for s in list(match_subsets(cond, p, {})):
                goal = substitute(concl, s)
                if distinct(s, rule.vars) and not self.kb.believes(goal):
                    self._ask_for(goal)

    def _fire(self, rule: Rule, s0: Subst, q: Query | None) -> None:
        if rule.term not in self.rules:
            return
        if rule.kind == "generic":
            if all(v in s0 for v in rule.vars):
                self._conclude(substitute(rule.cqs[0], s0), rule, ())
            return
        if len(s0) >= len(rule.vars) and all(v in s0 for v in rule.vars):
            # (what _bindings would yield: s0 alone, without a generator)
            if q is None or q.allowed(rule, s0):
                self._evaluate(rule, s0)
            return
        if rule.one:
            self._fire_one(rule, s0, q)
            return
        for s in self._bindings(rule, s0):
            if q is not None and not q.allowed(rule, s):
                continue
            self._evaluate(rule, s)

    def _fire_one(self, rule: Rule, s0: Subst, q: Query | None, pat: Term | None = None) -> None:
        """:meth:`_bindings` then :meth:`_evaluate`, for a rule of one literal antecedent.

        (:attr:`~sneps.rules.Rule.one`.) Each believed literal its antecedent matches binds
        every variable of the rule and is the antecedent's instance: it is concluded from at
        once, in the order the literals were believed, as the general path would. (``pat``:
        the antecedent's instance by ``s0``, when made already.)
        """
        kb = self.kb
        assert rule.ant_make is not None
        if pat is None:
            pat = rule.ant_make(s0)
        kb.reduce(pat)
        cands = list(kb.candidates(pat))
        if not cands:
            return
        want = rule.vars
        nwant = len(want)
        pargs = literal_args(pat)
        hyps, derived = kb.hypotheses, kb.derived
        makes = rule.cq_make
        shallow = self._shallow(rule)
        add = kb.add_derived
        term = rule.term
        # (a pattern of distinct variables s0 does not bind, P(?x, ?y): each candidate's
        # arguments are the binding, unless one is a set, which a variable does not match)
        plain = (pargs is not None and not s0 and len(set(pargs)) == len(pargs)
                 and all(type(a) is Variable for a in pargs))
        # (a candidate has the pattern's key, so as many arguments: zip needs no strict=;
        # a set among one or two of them is found by two type tests, as in kb._index)
        few = plain and 0 < len(pargs) < 3  # type: ignore[arg-type]
        # (two variables of the rule, the pattern's: distinct when the arguments are not one
        # term, interned; kinds, the types of the arguments, say when all are constants)
        pair = few and nwant == 2 and len(pargs) == 2  # type: ignore[arg-type]
        s: Subst | None
        for cand in cands:
            if plain:
                cargs = (cand.arg if type(cand) is Not else cand).args  # type: ignore[attr-defined]
                kinds = (type(cargs[0]), type(cargs[-1])) if few else tuple(map(type, cargs))
                if TermSet in kinds or (pair and cargs[0] is cargs[1]):
                    continue
                s = dict(zip(pargs, cargs))  # type: ignore[arg-type]  # noqa: B905
            else:
                kinds = ()
                s = match_literal(pat, cand, s0) if pargs is None else match_args(pargs, cand, s0)
            if s is None:
                continue
            if len(s) != nwant:
                if not distinct(s, want):
                    continue
                s = {v: s[v] for v in want}
            elif nwant > 1 and not pair and len(set(s.values())) != nwant:
                continue  # (what distinct says when s binds the rule's variables only)
            if q is not None and not q.allowed(rule, s):
                continue
            # (what _one_triggered does, at once; a conclusion of constants in every variable's
            # place is as deep as the rule's: no depth to compute)
            if not (cand in hyps or cand in derived or kb.believes(cand)):
                continue
            if shallow and (kinds == _CONSTANTS or _constants(s)):
                why = _justification(Justification, (term, (cand,), "der"))
                for make in makes:
                    add(make(s), why)
            else:
                for make in makes:
                    self._conclude(make(s), rule, (cand,))

    def _shallow(self, rule: Rule) -> bool:
        """Are the conclusions of ``rule`` within MAX_DEPTH when constants bind its variables?

        (A variable counts as a constant in :meth:`_depth`: the instance is as deep.)
        """
        found = self._shallows.get(rule)
        if found is None:
            found = True
            for c in rule.cqs:
                if self._depth(c) > MAX_DEPTH:
                    found = False
            self._shallows[rule] = found
        return found

    def _one_triggered(self, rule: Rule, pat: Term, p: Term, q: Query | None) -> None:
        """What :meth:`_fire` does for a rule of one antecedent ``pat`` that ``p`` is like.

        ``p`` binds every variable of ``rule`` (:attr:`~sneps.rules.Rule.one`) and is its
        antecedent's instance.
        """
        pargs = literal_args(pat)
        s = match_literal(pat, p, {}) if pargs is None else match_args(pargs, p, {})
        if (s is not None and (len(s) < 2 or distinct(s, rule.vars)) and rule.term in self.rules
                and (q is None or q.allowed(rule, s))):
            # Conclude from p, when believed, the instances under s (what _evaluate does)
            kb = self.kb
            if p in kb.hypotheses or p in kb.derived or kb.believes(p):
                for make in rule.cq_make:
                    self._conclude(make(s), rule, (p,))

    def _bindings(self, rule: Rule, s0: Subst) -> Iterator[Subst]:
        """Complete ``s0`` to bindings of all the rule's variables.

        Its argument patterns are joined with believed literals.
        """
        if all(v in s0 for v in rule.vars):
            yield s0
            return
        seen: set[frozenset[tuple[Variable, Term]]] = set()
        group_vars = rule.group_vars
        order = sorted(
            range(len(rule.groups)), key=lambda i: sum(1 for v in group_vars[i] if v not in s0)
        )
        groups = [rule.groups[i] for i in order]
        needs = [group_vars[i] for i in order]
        want = rule.vars
        kb = self.kb

        def rec(i: int, s: Subst, skips: int) -> Iterator[Subst]:
            if all(v in s for v in want):
                frozen = frozenset((v, s[v]) for v in want)
                if frozen not in seen:
                    seen.add(frozen)
                    yield {v: s[v] for v in want}
                return
            if i == len(groups):
                return
            group = groups[i]
            if all(v in s for v in needs[i]):
                yield from rec(i + 1, s, skips)
                return
            for alt in group:
                pat = substitute(alt, s)
                if rule.set_pats and alt in rule.set_pats:
                    for cand in list(kb.candidates(loose(pat))):
                        for s3 in list(match_subsets(pat, cand, s)):
                            if distinct(s3, want):
                                yield from rec(
                                    i + 1,
                                    {v: t for v, t in s3.items() if v in want or v in s},
                                    skips,
                                )
                    continue
                kb.reduce(pat)
                for cand in list(kb.candidates(pat)):
                    s2 = match_literal(pat, cand, s)
                    if s2 is not None and distinct(s2, want):
                        yield from rec(
                            i + 1, {v: t for v, t in s2.items() if v in want or v in s}, skips
                        )
            if skips < rule.skips:
                yield from rec(i + 1, s, skips + 1)

        try:
            yield from rec(0, dict(s0), 0)
        finally:
            rec = _spent  # (rec referred to itself: freed now, not left to the collector)

    # ------------------------------------------------------------------ evaluation

    def _evaluate(self, rule: Rule, s: Subst) -> None:
        kb = self.kb
        if rule.kind == "entail":
            if len(rule.args) == 1 and not rule.special:  # (the common rule: one antecedent)
                ant = instantiator(rule.args[0])(s)
                if ant in kb.hypotheses or ant in kb.derived or kb.believes(ant):
                    for c in rule.cqs:
                        self._conclude(instantiator(c)(s), rule, (ant,))
                return
            ants = [substitute(a, s) for a in rule.args]
            if rule.special:
                true = self._true_antecedents(rule, ants, s)
            else:
                true = [a for a in ants if kb.believes(a)]
            assert rule.lo is not None
            if len(true) >= rule.lo:
                for c in rule.cqs:
                    self._conclude(substitute(c, s), rule, tuple(true[: rule.lo]))
            return
        if rule.kind in ("andor", "thresh"):
            lo, hi = rule.lo, rule.hi
            assert lo is not None and hi is not None
            tally = self._tally(rule, s) if len(rule.args) >= TALLY_MIN else None
            args = tally.args if tally is not None else [substitute(a, s) for a in rule.args]
            evaluate_connective(
                kb, rule.kind, lo, hi, args, lambda p, why: self._conclude(p, rule, why), tally,
            )
            return
        if rule.kind == "nexists":
            self._evaluate_nexists(rule, s)

    def _true_antecedents(self, rule: Rule, ants: list[Term], s: Subst) -> list[Term]:
        """The beliefs that make the antecedents ``ants`` true, one per true antecedent.

        ``ants`` is the instance of ``rule`` under ``s``. A belief is the antecedent itself
        when believed; a conjunction whose parts are (and-introduction: the conjunction is
        then believed); a belief with a superset in a set's place (reduction inference);
        during backward inference, an entailment proved by rule introduction.
        """
        kb = self.kb
        true: list[Term] = []
        for pat, inst in zip(rule.args, ants):  # noqa: B905 (ants: one per argument)
            if kb.believes(inst):
                true.append(inst)
            elif pat in rule.conj_ants:
                held = [self._held(substitute(x, s)) for x in rule.conj_ants[pat]]
                if all(h is not None for h in held):
                    kb.add_derived(
                        inst, Justification(None, tuple(h for h in held if h is not None))
                    )
                    if kb.believes(inst):
                        true.append(inst)
            elif pat in rule.set_pats:
                h = self._held(inst)
                if h is not None:
                    true.append(h)
            elif pat in rule.rule_ants and self._query is not None and self._introduce(inst):
                true.append(inst)
        return true

    def _held(self, p: Term) -> Term | None:
        """The belief by which the literal ``p`` holds.

        ``p`` itself, or (reduction inference) a belief with a superset of each of ``p``'s
        sets in its place.
        """
        kb = self.kb
        if kb.believes(p):
            return p
        atom = p.arg if isinstance(p, Not) else p
        if not isinstance(atom, App) or TermSet not in map(type, atom.args):
            return None
        for cand in kb.candidates(loose(p)):
            if next(match_subsets(p, cand, {}), None) is not None:
                return cand
        return None

    def _introduce(self, goal: Term) -> bool:
        """Rule introduction (see :meth:`sneps.inference.Reasoner._introduce`)."""
        return False

    def _ask_for(self, goal: Term) -> None:
        """Backward inference for ``goal`` (see :meth:`sneps.inference.Reasoner.ask`)."""

    def _tally(self, rule: Rule, s: Subst) -> Tally:
        """The tally of the instance of ``rule`` under ``s`` (made on first use)."""
        key = frozenset(s.items())
        found = rule.tallies.get(key)
        if found is None:
            found = rule.tallies[key] = Tally.of([substitute(a, s) for a in rule.args], self.kb)
            for t in found.places:
                self._tallied.setdefault(t, []).append(found)
        return found

    def _evaluate_nexists(self, rule: Rule, s: Subst) -> None:
        evaluate_nexists(
            self.kb, rule.args, rule.cqs, rule.inner, (rule.lo, rule.hi, rule.total), s,
            lambda p, why: self._conclude(p, rule, why),
        )

    def _conclude(self, p: Term, rule: Rule, premises: tuple[Term, ...]) -> None:
        depth = self._depths.get(p)
        if (depth if depth is not None else self._depth(p)) > MAX_DEPTH:
            key = frozenset((rule.term,))
            if key not in self._warned:
                self._warned.add(key)
                self.on_warning(f"inference stopped building ever deeper terms with {rule.term}")
            return
        self.kb.add_derived(p, _justification(Justification, (rule.term, premises, "der")))

    def _depth(self, t: Term) -> int:
        if type(t) is App:
            d = self._depths.get(t)
            if d is not None:
                return d
            d = 0
            for a in t.args:  # (most terms: constants in every place, depth 1)
                k = type(a)
                if k is not Constant and k is not Variable:
                    d = max(d, self._depth(a))
            d += 1
            self._depths[t] = d
            return d
        if isinstance(t, Not):
            return self._depth(t.arg)
        if not isinstance(t, App):
            return 0
        d = self._depths.get(t)
        if d is None:
            d = 1 + max((self._depth(a) for a in t.args), default=0)
            self._depths[t] = d
        return d
