"""The grammar built from a lexicon: its rules, and the tables their names index.

The grammar is the sentence skeleton ``english.lark`` (package data) followed by rules
built from the lexicon: one rule for every way of saying an act, a state or an argument.
Each built rule's name indexes a table (which entry, which slots in which order), so a
parse tree is turned into terms by table look-up; nothing is evaluated.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from functools import cache
from importlib.resources import files

from sneps.english.entries import ActEntry, Answer, Entry, Question, QuestionForm, StateEntry, Word
from sneps.english.lexicon import Lexicon
from sneps.english.templates import ACT_KIND, NUMBER_KIND, Slot, Template
from sneps.english.words import words_of
from sneps.terms import Term

__all__ = ["NAME", "SLOTS", "AskRule", "BuiltGrammar", "BuiltRule", "Definition", "Group", "Lit",
           "Subject", "static_grammar"]


class Group(StrEnum):
    """The groups of built rules the skeleton refers to."""

    ACT_CMD = "act_cmd"        #: an act as commanded: "go to {0}"
    ACT_ING = "act_ing"        #: an act in its -ing form: "going to {0}"
    STATE_STMT = "state_stmt"  #: a state as the user states it: "you are in {0}"
    STATE_Q = "state_q"        #: a state asked about: "are you in {0}"
    QUESTION = "lexicon_q"     #: a question of the lexicon: "where are you"
    EMBEDDED = "lexicon_qe"    #: one embedded: "(tell me) where you are"


class Lit(str):
    """A word of a built rule (a literal, lowercase), as against the name of a rule."""

    __slots__ = ()


#: The terminal of a name of the run, in a grammar built with its names apart: the parser is
#: given it for each word that is a name (a name lark would never give a word of its own).
NAME = "$NAME"


#: The rules the skeleton leaves to the built grammar, which always defines each.
SLOTS = (*Group, "subject", "count_q", "_task_word", "_ing_verb")

_NOTHING = Lit("{nothing}")  # a literal no input word can be (the splitter drops braces)

#: A symbol of a built rule: a word (:class:`Lit`) or the name of a rule.
Symbol = str

#: A built rule as its parser takes it: the rule's name, its priority (lark's ``name.2``), and
#: its alternatives, each a sequence of symbols.
Definition = tuple[str, int | None, tuple[tuple[Symbol, ...], ...]]


def _word(word: str) -> Lit:
    """The literal of ``word``, lowercase."""
    return Lit(word.lower())


def _lit(word: str) -> str:
    """The lark literal of ``word``, lowercase."""
    return '"' + word.lower().replace("\\", "\\\\").replace('"', '\\"') + '"'


def _said(symbol: Symbol) -> str:
    """A symbol as the grammar text writes it."""
    if symbol == NAME:
        return "NAME"
    return _lit(symbol) if isinstance(symbol, Lit) else symbol


@dataclass(frozen=True)
class BuiltRule:
    """A built rule: the term it makes from its children (slot values in text order)."""

    entry: Entry | None       # None for an argument phrase
    order: tuple[int, ...]     # the slot index of each child
    term: Term | None = None   # an argument phrase's term
    role: str | None = None    # a role's phrase: the role (its term is the name that plays it)
    named: bool = False        # the phrase of any name of the run, its word the child (NAME)


@dataclass(frozen=True)
class AskRule:
    """A built rule of a question of the lexicon: the question, and its children's slots."""

    question: Question
    order: tuple[int, ...]


@dataclass(frozen=True)
class Subject:
    """What "How is the battery?" asks about: the subject's words and the states said of it."""

    words: tuple[str, ...]
    states: tuple[StateEntry, ...]


# Subjects that name nothing to ask about ("there is an explosion", "you are in Z4": the
# agent itself is asked about by "How are you?").
_NO_SUBJECT = frozenset({"there", "it", "you", "i", "something", "we", "they", "this", "that"})


