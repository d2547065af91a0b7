"""SNePS 2.8's printing of wffs.

The wffs as ``wffN!:  P``, supports as ``{<hyp,{wff1}>}``, glosses, SNeBR's questions.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from ..kb import KnowledgeBase
from ..snebr import Choice
from ..terms import App, Term
from .notation import printed

if TYPE_CHECKING:
    from .core import Session

__all__ = ["describe", "dialogue", "origin_sets", "support_text", "wff_line"]


def origin_sets(kb: KnowledgeBase, p: Term) -> list[tuple[str, frozenset[Term]]]:
    """The supports of ``p`` as ``(tag, hypotheses)`` pairs, ``tag`` ``hyp``, ``der`` or ``ext``.

    The knowledge base's own origin sets when it keeps them (``kb.origin_sets``), else one
    origin set computed from its justifications.
    """
    own = getattr(kb, "origin_sets", None)
    if callable(own):
        return [(str(tag).lower(), frozenset(hyps)) for tag, hyps in own(p)]
    out: list[tuple[str, frozenset[Term]]] = []
    if kb.is_hypothesis(p):
        out.append(("hyp", frozenset({p})))
    if kb.justifications(p):
        out.append(("der", kb.support(p) - ({p} if kb.is_hypothesis(p) else set())))
    return out


def wff_line(s: Session, p: Term) -> str:
    """``p`` as SNePS 2.8 prints it in the session's mode.

    ``wffN!:  P`` (normal), with its support (expert), or the term alone (unlabeled).
    """
    text = printed(p, s.made.get)
    if s.print_mode == "unlabeled":
        return text
    name = s.wff_table.name(p)
    bang = "!" if s.kb.believes(p) else ""
    line = f"{name}{bang}:  {text}"
    if s.print_mode == "expert" and s.kb.believes(p):
        line += "  " + support_text(s, p)
    return line


def support_text(s: Session, p: Term) -> str:
    """The support of ``p`` as SNePS prints it: ``{<hyp,{wff1}>}``."""
    parts = []
    for tag, hyps in origin_sets(s.kb, p):
        names = ",".join(sorted((s.wff_table.name(h) for h in hyps), key=_wff_key))
        parts.append(f"<{tag},{{{names}}}>")
    return "{" + ",".join(parts) + "}"


_SLOT = re.compile(r"\[([^\[\]]+)\]")  # "[rel]" in a frame's description


def describe(s: Session, t: Term) -> str:
    """The gloss of ``t`` from its frame's description (describe-terms).

    A sentence made of the description, with a capital; a term whose function symbol has no
    description (a rule, a connective, a term of no frame) is described as itself, as
    written (the manual: "the description of an individual constant is itself").
    """
    if isinstance(t, App) and t.functor in s.glosses:
        return _capital(_gloss(s, t)) + "."
    return _gloss(s, t) + "."


def _gloss(s: Session, t: Term) -> str:
    if isinstance(t, App) and t.functor in s.glosses:
        slots, text = s.glosses[t.functor]
        # each "[rel]" of the description, in one pass (a filler's own description is not
        # read again); a relation is a symbol, so it is found whatever its case when the
        # session's symbols fold
        fold = str.upper if s.symbols is not None else str
        fillers = {fold(rel): _gloss(s, a) for rel, a in zip(slots[1:], t.args, strict=False)}
        if slots:
            fillers.setdefault(fold(slots[0]), t.functor)
        return _SLOT.sub(lambda m: fillers.get(fold(m.group(1)), m.group(0)), text)
    if hasattr(t, "kind") and getattr(t, "kind", None) == "string":
        return str(getattr(t, "name", t))
    return str(t)


def support_record(support: tuple[str, frozenset[Term]]) -> str:
    """One support as a contradiction record has it: ``<hyp,{P}>`` (terms, not wff names)."""
    return f"<{support[0]},{{{','.join(sorted(str(h) for h in support[1]))}}}>"


def _with_supports(s: Session, p: Term) -> str:
    s.wff_table.build(p)
    return f"{s.wff_table.name(p)}!:  {printed(p, s.made.get)}  {support_text(s, p)}"


def dialogue(s: Session, choice: Choice) -> str:
    """What SNePS 2.8 prints when it asks (SNeBR, Manual Culprit Choosing)."""
    c = choice.contradiction
    if choice.kind == "mode":
        # Prioritized revision (the believe act) offers no discarding of the new belief.
        discard = not s.revision.is_prioritized(c)
        return (
            f"A contradiction was detected within context {s.kb.current_context}.\n"
            f"The contradiction involves the proposition you want to assert:\n"
            f"    {_with_supports(s, c.proposition)}\n"
            f"and the previously existing proposition:\n"
            f"    {_with_supports(s, c.against)}\n"
            "You have the following options:\n"
            " 1. [a] to attempt to resolve the contradiction automatically\n"
            " 2. [c] to continue anyway, knowing that a contradiction is derivable;\n"
            " 3. [r] to revise the inconsistent part of the context manually\n"
            + (" 4. [d] to discard this contradictory new assertion from the context\n"
               "(please type a, c, r or d)" if discard else "(please type a, c or r)")
        )
    lines = ["Please choose from the following hypotheses the one that you would",
             "least like to keep:"]
    for i, h in enumerate(choice.candidates, 1):
        lines.append(f"{i} : {_with_supports(s, h)}")
        lines.append(f"         ({_supported(s, h)})")
    return "\n".join(lines)


def _supported(s: Session, h: Term) -> str:
    """What the possible culprit ``h`` supports, as SNeBR lists it beside ``h``.

    The manual: "listing all the propositions it supports, and showing how many"): ``2
    supported propositions: (wff7 wff2)``, newest first. Removing ``h`` removes them, but
    those with another origin set.
    """
    supported = s.kb.supported_by(h) or [h]
    for p in supported:
        s.wff_table.build(p)
    names = sorted((s.wff_table.name(p) for p in supported), key=_wff_key, reverse=True)
    n = len(names)
    return f"{n} supported proposition{'' if n == 1 else 's'}: ({' '.join(names)}) "


def _wff_key(name: str) -> tuple[int, str]:
    digits = name[3:]
    return (int(digits), name) if name.startswith("wff") and digits.isdigit() else (1 << 30, name)


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]
