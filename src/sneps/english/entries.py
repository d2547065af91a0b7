"""The lexicon's entries: how one act, state, individual or role is said and heard."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import NamedTuple

from sneps.english.forms import inflect, negative_of, past_of, question_of, shift_person, subject_of
from sneps.english.templates import Slot, Template
from sneps.terms import App, Term, Variable, app

__all__ = ["ActEntry", "Answer", "Entry", "Individual", "Phrase", "Question", "QuestionForm",
           "Role", "StateEntry", "Word"]


def _bind(pattern: Term, t: Term, s: dict[Variable, Term]) -> bool:
    if isinstance(pattern, Variable):
        bound = s.get(pattern)
        if bound is None:
            s[pattern] = t
            return True
        return bound is t
    if isinstance(pattern, App):
        if (not isinstance(t, App) or t.functor != pattern.functor
                or len(t.args) != len(pattern.args)):
            return False
        return all(_bind(p, a, s) for p, a in zip(pattern.args, t.args, strict=True))
    return pattern is t


def _fill(t: Term, s: Mapping[Variable, Term]) -> Term:
    if isinstance(t, Variable):
        return s.get(t, t)
    if isinstance(t, App):
        return app(t.functor, *(_fill(a, s) for a in t.args))
    return t


@dataclass(frozen=True)
class Entry:
    """An entry's term: its pattern, the variables that are its slots, and their kinds."""

    label: str
    pattern: Term
    slots: tuple[Variable, ...]
    kinds: tuple[str, ...]

    def match(self, t: Term) -> tuple[Term, ...] | None:
        """Return the arguments of ``t`` in slot order, when ``t`` is an instance of the pattern."""
        s: dict[Variable, Term] = {}
        if not _bind(self.pattern, t, s):
            return None
        return tuple(s[v] for v in self.slots)

    def build(self, args: Sequence[Term]) -> Term:
        """Return the term with ``args`` in its slots."""
        return _fill(self.pattern, dict(zip(self.slots, args, strict=True)))

    def build_some(self, args: Mapping[int, Term]) -> Term:
        """Return the term with ``args`` (by slot index) in some of its slots, the others open."""
        return _fill(self.pattern, {self.slots[i]: a for i, a in args.items()})


def _unique(found: Sequence[Template]) -> list[Template]:
    out: list[Template] = []
    for t in found:
        if t not in out:
            out.append(t)
    return out


@dataclass(frozen=True)
class ActEntry(Entry):
    """How an act is said: ``verb`` (a lemma), the rest of the phrase, and its commands."""

    verb: str = ""
    rest: Template = ()
    past_rest: Template = ()
    report: bool = True
    commands: tuple[Template, ...] = ()

    def phrase(self, form: str) -> Template:
        """Return the act's phrase in ``form`` with its slots: ("going", "to", Slot(0))."""
        rest = self.past_rest if form == "past" else self.rest
        return (inflect(self.verb, form),) + rest

    def heard_phrases(self, form: str) -> list[Template]:
        """Return the phrases a user may say for the act in ``form`` ("base": the commands)."""
        verb = inflect(self.verb, form)
        found: list[Template] = [(verb,) + shift_person(self.rest)]
        if self.past_rest != self.rest:
            found.append((verb,) + shift_person(self.past_rest))
        if form == "base":
            found.extend(self.commands)
        return _unique(found)

    def commands_in(self, form: str) -> list[Template]:
        """Return the commands in another form, by their first word (a verb).

        "moving to {0}" for "move to {0}", "taking cover" for "take cover".
        """
        return _unique([(inflect(c[0].lower(), form),) + c[1:]
                        for c in self.commands if c and isinstance(c[0], str)])


@dataclass(frozen=True)
class StateEntry(Entry):
    """How a state is said (``say``), heard, asked, negated and said in the past."""

    say: Template = ()
    hear: tuple[Template, ...] = ()
    questions: tuple[Template, ...] = ()
    negative: Template | None = None
    past: Template | None = None
    unique: bool = False
    excludes: tuple[str, ...] = ()
    report: bool = True

    def statements(self) -> list[Template]:
        """Return what the user says for the state: the person-shifted ``say`` and ``hear``."""
        return _unique([shift_person(t) for t in (self.say, *self.hear)])

    def question_forms(self) -> list[Template]:
        """Return the yes-no questions that ask whether the state holds."""
        out: list[Template] = list(self.questions)
        for s in self.statements():
            q = question_of(s)
            if q is not None and q not in out:
                out.append(q)
        return out

    def negated(self) -> Template | None:
        """Return the agent's words for the state not holding."""
        return self.negative if self.negative is not None else negative_of(self.say)

    def in_past(self) -> Template | None:
        """Return the agent's words for the state having held ("the battery was low")."""
        return self.past if self.past is not None else past_of(self.say)

    def subjects(self) -> list[tuple[str, ...]]:
        """Return the subjects the user names the state by ("the battery", "your battery")."""
        out: list[tuple[str, ...]] = []
        for s in self.statements():
            subject = subject_of(s)
            if subject is not None and subject not in out:
                out.append(subject)
        return out


@dataclass(frozen=True)
class Individual:
    """An individual's words: what the agent says for it and what the user says."""

    term: Term
    kind: str
    say: str
    hear: tuple[tuple[str, ...], ...]
    #: the prepositions it takes instead of a template's ("in" -> "at": "I am at the dock")
    prepositions: tuple[tuple[str, str], ...] = ()


class Role(NamedTuple):
    """A role of ``[roles]``: the kind of the name that plays it, and the phrases for it."""

    kind: str
    hear: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class Phrase:
    """A phrase the user says for an argument of some kind, and the term it means.

    A role's phrase has its ``role``; in a grammar built apart from the run's names
    (:class:`sneps.english.rules.BuiltGrammar`), its term and a name's are the run's to say.
    """

    kind: str
    words: tuple[str, ...]
    term: Term
    role: str | None = None


class Answer(StrEnum):
    """What answers a question of the lexicon's ``[questions]``."""

    STATE = "state"  #: the instances of a state that hold: "I am in Z1."
    ACT = "act"      #: the instances of an act on-going, with what each is done for
    NAME = "name"    #: what a name of the run is: the role it plays ("Z3 is the field.")
    NAMES = "names"  #: the names of the run, with their roles
    COUNT = "count"  #: how many instances of a state are believed: "How many zones are cleared?"
    READING = "reading"  #: a reading of the body, never a belief: "What is the battery level?"


@dataclass(frozen=True)
class Word:
    """A placeholder of a question form.

    ``{verb}`` (the -ing verbs of the act that answers it) or ``{names}`` (the names' kind
    in the plural, "zones").
    """

    name: str


QuestionForm = tuple[str | Slot | Word, ...]
"""A question as the user says it: words, slots of the state (or of the name) asked about,
and placeholders."""


@dataclass(frozen=True)
class Question:
    """A question of the lexicon: the user's words for it and what answers it.

    ``target`` is the state or act label (for ``Answer.STATE``, ``Answer.ACT`` and
    ``Answer.COUNT``), or the name of the body's reading (``Answer.READING``);
    ``replies`` the sentences said when there is nothing to say otherwise (``none``,
    ``busy``, ``unknown``), with ``{0}``.. for the arguments asked about.
    """

    name: str
    answer: Answer
    target: str | None
    ask: tuple[QuestionForm, ...]
    embedded: tuple[QuestionForm, ...]
    replies: Mapping[str, str]
