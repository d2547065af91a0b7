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
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from operator import itemgetter
from typing import TYPE_CHECKING

from .kb import ChangeKey, Key, dependency_key, literal_key
from .matching import _RENAMED
from .rules import Rule
from .terms import _APPS, App, Constant, Not, Term, TermSet, Variable, app, neg, var
from .walks import instantiator, rebuild, variables

if TYPE_CHECKING:
    from .backward import Query


@dataclass(frozen=True, eq=False)
class _Sideways:
    """Subgoals of an activated rule put off until a belief matching ``seed`` binds them."""

    seed: Term
    later: tuple[Term, ...]

__all__ = [
    "Lookup", "Shape", "Template", "compile_template", "complete", "instantiate", "made",
    "open_question", "relevant", "shape_of",
]

Shape = tuple[object, ...]
"""A question with its constants open: nested tuples, a constant replaced by its number."""

_PARAMS = tuple(var(f"\x00shape{i}") for i in range(64))  # (what a template's holes are)

def _open(t: Term, values: dict[Term, int]) -> object | None:
    if type(t) is not App:
        return None  # (a set, a rule...: a question of that kind is activated as it comes)
    out: list[object] = [t.functor]
    for a in t.args:
        cls = type(a)
        if cls is Constant:
            i = values.get(a)
            if i is None:
                i = values[a] = len(values)
            out.append(i)
        elif cls is Variable:
            out.append(a)
        else:
            o = _open(a, values)
            if o is None:
                return None
            out.append(o)
    return tuple(out)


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


def open_question(goal: Term) -> tuple[Shape, tuple[Term, ...]] | None:
    """:func:`shape_of` the canonical form of ``goal``, without making that form.

    (Its variables are renamed as :func:`~sneps.matching.canonical` does, in the order they
    occur, as the walk meets them.)
    """
    atom = goal.arg if type(goal) is Not else goal
    if type(atom) is not App:
        return None
    values: dict[Term, int] = {}
    found = _open_renaming(atom, values, {})
    if found is None or not values or len(values) > len(_PARAMS):
        return None
    return (atom is not goal, found), tuple(values)


def _open_renaming(t: Term, values: dict[Term, int], renamed: dict[Term, Term]) -> object | None:
    out: list[object] = [t.functor]  # type: ignore[attr-defined]
    for a in t.args:  # type: ignore[attr-defined]
        cls = type(a)
        if cls is Constant:
            i = values.get(a)
            if i is None:
                i = values[a] = len(values)
            out.append(i)
        elif cls is Variable:
            v = renamed.get(a)
            if v is None:
                n = len(renamed)
                v = renamed[a] = _RENAMED[n] if n < len(_RENAMED) else var(f"#{n}")
            out.append(v)
        elif cls is App:
            o = _open_renaming(a, values, renamed)
            if o is None:
                return None
            out.append(o)
        else:
            return None
    return tuple(out)


_Getter = Callable[[list[Term]], tuple[Term, ...]]
"""The terms of a template at some numbers, from the list of those it has made."""


def _getter(idxs: tuple[int, ...]) -> _Getter:
    if len(idxs) > 1:
        return itemgetter(*idxs)
    if idxs:
        (i,) = idxs
        return lambda made: (made[i],)
    return lambda made: ()


_Step = tuple[int, object, object, object]
"""A term a template makes: ``(_APP, functor, getter of its arguments, the functor's table
of terms)``, ``(_APP1, functor, number of its one argument, table)``, ``(_NEG, number of its
atom, None, None)`` or ``(_WALK, instantiator, None, None)`` (of a set, a rule...). (The
table is :data:`sneps.terms._APPS`'s, where ``app`` finds the term when it exists: a
functional term, once made, stays there.)"""
_APP, _NEG, _WALK, _APP1 = 0, 1, 2, 3
_Binding = tuple[tuple[Variable, ...], _Getter]  # (its variables, the getter of their values)


