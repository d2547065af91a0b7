r"""The transcripts shown in the README and docs/ are what the commands print.

A fenced block is checked when the line before it is ``<!-- checked: COMMAND -->``, or
``<!-- checked -->`` and the block's first line is the command (``$ uxo ...``, continued
with ``\``). The block's lines must
appear in the command's output in order; a line ``...`` stands for any lines; lines are
compared with their whitespace collapsed, so a sentence wrapped in the docs matches its
one line of output. Each check runs the agent once (about a second).
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
PROGRAMS = {"uxo": [sys.executable, "-m", "uxo"], "sneps": [sys.executable, "-m", "sneps"]}
_MARK = re.compile(r"<!-- checked(?:: (.+?))? -->")


def _blocks(path: Path) -> list[tuple[str, int, str, list[str]]]:
    """The checked blocks of a file: (file, line, command, expected lines)."""
    lines = path.read_text(encoding="utf-8").splitlines()
    found = []
    i = 0
    while i < len(lines):
        if lines[i].startswith("```"):
            start, body = i, []
            i += 1
            while i < len(lines) and not lines[i].startswith("```"):
                body.append(lines[i])
                i += 1
            mark = _MARK.fullmatch(lines[start - 1].strip()) if start else None
            command = (mark.group(1) or "") if mark else ""
            if mark and not command and body and body[0].startswith("$ "):
                command = body.pop(0)[2:]
                while command.endswith("\\") and body:
                    command = command[:-1] + " " + body.pop(0).strip()
            if command and command.split()[0] in PROGRAMS:
                found.append((path.relative_to(ROOT).as_posix(), start + 1, command, body))
        i += 1
    return found


CHECKED = [b for path in DOCS for b in _blocks(path)]


def _chunks(expected: list[str]) -> list[str]:
    """The expected text between the ``...`` lines, whitespace collapsed."""
    text = "\n".join(expected)
    return [
        " ".join(part.split()) for part in re.split(r"^\.\.\.$", text, flags=re.M) if part.strip()
    ]


def test_some_transcripts_of_the_docs_are_checked() -> None:
    assert len(CHECKED) >= 2


# Slow: each block runs its command (a whole mission) in a process of its own.
@pytest.mark.slow
@pytest.mark.parametrize(
    "where, line, command, expected", CHECKED, ids=[f"{b[0]}:{b[1]}" for b in CHECKED]
)
def test_a_transcript_in_the_docs_is_what_its_command_prints(
    where: str, line: int, command: str, expected: list[str]
) -> None:
    words = shlex.split(command)
    out = subprocess.run(
        PROGRAMS[words[0]] + words[1:], capture_output=True, text=True, cwd=ROOT, timeout=120
    )
    printed = " ".join(out.stdout.split())
    at = 0
    for chunk in _chunks(expected):
        found = printed.find(chunk, at)
        assert found >= 0, (
            f"{where}:{line}: `{command}` does not print, after what came before:\n{chunk}"
        )
        at = found + len(chunk)
