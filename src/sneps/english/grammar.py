"""English in: a sentence -> a command, knowledge, a question, or a polite refusal.

The grammar is the sentence skeleton ``english.lark`` (package data) followed by rules built
from the lexicon: one rule for every way of saying an act, a state or an argument. Each
built rule's name indexes a table of the parser (which entry, which slots in which order),
so the tree is turned into terms by table look-up; nothing is evaluated. The parser is
Earley (the lexicon's phrases overlap freely) over whole words, and is built once per
lexicon, on first use.

>>> from sneps.english import Lexicon, understand
>>> lex = Lexicon.loads('[acts.Goto]\\nargs = ["name"]\\nverb = "go"\\nrest = "to {0}"')
>>> understand("Go to Z3 now.", lex.with_names({}, names=["Z3"]))
Perform(act=<App Goto(Z3)>, urgent=True)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from importlib.resources import files
from typing import Any

from lark import Lark, Token, Transformer, Tree
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from sneps.english.lexicon import (
    ACT_KIND,
    ActEntry,
    Lexicon,
    Slot,
    StateEntry,
    Template,
    _Entry,
    join_and,
    words_of,
)
from sneps.terms import Term, app, entail

__all__ = [
    "Ask",
    "NotUnderstood",
    "Perform",
    "StopCommand",
    "Tell",
    "Understood",
    "grammar_text",
    "understand",
]


# --------------------------------------------------------------------------- results


@dataclass(frozen=True)
class Perform:
    """A command: perform ``act`` (``urgent``: "Go to Z3 now.")."""

    act: Term
    urgent: bool = False


@dataclass(frozen=True)
class StopCommand:
    """"Stop." / "Stop what you are doing."."""


@dataclass(frozen=True)
class Tell:
    """Knowledge told: the propositions to believe (rules or ``Holds(...)`` beliefs), and the
    sentence they were told in."""

    terms: tuple[Term, ...]
    text: str


@dataclass(frozen=True)
class Ask:
    """A question (or a word to the agent that it answers, like "Help." or "Thanks."). Its
    ``kind``:

    - ``"where"``: "Where are you?"; ``"going"``: "Where are you going?";
    - ``"doing"``: "What are you doing?"; ``"doing-act"``: "Are you searching?" (``term``:
      the act);
    - ``"yes-no"``: "Is the battery low?" (``term``: the state asked about);
    - ``"why"``: "Why are you going to Z3?" (``term``: the act; None for "Why?", about what
      is being done); ``"why-did"``: "Why did you go to Z3?" (``term``: the act);
    - ``"how"``: "How is the battery?" (``subject``: its words, ``terms``: the states said
      of that subject);
    - ``"goal"``: "What are you trying to do?"; ``"done"``: "Are you done?";
    - ``"where-is"``: "Where is the recharging station?" (``term``: the name);
      ``"names"``: "What zones do you know?";
    - ``"status"``: "How are you?"; ``"help"``: "Help.", "What can you do?";
      ``"hello"``: "Hello."; ``"thanks"``: "Thank you."."""

    kind: str
    term: Term | None = None
    terms: tuple[Term, ...] = ()
    subject: str = ""


@dataclass(frozen=True)
class NotUnderstood:
    """A sentence that was not understood; ``message`` is the reply, naming the word or the
    phrase at fault."""

    message: str


Understood = Perform | StopCommand | Tell | Ask | NotUnderstood


# --------------------------------------------------------------------------- building the grammar

_NOTHING = '"{nothing}"'  # a literal no input word can be (the splitter drops braces)


def _lit(word: str) -> str:
    return '"' + word.lower().replace("\\", "\\\\").replace('"', '\\"') + '"'


@dataclass(frozen=True)
class _Rule:
    """A built rule: the term it makes from its children (slot values in text order)."""

    entry: _Entry | None       # None for an argument phrase
    order: tuple[int, ...]     # the slot index of each child
    term: Term | None = None   # an argument phrase's term


@dataclass(frozen=True)
class _Subject:
    """What "How is the battery?" asks about: the subject's words and the states said of it."""

    words: tuple[str, ...]
    states: tuple[StateEntry, ...]


