"""The mental acts believe, disbelieve, adopt and unadopt refuse what they cannot take."""

from __future__ import annotations

from conftest import Runner, says


def test_mental_acts_on_what_is_not_a_proposition_or_not_a_policy_are_refused_with_a_warning(
    kb: Runner,
) -> None:
    kb("Man(socrates). all(x)(Man(x) => Mortal(x)).")
    kb("Mortal(socrates)?")
    kb("perform disbelieve(Mortal(socrates))")
    assert any("derived, not told" in w for w in kb.warnings())
    kb("perform believe(?z)")
    kb('perform adopt(say("x"))')
    listed = [w for r in kb("list-asserted-wffs") for w in (r.wffs or ())]
    assert "?z" not in listed and 'say("x")' not in listed
    assert any("unbound variable" in w for w in kb.warnings())
    assert any("not a policy" in w for w in kb.warnings())


def test_mental_acts_refuse_numbers_strings_and_terms_with_unbound_variables(kb: Runner) -> None:
    for act in ("believe(~?z)", "believe(P(?z))", "believe(3)", 'believe("str")',
                'adopt(wheneverdo(Q(?x), say("ready", ?x)))'):
        kb(f"perform {act}")
    listed = [w for r in kb("list-asserted-wffs") for w in (r.wffs or ())]
    assert listed == []
    assert len(kb.warnings()) == 5
    kb('perform adopt(all(x)(wheneverdo(R(x), say("r", x))))')
    assert says(kb, "R(b)!") == ["r b"]  # a quantified policy is no open term
