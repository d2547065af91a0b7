"""Inference: rules, connectives and quantifiers; forward and backward chaining.

Every believed connective or quantified proposition is compiled into a :class:`Rule`. A rule
has *arguments* (the propositions whose truth it reads) and *conclusions* (what it can
derive); its variables are those of the enclosing ``all``. What a rule concludes from the
truth values of its arguments is SNePS's:

- ``{A...} i=> {C...}`` (``=>`` and ``v=>`` are ``1=>``, ``&=>`` is ``n=>``): when ``i``
  antecedents are believed, every consequent is. There is no contraposition, as in SNePS.
- ``andor(i, j){P...}``: when ``j`` arguments are believed true the others are false; when
  ``n - i`` are believed false the others are true.
- ``thresh(i, j){P...}``: when ``i`` are true and ``n - j - 1`` false, the others are true;
  when ``i - 1`` are true and ``n - j`` false, the others are false.
- ``nexists(i, j, k)(x)({A...}: {C...})``: counting the individuals that satisfy every A:
  when ``j`` of them satisfy C, the others do not; when ``k - i`` do not, the others do.

Variables follow SNePS's Unique Variable Binding Rule: within one rule, distinct variables
are bound to distinct terms.

**Forward inference** (``P!``): each newly believed proposition is matched against the
rules that have an argument like it (an index on predicates), the rest of the rule's
variables are bound by joining with believed literals (indexes on arguments), and each
instance whose arguments are now decided is concluded. Conclusions are believed with their
justification and propagate in turn, until nothing new follows.

**Backward inference** (``P?``) is goal-directed in two phases. Activation: from the goal,
find the rules that can conclude it (an index on conclusions), bind what the goal binds,
and activate the rules' arguments as subgoals, each goal pattern once (so cycles among
rules terminate). Evaluation: forward inference restricted to the activated rules, each
firing only for bindings that extend one of its activations, seeded with what is already
believed. The answers are the believed instances of the goal or of its negation. The cost
is linear in the number of activated rules and derived beliefs; a ground question whose
answer is already believed is a single look-up.
"""

from __future__ import annotations

import gc
import itertools
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from typing import Any

from .connectives import TALLY_MIN, Tally, evaluate_connective
from .kb import (
    ChangeKey,
    Justification,
    Key,
    KnowledgeBase,
    dependency_key,
    distribution,
    literal_key,
)
from .terms import (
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
    complement,
    conj,
    is_literal,
    is_rule,
    neg,
    substitute,
    var,
    variables,
)

__all__ = ["Reasoner", "Rule", "match", "unify"]

Subst = dict[Variable, Term]
MAX_DEPTH = 24  # deepest term forward inference builds (guards P(x) => P(f(x)))


# --------------------------------------------------------------------------- matching


def match(pattern: Term, t: Term, s: Subst) -> Subst | None:
    """Extend ``s`` so that ``pattern`` instantiated by it is ``t`` (one-way matching; ``t``
    has no variables of the pattern). Returns None when impossible."""
    if pattern is t:
        return s
    if isinstance(pattern, Variable):
        bound = s.get(pattern)
        if bound is None:
            s = dict(s)
            s[pattern] = t
            return s
        return s if bound is t else None
    if isinstance(pattern, App):
        if not isinstance(t, App) or t.functor != pattern.functor or len(t.args) != len(pattern.args):
            return None
        for p, a in zip(pattern.args, t.args, strict=True):
            out = match(p, a, s)
            if out is None:
                return None
            s = out
        return s
    if isinstance(pattern, Not):
        return match(pattern.arg, t.arg, s) if isinstance(t, Not) else None
    if isinstance(pattern, AndOr):  # a conjunction with variables (a withall's condition)
        if not isinstance(t, AndOr) or (t.lo, t.hi) != (pattern.lo, pattern.hi):
            return None
        return _match_unordered(sorted(pattern.args, key=str), sorted(t.args, key=str), s)
    if isinstance(pattern, TermSet):
        if not isinstance(t, TermSet):
            return None
        return _match_unordered(list(pattern), list(t), s)
    return None


def _match_unordered(pats: list[Term], items: list[Term], s: Subst) -> Subst | None:
    """Match the members of a set (or a connective's arguments) in some order: the first
    permutation of ``items`` that ``pats`` match (sets of up to 6 members)."""
    if len(items) != len(pats) or len(items) > 6:
        return None
    for perm in itertools.permutations(items):
        out: Subst | None = s
        for p, a in zip(pats, perm, strict=True):
            out = match(p, a, out) if out is not None else None
        if out is not None:
            return out
    return None