# Subjects that name nothing to ask about ("there is an explosion", "you are in Z4": the
# agent itself is asked about by "How are you?").
_NO_SUBJECT = frozenset({"there", "it", "you", "i", "something", "we", "they", "this", "that"})


class _Grammar:
    """The grammar of one lexicon: its text and the tables its rules index."""

    def __init__(self, lexicon: Lexicon) -> None:
        self.lexicon = lexicon
        self.rules: dict[str, _Rule] = {}
        self.subjects: dict[str, _Subject] = {}
        # The first word of each way to command an act ("clear" -> Clear-field), for the
        # reply to a command that is not understood ("Clear Z1.").
        self.verbs: dict[str, list[ActEntry]] = {}
        self.lines: list[str] = []
        self._kinds: dict[str, str] = {}
        self._seen: set[tuple[str, tuple[str, ...]]] = set()
        self._build()

    def _nonterminal(self, kind: str, form: str | None) -> str:
        if kind == ACT_KIND:
            return "act_ing" if form in ("progressive", "gerund") else "act_cmd"
        name = self._kinds.get(kind)
        if name is None:
            name = f"arg_{len(self._kinds)}"
            self._kinds[kind] = name
        return name

    def _alternative(self, group: str, prefix: str, entry: _Entry | None, t: Template,
                     term: Term | None = None, derived: bool = False) -> str | None:
        parts: list[str] = []
        order: list[int] = []
        key: list[str] = []
        for piece in t:
            if isinstance(piece, Slot):
                assert entry is not None
                nt = self._nonterminal(entry.kinds[piece.index], piece.form)
                parts.append(nt)
                order.append(piece.index)
                key.append("<" + nt + ">")
            else:
                for w in words_of(piece):
                    parts.append(_lit(w))
                    key.append(w.lower())
        if not parts:
            return None
        seen = (group, tuple(key))
        if seen in self._seen:  # the first entry to claim a phrase keeps it
            return None
        self._seen.add(seen)
        name = f"{prefix}_{len(self.rules)}"
        self.rules[name] = _Rule(entry, tuple(order), term)
        # A phrase without slots beats one with slots ("go to the parking zone" is Park,
        # not Goto(the parking zone)); a state asked about beats an act ("Are you looking at
        # Z3?" asks whether the robot faces Z3, not whether it is turning).
        priority = ".2" if not order and entry is not None else ""
        if group == "state_q":
            priority = ".3" if not order else ".1"
        if derived:  # a form made from a command yields to every phrase said as written
            priority = ".-1"
        self.lines.append(f"{name}{priority}: {' '.join(parts)}")
        return name

    def _group(self, group: str, names: Sequence[str | None]) -> None:
        alts = [n for n in names if n is not None]
        self.lines.append(f"{group}: " + (" | ".join(alts) if alts else _NOTHING))

    def _build(self) -> None:
        lex = self.lexicon
        cmds: list[str | None] = []
        ings: list[str | None] = []
        for act in lex.acts:
            for t in act.heard_phrases("base"):
                cmds.append(self._alternative("act_cmd", "ac", act, t))
                if t and isinstance(t[0], str):
                    entries = self.verbs.setdefault(t[0].lower(), [])
                    if act not in entries:
                        entries.append(act)
            for t in act.heard_phrases("progressive"):
                ings.append(self._alternative("act_ing", "ag", act, t))
        for act in lex.acts:  # after every act's own phrases: "moving to z3", "recharging"
            for t in act.commands_in("progressive"):
                ings.append(self._alternative("act_ing", "ag", act, t, derived=True))
        stmts: list[str | None] = []
        questions: list[str | None] = []
        for state in lex.states:
            for t in state.statements():
                stmts.append(self._alternative("state_stmt", "ss", state, t))
                low = [p.lower() if isinstance(p, str) else p for p in t[:2]]
                if low == ["you", "are"] and len(t) > 2:  # "if in z4"
                    stmts.append(self._alternative("state_stmt", "ss", state, t[2:]))
            for t in state.question_forms():
                questions.append(self._alternative("state_q", "sq", state, t))
        self._group("act_cmd", cmds)
        self._group("act_ing", ings)
        self._group("state_stmt", stmts)
        self._group("state_q", questions)
        self._build_questions()
        by_kind: dict[str, list[str | None]] = {k: [] for k in self._kinds}
        for phrase in lex.phrases():
            if phrase.kind in self._kinds:
                by_kind[phrase.kind].append(
                    self._alternative(self._kinds[phrase.kind], "an", None, phrase.words, phrase.term)
                )
        for kind, nt in list(self._kinds.items()):
            self._group(nt, by_kind.get(kind, []))

    def _build_questions(self) -> None:
        lex = self.lexicon
        # "Where are you going?" and the verbs of the act that answers it: "heading", ...
        going: list[str] = []
        for act in lex.acts:
            if act.label == lex.going:
                for t in (*act.heard_phrases("progressive"), *act.commands_in("progressive")):
                    if t and isinstance(t[0], str) and _lit(t[0]) not in going:
                        going.append(_lit(t[0]))
        self.lines.append("_going_verb: " + (" | ".join(going) if going else _NOTHING))
        ing = {_lit(str(t[0])) for act in lex.acts
               for t in (*act.heard_phrases("progressive"), *act.commands_in("progressive"))
               if t and isinstance(t[0], str)}
        self.lines.append("_ing_verb: " + (" | ".join(sorted(ing)) if ing else _NOTHING))
        # "How is the battery?": the subjects of the states, each with the states said of it.
        by_subject: dict[tuple[str, ...], list[StateEntry]] = {}
        for state in lex.states:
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
            self.subjects[name] = _Subject(subject, tuple(entries))
            self.lines.append(f"{name}: {' '.join(_lit(w) for w in subject)}")
            alts.append(name)
        self._group("subject", alts)
        # "Where is the recharging station?", "What zones do you know?"
        place = self._kinds.get(lex.names_kind)
        self.lines.append("place: " + (place if place is not None and lex.names else _NOTHING))
        plural = [w.lower() for w in words_of(lex.names_kind)]
        if plural:
            plural[-1] = plural[-1] + ("es" if plural[-1].endswith(("s", "x", "ch", "sh")) else "s")
        self.lines.append("_names: " + (" ".join(_lit(w) for w in plural) if plural else _NOTHING))

    def text(self) -> str:
        return _static_grammar() + "\n// ---- built from the lexicon\n" + "\n".join(self.lines) + "\n"


