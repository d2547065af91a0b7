"""Quantified variables as function symbols: ``all(p)(p(a) => q(p))`` (SNePS 2.8's Mode 1).

In Mode 1 SNePS 2.8 represents ``P(x)`` as a node with the function symbol ``P`` at an arc of
its own, so a quantified variable may stand there as at any other arc. ``sneps``'s reasoner
indexes literals and rules by function symbol, so the session does what matching such a
variable comes to: a rule with a variable as a function symbol (a *schema*) is instantiated,
as soon as it is believed, with each symbol of the knowledge base that the variable may stand
for, and each instance is believed as derived from the schema (universal instantiation), so
that backward and forward inference use it as any other rule, and what it concludes rests on
the schema's hypotheses. A symbol that comes later (told, asked, or derived in the middle of
an inference) instantiates the believed schemas at once: the reasoner takes up the new
instances as rules told during the inference.

The symbols a variable may stand for: every function symbol used with the arities it has in
the schema; and, unless the schema holds only where a literal with that variable as its
function symbol is believed (an antecedent every instance needs), every symbol constant as
well (``all(p)(r(p) => p(a))`` with ``r(foo)`` concludes ``foo(a)``). As the Unique Variable
Binding Rule of the manual says, no symbol of the schema itself stands for a variable, and
two variables stand for distinct symbols. The instances are the session's: they have no
``wffN`` name, are not listed, and go when the schema does.
"""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING

from ..formulas import forall
from ..kb import Justification
from ..terms import All, App, Constant, Entail, Term, Variable, app, app0, parts, sym
from ..walks import atom_of, rebuild, subterms

if TYPE_CHECKING:
    from .core import Session

__all__ = ["Schema", "Schemas", "schema_of"]


class Schema:
    """A rule whose quantified variables stand as function symbols, and how to instantiate it.

    ``names``: those variables' names, in order; ``arities``: the arities each is used with;
    ``constants``: whether each may stand for a symbol constant too; ``own``: the symbols of
    the rule itself (no variable stands for one of them).
    """

    __slots__ = ("term", "names", "arities", "constants", "own", "made")

    def __init__(self, term: All, names: tuple[str, ...], arities: dict[str, frozenset[int]],
                 constants: dict[str, bool], own: frozenset[str]) -> None:
        self.term = term
        self.names = names
        self.arities = arities
        self.constants = constants
        self.own = own
        self.made: dict[tuple[str, ...], Term] = {}

    def instance(self, chosen: tuple[str, ...]) -> Term:
        """The schema with each of its function-symbol variables replaced by ``chosen``."""
        found = self.made.get(chosen)
        if found is None:
            binding = dict(zip(self.names, chosen, strict=True))
            rest = [v for v in self.term.vars if v.name not in binding]
            found = forall(rest, _replaced(self.term.body, binding))
            self.made[chosen] = found
        return found


def schema_of(t: Term) -> Schema | None:
    """The :class:`Schema` of ``t``, or None if no variable it binds stands as a function symbol."""
    if type(t) is not All:
        return None
    names = {v.name for v in t.vars}
    arities: dict[str, set[int]] = {}
    own: set[str] = set()
    for u in subterms([t.body]):
        if type(u) is App:
            if u.functor in names:
                arities.setdefault(u.functor, set()).add(len(u.args))
            else:
                own.add(u.functor)
        elif type(u) is Constant and u.kind == "symbol":
            own.add(u.name)
    if not arities:
        return None
    order = tuple(v.name for v in t.vars if v.name in arities)
    needed = _needed_functors(t.body)
    return Schema(t, order, {n: frozenset(a) for n, a in arities.items()},
                  {n: n not in needed for n in order}, frozenset(own))


def _needed_functors(body: Term) -> set[str]:
    """The function symbols of a literal that every instance of ``body`` needs believed.

    Those of an antecedent of an entailment that needs all its antecedents (``&=>``, or one
    antecedent), or of every antecedent of one that needs some.
    """
    while isinstance(body, All):
        body = body.body
    if not isinstance(body, Entail):
        return set()
    heads = [{atom.functor} if isinstance(atom := atom_of(a), App) else set() for a in body.ants]
    if not heads:
        return set()
    if body.threshold == len(body.ants):
        return set().union(*heads)
    return set.intersection(*heads)


def _symbols_of(t: Term, names: frozenset[str]) -> list[Term]:
    """The parts of ``t`` with a symbol in them, down to the applications of ``names``' variables.

    Such an application's arguments stand for themselves (``Bob`` in ``p(Bob)``).
    """
    out: list[Term] = []
    stack = [t]
    while stack:
        u = stack.pop()
        if type(u) is App and u.functor in names:
            stack.extend(u.args)
        else:
            out.append(u)
    return out


def _replaced(t: Term, binding: dict[str, str]) -> Term:
    """``t`` with each function symbol and each variable named in ``binding`` replaced."""
    if type(t) is App:
        args = [_replaced(a, binding) for a in t.args]
        functor = binding.get(t.functor, t.functor)
        return app(functor, *args) if args else app0(functor)
    if type(t) is Variable:
        name = binding.get(t.name)
        return t if name is None else sym(name)
    return rebuild(t, lambda u: _replaced(u, binding))


