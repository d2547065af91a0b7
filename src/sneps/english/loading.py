"""Reading a lexicon's TOML tables into entries, checking the format as it goes.

The format is described in ``docs/lexicon.md``. Every error names the table and key at
fault (``acts.Goto.verb: ...``); :class:`~sneps.english.Lexicon` adds the file.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from enum import StrEnum
from typing import Any, TypedDict, TypeVar, cast

from sneps.english.entries import (
    ActEntry,
    Answer,
    Individual,
    Question,
    QuestionForm,
    Role,
    StateEntry,
    Word,
)
from sneps.english.templates import ACT_FORMS, ROLE_KIND, Slot, Template
from sneps.english.words import words_of
from sneps.errors import SnepsError, SnepslogSyntaxError
from sneps.snepslog import parse_term
from sneps.terms import Term, Variable, app, sym, var, variables

__all__ = ["BUILTIN_ASKS", "DEFAULT_LOGIC", "DEFAULT_QUESTIONS", "DEFAULT_REPORTS", "LexiconError",
           "LexiconTables", "ReportPhase", "default_questions", "read_tables"]


class LexiconError(SnepsError):
    """A lexicon that cannot be read or that uses its format wrongly."""


class ReportPhase(StrEnum):
    """A phase of an act that a report says: begun, done, stopped, failed, given up."""

    START = "start"
    END = "end"
    STOP = "stop"
    FAIL = "fail"
    ABORT = "abort"


#: The ``[reports]`` templates a lexicon does not give, by phase.
DEFAULT_REPORTS: dict[str, str] = {
    ReportPhase.START.value: "I am {progressive}",
    ReportPhase.END.value: "I {past}",
    ReportPhase.STOP.value: "",
    ReportPhase.FAIL.value: "I could not {base}",
    ReportPhase.ABORT.value: "I gave up {gerund}",
}

#: The ``[logic]`` functors a lexicon does not give.
DEFAULT_LOGIC: dict[str, str] = {
    "holds": "Holds",
    "higher": "p-higher",
    "now": "NOW",
    "abort": "abandon",
    "everything": "everything",
    "policy": "wheneverdo",
    "sequence": "snsequence",
}

#: The questions of a lexicon whose ``[questions]`` declares none of its own (tables):
#: "Where are you?" and "Where are you going?", which ``where = "State"`` and
#: ``going = "Act"`` answer from a state and an on-going act.
DEFAULT_QUESTIONS: dict[str, dict[str, Any]] = {
    "where": {
        "ask": ["where are you"],
        "embedded": ["where you are"],
        "help": "where I am",
        "none": "I do not know where I am.",
    },
    "going": {
        "ask": ["where are you {verb}", "where are you {verb} to", "where are you off to"],
        "embedded": ["where you are {verb}", "where you are {verb} to"],
        "none": "I am not going anywhere.",
        "busy": "I am not going anywhere: I am {doing}.",
    },
}

#: What the sentence skeleton asks of itself (``english.lark``): no question of a lexicon
#: may be named so.
BUILTIN_ASKS = ("doing", "doing-act", "yes-no", "why", "why-did", "how", "goal", "done",
                "status", "help", "hello", "thanks", "count")

_TOP = ("names", "roles", "individuals", "acts", "states", "logic", "reports", "questions",
        "words", "lexicon")
_NAMES_KEYS = ("kind", "article", "unknown", "after")
_QUESTION_KEYS = ("ask", "embedded", "state", "act", "about", "count", "reading", "help", "none",
                  "busy", "unknown", "say", "one", "zero", "subject")
_REPLY_KEYS = ("none", "busy", "unknown", "say", "one", "zero", "subject")
_WORDS_KEYS = ("task",)
_PLACEHOLDERS = ("verb", "names")
_ROLE_KEYS = ("hear", "kind")
_INDIVIDUAL_KEYS = ("kind", "say", "hear", "term", "prepositions")
_ACT_KEYS = ("args", "term", "verb", "rest", "past_rest", "report", "commands")
_STATE_KEYS = ("args", "term", "say", "hear", "question", "negative", "past", "unique",
               "excludes", "report")


class LexiconTables(TypedDict):
    """What a lexicon's TOML tables say, as the arguments of :class:`Lexicon`."""

    acts: list[ActEntry]
    states: list[StateEntry]
    individuals: list[Individual]
    roles: dict[str, Role]
    names_kind: str
    logic: dict[str, str]
    reports: dict[str, str]
    where: str | None
    going: str | None
    questions: list[Question]
    names_article: str
    unknown_name: str | None
    unknown_after: tuple[str, ...]
    task_words: tuple[str, ...]
    source: str