@cache
def _static_grammar() -> str:
    return files("sneps.english").joinpath("english.lark").read_text(encoding="utf-8")


def grammar_text(lexicon: Lexicon) -> str:
    """The whole grammar for ``lexicon`` (the skeleton and the built rules), for reading."""
    return _parser(lexicon).grammar.text()


# --------------------------------------------------------------------------- the tree -> terms


class _Build(Transformer[Token, Any]):
    def __init__(self, grammar: _Grammar) -> None:
        super().__init__()
        self.g = grammar
        self.lex = grammar.lexicon

    def __default__(self, data: str, children: list[Any], meta: Any) -> Any:
        subject = self.g.subjects.get(str(data))
        if subject is not None:
            return subject
        rule = self.g.rules.get(str(data))
        if rule is None:
            # a group (act_cmd, arg_0, ...) passes its one child through
            if len(children) == 1:
                return children[0]
            return Tree(data, children, meta)
        if rule.entry is None:
            return rule.term
        args: list[Term | None] = [None] * len(rule.entry.slots)
        for index, value in zip(rule.order, children, strict=True):
            args[index] = value
        return rule.entry.build([a for a in args if a is not None])

    # commands
    def perform(self, ch: list[Any]) -> Perform:
        return Perform(ch[0])

    def perform_urgent(self, ch: list[Any]) -> Perform:
        return Perform(ch[0], urgent=True)

    def acts_cmd(self, ch: list[Any]) -> Term:
        if len(ch) == 1:
            one: Term = ch[0]
            return one
        return app(self.lex.logic["sequence"], *ch)

    def stop(self, ch: list[Any]) -> StopCommand:
        return StopCommand()

    def stop_one(self, ch: list[Any]) -> NotUnderstood:
        doing = (self.lex.describe_act(ch[0], "gerund") if ch else None) or "one act"
        return NotUnderstood(f'I cannot stop only {doing}: "Stop." stops everything I am doing.')

    def do_not(self, ch: list[Any]) -> NotUnderstood:
        doing = self.lex.describe_act(ch[0], "gerund") or "it"
        return NotUnderstood(f"I cannot be told not to do something. Tell me what has higher priority "
                             f"than {doing} instead.")

    # knowledge
    def higher(self, ch: list[Any]) -> list[Term]:
        return [self.lex.priority_term(ch[0], b) for b in ch[1]]

    def lower(self, ch: list[Any]) -> list[Term]:
        return [self.lex.priority_term(b, ch[0]) for b in ch[1]]

    def acts_ing(self, ch: list[Any]) -> list[Term]:
        return list(dict.fromkeys(ch))

    def abort(self, ch: list[Any]) -> list[Term]:
        return [self.lex.abort_term()]

    def one_condition(self, ch: list[Any]) -> tuple[str, list[Term]]:
        return ("or", ch)

    def all_conditions(self, ch: list[Any]) -> tuple[str, list[Term]]:
        return ("and", ch)

    def any_condition(self, ch: list[Any]) -> tuple[str, list[Term]]:
        return ("or", ch)

    def tell_plain(self, ch: list[Any]) -> tuple[Term, ...]:
        return tuple(ch[0])

    def tell_if(self, ch: list[Any]) -> tuple[Term, ...]:
        (kind, ants), cqs = ch
        return tuple(entail(ants, [c], kind) for c in cqs)

    def tell_if_after(self, ch: list[Any]) -> tuple[Term, ...]:
        cqs, (kind, ants) = ch
        return tuple(entail(ants, [c], kind) for c in cqs)

    def tell_policy(self, ch: list[Any]) -> tuple[Term, ...]:
        state, act = ch
        return (app(self.lex.logic["policy"], state, act),)

    def tell_policy_after(self, ch: list[Any]) -> tuple[Term, ...]:
        act, state = ch
        return (app(self.lex.logic["policy"], state, act),)

    # questions
    def ask_where(self, ch: list[Any]) -> Ask:
        return Ask("where")

    def ask_doing(self, ch: list[Any]) -> Ask:
        return Ask("doing")

    def ask_yes_no(self, ch: list[Any]) -> Ask:
        return Ask("yes-no", ch[0])

    def ask_why(self, ch: list[Any]) -> Ask:
        return Ask("why", ch[0])

    def ask_why_now(self, ch: list[Any]) -> Ask:
        return Ask("why")

    def ask_why_did(self, ch: list[Any]) -> Ask:
        return Ask("why-did", ch[0])

    def ask_going(self, ch: list[Any]) -> Ask:
        return Ask("going")

    def ask_doing_act(self, ch: list[Any]) -> Ask:
        return Ask("doing-act", ch[0])

    def ask_how(self, ch: list[Any]) -> Ask:
        subject: _Subject = ch[0]
        return Ask("how", terms=tuple(e.pattern for e in subject.states), subject=" ".join(subject.words))

    def ask_goal(self, ch: list[Any]) -> Ask:
        return Ask("goal")

    def ask_done(self, ch: list[Any]) -> Ask:
        return Ask("done")

    def ask_where_is(self, ch: list[Any]) -> Ask:
        return Ask("where-is", ch[0])

    def ask_names(self, ch: list[Any]) -> Ask:
        return Ask("names")

    def ask_status(self, ch: list[Any]) -> Ask:
        return Ask("status")

    def ask_help(self, ch: list[Any]) -> Ask:
        return Ask("help")

    def ask_hello(self, ch: list[Any]) -> Ask:
        return Ask("hello")

    def ask_thanks(self, ch: list[Any]) -> Ask:
        return Ask("thanks")

    def start(self, ch: list[Any]) -> Any:
        return ch[0]


