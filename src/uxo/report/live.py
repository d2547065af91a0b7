"""The live page: ``uxo run ... --web`` and ``uxo repl --web``.

A :class:`Hub` keeps the records of the run as they come (the event log's and the
inspector's, :mod:`uxo.report.recorder`) and the sentences told from the page. :class:`WebPage`
serves the page on 127.0.0.1 only (the standard library's HTTP server, in a thread of its own):

- ``GET /``: the page, with no model in it;
- ``GET /model.json?n=N``: the model of the records so far (204, nothing, while there are
  still ``N`` records and the run has not ended);
- ``POST /tell`` with ``{"text": "..."}`` (JSON): a sentence for the agent, given to it by the
  thread that runs the mission (:func:`take_inputs`); its answers are ``say`` records, which
  the page shows.

A world paced in real time waits, between two of its events, as long as the time between
them takes at its speed (a drive of 25 s: 25 real seconds at ``--speed 1``): :func:`hear_at_once`
makes that wait end as soon as a sentence is told, at the simulated time that the real
time has reached, so that the agent hears it then, as ``uxo repl --web`` does, not at the
world's next event.

Requests whose ``Host`` is not this address are refused (a web page elsewhere cannot reach the
agent through the browser by a name that resolves here), and so is a ``POST`` that is not
JSON (no other site's form can post to it).
"""

from __future__ import annotations

import contextlib
import json
import queue
import sys
import threading
import time
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import IO, TYPE_CHECKING, Any
from urllib.parse import parse_qs, urlsplit

from uxo.report.model import build_model
from uxo.report.page import render_page

if TYPE_CHECKING:
    from uxo.mission import Mission

__all__ = ["HOST", "Hub", "WebPage", "hear_at_once", "repl_web", "take_inputs"]

HOST = "127.0.0.1"
MAX_TELL = 2000  # characters of a sentence told from the page
TICK = 0.1  # real seconds between two looks at what was told, at the prompt


class Hub:
    """The records of a run, for the page; the sentences told from it, for the agent."""

    def __init__(self, title: str = "") -> None:
        self.title = title
        self._records: list[dict[str, Any]] = []
        self._lock = threading.Lock()
        self._model: dict[str, Any] | None = None
        self._model_n = -1
        self.inputs: queue.Queue[tuple[bool, str]] = queue.Queue()  # (echo it?, sentence)
        self.told = threading.Event()  # set when a sentence is told: a waiting world wakes
        self.over = False  # the run has ended: nothing more is told

    def __call__(self, record: dict[str, Any]) -> None:
        """A record of the run (a sink)."""
        with self._lock:
            self._records.append(dict(record))

    def __len__(self) -> int:
        with self._lock:
            return len(self._records)

    def model(self) -> dict[str, Any]:
        """The model of the records so far (built again only when there are new ones)."""
        with self._lock:
            records = list(self._records)
        if self._model is None or self._model_n != len(records):
            model = build_model(records, title=self.title)
            self._model, self._model_n = model, len(records)
        return self._model

    def tell(self, text: str) -> str | None:
        """Take a sentence told from the page; why not, if it is not taken."""
        text = text.strip()
        if not text:
            return "say something"
        if len(text) > MAX_TELL:
            return f"a sentence of at most {MAX_TELL} characters, please"
        if self.over:
            return "the run is over: nothing more can be told"
        self.inputs.put((True, text))
        self.told.set()
        return None


def take_inputs(hub: Hub, mission: Mission) -> None:
    """Give the mission what was told from the page since the last call (in its own thread)."""
    while True:
        try:
            _, text = hub.inputs.get_nowait()
        except queue.Empty:
            return
        if text.strip():
            mission.tell(text.strip())


def hear_at_once(env: Any, hub: Hub) -> None:
    """Make a real-time ``env`` stop waiting for its next event when a sentence is told.

    ``env`` is a :class:`simpy.rt.RealtimeEnvironment`; it then steps to the simulated time the real
    time has reached (an event of its own, which does nothing), so that :func:`take_inputs`, after
    that step, gives the sentence to the agent at once. An environment of another kind (``--fast``)
    is left as it is; so is a run where nothing is told, whose events are the same, at the same
    times.
    """
    import simpy
    import simpy.rt

    if not isinstance(env, simpy.rt.RealtimeEnvironment):
        return
    plain_step = simpy.Environment.step

    def step() -> None:
        due = env.peek()
        if due != float("inf"):
            real = env.real_start + (due - env.env_start) * env.factor
            while (delay := real - time.monotonic()) > 0:
                if not hub.told.wait(delay):
                    continue
                hub.told.clear()
                if hub.inputs.empty():
                    continue
                reached = env.env_start + (time.monotonic() - env.real_start) / env.factor
                env.timeout(min(max(reached, env.now), due) - env.now)  # now, in the world
                break
        plain_step(env)

    env.step = step  # type: ignore[method-assign]  # this environment alone steps so


