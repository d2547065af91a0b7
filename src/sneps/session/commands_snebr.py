"""The SNeBR and context commands: ``br-mode``, ``br-tie-mode``, ``set-order``, contexts."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..errors import SnepsError
from ..snebr import BR_MODES, TIE_MODES
from ..snepslog import Command
from ..terms import Term, TermSet
from .commands import handles

if TYPE_CHECKING:
    from .core import Session

__all__: list[str] = []

_TIE_TEXT = {
    "manual": "The user will be consulted when an entrenchment tie occurs.",
    "auto": "Entrenchment ties will be broken automatically.",
}

_ORDER_TEXT = {
    "null-order": "All propositions will be equally epistemically entrenched.",
    "explicit": "IsLessEntrenched(p1,p2) will mean that p1 is strictly less entrenched than p2.",
    "fluent": "Fluents will be less epistemically entrenched than other propositions.",
    "source": "HasSource(p,s) and IsBetterSource(s1,s2) will order propositions by their sources.",
}


def _members(t: Term | None) -> list[Term]:
    if t is None:
        return []
    return sorted(t.items, key=str) if isinstance(t, TermSet) else [t]


@handles("br-mode")
def _br_mode(s: Session, c: Command) -> None:
    br, name = s.revision, c.name
    if name is None:
        s.message(f"Belief revision mode currently set to '{br.mode}'")
    elif name.lower() in BR_MODES:
        br.mode = name.lower()
        s.message(f"Belief revision mode will now be set to '{br.mode}'.")


@handles("br-tie-mode")
def _br_tie_mode(s: Session, c: Command) -> None:
    br, name = s.revision, c.name
    if name is None:
        s.message(f"Entrenchment tie mode currently set to '{br.tie_mode}'")
    elif name.lower() in TIE_MODES:
        br.tie_mode = name.lower()
        s.message(_TIE_TEXT[br.tie_mode])


@handles("set-order")
def _set_order(s: Session, c: Command) -> None:
    br = s.revision
    order = (c.name or "").lower()
    if order not in br.orders:
        raise SnepsError(f"set-order: no epistemic ordering named {c.name} "
                         f"(known: {', '.join(br.orders)})")
    br.order = order
    s.message(_ORDER_TEXT.get(order, f"The epistemic ordering is now {order}."))


@handles("set-context")
def _set_context(s: Session, c: Command) -> None:
    assert c.name is not None
    s.kb.define_context(c.name, _members(c.term))


@handles("set-default-context")
def _set_default_context(s: Session, c: Command) -> None:
    assert c.name is not None
    if c.name not in s.kb.contexts:
        raise SnepsError(f"set-default-context: no context named {c.name}")
    s.kb.set_context(c.name)


@handles("add-to-context")
def _add_to_context(s: Session, c: Command) -> None:
    assert c.name is not None
    s.kb.add_to_context(c.name, _members(c.term))


@handles("remove-from-context")
def _remove_from_context(s: Session, c: Command) -> None:
    assert c.name is not None
    s.kb.remove_from_context(c.name, _members(c.term))


@handles("list-contexts")
def _list_contexts(s: Session, c: Command) -> None:
    for ctx in s.kb.contexts:
        s.message(ctx)


@handles("describe-context")
def _describe_context(s: Session, c: Command) -> None:
    ctx = c.name or s.kb.current_context
    if ctx not in s.kb.contexts:
        raise SnepsError(f"describe-context: no context named {ctx}")
    hyps = ", ".join(str(h) for h in s.kb.contexts[ctx])
    s.message(f"((assertions ({hyps}))\n (restriction nil)\n (named ({ctx})))")


@handles("reply")
def _reply(s: Session, c: Command) -> None:
    s.warn(f"{c.name}: an answer, but SNeBR asked no question")