# --------------------------------------------------------------------------- values

_T = TypeVar("_T")
_SLOT = re.compile(r"\{(\d+)(?::([a-z]+))?\}")


def _get(table: Mapping[str, Any], key: str, kind: type[_T], where: str, default: _T) -> _T:
    """Return ``table[key]`` checked to be a ``kind`` (a list: of strings), or ``default``."""
    found = _maybe(table, key, kind, where)
    return default if found is None else found


def _maybe(table: Mapping[str, Any], key: str, kind: type[_T], where: str) -> _T | None:
    """Return ``table[key]`` checked to be a ``kind`` (a list: of strings), or None."""
    if key not in table:
        return None
    value = table[key]
    if kind is list:
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise LexiconError(f"{where}.{key}: expected a list of strings")
        return cast(_T, value)
    if not isinstance(value, kind):
        raise LexiconError(f"{where}.{key}: expected a {kind.__name__}, got {value!r}")
    return value


def _strings(table: Mapping[str, Any], key: str, where: str,
             default: list[str] | None = None) -> list[str]:
    found: list[str] = _get(table, key, list, where, [] if default is None else default)
    return found


def _check_keys(table: Mapping[str, Any], allowed: Iterable[str], where: str) -> None:
    allowed = set(allowed)
    for key in table:
        if key not in allowed:
            known = ", ".join(sorted(allowed))
            raise LexiconError(f"{where}: unknown key {key!r} (known: {known})")


def _table(data: Mapping[str, Any], key: str) -> Mapping[str, Any]:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise LexiconError(f"{key}: expected a table")
    return value


def _entries(data: Mapping[str, Any], key: str,
             allowed: Iterable[str]) -> Iterable[tuple[str, str, Mapping[str, Any]]]:
    """Yield ``(label, where, table)`` for each table of ``[key]``, its keys checked."""
    for label, table in _table(data, key).items():
        where = f"{key}.{label}"
        if not isinstance(table, dict):
            raise LexiconError(f"{where}: expected a table")
        _check_keys(table, allowed, where)
        yield label, where, table


def _template(text: str, where: str, arity: int) -> Template:
    """Read a template, checking its slots against the term's ``arity``."""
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
            forms = ", ".join(ACT_FORMS)
            raise LexiconError(f"{where}: unknown form {form!r} (use one of {forms})")
        out.append(Slot(index, form))
        pos = m.end()
    tail = text[pos:]
    if "{" in tail or "}" in tail:
        raise LexiconError(f"{where}: a brace that is not a slot like {{0}} in {text!r}")
    out.extend(words_of(tail))
    return tuple(out)


def _optional(text: str | None, where: str, arity: int) -> Template | None:
    return None if text is None else _template(text, where, arity)


def _templates(table: Mapping[str, Any], key: str, where: str, arity: int) -> tuple[Template, ...]:
    return tuple(_template(t, f"{where}.{key}", arity) for t in _strings(table, key, where))


def _phrases(texts: Iterable[str]) -> tuple[tuple[str, ...], ...]:
    """The lowercase words of each phrase, empty phrases dropped."""
    said = (tuple(w.lower() for w in words_of(h)) for h in texts)
    return tuple(h for h in said if h)


