"""English for a SNePS agent: commands, knowledge and questions in; reports and answers out.

The layer knows no domain: a :class:`Lexicon` (TOML data) gives the words of one.

- :func:`understand` turns a sentence into a :class:`Perform`, :class:`StopCommand`,
  :class:`Tell`, :class:`Ask` or :class:`NotUnderstood`;
- :class:`Reporter` says what the agent does and comes to believe ("I am going to Z1.",
  "I am in Z4 and the battery is low.");
- :func:`answer` answers an :class:`Ask` from the knowledge base, the on-going acts and
  the executive's :class:`Explanation` of an act.
"""

from sneps.english.answers import HOWS, Explanation, Reasons, answer
from sneps.english.grammar import (
    Ask,
    NotUnderstood,
    Perform,
    StopCommand,
    Tell,
    Understood,
    grammar_text,
    understand,
)
from sneps.english.lexicon import ACT_FORMS, Lexicon, LexiconError, inflect, join_and, sentence
from sneps.english.reporter import Reporter

__all__ = [
    "ACT_FORMS",
    "HOWS",
    "Ask",
    "Explanation",
    "Lexicon",
    "LexiconError",
    "NotUnderstood",
    "Perform",
    "Reasons",
    "Reporter",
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
