"""The SNePSLOG parser's lexer: lark's terminals, read by context as lark's lexer reads them.

lark's contextual lexer, in each parser state, matches only the terminals that state has an
action for, in the order of lark's ``BasicLexer`` (priority, then longest possible match, then
longest pattern): ``perform`` is a keyword at the start of a command and a name in
``Foo(perform)``; ``a`` alone on its line is an answer to SNeBR at the start of a command and
a name elsewhere. :class:`Lexer` lexes each position of the descent (:mod:`.fast`) with a set
of terminals (a :class:`_Context`) that contains lark's set for every state that position can
stand for, in lark's order, and makes the post-lexer's end-of-line tokens (``EOL``,
:class:`sneps.snepslog.state.Track`) at the same places. Where it cannot be sure, it gives up
(:class:`Unparsed`).
"""

from __future__ import annotations

import re

from .common import FOLDED, KEYWORD_TYPES, keyword_text, line_ends, spelled, unquote

__all__ = ["COMMAND_FIRST", "KEYWORDS", "LINE_COMMANDS", "PATTERNS", "WFF_FIRST", "Lexer",
           "Unparsed", "escaped_symbol"]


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
_LOADFILE_I = re.compile(PATTERNS["LOADFILE"], re.I)
# the words a keyword is spelled with (KEYWORDS, and those _lex_word compares with)
_KEYWORD_WORDS = frozenset(KEYWORDS) | {"load", "demo", "list-asserted-wffs", "activate", "v"}
_FOLDS: dict[str, str] = {}  # a word, and the keyword it spells in capitals (else itself)


def _fold(word: str) -> str:
    """The keyword ``word`` spells in other letters than the grammar's (``PERFORM``), else it."""
    low = word.lower()
    found = low if low != word and low in _KEYWORD_WORDS else word
    if len(_FOLDS) < 100_000:
        _FOLDS[word] = found
    return found


def escaped_symbol(symbols: dict[str, str], value: str) -> tuple[str, str] | None:
    """The name a ``|QID|`` token is where names are read without regard to case, if a name.

    SNePS 2.8's Lisp reader reads an unescaped ``foo`` as ``FOO``: ``|FOO|`` is that very
    symbol, and so is read as the word ``foo`` is (terminal ``ID`` or ``DIGITID``, spelled as
    first written); ``|foo|``, with small letters, is a symbol of its own (None: it stays a
    ``QID``).
    """
    body = value[1:-1]
    if not body or "\\" in body or body != body.upper():
        return None
    if _WORD.fullmatch(body):
        return "ID", spelled(symbols, body)
    if _RE["DIGITID"].fullmatch(body):
        return "DIGITID", spelled(symbols, body)
    return None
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


_READ_OTHERWISE = KEYWORD_TYPES | {"QID"}


def _as_read(symbols: dict[str, str], typ: str, value: str) -> tuple[str, str]:
    """A keyword or ``|QID|`` token as SNePS 2.8's reader reads it (a keyword in any case)."""
    if typ in KEYWORD_TYPES:
        return typ, keyword_text(typ, value)
    if typ == "QID" and (named := escaped_symbol(symbols, value)):
        return named
    return typ, value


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


class Lexer:
    """One call's lexer state: the current token (terminal ``t``, text ``v``, ``s``-``e``)."""

    __slots__ = ("text", "n", "pos", "t", "v", "s", "e", "pending", "line_mode", "depth",
                 "last_end", "symbols")

    def __init__(self, text: str, symbols: dict[str, str] | None = None) -> None:
        self.text = text
        self.symbols = symbols  # names read without regard to case (common.spelled), if given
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
            if self.symbols is not None:
                if typ in FOLDED:
                    value = spelled(self.symbols, value)
                elif typ in _READ_OTHERWISE:
                    typ, value = _as_read(self.symbols, typ, value)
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
        capitals = False  # a keyword written in capitals (SNePS 2.8's reader: PERFORM, ALL)
        if self.symbols is not None:
            folded = _FOLDS.get(word)
            if folded is None:
                folded = _fold(word)
            if folded is not word:
                word, capitals = folded, True
        if ctx.loadfile and (word == "load" or word == "demo") and (
            lm := (_LOADFILE_I if capitals else _RE["LOADFILE"]).match(text, pos)
        ):
            return "LOADFILE", lm.end()
        if not capitals and ctx.answer and end == pos + 1 and word in "acrdACRD" and (
            _RE["ANSWER"].match(text, pos)
        ):
            return "ANSWER", end
        if ctx.listctx and word == "list-asserted-wffs" and _RE["LISTASSERTEDCTX"].match(
            text, pos
        ):
            return "LISTASSERTEDCTX", end
        if not capitals and word[0] in "wW" and ctx.wffname and text.startswith("!", end) and (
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
