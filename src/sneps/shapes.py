"""Activations compiled per shape of question: the question with its constants left open.

Which rules activating a goal reaches, and how each binds, depends on the rules alone, and
on the constants of the goal only where a rule compares them with its own: a constant that
no rule reached names (``n5`` in ``ActPlan(count(n5), ?x)`` against ``all(x, y)(Succ(x, y)
=> ActPlan(count(x), count(y)))``) could be any other such constant, and activation would
do the same with it, term for term. So the activation of a question is kept as a
:class:`Template`, its goals, bindings and subgoals written with a parameter for each
constant of the question, and asking a question of the same shape (the same terms but for
constants no reached rule names; the same constant where it repeats) fills the template in
instead of activating: no unification, no index of conclusions, in the same order (so the
same wonders, the same rules visited and the same conclusions derived).

A template is kept per version of the rules, made the second time a shape is asked (what
is asked once only is not worth it). It is not made when a rule reached has a bare variable
for a subgoal or a conclusion (``all(p)(Says(p) => p)``: the constant would be a goal, its
rules found by name), nor when a constant of the question is one a reached rule names.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple

from .kb import ChangeKey, Key, dependency_key
from .rules import Rule
from .terms import App, Constant, Not, Term, TermSet, Variable, var
from .walks import Instantiate, instantiator, rebuild

if TYPE_CHECKING:
    from .backward import Query


@dataclass(frozen=True, eq=False)
class _Sideways:
    """Subgoals of an activated rule put off until a belief matching ``seed`` binds them."""

    seed: Term
    later: tuple[Term, ...]

__all__ = ["Shape", "Template", "compile_template", "instantiate", "relevant", "shape_of"]

Shape = tuple[object, ...]
"""A question with its constants open: nested tuples, a constant replaced by its number."""

_PARAMS = tuple(var(f"\x00shape{i}") for i in range(64))  # (what a template's holes are)

def _open(t: Term, values: dict[Term, int]) -> object | None:
    cls = type(t)
    if cls is Constant:
        i = values.get(t)
        if i is None:
            i = values[t] = len(values)
        return i
    if cls is Variable:
        return t
    if cls is App:
        out: list[object] = [t.functor]  # type: ignore[attr-defined]
        for a in t.args:  # type: ignore[attr-defined]
            o = _open(a, values)
            if o is None:
                return None
            out.append(o)
        return tuple(out)
    return None  # (a set, a rule...: a question of that kind is activated as it comes)


def shape_of(goal: Term) -> tuple[Shape, tuple[Term, ...]] | None:
    """The shape of the canonical question ``goal`` and its constants, in order.

    None when it has none, is not a literal of functional terms, constants and variables
    only, or has more constants than a template has holes.
    """
    atom = goal.arg if type(goal) is Not else goal
    if type(atom) is not App:
        return None
    values: dict[Term, int] = {}
    found = _open(atom, values)
    if found is None or not values or len(values) > len(_PARAMS):
        return None
    return (atom is not goal, found), tuple(values)


_Ref = int | Term  # a term of a template: its number among those made, or itself
_Binding = tuple[tuple[Variable, _Ref], ...]


class Template(NamedTuple):
    """What activating a question did, its constants replaced by parameters.

    (``Query``'s fields, in the order activation made them.) The terms that hold a
    parameter are made once each (``makers``) and referred to by number, after the
    question's constants: ``0`` is the first constant, ``len(values)`` the first made.
    """

    consts: frozenset[Term]  # the constants of the rules reached: not the question's
    makers: tuple[Instantiate, ...]
    goals: tuple[_Ref, ...]
    goals_by_key: tuple[tuple[Key, tuple[_Ref, ...]], ...]
    # each rule's bindings, with the variables each binds
    activations: tuple[tuple[Rule, tuple[tuple[_Binding, frozenset[Variable]], ...]], ...]
    pending: tuple[tuple[Rule, _Binding, _Ref | None], ...]
    sideways: tuple[tuple[_Ref, tuple[_Ref, ...]], ...]
    # the change keys of its goals (``relevant_keys``): those that hold for any constants,
    # and the predicates whose key names the constant in first place (its number); None
    # when a goal's key cannot be told so (a set in first place)
    relevant: tuple[frozenset[ChangeKey], tuple[tuple[int, tuple[str, str]], ...]] | None


def _abstract(t: Term, holes: dict[Term, Term]) -> Term:
    cls = type(t)
    if cls is Constant:
        return holes.get(t, t)
    if cls is Variable:
        return t
    return rebuild(t, lambda a: _abstract(a, holes))


def compile_template(
    q: Query, values: tuple[Term, ...], by_conclusion: dict[Key, list[tuple[Rule, Term]]],
) -> Template | None:
    """The template of the activation ``q`` holds, of a question of constants ``values``.

    None when it cannot serve other constants (see the module's docstring).
    """
    if any(g in values for g in q.goals):
        return None  # (a constant of the question became a goal: its rules found by name)
    consts: set[Term] = set()
    for k in q.goals_by_key:  # (the keys activation looked rules up by)
        for kk in (k, (True, k[1], k[2])):
            for rule, _ in by_conclusion.get(kk, ()):
                if rule.bare:
                    return None
                consts.update(rule.consts)
    if not consts.isdisjoint(values):
        return None
    holes: dict[Term, Term] = dict(zip(values, _PARAMS, strict=False))
    refs: dict[Term, int] = {p: i for i, p in enumerate(_PARAMS[: len(values)])}
    makers: list[Instantiate] = []

    def ref(t: Term) -> _Ref:
        a = _abstract(t, holes)
        if a is t:
            return t  # (no constant of the question in it: itself)
        found = refs.get(a)
        if found is None:
            found = refs[a] = len(values) + len(makers)
            makers.append(instantiator(a))
        return found

    def binding(b: dict[Variable, Term] | frozenset[tuple[Variable, Term]]) -> _Binding:
        return tuple((v, ref(x)) for v, x in (b.items() if isinstance(b, dict) else b))

    goals = tuple(ref(g) for g in q.goals)
    by_key = tuple((k, tuple(ref(g) for g in gs)) for k, gs in q.goals_by_key.items())
    acts = tuple(
        (r, tuple((binding(b), frozenset(v for v, _ in b)) for b in a))
        for r, a in q.activations.items()
    )
    pending = tuple((r, binding(b), None if a is None else ref(a)) for r, b, a in q.pending)
    sideways = tuple((ref(sw.seed), tuple(ref(g) for g in sw.later)) for sw in q.fresh)
    return Template(
        frozenset(consts), tuple(makers), goals, by_key, acts, pending, sideways,
        _relevant(q, holes, refs),
    )


def _relevant(
    q: Query, holes: dict[Term, Term], number: dict[Term, int],
) -> tuple[frozenset[ChangeKey], tuple[tuple[int, tuple[str, str]], ...]] | None:
    """The change keys of the goals of ``q``, as :attr:`Template.relevant` has them."""
    fixed: set[ChangeKey] = set()
    named: list[tuple[int, tuple[str, str]]] = []
    for goals in q.goals_by_key.values():
        for g in goals:
            atom = g.arg if isinstance(g, Not) else g
            first = atom.args[0] if isinstance(atom, App) and atom.args else None
            if isinstance(atom, App) and first is not None and first in holes:
                named.append((number[holes[first]], (atom.functor, str(len(atom.args)))))
                continue
            if type(first) is TermSet:
                return None  # (the keys of its members: maybe the question's constants)
            k = dependency_key(g)
            if k is not None:
                fixed.add(k)
    return frozenset(fixed), tuple(dict.fromkeys(named))


def relevant(t: Template, values: tuple[Term, ...]) -> frozenset[ChangeKey] | None:
    """The change keys of the goals of ``t`` for the constants ``values``, or None."""
    if t.relevant is None:
        return None
    fixed, named = t.relevant
    if not named:
        return fixed
    return fixed.union([(*pred, values[i].name) for i, pred in named])  # type: ignore[attr-defined]


def instantiate(t: Template, q: Query, values: tuple[Term, ...]) -> None:
    """Fill ``q`` in with what activating the question of constants ``values`` does."""
    fill: dict[Variable, Term] = dict(zip(_PARAMS, values, strict=False))
    made: list[Term] = [*values, *(mk(fill) for mk in t.makers)]
    q.goals = {made[g] if isinstance(g, int) else g for g in t.goals}
    q.goals_by_key = {
        k: [made[g] if isinstance(g, int) else g for g in gs]
        for k, gs in t.goals_by_key
    }
    for rule, acts in t.activations:
        shapes: dict[frozenset[Variable], set[frozenset[tuple[Variable, Term]]]] = {}
        frozen: set[frozenset[tuple[Variable, Term]]] = set()
        for b, vs in acts:
            f = frozenset((v, made[x] if isinstance(x, int) else x) for v, x in b)
            frozen.add(f)
            same = shapes.get(vs)
            if same is None:
                shapes[vs] = {f}
            else:
                same.add(f)
        q.activations[rule] = frozen
        q.shapes[rule] = shapes
    q.pending = deque(
        (
            rule,
            {v: made[x] if isinstance(x, int) else x for v, x in b},
            None if a is None else made[a] if isinstance(a, int) else a,
        )
        for rule, b, a in t.pending
    )
    for seed, later in t.sideways:
        sw = _Sideways(
            made[seed] if isinstance(seed, int) else seed,
            tuple(made[g] if isinstance(g, int) else g for g in later),
        )
        q.add_sideways(sw)
        q.fresh.append(sw)
