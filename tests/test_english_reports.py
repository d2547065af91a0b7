"""English out: the agent's reports, checked against the transcripts of Appendix A."""

from __future__ import annotations

from pathlib import Path

import pytest

from sneps.english import Lexicon, Reporter
from sneps.snepslog import parse_term
from sneps.terms import Term

LEXICON_PATH = Path(__file__).resolve().parents[1] / "src" / "uxo" / "lexicon.toml"


@pytest.fixture(scope="module")
def lex() -> Lexicon:
    return Lexicon.load(LEXICON_PATH)


def t(text: str) -> Term:
    return parse_term(text)


class Heard:
    def __init__(self, lex: Lexicon) -> None:
        self.lines: list[str] = []
        self.reporter = Reporter(lex, self.lines.append)

    def run(self, script: str) -> list[str]:
        """One step a line: the runner's calls, in the transcript's order.

        The steps: ``start ACT``, ``end ACT``, ``stop ACT``, ``fail ACT``, ``abort ACT``, ``believe
        P``, ``flush``.
        """
        for line in script.strip().splitlines():
            step, _, arg = line.strip().partition(" ")
            if step == "flush":
                self.reporter.flush()
            elif step == "believe":
                self.reporter.believed(t(arg))
            else:
                self.reporter.act(step, t(arg))
        self.reporter.flush()
        return self.lines


def paper(text: str) -> list[str]:
    return [line.strip() for line in text.strip().splitlines()]


# --------------------------------------------------------------------------- single reports


@pytest.mark.parametrize(
    ("act", "start", "end"),
    [
        ("Goto(Z1)", "I am going to Z1.", "I went to Z1."),
        ("Turn-to(Z4)", "I am turning to Z4.", "I turned to Z4."),
        ("Search", "I am searching.", "I searched."),
        ("Pick-up", "I am picking up the UXO.", "I picked up the UXO."),
        ("Drop", "I am dropping the UXO.", "I dropped the UXO."),
        ("Recharge-battery", "I am recharging the battery.", "I recharged the battery."),
        ("Talk-to(you)", "I am talking to you.", "I talked to you."),
        ("Talk-to(Bill)", "I am talking to Bill.", "I talked to Bill."),
        ("Place-charge", "I am placing a charge.", "I placed the charge."),
        ("Hide", "I am hiding.", "I hid."),
    ],
)
def test_an_act_is_reported_when_it_starts_and_when_it_ends(
    act: str, start: str, end: str, lex: Lexicon
) -> None:
    assert Heard(lex).run(f"start {act}\nend {act}") == [start, end]


@pytest.mark.parametrize(
    ("state", "said"),
    [
        ("In(Z1)", "I am in Z1."),
        ("Near(UXO)", "I am near a UXO."),
        ("Holding(UXO)", "I am holding the UXO."),
        ("Facing(Z4)", "I am looking at Z4."),
        ("Empty-handed", "I am empty handed."),
        ("Battery-low", "The battery is low."),
        ("Battery-full", "The battery is full."),
        ("Cleared(Z1)", "Z1 is cleared."),
        ("Safe", "I am safe."),
        ("Explosion", "I am sensing an explosion."),
        ("Charge-placed", "The charge is on the UXO."),
        ("Motor-fault", "A motor needs service."),
        ("Failed(Goto(Z3))", "I could not go to Z3."),
    ],
)
def test_a_state_is_said_when_it_becomes_believed(state: str, said: str, lex: Lexicon) -> None:
    assert Heard(lex).run(f"believe {state}") == [said]


def test_states_believed_together_are_said_in_one_sentence(lex: Lexicon) -> None:
    assert Heard(lex).run("believe In(Z4)\nbelieve Battery-low") == [
        "I am in Z4 and the battery is low."
    ]
    assert Heard(lex).run("believe In(Z4)\nbelieve Battery-low\nbelieve Empty-handed") == [
        "I am in Z4, the battery is low and I am empty handed."
    ]