class WebPage:
    """The page served on ``127.0.0.1:port`` (``port`` 0: one the system chooses)."""

    def __init__(self, hub: Hub, port: int = 0) -> None:
        self.hub = hub
        page = render_page(None, live=True, title=hub.title).encode("utf-8")
        handler = _handler(hub, page, lambda: self.port)
        self.server = ThreadingHTTPServer((HOST, port), handler)
        self.server.daemon_threads = True
        self.port = int(self.server.server_address[1])
        self.url = f"http://{HOST}:{self.port}/"
        self._thread = threading.Thread(target=self.server.serve_forever, daemon=True,
                                        name="uxo-web")
        self._thread.start()

    def close(self) -> None:
        """Stop serving."""
        self.server.shutdown()
        self.server.server_close()

    def linger(self, out: IO[str] | None = None) -> None:
        """The run is over: keep the page up until Ctrl-C."""
        self.hub.over = True
        stream = out if out is not None else sys.stderr
        stream.write(f"uxo: the run is over; its page stays at {self.url} until Ctrl-C\n")
        stream.flush()
        with contextlib.suppress(KeyboardInterrupt):
            while True:
                time.sleep(0.5)


def _handler(hub: Hub, page: bytes, port: Callable[[], int]) -> type[BaseHTTPRequestHandler]:
    class Handler(BaseHTTPRequestHandler):
        server_version = "uxo-inspector"

        def log_message(self, format: str, *args: Any) -> None:  # the base class names it so
            pass

        def _host_ok(self) -> bool:
            host = self.headers.get("Host", "")
            if host in (f"{HOST}:{port()}", f"localhost:{port()}"):
                return True
            self._send(403, b"forbidden: this page is served to 127.0.0.1 only\n", "text/plain")
            return False

        def _send(self, code: int, body: bytes, kind: str) -> None:
            self.send_response(code)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            if body and self.command != "HEAD":
                self.wfile.write(body)

        def do_GET(self) -> None:  # the base class names it so
            if not self._host_ok():
                return
            url = urlsplit(self.path)
            if url.path in ("/", "/index.html"):
                self._send(200, page, "text/html; charset=utf-8")
            elif url.path == "/model.json":
                self._send(*_model_reply(hub, url.query), "application/json")
            else:
                self._send(404, b"not found\n", "text/plain")

        def do_POST(self) -> None:  # the base class names it so
            if not self._host_ok():
                return
            if urlsplit(self.path).path != "/tell":
                self._send(404, b"not found\n", "text/plain")
                return
            self._send(*_tell_reply(hub, self.headers, self.rfile), "application/json")

    return Handler


def _model_reply(hub: Hub, query: str) -> tuple[int, bytes]:
    """``GET /model.json?n=N``: 204 when the page has the hub's N records already."""
    try:
        seen = int(parse_qs(query).get("n", ["-1"])[0])
    except ValueError:
        seen = -1
    if seen == len(hub):
        return 204, b""
    return 200, json.dumps(hub.model(), separators=(",", ":")).encode("utf-8")


def _tell_reply(hub: Hub, headers: Any, rfile: Any) -> tuple[int, bytes]:
    """``POST /tell`` with ``{"text": ...}``: the sentence told, or why it is refused."""
    if not headers.get("Content-Type", "").startswith("application/json"):
        return 415, b'{"ok": false, "error": "send JSON"}'
    try:
        size = int(headers.get("Content-Length", "0"))
    except ValueError:
        size = -1
    if not 0 <= size <= 4 * MAX_TELL + 100:
        return 413, b'{"ok": false, "error": "too long"}'
    try:
        text = json.loads(rfile.read(size).decode("utf-8")).get("text", "")
    except (ValueError, AttributeError, UnicodeDecodeError):
        text = None
    problem = "send {\"text\": ...}" if not isinstance(text, str) else hub.tell(text)
    answer = {"ok": problem is None, **({"error": problem} if problem else {})}
    return (200 if problem is None else 400), json.dumps(answer).encode("utf-8")


def repl_web(mission: Mission, hub: Hub, speed: float | None, *, interactive: bool,
             prompt: Callable[[], str], live_clock: Any = None) -> None:
    """``uxo repl --web``.

    Sentences typed at the prompt and told from the page, in the order they come; the world
    runs in real time (``speed``) or, with ``--fast``, until quiet after each. It ends at
    "quit" (typed or told), or Ctrl-C; the end of standard input does not end it while the
    page is up.
    """
    from uxo.repl import QUIT

    def read() -> None:
        while True:
            try:
                hub.inputs.put((not interactive, prompt()))
            except (EOFError, OSError):
                return

    threading.Thread(target=read, daemon=True, name="uxo-stdin").start()
    if live_clock is not None:
        live_clock.restart(mission.env.now)
    try:
        while True:
            try:
                echo, text = hub.inputs.get(timeout=TICK)
            except queue.Empty:
                echo, text = False, ""
            if text.strip():
                if text.strip().lower().rstrip(".") in QUIT:
                    return
                else:
                    mission.tell(text.strip(), echo=echo)
                    if speed is None:
                        mission.run_until_quiet()
            if live_clock is not None and speed is not None:
                if mission.quiet():
                    live_clock.restart(mission.env.now)
                    sync = getattr(mission.env, "sync", None)
                    if sync is not None:
                        sync()
                else:
                    mission.advance(live_clock.target())
    except KeyboardInterrupt:
        return
