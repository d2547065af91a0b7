"""The ``uxo`` command: the disposal agent in its world (CONTRACT section 3).

::

    uxo demo gather [--events FILE] [--fast]     Appendix A, "Clear the field."
    uxo demo blowup [--events FILE] [--fast]     Appendix A, "Blow up the UXOs."
    uxo run SCENARIO.toml [--say "TEXT"]... [--events FILE] [--kb FILE] [--fast] [--seed N]
    uxo repl [SCENARIO.toml]                     type English at the ": " prompt

The transcript reads like Appendix A: the user's input after ``: ``, the agent's reports,
and the world's lines between asterisks (coloured on a terminal). Exit status 0 when the
run finished, whatever the mission's outcome; 2 for bad input (``FILE:LINE: error: ...``).
"""

from __future__ import annotations

import argparse
import math
import queue
import sys
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO, Any, cast

from rich.console import Console
from rich.markup import escape

from sneps.errors import SnepsError, internal_error, read_source
from uxo.mission import Mission
from uxo.world import Scenario, builtin_scenario, load_scenario
from uxo.world.scenario import timed_command_error

__all__ = ["main"]

DEMOS = {"gather": "appendix-a-gather", "blowup": "appendix-a-blowup"}
DEFAULT_SPEED = 25.0

STYLES = {"world": "cyan", "input": "bold", "warning": "yellow", "agent": ""}


class Transcript:
    """Prints the transcript: plain text, with colours on a terminal."""

    def __init__(self, out: IO[str] | None = None) -> None:
        stream = out if out is not None else sys.stdout
        self.console = Console(file=stream, highlight=False, soft_wrap=True)
        self.color = self.console.is_terminal

    def __call__(self, kind: str, text: str) -> None:
        if kind == "world":
            text = f"**{text}**"
        elif kind == "input":
            text = f": {text}"
        elif kind == "warning":
            text = f"warning: {text}"
        if self.color and STYLES.get(kind):
            self.console.print(f"[{STYLES[kind]}]{escape(text)}[/]")
        else:
            self.console.print(escape(text))


def _speed(text: str) -> float:
    """An ``argparse`` type: a finite number of simulated seconds per real second, above 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a positive number (simulated seconds per real "
                                         f"second), not {text!r}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a finite positive number (simulated seconds per "
                                         f"real second), not {text!r}; use --fast for no pacing")
    return value


def _sentence(text: str) -> str:
    """An ``argparse`` type: an English sentence, or ``"@T sentence"`` with a well-formed T."""
    if not text.strip():
        raise argparse.ArgumentTypeError("is empty: give an English sentence")
    problem = timed_command_error(text)
    if problem is not None:
        raise argparse.ArgumentTypeError(problem)
    return text


def _file_name(text: str) -> str:
    """An ``argparse`` type: a file name, not empty."""
    if not text.strip():
        raise argparse.ArgumentTypeError("is empty: give the name of the file to write")
    return text


class _EventLog:
    """The event log file. A failed write (the disk is full...) must not disturb the run (an
    exception raised in the world's processes would be taken for an act's failure): it is
    remembered in ``error``, later records are dropped, and the command reports it at the end."""

    def __init__(self, name: str, stream: IO[str]) -> None:
        self.name = name
        self.stream = stream
        self.error: str | None = None

    def _failed(self, err: OSError) -> None:
        if self.error is None:
            self.error = f"{self.name}: error: cannot write: {err.strerror or err}"

    def write(self, text: str) -> int:
        if self.error is None:
            try:
                self.stream.write(text)
            except OSError as err:
                self._failed(err)
        return len(text)

    def flush(self) -> None:
        if self.error is None:
            try:
                self.stream.flush()
            except OSError as err:
                self._failed(err)

    def close(self) -> None:
        try:
            self.stream.close()
        except OSError as err:
            self._failed(err)


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="uxo", description="The UXO disposal agent in its ASCII world.")
    sub = p.add_subparsers(dest="command", required=True)

    def pacing(q: argparse.ArgumentParser) -> None:
        q.add_argument("--events", metavar="FILE", type=_file_name,
                       help="write the event log (JSON Lines) here")
        q.add_argument("--fast", action="store_true", help="no pacing: run as fast as possible")
        q.add_argument("--speed", type=_speed, default=DEFAULT_SPEED,
                       help=f"simulated seconds per real second (default {DEFAULT_SPEED:g})")
        q.add_argument("--map", action="store_true", help="draw the world live in the terminal")
        q.add_argument("--trace", action="store_true", help="also log the executive's reasoning")
        q.add_argument("--kb", metavar="FILE", action="append", default=[],
                       help="more SNePSLOG knowledge for the agent (repeatable)")
        q.add_argument("--seed", type=int, help="override the scenario's seed")

    demo = sub.add_parser("demo", help="the demonstrations of Appendix A")
    demo.add_argument("which", choices=sorted(DEMOS))
    pacing(demo)
    run = sub.add_parser("run", help="run a scenario")
    run.add_argument("scenario", metavar="SCENARIO.toml")
    run.add_argument("--say", metavar="TEXT", action="append", type=_sentence,
                     help="an English command (repeatable; replaces the scenario's commands)")
    pacing(run)
    repl = sub.add_parser("repl", help='type English at the ": " prompt')
    repl.add_argument("scenario", metavar="SCENARIO.toml", nargs="?")
    pacing(repl)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``uxo`` console script."""
    try:
        return _main(list(sys.argv[1:] if argv is None else argv))
    except KeyboardInterrupt:
        sys.stderr.write("interrupted\n")
        return 130
    except BrokenPipeError:
        return 0
    except RecursionError:
        sys.stderr.write("uxo: error: a term, rule or plan is nested too deeply to be carried out\n")
        return 2
    except Exception as exc:  # noqa: BLE001 - a bug of ours: said in one line, no traceback
        return internal_error("uxo", exc)