class Template:
    """What activating a question did, its constants replaced by parameters.

    (``Query``'s fields, in the order activation made them.) Each term is referred to by
    its number in the list an instance makes: the question's constants first, then the
    terms without a parameter (``fixed``), then those the ``steps`` make, bottom up. (A
    plain class, as :class:`Lookup`.)
    """

    __slots__ = (
        "activations", "answer", "consts", "eager", "fire", "fixed", "goals", "goals_by_key",
        "pending", "question", "relevant", "sideways", "steps", "walks", "whole",
    )

    def __init__(
        self,
        consts: frozenset[Term],  # the constants of the rules reached: not the question's
        fixed: tuple[Term, ...],
        steps: tuple[_Step, ...],
        walks: bool,  # a step walks a term (the question's constants by parameter are needed)
        goals: _Getter,
        goals_by_key: tuple[tuple[Key, _Getter], ...],
        # each rule's bindings, with the variables each binds
        activations: tuple[tuple[Rule, tuple[tuple[_Binding, frozenset[Variable]], ...]], ...],
        pending: tuple[tuple[Rule, _Binding, int | None], ...],
        sideways: tuple[tuple[int, _Getter], ...],
        # the change keys of its goals (``relevant_keys``): those that hold for any
        # constants, and the predicates whose key names the constant in first place (its
        # number); None when a goal's key cannot be told so (a set in first place)
        relevant: tuple[frozenset[ChangeKey], tuple[tuple[int, tuple[str, str]], ...]] | None,
        # one activation of a one-antecedent rule, nothing else to evaluate, and no
        # conclusion that triggers it: what :mod:`sneps.whole` does in one step
        whole: bool = False,
        # the number of the canonical question (-1: not known), and for a whole template
        # how its antecedent's instance and its question look beliefs up (None: as the
        # general path does)
        question: int = -1,
        fire: Lookup | None = None,
        answer: Lookup | None = None,
        eager: int = -1,  # the steps the one step needs made at once (-1: all of them)
    ) -> None:
        self.consts = consts
        self.fixed = fixed
        self.steps = steps
        self.walks = walks
        self.goals = goals
        self.goals_by_key = goals_by_key
        self.activations = activations
        self.pending = pending
        self.sideways = sideways
        self.relevant = relevant
        self.whole = whole
        self.question = question
        self.fire = fire
        self.answer = answer
        self.eager = eager


class Lookup:
    """How a literal of a template is matched against beliefs, place by place.

    Its key; its ground arguments, by place and number in the list an instance makes; its
    variables, each once, by place (a literal with any other argument has no lookup); for
    each ground place, the others. (A plain class: a named tuple's is made by ``exec`` when
    the module is imported.)
    """

    __slots__ = ("frees", "grounds", "key", "negated", "rests")

    def __init__(
        self, key: Key, negated: bool, grounds: tuple[tuple[int, int], ...],
        frees: tuple[tuple[int, Variable], ...],
    ) -> None:
        self.key = key
        self.negated = negated
        self.grounds = grounds
        self.frees = frees
        self.rests = tuple(grounds[:n] + grounds[n + 1:] for n in range(len(grounds)))


def _abstract(t: Term, holes: dict[Term, Term]) -> Term:
    cls = type(t)
    if cls is Constant:
        return holes.get(t, t)
    if cls is Variable:
        return t
    return rebuild(t, lambda a: _abstract(a, holes))


class _Numbering:
    """The numbers of the terms of a template being compiled (see :class:`Template`)."""

    def __init__(self, holes: dict[Term, Term]) -> None:
        self.holes = holes
        self.params = frozenset(holes.values())
        # (a term's place: ("p", i) a parameter, ("f", i) fixed, ("s", i) made by a step)
        self.places: dict[Term, tuple[str, int]] = {
            p: ("p", i) for i, p in enumerate(holes.values())
        }
        self.fixed: list[Term] = []
        self.steps: list[tuple[int, object, tuple[tuple[str, int], ...] | tuple[str, int]]] = []
        self.walks = False

    def ref(self, t: Term) -> tuple[str, int]:
        """The place of the term ``t`` of the activation (its constants to be opened)."""
        return self._place(_abstract(t, self.holes))

    def _place(self, a: Term) -> tuple[str, int]:
        found = self.places.get(a)
        if found is not None:
            return found
        cls = type(a)
        made: tuple[str, int] | None = None
        if cls is App:
            args = tuple(self._place(x) for x in a.args)  # type: ignore[attr-defined]
            if any(k != "f" for k, _ in args):
                self.steps.append((_APP, a.functor, args))  # type: ignore[attr-defined]
                made = ("s", len(self.steps) - 1)
        elif cls is Not:
            inner = self._place(a.arg)  # type: ignore[attr-defined]
            if inner[0] != "f":
                self.steps.append((_NEG, None, inner))
                made = ("s", len(self.steps) - 1)
        elif cls is not Constant and cls is not Variable and not self.params.isdisjoint(
            variables(a)
        ):
            self.steps.append((_WALK, instantiator(a), ()))
            self.walks = True
            made = ("s", len(self.steps) - 1)
        if made is None:
            self.fixed.append(a)
            made = ("f", len(self.fixed) - 1)
        self.places[a] = made
        return made

    def number(self, place: tuple[str, int]) -> int:
        """The number of a term at ``place`` in the list an instance makes."""
        kind, i = place
        return i if kind == "p" else len(self.holes) + i if kind == "f" else (
            len(self.holes) + len(self.fixed) + i
        )

    def compiled_steps(self) -> tuple[_Step, ...]:
        out: list[_Step] = []
        for kind, x, places in self.steps:
            if kind == _APP:
                assert isinstance(places, tuple)
                nums = tuple(self.number(p) for p in places)  # type: ignore[arg-type]
                table = _APPS.setdefault(x, {})  # type: ignore[arg-type]
                if len(nums) == 1:
                    out.append((_APP1, x, nums[0], table))
                else:
                    out.append((_APP, x, _getter(nums), table))
            elif kind == _NEG:
                out.append((_NEG, self.number(places), None, None))  # type: ignore[arg-type]
            else:
                out.append((_WALK, x, None, None))
        return tuple(out)


