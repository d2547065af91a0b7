"""The inspector's page: one self-contained HTML file (its script and style inlined, no network).

:func:`render_page` puts a model (:func:`uxo.report.model.build_model`) in the page; the live
page (:mod:`uxo.report.live`) is the same page with no model in it, which it polls from the
server that served it.

The page opens fast whatever the size of the run (docs/inspector.md, *Measured*): the model is
put in it in a compact form (:func:`compact_model`, which the page's script turns back into the
model), in two parts. The first, before the script, is what the first draw needs (the timeline
and the map); the second, after the script, is the transcript and the beliefs, which the page
reads and draws once the first draw is on the screen.
"""

from __future__ import annotations

import functools
import html
import json
from importlib import resources
from typing import Any

__all__ = ["FIRST", "compact_model", "render_page"]

FIRST = ("title", "n", "t_end", "times", "lanes", "bars", "marks", "decisions", "scene",
         "poses", "objects", "charges", "end")
"""The keys of the model in the page's first part: what the timeline and the map need."""


@functools.lru_cache(maxsize=4)
def _asset(name: str) -> str:
    return resources.files("uxo.report").joinpath("assets", name).read_text(encoding="utf-8")


def _runs(times: list[float]) -> list[float]:
    """``times`` as ``[t, count, t, count, ...]``: the runs of equal times, in order."""
    out: list[float] = []
    for t in times:
        if out and out[-2] == t:
            out[-1] += 1
        else:
            out += [t, 1]
    return out


def _lines(lines: list[list[Any]]) -> dict[str, Any]:
    """The transcript's lines ``[i, t, kind, text]`` as each distinct text once.

    ``rows`` is ``[i, kind, text, i, kind, text, ...]``, ``kind`` and ``text`` indexes in
    ``kinds`` and ``texts``; the time of a line is that of its record, ``times[i]``.
    """
    kinds: dict[str, int] = {}
    texts: dict[str, int] = {}
    rows: list[int] = []
    for i, _t, kind, text in lines:
        rows += [i, kinds.setdefault(kind, len(kinds)), texts.setdefault(text, len(texts))]
    return {"kinds": list(kinds), "texts": list(texts), "rows": rows}


def _poses(poses: list[list[Any]]) -> dict[str, Any]:
    """The robot's poses ``[i, t, x, y, heading, battery, holding, to_x, to_y, until, turn_to]``.

    ``rows`` is ``[i, x, y, heading, battery, holding, ...]`` (``holding`` an index in
    ``holding``, -1 for none), ``moving`` is ``[row, to_x, to_y, until, turn_to, ...]`` for
    the poses of a drive or a turn; the time of a pose is that of its record.
    """
    held: dict[str, int] = {}
    rows: list[Any] = []
    moving: list[Any] = []
    for n, (i, _t, x, y, h, battery, holding, to_x, to_y, until, turn) in enumerate(poses):
        rows += [i, x, y, h, battery, -1 if holding is None else held.setdefault(holding, len(held))]
        if to_x is not None or to_y is not None or until is not None or turn is not None:
            moving += [n, to_x, to_y, until, turn]
    return {"rows": rows, "holding": list(held), "moving": moving}


def _at_their_times(rows: list[list[Any]], times: list[float]) -> bool:
    """Whether each row ``[i, t, ...]`` is at the time of its record ``i``."""
    return all(isinstance(r[0], int) and 0 <= r[0] < len(times) and r[1] == times[r[0]]
               for r in rows)


