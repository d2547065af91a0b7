"""The reasoner: telling, asking and withdrawing beliefs, with inference.

:class:`Reasoner` is the front; how it reasons is in its own modules: :mod:`sneps.matching`
(matching and unification), :mod:`sneps.rules` (a believed connective compiled into a rule),
:mod:`sneps.connectives` (what andor and thresh conclude), :mod:`sneps.backward` and
:mod:`sneps.chaining` (backward and forward chaining), :mod:`sneps.introduction` (rule,
and- and nor-introduction). ``docs/reasoning.md`` says what each connective concludes and
how the two kinds of chaining work together.
"""

from __future__ import annotations

import gc
from collections import deque
from collections.abc import Callable, Iterable
from typing import Any

from .backward import Activation, Query, relevant_keys
from .chaining import MAX_DEPTH
from .connectives import Tally
from .instances import instances
from .introduction import Introduction
from .kb import (
    ChangeKey,
    Key,
    KnowledgeBase,
    dependency_key,
    distribution,
    literal_key,
)
from .matching import (
    canonical,
    distinct,
    match,
    match_literal,
    unify,
)
from .replay import Situation, Watch, matching, watched_matches
from .rules import Rule, compile_rule, conjunction_of
from .shapes import Shape, Template
from .terms import (
    App,
    Entail,
    Not,
    Term,
    built_complement,
    complement,
    is_literal,
    is_rule,
    neg,
    variables,
)
from .whole import whole_ask

__all__ = [
    "MAX_DEPTH",
    "Reasoner",
    "Rule",
    "canonical",
    "compile_rule",
    "match",
    "match_literal",
    "unify",
]

# The names this module held before it was split, importable from here as before.
_Query, _Activation, _relevant, _distinct = Query, Activation, relevant_keys, distinct
_conjunction_of = conjunction_of


Warn = Callable[[str], None]
_MAX_CACHED = 100_000  # answers (and activations) kept at most; beyond, the cache starts again


_TABLE = Term._table  # every term built (the complement of an atom is found there, if built)

# answers, the change keys they depend on, the knowledge base's version, the rules' version
_Cached = tuple[tuple[Term, ...], frozenset[ChangeKey], int, int]


# The policies forward inference looks into when a rule concludes them (SNeRE: "if SNIP
# forward chains into p", for whendo(p, a) and wheneverdo(p, a)).
FORWARD_POLICIES = frozenset({"whendo", "wheneverdo"})


def _policies_concluded(rule: Rule) -> list[tuple[Key, Term, Term]]:
    """The ``whendo``/``wheneverdo`` conclusions of ``rule``.

    Each comes with its condition and the condition's key.
    """
    out: list[tuple[Key, Term, Term]] = []
    for pat in rule.conclusions:
        if type(pat) is App and pat.functor in FORWARD_POLICIES and len(pat.args) == 2:
            cond = pat.args[0]
            if (ckey := literal_key(cond)) is not None:
                out.append((ckey, pat, cond))
    return out


