"""The ``uxo sweep`` command.

Its usage (CONTRACT section 3)::

    uxo sweep [--worlds N] [--seed N] [--workers N | --ray ADDRESS|auto|local]
              [--spec FILE.toml] [--kb FILE]... [--out DIR] [--resume]

It draws N worlds from the spec (:mod:`uxo.sweep.spec`; the default spec without
``--spec``), runs the agent on each with each ``--kb`` file in turn (one arm each; the
agent's own knowledge alone without ``--kb``), and writes in DIR: ``results.jsonl`` (a
record a run, as each finishes), ``results.csv``, ``summary.md`` and ``summary.json``,
``sweep.png`` (with matplotlib), ``sweep.json`` (what the sweep was) and
``reproducers/``. The summary is printed too. Exit 0 when the sweep ran (whatever the
runs' outcomes), 2 for bad input, 130 when interrupted (what finished is kept, and
summarised; ``--resume`` goes on from it).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from sneps.errors import SnepsError, read_source
from uxo.sweep.backends import RayUnavailable, local_results, ray_results
from uxo.sweep.options import add_parser
from uxo.sweep.report import plot, print_summary, summarize, write_reproducers, write_summary
from uxo.sweep.results import ResultsFile, write_csv
from uxo.sweep.runner import Arm, Job, sha256_file
from uxo.sweep.spec import SpecError, SweepSpec, default_spec, load_spec
from uxo.sweep.worlds import generate_world, world_toml

__all__ = ["add_parser", "main"]

MAX_LOGS = 500  # event logs of failing runs kept beside their reproducers


def _err(text: str) -> None:
    sys.stderr.write(text.rstrip("\n") + "\n")


def _arms(kbs: list[str]) -> list[Arm]:
    """One arm a ``--kb`` file (labelled by its stem), or the agent's own knowledge."""
    if not kbs:
        return [Arm("agent")]
    arms: list[Arm] = []
    seen: set[str] = set()
    for path in kbs:
        read_source(path)  # a located error when it cannot be read
        label = Path(path).stem or "kb"
        n = 1
        while label in seen:
            n += 1
            label = f"{Path(path).stem}-{n}"
        seen.add(label)
        arms.append(Arm(label, ((str(Path(path)), sha256_file(path)),), cwd=os.getcwd()))
    return arms


def _check_knowledge(arms: list[Arm], spec: SweepSpec, seed: int) -> None:
    """Refuse knowledge the agent would refuse (as ``uxo run --kb`` does), before any run."""
    from uxo.mission import Mission

    if not any(arm.kb for arm in arms):
        return  # the agent's own: nothing to load here (the workers do)
    world = generate_world(spec, seed, 0)
    for arm in arms:
        if arm.kb:
            Mission(world.scenario, kb_files=[Path(p) for p, _ in arm.kb],
                    line=lambda kind, text: None)


def main(ns: argparse.Namespace) -> int:
    """Run ``uxo sweep`` with the parsed arguments ``ns``; the exit status."""
    try:
        spec = load_spec(ns.spec) if ns.spec else default_spec()
        seed = spec.seed if ns.seed is None else ns.seed
        worlds = ns.worlds or spec.worlds
        arms = _arms(ns.kb)
        _check_knowledge(arms, spec, seed)
    except SnepsError as err:
        _err(err.format())
        return 2
    except OSError as err:
        _err(f"uxo sweep: error: {err}")
        return 2
    out = Path(ns.out)
    results = ResultsFile(out / "results.jsonl")
    meta = json.loads(json.dumps({"version": 1, "seed": seed, "spec": spec.as_dict(),
                                  "arms": [a.as_dict() for a in arms]}))  # as sweep.json reads
    problem = _out_problem(out, meta, ns.resume)
    if problem is not None:
        _err(f"{out}: error: {problem}")
        return 2
    out.mkdir(parents=True, exist_ok=True)
    (out / "sweep.json").write_text(json.dumps(meta, indent=1, sort_keys=True) + "\n",
                                    encoding="utf-8")
    done = results.load() if ns.resume else {}
    todo = sum(1 for i in range(worlds) for a in arms if f"{i}:{a.label}" not in done)
    logs: dict[str, str] = {}
    status = _sweep(ns, spec, seed, worlds, arms, done, todo, results, logs)
    if status == 2:
        return 2
    records = [r for r in done.values() if int(r["world"]) < worlds]
    return _finish(ns, out, records, arms, spec, seed, logs, status)


