"""The inspector's data model: what the page draws, worked out from an event log.

:func:`build_model` reads the records of any event log (CONTRACT section 3, ``docs/records.md``)
and gives one JSON-able dict, which the page (:mod:`uxo.report.page`) embeds and draws and
which the tests count against the log:

- ``lanes``: the timeline's lanes, one per modality (the four of the UXO robot first, then any
  other the log names, then ``other`` for acts of no modality, such as ``say``);
- ``bars``: ``[lane, act, t0, t1, i0, i1, how, resumed]``, one per ``start`` of an act: from
  its start (record ``i0``, time ``t0``) to the record that ended it (``i1``, ``t1``; both
  ``None`` when it was still on-going at the end of the log), ``how`` it ended (``end``,
  ``stop``, ``fail``, ``abort``, ``nogoal`` for an end without its goal, ``open``), whether
  it is a resumption (the act had been stopped before, by a higher priority);
- ``marks``: ``[kind, lane, t, i, text]``: percepts (on the perception lane), commands told
  (``input``), stops, resumptions, failures and aborts (on the act's lane), warnings;
- ``decisions``: ``[t, i, acts, top, stopped, priorities, mind]``: each p-do-all decision
  (``priorities``: the pairs of a ``--trace`` log, else ``None``; ``mind``: the ``mind``
  record after it, of an ``--inspect`` log, else ``None``);
- ``beliefs``: ``[prop, i0, i1]``: each stretch of records over which a proposition was
  believed (``i0 = -1``: from the start, as the ``scene`` record says; ``i1 = None``: to the
  end);
- ``lines``: ``[i, t, kind, text]``: the transcript (``input``, ``say`` as ``agent``,
  ``world``, ``warning``), in the paper's two voices (:func:`sneps.agent.voiced`);
- ``times``: the time of each record; ``end``: the ``end`` record, if any;
- of an ``--inspect`` log: ``scene`` (the map), ``poses``, ``objects`` (their changes),
  ``charges`` (``[i_armed, i_gone, x, y, dud, radius]``).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from sneps.agent import voiced
from sneps.errors import SnepsError

__all__ = ["LANES", "LogError", "build_model", "read_log"]

LANES = ("locomotion", "manipulation", "speech", "perception")
"""The modalities of the UXO robot, the first lanes of every timeline."""

OTHER = "other"
ENDS = ("end", "stop", "fail", "abort")


class LogError(SnepsError):
    """A line of an event log that is not a record."""


def read_log(path: str | Path) -> list[dict[str, Any]]:
    """The records of the event log at ``path``, one JSON object a line (blank lines skipped).

    A line that is not a JSON object with a numeric ``t`` and a string ``type`` is refused
    with :class:`LogError` (``FILE:LINE:COL: error: ...``); ``OSError`` if it cannot be read.
    """
    name = str(path)
    text = Path(path).read_text(encoding="utf-8")
    return parse_log(text, name)


def parse_log(text: str, name: str = "<log>") -> list[dict[str, Any]]:
    """The records of the text of an event log (see :func:`read_log`)."""
    lines = text.splitlines()
    numbered = [(n, line) for n, line in enumerate(lines, 1) if line.strip()]
    try:  # the whole log at once (the JSON parser's loop, not Python's, over the lines)
        records = json.loads("[" + ",".join(line for _, line in numbered) + "]")
    except json.JSONDecodeError:
        records = None
    if not isinstance(records, list) or len(records) != len(numbered):
        records = []
        for n, line in numbered:  # line by line, to say where the log goes wrong
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError as err:
                raise LogError(f"not a JSON record: {err.msg}", file=name, line=n,
                               column=err.colno, source_line=line) from None
    for (n, line), r in zip(numbered, records, strict=True):
        if not isinstance(r, dict):
            raise LogError("a record must be a JSON object", file=name, line=n, column=1,
                           source_line=line)
        t = r.get("t")
        if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t):
            raise LogError('a record needs "t", a finite number of seconds', file=name,
                           line=n, column=1, source_line=line)
        if not isinstance(r.get("type"), str):
            raise LogError('a record needs "type", a string', file=name, line=n, column=1,
                           source_line=line)
    return records


def _text(value: Any) -> str:
    return value if isinstance(value, str) else json.dumps(value)


def _strs(value: Any) -> list[str]:
    return [_text(v) for v in value] if isinstance(value, list) else []


def build_model(records: Iterable[dict[str, Any]], title: str = "") -> dict[str, Any]:
    """The page's model of ``records`` (see the module's documentation)."""
    recs = list(records)
    b = _Builder()
    for i, r in enumerate(recs):
        t = float(r["t"])
        b.times.append(t)
        handle = _HANDLERS.get(r["type"])
        if handle is not None:
            handle(b, i, t, r)
    return {
        "title": title,
        "n": len(recs),
        "t_end": b.times[-1] if b.times else 0.0,
        "times": b.times,
        "lanes": b.lanes,
        "bars": b.bars,
        "marks": b.marks,
        "decisions": b.decisions,
        "beliefs": b.beliefs,
        "lines": b.lines,
        "scene": b.scene,
        "poses": b.poses,
        "objects": b.objects,
        "charges": b.charges,
        "end": b.end,
    }


class _Builder:
    """The model as it is built, a record at a time: one method a kind of record."""

    def __init__(self) -> None:
        self.lanes: list[str] = list(LANES)
        self.lane_of: dict[str, int] = {m: n for n, m in enumerate(self.lanes)}
        self.times: list[float] = []
        self.bars: list[list[Any]] = []
        self.marks: list[list[Any]] = []
        self.decisions: list[list[Any]] = []
        self.beliefs: list[list[Any]] = []
        self.lines: list[list[Any]] = []
        self.poses: list[list[Any]] = []
        self.objects: list[list[Any]] = []
        self.charges: list[list[Any]] = []
        self.open_bars: dict[str, int] = {}  # act -> index in bars of its on-going bar
        self.stopped: set[str] = set()  # acts last stopped, whose next start is a resumption
        self.held: dict[str, int] = {}  # prop -> index in beliefs of its open stretch
        self.armed: dict[tuple[float, float], int] = {}
        self.scene: dict[str, Any] | None = None
        self.end: dict[str, Any] | None = None

    def lane(self, modality: Any) -> int:
        name = modality if isinstance(modality, str) and modality else OTHER
        if name not in self.lane_of:
            self.lane_of[name] = len(self.lanes)
            self.lanes.append(name)
        return self.lane_of[name]

    def act(self, i: int, t: float, r: dict[str, Any]) -> None:
        act = _text(r.get("act", "?"))
        phase = r.get("phase")
        ln = self.lane(r.get("modality"))
        if phase == "start":
            resumed = act in self.stopped
            self.stopped.discard(act)
            if act in self.open_bars:  # started again without an end: close the first
                _close(self.bars[self.open_bars.pop(act)], t, i, "open")
            self.open_bars[act] = len(self.bars)
            self.bars.append([ln, act, t, None, i, None, "open", resumed])
            if resumed:
                self.marks.append(["resume", ln, t, i, act])
        elif phase in ENDS:
            how = "nogoal" if phase == "end" and "goal" in r else phase
            n = self.open_bars.pop(act, None)
            if n is not None:
                _close(self.bars[n], t, i, how)
            if phase == "stop":
                self.stopped.add(act)
            if phase != "end":
                why = f"{act}: {r['reason']}" if isinstance(r.get("reason"), str) else act
                self.marks.append([phase, ln, t, i, why])

    def percept(self, i: int, t: float, r: dict[str, Any]) -> None:
        self.marks.append(["percept", self.lane("perception"), t, i,
                           f"{_text(r.get('percept', '?'))}: {_text(r.get('prop', ''))}"])

    def hold(self, prop: str, i: int) -> None:
        if prop not in self.held:
            self.held[prop] = len(self.beliefs)
            self.beliefs.append([prop, i, None])

    def belief(self, i: int, t: float, r: dict[str, Any]) -> None:
        prop = _text(r.get("prop", "?"))
        if r.get("op") == "assert":
            self.hold(prop, i)
        elif r.get("op") == "retract":
            n = self.held.pop(prop, None)
            if n is not None:
                self.beliefs[n][2] = i

    def decision(self, i: int, t: float, r: dict[str, Any]) -> None:
        self.decisions.append([t, i, _strs(r.get("acts")), _strs(r.get("top")),
                               _strs(r.get("stopped")),
                               _strs(r["priorities"]) if "priorities" in r else None, None])

    def mind(self, i: int, t: float, r: dict[str, Any]) -> None:
        if self.decisions and self.decisions[-1][6] is None:
            self.decisions[-1][6] = {k: v for k, v in r.items() if k not in ("t", "type")}

    def scene_of(self, i: int, t: float, r: dict[str, Any]) -> None:
        if self.scene is not None:
            return
        self.scene = scene = {k: v for k, v in r.items() if k not in ("t", "type")}
        for prop in _strs(scene.get("beliefs")):
            self.hold(prop, -1)
        rob = scene.get("robot")
        if isinstance(rob, dict) and isinstance(rob.get("at"), list):
            self.poses.append(_pose(i, t, {**rob, "holding": None}))

    def pose(self, i: int, t: float, r: dict[str, Any]) -> None:
        self.poses.append(_pose(i, t, r))

    def object(self, i: int, t: float, r: dict[str, Any]) -> None:
        at = _xy(r.get("at"))
        self.objects.append([i, r.get("id"), at[0], at[1], _text(r.get("where", "")),
                             bool(r.get("examined"))])

    def charge(self, i: int, t: float, r: dict[str, Any]) -> None:
        at = _xy(r.get("at"))
        self.armed[(at[0], at[1])] = len(self.charges)
        self.charges.append([i, None, at[0], at[1], False, None])

    def blast(self, i: int, t: float, r: dict[str, Any]) -> None:
        at = _xy(r.get("at"))
        n = self.armed.pop((at[0], at[1]), None)
        if n is None:
            n = len(self.charges)
            self.charges.append([i, None, at[0], at[1], False, None])
        self.charges[n][1] = i
        self.charges[n][4] = bool(r.get("dud"))
        self.charges[n][5] = r.get("radius")

    def line(self, i: int, t: float, r: dict[str, Any]) -> None:
        kind = r["type"]
        text = _text(r.get("message" if kind == "warning" else "text", ""))
        voice = "agent" if kind == "say" else kind
        self.lines.append([i, t, voice, voiced(voice, text)])
        if kind in ("input", "warning"):
            self.marks.append([kind, -1, t, i, text])

    def end_of(self, i: int, t: float, r: dict[str, Any]) -> None:
        self.end = {k: v for k, v in r.items() if k != "type"}


_HANDLERS: dict[str, Callable[[_Builder, int, float, dict[str, Any]], None]] = {
    "act": _Builder.act, "percept": _Builder.percept, "belief": _Builder.belief,
    "decision": _Builder.decision, "mind": _Builder.mind, "scene": _Builder.scene_of,
    "pose": _Builder.pose, "object": _Builder.object, "charge": _Builder.charge,
    "blast": _Builder.blast, "input": _Builder.line, "say": _Builder.line,
    "world": _Builder.line, "warning": _Builder.line, "end": _Builder.end_of,
}


def _xy(value: Any) -> list[float]:
    """A point of a record (``[x, y]``), or the origin for anything else."""
    if (isinstance(value, list) and len(value) == 2
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)):
        return [float(value[0]), float(value[1])]
    return [0.0, 0.0]


def _close(bar: list[Any], t: float, i: int, how: str) -> None:
    bar[3], bar[5], bar[6] = t, i, how


def _pose(i: int, t: float, r: dict[str, Any]) -> list[Any]:
    """``[i, t, x, y, heading, battery, holding, to_x, to_y, until, turn_to]``."""
    at = _xy(r.get("at"))
    to = _xy(r["to"]) if "to" in r else None
    return [i, t, at[0], at[1], r.get("heading", 0.0), r.get("battery"), r.get("holding"),
            to[0] if to else None, to[1] if to else None, r.get("until"), r.get("turn_to")]
