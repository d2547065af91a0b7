"""A domain's words: how its acts, states and individuals are said and heard.

A lexicon is data (TOML, see ``docs`` and :meth:`Lexicon.load`); this module knows no
domain. It maps terms to English and back:

- an **act** entry (``[acts.Goto]``) gives a verb lemma and the rest of the phrase
  (``verb = "go"``, ``rest = "to {0}"``); its forms are inflected by lemminflect, never
  stored: "going to Z1", "went to Z1", "go to Z1";
- a **state** entry (``[states.In]``) gives the sentence the agent says when it comes to
  believe the state (``say = "I am in {0}"``); the forms the user says ("you are in Z4",
  "are you in Z4") are derived from it by the person shift (I am -> you are) and by
  inverting the subject and the auxiliary;
- **individuals** (``[individuals.you]``) and **roles** (``[roles.field]``) are the words
  of arguments; run-time names (the zones of a scenario) come from :meth:`Lexicon.with_names`.

Templates are plain text in which ``{0}``, ``{1}``... stand for the arguments of the term,
in the order their variables first occur in the entry's pattern; an argument of kind
``act`` may carry a form: ``{0:progressive}``, ``{0:past}``, ``{0:base}`` (the default).
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from lemminflect import getAllInflections, getInflection, getLemma

from sneps.errors import SnepsError, SnepslogSyntaxError
from sneps.snepslog import parse_term
from sneps.terms import App, Constant, Term, Variable, app, sym, var, variables

__all__ = [
    "ACT_FORMS",
    "ActEntry",
    "Lexicon",
    "LexiconError",
    "Slot",
    "StateEntry",
    "Template",
    "inflect",
    "join_and",
    "sentence",
    "words_of",
]

#: The forms an act can be described in.
ACT_FORMS = ("progressive", "gerund", "past", "base")

ACT_KIND = "act"
"""The kind of an argument that is itself an act (``Failed(Goto(Z3))``)."""

ROLE_KIND = "role"
"""The kind of the roles of ``[roles]`` as arguments (``At(drop-off)``)."""


class LexiconError(SnepsError):
    """A lexicon that cannot be read or that uses its format wrongly."""


# --------------------------------------------------------------------------- words


# Separators: whitespace and the punctuation a sentence may carry. Hyphens, apostrophes
# inside words, digits and underscores stay in words ("drop-off", "Z1", "don't").
_SPLIT = re.compile(r"[\s,;:!?.\"()\[\]{}<>\u201c\u201d\u00ab\u00bb]+")
_QUOTES = "'`\u2018\u2019"


def words_of(text: str) -> list[str]:
    """The words of ``text``, punctuation dropped, case kept."""
    out: list[str] = []
    for raw in _SPLIT.split(text):
        w = raw.strip(_QUOTES).replace("\u2019", "'")
        if w:
            out.append(w)
    return out


_SHIFT = {
    "i": "you", "am": "are", "me": "you", "my": "your", "mine": "yours",
    "myself": "yourself", "i'm": "you're", "i've": "you've", "i'll": "you'll",
}


@lru_cache(maxsize=4096)
def inflect(lemma: str, form: str) -> str:
    """``lemma`` in ``form`` (``"progressive"``/``"gerund"``: VBG, ``"past"``: VBD,
    ``"third"``: VBZ, ``"base"``), by lemminflect (regular rules for unknown verbs)."""
    tag = {"progressive": "VBG", "gerund": "VBG", "past": "VBD", "third": "VBZ"}.get(form)
    if tag is None or not lemma:
        return lemma
    forms: tuple[str, ...] = getInflection(lemma.lower(), tag=tag) or ()
    if forms:
        return str(forms[0])
    if tag == "VBG":  # pragma: no cover - lemminflect inflects unknown words itself
        return (lemma[:-1] if lemma.endswith("e") and not lemma.endswith("ee") else lemma) + "ing"
    return lemma + ("d" if lemma.endswith("e") else "ed")  # pragma: no cover


@lru_cache(maxsize=4096)
def _verb_lemma(word: str) -> tuple[str, str] | None:
    """``(lemma, "third"|"past")`` when ``word`` is a third-person or past form of a verb."""
    lower = word.lower()
    lemmas: tuple[str, ...] = getLemma(lower, upos="VERB") or ()
    for lemma in lemmas:
        if lemma == lower:
            continue
        if lower in (getInflection(lemma, tag="VBZ") or ()):
            return str(lemma), "third"
        if lower in (getInflection(lemma, tag="VBD") or ()):
            return str(lemma), "past"
    return None


def join_and(parts: Sequence[str]) -> str:
    """``a``, ``a and b``, ``a, b and c``."""
    if len(parts) <= 2:
        return " and ".join(parts)
    return ", ".join(parts[:-1]) + " and " + parts[-1]


def sentence(text: str, end: str = ".") -> str:
    """``text`` with its first letter capitalised and ``end`` appended."""
    text = text.strip()
    if not text:
        return ""
    return text[0].upper() + text[1:] + end


# --------------------------------------------------------------------------- templates


@dataclass(frozen=True)
class Slot:
    """A hole in a template: the ``index``-th argument, in ``form`` when it is an act."""

    index: int
    form: str | None = None


Template = tuple[str | Slot, ...]
"""A template: words (as written) and slots."""

_SLOT = re.compile(r"\{(\d+)(?::([a-z]+))?\}")


def _template(text: str, where: str, arity: int) -> Template:
    if not isinstance(text, str):
        raise LexiconError(f"{where}: expected a string, got {text!r}")
    out: list[str | Slot] = []
    pos = 0
    for m in _SLOT.finditer(text):
        out.extend(words_of(text[pos:m.start()]))
        index = int(m.group(1))
        form = m.group(2)
        if index >= arity:
            raise LexiconError(f"{where}: {{{index}}} but the term has {arity} argument(s)")
        if form is not None and form not in ACT_FORMS:
            raise LexiconError(f"{where}: unknown form {form!r} (use one of {', '.join(ACT_FORMS)})")
        out.append(Slot(index, form))
        pos = m.end()
    tail = text[pos:]
    if "{" in tail or "}" in tail:
        raise LexiconError(f"{where}: a brace that is not a slot like {{0}} in {text!r}")
    out.extend(words_of(tail))
    return tuple(out)


def shift_person(t: Template) -> Template:
    """The agent's words as the user says them: I am -> you are, my -> your, I was ->
    you were."""
    out: list[str | Slot] = []
    prev = ""
    for piece in t:
        if isinstance(piece, Slot):
            out.append(piece)
            prev = ""
            continue
        low = piece.lower()
        if low == "was" and prev == "i":
            out.append("were")
        else:
            out.append(_SHIFT.get(low, piece))
        prev = low
    return tuple(out)


_AUX = frozenset(
    {"am", "are", "is", "was", "were", "can", "could", "will", "would", "shall", "should",
     "may", "might", "must"}
)


def _aux_index(t: Template) -> int | None:
    for i, piece in enumerate(t):
        if isinstance(piece, str) and piece.lower() in _AUX:
            return i
    return None


def _verb_index(t: Template) -> tuple[int, str, str] | None:
    for i, piece in enumerate(t):
        if i == 0 or isinstance(piece, Slot):
            continue
        found = _verb_lemma(piece)
        if found is not None:
            return i, found[0], found[1]
    return None


def _has_not(t: Template) -> bool:
    return any(isinstance(p, str) and p.lower() in ("not", "never") or
               (isinstance(p, str) and p.lower().endswith("n't")) for p in t)


_PRONOUNS = frozenset({"i", "you", "we", "they"})


def _plain_verb_after_pronoun(t: Template) -> bool:
    """"you have a UXO", "I carry it": a pronoun subject and a verb in its plain form,
    which take do-support ("do you have a UXO", "I do not have a UXO")."""
    if len(t) < 2 or not all(isinstance(p, str) for p in t[:2]):
        return False
    subject, verb = str(t[0]).lower(), str(t[1]).lower()
    if subject not in _PRONOUNS or verb in _AUX:
        return False
    # A verb lemminflect knows in that form (its table of inflections, already loaded for
    # the acts' forms: its table of lemmas takes a tenth of a second more to load).
    return bool(getAllInflections(verb, upos="VERB"))


def question_of(t: Template) -> Template | None:
    """The yes-no question of a statement: "you are in {0}" -> "are you in {0}", "a motor
    needs service" -> "does a motor need service", "you have a UXO" -> "do you have a
    UXO". None when it cannot be derived."""
    if not t or _has_not(t):
        return None
    i = _aux_index(t)
    if i is not None and i > 0:
        return (t[i],) + t[:i] + t[i + 1:]
    if _plain_verb_after_pronoun(t):
        return ("do",) + t
    found = _verb_index(t)
    if found is None:
        return None
    j, lemma, tense = found
    return ("does" if tense == "third" else "did",) + t[:j] + (lemma,) + t[j + 1:]