class Schemas:
    """The schemas a session believes, the symbols they may be instantiated with, the instances.

    Nothing is looked at until a first schema is believed: a knowledge base without one pays
    one test per belief.
    """

    def __init__(self, session: Session) -> None:
        self._s = session
        self.schemas: dict[Term, Schema] = {}
        self.instances: set[Term] = set()
        self._functors: dict[int, set[str]] = {}  # by arity
        self._constants: set[str] = set()
        self._seen: set[Term] = set()  # terms whose symbols are noted

    def clear(self) -> None:
        """Forget everything (the knowledge base was cleared)."""
        self.__init__(self._s)  # type: ignore[misc]

    def renew(self) -> None:
        """Believe again the instances of the believed schemas (derived beliefs were cleared)."""
        for schema in list(self.schemas.values()):
            if self._s.kb.believes(schema.term):
                self._instantiate(schema, None)

    def believed(self, p: Term) -> None:
        """``p`` became believed: a schema is instantiated, a new symbol instantiates them."""
        if p in self.instances:
            return
        schema = self.schemas.get(p)
        if schema is None and type(p) is All and self._s.snepslog_mode == 1:
            schema = schema_of(p)
            if schema is not None:
                if not self.schemas:
                    self._note([*self._s.wff_table.terms, *self._s.kb.beliefs()])
                self.schemas[p] = schema
        if schema is not None:
            # Not a rule of its own: the reasoner would read its variables as function
            # symbols of those names (its instances are the rules).
            self._s.reasoner.forget_rule(p)
            self._instantiate(schema, None)
        elif self.schemas:
            self.noticed(p)

    def noticed(self, t: Term) -> None:
        """``t`` was told, asked or believed: each symbol new in it instantiates the schemas."""
        if not self.schemas or t in self._seen:
            return
        new = self._note([t])
        if new[0] or new[1]:
            for schema in list(self.schemas.values()):
                if self._s.kb.believes(schema.term):
                    self._instantiate(schema, new)

    def _note(self, terms: list[Term]) -> tuple[set[tuple[int, str]], set[str]]:
        """Note the symbols of ``terms``; those new, as (arity, functor) and constants."""
        functors: set[tuple[int, str]] = set()
        constants: set[str] = set()
        seen = self._seen
        stack = list(terms)
        while stack:
            u = stack.pop()
            if u in seen or u in self.instances:
                continue
            seen.add(u)
            schema = self.schemas.get(u) or schema_of(u) if type(u) is All else None
            if schema is not None:  # (its variables are no function symbols)
                stack.extend(_symbols_of(u.body, frozenset(schema.names)))  # type: ignore[attr-defined]
                continue
            stack.extend(parts(u))
            if type(u) is App and not u.functor.startswith("?"):
                known = self._functors.setdefault(len(u.args), set())
                if u.functor not in known:
                    known.add(u.functor)
                    functors.add((len(u.args), u.functor))
            elif type(u) is Constant and u.kind == "symbol" and u.name not in self._constants:
                self._constants.add(u.name)
                constants.add(u.name)
        return functors, constants

    def _choices(self, schema: Schema, name: str,
                 new: tuple[set[tuple[int, str]], set[str]] | None) -> tuple[list[str], set[str]]:
        """The symbols ``name`` may stand for in ``schema``, and those of them new."""
        fits: set[str] | None = None
        for n in schema.arities[name]:
            known = self._functors.get(n, set())
            fits = set(known) if fits is None else fits & known
        found = fits or set()
        fresh = {f for n, f in new[0] if f in found} if new is not None else set(found)
        if schema.constants[name]:
            found |= self._constants
            fresh |= new[1] if new is not None else self._constants
        found -= schema.own
        return sorted(found), fresh - schema.own

    def _instantiate(self, schema: Schema,
                     new: tuple[set[tuple[int, str]], set[str]] | None) -> None:
        """Believe the instances of ``schema`` (with a symbol of ``new`` in them, if given)."""
        picks = [self._choices(schema, n, new) for n in schema.names]
        combos: list[tuple[str, ...]] = []
        if new is None:
            combos = list(itertools.product(*(all_ for all_, _ in picks)))
        else:
            # each combination with a new symbol once: new at place i, old before... any after
            for i in range(len(picks)):
                places = [
                    [x for x in all_ if x not in fresh] if j < i else sorted(fresh) if j == i
                    else all_
                    for j, (all_, fresh) in enumerate(picks)
                ]
                combos.extend(itertools.product(*places))
        kb, term = self._s.kb, schema.term
        for chosen in combos:
            if len(set(chosen)) < len(chosen):
                continue  # (two variables for one symbol: the Unique Variable Binding Rule)
            inst = schema.instance(chosen)
            if inst is term or kb.believes(inst):
                continue
            self.instances.add(inst)
            self._s.hidden.add(inst)
            kb.add_derived(inst, Justification(None, (term,)))
