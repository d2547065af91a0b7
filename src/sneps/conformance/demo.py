"""SNePS 2.8's demo files cut into commands as SNePS 2.8 reads them."""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

# ----------------------------------------------------------------------------- demo files

#: The SNePSLOG commands of the manual's syntax table that begin with a keyword (each may
#: end at the end of its line, when its brackets are closed).
KEYWORDS = frozenset(
    """
    activate activate! add-to-context ask askifnot askwh askwhnot beliefs-about br-mode
    br-tie-mode clear-infer clearkb copyright define-frame define-path demo describe-context
    describe-terms expert lisp list-asserted-wffs list-contexts list-terms list-wffs load
    normal perform remove-from-context set-context set-default-context set-mode-1 set-mode-2
    set-mode-3 set-order show trace undefine-frame undefine-path unlabeled untrace
    attach-primaction
    """.split()
)

QUESTION_KEYWORDS = frozenset({"ask", "askifnot", "askwh", "askwhnot"})
LISTING_KEYWORDS = frozenset({"list-asserted-wffs", "list-wffs", "list-terms"})
FORWARD_KEYWORDS = frozenset({"activate", "activate!"})

_KEYWORD = re.compile(r"([A-Za-z][\w-]*!?)(?=\s|\.|$)")
_TERMINAL = re.compile(r"(\?\?|\?(?:\s*\(\s*\d+(?:\s+\d+)?\s*\))?|!|\.)")


@dataclass(frozen=True)
class DemoCommand:
    """One command of a demo file, as SNePS 2.8 reads it.

    ``kind`` is ``lisp`` (``^^`` block, ``^`` form, ``%`` SNePSUL), ``keyword`` (``keyword``
    names it), ``wff`` (``punctuation`` is its terminal ``.``, ``!``, ``?``, ``??`` or
    ``?(i j)``) or ``answer`` (a line taken by a question SNePS asked the user).
    """

    line: int
    text: str
    kind: str
    keyword: str = ""
    punctuation: str = ""

    @property
    def category(self) -> str:
        """``question``, ``forward``, ``act``, ``listing`` or ``other``."""
        if self.kind == "wff":
            if self.punctuation.startswith("?"):
                return "question"
            if self.punctuation == "!":
                return "forward"
            return "other"
        if self.kind == "keyword":
            if self.keyword in QUESTION_KEYWORDS:
                return "question"
            if self.keyword in FORWARD_KEYWORDS:
                return "forward"
            if self.keyword == "perform":
                return "act"
            if self.keyword in LISTING_KEYWORDS:
                return "listing"
        return "other"


def _outside(text: str) -> Iterator[tuple[int, str, int]]:
    """Each character of ``text`` outside strings and ``|...|``, its index, the depth after it.

    A backslash escapes the next character inside strings and bars; the depth is that of
    brackets after the character.
    """
    depth = 0
    quote = ""
    escaped = False
    for i, ch in enumerate(text):
        if quote:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == quote:
                quote = ""
            continue
        if ch in "\"|":
            quote = ch
            continue
        if ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        yield i, ch, depth


def _strip_comment(line: str) -> str:
    """The line without its ``;`` comment (a ``;`` in a string or ``|...|`` stays)."""
    for i, ch, _ in _outside(line):
        if ch == ";":
            return line[:i]
    return line


def _depth(text: str) -> int:
    """How many brackets ``text`` leaves open (strings and ``|...|`` skipped)."""
    depths = [depth for _, _, depth in _outside(text)]
    return depths[-1] if depths else 0


def _wff_end(text: str) -> tuple[int, str] | None:
    """Where the first complete wff command of ``text`` ends, and its punctuation.

    At a terminal punctuation mark outside every bracket and string, followed by a space or the end
    of the text.
    """
    skip = 0
    for i, ch, depth in _outside(text):
        if i < skip or depth > 0 or ch not in ".!?":
            continue
        m = _TERMINAL.match(text, i)
        assert m is not None
        end = m.end()
        # `wff1!` inside a term, `1.5`, `v=>`... are followed by no space.
        if end == len(text) or text[end].isspace():
            return end, re.sub(r"\s*([()])\s*", r"\1", " ".join(m.group(1).split()))
        skip = end
    return None


