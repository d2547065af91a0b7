"""How far ``sneps`` answers SNePS 2.8's own SNePSLOG demonstrations as SNePS 2.8 does.

``python -m sneps.conformance [DIR] [-v]`` reads ``DIR/demos/NAME.snlog`` and, beside it,
``DIR/transcripts/NAME.out`` (what SNePS 2.8 printed running the demo, prompt by prompt),
runs each demo through a :class:`~sneps.session.Session`, and compares, command by command:

- **questions** (a wff ending in ``?`` or ``??``, and ``ask``, ``askifnot``, ``askwh``,
  ``askwhnot``): the answers as sets of terms, case-insensitively, with the elements of sets
  unordered, ignoring wff numbers and supports (whether those match too is counted apart),
  and what acts print while the question is answered (``ifdo``);
- **act outputs** (``perform``, and any other command during which SNePS 2.8 printed what
  acts say): the printed lines in order (in any order for ``do-all``, ``withall`` and
  ``sniterate``; only their number for ``do-one``, ``withsome`` and ``snif``, which choose);
- **forward inferences** (a wff ending in ``!``, ``activate``): the wffs printed;
- **listings** (``list-asserted-wffs``, ``list-wffs``, ``list-terms``): the wffs listed.

It prints one line a file, ``NAME.snlog: k/n questions agree (...)``, then the total
``N/M questions agree`` and the totals of the other kinds; ``-v`` shows every disagreement
with both sides. A file ``sneps`` cannot parse disagrees on every item. The tool exits 0
whatever the score (it measures), 1 only for a failure of its own; when DIR (by default
``../shared/sneps28``, looked for from the current directory and from the repository) is
absent it says it skipped and exits 0.

The transcripts are read as SNePS 2.8 prints (see :func:`parse_transcript`): a banner, then
one chunk a command, each ending in a ``CPU time : ...`` line. The demo file is cut into
commands as SNePS 2.8 reads them (see :class:`DemoReader`); the k-th command owns the k-th
chunk, and a chunk in which SNePS asked the user something (``=><=``, belief revision) took
as many following lines of the file as answers.
"""

from __future__ import annotations

import argparse
import io
import re
import signal
import sys
from collections import Counter
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, Any, TextIO

if TYPE_CHECKING:
    from .session import Session

__all__ = [
    "Chunk",
    "DemoCommand",
    "DemoReader",
    "Item",
    "Printed",
    "Wff",
    "canonical_term",
    "compare_file",
    "find_dir",
    "main",
    "parse_output_lines",
    "parse_transcript",
    "split_demo",
]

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


def _strip_comment(line: str) -> str:
    """The line without its ``;`` comment (a ``;`` in a string or ``|...|`` stays)."""
    quote = ""
    for i, ch in enumerate(line):
        if quote:
            if ch == "\\":
                continue
            if ch == quote:
                quote = ""
        elif ch in "\"|":
            quote = ch
        elif ch == ";":
            return line[:i]
    return line


def _depth(text: str) -> int:
    """How many brackets ``text`` leaves open (strings and ``|...|`` skipped)."""
    depth = 0
    quote = ""
    escaped = False
    for ch in text:
        if quote:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == quote:
                quote = ""
        elif ch in "\"|":
            quote = ch
        elif ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
    return depth


def _wff_end(text: str) -> tuple[int, str] | None:
    """Where the first complete wff command of ``text`` ends, and its punctuation.

    At a terminal punctuation mark outside every bracket and string, followed by a space or the end
    of the text.
    """
    depth = 0
    quote = ""
    escaped = False
    i = 0
    while i < len(text):
        ch = text[i]
        if quote:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == quote:
                quote = ""
        elif ch in "\"|":
            quote = ch
        elif ch in "([{":
            depth += 1
        elif ch in ")]}":
            depth -= 1
        elif depth <= 0 and ch in ".!?":
            m = _TERMINAL.match(text, i)
            assert m is not None
            end = m.end()
            # `wff1!` inside a term, `1.5`, `v=>`... are followed by no space.
            if end == len(text) or text[end].isspace():
                return end, re.sub(r"\s*([()])\s*", r"\1", " ".join(m.group(1).split()))
            i = end
            continue
        i += 1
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


