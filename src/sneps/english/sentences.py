"""Splitting a line a user typed into its sentences ("Where are you? What are you doing?")."""

from __future__ import annotations

import re

__all__ = ["sentences"]

# A sentence ends at ".", "?" or "!" followed by a space and the next sentence's first
# letter or digit ("Wait 10.5 seconds." is one sentence; so is "Z1.5"), or a quote.
_END = re.compile(r"(?<=[.?!])\s+(?=[\"'\u201c(]?[A-Za-z0-9])")


def sentences(text: str) -> list[str]:
    """Return the sentences of ``text``, each with its own punctuation.

    One sentence (or none, for a blank line) when there is only one.
    """
    parts = [p.strip() for p in _END.split(text.strip())]
    return [p for p in parts if p]
