"""Asking the English layer a question in a test.

A lexicon, beliefs, acts under way and explanations, and the answer it gives.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import cache
from pathlib import Path
from typing import Any

from sneps.english import Ask, Lexicon, answer, understand
from sneps.inference import Reasoner
from sneps.snepslog import parse_term
from sneps.terms import Term

LEXICON_PATH = Path(__file__).resolve().parents[1] / "src" / "uxo" / "lexicon.toml"
ROLES = {"field": "Z1", "parking": "Z2", "recharge": "Z3", "drop-off": "Z4"}
NAMES = ["Z1", "Z2", "Z3", "Z4"]


@cache
def uxo_lexicon() -> Lexicon:
    """The agent's lexicon with the zones of Appendix A, built once.

    A grammar takes 0.5 s. This is the ``lex`` fixture of ``conftest``.
    """
    return Lexicon.load(LEXICON_PATH).with_names(ROLES, names=NAMES)


def t(text: str) -> Term:
    return parse_term(text)


def reply(
    question: str,
    lex: Lexicon,
    beliefs: Sequence[str] = (),
    ongoing: Sequence[str] = (),
    why: Mapping[str, Any] | None = None,
) -> str:
    """The answer to ``question`` with these beliefs told and these acts under way.

    ``why`` gives the explanations of those acts (act -> what ``Executive.why`` would say).
    """
    reasoner = Reasoner()
    for b in beliefs:
        reasoner.tell(t(b))
    q = understand(question, lex)
    assert isinstance(q, Ask), q
    table = {t(k): v for k, v in (why or {}).items()}
    return answer(q, reasoner=reasoner, ongoing=[t(a) for a in ongoing],
                  explain=lambda act: table.get(act), lexicon=lex)
