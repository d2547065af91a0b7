"""Answers to questions, from the beliefs, the acts on-going and why they are done.

"I am in Z1.", "I am going to Z3 and talking to you.", "No, the battery is full.", "I am
going to Z3 to recharge the battery, because the battery is low, and recharging the
battery has higher priority than searching."
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import NamedTuple, Protocol

from sneps.english.entries import Answer, Question
from sneps.english.lexicon import Lexicon
from sneps.english.measures import (
    DEFAULT_REPLIES,
    Reading,
    counted,
    counted_state,
    held_clauses,
    read_for,
    reply,
    subject_states,
)
from sneps.english.templates import ACT_KIND
from sneps.english.understood import Ask, AskKind
from sneps.english.words import join_and, sentence
from sneps.inference import Reasoner
from sneps.terms import App, Not, Term, app, neg, sym, var

__all__ = ["HOWS", "Explanation", "ReasonKind", "Reading", "Reasons", "answer", "help_text"]


class ReasonKind(StrEnum):
    """How an act came to be done (:attr:`Explanation.how`)."""

    PRECONDITION = "precondition"  #: to achieve the precondition of its purpose
    PLAN = "plan"                  #: a step of its purpose's plan
    POLICY = "policy"              #: a policy triggered by a belief
    COMMAND = "command"            #: the user asked for it
    PRIORITY = "priority"          #: it went first because of priorities

    def __repr__(self) -> str:
        """Return the repr of the string, as ``Explanation`` showed before kinds were an enum."""
        return repr(self.value)


#: How an act came to be done (:attr:`Explanation.how`), as strings.
HOWS: tuple[str, ...] = tuple(k.value for k in ReasonKind)


@dataclass(frozen=True)
class Explanation:
    """Why the agent does ``act``, as the executive knows it.

    - ``purpose``: the act it is done for (``Recharge-battery`` for ``Goto(Z3)``), or None;
    - ``how``: how it came to be done: ``"precondition"`` (to achieve the precondition of
      ``purpose``), ``"plan"`` (a step of ``purpose``'s plan), ``"policy"`` (a policy
      triggered by ``trigger``), ``"command"`` (the user asked for it), ``"priority"``
      (it went first because of ``priorities``);
    - ``trigger``: the belief that triggered the policy (``Battery-low``), or None;
    - ``priorities``: the ``Holds(p-higher(a, b), NOW)`` beliefs that made it go first;
    - ``situation``: the beliefs those priorities rest on (``In(Z4)``, ``Battery-low``).
    """

    act: Term
    purpose: Term | None = None
    how: str = ReasonKind.COMMAND
    trigger: Term | None = None
    priorities: tuple[Term, ...] = ()
    situation: tuple[Term, ...] = ()


class Reasons(Protocol):
    """What :func:`answer` reads of an explanation of why an act is done.

    An :class:`Explanation`, or any object with the same attributes (the executive's own
    record of why it does an act).
    """

    @property
    def act(self) -> Term:
        """The act explained."""
    @property
    def purpose(self) -> Term | None:
        """The act it is done for, if any."""
    @property
    def how(self) -> str:
        """How it came to be done (a :class:`ReasonKind`)."""
    @property
    def trigger(self) -> Term | None:
        """The belief or percept that triggered it, if any."""
    @property
    def priorities(self) -> tuple[Term, ...]:
        """The priorities that put it first."""
    @property
    def situation(self) -> tuple[Term, ...]:
        """The beliefs those priorities rest on."""


_Answerer = Callable[[Ask, "_Context"], str | None]


@dataclass(frozen=True)
class _Context:
    """What an answer is made from: the beliefs, the acts on-going, their reasons, the words."""

    reasoner: Reasoner
    ongoing: Sequence[Term]
    explain: Callable[[Term], Reasons | None]
    lexicon: Lexicon
    read: Callable[[str], Reading | None] | None = None


def _answer_why(q: Ask, c: _Context) -> str:
    if q.term is None:
        return _why_now(c.ongoing, c.explain, c.reasoner, c.lexicon)
    if c.lexicon.act_entry(q.term) is None and c.lexicon.state_entry(q.term) is not None:
        return _why_state(q.term, c.reasoner, c.lexicon)
    return _why(q.term, c.ongoing, c.explain, c.reasoner, c.lexicon)


def _why_state(p: Term, reasoner: Reasoner, lexicon: Lexicon) -> str:
    """Answer "Why are you holding the UXO?": what the belief rests on.

    A state derived is said
    with the beliefs it rests on ("I am at the field because I am in Z1"); one perceived,
    with the act that has it as its goal ("because I picked up the UXO"), else as sensed.
    (Issue 18.)
    """
    said = lexicon.describe_state(p) or str(p)
    if not reasoner.holds(p):
        return sentence(lexicon.describe_negated_state(p) or f"it is not so that {said}")
    kb = reasoner.kb
    if not kb.is_hypothesis(p):
        rests = [s for q in sorted(kb.support(p), key=str)
                 if q is not p and (s := lexicon.describe_state(q)) is not None]
        if rests:
            return sentence(f"{said} because {join_and(list(dict.fromkeys(rests)))}")
    acts = [a for g in reasoner.ask(app("Goal", var("?a"), p))
            if isinstance(g, App) and (a := lexicon.describe_act(g.args[0], "past")) is not None]
    if acts:
        return sentence(f"{said} because I {acts[0]}")
    return sentence(f"{said}: that is what I sense")


def _answer_done(q: Ask, c: _Context) -> str:
    doing = _doing_phrases(c.ongoing, c.lexicon)
    return ("No, I am " + join_and(doing) + ".") if doing else "Yes: I am not doing anything."


# The answer to each kind of question the skeleton asks; those that need a term give None
# without one. The lexicon's own questions (``[questions]``) are answered by what answers
# them (:func:`_lexicon_answer`).
_ANSWERS: dict[str, _Answerer] = {
    AskKind.DOING: lambda q, c: _doing(c.ongoing, c.lexicon, c.explain),
    AskKind.DOING_ACT: lambda q, c: (None if q.term is None
                                     else _doing_act(q.term, c.ongoing, c.explain, c.lexicon)),
    AskKind.YES_NO: lambda q, c: None if q.term is None else _yes_no(q.term, c.reasoner, c.lexicon),
    AskKind.WHY: _answer_why,
    AskKind.WHY_DID: lambda q, c: (None if q.term is None else
                                   _why_did(q.term, c.ongoing, c.explain, c.reasoner, c.lexicon)),
    AskKind.HOW: lambda q, c: _how(q, c.reasoner, c.lexicon),
    AskKind.GOAL: lambda q, c: _goal(c.ongoing, c.explain, c.lexicon),
    AskKind.DONE: _answer_done,
    AskKind.STATUS: lambda q, c: _status(c.ongoing, c.reasoner, c.lexicon, c.explain),
    AskKind.HELP: lambda q, c: help_text(c.lexicon),
    AskKind.HELLO: lambda q, c: "Hello. " + help_text(c.lexicon, short=True),
    AskKind.THANKS: lambda q, c: "You are welcome.",
    AskKind.COUNT: lambda q, c: _count_any(q, c),
}


def answer(
    q: Ask,
    *,
    reasoner: Reasoner,
    ongoing: Sequence[Term],
    explain: Callable[[Term], Reasons | None],
    lexicon: Lexicon,
    read: Callable[[str], Reading | None] | None = None,
) -> str:
    """Return the agent's answer to ``q``, one or a few sentences of English.

    ``read`` gives the body's reading of a name (``"battery"``), or None when the body
    reads no such thing: what answers a question of the lexicon's ``reading = NAME``.
    Nothing read is told to the knowledge base.
    """
    c = _Context(reasoner, ongoing, explain, lexicon, read)
    asked = lexicon.question_named(q.kind)
    said: str | None
    if asked is not None:
        said = _lexicon_answer(asked, q, c)
    else:
        found = _ANSWERS.get(q.kind)
        said = None if found is None else found(q, c)
    return "I do not know how to answer that." if said is None else said


def help_text(lexicon: Lexicon, short: bool = False) -> str:
    """Say what the agent can be told and asked, from its lexicon: "I can clear the field, ...".

    ``short``: the tasks only (the acts not reported as they run, which are the complex
    ones), and a pointer to "help".
    """
    tasks = [a for a in lexicon.acts if not a.report]
    acts = tasks if short and tasks else [*tasks, *(a for a in lexicon.acts if a.report)]
    can = list(dict.fromkeys(lexicon.command_phrase(a) for a in acts))
    # "wait" says less than "wait some number of seconds": only the longer is said
    can = [p for p in can if not any(o != p and o.startswith(p + " ") for o in can)]
    if short:
        return f"I can {join_and(can)}; say \"help\" to hear more."
    asked = [h for q in lexicon.questions.values() if (h := q.replies.get("help"))]
    return (f"I can {join_and(can)}. Ask me {', '.join([*asked, 'what I am doing and why'])}, "
            f"or whether something holds; tell me what has priority over what; or say "
            f"\"Stop.\".")


def _positive(answers: Sequence[Term]) -> list[Term]:
    return [a for a in answers if not isinstance(a, Not)]


def _doing_phrases(ongoing: Sequence[Term], lexicon: Lexicon) -> list[str]:
    return list(dict.fromkeys(d for a in ongoing if lexicon.is_reported(a)
                              and (d := lexicon.describe_act(a, "progressive")) is not None))


def _doing(ongoing: Sequence[Term], lexicon: Lexicon,
           explain: Callable[[Term], Reasons | None] | None = None) -> str:
    phrases = _doing_phrases(ongoing, lexicon)
    if not phrases and explain is not None:
        # An act not reported as it runs is said when the user asked for it ("Wait 10
        # seconds.": "I am waiting 10 seconds."), not when a plan does it.
        phrases = list(dict.fromkeys(
            d for a in ongoing if (why := explain(a)) is not None
            and why.how == ReasonKind.COMMAND and why.purpose is None
            and (d := lexicon.describe_act(a, "progressive")) is not None))
    if not phrases:
        return "I am not doing anything."
    return sentence("I am " + join_and(phrases))


def _goal(ongoing: Sequence[Term], explain: Callable[[Term], Reasons | None],
          lexicon: Lexicon) -> str:
    """"What are you trying to do?": what the on-going acts are done for, at the top."""
    tops: list[str] = []
    for a in ongoing:
        cur, seen = a, {a}
        why = explain(a)
        while why is not None and why.purpose is not None and why.purpose not in seen:
            cur = why.purpose
            seen.add(cur)
            why = explain(cur)
        said = lexicon.describe_act(cur, "base")
        if said is not None and said not in tops:
            tops.append(said)
    if not tops:
        return "I am not doing anything."
    return sentence("I am trying to " + join_and(tops))


def _role_phrase(name: Term, lexicon: Lexicon) -> str | None:
    for role, n in lexicon.role_names.items():
        if n == str(name):
            hears = lexicon.roles[role][1]
            return " ".join(hears[0]) if hears else role
    return None


def _doing_act(act: Term, ongoing: Sequence[Term], explain: Callable[[Term], Reasons | None],
               lexicon: Lexicon) -> str:
    """Answer "Are you searching?": yes when the act is under way, else what is being done.

    Under way: an act of the body on-going, or an act done for, like clearing the field.
    """
    said = lexicon.describe_act(act, "progressive") or f"doing {act}"
    if act in ongoing or explain(act) is not None:
        return f"Yes, I am {said}."
    doing = _doing_phrases(ongoing, lexicon)
    if doing:
        return "No, I am " + join_and(doing) + "."
    return "No, I am not doing anything."


def _yes_no(p: Term, reasoner: Reasoner, lexicon: Lexicon) -> str:
    said = lexicon.describe_state(p) or str(p)
    answers = reasoner.ask(p)
    if p in answers:
        return "Yes, " + said + "."
    if neg(p) in answers:
        negated = lexicon.describe_negated_state(p) or f"it is not the case that {said}"
        return "No, " + negated + "."
    found = lexicon.state_entry(p)
    if found is not None:
        entry, _ = found
        others: list[Term] = []
        if entry.unique and entry.slots:  # in one zone at a time: "No, I am in Z3."
            others = [a for a in _positive(reasoner.ask(entry.pattern))
                      if a is not p and entry.match(a) is not None]
        for other in lexicon.excluded_by(entry.label):  # "No, the battery is full."
            if not other.slots and reasoner.holds(other.pattern):
                others.append(other.pattern)
        clauses = [c for a in others if (c := lexicon.describe_state(a)) is not None]
        if clauses:
            return "No, " + join_and(list(dict.fromkeys(clauses))) + "."
    return f"I do not know whether {said}."


def _how(q: Ask, reasoner: Reasoner, lexicon: Lexicon) -> str:
    """"How is the battery?": what holds of the battery ("The battery is full.")."""
    clauses = held_clauses(q.terms, reasoner, lexicon)
    if clauses:
        return sentence(join_and(clauses))
    subject = " ".join("my" if w == "your" else w for w in q.subject.split())
    return f"I do not know how {subject} is."


class _Said(NamedTuple):
    """A clause of "How are you?", the subject it is said of, and whether it holds."""

    subject: tuple[str, ...] | None
    clause: str
    holds: bool


def _status(ongoing: Sequence[Term], reasoner: Reasoner, lexicon: Lexicon,
            explain: Callable[[Term], Reasons | None] | None = None) -> str:
    """Answer "How are you?": the states that hold now, and what it is doing.

    The states are those the lexicon can say, its acts' failures aside.
    """
    said: list[_Said] = []
    for entry in lexicon.states:
        if not entry.report or any(k == ACT_KIND for k in entry.kinds):
            continue
        subjects = entry.subjects()
        subject = subjects[0] if subjects else None
        if entry.slots:
            found = [a for a in _positive(reasoner.ask(entry.pattern))
                     if entry.match(a) is not None]
            said.extend(_Said(subject, c, True) for a in found
                        if (c := lexicon.describe_state(a)) is not None)
            continue
        answers = reasoner.ask(entry.pattern)
        if entry.pattern in answers and (c := lexicon.describe_state(entry.pattern)) is not None:
            said.append(_Said(subject, c, True))
        elif neg(entry.pattern) in answers and (c := lexicon.describe_negated_state(entry.pattern)):
            said.append(_Said(subject, c, False))
    # "the battery is low" says enough: not also "the battery is not full"
    known = {subject for subject, _, holds in said if holds and subject is not None}
    clauses = list(dict.fromkeys(c for subject, c, holds in said if holds or subject not in known))
    states = sentence(join_and(clauses)) if clauses else ""
    return (states + " " + _doing(ongoing, lexicon, explain)).strip()


# --------------------------------------------------------------------------- the lexicon's


def _lexicon_answer(q: Question, asked: Ask, c: _Context) -> str:
    if q.answer is Answer.COUNT:
        return _count(q, c)
    if q.answer is Answer.READING:
        return _reading(q, c)
    if q.answer is Answer.STATE:
        return _state_answer(q, asked, c)
    if q.answer is Answer.ACT:
        return _act_answer(q, c)
    if q.answer is Answer.NAME:
        return ("I do not know how to answer that." if asked.term is None
                else _where_is(q, asked.term, c.lexicon))
    return _names(q, c.lexicon)


def _state_answer(q: Question, asked: Ask, c: _Context) -> str:
    """"Where are you?", "Where is the parcel?": the instances of the state that hold."""
    lexicon = c.lexicon
    entry = lexicon.state_named(q.target) if q.target else None
    bound: dict[int, Term] = {}
    if entry is not None and asked.term is not None:
        matched = entry.match(asked.term)
        if matched is not None:  # the open slots match themselves
            bound = {i: a for i, a in enumerate(matched) if a is not entry.slots[i]}
    if entry is None:
        return reply(q, "none", lexicon, bound)
    pattern = asked.term if asked.term is not None else entry.pattern
    clauses = [d for a in _positive(c.reasoner.ask(pattern))
               if entry.match(a) is not None and (d := lexicon.describe_state(a)) is not None]
    if not clauses:
        return reply(q, "none", lexicon, bound)
    return sentence(join_and(list(dict.fromkeys(clauses))))


def _count(q: Question, c: _Context) -> str:
    """"How many zones are cleared?": how many instances of the state are believed, which."""
    key, value, listed = counted(q, c.reasoner, c.lexicon)
    return reply(q, key, c.lexicon, value=value, listed=listed)


def _count_any(q: Ask, c: _Context) -> str:
    """"How many zones are cleared?" asked of a state no question of the lexicon counts."""
    found = None if q.term is None else c.lexicon.state_entry(q.term)
    key, value, listed = counted_state(None if found is None else found[0], c.reasoner,
                                       c.lexicon)
    return DEFAULT_REPLIES[Answer.COUNT][key].format(value=value, list=listed)


def _reading(q: Question, c: _Context) -> str:
    """"What is the battery level?": the body's reading; without one, what is believed."""
    found = read_for(q, c.read)
    if found is not None:
        return reply(q, found[0], c.lexicon, value=found[1])
    subject = q.replies.get("subject")
    if subject:  # what holds of the reading's subject, as "How is the battery?" says
        clauses = held_clauses(subject_states(subject, c.lexicon), c.reasoner, c.lexicon)
        if clauses:
            return sentence(join_and(clauses))
    return reply(q, "none", c.lexicon)


