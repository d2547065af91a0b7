"""Questions prepared ahead of need: the first interrupt costs what a later one does.

The first time the executive decides between a policy's act and what is going on (the
battery goes low while the robot searches), it asks a dozen questions for the first time:
what the acts' preconditions, goals and plans are, which act has priority. The reasoner
activates each afresh (the rules that could answer it, and their subgoals), and keeps
nothing of a question asked once; two thirds of that first decision went there.

:func:`prepare` takes those questions up ahead of need, between events (at the end of
the executive's reaction to one), each once per version of the rules:
:meth:`Reasoner.prepare <sneps.inference.Reasoner.prepare>` makes and keeps its activation,
which depends on the rules only, as for a question asked before. Nothing is derived and
nothing wondered: no answer, no belief, no record changes, only what the first ask costs.

The questions: those of every decision (every precondition, the priorities, what is
abandoned or kept) and, for each act an adopted policy may schedule (and the acts it is
made of), the questions about it that performing it asks (``Goal``, ``Precondition``,
``Effect``, ``ActPlan``) and, for each precondition already known, whether it holds and
what ``GoalPlan`` achieves it. Off with compiled plans (:mod:`.compiled`).

A :class:`Foresight` keeps the questions prepared and, between events (at the end of every
reaction), foresees each (:class:`sneps.shadow.Shadow`): the inference asking it would do
in the situation now is done in a shadow nobody hears, so that, asked in that situation,
the question is answered by a replay (what the inference would derive, derived and
announced as it would be), at the cost of a later interrupt.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator

from ..inference import Reasoner
from ..shadow import Shadow
from ..terms import App, Constant, Term, TermSet, app, members, var

__all__ = ["FRAMES", "MAX_AHEAD", "Foresight", "acts_within", "prepare"]

FRAMES = ("Goal", "Precondition", "Effect", "ActPlan")
"""The questions performing an act asks about it (:meth:`~.base.Base._about`)."""

MAX_AHEAD = 256
"""Acts prepared at most for one version of the rules (beyond, no more are)."""

_X = var("?x")
_CONTROL_ARGS = frozenset({"cascade", "snsequence", "do-all", "do-one", "p-do-all"})


def acts_within(act: Term, depth: int = 3) -> Iterator[Term]:
    """``act`` and the acts a control act of it is made of (to ``depth`` levels)."""
    yield act
    if depth <= 0:
        return
    if isinstance(act, TermSet):
        for a in act.items:
            yield from acts_within(a, depth - 1)
    elif isinstance(act, App) and act.functor in _CONTROL_ARGS:
        for a in act.args:
            yield from acts_within(a, depth - 1)


def _head(act: Term) -> str | None:
    return act.functor if isinstance(act, App) else act.name if isinstance(act, Constant) else None


class Foresight:
    """The questions prepared for ``reasoner``, foreseen between events in its shadow."""

    def __init__(self, reasoner: Reasoner) -> None:
        self.shadow = Shadow(reasoner)
        self.questions: dict[Term, None] = {}  # (in the order prepared: the decision's first)

    def prepared(self, q: Term) -> None:
        """``q`` was prepared: foresee it from now on."""
        if q not in self.questions and len(self.questions) < MAX_AHEAD * 8:
            self.questions[q] = None

    def foresee(self) -> int:
        """Foresee each question prepared; the situations made ahead."""
        made = 0
        foresee = self.shadow.foresee
        for q in self.questions:
            made += foresee(q)
        return made


def prepare(reasoner: Reasoner, questions: Iterable[Term], acts: Iterable[Term],
            done: set[Term], foresight: Foresight | None = None) -> None:
    """Prepare ``questions``, and those about each of ``acts`` not in ``done`` (noted there).

    With ``foresight``, each question prepared is noted there.
    """
    note = foresight.prepared if foresight is not None else None
    for q in questions:
        reasoner.prepare(q)
        if note is not None:
            note(q)
    for act in acts:
        for a in acts_within(act):
            if a in done or not a.is_ground or len(done) >= MAX_AHEAD:
                continue
            done.add(a)
            head = _head(a)
            if head is None:
                continue
            for frame in FRAMES:
                if not reasoner.never_about(frame, 2, head):
                    reasoner.prepare(q := app(frame, a, _X))
                    if note is not None:
                        note(q)
            if reasoner.never_about("Precondition", 2, head):
                continue
            for answer in reasoner.ask(app("Precondition", a, _X), infer=False):
                if isinstance(answer, App) and len(answer.args) == 2:
                    for c in members(answer.args[1]):
                        reasoner.prepare(c)
                        reasoner.prepare(g := app("GoalPlan", c, _X))
                        if note is not None:
                            note(c)
                            note(g)
