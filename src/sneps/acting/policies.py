"""Policies: whendo, wheneverdo and ifdo, and the mental acts that adopt and believe.

A policy is adopted when believed; its condition coming to be believed (with forward
inference) fires it once the inference is over, and its act is scheduled on Σ. Mental acts
(``believe``, ``disbelieve``, ``adopt``, ``unadopt``) are performed from Q.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from ..inference import match
from ..kb import literal_key as _key
from ..matching import resolve, unify
from ..terms import All, App, Constant, Term, Variable, members, substitute, variables
from .base import Base
from .continuations import K, call
from .provenance import How, Reason

__all__ = ["POLICIES", "Policy"]

POLICIES = frozenset({"whendo", "wheneverdo", "ifdo"})


@dataclass(eq=False)
class Policy:
    """An adopted policy: its kind, condition, act and the variables they share."""

    term: Term
    kind: str  # whendo | wheneverdo | ifdo
    condition: Term
    act: Term
    vars: tuple[Variable, ...] = ()


def policy_of(p: Term) -> Policy | None:
    """The policy ``p`` is (under its quantifiers), or None."""
    vs: tuple[Variable, ...] = ()
    body = p
    while isinstance(body, All):
        vs += body.vars
        body = body.body
    if isinstance(body, App) and body.functor in POLICIES and len(body.args) == 2:
        return Policy(p, body.functor, body.args[0], body.args[1], vs)
    return None


def _ignore(ok: bool) -> None:
    """The continuation of an act nothing waits for."""


def _match(pattern: Term, t: Term, vs: tuple[Variable, ...]) -> dict[Variable, Term] | None:
    if not vs:
        return {} if pattern is t else None
    return match(pattern, t, {})


@dataclass
class _Firing:
    """A policy to fire once the inference that triggered it is over."""

    executive: Policies
    policy: Policy
    prop: Term
    binding: dict[Variable, Term]

    def __call__(self) -> None:
        self.executive._fire(self.policy, self.prop, self.binding)


class Policies(Base):
    """The policies in force, how they fire, and the mental acts."""

    _policies: dict[Term, Policy]
    _by_condition: dict[tuple[bool, str, int], list[Policy]]
    _fired: dict[Term, set[frozenset[tuple[Variable, Term]]]]
    _policy_changes: int  # policies adopted or unadopted so far (what is prepared, ahead)

    def _believed(self, p: Term) -> None:
        if type(p) is App and p.functor not in POLICIES:
            # (not a policy, what policy_of would say: only its condition's key is asked)
            conds = self._by_condition.get((False, p.functor, len(p.args)))
            if conds:
                self._condition_met(p, conds)
            return
        policy = policy_of(p)
        if policy is not None:
            self._policies[p] = policy
            self._policy_changes += 1
            key = _key(policy.condition)
            if key is not None:
                self._by_condition.setdefault(key, []).append(policy)
            if policy.kind != "ifdo" and not policy.vars and self.kb.believes(policy.condition):
                self._deferred.append(_Firing(self, policy, policy.condition, {}))
            elif policy.kind != "ifdo" and policy.vars:
                # A quantified policy acts at once for each instance already believed.
                for q in self.reasoner.ask(policy.condition, infer=False):
                    s = _match(policy.condition, q, policy.vars)
                    if s is not None:
                        self._deferred.append(_Firing(self, policy, q, s))
            return
        key = _key(p)
        if key is None:
            return
        conds = self._by_condition.get(key)
        if conds:
            self._condition_met(p, conds)

    def _condition_met(self, p: Term, conds: list[Policy]) -> None:
        """``p`` came to be believed, and is like the condition of each of ``conds``."""
        for pol in list(conds):
            if pol.kind == "ifdo":
                continue
            s = _match(pol.condition, p, pol.vars)
            if s is not None:
                self._deferred.append(_Firing(self, pol, p, s))

    # --- issue 15 (SNIP helper): ifdo when the agent wonders --------------------------
    _draining: bool

    def _wondered(self, goal: Term) -> None:
        """Backward inference took up ``goal``.

        A question asked from outside, or one of its subgoals: each adopted ``ifdo(P, a)``
        whose ``P`` is like it has ``a`` performed once the question is over, whether ``P``
        is believed or not ("if SNIP backchains into p, perform a"). The executive's own
        questions (a ``snif``'s conditions) are left to :meth:`_choose_clause`, which
        performs the ``ifdo`` first.
        """
        if self._draining:
            return
        key = _key(goal)
        if key is None:
            return
        for pol in list(self._by_condition.get(key, ())):
            if pol.kind != "ifdo":
                continue
            s = unify(pol.condition, goal, {})
            if s is None:
                continue
            act = substitute(pol.act, {v: t for v in pol.vars if (t := resolve(v, s)).is_ground})
            if act.is_ground:
                self.prov.set_purpose(
                    act, Reason(How.POLICY, self._adopter.get(pol.term), pol.condition)
                )
                self._deferred.append(functools.partial(self._schedule, act, _ignore))
    # --- end of issue 15 block ----------------------------------------------------------

    # --- issue 18: an act that goes on through the policies its plan adopted -----------
    _awaiting: list[tuple[Term, K]]

    def _adopted_for(self, act: Term) -> bool:
        """Is a policy in force adopted for ``act`` (by its plan, or an act done for it)?"""
        policies, in_chain = self._policies, self.prov.in_chain
        return any(p in policies and in_chain(act, a) for p, a in self._adopter.items())

    def _awaits_policies(self, act: Term, k: K) -> bool:
        """Whether ``act``, its plan done, goes on through the policies its plan adopted.

        The plan of ``act`` is done (and ``act`` finished: its effects believed, its
        goal checked): if it adopted policies still in force and its goal does not hold,
        ``act`` is not over (a task such as "Clear the field." goes on through them), and
        ``k`` waits until :meth:`_awaited_over` finds it is. True when it waits.
        """
        goal = self.goal_of(act)
        if (goal is not None and self._holds(goal)) or not self._adopted_for(act):
            return False
        self._awaiting.append((act, k))
        return True

    def _awaited_over(self) -> bool:
        """Tell the first act awaiting its policies that is over.

        Over: its goal holds, or no policy adopted for it is in force any more and nothing done for
        it is under way (on-going, scheduled, waiting, or itself awaiting); it succeeded unless it
        has a goal that does not hold. True when one was told.
        """
        # What is under way is made when first needed (seldom), as it was at the start: a
        # belief derived on the way may only have scheduled more acts, after these.
        under_way: list[Term] | None = None
        scheduled = len(self.stack)
        for i, (act, k) in enumerate(self._awaiting):
            goal = self.goal_of(act)
            reached = goal is not None and self._holds(goal)
            if not reached:
                if self._adopted_for(act):
                    continue
                if under_way is None:
                    under_way = self._under_way(scheduled)
                if any(b is not act and act in self.prov.chain(b) for b in under_way):
                    continue
            del self._awaiting[i]
            call(k, goal is None or reached)
            return True
        return False

    def _under_way(self, scheduled: int) -> list[Term]:
        """The acts on-going, scheduled (the first ``scheduled`` of Σ), waiting, or awaiting."""
        under_way = [r.act for r in self._runnings()]
        under_way.extend(it.act for it in self.stack[:scheduled])
        under_way.extend(it.act for it in self._pending.values())
        under_way.extend(it.act for queue in self.waiting.values() for it in queue)
        under_way.extend(a for a, _ in self._awaiting)
        return under_way
    # --- end of issue 18 block ----------------------------------------------------------

    def _disbelieved(self, p: Term) -> None:
        policy = self._policies.pop(p, None)
        self._fired.pop(p, None)  # adopted again, its instances fire again
        if policy is not None:
            self._policy_changes += 1
            key = _key(policy.condition)
            if key is not None and key in self._by_condition:
                self._by_condition[key] = [q for q in self._by_condition[key] if q is not policy]

    def _fire(self, policy: Policy, p: Term, s: dict[Variable, Term]) -> None:
        if policy.term not in self._policies or not self.kb.believes(p):
            return
        if policy.kind == "whendo" and policy.vars:
            # all(x)(whendo(P(x), a(x))): each instance fires once; the rule stays.
            instance = frozenset(s.items())
            fired = self._fired.setdefault(policy.term, set())
            if instance in fired:
                return
            fired.add(instance)
        act = substitute(policy.act, s)
        if self.trace:
            self._trace(f"{policy.kind} fires on {p}: {act}")
        if policy.kind == "whendo" and not policy.vars:
            self._disbelieved(policy.term)
            self.reasoner.untell(policy.term)
        self.prov.set_purpose(act, Reason(How.POLICY, self._adopter.get(policy.term), p))
        self._schedule(act, lambda ok: None)

    def _mental(self, act: Term) -> None:
        assert isinstance(act, App)
        if self.trace:  # (no text rendered for no one)
            self._trace(f"mental act {act}")
        for p in (m for a in act.args for m in members(a)):
            if isinstance(p, Variable):
                self._warn(
                    f"cannot {act.functor} {p}: it is an unbound variable, not a proposition"
                )
                continue
            if isinstance(p, Constant) and p.kind != "symbol":
                self._warn(f"cannot {act.functor} {p}: a {p.kind} is not a proposition")
                continue
            if not p.is_ground:
                free = ", ".join(sorted(str(v) for v in variables(p)))
                self._warn(f"cannot {act.functor} {p}: its variable {free} is bound to nothing")
                continue
            if act.functor in ("adopt", "unadopt") and policy_of(p) is None:
                self._warn(
                    f"cannot {act.functor} {p}: it is not a policy (whendo, wheneverdo or ifdo)"
                )
                continue
            if act.functor == "adopt":
                self._adopter[p] = act  # the policy's acts are done for what adopted it
            if act.functor == "believe":
                for hook in self.believing:
                    hook(p)
            if act.functor in ("believe", "adopt"):
                self._believe(p)
            elif self.kb.is_hypothesis(p):
                self.reasoner.untell(p)
            elif self.kb.believes(p):
                self._warn(f"{act.functor} {p}: it was derived, not told, and is still derivable;"
                           " only what was told can be withdrawn")