def match_literal(pattern: Term, t: Term, s: Subst) -> Subst | None:
    """:func:`match` for a believed literal: a variable standing for a whole argument does
    not match a set there (the set's members are believed one by one instead)."""
    atom = t.arg if isinstance(t, Not) else t
    patom = pattern.arg if isinstance(pattern, Not) else pattern
    if isinstance(atom, App) and isinstance(patom, App):
        for p, a in zip(patom.args, atom.args, strict=False):
            if isinstance(a, TermSet) and isinstance(p, Variable) and p not in s:
                return None
    return match(pattern, t, s)


def _walk(t: Term, s: Subst) -> Term:
    while isinstance(t, Variable) and t in s:
        t = s[t]
    return t


def unify(a: Term, b: Term, s: Subst) -> Subst | None:
    """Two-way unification (no occurs check). Sets and connectives unify when they are
    identical or still have variables (an over-approximation, used only to find which
    rules are relevant to a goal)."""
    a = _walk(a, s)
    b = _walk(b, s)
    if a is b:
        return s
    if isinstance(a, Variable):
        s = dict(s)
        s[a] = b
        return s
    if isinstance(b, Variable):
        s = dict(s)
        s[b] = a
        return s
    if isinstance(a, App) and isinstance(b, App):
        if a.functor != b.functor or len(a.args) != len(b.args):
            return None
        for x, y in zip(a.args, b.args, strict=True):
            out = unify(x, y, s)
            if out is None:
                return None
            s = out
        return s
    if isinstance(a, Not) and isinstance(b, Not):
        return unify(a.arg, b.arg, s)
    if type(a) is type(b) and not isinstance(a, (Constant, App, Not)):
        return s if not (a.is_ground and b.is_ground) else None
    return None


def _resolve(t: Term, s: Subst) -> Term:
    t = _walk(t, s)
    if isinstance(t, App):
        return substitute(t, {v: _resolve(v, s) for v in variables(t) if v in s})
    return t


_CANONICAL: dict[Term, Term] = {}


def canonical(pattern: Term) -> Term:
    """The pattern with its variables renamed ``#0``, ``#1``, ... in order: one goal per
    pattern up to renaming (memoized: terms are interned and immutable)."""
    found = _CANONICAL.get(pattern)
    if found is not None:
        return found
    vs = list(variables(pattern))
    result = pattern if not vs else substitute(pattern, {v: var(f"#{i}") for i, v in enumerate(vs)})
    if len(_CANONICAL) < 1_000_000:
        _CANONICAL[pattern] = result
    return result


# --------------------------------------------------------------------------- rules


@dataclass(eq=False)
class Rule:
    """A believed connective or quantified proposition, compiled for inference."""

    term: Term
    kind: str  # "entail" | "andor" | "thresh" | "nexists" | "generic"
    vars: tuple[Variable, ...]
    args: tuple[Term, ...]  # entail: antecedents; andor/thresh: arguments; nexists: restrictions
    cqs: tuple[Term, ...]  # entail, nexists: consequents; generic: the body
    lo: int | None = 0
    hi: int | None = 0
    total: int | None = None
    inner: tuple[Variable, ...] = ()  # nexists: its own variables
    triggers: list[Term] = field(default_factory=list)
    conclusions: list[Term] = field(default_factory=list)
    subgoals: list[Term] = field(default_factory=list)
    groups: list[tuple[Term, ...]] = field(default_factory=list)  # join alternatives per argument
    skips: int = 0  # how many groups a binding may leave unmatched
    tallies: dict[frozenset[tuple[Variable, Term]], Tally] = field(default_factory=dict)

    def __repr__(self) -> str:
        return f"<Rule {self.term}>"

    @property
    def group_vars(self) -> tuple[tuple[Variable, ...], ...]:
        """For each group, the rule's variables in its first pattern (computed once)."""
        found: tuple[tuple[Variable, ...], ...] | None = self.__dict__.get("_group_vars")
        if found is None or len(found) != len(self.groups):
            found = tuple(tuple(v for v in variables(g[0]) if v in self.vars) for g in self.groups)
            self.__dict__["_group_vars"] = found
        return found


def _deep_literals(t: Term) -> Iterator[Term]:
    """The literal patterns a rule term could eventually conclude (for rules concluding rules)."""
    if is_literal(t):
        yield t
        yield complement(t)
    elif isinstance(t, All):
        yield from _deep_literals(t.body)
    elif isinstance(t, Entail):
        for c in t.cqs:
            yield from _deep_literals(c)
    elif isinstance(t, (AndOr, Thresh)):
        for c in t.args:
            yield from _deep_literals(c)
    elif isinstance(t, NExists):
        for c in t.cqs:
            yield from _deep_literals(c)