class DemoReader:
    """Reads a demo file command by command or line by line.

    Command by command with :meth:`next_command`; line by line with :meth:`next_answer`, for what a
    question SNePS asked the user takes.
    """

    def __init__(self, text: str) -> None:
        """Read the demo file's ``text`` from its first line."""
        self.lines = text.splitlines()
        self.row = 0  # index of the next line to read
        self.rest = ""  # what is left of the current line after a command ended on it
        self.rest_line = 0

    def _take_line(self) -> tuple[int, str] | None:
        if self.rest.strip():
            line, text = self.rest_line, self.rest
            self.rest = ""
            return line, text
        self.rest = ""
        if self.row >= len(self.lines):
            return None
        self.row += 1
        return self.row, self.lines[self.row - 1]

    def next_answer(self) -> DemoCommand | None:
        """The next non-blank, non-comment line, whole."""
        while True:
            got = self._take_line()
            if got is None:
                return None
            line, raw = got
            text = _strip_comment(raw).strip()
            if text:
                return DemoCommand(line, text, "answer")

    def next_command(self) -> DemoCommand | None:
        """The next command, or ``None`` at the end of the file."""
        while True:
            got = self._take_line()
            if got is None:
                return None
            first, raw = got
            text = _strip_comment(raw).strip()
            if text:
                break
        if text.startswith("^^"):
            return self._lisp_block(first, text)
        if text.startswith(("^", "%")):
            body = [text]
            while _depth("\n".join(body)) > 0 and (got := self._take_line()) is not None:
                body.append(_strip_comment(got[1]))
            return DemoCommand(first, "\n".join(body).strip(), "lisp", keyword=text[0])
        m = _KEYWORD.match(text)
        if m and m.group(1).lower() in KEYWORDS:
            return self._keyword_command(first, text, m.group(1).lower())
        return self._wff_command(first, text)

    def _lisp_block(self, first: int, text: str) -> DemoCommand:
        """A ``^^`` block, to its closing ``^^`` or ``end`` line."""
        body = [text]
        while (got := self._take_line()) is not None:
            body.append(got[1])
            if got[1].strip() in ("^^", "end"):
                break
        return DemoCommand(first, "\n".join(body), "lisp", keyword="^^")

    def _keyword_command(self, first: int, text: str, keyword: str) -> DemoCommand:
        """A keyword command: it goes on while its brackets are open.

        It also goes on when its line ends with a backslash.
        """
        body = [text]
        while (_depth("\n".join(body)) > 0 or body[-1].endswith("\\")) and (
            got := self._take_line()
        ) is not None:
            body.append(_strip_comment(got[1]).strip())
        whole = "\n".join(b.removesuffix("\\") for b in body).strip()
        punct = ""
        if keyword in QUESTION_KEYWORDS | FORWARD_KEYWORDS:
            end = _wff_end(whole)
            punct = end[1] if end else ""
        return DemoCommand(first, whole, "keyword", keyword=keyword, punctuation=punct)

    def _wff_command(self, first: int, text: str) -> DemoCommand:
        """A wff command: it goes on until a terminal punctuation mark outside brackets."""
        body_text = text
        last = first
        while True:
            end = _wff_end(body_text)
            if end is not None:
                pos, punct = end
                after = body_text[pos:]
                if after.strip():
                    self.rest, self.rest_line = after, last
                return DemoCommand(first, body_text[:pos].strip(), "wff", punctuation=punct)
            got = self._take_line()
            if got is None:  # the file ends in the middle of a command
                return DemoCommand(first, body_text.strip(), "wff")
            last = got[0]
            body_text += "\n" + _strip_comment(got[1])


def split_demo(text: str, prompts: Sequence[int] = ()) -> list[DemoCommand]:
    """The commands of a demo file, and how many questions SNePS asked during each.

    ``prompts[k]`` is how many questions SNePS asked the user during the k-th command (each takes
    the next line of the file as its answer, and those lines come in the list as ``answer``
    commands).
    """
    reader = DemoReader(text)
    out: list[DemoCommand] = []
    k = 0
    while (c := reader.next_command()) is not None:
        out.append(c)
        for _ in range(prompts[k] if k < len(prompts) else 0):
            a = reader.next_answer()
            if a is not None:
                out.append(a)
        k += 1
    return out
