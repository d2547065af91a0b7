"""The mind inspector: a page that shows what the agent did, believed and decided, and why.

``uxo report LOG.jsonl -o run.html`` draws any event log (:func:`write_report`); a mission run
with ``--inspect`` logs what the map and the mind panels need besides
(:class:`InspectorRecorder`); ``--web`` serves the same page live (:mod:`uxo.report.live`).
``docs/inspector.md`` describes the page and the records.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from uxo.report.recorder import INSPECTOR_TYPES, InspectorRecorder

if TYPE_CHECKING:
    from uxo.report.model import LANES, LogError, build_model, parse_log, read_log
    from uxo.report.page import render_page

# The model and the page are imported when first asked for: a run that draws no page (every
# ``uxo run``) does not load them.
_LAZY = {"LANES": "model", "LogError": "model", "build_model": "model", "parse_log": "model",
         "read_log": "model", "render_page": "page"}


def __getattr__(name: str) -> Any:
    """The model's and the page's names, imported on first use."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"uxo.report.{_LAZY[name]}"), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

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
