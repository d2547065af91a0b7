"""The inspector's page: one self-contained HTML file (its script and style inlined, no network).

:func:`render_page` puts a model (:func:`uxo.report.model.build_model`) in the page; the live
page (:mod:`uxo.report.live`) is the same page with no model in it, which it polls from the
server that served it.
"""

from __future__ import annotations

import functools
import html
import json
from importlib import resources
from typing import Any

__all__ = ["render_page"]


@functools.lru_cache(maxsize=4)
def _asset(name: str) -> str:
    return resources.files("uxo.report").joinpath("assets", name).read_text(encoding="utf-8")


def _json_in_html(model: dict[str, Any]) -> str:
    """The model as JSON that a ``<script>`` element holds safely (no ``</script>`` in it)."""
    text = json.dumps(model, separators=(",", ":"), ensure_ascii=False)
    return text.replace("<", "\\u003c").replace(">", "\\u003e").replace("&", "\\u0026")


def render_page(model: dict[str, Any] | None, *, live: bool = False, title: str = "") -> str:
    """The page; ``model`` embedded (``None``: polled from the server, ``live``)."""
    name = title or (model or {}).get("title") or "mind inspector"
    data = "" if model is None else _json_in_html(model)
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
</body></html>
"""