def negative_of(t: Template) -> Template | None:
    """The negation of a statement: "I am in {0}" -> "I am not in {0}", "a motor needs
    service" -> "a motor does not need service". None when it cannot be derived."""
    if not t or _has_not(t):
        return None
    i = _aux_index(t)
    if i is not None and i > 0:
        return t[:i + 1] + ("not",) + t[i + 1:]
    if _plain_verb_after_pronoun(t):
        return t[:1] + ("do", "not") + t[1:]
    found = _verb_index(t)
    if found is None:
        return None
    j, lemma, tense = found
    return t[:j] + ("does" if tense == "third" else "did", "not", lemma) + t[j + 1:]


_PAST_AUX = {"am": "was", "is": "was", "are": "were", "can": "could", "will": "would",
             "shall": "should", "may": "might"}


def past_of(t: Template) -> Template | None:
    """The statement in the past: "the battery is low" -> "the battery was low", "a motor
    needs service" -> "a motor needed service", "I have a UXO" -> "I had a UXO"; a
    statement already in the past is itself. None when it cannot be derived."""
    if not t:
        return None
    i = _aux_index(t)
    if i is not None and i > 0:
        word = str(t[i])
        past = _PAST_AUX.get(word.lower())
        if past is None:  # was, were, could, would, ... : already in the past
            return t
        return t[:i] + (past,) + t[i + 1:]
    if _plain_verb_after_pronoun(t):
        return t[:1] + (inflect(str(t[1]).lower(), "past"),) + t[2:]
    found = _verb_index(t)
    if found is None:
        return None
    j, lemma, tense = found
    if tense == "past":
        return t
    return t[:j] + (inflect(lemma, "past"),) + t[j + 1:]


