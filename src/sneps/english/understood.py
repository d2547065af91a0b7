"""What a sentence is understood as: a command, knowledge, a question or a refusal."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from sneps.terms import Term

__all__ = ["Ask", "AskKind", "NotUnderstood", "Perform", "ResumeCommand", "StopCommand", "Tell",
           "Understood"]


@dataclass(frozen=True)
class Perform:
    """A command: perform ``act`` (``urgent``: "Go to Z3 now.")."""

    act: Term
    urgent: bool = False


@dataclass(frozen=True)
class StopCommand:
    """A command to stop everything: "Stop." / "Stop what you are doing."."""


@dataclass(frozen=True)
class ResumeCommand:
    """A command to take up again what "Stop." gave up: "Continue." / "Carry on."."""


@dataclass(frozen=True)
class Tell:
    """Knowledge told: the propositions to believe, and the sentence they were told in.

    The propositions are rules or ``Holds(...)`` beliefs.
    """

    terms: tuple[Term, ...]
    text: str


class AskKind(StrEnum):
    """What a question asks (:attr:`Ask.kind`), with the example that asks it.

    ``WHERE``, ``GOING``, ``WHERE_IS`` and ``NAMES`` are not the skeleton's: they are the
    names of questions of a lexicon (``[questions.where]``...; the defaults, and the UXO
    agent's). Any question of a lexicon is asked as an :class:`Ask` whose kind is its name.
    """

    WHERE = "where"            #: "Where are you?"
    GOING = "going"            #: "Where are you going?"
    DOING = "doing"            #: "What are you doing?"
    DOING_ACT = "doing-act"    #: "Are you searching?" (``term``: the act)
    YES_NO = "yes-no"          #: "Is the battery low?" (``term``: the state)
    WHY = "why"                #: "Why are you going to Z3?" (``term``: the act; None: "Why?")
    WHY_DID = "why-did"        #: "Why did you go to Z3?" (``term``: the act)
    HOW = "how"                #: "How is the battery?" (``subject``, ``terms``: its states)
    GOAL = "goal"              #: "What are you trying to do?"
    DONE = "done"              #: "Are you done?"
    WHERE_IS = "where-is"      #: "Where is the recharging station?" (``term``: the name)
    NAMES = "names"            #: "What zones do you know?"
    STATUS = "status"          #: "How are you?"
    HELP = "help"              #: "Help.", "What can you do?"
    HELLO = "hello"            #: "Hello."
    THANKS = "thanks"          #: "Thank you."
    COUNT = "count"            #: "How many zones are cleared?" (``term``: the state, open)

    def __repr__(self) -> str:
        """Return the repr of the string, as ``Ask`` showed before kinds were an enum."""
        return repr(self.value)


@dataclass(frozen=True)
class Ask:
    """A question, or a word to the agent that it answers, like "Help." or "Thanks.".

    ``kind`` is an :class:`AskKind` (equal to its string: ``Ask("where")`` works);
    ``term`` is the act, state or name asked about, ``terms`` and ``subject`` the states
    and the words of a "How is ...?" question.
    """

    kind: str
    term: Term | None = None
    terms: tuple[Term, ...] = ()
    subject: str = ""


@dataclass(frozen=True)
class NotUnderstood:
    """A sentence not understood; ``message`` is the reply, naming the word at fault."""

    message: str


Understood = Perform | StopCommand | ResumeCommand | Tell | Ask | NotUnderstood
