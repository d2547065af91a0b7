"""Inference done ahead, in a shadow nobody hears: the next answer to a question made ready.

A question asked again in a situation seen before is answered by replaying what inference
did then (:mod:`sneps.replay`): the same calls to
:meth:`~sneps.kb.KnowledgeBase.add_derived`, in the same order, so every derived belief is
derived and announced, numbered and justified as inference would do it, without the
inference. The first time a situation comes (the first interrupt of a mission: the battery
goes low while the robot searches, and the priorities among the acts are asked), there is
nothing to replay, and inference costs what it costs, in the latency window.

A :class:`Shadow` does that inference ahead of need, between events, where nobody hears it:
in a reasoner of its own (the *shadow*), which believes the real one's rules and, for the
predicates under a question's change keys, exactly the literals the real one believes
(each sign in the order they came: what backward inference reads). The shadow's inference
is watched as the real one's would be (:class:`~sneps.replay.Watch`, same conditions);
the situation it leaves, whose literals under the keys are the real knowledge base's, is
kept among the real reasoner's situations. When the question is then asked, in that
situation, the real reasoner replays it: nothing was derived, announced or wondered ahead,
only what the inference would do is known. The real knowledge base is only read.

Why this is what the real inference would do: backward inference for a question reads the
rules and the literals under the keys of its goals, nothing else (what makes a replay
exact); the shadow has the same rules, registered in the same order, and the same literals
under those keys in the same order. A situation is kept only when the shadow's inference
is one a replay may stand for (no tally advanced, no warning, no goal or rule coming, every
belief read or derived under the keys), and only when its literals are the real ones.

:data:`ENABLED` (or ``SNEPS_SHADOW=0`` in the environment) turns it off.
"""

from __future__ import annotations

import os

from .inference import Reasoner
from .kb import ChangeKey, KnowledgeBase, literal_key
from .matching import canonical
from .replay import MAX_LITERALS, MAX_SITUATIONS
from .terms import Term, is_literal

__all__ = ["ENABLED", "Shadow", "shadow_enabled"]

ENABLED = os.environ.get("SNEPS_SHADOW", "1") != "0"
"""Whether :meth:`Shadow.foresee` does anything (False: off; the differential tests)."""

MAX_QUESTIONS = 4096
"""Questions whose keys a :class:`Shadow` remembers (beyond, it starts again)."""
MAX_RUNS = 64
"""Inferences done in the shadow for one question and one version of the rules, at most
(beyond, its new situations are inferred when asked, as without the shadow): what the
shadow costs between events stays bounded, however often a question's situation is new."""


def shadow_enabled() -> bool:
    """Is the shadow on (:data:`ENABLED`)?"""
    return ENABLED


