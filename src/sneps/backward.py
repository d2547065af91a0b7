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
from .matching import (
    Subst,
    canonical,
    distinct,
    linear,
    match_literal,
    resolve,
    unify,
    unify_linear,
)
from .rules import Rule
from .shapes import _Sideways, compile_template, instantiate, relevant, shape_of
from .terms import App, Not, Term, Variable, _set_ground, neg, substitute, variables

if TYPE_CHECKING:
    from .inference import Reasoner

__all__ = ["MAX_DEPTH", "Activation", "Query", "relevant_keys"]

MAX_DEPTH = 24  # deepest term forward inference builds (guards P(x) => P(f(x)))


def _first_ground(p: Term) -> Term | None:
    """The first argument of a literal's atom when it is ground (an index key), else None."""
    atom = p.arg if isinstance(p, Not) else p
    if isinstance(atom, App) and atom.args and atom.args[0].is_ground:
        return atom.args[0]
    return None


_EMPTY: frozenset[tuple[Variable, Term]] = frozenset()


def _fits(
    consts: tuple[tuple[int, Term], ...], sames: tuple[tuple[int, int], ...],
    gargs: tuple[Term, ...],
) -> bool:
    """Do the arguments ``gargs`` hold the constants and the repeats of a plan?

    (:data:`~sneps.rules.Plan`.)
    """
    return all(gargs[i] is c for i, c in consts) and all(gargs[i] is gargs[j] for i, j in sames)


