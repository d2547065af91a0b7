"""English out: the agent's reports of its acts and of the states it comes to believe.

The runner feeds a :class:`Reporter` as things happen:

- ``act(phase, act)``: ``"start"`` -> "I am going to Z1.", ``"end"`` -> "I went to Z1.",
  ``"fail"`` -> "I could not go to Z1.", ``"abort"`` -> "I gave up going to Z1.",
  ``"stop"`` (stopped by a higher priority, to be resumed) -> nothing, as in the paper's
  transcripts (a lexicon's ``[reports] stop = "I stopped {gerund}"`` makes it speak). Acts
  the lexicon does not know, or marks ``report = false``, are not reported.
- ``believed(p)``: a state newly believed; it is kept until ``flush()``, which says every
  kept state in one sentence: "I am in Z4 and the battery is low.". A start report flushes
  first (what was believed before the act started is said before it).

A failure said by ``act("fail", a)`` is not said again when the belief ``Failed(a)`` (or
whatever state the lexicon says with the same words) arrives, and the other way round.
"""

from __future__ import annotations

from collections.abc import Callable
from operator import itemgetter

from sneps.english.lexicon import Lexicon
from sneps.english.loading import ReportPhase
from sneps.english.words import join_and, sentence
from sneps.terms import Term

__all__ = ["Reporter"]


class Reporter:
    """Says the agent's reports through ``say`` (one call per sentence)."""

    def __init__(self, lexicon: Lexicon, say: Callable[[str], None]) -> None:
        self.lexicon = lexicon
        self.say = say
        self._pending: list[tuple[Term, str]] = []
        self._failed_by_act: set[str] = set()     # failure clauses said by act("fail")
        self._failed_by_belief: set[str] = set()  # clauses of the last flush
        # The lexicon's words for each act in each phase and for each state, as it says them
        # (its clauses are the same every time it is asked): kept for the lexicon they came from.
        self._words_of: Lexicon | None = None
        self._acts: dict[tuple[str, Term], tuple[str | None, str | None, str]] = {}
        self._states: dict[Term, str | None] = {}

    @property
    def pending(self) -> tuple[Term, ...]:
        """The states believed and not yet said."""
        return tuple(p for p, _ in self._pending)

    def act(self, phase: str, act: Term) -> None:
        """Report ``act`` entering ``phase``: start, end, stop, fail or abort."""
        if self.lexicon is not self._words_of:
            self._forget_words()
        words = self._acts.get((phase, act))
        if words is None:
            words = self._acts[(phase, act)] = self._act_words(phase, act)
        clause, fail, said = words
        if phase == ReportPhase.START:
            if self._pending:
                self.flush()
            if fail is not None:  # a new attempt: its failure may be said again
                self._failed_by_act.discard(fail)
                self._failed_by_belief.discard(fail)
        elif phase == ReportPhase.ABORT and fail is not None:
            # Given up as it failed (a motor that needs service): "I gave up going to Z4." says
            # it; the belief Failed(Goto(Z4)) is not said again as "I could not go to Z4."
            self._pending = [(p, c) for p, c in self._pending if c != fail]
            if clause is not None:
                self._failed_by_act.add(fail)
        if clause is None:
            return
        if phase == ReportPhase.FAIL:
            if clause in self._failed_by_belief:
                self._failed_by_belief.discard(clause)
                return
            before = len(self._pending)
            self._pending = [(p, c) for p, c in self._pending if c != clause]
            if len(self._pending) == before:
                self._failed_by_act.add(clause)
        self.say(said)

    def _act_words(self, phase: str, act: Term) -> tuple[str | None, str | None, str]:
        """The clause of ``act`` in ``phase``, its failure's (start, abort) and its sentence."""
        clause = self.lexicon.report(phase, act)
        fail = (self.lexicon.report(ReportPhase.FAIL, act)
                if phase in (ReportPhase.START, ReportPhase.ABORT) else None)
        return clause, fail, sentence(clause) if clause is not None else ""

    def _forget_words(self) -> None:
        self._words_of = self.lexicon
        self._acts = {}
        self._states = {}

    def believed(self, p: Term) -> None:
        """Keep the newly believed state ``p`` to be said at the next :meth:`flush`.

        Propositions the lexicon cannot say, or marks ``report = false``, are ignored.
        """
        if self.lexicon is not self._words_of:
            self._forget_words()
        try:
            clause = self._states[p]
        except KeyError:
            clause = self._states[p] = (
                self.lexicon.describe_state(p) if self.lexicon.is_reported_state(p) else None)
        if clause is None:
            return
        for q, _ in self._pending:
            if q is p:
                return
        if clause in self._failed_by_act:
            self._failed_by_act.discard(clause)
            return
        self._pending.append((p, clause))

    def disbelieved(self, p: Term) -> None:
        """``p`` is no longer believed: if it was not said yet, it will not be."""
        self._pending = [(q, c) for q, c in self._pending if q is not p]

    def flush(self) -> None:
        """Say the kept states in one sentence (nothing when there are none)."""
        if not self._pending:
            return
        clauses = list(dict.fromkeys(map(itemgetter(1), self._pending)))
        self._pending = []
        self._failed_by_belief = set(clauses)  # what a "fail" report right after would repeat
        self.say(sentence(join_and(clauses)))

    def describe_act(self, act: Term, form: str = "progressive") -> str | None:
        """See :meth:`Lexicon.describe_act`."""
        return self.lexicon.describe_act(act, form)

    def describe_state(self, p: Term) -> str | None:
        """See :meth:`Lexicon.describe_state`."""
        return self.lexicon.describe_state(p)