class Shadow:
    """A shadow of the reasoner ``real``, which foresees its questions' inferences."""

    def __init__(self, real: Reasoner) -> None:
        self.real = real
        self._reasoner: Reasoner | None = None
        self._rules_version = -1  # the real reasoner's, when the shadow took its rules
        self._mirrored: dict[tuple[str, str], tuple[Term, ...]] = {}  # predicate -> literals
        self._keys: dict[Term, tuple[int, tuple[ChangeKey, ...] | None]] = {}
        self._runs: dict[Term, tuple[int, int]] = {}  # question -> rules' version, inferences
        self.foreseen = 0
        """Situations made ahead so far (for the benchmarks)."""

    def foresee(self, goal: Term) -> bool:
        """Make ready what asking ``goal`` now would infer; True when a situation was made.

        Nothing when the question would not be inferred (its answer remembered, a ground
        belief no rule could contradict), when it was not prepared (no activation of the
        current rules: :meth:`Reasoner.prepare`), when a situation seen before is the one
        now, or when the real reasoner is inferring.
        """
        if not self.ready():
            return False
        keys = self.keys_of(goal)
        if keys is None:
            return False
        before = self.real.kb.contents(keys, MAX_LITERALS)
        if before is None or self.kept(goal, keys, before):
            return False
        return self.infer(goal, keys, before)

    def ready(self) -> bool:
        """May a question be foreseen now (the shadow on, the real reasoner not inferring)?"""
        real = self.real
        return (ENABLED and real._query is None and real._agenda is None
                and real.kb.watched is None)

    def kept(self, goal: Term, keys: tuple[ChangeKey, ...],
             before: tuple[tuple[Term, ...], ...]) -> bool:
        """Is a situation of ``goal`` whose literals under ``keys`` are ``before`` kept?

        (For the rules now: a replay would stand for the inference asking it.)
        """
        version = self.real._rules_version
        for sit in self.real._situations.get(goal, ()):
            if sit.before == before and sit.keys == keys and sit.rules_version == version:
                return True
        return False

    def infer(self, goal: Term, keys: tuple[ChangeKey, ...],
              before: tuple[tuple[Term, ...], ...]) -> bool:
        """Infer ``goal`` in the shadow; True when its situation was kept by the real reasoner.

        ``keys``: those of its prepared activation (:meth:`keys_of`); ``before``: what the
        real knowledge base believes under them now, in no situation kept
        (:meth:`kept`). Nothing when the question would not be inferred (its answer
        remembered, a ground belief no rule could contradict) or was inferred
        :data:`MAX_RUNS` times for these rules.
        """
        real = self.real
        kb = real.kb
        if real.remembered(goal) is not None:
            return False
        if goal.is_ground and kb.believes(goal):
            return False  # (answered at once, or looked for both ways: not worth it)
        version = real._rules_version
        seen = kb.version
        runs = self._runs.get(goal, (version, 0))
        if runs[0] != version:
            runs = (version, 0)
        if runs[1] >= MAX_RUNS:
            return False
        self._runs[goal] = (version, runs[1] + 1)
        try:
            shadow = self._mirror(keys)
            if shadow is None:
                return False
            shadow.prepare(goal)
            shadow._asked.add(goal)  # (asked before: the inference is watched)
            shadow.ask(goal)
        except Exception:  # (what fails in the shadow is inferred when asked, as without it)
            self._reasoner = None
            return False
        made = shadow._situations.get(goal)
        if not made:
            return False
        sit = made[-1]
        if sit.keys != keys or sit.before != before or kb.version != seen:
            return False
        mine = real._situations.setdefault(goal, [])
        mine.append(sit._replace(rules_version=version))
        if len(mine) > MAX_SITUATIONS:
            del mine[0]
        self.foreseen += 1
        return True

    def keys_of(self, goal: Term) -> tuple[ChangeKey, ...] | None:
        """The change keys of ``goal``'s prepared activation (sorted), or None.

        None too when the activation fires no rule: inference would derive nothing (what
        is believed is the answer), and there is nothing to foresee.
        """
        real = self.real
        version = real._rules_version
        known = self._keys.get(goal)
        if known is not None and known[0] == version:
            return known[1]
        keys: tuple[ChangeKey, ...] | None = None
        lkey = literal_key(goal) if is_literal(goal) else None
        by = real._by_conclusion
        if lkey is not None and (by.get((False, lkey[1], lkey[2])) or by.get((True, *lkey[1:]))):
            found = real._activations.get(canonical(goal))
            if found is None or found.rules_version != version:
                return None  # (not prepared yet: not remembered)
            if found.activations or found.pending or found.sideways:
                keys = tuple(sorted(found.relevant))
            # (else no rule is fired for it: asking reads what is believed, no more)
        if len(self._keys) >= MAX_QUESTIONS:
            self._keys.clear()
        self._keys[goal] = (version, keys)
        return keys

    def _mirror(self, keys: tuple[ChangeKey, ...]) -> Reasoner | None:
        """The shadow, believing the real rules and the real literals of ``keys``' predicates.

        None when a predicate has too many believed literals to mirror.
        """
        real = self.real
        if self._reasoner is None or self._rules_version != real._rules_version:
            self._reasoner = shadow = Reasoner(KnowledgeBase())
            shadow.whole_step = real.whole_step
            for rule in real.rules:  # (in the order they were registered)
                shadow.kb.assert_hypothesis(rule)
            if list(shadow.rules) != list(real.rules):
                self._reasoner = None
                return None
            self._rules_version = real._rules_version
            self._mirrored = {}
        shadow = self._reasoner
        shadow.clear_infer()  # (what an earlier inference derived in it)
        hyps = shadow.kb
        for pred in sorted({(k[0], k[1]) for k in keys}):
            now = real.kb.contents((pred,), MAX_LITERALS)
            if now is None:
                return None
            literals = now[0]
            old = self._mirrored.get(pred, ())
            if literals != old:
                for p in old:
                    hyps.unassert(p)
                for p in literals:
                    hyps.assert_hypothesis(p)
                self._mirrored[pred] = literals
        return shadow
