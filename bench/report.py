"""Side by side with the peers, in one run: a table of ratios and a plot of cost against size.

``python -m bench compare`` (part of ``python -m bench``), or ``python -m bench.report
[--quick] [--full] [--profile] [--out DIR]``:

- ``--quick``: tiny sizes (seconds; what the smoke test runs);
- ``--full``: also count to 100,000 with our executive (about a minute more) instead of
  extrapolating from 10,000;
- ``--profile``: cProfile each workload where we are behind, write ``DIR/*.prof`` and
  print the functions that take the time;
- ``--out``: where the plot and the figures go (default ``bench/out``).

Every figure is CPU seconds (``time.process_time``) measured in this process, ours and the
peer's one after the other at each size; a **ratio** is the peer's cost over ours (above 1:
we are faster; below 1: we are behind by its inverse). A peer that is not installed is
reported as such and skipped. See docs/benchmarks.md for what each workload is and why.
"""

from __future__ import annotations

import argparse
import cProfile
import functools
import gc
import json
import pstats
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from bench import acting, inference, latency, missions, ours, peers, startup

__all__ = ["Ratio", "Results", "Sizes", "main", "plot", "run"]

OUT = Path(__file__).resolve().parent / "out"


@dataclass(frozen=True)
class Sizes:
    """The sizes measured (``quick`` ones for the smoke test)."""

    alarms: int = 2_000
    acts: tuple[int, ...] = (10, 100, 1_000)
    count_ours: tuple[int, ...] = (1_000, 3_000, 10_000)
    count_peer: tuple[int, ...] = (1_000, 10_000, 100_000)
    count_target: int = 100_000
    chain: tuple[int, ...] = (100, 1_000, 10_000)
    facts: tuple[int, ...] = (10_000, 30_000, 100_000)
    objects: tuple[int, ...] = (250, 500, 1_000, 2_000)
    objects_main: int = 1_000
    repeat: int = 3


QUICK = Sizes(
    alarms=20, acts=(5, 20), count_ours=(20, 50), count_peer=(20, 100), count_target=100,
    chain=(10, 30), facts=(200, 500), objects=(20, 40), objects_main=40, repeat=1,
)


@dataclass
class Ratio:
    """One line of the summary: ``ours`` and ``peer`` in ``unit``.

    ``ratio`` is the peer's cost over ours (or our rate over the peer's): above 1 we are faster.
    """

    workload: str
    measure: str
    unit: str
    ours: float | None
    peer: float | None
    peer_name: str
    ratio: float | None
    goal: str = ""
    note: str = ""
    price: bool = False  # the whole agent: shown as what it costs over the scripted controller


@dataclass
class Results:
    """Everything measured.

    ``series`` (for the plot: name -> list of (size, seconds)), ``ratios`` (the summary),
    ``figures`` (the raw dicts), ``missing`` (peers not installed).
    """

    series: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    ratios: list[Ratio] = field(default_factory=list)
    figures: dict[str, Any] = field(default_factory=dict)
    missing: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def point(self, name: str, size: float, seconds: float) -> None:
        """Add the point (``size``, ``seconds``) to the series ``name`` of the plot."""
        self.series.setdefault(name, []).append((size, seconds))


def _say(text: str = "") -> None:
    print(text, flush=True)


def _best(fn: Callable[[], dict[str, Any]], repeat: int, key: str = "cpu") -> dict[str, Any]:
    return min((fn() for _ in range(max(1, repeat))), key=lambda r: float(r[key]))


def _ratio(peer: float | None, ours_: float | None) -> float | None:
    if peer is None or ours_ is None or ours_ <= 0:
        return None
    return peer / ours_


def _fresh() -> None:
    """Collect, then freeze what is left (interned terms are never freed).

    A measurement then starts as in a fresh process, without the collector scanning earlier ones'
    heap.
    """
    gc.unfreeze()
    gc.collect()
    gc.freeze()


def _have(res: Results, dist: str) -> bool:
    if peers.available(peers.PEERS[dist]):
        return True
    if dist not in res.missing:
        res.missing.append(dist)
        _say(f"  ({dist} is not installed: pip install -e '.[bench]'; skipped)")
    return False


# --------------------------------------------------------------------------- 1. preemption


