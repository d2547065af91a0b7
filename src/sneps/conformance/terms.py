"""Printed SNePSLOG terms in a canonical form, so that two printings compare equal."""

from __future__ import annotations

import re
from typing import Any

_TOKEN = re.compile(
    r"""\s*(?:
        (?P<str>"(?:[^"\\]|\\.)*") | (?P<bar>\|(?:[^|\\]|\\.)*\|)
      | (?P<op><=>|v=>|&=>|\d+=>|=>)
      | (?P<punct>[(){}\[\],:~])
      | (?P<atom>\??[^\s(){}\[\],:~"|]+)
    )""",
    re.VERBOSE,
)
_SETOPS = frozenset({"and", "or", "nand", "nor", "xor", "iff"})


class _TermError(Exception):
    pass


def _tokens(s: str) -> list[str]:
    out: list[str] = []
    pos = 0
    s = s.strip()
    while pos < len(s):
        m = _TOKEN.match(s, pos)
        if m is None or m.end() == pos:
            raise _TermError(s[pos:])
        pos = m.end()
        kind = m.lastgroup
        tok = m.group(kind or 0)
        if kind in ("str", "bar"):
            out.append("'" + tok[1:-1].casefold())
        else:
            out.append(tok.casefold() if kind == "atom" else tok)
    return out


class _TermParser:
    """A lenient reader of printed SNePSLOG terms into canonical, hashable values."""

    def __init__(self, s: str) -> None:
        self.toks = _tokens(s)
        self.i = 0

    def peek(self, k: int = 0) -> str | None:
        j = self.i + k
        return self.toks[j] if j < len(self.toks) else None

    def take(self, want: str | None = None) -> str:
        tok = self.peek()
        if tok is None or (want is not None and tok != want):
            raise _TermError(f"expected {want!r}, found {tok!r}")
        self.i += 1
        return tok

    def whole(self) -> Any:
        t = self.wff()
        if self.peek() is not None:
            raise _TermError("trailing " + str(self.peek()))
        return t

    def wff(self) -> Any:
        left = self.entailment()
        if self.peek() == "<=>":
            self.take()
            right = self.wff()
            return ("iff", frozenset(_flat("iff", [left, right])))
        return left

    def entailment(self) -> Any:
        left = self.disjunction()
        op = self.peek()
        if op is not None and op.endswith("=>") and op != "<=>":
            self.take()
            right = self.entailment()
            ants, cqs = _members(left), _members(right)
            kind = op[:-2] or "v"
            if len(ants) == 1 and kind in ("v", "&", "1"):
                kind = "v"
            return ("=>", kind, ants, cqs)
        return left

    def disjunction(self) -> Any:
        parts = [self.conjunction()]
        while self.peek() == "or":
            self.take()
            parts.append(self.conjunction())
        return parts[0] if len(parts) == 1 else ("or", frozenset(_flat("or", parts)))

    def conjunction(self) -> Any:
        parts = [self.unary()]
        while self.peek() == "and":
            self.take()
            parts.append(self.unary())
        return parts[0] if len(parts) == 1 else ("and", frozenset(_flat("and", parts)))

    def unary(self) -> Any:
        if self.peek() == "~":
            self.take()
            return ("not", self.unary())
        return self.primary()

    def args(self, close: str) -> list[Any]:
        out: list[Any] = []
        if self.peek() == close:
            self.take()
            return out
        while True:
            out.append(self.wff())
            tok = self.take()
            if tok == close:
                return out
            if tok != ",":
                raise _TermError(f"expected , or {close}")

    def primary(self) -> Any:
        tok = self.take()
        if tok == "(":
            t = self.wff()
            self.take(")")
            return t
        if tok == "{":
            return _set(self.args("}"))
        if tok in _SETOPS and self.peek() == "{":
            self.take()
            items = self.args("}")
            if tok == "nor" and len(items) == 1:
                return ("not", items[0])
            if tok in ("and", "or") and len(items) == 1:
                return items[0]
            return (tok, frozenset(_flat(tok, items)))
        if tok in ("andor", "thresh") and self.peek() == "(":
            self.take()
            params = tuple(self.args(")"))
            self.take("{")
            return (tok, params, frozenset(self.args("}")))
        if tok == "all" and self.peek() == "(":
            self.take()
            names = frozenset(self.args(")"))
            self.take("(")
            body = self.wff()
            self.take(")")
            return ("all", names, body)
        if tok == "nexists" and self.peek() == "(":
            self.take()
            params = tuple(self.args(")"))
            self.take("(")
            names = frozenset(self.args(")"))
            opener = self.take()
            if opener not in ("(", "["):
                raise _TermError("nexists body")
            ants = _members(self.wff())
            self.take(":")
            cqs = _members(self.wff())
            self.take(")" if opener == "(" else "]")
            return ("nexists", params, names, ants, cqs)
        if tok in "(){}[],:~" or tok.endswith("=>"):
            raise _TermError(f"unexpected {tok}")
        name = tok.lstrip("'")
        if self.peek() == "(":
            self.take()
            args = tuple(self.args(")"))
            return ("f", name, args)
        return ("a", name)


def _flat(op: str, parts: list[Any]) -> list[Any]:
    out: list[Any] = []
    for p in parts:
        if isinstance(p, tuple) and p and p[0] == op and isinstance(p[1], frozenset):
            out.extend(p[1])
        else:
            out.append(p)
    return out


def _set(items: list[Any]) -> Any:
    return items[0] if len(items) == 1 else ("set", frozenset(items))


def _members(t: Any) -> frozenset[Any]:
    if isinstance(t, tuple) and t and t[0] == "set":
        return frozenset(t[1])
    return frozenset([t])


def canonical_term(s: str) -> Any:
    """A printed SNePSLOG term as a value equal for every printing of the same term.

    Case folded, quotes (``"..."``, ``|...|``) dropped, sets unordered, a set of one the same as its
    element, ``a and b`` the same as ``and{a, b}``, ``a => b`` the same as ``{a} v=> {b}`` and ``{a}
    &=> {b}``, redundant parentheses ignored. What cannot be read is compared as written, spaces and
    case ignored.
    """
    try:
        return _TermParser(s).whole()
    except (_TermError, RecursionError):
        return ("raw", re.sub(r"\s+", "", s).casefold())


def canonical_support(s: str) -> Any:
    """``{<HYP,{WFF1}>,<DER,{WFF2,WFF5}>}`` as a set of (kind, set of wff numbers)."""
    out = set()
    for kind, wffs in re.findall(r"<\s*(\w+)\s*,\s*\{([^}]*)\}\s*>", s):
        names = frozenset(w.strip().casefold() for w in wffs.split(",") if w.strip())
        out.add((kind.casefold(), names))
    return frozenset(out)