def subject_of(t: Template) -> tuple[str, ...] | None:
    """The words of a statement's subject, before its auxiliary or verb ("the battery" of
    "the battery is low"); None when the subject holds a slot or cannot be found."""
    i = _aux_index(t)
    if i is None or i == 0:
        found = _verb_index(t)
        if found is None:
            return None
        i = found[0]
    head = t[:i]
    if not head or not all(isinstance(p, str) for p in head):
        return None
    return tuple(str(p).lower() for p in head)


# --------------------------------------------------------------------------- entries


def _bind(pattern: Term, t: Term, s: dict[Variable, Term]) -> bool:
    if isinstance(pattern, Variable):
        bound = s.get(pattern)
        if bound is None:
            s[pattern] = t
            return True
        return bound is t
    if isinstance(pattern, App):
        if not isinstance(t, App) or t.functor != pattern.functor or len(t.args) != len(pattern.args):
            return False
        return all(_bind(p, a, s) for p, a in zip(pattern.args, t.args, strict=True))
    return pattern is t


@dataclass(frozen=True)
class _Entry:
    label: str
    pattern: Term
    slots: tuple[Variable, ...]
    kinds: tuple[str, ...]

    def match(self, t: Term) -> tuple[Term, ...] | None:
        """The arguments of ``t`` in slot order, when ``t`` is an instance of the pattern."""
        s: dict[Variable, Term] = {}
        if not _bind(self.pattern, t, s):
            return None
        return tuple(s[v] for v in self.slots)

    def build(self, args: Sequence[Term]) -> Term:
        """The term with ``args`` in its slots."""
        return _fill(self.pattern, dict(zip(self.slots, args, strict=True)))


