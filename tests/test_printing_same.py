"""A term's text is what the plain recursive rendering gives, whichever path made it.

The quick paths of ``str`` (a functional term of two arguments rendered with the one in it,
a term of arguments already rendered, deep terms through a stack) must each give the text of
the definition: a name quoted when it is not an identifier, an entailment in parentheses as
an argument. Each example is built of new names, so that no text is already kept.
"""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from sneps.printing import _name
from sneps.terms import App, Constant, Entail, Term, app, entail, num, string, sym

_FRESH = itertools.count()


def _reference(t: Term) -> str:
    """The text by the definition, recursively, reading no kept text."""
    if type(t) is Constant:
        return t._render()
    if type(t) is App:
        inner = [f"({_reference(a)})" if type(a) is Entail else _reference(a) for a in t.args]
        return f"{_name(t.functor)}({', '.join(inner)})"
    assert type(t) is Entail and len(t.ants) == 1 and len(t.cqs) == 1
    (a,), (c,) = t.ants, t.cqs
    side = [f"({_reference(x)})" if type(x) is Entail else _reference(x) for x in (a, c)]
    return f"{side[0]} => {side[1]}"


@st.composite
def _terms(draw: st.DrawFn, depth: int = 4) -> Term:
    kind = draw(st.integers(0, 6 if depth else 2))
    n = next(_FRESH)
    if kind == 0:
        return sym(draw(st.sampled_from([f"c{n}", f"c {n}", f"and{n}", f"*x{n}", "and"])))
    if kind == 1:
        return string(f'say "{n}"')
    if kind == 2:
        return num(draw(st.integers(-5, 5)))
    if kind == 6:
        return entail([draw(_terms(depth - 1))], [draw(_terms(depth - 1))])
    functor = draw(st.sampled_from([f"F{n}", f"f {n}", f"G{n}"]))
    args = draw(st.lists(_terms(depth - 1), min_size=1, max_size=3 if kind < 5 else 2))
    return app(functor, *args)


@settings(max_examples=400, deadline=None)
@given(_terms())
def test_a_new_term_is_printed_as_its_definition_says(t: Term) -> None:
    assert str(t) == _reference(t)


def test_a_proposition_about_a_pair_of_new_acts_is_printed_with_both() -> None:
    t = app("Holds", app("p-higher", sym("Z1"), sym("|z 2|")), sym("NOW"))
    assert str(t) == "Holds(p-higher(Z1, |\\|z 2\\||), NOW)"