def _act_answer(q: Question, c: _Context) -> str:
    """"Where are you going?": the on-going instances of the act, with what each is for."""
    lexicon = c.lexicon
    found_any: list[str] = []
    for a in c.ongoing:
        found = lexicon.act_entry(a)
        if found is None or found[0].label != q.target:
            continue
        said = lexicon.describe_act(a, "progressive")
        if said is None:
            continue
        why = c.explain(a)
        purpose = (None if why is None or why.purpose is None
                   else lexicon.describe_act(why.purpose, "base"))
        found_any.append(said + (f" to {purpose}" if purpose else ""))
    if found_any:
        return sentence("I am " + join_and(list(dict.fromkeys(found_any))))
    doing = _doing_phrases(c.ongoing, lexicon)
    if doing:
        return reply(q, "busy", lexicon, doing=join_and(doing))
    return reply(q, "none", lexicon)


def _where_is(q: Question, name: Term, lexicon: Lexicon) -> str:
    """"Where is the recharging station?": the name that plays the role, and its role."""
    role = _role_phrase(name, lexicon)
    said = lexicon.say_arg(name, lexicon.names_kind) or str(name)
    if role is None:
        return reply(q, "unknown", lexicon, {0: name})
    return sentence(f"{said} is {role}")


def _names(q: Question, lexicon: Lexicon) -> str:
    """"What zones do you know?": each name, with the role it plays."""
    if not lexicon.names:
        return reply(q, "none", lexicon)
    said = [lexicon.name_said(n) + (f" ({r})" if (r := _role_phrase(sym(n), lexicon)) else "")
            for n in lexicon.names]
    return sentence(f"I know {join_and(said)}")


