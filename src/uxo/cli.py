r"""The ``uxo`` command: the disposal agent in its world (CONTRACT section 3).

::

    uxo demo gather [--events FILE] [--fast]     Appendix A, "Clear the field."
    uxo demo blowup [--events FILE] [--fast]     Appendix A, "Blow up the UXOs."
    uxo run SCENARIO.toml [--say "TEXT"]... [--events FILE] [--kb FILE] [--fast] [--seed N]
    uxo repl [SCENARIO.toml]                     type English at the ": " prompt

The transcript reads like Appendix A: the user's input after ``: ``, the agent's reports,
and the world's lines between asterisks (coloured on a terminal). Exit status 0 when the
run finished, whatever the mission's outcome; 2 for bad input (``FILE:LINE: error: ...``).

The event log (``--events FILE``) is written to a temporary file beside FILE and renamed
into place when the run ends, so FILE is replaced only by a whole log: a run cut short (an
internal error, Ctrl-C) leaves FILE as it was and keeps its log so far as ``FILE.partial``.
A FILE that is an input of the same run (the scenario, a ``--kb`` file; hard links and
symbolic links included) is refused before anything is written. ``--events -`` writes the
log to standard output, and the transcript then goes to standard error. Control characters
in text echoed to the terminal (commands, reports, warnings, errors) are shown escaped
(``\x1b``).
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import queue
import sys
import threading
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO, Any, cast

from rich.console import Console
from rich.markup import escape

from sneps.agent import voiced
from sneps.errors import SnepsError, internal_error, read_source
from uxo.mission import Mission
from uxo.world import Scenario, builtin_scenario, builtin_scenario_path, load_scenario
from uxo.world.errors import printable
from uxo.world.scenario import timed_command_error

__all__ = ["main"]

DEMOS = {"gather": "appendix-a-gather", "blowup": "appendix-a-blowup"}
REPL_WORLD = DEMOS["blowup"]
"""The world of ``uxo repl`` with no scenario: Appendix A's map, with a charge delay the robot
can hide in (in the gathering demonstration's, a blow-up catches it in its own blast)."""
DEFAULT_SPEED = 25.0

STYLES = {"world": "cyan", "input": "bold", "warning": "yellow", "agent": ""}


class Transcript:
    """Prints the transcript: plain text, with colours on a terminal."""

    def __init__(self, out: IO[str] | None = None) -> None:
        stream = out if out is not None else sys.stdout
        self.console = Console(file=stream, highlight=False, soft_wrap=True)
        self.color = self.console.is_terminal

    def __call__(self, kind: str, text: str) -> None:
        text = printable(voiced(kind, text))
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


def _stderr(text: str) -> None:
    """Write a line (or lines) to standard error, control characters escaped."""
    sys.stderr.write(printable(text, keep="\n\t") + "\n")


def _file_name(text: str) -> str:
    """An ``argparse`` type: a file name, not empty."""
    if not text.strip():
        raise argparse.ArgumentTypeError("is empty: give the name of the file to write")
    return text


class _EventLog:
    """The event log file.

    A failed write (the disk is full...) must not disturb the run (an exception raised in the
    world's processes would be taken for an act's failure): it is remembered in ``error``, later
    records are dropped, and the command reports it at the end.
    """

    def __init__(self, name: str, stream: IO[str], temp: str | None = None,
                 target: str | None = None) -> None:
        self.name = name
        self.stream = stream
        self.temp = temp  # the file written, renamed to ``target`` at the end (None: ``name``)
        self.target = name if target is None else target  # ``name``, its links followed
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
            if self.stream is sys.stdout:
                self.stream.flush()
            else:
                self.stream.close()
        except OSError as err:
            self._failed(err)

    def commit(self) -> None:
        """The run is over: the whole log takes the place of the target."""
        self.close()
        if self.temp is not None and self.error is None:
            try:
                os.replace(self.temp, self.target)
            except OSError as err:
                self._failed(err)
            else:
                self.temp = None
        if self.error is not None:
            self.keep_partial("the log could not be written whole")

    def discard(self) -> None:
        """Nothing was run (the knowledge was refused): the target is left as it was."""
        self.close()
        if self.temp is not None:
            with contextlib.suppress(OSError):
                os.unlink(self.temp)
            self.temp = None

    def keep_partial(self, why: str) -> None:
        """The run was cut short: keep the log so far as ``NAME.partial`` beside the target.

        The target is left as it was; this is said on standard error.
        """
        self.close()
        if self.temp is None:
            return
        partial = f"{self.name}.partial"
        try:
            os.replace(self.temp, partial)
        except OSError:
            partial = self.temp
        self.temp = None
        _stderr(f"uxo: {why}: the event log so far is kept in {partial}; {self.name} is left as "
                f"it was")


def _same_file(a: str, b: str) -> bool:
    """Whether the paths ``a`` and ``b`` name the same file.

    The same resolved path, or the same file through a hard or symbolic link.
    """
    try:
        if os.path.samefile(a, b):
            return True
    except OSError:
        pass
    return os.path.realpath(a) == os.path.realpath(b)


def _open_log(name: str) -> _EventLog:
    """The event log of ``--events NAME``.

    Standard output for ``-``; a file that is not a regular one (``/dev/null``, a pipe) written in
    place; else a temporary file beside NAME, renamed to NAME when the run ends
    (:meth:`_EventLog.commit`).
    """
    if name == "-":
        return _EventLog("<stdout>", sys.stdout)
    if os.path.isdir(name):
        raise OSError(21, "is a directory")
    if os.path.exists(name) and not os.path.isfile(name):
        return _EventLog(name, open(name, "w", encoding="utf-8"))
    target = os.path.realpath(name)  # a symbolic link stays one: the file it names is replaced
    folder = os.path.dirname(target) or "."
    base = os.path.basename(target)
    try:
        mode = os.stat(name).st_mode & 0o777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    for n in range(1000):
        temp = os.path.join(folder, f".{base}.{os.getpid()}.{n}.tmp")
        try:
            fd = os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, mode)
        except FileExistsError:
            continue
        return _EventLog(name, os.fdopen(fd, "w", encoding="utf-8"), temp=temp, target=target)
    raise OSError(17, "cannot make a temporary file beside it")


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="uxo", description="The UXO disposal agent in its ASCII world."
    )
    sub = p.add_subparsers(dest="command", required=True)

    def pacing(q: argparse.ArgumentParser) -> None:
        q.add_argument("--events", metavar="FILE", type=_file_name,
                       help="write the event log (JSON Lines) here; '-': to standard output, "
                            "the transcript then going to standard error. FILE is replaced only "
                            "when the run ends (a run cut short keeps FILE.partial); an input "
                            "of the run is refused")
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
                     help="an English command (repeatable; replaces the scenario's commands); "
                          "\"@T TEXT\" is said at simulated time T; a TEXT that begins with "
                          "'-' is written --say=-TEXT")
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
        sys.stderr.write(
            "uxo: error: a term, rule or plan is nested too deeply to be carried out\n"
        )
        return 2
    except Exception as exc:
        return internal_error("uxo", exc)