def preemption(res: Results, s: Sizes) -> None:
    _say(f"1. Preemption: a 4-step task (3 s a step) and an alarm every 5 s handled in 1 s "
         f"with priority; {s.alarms} alarms, {s.alarms * 5:,} simulated seconds")
    run = _best(lambda: acting.preempt_and_resume(s.alarms), s.repeat)
    rate = run["decisions"] / run["cpu"] if run["cpu"] else float("inf")
    res.figures["preempt.ours"] = run
    _say(
        f"   {'system':<44} {'decisions':>9} {'per CPU s':>10} {'tasks':>6} {'stops':>6} "
        f"{'CPU s':>7}"
    )
    _say(f"   {'ours (priorities deduced from a rule)':<44} {run['decisions']:>9} {rate:>10,.0f} "
         f"{run['tasks']:>6} {run['stops']:>6} {run['cpu']:>7.3f}")
    if _have(res, "py-trees"):
        variants = [
            ("idiom, ticked every second", True, True),
            ("idiom, ticked on events only", True, False),
            ("restarting (no idiom), every second", False, True),
        ]
        for label, resume, every in variants:
            bt = _best(
                functools.partial(
                    peers.pytrees_preempt, s.alarms, resume=resume, every_second=every
                ),
                s.repeat,
            )
            res.figures[f"preempt.pytrees.{label}"] = bt
            bt_rate = bt["ticks"] / bt["cpu"] if bt["cpu"] else float("inf")
            _say(f"   {'py-trees, ' + label:<44} {bt['ticks']:>9} {bt_rate:>10,.0f} "
                 f"{bt['tasks']:>6} {bt['stops']:>6} {bt['cpu']:>7.3f}")
            if resume:
                res.ratios.append(
                    Ratio(
                        "preempt & resume",
                        f"scenario CPU, py-trees {label.replace('idiom, ', '')}",
                        "s",
                        run["cpu"],
                        bt["cpu"],
                        "py-trees",
                        _ratio(bt["cpu"], run["cpu"]),
                        ">= 1",
                        f"tasks {run['tasks']} vs {bt['tasks']}",
                    )
                )
                if every:
                    res.ratios.append(Ratio(
                        "preempt & resume", "decisions/s vs ticks/s (ticked every second)", "/s",
                        rate, bt_rate, "py-trees", _ratio(rate, bt_rate), ">= 1",
                        "a tick re-decides; we decide once per alarm",
                    ))
    _say("   one prioritized choice among N acts (CPU ms): ours = p-do-all with the N-1 "
         "priorities deduced from a rule; py-trees = one tick of a Selector of N branches")
    head = f"   {'N':>6} {'ours cold':>10} {'ours warm':>10}"
    have_bt = _have(res, "py-trees")
    if have_bt:
        head += f" {'bt: first':>10} {'bt: last':>10}"
    _say(head)
    for n in s.acts:
        cold, warm = acting.decision(n)
        res.point("decision: ours, first (priorities derived)", n, cold)
        res.point("decision: ours, later (priorities believed)", n, warm)
        if n == 100:  # issue 17's goal: the first decision among 100 acts under 1 ms
            res.ratios.append(Ratio(
                "prioritized choice", "first p-do-all decision among 100 acts", "s", cold,
                1e-3, "the goal, 1 ms", 1e-3 / cold, ">= 1",
                "priorities derived from a rule (cold)"))
        line = f"   {n:>6} {cold * 1e3:>10.3f} {warm * 1e3:>10.3f}"
        if have_bt:
            first = peers.pytrees_selector_tick(n, last=False)
            last = peers.pytrees_selector_tick(n, last=True)
            res.point("tick: py-trees, first branch runs", n, first)
            res.point("tick: py-trees, last branch runs", n, last)
            line += f" {first * 1e3:>10.3f} {last * 1e3:>10.3f}"
            if n == s.acts[-1]:
                res.ratios.append(
                    Ratio(
                        "prioritized choice",
                        f"one choice among {n} acts (bt: last branch)",
                        "s",
                        warm,
                        last,
                        "py-trees",
                        _ratio(last, warm),
                        "",
                        "ours: warm, priorities believed",
                    )
                )
        _say(line)