def _fill(t: Term, s: Mapping[Variable, Term]) -> Term:
    if isinstance(t, Variable):
        return s.get(t, t)
    if isinstance(t, App):
        return app(t.functor, *(_fill(a, s) for a in t.args))
    return t


@dataclass(frozen=True)
class ActEntry(_Entry):
    """How an act is said: ``verb`` (a lemma) and the rest of the phrase, and the
    commands that ask for it."""

    verb: str = ""
    rest: Template = ()
    past_rest: Template = ()
    report: bool = True
    commands: tuple[Template, ...] = ()

    def phrase(self, form: str) -> Template:
        """The act's phrase in ``form`` with its slots: ("going", "to", Slot(0))."""
        rest = self.past_rest if form == "past" else self.rest
        return (inflect(self.verb, form),) + rest

    def heard_phrases(self, form: str) -> list[Template]:
        """The phrases a user may say for the act in ``form`` ("base": the commands)."""
        verb = inflect(self.verb, form)
        found: list[Template] = [(verb,) + shift_person(self.rest)]
        if self.past_rest != self.rest:
            found.append((verb,) + shift_person(self.past_rest))
        if form == "base":
            found.extend(self.commands)
        out: list[Template] = []
        for t in found:
            if t not in out:
                out.append(t)
        return out


    def commands_in(self, form: str) -> list[Template]:
        """The commands in another form, by their first word (a verb): "moving to {0}"
        for "move to {0}", "taking cover" for "take cover"."""
        out: list[Template] = []
        for c in self.commands:
            if c and isinstance(c[0], str):
                t = (inflect(c[0].lower(), form),) + c[1:]
                if t not in out:
                    out.append(t)
        return out


@dataclass(frozen=True)
class StateEntry(_Entry):
    """How a state is said (``say``, the agent's words), other ways to hear it, and its
    question and negation when they are not derived."""

    say: Template = ()
    hear: tuple[Template, ...] = ()
    questions: tuple[Template, ...] = ()
    negative: Template | None = None
    past: Template | None = None
    unique: bool = False
    excludes: tuple[str, ...] = ()
    report: bool = True

    def statements(self) -> list[Template]:
        """What the user says for the state: the person-shifted ``say`` and ``hear``."""
        out: list[Template] = []
        for t in (self.say, *self.hear):
            s = shift_person(t)
            if s not in out:
                out.append(s)
        return out

    def question_forms(self) -> list[Template]:
        """The yes-no questions that ask whether the state holds."""
        out: list[Template] = list(self.questions)
        for s in self.statements():
            q = question_of(s)
            if q is not None and q not in out:
                out.append(q)
        return out

    def negated(self) -> Template | None:
        """The agent's words for the state not holding."""
        return self.negative if self.negative is not None else negative_of(self.say)

    def in_past(self) -> Template | None:
        """The agent's words for the state having held ("the battery was low")."""
        return self.past if self.past is not None else past_of(self.say)

    def subjects(self) -> list[tuple[str, ...]]:
        """The subjects the user names the state by ("the battery", "your battery")."""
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


@dataclass(frozen=True)
class Phrase:
    """A phrase the user says for an argument of some kind, and the term it means."""

    kind: str
    words: tuple[str, ...]
    term: Term


# --------------------------------------------------------------------------- the lexicon

