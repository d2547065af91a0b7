"""Backward chaining: activating the rules that can conclude a goal, and their subgoals.

Activation goes from the goal to the rules that can conclude it (an index on conclusions),
binds what the goal binds, and activates the rules' arguments as subgoals, each goal
pattern once (so cycles among rules terminate). Evaluation is then forward chaining
restricted to the activated rules (see :mod:`sneps.chaining`).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

from .kb import ChangeKey, Key, dependency_key, literal_key
from .matching import Subst, canonical, distinct, match_literal, resolve, unify
from .rules import Rule
from .terms import App, Constant, Not, Term, Variable, neg, substitute, variables
from .walks import instantiator

if TYPE_CHECKING:
    from .inference import Reasoner

__all__ = ["Activation", "Query", "relevant_keys"]


def _first_ground(p: Term) -> Term | None:
    """The first argument of a literal's atom when it is ground (an index key), else None."""
    atom = p.arg if isinstance(p, Not) else p
    if isinstance(atom, App) and atom.args and atom.args[0].is_ground:
        return atom.args[0]
    return None


_FLAT: dict[Term, bool] = {}


def _flat(pattern: Term) -> bool:
    """Is every argument of the atom ``pattern`` a variable or a constant (remembered)?"""
    found = _FLAT.get(pattern)
    if found is None:
        found = all(type(a) is Variable or type(a) is Constant for a in pattern.args)  # type: ignore[attr-defined]
        if len(_FLAT) < 100_000:
            _FLAT[pattern] = found
    return found


def _match_flat(pattern: Term, goal: Term) -> Subst | None:
    """Unify a pattern of variables and constants with a ground atom of its predicate.

    As :func:`~sneps.matching.unify` does: what it binds, or None.
    """
    s: Subst = {}
    for pa, ga in zip(pattern.args, goal.args, strict=True):  # type: ignore[attr-defined]
        if type(pa) is Variable:
            prev = s.get(pa)
            if prev is None:
                s[pa] = ga
            elif prev is not ga:
                return None
        elif pa is not ga:
            return None
    return s


@dataclass(frozen=True, eq=False)
class _Sideways:
    """Subgoals of an activated rule put off until a belief matching ``seed`` binds them."""

    seed: Term
    later: tuple[Term, ...]