# --------------------------------------------------------------------------- why


def _why_now(ongoing: Sequence[Term], explain: Callable[[Term], Reasons | None],
             reasoner: Reasoner, lexicon: Lexicon) -> str:
    """"Why?": why it does each reported act on-going."""
    acts = [a for a in dict.fromkeys(ongoing) if lexicon.is_reported(a)]
    if not acts:
        return "I am not doing anything."
    return " ".join(_why(a, ongoing, explain, reasoner, lexicon) for a in acts)


def _why_did(act: Term, ongoing: Sequence[Term], explain: Callable[[Term], Reasons | None],
             reasoner: Reasoner, lexicon: Lexicon) -> str:
    """Answer "Why did you go to Z3?": the reasons of an act under way.

    Of an act over, the executive keeps none.
    """
    if act in ongoing or explain(act) is not None:
        return _why(act, ongoing, explain, reasoner, lexicon)
    done = lexicon.describe_act(act, "past") or f"did {act}"
    return f"I do not remember why I {done}: I can say why I do what I am doing now."


def _policy_conditions(act: Term, reasoner: Reasoner, lexicon: Lexicon) -> list[Term]:
    """Return the conditions of the policies believed that do ``act`` when they come to hold.

    ``Battery-low`` for ``wheneverdo(Battery-low, Talk-to(you))``.
    """
    pattern = app(lexicon.logic["policy"], var("?_condition"), act)
    out: list[Term] = []
    for p in reasoner.ask(pattern, infer=False):
        if isinstance(p, App) and len(p.args) == 2 and p.args[1] is act and p.args[0] not in out:
            out.append(p.args[0])
    return out


