"""Running one world.

The scenario as ``uxo run`` reads it, some knowledge, and what the run gives (its result
record).

:func:`run_job` is what every back end calls, in whatever process: it draws the world
(:func:`uxo.sweep.worlds.generate_world`, which reads its TOML back with
:func:`uxo.scenario.parse_scenario` as ``uxo run FILE`` does), builds
:class:`uxo.mission.Mission` exactly as ``uxo run FILE --fast [--kb K]...`` does, runs the
scenario's commands, and reads its event log into a flat record. A job is only the spec,
the seed, the world's number and the knowledge: the drawing is done where the run is, so
that the sweep's own process, which hands the jobs out, does not become the bottleneck of
its workers. Everything in the record but ``cpu`` (the run's, the drawing's not in it)
follows from the job alone: the same job gives the same record on any back end.

:func:`warm` loads, once in a process, what every run needs (the modules, the lexicon and
its English parser, the agent's knowledge as read): :mod:`uxo.sweep.preload` calls it in the
process the local workers are forked from, so that each worker starts with it loaded.

The verdict of a run:

- ``ok``: every task finished (``done``), no UXO left in a field or held, the battery never
  flat;
- ``expected``: the run was aborted after the motors needed service (a ``motor-fault``
  percept), which is what the knowledge says to do (``docs/beyond.md``);
- ``fail``: anything else, with the reason (``reason``);
- ``error``: the run raised (an internal error of the agent: ``reason`` says what).
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import time
import traceback
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from uxo.sweep.spec import SweepSpec

__all__ = ["Arm", "Job", "run_batch", "run_job", "verdict", "warm"]


@dataclass(frozen=True, slots=True)
class Arm:
    """The knowledge a world is run with.

    The agent's own and ``kb`` files (``--kb``), each with the SHA-256 of its text, so that
    a worker can tell it has the same file.
    """

    label: str
    kb: tuple[tuple[str, str], ...] = ()
    cwd: str = ""
    """The directory the sweep began in, against which a relative ``kb`` path is read."""

    def as_dict(self) -> dict[str, Any]:
        """The arm as plain data (for ``sweep.json``)."""
        return {"label": self.label, "kb": [{"path": p, "sha256": h} for p, h in self.kb]}


@dataclass(frozen=True, slots=True)
class Job:
    """One run: world ``world`` of the sweep of ``seed`` over ``spec``, with ``arm``'s knowledge.

    The world's description (its ``meta``) is copied into the result.
    """

    world: int
    spec: SweepSpec
    seed: int
    arm: Arm
    keep_log: bool = True

    @property
    def key(self) -> str:
        """What identifies the run in the results file: ``"WORLD:ARM"``."""
        return f"{self.world}:{self.arm.label}"


def sha256_file(path: str) -> str:
    """The SHA-256 of a file's bytes."""
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def _kb_files(arm: Arm) -> list[Path]:
    if arm.cwd and any(not os.path.isabs(p) for p, _ in arm.kb) and os.getcwd() != arm.cwd \
            and os.path.isdir(arm.cwd):
        os.chdir(arm.cwd)  # a worker started elsewhere (Ray's) reads the paths as given
    out: list[Path] = []
    for path, digest in arm.kb:
        try:
            same = sha256_file(path) == digest
        except OSError:
            same = False
        if not same:
            raise FileNotFoundError(
                f"the --kb file {path} is not here, or not the same as where the sweep began "
                f"(cwd {os.getcwd()}): every worker must read the same file at the same path")
        out.append(Path(path))
    return out


def verdict(end: dict[str, Any], percepts: set[str]) -> tuple[str, str]:
    """``(verdict, reason)`` of a run from its ``end`` record and the percepts it had."""
    status = end.get("status")
    uxo = end.get("uxo", {})
    if end.get("battery_dead"):
        return "fail", "the battery went flat"
    if status == "aborted":
        if "motor-fault" in percepts:
            return "expected", "aborted: the motors need service"
        return "fail", "aborted with no motor fault"
    if status == "incomplete":
        if end.get("reason") == "time limit":
            return "fail", "cut short at the time limit"
        return "fail", "incomplete: a task failed or never ended"
    if uxo.get("held"):
        return "fail", "done, but still holding a UXO"
    if uxo.get("in_field"):
        return "fail", f"done, but {uxo['in_field']} UXO left in the field"
    return "ok", ""