def _main(argv: list[str]) -> int:
    ns = _parser().parse_args(argv)
    try:
        if ns.command == "demo":
            scenario = builtin_scenario(DEMOS[ns.which])
        elif ns.scenario is not None:
            scenario = load_scenario(Path(ns.scenario))
        else:
            scenario = builtin_scenario(DEMOS["gather"])
    except SnepsError as err:
        sys.stderr.write(err.format() + "\n")
        return 2
    except OSError as err:
        sys.stderr.write(f"{ns.scenario}: error: cannot read: {err.strerror or err}\n")
        return 2
    for kb in ns.kb:
        try:
            read_source(kb)
        except SnepsError as err:
            sys.stderr.write(err.format() + "\n")
            return 2
    commands = ns.say if getattr(ns, "say", None) else None
    for warning in scenario.warnings(commands):
        sys.stderr.write(warning + "\n")
    events: _EventLog | None = None
    if ns.events:
        try:
            events = _EventLog(ns.events, open(ns.events, "w", encoding="utf-8"))  # noqa: SIM115
        except OSError as err:
            sys.stderr.write(f"{ns.events}: error: cannot write: {err.strerror or err}\n")
            return 2
    try:
        status = _run(ns, scenario, cast("IO[str] | None", events))
    finally:
        if events is not None:
            events.close()
    if events is not None and events.error is not None:
        sys.stdout.flush()
        sys.stderr.write(events.error + "\n")
        return 2
    return status


def _run(ns: argparse.Namespace, scenario: Scenario, events: IO[str] | None) -> int:
    transcript = Transcript()
    speed = None if ns.fast else ns.speed
    try:
        mission = Mission(
            scenario, line=transcript, events=events, kb_files=[Path(k) for k in ns.kb],
            speed=speed, seed=ns.seed, trace=ns.trace,
        )
    except SnepsError as err:
        sys.stderr.write(err.format() + "\n")
        return 2
    if ns.command == "repl":
        return _repl(mission, transcript, speed)
    commands = ns.say if getattr(ns, "say", None) else None
    if ns.map:
        _run_with_map(mission, commands, transcript.console)
    else:
        mission.run(commands)
    return 0


def _run_with_map(mission: Mission, commands: list[str] | None, console: Console) -> None:
    """Run with the world drawn live at the bottom of the terminal; the transcript scrolls
    above it (both go through the one console, so they do not garble each other)."""
    from rich.live import Live

    from uxo.world.map import render

    last = [0.0]

    def refresh(live: Any) -> None:
        now = time.monotonic()
        if now - last[0] > 0.1:
            last[0] = now
            live.update(render(mission.world))

    with Live(render(mission.world), console=console, refresh_per_second=10) as live:
        mission.on_step = lambda: refresh(live)
        mission.run(commands)
        live.update(render(mission.world))


QUIT = ("quit", "exit", "bye")


def _repl(mission: Mission, transcript: Transcript, speed: float | None) -> int:
    """The ``: `` prompt. With pacing on a terminal, the world goes on while you type: a
    sentence is taken in the middle of a task ("Stop.", "Why are you going to Z3?"). Read
    from a pipe, or with ``--fast``, each sentence is given once the previous task is over."""
    interactive = sys.stdin.isatty()
    if interactive:
        try:
            import readline  # noqa: F401  (line editing at the prompt)
        except ImportError:  # pragma: no cover
            pass
        transcript.console.print('Type English ("Clear the field.", "Where are you?"); "quit" to leave.')
    if interactive and speed is not None:
        _repl_live(mission, speed)
    else:
        while True:
            try:
                text = input(": " if interactive else "").strip()
            except EOFError:
                break
            if text.lower().rstrip(".") in QUIT:
                break
            if text:
                mission.tell(text, echo=not interactive)
                mission.run_until_quiet()
    mission.finish()
    return 0


TICK = 0.1  # real seconds between two advances of the live world


class LiveClock:
    """The simulated time the live world should have reached: it grows with wall-clock time,
    ``speed`` simulated seconds a real second, from ``start``. (Advancing by a tick from
    ``env.now`` instead never reaches an event further than a tick away: ``env.now`` only
    moves when an event is processed.)"""

    def __init__(self, start: float, speed: float,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.speed = speed
        self.clock = clock
        self.restart(start)

    def restart(self, now: float) -> None:
        """Count from simulated time ``now``, as of this moment (after the world waited for
        the user, it does not race to catch up on the time it waited)."""
        self.sim0 = now
        self.wall0 = self.clock()

    def target(self) -> float:
        """The simulated time the world should be at now."""
        return self.sim0 + (self.clock() - self.wall0) * self.speed


def _repl_live(mission: Mission, speed: float) -> None:
    lines: queue.Queue[str | None] = queue.Queue()
    live = LiveClock(mission.env.now, speed)

    def restart() -> None:
        live.restart(mission.env.now)
        sync = getattr(mission.env, "sync", None)  # the real-time environment's own clock
        if sync is not None:
            sync()

    def read() -> None:
        while True:
            try:
                lines.put(input(": "))
            except (EOFError, OSError):
                lines.put(None)
                return

    threading.Thread(target=read, daemon=True).start()
    restart()
    while True:
        if mission.quiet():
            text = lines.get()
            restart()
        else:
            try:
                text = lines.get(timeout=TICK)
            except queue.Empty:
                mission.advance(live.target())
                continue
        if text is None or text.strip().lower().rstrip(".") in QUIT:
            return
        if text.strip():
            mission.tell(text.strip(), echo=False)
            mission.advance(live.target())