class Reasoner(Introduction):
    """Inference over a :class:`~sneps.kb.KnowledgeBase`.

    ``tell`` asserts (and with ``forward=True`` forward-chains), ``ask`` answers by
    backward inference, ``untell`` withdraws. Contradictions are reported through
    ``on_warning`` and never raised.
    """

    whole_step = True  # a question of one activation in one step (sneps.whole); False: off

    def __init__(self, kb: KnowledgeBase | None = None, on_warning: Warn | None = None) -> None:
        self.kb = kb if kb is not None else KnowledgeBase()
        self.on_warning: Warn = on_warning if on_warning is not None else (lambda m: None)
        self.rules: dict[Term, Rule] = {}
        self._by_trigger: dict[Key, list[tuple[Rule, Term]]] = {}
        self._by_conclusion: dict[Key, list[tuple[Rule, Term]]] = {}
        self._agenda: deque[Term | Rule] | None = None
        self._query: Query | None = None
        self._forward = False
        self._warned: set[frozenset[Term]] = set()
        self._depths: dict[Term, int] = {}
        self._shallows: dict[Rule, bool] = {}
        self._tallied: dict[Term, list[Tally]] = {}  # the tallies each belief counts in
        self._answers: dict[Term, _Cached] = {}
        self._situations: dict[Term, list[Situation]] = {}  # (sneps.replay)
        self._activations: dict[Term, Activation] = {}
        self._asked: set[Term] = set()  # questions and goals met once (see _again)
        self._open: dict[Term, tuple[int, bool]] = {}  # open_conclusions, per rules' version
        self._rules_version = 0
        self._shapes: dict[Shape, tuple[int, Template | None, bool]] = {}  # (sneps.shapes)
        self._whole_keys: dict[Key | None, int] = {}  # (sneps.whole: at which rules' version)
        self._by_policy: dict[Key, list[tuple[Rule, Term, Term]]] = {}
        self._new: list[Term] | None = None  # what a forward inference believed, as it went
        self._introducing: set[Term] = set()  # rules being introduced (a cycle proves nothing)
        self._wonder_listeners: list[Callable[[Term], None]] = []
        self._wondered: set[Term] = set()
        self.kb.on_believe(self._believed)
        self.kb.on_disbelieve(self._disbelieved)
        for p in list(self.kb.beliefs()):
            self._believed(p)

    # ------------------------------------------------------------------ public

    def tell(self, p: Term, forward: bool = False) -> list[Term]:
        """Assert ``p`` as a hypothesis; with ``forward``, derive what follows from it.

        Returns the propositions that became believed, in the order they did: ``p`` first
        when it was not believed before, then (with ``forward``) what was derived (SNePS
        2.8's ``P!`` prints them). Members a set argument distributes to are among them
        (their justification's rule is None).
        """
        if not forward or (
            self._agenda is None and (lkey := literal_key(p)) is not None
            and not self._by_trigger.get(lkey) and not distribution(p)
            and not self._by_policy.get(lkey)
        ):
            # Nothing could follow from it forward: no rule is triggered by such a literal
            # (and it distributes to no other literal), so it is simply asserted.
            return [p] if self.kb.assert_hypothesis(p) else []
        return self._recording(lambda: self._run_forward(lambda: self.kb.assert_hypothesis(p), [p]))

    def forward(self, ps: Iterable[Term]) -> list[Term]:
        """Forward-chain from beliefs already held (e.g. percepts just asserted).

        Returns what became believed, in order.
        """
        ps = list(ps)
        return self._recording(lambda: self._run_forward(lambda: None, ps))

    def _recording(self, run: Callable[[], None]) -> list[Term]:
        """Run ``run``, returning what became believed during it."""
        outer = self._new
        new: list[Term] = []
        self._new = new
        try:
            run()
        finally:
            self._new = outer
        if outer is not None:
            outer.extend(new)
        return [t for t in dict.fromkeys(new) if self.kb.believes(t)]

    def on_wonder(self, listener: Callable[[Term], None]) -> None:
        """Call ``listener(goal)`` for each proposition backward inference takes up.

        The question asked, and each subgoal it activates (a pattern, with variables renamed
        ``#0``, ``#1``... and without its negation), once per question asked from outside
        inference. (SNeRE's ``ifdo(P, a)`` performs ``a`` when SNIP backchains into ``P``.)
        """
        self._wonder_listeners.append(listener)

    def _wonder(self, goal: Term) -> None:
        if goal in self._wondered:
            return
        self._wondered.add(goal)
        for listener in self._wonder_listeners:
            listener(goal)

    def untell(self, p: Term) -> list[Term]:
        """Withdraw the hypothesis ``p`` and whatever rested on it; returns what was withdrawn."""
        return self.kb.unassert(p)

    def ask(self, p: Term, infer: bool = True) -> list[Term]:
        """Every believed instance of ``p`` after backward inference, sorted and each once.

        Or of its negation. With ``infer=False`` nothing is derived.

        A question that is an entailment (``robin => animal``, ``{a, ~b} &=> c``: one
        antecedent, or an and-entailment) and is not believed is proved by rule
        introduction (:meth:`_introduce`).
        """
        if infer and self._wonder_listeners:
            if self._query is None and self._agenda is None:
                self._wondered = set()  # a question from outside inference
            self._wonder(p)
        if infer:
            cached = self._answers.get(p)
            if cached is not None and self._still_valid(cached):
                return list(cached[0])
        if is_literal(p):
            if not infer:
                return self._instances(p)
            lkey = literal_key(p)
            if p.is_ground and self.kb.believes(p) and (
                lkey is None or not self._by_conclusion.get((not lkey[0], lkey[1], lkey[2]))
            ):
                # A believed answer is given at once (one index look-up) when no rule could
                # conclude its negation; otherwise both p and ~p are looked for, so that
                # the answer does not depend on what an earlier question derived.
                comp = complement(p)
                return sorted((p, comp), key=str) if self.kb.believes(comp) else [p]
            key = p  # the answers are remembered for the question as asked
            if lkey is not None and not (
                self._by_conclusion.get((False, lkey[1], lkey[2]))
                or self._by_conclusion.get((True, lkey[1], lkey[2]))
            ):
                # No rule concludes it: the index is the answer, which stands while no
                # literal it could match changes (and no rule comes).
                dep = dependency_key(p)
                relevant = frozenset(() if dep is None else (dep,))
                answers = self._instances(p)
            elif not self.whole_step or (stepped := whole_ask(self, p, lkey)) is None:
                relevant = self._backward(p)
                answers = self._instances(p)
            else:
                relevant, answers = stepped  # (sneps.whole: one activation, one step)
            if self._again(key, self._answers):
                self._answers[key] = (
                    tuple(answers),
                    relevant,
                    self.kb.version,
                    self._rules_version,
                )
            return answers
        found = conjunction_of(p) if infer else None
        if found is not None:
            return self._conjunction(*found)
        if self.kb.believes(p):
            return [p]
        return [p] if infer and isinstance(p, Entail) and self._introduce(p) else []

    def remembered(self, p: Term) -> object | None:
        """What is remembered of the answers to the question ``p``, when they stand, or None.

        They are what :meth:`ask` would answer now without inferring anything. A token for
        :meth:`stands`, for an asker keeping what it made of the answers.
        """
        cached = self._answers.get(p)
        return cached if cached is not None and self._still_valid(cached) else None

    def stands(self, p: Term, remembered: object) -> bool:
        """Does what :meth:`remembered` gave for ``p`` still stand?

        It does while no rule came or went, no belief the answers depend on changed, and
        the answers were not forgotten.
        """
        cached = self._answers.get(p)
        return cached is remembered and cached is not None and self._still_valid(cached)

    def prepare(self, p: Term) -> None:
        """Take up the question ``p`` ahead of need, as a question asked before (issue 17).

        Its activation, which depends on the rules only, is made and kept: nothing is
        derived or wondered, no answer changes; the first time ``p`` is asked after costs
        what a second time does (the executive prepares its questions between events).
        """
        lkey = literal_key(p) if self._query is None and self._agenda is None else None
        by = self._by_conclusion
        if lkey is None or not (by.get((False, lkey[1], lkey[2])) or by.get((True, *lkey[1:]))):
            return  # (no rule concludes it: ask answers it from the index)
        key = canonical(p)
        found = self._activations.get(key)
        if found is None or found.rules_version != self._rules_version:
            if len(self._asked) >= _MAX_CACHED:
                self._asked.clear()
            self._asked.update((p, key))
            self._activate(Query(self), p)

    def _ask_for(self, goal: Term) -> None:
        self.ask(goal)

    def never_about(self, functor: str, arity: int, head: str) -> bool:
        """Is a question ``functor(h..., ...)`` sure to have no answer?

        The question has an argument of head ``h`` in first place; it has none when no such
        literal was ever believed (either sign) and no rule concludes ``functor``. Two index
        look-ups, no term built: the executive asks it before the questions about an act's
        preconditions, effects and plans.
        """
        by = self._by_conclusion
        if by.get((False, functor, arity)) or by.get((True, functor, arity)):
            return False
        return (functor, str(arity), head) not in self.kb.changed

    def open_conclusions(self, pattern: Term) -> bool:
        """Could a rule conclude an instance of ``pattern`` with a variable nothing binds?

        That is, a variable that nothing the rule reads binds (``all(x)(Emergency =>
        Holds(p-higher(fight-fire, x), NOW))``, ``all(a)(Holds(p-higher(first, a), NOW))``).
        Such an instance holds of whatever the variable is, so an open question
        (``Holds(p-higher(?a, ?b), NOW)``) cannot list it: the asker must name what it wants
        to know about. (It depends on the rules only: it is remembered until they change.)
        """
        known = self._open.get(pattern)
        if known is not None and known[0] == self._rules_version:
            return known[1]
        found = False
        key = literal_key(pattern)
        for k in (() if key is None else ((False, key[1], key[2]), (True, key[1], key[2]))):
            for rule, concl in self._by_conclusion.get(k, ()):
                if (
                    unify(concl, pattern if not isinstance(concl, Not) else neg(pattern), {})
                    is None
                ):
                    continue
                read = {v for a in rule.args for v in variables(a)}
                if any(v in rule.vars and v not in read for v in variables(concl)):
                    found = True
        if len(self._open) >= _MAX_CACHED:
            self._open.clear()
        self._open[pattern] = (self._rules_version, found)
        return found

    def holds(self, p: Term) -> bool:
        """Is the ground proposition ``p`` believed or derivable?"""
        kb = self.kb
        if p in kb.hypotheses or p in kb.derived:
            return True  # (what ask would say, without looking for a contradiction)
        return p in self.ask(p)

    def clear_infer(self) -> None:
        """Forget every derived belief; hypotheses stay."""
        self.kb.clear_inferences()
        self._warned.clear()
        self._answers.clear()
        self._situations.clear()

    def clearkb(self) -> None:
        """Forget everything."""
        self.kb.clear()
        self._warned.clear()
        self._answers.clear()
        self._situations.clear()

    # ------------------------------------------------------------------ belief events

    def _believed(self, p: Term) -> None:
        if self._tallied:
            for tally in self._tallied.get(p, ()):
                tally.believed(p)
        comp = _TABLE.get(("n", p)) if type(p) is App else built_complement(p)
        if comp is not None and self.kb.believes(comp):
            pair = frozenset((p, comp))
            if pair not in self._warned:
                self._warned.add(pair)
                a, b = sorted((p, comp), key=str)
                self.on_warning(f"contradiction: both {a} and {b} are believed")
        if type(p) is not App and is_rule(p):
            rule = compile_rule(p)
            if rule is not None:
                self._register(rule)
        if self._agenda is not None:
            self._agenda.append(p)
        if self._new is not None:
            self._new.append(p)

    def forget_rule(self, p: Term) -> None:
        """Use the believed rule ``p`` no more in inference; it stays believed (a schema)."""
        self._disbelieved(p)

    def _disbelieved(self, p: Term) -> None:
        for tally in self._tallied.get(p, ()):
            tally.disbelieved(p)
        rule = self.rules.pop(p, None)
        if rule is None:
            return
        for tally in rule.tallies.values():
            for t in tally.places:
                others = [x for x in self._tallied.get(t, ()) if x is not tally]
                if others:
                    self._tallied[t] = others
                else:
                    self._tallied.pop(t, None)
        rule.tallies.clear()
        self._rules_version += 1
        for ckey, _, _ in _policies_concluded(rule):
            self._by_policy[ckey] = [x for x in self._by_policy.get(ckey, ()) if x[0] is not rule]
            if not self._by_policy[ckey]:
                del self._by_policy[ckey]
        for index, pats in (
            (self._by_trigger, rule.triggers),
            (self._by_conclusion, rule.conclusions),
        ):
            for pat in pats:
                key = literal_key(pat)
                if key is not None and key in index:
                    index[key] = [(r, q) for r, q in index[key] if r is not rule]

    def _register(self, rule: Rule) -> None:
        if rule.term in self.rules:
            return
        self.rules[rule.term] = rule
        self._rules_version += 1
        for pat in rule.triggers:
            key = literal_key(pat)
            if key is not None:
                self._by_trigger.setdefault(key, []).append((rule, pat))
        for pat in rule.conclusions:
            key = literal_key(pat)
            if key is not None:
                self._by_conclusion.setdefault(key, []).append((rule, pat))
        for ckey, pat, cond in _policies_concluded(rule):
            self._by_policy.setdefault(ckey, []).append((rule, pat, cond))
        if self._query is not None:
            self._query.on_new_rule(rule)
        elif self._forward and self._agenda is not None:
            self._agenda.append(rule)

    # ------------------------------------------------------------------ driving


    def _backward(self, goal: Term) -> frozenset[ChangeKey]:
        """Backward inference for ``goal``; returns the change keys it depended on.

        In a situation seen before for this question (:mod:`sneps.replay`), what the
        inference did then is done again.
        """
        kb = self.kb
        if kb.watched is not None:
            kb.watched.append(None)  # (an inference within one watched: that one is spoiled)
        for sit in matching(kb, self._situations.get(goal), self._rules_version):
            if self._replay(sit):
                return sit.relevant
        asked = goal in self._asked or goal in self._answers  # (before activation notes it)
        outer = (self._agenda, self._forward, self._query)
        q = Query(self)
        self._agenda = deque()
        self._forward = False
        self._query = q
        # Activation, like the agenda (see Chaining._drain), makes many small acyclic
        # objects: the cyclic garbage collector waits until the question is answered (it
        # cost a third of a 10,000-rule chain, rescanning the activations as they grew).
        collecting = gc.isenabled()
        gc.disable()
        watch: Watch | None = None
        try:
            relevant, again = self._activate(q, goal)
            rules_version = self._rules_version
            if again or asked:  # (asked before: worth watching, to replay it)
                watch = Watch(kb, relevant, rules_version, len(self._warned))
            if self._wonder_listeners:
                for goals in list(q.goals_by_key.values()):  # (in activation order)
                    for g in goals:
                        self._wonder(g)
                if watch is not None:
                    watch.check()
            self._drain(q)
        finally:
            self._agenda, self._forward, self._query = outer
            if watch is not None:
                watch.stop()
            if collecting:
                gc.enable()
        if self._rules_version != rules_version or q.grew:  # rules or goals came during it
            relevant = relevant_keys(q)
        elif watch is not None:
            watch.keep(self._situations, goal, q, len(self._warned))
        return relevant

    def _replay(self, sit: Situation) -> bool:
        """Do again what backward inference did in ``sit``; False when it cannot be."""
        kb = self.kb
        outer = (self._agenda, self._forward, self._query)
        self._agenda, self._forward, self._query = deque(), False, None
        try:
            if self._wonder_listeners:
                version = kb.version
                for g in sit.wondered:
                    self._wonder(g)
                if kb.version != version and not watched_matches(kb, sit, sit.rules_version):
                    return False  # (a listener changed the situation: infer; wondered once)
            add = kb.add_derived
            for p, why in sit.derived:
                add(p, why)
        finally:
            self._agenda, self._forward, self._query = outer
        return True

    def _activate(self, q: Query, goal: Term) -> tuple[frozenset[ChangeKey], bool]:
        """Activate the rules relevant to ``goal`` in ``q``; the keys, and if it was remembered.

        Which rules, with which bindings, depends only on the rules: it is remembered per
        goal until they change.
        """
        key = canonical(goal)
        found = self._activations.get(key)
        if found is not None and found.rules_version == self._rules_version:
            q.goals = set(found.goals)
            q.goals_by_key = {k: list(v) for k, v in found.goals_by_key.items()}
            q.activations = {r: set(a) for r, a in found.activations.items()}
            for rule, acts in q.activations.items():
                shapes = q.shapes[rule] = {}
                for frozen in acts:
                    shapes.setdefault(frozenset(v for v, _ in frozen), set()).add(frozen)
            q.pending = deque(found.pending)
            for sw in found.sideways:
                q.add_sideways(sw)
            q.fresh = list(found.sideways)
            return found.relevant, True
        relevant = q.activate_question(goal, key)  # (sneps.shapes: keys from a template)
        if relevant is None:
            relevant = relevant_keys(q)
        if not self._again(key, self._activations):
            return relevant, False
        self._activations[key] = Activation(
            self._rules_version, frozenset(q.goals),
            {k: tuple(v) for k, v in q.goals_by_key.items()},
            {r: frozenset(a) for r, a in q.activations.items()}, tuple(q.pending), relevant,
            tuple(q.fresh),
        )
        return relevant, False

    def _again(self, key: Term, cache: dict[Term, Any]) -> bool:
        """Is it worth remembering something about ``key`` in ``cache``.

        Was it asked before? What is asked once only (each goal of a long recursion) is not
        kept: the cyclic garbage collector would only scan it, again and again.
        """
        if key in cache:
            return True
        if key not in self._asked:
            if len(self._asked) >= _MAX_CACHED:
                self._asked.clear()
            self._asked.add(key)
            return False
        if len(cache) >= _MAX_CACHED:
            cache.clear()
        return True

    def _still_valid(self, cached: _Cached) -> bool:
        """A cached answer stands while nothing it depended on changed.

        That is, while no rule came or went and no belief with a predicate the question
        depended on changed since it was computed.
        """
        _, relevant, version, rules_version = cached
        if rules_version != self._rules_version:
            return False
        if version == self.kb.version:
            return True  # (nothing changed at all)
        changed = self.kb.changed
        for k in relevant:  # noqa: SIM110 (a loop: cheaper than all() over a generator)
            if changed.get(k, 0) > version:
                return False
        return True

    def _instances(self, p: Term) -> list[Term]:
        return instances(self.kb, p)

    def load(self, source: Source) -> list[Command]:
        """Tell this reasoner the SNePSLOG knowledge of ``source``.

        A path (a path object, or a one-line string ending in ``.snepslog`` or naming a
        file), SNePSLOG text, or ``(name, text)``. ``WFF.`` is told, ``WFF!`` told with
        forward inference; questions and ``perform`` are passed over with a warning naming
        their line. The whole text is parsed first: one with a syntax error tells nothing
        and raises a located :class:`~sneps.errors.SnepsError`. Returns the commands parsed
        (:func:`sneps.knowledge.load_knowledge`).
        """
        from .knowledge import load_knowledge

        return load_knowledge(self, source)


import typing  # noqa: E402

if typing.TYPE_CHECKING:  # the names of Reasoner.load's signature (no import at run time)
    from .knowledge import Source
    from .snepslog import Command
