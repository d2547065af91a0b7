"""Comparing what ``sneps`` printed for each demo command with SNePS 2.8's transcript."""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from .demo import DemoCommand, split_demo
from .running import run_sneps
from .transcript import Printed, parse_output_lines, parse_transcript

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


def _same_line(want: str, got: str) -> bool:
    """Whether ``sneps`` printed the line SNePS 2.8 printed, word for word.

    SNePS 2.8's Lisp reader reads an unescaped symbol in capitals, and its printer prints it
    so (``say("Hello", Bill)`` prints ``Hello BILL``), while ``sneps`` prints a symbol in the
    case the user wrote (issue 15) and a string as written, as SNePS 2.8 does: a word SNePS
    2.8 printed in capitals agrees with the same word in any case, any other word only with
    itself.
    """
    if want == got:
        return True
    a, b = want.split(), got.split()
    return len(a) == len(b) and all(
        x == y or (x.isupper() and x == y.upper()) for x, y in zip(a, b, strict=True)
    )


def _same_bag(want: list[str], got: list[str]) -> bool:
    """The same lines in any order (each of ``want`` matched to one of ``got``)."""
    if len(want) != len(got):
        return False
    left = list(got)
    for w in want:
        i = next((k for k, g in enumerate(left) if _same_line(w, g)), None)
        if i is None:
            return False
        del left[i]
    return True


def _same_lines(cmd: DemoCommand, want: list[str], got: list[str]) -> bool:
    if _CHOOSES.search(cmd.text):
        return len(want) == len(got)
    if _ANY_ORDER.search(cmd.text):
        return _same_bag(want, got)
    return len(want) == len(got) and all(
        _same_line(w, g) for w, g in zip(want, got, strict=True)
    )


def _judge(item: Item) -> None:
    want, got = item.expected, item.actual
    if item.category == "act":
        item.agree = _same_lines(item.command, want.lines, got.lines)
        item.exact = item.agree
        if not item.agree and len(want.lines) == len(got.lines):
            item.note = ("as many lines: perhaps a choice SNePS 2.8 made at random (it performs "
                         "do-one on a defined act's plans, at random by default)")
        return
    same_terms = {w.key for w in want.wffs} == {w.key for w in got.wffs}
    item.agree = same_terms and _same_lines(item.command, want.lines, got.lines)
    item.exact = item.agree and (
        {w.exact for w in want.wffs} == {w.exact for w in got.wffs}
    )


@dataclass
class FileResult:
    """The items of one demo, and what went wrong running or aligning it."""

    name: str
    items: list[Item]
    error: str = ""
    alignment: str = ""

    def count(self, category: str) -> tuple[int, int]:
        """How many items of ``category`` agree, and how many there are."""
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
