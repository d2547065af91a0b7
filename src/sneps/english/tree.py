"""Parse trees to results: the lark transformer of the English grammar.

A built rule's name indexes the grammar's tables (which entry, which slots in which order),
so its children become a term by table look-up; a rule of the skeleton (``english.lark``)
is a method of :class:`TreeToResult` of the same name. Nothing is evaluated.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, NamedTuple

from lark import Token, Transformer, Tree

from sneps.english.entries import Answer, StateEntry
from sneps.english.lexicon import Lexicon
from sneps.english.rules import AskRule, BuiltGrammar, Subject
from sneps.english.understood import (
    Ask,
    AskKind,
    NotUnderstood,
    Perform,
    ResumeCommand,
    StopCommand,
)
from sneps.terms import Term, app, entail, num, sym

__all__ = ["TreeToResult"]


class _Conditions(NamedTuple):
    """The conditions of a rule told, and how they join: all of them or any."""

    connective: Literal["and", "or"]
    terms: list[Term]


class TreeToResult(Transformer[Token, Any]):
    """Turn a parse tree into what it says: a built rule by its table, a skeleton rule by name."""

    def __init__(self, grammar: BuiltGrammar, lexicon: Lexicon | None = None,
                 names: Mapping[str, Term] | None = None) -> None:
        """Read trees of ``grammar`` for ``lexicon``, the run's (default: the grammar's).

        ``names`` are the run's names by their word, for a grammar built apart from them.
        """
        super().__init__()
        self.g = grammar
        self.lex = grammar.lexicon if lexicon is None else lexicon
        self.names: Mapping[str, Term] = names or {}

    def __default__(self, data: str, children: list[Any], meta: Any) -> Any:
        subject = self.g.subjects.get(str(data))
        if subject is not None:
            return subject
        counted = self.g.counts.get(str(data))
        if counted is not None:
            return counted
        asked = self.g.asks.get(str(data))
        if asked is not None:
            return self._asked(asked, children)
        rule = self.g.rules.get(str(data))
        if rule is None:
            # a group (act_cmd, arg_0, ...) passes its one child through
            if len(children) == 1:
                return children[0]
            return Tree(data, children, meta)
        if rule.entry is None:
            if rule.term is not None:
                return rule.term
            if rule.named:  # a name of the run, its word the last child
                return self.names[str(children[-1])]
            assert rule.role is not None
            return sym(self.lex.role_names[rule.role])  # the name that plays the role
        args: list[Term | None] = [None] * len(rule.entry.slots)
        for index, value in zip(rule.order, children, strict=True):
            args[index] = value
        return rule.entry.build([a for a in args if a is not None])

    def _asked(self, asked: AskRule, children: list[Any]) -> Ask:
        """A question of the lexicon: its name is the kind; the term what it asks about."""
        q = asked.question
        args: dict[int, Term] = dict(zip(asked.order, children, strict=True))
        if not args:
            return Ask(q.name)
        if q.answer is Answer.STATE and q.target is not None:
            state = self.lex.state_named(q.target)
            assert state is not None
            return Ask(q.name, state.build_some(args))
        return Ask(q.name, args[0])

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
        return NotUnderstood(f"I cannot be told not to do something. Tell me what has higher "
                             f"priority than {doing} instead.")

    # knowledge
    def higher(self, ch: list[Any]) -> list[Term]:
        return [self.lex.priority_term(ch[0], b) for b in ch[1]]

    def lower(self, ch: list[Any]) -> list[Term]:
        return [self.lex.priority_term(b, ch[0]) for b in ch[1]]

    def acts_ing(self, ch: list[Any]) -> list[Term]:
        return list(dict.fromkeys(ch))

    def abort(self, ch: list[Any]) -> list[Term]:
        return [self.lex.abort_term()]

    def one_condition(self, ch: list[Any]) -> _Conditions:
        return _Conditions("or", ch)

    def all_conditions(self, ch: list[Any]) -> _Conditions:
        return _Conditions("and", ch)

    def any_condition(self, ch: list[Any]) -> _Conditions:
        return _Conditions("or", ch)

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
    def ask_lexicon(self, ch: list[Any]) -> Ask:
        asked: Ask = ch[0]
        return asked

    def ask_doing(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.DOING)

    def ask_yes_no(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.YES_NO, ch[0])

    def ask_why(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.WHY, ch[0])

    def ask_why_now(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.WHY)

    def ask_why_did(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.WHY_DID, ch[0])

    def ask_doing_act(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.DOING_ACT, ch[0])

    def ask_how(self, ch: list[Any]) -> Ask:
        subject: Subject = ch[0]
        return Ask(AskKind.HOW, terms=tuple(e.pattern for e in subject.states),
                   subject=" ".join(subject.words))

    def ask_goal(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.GOAL)

    def ask_done(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.DONE)

    def ask_status(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.STATUS)

    def ask_help(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.HELP)

    def ask_hello(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.HELLO)

    def ask_thanks(self, ch: list[Any]) -> Ask:
        return Ask(AskKind.THANKS)

    def ask_count(self, ch: list[Any]) -> Ask:
        state: StateEntry = ch[0]
        return Ask(AskKind.COUNT, state.pattern)

    def resume(self, ch: list[Any]) -> ResumeCommand:
        return ResumeCommand()

    def number(self, ch: list[Any]) -> Term:
        return num(str(ch[0]))

    def start(self, ch: list[Any]) -> Any:
        return ch[0]