class Query:
    """The activation state of one backward inference."""

    def __init__(self, reasoner: Reasoner) -> None:
        self.reasoner = reasoner
        self.goals: set[Term] = set()
        self.goals_by_key: dict[Key, list[Term]] = {}
        self.activations: dict[Rule, set[frozenset[tuple[Variable, Term]]]] = {}
        # the same, by the variables an activation binds (what ``allowed`` looks up)
        self.shapes: dict[
            Rule, dict[frozenset[Variable], set[frozenset[tuple[Variable, Term]]]]
        ] = {}
        self.pending: deque[tuple[Rule, Subst]] = deque()
        # Sideways: subgoals put off until a belief binds them (see ``_split``), by the key
        # of the antecedent pattern whose beliefs do; ``fresh`` are yet to be matched
        # against what is already believed.
        self.sideways: dict[tuple[Key, Term | None], list[_Sideways]] = {}
        self.fresh: list[_Sideways] = []
        self.grew = False  # goals were activated sideways, during evaluation

    def activate_goal(self, pattern: Term) -> None:
        """Take up ``pattern`` as a goal, and the subgoals the rules that conclude it ask for."""
        from .chaining import MAX_DEPTH  # (chaining imports this module)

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
                    for sub in self._activate(rule, concl, goal):
                        # SNePS's *depthCutoffBack*: a subgoal nested deeper than this is
                        # not pursued (``all(x)(Duck(motherOf(x)) => Duck(x))``)
                        if r._depth(sub) <= MAX_DEPTH:
                            stack.append(sub)

    def _activate(self, rule: Rule, concl: Term, goal: Term) -> list[Term]:
        binding: Subst = {}
        if type(concl) is App and goal.is_ground and _flat(concl):
            # A ground goal against a conclusion of variables and constants: unification
            # is matching, argument by argument, and every value is ground.
            s = _match_flat(concl, goal)
            if s is None:
                return []
            for v in rule.vars:
                if v in s:
                    binding[v] = s[v]
        else:
            found = unify(concl, goal if not isinstance(concl, Not) else neg(goal), {})
            if found is None and isinstance(concl, Not):
                found = unify(concl.arg, goal, {})
            if found is None:
                return []
            for v in rule.vars:
                value = resolve(v, found)
                if value is not v and value.is_ground:
                    binding[v] = value
        if not distinct(binding, rule.vars):
            return []
        frozen = frozenset(binding.items())
        acts = self.activations.setdefault(rule, set())
        if frozen in acts or frozenset() in acts:
            return []
        acts.add(frozen)
        self.shapes.setdefault(rule, {}).setdefault(frozenset(binding), set()).add(frozen)
        self.pending.append((rule, binding))
        if rule.one:  # (its one subgoal: its antecedent)
            return [instantiator(rule.args[0])(binding)]
        subgoals = [substitute(g, binding) for g in rule.subgoals if literal_key(g) is not None]
        if rule.kind == "entail" and rule.lo == len(rule.args) and len(subgoals) > 1:
            return self._split(subgoals)
        return subgoals

    def _split(self, subgoals: list[Term]) -> list[Term]:
        """Sideways information passing for a rule that needs all its antecedents.

        The antecedent with the fewest variables left (``Parent(a, ?y)`` in ``{Parent(x, y),
        Ancestor(y, z)} &=> Ancestor(x, z)`` asked ``Ancestor(a, ?w)``) is the seed,
        activated now; an antecedent that shares a variable with it, that some rule
        concludes and that is not a goal already (``Ancestor(?y, ?z)``) is activated only
        with the bindings the seed's beliefs give (``Ancestor(b, ?z)`` once ``Parent(a, b)``
        is believed). Without it, a right-recursive rule asked about one individual derives
        the whole closure (quadratic in a chain).
        """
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
        """Put off the subgoals of ``sw`` until a belief like its seed binds them."""
        key = literal_key(sw.seed)
        assert key is not None
        self.sideways.setdefault((key, _first_ground(sw.seed)), []).append(sw)

    def sideways_from(self, p: Term, only: _Sideways | None = None) -> None:
        """Activate the subgoals put off until a belief like ``p`` bound them.

        Those of ``only``, or of every seed that ``p`` could match.
        """
        if only is not None:
            found: Iterable[_Sideways] = (only,)
        else:
            key = literal_key(p)
            if key is None:
                return
            head = _first_ground(p)
            found = [
                *self.sideways.get((key, None), ()),
                *(self.sideways.get((key, head), ()) if head is not None else ()),
            ]
        for sw in found:
            s = match_literal(sw.seed, p, {})
            if s is not None:
                for g in sw.later:
                    goal = substitute(g, s)
                    if canonical(goal.arg if isinstance(goal, Not) else goal) not in self.goals:
                        self.grew = True
                        self.activate_goal(goal)

    def allowed(self, rule: Rule, s: Subst) -> bool:
        """Whether ``rule`` may fire under ``s`` for one of the goals taken up."""
        shapes = self.shapes.get(rule)
        if not shapes:
            return False
        for vs, acts in shapes.items():
            if not vs:
                return True
            if len(vs) == 1:
                (v,) = vs
                if v in s and frozenset(((v, s[v]),)) in acts:
                    return True
            elif all(v in s for v in vs) and frozenset((v, s[v]) for v in vs) in acts:
                return True
        return False

    def on_new_rule(self, rule: Rule) -> None:
        """A rule came: activate it for each goal taken up that it concludes."""
        more: list[Term] = []
        for concl in rule.conclusions:
            key = literal_key(concl)
            if key is None:
                continue
            for goal in self.goals_by_key.get((False, key[1], key[2]), ()):
                more.extend(self._activate(rule, concl, goal))
        for g in more:
            self.activate_goal(g)



@dataclass(frozen=True)
class Activation:
    """What activating a goal did, at a version of the rules.

    The rules and bindings to fire, the subgoals.
    """

    rules_version: int
    goals: frozenset[Term]
    goals_by_key: dict[Key, tuple[Term, ...]]
    activations: dict[Rule, frozenset[frozenset[tuple[Variable, Term]]]]
    pending: tuple[tuple[Rule, Subst], ...]
    relevant: frozenset[ChangeKey]
    sideways: tuple[_Sideways, ...] = ()


def relevant_keys(q: Query) -> frozenset[ChangeKey]:
    """The change keys of every goal of ``q``: what its answers depend on."""
    return frozenset(
        k
        for goals in q.goals_by_key.values()
        for g in goals
        if (k := dependency_key(g)) is not None
    )