# --------------------------------------------------------------------------- 2. counting


def counting(res: Results, s: Sizes, full: bool) -> None:
    _say(f"2. Goal processing: count to N by subgoals (goals per CPU second); "
         f"our figure for {s.count_target:,} is extrapolated unless --full")
    rates: dict[str, dict[int, float]] = {"recursive": {}, "sniterate": {}, "agentspeak": {}}
    sizes_ours = list(s.count_ours) + (
        [s.count_target] if full and s.count_target not in s.count_ours else []
    )
    for how in ("recursive", "sniterate"):
        for n in sizes_ours:
            if how == "sniterate" and n == s.count_target and n > s.count_ours[-1]:
                continue  # --full measures the recursive plan only
            _fresh()
            r = ours.deep(ours.count, n, how)
            rates[how][n] = r["goals"] / r["cpu"]
            res.point(
                f"count: ours, {'recursive plan' if how == 'recursive' else 'sniterate'}",
                n,
                r["cpu"],
            )
            res.figures[f"count.ours.{how}.{n}"] = r
    if _have(res, "agentspeak"):
        for n in s.count_peer:
            _fresh()
            r = _best(functools.partial(peers.agentspeak_count, n), 1 if n >= 100_000 else s.repeat)
            rates["agentspeak"][n] = r["goals"] / r["cpu"]
            res.point("count: agentspeak", n, r["cpu"])
            res.figures[f"count.agentspeak.{n}"] = r
    all_sizes = sorted({*sizes_ours, *s.count_peer})
    _say(f"   {'N':>8} " + " ".join(f"{k:>12}" for k in rates))
    for n in all_sizes:
        _say(
            f"   {n:>8} "
            + " ".join(f"{rates[k][n]:>12,.0f}" if n in rates[k] else f"{'':>12}" for k in rates)
        )
    target = s.count_target
    for how in ("recursive", "sniterate"):
        measured = target in rates[how]
        largest = max(rates[how])
        rate = rates[how][target] if measured else rates[how][largest]
        est = "" if measured else f" (extrapolated at the rate measured for {largest:,})"
        if not measured:
            label = "recursive plan" if how == "recursive" else "sniterate"
            res.point(f"count: ours, {label} (extrapolated)", largest, largest / rate)
            res.point(f"count: ours, {label} (extrapolated)", target, target / rate)
        _say(
            f"   ours, {how}: {target:,} goals in {target / rate:.1f} s CPU, {rate:,.0f} "
            f"goals/s{est}"
        )
        peer = rates["agentspeak"].get(target)
        res.ratios.append(Ratio(
            "counting", f"goals/s to {target:,}, ours by {how}", "/s", rate, peer, "agentspeak",
            _ratio(rate, peer), ">= 1", "extrapolated" if not measured else "measured",
        ))
    res.figures["count.rates"] = {k: {str(n): v for n, v in d.items()} for k, d in rates.items()}


# --------------------------------------------------------------------------- 3. inference


def chain(res: Results, s: Sizes) -> None:
    _say("3a. Inference: a chain of N rules Pi(x) => Pi+1(x) from P1(a); CPU seconds")
    have = _have(res, "pyDatalog")
    _say(
        f"   {'N':>7} {'ours fwd':>10} {'ours bwd':>10}"
        + (f" {'pyDatalog':>10} {'ratio bwd':>10}" if have else "")
    )
    for n in s.chain:
        _fresh()
        f = inference.forward(n)
        b = inference.backward(n)
        res.point("chain: ours, forward", n, f)
        res.point("chain: ours, backward", n, b)
        line = f"   {n:>7} {f:>10.4f} {b:>10.4f}"
        if have:
            _fresh()
            d = peers.datalog_chain(n, repeat=s.repeat if n < 10_000 else 1)
            res.point("chain: pyDatalog (top-down)", n, d)
            line += f" {d:>10.4f} {d / b:>10.2f}"
            if n == s.chain[-1] or n == 1_000:
                res.ratios.append(
                    Ratio(
                        "chain of rules",
                        f"backward through {n:,} rules",
                        "s",
                        b,
                        d,
                        "pyDatalog",
                        _ratio(d, b),
                        ">= 1",
                    )
                )
                res.ratios.append(
                    Ratio(
                        "chain of rules",
                        f"our forward vs its query, {n:,} rules",
                        "s",
                        f,
                        d,
                        "pyDatalog",
                        _ratio(d, f),
                        "",
                        "pyDatalog has no forward mode",
                    )
                )
        _say(line)