# --------------------------------------------------------------------------- the parser


class _Parser:
    def __init__(self, lexicon: Lexicon) -> None:
        self.grammar = _Grammar(lexicon)
        self.lark = Lark(self.grammar.text(), parser="earley", lexer="basic", start="start")
        self.vocabulary = frozenset(
            str(t.pattern.value) for t in self.lark.terminals if t.pattern.type == "str"
        )
        self.build = _Build(self.grammar)
        # What each text was understood as: an Earley parse with this grammar takes some
        # milliseconds, and users say the same few sentences again and again.
        self.understood: dict[str, Understood] = {}


_UNDERSTOOD_LIMIT = 10_000  # texts remembered per lexicon


def _parser(lexicon: Lexicon) -> _Parser:
    cached = lexicon.parser_cache
    if isinstance(cached, _Parser):
        return cached
    made = _Parser(lexicon)
    lexicon.parser_cache = made
    return made


def _quote(words: Sequence[str]) -> str:
    return '"' + " ".join(words) + '"'


def understand(text: str, lexicon: Lexicon) -> Understood:
    """What ``text`` says, as a :class:`Perform`, :class:`StopCommand`, :class:`Tell`,
    :class:`Ask` or :class:`NotUnderstood`. Case, punctuation and spacing do not matter.
    Never raises on any text."""
    try:
        remembered = _parser(lexicon).understood
        found = remembered.get(text)
        if found is None:
            found = _understand(text, lexicon)
            if len(remembered) < _UNDERSTOOD_LIMIT:
                remembered[text] = found
        return found
    except Exception:  # a bug must not reach the user: say so plainly
        return NotUnderstood("I do not understand that.")