# ----------------------------------------------------------------------------- transcripts

_CPU = re.compile(r"^\s*CPU time\s*:")
_PROMPT = re.compile(r"^: ?")
_WFF_LINE = re.compile(
    r"^\s*(?P<name>wff(?P<num>\d+))(?P<bang>!?)\s*:\s*(?P<rest>.*?)\s*$", re.IGNORECASE
)
_SUPPORT = re.compile(r"^(?P<term>.*?)\s*(?P<sup>\{<.*>\})\s*$")
_NOISE = (
    re.compile(r"^\s*WARNING\b"),
    re.compile(r"^\s*\*\*\*.*\*\*\*\s*$"),
    re.compile(r"^\s*-->"),
    re.compile(r"^\s*;"),  # sneps's own trace lines
)
_BRANCH = "=><="


@dataclass(frozen=True)
class Wff:
    """A wff as printed: ``WFF8!:  D(R)  {<DER,{WFF5}>}`` (number and support optional)."""

    term: str
    number: int | None = None
    asserted: bool = False
    support: str = ""

    @property
    def key(self) -> Any:
        """What is compared: the canonical term."""
        return canonical_term(self.term)

    @property
    def exact(self) -> Any:
        """The canonical term with its number, assertion mark and support."""
        return (self.key, self.number, self.asserted, canonical_support(self.support))


@dataclass
class Printed:
    """What was printed for one command: the wffs, and the other lines (what acts say)."""

    wffs: list[Wff] = field(default_factory=list)
    lines: list[str] = field(default_factory=list)
    contradiction: bool = False

    def show(self) -> str:
        """The chunk in one line, for a report: its wffs (with support) and what it says."""
        parts = [w.term + (f"  {w.support}" if w.support else "") for w in self.wffs]
        parts += [f"says {line!r}" for line in self.lines]
        return "; ".join(parts) if parts else "(nothing)"


@dataclass
class Chunk:
    """The output of one command in a transcript."""

    text: str
    prompts: int  # how many times SNePS asked the user (each takes a line of the file)


def parse_wff_line(line: str) -> Wff | None:
    """``WFF3!:  P(A)  {<HYP,{WFF3}>}`` as a :class:`Wff`; ``None`` if it is no wff line."""
    m = _WFF_LINE.match(line)
    if m is None:
        return None
    rest = m.group("rest")
    support = ""
    s = _SUPPORT.match(rest)
    if s is not None:
        rest, support = s.group("term"), s.group("sup")
    return Wff(rest.strip(), int(m.group("num")), m.group("bang") == "!", support)


def parse_transcript(text: str) -> list[Chunk]:
    """The chunks of a SNePS 2.8 transcript, one a command, in order.

    The banner (up to the first line beginning with the ``:`` prompt) is dropped; chunks
    end at ``CPU time : ...`` lines (what follows the last is the end of the session); a
    transcript without them is cut at the prompts instead. The prompt that begins a chunk
    is removed from it; the warnings SNePS prints before a prompt are kept (they are noise
    that :func:`parse_output_lines` drops).
    """
    lines = text.splitlines()
    start = next((i for i, ln in enumerate(lines) if _PROMPT.match(ln)), len(lines))
    body = lines[start:]
    pieces: list[list[str]] = []
    if any(_CPU.match(ln) for ln in body):
        cur: list[str] = []
        for ln in body:
            if _CPU.match(ln):
                pieces.append(cur)
                cur = []
            else:
                cur.append(ln)
    else:
        for ln in body:
            if _PROMPT.match(ln):
                pieces.append([])
            if pieces:
                pieces[-1].append(ln)
        if pieces and not "".join(pieces[-1]).strip(": \n"):
            pieces.pop()  # the last prompt, waiting for input that never came
    chunks = []
    for piece in pieces:
        out = list(piece)
        for i, ln in enumerate(out):
            if _PROMPT.match(ln):
                out[i] = _PROMPT.sub("", ln, count=1)
                break
        whole = "\n".join(out)
        chunks.append(Chunk(whole, whole.count(_BRANCH)))
    return chunks


