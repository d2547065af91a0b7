"""The sentence skeleton as lark compiles it, shipped with the package as plain data.

lark takes a tenth of a second to read and compile ``english.lark``, in the first run after
an install or wherever the user's cache cannot be used. What it compiles to (its terminals,
its rules, the rules it makes of its EBNF, its ignored terminals) is shipped instead, in
``_skeleton_data.py``: literals only (tuples, strings, numbers, booleans), written by
``python -m sneps.english.make_skeleton``, with the digest of the text it was made from and
lark's version. It is used only when both are this text's and this lark's: stale, it is
left alone and the skeleton compiled as before (and a test says to write it again). Nothing
is unpickled: the data become lark's objects here, field by field.
"""

from __future__ import annotations

import hashlib
from typing import Any

from lark.grammar import NonTerminal, Rule, RuleOptions, Terminal
from lark.lexer import Pattern, PatternRE, PatternStr, TerminalDef

__all__ = ["RuleData", "SymbolData", "TerminalData", "decode_rule", "decode_terminal",
           "digest", "encode_rule", "encode_terminal", "module_text", "shipped"]

#: A terminal: its name, "str" or "re", the pattern, its flags, its raw text, its priority.
TerminalData = tuple[str, str, str, tuple[str, ...], str | None, int]
#: A symbol of a rule: its name and "N" (a rule), "T" (a word kept) or "F" (filtered out).
SymbolData = tuple[str, str]
#: A rule: its origin, its parts, its order, its alias, then its options: keep_all_tokens,
#: expand1, priority, template_source, empty_indices.
RuleData = tuple[str, tuple[SymbolData, ...], int, str | None, bool, bool, int | None,
                 str | None, tuple[bool, ...]]

_PATTERNS: dict[str, type[Pattern]] = {"str": PatternStr, "re": PatternRE}


# What lark says each of its objects is made of (its ``__serialize_fields__``): all shipped.
_FIELDS: dict[type, tuple[str, ...]] = {
    Rule: ("origin", "expansion", "order", "alias", "options"),
    RuleOptions: ("keep_all_tokens", "expand1", "priority", "template_source", "empty_indices"),
    TerminalDef: ("name", "pattern", "priority"),
    Terminal: ("name", "filter_out"),
    NonTerminal: ("name",),
}


