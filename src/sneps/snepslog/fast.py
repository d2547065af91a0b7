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

The lexer is :mod:`sneps.snepslog.lexer`, the descent of a wff :mod:`sneps.snepslog.wffs`;
this module reads the commands. Everything a call knows lives in its :class:`_Parse` object:
parsing is thread-safe.
"""

from __future__ import annotations

from dataclasses import dataclass

from sneps.terms import (
    Term,
)

from .common import count_value, load_parts, set_mode_frames, unquote
from .lexer import (
    _BR,
    _CMD,
    _LIMIT_DIGITS,
    _NAME,
    _PUNCTS,
    _TERM,
    _TERMINATORS,
    WFF_FIRST,
    Unparsed,
)
from .wffs import WffReader

__all__ = ["Parsed", "Unparsed", "parse_commands", "parse_single"]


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


class _Parse(WffReader):
    """One call's lexer and parser state: the commands read."""

    __slots__ = ("out",)

    def __init__(
        self, text: str, arities: dict[str, int] | None, symbols: dict[str, str] | None = None
    ) -> None:
        super().__init__(text, arities, symbols)
        self.out: list[Parsed] = []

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
        set_mode_frames(self.arities, mode)  # what follows is read in the new mode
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
            slots.append(self.text[self.s:self.e])  # as written (commands.define_frame)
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
    text: str, arities: dict[str, int] | None = None, symbols: dict[str, str] | None = None
) -> tuple[list[Parsed], dict[str, int]]:
    """The commands of ``text`` (Lisp escapes blanked) and the arities after them.

    ``symbols``, if given, makes names case-insensitive (:func:`~.common.spelled`) and is
    added to. Raises :class:`Unparsed` at the first thing it does not expect.
    """
    p = _Parse(text, arities, symbols)
    try:
        p.advance(_CMD)
        while p.t != "$END":
            p.command()
    except RecursionError:  # nested deeper than Python's stack: lark's parser has none
        raise Unparsed from None
    return p.out, p.arities


def parse_single(
    text: str, arities: dict[str, int] | None = None, symbols: dict[str, str] | None = None
) -> Term:
    """One wff or term, with no terminator (``{}`` too); raises :class:`Unparsed`."""
    p = _Parse(text, arities, symbols)
    try:
        p.advance(_TERM)
        term = p.arg()
    except RecursionError:
        raise Unparsed from None
    if p.t != "$END":
        raise Unparsed
    return term