def facts(res: Results, s: Sizes) -> None:
    _say("3b. Rules and facts: N facts Parent(pi, pj) (a binary tree) and "
         "{Parent(x, y), Parent(y, z)} &=> Grand(x, z); CPU seconds")
    have = _have(res, "pyDatalog")
    cols = ["load", "ground", "all"]
    _say(f"   {'N':>7} {'':>9} {'load':>9} {'1 query':>9} {'all':>9} {'forward':>9}")
    for n in s.facts:
        _fresh()
        o = ours.facts(n)
        res.figures[f"facts.ours.{n}"] = o
        res.point("facts: ours, all answers", n, o["all"])
        res.point("facts: ours, load", n, o["load"])
        res.point("facts: ours, forward (derive while loading)", n, o["forward"])
        _say(
            f"   {n:>7} {'ours':>9} {o['load']:>9.3f} {o['ground'] * 1e3:>7.3f}ms {o['all']:>9.3f} "
            f"{o['forward']:>9.3f}"
        )
        if have:
            _fresh()
            d = peers.datalog_facts(n)
            res.figures[f"facts.pyDatalog.{n}"] = d
            res.point("facts: pyDatalog, all answers", n, d["all"])
            res.point("facts: pyDatalog, load", n, d["load"])
            _say(
                f"   {'':>7} {'pyDatalog':>9} {d['load']:>9.3f} {d['ground'] * 1e3:>7.3f}ms "
                f"{d['all']:>9.3f} {'-':>9}"
            )
            if n == s.facts[-1]:
                for c in cols:
                    res.ratios.append(
                        Ratio(
                            "rules and facts",
                            f"{c} ({n:,} facts)",
                            "s",
                            o[c],
                            d[c],
                            "pyDatalog",
                            _ratio(d[c], o[c]),
                            ">= 1",
                        )
                    )


# --------------------------------------------------------------------------- 4. missions


def whole_agent(res: Results, s: Sizes) -> None:
    _say("4. The whole agent vs the scripted controller (no reasoning), same world; CPU seconds")
    try:
        import uxo.mission  # noqa: F401
    except Exception as err:  # being finished by another engineer: say so, go on
        res.notes.append(
            f"the whole agent could not be measured: uxo.mission failed to import ({err!r})"
        )
        _say(f"   skipped: uxo.mission does not import: {err!r}")
        return
    from uxo.world import builtin_scenario

    _say(f"   {'mission':<22} {'sim s':>8} {'agent':>7} {'=setup':>7} {'+english':>8} {'+run':>7} "
         f"{'scripted':>9} {'whole/scr':>9} {'run/scr':>8} {'agent/s':>8} {'scr/s':>7}")
    cases: list[tuple[str, Any, str]] = [
        (name, builtin_scenario(name), kind) for name, kind in missions.APPENDIX_A.items()
    ]
    for n in sorted({*s.objects, s.objects_main}):
        cases.append((f"field of {n:,} objects", missions.field(n), "gather"))
    for label, scenario, kind in cases:
        rep = 1 if len(scenario.objects) > s.objects_main else s.repeat
        _fresh()
        try:
            if label == cases[0][0]:
                missions.agent_mission(scenario, kind)  # lark loads its grammars once per process
            a = missions.best(missions.agent_mission, scenario, kind, repeat=rep, key="whole")
            b = missions.best(missions.scripted_mission, scenario, kind, repeat=max(rep, 3))
        except Exception as err:  # the agent is still being finished: report, do not crash
            res.notes.append(f"{label}: the mission failed: {type(err).__name__}: {err}")
            _say(f"   {label:<22} failed: {type(err).__name__}: {err}")
            continue
        res.figures[f"mission.{label}"] = {"agent": a, "scripted": b}
        whole, run_ = a["whole"] / b["cpu"], a["run"] / b["cpu"]
        _say(
            f"   {label:<22} {a['sim']:>8,.0f} {a['whole']:>7.3f} {a['setup']:>7.3f} "
            f"{a['english']:>8.3f} {a['run']:>7.3f} {b['cpu']:>9.4f} {whole:>9.1f} {run_:>8.1f} "
            f"{1 / a['whole']:>8.1f} {1 / b['cpu']:>7.0f}"
        )
        if label.startswith("field"):
            res.point("mission: agent, whole", len(scenario.objects), a["whole"])
            res.point("mission: agent, run only", len(scenario.objects), a["run"])
            res.point("mission: scripted controller", len(scenario.objects), b["cpu"])
        if not label.startswith("field") or len(scenario.objects) == s.objects_main:
            res.ratios.append(
                Ratio(
                    "whole agent",
                    f"{label}, whole mission",
                    "s",
                    a["whole"],
                    b["cpu"],
                    "scripted",
                    _ratio(b["cpu"], a["whole"]),
                    "< 3",
                    f"{1 / a['whole']:.1f} vs {1 / b['cpu']:,.0f} missions/s",
                    price=True,
                )
            )
            res.ratios.append(Ratio(
                "whole agent", f"{label}, the run alone", "s", a["run"], b["cpu"], "scripted",
                _ratio(b["cpu"], a["run"]), "< 3", "without setup and English parser", price=True,
            ))
    _say(
        "   (agent = setup + english (building its English parser) + run; whole/scr is the price "
        "of reasoning, goal under 3; the first mission of a process, which also loads lark's "
        "grammars, is not counted)"
    )