_DEFAULT_REPORTS = {
    "start": "I am {progressive}",
    "end": "I {past}",
    "stop": "",
    "fail": "I could not {base}",
    "abort": "I gave up {gerund}",
}
_DEFAULT_LOGIC = {
    "holds": "Holds",
    "higher": "p-higher",
    "now": "NOW",
    "abort": "abandon",
    "everything": "everything",
    "policy": "wheneverdo",
    "sequence": "snsequence",
}
_REPORT_SLOT = re.compile(r"\{(progressive|gerund|past|base)\}")


def _get(table: Mapping[str, Any], key: str, kind: type, where: str, default: Any) -> Any:
    value = table.get(key, default)
    if value is default:
        return value
    if kind is list:
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise LexiconError(f"{where}.{key}: expected a list of strings")
        return value
    if not isinstance(value, kind):
        raise LexiconError(f"{where}.{key}: expected a {kind.__name__}, got {value!r}")
    return value


def _check_keys(table: Mapping[str, Any], allowed: Iterable[str], where: str) -> None:
    allowed = set(allowed)
    for key in table:
        if key not in allowed:
            raise LexiconError(f"{where}: unknown key {key!r} (known: {', '.join(sorted(allowed))})")


def _table(data: Mapping[str, Any], key: str, where: str) -> Mapping[str, Any]:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise LexiconError(f"{where}{key}: expected a table")
    return value


def _pattern(label: str, table: Mapping[str, Any], where: str) -> tuple[Term, tuple[Variable, ...], tuple[str, ...]]:
    kinds = tuple(_get(table, "args", list, where, []))
    text = table.get("term")
    if text is None:
        pattern = app(label, *(var(f"?_{i}") for i in range(len(kinds)))) if kinds else sym(label)
    else:
        if not isinstance(text, str):
            raise LexiconError(f"{where}.term: expected a SNePSLOG term")
        try:
            pattern = parse_term(text)
        except SnepslogSyntaxError as exc:
            raise LexiconError(f"{where}.term: {exc.message}") from None
    slots = tuple(variables(pattern))
    if len(slots) != len(kinds):
        raise LexiconError(
            f"{where}: the term {pattern} has {len(slots)} variable(s) but args names {len(kinds)} kind(s)"
        )
    return pattern, slots, kinds


