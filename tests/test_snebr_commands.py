"""The SNePSLOG commands of contexts and SNeBR, as the manual's Semantics of Commands says."""

from __future__ import annotations

from conftest import Runner


def messages(kb: Runner, text: str) -> list[str]:
    return [r.text or "" for r in kb(text) if r.type == "message"]


def test_br_mode_without_an_argument_prints_the_mode_manual_by_default() -> None:
    kb = Runner()
    assert messages(kb, "br-mode") == ["Belief revision mode currently set to 'manual'"]
    assert messages(kb, "br-mode auto") == ["Belief revision mode will now be set to 'auto'."]
    assert messages(kb, "br-mode") == ["Belief revision mode currently set to 'auto'"]


def test_set_mode_3_makes_revision_and_ties_automatic_with_the_fluent_order() -> None:
    kb = Runner()
    kb("set-mode-3")
    br = kb.session.revision
    assert (br.mode, br.tie_mode, br.order) == ("auto", "auto", "fluent")


def test_set_order_names_an_ordering_and_refuses_an_unknown_one() -> None:
    kb = Runner()
    assert messages(kb, "set-order null-order") == [
        "All propositions will be equally epistemically entrenched."]
    kb("set-order nonsense")
    assert any("no epistemic ordering named nonsense" in w for w in kb.warnings())


def test_a_belief_holds_only_in_a_context_with_its_hypotheses() -> None:
    kb = Runner()
    kb("all(x)(Man(x) => Mortal(x)). Man(Socrates).")
    assert kb.ask("Mortal(Socrates)?") == ["Mortal(Socrates)"]
    kb("set-context bare {all(x)(Man(x) => Mortal(x))}\nset-default-context bare")
    assert kb.ask("Mortal(Socrates)?") == []
    kb("add-to-context bare Man(Socrates).")
    assert kb.ask("Mortal(Socrates)??") == ["Mortal(Socrates)"]
    kb("remove-from-context bare {Man(Socrates)}")
    assert kb.ask("Mortal(Socrates)??") == []


def test_list_contexts_names_every_context_defined() -> None:
    kb = Runner()
    kb("set-context c1\nset-context c2 {P}")
    assert messages(kb, "list-contexts") == ["default-defaultct", "c1", "c2"]
    assert "(P)" in messages(kb, "describe-context c2")[0]


def test_a_contradiction_gives_a_contradiction_and_a_culprit_record() -> None:
    kb = Runner()
    records = kb("br-mode auto\nall(x)(Pirate(x) => ~Educated(x)). Pirate(bb)! Educated(bb).")
    (c,) = [r for r in records if r.type == "contradiction"]
    assert c.extra["proposition"] == "Educated(bb)" and c.extra["against"] == "~Educated(bb)"
    assert c.extra["supports"] == ["<hyp,{Educated(bb)}>"]
    (k,) = [r for r in records if r.type == "culprit"]
    assert k.extra["how"] == "auto" and len(k.extra["culprits"]) == 1
    assert len(kb.ask("Educated(bb)??")) == 1  # one side only, no longer both


def test_an_answer_line_where_no_question_was_asked_is_a_warning() -> None:
    kb = Runner()
    kb("a\n")
    assert kb.warnings() == ["a: an answer, but SNeBR asked no question"]
