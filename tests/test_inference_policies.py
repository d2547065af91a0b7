"""What inference does for SNeRE's policies (SNePS 2.8 manual, SNeRE in SNePSLOG).

``ifdo(p, a)`` acts when SNIP backchains into ``p``; a ``whendo``/``wheneverdo`` that a rule
concludes acts when SNIP forward chains into its condition; ``P!`` reports what it derived.
"""

from __future__ import annotations

from sneps.inference import Reasoner
from sneps.snepslog import parse_term

from conftest import Runner, says


def test_an_ifdo_acts_when_its_proposition_is_asked_though_not_believed(kb: Runner) -> None:
    kb('ifdo(Open(door), say("checking the door")).')
    assert says(kb, "Open(door)?") == ["checking the door"]
    kb("Open(door).")
    assert says(kb, "Open(door)?") == ["checking the door"]
    assert says(kb, "Open(window)?") == []


def test_an_ifdo_acts_when_its_proposition_is_a_subgoal(kb: Runner) -> None:
    kb('ifdo(Open(door), say("checking the door")). Open(door) => Draughty(room).')
    assert says(kb, "Draughty(room)?") == ["checking the door"]


def test_a_quantified_ifdo_acts_for_the_instance_asked(kb: Runner) -> None:
    kb('all(x)(ifdo(Open(x), say("checking", x))).')
    assert says(kb, "Open(gate)?") == ["checking gate"]


def test_a_whendo_concluded_by_a_rule_fires_on_forward_inference(kb: Runner) -> None:
    kb('Guest({ann, bob}). all(g)(Guest(g) => whendo(Arrived(g), say("welcome", g))).')
    assert says(kb, "Arrived(bob)!") == ["welcome bob"]
    assert says(kb, "Arrived(ann).") == []  # no forward inference, no policy derived


def test_a_wheneverdo_concluded_by_a_rule_fires_on_forward_inference(kb: Runner) -> None:
    kb('all(g)(Guest(g) => wheneverdo(Arrived(g), say("hello", g))). Guest(cy).')
    assert says(kb, "Arrived(cy)!") == ["hello cy"]
    assert says(kb, "Arrived(dee)!") == []


def test_forward_inference_returns_what_became_believed_in_order() -> None:
    r = Reasoner()
    r.tell(parse_term("all(x)(Man(x) => Mortal(x))"))
    r.tell(parse_term("all(x)(Mortal(x) => Dies(x))"))
    new = r.tell(parse_term("Man(socrates)"), forward=True)
    assert [str(p) for p in new] == ["Man(socrates)", "Mortal(socrates)", "Dies(socrates)"]
    assert r.tell(parse_term("Man(socrates)"), forward=True) == []
    assert [str(p) for p in r.tell(parse_term("Man(plato)"))] == ["Man(plato)"]
