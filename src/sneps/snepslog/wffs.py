"""The SNePSLOG parser's wffs and terms: the recursive descent of one, as lark reduces it.

Terms are built bottom-up, left to right, as the LALR reductions of ``snepslog.lark`` build
them (SNePS 2.8 numbers wffs in that order: ``Command.built``); a quantifier's variables are
bound from the end of its head to the end of its body. At the first thing it does not expect
it gives up (:class:`~sneps.snepslog.lexer.Unparsed`).
"""

from __future__ import annotations

import math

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

from .common import (
    and_,
    andor_term,
    arity_error,
    bind,
    binder_args,
    count,
    count_value,
    or_,
    unbind,
    unquote,
)
from .lexer import (
    _AFTER,
    _CONNECTIVES,
    _ENTAILMENTS,
    _NAME,
    _NUMS,
    _TERM,
    Lexer,
    Unparsed,
)

__all__ = ["WffReader"]


class WffReader(Lexer):
    """One call's reading of wffs: the frames' arities, the bound variables, the wffs built."""

    __slots__ = ("arities", "bound", "built")

    def __init__(
        self, text: str, arities: dict[str, int] | None, symbols: dict[str, str] | None = None
    ) -> None:
        super().__init__(text, symbols)
        self.arities: dict[str, int] = dict(arities) if arities else {}
        self.bound: dict[str, int] = {}
        self.built: list[Term] = []

    def arg(self) -> Term:
        """A wff, or ``{}`` (the empty set), where an argument or a member may be."""
        if self.t == "LBRACE":
            mark = self.mark()
            self.advance(_TERM)
            if self.t == "RBRACE":
                self.advance(_AFTER)
                return tset(())
            self.reset(mark)
        return self.wff()

    def wff(self) -> Term:
        """``A <=> B``, else an entailment (the grammar's ``wff``)."""
        left = self.entailment()
        if self.t != "IFFOP":
            return left
        self.advance(_TERM)
        right = self.wff()
        try:
            if isinstance(left, TermSet) or isinstance(right, TermSet) or left is right:
                t = and_([entail([left], [right], "and"), entail([right], [left], "and")])
            else:
                t = thresh(1, 1, [left, right])
        except ValueError:  # {{}} <=> P
            raise Unparsed from None
        self.built.append(t)
        return t

    def entailment(self) -> Term:
        """``A => B``, ``A v=> B``, ``A &=> B`` or ``A i=> B``, else a disjunction."""
        left = self.disjunction()
        op = self.t
        if op not in _ENTAILMENTS:
            return left
        value = self.v
        self.advance(_TERM)
        right = self.entailment()
        try:
            if op == "AIMPL":
                t = entail([left], [right], "and")
            elif op == "NIMPL":
                n = count_value(value[:-2])
                if isinstance(n, str):
                    raise Unparsed
                t = entail([left], [right], "num", n)
            else:
                t = entail([left], [right], "or")
        except ValueError:
            raise Unparsed from None
        self.built.append(t)
        return t

    def disjunction(self) -> Term:
        """``A or B or ...``, else a conjunction."""
        first = self.conjunction()
        if self.t != "OR":
            return first
        items = [first]
        while self.t == "OR":
            self.advance(_TERM)
            items.append(self.conjunction())
        try:
            t = or_(items)
        except ValueError:  # {{}} or {{}}
            raise Unparsed from None
        self.built.append(t)
        return t

    def conjunction(self) -> Term:
        """``A and B and ...``, else a unary wff."""
        first = self.unary()
        if self.t != "AND":
            return first
        items = [first]
        while self.t == "AND":
            self.advance(_TERM)
            items.append(self.unary())
        try:
            t = and_(items)
        except ValueError:
            raise Unparsed from None
        self.built.append(t)
        return t

    def unary(self) -> Term:
        """``~A``, else a primary wff."""
        if self.t != "TILDE":
            return self.primary()
        self.advance(_TERM)
        t = neg(self.unary())
        self.built.append(t)
        return t

    def primary(self) -> Term:
        """A name, variable, number, string, application, set, connective or quantifier."""
        typ = self.t
        value = self.v
        if typ == "ID" or typ == "QID" or typ == "DIGITID":  # a name begins with a digit too
            self.advance(_AFTER)
            if self.t == "LPAR":
                return self.application(unquote(value) if typ == "QID" else value)
            if typ == "QID":
                return sym(unquote(value))
            return var(value) if value in self.bound else sym(value)
        if typ == "NUMBER":
            if not math.isfinite(float(value)):
                raise Unparsed
            self.advance(_AFTER)
            return num(value)
        if typ == "STRING":
            self.advance(_AFTER)
            if self.t == "LPAR":  # a string as a function symbol: the symbol of that name
                return self.application(unquote(value))
            return string(unquote(value))
        if typ == "QVAR" or typ == "WFFNAME":
            return self.query_or_wff_name(typ, value)
        if typ == "LPAR":
            self.advance(_TERM)
            t = self.wff()
            self.expect("RPAR", _AFTER)
            return t
        if typ == "LBRACE":
            self.advance(_TERM)
            return tset(self.members())
        if typ in _CONNECTIVES:
            return self.connective(typ)
        if typ == "ANDOR" or typ == "THRESH":
            return self.counted(typ)
        if typ == "ALL":
            return self.forall()
        if typ == "NEXISTS":
            return self.nexists()
        raise Unparsed

    def query_or_wff_name(self, typ: str, value: str) -> Term:
        """``?x``, ``?p(a)`` (a query variable as the function symbol, Mode 1) or ``wffi!``."""
        self.advance(_AFTER)
        if typ == "WFFNAME":  # a wff's name as SNePS 2.8 prints it
            return sym(value[:-1])
        if self.t == "LPAR":
            return self.application(value)
        return var(value)

    def members(self) -> list[Term]:
        """``arg, arg, ... }``, the ``{`` taken."""
        items = [self.arg()]
        while self.t == "COMMA":
            self.advance(_TERM)
            items.append(self.arg())
        self.expect("RBRACE", _AFTER)
        return items

    def application(self, name: str) -> Term:
        """``name(arg, ...)``, its arity checked against the frames defined."""
        self.advance(_TERM)  # the "("
        expected = self.arities.get(name)
        if self.t == "RPAR":
            if expected is not None and expected != 0:
                raise Unparsed
            self.advance(_AFTER)
            t = app0(name)
        else:
            args = [self.arg()]
            while self.t == "COMMA":
                self.advance(_TERM)
                args.append(self.arg())
            self.expect("RPAR", _AFTER)
            args = binder_args(name, args)
            if (expected is not None and expected != len(args)
                    and arity_error(self.arities, name, len(args)) is not None):
                raise Unparsed
            t = app(name, *args)
        self.built.append(t)
        return t

    def body(self) -> list[Term]:
        """``{arg, ...}`` after a connective: its members, as one set."""
        self.expect("LBRACE", _TERM)
        return [tset(self.members())]

    def connective(self, kw: str) -> Term:
        """``and{...}``, ``or{...}``, ``nand``, ``nor``, ``xor`` or ``iff`` of a set."""
        self.advance(_TERM)
        args = self.body()
        n = count(args)
        if n == 0:
            raise Unparsed
        try:
            if kw == "AND":
                t = and_(args)
            elif kw == "OR":
                t = or_(args)
            elif kw == "NAND":
                t = andor_term(0, n - 1, args)
            elif kw == "NOR":
                t = andor_term(0, 0, args)
            elif kw == "XOR":
                t = andor_term(1, 1, args)
            else:  # IFF
                if n < 2:
                    raise Unparsed
                t = thresh(1, n - 1, args)
        except ValueError:
            raise Unparsed from None
        self.built.append(t)
        return t

    def number(self) -> int:
        """A count: a ``NUMBER`` token that is a whole number of at most 18 digits."""
        if self.t != "NUMBER":
            raise Unparsed
        n = count_value(self.v)
        if isinstance(n, str):
            raise Unparsed
        self.advance(_TERM)
        return n

    def counted(self, kw: str) -> Term:  # andor(i, j){...}, thresh(i[, j]){...}
        """``andor(i, j){...}`` or ``thresh(i[, j]){...}``."""
        self.advance(_TERM)
        self.expect("LPAR", _NUMS)
        lo = self.number()
        hi: int | None = None
        if kw == "ANDOR" or self.t == "COMMA":
            self.expect("COMMA", _NUMS)
            hi = self.number()
        self.expect("RPAR", _TERM)
        args = self.body()
        n = count(args)
        if n == 0:
            raise Unparsed
        try:
            if kw == "ANDOR":
                assert hi is not None
                t = andor_term(lo, hi, args)
            else:
                t = thresh(lo, n - 1 if hi is None else hi, args)
        except ValueError:
            raise Unparsed from None
        self.built.append(t)
        return t

    def variables(self) -> list[str]:
        """``(x, y, ...)`` of a quantifier's head, bound from now on."""
        self.expect("LPAR", _NAME)
        names: list[str] = []
        while True:
            if self.t != "ID" or self.v in names:
                raise Unparsed
            names.append(self.v)
            self.advance(_TERM)
            if self.t != "COMMA":
                break
            self.advance(_NAME)
        self.expect("RPAR", _TERM)
        bind(self.bound, names)
        return names

    def forall(self) -> Term:
        """``all(x, ...)(body)``."""
        self.advance(_TERM)
        names = self.variables()
        self.expect("LPAR", _TERM)
        body = self.wff()
        if self.t != "RPAR":
            raise Unparsed
        unbind(self.bound, names)
        self.advance(_AFTER)
        t = forall([var(n) for n in names], body)
        self.built.append(t)
        return t

    def nexnum(self) -> int | None:
        """One count of ``nexists``: a number, or ``_`` (none)."""
        if self.t == "UNDERSCORE":
            self.advance(_TERM)
            return None
        return self.number()

    def nexists(self) -> Term:
        """``nexists(i, j, k)(x, ...)({antecedents}: {consequents})``."""
        self.advance(_TERM)
        self.expect("LPAR", _NUMS)
        nums = [self.nexnum()]
        for _ in range(2):
            self.expect("COMMA", _NUMS)
            nums.append(self.nexnum())
        self.expect("RPAR", _TERM)
        names = self.variables()
        self.expect("LPAR", _TERM)
        first = self.wff()
        self.expect("COLON", _TERM)
        second = self.wff()
        if self.t != "RPAR":
            raise Unparsed
        unbind(self.bound, names)
        self.advance(_AFTER)
        vs: list[Variable] = [var(n) for n in names]
        try:
            t = nexists(nums[0], nums[1], nums[2], vs, [first], [second])
        except ValueError:
            raise Unparsed from None
        self.built.append(t)
        return t
