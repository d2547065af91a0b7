"""The executive's warnings a user can meet, said in the agent's own words.

The acting executive warns in its own terms ("cannot achieve Near(UXO): no GoalPlan for
it"); with each warning a user can run into by a command it gives a *cause*: a kind and
the terms it is about (``("no-goal-plan", Near(UXO))``). :func:`say_trouble` says it in
English with the lexicon's words ("I am not near a UXO, and I know of nothing I can do
about it."), or returns None when the lexicon cannot say it; the engine's words are then
the warning, as before. The agent runner puts the English in the transcript, in the
agent's voice; the event log keeps the engine's words (``warning``) beside it (``say``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from sneps.english.lexicon import Lexicon
from sneps.english.words import join_and, sentence
from sneps.terms import App, Term

__all__ = ["TROUBLES", "say_trouble"]


def _act(lexicon: Lexicon, act: Term, form: str) -> str | None:
    return lexicon.describe_command(act, form) or lexicon.describe_act(act, form)


def _aim(lexicon: Lexicon, act: Term) -> str | None:
    """The -ing phrase of what ``act`` is for.

    A cascade or sequence is said as its last act (the act its steps lead to:
    ``cascade(Goto(Z3), Recharge-battery)`` is recharging).
    """
    said = lexicon.describe_act(act, "gerund")
    sequence = isinstance(act, App) and act.functor in ("cascade", "snsequence")
    if said is None and sequence and isinstance(act, App) and act.args:
        return _aim(lexicon, act.args[-1])
    return said


def _no_goal_plan(lexicon: Lexicon, goal: Term) -> str | None:
    """``achieve(p)`` with no ``GoalPlan`` for ``p`` (a precondition nothing brings about)."""
    said = lexicon.describe_negated_state(goal)
    return None if said is None else f"{said}, and I know of nothing I can do about it"


def _preconditions(lexicon: Lexicon, act: Term, *unmet: Term) -> str | None:
    """The preconditions of ``act`` were still not met after three tries."""
    doing = _act(lexicon, act, "base")
    states = [lexicon.describe_negated_state(p) for p in unmet]
    if doing is None or not states or any(s is None for s in states):
        return None
    still = join_and([s for s in states if s])
    return f"I tried three times to be ready to {doing}, and still {still}"


def _cannot_go_on(lexicon: Lexicon, candidate: Term, head: Term) -> str | None:
    """Resuming ``candidate`` came back, again and again, to ``head``, which cannot be done."""
    doing = _act(lexicon, candidate, "gerund")
    stuck = _act(lexicon, head, "base")
    if doing is None or stuck is None:
        return None
    return f"I cannot go on {doing}: each time I come back to it, I cannot {stuck}"


def _failed_again(lexicon: Lexicon, act: Term) -> str | None:
    """An act the knowledge said to try again failed each time."""
    doing = _act(lexicon, act, "base")
    if doing is None:
        return None
    return f"I tried to {doing} again and again, and it failed each time: I am giving it up"


def _no_progress(lexicon: Lexicon, act: Term) -> str | None:
    """An act given up because performing it again would change nothing, for ever."""
    doing = _act(lexicon, act, "gerund")
    if doing is None:
        return None
    return f"I gave up {doing}: it would have gone round in circles for ever"


def _no_plan(lexicon: Lexicon, act: Term) -> str | None:
    """A complex act with no plan (here and now: a map with no parking zone)."""
    doing = _act(lexicon, act, "base")
    return None if doing is None else f"I do not know how to {doing} here"


def _priority_cycle(lexicon: Lexicon, *acts: Term) -> str | None:
    """The priorities among some acts go round in a cycle: they are taken as equal."""
    said = [_aim(lexicon, a) for a in acts]
    if not said or any(s is None for s in said):
        return None
    among = join_and(list(dict.fromkeys(s for s in said if s)))
    return f"what I know of the priorities of {among} goes round in a circle: I take them as equal"


TROUBLES: dict[str, Callable[..., str | None]] = {
    "no-goal-plan": _no_goal_plan,
    "preconditions": _preconditions,
    "cannot-go-on": _cannot_go_on,
    "failed-again": _failed_again,
    "no-progress": _no_progress,
    "no-plan": _no_plan,
    "priority-cycle": _priority_cycle,
}
"""The kinds of cause the executive gives, each with what says it."""


def say_trouble(cause: Sequence[Any] | None, lexicon: Lexicon) -> str | None:
    """The sentence saying the warning whose ``cause`` is ``(kind, term, ...)``, or None.

    Said in the agent's words; None for no cause, a kind not known here, or terms the lexicon
    cannot say.
    """
    if not cause or not isinstance(cause[0], str) or cause[0] not in TROUBLES:
        return None
    terms = cause[1:]
    if not all(isinstance(t, Term) for t in terms):
        return None
    said = TROUBLES[cause[0]](lexicon, *terms)
    return None if said is None else sentence(said)
