"""A term is filled in by its constructor, then is of its own class and cannot change.

(The constructors fill a new term's slots on a twin of its class that lets them be set,
then give it its class: nothing of the twin may show.)
"""

from __future__ import annotations

import pytest

from sneps.terms import App, Constant, Not, Term, Variable, app, app0, neg, string, sym, var


@pytest.mark.parametrize(
    ("build", "kind"),
    [
        (lambda: app("Built", sym("b1"), sym("b2")), App),
        (lambda: app0("built0"), App),
        (lambda: neg(app("Built", sym("b3"))), Not),
        (lambda: sym("built-constant"), Constant),
        (lambda: string("built string"), Constant),
        (lambda: var("?built"), Variable),
    ],
)
def test_a_new_term_is_of_its_class_and_refuses_to_be_changed(
    build: object, kind: type[Term]
) -> None:
    t = build()  # type: ignore[operator]
    assert type(t) is kind
    assert build() is t  # type: ignore[operator]
    for name in ("_text", "_ground", *kind.__slots__):
        with pytest.raises(AttributeError, match="terms are immutable"):
            setattr(t, name, None)


def test_a_new_functional_term_has_its_parts_and_no_text_or_groundness_yet() -> None:
    t = app("Fresh", sym("f1"), var("?f2"))
    assert (t.functor, t.args, t._text, t._ground) == ("Fresh", (sym("f1"), var("?f2")), None, None)
    assert not t.is_ground and str(t) == "Fresh(f1, ?f2)"
