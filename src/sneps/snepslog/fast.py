"""The SNePSLOG parser: a hand-written lexer and recursive descent, with no grammar analysis.

It reads the language of ``snepslog.lark`` and builds exactly the commands and terms its
LALR(1) parser builds (:mod:`sneps.snepslog.lalr`), in the same order, but it costs
nothing to set up and a fraction of lark's time per token. It only knows how to succeed:
at the first thing it does not expect it gives up (:class:`Unparsed`), and the caller
hands the text to the LALR parser, whose words for the problem are the reference (a text
with a problem is parsed twice; a text without one, once).

Two things make it the same parser as lark's and not merely a parser of the same grammar:

- **Tokens by context.** lark's contextual lexer, in each parser state, matches only the
  terminals that state has an action for, in the order of lark's ``BasicLexer`` (priority,
  then longest possible match, then longest pattern): ``perform`` is a keyword at the
  start of a command and a name in ``Foo(perform)``; ``a`` alone on its line is an answer
  to SNeBR at the start of a command and a name elsewhere. Here each position of the
  descent lexes with a set of terminals that contains lark's set for every state that
  position can stand for (after a term, every terminal), in lark's order. When the two
  sets differ, the token found here either is lark's or is one the grammar does not allow
  there, and the descent gives up; so a text read to its end is tokenized as lark does.
- **The same callbacks in the same order.** Terms are built bottom-up, left to right, as
  LALR reductions build them (SNePS 2.8 numbers wffs in that order: ``Command.built``);
  a quantifier's variables are bound from the end of its head to the end of its body;
  the post-lexer's end-of-line tokens (``EOL``, :class:`sneps.snepslog.state.Track`) are
  made at the same places.

Everything a call knows lives in its :class:`_Parse` object: parsing is thread-safe.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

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

from .common import and_, andor_term, count, count_value, line_ends, load_parts, or_, unquote

__all__ = ["Parsed", "Unparsed", "parse_commands", "parse_single"]


class Unparsed(Exception):
    """The fast parser met something it does not expect: the LALR parser says what."""


# ------------------------------------------------------------------ terminals
# The patterns of snepslog.lark (tests/test_snepslog_fast.py checks them against it).

PATTERNS = {
    "LOADFILE": (
        r'(?:load(?:[ \t]|\\[ \t]*\r?\n)+(?:"[^"\n]*"|(?:[^\s"(){},;\\]|\\(?![ \t]*(?:\r?\n|$)))+)'
        r'|demo(?:[ \t]|\\[ \t]*\r?\n)+(?:"[^"\n]*"|(?:[^\s"(){},;\\]|\\(?![ \t]*(?:\r?\n|$)))+)'
        r'(?:(?:[ \t]|\\[ \t]*\r?\n)+(?:bv|av|[tban])(?=[\s.;\\]|$))?)'
    ),
    "ANSWER": r"[acrdACRD](?=[ \t]*(?:;[^\n]*)?(?:\r?\n|$))",
    "ANSWERNUM": r"[0-9]+(?=[ \t]*(?:;[^\n]*)?(?:\r?\n|$))",
    "QLIMIT": r"\?\([ \t]*[0-9]+(?:[ \t]+[0-9]+)?[ \t]*\)",
    "LISTASSERTEDCTX": r"list-asserted-wffs(?=(?:[ \t]|\\[ \t]*\r?\n)+[^\s.;\\])",
    "ACTIVATEBANG": r"activate!",
    "WFFNAME": (
        r"[wW][fF][fF][1-9][0-9]*!(?=\s*(?:[,)}:.!]|\?(?![^\W\d]|\*)|<=>|&=>|v=>|[0-9]+=>|=>"
        r"|(?:and|or)(?![\w*-])\s*[^\s{]))"
    ),
    "DIGITID": r"(?![0-9]+(?:\.[0-9]+)?(?:[eE][-+]?[0-9]+)?(?![\w*-]))[0-9][\w*-]*",
    "NIMPL": r"[0-9]+=>",
    "ID": r"(?:[^\W\d]|\*)[\w*-]*",
    "QID": r"\|[^|\\]*(?:\\.[^|\\]*)*+\|",
    "STRING": r'"[^"\\]*(?:\\.[^"\\]*)*+"',
    "QVAR": r"\?(?:[^\W\d]|\*)[\w*-]*",
    "NUMBER": r"-?[0-9]+(?:\.[0-9]+)?(?:[eE][-+]?[0-9]+)?",
    "CONT": r"\\[ \t]*(?:\r?\n|$)",  # ignored: a blank (in _SKIP)
}

#: The keywords: ``WORD(?![\w*-])`` in the grammar (``ACTIVATE`` also refuses a ``!``).
KEYWORDS = {
    "perform": "PERFORM", "clearkb": "CLEARKB", "clear-infer": "CLEARINFER",
    "set-mode-1": "SETMODE1", "set-mode-2": "SETMODE2", "set-mode-3": "SETMODE3",
    "list-asserted-wffs": "LISTASSERTED", "list-wffs": "LISTWFFS",
    "define-frame": "DEFINEFRAME", "br-mode": "BRMODE", "br-tie-mode": "BRTIEMODE",
    "auto": "BRARG", "manual": "BRARG", "set-order": "SETORDER",
    "set-context": "SETCONTEXT", "set-default-context": "SETDEFAULTCONTEXT",
    "add-to-context": "ADDTOCONTEXT", "remove-from-context": "REMOVEFROMCONTEXT",
    "list-contexts": "LISTCONTEXTS", "describe-context": "DESCRIBECONTEXT",
    "expert": "EXPERT", "normal": "NORMAL", "unlabeled": "UNLABELED",
    "copyright": "COPYRIGHT", "resetnet": "RESETNET", "trace": "TRACE", "untrace": "UNTRACE",
    "describe-terms": "DESCRIBETERMS", "list-terms": "LISTTERMS",
    "beliefs-about": "BELIEFSABOUT", "undefine-frame": "UNDEFINEFRAME", "ask": "ASK",
    "askifnot": "ASKIFNOT", "askwh": "ASKWH", "askwhnot": "ASKWHNOT",
    "activate": "ACTIVATE", "demo": "DEMO", "attach-primaction": "ATTACHPRIMACTION",
    "and": "AND", "or": "OR", "nand": "NAND", "nor": "NOR", "xor": "XOR", "iff": "IFF",
    "andor": "ANDOR", "thresh": "THRESH", "all": "ALL", "nexists": "NEXISTS",
    "_": "UNDERSCORE",
}

_PUNCT = {
    ".": "DOT", "!": "BANG", "(": "LPAR", ")": "RPAR", "{": "LBRACE", "}": "RBRACE",
    ",": "COMMA", ":": "COLON", "~": "TILDE", "^": "LISPESC",
}
_ARROWS = {"<": ("<=>", "IFFOP"), "=": ("=>", "IMPL"), "&": ("&=>", "AIMPL")}

_RE = {name: re.compile(p, re.S) if name in ("QID", "STRING") else re.compile(p)
       for name, p in PATTERNS.items()}
_SKIP = re.compile(r"(?:\s+|;[^\n]*|\\[ \t]*(?:\r?\n|$))*")
# where a blank or a comment may begin: ";", "\\" (a continued line) and what \s matches
_BLANK_START = frozenset(
    "\\;\x09\x0a\x0b\x0c\x0d\x1c\x1d\x1e\x1f \x85\xa0\u1680"
    "\u2000\u2001\u2002\u2003\u2004\u2005\u2006\u2007\u2008\u2009\u200a\u2028\u2029\u202f\u205f\u3000"
)
_WORD = _RE["ID"]
_DIGITS = frozenset("0123456789")
_LIMIT_DIGITS = re.compile(r"[0-9]+")

_CONNECTIVES = frozenset({"AND", "OR", "NAND", "NOR", "XOR", "IFF"})
WFF_FIRST = frozenset({
    "ID", "DIGITID", "QID", "NUMBER", "STRING", "QVAR", "WFFNAME", "LPAR", "LBRACE", "TILDE",
    "ANDOR", "THRESH", "ALL", "NEXISTS",
}) | _CONNECTIVES
_COMMAND_WORDS = frozenset({
    "PERFORM", "CLEARKB", "CLEARINFER", "SETMODE1", "SETMODE2", "SETMODE3", "LISTASSERTED",
    "LISTWFFS", "DEFINEFRAME", "BRMODE", "BRTIEMODE", "SETORDER", "SETCONTEXT",
    "SETDEFAULTCONTEXT", "ADDTOCONTEXT", "REMOVEFROMCONTEXT", "LISTCONTEXTS",
    "DESCRIBECONTEXT", "ANSWER", "ANSWERNUM", "LISPESC", "EXPERT", "NORMAL", "UNLABELED",
    "COPYRIGHT", "RESETNET", "TRACE", "UNTRACE", "DESCRIBETERMS", "LISTTERMS", "BELIEFSABOUT",
    "UNDEFINEFRAME", "LISTASSERTEDCTX", "ASK", "ASKIFNOT", "ASKWH", "ASKWHNOT", "ACTIVATE",
    "ACTIVATEBANG", "LOADFILE", "DEMO", "ATTACHPRIMACTION",
})
COMMAND_FIRST = WFF_FIRST | _COMMAND_WORDS
#: The keyword commands whose arguments end with their line (state.LINE_COMMANDS).
LINE_COMMANDS = frozenset({
    "EXPERT", "NORMAL", "UNLABELED", "COPYRIGHT", "RESETNET", "TRACE", "UNTRACE",
    "DESCRIBETERMS", "LISTTERMS", "BELIEFSABOUT", "UNDEFINEFRAME", "LISTASSERTEDCTX",
    "LOADFILE", "DEMO", "SETMODE1", "SETMODE2", "SETMODE3", "ATTACHPRIMACTION", "DEFINEFRAME",
})
_TERMINATORS = {"DOT": "assert", "BANG": "assert-forward", "QMARK": "ask", "QQ": "ask-noinfer"}
_PUNCTS = frozenset({"DOT", "BANG", "QMARK", "QQ", "QLIMIT"})
_ENTAILMENTS = frozenset({"IMPL", "VIMPL", "AIMPL", "NIMPL"})


class _Context:
    """The terminals one position of the descent lexes (punctuation is always lexed)."""

    __slots__ = ("names", "keywords", "id", "loadfile", "answer", "listctx", "actbang",
                 "vimpl", "qid", "digitid", "answernum", "nimpl", "number", "qlimit",
                 "qvar", "qq", "qmark", "string", "wffname", "any_name")

    def __init__(self, names: frozenset[str], any_name: bool = False) -> None:
        self.names = names
        self.keywords = {w: k for w, k in KEYWORDS.items() if k in names}
        self.id = "ID" in names
        self.loadfile = "LOADFILE" in names
        self.answer = "ANSWER" in names
        self.listctx = "LISTASSERTEDCTX" in names
        self.actbang = "ACTIVATEBANG" in names
        self.vimpl = "VIMPL" in names
        self.qid = "QID" in names
        self.digitid = "DIGITID" in names
        self.answernum = "ANSWERNUM" in names
        self.nimpl = "NIMPL" in names
        self.number = "NUMBER" in names
        self.qlimit = "QLIMIT" in names
        self.qvar = "QVAR" in names
        self.qq = "QQ" in names
        self.qmark = "QMARK" in names
        self.string = "STRING" in names
        self.wffname = "WFFNAME" in names
        self.any_name = any_name  # a word is a name, whatever it spells


_ALL_TERMINALS = frozenset(KEYWORDS.values()) | frozenset(PATTERNS) | frozenset(
    {"VIMPL", "QQ", "QMARK", "IFFOP", "IMPL", "AIMPL"}) | frozenset(_PUNCT.values())
_CMD = _Context(COMMAND_FIRST)  # where a command may begin (and a keyword's arguments)
_BR = _Context(COMMAND_FIRST | {"BRARG"})  # after br-mode and br-tie-mode
_TERM = _Context(WFF_FIRST)  # where a term must begin
# after a term: every terminal but the two only a count and br-mode take (lark's states
# after a term have every other one)
_AFTER = _Context(_ALL_TERMINALS - {"BRARG", "UNDERSCORE"})
_NAME = _Context(frozenset({"ID", "QID"}), any_name=True)  # a frame, context or variable
_NUMS = _Context(frozenset({"NUMBER", "UNDERSCORE"}))  # andor, thresh and nexists counts


_Token = tuple[str, str, int, int]  # terminal, text, start, end
_Mark = tuple[int, str, str, int, int, "_Token | None", bool, int, int]


@dataclass(slots=True)
class Parsed:
    """One command as read: what :class:`~sneps.snepslog.parser.Command` is made from."""

    kind: str
    term: Term | None
    start: int  # offsets of its first character and past its last token
    end: int
    name: str | None = None
    slots: tuple[str, ...] = ()
    arg: str | None = None
    built: tuple[Term, ...] = ()


class _Parse:
    """One call's lexer and parser state."""

    __slots__ = ("text", "n", "pos", "t", "v", "s", "e", "pending", "line_mode", "depth",
                 "last_end", "arities", "bound", "built", "out")

    def __init__(self, text: str, arities: dict[str, int] | None) -> None:
        self.text = text
        self.n = len(text)
        self.pos = 0  # where the next token is looked for
        self.t = ""  # the current token: its terminal, text, start and end
        self.v = ""
        self.s = 0
        self.e = 0
        self.pending: _Token | None = None  # a token behind an EOL
        self.line_mode = False  # the post-lexer's state (state.Track)
        self.depth = 0
        self.last_end = 0  # the end of the last token taken
        self.arities: dict[str, int] = dict(arities) if arities else {}
        self.bound: dict[str, int] = {}
        self.built: list[Term] = []
        self.out: list[Parsed] = []

    # -------------------------------------------------------------- lexing

    def advance(self, ctx: _Context) -> None:
        """Take the current token; the next one is lexed in ``ctx``."""
        self.last_end = self.e
        pending = self.pending
        if pending is not None:
            self.pending = None
            self.t, self.v, self.s, self.e = pending
            return
        text = self.text
        pos = self.pos
        if pos < self.n and text[pos] in _BLANK_START:
            pos = _SKIP.match(text, pos).end()  # type: ignore[union-attr]  # matches ""
        if pos >= self.n:
            self.t, self.v, self.s, self.e = "$END", "", pos, pos
            self.pos = pos
            return
        c = text[pos]
        typ = _PUNCT.get(c)
        if typ is not None:
            end = pos + 1
            value = c
        else:
            typ, end = self._lex(ctx, pos)
            value = text[pos:end]
        self.pos = end
        if self.line_mode:
            if self.depth == 0 and line_ends(text, self.e, pos):
                self.pending = (typ, value, pos, end)
                self.line_mode = False
                self.t, self.v, self.s = "EOL", "", self.e  # at the end of the last token
                if typ in LINE_COMMANDS:
                    self.line_mode, self.depth = True, 0
                return
            if self.depth == 0 and typ == "DOT":
                self.line_mode = False
            elif typ == "LPAR" or typ == "LBRACE":
                self.depth += 1
            elif typ == "RPAR" or typ == "RBRACE":
                self.depth = max(0, self.depth - 1)
        if typ in LINE_COMMANDS:
            self.line_mode, self.depth = True, 0
        self.t, self.v, self.s, self.e = typ, value, pos, end

    def _lex(self, ctx: _Context, pos: int) -> tuple[str, int]:
        """The terminal at ``pos`` (not blank) in ``ctx``, and where it ends."""
        text = self.text
        c = text[pos]
        if c in _DIGITS:
            for ok, name in ((ctx.digitid, "DIGITID"), (ctx.answernum, "ANSWERNUM"),
                             (ctx.nimpl, "NIMPL"), (ctx.number, "NUMBER")):
                if ok and (m := _RE[name].match(text, pos)):
                    return name, m.end()
            raise Unparsed
        if c == "?":
            return self._lex_query(ctx, pos)
        if c == '"' or c == "|":
            name = "STRING" if c == '"' else "QID"
            if (ctx.string if c == '"' else ctx.qid) and (m := _RE[name].match(text, pos)):
                return name, m.end()
            raise Unparsed
        if c == "-":
            if ctx.number and (m := _RE["NUMBER"].match(text, pos)):
                return "NUMBER", m.end()
            raise Unparsed
        arrow = _ARROWS.get(c)
        if arrow is not None:
            if text.startswith(arrow[0], pos):
                return arrow[1], pos + len(arrow[0])
            raise Unparsed
        return self._lex_word(ctx, pos)

    def _lex_query(self, ctx: _Context, pos: int) -> tuple[str, int]:
        """``?(i j)``, ``?x``, ``??`` or ``?``, in lark's order."""
        text = self.text
        if ctx.qlimit and (m := _RE["QLIMIT"].match(text, pos)):
            return "QLIMIT", m.end()
        if ctx.qvar and (m := _RE["QVAR"].match(text, pos)):
            return "QVAR", m.end()
        if ctx.qq and text.startswith("??", pos):
            return "QQ", pos + 2
        if ctx.qmark:
            return "QMARK", pos + 1
        raise Unparsed

    def _lex_word(self, ctx: _Context, pos: int) -> tuple[str, int]:
        """A word: a keyword of ``ctx`` (by lark's priorities), else a name."""
        text = self.text
        m = _WORD.match(text, pos)
        if m is None:
            raise Unparsed
        end = m.end()
        if ctx.any_name:
            return "ID", end
        word = text[pos:end]
        if ctx.loadfile and (word == "load" or word == "demo") and (
            lm := _RE["LOADFILE"].match(text, pos)
        ):
            return "LOADFILE", lm.end()
        if ctx.answer and end == pos + 1 and word in "acrdACRD" and _RE["ANSWER"].match(
            text, pos
        ):
            return "ANSWER", end
        if ctx.listctx and word == "list-asserted-wffs" and _RE["LISTASSERTEDCTX"].match(
            text, pos
        ):
            return "LISTASSERTEDCTX", end
        if word[0] in "wW" and ctx.wffname and text.startswith("!", end) and (
            _RE["WFFNAME"].match(text, pos)
        ):
            return "WFFNAME", end + 1
        if word == "activate" and text.startswith("!", end):
            if ctx.actbang:
                return "ACTIVATEBANG", end + 1
        else:
            kw = ctx.keywords.get(word)
            if kw is not None:
                return kw, end
        if ctx.vimpl and word == "v" and text.startswith("=>", end):
            return "VIMPL", end + 2
        if ctx.id:
            return "ID", end
        raise Unparsed

    def mark(self) -> _Mark:
        """The lexer's state, to come back to (:meth:`reset`)."""
        return (self.pos, self.t, self.v, self.s, self.e, self.pending, self.line_mode,
                self.depth, self.last_end)

    def reset(self, mark: _Mark) -> None:
        """Back to the lexer's state ``mark``."""
        (self.pos, self.t, self.v, self.s, self.e, self.pending, self.line_mode,
         self.depth, self.last_end) = mark

    def expect(self, typ: str, ctx: _Context) -> None:
        """Take a token of terminal ``typ``; the next is lexed in ``ctx``."""
        if self.t != typ:
            raise Unparsed
        self.advance(ctx)

    def name(self) -> str:
        """An ``ID`` or ``QID`` token's name (the token is not taken)."""
        if self.t == "ID":
            return self.v
        if self.t == "QID":
            return unquote(self.v)
        raise Unparsed

    # -------------------------------------------------------------- commands

    def command(self) -> None:
        t = self.t
        start = self.s
        if t in WFF_FIRST:
            term = self.wff()
            t = self.t
            kind = _TERMINATORS.get(t)
            if kind is not None:
                self.advance(_CMD)
                self.emit(kind, term, start)
            elif t == "QLIMIT":
                limits = tuple(_LIMIT_DIGITS.findall(self.v))
                for n in limits:
                    if isinstance(count_value(n), str):
                        raise Unparsed
                self.advance(_CMD)
                self.emit("ask", term, start, slots=limits)
            else:
                raise Unparsed
            return
        handler = _HANDLERS.get(t)
        if handler is None:
            raise Unparsed
        handler(self, start)

    def emit(self, kind: str, term: Term | None, start: int, name: str | None = None,
             slots: tuple[str, ...] = (), arg: str | None = None) -> None:
        """The command just read, from ``start`` to the end of its last token."""
        self.out.append(
            Parsed(kind, term, start, self.last_end, name, slots, arg, tuple(self.built))
        )
        self.built.clear()

    def dot(self) -> None:
        """An optional full stop."""
        if self.t == "DOT":
            self.advance(_CMD)

    def cend(self) -> None:
        """An optional end of a line command: a full stop or the end of its line."""
        if self.t == "DOT" or self.t == "EOL":
            self.advance(_CMD)

    def wff_or_none(self) -> Term | None:
        return self.wff() if self.t in WFF_FIRST else None

    def c_wff_command(self, start: int, kind: str) -> None:
        self.advance(_TERM)
        term = self.wff()
        self.dot()
        self.emit(kind, term, start)

    def c_perform(self, start: int) -> None:
        self.c_wff_command(start, "perform")

    def c_activate(self, start: int) -> None:
        self.c_wff_command(start, "activate")

    def c_activate_forward(self, start: int) -> None:
        self.advance(_TERM)
        term = self.wff()
        if self.t in _PUNCTS:
            self.advance(_CMD)
        self.emit("activate!", term, start)

    def c_plain(self, start: int) -> None:  # clearkb, clear-infer, list-wffs...
        kind = _PLAIN[self.t]
        self.advance(_CMD)
        self.dot()
        self.emit(kind, None, start)

    def c_set_mode(self, start: int) -> None:
        mode = self.v
        self.advance(_CMD)
        if mode == "set-mode-3" and self.t == "ID":
            flag = self.v.lower()
            if flag not in ("t", "nil"):
                raise Unparsed
            self.advance(_CMD)
            self.cend()
            self.emit("set-mode", None, start, name="set-mode-3", arg=flag)
            return
        self.cend()
        self.emit("set-mode", None, start, name=mode)

    def c_define_frame(self, start: int) -> None:
        self.advance(_NAME)
        name = self.name()
        self.advance(_TERM)
        self.expect("LPAR", _NAME)
        slots: list[str] = []
        while self.t == "ID":
            slots.append(self.v)
            self.advance(_NAME)
        if self.t != "RPAR" or not slots:
            raise Unparsed
        self.advance(_CMD)
        gloss = None
        if self.t == "STRING":
            gloss = unquote(self.v)
            self.advance(_CMD)
        self.cend()
        self.arities[name] = len(slots) - 1
        self.emit("define-frame", None, start, name=name, slots=tuple(slots), arg=gloss)

    def c_br_mode(self, start: int) -> None:
        kind = "br-mode" if self.t == "BRMODE" else "br-tie-mode"
        self.advance(_BR)
        word = None
        if self.t == "BRARG":
            word = self.v
            self.advance(_CMD)
        self.dot()
        self.emit(kind, None, start, name=word)

    def c_named(self, start: int) -> None:  # set-order, set-default-context
        kind = _NAMED[self.t]
        self.advance(_NAME)
        name = self.name()
        self.advance(_CMD)
        self.dot()
        self.emit(kind, None, start, name=name)

    def c_set_context(self, start: int) -> None:
        self.advance(_NAME)
        name = self.name()
        self.advance(_CMD)
        term = None
        if self.t == "LBRACE":
            mark = self.mark()
            self.advance(_TERM)
            if self.t == "RBRACE":
                self.advance(_CMD)
            else:
                self.reset(mark)
                term = self.wff()
        else:
            term = self.wff_or_none()
        self.dot()
        self.emit("set-context", term, start, name=name)

    def c_context_wff(self, start: int) -> None:  # add-to-context, remove-from-context
        kind = "add-to-context" if self.t == "ADDTOCONTEXT" else "remove-from-context"
        self.advance(_NAME)
        name = self.name()
        self.advance(_TERM)
        term = self.wff()
        self.dot()
        self.emit(kind, term, start, name=name)

    def c_describe_context(self, start: int) -> None:
        self.advance(_CMD)
        name = None
        if self.t == "ID" or self.t == "QID":
            name = self.name()
            self.advance(_CMD)
        self.dot()
        self.emit("describe-context", None, start, name=name)

    def c_reply(self, start: int) -> None:
        word = self.v
        self.advance(_CMD)
        self.emit("reply", None, start, name=word)

    def c_lisp(self, start: int) -> None:
        self.advance(_CMD)
        self.emit("lisp", None, start)

    def c_simple(self, start: int) -> None:  # expert, normal, unlabeled...
        kind = self.v
        self.advance(_CMD)
        self.cend()
        self.emit(kind, None, start)

    def c_trace(self, start: int) -> None:
        kind = self.v
        self.advance(_CMD)
        words: list[str] = []
        while self.t == "ID" or self.t == "QID":
            words.append(self.name())
            self.advance(_CMD)
        self.cend()
        self.emit(kind, None, start, slots=tuple(words))

    def c_term_listing(self, start: int) -> None:
        kind = self.v
        self.advance(_CMD)
        term = self.arg() if self.t in WFF_FIRST else None
        self.cend()
        self.emit(kind, term, start)

    def c_undefine_frame(self, start: int) -> None:
        self.advance(_NAME)
        name = self.name()
        self.advance(_CMD)
        self.cend()
        self.arities.pop(name, None)
        self.emit("undefine-frame", None, start, name=name)

    def c_list_asserted_in(self, start: int) -> None:
        self.advance(_NAME)
        name = self.name()
        self.advance(_CMD)
        self.cend()
        self.emit("list-asserted-wffs", None, start, name=name)

    def c_ask(self, start: int) -> None:
        kind = "ask-pos" if self.t == "ASK" else self.v
        self.advance(_TERM)
        term = self.wff()
        limits: tuple[str, ...] = ()
        if self.t in _PUNCTS:
            if self.t == "QLIMIT":
                limits = tuple(_LIMIT_DIGITS.findall(self.v))
            self.advance(_CMD)
        self.emit(kind, term, start, slots=limits)

    def c_load(self, start: int) -> None:
        kw, path, quoted, pause = load_parts(self.v)
        if not quoted and path.endswith(".") and len(path) > 1:
            path = path[:-1]  # `load file.` : the command's own full stop
        if not path:
            raise Unparsed
        self.advance(_CMD)
        self.cend()
        self.emit(kw, None, start, name=pause, arg=path)

    def c_demo(self, start: int) -> None:
        self.advance(_CMD)
        self.cend()
        self.emit("demo", None, start)

    def c_attach_primaction(self, start: int) -> None:
        self.advance(_NAME)
        names = [self.name()]
        self.advance(_CMD)
        while self.t == "ID" or self.t == "QID":
            names.append(self.name())
            self.advance(_CMD)
        if len(names) % 2:
            raise Unparsed
        self.cend()
        self.emit("attach-primaction", None, start, slots=tuple(names))

    # -------------------------------------------------------------- terms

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
        if self.t != "TILDE":
            return self.primary()
        self.advance(_TERM)
        t = neg(self.unary())
        self.built.append(t)
        return t

    def primary(self) -> Term:
        typ = self.t
        value = self.v
        if typ == "ID" or typ == "QID":
            self.advance(_AFTER)
            if self.t == "LPAR":
                return self.application(unquote(value) if typ == "QID" else value)
            if typ == "QID":
                return sym(unquote(value))
            return var(value) if value in self.bound else sym(value)
        if typ == "DIGITID":
            self.advance(_AFTER)
            return var(value) if value in self.bound else sym(value)
        if typ == "NUMBER":
            if not math.isfinite(float(value)):
                raise Unparsed
            self.advance(_AFTER)
            return num(value)
        if typ == "STRING":
            self.advance(_AFTER)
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
            if expected is not None and expected != len(args):
                raise Unparsed
            t = app(name, *args)
        self.built.append(t)
        return t

    def body(self) -> list[Term]:
        """``{arg, ...}`` after a connective: its members, as one set."""
        self.expect("LBRACE", _TERM)
        return [tset(self.members())]

    def connective(self, kw: str) -> Term:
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
        for n in names:
            self.bound[n] = self.bound.get(n, 0) + 1
        return names

    def unbind(self, names: list[str]) -> None:
        for n in names:
            left = self.bound[n] - 1
            if left:
                self.bound[n] = left
            else:
                del self.bound[n]

    def forall(self) -> Term:
        self.advance(_TERM)
        names = self.variables()
        self.expect("LPAR", _TERM)
        body = self.wff()
        if self.t != "RPAR":
            raise Unparsed
        self.unbind(names)
        self.advance(_AFTER)
        t = forall([var(n) for n in names], body)
        self.built.append(t)
        return t

    def nexnum(self) -> int | None:
        if self.t == "UNDERSCORE":
            self.advance(_TERM)
            return None
        return self.number()

    def nexists(self) -> Term:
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
        self.unbind(names)
        self.advance(_AFTER)
        vs: list[Variable] = [var(n) for n in names]
        try:
            t = nexists(nums[0], nums[1], nums[2], vs, [first], [second])
        except ValueError:
            raise Unparsed from None
        self.built.append(t)
        return t


