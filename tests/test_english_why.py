"""Why, in English: the reasons of an act, said in the past once its cause is gone."""

from __future__ import annotations

from english_helpers import reply, t
from sneps.english import (
    Explanation,
    Lexicon,
)
from sneps.english.lexicon import past_of, words_of


def test_the_past_of_a_statement_is_derived() -> None:
    def past(text: str) -> str | None:
        said = past_of(tuple(words_of(text)))
        return None if said is None else " ".join(str(w) for w in said)

    assert past("the battery is low") == "the battery was low"
    assert past("I am in Z4") == "I was in Z4"
    assert past("a motor needs service") == "a motor needed service"
    assert past("I have a UXO") == "I had a UXO"
    assert past("the charge did not go off") == "the charge did not go off"


def test_why_says_a_cause_that_no_longer_holds_in_the_past(lex: Lexicon) -> None:
    why = Explanation(act=t("Talk-to(you)"), how="policy", trigger=t("Battery-low"),
                      situation=(t("Battery-low"),))
    assert reply("Why are you talking to me?", lex, ["Battery-low"], ongoing=["Talk-to(you)"],
                 why={"Talk-to(you)": why}) == "I am talking to you, because the battery is low."
    assert reply("Why are you talking to me?", lex, ["Battery-full"], ongoing=["Talk-to(you)"],
                 why={"Talk-to(you)": why}) == "I am talking to you, because the battery was low."


def test_why_finds_the_gone_cause_of_an_act_started_by_a_policy_in_the_policies(
    lex: Lexicon,
) -> None:
    # The executive gives no trigger once it no longer holds; the policy that starts the act
    # says what it was.
    policies = [
        "wheneverdo(Battery-low, Talk-to(you))",
        "wheneverdo(Battery-low, Recharge-battery)",
    ]
    why = Explanation(act=t("Talk-to(you)"), how="policy")
    assert (
        reply(
            "Why are you talking to me?",
            lex,
            [*policies, "Battery-full"],
            ongoing=["Talk-to(you)"],
            why={"Talk-to(you)": why},
        )
        == "I am talking to you, because the battery was low."
    )
    # and for an act done for it (going to the recharging station to recharge)
    whys = {
        "Goto(Z3)": Explanation(
            act=t("Goto(Z3)"), purpose=t("Recharge-battery"), how="precondition"
        ),
        "Recharge-battery": Explanation(act=t("Recharge-battery"), how="policy"),
    }
    assert reply("Why are you going to Z3?", lex, policies, ongoing=["Goto(Z3)"], why=whys) == (
        "I am going to Z3 to recharge the battery, because the battery was low.")