def _unified(rule: Rule, concl: Term, goal: Term, ground: bool) -> Subst | None:
    """The ground values unifying ``concl`` with ``goal`` gives the variables of ``rule``.

    None when they do not unify. (``ground``: whether ``goal`` is.)
    """
    pattern = rule.linear.get(concl)
    if pattern is not None and (ground or linear(goal)):
        # (~P(x) unifies with ~goal as P(x) with goal, goal being an atom)
        return unify_linear(pattern, goal, rule.vars)
    found = unify(concl, goal if not isinstance(concl, Not) else neg(goal), {})
    if found is None and isinstance(concl, Not):
        found = unify(concl.arg, goal, {})
    if found is None:
        return None
    binding: Subst = {}
    for v in rule.vars:
        value = resolve(v, found)
        if value is not v and value.is_ground:
            binding[v] = value
    return binding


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
        # the activations yet to be evaluated: a rule, its binding and (``Rule.one``) the
        # instance of its antecedent
        self.pending: deque[tuple[Rule, Subst, Term | None]] = deque()
        # ``Rule.one`` activations binding every variable, evaluated while their antecedent
        # was not believed: by the antecedent's instance, then by rule (what a belief wakes)
        self.waiting: dict[Term, dict[Rule, Subst]] = {}
        # Sideways: subgoals put off until a belief binds them (see ``_split``), by the key
        # of the antecedent pattern whose beliefs do; ``fresh`` are yet to be matched
        # against what is already believed.
        self.sideways: dict[tuple[Key, Term | None], list[_Sideways]] = {}
        self.fresh: list[_Sideways] = []
        self.grew = False  # goals were activated sideways, during evaluation

    def activate_question(self, goal: Term, key: Term) -> frozenset[ChangeKey] | None:
        """Take up the question ``goal`` (``key``: its canonical form), as :meth:`activate_goal`.

        Through the template of its shape when one serves (:mod:`sneps.shapes`); the second
        time a shape is asked at a version of the rules, its template is made. What
        :func:`relevant_keys` would give, when the template tells it; else None.
        """
        r = self.reasoner
        opened = shape_of(key)
        if opened is None:
            self.activate_goal(goal)
            return None
        shape, values = opened
        table = r._shapes
        known = table.get(shape)
        version = r._rules_version
        if known is not None and known[0] == version:
            t = known[1]
            if t is not None and t.consts.isdisjoint(values):
                instantiate(t, self, values)
                return relevant(t, values)
            self.activate_goal(goal)
            if t is None and not known[2]:  # (seen once: twice now, worth a template)
                made = compile_template(self, values, r._by_conclusion, key)
                table[shape] = (version, made, True)
                if made is not None and made.whole:  # (a question of its key may take it)
                    r._whole_keys[literal_key(key)] = version
            return None
        self.activate_goal(goal)
        if len(table) >= 100_000:
            table.clear()
        table[shape] = (version, None, False)
        return None

    def activate_goal(self, pattern: Term) -> None:
        """Take up ``pattern`` as a goal, and the subgoals the rules that conclude it ask for."""
        stack = [pattern]
        r = self.reasoner
        goals, by_key, by_conclusion, depths = (
            self.goals, self.goals_by_key, r._by_conclusion, r._depths
        )
        while stack:
            goal = stack.pop()
            ground = goal._ground  # (what is_ground gives, once known)
            if ground is None:
                ground = goal.is_ground
            if not ground:
                goal = canonical(goal)
            if isinstance(goal, Not):
                goal = goal.arg
            if goal in goals:
                continue
            goals.add(goal)
            key = (
                (False, goal.functor, len(goal.args))
                if type(goal) is App else literal_key(goal)
            )
            if key is None:
                continue
            same = by_key.get(key)
            if same is None:
                by_key[key] = [goal]
            else:
                same.append(goal)
            for k in (key, (True, key[1], key[2])):
                for rule, concl in by_conclusion.get(k, ()):
                    for sub in self._activate(rule, concl, goal, ground):
                        # SNePS's *depthCutoffBack*: a subgoal nested deeper than this is
                        # not pursued (``all(x)(Duck(motherOf(x)) => Duck(x))``)
                        depth = depths.get(sub)
                        if (depth if depth is not None else r._depth(sub)) <= MAX_DEPTH:
                            stack.append(sub)

    def _activate(self, rule: Rule, concl: Term, goal: Term, ground: bool) -> list[Term]:
        """Activate ``rule`` for ``goal`` through its conclusion ``concl``; its subgoals.

        ``ground``: whether ``goal`` is ground.
        """
        plan = rule.plans.get(concl) if ground else None
        if plan is not None:
            # A ground goal against a conclusion of variables and constants: unifying is
            # matching, place by place, and every value is ground (:data:`~sneps.rules.Plan`).
            consts, sames, keep, shape = plan
            gargs = goal.args if type(goal) is App else ()
            if (consts or sames) and not _fits(consts, sames, gargs):
                return []
            if len(keep) == 1:
                binding: Subst = {keep[0][0]: gargs[keep[0][1]]}
            else:
                binding = {}
                for v, i in keep:
                    binding[v] = gargs[i]
        else:
            unified = _unified(rule, concl, goal, ground)
            if unified is None:
                return []
            binding = unified
            shape = frozenset(binding)
        if len(binding) > 1 and not distinct(binding, rule.vars):
            return []
        frozen = frozenset(binding.items())
        acts = self.activations.get(rule)
        if acts is None:
            acts = self.activations[rule] = set()
        elif frozen in acts or _EMPTY in acts:
            return []
        acts.add(frozen)
        shapes = self.shapes.get(rule)
        if shapes is None:
            shapes = self.shapes[rule] = {}
        same = shapes.get(shape)
        if same is None:
            shapes[shape] = {frozen}
        else:
            same.add(frozen)
        if rule.one:  # (its one subgoal: its antecedent, kept with the activation)
            assert rule.ant_make is not None
            ant = rule.ant_make(binding)
            if len(binding) == len(rule.vars):
                # every variable bound to a ground term: so is the antecedent; and when it is
                # an atom of variables and constants, and the goal one of constants, both are
                # of depth 1 (what Chaining._depth would find)
                _set_ground(ant, True)
                depths = self.reasoner._depths
                if rule.ant_flat and depths.get(goal) == 1:
                    depths[ant] = 1
            self.pending.append((rule, binding, ant))
            return [ant]
        self.pending.append((rule, binding, None))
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
                more.extend(self._activate(rule, concl, goal, goal.is_ground))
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
    pending: tuple[tuple[Rule, Subst, Term | None], ...]
    relevant: frozenset[ChangeKey]
    sideways: tuple[_Sideways, ...] = ()


_DEPENDENCY: dict[Term, ChangeKey | None] = {}  # (remembered: terms are interned, immutable)
_UNKNOWN = ("?",)  # (not a change key: what the table gives for a goal not in it)


def relevant_keys(q: Query) -> frozenset[ChangeKey]:
    """The change keys of every goal of ``q``: what its answers depend on."""
    out: set[ChangeKey] = set()
    known = _DEPENDENCY
    for goals in q.goals_by_key.values():
        for g in goals:
            k = known.get(g, _UNKNOWN)
            if k is _UNKNOWN:
                k = dependency_key(g)
                if len(known) < 1_000_000:
                    known[g] = k
            if k is not None:
                out.add(k)
    return frozenset(out)
