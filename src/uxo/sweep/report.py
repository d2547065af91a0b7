"""What a sweep tells: the summary tables, the A/B comparison, the plot and the reproducers.

A run succeeds when its verdict is ``ok`` or ``expected`` (:mod:`uxo.sweep.runner`). The
summary gives, for each arm (each ``--kb``), the success rate with its 95 % Wilson interval
over all worlds and by group: by fault kind (a world with two kinds counts in both; ``none``
for a world without faults), by number of objects, by field size, by mission (its
commands), by layout, and by whether the scenario's own checks warned of
the world (:func:`uxo.scenario.warnings`: a failure they did not foresee is the agent's).
With two arms it adds, for each group, the paired difference and the exact McNemar
p-value (:mod:`uxo.sweep.stats`).

A run is *surprising* when it succeeded but logged a warning, or took more than
:data:`SLOW_FACTOR` times the median simulated time of the successful runs of its mission
with about as many objects (the same group of the summary, among 10 runs or more); with
two arms, every world where the arms' successes differ is surprising
too. Every failing run (``fail``, ``error``) and every surprising one gets a reproducer: its
world as a scenario TOML, with the command that replays it and the SHA-256 its event log
must have, under ``DIR/reproducers/{fail,surprising,ab}/``.
"""

from __future__ import annotations

import json
import statistics
from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from uxo.sweep.stats import mcnemar, paired_difference, wilson

__all__ = ["SLOW_FACTOR", "plot", "print_summary", "summarize", "surprising",
           "write_reproducers", "write_summary"]

SLOW_FACTOR = 4.0

_OBJECT_BINS = ((0, 2), (3, 5), (6, 10), (11, 20), (21, 50), (51, 10**9))
_SIZE_BINS = ((0, 199.999), (200, 299.999), (300, 499.999), (500, 10**12))


def succeeded(r: dict[str, Any]) -> bool:
    """Whether a run did what it should (verdict ``ok`` or ``expected``)."""
    return r.get("verdict") in ("ok", "expected")


def _bin(value: float, bins: Sequence[tuple[float, float]], unit: str = "") -> str:
    for lo, hi in bins:
        if lo <= value <= hi:
            return f"{lo:g}+{unit}" if hi >= 10**9 else f"{lo:g}-{round(hi):g}{unit}"
    return "?"


GROUPS: dict[str, Callable[[dict[str, Any]], list[str]]] = {
    "fault kind": lambda r: list(r.get("fault_kinds") or ["none"]),
    "objects": lambda r: [_bin(r["objects"], _OBJECT_BINS)],
    "field size": lambda r: [_bin(r["size"], _SIZE_BINS, " m")],
    "mission": lambda r: [str(r["mission"])],
    "scenario warnings": lambda r: ["warned" if r.get("scenario_warnings") else "none"],
    "layout": lambda r: [str(r["layout"])],
}
"""How the summary groups the runs: the name of the grouping, and a run's groups in it."""


def _rate(runs: list[dict[str, Any]]) -> dict[str, Any]:
    n = len(runs)
    ok = sum(1 for r in runs if succeeded(r))
    lo, hi = wilson(ok, n)
    counts = {v: sum(1 for r in runs if r.get("verdict") == v)
              for v in ("ok", "expected", "fail", "error")}
    return {"runs": n, "succeeded": ok, "rate": ok / n if n else 0.0, "low": lo, "high": hi,
            **counts}


def _ab(a: dict[int, dict[str, Any]], b: dict[int, dict[str, Any]],
        worlds: Iterable[int]) -> dict[str, Any]:
    both = [w for w in worlds if w in a and w in b]
    only_a = sum(1 for w in both if succeeded(a[w]) and not succeeded(b[w]))
    only_b = sum(1 for w in both if succeeded(b[w]) and not succeeded(a[w]))
    d, lo, hi = paired_difference(only_a, only_b, len(both))
    return {"worlds": len(both), "only_a": only_a, "only_b": only_b, "difference": d,
            "low": lo, "high": hi, "p": mcnemar(only_a, only_b)}