def compact_model(model: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """The model as the page holds it: its first part (:data:`FIRST`) and the rest.

    Lossless: the page's script turns them back into ``model``. The times are run-length
    coded (a long run has some 8 records a distinct time), the transcript's texts are each
    given once (a mission repeats its few thousand sentences), the poses' empty fields are
    left out, a line's or a pose's time is dropped when it is its record's (it always is in a
    model of :func:`build_model`), and the decisions' mind records go with the rest.
    """
    times = model["times"]
    first = {k: model[k] for k in FIRST if k in model}
    first["times"] = {"runs": _runs(list(times))}
    poses = model.get("poses", [])
    if _at_their_times(poses, times) and all(p[6] is None or isinstance(p[6], str)
                                             for p in poses):
        first["poses"] = _poses(poses)
    # a decision's mind record is the mind panel's, drawn with the rest
    decisions = model.get("decisions", [])
    first["decisions"] = [[*d[:6], None] for d in decisions]
    rest = {k: v for k, v in model.items() if k not in FIRST}
    rest["minds"] = [d[6] for d in decisions]
    lines = model.get("lines", [])
    if _at_their_times(lines, times):
        rest["lines"] = _lines(lines)
    return first, rest


def _json_in_html(model: dict[str, Any]) -> str:
    """The model as JSON that a ``<script>`` element holds safely (no ``</script>`` in it)."""
    text = json.dumps(model, separators=(",", ":"), ensure_ascii=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def render_page(model: dict[str, Any] | None, *, live: bool = False, title: str = "") -> str:
    """The page; ``model`` embedded (``None``: polled from the server, ``live``)."""
    name = title or (model or {}).get("title") or "mind inspector"
    first, rest = ({}, {}) if model is None else compact_model(model)
    data = "" if model is None else _json_in_html(first)
    more = "" if model is None else _json_in_html(rest)
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{html.escape(str(name))} · mind inspector</title>
<style>{_asset("inspector.css")}</style>
</head><body>
<header>
<h1 id="title">{html.escape(str(name))}</h1><span id="status" class="status"></span>
<span id="clock"></span>
<button id="prev-decision" title="previous decision (PageUp)">◀ decision</button>
<button id="next-decision" title="next decision (PageDown)">decision ▶</button>
<label>zoom <input id="zoom" type="range" min="1" max="20" step="0.5" value="1"></label>
<span class="legend"><span><i style="background:var(--done)"></i>done</span>
<span><i style="background:var(--stop)"></i>stopped</span>
<span><i style="background:var(--fail)"></i>failed</span>
<span><i style="background:var(--abort)"></i>aborted</span>
<span><i style="background:var(--nogoal)"></i>ended without its goal</span>
<span><i style="background:var(--open)"></i>on-going</span>
<span><i style="background:var(--decision);height:2px"></i>decision</span>
<span><i style="background:var(--percept);border-radius:50%;width:8px;height:8px"></i>percept</span>
<span>▼ told</span></span>
<span id="live-state"></span>
</header>
<div id="timeline-wrap"></div><div id="tip" hidden></div>
<main>
<section id="map"><h2>The world <small id="robot-state"></small></h2><div id="map-view"></div></section>
<section id="mind">
<h2>Last decision <small>(p-do-all)</small></h2><div id="decision"></div>
<h2>Act stack Σ <small id="sigma-note"></small> <small>(<span id="sigma-n"></span>)</small></h2>
<ul class="terms" id="sigma"></ul>
<h2>On-going acts Π <small>(<span id="pi-n"></span>)</small></h2><ul class="terms" id="pi"></ul>
<h2>Policies adopted <small>(<span id="policies-n"></span>)</small></h2><ul class="terms" id="policies"></ul>
<h2>Beliefs that hold <small>(<span id="beliefs-n"></span>; newest first)</small></h2>
<ul class="terms" id="beliefs"></ul>
</section>
<section id="transcript"><h2>Transcript <small>(click a line to move the cursor; ← → step)</small></h2>
<form id="tell" hidden><input id="say" autocomplete="off" placeholder="Tell the agent (English): Where are you?"><button>Tell</button></form>
<div id="answers" hidden></div>
<div id="lines"></div></section>
</main>
<script type="application/json" id="model">{data}</script>
<script>window.UXO_LIVE = {"true" if live else "false"};</script>
<script>{_asset("inspector.js")}</script>
<script type="application/json" id="model-rest">{more}</script>
</body></html>
"""
