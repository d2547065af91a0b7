"""Why the agent will not take something it is told, in English.

:func:`cycle_refusal`: a priority told that would close a cycle of priorities with what
the agent knows, in some situation its conditions can make (``If the battery is low,
searching has higher priority than recharging the battery.``, when recharging is known to
be above searching): in that situation no act of the cycle could go first, and the agent
would go back and forth between them. Said as the cycle, with the situation.
"""

from __future__ import annotations

from collections.abc import Iterable

from sneps.acting.priority import Ranking, closing_cycle, rankings
from sneps.english.lexicon import Lexicon
from sneps.english.words import join_and, sentence
from sneps.terms import Term

__all__ = ["cycle_refusal"]


def cycle_refusal(told: Iterable[Term], known: Iterable[Term], lexicon: Lexicon) -> str | None:
    """The refusal of the priorities in ``told``, or None when they close no cycle.

    They are refused when, with the priorities ``known`` (the beliefs told before: rules
    that conclude priorities among them) and each other, they close a cycle whose conditions
    can hold together.
    """
    lg = lexicon.logic
    new = [r for t in told for r in rankings(t, lg["holds"], lg["higher"])]
    if not new:
        return None
    old = [r for t in known for r in rankings(t, lg["holds"], lg["higher"])]
    cycle = closing_cycle(new, old)
    if cycle is None:
        return None
    return sentence("I cannot take that: " + _said(cycle, lexicon))


def _said(cycle: list[Ranking], lexicon: Lexicon) -> str:
    acts = [lexicon.describe_act(r.higher, "gerund") or str(r.higher) for r in cycle]
    first, *others = acts
    chain = f"{first} would have higher priority than " + ", which has higher priority than ".join(
        [*others, first])
    conds = list(dict.fromkeys(c for r in cycle for c in r.conditions))
    said = [s for c in conds if c.is_ground and (s := lexicon.describe_state(c)) is not None]
    when = f"when {join_and(said)}, " if said else ("in some situations, " if conds else "")
    none = "neither" if len(cycle) == 2 else "none of them"
    return f"{when}{chain}: {none} could go first, and I would go back and forth between them"