def summarize(records: Iterable[dict[str, Any]], arms: Sequence[str]) -> dict[str, Any]:
    """The summary of the records.

    Per arm, the overall rate and each group's (see the module's docstring); with two arms,
    ``ab``, the comparison of the second with the first.
    """
    by_arm: dict[str, dict[int, dict[str, Any]]] = {a: {} for a in arms}
    for r in records:
        if r["arm"] in by_arm:
            by_arm[r["arm"]][int(r["world"])] = r
    out: dict[str, Any] = {"arms": list(arms), "overall": {}, "groups": {}}
    for arm, runs in by_arm.items():
        rows = sorted(runs.values(), key=lambda r: r["world"])
        out["overall"][arm] = _rate(rows)
        out["overall"][arm]["reasons"] = _reasons(rows)
        for name, key in GROUPS.items():
            members: dict[str, list[dict[str, Any]]] = defaultdict(list)
            for r in rows:
                for g in key(r):
                    members[g].append(r)
            out["groups"].setdefault(name, {})[arm] = {
                g: _rate(members[g]) for g in sorted(members, key=_group_order)}
    if len(arms) == 2:
        a, b = (by_arm[x] for x in arms)
        ab: dict[str, Any] = {"overall": _ab(a, b, sorted(a))}
        for name, key in GROUPS.items():
            members_w: dict[str, list[int]] = defaultdict(list)
            for w, r in sorted(a.items()):
                for g in key(r):
                    members_w[g].append(w)
            ab[name] = {g: _ab(a, b, members_w[g]) for g in sorted(members_w, key=_group_order)}
        out["ab"] = ab
    return out


def _group_order(g: str) -> tuple[float, str]:
    head = g.split("-")[0].rstrip("+ m")
    try:
        return float(head), g
    except ValueError:
        return (-1.0 if g == "none" else 1e18), g


def _reasons(rows: list[dict[str, Any]]) -> dict[str, int]:
    out: dict[str, int] = defaultdict(int)
    for r in rows:
        if not succeeded(r):
            out[str(r.get("reason") or r.get("verdict"))] += 1
    return dict(sorted(out.items(), key=lambda kv: (-kv[1], kv[0])))


def _pct(x: float) -> str:
    return f"{100 * x:.1f}%"


def _ci(row: dict[str, Any]) -> str:
    return f"{_pct(row['rate'])} [{_pct(row['low'])}, {_pct(row['high'])}]"


def _tables(summary: dict[str, Any]) -> list[tuple[str, list[str], list[list[str]]]]:
    """The summary as tables: ``(title, header, rows)``."""
    arms = summary["arms"]
    tables: list[tuple[str, list[str], list[list[str]]]] = []
    head = ["knowledge", "runs", "ok", "expected", "fail", "error", "success [95% CI]"]
    rows = [[a, *(str(summary["overall"][a][k]) for k in ("runs", "ok", "expected", "fail",
                                                          "error")), _ci(summary["overall"][a])]
            for a in arms]
    tables.append(("Success rate", head, rows))
    for name, per_arm in summary["groups"].items():
        groups = list(dict.fromkeys(g for a in arms for g in per_arm[a]))
        head = [name]
        for a in arms:
            head += [f"runs ({a})" if len(arms) > 1 else "runs",
                     f"success ({a})" if len(arms) > 1 else "success [95% CI]"]
        if "ab" in summary:
            head += ["B-A", "p (McNemar)"]
        rows = []
        for g in groups:
            row = [g]
            for a in arms:
                cell = per_arm[a].get(g)
                row += ["0", "-"] if cell is None else [str(cell["runs"]), _ci(cell)]
            if "ab" in summary:
                c = summary["ab"][name].get(g)
                row += ["-", "-"] if c is None else [f"{100 * c['difference']:+.1f}%",
                                                      f"{c['p']:.3g}"]
            rows.append(row)
        tables.append((f"By {name}", head, rows))
    if "ab" in summary:
        c = summary["ab"]["overall"]
        a, b = arms
        tables.append((f"A/B: {b} (B) against {a} (A), on the same worlds",
                       ["worlds", f"only {a}", f"only {b}", "B-A [95% CI]", "p (McNemar)"],
                       [[str(c["worlds"]), str(c["only_a"]), str(c["only_b"]),
                         f"{100 * c['difference']:+.1f}% [{100 * c['low']:+.1f}%, "
                         f"{100 * c['high']:+.1f}%]", f"{c['p']:.3g}"]]))
    reasons = [[a, reason, str(n)] for a in arms
               for reason, n in summary["overall"][a]["reasons"].items()]
    if reasons:
        tables.append(("Why runs failed", ["knowledge", "reason", "runs"], reasons))
    return tables


