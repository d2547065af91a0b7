"""The replies of the lexicon's questions; what is counted and what is read for them.

:func:`reply` fills a question's reply (``none``, ``say``...) with what was asked about.

"How many zones are cleared?" counts the instances of a state that are believed (the
lexicon's ``count = STATE``); "What is the battery level?" asks the body for a reading (the
lexicon's ``reading = NAME``), which is never told to the knowledge base. Each gives the
reply key of its question (``zero``, ``one``, ``say``) and the words its slots are filled
with; :mod:`sneps.english.answers` says them.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence

from sneps.english.entries import Answer, Question, StateEntry
from sneps.english.lexicon import Lexicon
from sneps.english.words import join_and, words_of
from sneps.inference import Reasoner
from sneps.terms import Not, Term, neg

__all__ = ["DEFAULT_REPLIES", "Reading", "counted", "counted_state", "held_clauses", "read_for",
           "reply", "said_number", "subject_states"]

#: A reading of the body (the ``read`` of :func:`sneps.english.answer`): a number or a word.
Reading = int | float | str


_REPLY_SLOT = re.compile(r"\{(\d+|doing|kind|value|list)\}")

#: What a question of the lexicon says when its own replies do not say, by what answers it.
DEFAULT_REPLIES: dict[Answer, dict[str, str]] = {
    Answer.STATE: {"none": "I do not know."},
    Answer.ACT: {"none": "I am not doing that.", "busy": "I am not doing that: I am {doing}."},
    Answer.NAME: {"unknown": "{0} is a {kind}; I know nothing more of it."},
    Answer.NAMES: {"none": "I know no {kind}s."},
    Answer.COUNT: {"zero": "None that I know of.", "one": "One that I know of: {list}.",
                   "say": "{value} that I know of: {list}."},
    Answer.READING: {"none": "I cannot tell.", "say": "{value}.", "one": "", "zero": ""},
}


def reply(q: Question, key: str, lexicon: Lexicon, args: Mapping[int, Term] | None = None,
           doing: str = "", value: str = "", listed: str = "") -> str:
    """The question's reply ``key``, its ``{0}``, ``{doing}``, ``{kind}``, ``{value}``... filled.

    A reply ``one`` or ``zero`` not given is ``say``.
    """
    text = q.replies.get(key) or DEFAULT_REPLIES[q.answer].get(key, "")
    if not text and key in ("one", "zero"):
        text = q.replies.get("say") or DEFAULT_REPLIES[q.answer]["say"]
    kinds: Sequence[str] = ()
    if q.answer is Answer.STATE and q.target is not None:
        state = lexicon.state_named(q.target)
        kinds = state.kinds if state is not None else ()

    def fill(m: re.Match[str]) -> str:
        name = m.group(1)
        if name == "doing":
            return doing
        if name == "value":
            return value
        if name == "list":
            return listed
        if name == "kind":
            return lexicon.names_kind
        t = (args or {}).get(int(name))
        if t is None:
            return m.group(0)
        kind = kinds[int(name)] if int(name) < len(kinds) else lexicon.names_kind
        return lexicon.say_arg(t, kind) or str(t)

    return _REPLY_SLOT.sub(fill, text)


def said_number(value: Reading) -> str:
    """Return a reading as said: 72, 72.5 (never 72.50000001); a word as it is."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return str(value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def _key(n: float) -> str:
    return "zero" if n == 0 else "one" if n == 1 else "say"


def counted(q: Question, reasoner: Reasoner, lexicon: Lexicon) -> tuple[str, str, str]:
    """Return the reply key, the number and the list of the instances of ``q``'s state believed.

    Only what is believed is counted: the agent knows what it has sensed and been told.
    Each instance is said by its arguments ("Z1 and Z3").
    """
    return counted_state(lexicon.state_named(q.target) if q.target else None, reasoner, lexicon)


def counted_state(entry: StateEntry | None, reasoner: Reasoner,
                  lexicon: Lexicon) -> tuple[str, str, str]:
    """Return the reply key, the number and the list of the instances of ``entry`` believed."""
    if entry is None:
        return "zero", "0", ""
    found = [a for a in reasoner.ask(entry.pattern)
             if not isinstance(a, Not) and entry.match(a) is not None]
    said: list[str] = []
    for a in sorted(dict.fromkeys(found), key=str):
        matched = entry.match(a) or ()
        words = [lexicon.say_arg(t, entry.kinds[i]) or str(t) for i, t in enumerate(matched)]
        one = " ".join(words) if words else (lexicon.describe_state(a) or str(a))
        if one not in said:
            said.append(one)
    return _key(len(said)), str(len(said)), join_and(said)


def read_for(q: Question, read: Callable[[str], Reading | None] | None) -> tuple[str, str] | None:
    """Return the reply key and the reading said, for ``q``; None when the body gives none."""
    value = None if read is None or q.target is None else read(q.target)
    if value is None or isinstance(value, bool):
        return None
    key = _key(value) if isinstance(value, (int, float)) else "say"
    return key, said_number(value)


def subject_states(subject: str, lexicon: Lexicon) -> list[Term]:
    """Return the states without arguments said of ``subject`` ("the battery")."""
    words = tuple(w.lower() for w in words_of(subject))
    states: list[StateEntry] = [s for s in lexicon.states
                                if not s.slots and words in s.subjects()]
    return [s.pattern for s in states]


def held_clauses(states: Sequence[Term], reasoner: Reasoner, lexicon: Lexicon) -> list[str]:
    """Return the clauses of those of ``states`` (ground) that hold now, each once.

    When none does, those of the states whose negation holds ("the battery is not full").
    """
    held: list[str] = []
    negated: list[str] = []
    for p in states:
        answers = reasoner.ask(p)
        if p in answers:
            c = lexicon.describe_state(p)
            if c is not None and c not in held:
                held.append(c)
        elif neg(p) in answers:
            c = lexicon.describe_negated_state(p)
            if c is not None and c not in negated:
                negated.append(c)
    return held or negated