_PLAIN = {"CLEARKB": "clearkb", "CLEARINFER": "clear-infer",
          "LISTASSERTED": "list-asserted-wffs", "LISTWFFS": "list-wffs",
          "LISTCONTEXTS": "list-contexts"}
_NAMED = {"SETORDER": "set-order", "SETDEFAULTCONTEXT": "set-default-context"}
_HANDLERS = {
    "PERFORM": _Parse.c_perform, "ACTIVATE": _Parse.c_activate,
    "ACTIVATEBANG": _Parse.c_activate_forward,
    **dict.fromkeys(_PLAIN, _Parse.c_plain),
    "SETMODE1": _Parse.c_set_mode, "SETMODE2": _Parse.c_set_mode,
    "SETMODE3": _Parse.c_set_mode, "DEFINEFRAME": _Parse.c_define_frame,
    "BRMODE": _Parse.c_br_mode, "BRTIEMODE": _Parse.c_br_mode,
    **dict.fromkeys(_NAMED, _Parse.c_named),
    "SETCONTEXT": _Parse.c_set_context,
    "ADDTOCONTEXT": _Parse.c_context_wff, "REMOVEFROMCONTEXT": _Parse.c_context_wff,
    "DESCRIBECONTEXT": _Parse.c_describe_context,
    "ANSWER": _Parse.c_reply, "ANSWERNUM": _Parse.c_reply, "LISPESC": _Parse.c_lisp,
    **dict.fromkeys(("EXPERT", "NORMAL", "UNLABELED", "COPYRIGHT", "RESETNET"),
                    _Parse.c_simple),
    "TRACE": _Parse.c_trace, "UNTRACE": _Parse.c_trace,
    **dict.fromkeys(("DESCRIBETERMS", "LISTTERMS", "BELIEFSABOUT"), _Parse.c_term_listing),
    "UNDEFINEFRAME": _Parse.c_undefine_frame, "LISTASSERTEDCTX": _Parse.c_list_asserted_in,
    **dict.fromkeys(("ASK", "ASKIFNOT", "ASKWH", "ASKWHNOT"), _Parse.c_ask),
    "LOADFILE": _Parse.c_load, "DEMO": _Parse.c_demo,
    "ATTACHPRIMACTION": _Parse.c_attach_primaction,
}


def parse_commands(
    text: str, arities: dict[str, int] | None = None
) -> tuple[list[Parsed], dict[str, int]]:
    """The commands of ``text`` (Lisp escapes blanked) and the arities after them.

    Raises :class:`Unparsed` at the first thing it does not expect.
    """
    p = _Parse(text, arities)
    try:
        p.advance(_CMD)
        while p.t != "$END":
            p.command()
    except RecursionError:  # nested deeper than Python's stack: lark's parser has none
        raise Unparsed from None
    return p.out, p.arities


def parse_single(text: str, arities: dict[str, int] | None = None) -> Term:
    """One wff or term, with no terminator (``{}`` too); raises :class:`Unparsed`."""
    p = _Parse(text, arities)
    try:
        p.advance(_TERM)
        term = p.arg()
    except RecursionError:
        raise Unparsed from None
    if p.t != "$END":
        raise Unparsed
    return term