def parse_output_lines(text: str) -> Printed:
    """The wffs and the other printed lines of a chunk.

    Blank lines, warnings, Lisp echoes and trace lines are dropped; a chunk reporting a
    contradiction keeps only its wffs outside SNeBR's dialogue.
    """
    p = Printed()
    if "contradiction was detected" in text.lower():
        p.contradiction = True
    for line in text.splitlines():
        if not line.strip() or any(n.match(line) for n in _NOISE):
            continue
        w = parse_wff_line(line)
        if w is not None:
            p.wffs.append(w)
        elif not p.contradiction:
            p.lines.append(" ".join(line.split()))
    if p.contradiction:
        # Only what follows the last question to the user is the command's own output.
        tail = text.rsplit(_BRANCH, 1)[-1] if _BRANCH in text else ""
        p.wffs = [w for line in tail.splitlines() if (w := parse_wff_line(line)) is not None]
    return p


# ----------------------------------------------------------------------------- terms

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


# ----------------------------------------------------------------------------- comparing

_CHOOSES = re.compile(r"\b(do-one|withsome|snif)\b", re.IGNORECASE)
_ANY_ORDER = re.compile(r"\b(do-all|withall|sniterate)\b", re.IGNORECASE)


@dataclass
class Item:
    """One thing compared: a command, what SNePS 2.8 printed for it, what ``sneps`` printed.

    The command is one of a category.
    """

    command: DemoCommand
    category: str
    expected: Printed
    actual: Printed
    agree: bool = False
    exact: bool = False  # wff numbers and supports agree too
    note: str = ""


def _same_lines(cmd: DemoCommand, want: list[str], got: list[str]) -> bool:
    a = [x.casefold() for x in want]
    b = [x.casefold() for x in got]
    if _CHOOSES.search(cmd.text):
        return len(a) == len(b)
    if _ANY_ORDER.search(cmd.text):
        return Counter(a) == Counter(b)
    return a == b


def _judge(item: Item) -> None:
    want, got = item.expected, item.actual
    if item.category == "act":
        item.agree = _same_lines(item.command, want.lines, got.lines)
        item.exact = item.agree
        if not item.agree and len(want.lines) == len(got.lines):
            item.note = "as many lines: perhaps a choice SNePS 2.8 made arbitrarily (a plan)"
        return
    same_terms = {w.key for w in want.wffs} == {w.key for w in got.wffs}
    item.agree = same_terms and _same_lines(item.command, want.lines, got.lines)
    item.exact = item.agree and (
        {w.exact for w in want.wffs} == {w.exact for w in got.wffs}
    )


class _Timeout(Exception):
    pass


def _on_alarm(signum: int, frame: FrameType | None) -> None:
    raise _Timeout()


def run_sneps(
    path: Path, text: str, seconds: float = 60.0, commands: Sequence[DemoCommand] | None = None,
    unparsed: dict[int, str] | None = None,
) -> tuple[dict[int, Printed], str]:
    """Run a demo through a :class:`~sneps.session.Session`.

    What it printed for the command beginning on each line, and the error that stopped it (``""`` if
    none).

    With ``commands`` (the lenient measure), each command is parsed and run alone, and one
    that ``sneps`` cannot parse is passed over (its line and error go in ``unparsed``).
    """
    from .cli import printer
    from .errors import SnepsError
    from .session import Record, Session

    printed: dict[int, Printed] = {}

    def emit(r: Record) -> None:
        if r.type in ("trace", "decision", "warning") or r.line is None:
            return
        out, err = io.StringIO(), io.StringIO()
        printer(False, out=out, err=err)(r)
        _collect(printed.setdefault(r.line, Printed()), out.getvalue(),
                 r.type in ("answer", "listing"))

    session = Session(emit)
    use_alarm = hasattr(signal, "setitimer") and _main_thread()
    old: Any = None
    if use_alarm:
        old = signal.signal(signal.SIGALRM, _on_alarm)
        signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        if commands is None:
            try:
                parsed = session.parse(text, str(path))
            except SnepsError as exc:
                return {}, exc.located(str(path)).format().splitlines()[0]
            session.run(parsed, str(path))
        else:
            _run_one_by_one(session, path, commands, unparsed)
    except _Timeout:
        return printed, f"stopped after {seconds:g} s"
    except RecursionError:
        return printed, "too deeply nested for Python's stack"
    except Exception as exc:
        return printed, f"internal error: {type(exc).__name__}: {exc}"
    finally:
        if use_alarm:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old)
    return printed, ""