def test_a_state_believed_twice_before_a_flush_is_said_once(lex: Lexicon) -> None:
    assert Heard(lex).run("believe Safe\nbelieve Safe") == ["I am safe."]


def test_a_state_disbelieved_before_it_is_said_is_not_said(lex: Lexicon) -> None:
    h = Heard(lex)
    h.reporter.believed(t("Battery-low"))
    h.reporter.disbelieved(t("Battery-low"))
    h.reporter.flush()
    assert h.lines == []


def test_unknown_and_internal_propositions_are_not_reported(lex: Lexicon) -> None:
    assert Heard(lex).run(
        "believe Zone(Z1)\nbelieve Role(Z1, field)\nbelieve At(field)\nbelieve Armed\n"
        "believe complete(cascade(Search, Drop))\nbelieve ~Battery-low"
    ) == []


def test_complex_and_unknown_acts_are_not_reported(lex: Lexicon) -> None:
    assert Heard(lex).run(
        "start Clear-field\nend Clear-field\nstart Blow-up\nstart Park\nstart Wait\n"
        "start Finish-clearing\nstart cascade(Search, Drop)"
    ) == []


def test_a_stopped_act_says_nothing_as_in_the_paper(lex: Lexicon) -> None:
    assert Heard(lex).run("start Talk-to(you)\nstop Talk-to(you)\nstart Talk-to(you)") == [
        "I am talking to you.", "I am talking to you."
    ]


def test_a_lexicon_can_make_stops_spoken(lex: Lexicon) -> None:
    lines: list[str] = []
    spoken = Lexicon.loads('[reports]\nstop = "I stopped {gerund}"\n[acts.Hide]\nverb = "hide"')
    Reporter(spoken, lines.append).act("stop", t("Hide"))
    assert lines == ["I stopped hiding."]


def test_failed_and_aborted_acts(lex: Lexicon) -> None:
    assert Heard(lex).run("start Goto(Z3)\nfail Goto(Z3)\nabort Goto(Z1)") == [
        "I am going to Z3.", "I could not go to Z3.", "I gave up going to Z1."
    ]


def test_a_failure_is_said_once_when_both_the_act_and_the_belief_report_it(lex: Lexicon) -> None:
    assert Heard(lex).run("fail Goto(Z3)\nbelieve Failed(Goto(Z3))") == ["I could not go to Z3."]
    assert Heard(lex).run("believe Failed(Goto(Z3))\nflush\nfail Goto(Z3)") == [
        "I could not go to Z3."
    ]
    assert Heard(lex).run("believe Failed(Goto(Z3))\nfail Goto(Z3)") == ["I could not go to Z3."]
    # a second attempt that fails again is reported again
    assert Heard(lex).run(
        "fail Goto(Z3)\nbelieve Failed(Goto(Z3))\nstart Goto(Z3)\nfail Goto(Z3)"
    ) == ["I could not go to Z3.", "I am going to Z3.", "I could not go to Z3."]


def test_a_start_report_first_says_what_was_believed_before(lex: Lexicon) -> None:
    assert Heard(lex).run("believe In(Z1)\nstart Search") == ["I am in Z1.", "I am searching."]


def test_describe_act_and_state_forms(lex: Lexicon) -> None:
    r = Reporter(lex, lambda s: None)
    assert r.describe_act(t("Goto(Z3)"), "progressive") == "going to Z3"
    assert r.describe_act(t("Goto(Z3)"), "gerund") == "going to Z3"
    assert r.describe_act(t("Goto(Z3)"), "past") == "went to Z3"
    assert r.describe_act(t("Goto(Z3)"), "base") == "go to Z3"
    assert r.describe_act(t("Place-charge"), "past") == "placed the charge"
    assert r.describe_act(t("Clear-field"), "gerund") == "clearing the field"
    assert r.describe_act(t("Frobnicate"), "past") is None
    assert r.describe_state(t("Cleared(Z2)")) == "Z2 is cleared"
    assert r.describe_state(t("At(drop-off)")) == "I am at the drop-off zone"
    assert r.describe_state(t("Zone(Z2)")) is None
    with pytest.raises(ValueError):
        r.describe_act(t("Search"), "future")


