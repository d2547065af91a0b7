"""The SNeBR and context commands: ``br-mode``, ``br-tie-mode``, ``set-order``, contexts."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..errors import SnepsError
from ..matching import match
from ..snebr import BR_MODES, TIE_MODES
from ..snepslog import Command
from ..snepslog.parser import free_query_variables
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


def _matching(s: Session, patterns: list[Term]) -> list[Term]:
    """The terms a pTermSet denotes: a closed term itself, a pattern the terms built that match."""
    out: dict[Term, None] = {}
    for p in patterns:
        if p.is_ground:
            out[p] = None
        else:
            out.update((t, None) for t in s.wff_table.terms if match(p, t, {}) is not None)
    return list(out)


_MODES = {  # command: (BeliefRevision attribute, its values, "currently" text, "now" text)
    "br-mode": ("mode", BR_MODES, "Belief revision mode currently set to '{}'",
                "Belief revision mode will now be set to '{}'."),
    "br-tie-mode": ("tie_mode", TIE_MODES, "Entrenchment tie mode currently set to '{}'",
                    None),
}


@handles("br-mode", "br-tie-mode")
def _revision_mode(s: Session, c: Command) -> None:
    """``br-mode [auto|manual]``, ``br-tie-mode [auto|manual]``: print the mode, or set it."""
    attr, values, current, now = _MODES[c.kind]
    br, name = s.revision, c.name
    if name is None:
        s.message(current.format(getattr(br, attr)))
    elif name.lower() in values:
        setattr(br, attr, name.lower())
        s.message(now.format(name.lower()) if now is not None else _TIE_TEXT[name.lower()])


@handles("set-order")
def _set_order(s: Session, c: Command) -> None:
    br = s.revision
    order = (c.name or "").lower()
    if order not in br.orders:
        raise SnepsError(f"set-order: no epistemic ordering named {c.name} "
                         f"(known: {', '.join(br.orders)})")
    br.order = order
    s.message(_ORDER_TEXT.get(order, f"The epistemic ordering is now {order}."))


@handles("set-context", "add-to-context", "remove-from-context")
def _change_context(s: Session, c: Command) -> None:
    """Define a context, or add hypotheses to one or remove some from it.

    SNeBR warns of a context made a superset of a nogood (a set of hypotheses known to be
    contradictory, met in an earlier revision): the manual's "Warning About a Belief Space Known to
    be Contradictory".
    """
    assert c.name is not None
    hyps = _members(c.term)
    if c.kind != "add-to-context":  # a pTermSet: each pattern denotes the terms it matches
        hyps = _matching(s, hyps)
    else:  # a termSet: hypotheses, which a query variable cannot be in
        for h in [h for h in hyps if free_query_variables(h)]:
            s.warn(f"add-to-context {c.name}: {h} is a pattern, not a proposition "
                   "(add-to-context takes terms; set-context takes patterns)")
            hyps = [x for x in hyps if x is not h]
    if c.kind == "set-context":
        s.kb.define_context(c.name, hyps)
    elif c.kind == "add-to-context":
        s.kb.add_to_context(c.name, hyps)
    else:
        s.kb.remove_from_context(c.name, hyps)
    for ng in s.revision.known_nogoods(s.kb.contexts.get(c.name, {})):
        held = ", ".join(str(h) for h in sorted(ng, key=s.kb.order_told))
        s.warn(f"context {c.name} is known to be contradictory: it holds the nogood {{{held}}}")


@handles("set-default-context")
def _set_default_context(s: Session, c: Command) -> None:
    assert c.name is not None
    if c.name not in s.kb.contexts:
        raise SnepsError(f"set-default-context: no context named {c.name}")
    s.kb.set_context(c.name)


@handles("list-contexts")
def _list_contexts(s: Session, c: Command) -> None:
    for ctx in s.kb.contexts:
        s.message(ctx)


@handles("describe-context")
def _describe_context(s: Session, c: Command) -> None:
    ctx = c.name or s.kb.current_context
    if ctx not in s.kb.contexts:
        raise SnepsError(f"describe-context: no context named {ctx}")
    # SNePS 2.8 lists a context's hypotheses by their wff names, in the order of the names
    names = sorted((s.wff_table.name(h) for h in s.kb.contexts[ctx]), key=lambda n: int(n[3:]))
    s.message(f"((assertions ({' '.join(names)}))\n (restriction nil)\n (named ({ctx})))")


@handles("reply")
def _reply(s: Session, c: Command) -> None:
    s.warn(f"{c.name}: an answer, but SNeBR asked no question")