def _collect(p: Printed, text: str, is_terms: bool) -> None:
    """Sort what ``sneps`` printed for one command into wffs, plain lines and contradictions."""
    for line in text.splitlines():
        if not line.strip() or any(n.match(line) for n in _NOISE):
            continue
        w = parse_wff_line(line)
        if w is not None:
            p.wffs.append(w)
        elif is_terms:
            p.wffs.append(Wff(line.strip()))
        elif "contradiction" in line.lower():
            p.contradiction = True
        else:
            p.lines.append(" ".join(line.split()))


def _run_one_by_one(session: Session, path: Path, commands: Sequence[DemoCommand],
                    unparsed: dict[int, str] | None) -> None:
    """The lenient measure: each command parsed and run alone.

    One that does not parse is passed over (its line and error go in ``unparsed``).
    """
    from .errors import SnepsError

    for c in commands:
        try:
            one = session.parse("\n" * (c.line - 1) + c.text + "\n", str(path))
        except SnepsError as exc:
            if unparsed is not None:
                unparsed[c.line] = exc.message
            continue
        session.run(one, str(path))


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()


@dataclass
class FileResult:
    """The items of one demo, and what went wrong running or aligning it."""

    name: str
    items: list[Item]
    error: str = ""
    alignment: str = ""

    def count(self, category: str) -> tuple[int, int]:
        mine = [i for i in self.items if i.category == category]
        return sum(i.agree for i in mine), len(mine)


def items_of(demo_text: str, transcript_text: str) -> tuple[list[Item], str]:
    """The items to compare of a demo and its transcript (with nothing yet from ``sneps``).

    Also a note if the two do not line up one command a chunk.
    """
    items, note, _ = _items(demo_text, transcript_text)
    return items, note


def _items(demo_text: str, transcript_text: str) -> tuple[list[Item], str, list[DemoCommand]]:
    chunks = parse_transcript(transcript_text)
    commands = split_demo(demo_text, [c.prompts for c in chunks])
    own = [c for c in commands if c.kind != "answer"]
    note = ""
    if len(own) != len(chunks):
        note = f"{len(own)} commands but {len(chunks)} transcript chunks: compared in order"
    items: list[Item] = []
    for cmd, chunk in zip(own, chunks, strict=False):
        printed = parse_output_lines(chunk.text)
        category = cmd.category
        if (
            category == "other"
            and cmd.kind == "wff"
            and printed.lines
            and not printed.contradiction
        ):
            category = "act"  # an assertion during which acts printed (a whendo fired)
        if category == "other":
            continue
        items.append(Item(cmd, category, printed, Printed()))
    return items, note, own


def compare_file(
    demo: Path, transcript: Path, seconds: float = 60.0, lenient: bool = False
) -> FileResult:
    """Run one demo and compare it with its transcript.

    ``lenient``: the commands ``sneps`` cannot parse are passed over instead of failing the whole
    file.
    """
    demo_text = demo.read_text(encoding="utf-8", errors="replace")
    transcript_text = transcript.read_text(encoding="utf-8", errors="replace")
    items, note, commands = _items(demo_text, transcript_text)
    unparsed: dict[int, str] = {}
    printed, error = run_sneps(
        demo, demo_text, seconds, commands if lenient else None, unparsed
    )
    for item in items:
        if error and not printed:
            item.actual = Printed()
            item.note = error
            continue
        item.actual = printed.get(item.command.line, Printed())
        _judge(item)
        if item.command.line in unparsed:
            item.note = "sneps could not parse it: " + unparsed[item.command.line]
    if lenient and unparsed:
        first = min(unparsed)
        error = f"{len(unparsed)} commands not parsed, the first at line {first}: {unparsed[first]}"
    return FileResult(demo.name, items, error, note)


# ----------------------------------------------------------------------------- the command

CATEGORIES = (
    ("question", "questions"),
    ("act", "act outputs"),
    ("forward", "forward inferences"),
    ("listing", "listings"),
)


