"""Interned SNePS terms.

Every term is built through the constructors of this module, which keep one object per
distinct term (SNePS's *Uniqueness Principle*): building ``App("P", (a,))`` twice gives the
same object, so terms are compared and hashed by identity, which makes the indexes of the
knowledge base cheap.

Kinds of term:

- :class:`Constant`: an identifier, a number or a string.
- :class:`Variable`: a variable bound by ``all`` or ``nexists``, or a query variable ``?x``.
- :class:`App`: a functional term or atomic proposition ``f(a, b)``; a zero-argument
  application is never built (``f`` alone is a :class:`Constant`).
- :class:`TermSet`: an unordered, duplicate-free set ``{a, b}``; a set of one member is that
  member, so ``{a}`` and ``a`` are the same term.
- :class:`Not`: classical negation ``~P``.
- :class:`AndOr` and :class:`Thresh`: SNePS's ``andor(i, j){...}`` and ``thresh(i, j){...}``;
  ``and``, ``or``, ``nand``, ``nor``, ``xor`` and ``iff`` are defined by them.
- :class:`Entail`: or-entailment (``=>``, ``v=>``), and-entailment (``&=>``) and numerical
  entailment (``i=>``).
- :class:`All` and :class:`NExists`: the quantifiers.

``str(term)`` is the canonical SNePSLOG form; it parses back to the same term.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Any, ClassVar

__all__ = [
    "Term",
    "Constant",
    "Variable",
    "App",
    "TermSet",
    "Not",
    "AndOr",
    "Thresh",
    "Entail",
    "All",
    "NExists",
    "sym",
    "num",
    "string",
    "var",
    "app",
    "tset",
    "neg",
    "complement",
    "built_complement",
    "andor",
    "thresh",
    "conj",
    "disj",
    "entail",
    "forall",
    "nexists",
    "is_literal",
    "is_rule",
    "variables",
    "substitute",
    "members",
    "parts",
    "atom_of",
    "act_name",
    "app0",
]



class Term:
    """The root of all terms.

    Terms are immutable and interned: compare them with ``is`` or ``==`` (which is identity)
    and use them as dictionary keys.
    """

    __slots__ = ("_text", "_ground", "__weakref__")
    _table: ClassVar[dict[tuple[Any, ...], Term]] = {}
    _text: str | None
    _ground: bool | None

    def __init__(self) -> None:  # pragma: no cover - never called directly
        raise TypeError("build terms with the constructor functions of sneps.terms")

    @classmethod
    def _intern(cls, key: tuple[Any, ...], **fields: Any) -> Any:
        found = Term._table.get(key)
        if found is not None:
            return found
        obj = object.__new__(cls)
        for name, value in fields.items():
            object.__setattr__(obj, name, value)
        object.__setattr__(obj, "_text", None)
        object.__setattr__(obj, "_ground", None)
        Term._table[key] = obj
        return obj

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError("terms are immutable")

    def __copy__(self) -> Term:
        return self

    def __deepcopy__(self, memo: object) -> Term:
        return self

    def __reduce__(self) -> tuple[Any, ...]:
        raise TypeError("terms are interned; rebuild them from their text")

    def __str__(self) -> str:
        text = self._text
        if text is None:
            k = type(self)
            if k is App:
                quick = _app_text(self, 16)  # type: ignore[arg-type]
                if quick is not None:
                    return quick
            if k is Constant or k is Variable:
                text = self._render()
                _set_text(self, text)
                return text
        if text is None:
            # The subterms are rendered first, innermost first, with a stack of our own:
            # a term nested thousands deep prints without exhausting Python's.
            stack: list[tuple[Term, bool]] = [(self, False)]
            while stack:
                t, ready = stack.pop()
                if t._text is not None:
                    continue
                if ready:
                    object.__setattr__(t, "_text", t._render())
                    continue
                stack.append((t, True))
                stack.extend((c, False) for c in parts(t) if c._text is None)
            text = self._text
            assert text is not None
        return text

    def __repr__(self) -> str:
        return f"<{type(self).__name__} {self}>"

    def __lt__(self, other: Term) -> bool:
        return str(self) < str(other)

    def _render(self) -> str:  # pragma: no cover - overridden
        raise NotImplementedError

    @property
    def is_ground(self) -> bool:
        """True when no variable occurs in the term (computed once: terms are immutable)."""
        ground = self._ground
        if ground is None:
            k = type(self)
            if k is App:
                ground = True
                for a in self.args:  # type: ignore[attr-defined]
                    g = a._ground
                    if not (g or (g is None and a.is_ground)):
                        ground = False
                        break
            elif k is Constant or k is Variable:
                ground = k is Constant
            elif isinstance(self, (Not, TermSet)):
                # (no variable bound inside: ground when its parts are, each known once)
                ground = all(p.is_ground for p in parts(self))
            else:
                from .walks import variables  # (a module that builds on this one)

                ground = not any(True for _ in variables(self))
            object.__setattr__(self, "_ground", ground)
        return ground


class Constant(Term):
    """An identifier, a number or a string.

    ``kind`` is ``"symbol"``, ``"number"`` or ``"string"``.
    """

    __slots__ = ("name", "kind")
    name: str
    kind: str

    def _render(self) -> str:
        if self.kind == "string":
            escaped = self.name.replace("\\", "\\\\").replace('"', '\\"')
            return f'"{escaped}"'
        if self.kind == "symbol":
            return _name(self.name)
        return self.name


class Variable(Term):
    """A variable.

    ``x`` bound by a quantifier, or a query variable ``?x`` (its name keeps the question
    mark). Names starting with ``#`` are the engine's own and cannot be written in SNePSLOG.
    """

    __slots__ = ("name",)
    name: str

    def _render(self) -> str:
        return self.name


class App(Term):
    """A functional term ``functor(arg, ...)``: an atomic proposition or an individual."""

    __slots__ = ("functor", "args")
    functor: str
    args: tuple[Term, ...]

    def __str__(self) -> str:
        text = self._text
        if text is None:  # (what Term's does first, without its tests of the kind)
            text = _app_text(self, 16)
            if text is None:
                return Term.__str__(self)
        return text

    def _render(self) -> str:
        return f"{_name(self.functor)}({', '.join(_arg(a) for a in self.args)})"


class TermSet(Term):
    """A set of two or more terms (or the empty set), printed sorted."""

    __slots__ = ("items",)
    items: frozenset[Term]

    def __iter__(self) -> Iterator[Term]:
        return iter(sorted(self.items, key=str))

    def __len__(self) -> int:
        return len(self.items)

    def _render(self) -> str:
        return "{" + ", ".join(_arg(a) for a in self) + "}"


class Not(Term):
    """Classical negation ``~P``."""

    __slots__ = ("arg",)
    arg: Term

    def _render(self) -> str:
        return "~" + _tight(self.arg)


class AndOr(Term):
    """``andor(lo, hi){P1, ..., Pn}``: at least ``lo`` and at most ``hi`` of the Pi are true."""

    __slots__ = ("lo", "hi", "args")
    lo: int
    hi: int
    args: frozenset[Term]

    def _render(self) -> str:
        return andor_word(self.lo, self.hi, len(self.args)) + _braces(self.args)


class Thresh(Term):
    """``thresh(lo, hi){P1, ..., Pn}``.

    Fewer than ``lo`` or more than ``hi`` of the Pi are true (the negation of ``andor(lo,
    hi)``). ``iff{...}`` is ``thresh(1, n-1)``.
    """

    __slots__ = ("lo", "hi", "args")
    lo: int
    hi: int
    args: frozenset[Term]

    def _render(self) -> str:
        n = len(self.args)
        body = _braces(self.args)
        if self.lo == 1 and self.hi == n - 1:
            return "iff" + body
        return f"thresh({self.lo}, {self.hi}){body}"


class Entail(Term):
    """An entailment ``ants => cqs``.

    ``threshold`` is how many antecedents must be true: 1 for or-entailment (``=>``,
    ``v=>``), ``len(ants)`` for and-entailment (``&=>``), any ``i`` for numerical entailment
    (``i=>``). ``kind`` is ``"or"``, ``"and"`` or ``"num"``.
    """

    __slots__ = ("kind", "threshold", "ants", "cqs")
    kind: str
    threshold: int
    ants: frozenset[Term]
    cqs: frozenset[Term]

    def _render(self) -> str:
        if self.kind == "or" and len(self.ants) == 1:
            left = _side(self.ants)
            op = "=>"
        else:
            left = _braces(self.ants)
            op = {"or": "v=>", "and": "&=>"}.get(self.kind, f"{self.threshold}=>")
        return f"{left} {op} {_side(self.cqs)}"


class All(Term):
    """``all(x, ...)(body)``: the body holds for every binding of the variables."""

    __slots__ = ("vars", "body")
    vars: tuple[Variable, ...]
    body: Term

    def _render(self) -> str:
        return f"all({', '.join(v.name for v in self.vars)})({self.body})"


class NExists(Term):
    """``nexists(lo, hi, total)(x, ...)({A...}: {C...})``.

    Of the ``total`` individuals that satisfy every A, at least ``lo`` and at most ``hi``
    also satisfy every C. An unspecified number (``_``) is ``None``.
    """

    __slots__ = ("lo", "hi", "total", "vars", "ants", "cqs")
    lo: int | None
    hi: int | None
    total: int | None
    vars: tuple[Variable, ...]
    ants: frozenset[Term]
    cqs: frozenset[Term]

    def _render(self) -> str:
        nums = ", ".join("_" if n is None else str(n) for n in (self.lo, self.hi, self.total))
        vs = ", ".join(v.name for v in self.vars)
        return f"nexists({nums})({vs})({_braces(self.ants)}: {_braces(self.cqs)})"


# --------------------------------------------------------------------------- constructors

_TABLE = Term._table  # every term built but functional ones (_APPS), by its key
_new = object.__new__
# The setters of a built term's kept text and groundness (see printing and backward).
_set_text, _set_ground = Term.__dict__["_text"].__set__, Term.__dict__["_ground"].__set__


# A new term's slots are filled by plain assignment on a twin of its class that lets them
# be set (``Term.__setattr__`` refuses), then it becomes a term of its class: a slot setter
# called as a function costs as much as the rest of a constructor, an assignment a tenth.
class _AppFill(App):
    __slots__ = ()
    __setattr__ = object.__setattr__  # type: ignore[assignment]


class _NotFill(Not):
    __slots__ = ()
    __setattr__ = object.__setattr__  # type: ignore[assignment]


class _ConstantFill(Constant):
    __slots__ = ()
    __setattr__ = object.__setattr__  # type: ignore[assignment]


class _VariableFill(Variable):
    __slots__ = ()
    __setattr__ = object.__setattr__  # type: ignore[assignment]


def sym(name: str) -> Constant:
    """The constant named by an identifier."""
    found: Constant | None = _TABLE.get(("c", name, "symbol"))  # type: ignore[assignment]
    if found is not None:
        return found
    return _constant(("c", name, "symbol"), name, "symbol")


def _constant(key: tuple[str, str, str], name: str, kind: str) -> Constant:
    """A new constant, its text rendered at once (what a constant is printed by: its name)."""
    obj = _new(_ConstantFill)
    obj.name = name
    obj.kind = kind
    obj._text = obj._render()
    obj._ground = True
    obj.__class__ = Constant  # type: ignore[assignment]
    _TABLE[key] = obj
    return obj


def num(value: int | float | str) -> Constant:
    """A number; ``num(2)``, ``num("2")`` and ``num(2.0)`` are all the term ``2``."""
    if isinstance(value, str):
        if any(c in value for c in ".eE"):
            value = float(value)
        else:  # leading zeros do not count against Python's limit on an int's digits
            sign, digits = ("-", value[1:]) if value.startswith("-") else ("", value)
            value = int(sign + (digits.lstrip("0") or "0"))
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    text = repr(value)
    found: Constant | None = _TABLE.get(("c", text, "number"))  # type: ignore[assignment]
    return found if found is not None else _constant(("c", text, "number"), text, "number")


def string(text: str) -> Constant:
    """A string constant (printed with its quotes)."""
    found: Constant | None = _TABLE.get(("c", text, "string"))  # type: ignore[assignment]
    if found is not None:
        return found
    return _constant(("c", text, "string"), text, "string")


def var(name: str) -> Variable:
    """A variable; ``var("?x")`` is a query variable."""
    found: Variable | None = _TABLE.get(("v", name))  # type: ignore[assignment]
    if found is not None:
        return found
    obj = _new(_VariableFill)
    obj.name = name
    obj._text = name  # (a variable is printed by its name)
    obj._ground = False
    obj.__class__ = Variable  # type: ignore[assignment]
    _TABLE[("v", name)] = obj
    return obj


# The functional terms, by functor, then by their arguments: the key is the term's own
# tuple of arguments, so that a term keeps no key of its own alive (an object fewer for the
# cyclic garbage collector to walk per term built).
_APPS: dict[str, dict[tuple[Term, ...], App]] = {}


def app(functor: str, *args: Term) -> Term:
    """The functional term ``functor(args...)``; with no arguments, the constant ``functor``."""
    if not args:
        return sym(functor)
    by_args = _APPS.get(functor)
    if by_args is None:
        by_args = _APPS[functor] = {}
    else:
        found = by_args.get(args)
        if found is not None:  # (the common case)
            return found
    obj = _new(_AppFill)  # (filled, then an App: see _AppFill)
    obj.functor = functor
    obj.args = args
    obj._text = None
    obj._ground = None
    obj.__class__ = App  # type: ignore[assignment]
    by_args[args] = obj
    return obj


def app0(functor: str) -> Term:
    """The functional term ``functor()`` of no arguments.

    A term of its own, printed ``functor()``, not the constant ``functor``.
    """
    by_args = _APPS.setdefault(functor, {})
    found = by_args.get(())
    if found is not None:
        return found
    obj = _new(_AppFill)
    obj.functor = functor
    obj.args = ()
    obj._text = None
    obj._ground = None
    obj.__class__ = App  # type: ignore[assignment]
    by_args[()] = obj
    return obj


def tset(items: Iterable[Term]) -> Term:
    """The set of ``items``; a set of one member is that member."""
    frozen = frozenset(items)
    if len(frozen) == 1:
        (only,) = frozen
        return only
    result: TermSet = TermSet._intern(("s", frozen), items=frozen)
    return result


def members(t: Term) -> tuple[Term, ...]:
    """The members of a set, in their printed order, or ``(t,)`` for any other term.

    (The order is the text's, not the hashes': acts and beliefs taken from a set follow it
    in every process.)
    """
    if isinstance(t, TermSet):
        return tuple(sorted(t.items, key=str))
    return (t,)


def neg(p: Term) -> Term:
    """``~p``.

    The negation of a connective is the dual connective (``~andor(i, j)`` is ``thresh(i,
    j)`` and back), as in SNePS; ``~~p`` is ``p``.
    """
    if isinstance(p, Not):
        return p.arg  # ~~p is p, as ~andor(0, 0){p} is thresh(0, 0){p}
    if isinstance(p, AndOr):
        return _thresh(p.lo, p.hi, p.args)
    if isinstance(p, Thresh):
        return _andor(p.lo, p.hi, p.args)
    found: Not | None = _TABLE.get(("n", p))  # type: ignore[assignment]
    if found is not None:
        return found
    obj = _new(_NotFill)
    obj.arg = p
    obj._text = None
    obj._ground = None
    obj.__class__ = Not  # type: ignore[assignment]
    _TABLE[("n", p)] = obj
    return obj


def complement(p: Term) -> Term:
    """The complementary literal: ``P`` for ``~P`` and ``~P`` for ``P``."""
    if isinstance(p, Not):
        return p.arg
    return neg(p)


def built_complement(p: Term) -> Term | None:
    """:func:`complement` of ``p`` when that term has been built, else None.

    A term never built is not believed: asking whether ``~P`` is believed need not build it.
    """
    if isinstance(p, Not):
        return p.arg
    if isinstance(p, (AndOr, Thresh)):
        return neg(p)
    found: Term | None = _TABLE.get(("n", p))
    return found


# How terms are printed (their text, made once) is in :mod:`sneps.printing`; the
# connectives' and quantifiers' constructors are in :mod:`sneps.formulas`, what a term
# holds (its variables, substitution in it) in :mod:`sneps.walks`; the names are importable
# from here as they always were.
from .formulas import _andor, _thresh, andor, conj, disj, entail, forall, nexists, thresh  # noqa: E402
from .printing import (  # noqa: E402
    _app_text,
    _arg,
    _braces,
    _name,
    _side,
    _tight,
    andor_word,
    parts,
)
from .walks import act_name, atom_of, is_literal, is_rule, substitute, variables  # noqa: E402
