"""A literal's change is counted under exactly the keys change_keys gives it, every time.

``count_change`` makes the two keys of the commonest literals at once, and keeps them for the
next count: the first, second and third counts of a literal must each set the keys of
:func:`~sneps.keys.change_keys`, in its order, to the version.
"""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from sneps.keys import _change_keys, count_change
from sneps.terms import Term, app, app0, neg, num, string, sym, tset, var

_FRESH = itertools.count()


@st.composite
def _literals(draw: st.DrawFn) -> Term:
    n = next(_FRESH)
    first = draw(st.sampled_from([
        sym(f"k{n}"), string(f"s {n}"), num(n), var(f"?v{n}"), app("In", sym(f"z{n}")),
        tset([sym(f"m{n}"), app("H", sym(f"h{n}"))]), None,
    ]))
    rest = draw(st.lists(st.sampled_from([sym("r"), var("?r")]), max_size=17))
    functor = f"K{n}"
    atom = app0(functor) if first is None and not rest else app(
        functor, *([first] if first is not None else []), *rest)
    return draw(st.sampled_from([atom, neg(atom), sym(f"c{n}")]))


@settings(max_examples=300, deadline=None)
@given(_literals())
def test_a_change_is_counted_under_the_literals_change_keys_each_time(t: Term) -> None:
    for version in (7, 8, 9):
        changed: dict[tuple[str, ...], int] = {}
        count_change(changed, t, version)
        # (the keys computed afresh: change_keys would keep them, and the next count read them)
        assert list(changed.items()) == [(k, version) for k in _change_keys(t)]