def _inputs(ns: argparse.Namespace) -> list[tuple[str, str]]:
    """The files this run reads: ``(path, what)``."""
    out: list[tuple[str, str]] = []
    if ns.command == "demo":
        out.append((str(builtin_scenario_path(DEMOS[ns.which])), "the scenario"))
    elif ns.scenario is not None:
        out.append((ns.scenario, "the scenario"))
    else:
        out.append((str(builtin_scenario_path(REPL_WORLD)), "the scenario"))
    out += [(kb, "a --kb file") for kb in ns.kb]
    return out


def _main(argv: list[str]) -> int:
    ns = _parser().parse_args(argv)
    scenario = _inputs_checked(ns)
    if scenario is None:
        return 2
    for warning in scenario.warnings(ns.say if getattr(ns, "say", None) else None):
        _stderr(warning)
    events: _EventLog | None = None
    if ns.events:
        try:
            events = _open_log(ns.events)
        except OSError as err:
            _stderr(f"{ns.events}: error: cannot write: {err.strerror or err}")
            return 2
    out = sys.stderr if events is not None and events.stream is sys.stdout else None
    try:
        status = _run(ns, scenario, cast("IO[str] | None", events), out)
    except BaseException as exc:
        if events is not None:
            sys.stdout.flush()
            why = "interrupted" if isinstance(exc, KeyboardInterrupt) else "the run was cut short"
            events.keep_partial(why)
        raise
    return status if events is None else _close_log(events, status)


def _inputs_checked(ns: argparse.Namespace) -> Scenario | None:
    """The run's scenario, once every input is readable and no output is an input.

    ``None`` when something is wrong, said on stderr (exit 2).
    """
    if ns.events and ns.events != "-":
        for path, what in _inputs(ns):
            if _same_file(ns.events, path):
                _stderr(f"{ns.events}: error: the event log would overwrite {what} of this run "
                        f"({path}): give --events another file")
                return None
    try:
        if ns.command == "demo":
            scenario = builtin_scenario(DEMOS[ns.which])
        elif ns.scenario is not None:
            scenario = load_scenario(Path(ns.scenario))
        else:
            scenario = builtin_scenario(REPL_WORLD)
        for kb in ns.kb:
            read_source(kb)
    except SnepsError as err:
        _stderr(err.format())
        return None
    except OSError as err:
        _stderr(f"{ns.scenario}: error: cannot read: {err.strerror or err}")
        return None
    return scenario


