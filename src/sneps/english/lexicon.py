"""The Lexicon: a domain's words, looked up by term and said as English.

A lexicon is data (TOML, see ``docs/lexicon.md``); this module knows no domain. It maps
terms to English: an act to its phrase in each form ("going to Z1", "went to Z1"), a state
to the agent's clause ("I am in Z1"), an act in a phase to its report, priorities to
sentences. Reading the file is :mod:`sneps.english.loading`; the verb forms are
:mod:`sneps.english.forms`; the entries are :mod:`sneps.english.entries`.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

from sneps.english.entries import (
    ActEntry,
    Answer,
    Entry,
    Individual,
    Phrase,
    Question,
    Role,
    StateEntry,
)
from sneps.english.forms import (
    add_forms,
    forms_file,
    inflect,
    negative_of,
    past_of,
    question_of,
    read_forms,
    shift_person,
    subject_of,
)
from sneps.english.loading import (
    DEFAULT_LOGIC,
    DEFAULT_REPORTS,
    LexiconError,
    default_questions,
    read_tables,
)
from sneps.english.templates import (
    ACT_FORMS,
    ACT_KIND,
    NUMBER_KIND,
    ROLE_KIND,
    Form,
    Slot,
    Template,
)
from sneps.english.words import join_and, sentence, words_of
from sneps.terms import App, Constant, Term, app, sym

if TYPE_CHECKING:
    from sneps.english.grammar import _Parser

__all__ = [
    "ACT_FORMS",
    "ACT_KIND",
    "ROLE_KIND",
    "ActEntry",
    "Answer",
    "Form",
    "Individual",
    "Lexicon",
    "LexiconError",
    "Phrase",
    "Question",
    "Role",
    "Slot",
    "StateEntry",
    "Template",
    "inflect",
    "join_and",
    "negative_of",
    "past_of",
    "question_of",
    "sentence",
    "shift_person",
    "subject_of",
    "words_of",
]

_Entry = Entry  # the name it had before entries.py

_E = TypeVar("_E", bound=Entry)

_REPORT_SLOT = re.compile(r"\{(progressive|gerund|past|base)\}")


class Lexicon:
    """A domain's words, looked up by term.

    Build one with :meth:`load` (a TOML file), :meth:`loads` or :meth:`from_dict`; add the
    names of a run with :meth:`with_names`, which returns a new lexicon (each lexicon
    builds its parser once, on first use).
    """

    def __init__(
        self,
        *,
        acts: Sequence[ActEntry] = (),
        states: Sequence[StateEntry] = (),
        individuals: Sequence[Individual] = (),
        roles: Mapping[str, tuple[str, tuple[tuple[str, ...], ...]]] | None = None,
        names_kind: str = "name",
        logic: Mapping[str, str] | None = None,
        reports: Mapping[str, str] | None = None,
        where: str | None = None,
        going: str | None = None,
        names: Sequence[str] = (),
        role_names: Mapping[str, str] | None = None,
        questions: Sequence[Question] | None = None,
        names_article: str = "",
        unknown_name: str | None = None,
        unknown_after: Sequence[str] = (),
        task_words: Sequence[str] = (),
        source: str = "<lexicon>",
    ) -> None:
        self.acts: tuple[ActEntry, ...] = tuple(acts)
        self.states: tuple[StateEntry, ...] = tuple(states)
        self.individuals: tuple[Individual, ...] = tuple(individuals)
        self.roles: dict[str, Role] = {r: Role(*v) for r, v in (roles or {}).items()}
        self.names_kind = names_kind
        self.logic: dict[str, str] = {**DEFAULT_LOGIC, **(logic or {})}
        self.reports: dict[str, str] = {**DEFAULT_REPORTS, **(reports or {})}
        self.where = where
        self.going = going
        self.names: tuple[str, ...] = tuple(names)
        self.role_names: dict[str, str] = dict(role_names or {})
        self.names_article = names_article
        self.unknown_name = unknown_name
        self.unknown_after: tuple[str, ...] = tuple(unknown_after)
        self.task_words: tuple[str, ...] = tuple(task_words)
        self.source = source
        # How the agent says each name of the run: with the names' article ("the kitchen").
        self._name_says: dict[str, str] = {
            n: f"{names_article} {n}" if names_article else n for n in self.names}
        self._index: dict[str, list[Entry]] = {}
        for entry in (*self.acts, *self.states):
            self._index.setdefault(_head(entry.pattern), []).append(entry)
        self._says: dict[Term, str] = {i.term: i.say for i in self.individuals}
        self._prepositions: dict[Term, dict[str, str]] = {
            i.term: dict(i.prepositions) for i in self.individuals if i.prepositions}
        self._state_labels: dict[str, StateEntry] = {s.label: s for s in self.states}
        # The English parser of this lexicon, built on first use.
        self.parser_cache: _Parser | None = None
        # The lexicon this one was made from by with_names (or itself), and what the English
        # parser keeps on it for every lexicon made so: its grammar apart from the names.
        self.origin: Lexicon = self
        self.apart_cache: dict[tuple[str, ...], Any] = {}
        # A lexicon does not change once built and terms are interned: what was found for a
        # term, and the report of an act in a phase, are remembered (the reporter asks for
        # the same few acts and states thousands of times in a long mission).
        self._found: dict[tuple[Term, type[Entry]], tuple[Entry, tuple[Term, ...]] | None] = {}
        self._reported: dict[tuple[str, Term], str | None] = {}
        self._described: dict[tuple[Term, str], str | None] = {}
        self._excluded: dict[str, list[str]] = {}
        for entry in self.states:  # exclusion is symmetric
            for other in entry.excludes:
                if other not in self._state_labels:
                    raise LexiconError(f"states.{entry.label}.excludes: no state {other!r}",
                                       file=source)
                for a, b in ((entry.label, other), (other, entry.label)):
                    if b not in self._excluded.setdefault(a, []):
                        self._excluded[a].append(b)
        if where is not None and where not in self._state_labels:
            raise LexiconError(f"questions.where: no state {where!r}", file=source)
        if going is not None and not any(a.label == going for a in self.acts):
            raise LexiconError(f"questions.going: no act {going!r}", file=source)
        if questions is None:  # the defaults, answered by ``where`` and ``going``
            questions = default_questions(where, going, self.states, self.acts)
        self.questions: dict[str, Question] = {q.name: q for q in questions}

    # ------------------------------------------------------------------ building

    @classmethod
    def load(cls, path: str | Path) -> Lexicon:
        """Read a lexicon from a TOML file."""
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as exc:
            raise LexiconError(f"cannot read the lexicon: {exc.strerror}", file=str(p)) from None
        shipped = forms_file(p)  # its verb forms, computed when it was written (forms.py)
        if shipped.is_file():
            try:
                add_forms(read_forms(shipped.read_text(encoding="utf-8"), str(shipped)))
            except (OSError, ValueError):
                pass  # lemminflect gives the forms instead
        return cls.loads(text, source=str(p))

    @classmethod
    def loads(cls, text: str, source: str = "<lexicon>") -> Lexicon:
        """Read a lexicon from TOML text."""
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise LexiconError(str(exc), file=source) from None
        return cls.from_dict(data, source=source)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], source: str = "<lexicon>") -> Lexicon:
        """Build a lexicon from the tables of a TOML document."""
        try:
            return cls(**read_tables(data, source))
        except LexiconError as exc:
            raise exc.located(source) from None

    def with_names(self, roles: Mapping[str, str], names: Iterable[str] | None = None) -> Lexicon:
        """Return a copy of the lexicon with the run's names.

        ``roles`` maps a role of ``[roles]`` to the name that plays it (``{"field": "Z1"}``);
        ``names`` are every name (default: the role names). Roles the lexicon does not know
        are ignored.
        """
        given = list(names) if names is not None else []
        for n in roles.values():
            if n not in given:
                given.append(n)
        made = Lexicon(acts=self.acts, states=self.states, individuals=self.individuals,
                       roles=self.roles, names_kind=self.names_kind, logic=self.logic,
                       reports=self.reports, where=self.where, going=self.going, names=given,
                       role_names={r: n for r, n in roles.items() if r in self.roles},
                       questions=tuple(self.questions.values()),
                       names_article=self.names_article, unknown_name=self.unknown_name,
                       unknown_after=self.unknown_after, task_words=self.task_words,
                       source=self.source)
        made.origin = self.origin
        return made

    # ------------------------------------------------------------------ looking up

    def _find(self, t: Term, kind: type[_E]) -> tuple[_E, tuple[Term, ...]] | None:
        key = (t, kind)
        try:
            return self._found[key]  # type: ignore[return-value]  # entries of kind, by the key
        except KeyError:
            pass
        found: tuple[_E, tuple[Term, ...]] | None = None
        for entry in self._index.get(_head(t), ()):
            if isinstance(entry, kind):
                args = entry.match(t)
                if args is not None:
                    found = entry, args
                    break
        self._found[key] = found
        return found

    def act_entry(self, act: Term) -> tuple[ActEntry, tuple[Term, ...]] | None:
        """The entry describing ``act`` and its arguments, if any."""
        return self._find(act, ActEntry)

    def state_entry(self, p: Term) -> tuple[StateEntry, tuple[Term, ...]] | None:
        """The entry describing the state ``p`` and its arguments, if any."""
        return self._find(p, StateEntry)

    def state_named(self, label: str) -> StateEntry | None:
        """The state entry with this label (``"In"``)."""
        return self._state_labels.get(label)

    def excluded_by(self, label: str) -> list[StateEntry]:
        """The states that rule out the state ``label`` (``excludes``, both ways)."""
        return [self._state_labels[o] for o in self._excluded.get(label, [])]

    def is_reported(self, act: Term) -> bool:
        """Tell whether the act is in the lexicon and reported as it runs."""
        found = self.act_entry(act)
        return found is not None and found[0].report

    def is_reported_state(self, p: Term) -> bool:
        """Tell whether the state is in the lexicon and reported when it comes to be believed."""
        found = self.state_entry(p)
        return found is not None and found[0].report

    def phrases(self, names: Sequence[str] | None = None,
                roles: Sequence[str] | None = None) -> Iterator[Phrase]:
        """The phrases a user says for arguments: individuals, run-time names, roles.

        ``names`` and ``roles`` stand for the run's (``names`` taken as words, as they are:
        a grammar's terminal of any name); a role that no name plays means the role itself.
        """
        for ind in self.individuals:
            for h in ind.hear:
                yield Phrase(ind.kind, h, ind.term)
        article = tuple(w.lower() for w in words_of(self.names_article))
        for n in self.names if names is None else names:
            ws = tuple(w.lower() for w in words_of(n)) if names is None else (n,)
            if ws:
                if article:  # "the kitchen", and "kitchen"
                    yield Phrase(self.names_kind, article + ws, sym(n))
                yield Phrase(self.names_kind, ws, sym(n))
        for role in self.role_names if roles is None else roles:
            kind, hears = self.roles[role]
            for h in hears:
                yield Phrase(kind, h, sym(self.role_names.get(role, role)), role)

    # ------------------------------------------------------------------ saying

    def options(self, kind: str) -> list[str]:
        """Return how the agent names each argument of ``kind`` it knows ("Z1", "you", "Bill")."""
        out: list[str] = []
        if kind == self.names_kind:
            out.extend(self.name_said(n) for n in self.names)
        out.extend(i.say for i in self.individuals if i.kind == kind)
        return list(dict.fromkeys(out))

    def preposition_variants(self, t: Template, kinds: Sequence[str]) -> list[Template]:
        """Return ``t`` and its templates with the preposition a slot's kind takes.

        In those templates a word before a slot is replaced by the preposition an individual
        of the slot's kind takes instead ("you are at {0}").
        """
        out = [t]
        for at, piece in enumerate(t[:-1]):
            after = t[at + 1]
            if not isinstance(piece, str) or not isinstance(after, Slot):
                continue
            for ind in self.individuals:
                if ind.kind != kinds[after.index]:
                    continue
                for word, instead in ind.prepositions:
                    if word == piece.lower():
                        for v in list(out):
                            alt = v[:at] + (instead,) + v[at + 1:]
                            if alt not in out:
                                out.append(alt)
        return out

    def name_said(self, name: str) -> str:
        """How the agent says a name of the run: with the names' article, if any."""
        return self._name_says.get(name, name)

    def question_named(self, name: str) -> Question | None:
        """The question of ``[questions]`` with this name (``"where"``), if any."""
        return self.questions.get(name)

    def command_phrase(self, act: ActEntry, t: Template | None = None) -> str:
        """Return a way to command ``act`` with its slots said as what may fill them.

        ``t`` is the command (default: the verb and rest): "go to Z1, Z2 or Z3", "talk to
        you or Bill", "go to a zone".
        """
        out: list[str] = []
        for piece in t if t is not None else (act.verb,) + act.rest:
            if isinstance(piece, str):
                out.append(piece)
                continue
            kind = act.kinds[piece.index]
            choices = self.options(kind)
            if kind == NUMBER_KIND:  # "wait some number of seconds"
                out.append("some number of")
            elif 0 < len(choices) <= 6:
                out.append(choices[0] if len(choices) == 1 else
                           ", ".join(choices[:-1]) + " or " + choices[-1])
            else:
                out.append(("an " if kind[:1] in "aeiou" else "a ") + kind)
        return " ".join(out)

    def render(self, t: Template, args: Sequence[Term], kinds: Sequence[str]) -> str | None:
        """The words of a template with its slots filled; None when an argument cannot be said."""
        out: list[str] = []
        for at, piece in enumerate(t):
            if isinstance(piece, str):
                after = t[at + 1] if at + 1 < len(t) else None
                if self._prepositions and isinstance(after, Slot):  # "at the dock"
                    piece = self._prepositions.get(args[after.index], {}).get(piece.lower(), piece)
                out.append(piece)
                continue
            word = self.say_arg(args[piece.index], kinds[piece.index], piece.form)
            if word is None:
                return None
            if word:
                out.append(word)
        return " ".join(out)

    def say_arg(self, t: Term, kind: str, form: str | None = None) -> str | None:
        """How the agent names an argument."""
        if kind == ACT_KIND:
            return self.describe_act(t, form or "base")
        said = self._says.get(t)
        if said is not None:
            return said
        if isinstance(t, Constant):
            return self._name_says.get(t.name, t.name)
        return self.describe_act(t, form or "base") or self.describe_state(t)

    def describe_act(self, act: Term, form: str = "progressive") -> str | None:
        """Return the act's phrase in ``form``; None for an act the lexicon does not know.

        "going to Z3" (progressive, gerund), "went to Z3" (past), "go to Z3" (base).
        """
        key = (act, form)
        try:
            return self._described[key]
        except KeyError:
            pass
        if form not in ACT_FORMS:
            raise ValueError(f"unknown form {form!r}; use one of {', '.join(ACT_FORMS)}")
        found = self.act_entry(act)
        said = (None if found is None
                else self.render(found[0].phrase(form), found[1], found[0].kinds))
        self._described[key] = said
        return said

    def describe_command(self, act: Term, form: str = "base") -> str | None:
        """Return the phrase of a command's act, one told in steps included.

        "go to Z1 and then search" for ``cascade(Goto(Z1), Search)`` (every step said, or
        None).
        """
        said = self.describe_act(act, form)
        if said is None and isinstance(act, App) and act.functor in ("cascade", "snsequence") \
                and act.args:
            steps = [self.describe_command(a, form) for a in act.args]
            if all(s is not None for s in steps):
                said = " and then ".join(s for s in steps if s is not None)
        return said

    def describe_state(self, p: Term) -> str | None:
        """Return the agent's clause for a believed state; None for one it does not know.

        "I am in Z1", "the battery is low": uncapitalised and without a period.
        """
        key = (p, "")
        try:
            return self._described[key]
        except KeyError:
            pass
        found = self.state_entry(p)
        said = None if found is None else self.render(found[0].say, found[1], found[0].kinds)
        self._described[key] = said
        return said

    def describe_past_state(self, p: Term) -> str | None:
        """Return the clause for the state having held ("the battery was low").

        The present clause when no past can be derived.
        """
        found = self.state_entry(p)
        if found is None:
            return None
        entry, args = found
        t = entry.in_past()
        return self.render(t if t is not None else entry.say, args, entry.kinds)

    def describe_negated_state(self, p: Term) -> str | None:
        """The clause for the state not holding ("the battery is not low")."""
        found = self.state_entry(p)
        if found is None:
            return None
        entry, args = found
        t = entry.negated()
        if t is not None:
            return self.render(t, args, entry.kinds)
        said = self.render(entry.say, args, entry.kinds)
        return None if said is None else f"it is not the case that {said}"

    def report(self, phase: str, act: Term) -> str | None:
        """Return the clause reporting ``act`` in ``phase``; None when nothing is said.

        The phases are ``start``, ``end``, ``stop``, ``fail`` and ``abort``
        (:class:`ReportPhase`); the clause comes from the ``[reports]`` templates.
        """
        key = (phase, act)
        try:
            return self._reported[key]
        except KeyError:
            pass
        template = self.reports.get(phase)
        if template is None:
            raise ValueError(f"unknown phase {phase!r}; use one of {', '.join(DEFAULT_REPORTS)}")
        clause = self._report(template, act) if template and self.is_reported(act) else None
        self._reported[key] = clause
        return clause

    def _report(self, template: str, act: Term) -> str | None:
        failed = False

        def fill(m: re.Match[str]) -> str:
            nonlocal failed
            said = self.describe_act(act, m.group(1))
            if said is None:
                failed = True
                return ""
            return said

        text = _REPORT_SLOT.sub(fill, template)
        return None if failed else " ".join(text.split())

    # ------------------------------------------------------------------ priorities

    def priority_term(self, higher: Term, lower: Term) -> Term:
        """``Holds(p-higher(higher, lower), NOW)``."""
        lg = self.logic
        return app(lg["holds"], app(lg["higher"], higher, lower), sym(lg["now"]))

    def abort_term(self) -> Term:
        """Return ``Holds(abandon(everything), NOW)``: give up every act done for a command.

        It is the executive's reasoned abort.
        """
        lg = self.logic
        everything = sym(lg.get("everything", "everything"))
        return app(lg["holds"], app(lg["abort"], everything), sym(lg["now"]))

    def priority_pair(self, p: Term) -> tuple[Term, Term] | None:
        """``(a, b)`` for ``Holds(p-higher(a, b), NOW)``; None for anything else."""
        lg = self.logic
        if not (isinstance(p, App) and p.functor == lg["holds"] and len(p.args) == 2):
            return None
        inner = p.args[0]
        if not (isinstance(inner, App) and inner.functor == lg["higher"] and len(inner.args) == 2):
            return None
        return inner.args[0], inner.args[1]

    def describe_priorities(self, ps: Iterable[Term], past: bool = False) -> list[str]:
        """Return the priorities said as sentences, those of one act over others in one.

        "recharging the battery has higher priority than searching and talking to you"
        (``past``: "had higher priority"). What cannot be said is left out.
        """
        lower: dict[str, list[str]] = {}
        for p in ps:
            pair = self.priority_pair(p)
            if pair is None:
                continue
            a = self.describe_act(pair[0], "gerund")
            b = self.describe_act(pair[1], "gerund")
            if a is None or b is None:
                continue
            if b not in lower.setdefault(a, []):
                lower[a].append(b)
        has = "had" if past else "has"
        return [f"{a} {has} higher priority than {join_and(bs)}" for a, bs in lower.items()]

    def describe_priority(self, p: Term) -> str | None:
        """Return one priority said as a sentence; None for anything else.

        "recharging the battery has higher priority than searching" for
        ``Holds(p-higher(Recharge-battery, Search), NOW)``.
        """
        said = self.describe_priorities([p])
        return said[0] if said else None


def _head(t: Term) -> str:
    if isinstance(t, App):
        return t.functor
    if isinstance(t, Constant):
        return t.name
    return ""