def run_job(job: Job) -> dict[str, Any]:
    """Run ``job``.

    Its result record (see the module's docstring). The event log's text is in ``log`` when
    the verdict is ``fail`` and ``job.keep_log``.
    """
    from uxo.mission import Mission
    from uxo.sweep.worlds import generate_world

    world = generate_world(job.spec, job.seed, job.world)  # a SpecError is the sweep's
    t0 = time.process_time()
    record: dict[str, Any] = {"key": job.key, **world.meta, "arm": job.arm.label}
    buf = io.StringIO()
    try:
        mission = Mission(world.scenario, events=buf, kb_files=_kb_files(job.arm),
                          line=lambda kind, text: None)
        mission.run(None)
    except Exception as exc:  # an internal error of the agent: a result, not the sweep's end
        where = traceback.extract_tb(exc.__traceback__)[-1:]
        at = f" at {Path(where[0].filename).name}:{where[0].lineno}" if where else ""
        record.update(verdict="error", reason=f"{type(exc).__name__}: {exc}{at}",
                      status="error", cpu=round(time.process_time() - t0, 4))
        return record
    cpu = time.process_time() - t0
    text = buf.getvalue()
    record.update(_measures(text))
    record["cpu"] = round(cpu, 4)
    if record["verdict"] == "fail" and job.keep_log:
        record["log"] = text
    return record


def _measures(text: str) -> dict[str, Any]:
    """What a run's event log says.

    The ``end`` record's keys, counts of its records, the verdict, the log's SHA-256.
    """
    types: Counter[str] = Counter()
    phases: Counter[str] = Counter()
    percepts: set[str] = set()
    warnings: list[str] = []
    end: dict[str, Any] = {}
    acts = 0
    for line in text.splitlines():
        r = json.loads(line)
        kind = r["type"]
        types[kind] += 1
        if kind == "act":
            phases[r["phase"]] += 1
            if r["phase"] == "start" and "modality" in r:
                acts += 1
        elif kind == "percept":
            percepts.add(r["percept"])
        elif kind == "warning":
            warnings.append(r["message"])
        elif kind == "end":
            end = r
    v, reason = verdict(end, percepts)
    uxo = end.get("uxo", {})
    return {
        "verdict": v,
        "reason": reason,
        "status": end.get("status"),
        "uxo_total": uxo.get("total", 0),
        "uxo_in_dropoff": uxo.get("in_dropoff", 0),
        "uxo_destroyed": uxo.get("destroyed", 0),
        "uxo_in_field": uxo.get("in_field", 0),
        "uxo_held": uxo.get("held", 0),
        "battery_min": end.get("battery_min"),
        "battery_dead": bool(end.get("battery_dead")),
        "sim_time": end.get("t"),
        "acts": acts,
        "decisions": types["decision"],
        "stops": phases["stop"],
        "act_fails": phases["fail"],
        "warnings": len(warnings),
        "first_warning": warnings[0][:200] if warnings else "",
        "percepts": sorted(percepts),
        "log_lines": len(text.splitlines()),
        "log_sha256": hashlib.sha256(text.encode("utf-8")).hexdigest(),
    }


def run_batch(jobs: list[Job]) -> list[dict[str, Any]]:
    """:func:`run_job` of each job, in order (a Ray task runs a batch)."""
    return [run_job(j) for j in jobs]


_warmed = False


def warm() -> None:
    """Load in this process what every run needs, once.

    It runs world 0 of the default spec, which imports the modules and builds the lexicon, its
    English parser and the agent's knowledge as read, all of which later runs reuse (each run has
    its own agent, world and clock: a run after it gives the same record as a run in a fresh
    process). It never raises: what it could not load, a run loads as it would have.
    """
    global _warmed
    if _warmed:
        return
    _warmed = True
    from uxo.sweep.spec import default_spec

    try:
        run_job(Job(0, default_spec(), 1, Arm("warm-up"), keep_log=False))
    except Exception:  # warming up is only ever a saving: a run loads what is missing
        pass