# --------------------------------------------------------------------------- the summary


def summary(res: Results) -> None:
    _say()
    _say("Summary: ratio = the peer's cost over ours (above 1 we are faster, below 1 behind); "
         "for the whole agent, what it costs over the scripted controller")
    _say(f"   {'workload':<19} {'measure':<44} {'ours':>10} {'peer':>10} {'ratio':>7}  verdict")
    for r in res.ratios:
        o = "-" if r.ours is None else _fmt(r.ours, r.unit)
        p = "-" if r.peer is None else _fmt(r.peer, r.unit)
        if r.ratio is None:
            ratio, verdict = "-", f"{r.peer_name} not measured"
        elif r.price:
            ratio = f"x{r.ratio:.3f}"
            verdict = f"the agent costs {1 / r.ratio:,.1f}x the scripted controller (goal {r.goal})"
        else:
            ratio = f"x{r.ratio:.2f}"
            verdict = (f"{r.ratio:.1f}x faster than {r.peer_name}" if r.ratio >= 1
                       else f"{1 / r.ratio:.1f}x behind {r.peer_name}")
        extra = f"; {r.note}" if r.note else ""
        _say(f"   {r.workload:<19} {r.measure:<44} {o:>10} {p:>10} {ratio:>7}  {verdict}{extra}")
    for n in res.notes:
        _say(f"   note: {n}")


def _fmt(v: float, unit: str) -> str:
    if unit == "/s":
        return f"{v:,.0f}/s"
    if unit == "MiB":
        return f"{v:.1f} MiB"
    if v >= 1:
        return f"{v:.2f} s"
    if v >= 1e-3:
        return f"{v * 1e3:.2f} ms"
    return f"{v * 1e6:.1f} us"


# --------------------------------------------------------------------------- the plot

PANELS = [
    ("Prioritized choice among N acts", "acts", ("decision:", "tick:")),
    ("Counting to N by subgoals", "goals", ("count:",)),
    ("Chain of N rules", "rules", ("chain:",)),
    ("Rules and facts", "facts", ("facts:",)),
    ("The whole agent: a field of N objects", "objects", ("mission:",)),
]