class BuiltGrammar:
    """The grammar of one lexicon: its text and the tables its rules index.

    With ``names_apart``, the names of the run are not in it: a name is the terminal
    :data:`NAME` (with the names' article before it, or not), and every role of the lexicon
    has its phrases, in the order of ``roles`` (default: the lexicon's); which name a rule
    means is the run's to say (:attr:`BuiltRule.named`, :attr:`BuiltRule.role`). So one such
    grammar serves every run whose names are words of their own.
    """

    def __init__(self, lexicon: Lexicon, names_apart: bool = False,
                 roles: Sequence[str] | None = None) -> None:
        self.lexicon = lexicon
        self.names_apart = names_apart
        self._roles = list(lexicon.roles) if roles is None else list(roles)
        self.rules: dict[str, BuiltRule] = {}
        self.subjects: dict[str, Subject] = {}
        self.asks: dict[str, AskRule] = {}
        self.counts: dict[str, StateEntry] = {}  # "how many zones are cleared": the state
        self._verb_rules: dict[str | None, str] = {}
        # The first word of each way to command an act ("clear" -> Clear-field), for the
        # reply to a command that is not understood ("Clear Z1.").
        self.verbs: dict[str, list[ActEntry]] = {}
        self.lines: list[str] = []
        self.definitions: list[Definition] = []  # the same rules, for the parser to take
        self._kinds: dict[str, str] = {}
        self._seen: set[tuple[str, tuple[str, ...]]] = set()
        self._build()

    def _nonterminal(self, kind: str, form: str | None) -> str:
        if kind == ACT_KIND:
            return Group.ACT_ING if form in ("progressive", "gerund") else Group.ACT_CMD
        if kind == NUMBER_KIND:  # the skeleton's: any number of digits
            return "number"
        name = self._kinds.get(kind)
        if name is None:
            name = f"arg_{len(self._kinds)}"
            self._kinds[kind] = name
        return name

    def _alternative(self, group: str, prefix: str, entry: Entry | None, t: Template,
                     term: Term | None = None, derived: bool = False,
                     role: str | None = None) -> str | None:
        parts: list[Symbol] = []
        order: list[int] = []
        key: list[str] = []
        for piece in t:
            if isinstance(piece, Slot):
                assert entry is not None
                nt = self._nonterminal(entry.kinds[piece.index], piece.form)
                parts.append(nt)
                order.append(piece.index)
                key.append("<" + nt + ">")
            elif piece == NAME:
                parts.append(NAME)
                key.append(NAME)
            else:
                for w in words_of(piece):
                    parts.append(_word(w))
                    key.append(w.lower())
        if not parts:
            return None
        seen = (group, tuple(key))
        if seen in self._seen:  # the first entry to claim a phrase keeps it
            return None
        self._seen.add(seen)
        name = f"{prefix}_{len(self.rules)}"
        self.rules[name] = BuiltRule(entry, tuple(order), term, role, named=NAME in parts)
        # A phrase without slots beats one with slots ("go to the parking zone" is Park,
        # not Goto(the parking zone)); a state asked about beats an act ("Are you looking at
        # Z3?" asks whether the robot faces Z3, not whether it is turning).
        priority = 2 if not order and entry is not None else None
        if group == Group.STATE_Q:
            priority = 3 if not order else 1
        if derived:  # a form made from a command yields to every phrase said as written
            priority = -1
        self._define(name, [parts], priority)
        return name

    def _define(self, name: str, alternatives: Sequence[Sequence[Symbol]],
                priority: int | None = None) -> None:
        """Add the rule ``name``: its line of the grammar text, and its definition."""
        said = " | ".join(" ".join(_said(s) for s in alt) for alt in alternatives)
        self.lines.append(f"{name}{'' if priority is None else f'.{priority}'}: {said}")
        self.definitions.append((name, priority, tuple(tuple(alt) for alt in alternatives)))

    def _group(self, group: str, names: Sequence[str | None]) -> None:
        alts = [[n] for n in names if n is not None]
        self._define(group, alts or [[_NOTHING]])

    def _build(self) -> None:
        cmds, ings = self._acts()
        stmts, questions = self._states()
        self._group(Group.ACT_CMD, cmds)
        self._group(Group.ACT_ING, ings)
        self._group(Group.STATE_STMT, stmts)
        self._group(Group.STATE_Q, questions)
        self._verbs_asked()
        self._subjects()
        self._questions()
        self._counts()
        self._task_words()
        self._arguments()

    def _acts(self) -> tuple[list[str | None], list[str | None]]:
        """The rules of each act as commanded and in its -ing form."""
        cmds: list[str | None] = []
        ings: list[str | None] = []
        lex = self.lexicon
        for act in lex.acts:
            for said in act.heard_phrases("base"):
                for t in lex.preposition_variants(said, act.kinds):
                    cmds.append(self._alternative(Group.ACT_CMD, "ac", act, t))
                if said and isinstance(said[0], str):
                    entries = self.verbs.setdefault(said[0].lower(), [])
                    if act not in entries:
                        entries.append(act)
            for said in act.heard_phrases("progressive"):
                for t in lex.preposition_variants(said, act.kinds):
                    ings.append(self._alternative(Group.ACT_ING, "ag", act, t))
        for act in self.lexicon.acts:  # after every act's own phrases: "moving to z3", "recharging"
            for t in act.commands_in("progressive"):
                ings.append(self._alternative(Group.ACT_ING, "ag", act, t, derived=True))
        return cmds, ings

    def _states(self) -> tuple[list[str | None], list[str | None]]:
        """The rules of each state as stated ("you are in {0}", "in {0}") and asked."""
        stmts: list[str | None] = []
        questions: list[str | None] = []
        lex = self.lexicon
        for state in lex.states:
            for said in state.statements():
                for t in lex.preposition_variants(said, state.kinds):
                    stmts.append(self._alternative(Group.STATE_STMT, "ss", state, t))
                    low = [p.lower() if isinstance(p, str) else p for p in t[:2]]
                    if low == ["you", "are"] and len(t) > 2:  # "if in z4"
                        stmts.append(self._alternative(Group.STATE_STMT, "ss", state, t[2:]))
            for asked in state.question_forms():
                for t in lex.preposition_variants(asked, state.kinds):
                    questions.append(self._alternative(Group.STATE_Q, "sq", state, t))
        return stmts, questions

    def _arguments(self) -> None:
        """The rules of the phrases for each kind of argument the acts and states take."""
        by_kind: dict[str, list[str | None]] = {k: [] for k in self._kinds}
        lex = self.lexicon
        phrases = (lex.phrases(names=[NAME], roles=self._roles) if self.names_apart
                   else lex.phrases())
        for phrase in phrases:
            if phrase.kind in self._kinds:
                # apart from the run's names, the term of a name or a role is the run's
                run_says = self.names_apart and (phrase.role is not None or NAME in phrase.words)
                by_kind[phrase.kind].append(
                    self._alternative(self._kinds[phrase.kind], "an", None, phrase.words,
                                      None if run_says else phrase.term, role=phrase.role)
                )
        for kind, nt in list(self._kinds.items()):
            self._group(nt, by_kind.get(kind, []))

    def _verbs_asked(self) -> None:
        """The first words of every -ing phrase ("Stop searching.")."""
        lex = self.lexicon
        ing = {_word(str(t[0])) for act in lex.acts
               for t in (*act.heard_phrases("progressive"), *act.commands_in("progressive"))
               if t and isinstance(t[0], str)}
        self._define("_ing_verb", [[w] for w in sorted(ing, key=_lit)] or [[_NOTHING]])

    def _subjects(self) -> None:
        """"How is the battery?": the subjects of the states, each with the states said of it."""
        by_subject: dict[tuple[str, ...], list[StateEntry]] = {}
        for state in self.lexicon.states:
            if state.slots:
                continue
            for subject in state.subjects():
                if subject[-1] in _NO_SUBJECT or subject[0] in _NO_SUBJECT:
                    continue
                entries = by_subject.setdefault(subject, [])
                if state not in entries:
                    entries.append(state)
        alts: list[str] = []
        for subject, entries in by_subject.items():
            name = f"sj_{len(self.subjects)}"
            self.subjects[name] = Subject(subject, tuple(entries))
            self._define(name, [[_word(w) for w in subject]])
            alts.append(name)
        self._group("subject", alts)

    def _ing_verbs(self, label: str | None) -> str:
        """The rule of the -ing verbs of act ``label`` ({verb} in a question), by name."""
        made = self._verb_rules.get(label)
        if made is not None:
            return made
        going: list[Lit] = []
        for act in self.lexicon.acts:
            if act.label == label:
                for t in (*act.heard_phrases("progressive"), *act.commands_in("progressive")):
                    if t and isinstance(t[0], str) and _word(t[0]) not in going:
                        going.append(_word(t[0]))
        name = f"_qv_{len(self._verb_rules)}"
        self._verb_rules[label] = name
        self._define(name, [[w] for w in going] or [[_NOTHING]])
        return name

    def _question_rule(self, group: str, q: Question, form: QuestionForm) -> str:
        lex = self.lexicon
        parts: list[Symbol] = []
        order: list[int] = []
        for piece in form:
            if isinstance(piece, Slot):
                if q.answer is Answer.STATE and q.target is not None:
                    state = lex.state_named(q.target)
                    assert state is not None
                    kind = state.kinds[piece.index]
                else:
                    kind = lex.names_kind
                parts.append(self._nonterminal(kind, piece.form))
                order.append(piece.index)
            elif isinstance(piece, Word) and piece.name == "verb":
                parts.append(self._ing_verbs(q.target))
            elif isinstance(piece, Word):  # {names}: the names' kind in the plural
                parts.extend(self._names_plural())
            else:
                parts.append(_word(piece))
        name = f"qa_{len(self.asks)}"
        self.asks[name] = AskRule(q, tuple(order))
        self._define(name, [parts])
        return name

    def _names_plural(self) -> list[Lit]:
        """The literals of the names' kind in the plural ("zones")."""
        plural = [w.lower() for w in words_of(self.lexicon.names_kind)]
        plural[-1] = plural[-1] + ("es" if plural[-1].endswith(("s", "x", "ch", "sh")) else "s")
        return [_word(w) for w in plural]

    def _counts(self) -> None:
        """"How many zones are cleared?": each state of one name said "{0} is ...", counted.

        A state a question of the lexicon counts already (``count``) is asked by that one.
        """
        lex = self.lexicon
        taken = {q.target for q in lex.questions.values() if q.answer is Answer.COUNT}
        alts: list[str] = []
        seen: set[tuple[str, ...]] = set()
        for state in lex.states:
            if len(state.slots) != 1 or state.kinds[0] != lex.names_kind or state.label in taken:
                continue
            for t in state.statements():
                if not isinstance(t[0], Slot) or not all(isinstance(p, str) for p in t[1:]):
                    continue
                words = [w.lower() for p in t[1:] if isinstance(p, str) for w in words_of(p)]
                if len(words) < 2 or words[0] != "is" or tuple(words[1:]) in seen:
                    continue
                seen.add(tuple(words[1:]))
                name = f"cq_{len(self.counts)}"
                self.counts[name] = state
                self._define(name, [[*self._names_plural(), Lit("are"),
                                     *(_word(w) for w in words[1:])]])
                alts.append(name)
        self._group("count_q", alts)

    def _questions(self) -> None:
        """The questions of the lexicon, asked straight and embedded ("tell me where you are")."""
        direct: list[str | None] = []
        embedded: list[str | None] = []
        for q in self.lexicon.questions.values():
            direct.extend(self._question_rule(Group.QUESTION, q, f) for f in q.ask)
            embedded.extend(self._question_rule(Group.EMBEDDED, q, f) for f in q.embedded)
        self._group(Group.QUESTION, direct)
        self._group(Group.EMBEDDED, embedded)

    def _task_words(self) -> None:
        """The lexicon's words for the task ("Stop the mission.", "What is your mission?")."""
        alts = [[_word(w) for w in words_of(t)] for t in self.lexicon.task_words]
        self._define("_task_word", [a for a in alts if a] or [[_NOTHING]])

    def text(self) -> str:
        """Return the whole grammar: the skeleton and the built rules."""
        built = "\n".join(self.lines)
        declared = "%declare NAME\n" if self.names_apart else ""
        return static_grammar() + "\n// ---- built from the lexicon\n" + declared + built + "\n"


@cache
def static_grammar() -> str:
    """Return the sentence skeleton, ``english.lark``."""
    return files("sneps.english").joinpath("english.lark").read_text(encoding="utf-8")