def print_summary(summary: dict[str, Any], console: Any) -> None:
    """Print the summary's tables on a :class:`rich.console.Console`."""
    from rich.table import Table

    for title, head, rows in _tables(summary):
        t = Table(title=title, title_justify="left")
        for i, h in enumerate(head):
            t.add_column(h, justify="left" if i == 0 else "right")
        for row in rows:
            t.add_row(*row)
        console.print(t)


def write_summary(summary: dict[str, Any], out: Path) -> None:
    """``summary.json`` (every figure) and ``summary.md`` (the tables) in ``out``."""
    (out / "summary.json").write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n",
                                      encoding="utf-8")
    md: list[str] = []
    for title, head, rows in _tables(summary):
        md += [f"## {title}", "", "| " + " | ".join(head) + " |",
               "|" + "---|" * len(head)]
        md += ["| " + " | ".join(row) + " |" for row in rows]
        md.append("")
    (out / "summary.md").write_text("\n".join(md), encoding="utf-8")


def plot(summary: dict[str, Any], path: Path) -> bool:
    """Plot the success rates to ``path`` (PNG).

    The success rate, with its interval, by number of objects and by fault kind, for each
    arm; ``False`` when matplotlib is not installed.
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return False
    arms = summary["arms"]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    for ax, name in zip(axes, ("objects", "fault kind"), strict=True):
        per_arm = summary["groups"][name]
        groups = list(dict.fromkeys(g for a in arms for g in per_arm[a]))
        width = 0.8 / max(len(arms), 1)
        for i, a in enumerate(arms):
            xs: list[float] = []
            ys: list[float] = []
            err: list[list[float]] = [[], []]
            for j, g in enumerate(groups):
                c = per_arm[a].get(g)
                if c is None:
                    continue
                xs.append(j + (i - (len(arms) - 1) / 2) * width)
                ys.append(100 * c["rate"])
                err[0].append(max(0.0, 100 * (c["rate"] - c["low"])))
                err[1].append(max(0.0, 100 * (c["high"] - c["rate"])))
            ax.bar(xs, ys, width=width, yerr=err, capsize=3, label=a)
        ax.set_xticks(range(len(groups)), groups, rotation=30, ha="right")
        ax.set_ylim(0, 105)
        ax.set_ylabel("success (%), 95% CI")
        ax.set_title(f"by {name}")
        if len(arms) > 1:
            ax.legend()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return True


def surprising(records: Iterable[dict[str, Any]], arms: Sequence[str]) -> dict[str, str]:
    """The surprising runs (see the module's docstring): key -> why."""
    rows = list(records)
    out: dict[str, str] = {}

    def peers(r: dict[str, Any]) -> tuple[str, str]:
        return str(r["mission"]), _bin(r["objects"], _OBJECT_BINS)

    times: dict[tuple[str, str], list[float]] = defaultdict(list)
    for r in rows:
        if r.get("verdict") == "ok" and r.get("sim_time") is not None:
            times[peers(r)].append(float(r["sim_time"]))
    median = {k: statistics.median(v) for k, v in times.items() if len(v) >= 10}
    for r in rows:
        if not succeeded(r):
            continue
        m = median.get(peers(r))
        if r.get("warnings"):
            out[r["key"]] = f"succeeded, but warned: {r.get('first_warning', '')}"
        elif r.get("verdict") == "ok" and m and r.get("sim_time") and \
                r["sim_time"] > SLOW_FACTOR * m:
            out[r["key"]] = (f"succeeded, but slowly: {r['sim_time']:.0f} s of simulated time, "
                             f"over {SLOW_FACTOR:g} times the median ({m:.0f} s) of the "
                             f"successful runs of its mission with {peers(r)[1]} objects")
    return out


def _replay(path: str, kb: Sequence[str]) -> str:
    return " ".join(["uxo run", path, "--fast", *(f"--kb {k}" for k in kb),
                     "--events LOG.jsonl"])


def write_reproducers(out: Path, records: Iterable[dict[str, Any]],
                      arms: dict[str, list[str]], toml_of: Callable[[int], str],
                      logs: dict[str, str]) -> list[Path]:
    """Write the reproducer of every failing and surprising run in ``out/reproducers/``.

    See the module's docstring. ``arms`` maps each arm to its ``--kb`` paths, ``toml_of(i)``
    gives world ``i``'s scenario text, ``logs`` the event logs kept by key (written beside
    the reproducer as ``NAME.jsonl``). Returns the files written.
    """
    rows = sorted(records, key=lambda r: (r["world"], r["arm"]))
    odd = surprising(rows, list(arms))
    by_world: dict[int, dict[str, dict[str, Any]]] = defaultdict(dict)
    for r in rows:
        by_world[int(r["world"])][r["arm"]] = r
    written: list[Path] = []
    base = out / "reproducers"
    multi = len(arms) > 1

    def one(kind: str, world: int, runs: list[dict[str, Any]], why: str) -> None:
        name = runs[0]["name"] + (f".{runs[0]['arm']}" if multi and len(runs) == 1 else "")
        path = base / kind / f"{name}.toml"
        path.parent.mkdir(parents=True, exist_ok=True)
        head = [f"uxo sweep reproducer: world {world} ({runs[0]['layout']}, "
                f"{runs[0]['objects']} objects, faults: {runs[0]['faults']})", f"why: {why}"]
        for r in runs:
            kb = arms.get(r["arm"], [])
            head += ["", f"knowledge {r['arm']}: {r['verdict']}"
                     + (f" ({r['reason']})" if r.get("reason") else ""),
                     f"  replay: {_replay(str(path), kb)}",
                     f"  the log's SHA-256: {r.get('log_sha256', '-')}",
                     f"  end: status {r.get('status')}, UXOs in the field {r.get('uxo_in_field')}"
                     f", held {r.get('uxo_held')}, battery min {r.get('battery_min')}"]
            if r["key"] in logs and len(runs) == 1:
                log = path.with_suffix(".jsonl")
                log.write_text(logs[r["key"]], encoding="utf-8")
                head.append(f"  its log: {log}")
        path.write_text("\n".join(f"# {h}".rstrip() for h in head) + "\n\n" + toml_of(world),
                        encoding="utf-8")
        written.append(path)

    for world, runs in sorted(by_world.items()):
        for arm in arms:
            run = runs.get(arm)
            if run is None:
                continue
            if not succeeded(run):
                one("fail", world, [run], f"{run['verdict']}: {run.get('reason', '')}")
            elif run["key"] in odd:
                one("surprising", world, [run], odd[run["key"]])
        if multi and len(runs) == len(arms):
            wins = {a: succeeded(runs[a]) for a in arms}
            if len(set(wins.values())) > 1:
                good = ", ".join(a for a, w in wins.items() if w)
                one("ab", world, [runs[a] for a in arms], f"the arms disagree: only {good} "
                                                            f"succeeded")
    return written