# Contractions, said in full before the words are looked up ("what's" is "what is"); a
# lexicon that has the contracted word itself keeps it.
_CONTRACTIONS: dict[str, tuple[str, ...]] = {
    "what's": ("what", "is"), "where's": ("where", "is"), "how's": ("how", "is"),
    "who's": ("who", "is"), "that's": ("that", "is"), "it's": ("it", "is"),
    "what're": ("what", "are"), "where're": ("where", "are"), "you're": ("you", "are"),
    "i'm": ("i", "am"), "i'd": ("i", "d"), "don't": ("do", "not"), "doesn't": ("does", "not"),
    "isn't": ("is", "not"), "aren't": ("are", "not"), "can't": ("can", "not"),
    "won't": ("will", "not"), "didn't": ("did", "not"),
}

# Words that may come before a command's verb ("could you please clear ..."), and after
# its end ("... for me, please"): skipped to find the verb a command was meant to have.
_BEFORE_VERB = frozenset({"please", "kindly", "pls", "can", "could", "would", "will", "you", "i",
                          "want", "need", "to", "d", "like", "should", "must", "may", "try",
                          "go", "and", "ok", "okay", "now", "then", "immediately"})
_AFTER_ACT = frozenset({"please", "pls", "now", "immediately", "thanks", "thank", "you", "for",
                        "me", "ok", "okay", "asap"})

_HELP_HINT = 'Say "help" to hear what I can do.'


def _expanded(original: Sequence[str], vocabulary: frozenset[str]) -> list[str]:
    out: list[str] = []
    for o in original:
        full = _CONTRACTIONS.get(o.lower())
        if full is None or o.lower() in vocabulary:
            out.append(o)
            continue
        first = o[:len(full[0])] if o.lower().startswith(full[0]) else full[0]
        out.extend((first, *full[1:]))
    return out