def _close_log(events: _EventLog, status: int) -> int:
    """Put the event log in place once the run is over (or drop it: refused before it ran)."""
    if status == 2:  # refused before it ran: the target is left as it was
        events.discard()
        return status
    events.commit()
    if events.error is not None:
        sys.stdout.flush()
        _stderr(events.error)
        return 2
    return status


def _run(ns: argparse.Namespace, scenario: Scenario, events: IO[str] | None,
         out: IO[str] | None = None) -> int:
    transcript = Transcript(out)
    speed = None if ns.fast else ns.speed
    try:
        mission = Mission(
            scenario, line=transcript, events=events, kb_files=[Path(k) for k in ns.kb],
            speed=speed, seed=ns.seed, trace=ns.trace,
        )
    except SnepsError as err:
        _stderr(err.format())
        return 2
    if ns.command == "repl":
        return _repl(mission, transcript, speed, prompt_to=out)
    commands = ns.say if getattr(ns, "say", None) else None
    if ns.map:
        _run_with_map(mission, commands, transcript.console)
    else:
        mission.run(commands)
    return 0


def _run_with_map(mission: Mission, commands: list[str] | None, console: Console) -> None:
    """Run with the world drawn live at the bottom of the terminal.

    The transcript scrolls above it (both go through the one console, so they do not garble each
    other).
    """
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


def _repl(mission: Mission, transcript: Transcript, speed: float | None,
          prompt_to: IO[str] | None = None) -> int:
    """The ``: `` prompt.

    With pacing on a terminal, the world goes on while you type: a sentence is taken in the middle
    of a task ("Stop.", "Why are you going to Z3?"). Read from a pipe, or with ``--fast``, each
    sentence is given once the previous task is over.
    """
    interactive = sys.stdin.isatty()
    warned = set(mission.scenario.warnings())
    if interactive:
        with contextlib.suppress(ImportError):  # line editing at the prompt, where there is one
            import readline  # noqa: F401
        transcript.console.print(
            'Type English ("Clear the field.", "Where are you?"); "quit" to leave.'
        )
    if interactive and speed is not None:
        _repl_live(mission, speed, prompt_to, warned)
    else:
        while True:
            try:
                text = _input(": " if interactive else "", prompt_to).strip()
            except EOFError:
                break
            if text.lower().rstrip(".") in QUIT:
                break
            if text:
                _warn_for(mission, text, warned)
                mission.tell(text, echo=not interactive)
                mission.run_until_quiet()
    mission.finish()
    return 0


def _warn_for(mission: Mission, text: str, given: set[str]) -> None:
    """The scenario's warnings for a sentence typed at the prompt, as ``uxo run`` gives them
    for its commands (a charge delay too short to hide in, for "Blow up the UXOs."), each
    once: ``given`` are those said already (as the run began, or for an earlier sentence)."""
    for warning in mission.scenario.warnings([text]):
        if warning not in given:
            given.add(warning)
            sys.stdout.flush()
            _stderr(warning)


def _input(prompt: str, prompt_to: IO[str] | None) -> str:
    """A line typed by the user, after ``prompt``.

    The prompt is written to ``prompt_to`` when the event log, not the transcript, is on standard
    output.
    """
    if prompt_to is None or not prompt:
        return input(prompt)
    prompt_to.write(prompt)
    prompt_to.flush()
    return input()


TICK = 0.1  # real seconds between two advances of the live world


class LiveClock:
    """The simulated time the live world should have reached.

    It grows with wall-clock time, ``speed`` simulated seconds a real second, from ``start``.
    (Advancing by a tick from ``env.now`` instead never reaches an event further than a tick away:
    ``env.now`` only moves when an event is processed.)
    """

    def __init__(self, start: float, speed: float,
                 clock: Callable[[], float] = time.monotonic) -> None:
        self.speed = speed
        self.clock = clock
        self.restart(start)

    def restart(self, now: float) -> None:
        """Count from simulated time ``now``, as of this moment.

        After the world waited for the user, it does not race to catch up on the time it waited.
        """
        self.sim0 = now
        self.wall0 = self.clock()

    def target(self) -> float:
        """The simulated time the world should be at now."""
        return self.sim0 + (self.clock() - self.wall0) * self.speed


def _repl_live(mission: Mission, speed: float, prompt_to: IO[str] | None = None,
               warned: set[str] | None = None) -> None:
    warned = set(mission.scenario.warnings()) if warned is None else warned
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
                lines.put(_input(": ", prompt_to))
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
            _warn_for(mission, text.strip(), warned)
            mission.tell(text.strip(), echo=False)
            mission.advance(live.target())