# --------------------------------------------------------------------------- Appendix A

GATHER = """
start Goto(Z1)
end Goto(Z1)
believe In(Z1)
start Search
end Search
believe Near(UXO)
start Pick-up
end Pick-up
believe Holding(UXO)
start Turn-to(Z4)
end Turn-to(Z4)
believe Facing(Z4)
start Goto(Z4)
end Goto(Z4)
believe In(Z4)
start Drop
end Drop
believe Empty-handed
start Turn-to(Z1)
end Turn-to(Z1)
believe Facing(Z1)
start Goto(Z1)
end Goto(Z1)
believe In(Z1)
start Search
end Search
believe Near(UXO)
start Pick-up
end Pick-up
believe Holding(UXO)
start Turn-to(Z4)
end Turn-to(Z4)
believe Facing(Z4)
start Goto(Z4)
end Goto(Z4)
believe In(Z4)
believe Battery-low
start Drop
end Drop
believe Empty-handed
start Turn-to(Z3)
end Turn-to(Z3)
believe Facing(Z3)
start Goto(Z3)
end Goto(Z3)
believe In(Z3)
start Recharge-battery
end Recharge-battery
believe Battery-full
start Talk-to(you)
start Turn-to(Z1)
end Turn-to(Z1)
believe Facing(Z1)
start Goto(Z1)
end Goto(Z1)
believe In(Z1)
start Search
believe Cleared(Z1)
stop Search
start Turn-to(Z2)
end Turn-to(Z2)
believe Facing(Z2)
start Goto(Z2)
end Goto(Z2)
believe In(Z2)
"""

# The agent's lines of the paper's Gather-Objects transcript, as printed, except: the
# second "I am near the UXO." (we always say "a UXO"), "a battery is low" (a typo: "the
# battery"), and "the battery is full." (we capitalise every sentence).
GATHER_PAPER = """
I am going to Z1.
I went to Z1.
I am in Z1.
I am searching.
I searched.
I am near a UXO.
I am picking up the UXO.
I picked up the UXO.
I am holding the UXO.
I am turning to Z4.
I turned to Z4.
I am looking at Z4.
I am going to Z4.
I went to Z4.
I am in Z4.
I am dropping the UXO.
I dropped the UXO.
I am empty handed.
I am turning to Z1.
I turned to Z1.
I am looking at Z1.
I am going to Z1.
I went to Z1.
I am in Z1.
I am searching.
I searched.
I am near a UXO.
I am picking up the UXO.
I picked up the UXO.
I am holding the UXO.
I am turning to Z4.
I turned to Z4.
I am looking at Z4.
I am going to Z4.
I went to Z4.
I am in Z4 and the battery is low.
I am dropping the UXO.
I dropped the UXO.
I am empty handed.
I am turning to Z3.
I turned to Z3.
I am looking at Z3.
I am going to Z3.
I went to Z3.
I am in Z3.
I am recharging the battery.
I recharged the battery.
The battery is full.
I am talking to you.
I am turning to Z1.
I turned to Z1.
I am looking at Z1.
I am going to Z1.
I went to Z1.
I am in Z1.
I am searching.
Z1 is cleared.
I am turning to Z2.
I turned to Z2.
I am looking at Z2.
I am going to Z2.
I went to Z2.
I am in Z2.
"""


def test_the_gather_objects_transcript_of_appendix_a_is_said_as_printed(lex: Lexicon) -> None:
    assert Heard(lex).run(GATHER) == paper(GATHER_PAPER)