def compile_rule(term: Term) -> Rule | None:
    """Compile a believed proposition into a rule, or None when it is not one."""
    vs: list[Variable] = []
    body = term
    while isinstance(body, All):
        vs.extend(body.vars)
        body = body.body
    vt = tuple(vs)
    if isinstance(body, Entail):
        ants = tuple(sorted(body.ants, key=str))
        cqs = tuple(sorted(body.cqs, key=str))
        r = Rule(term, "entail", vt, ants, cqs, lo=body.threshold)
        r.triggers = list(ants)
        r.groups = [(a,) for a in ants]
        r.skips = len(ants) - body.threshold
        r.subgoals = list(ants)
        for c in cqs:
            r.conclusions.extend(_deep_literals(c) if is_rule(c) else (c,))
        return r
    if isinstance(body, (AndOr, Thresh)):
        args = tuple(sorted(body.args, key=str))
        kind = "andor" if isinstance(body, AndOr) else "thresh"
        r = Rule(term, kind, vt, args, (), lo=body.lo, hi=body.hi)
        for a in args:
            r.triggers.extend((a, complement(a)))
            r.conclusions.extend((a, complement(a)))
            if is_rule(a):  # a rule among the arguments: what it concludes is looked for too
                r.conclusions.extend(_deep_literals(a))
            r.groups.append((a, complement(a)))
        r.skips = len(args)
        r.subgoals = list(args)
        return r
    if isinstance(body, NExists):
        ants = tuple(sorted(body.ants, key=str))
        cqs = tuple(sorted(body.cqs, key=str))
        r = Rule(term, "nexists", vt, ants, cqs, lo=body.lo, hi=body.hi, total=body.total, inner=body.vars)
        r.triggers = list(ants)
        for c in cqs:
            r.triggers.extend((c, complement(c)))
            r.conclusions.extend((c, complement(c)))
        r.groups = [(a,) for a in ants] + [(c, complement(c)) for c in cqs]
        r.skips = len(r.groups)
        r.subgoals = list(ants) + list(cqs)
        return r
    if isinstance(term, All) and (is_literal(body) or isinstance(body, TermSet)):
        used = set(variables(body))
        r = Rule(term, "generic", tuple(v for v in vt if v in used), (), (body,))
        r.conclusions = [body]
        return r
    return None


def _conjunction_of(p: Term) -> tuple[AndOr, list[Term]] | None:
    """When ``p`` is a conjunction or the negation of one, the conjunction and its parts:
    ``and{A, B}`` and ``nand{A, B}`` give ``and{A, B}`` and ``[A, B]``; ``nor{A, B}`` and
    ``or{A, B}`` give ``nor{A, B}`` and ``[~A, ~B]``. None otherwise."""
    for c in (p, neg(p)) if isinstance(p, AndOr) else ():
        if isinstance(c, AndOr) and len(c.args) > 1:
            if c.lo == c.hi == len(c.args):
                return c, sorted(c.args, key=str)
            if c.lo == c.hi == 0:
                return c, sorted((complement(a) for a in c.args), key=str)
    return None


def _distinct(s: Subst, vs: Iterable[Variable]) -> bool:
    values = [s[v] for v in vs if v in s]
    return len(values) == len(set(values))


# --------------------------------------------------------------------------- queries


def _first_ground(p: Term) -> Term | None:
    """The first argument of a literal's atom when it is ground (an index key), else None."""
    atom = p.arg if isinstance(p, Not) else p
    if isinstance(atom, App) and atom.args and atom.args[0].is_ground:
        return atom.args[0]
    return None


@dataclass(frozen=True, eq=False)
class _Sideways:
    """Subgoals of an activated rule put off until a belief matching ``seed`` binds them."""

    seed: Term
    later: tuple[Term, ...]