def _pattern(label: str, table: Mapping[str, Any],
             where: str) -> tuple[Term, tuple[Variable, ...], tuple[str, ...]]:
    """The entry's term (``term``, or ``label`` applied to ``args``), its slots and kinds."""
    kinds = tuple(_strings(table, "args", where))
    text = table.get("term")
    if text is None:
        pattern = app(label, *(var(f"?_{i}") for i in range(len(kinds)))) if kinds else sym(label)
    else:
        if not isinstance(text, str):
            raise LexiconError(f"{where}.term: expected a SNePSLOG term")
        pattern = _parse(text, f"{where}.term")
    slots = tuple(variables(pattern))
    if len(slots) != len(kinds):
        raise LexiconError(
            f"{where}: the term {pattern} has {len(slots)} variable(s) but args names "
            f"{len(kinds)} kind(s)"
        )
    return pattern, slots, kinds


def _parse(text: str, where: str) -> Term:
    try:
        return parse_term(text)
    except SnepslogSyntaxError as exc:
        raise LexiconError(f"{where}: {exc.message}") from None


# --------------------------------------------------------------------------- tables


def _roles(data: Mapping[str, Any], names_kind: str) -> tuple[dict[str, Role], list[Individual]]:
    """The roles, and each role itself as an individual of kind ``role``.

    The role (``At(drop-off)``) is said as its first phrase: "the drop-off zone".
    """
    roles: dict[str, Role] = {}
    individuals: list[Individual] = []
    for role, where, table in _entries(data, "roles", _ROLE_KEYS):
        first = _strings(table, "hear", where)
        roles[role] = Role(_get(table, "kind", str, where, names_kind), _phrases(first))
        said = first[0] if first else role
        individuals.append(Individual(sym(role), ROLE_KIND, said, roles[role].hear))
    return roles, individuals


def _individuals(data: Mapping[str, Any]) -> list[Individual]:
    out: list[Individual] = []
    for label, where, table in _entries(data, "individuals", _INDIVIDUAL_KEYS):
        term = _parse(_get(table, "term", str, where, label), f"{where}.term")
        say = _get(table, "say", str, where, label)
        hear = _phrases(_strings(table, "hear", where, [say]))
        preps = _get(table, "prepositions", dict, where, {})
        if not all(isinstance(k, str) and isinstance(v, str) and len(words_of(k)) == 1
                   and len(words_of(v)) == 1 for k, v in preps.items()):
            raise LexiconError(f"{where}.prepositions: expected one word for another, "
                               f"e.g. {{ in = \"at\" }}")
        out.append(Individual(term, _get(table, "kind", str, where, "thing"), say, hear,
                              tuple((k.lower(), v) for k, v in preps.items())))
    return out


def _acts(data: Mapping[str, Any]) -> list[ActEntry]:
    out: list[ActEntry] = []
    for label, where, table in _entries(data, "acts", _ACT_KEYS):
        pattern, slots, kinds = _pattern(label, table, where)
        verb = _maybe(table, "verb", str, where)
        if verb is None or len(words_of(verb)) != 1:
            raise LexiconError(f"{where}.verb: one verb lemma is needed, e.g. verb = \"go\"")
        n = len(slots)
        rest = _template(_get(table, "rest", str, where, ""), f"{where}.rest", n)
        past = table.get("past_rest")
        past_rest = rest if past is None else _template(past, f"{where}.past_rest", n)
        commands = _templates(table, "commands", where, n)
        out.append(ActEntry(label, pattern, slots, kinds, verb=words_of(verb)[0].lower(),
                            rest=rest, past_rest=past_rest,
                            report=_get(table, "report", bool, where, True), commands=commands))
    return out


def _states(data: Mapping[str, Any]) -> list[StateEntry]:
    out: list[StateEntry] = []
    for label, where, table in _entries(data, "states", _STATE_KEYS):
        pattern, slots, kinds = _pattern(label, table, where)
        n = len(slots)
        say = _maybe(table, "say", str, where)
        if say is None:
            raise LexiconError(f"{where}.say: the sentence the agent says is needed")
        negative = _maybe(table, "negative", str, where)
        past = _maybe(table, "past", str, where)
        out.append(StateEntry(
            label, pattern, slots, kinds,
            say=_template(say, f"{where}.say", n),
            hear=_templates(table, "hear", where, n),
            questions=_templates(table, "question", where, n),
            negative=_optional(negative, f"{where}.negative", n),
            past=_optional(past, f"{where}.past", n),
            unique=_get(table, "unique", bool, where, False),
            excludes=tuple(_strings(table, "excludes", where)),
            report=_get(table, "report", bool, where, True),
        ))
    return out


