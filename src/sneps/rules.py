"""Compiling a believed connective or quantified proposition into a :class:`Rule`."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from functools import cached_property

from .connectives import Tally
from .matching import has_set_pattern, linear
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
    is_literal,
    is_rule,
    neg,
    variables,
)
from .walks import Instantiate, instantiator, subterms

__all__ = ["Plan", "Rule", "compile_rule", "conjunction_of"]

Plan = tuple[
    tuple[tuple[int, Term], ...],  # the places that must hold given constants
    tuple[tuple[int, int], ...],  # the pairs of places that must hold the same term
    tuple[tuple[Variable, int], ...],  # the rule's variables, in its order, and their places
    frozenset[Variable],  # the variables a goal binds
]
"""How a ground goal binds a rule through a conclusion of variables and constants."""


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
    # entail: the antecedents that are conjunctions, with their parts (and-introduction)
    conj_ants: dict[Term, tuple[Term, ...]] = field(default_factory=dict)
    # entail: the antecedents that are entailments (proved by rule introduction)
    rule_ants: tuple[Term, ...] = ()
    # the argument patterns with a set of variables in them (they match subsets)
    set_pats: frozenset[Term] = frozenset()
    special: bool = False  # any of the three above (one test where rules fire)
    # entail: one literal antecedent, not special, whose variables are the rule's: its
    # instances are found by matching it against believed literals alone (``Chaining._fire``)
    one: bool = False
    # ``one``: its antecedent's and its consequents' instantiators, made when it is compiled
    ant_make: Instantiate | None = None
    cq_make: tuple[Instantiate, ...] = ()
    ant_flat: bool = False  # ``one``: its antecedent is an atom of variables and constants
    # how a ground goal binds the rule through each flat conclusion (see :func:`plan`)
    plans: dict[Term, Plan] = field(default_factory=dict)
    # the atoms of the conclusions that are :func:`~sneps.matching.linear`, by conclusion:
    # a goal of distinct variables unifies with one without the general unification
    linear: dict[Term, Term] = field(default_factory=dict)
    def __repr__(self) -> str:
        return f"<Rule {self.term}>"

    @cached_property
    def consts(self) -> frozenset[Term]:
        """The constants of its term (:mod:`sneps.shapes`: what a question may not name)."""
        return frozenset(t for t in subterms((self.term,)) if type(t) is Constant)

    @cached_property
    def bare(self) -> bool:
        """Is a subgoal, trigger or conclusion of it a bare variable (or its negation)?

        (``all(p)(Says(p) => p)``: :mod:`sneps.shapes` makes no template through it.)
        """
        return any(
            type(t.arg if type(t) is Not else t) is Variable
            for t in (*self.subgoals, *self.conclusions, *self.triggers)
        )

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
    r = _compile(term)
    if r is not None:
        r.set_pats = frozenset(
            p for p in (*r.triggers, *(alt for g in r.groups for alt in g)) if has_set_pattern(p)
        )
        r.special = bool(r.conj_ants or r.rule_ants or r.set_pats)
        r.one = (
            r.kind == "entail" and len(r.args) == 1 and not r.special and is_literal(r.args[0])
            and set(variables(r.args[0])) == set(r.vars)
        )
        for c in r.conclusions:
            found = plan(r, c)
            if found is not None:
                r.plans[c] = found
            atom = c.arg if type(c) is Not else c
            if (type(atom) is App or type(atom) is Constant) and linear(atom):
                r.linear[c] = atom
        if r.one:
            r.ant_make = instantiator(r.args[0])
            r.cq_make = tuple(instantiator(c) for c in r.cqs)
            ant = r.args[0]
            r.ant_flat = type(ant) is App and all(
                type(a) is Variable or type(a) is Constant for a in ant.args
            )
    return r


def plan(rule: Rule, concl: Term) -> Plan | None:
    """The :data:`Plan` of ``concl``, a conclusion of ``rule``, or None when it is not flat.

    Flat: a functional term whose every argument is a variable or a constant. Unifying it
    with a ground goal of its predicate is then matching, place by place, and every value is
    ground (``sneps.backward`` activates the rule so, without unifying).
    """
    if type(concl) is not App:
        return None
    consts: list[tuple[int, Term]] = []
    sames: list[tuple[int, int]] = []
    first: dict[Variable, int] = {}
    for i, a in enumerate(concl.args):
        if type(a) is Variable:
            if a in first:
                sames.append((first[a], i))
            else:
                first[a] = i
        elif type(a) is Constant:
            consts.append((i, a))
        else:
            return None
    keep = tuple((v, first[v]) for v in rule.vars if v in first)
    return tuple(consts), tuple(sames), keep, frozenset(v for v, _ in keep)


def _compile(term: Term) -> Rule | None:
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
        r.skips = len(ants) - body.threshold
        if r.skips == 0:
            # Every antecedent is needed: one that is a conjunction (``(c(x) and b(x)) =>
            # d(x)``) is needed part by part, its parts read, joined and asked for like
            # antecedents of their own; the conjunction is then believed by and-introduction.
            for a in ants:
                found = conjunction_of(a)
                if found is not None and found[0] is a and all(is_literal(x) for x in found[1]):
                    r.conj_ants[a] = tuple(found[1])
        reads = [x for a in ants for x in r.conj_ants.get(a, (a,))]
        r.triggers = list(reads)
        r.groups = [(a,) for a in reads]
        r.subgoals = list(reads)
        r.rule_ants = tuple(a for a in ants if isinstance(a, Entail))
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
        r = Rule(
            term,
            "nexists",
            vt,
            ants,
            cqs,
            lo=body.lo,
            hi=body.hi,
            total=body.total,
            inner=body.vars,
        )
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


def conjunction_of(p: Term) -> tuple[AndOr, list[Term]] | None:
    """When ``p`` is a conjunction or the negation of one, the conjunction and its parts.

    ``and{A, B}`` and ``nand{A, B}`` give ``and{A, B}`` and ``[A, B]``; ``nor{A, B}`` and
    ``or{A, B}`` give ``nor{A, B}`` and ``[~A, ~B]``. None otherwise.
    """
    for c in (p, neg(p)) if isinstance(p, AndOr) else ():
        if isinstance(c, AndOr) and len(c.args) > 1:
            if c.lo == c.hi == len(c.args):
                return c, sorted(c.args, key=str)
            if c.lo == c.hi == 0:
                return c, sorted((complement(a) for a in c.args), key=str)
    return None

