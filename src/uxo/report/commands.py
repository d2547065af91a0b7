"""The inspector's part of the ``uxo`` command: ``uxo report`` and ``--inspect``/``--web``.

:mod:`uxo.cli` calls :func:`add_report_parser`, :func:`add_run_options`, :func:`report` and
:class:`Inspection`; everything else of the inspector is in this package.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable
from typing import IO, TYPE_CHECKING, Any

from sneps.agent import JsonLines
from sneps.errors import SnepsError
from uxo.report.recorder import INSPECTOR_TYPES, InspectorRecorder

if TYPE_CHECKING:
    from uxo.mission import Mission
    from uxo.report.live import Hub, WebPage

__all__ = ["Inspection", "add_report_parser", "add_run_options", "report"]

Sink = Callable[[dict[str, Any]], None]


def _port(text: str) -> int:
    """An ``argparse`` type: a TCP port, 0 for one the system chooses."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"must be a port number (0 to 65535), not {text!r}"
        ) from None
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"must be a port number (0 to 65535), not {text!r}")
    return value


def add_report_parser(sub: Any) -> None:
    """``uxo report LOG.jsonl [-o FILE.html] [--png FILE.png] [--title TEXT]``."""
    q = sub.add_parser("report", help="the mind inspector's page of an event log (self-contained "
                                      "HTML), or its timeline as a picture")
    q.add_argument("log", metavar="LOG.jsonl", help="an event log (--events FILE of a run)")
    q.add_argument("-o", "--output", metavar="FILE.html",
                   help="the page to write (default: LOG with .html for its suffix)")
    q.add_argument("--png", metavar="FILE.png",
                   help="also (with -o) or only draw the timeline into this picture "
                        "(needs matplotlib: the 'report' extra)")
    q.add_argument("--title", help="the page's title (default: the log's file name)")


def add_run_options(q: argparse.ArgumentParser) -> None:
    """``--inspect``, ``--web [PORT]`` and ``--port N`` of ``uxo demo|run|repl``."""
    q.add_argument("--inspect", action="store_true",
                   help="also log what the inspector's map and mind need (scene, pose, object, "
                        "charge, blast and mind records; docs/inspector.md)")
    q.add_argument("--web", metavar="PORT", nargs="?", type=_port, const=0, default=None,
                   help="serve the inspector's page live on 127.0.0.1 (PORT, or one chosen), "
                        "with a box to tell the agent English")
    q.add_argument("--port", metavar="N", type=_port, help="the port of --web")


def report(ns: argparse.Namespace) -> int:
    """``uxo report``: 0, or 2 for a log that cannot be read (said on stderr)."""
    from uxo.report import build_model, read_log, render_page

    try:
        records = read_log(ns.log)
    except SnepsError as err:
        sys.stderr.write(err.format() + "\n")
        return 2
    except (OSError, UnicodeDecodeError) as err:
        why = err.strerror if isinstance(err, OSError) and err.strerror else str(err)
        sys.stderr.write(f"{ns.log}: error: cannot read: {why}\n")
        return 2
    model = build_model(
        records, title=ns.title if ns.title is not None else os.path.basename(ns.log)
    )
    out = ns.output
    if out is None and ns.png is None:
        base, _ = os.path.splitext(ns.log)
        out = base + ".html"
    if out is not None:
        if os.path.abspath(out) == os.path.abspath(ns.log):
            sys.stderr.write(
                f"{out}: error: the page would overwrite the log: give -o another file\n"
            )
            return 2
        try:
            with open(out, "w", encoding="utf-8") as f:
                f.write(render_page(model))
        except OSError as err:
            sys.stderr.write(f"{out}: error: cannot write: {err.strerror or err}\n")
            return 2
        print(f"wrote {out}: {len(model['lanes'])} lanes, {len(model['bars'])} acts, "
              f"{len(model['decisions'])} decisions, {model['n']} records")
    if ns.png is not None:
        from uxo.report.png import write_png

        try:
            write_png(model, ns.png)
        except ImportError as err:
            sys.stderr.write(f"uxo: error: {err}\n")
            return 2
        except OSError as err:
            sys.stderr.write(f"{ns.png}: error: cannot write: {err.strerror or err}\n")
            return 2
        print(f"wrote {ns.png}")
    return 0


class _Tap:
    """The run's sink.

    Every record to the page's hub; to the log file, the inspector's records only when
    ``--inspect`` asked for them.
    """

    def __init__(self, log: Sink | None, hub: Hub | None, inspect: bool) -> None:
        self.log = log
        self.hub = hub
        self.inspect = inspect

    def __call__(self, record: dict[str, Any]) -> None:
        if self.hub is not None:
            self.hub(record)
        if self.log is not None and (self.inspect or record["type"] not in INSPECTOR_TYPES):
            self.log(record)


class Inspection:
    """What ``--inspect`` and ``--web`` add to a run.

    The sink to give the mission (:attr:`sink`), then :meth:`attach` once it is built.
    """

    def __init__(self, ns: argparse.Namespace, events: IO[str] | None, title: str) -> None:
        self.inspect = bool(getattr(ns, "inspect", False))
        port = getattr(ns, "port", None)
        web = getattr(ns, "web", None)
        self.wanted = web is not None or port is not None
        self.port = port if port is not None else (web or 0)
        self.hub: Hub | None = None
        self.page: WebPage | None = None
        self.title = title
        self.events = events
        self.sink: Sink | IO[str] | None = events
        if self.wanted:
            from uxo.report.live import Hub

            self.hub = Hub(title)
        if self.hub is not None or (self.inspect and events is not None):
            self.sink = _Tap(JsonLines(events) if events is not None else None, self.hub,
                             self.inspect)

    @property
    def active(self) -> bool:
        """Whether the inspector's records are made (for the log or the page)."""
        return isinstance(self.sink, _Tap)

    def start(self) -> str | None:
        """Serve the page (with ``--web``); the problem, if it cannot be."""
        if self.hub is None:
            return None
        from uxo.report.live import WebPage

        try:
            self.page = WebPage(self.hub, self.port)
        except OSError as err:
            return (
                f"uxo: error: cannot serve the page on 127.0.0.1:{self.port}: {err.strerror or err}"
            )
        sys.stderr.write(f"uxo: the mind inspector is at {self.page.url}\n")
        sys.stderr.flush()
        return None

    def attach(self, mission: Mission) -> None:
        """Record the inspector's records of ``mission``; take what is told from the page."""
        if not isinstance(self.sink, _Tap):
            return
        InspectorRecorder(mission, self.sink).install()
        if self.hub is not None:
            from uxo.report.live import hear_at_once, take_inputs

            hub = self.hub
            hear_at_once(mission.env, hub)
            before = mission.on_step

            def on_step() -> None:
                if before is not None:
                    before()
                take_inputs(hub, mission)

            mission.on_step = on_step

    def linger(self) -> None:
        """After the run: the page stays up until Ctrl-C."""
        if self.page is not None:
            self.page.linger()
            self.page.close()