class Lexicon:
    """A domain's words. Build one with :meth:`load` (a TOML file), :meth:`loads` or
    :meth:`from_dict`; add the names of a run with :meth:`with_names`, which returns a new
    lexicon (each lexicon builds its parser once, on first use)."""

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
        source: str = "<lexicon>",
    ) -> None:
        self.acts: tuple[ActEntry, ...] = tuple(acts)
        self.states: tuple[StateEntry, ...] = tuple(states)
        self.individuals: tuple[Individual, ...] = tuple(individuals)
        self.roles: dict[str, tuple[str, tuple[tuple[str, ...], ...]]] = dict(roles or {})
        self.names_kind = names_kind
        self.logic: dict[str, str] = {**_DEFAULT_LOGIC, **(logic or {})}
        self.reports: dict[str, str] = {**_DEFAULT_REPORTS, **(reports or {})}
        self.where = where
        self.going = going
        self.names: tuple[str, ...] = tuple(names)
        self.role_names: dict[str, str] = dict(role_names or {})
        self.source = source
        self._index: dict[str, list[_Entry]] = {}
        for entry in (*self.acts, *self.states):
            self._index.setdefault(_head(entry.pattern), []).append(entry)
        self._says: dict[Term, str] = {i.term: i.say for i in self.individuals}
        self._state_labels: dict[str, StateEntry] = {s.label: s for s in self.states}
        self.parser_cache: Any = None  # the English parser of this lexicon, built on first use
        # A lexicon does not change once built and terms are interned: what was found for a
        # term, and the report of an act in a phase, are remembered (the reporter asks for
        # the same few acts and states thousands of times in a long mission).
        self._found: dict[tuple[Term, type[_Entry]], tuple[Any, tuple[Term, ...]] | None] = {}
        self._reported: dict[tuple[str, Term], str | None] = {}
        self._described: dict[tuple[Term, str], str | None] = {}
        self._excluded: dict[str, list[str]] = {}
        for entry in self.states:  # exclusion is symmetric
            for other in entry.excludes:
                if other not in self._state_labels:
                    raise LexiconError(f"states.{entry.label}.excludes: no state {other!r}", file=source)
                for a, b in ((entry.label, other), (other, entry.label)):
                    if b not in self._excluded.setdefault(a, []):
                        self._excluded[a].append(b)
        if where is not None and where not in self._state_labels:
            raise LexiconError(f"questions.where: no state {where!r}", file=source)
        if going is not None and not any(a.label == going for a in self.acts):
            raise LexiconError(f"questions.going: no act {going!r}", file=source)

    # ------------------------------------------------------------------ building

    @classmethod
    def load(cls, path: str | Path) -> Lexicon:
        """Read a lexicon from a TOML file."""
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as exc:
            raise LexiconError(f"cannot read the lexicon: {exc.strerror}", file=str(p)) from None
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
            return cls._from_dict(data, source)
        except LexiconError as exc:
            raise exc.located(source) from None

    @classmethod
    def _from_dict(cls, data: Mapping[str, Any], source: str) -> Lexicon:
        _check_keys(data, ("names", "roles", "individuals", "acts", "states", "logic",
                           "reports", "questions", "lexicon"), source)
        names_kind = _get(_table(data, "names", ""), "kind", str, "names", "name")
        roles: dict[str, tuple[str, tuple[tuple[str, ...], ...]]] = {}
        role_individuals: list[Individual] = []
        for role, table in _table(data, "roles", "").items():
            where = f"roles.{role}"
            if not isinstance(table, dict):
                raise LexiconError(f"{where}: expected a table")
            _check_keys(table, ("hear", "kind"), where)
            hear = tuple(tuple(w.lower() for w in words_of(h)) for h in _get(table, "hear", list, where, []))
            roles[role] = (_get(table, "kind", str, where, names_kind), tuple(h for h in hear if h))
            # The role itself (At(drop-off)) is an individual of kind "role", said as its
            # first phrase: "the drop-off zone".
            first = _get(table, "hear", list, where, [])
            role_hear = roles[role][1]
            role_individuals.append(Individual(sym(role), ROLE_KIND, first[0] if first else role, role_hear))
        individuals: list[Individual] = list(role_individuals)
        for label, table in _table(data, "individuals", "").items():
            where = f"individuals.{label}"
            if not isinstance(table, dict):
                raise LexiconError(f"{where}: expected a table")
            _check_keys(table, ("kind", "say", "hear", "term"), where)
            term_text = _get(table, "term", str, where, label)
            try:
                term = parse_term(term_text)
            except SnepslogSyntaxError as exc:
                raise LexiconError(f"{where}.term: {exc.message}") from None
            say = _get(table, "say", str, where, label)
            hear = tuple(tuple(w.lower() for w in words_of(h))
                         for h in _get(table, "hear", list, where, [say]))
            individuals.append(Individual(term, _get(table, "kind", str, where, "thing"), say,
                                          tuple(h for h in hear if h)))
        acts: list[ActEntry] = []
        for label, table in _table(data, "acts", "").items():
            where = f"acts.{label}"
            if not isinstance(table, dict):
                raise LexiconError(f"{where}: expected a table")
            _check_keys(table, ("args", "term", "verb", "rest", "past_rest", "report", "commands"), where)
            pattern, slots, kinds = _pattern(label, table, where)
            verb = _get(table, "verb", str, where, None)
            if verb is None or len(words_of(verb)) != 1:
                raise LexiconError(f"{where}.verb: one verb lemma is needed, e.g. verb = \"go\"")
            n = len(slots)
            rest = _template(_get(table, "rest", str, where, ""), f"{where}.rest", n)
            past = table.get("past_rest")
            past_rest = rest if past is None else _template(past, f"{where}.past_rest", n)
            commands = tuple(
                _template(c, f"{where}.commands", n) for c in _get(table, "commands", list, where, [])
            )
            acts.append(ActEntry(label, pattern, slots, kinds, verb=words_of(verb)[0].lower(),
                                 rest=rest, past_rest=past_rest,
                                 report=_get(table, "report", bool, where, True), commands=commands))
        states: list[StateEntry] = []
        for label, table in _table(data, "states", "").items():
            where = f"states.{label}"
            if not isinstance(table, dict):
                raise LexiconError(f"{where}: expected a table")
            _check_keys(table, ("args", "term", "say", "hear", "question", "negative", "past",
                                "unique", "excludes", "report"), where)
            pattern, slots, kinds = _pattern(label, table, where)
            n = len(slots)
            say_text = _get(table, "say", str, where, None)
            if say_text is None:
                raise LexiconError(f"{where}.say: the sentence the agent says is needed")
            neg_text = _get(table, "negative", str, where, None)
            past_text = _get(table, "past", str, where, None)
            states.append(StateEntry(
                label, pattern, slots, kinds,
                say=_template(say_text, f"{where}.say", n),
                hear=tuple(_template(h, f"{where}.hear", n) for h in _get(table, "hear", list, where, [])),
                questions=tuple(_template(q, f"{where}.question", n)
                                for q in _get(table, "question", list, where, [])),
                negative=None if neg_text is None else _template(neg_text, f"{where}.negative", n),
                past=None if past_text is None else _template(past_text, f"{where}.past", n),
                unique=_get(table, "unique", bool, where, False),
                excludes=tuple(_get(table, "excludes", list, where, [])),
                report=_get(table, "report", bool, where, True),
            ))
        logic = {k: str(v) for k, v in _table(data, "logic", "").items()}
        _check_keys(logic, _DEFAULT_LOGIC, "logic")
        reports = {k: str(v) for k, v in _table(data, "reports", "").items()}
        _check_keys(reports, _DEFAULT_REPORTS, "reports")
        questions = _table(data, "questions", "")
        _check_keys(questions, ("where", "going"), "questions")
        where_q = _get(questions, "where", str, "questions", None)
        going_q = _get(questions, "going", str, "questions", None)
        return cls(acts=acts, states=states, individuals=individuals, roles=roles,
                   names_kind=names_kind, logic=logic, reports=reports, where=where_q,
                   going=going_q, source=source)

    def with_names(self, roles: Mapping[str, str], names: Iterable[str] | None = None) -> Lexicon:
        """This lexicon with the run's names: ``roles`` maps a role of ``[roles]`` to the name
        that plays it (``{"field": "Z1"}``); ``names`` are every name (default: the role
        names). Roles the lexicon does not know are ignored."""
        given = list(names) if names is not None else []
        for n in roles.values():
            if n not in given:
                given.append(n)
        return Lexicon(acts=self.acts, states=self.states, individuals=self.individuals,
                       roles=self.roles, names_kind=self.names_kind, logic=self.logic,
                       reports=self.reports, where=self.where, going=self.going, names=given,
                       role_names={r: n for r, n in roles.items() if r in self.roles},
                       source=self.source)

    # ------------------------------------------------------------------ looking up

    def _find(self, t: Term, kind: type[_Entry]) -> tuple[Any, tuple[Term, ...]] | None:
        key = (t, kind)
        try:
            return self._found[key]
        except KeyError:
            pass
        found: tuple[Any, tuple[Term, ...]] | None = None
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
        """Is the act in the lexicon and reported as it runs?"""
        found = self.act_entry(act)
        return found is not None and found[0].report

    def is_reported_state(self, p: Term) -> bool:
        """Is the state in the lexicon and reported when it comes to be believed?"""
        found = self.state_entry(p)
        return found is not None and found[0].report

    def phrases(self) -> Iterator[Phrase]:
        """The phrases a user says for arguments: individuals, run-time names, roles."""
        for ind in self.individuals:
            for h in ind.hear:
                yield Phrase(ind.kind, h, ind.term)
        for n in self.names:
            ws = tuple(w.lower() for w in words_of(n))
            if ws:
                yield Phrase(self.names_kind, ws, sym(n))
        for role, name in self.role_names.items():
            kind, hears = self.roles[role]
            for h in hears:
                yield Phrase(kind, h, sym(name))

    # ------------------------------------------------------------------ saying

    def options(self, kind: str) -> list[str]:
        """How the agent names each argument of ``kind`` it knows (the zones, "you" and
        "Bill")."""
        out: list[str] = []
        if kind == self.names_kind:
            out.extend(self.names)
        out.extend(i.say for i in self.individuals if i.kind == kind)
        return list(dict.fromkeys(out))

    def command_phrase(self, act: ActEntry, t: Template | None = None) -> str:
        """A way to command ``act`` (``t``, default its verb and rest) with its slots said as
        what may fill them: "go to Z1, Z2 or Z3", "talk to you or Bill", "go to a zone"."""
        out: list[str] = []
        for piece in t if t is not None else (act.verb,) + act.rest:
            if isinstance(piece, str):
                out.append(piece)
                continue
            kind = act.kinds[piece.index]
            choices = self.options(kind)
            if 0 < len(choices) <= 6:
                out.append(choices[0] if len(choices) == 1 else
                           ", ".join(choices[:-1]) + " or " + choices[-1])
            else:
                out.append(("an " if kind[:1] in "aeiou" else "a ") + kind)
        return " ".join(out)

    def render(self, t: Template, args: Sequence[Term], kinds: Sequence[str]) -> str | None:
        """The words of a template with its slots filled; None when an argument cannot be said."""
        out: list[str] = []
        for piece in t:
            if isinstance(piece, str):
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
            return t.name
        return self.describe_act(t, form or "base") or self.describe_state(t)

    def describe_act(self, act: Term, form: str = "progressive") -> str | None:
        """The act's phrase: "going to Z3" (progressive, gerund), "went to Z3" (past), "go to
        Z3" (base). None for an act the lexicon does not know."""
        key = (act, form)
        try:
            return self._described[key]
        except KeyError:
            pass
        if form not in ACT_FORMS:
            raise ValueError(f"unknown form {form!r}; use one of {', '.join(ACT_FORMS)}")
        found = self.act_entry(act)
        said = None if found is None else self.render(found[0].phrase(form), found[1], found[0].kinds)
        self._described[key] = said
        return said

    def describe_state(self, p: Term) -> str | None:
        """The agent's clause for a believed state ("I am in Z1", "the battery is low"),
        uncapitalised and without a period; None for a proposition it does not know."""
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
        """The clause for the state having held ("the battery was low"); the present clause
        when no past can be derived."""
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
        """The clause reporting ``act`` in ``phase`` (``start``, ``end``, ``stop``, ``fail``,
        ``abort``), from the ``[reports]`` templates; None when nothing is said."""
        key = (phase, act)
        try:
            return self._reported[key]
        except KeyError:
            pass
        template = self.reports.get(phase)
        if template is None:
            raise ValueError(f"unknown phase {phase!r}; use one of {', '.join(_DEFAULT_REPORTS)}")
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
        """``Holds(abandon(everything), NOW)``: give up every act done for a command
        (the executive's reasoned abort)."""
        lg = self.logic
        return app(lg["holds"], app(lg["abort"], sym(lg.get("everything", "everything"))), sym(lg["now"]))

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
        """The priorities said as sentences, those of one act over several others in one:
        "recharging the battery has higher priority than searching and talking to you"
        (``past``: "had higher priority"). What cannot be said is left out."""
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
        """"recharging the battery has higher priority than searching" for
        ``Holds(p-higher(Recharge-battery, Search), NOW)``; None for anything else."""
        said = self.describe_priorities([p])
        return said[0] if said else None


def _head(t: Term) -> str:
    if isinstance(t, App):
        return t.functor
    if isinstance(t, Constant):
        return t.name
    return ""
