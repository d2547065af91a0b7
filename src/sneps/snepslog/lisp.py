"""SNePS 2.8's Lisp escapes in a SNePSLOG text, found and read as data (never evaluated).

``^^`` enters a Lisp read-eval-print loop left by ``^^`` or ``end``; ``^ FORM`` evaluates
one Lisp form; ``% FORM`` runs one SNePSUL command. ``sneps`` has no Lisp: it finds each
escape (outside strings, ``|quoted|`` names and comments), reads its forms with a small
s-expression reader, and blanks it out of the text the SNePSLOG grammar sees, leaving a
single ``^`` token (the ``LISPESC`` terminal) at its first character, so that lines and
columns stay where they were. The session then skips it with a warning, and takes from it
only ``(attach-primaction NAME FN ...)``, read as data.

The SNePSLOG commands whose arguments are Lisp or SNePSUL, ``define-path REL PATH``,
``undefine-path REL``, ``show [pTermSet]`` (a drawing) and ``lisp`` (Lisp's listener, up
to ``(snepslog)``), are found the same way at the start of a line (:data:`WORD_ESCAPES`)
and skipped with a warning too: a SNePS 2.8 file that uses them runs on.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

__all__ = ["WORD_ESCAPES", "Escape", "Form", "attach_pairs", "blank_escapes"]

Form = str | list["Form"]
"""A Lisp form as read: an atom (its text, strings with their quotes) or a list."""


@dataclass(slots=True)
class Escape:
    """One Lisp escape.

    ``marker`` is ``^^``, ``^`` or ``%``, or a command of :data:`WORD_ESCAPES`
    (``define-path``...); ``start``/``end`` are offsets in the text;
    ``forms`` the forms read in it.
    """

    marker: str
    start: int
    end: int
    forms: list[Form] = field(default_factory=list)


# what begins a comment, a quoted text or an escape; and, at the start of a line, the
# commands whose arguments are Lisp or SNePSUL (define-path's path, show's network, lisp's
# Lisp loop), which sneps skips as it skips an escape
_SPECIAL = re.compile(
    r'[;"|^%]|(?m:^)[ \t]*(?:define-path|undefine-path|show|lisp)(?=[ \t\r\n]|\Z)'
)
#: The commands found as escapes, and the forms each reads: a number, or None for the rest
#: of its line (``show``'s pTermSet) or "lisp" for the forms up to ``(snepslog)``.
WORD_ESCAPES: dict[str, int | str | None] = {
    "define-path": 2, "undefine-path": 1, "show": None, "lisp": "lisp",
}
_DELIMS = frozenset(" \t\r\n\f()\";'`,")


class _Reader:
    def __init__(self, text: str, pos: int) -> None:
        self.text = text
        self.pos = pos

    def skip(self) -> None:
        t = self.text
        while self.pos < len(t):
            ch = t[self.pos]
            if ch in " \t\r\n\f":
                self.pos += 1
            elif ch == ";":
                nl = t.find("\n", self.pos)
                self.pos = len(t) if nl < 0 else nl + 1
            elif t.startswith("#|", self.pos):
                close = t.find("|#", self.pos + 2)
                self.pos = len(t) if close < 0 else close + 2
            else:
                return

    def form(self) -> Form | None:
        """The next form, or ``None`` at the end of the text."""
        self.skip()
        t = self.text
        if self.pos >= len(t):
            return None
        ch = t[self.pos]
        if ch == "(":
            return self._list()
        if ch == ")":  # a stray closer: an atom of its own
            self.pos += 1
            return ")"
        if ch in "'`,":
            self.pos += 1
            if t.startswith("@", self.pos):
                self.pos += 1
            inner = self.form()
            return ["quote", inner] if inner is not None else "quote"
        if ch == '"' or ch == "|":
            return self._quoted(ch)
        if t.startswith("#\\", self.pos):
            start = self.pos
            self.pos += 3
            while self.pos < len(t) and t[self.pos] not in _DELIMS:
                self.pos += 1
            return t[start:self.pos]
        if t.startswith("#'", self.pos):
            self.pos += 2
            inner = self.form()
            return ["function", inner] if inner is not None else "function"
        return self._symbol()

    def _list(self) -> list[Form]:
        """A list, its ``(`` read (an unclosed one takes the rest of the text)."""
        t = self.text
        self.pos += 1
        items: list[Form] = []
        while True:
            self.skip()
            if self.pos >= len(t):
                return items
            if t[self.pos] == ")":
                self.pos += 1
                return items
            item = self.form()
            if item is None:
                return items
            items.append(item)

    def _symbol(self) -> str:
        t = self.text
        start = self.pos
        while self.pos < len(t) and t[self.pos] not in _DELIMS:
            if t[self.pos] == "|":  # a |quoted| part inside a symbol
                self._quoted("|")
                continue
            self.pos += 1
        return t[start:self.pos]

    def _quoted(self, q: str) -> str:
        t = self.text
        start = self.pos
        self.pos += 1
        while self.pos < len(t) and t[self.pos] != q:
            self.pos += 2 if t[self.pos] == "\\" else 1
        self.pos = min(len(t), self.pos + 1)
        return t[start:self.pos]


def _read_word_escape(text: str, start: int, word: str) -> Escape:
    """A command of :data:`WORD_ESCAPES` at ``start``, with what it reads."""
    reads = WORD_ESCAPES[word]
    r = _Reader(text, start + len(word))
    forms: list[Form] = []
    if reads is None:  # the rest of its line
        nl = text.find("\n", start)
        return Escape(word, start, len(text) if nl < 0 else nl, forms)
    if reads == "lisp":  # SNePS 2.8's Lisp listener, until (snepslog) comes back
        while True:
            f = r.form()
            if f is None:
                break
            if isinstance(f, list) and f and isinstance(f[0], str) and f[0].lower() == "snepslog":
                break
            forms.append(f)
        return Escape(word, start, r.pos, forms)
    for _ in range(int(reads)):
        f = r.form()
        if f is None:
            break
        forms.append(f)
    return Escape(word, start, r.pos, forms)


def _read_escape(text: str, start: int) -> Escape:
    if text.startswith("^^", start):
        r = _Reader(text, start + 2)
        forms: list[Form] = []
        while True:
            f = r.form()
            if f is None or (isinstance(f, str) and f.lower() in ("^^", "end")):
                break
            forms.append(f)
        return Escape("^^", start, r.pos, forms)
    marker = text[start]
    r = _Reader(text, start + 1)
    f = r.form()
    return Escape(marker, start, r.pos, [f] if f is not None else [])


def blank_escapes(text: str) -> tuple[str, dict[int, Escape]]:
    """``text`` with every Lisp escape blanked to one ``^``, and the escapes by their offset.

    Newlines kept.
    """
    out: list[str] = []
    escapes: dict[int, Escape] = {}
    i = 0
    last = 0
    n = len(text)
    while i < n:
        found = _SPECIAL.search(text, i)  # the characters in between are passed over
        if found is None:
            break
        i = found.start()
        ch = text[i]
        if ch == ";":
            nl = text.find("\n", i)
            i = n if nl < 0 else nl + 1
        elif ch == '"' or ch == "|":
            j = i + 1
            while j < n and text[j] != ch:
                j += 2 if text[j] == "\\" else 1
            i = j + 1
        elif ch in "^%" or ch in " \t" or ch.isalpha():
            word = found.group().lstrip(" \t")
            if word in WORD_ESCAPES:
                i = found.end() - len(word)
                esc = _read_word_escape(text, i, word)
            else:
                esc = _read_escape(text, i)
            escapes[i] = esc
            out.append(text[last:i])
            body = text[i + 1:esc.end]
            out.append("^" + "".join(c if c == "\n" else " " for c in body))
            i = last = esc.end
    if not escapes:
        return text, escapes
    out.append(text[last:])
    return "".join(out), escapes


def attach_pairs(forms: list[Form]) -> list[tuple[str, str]]:
    """The ``(act name, function name)`` pairs of the ``attach-primaction`` forms in ``forms``.

    The ``(attach-primaction ...)`` forms are found at any depth and read as data; a pair
    whose act is not a plain symbol (a SNePSUL form) is passed over.
    """
    pairs: list[tuple[str, str]] = []
    stack = list(reversed(forms))
    while stack:
        f = stack.pop()
        if not isinstance(f, list) or not f:
            continue
        head = f[0]
        if isinstance(head, str) and head.lower() == "attach-primaction":
            rest = f[1:]
            for k in range(0, len(rest) - 1, 2):
                node, fn = rest[k], rest[k + 1]
                if isinstance(node, str) and isinstance(fn, str):
                    pairs.append((_symbol(node), _symbol(fn)))
            continue
        stack.extend(reversed(f))
    return pairs


def _symbol(atom: str) -> str:
    if atom.startswith("|") and atom.endswith("|") and len(atom) >= 2:
        return atom[1:-1]
    return atom
