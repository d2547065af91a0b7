"""SNePS 2.8's transcripts read: chunks a command, wff lines, supports."""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Any

from .terms import canonical_support, canonical_term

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