def _verb_at(words: Sequence[str], verbs: Mapping[str, list[ActEntry]]) -> int | None:
    """Where the verb of a command is: the first word that is a command's verb, after the
    words of politeness (a polite word that is also a verb, "go", if nothing follows)."""
    fallback: int | None = None
    for i, w in enumerate(words):
        if w in _BEFORE_VERB:
            if w in verbs and fallback is None:
                fallback = i
            continue
        return i if w in verbs else fallback
    return fallback


def _asked(original: Sequence[str], words: Sequence[str], at: int) -> str:
    """The command as asked, from its verb on, without the politeness after it."""
    end = len(words)
    while end > at + 1 and words[end - 1] in _AFTER_ACT:
        end -= 1
    return " ".join([original[at].lower(), *original[at + 1:end]])


def _can(verb: str, g: _Grammar) -> str:
    """What the agent can do with ``verb``: "I can clear the field."."""
    lex = g.lexicon
    can: list[str] = []
    for act in g.verbs[verb]:
        phrases = [t for t in act.heard_phrases("base") if t and isinstance(t[0], str)
                   and t[0].lower() == verb]
        said = lex.command_phrase(act, phrases[0] if phrases else None)
        if said not in can:
            can.append(said)
    return f"I can {join_and(can)}."


def _understand(text: str, lexicon: Lexicon) -> Understood:
    p = _parser(lexicon)
    original = _expanded(words_of(text), p.vocabulary)
    if not original:
        return NotUnderstood("I did not hear anything.")
    words = [w.lower() for w in original]
    verb = _verb_at(words, p.grammar.verbs)
    for i, (w, o) in enumerate(zip(words, original, strict=True)):
        if w not in p.vocabulary:
            if lexicon.names and i > 0 and words[i - 1] in ("to", "in", "at", "from") and len(lexicon.names) <= 12:
                # Most likely a place the map does not have: say which there are.
                known = join_and(list(lexicon.names))
                return NotUnderstood(f"I do not know the word {_quote([o])}: the {lexicon.names_kind}s "
                                     f"I know are {known}.")
            hint = _can(words[verb], p.grammar) if verb is not None and verb < i else _HELP_HINT
            return NotUnderstood(f"I do not know the word {_quote([o])}. {hint}")
    starts: dict[int, int] = {}
    pos = 0
    for i, w in enumerate(words):
        starts[pos] = i
        pos += len(w) + 1
    try:
        tree = p.lark.parse(" ".join(words))
    except UnexpectedInput as exc:
        unfinished = isinstance(exc, UnexpectedEOF) or (
            isinstance(exc, UnexpectedToken) and exc.token.type == "$END")
        if verb is not None:  # a command meant: what can be done with its verb
            can = _can(words[verb], p.grammar)
            if unfinished:
                return NotUnderstood(f"I do not understand {_quote(original)}: it is not finished. {can}")
            return NotUnderstood(f"I do not know how to {_asked(original, words, verb)}. {can}")
        if unfinished:
            return NotUnderstood(f"I do not understand {_quote(original)}: it is not finished. {_HELP_HINT}")
        if isinstance(exc, UnexpectedToken):
            return NotUnderstood(_at(original, starts.get(exc.token.start_pos or 0, 0)))
        if isinstance(exc, UnexpectedCharacters):  # pragma: no cover - every word is known
            return NotUnderstood(_at(original, starts.get(exc.pos_in_stream or 0, 0)))
        return NotUnderstood(f"I do not understand {_quote(original)}. {_HELP_HINT}")  # pragma: no cover
    result = p.build.transform(tree)
    if isinstance(result, tuple):
        return Tell(result, " ".join(text.split()))
    if isinstance(result, (Perform, StopCommand, Ask, NotUnderstood)):
        return result
    return NotUnderstood(f"I do not understand {_quote(original)}. {_HELP_HINT}")  # pragma: no cover


def _at(original: Sequence[str], i: int) -> str:
    if i <= 0:
        return f"I do not understand {_quote(original)}. {_HELP_HINT}"
    return f"I do not understand {_quote([original[i]])} after {_quote(original[:i])}. {_HELP_HINT}"
