"""Human messages, at the right place, for what lark finds wrong in a SNePSLOG text."""

from __future__ import annotations

import re
from collections.abc import Iterable
from typing import Any

from lark import Token
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken
from lark.parsers.lalr_analysis import Shift

from sneps.errors import SnepslogSyntaxError

from .builder import State
from .common import brief as _brief

__all__ = ["translate"]

# How the expected terminals are named in messages: as they are written.
_SPELLING = {
    "DOT": ".", "BANG": "!", "QQ": "??", "QMARK": "?", "RPAR": ")", "LPAR": "(",
    "LBRACE": "{", "RBRACE": "}", "COMMA": ",", "COLON": ":", "TILDE": "~",
    "PERFORM": "perform", "CLEARKB": "clearkb", "CLEARINFER": "clear-infer",
    "SETMODE1": "set-mode-1", "SETMODE2": "set-mode-2", "SETMODE3": "set-mode-3",
    "LISTASSERTED": "list-asserted-wffs", "LISTWFFS": "list-wffs",
    "DEFINEFRAME": "define-frame", "AND": "and", "OR": "or", "NAND": "nand", "NOR": "nor",
    "XOR": "xor", "IFF": "iff", "ANDOR": "andor", "THRESH": "thresh", "ALL": "all",
    "NEXISTS": "nexists", "UNDERSCORE": "_", "IFFOP": "<=>", "IMPL": "=>", "VIMPL": "v=>",
    "AIMPL": "&=>",
}
_DESCRIPTION = {
    "NIMPL": "a numerical entailment like 2=>",
    "ID": "an identifier",
    "QID": "a |quoted| identifier",
    "STRING": "a string",
    "QVAR": "a query variable like ?x",
    "NUMBER": "a number",
    "$END": "end of input",
}
_TERMINATORS = frozenset({"DOT", "BANG", "QMARK", "QQ"})
_CLOSERS = ("COMMA", "RPAR", "RBRACE", "COLON")
_IGNORED = frozenset({"WS", "COMMENT"})
_EMPTY = re.compile(
    r"(?:(?<![\w*-])(?:(and|or|nand|nor|xor|iff)|(andor|thresh)\s*\([^()]*\))\s*)?"
    r"\{\s*\Z"
)



def _spell(name: str) -> str:
    if name in _SPELLING:
        return f"'{_SPELLING[name]}'"
    return _DESCRIPTION.get(name, name)


def _join(names: list[str]) -> str:
    spelled = [_spell(n) for n in names]
    if len(spelled) == 1:
        return spelled[0]
    return ", ".join(spelled[:-1]) + " or " + spelled[-1]


def _shown(tok: Token) -> str:
    if tok.type == "$END":
        return "end of input"
    text = tok.value if len(tok.value) <= 24 else tok.value[:21] + "..."
    return f"'{text}'"


def _acceptable(state: Any, terminals: Iterable[str]) -> set[str] | None:
    """The terminals the parser in ``state`` can go on with.

    They are found by running the LALR table on a copy of its stack (lark's own ``expected``
    set may name terminals that only an LALR state merged with this one accepts).
    """
    try:
        conf = state.parse_conf
        states = conf.states
        end_state = conf.end_state
        stack0: list[Any] = list(state.state_stack)
    except AttributeError:  # pragma: no cover
        return None
    names = [t for t in terminals if t not in _IGNORED] + ["$END"]
    out: set[str] = set()
    for name in names:
        stack = list(stack0)
        for _ in range(10_000):
            entry = states[stack[-1]].get(name)
            if entry is None:
                break
            action, arg = entry
            if action is Shift:
                out.add(name)
                break
            size = len(arg.expansion)
            if size:
                del stack[-size:]
            stack.append(states[stack[-1]][arg.origin.name][1])
            if name == "$END" and stack[-1] == end_state:
                out.add(name)
                break
    return out


def translate(st: State, exc: UnexpectedInput, terminals: Iterable[str]) -> SnepslogSyntaxError:
    """A human message, at the right place, for lark's complaint.

    ``terminals`` names the grammar's terminals.
    """
    if isinstance(exc, UnexpectedCharacters):
        return _unexpected_character(st, exc)
    if isinstance(exc, UnexpectedToken):
        return _unexpected_token(st, exc, terminals)
    return st.error(str(exc), exc.line or 1, exc.column or 1)  # pragma: no cover


def _unexpected_character(st: State, exc: UnexpectedCharacters) -> SnepslogSyntaxError:
    text = st.text
    pos: int = exc.pos_in_stream or 0
    ch = text[pos] if pos < len(text) else ""
    if text.startswith("^^", pos):
        message = ("^^ (a Lisp escape in SNePS 2.8) is not supported: "
                   "primitive acts are attached from Python")
    elif ch == '"':
        message = "unterminated string"
    elif ch == "|":
        message = "unterminated |quoted| identifier"
    else:
        message = f"unexpected character {ch!r}"
    return st.error(message, exc.line, exc.column)


