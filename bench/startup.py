"""Start-up: what a whole process costs before it reasons, and the English parser.

``python -m bench startup``, or ``python bench/startup.py [--runs N]``. Measured side by side:

- **whole process**: CPU (user + system) and peak memory (max RSS) of ``uxo demo gather
  --fast``, each run next to a process that only imports simpy, lark and rich (the floor
  any such program pays); medians of ``--runs`` pairs, with the user's cache of compiled
  grammars as it is (warm), and once more with an empty one (the first run after an install
  or a grammar change), and on a map never seen (the demo's scenario, its zones renamed for
  each run); and where the demo's time goes, step by step (:data:`PHASES`);
- **one new sentence**: ``understand`` of sentences the parser has not seen, once each, with
  the demo's map (its parser built beforehand);
- **a second map**: building the parser of another map in the same process, with an empty
  cache (a map never seen) and with the first run's cache (a map seen before).

Every process runs with the bytecode of our packages compiled beforehand, as an installed
package has it (:func:`compiled_once`), whatever ``PYTHONDONTWRITEBYTECODE`` says.

Goals (issue 17): the process under 3x the floor and under 50 MiB, a sentence under 1 ms,
one parser per process.
"""

from __future__ import annotations

import contextlib
import gc
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from typing import Any

__all__ = ["PHASES", "compiled_once", "main", "measure", "phases", "process", "section"]

FLOOR = [sys.executable, "-c", "import simpy, lark, rich"]
DEMO = [sys.executable, "-m", "uxo", "demo", "gather", "--fast"]

SENTENCES = [
    "Go to Z3 now.", "Where are you going?", "Could you please clear the field for me?",
    "Why are you going to Z4?", "Is the battery low?", "Recharging the battery has higher "
    "priority than searching.", "Tell me what you are doing.", "Go to the parking zone and "
    "then search.", "Are you in Z2?", "How is the battery?", "Stop.", "Go to Z9.",
    "If the battery is low then recharging the battery has priority over searching.",
    "What is your goal?", "Pick up the UXO, please.",
]


# Linux carries a process's peak RSS over fork and exec: a child of this process (which has
# grown large by the time the report runs this) would report at least this process's peak.
# So the command is forked from a small launcher, which reports its child's figures.
_LAUNCH = """import os, sys
pid = os.fork()
if pid == 0:
    null = os.open(os.devnull, os.O_WRONLY)
    os.dup2(null, 1)
    os.dup2(null, 2)
    os.execv(sys.argv[1], sys.argv[1:])
_, status, usage = os.wait4(pid, 0)
print(usage.ru_utime + usage.ru_stime, usage.ru_maxrss)
sys.exit(os.waitstatus_to_exitcode(status))
"""