BLOWUP = """
start Goto(Z1)
end Goto(Z1)
believe In(Z1)
start Search
end Search
believe Near(UXO)
start Place-charge
believe Empty-handed
flush
end Place-charge
believe Charge-placed
believe Armed
start Hide
end Hide
believe Safe
believe Battery-low
start Turn-to(Z3)
end Turn-to(Z3)
believe Facing(Z3)
start Goto(Z3)
end Goto(Z3)
believe In(Z3)
start Recharge-battery
believe Explosion
flush
end Recharge-battery
believe Battery-full
start Talk-to(you)
start Turn-to(Z1)
end Turn-to(Z1)
believe Facing(Z1)
start Goto(Z1)
end Goto(Z1)
believe In(Z1)
start Search
believe Cleared(Z1)
stop Search
start Turn-to(Z2)
end Turn-to(Z2)
believe Facing(Z2)
start Goto(Z2)
end Goto(Z2)
believe In(Z2)
believe Battery-low
start Turn-to(Z3)
end Turn-to(Z3)
believe Facing(Z3)
start Goto(Z3)
end Goto(Z3)
believe In(Z3)
start Recharge-battery
end Recharge-battery
believe Battery-full
start Talk-to(you)
"""

# The agent's lines of the paper's Blow-up Objects transcript ("The robot has a charge."
# and "The charge is on the UXO." printed next to the world's lines are the world's).
BLOWUP_PAPER = """
I am going to Z1.
I went to Z1.
I am in Z1.
I am searching.
I searched.
I am near a UXO.
I am placing a charge.
I am empty handed.
I placed the charge.
The charge is on the UXO.
I am hiding.
I hid.
I am safe and the battery is low.
I am turning to Z3.
I turned to Z3.
I am looking at Z3.
I am going to Z3.
I went to Z3.
I am in Z3.
I am recharging the battery.
I am sensing an explosion.
I recharged the battery.
The battery is full.
I am talking to you.
I am turning to Z1.
I turned to Z1.
I am looking at Z1.
I am going to Z1.
I went to Z1.
I am in Z1.
I am searching.
Z1 is cleared.
I am turning to Z2.
I turned to Z2.
I am looking at Z2.
I am going to Z2.
I went to Z2.
I am in Z2 and the battery is low.
I am turning to Z3.
I turned to Z3.
I am looking at Z3.
I am going to Z3.
I went to Z3.
I am in Z3.
I am recharging the battery.
I recharged the battery.
The battery is full.
I am talking to you.
"""


def test_the_blow_up_objects_transcript_of_appendix_a_is_said_as_printed(lex: Lexicon) -> None:
    assert Heard(lex).run(BLOWUP) == paper(BLOWUP_PAPER)


class _CountingLexicon:
    """A lexicon that counts how often it is asked for an act's or a state's words."""

    def __init__(self, lex: Lexicon) -> None:
        self.lex = lex
        self.asked = 0

    def report(self, phase: str, act: Term) -> str | None:
        self.asked += 1
        return self.lex.report(phase, act)

    def is_reported_state(self, p: Term) -> bool:
        self.asked += 1
        return self.lex.is_reported_state(p)

    def describe_state(self, p: Term) -> str | None:
        self.asked += 1
        return self.lex.describe_state(p)


def test_a_reporter_asks_its_lexicon_for_the_words_of_an_act_or_state_once(
    lex: Lexicon,
) -> None:
    counting = _CountingLexicon(lex)
    lines: list[str] = []
    r = Reporter(counting, lines.append)  # type: ignore[arg-type]
    for _ in range(3):
        r.act("start", t("Goto(Z3)"))
        r.believed(t("In(Z3)"))
        r.act("end", t("Goto(Z3)"))
    assert counting.asked == 5  # start and its failure, end, the state's two questions
    assert lines == ["I am going to Z3.", "I went to Z3.", "I am in Z3."] * 2 + [
        "I am going to Z3.", "I went to Z3."]


def test_a_reporter_given_another_lexicon_says_its_words(lex: Lexicon) -> None:
    lines: list[str] = []
    r = Reporter(lex, lines.append)
    r.act("start", t("Hide"))
    r.lexicon = Lexicon.loads('[reports]\nstart = "I am starting to {gerund}"\n'
                              '[acts.Hide]\nverb = "hide"\n')
    r.act("start", t("Hide"))
    assert lines == ["I am hiding.", "I am starting to hiding."]
