"""English for a SNePS agent: commands, knowledge and questions in; reports and answers out.

The layer knows no domain: a :class:`Lexicon` (TOML data, e.g. ``uxo/lexicon.toml``) gives
the words of one.

- :func:`understand` turns a sentence into a :class:`Perform`, :class:`StopCommand`,
  :class:`ResumeCommand`, :class:`Tell`, :class:`Ask` or :class:`NotUnderstood`;
- :class:`Reporter` says what the agent does and comes to believe ("I am going to Z1.",
  "I am in Z4 and the battery is low.");
- :func:`answer` answers an :class:`Ask` from the knowledge base, the on-going acts and
  the executive's :class:`Explanation` of an act.

The lexicon's format, what the layer derives from it and the decisions it makes are in
``docs/lexicon.md``; each module holds one concern (its table is there too).
"""

from sneps.english.answers import HOWS, Explanation, ReasonKind, Reasons, answer
from sneps.english.forms import inflect
from sneps.english.grammar import grammar_text, understand
from sneps.english.lexicon import Lexicon
from sneps.english.loading import LexiconError, ReportPhase
from sneps.english.reporter import Reporter
from sneps.english.templates import ACT_FORMS, Form
from sneps.english.understood import (
    Ask,
    AskKind,
    NotUnderstood,
    Perform,
    ResumeCommand,
    StopCommand,
    Tell,
    Understood,
)
from sneps.english.words import join_and, sentence

__all__ = [
    "ACT_FORMS",
    "HOWS",
    "Ask",
    "AskKind",
    "Explanation",
    "Form",
    "Lexicon",
    "LexiconError",
    "NotUnderstood",
    "Perform",
    "ReasonKind",
    "Reasons",
    "ReportPhase",
    "Reporter",
    "ResumeCommand",
    "StopCommand",
    "Tell",
    "Understood",
    "answer",
    "grammar_text",
    "inflect",
    "join_and",
    "sentence",
    "understand",
]