def process(cmd: list[str], env: dict[str, str] | None = None) -> dict[str, float]:
    """Run ``cmd`` to its end: its CPU seconds (user + system) and peak RSS in MiB."""
    done = subprocess.run([sys.executable, "-c", _LAUNCH, *cmd], capture_output=True,
                          text=True, env=env, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited with {done.returncode}")
    cpu, rss = done.stdout.split()
    return {"cpu": float(cpu), "rss": int(rss) / 1024}


def compiled_once() -> list[str]:
    """Compile our packages' bytecode once, as installing them does; the folders compiled.

    The processes timed here inherit this one's environment, where
    ``PYTHONDONTWRITEBYTECODE`` may be set (as in the project's test environment): none of
    them then writes the bytecode of ``src/``, and each would compile every module of it
    again, a quarter of a second or more that no installed package pays. Bytecode written
    here is read by them all (the variable stops writing it, not reading it).
    """
    import compileall
    from pathlib import Path

    import sneps
    import uxo

    folders = [str(Path(m.__file__).resolve().parent) for m in (sneps, uxo)
               if m.__file__ is not None]
    for folder in folders:
        compileall.compile_dir(folder, quiet=1)
    return folders


def _demo_map() -> tuple[tuple[tuple[str, str], ...], tuple[str, ...]]:
    from uxo.world import builtin_scenario

    sc = builtin_scenario("appendix-a-gather")
    return (tuple(sorted({z.role: z.name for z in reversed(sc.zones)}.items())),
            tuple(z.name for z in sc.zones))


@contextlib.contextmanager
def _cache_at(directory: str) -> Iterator[None]:
    """The user's cache directory (``XDG_CACHE_HOME``) is ``directory`` while in the block."""
    saved = os.environ.get("XDG_CACHE_HOME")
    os.environ["XDG_CACHE_HOME"] = directory
    try:
        yield
    finally:
        if saved is None:
            del os.environ["XDG_CACHE_HOME"]
        else:
            os.environ["XDG_CACHE_HOME"] = saved


def _english(cold_cache: str) -> dict[str, Any]:
    """The first parse of new sentences, and the parser of a second map (cold and warm)."""
    from sneps.english import understand
    from uxo.mission import _lexicon_for

    roles, names = _demo_map()
    lex = _lexicon_for(roles, names)
    understand("Clear the field.", lex)  # the demo's parser, built
    # What the process holds is frozen, as a command's set-up is (sneps.collector.release):
    # in the report's process, the terms of every earlier benchmark would otherwise be
    # scanned by the collections a sentence sets off (0.97 ms a sentence there, 0.59 alone).
    gc.collect()
    gc.freeze()
    times = []
    try:
        for s in SENTENCES:
            t0 = time.process_time()
            understand(s, lex)
            times.append(time.process_time() - t0)
    finally:
        gc.unfreeze()
    other = tuple(n.replace("Z", "Y") for n in names)
    other_roles = tuple((r, n.replace("Z", "Y")) for r, n in roles)
    with _cache_at(cold_cache):  # a map never seen: nothing in the cache
        t0 = time.process_time()
        understand("Clear the field.", _lexicon_for(other_roles, other))
        cold = time.process_time() - t0
    from sneps.english import grammar
    from uxo.mission import load_lexicon

    grammar._LARKS.clear()  # the same map in a new process: its compiled grammar cached
    with _cache_at(cold_cache):
        t0 = time.process_time()
        understand("Clear the field.", load_lexicon().with_names(dict(other_roles), other))
        warm = time.process_time() - t0
    return {"sentence_median": statistics.median(times), "sentence_max": max(times),
            "sentences": len(times), "second_map_new": cold, "second_map_seen": warm}


# Where a whole process's time goes: the demo's steps, one after the other, in a process of
# its own (the collector held off as the command's entry point holds it), CPU seconds each.
_PHASES = """import gc, io, json, sys, time
T = time.process_time
t = [T()]
gc.disable()
import simpy, lark, rich
t.append(T())
from uxo.cli import main
from sneps.collector import hold
gc.freeze()
t.append(T())
from sneps.snepslog import parse
parse("a.")
t.append(T())
from sneps.knowledge import parsed
from uxo.mission import agent_knowledge
parsed(agent_knowledge(), "agent.snepslog")
t.append(T())
from uxo.world import builtin_scenario
sc = builtin_scenario("appendix-a-gather")
t.append(T())
sc.warnings()
t.append(T())
out, sys.stdout = sys.stdout, io.StringIO()
hold()
main(["demo", "gather", "--fast"])
sys.stdout = out
t.append(T())
print(json.dumps([b - a for a, b in zip(t, t[1:])]))
"""
PHASES = ("imports of simpy, lark, rich", "imports of our own", "SNePSLOG: the parser made",
          "SNePSLOG: agent.snepslog parsed", "the scenario read and checked",
          "English: its parser, the command understood (warnings)",
          "the rest: the command's set-up and the run")


def phases(runs: int = 5, env: dict[str, str] | None = None) -> dict[str, float]:
    """The medians of the demo's steps, CPU seconds each (:data:`PHASES`), and its total."""
    compiled_once()
    rows: list[list[float]] = []
    totals: list[float] = []
    for _ in range(max(1, runs)):
        done = subprocess.run([sys.executable, "-c", _PHASES], capture_output=True, text=True,
                              env=env, check=True)
        rows.append(json.loads(done.stdout.splitlines()[-1]))
        totals.append(process([sys.executable, "-c", _PHASES], env=env)["cpu"])
    out = {name: statistics.median(r[i] for r in rows) for i, name in enumerate(PHASES)}
    out["whole process"] = statistics.median(totals)
    return out


def _new_map(folder: str, n: int) -> str:
    """The demo's scenario with zone names no run has seen (a new map): its file."""
    from uxo.world import builtin_scenario_path

    text = builtin_scenario_path("appendix-a-gather").read_text(encoding="utf-8")
    renamed = re.sub(r"\bZ(\d+)\b", lambda m: f"M{os.getpid()}n{n}z{m[1]}", text)
    path = os.path.join(folder, f"new-map-{n}.toml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(renamed)
    return path


def measure(runs: int = 5, quick: bool = False) -> dict[str, Any]:
    """Everything this module measures, as a dict of figures (seconds, MiB).

    ``quick``: one pair, no warm-up and no run with an empty cache (the smoke test).
    """
    compiled_once()  # as installed: the bytecode there, not compiled in every process
    if not quick:
        process(DEMO)  # the user's cache warmed, as after any earlier run
    floor, demo, new_map = [], [], []
    with tempfile.TemporaryDirectory() as maps:
        for i in range(max(1, runs)):
            floor.append(process(FLOOR))
            demo.append(process(DEMO))
            if not quick:  # a map never seen, the user's cache warm for the rest
                new_map.append(process([sys.executable, "-m", "uxo", "run", _new_map(maps, i),
                                        "--fast"]))
    cold = demo[0]
    steps: dict[str, float] = {}
    if not quick:
        with tempfile.TemporaryDirectory() as empty:
            cold = process(DEMO, env={**os.environ, "XDG_CACHE_HOME": empty})
        steps = phases(runs)
    with tempfile.TemporaryDirectory() as empty:
        english = _english(empty)
    med = {k: {m: statistics.median(r[m] for r in rows) for m in ("cpu", "rss")}
           for k, rows in (("floor", floor), ("demo", demo))}
    return {"floor": med["floor"], "demo": med["demo"], "demo_cold_cache": cold,
            "demo_new_map": {m: statistics.median(r[m] for r in new_map) for m in ("cpu", "rss")}
            if new_map else cold, "phases": steps, "runs": len(demo), **english}


def _print(f: dict[str, Any]) -> None:
    fl, de, co = f["floor"], f["demo"], f["demo_cold_cache"]
    print(f"start-up: uxo demo gather --fast, whole process, against importing simpy, lark, rich "
          f"(medians of {f['runs']} pairs)")
    print(f"   {'process':<34} {'CPU s':>7} {'max RSS':>9} {'x floor':>8}")
    print(f"   {'floor: import simpy, lark, rich':<34} {fl['cpu']:>7.3f} {fl['rss']:>6.1f} MiB "
          f"{1:>8.2f}")
    print(f"   {'uxo demo gather --fast':<34} {de['cpu']:>7.3f} {de['rss']:>6.1f} MiB "
          f"{de['cpu'] / fl['cpu']:>8.2f}   (goal <= 3x, <= 50 MiB)")
    print(f"   {'  the same, empty grammar cache':<34} {co['cpu']:>7.3f} {co['rss']:>6.1f} MiB "
          f"{co['cpu'] / fl['cpu']:>8.2f}")
    nm = f["demo_new_map"]
    print(f"   {'  the same on a map never seen':<34} {nm['cpu']:>7.3f} {nm['rss']:>6.1f} MiB "
          f"{nm['cpu'] / fl['cpu']:>8.2f}")
    if f["phases"]:
        print("   where the demo's time goes (CPU s, medians; the process's steps in order):")
        for name, cpu in f["phases"].items():
            print(f"     {name:<56} {cpu:>7.3f}")
    print(f"   English, a new sentence: median {f['sentence_median'] * 1e3:.2f} ms, max "
          f"{f['sentence_max'] * 1e3:.2f} ms over {f['sentences']} (goal < 1 ms)")
    print(f"   English, the parser of a second map: {f['second_map_new']:.3f} s new, "
          f"{f['second_map_seen']:.3f} s seen before (goal: one parser per process)")


def section(res: Any, sizes: Any) -> None:
    """The start-up rows of the side-by-side table (``bench.report``)."""
    from bench.report import Ratio

    f = measure(3, quick=False) if sizes.repeat > 1 else measure(1, quick=True)
    _print(f)
    res.figures["startup"] = f
    fl, de = f["floor"], f["demo"]
    res.ratios += [
        Ratio("start-up", "uxo demo gather --fast, whole process CPU", "s", de["cpu"], fl["cpu"],
              "import simpy+lark+rich", fl["cpu"] / de["cpu"], "<= 3x behind",
              "goal: within 3x"),
        Ratio("start-up", "the same, peak memory (max RSS)", "MiB", de["rss"], 50.0,
              "the goal, 50 MiB", 50.0 / de["rss"], ">= 1"),
        Ratio("English", "one new sentence, median", "s", f["sentence_median"], 1e-3,
              "the goal, 1 ms", 1e-3 / f["sentence_median"], ">= 1"),
    ]


def main(argv: list[str] | None = None) -> int:
    """Measure and print; the exit status."""
    args = sys.argv[1:] if argv is None else argv
    runs = int(args[args.index("--runs") + 1]) if "--runs" in args else 5
    _print(measure(runs))
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parent.parent))
    raise SystemExit(main())