def plot(res: Results, path: Path) -> Path | None:
    """Plot cost against size, one panel per workload, and the preemption CPU as bars.

    The panels are log-log. Written to ``path`` (PNG, Agg backend). None without matplotlib.
    """
    if not peers.available("matplotlib"):
        _say("   (matplotlib is not installed: no plot)")
        return None
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(16, 9.5))
    flat = list(axes.flat)
    for ax, (title, xlabel, prefixes) in zip(flat, PANELS, strict=False):
        colours: dict[str, str] = {}
        for name, pts in res.series.items():
            if not name.startswith(prefixes) or not pts:
                continue
            base = name.replace(" (extrapolated)", "")
            colour = colours.setdefault(base, f"C{len(colours)}")
            pts = sorted(pts)
            xs, ys = [p[0] for p in pts], [p[1] for p in pts]
            ours_ = "ours" in name or "agent" in name
            style = ":" if "extrapolated" in name else "-" if ours_ else "--"
            ax.plot(xs, ys, marker="x" if "extrapolated" in name else "o", linestyle=style,
                    color=colour, label=name.split(": ", 1)[1])
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(title)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("CPU seconds")
        ax.grid(True, which="both", alpha=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    ax = flat[5]
    runs = [("ours", res.figures.get("preempt.ours"))]
    for key, val in res.figures.items():
        if key.startswith("preempt.pytrees."):
            runs.append(("py-trees\n" + key.split(".", 2)[2].replace(", ", ",\n"), val))
    bars = [(k, v) for k, v in runs if v is not None]
    if bars:
        ax.bar(
            range(len(bars)), [v["cpu"] for _, v in bars], color=["C0"] + ["C1"] * (len(bars) - 1)
        )
        for i, (_, v) in enumerate(bars):
            ax.annotate(f"{v['tasks']} tasks", (i, v["cpu"]), ha="center", va="bottom", fontsize=8)
        ax.set_xticks(range(len(bars)), [k for k, _ in bars], fontsize=7)
        ax.set_ylabel("CPU seconds")
        alarms = res.figures.get("preempt.ours", {}).get("alarms", 0)
        ax.set_title(f"Preempt and resume: {alarms:,} alarms")
    fig.suptitle(
        "sneps-uxo against its peers: cost against size (CPU seconds, log-log; dashed: peers)"
    )
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


# --------------------------------------------------------------------------- profiling


def _area(file: str) -> str:
    """Where a profiled function lives.

    A package (``lark``, ``simpy``), one of our modules (``sneps/inference.py``), or ``builtins`` (C
    functions: ``isinstance``, dict methods...).
    """
    if "site-packages/" in file:
        return file.split("site-packages/", 1)[1].split("/", 1)[0]
    if "/src/" in file:
        return file.split("/src/", 1)[1]
    if "/bench/" in file:
        return "bench/" + file.split("/bench/", 1)[1]
    return "builtins" if file == "~" else "python: " + Path(file).name


def _profiled(job: Callable[[], object]) -> cProfile.Profile:
    prof = cProfile.Profile()
    prof.enable()
    try:
        job()
    finally:
        prof.disable()
    return prof


def _count_job() -> Callable[[], object]:
    return lambda: ours.deep(lambda: _profiled(lambda: ours.count(3_000, "recursive")))


def _chain_job() -> Callable[[], object]:
    r, first, last = inference.chain(1_000)
    r.tell(first)
    return lambda: r.ask(last)


def _mission_job(scenario: Any, kind: str) -> Callable[[], object]:
    from uxo.mission import Mission

    m = Mission(scenario)
    commands = list(scenario.commands) or [missions.COMMANDS[kind]]
    return lambda: m.run(commands)


def profile(out: Path, top: int = 12) -> None:
    """Run cProfile on the timed part of each workload where we are behind.

    Set-up is excluded. Print the time by module and the functions with the most time of their own,
    and write ``out/NAME.prof`` (``python -m pstats``, snakeviz...).
    """
    from uxo.world import builtin_scenario

    gather = builtin_scenario("appendix-a-gather")
    missions.agent_mission(gather)  # warm: lark's grammar loaded, terms interned
    jobs: list[tuple[str, Callable[[], Callable[[], object]]]] = [
        ("count-recursive-3000", _count_job),
        ("chain-backward-1000", _chain_job),
        ("preempt-2000", lambda: lambda: acting.preempt_and_resume(2_000)),
        ("mission-appendix-a-gather", lambda: _mission_job(gather, "gather")),
        ("mission-field-1000", lambda: _mission_job(missions.field(1_000), "gather")),
    ]
    out.mkdir(parents=True, exist_ok=True)
    for name, make in jobs:
        job = make()
        if name.startswith("count"):
            prof = job()  # profiled inside its deep-stack thread
            assert isinstance(prof, cProfile.Profile)
        else:
            prof = _profiled(job)
        path = out / f"{name}.prof"
        prof.dump_stats(path)
        stats = pstats.Stats(str(path))
        by: dict[str, float] = {}
        for (file, _, _), (_, _, tt, _, _) in stats.stats.items():  # type: ignore[attr-defined]
            by[_area(file)] = by.get(_area(file), 0.0) + tt
        total = sum(by.values()) or 1.0
        _say(f"\nprofile {name} ({path}; {total:.3f} s under the profiler), time by module:")
        for area, t in sorted(by.items(), key=lambda kv: -kv[1])[:8]:
            _say(f"   {area:<36} {t:>7.3f} s {100 * t / total:>5.1f} %")
        _say(f"   the {top} functions with the most time of their own:")
        stats.sort_stats("tottime").print_stats(top)


# --------------------------------------------------------------------------- main


def _calibrate() -> float:
    """CPU seconds of a fixed loop of plain Python: how fast the machine runs at this moment."""
    t0 = time.process_time()
    n = 0
    for i in range(500_000):
        n += i & 7
    return time.process_time() - t0


def _machine(res: Results, loops: list[float]) -> None:
    """Say how the machine's speed varied over the run (the fixed loop between sections)."""
    low, high = min(loops), max(loops)
    res.figures["calibration"] = {"loop_cpu": loops, "spread": high / low}
    verdict = ("steady" if high / low < 1.2 else "it varied: ratios hold (measured side by "
               "side), absolute times of the slower sections do not compare across runs")
    _say(f"machine: a fixed loop took {low * 1e3:.1f}-{high * 1e3:.1f} ms between the sections "
         f"(x{high / low:.2f}; {verdict})")


def run(sizes: Sizes = Sizes(), full: bool = False, out: Path = OUT) -> Results:
    """Measure everything, print the tables and the summary, write the plot and figures.

    The plot and the figures go to ``out`` (``benchmarks.png``, ``benchmarks.json``).
    """
    res = Results()
    t0 = time.perf_counter()
    versions = {d: peers.version(d) for d in (*peers.PEERS, "matplotlib")}
    _say(
        "Side by side with the peers (CPU seconds; "
        + ", ".join(f"{d} {v or 'not installed'}" for d, v in versions.items())
        + f"; Python {sys.version.split()[0]})"
    )
    loops = []
    for section in (preemption, lambda r, s: counting(r, s, full), chain, facts, whole_agent,
                    latency.section, startup.section):
        # Each section as if in a fresh process: what earlier ones left (interned terms are
        # never freed) is collected or frozen, so that the cyclic collector does not scan it.
        _fresh()
        loops.append(_calibrate())
        try:
            section(res, sizes)
        finally:
            gc.unfreeze()
        _say()
    loops.append(_calibrate())
    _machine(res, loops)
    summary(res)
    png = plot(res, out / "benchmarks.png")
    out.mkdir(parents=True, exist_ok=True)
    data = {
        "versions": versions, "series": res.series, "figures": res.figures,
        "ratios": [asdict(r) for r in res.ratios], "missing": res.missing, "notes": res.notes,
    }
    (out / "benchmarks.json").write_text(json.dumps(data, indent=1, default=str), encoding="utf-8")
    _say(f"\nplot: {png if png else '(none)'}; figures: {out / 'benchmarks.json'}; "
         f"{time.perf_counter() - t0:.0f} s wall")
    return res


def main(argv: list[str] | None = None) -> int:
    """The ``python -m bench.report`` command: measure, print, plot; the exit status."""
    ap = argparse.ArgumentParser(
        prog="python -m bench.report", description=__doc__.split("\n\n")[0]
    )
    ap.add_argument("--quick", action="store_true", help="tiny sizes (a smoke run)")
    ap.add_argument(
        "--full", action="store_true", help="measure our count to 100,000 instead of extrapolating"
    )
    ap.add_argument(
        "--profile", action="store_true", help="cProfile where we are behind (after the run)"
    )
    ap.add_argument("--out", type=Path, default=OUT, help="directory for the plot and the figures")
    args = ap.parse_args([] if argv is None else argv)
    run(QUICK if args.quick else Sizes(), full=args.full, out=args.out)
    if args.profile:
        profile(args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