class _Query:
    """The activation state of one backward inference."""

    def __init__(self, reasoner: Reasoner) -> None:
        self.reasoner = reasoner
        self.goals: set[Term] = set()
        self.goals_by_key: dict[Key, list[Term]] = {}
        self.activations: dict[Rule, set[frozenset[tuple[Variable, Term]]]] = {}
        # the same, by the variables an activation binds (what ``allowed`` looks up)
        self.shapes: dict[Rule, dict[frozenset[Variable], set[frozenset[tuple[Variable, Term]]]]] = {}
        self.pending: deque[tuple[Rule, Subst]] = deque()
        # Sideways: subgoals put off until a belief binds them (see ``_split``), by the key
        # of the antecedent pattern whose beliefs do; ``fresh`` are yet to be matched
        # against what is already believed.
        self.sideways: dict[tuple[Key, Term | None], list[_Sideways]] = {}
        self.fresh: list[_Sideways] = []
        self.grew = False  # goals were activated sideways, during evaluation

    def activate_goal(self, pattern: Term) -> None:
        stack = [pattern]
        r = self.reasoner
        while stack:
            goal = canonical(stack.pop())
            if isinstance(goal, Not):
                goal = goal.arg
            if goal in self.goals:
                continue
            self.goals.add(goal)
            key = literal_key(goal)
            if key is None:
                continue
            self.goals_by_key.setdefault(key, []).append(goal)
            for k in (key, (True, key[1], key[2])):
                for rule, concl in r._by_conclusion.get(k, ()):
                    stack.extend(self._activate(rule, concl, goal))

    def _activate(self, rule: Rule, concl: Term, goal: Term) -> list[Term]:
        s = unify(concl, goal if not isinstance(concl, Not) else neg(goal), {})
        if s is None and isinstance(concl, Not):
            s = unify(concl.arg, goal, {})
        if s is None:
            return []
        binding: Subst = {}
        for v in rule.vars:
            value = _resolve(v, s)
            if value is not v and value.is_ground:
                binding[v] = value
        if not _distinct(binding, rule.vars):
            return []
        frozen = frozenset(binding.items())
        acts = self.activations.setdefault(rule, set())
        if frozen in acts or frozenset() in acts:
            return []
        acts.add(frozen)
        self.shapes.setdefault(rule, {}).setdefault(frozenset(binding), set()).add(frozen)
        self.pending.append((rule, binding))
        subgoals = [substitute(g, binding) for g in rule.subgoals if literal_key(g) is not None]
        if rule.kind == "entail" and rule.lo == len(rule.args) and len(subgoals) > 1:
            return self._split(subgoals)
        return subgoals

    def _split(self, subgoals: list[Term]) -> list[Term]:
        """Sideways information passing for a rule that needs all its antecedents: the
        antecedent with the fewest variables left (``Parent(a, ?y)`` in
        ``{Parent(x, y), Ancestor(y, z)} &=> Ancestor(x, z)`` asked ``Ancestor(a, ?w)``) is
        the seed, activated now; an antecedent that shares a variable with it, that some
        rule concludes and that is not a goal already (``Ancestor(?y, ?z)``) is activated
        only with the bindings the seed's beliefs give (``Ancestor(b, ?z)`` once
        ``Parent(a, b)`` is believed). Without it, a right-recursive rule asked about one
        individual derives the whole closure (quadratic in a chain)."""
        by = self.reasoner._by_conclusion
        seed = min(subgoals, key=lambda g: len(set(variables(g))))
        seed_vars = set(variables(seed))
        now: list[Term] = []
        later: list[Term] = []
        for g in subgoals:
            key = literal_key(g)
            if (g is not seed and key is not None and seed_vars.intersection(variables(g))
                    and canonical(g.arg if isinstance(g, Not) else g) not in self.goals
                    and (by.get((False, key[1], key[2])) or by.get((True, key[1], key[2])))):
                later.append(g)
            else:
                now.append(g)
        if later:
            sw = _Sideways(seed, tuple(later))
            self.add_sideways(sw)
            self.fresh.append(sw)
        return now

    def add_sideways(self, sw: _Sideways) -> None:
        key = literal_key(sw.seed)
        assert key is not None
        self.sideways.setdefault((key, _first_ground(sw.seed)), []).append(sw)

    def sideways_from(self, p: Term, only: _Sideways | None = None) -> None:
        """Activate the subgoals put off until a belief like ``p`` bound them (those of
        ``only``, or of every seed that ``p`` could match)."""
        if only is not None:
            found: Iterable[_Sideways] = (only,)
        else:
            key = literal_key(p)
            if key is None:
                return
            head = _first_ground(p)
            found = [*self.sideways.get((key, None), ()), *(self.sideways.get((key, head), ()) if head is not None else ())]
        for sw in found:
            s = match_literal(sw.seed, p, {})
            if s is not None:
                for g in sw.later:
                    goal = substitute(g, s)
                    if canonical(goal.arg if isinstance(goal, Not) else goal) not in self.goals:
                        self.grew = True
                        self.activate_goal(goal)

    def allowed(self, rule: Rule, s: Subst) -> bool:
        shapes = self.shapes.get(rule)
        if not shapes:
            return False
        for vs, acts in shapes.items():
            if not vs:
                return True
            if all(v in s for v in vs) and frozenset((v, s[v]) for v in vs) in acts:
                return True
        return False

    def on_new_rule(self, rule: Rule) -> None:
        more: list[Term] = []
        for concl in rule.conclusions:
            key = literal_key(concl)
            if key is None:
                continue
            for goal in self.goals_by_key.get((False, key[1], key[2]), ()):
                more.extend(self._activate(rule, concl, goal))
        for g in more:
            self.activate_goal(g)


