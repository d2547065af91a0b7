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

from collections import deque
from collections.abc import Iterable, Iterator

from .. import shadow as _shadow
from ..inference import Reasoner
from ..kb import ChangeKey, change_keys
from ..replay import MAX_LITERALS
from ..shadow import Shadow
from ..terms import App, Constant, Not, Term, TermSet, app, members, var

__all__ = ["FRAMES", "MAX_AHEAD", "Foresight", "acts_within", "prepare"]

FRAMES = ("Goal", "Precondition", "Effect", "ActPlan")
"""The questions performing an act asks about it (:meth:`~.base.Base._about`)."""

MAX_AHEAD = 256
"""Acts prepared at most for one version of the rules (beyond, no more are)."""

MAX_HEARD = 4096
"""Changes of beliefs a :class:`Foresight` keeps between events (beyond: all is foreseen)."""

MAX_READINGS = 4096
"""Readings of questions' keys a :class:`Foresight` remembers what came of (beyond: anew)."""

WARM = True
"""When a reading was known, read once what is believed under the keys changed (what the
knowledge base remembers until they change): asked in the latency window, the question
finds it read."""

CHECK_READINGS = False
"""Read a question's keys even when what they hold is known, and check it is (the tests)."""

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
    """The questions prepared for ``reasoner``, foreseen between events in its shadow.

    A question is foreseen again only when a literal under one of its change keys was
    believed or withdrawn since it last was (or the rules changed): its situation can have
    changed only then. (What it hears of the knowledge base to know that changes nothing.)
    Then what is believed under its keys is read (:meth:`KnowledgeBase.contents`), and when
    it is a situation the reasoner keeps already (the robot back in the field, as on every
    trip but the first), nothing more is done: the shadow infers only the situations new.
    """

    def __init__(self, reasoner: Reasoner) -> None:
        self.shadow = Shadow(reasoner)
        self.reasoner = reasoner
        # the questions, in the order prepared (the decision's first), with that order
        self.questions: dict[Term, int] = {}
        self._fresh: dict[Term, None] = {}  # questions noted, not foreseen yet
        # the literals believed or withdrawn since last foreseen (none kept past MAX_HEARD:
        # every question is foreseen then)
        self._heard: deque[Term] = deque(maxlen=MAX_HEARD)
        self._by_key: dict[ChangeKey, list[Term]] = {}  # key -> the questions it is one of
        self._heads: set[str] = set()  # the predicates of those keys
        self._keys: dict[Term, tuple[ChangeKey, ...] | None] = {}  # question -> its keys
        self._rules_version = -1  # (of the rules _by_key was made for)
        # what a question's keys held when last read (question -> contents), and what a
        # reading followed by the literals heard (in order) gave: (question, id of the
        # reading, literals) -> (that reading, the next)
        self._before: dict[Term, tuple[tuple[Term, ...], ...]] = {}
        self._next: dict[tuple[Term, int, tuple[Term, ...]],
                         tuple[tuple[tuple[Term, ...], ...], tuple[tuple[Term, ...], ...]]] = {}
        self._same: dict[tuple[tuple[Term, ...], ...], tuple[tuple[Term, ...], ...]] = {}
        self._ground: set[Term] = set()  # the questions without a variable
        # what the literals heard (in order) changed: the keys, and their questions
        self._changes: dict[tuple[Term, ...],
                            tuple[tuple[Term, ...], tuple[ChangeKey, ...], tuple[Term, ...]]] = {}
        # the readings of all the questions, as states: a state and the literals heard lead
        # to the next, when each question due then was in a situation kept
        self._state: int | None = None
        self._stale = False  # (_before is the state's readings only once settled)
        self._states: dict[tuple[int, ...], int] = {}
        self._readings: list[dict[Term, tuple[tuple[Term, ...], ...]]] = []
        self._leads: dict[tuple[int, tuple[Term, ...]], int] = {}
        # the state and all the literals heard -> the state they led to, the keys changed
        self._fast: dict[tuple[int, tuple[Term, ...]], tuple[int, tuple[ChangeKey, ...]]] = {}
        self._clean = False
        self._known = False  # (a reading known, not read, since last foreseen)
        self.read = 0
        """Readings of a question's keys in the knowledge base so far (for the benchmarks)."""
        reasoner.kb.on_believe(self._heard.append)
        reasoner.kb.on_disbelieve(self._heard.append)

    def prepared(self, q: Term) -> None:
        """``q`` was prepared: foresee it from now on."""
        if q not in self.questions and len(self.questions) < MAX_AHEAD * 8:
            self.questions[q] = len(self.questions)
            self._fresh[q] = None

    def foresee(self) -> int:
        """Foresee each question prepared whose situation may have changed; how many made."""
        if not _shadow.ENABLED:
            return 0
        heard = self._heard
        state = self._state
        if state is not None and heard and not self._fresh and not CHECK_READINGS:
            key = (state, tuple(heard))
            fast = self._fast.get(key)
            if fast is not None and self.reasoner._rules_version == self._rules_version:
                heard.clear()  # (these literals, in this state, led to that state before)
                if fast[0] != state:
                    self._state = fast[0]
                    self._stale = self._known = True
                    self._warm(fast[1])
                return 0
        else:
            key = None
        if not heard and not self._fresh and self.reasoner._rules_version == self._rules_version:
            return 0
        if self.reasoner._rules_version != self._rules_version:
            self._rules_version = self.reasoner._rules_version
            self._forget_states()
            self._by_key.clear()
            self._heads.clear()
            self._keys.clear()
            self._before.clear()
            self._next.clear()
            self._same.clear()
            self._changes.clear()
            self._fresh = dict.fromkeys(self.questions)
        due = self._fresh
        if due:
            self._note(due)
        heard_now: tuple[Term, ...] | None = None
        watched: tuple[ChangeKey, ...] = ()
        if len(heard) == MAX_HEARD:
            due = dict.fromkeys(self.questions)
            self._forget_states()
            self._before.clear()
        else:
            all_heard = tuple(heard)
            change = self._changes.get(all_heard)
            if change is None:
                change = self._change(all_heard)
            heard_now, watched = change[0], change[1]
            for q in change[2]:
                due[q] = None
        heard.clear()
        fresh, self._fresh = self._fresh, {}
        made = self._foresee_from(due, heard_now) if due else 0
        if self._known:
            self._warm(watched)
        if key is not None and not fresh and self._state is not None:
            if len(self._fast) >= MAX_READINGS:
                self._fast.clear()
            self._fast[key] = (self._state, watched)
        return made

    def _warm(self, watched: tuple[ChangeKey, ...]) -> None:
        """What is believed under the keys ``watched`` read now (:data:`WARM`)."""
        # (rather than when asked, in the latency window: the interrupt replays at once)
        self._known = False
        if WARM:
            self.reasoner.kb.contents(watched, MAX_LITERALS)

    def _note(self, fresh: dict[Term, None]) -> None:
        """Note the keys of the questions ``fresh`` (whose readings are not known)."""
        self._forget_states()
        by_key, known, keys_of, last = self._by_key, self._keys, self.shadow.keys_of, self._before
        self._changes.clear()  # (the questions of the keys change)
        for q in fresh:
            if q.is_ground:
                self._ground.add(q)
            keys = known[q] = keys_of(q)
            for k in keys or ():
                by_key.setdefault(k, []).append(q)
                self._heads.add(k[0])
            last.pop(q, None)

    def _change(self, heard: tuple[Term, ...]) -> tuple[
            tuple[Term, ...], tuple[ChangeKey, ...], tuple[Term, ...]]:
        """What the literals ``heard`` (in order) change for the questions.

        Those of them under a question's keys (in order), the keys they change, and the
        questions of those keys (remembered: the same literals come back, trip after trip).
        """
        heads = self._heads
        those: list[Term] = []
        changed: dict[ChangeKey, None] = {}
        for p in heard:
            t = p.arg if type(p) is Not else p
            if (t.functor if type(t) is App else t.name if type(t) is Constant
                    else None) in heads:
                those.append(p)
                changed.update(dict.fromkeys(change_keys(p)))
        by_key = self._by_key
        watched = tuple(k for k in changed if k in by_key)
        questions: dict[Term, None] = {}
        for k in watched:
            questions.update(dict.fromkeys(by_key[k]))
        if len(self._changes) >= MAX_READINGS:
            self._changes.clear()
        found = self._changes[heard] = (tuple(those), watched, tuple(questions))
        return found

    def _forget_states(self) -> None:
        """Forget the states (the questions or their keys change): readings stay."""
        self._settle()
        self._state = None
        self._states.clear()
        self._readings.clear()
        self._leads.clear()
        self._fast.clear()

    def _settle(self) -> None:
        """Make ``_before`` the readings of the state now, if it is not."""
        if self._stale and self._state is not None:
            self._before.clear()
            self._before.update(self._readings[self._state])
        self._stale = False

    def _foresee_from(self, due: dict[Term, None], heard: tuple[Term, ...] | None) -> int:
        """Foresee ``due`` (:meth:`_foresee`), unless the state now and ``heard`` lead to one.

        When they led to a state before in which each question due was in a situation
        kept, the same readings follow (:meth:`_foresee`), and nothing is to be done.
        """
        state = self._state
        then = self._leads.get((state, heard)) if state is not None and heard else None
        if then is not None and not CHECK_READINGS:
            self._state = then
            self._stale = self._known = True
            return 0
        self._settle()
        made = self._foresee(due, heard)
        assert then is None or self._clean, (heard, then)  # (CHECK_READINGS: as it led)
        if not self._clean:
            self._state = None
            return made
        last = self._before
        sig = tuple(map(id, map(last.get, self.questions)))
        now = self._states.get(sig)
        if now is None:
            if len(self._readings) >= MAX_READINGS:
                self._forget_states()
                state = None
            now = self._states[sig] = len(self._readings)
            self._readings.append(dict(last))
        if then is not None:
            assert now == then and made == 0, (heard, then, now)  # (CHECK_READINGS)
        if state is not None and heard:
            self._leads[(state, heard)] = now
        self._state = now
        return made

    def _foresee(self, due: dict[Term, None], heard: tuple[Term, ...] | None) -> int:
        """Foresee the questions ``due`` (in the order prepared); how many situations made.

        ``heard``: the literals under the questions' keys believed or withdrawn since they
        were last foreseen, in order (None: not known). What is believed under a question's
        keys is read (or known: the same reading followed by the same literals heard gives
        the same, each literal heard going in if it was out, or out), and compared with the
        situations kept for it, here: only a situation new is inferred in the shadow.
        """
        shadow = self.shadow
        last = self._before
        self._clean = False
        if not shadow.ready():
            for q in due:
                last.pop(q, None)
            return 0
        clean = True  # (each question due in a situation kept, or answered at once)
        real = self.reasoner
        contents, situations = real.kb.contents, real._situations
        ground, hyps, derived = self._ground, real.kb.hypotheses, real.kb.derived
        version = real._rules_version
        known, keys_of, after, same = self._keys, shadow.keys_of, self._next, self._same
        order = self.questions
        made = 0
        for q in sorted(due, key=order.__getitem__) if len(due) > 1 else due:
            keys = known.get(q)
            if keys is None and (keys := keys_of(q)) is None:
                continue
            was = last.get(q)
            step = after.get((q, id(was), heard)) if was is not None and heard else None
            if step is not None and step[0] is was and not CHECK_READINGS:
                before = step[1]
                self._known = True
            else:
                now = contents(keys, MAX_LITERALS)
                self.read += 1
                if now is None:
                    last.pop(q, None)
                    clean = False
                    continue
                if len(same) >= MAX_READINGS:
                    same.clear()
                before = same.setdefault(now, now)  # (one reading of each content)
                if step is not None and step[0] is was:
                    assert before == step[1], (q, heard, step[1], before)
                elif was is not None and heard:
                    if len(after) >= MAX_READINGS:
                        after.clear()
                    after[(q, id(was), heard)] = (was, before)
            last[q] = before
            for sit in situations.get(q, ()):
                if sit.before == before and sit.keys == keys and sit.rules_version == version:
                    break  # (kept: a replay stands for its inference)
            else:
                if q in ground and (q in hyps or q in derived):
                    continue  # (believed: answered at once, not foreseen; Shadow.infer)
                clean = False
                made += shadow.infer(q, keys, before)
        self._clean = clean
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
