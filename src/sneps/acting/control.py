"""The control acts of SNeRE, in a registry by name.

``cascade``, ``snsequence``, ``do-all``, ``do-one``, ``p-do-all``, ``say``, ``snif``,
``sniterate``, ``withall``, ``withsome`` and ``achieve``: :data:`CONTROL_ACTS` maps each name
to the method that performs it.
"""

from __future__ import annotations

from collections.abc import Callable

from ..errors import ActingError
from ..inference import match
from ..terms import (
    App,
    Constant,
    Not,
    Term,
    TermSet,
    Variable,
    app,
    members,
    neg,
    substitute,
    tset,
    var,
)
from .base import CONTROL, Phase
from .continuations import CascadeEnd, Item, K, join_all
from .performing import Performing
from .priority import is_cascade, tail
from .provenance import How

__all__ = ["CONTROL_ACTS", "Control"]


class Control(Performing):
    """The control acts."""

    def _perform_control(self, f: str, act: Term, args: tuple[Term, ...], k: K) -> None:
        CONTROL_ACTS[f](self, act, args, k)

    def _perform_part(self, part: Term, whole: Term, k: K) -> None:
        """Perform ``part`` as the act that the control act ``whole`` does now.

        An act of a do-all, the chosen act of a snif, a withsome's instance...: it is done
        for ``whole``, and so for what ``whole`` is done for (a "Stop." gives it up too).
        """
        self.prov.part_of(part, whole)
        self._perform(part, k)

    def _act_cascade(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        if act in self._tails:
            self._tails.discard(act)  # the rest of a cascade already under way
        else:
            self._untell(app("complete", act))
            k = self._completing(act, k)
        if not args:
            k(True)
            return
        a1 = args[0]
        # A cascade's own goal, complete(c), may be left over from an earlier performance:
        # only an act's known goal (a state) lets the act be skipped.
        goal = None if is_cascade(a1) else self.goal_of(a1)
        rest = tail(act)

        self._hold(act)

        def go_on(ok: bool) -> None:
            if not ok or rest is None:
                self._cascade_over(act, a1, k, ok)
                return
            self._release(act)
            self._tails.add(rest)
            self.prov.set_purpose(rest, self.prov.reason_or_step(act))
            self.prov.root[rest] = self.prov.root.get(act, act)
            self.stack.append(Item(rest, [k]))

        if goal is not None and self._holds(goal):
            if self.trace:
                self._trace(f"skipping {a1}: its goal {goal} holds")
            go_on(True)
            return
        for step in (act, a1):
            reason = self.prov.purpose.get(step)
            if (
                reason is not None
                and reason.kind is How.PRECONDITION
                and reason.parent is not None
                and self._preconditions_hold(reason.parent)
            ):
                # Steps to achieve a precondition that holds by now (another act brought
                # the robot there): nothing to achieve.
                if self.trace:
                    self._trace(f"skipping {a1}: the preconditions of {reason.parent} hold")
                if step is act:
                    self._release(act)
                    k(True)
                else:
                    go_on(True)
                return
        self.prov.part_of(a1, act)
        # The last act is done with a continuation a loop can recognise (issue 13): an act
        # performed again as the last act of its own cascade plan runs in constant memory.
        self._perform(a1, go_on if rest is not None else CascadeEnd(self._cascade_over, act, a1, k))

    def _cascade_over(self, act: Term, last: Term, k: K, ok: bool) -> None:
        """The cascade ``act`` is over with its act ``last`` (or failed at it)."""
        self._release(act)
        if ok:
            k(True)
        elif not self._resume_higher(last, act, k):
            k(False)

    def _act_snsequence(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        if not args:
            k(True)
            return
        rest = app("snsequence", *args[1:]) if len(args) > 1 else None
        self.prov.part_of(args[0], act)
        reason = self.prov.reason_or_step(act)
        if rest is not None:
            self.prov.set_purpose(rest, reason)

        def go_on(ok: bool) -> None:
            if not ok or rest is None:
                k(ok)
            else:
                if rest not in self.prov.purpose:  # forgotten while the first act went on
                    self.prov.set_purpose(rest, reason)
                self.stack.append(Item(rest, [k]))

        # The last act is done with the sequence's own continuation (nothing is left to do).
        self._perform(args[0], k if rest is None else go_on)

    def _act_do_all(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        acts = sorted({m for a in args for m in members(a)}, key=str)
        if not acts:
            k(True)
            return
        self.rng.shuffle(acts)
        join = join_all(len(acts), k)
        for a in acts:
            self._perform_part(a, act, join.arrive)

    def _act_do_one(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        acts = sorted({m for a in args for m in members(a)}, key=str)
        if not acts:
            k(True)
            return
        self._perform_part(self._choose(acts), act, k)

    def _act_p_do_all(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        self.stack.append(Item(act, [k]))

    def _act_say(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        words = []
        for a in args:
            for m in (sorted(a.items, key=str) if isinstance(a, TermSet) else [a]):
                words.append(m.name if isinstance(m, Constant) and m.kind == "string" else str(m))
        self._move_now()
        self._log_act(act, Phase.START, None)
        self.emit({"type": "say", "text": " ".join(words)})
        self._log_act(act, Phase.END, None)
        k(True)

    def _clauses(self, args: tuple[Term, ...]) -> tuple[list[tuple[Term, Term]], Term | None]:
        ifs: list[tuple[Term, Term]] = []
        default: Term | None = None
        for a in args:
            for m in members(a):
                if isinstance(m, App) and m.functor == "if" and len(m.args) == 2:
                    ifs.append((m.args[0], m.args[1]))
                elif isinstance(m, App) and m.functor == "else" and len(m.args) == 1:
                    default = m.args[0]
                else:
                    raise ActingError(f"{m} is neither if(condition, act) nor else(act)")
        return ifs, default

    def _choose_clause(self, act: Term, ifs: list[tuple[Term, Term]], k: K) -> Term | bool | None:
        """The act of a clause whose condition holds (seeded choice).

        None when none does, or False when an ``ifdo`` act has been scheduled to find out
        first.
        """
        true = [a for c, a in ifs if self._holds(c)]
        if true:
            self._ifdo_tried.discard(act)
            return self._choose(sorted(set(true), key=str))
        if act not in self._ifdo_tried:
            finders = [
                p.act for c, _ in ifs for p in self._policies.values()
                if p.kind == "ifdo" and p.condition is c and not self._known(c)
            ]
            if finders:
                self._ifdo_tried.add(act)
                self.stack.append(Item(app("snsequence", *sorted(set(finders), key=str), act), [k]))
                return False
        self._ifdo_tried.discard(act)
        return None

    def _act_snif(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        ifs, default = self._clauses(args)
        chosen = self._choose_clause(act, ifs, k)
        if chosen is False:
            return
        if isinstance(chosen, Term):
            self._perform_part(chosen, act, k)
        elif default is not None:
            self._perform_part(default, act, k)
        else:
            k(True)

    def _act_sniterate(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        ifs, default = self._clauses(args)
        chosen = self._choose_clause(act, ifs, k)
        if chosen is False:
            return
        if isinstance(chosen, Term):
            self._hold(act)
            began = self._instant()

            def again(ok: bool) -> None:
                self._release(act)
                if ok and self._instant() == began:
                    # The round changed nothing (a disbelieve that cannot withdraw what it
                    # names): every round would be this one.
                    self._no_progress(act, f"its round performed {chosen} and another would follow")
                    k(False)
                elif ok:
                    self.stack.append(Item(act, [k]))
                else:
                    k(False)

            self._perform_part(chosen, act, again)
        elif default is not None:
            self._perform_part(default, act, k)
        else:
            k(True)

    def _condition(
        self, args: tuple[Term, ...], name: str
    ) -> tuple[Term, Term, list[Variable], Term | None]:
        """A withall's or withsome's condition, act and default act.

        The condition and the act have their variables as query variables.
        """
        if len(args) not in (3, 4):
            raise ActingError(
                f"{name} needs (variable, condition, act) and an optional default act"
            )
        default = args[3] if len(args) == 4 else None
        # The variables: one, or a set of them ({?x, ?y}); a bare name x stands for ?x.
        cond, body = args[1], args[2]
        qvs: list[Variable] = []
        for v in sorted(members(args[0]), key=str):
            qv = v if isinstance(v, Variable) else var("?" + str(v).lstrip("?"))
            cond, body = _replace(cond, v, qv), _replace(body, v, qv)
            qvs.append(qv)
        return cond, body, qvs, default

    def _binding(
        self, cond: Term, answer: Term, qvs: list[Variable]
    ) -> dict[Variable, Term] | None:
        # Every instance of the condition as written (a negated condition is matched by
        # negated answers); the other variables of the condition are bound too.
        s = match(cond, answer, {})
        return s if s is not None and all(qv in s for qv in qvs) else None

    def _act_withall(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        cond, body, qvs, default = self._condition(args, "withall")
        found = {substitute(body, s) for answer in self.reasoner.ask(cond)
                 if (s := self._binding(cond, answer, qvs)) is not None}
        acts = sorted(found, key=str)
        if acts:
            self._perform_part(app("do-all", tset(acts)) if len(acts) > 1 else acts[0], act, k)
        elif default is not None:
            self._perform_part(default, act, k)
        else:
            k(True)

    def _act_withsome(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        # One instance is chosen (seeded) among the answers before anything is built from
        # it: a work-list loop taking one item at a time stays linear in the items.
        cond, body, qvs, default = self._condition(args, "withsome")
        answers = list(self.reasoner.ask(cond))
        while answers:
            i = 0 if len(answers) == 1 else self.rng.randrange(len(answers))
            s = self._binding(cond, answers[i], qvs)
            if s is not None:
                self._perform_part(substitute(body, s), act, k)
                return
            answers.pop(i)
        if default is not None:
            self._perform_part(default, act, k)
        else:
            k(True)

    def _act_achieve(self, act: Term, args: tuple[Term, ...], k: K) -> None:
        if len(args) != 1:
            raise ActingError("achieve takes one proposition")
        goal = args[0]
        if self._holds(goal):
            k(True)
            return
        plans = self._about("GoalPlan", goal)
        if not plans:
            self._warn(f"cannot achieve {goal}: no GoalPlan for it", "no-goal-plan", goal)
            k(False)
            return
        self._schedule(self._choose(plans), lambda ok: k(self._holds(goal)))


ControlAct = Callable[[Control, Term, tuple[Term, ...], K], None]

CONTROL_ACTS: dict[str, ControlAct] = {
    "cascade": Control._act_cascade,
    "snsequence": Control._act_snsequence,
    "do-all": Control._act_do_all,
    "do-one": Control._act_do_one,
    "p-do-all": Control._act_p_do_all,
    "say": Control._act_say,
    "snif": Control._act_snif,
    "sniterate": Control._act_sniterate,
    "withall": Control._act_withall,
    "withsome": Control._act_withsome,
    "achieve": Control._act_achieve,
}
"""The control acts by name.

Each is performed by ``CONTROL_ACTS[name](executive, act, args, k)``.
"""
assert frozenset(CONTROL_ACTS) == CONTROL


def _replace(t: Term, old: Term, new: Term) -> Term:
    """``t`` with every occurrence of the term ``old`` replaced by ``new``."""
    if t is old:
        return new
    if isinstance(t, App):
        return app(t.functor, *(_replace(a, old, new) for a in t.args))
    if isinstance(t, TermSet):
        return tset(_replace(a, old, new) for a in t.items)
    if isinstance(t, Not):
        return neg(_replace(t.arg, old, new))
    return t
