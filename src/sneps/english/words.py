"""Words: splitting a sentence into words, joining phrases, making a sentence.

Separators are whitespace and the punctuation a sentence may carry; hyphens, apostrophes
inside words, digits and underscores stay in words ("drop-off", "Z1", "don't"), and so
does a decimal point ("10.5").
"""

from __future__ import annotations

import re
from collections.abc import Sequence

__all__ = ["join_and", "sentence", "words_of"]

# A full stop between digits is a decimal point ("10.5").
_SPLIT = re.compile(r"(?:[\s,;:!?\"()\[\]{}<>\u201c\u201d\u00ab\u00bb]|(?<!\d)\.|\.(?!\d))+")
_QUOTES = "'`\u2018\u2019"


def words_of(text: str) -> list[str]:
    """Return the words of ``text``, punctuation dropped, case kept."""
    out: list[str] = []
    for raw in _SPLIT.split(text):
        w = raw.strip(_QUOTES).replace("\u2019", "'")
        if w:
            out.append(w)
    return out


def join_and(parts: Sequence[str]) -> str:
    """Join phrases as ``a``, ``a and b``, ``a, b and c``."""
    if len(parts) <= 2:
        return " and ".join(parts)
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def sentence(text: str, end: str = ".") -> str:
    """Return ``text`` with its first letter capitalised and ``end`` appended."""
    text = text.strip()
    if not text:
        return ""
    return text[0].upper() + text[1:] + end