def compile_template(
    q: Query, values: tuple[Term, ...], by_conclusion: dict[Key, list[tuple[Rule, Term]]],
    key: Term | None = None,
) -> Template | None:
    """The template of the activation ``q`` holds, of a question of constants ``values``.

    (``key``: the canonical question, when known.) None when it cannot serve other
    constants (see the module's docstring).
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
    n = _Numbering(holes)

    def refs(ts: Iterable[Term]) -> list[tuple[str, int]]:
        return [n.ref(t) for t in ts]

    def binding(
        b: dict[Variable, Term] | frozenset[tuple[Variable, Term]],
    ) -> tuple[tuple[Variable, ...], list[tuple[str, int]]]:
        pairs = list(b.items() if isinstance(b, dict) else b)
        return tuple(v for v, _ in pairs), refs(x for _, x in pairs)

    goals = refs(q.goals)
    by_key = [(k, refs(gs)) for k, gs in q.goals_by_key.items()]
    acts = [
        (r, [(binding(b), frozenset(v for v, _ in b)) for b in a])
        for r, a in q.activations.items()
    ]
    pending = [(r, binding(b), None if a is None else n.ref(a)) for r, b, a in q.pending]
    sideways = [(n.ref(sw.seed), refs(sw.later)) for sw in q.fresh]
    whole = _whole(q)
    question = None if key is None or not whole else n.ref(key)
    fire = _lookup(q.pending[0][2], n, frozenset(q.pending[0][1]), q.pending[0][0]) if (
        whole) else None
    answer = _lookup(key, n, frozenset(), None) if whole and key is not None else None
    number = n.number  # (from here on, every term has its place: numbers are final)

    def get(places: list[tuple[str, int]]) -> _Getter:
        return _getter(tuple(number(p) for p in places))

    def bound(b: tuple[tuple[Variable, ...], list[tuple[str, int]]]) -> _Binding:
        return b[0], get(b[1])

    eager = -1
    if whole and question is not None:  # (the terms the step reads: the others when needed)
        read = [question, *pending[0][1][1], *(p for _, gs in by_key for p in gs)]
        read += [p for found in (fire, answer) if found is not None for _, p in found[2]]
        eager = max(0, max(number(p) for p in read) + 1 - len(holes) - len(n.fixed))
    return Template(
        frozenset(consts), tuple(n.fixed), n.compiled_steps(), n.walks, get(goals),
        tuple((k, get(gs)) for k, gs in by_key),
        tuple((r, tuple((bound(b), vs) for b, vs in a)) for r, a in acts),
        tuple((r, bound(b), None if a is None else number(a)) for r, b, a in pending),
        tuple((number(seed), get(later)) for seed, later in sideways),
        _relevant(q, holes, {p: i for i, p in enumerate(_PARAMS[: len(values)])}),
        whole, -1 if question is None else number(question), _numbered(fire, number),
        _numbered(answer, number), eager,
    )


_Places = tuple[Key, bool, list[tuple[int, tuple[str, int]]], list[tuple[int, Variable]]]


def _lookup(lit: Term | None, n: _Numbering, bound: frozenset[Variable], rule: Rule | None,
            ) -> _Places | None:
    """The places of the literal ``lit`` of an activation, for a :class:`Lookup`.

    With ``rule``: its antecedent's instance, whose variables (``bound`` are not) must be
    all the rule's that ``bound`` leaves; else a question of variables.
    """
    if lit is None or (key := literal_key(lit)) is None:
        return None
    atom = lit.arg if type(lit) is Not else lit
    if type(atom) is not App:
        return None
    grounds: list[tuple[int, tuple[str, int]]] = []
    frees: list[tuple[int, Variable]] = []
    for i, a in enumerate(atom.args):
        if type(a) is Variable:
            if a in bound or any(v is a for _, v in frees):
                return None
            frees.append((i, a))
        elif a.is_ground:
            grounds.append((i, n.ref(a)))
        else:
            return None
    if rule is not None and {v for _, v in frees} != set(rule.vars) - bound:
        return None
    return key, atom is not lit, grounds, frees


def _numbered(found: _Places | None, number: Callable[[tuple[str, int]], int]) -> Lookup | None:
    if found is None:
        return None
    key, negated, places, frees = found
    return Lookup(key, negated, tuple((i, number(p)) for i, p in places), tuple(frees))


def _whole(q: Query) -> bool:
    """Is the activation ``q`` one a single step evaluates (:attr:`Template.whole`)?"""
    if len(q.activations) != 1 or len(q.pending) != 1 or q.fresh or q.sideways or q.waiting:
        return False
    rule, binding, ant = q.pending[0]
    if ant is None or not rule.one or len(binding) >= len(rule.vars):
        return False  # (all bound: it may wait for its antecedent, the general path decides)
    if len(q.activations[rule]) != 1:
        return False
    triggers = {literal_key(t) for t in rule.triggers}
    for c in rule.cqs:  # (a literal not triggering it: its agenda item does nothing)
        atom = c.arg if type(c) is Not else c
        if type(atom) is not App or literal_key(c) in triggers:
            return False
    return True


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


def made(t: Template, values: tuple[Term, ...], steps: int = -1) -> list[Term]:
    """The terms of ``t`` for the constants ``values``, by number.

    (Those of its first ``steps`` steps only, when not -1: :func:`complete` makes the rest.)
    """
    made: list[Term] = [*values, *t.fixed]
    _make(t, made, values, 0, len(t.steps) if steps < 0 else steps)
    return made


def complete(t: Template, made: list[Term], values: tuple[Term, ...]) -> None:
    """Make the terms of ``t`` that :func:`made` left to make, if any."""
    done = len(made) - len(values) - len(t.fixed)
    if done < len(t.steps):
        _make(t, made, values, done, len(t.steps))


def _make(t: Template, made: list[Term], values: tuple[Term, ...], start: int, stop: int,
          ) -> None:
    fill = dict(zip(_PARAMS, values, strict=False)) if t.walks else None
    for kind, x, y, table in t.steps[start:stop] if start or stop < len(t.steps) else t.steps:
        if kind == _APP1:
            arg = made[y]  # type: ignore[call-overload]
            found = table.get((arg,))  # type: ignore[attr-defined]
            made.append(found if found is not None else app(x, arg))  # type: ignore[arg-type]
        elif kind == _APP:
            args = y(made)  # type: ignore[operator]
            found = table.get(args)  # type: ignore[attr-defined]
            made.append(found if found is not None else app(x, *args))  # type: ignore[arg-type]
        elif kind == _NEG:
            made.append(neg(made[x]))  # type: ignore[call-overload]
        else:
            assert fill is not None
            made.append(x(fill))  # type: ignore[operator]


def instantiate(t: Template, q: Query, values: tuple[Term, ...], terms: list[Term] | None = None,
                ) -> None:
    """Fill ``q`` in with what activating the question of constants ``values`` does.

    (``terms``: what :func:`made` gives for them, when made already.)
    """
    made_ = made(t, values) if terms is None else terms
    _fill(t, q, made_)


def _fill(t: Template, q: Query, made: list[Term]) -> None:
    q.goals = set(t.goals(made))
    q.goals_by_key = {k: list(get(made)) for k, get in t.goals_by_key}
    for rule, acts in t.activations:
        if len(acts) == 1:  # (the usual: one binding of the rule)
            (vs_, get), vs = acts[0]
            f = frozenset(zip(vs_, get(made), strict=True))
            q.activations[rule] = {f}
            q.shapes[rule] = {vs: {f}}
            continue
        shapes: dict[frozenset[Variable], set[frozenset[tuple[Variable, Term]]]] = {}
        frozen: set[frozenset[tuple[Variable, Term]]] = set()
        for (vs_, get), vs in acts:
            f = frozenset(zip(vs_, get(made), strict=True))
            frozen.add(f)
            same = shapes.get(vs)
            if same is None:
                shapes[vs] = {f}
            else:
                same.add(f)
        q.activations[rule] = frozen
        q.shapes[rule] = shapes
    q.pending = deque(
        (rule, dict(zip(vs_, get(made), strict=True)), None if a is None else made[a])
        for rule, (vs_, get), a in t.pending
    )
    for seed, later in t.sideways:
        sw = _Sideways(made[seed], later(made))
        q.add_sideways(sw)
        q.fresh.append(sw)