def _words_table(data: Mapping[str, Any], key: str, defaults: Mapping[str, str]) -> dict[str, str]:
    found = {k: str(v) for k, v in _table(data, key).items()}
    _check_keys(found, defaults, key)
    return found


_QWORD = re.compile(r"\{([a-z]+|\d+)\}")


def _question_form(text: str, where: str, arity: int, placeholders: Iterable[str]) -> QuestionForm:
    """Read a question form: words, ``{0}``.. (the arguments asked about) and placeholders."""
    if not isinstance(text, str):
        raise LexiconError(f"{where}: expected a string, got {text!r}")
    allowed = tuple(placeholders)
    out: list[str | Slot | Word] = []
    pos = 0
    for m in _QWORD.finditer(text):
        out.extend(w.lower() for w in words_of(text[pos:m.start()]))
        name = m.group(1)
        if name.isdigit():
            if int(name) >= arity:
                raise LexiconError(f"{where}: {{{name}}} but what it asks about has {arity} "
                                   f"argument(s)")
            out.append(Slot(int(name)))
        elif name in allowed:
            out.append(Word(name))
        else:
            known = ", ".join("{" + a + "}" for a in allowed) or "none here"
            raise LexiconError(f"{where}: unknown placeholder {{{name}}} (known: {known})")
        pos = m.end()
    tail = text[pos:]
    if "{" in tail or "}" in tail:
        raise LexiconError(f"{where}: a brace that is not a slot like {{0}} in {text!r}")
    out.extend(w.lower() for w in words_of(tail))
    if not out:
        raise LexiconError(f"{where}: an empty question")
    return tuple(out)


def _question(name: str, table: Mapping[str, Any], where: str, states: Mapping[str, StateEntry],
              acts: Mapping[str, ActEntry]) -> Question:
    """Read a question of ``[questions]``, its target checked against the states and acts."""
    _check_keys(table, _QUESTION_KEYS, where)
    if name in BUILTIN_ASKS:
        raise LexiconError(f"{where}: {name!r} is asked by the skeleton already "
                           f"(reserved: {', '.join(BUILTIN_ASKS)})")
    state = _maybe(table, "state", str, where)
    act = _maybe(table, "act", str, where)
    about = _maybe(table, "about", str, where)
    count = _maybe(table, "count", str, where)
    reading = _maybe(table, "reading", str, where)
    given = [k for k, v in (("state", state), ("act", act), ("about", about), ("count", count),
                            ("reading", reading)) if v is not None]
    if len(given) > 1:
        raise LexiconError(f"{where}: give one of state, act, about, count or reading, not "
                           f"{' and '.join(given)}")
    arity = 0
    placeholders: tuple[str, ...] = ("names",)
    target: str | None = None
    if count is not None:  # how many instances of a state are believed
        if count not in states:
            raise LexiconError(f"{where}.count: no state {count!r}")
        answer, target = Answer.COUNT, count
    elif reading is not None:  # a reading the body gives when asked
        if not reading:
            raise LexiconError(f"{where}.reading: an empty name")
        answer, target = Answer.READING, reading
    elif about is not None:
        if about not in (Answer.NAME, Answer.NAMES):
            raise LexiconError(f"{where}.about: expected \"name\" or \"names\", got {about!r}")
        answer = Answer(about)
        arity = 1 if answer is Answer.NAME else 0
    elif act is not None:
        answer = Answer.ACT
        placeholders = ("verb", "names")
        if act and act not in acts:
            raise LexiconError(f"{where}.act: no act {act!r}")
        target = act or None
    else:
        answer = Answer.STATE
        if state and state not in states:
            raise LexiconError(f"{where}.state: no state {state!r}")
        target = state or None
        arity = len(states[state].slots) if state else 0
    forms = {k: tuple(_question_form(t, f"{where}.{k}", arity, placeholders)
                      for t in _strings(table, k, where)) for k in ("ask", "embedded")}
    replies = {k: v for k in _REPLY_KEYS if (v := _maybe(table, k, str, where)) is not None}
    help_phrase = _maybe(table, "help", str, where)
    if help_phrase is not None:
        replies["help"] = help_phrase
    return Question(name, answer, target, forms["ask"], forms["embedded"], replies)


