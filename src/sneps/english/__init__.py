"""English for a SNePS agent: commands, knowledge and questions in; reports and answers out.

The layer knows no domain: a :class:`Lexicon` (TOML data, e.g. ``uxo/lexicon.toml``) gives
the words of one.

- :func:`understand` turns a sentence into a :class:`Perform`, :class:`StopCommand`,
  :class:`Tell`, :class:`Ask` or :class:`NotUnderstood`;
- :class:`Reporter` says what the agent does and comes to believe ("I am going to Z1.",
  "I am in Z4 and the battery is low.");
- :func:`answer` answers an :class:`Ask` from the knowledge base, the on-going acts and
  the executive's :class:`Explanation` of an act.

The lexicon format
------------------

::

    [names]            kind = "zone"      the kind of the run's names (Lexicon.with_names)
    [roles.R]          hear = ["the field"]   phrases for the name that plays role R; the
                                          role itself (At(R)) is said as the first phrase
    [individuals.X]    kind, say ("you"), hear (["me"]); term (default: X)
    [acts.F]           verb (a lemma: "go"), rest ("to {0}"), past_rest ("the charge"),
                       args (kinds of F's arguments) or term (a SNePSLOG pattern whose
                       ?variables are the arguments), report (default true), commands
    [states.F]         say ("I am in {0}", first person, what the agent says), hear,
                       question, negative, past ("the battery was low"), args/term,
                       unique, excludes, report
    [questions]        where = "In"     the state that answers "Where are you?"
                       going = "Goto"   the act that answers "Where are you going?"
    [reports]          start/end/stop/fail/abort templates: "I am {progressive}",
                       "I {past}", "" (stop: silent), "I could not {base}", "I gave up {gerund}"
    [logic]            holds/higher/now/abort/policy/sequence: "Holds", "p-higher", "NOW",
                       "abandon", "wheneverdo", "snsequence"

``{0}`` is the first argument (in the order its variable first occurs in the pattern); an
argument of kind ``act`` takes a form: ``{0:progressive}``, ``{0:past}``, ``{0:base}``.
Argument kinds are the names' kind, the individuals' kinds, ``role`` and ``act``. Verb
forms are never stored: lemminflect gives them (``going``/``went``, ``hiding``/``hid``).

What is derived from the lexicon
--------------------------------

- commands: verb + rest (and past_rest), plus ``commands``; -ing phrases (priorities, why
  questions): the -ing form of the verb + rest, and of each command's first word
  ("heading to Z3" for "head to {0}"), which yields to any phrase as written;
- what the user says for a state: ``say`` and ``hear`` with the person shift (I am -> you
  are, my -> your, I was -> you were); subjectless "if in Z4" for "you are ..." states;
- yes-no questions: subject-auxiliary inversion ("is the battery low"), or do-support for a
  verb in the third person or past ("does a motor need service"), else ``question``;
- negations for "No, ..." answers the same way ("the battery is not low", "a motor does
  not need service"), else ``negative``; the past for reasons gone the same way ("the
  battery was low", "a motor needed service"), else ``past``;
- "How is the battery?": the subjects of the states without slots ("the battery", "your
  battery"), each asking about the states said of it.

Decisions
---------

- Sentences are single; case, punctuation, extra spaces and contractions ("what's") do not
  matter, nor do politeness and ways of asking before a command ("please", "could you",
  "I want you to", "go and", "start ...ing") or after it ("please", "for me", "thanks",
  "again"); "now", "immediately", "right away", "at once" make a command urgent. Commands
  joined by "and", "then", "and then" are one act of the lexicon's ``[logic] sequence``
  (``snsequence`` unless it says otherwise; the agent's says ``cascade``).
- Questions may be embedded: "Tell me where you are.", "Do you know whether the battery is
  low?". "Help."/"What can you do?" lists the acts of the lexicon (the complex ones, those
  not reported, first); "Hello." and "Thanks." get a civil reply.
- What cannot be commanded is answered with what can: "Stop searching." (only everything
  can be stopped), "Don't talk to Bill." (tell a priority instead).
- A phrase without arguments beats a templated one: "Go to the parking zone." is ``Park``.
- The first entry to claim a phrase keeps it (later duplicates are dropped).
- Not understood: a word outside the vocabulary is named (``I do not know the word
  "purple".``); else the first word the grammar did not expect, with what came before
  (``I do not understand "is" after "Who".``); a first word that cannot start a sentence
  names the sentence; a sentence that stops short is said to be unfinished. Each reply says
  what the agent can do: with the verb of a command, what it can do with that verb
  (``I do not know how to clear Z1. I can clear the field.``); else a pointer to "help".
- A plain statement ("The battery is low.") is not taken as knowledge: the agent's states
  come from perception. Told knowledge is priorities (``Holds(p-higher(a, b), NOW)``),
  conditional priorities (``S => ...``; "and" gives ``&=>``, "or" gives ``v=>``), "abort"
  under a condition (``S => Holds(abandon(everything), NOW)``), and policies "When S, <command>."
  (``wheneverdo(S, act)``).
- Reports: a stopped act is silent (as in Appendix A); a start report first flushes the
  states believed before it; a failure reported both by the act and by a ``Failed(a)``
  belief is said once; states marked ``report = false`` (``At``, ``Armed``) are said only
  in answers.
- Answers: yes when the state is derived, no when its negation is, or when another
  instance of a ``unique`` state, or a state that ``excludes`` it (both ways), is derived
  ("No, I am in Z3.", "No, the battery is full."); otherwise "I do not know whether ...".
  "Why" cites the purpose, then the trigger and situation, then the priorities, leaving out
  what the lexicon cannot say; "because you told me to" for a command with nothing else.
  Each reason is said as it is now: in the present when it holds, in the past when it no
  longer does ("because the battery was low"). An act started by a policy whose trigger is
  no longer given (the executive drops a trigger gone) gets it back from the policies that
  start the act (``wheneverdo(Battery-low, Talk-to(you))``), when only one of them has a
  condition that no longer holds.
"""

from sneps.english.answers import HOWS, Explanation, Reasons, answer
from sneps.english.grammar import (
    Ask,
    NotUnderstood,
    Perform,
    StopCommand,
    Tell,
    Understood,
    grammar_text,
    understand,
)
from sneps.english.lexicon import ACT_FORMS, Lexicon, LexiconError, inflect, join_and, sentence
from sneps.english.reporter import Reporter

__all__ = [
    "ACT_FORMS",
    "HOWS",
    "Ask",
    "Explanation",
    "Lexicon",
    "LexiconError",
    "NotUnderstood",
    "Perform",
    "Reasons",
    "Reporter",
    "StopCommand",
    "Tell",
    "Understood",
    "answer",
    "grammar_text",
    "inflect",
    "join_and",
    "sentence",
    "understand",
]
