"""The terms of a SNePSLOG text, built while it parses: lark's callbacks and their state.

lark calls :class:`Builder` at each reduction of the grammar, in source order, so the first
problem in the text is the one reported, whether it is a syntax error or a misuse found
while building a term (a wrong ``andor`` number, a wrong number of arguments after
``define-frame``); and the variables of ``all(x)(...)`` and ``nexists(...)(x)(...)`` are
known before their body is read (the head of a quantifier is reduced first: a stack of the
names in scope turns an identifier into a variable when its name is bound). The state of
one parse lives in a thread-local slot that the callbacks read (:func:`state`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

from lark import Token

from sneps.terms import (
    Term,
    TermSet,
    Variable,
    app,
    app0,
    entail,
    forall,
    neg,
    nexists,
    num,
    string,
    sym,
    thresh,
    tset,
    var,
)

from .commands import CommandCallbacks
from .common import and_, andor_term, arity_error, binder_args, count, or_
from .state import (
    LOCAL,
    MAX_COUNT_DIGITS,
    Pending,
    State,
    Track,
    _brief,
    _name_of,
    _unquote,
    _whole,
    state,
)

__all__ = ["MAX_COUNT_DIGITS", "LOCAL", "Builder", "Pending", "State", "Track", "state"]


_count = count


def _nonempty(kw: Token, args: list[Term]) -> int:
    """The number of arguments of a connective, which must have one (``and{{}}`` has none)."""
    n = _count(args)
    if n == 0:
        head = f"{kw.value}(...)" if kw.type in ("ANDOR", "THRESH") else kw.value
        raise state().error_at(kw, f"{head}{{...}} needs at least one argument")
    return n


_andor = andor_term
_and = and_
_or = or_


def _functor_variable(st: State, tok: Token, name: str) -> None:
    """``?p(a)``: a function symbol that is a query variable (SNePS 2.8's Mode 1).

    Noted as the query variables are (a told wff may not have one free). As in SNePS 2.8,
    where a query variable is a symbol whose name begins with ``?``, ``|?p|(a)`` is the same
    term.
    """
    if name.startswith("?"):
        st.qvars.append(tok if tok.type == "QVAR" else Token.new_borrow_pos("QVAR", name, tok))


def _check_arity(st: State, tok: Token, name: str, given: int) -> None:
    """``name`` applied to ``given`` arguments: refused if its frame says otherwise.

    A quantified or query variable standing as the function symbol has no frame.
    """
    if name in st.bound or name.startswith("?"):
        return
    message = arity_error(st.arities, name, given)
    if message is not None:
        raise st.error_at(tok, message)


def _terms(children: list[Any]) -> list[Term]:
    return [c for c in children if isinstance(c, Term)]


def _infix(build: Callable[[list[Term]], Term], c: list[Any]) -> Term:
    """``P and Q ...``, ``P or Q ...``; refused at the first operator when nothing is in it.

    As ``{{}} or {{}}``, every side an empty set.
    """
    try:
        return build(_terms(c))
    except ValueError:
        op = next(t for t in c if isinstance(t, Token))
        raise state().error_at(
            op, f"{op.value} needs a wff on one side at least, and an empty set is none"
        ) from None


# --------------------------------------------------------------------------- builder


class Builder(CommandCallbacks):
    """The callbacks lark calls at each reduction of the grammar, in source order.

    One instance is shared by the cached parser; the state of the parse in progress is
    :func:`_state`.
    """

    def start(self, c: list[Any]) -> None:
        return None

    def single(self, c: list[Any]) -> Term:
        term: Term = c[0]
        return term

    # ----------------------------------------------------------------- atoms

    def ident(self, c: list[Any]) -> Term:
        name: str = c[0].value
        if name in state().bound:
            return var(name)
        return sym(name)

    def qident(self, c: list[Any]) -> Term:
        return sym(_unquote(c[0].value))

    def number(self, c: list[Any]) -> Term:
        tok: Token = c[0]
        if not math.isfinite(float(tok.value)):
            raise state().error_at(tok, f"number out of range: {_brief(tok.value)}")
        return num(tok.value)

    def string_(self, c: list[Any]) -> Term:
        return string(_unquote(c[0].value))

    def qvar(self, c: list[Any]) -> Term:
        tok: Token = c[0]
        state().qvars.append(tok)
        return var(tok.value)

    def wffname(self, c: list[Any]) -> Term:
        # ``wffi!``, a wff's name as SNePS 2.8 prints it: the name ``wffi``
        return sym(c[0].value[:-1])

    def application(self, c: list[Any]) -> Term:
        st = state()
        tok: Token = c[0]
        name = _name_of(tok)
        _functor_variable(st, tok, name)
        args: list[Term] = binder_args(name, c[1:])
        if st.arities:
            _check_arity(st, tok, name, len(args))
        return app(name, *args)

    def empty_application(self, c: list[Any]) -> Term:
        # A predicate or function of no arguments (SNePS 2.8: Zero-Argument Predicates and
        # Functions): ``adult()``, a term of its own, not the constant ``adult``.
        st = state()
        tok: Token = c[0]
        name = _name_of(tok)
        _functor_variable(st, tok, name)
        if st.arities:
            _check_arity(st, tok, name, 0)
        return app0(name)

    def set_(self, c: list[Any]) -> Term:
        return tset(c)

    def empty_set(self, c: list[Any]) -> Term:
        return tset(())

    # ----------------------------------------------------------------- connectives

    def negation(self, c: list[Any]) -> Term:
        return neg(c[0])

    def and_infix(self, c: list[Any]) -> Term:
        return _infix(_and, c)

    def or_infix(self, c: list[Any]) -> Term:
        return _infix(_or, c)

    def entail_op(self, c: list[Any]) -> Term:
        left: Term = c[0]
        op: Token = c[1]
        right: Term = c[2]
        try:
            if op.type == "AIMPL":
                return entail([left], [right], "and")
            if op.type == "NIMPL":
                return entail(
                    [left],
                    [right],
                    "num",
                    _whole(state(), op, "a numerical entailment", op.value[:-2]),
                )
            return entail([left], [right], "or")
        except ValueError as exc:
            raise state().error_at(op, str(exc)) from None

    def biconditional(self, c: list[Any]) -> Term:
        left: Term = c[0]
        op: Token = c[1]
        right: Term = c[2]
        try:
            if isinstance(left, TermSet) or isinstance(right, TermSet) or left is right:
                return _and([entail([left], [right], "and"), entail([right], [left], "and")])
            return thresh(1, 1, [left, right])
        except ValueError:  # {{}} <=> P: a side with nothing in it
            raise state().error_at(
                op, "<=> needs a wff on each side, and an empty set is none"
            ) from None

    def body(self, c: list[Any]) -> list[Term]:
        # The members, as one set: the connective flattens it once, so a set written as a
        # member stays a member (``and{{a, b}, c}`` has two arguments), as str() shows.
        return [tset(c)]

    def connective(self, c: list[Any]) -> Term:
        kw: Token = c[0]
        args: list[Term] = c[1]
        n = _nonempty(kw, args)
        try:
            match kw.type:
                case "AND":
                    return _and(args)
                case "OR":
                    return _or(args)
                case "NAND":
                    return _andor(0, n - 1, args)
                case "NOR":
                    return _andor(0, 0, args)
                case "XOR":
                    return _andor(1, 1, args)
                case _:  # IFF
                    if n < 2:
                        raise ValueError("iff{...} needs at least two arguments")
                    return thresh(1, n - 1, args)
        except ValueError as exc:
            raise state().error_at(kw, str(exc)) from None

    def andor_(self, c: list[Any]) -> Term:
        st = state()
        kw: Token = c[0]
        _nonempty(kw, c[3])
        lo = _whole(st, c[1], "andor")
        hi = _whole(st, c[2], "andor")
        try:
            return _andor(lo, hi, c[3])
        except ValueError as exc:
            raise st.error_at(kw, str(exc)) from None

    def thresh_(self, c: list[Any]) -> Term:
        st = state()
        kw: Token = c[0]
        args: list[Term] = c[-1]
        n = _nonempty(kw, args)
        lo = _whole(st, c[1], "thresh")
        hi = _whole(st, c[2], "thresh") if len(c) == 4 else n - 1
        try:
            return thresh(lo, hi, args)
        except ValueError as exc:
            raise st.error_at(kw, str(exc)) from None

    # ----------------------------------------------------------------- quantifiers

    def _head_vars(self, toks: list[Token]) -> tuple[str, ...]:
        st = state()
        names: list[str] = []
        for tok in toks:
            if tok.value in names:
                raise st.error_at(tok, f"variable {tok.value} is listed twice")
            names.append(tok.value)
        st.bind(names)
        return tuple(names)

    def all_head(self, c: list[Any]) -> tuple[str, ...]:
        return self._head_vars(c[1:])

    def all_(self, c: list[Any]) -> Term:
        names: tuple[str, ...] = c[0]
        state().unbind(names)
        return forall([var(n) for n in names], c[1])

    def nexists_head(self, c: list[Any]) -> tuple[Token, list[int | None], tuple[str, ...]]:
        st = state()
        nums = [None if t.type == "UNDERSCORE" else _whole(st, t, "nexists") for t in c[1:4]]
        return (c[0], nums, self._head_vars(c[4:]))

    def nexists_(self, c: list[Any]) -> Term:
        st = state()
        kw, nums, names = c[0]
        st.unbind(names)
        vs: list[Variable] = [var(n) for n in names]
        try:
            return nexists(nums[0], nums[1], nums[2], vs, [c[1]], [c[2]])
        except ValueError as exc:
            raise st.error_at(kw, str(exc)) from None


# SNePS 2.8 numbers a command's wffs as it builds them, in the order written (the members of
# a set too, which a TermSet does not keep): each molecular term a callback builds is noted.
_MOLECULAR_CALLBACKS = (
    "application", "empty_application", "negation", "and_infix", "or_infix", "entail_op",
    "biconditional", "connective", "andor_", "thresh_", "all_", "nexists_",
)


def _noting(fn: Callable[[Builder, list[Any]], Term]) -> Callable[[Builder, list[Any]], Term]:
    def built(self: Builder, c: list[Any]) -> Term:
        t = fn(self, c)
        state().built.append(t)
        return t

    built.__name__ = fn.__name__
    built.__doc__ = fn.__doc__
    return built


for _name in _MOLECULAR_CALLBACKS:
    setattr(Builder, _name, _noting(getattr(Builder, _name)))
