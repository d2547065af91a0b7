"""Questions whose function symbols are query variables: ``?p(Bob)?`` (SNePS 2.8's Mode 1).

In Mode 1 SNePS 2.8 represents ``P(a)`` with the function symbol at an arc of its own, so a
query variable may stand there: ``?p(Bob)?`` asks for every ``f(Bob)`` that holds, whatever
``f``. The parser writes such a term as an application whose function symbol is the query
variable's name (``?p``); the reasoner matches function symbols as they are, so the session
asks the question once for each function symbol of the knowledge base that is used with
that many arguments, and gathers the answers. Modes 2 and 3 do not allow it (the manual,
``set-mode-2``).
"""

from __future__ import annotations

import itertools
from typing import TYPE_CHECKING

from ..terms import All, App, NExists, Term, app, app0
from ..walks import rebuild, subterms

if TYPE_CHECKING:
    from .core import Session

__all__ = ["answers_with_functors", "functor_variables", "unsupported_functors",
           "with_functors"]


def functor_variables(t: Term) -> dict[str, set[int]]:
    """The function symbols of ``t`` that are query variables, each with its arities."""
    found: dict[str, set[int]] = {}
    for u in subterms([t]):
        if isinstance(u, App) and u.functor.startswith("?"):
            found.setdefault(u.functor, set()).add(len(u.args))
    return found


def answers_with_functors(
    s: Session, term: Term, infer: bool = True
) -> list[tuple[Term, dict[str, str]]]:
    """The answers to ``term``, whose function symbols are query variables, each once.

    Each with the function symbol each such variable stands for in it, in the reasoner's
    order. Outside Mode 1 a warning, and no answer.
    """
    wanted = functor_variables(term)
    if s.snepslog_mode != 1:
        names = ", ".join(sorted(wanted))
        s.warn(f"{names}: a query variable as a function symbol is allowed in Mode 1 only "
               "(set-mode-1)")
        return []
    known: dict[int, set[str]] = {}
    for u in subterms([*s.wff_table.terms, *s.kb.beliefs()]):
        if isinstance(u, App) and not u.functor.startswith("?"):
            known.setdefault(len(u.args), set()).add(u.functor)
    order = sorted(wanted)
    choices: list[list[str]] = []
    for name in order:
        fits = set.intersection(*(known.get(n, set()) for n in wanted[name]))
        choices.append(sorted(fits))
    found: dict[Term, dict[str, str]] = {}
    for chosen in itertools.product(*choices):
        binding = dict(zip(order, chosen, strict=True))
        for a in s.reasoner.ask(with_functors(term, binding), infer=infer):
            found.setdefault(a, binding)
    return sorted(found.items(), key=lambda item: str(item[0]))


def with_functors(t: Term, binding: dict[str, str]) -> Term:
    """``t`` with each function symbol that is a query variable of ``binding`` replaced."""
    if isinstance(t, App):
        args = [with_functors(a, binding) for a in t.args]
        functor = binding.get(t.functor, t.functor)
        return app(functor, *args) if args else app0(functor)
    return rebuild(t, lambda u: with_functors(u, binding))


def unsupported_functors(t: Term, mode: int = 1) -> list[str]:
    """What ``t`` asks of variables as function symbols that ``sneps`` does not do, said.

    In Mode 1 a quantified variable may stand as a function symbol (``all(p)(p(a) =>
    Q(p))``: :mod:`.schemas`); in Modes 2 and 3 it may not (the manual, ``set-mode-2``), and
    ``sneps`` reads it as a function symbol named ``p``. A ``withall``/``withsome`` ranging
    over one (``withall(?p, ?p(a), ...)``) finds no instance: SNePS 2.8's acts are Mode 3's.
    Each is said, so that no answer is missing silently.
    """
    out: list[str] = []
    for u in subterms([t]):
        if isinstance(u, (All, NExists)) and mode != 1:
            names = {v.name for v in u.vars}
            for w in subterms(list(u.ants) + list(u.cqs) if isinstance(u, NExists) else [u.body]):
                if isinstance(w, App) and w.functor in names:
                    out.append(f"{w}: a quantified variable ({w.functor}) as a function symbol "
                               f"is allowed in Mode 1 only (read as a function symbol named "
                               f"{w.functor})")
                    names.discard(w.functor)
        elif (isinstance(u, App) and u.functor in ("withall", "withsome") and len(u.args) >= 2
              and functor_variables(u.args[1])):
            out.append(f"{u.functor} over a query variable as the function symbol of its "
                       f"condition ({u.args[1]}) is not supported: it finds no instance")
    return out


#: ``sneps``'s own acts, which SNePS 2.8 does not have: ``say`` takes any number of things.
_OWN_ACTS = frozenset({"say", "cascade", "p-do-all"})


def frameless(t: Term, arities: dict[str, int], told: set[str]) -> list[str]:
    """In Mode 3, the function symbols of ``t`` with no frame, said once each (``told``).

    SNePS 2.8's Mode 3 builds a term by its symbol's frame ("the user must specify how terms
    are represented by using define-frame"), and has none for the others. ``sneps`` reads
    such a term as in Mode 1, saying so once a symbol, so that a file written for ``sneps``
    runs and a SNePS 2.8 user learns what SNePS 2.8 would refuse. The variables of a
    quantifier or query standing as a function symbol are said of elsewhere; ``sneps``'s own
    acts (``say``, ``cascade``, ``p-do-all``), which SNePS 2.8 lacks, need no frame.
    """
    out: list[str] = []
    bound: set[str] = set()
    for u in subterms([t]):
        if isinstance(u, (All, NExists)):
            bound.update(v.name for v in u.vars)
        elif isinstance(u, App):
            f = u.functor
            if (f in arities or f in told or f in bound or f.startswith("?")
                    or f in _OWN_ACTS):
                continue
            told.add(f)
            out.append(f"{f}: no frame for it in Mode 3 (SNePS 2.8 builds no term of a function "
                       f"symbol without one: define-frame {f} (...)); read as in Mode 1")
    return out
