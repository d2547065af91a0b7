"""Giving up: abort instead of resume, by reasoning (abandon) or when told to stop; keep.

``Holds(abandon(a), NOW)`` gives up ``a`` and every act done for it (``abandon(everything)``:
every act done for a command), whether under way, waiting, or coming up while it holds;
``Holds(keep(a), NOW)`` spares ``a`` from any giving up. Beyond the paper (Section 6).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable

from ..terms import App, Term, app, var
from .base import EVERYTHING, NOW, Phase
from .continuations import Item, K
from .policies import Policies
from .priority import heads_of

__all__ = ["Abandon"]

_ABANDONED = app("Holds", app("abandon", var("?a")), NOW)  # the question of abandonment
_KEPT = app("Holds", app("keep", var("?a")), NOW)  # acts no giving up may take
_ABANDONED_KEY = ("?", _ABANDONED)  # its compiled answer's key (Base._ask)


class Abandon(Policies):
    """Giving up acts, by reasoning or when told to stop."""

    def stop_everything(self) -> None:
        """Abandon every act, as the user said "Stop.".

        Every act under way or waiting is abandoned (phase ``abort``: it will not resume;
        ``Aborted(a)`` is believed), and nothing is left to do but what new percepts bring.
        """
        self.aborted_task = True
        kept = self._kept()
        self._abort_where(lambda act: not self._spared(act, kept))
        self._drop_standing_policies()
        self._drain()

    def standing_policies(self) -> list[Term]:
        """The policies adopted for a command of the user that are still in force.

        A task such as "Clear the field." goes on through them until it unadopts them.
        """
        return [
            p for p, a in self._adopter.items() if p in self._policies and self.prov.commanded(a)
        ]

    def _drop_standing_policies(self) -> None:
        """Giving up a command's task gives up its policies too: they would start it again."""
        for p in self.standing_policies():
            if self.trace:
                self._trace(f"unadopting {p}: its task is given up")
            self._adopter.pop(p, None)
            if self.kb.is_hypothesis(p):
                self.reasoner.untell(p)

    def _abort_where(self, doomed: Callable[[Term], bool]) -> None:
        """Abandon every act for which ``doomed`` holds.

        Acts on-going, scheduled, or waiting for their turn or their modality: on-going ones are
        stopped, the others dropped; the acts that contain them fail, and what waited for
        them goes on.
        """
        items: list[Item] = []
        keep: list[Item] = []
        for it in self.stack:
            (items if doomed(it.act) else keep).append(it)
        self.stack = keep
        for key, it in list(self._pending.items()):
            if doomed(it.act):
                del self._pending[key]
                items.append(it)
        for modality, queue in list(self.waiting.items()):
            remaining = deque(it for it in queue if not doomed(it.act))
            items.extend(it for it in queue if doomed(it.act))
            self.waiting[modality] = remaining
        for r in self._runnings():
            # (An act already being stopped by a decision is in a rest, dropped above.)
            if doomed(r.act) and not r.stopping and r.act not in self._aborting:
                r.stopping = True
                self._aborting.add(r.act)
                if self.body is not None:
                    self.body.stop(r.act)
        for it in items:
            self._log_act(it.act, Phase.ABORT, self._primitive_modality(it.act))
            self._believe(app("Aborted", it.act))
            it.done(False)
        # An act going on through the policies its plan adopted is given up with them.
        given_up = [entry for entry in self._awaiting if doomed(entry[0])]
        self._awaiting = [entry for entry in self._awaiting if entry not in given_up]
        for _, k in given_up:
            k(False)

    def _abandon(self) -> None:
        """Abort instead of resume, by reasoning.

        The acts ``a`` for which ``Holds(abandon(a), NOW)`` is deduced are abandoned, with
        every act done for them; ``abandon(everything)`` abandons every act done for a
        command of the user (but not the agent's own reactions to what it senses). One query
        a change of beliefs.
        """
        targets = self._abandoned_now()
        if targets:
            kept = self._kept()

            def doomed(act: Term) -> bool:
                if self._doomed(act, targets) and not self._spared(act, kept):
                    self._gave_up_commanded(act, targets)
                    return True
                return False

            self._abort_where(doomed)
            if EVERYTHING in targets and self.standing_policies():
                self.aborted_task = True  # the policies that carry a command's task on
                self._drop_standing_policies()

    def _given_up_now(self, act: Term, k: K) -> bool:
        """An act about to be performed while its abandon holds is given up instead.

        That is, while ``Holds(abandon(a), NOW)`` holds of it (or of an act it is done for);
        it is given up (phase ``abort``, ``Aborted(act)``) like one under way when the
        abandon came to hold: a search scheduled after the battery went low is not begun
        when the battery being low means giving up searching.
        """
        targets = self._abandoned_now()
        if not self._doomed(act, targets) or self._spared(act, self._kept()):
            return False
        self._gave_up_commanded(act, targets)
        self._log_act(act, Phase.ABORT, self._primitive_modality(act))
        self._believe(app("Aborted", act))
        k(False)
        return True

    def _abandoned_now(self) -> set[Term]:
        """The acts ``a`` with ``Holds(abandon(a), NOW)``.

        Asked again only when a belief has changed since.
        """
        version = self.kb.version
        now = self._abandon_now
        if now[0] != version:
            # (While its compiled answer is the one they were made of, they are the same.)
            frames = self._frames
            answer = frames.answers.get(_ABANDONED_KEY) if frames is not None else None
            if answer is None or answer is not now[2] or not self._draining:
                acts = self._acts_held(_ABANDONED)
                answer = frames.answers.get(_ABANDONED_KEY) if frames is not None else None
                self._abandon_now = (version, acts, answer)
            else:
                self._abandon_now = (version, now[1], answer)
        return self._abandon_now[1]

    def _give_up_first_acts(self, pool: dict[Term, Item]) -> None:
        """Σ's acts whose first act is to be given up now are given up, not put off.

        The first act down their cascades, or the act it is done for. A search cycle scheduled while
        searching is to be given up does not wait in the rest of a decision, to resume
        later.
        """
        targets = self._abandoned_now()
        if not targets:
            return
        kept = self._kept()
        for a in list(pool):
            heads = heads_of(a)
            if not any(self._doomed(h, targets) for h in heads) or any(
                self._spared(h, kept) for h in heads
            ):
                continue
            it = pool.pop(a)
            self._gave_up_commanded(a, targets)
            self._log_act(a, Phase.ABORT, self._primitive_modality(a))
            self._believe(app("Aborted", a))
            it.done(False)

    def _gave_up_commanded(self, act: Term, targets: set[Term]) -> None:
        """Giving up by reasoning an act done for a command of the user gives up the task.

        The run is ``aborted``, not left ``incomplete``.
        """
        if EVERYTHING in targets or self.prov.commanded(act):
            self.aborted_task = True

    def _kept(self) -> set[Term]:
        """The acts ``a`` for which ``Holds(keep(a), NOW)`` is deduced now.

        Giving up everything, by reasoning or by "Stop.", does not give them up (hiding from
        an armed charge). Beyond the paper.
        """
        return self._acts_held(_KEPT)

    def _acts_held(self, query: Term) -> set[Term]:
        """The acts ``a`` of the answers to ``Holds(f(?a), NOW)``."""
        return {answer.args[0].args[0] for answer in self._ask(query)
                if isinstance(answer, App) and isinstance(answer.args[0], App)}

    def _spared(self, act: Term, kept: set[Term]) -> bool:
        """Is ``act`` one of the ``kept`` acts, or done for one?"""
        return bool(kept) and any(a in kept for a in self.prov.chain(act))

    def _doomed(self, act: Term, targets: set[Term]) -> bool:
        """Is ``act`` to be given up?

        It, or an act it is done for, is among the abandoned ``targets``.
        """
        if not targets:
            return False
        if any(a in targets for a in self.prov.chain(act)):
            return True
        return EVERYTHING in targets and self.prov.commanded(act)