def find_dir(start: Sequence[Path] = ()) -> Path | None:
    """``shared/sneps28`` beside the current directory or the repository, or above them."""
    here = Path(__file__).resolve()
    roots = [*start, Path.cwd(), here.parents[2] if len(here.parents) > 2 else here.parent]
    for root in roots:
        for d in (root, *root.resolve().parents):
            cand = d / "shared" / "sneps28"
            if (cand / "demos").is_dir():
                return cand
            if d.name == "shared" and (d / "sneps28" / "demos").is_dir():
                return d / "sneps28"
    return None


def pairs(folder: Path) -> Iterator[tuple[Path, Path]]:
    """Each ``demos/NAME.snlog`` with a ``transcripts/NAME.out``, by name."""
    for demo in sorted((folder / "demos").glob("*.snlog")):
        out = folder / "transcripts" / (demo.stem + ".out")
        if out.is_file():
            yield demo, out


def report(results: list[FileResult], verbose: bool, out: TextIO) -> None:
    """Print the score: a line a file, then the totals."""
    totals = {cat: [0, 0] for cat, _ in CATEGORIES}
    exact = 0
    for r in results:
        counts = {cat: r.count(cat) for cat, _ in CATEGORIES}
        for cat, (k, n) in counts.items():
            totals[cat][0] += k
            totals[cat][1] += n
        exact += sum(i.exact for i in r.items if i.category == "question")
        k, n = counts["question"]
        others = ", ".join(
            f"{name} {counts[cat][0]}/{counts[cat][1]}" for cat, name in CATEGORIES[1:]
        )
        out.write(f"{r.name}: {k}/{n} questions agree ({others})\n")
        if r.error:
            out.write(f"  sneps: {r.error}\n")
        if r.alignment:
            out.write(f"  note: {r.alignment}\n")
        if verbose:
            for item in r.items:
                if item.agree:
                    continue
                first = item.command.text.splitlines()[0]
                more = " ..." if "\n" in item.command.text else ""
                out.write(f"  line {item.command.line} ({item.category}): {first}{more}\n")
                out.write(f"    SNePS 2.8: {item.expected.show()}\n")
                out.write(f"    sneps:     {item.actual.show()}\n")
                if item.note:
                    out.write(f"    ({item.note})\n")
    k, n = totals["question"]
    out.write(f"{k}/{n} questions agree\n")
    out.write(f"{exact}/{n} questions agree with wff numbers and supports too\n")
    for cat, name in CATEGORIES[1:]:
        k, n = totals[cat]
        out.write(f"{k}/{n} {name} agree\n")


def main(argv: Sequence[str] | None = None, out: TextIO | None = None) -> int:
    """``python -m sneps.conformance [DIR] [-v]``."""
    o = out if out is not None else sys.stdout
    ap = argparse.ArgumentParser(
        prog="python -m sneps.conformance",
        description="Run SNePS 2.8's SNePSLOG demos through sneps and compare the answers "
        "with SNePS 2.8's transcripts.",
    )
    ap.add_argument("dir", nargs="?", help="the folder with demos/ and transcripts/ "
                    "(default: ../shared/sneps28, found from here or the repository)")
    ap.add_argument("-v", "--verbose", action="store_true", help="show each disagreement")
    ap.add_argument("--lenient", action="store_true",
                    help="pass over the commands sneps cannot parse instead of failing the "
                    "whole file (measures the reasoning apart from the syntax)")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds allowed a demo")
    ns = ap.parse_args(argv)
    try:
        folder = Path(ns.dir) if ns.dir else find_dir()
        if folder is None or not (folder / "demos").is_dir():
            where = ns.dir or "../shared/sneps28"
            o.write(f"skipped: no SNePS 2.8 demos at {where}\n")
            return 0
        results = [compare_file(d, t, ns.timeout, ns.lenient) for d, t in pairs(folder)]
        report(results, ns.verbose, o)
        o.flush()
        return 0
    except BrokenPipeError:
        return 0
    except Exception as exc:
        sys.stderr.write(f"sneps.conformance: internal error: {type(exc).__name__}: {exc}\n")
        return 1


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
