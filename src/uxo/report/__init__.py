"""The mind inspector: a page that shows what the agent did, believed and decided, and why.

``uxo report LOG.jsonl -o run.html`` draws any event log (:func:`write_report`); a mission run
with ``--inspect`` logs what the map and the mind panels need besides
(:class:`InspectorRecorder`); ``--web`` serves the same page live (:mod:`uxo.report.live`).
``docs/inspector.md`` describes the page and the records.
"""

from __future__ import annotations

from uxo.report.model import LANES, LogError, build_model, parse_log, read_log
from uxo.report.page import render_page
from uxo.report.recorder import INSPECTOR_TYPES, InspectorRecorder

__all__ = ["INSPECTOR_TYPES", "LANES", "InspectorRecorder", "LogError", "build_model",
           "parse_log", "read_log", "render_page", "write_report"]


def write_report(log: str, out: str, title: str | None = None) -> dict[str, object]:
    """Read the event log ``log`` and write its page to ``out``; the model drawn."""
    import os

    model = build_model(read_log(log), title=title if title is not None else os.path.basename(log))
    page = render_page(model)
    with open(out, "w", encoding="utf-8") as f:
        f.write(page)
    return model