# --------------------------------------------------------------------------- the reasoner


Warn = Callable[[str], None]
_MAX_CACHED = 100_000  # answers (and activations) kept at most; beyond, the cache starts again


@dataclass(frozen=True)
class _Activation:
    """What activating a goal did (the rules and bindings to fire, the subgoals), at a
    version of the rules."""

    rules_version: int
    goals: frozenset[Term]
    goals_by_key: dict[Key, tuple[Term, ...]]
    activations: dict[Rule, frozenset[frozenset[tuple[Variable, Term]]]]
    pending: tuple[tuple[Rule, Subst], ...]
    relevant: frozenset[ChangeKey]
    sideways: tuple[_Sideways, ...] = ()


def _relevant(q: _Query) -> frozenset[ChangeKey]:
    """The change keys of every goal of ``q``: what its answers depend on."""
    return frozenset(
        k for goals in q.goals_by_key.values() for g in goals if (k := dependency_key(g)) is not None
    )


# answers, the change keys they depend on, the knowledge base's version, the rules' version
_Cached = tuple[tuple[Term, ...], frozenset[ChangeKey], int, int]


class Reasoner:
    """Inference over a :class:`~sneps.kb.KnowledgeBase`.

    ``tell`` asserts (and with ``forward=True`` forward-chains), ``ask`` answers by
    backward inference, ``untell`` withdraws. Contradictions are reported through
    ``on_warning`` and never raised."""

    def __init__(self, kb: KnowledgeBase | None = None, on_warning: Warn | None = None) -> None:
        self.kb = kb if kb is not None else KnowledgeBase()
        self.on_warning: Warn = on_warning if on_warning is not None else (lambda m: None)
        self.rules: dict[Term, Rule] = {}
        self._by_trigger: dict[Key, list[tuple[Rule, Term]]] = {}
        self._by_conclusion: dict[Key, list[tuple[Rule, Term]]] = {}
        self._agenda: deque[Term | Rule] | None = None
        self._query: _Query | None = None
        self._forward = False
        self._warned: set[frozenset[Term]] = set()
        self._depths: dict[Term, int] = {}
        self._tallied: dict[Term, list[Tally]] = {}  # the tallies each belief counts in
        self._answers: dict[Term, _Cached] = {}
        self._activations: dict[Term, _Activation] = {}
        self._asked: set[Term] = set()  # questions and goals met once (see _again)
        self._open: dict[Term, tuple[int, bool]] = {}  # open_conclusions, per rules' version
        self._rules_version = 0
        self.kb.on_believe(self._believed)
        self.kb.on_disbelieve(self._disbelieved)
        for p in list(self.kb.beliefs()):
            self._believed(p)

    # ------------------------------------------------------------------ public

    def tell(self, p: Term, forward: bool = False) -> None:
        """Assert ``p`` as a hypothesis; with ``forward``, derive what follows from it."""
        if not forward or (
            self._agenda is None and (lkey := literal_key(p)) is not None
            and not self._by_trigger.get(lkey) and not distribution(p)
        ):
            # Nothing could follow from it forward: no rule is triggered by such a literal
            # (and it distributes to no other literal), so it is simply asserted.
            self.kb.assert_hypothesis(p)
            return
        self._run_forward(lambda: self.kb.assert_hypothesis(p), [p])

    def forward(self, ps: Iterable[Term]) -> None:
        """Forward-chain from beliefs already held (e.g. percepts just asserted)."""
        ps = list(ps)
        self._run_forward(lambda: None, ps)

    def untell(self, p: Term) -> list[Term]:
        """Withdraw the hypothesis ``p`` and whatever rested on it; returns what was withdrawn."""
        return self.kb.unassert(p)

    def ask(self, p: Term, infer: bool = True) -> list[Term]:
        """Every believed instance of ``p`` (or of its negation) after backward inference,
        sorted and each once. With ``infer=False`` nothing is derived."""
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
            else:
                relevant = self._backward(p)
            answers = self._instances(p)
            if self._again(key, self._answers):
                self._answers[key] = (tuple(answers), relevant, self.kb.version, self._rules_version)
            return answers
        found = _conjunction_of(p) if infer else None
        if found is not None:
            return self._conjunction(*found)
        return [p] if self.kb.believes(p) else []

    def _conjunction(self, c: AndOr, parts: list[Term]) -> list[Term]:
        """The answers to a conjunction ``c`` (``and{...}``, or ``nor{...}``: the conjunction
        of the complements) or to its negation: the instances of ``c`` that hold (its
        parts' answers joined: ``and{Parent(homer, ?k), Female(?k)}``), and the instances of
        its negation (``nand{...}``, ``or{...}``) that hold because one part's complement
        does, or because they are believed as such. Each once, sorted, as for a literal."""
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
        out.update(substitute(c, s) for s in self._join(parts))
        for part in parts:
            against = complement(part)
            for answer in self.ask(part):
                s = match(against, answer, {})
                if s is not None and _distinct(s, s) and (inst := substitute(c, s)).is_ground:
                    out.add(neg(inst))
        return sorted(out, key=str)

    def _join(self, parts: list[Term]) -> list[Subst]:
        """The bindings under which every part follows: the parts' answers joined, the part
        with the fewest unbound variables first."""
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
                    if s2 is not None and _distinct(s2, s2):
                        step.append(s2)
            bindings = step
        return bindings

    def never_about(self, functor: str, arity: int, head: str) -> bool:
        """Is a question ``functor(h..., ...)`` with an argument of head ``h`` in first place
        sure to have no answer, because no such literal was ever believed (either sign) and
        no rule concludes ``functor``? Two index look-ups, no term built: the executive asks
        it before the questions about an act's preconditions, effects and plans."""
        by = self._by_conclusion
        if by.get((False, functor, arity)) or by.get((True, functor, arity)):
            return False
        return (functor, str(arity), head) not in self.kb.changed

    def open_conclusions(self, pattern: Term) -> bool:
        """Could a rule conclude an instance of the literal ``pattern`` with a variable that
        nothing it reads binds (``all(x)(Emergency => Holds(p-higher(fight-fire, x), NOW))``,
        ``all(a)(Holds(p-higher(first, a), NOW))``)? Such an instance holds of whatever the
        variable is, so an open question (``Holds(p-higher(?a, ?b), NOW)``) cannot list it:
        the asker must name what it wants to know about. (It depends on the rules only: it
        is remembered until they change.)"""
        known = self._open.get(pattern)
        if known is not None and known[0] == self._rules_version:
            return known[1]
        found = False
        key = literal_key(pattern)
        for k in (() if key is None else ((False, key[1], key[2]), (True, key[1], key[2]))):
            for rule, concl in self._by_conclusion.get(k, ()):
                if unify(concl, pattern if not isinstance(concl, Not) else neg(pattern), {}) is None:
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

    def clearkb(self) -> None:
        """Forget everything."""
        self.kb.clear()
        self._warned.clear()
        self._answers.clear()

    # ------------------------------------------------------------------ belief events

    def _believed(self, p: Term) -> None:
        for tally in self._tallied.get(p, ()):
            tally.believed(p)
        comp = complement(p)
        if self.kb.believes(comp):
            pair = frozenset((p, comp))
            if pair not in self._warned:
                self._warned.add(pair)
                a, b = sorted((p, comp), key=str)
                self.on_warning(f"contradiction: both {a} and {b} are believed")
        if is_rule(p):
            rule = compile_rule(p)
            if rule is not None:
                self._register(rule)
        if self._agenda is not None:
            self._agenda.append(p)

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
        for index, pats in ((self._by_trigger, rule.triggers), (self._by_conclusion, rule.conclusions)):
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
        if self._query is not None:
            self._query.on_new_rule(rule)
        elif self._forward and self._agenda is not None:
            self._agenda.append(rule)

    # ------------------------------------------------------------------ driving

    def _run_forward(self, start: Callable[[], object], seeds: list[Term]) -> None:
        outer = (self._agenda, self._forward, self._query)
        self._agenda = deque()
        self._forward = True
        self._query = None
        try:
            start()
            queued = set(self._agenda)
            for seed in seeds:
                for s in (seed, *distribution(seed)):
                    if self.kb.believes(s) and s not in queued:
                        queued.add(s)
                        self._agenda.append(s)
            self._drain(None)
        finally:
            self._agenda, self._forward, self._query = outer

    def _backward(self, goal: Term) -> frozenset[ChangeKey]:
        """Backward inference for ``goal``; returns the change keys it depended on."""
        outer = (self._agenda, self._forward, self._query)
        q = _Query(self)
        self._agenda = deque()
        self._forward = False
        self._query = q
        try:
            relevant = self._activate(q, goal)
            rules_version = self._rules_version
            self._drain(q)
        finally:
            self._agenda, self._forward, self._query = outer
        if self._rules_version != rules_version or q.grew:  # rules or goals came during it
            relevant = _relevant(q)
        return relevant

    def _activate(self, q: _Query, goal: Term) -> frozenset[ChangeKey]:
        """Activate the rules relevant to ``goal`` in ``q``. Which rules, with which
        bindings, depends only on the rules: it is remembered per goal until they change."""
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
            return found.relevant
        q.activate_goal(goal)
        relevant = _relevant(q)
        if not self._again(key, self._activations):
            return relevant
        self._activations[key] = _Activation(
            self._rules_version, frozenset(q.goals),
            {k: tuple(v) for k, v in q.goals_by_key.items()},
            {r: frozenset(a) for r, a in q.activations.items()}, tuple(q.pending), relevant,
            tuple(q.fresh),
        )
        return relevant

    def _again(self, key: Term, cache: dict[Term, Any]) -> bool:
        """Is it worth remembering something about ``key`` in ``cache``: was it asked
        before? What is asked once only (each goal of a long recursion) is not kept: the
        cyclic garbage collector would only scan it, again and again."""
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
        """A cached answer stands while no rule came or went and no belief with a predicate
        the question depended on changed since it was computed."""
        _, relevant, version, rules_version = cached
        if rules_version != self._rules_version:
            return False
        changed = self.kb.changed
        for k in relevant:
            if changed.get(k, 0) > version:
                return False
        return True

    def _drain(self, q: _Query | None) -> None:
        # Inference makes many small, acyclic objects: the cyclic garbage collector only
        # costs time here, so it waits until the agenda is empty.
        was_enabled = gc.isenabled()
        gc.disable()
        try:
            self._drain_agenda(q)
        finally:
            if was_enabled:
                gc.enable()

    def _drain_agenda(self, q: _Query | None) -> None:
        agenda = self._agenda
        assert agenda is not None
        while True:
            if q is not None and q.fresh:
                # subgoals put off for the seed's beliefs: those already believed bind them
                sw = q.fresh.pop()
                for cand in list(self.kb.candidates(sw.seed)):
                    q.sideways_from(cand, sw)
                continue
            if q is not None and q.pending:
                rule, binding = q.pending.popleft()
                self._fire(rule, binding, q)
                continue
            if not agenda:
                break
            item = agenda.popleft()
            if isinstance(item, Rule):
                self._fire(item, {}, None)
            else:
                self._triggered(item, q)

    def _triggered(self, p: Term, q: _Query | None) -> None:
        key = literal_key(p)
        if key is None:
            return
        if q is not None and q.sideways:
            q.sideways_from(p)
        for rule, pat in self._by_trigger.get(key, ()):
            if q is not None and rule not in q.activations:
                continue
            s = match_literal(pat, p, {})
            if s is None or not _distinct(s, rule.vars + rule.inner):
                continue
            if rule.kind == "nexists":
                s = {v: t for v, t in s.items() if v not in rule.inner}
            self._fire(rule, s, q)

    def _fire(self, rule: Rule, s0: Subst, q: _Query | None) -> None:
        if rule.term not in self.rules:
            return
        if rule.kind == "generic":
            if all(v in s0 for v in rule.vars):
                self._conclude(substitute(rule.cqs[0], s0), rule, ())
            return
        for s in self._bindings(rule, s0):
            if q is not None and not q.allowed(rule, s):
                continue
            self._evaluate(rule, s)

    def _bindings(self, rule: Rule, s0: Subst) -> Iterator[Subst]:
        """Complete ``s0`` to bindings of all the rule's variables by joining its argument
        patterns with believed literals."""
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
                for cand in list(kb.candidates(pat)):
                    s2 = match_literal(pat, cand, s)
                    if s2 is not None and _distinct(s2, want):
                        yield from rec(i + 1, {v: t for v, t in s2.items() if v in want or v in s}, skips)
            if skips < rule.skips:
                yield from rec(i + 1, s, skips + 1)

        yield from rec(0, dict(s0), 0)

    # ------------------------------------------------------------------ evaluation

    def _evaluate(self, rule: Rule, s: Subst) -> None:
        kb = self.kb
        if rule.kind == "entail":
            ants = [substitute(a, s) for a in rule.args]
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
        kb = self.kb
        inner = rule.inner
        outer_values = set(s.values())
        rows: list[tuple[list[Term], list[Term]]] = []  # (restrictions, consequents) per individual
        seen: set[tuple[Term, ...]] = set()

        def rec(i: int, b: Subst) -> None:
            if i == len(rule.args):
                if not all(v in b for v in inner):
                    return
                values = tuple(b[v] for v in inner)
                if values in seen or outer_values & set(values) or len(set(values)) != len(values):
                    return
                seen.add(values)
                rows.append(([substitute(a, b) for a in rule.args], [substitute(c, b) for c in rule.cqs]))
                return
            pat = substitute(rule.args[i], b)
            for cand in list(kb.candidates(pat)):
                b2 = match_literal(pat, cand, b)
                if b2 is not None:
                    rec(i + 1, b2)

        rec(0, dict(s))
        # Each individual's row: true (every consequent believed), false (one's complement
        # believed) or unknown; what a row must be follows from the *other* rows, so that a
        # row already believed is concluded about too (the constraint broken is reported as
        # a contradiction). Only what is not believed yet is concluded.
        status: list[tuple[str, list[Term]]] = []
        for ants, cqs in rows:
            if all(kb.believes(c) for c in cqs):
                status.append(("t", ants + cqs))
            elif any(kb.believes(complement(c)) for c in cqs):
                status.append(("f", ants + [next(complement(c) for c in cqs if kb.believes(complement(c)))]))
            else:
                status.append(("u", []))
        of_kind = {k: [j for j, (kind, _) in enumerate(status) if kind == k] for k in ("t", "f")}

        def others(kind: str, i: int, n: int) -> list[list[Term]] | None:
            """The premises of the first ``n`` rows of ``kind`` other than row ``i`` (a
            look at ``n + 1`` rows, not at all of them); None when there are fewer."""
            rows_of = of_kind[kind]
            if len(rows_of) - (status[i][0] == kind) < n:
                return None
            return [status[j][1] for j in rows_of[: n + 1] if j != i][:n]

        for i, (ants, cqs) in enumerate(rows):
            if rule.hi is not None and (t := others("t", i, rule.hi)) is not None:
                concl = complement(cqs[0]) if len(cqs) == 1 else neg(conj(cqs))
                if not kb.believes(concl):
                    premises = tuple(p for row in t for p in row)
                    self._conclude(concl, rule, premises + tuple(ants))
            if rule.lo is not None and rule.total is not None and (
                    f := others("f", i, rule.total - rule.lo)) is not None:
                premises = tuple(p for row in f for p in row)
                for c in cqs:
                    if not kb.believes(c):
                        self._conclude(c, rule, premises + tuple(ants))

    def _conclude(self, p: Term, rule: Rule, premises: tuple[Term, ...]) -> None:
        if self._depth(p) > MAX_DEPTH:
            key = frozenset((rule.term,))
            if key not in self._warned:
                self._warned.add(key)
                self.on_warning(f"inference stopped building ever deeper terms with {rule.term}")
            return
        self.kb.add_derived(p, Justification(rule.term, premises))

    def _depth(self, t: Term) -> int:
        if not isinstance(t, App):
            return 0 if not isinstance(t, Not) else self._depth(t.arg)
        d = self._depths.get(t)
        if d is None:
            d = 1 + max(self._depth(a) for a in t.args)
            self._depths[t] = d
        return d

    def _instances(self, p: Term) -> list[Term]:
        out: set[Term] = set()
        for pat in (p, complement(p)):
            atom = pat.arg if isinstance(pat, Not) else pat
            if (isinstance(atom, App) and all(type(a) is Variable for a in atom.args)
                    and len(set(atom.args)) == len(atom.args)):
                # P(?x, ?y): every believed literal of the predicate is an instance, but for
                # a set in an argument place (its members are the instances).
                if (pkey := literal_key(pat)) is not None and not self.kb.with_sets.get(pkey):
                    out.update(self.kb.candidates(pat))
                    continue
                for cand in self.kb.candidates(pat):
                    c = cand.arg if isinstance(cand, Not) else cand
                    if isinstance(c, App) and not any(type(a) is TermSet for a in c.args):
                        out.add(cand)
                continue
            for cand in self.kb.candidates(pat):
                if match_literal(pat, cand, {}) is not None:
                    out.add(cand)
        return sorted(out, key=str)
