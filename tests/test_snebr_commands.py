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
    assert "(assertions (wff1))" in messages(kb, "describe-context c2")[0]  # its wff names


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


_ENTRENCHED = """br-mode auto
set-order explicit
all(x)(Rain(x) => Wet(x)).
Rain(road)!
IsLessEntrenched(~Wet(road), {Rain(road), wff1}).
"""


def test_the_believe_act_revises_with_priority_to_what_it_believes() -> None:
    # SNeBR, Prioritized Belief Revision: believe(p) makes p more entrenched than any
    # other possible culprit; told with "." it is as liable as any other.
    told = Runner()
    told(_ENTRENCHED + "~Wet(road).")
    assert told.ask("Wet(road)?") == ["Wet(road)"]
    believed = Runner()
    records = believed(_ENTRENCHED + "perform believe(~Wet(road))")
    (k,) = [r for r in records if r.type == "culprit"]
    assert k.extra["culprits"] == ["all(x)(Rain(x) => Wet(x))"]
    assert believed.ask("Wet(road)?") == ["~Wet(road)"]


def test_manual_revision_of_a_believe_act_offers_no_discarding_it() -> None:
    kb = Runner()
    kb.session.ask_user = asked = _Asked("a")
    kb(_ENTRENCHED.replace("br-mode auto", "br-mode manual") + "perform believe(~Wet(road))")
    assert asked.texts and "(please type a, c or r)" in asked.texts[0]
    assert "[d] to discard" not in asked.texts[0]


def test_the_culprit_dialogue_lists_what_each_possible_culprit_supports() -> None:
    # SNeBR, Manual Culprit Choosing: each possible culprit with every proposition it
    # supports, and how many.
    kb = Runner()
    kb.session.ask_user = asked = _Asked("r", "1")
    kb("all(x)(Pirate(x) => ~Educated(x)).\nPirate(bb)!\nEducated(bb).")
    text = asked.texts[1]
    assert "(2 supported propositions: (wff4 wff1) )" in text  # the rule, ~Educated(bb)
    assert "(2 supported propositions: (wff4 wff2) )" in text  # Pirate(bb), ~Educated(bb)
    assert "(1 supported proposition: (wff3) )" in text  # Educated(bb)


def test_a_context_made_a_superset_of_a_known_nogood_is_warned_of() -> None:
    # SNeBR, Warning About a Belief Space Known to be Contradictory.
    kb = Runner()
    kb("br-mode auto\nP.\nQ.\nall(x)(P => ~Q).")
    kb("~P.")
    assert not any("known to be contradictory" in w for w in kb.warnings())
    kb("set-context both {P, ~P}")
    assert kb.warnings()[-1] == (
        "context both is known to be contradictory: it holds the nogood {P, ~P}"
    )
    kb("set-context one {P}")
    assert "context one" not in kb.warnings()[-1]
    kb("add-to-context one {~P}")
    assert kb.warnings()[-1].startswith("context one is known to be contradictory")


class _Asked:
    """An interactive user who gives these answers in turn (and keeps what was asked)."""

    def __init__(self, *answers: str) -> None:
        self.answers = list(answers)
        self.texts: list[str] = []

    def __call__(self, text: str) -> str | None:
        self.texts.append(text)
        return self.answers.pop(0) if self.answers else None


def test_a_lisp_form_setting_fluents_is_read_as_data_for_the_fluent_order() -> None:
    kb = Runner()
    kb("set-mode-3\n^^\n(setq *fluents* '(Location |At|))\n^^")
    assert kb.session.revision.fluents == {"Location", "At"}
    kb("^(setf *fluents* nil)")
    assert kb.session.revision.fluents == set()
    kb("^(setq *fluents* (compute-them))")
    assert kb.session.revision.fluents == set()


def test_set_context_and_remove_from_context_take_the_terms_their_patterns_match() -> None:
    kb = Runner()
    kb("Owns(Ann, car).\nOwns(Ben, car).\nOwns(Cy, bike).")
    kb("set-context cars {Owns(?x, car)}")
    assert [str(h) for h in kb.session.kb.contexts["cars"]] == ["Owns(Ann, car)", "Owns(Ben, car)"]
    kb("remove-from-context cars Owns(Ann, ?y)")
    assert [str(h) for h in kb.session.kb.contexts["cars"]] == ["Owns(Ben, car)"]


def test_a_reply_line_that_answers_no_question_is_said_and_the_next_line_answers() -> None:
    kb = Runner()
    records = kb("br-mode manual\nall(x)(Fish(x) => ~Flies(x)).\nFlies(nemo).\nFish(nemo)!\n"
                 "5\nr\n7\n3\n")
    warned = [r.message or "" for r in records if r.type == "warning"]
    assert [w.split(":")[0] for w in warned] == ["5", "7"]
    assert "a number from 1 to 3" in warned[1]
    (k,) = [r for r in records if r.type == "culprit"]
    assert k.extra["how"] == "manual" and k.extra["culprits"] == ["Fish(nemo)"]