def _unexpected_token(
    st: State, exc: UnexpectedToken, terminals: Iterable[str]
) -> SnepslogSyntaxError:
    tok: Token = exc.token
    expected = _acceptable(exc.state, terminals)
    if expected is None:  # pragma: no cover - lark always gives the parser state
        expected = {e for e in exc.expected if e not in _IGNORED}
    line, column = tok.line or 1, tok.column or 1
    word = _br_argument(st, tok) if expected >= _TERMINATORS else None
    if word is not None:  # br-mode often: the word read as a wff of its own
        command = st.text[:word.start_pos].split()[-1]
        return st.error_at(word, f"{command} takes auto or manual (or nothing), not "
                           f"{_brief(word.value)}")
    word = _lone_word(st, tok) if expected >= _TERMINATORS else None
    if word is not None:  # a word alone on its line: meant as a command, not a wff
        return st.error_at(word, f"{word.value} is not a SNePSLOG command (as a wff, it "
                           "would need ., !, ? or ?? after it)")
    prev = st.last2
    if (expected >= _TERMINATORS and tok.type != "$END" and prev is not None
            and prev is not tok and prev.end_line is not None and (tok.line or 1) > prev.end_line):
        # a wff ends its line, the next begins another: the terminator was forgotten
        return st.error(f"missing terminator (., !, ? or ??) after the wff: the next line "
                        f"begins with {_shown(tok)}", prev.end_line, prev.end_column or 1)
    if tok.type == "$END":
        if getattr(tok, "end_line", None) is not None and st.last1 is not None:
            line, column = tok.end_line or line, tok.end_column or column
        else:
            line, column = 1, 1
    return st.error(_token_message(st.text, tok, expected), line, column)


_BR_COMMAND = re.compile(r"(?:^|\n)[ \t]*br-(?:tie-)?mode[ \t]+\Z")


def _br_argument(st: State, tok: Token) -> Token | None:
    """The word after ``br-mode`` or ``br-tie-mode`` on its line, if ``tok`` comes after it.

    Only ``auto`` and ``manual`` are its arguments: another word begins a wff of its own.
    """
    prev = st.last1 if tok.type == "$END" else st.last2
    if prev is None or prev is tok or prev.type != "ID" or prev.start_pos is None:
        return None
    begin = st.text.rfind("\n", 0, prev.start_pos)
    return prev if _BR_COMMAND.search(st.text, max(begin, 0), prev.start_pos) else None


def _lone_word(st: State, tok: Token) -> Token | None:
    """The word before ``tok`` if it is alone on its line and ``tok`` is on a later line.

    ``list-beliefs`` (a command SNePSLOG does not have) is read as the wff of that name,
    still waiting for its terminator when the next line (or the end) comes.
    """
    prev = st.last1 if tok.type == "$END" else st.last2
    if prev is None or prev is tok or prev.type != "ID" or prev.start_pos is None:
        return None
    start, end = prev.start_pos, prev.end_pos or prev.start_pos
    begin = st.text.rfind("\n", 0, start) + 1
    after = st.text.find("\n", end)
    if st.text[begin:start].strip() or (after < 0 and tok.type != "$END"):
        return None
    rest = st.text[end:after if after >= 0 else len(st.text)]
    if rest.strip() and not rest.lstrip().startswith(";"):
        return None
    if tok.type != "$END" and (tok.start_pos or 0) < after:
        return None
    return prev


_OPEN = {"(": ")", "{": "}"}


def _unclosed(text: str, end: int) -> tuple[int, int, str] | None:
    """The innermost bracket of ``text[:end]`` left open: its line, column and character.

    Strings, ``|names|`` and ``;`` comments are skipped (Lisp escapes are blanked already).
    """
    stack: list[int] = []
    i = 0
    while i < end:
        c = text[i]
        if c in "\"|":
            i += 1
            while i < end and text[i] != c:
                i += 2 if text[i] == "\\" else 1
        elif c == ";":
            nl = text.find("\n", i)
            i = end if nl < 0 else nl
        elif c in _OPEN:
            stack.append(i)
        elif c in ")}" and stack:
            stack.pop()
        i += 1
    if not stack:
        return None
    at = stack[-1]
    line_start = text.rfind("\n", 0, at) + 1
    return text.count("\n", 0, at) + 1, at - line_start + 1, text[at]


def _token_message(text: str, tok: Token, expected: set[str]) -> str:
    """What to say of the unexpected token ``tok`` where ``expected`` could come."""
    found = _shown(tok)
    if tok.type == "LISPESC":  # issue 15: a Lisp escape inside a command
        return ("a Lisp escape (^^, ^ or %) may only begin a command: "
                "primitive acts are attached from Python")
    if expected >= _TERMINATORS:
        if tok.type == "$END":
            return "missing terminator (., !, ? or ??) at end of input"
        return f"unexpected {found}: expected one of: ., !, ?, ?? after the wff"
    if tok.type == "RBRACE" and (empty := _EMPTY.search(text, 0, tok.start_pos or 0)):
        if empty.group(1):
            return f"{empty.group(1)}{{}} needs at least one argument"
        if empty.group(2):
            return f"{empty.group(2)}(...){{}} needs at least one argument"
        return "empty set {} where a wff is expected"
    if "TILDE" in expected:  # a wff may start here
        if "CLEARKB" not in expected:
            what = "a wff"
        elif "DOT" in expected:  # after `perform ACT` or a keyword command
            what = "'.' or the next command"
        else:
            what = "a wff or a command"
        return f"unexpected {found}: expected {what}"
    if closers := [n for n in _CLOSERS if n in expected]:
        extra = ["ID"] if "ID" in expected else []
        message = f"unexpected {found}: expected {_join(extra + closers)}"
        opener = _unclosed(text, tok.start_pos if tok.start_pos is not None else len(text))
        if opener is not None and opener[0] < (tok.line or opener[0]):
            # a bracket left open on an earlier line: say which
            message += f" (to close the {opener[2]!r} of line {opener[0]}, column {opener[1]})"
        return message
    if expected and len(expected) <= 5:
        return f"unexpected {found}: expected {_join(sorted(expected, key=_spell))}"
    return f"unexpected {found}"