def _started_by(act: Term, why: Reasons, explain: Callable[[Term], Reasons | None]) -> Term | None:
    """Return the act that a policy started, for ``act``; None when no policy started it.

    That act is ``act`` itself, or the act whose plan or precondition it serves, and so on
    up.
    """
    cur: Term | None = act
    reasons: Reasons | None = why
    seen: set[Term] = set()
    while cur is not None and reasons is not None and cur not in seen and len(seen) < 16:
        seen.add(cur)
        if reasons.how == ReasonKind.POLICY:
            return cur
        if reasons.how not in (ReasonKind.PLAN, ReasonKind.PRECONDITION) or reasons.purpose is None:
            return None
        cur = reasons.purpose
        reasons = explain(cur)
    return None


def _why(
    act: Term,
    ongoing: Sequence[Term],
    explain: Callable[[Term], Reasons | None],
    reasoner: Reasoner,
    lexicon: Lexicon,
) -> str:
    doing = lexicon.describe_act(act, "progressive") or f"doing {act}"
    why = explain(act)
    if why is None:
        if act in ongoing:
            return f"I am {doing}, but I do not know why."
        return f"I am not {doing}."
    text = f"I am {doing}"
    if why.purpose is not None:
        purpose = lexicon.describe_act(why.purpose, "base")
        if purpose is not None:
            text += f" to {purpose}"
    # Each reason as it is now: said in the present when it still holds, in the past when
    # it held when the act was begun and holds no more ("because the battery was low").
    states: list[str] = []
    causes: list[Term | None] = [why.trigger, *why.situation]
    if why.trigger is None:
        # The belief that set a policy off is not given once it no longer holds: the
        # policies that start the act say what it was (a policy fires when its condition
        # comes to hold).
        started = _started_by(act, why, explain)
        if started is not None:
            gone = [c for c in _policy_conditions(started, reasoner, lexicon)
                    if not reasoner.holds(c)]
            if len(gone) == 1:  # the one policy that could have started it
                causes.insert(0, gone[0])
    for p in causes:
        if p is None:
            continue
        c = lexicon.describe_state(p) if reasoner.holds(p) else lexicon.describe_past_state(p)
        if c is not None and c not in states:
            states.append(c)
    now = [p for p in why.priorities if reasoner.holds(p)]
    then = [p for p in why.priorities if p not in now]
    priorities = lexicon.describe_priorities(now) + lexicon.describe_priorities(then, past=True)
    reasons: list[str] = []
    if states:
        reasons.append(join_and(states))
    if priorities:
        reasons.append(join_and(priorities))
    if not reasons and why.how == ReasonKind.COMMAND:
        reasons.append("you told me to")
    if reasons:
        text += ", because " + ", and ".join(reasons)
    return text + "."
