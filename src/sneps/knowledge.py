"""Loading SNePSLOG knowledge into a reasoner: files, texts, and what is taken from them.

:func:`load_knowledge` (also :meth:`sneps.inference.Reasoner.load`) tells a reasoner the
knowledge of a file or a text: ``WFF.`` is told, ``WFF!`` told with forward inference,
``define-frame`` and ``set-mode`` are accepted, anything else (a question, ``perform``) is
passed over with a warning naming its line. The whole text is parsed before any of it is
told, so a text with a syntax error tells nothing.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable, Iterable

from .errors import read_source
from .inference import Reasoner
from .snepslog import Command, parse

__all__ = ["ACCEPTED_KINDS", "KNOWLEDGE_KINDS", "Source", "knowledge_source", "load_knowledge"]

Source = str | os.PathLike[str] | tuple[str, str]
"""Knowledge: a path, SNePSLOG text, or ``(name, text)``."""

KNOWLEDGE_KINDS = frozenset({"assert", "assert-forward"})
"""The commands whose wff is knowledge: told (``WFF.``), or told with forward inference."""
ACCEPTED_KINDS = frozenset({"define-frame", "set-mode"})
"""The commands a knowledge file may hold besides knowledge, taken without a word."""


def knowledge_source(source: Source) -> tuple[str, str]:
    """``(name, text)`` of a knowledge source.

    A path object is read; a string is a path when it is one line ending in ``.snepslog``
    (or naming an existing file), and SNePSLOG text otherwise (named ``<text>``); a pair is
    taken as it is. A file that cannot be read is a located
    :class:`~sneps.errors.SnepsError`.
    """
    if isinstance(source, tuple):
        return source
    if isinstance(source, os.PathLike):
        return os.fspath(source), read_source(source)
    if "\n" not in source and (source.strip().endswith(".snepslog") or os.path.isfile(source)):
        return source, read_source(source)
    return "<text>", source


@functools.lru_cache(maxsize=32)
def parsed(text: str, name: str) -> tuple[Command, ...]:
    """The commands of a knowledge text, parsed once per text (terms are interned)."""
    return tuple(parse(text, file=name))


def load_knowledge(
    reasoner: Reasoner,
    source: Source,
    *,
    on_warning: Callable[[str], None] | None = None,
) -> list[Command]:
    """Tell ``reasoner`` the knowledge of ``source`` (see :func:`knowledge_source`).

    ``WFF.`` is told, ``WFF!`` told with forward inference; ``define-frame`` and
    ``set-mode`` are accepted; any other command (a question, ``perform``) is not knowledge
    and is passed over with a warning naming its line (``on_warning``, default the
    reasoner's). The whole text is parsed first: a text with a syntax error tells nothing
    and raises :class:`~sneps.errors.SnepslogSyntaxError` (``FILE:LINE:COL: error:``).
    Returns the commands parsed.
    """
    name, text = knowledge_source(source)
    commands = list(parsed(text, name))
    tell_commands(reasoner, name, commands, on_warning or reasoner.on_warning)
    return commands


def tell_commands(reasoner: Reasoner, name: str, commands: Iterable[Command],
                   warn: Callable[[str], None]) -> None:
    """Tell ``reasoner`` the knowledge among ``commands`` (of the file ``name``).

    Warn of the others with ``warn``.
    """
    for c in commands:
        if c.term is not None and c.kind in KNOWLEDGE_KINDS:
            reasoner.tell(c.term, forward=c.kind == "assert-forward")
        elif c.kind not in ACCEPTED_KINDS:
            warn(f"{name}:{c.line}: only knowledge is taken from it; ignored: {c.text}")