def digest(text: str) -> str:
    """The digest the data name the skeleton's text by."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _checked(value: Any, kinds: tuple[type, ...], what: str) -> Any:
    """``value`` if of one of ``kinds`` (a str subclass, such as lark's Token, as a str)."""
    if isinstance(value, str) and str in kinds:
        return str(value)
    if type(value) not in kinds:
        names = " or ".join(k.__name__ for k in kinds)
        raise ValueError(f"cannot ship {what} {value!r}: not {names}")
    return value


def encode_terminal(t: TerminalDef) -> TerminalData:
    """A terminal as data; a ValueError for one of a kind not known here."""
    p = t.pattern
    kind = next((k for k, c in _PATTERNS.items() if type(p) is c), None)
    if kind is None:
        raise ValueError(f"cannot ship the terminal {t.name}: its pattern is a {type(p)}")
    flags = tuple(sorted(_checked(f, (str,), "a flag") for f in p.flags))
    return (_checked(t.name, (str,), "a name"), kind, _checked(p.value, (str,), "a pattern"),
            flags, _checked(p.raw, (str, type(None)), "a raw pattern"),
            _checked(t.priority, (int,), "a priority"))


def decode_terminal(d: TerminalData) -> TerminalDef:
    """The terminal of :func:`encode_terminal`'s data."""
    name, kind, value, flags, raw, priority = d
    return TerminalDef(name, _PATTERNS[kind](value, frozenset(flags), raw), priority)


def _symbol(s: Any) -> SymbolData:
    if type(s) is NonTerminal:
        return (_checked(s.name, (str,), "a name"), "N")
    if type(s) is Terminal:
        return (_checked(s.name, (str,), "a name"), "F" if s.filter_out else "T")
    raise ValueError(f"cannot ship the symbol {s!r}")


def encode_rule(r: Rule) -> RuleData:
    """A rule as data; a ValueError for one with a part or option not known here."""
    o = r.options
    for kind, known in _FIELDS.items():
        if tuple(getattr(kind, "__serialize_fields__", ())) != known:  # pragma: no cover
            raise ValueError(f"cannot ship a {kind.__name__} of this lark: not as known here")
    return (_symbol(r.origin)[0], tuple(_symbol(s) for s in r.expansion),
            _checked(r.order, (int,), "an order"), _checked(r.alias, (str, type(None)), "an alias"),
            _checked(o.keep_all_tokens, (bool,), "keep_all_tokens"),
            _checked(o.expand1, (bool,), "expand1"),
            _checked(o.priority, (int, type(None)), "a priority"),
            _checked(o.template_source, (str, type(None)), "a template"),
            tuple(_checked(i, (bool,), "an empty index") for i in o.empty_indices))


def decode_rule(d: RuleData, symbols: dict[SymbolData, Any] | None = None) -> Rule:
    """The rule of :func:`encode_rule`'s data (``symbols``: the symbols made so far, shared)."""
    origin, parts, order, alias, keep_all_tokens, expand1, priority, template, empty = d
    made = {} if symbols is None else symbols
    expansion: list[Any] = []
    for part in parts:
        s = made.get(part)
        if s is None:
            name, kind = part
            s = made[part] = NonTerminal(name) if kind == "N" else Terminal(name, kind == "F")
        expansion.append(s)
    head = made.get((origin, "N"))
    if head is None:
        head = made[(origin, "N")] = NonTerminal(origin)
    options = RuleOptions(keep_all_tokens, expand1, priority, template, empty)
    return Rule(head, expansion, order, alias, options)


def module_text(text: str, lark_version: str, terminals: list[TerminalDef], rules: list[Rule],
                helpers: list[Rule], ignore: list[str]) -> str:
    """The source of ``_skeleton_data``: the compiled skeleton ``text``, as literals."""

    def rows(name: str, kind: str, items: list[Any]) -> str:
        body = "".join(f"    {item!r},\n" for item in items)
        return f"{name}: tuple[{kind}, ...] = (\n{body})\n"

    return (
        '"""The sentence skeleton (``english.lark``) as lark compiles it: plain data.\n\n'
        "Written by ``python -m sneps.english.make_skeleton``; do not edit. Read by\n"
        ":mod:`sneps.english.skeleton`, which uses it only for the text of digest ``SHA256``\n"
        'compiled by lark ``LARK``.\n"""\n'
        "# ruff: noqa: E501\n\n"
        "from __future__ import annotations\n\n"
        "from typing import TYPE_CHECKING\n\n"
        "if TYPE_CHECKING:\n"
        "    from sneps.english.skeleton import RuleData, TerminalData\n\n"
        f"SHA256 = {digest(text)!r}\n"
        f"LARK = {lark_version!r}\n"
        f"IGNORE: tuple[str, ...] = {tuple(_checked(i, (str,), 'a name') for i in ignore)!r}\n"
        + rows("TERMINALS", "TerminalData", [encode_terminal(t) for t in terminals])
        + rows("RULES", "RuleData", [encode_rule(r) for r in rules])
        + rows("HELPERS", "RuleData", [encode_rule(r) for r in helpers])
    )


def shipped(text: str) -> tuple[list[TerminalDef], list[Rule], list[Rule], list[str]] | None:
    """The shipped skeleton if made from ``text`` by this lark; else None (stale, or gone).

    It is its terminals, its rules, its EBNF helpers and its ignored terminals.
    """
    import lark

    try:
        from sneps.english import _skeleton_data as data
    except ImportError:  # pragma: no cover - removed
        return None
    if lark.__version__ != data.LARK or digest(text) != data.SHA256:
        return None
    symbols: dict[SymbolData, Any] = {}
    return ([decode_terminal(t) for t in data.TERMINALS],
            [decode_rule(r, symbols) for r in data.RULES],
            [decode_rule(r, symbols) for r in data.HELPERS], list(data.IGNORE))