def _questions(data: Mapping[str, Any], states: Sequence[StateEntry],
               acts: Sequence[ActEntry]) -> tuple[list[Question], str | None, str | None]:
    """The questions of ``[questions]``: its tables, or the defaults its strings configure.

    Returns them with the states and acts that answer ``where`` and ``going``.
    """
    by_state = {s.label: s for s in states}
    by_act = {a.label: a for a in acts}
    table = _table(data, "questions")
    own = any(isinstance(v, dict) for v in table.values())
    out: list[Question] = []
    for name, value in table.items():
        where = f"questions.{name}"
        if isinstance(value, dict):
            out.append(_question(name, value, where, by_state, by_act))
            continue
        if name not in DEFAULT_QUESTIONS:
            raise LexiconError(f"{where}: expected a table (a string names the state or act of "
                               f"a default question: {', '.join(DEFAULT_QUESTIONS)})")
        if not isinstance(value, str):
            raise LexiconError(f"{where}: expected a string, got {value!r}")
        if name == "where" and value not in by_state:
            raise LexiconError(f"{where}: no state {value!r}")
        if name == "going" and value not in by_act:
            raise LexiconError(f"{where}: no act {value!r}")
    if not own:
        out = default_questions(table.get("where"), table.get("going"), states, acts)
    where_state = next((q.target for q in out if q.name == "where"), None)
    going_act = next((q.target for q in out if q.name == "going"), None)
    return out, where_state, going_act


def default_questions(where: str | None, going: str | None, states: Sequence[StateEntry],
                      acts: Sequence[ActEntry]) -> list[Question]:
    """The questions of a lexicon that declares none.

    ``DEFAULT_QUESTIONS``, "Where are you?" answered by the state ``where`` and "Where are
    you going?" by the act ``going``.
    """
    by_state = {s.label: s for s in states}
    by_act = {a.label: a for a in acts}
    given = {"where": ("state", where or ""), "going": ("act", going or "")}
    return [_question(name, {**default, given[name][0]: given[name][1]}, f"questions.{name}",
                      by_state, by_act) for name, default in DEFAULT_QUESTIONS.items()]


def read_tables(data: Mapping[str, Any], source: str) -> LexiconTables:
    """Read the tables of a TOML document as the arguments of a :class:`Lexicon`."""
    _check_keys(data, _TOP, source)
    names = _table(data, "names")
    _check_keys(names, _NAMES_KEYS, "names")
    names_kind = _get(names, "kind", str, "names", "name")
    words = _table(data, "words")
    _check_keys(words, _WORDS_KEYS, "words")
    roles, role_individuals = _roles(data, names_kind)
    individuals = role_individuals + _individuals(data)
    acts = _acts(data)
    states = _states(data)
    logic = _words_table(data, "logic", DEFAULT_LOGIC)
    reports = _words_table(data, "reports", DEFAULT_REPORTS)
    questions, where, going = _questions(data, states, acts)
    return LexiconTables(
        acts=acts, states=states, individuals=individuals, roles=roles, names_kind=names_kind,
        logic=logic, reports=reports, where=where, going=going, questions=questions,
        names_article=_get(names, "article", str, "names", ""),
        unknown_name=_maybe(names, "unknown", str, "names"),
        unknown_after=tuple(w.lower() for w in _strings(names, "after", "names")),
        task_words=tuple(w.lower() for w in _strings(words, "task", "words")),
        source=source,
    )