def _out_problem(out: Path, meta: dict[str, Any], resume: bool) -> str | None:
    if out.exists() and not out.is_dir():
        return "is not a directory"
    old = out / "sweep.json"
    if not resume:
        if (out / "results.jsonl").exists():
            return ("holds the results of a sweep already: give --resume to go on with it, or "
                    "another --out")
        return None
    if not old.exists():
        return None
    try:
        was = json.loads(old.read_text(encoding="utf-8"))
    except (OSError, ValueError) as err:
        return f"cannot read sweep.json to resume: {err}"
    for key, what in (("seed", "seed"), ("spec", "spec"), ("arms", "knowledge (--kb)")):
        if was.get(key) != meta[key]:
            return (f"cannot resume: the results there are of another {what} (sweep.json "
                    f"says {json.dumps(was.get(key))[:200]})")
    return None


def _jobs(spec: SweepSpec, seed: int, worlds: int, arms: list[Arm],
          done: dict[str, dict[str, Any]]) -> Iterator[Job]:
    for i in range(worlds):
        keys = [f"{i}:{a.label}" for a in arms]
        if all(k in done for k in keys):
            continue
        for arm, key in zip(arms, keys, strict=True):
            if key not in done:
                yield Job(i, spec, seed, arm)  # drawn where it runs


def _sweep(ns: argparse.Namespace, spec: SweepSpec, seed: int, worlds: int, arms: list[Arm],
           done: dict[str, dict[str, Any]], todo: int, results: ResultsFile,
           logs: dict[str, str]) -> int:
    """Run what is to do, each record into ``done`` and the results file as it comes.

    0, or 130 when interrupted, 2 when the back end cannot be had.
    """
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    jobs = _jobs(spec, seed, worlds, arms, done)
    stream = (ray_results(jobs, ns.ray, ns.batch) if ns.ray else local_results(jobs, ns.workers))
    counts = {"ok": 0, "expected": 0, "fail": 0, "error": 0}
    console = Console(stderr=True)
    progress = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("{task.fields[counts]}"), TimeElapsedColumn(),
                        TimeRemainingColumn(), console=console,
                        disable=not console.is_terminal)
    status = 0
    with progress:
        task = progress.add_task("sweep", total=todo, counts="")
        try:
            for record in stream:
                log = record.pop("log", None)
                if log is not None and len(logs) < MAX_LOGS:
                    logs[record["key"]] = log
                results.append(record)
                done[record["key"]] = record
                counts[record["verdict"]] = counts.get(record["verdict"], 0) + 1
                progress.update(task, advance=1,
                                counts=" ".join(f"{k} {v}" for k, v in counts.items()))
        except KeyboardInterrupt:
            status = 130
        except RayUnavailable as err:
            _err(f"uxo sweep: error: {err}")
            return 2
        except SpecError as err:
            _err(err.format())
            status = 2
        finally:
            results.close()
    if status == 130:
        _err(f"interrupted: {sum(counts.values())} runs finished and are kept in "
             f"{results.path}; --resume goes on from there")
    elif not console.is_terminal:
        _err(f"sweep: {sum(counts.values())} runs: "
             + ", ".join(f"{k} {v}" for k, v in counts.items()))
    return status


def _finish(ns: argparse.Namespace, out: Path, records: list[dict[str, Any]], arms: list[Arm],
            spec: SweepSpec, seed: int, logs: dict[str, str], status: int) -> int:
    from rich.console import Console

    write_csv(out / "results.csv", records)
    labels = [a.label for a in arms]
    summary = summarize(records, labels)
    write_summary(summary, out)
    console = Console(highlight=False, soft_wrap=True)
    if not console.is_terminal:
        console = Console(highlight=False, soft_wrap=True, width=160)  # no wrapped cells
    print_summary(summary, console)
    drawn = False if ns.no_plot else plot(summary, out / "sweep.png")
    repro = write_reproducers(out, records, {a.label: [p for p, _ in a.kb] for a in arms},
                              lambda i: world_toml(spec, seed, i), logs)
    console.print(f"results: {out / 'results.jsonl'} and {out / 'results.csv'}; summary: "
                  f"{out / 'summary.md'}; reproducers: {len(repro)} in {out / 'reproducers'}")
    if not ns.no_plot:
        console.print(f"plot: {out / 'sweep.png'}" if drawn else
                      "plot: not drawn (matplotlib is not installed: pip install "
                      "'sneps-uxo[plot]')")
    return status
