r"""The ``uxo`` command: the disposal agent in its world (CONTRACT section 3).

::

    uxo demo gather [--events FILE] [--fast]     Appendix A, "Clear the field."
    uxo demo blowup [--events FILE] [--fast]     Appendix A, "Blow up the UXOs."
    uxo run SCENARIO.toml [--say "TEXT"]... [--events FILE] [--kb FILE] [--fast] [--seed N]
    uxo repl [SCENARIO.toml]                     type English at the ": " prompt
    uxo sweep [--worlds N] [--seed N] [--workers N | --ray ADDRESS] [--kb FILE]... [--out DIR]
                                                 the agent over generated worlds (uxo.sweep)
    uxo report LOG.jsonl [-o FILE.html] [--png FILE.png]   the mind inspector's page
    uxo run|repl|demo ... [--inspect] [--web [PORT]]       its records; the page, live
    uxo scenarios                                the builtin scenarios, a line each

A SCENARIO is a file or the name of a builtin scenario (``uxo run motor-fault``). The
transcript reads like Appendix A: the user's input after ``: ``, the agent's reports, and
the world's lines between asterisks (coloured on a terminal); it ends with a one-line summary
of the outcome (``== done: ...``). Exit status 0 when the run finished, whatever the mission's
outcome (with ``--check``: 0 done, 3 aborted, 4 incomplete); 2 for bad input
(``FILE:LINE: error: ...``).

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
from collections.abc import Callable, Generator, Iterable, Iterator, Mapping, Sequence
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, cast

from rich.console import Console
from rich.markup import escape

from sneps.agent import JsonLines, Sink, voiced
from sneps.errors import SnepsError, internal_error, read_source
from uxo.mission import Mission
from uxo.mission import timed as timed_command
from uxo.report.commands import Inspection, add_report_parser, add_run_options, report
from uxo.world import Scenario, builtin_scenario, builtin_scenario_path, load_scenario
from uxo.world.errors import printable
from uxo.world.scenario import SEARCH_ORDERS, timed_command_error

if TYPE_CHECKING:
    from prompt_toolkit.completion import CompleteEvent, Completer, Completion
    from prompt_toolkit.document import Document

__all__ = ["main"]

DEMOS = {"gather": "appendix-a-gather", "blowup": "appendix-a-blowup"}
REPL_WORLD = DEMOS["blowup"]
"""The world of ``uxo repl`` with no scenario: Appendix A's map, with a charge delay the robot
can hide in (in the gathering demonstration's, a blow-up catches it in its own blast)."""
DEFAULT_SPEED = 25.0

STYLES = {"world": "cyan", "input": "bold", "warning": "yellow", "agent": "", "trace": "dim",
          "summary": "bold"}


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
        prog="uxo", description="The UXO disposal agent of Shapiro and Ismail (1999) in its "
        "ASCII world: tell it in English what to do, and watch it reason and act.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--version", action="version", version=f"uxo {version()}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def pacing(q: argparse.ArgumentParser) -> None:
        q.add_argument("--events", metavar="FILE", type=_file_name,
                       help="write the event log (JSON Lines) here; '-': to standard output, "
                            "the transcript then going to standard error. FILE is replaced only "
                            "when the run ends (a run cut short keeps FILE.partial); an input "
                            "of the run is refused")
        q.add_argument("--fast", action="store_true", help="no pacing: run as fast as possible")
        q.add_argument("--speed", type=_speed, default=DEFAULT_SPEED,
                       help=f"simulated seconds per real second (default {DEFAULT_SPEED:g})")
        q.add_argument("--map", action="store_true",
                       help="draw the world live at the bottom of the terminal (off a terminal: "
                            "once, at the end, and said so)")
        q.add_argument("--trace", action="store_true",
                       help="show the executive's reasoning (plans, mental acts, retries) as "
                            "'; ' lines of the transcript, and log it (--events)")
        q.add_argument("--kb", metavar="FILE", action="append", default=[],
                       help="more SNePSLOG knowledge for the agent (repeatable)")
        q.add_argument("--seed", type=int,
                       help="override the scenario's seed, which drives the run's chance: the "
                            "agent's choices among equal acts and, with --search-order random, "
                            "the order the robot examines the objects")
        _more_options(q)
        add_run_options(q)

    demo = sub.add_parser("demo", help="the demonstrations of Appendix A",
                          description="Appendix A's demonstrations: gather (\"Clear the field."
                                      "\") and blowup (\"Blow up the UXOs.\").")
    demo.add_argument("which", choices=sorted(DEMOS))
    pacing(demo)
    run = sub.add_parser("run", help="run a scenario",
                         description="Run a scenario: give the agent its commands (or --say's), "
                                     "each when the previous task has ended, and end with a "
                                     "summary of the outcome.")
    run.add_argument("scenario", metavar="SCENARIO",
                     help="a scenario file (.toml), or the name of a builtin scenario "
                          "(uxo scenarios lists them)")
    run.add_argument("--say", metavar="TEXT", action="append", type=_sentence,
                     help="an English command (repeatable; replaces the scenario's commands); "
                          "\"@T TEXT\" is said at simulated time T; a TEXT that begins with "
                          "'-' is written --say=-TEXT")
    pacing(run)
    repl = sub.add_parser("repl", help='type English at the ": " prompt',
                          description=REPL_HELP)
    repl.add_argument("scenario", metavar="SCENARIO", nargs="?",
                      help="a scenario file or a builtin's name, whose commands are given first "
                           "(default: the world of Appendix A, with no command)")
    pacing(repl)
    from uxo.sweep.command import add_parser as add_sweep

    add_sweep(sub)
    add_report_parser(sub)
    _scenarios_parser(sub)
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
    if ns.command == "sweep":
        from uxo.sweep.command import main as sweep

        return sweep(ns)
    if ns.command == "report":
        return report(ns)
    if ns.command == "scenarios":
        return _list_scenarios()
    if getattr(ns, "scenario", None) is not None:
        ns.scenario = _scenario_file(ns.scenario)
        if ns.scenario is None:
            return 2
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
    inspection = Inspection(ns, cast("IO[str] | None", events), scenario.name)
    problem = inspection.start()
    if problem is not None:
        _stderr(problem)
        return 2
    try:
        status = _run(ns, scenario, cast("IO[str] | None", events), out, inspection)
    except BaseException as exc:
        if events is not None:
            sys.stdout.flush()
            why = "interrupted" if isinstance(exc, KeyboardInterrupt) else "the run was cut short"
            events.keep_partial(why)
        raise
    status = status if events is None else _close_log(events, status)
    if status != 2 and ns.command != "repl":
        inspection.linger()
    return status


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
    if ns.search_order is not None:
        scenario = replace(scenario, robot=replace(scenario.robot, search_order=ns.search_order))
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
         out: IO[str] | None = None, inspection: Inspection | None = None) -> int:
    transcript = Transcript(out)
    speed = None if ns.fast else ns.speed
    _say_what_options_do(ns, scenario, transcript)
    try:
        mission = Mission(
            scenario, line=transcript,
            events=_records(inspection.sink if inspection is not None else events, transcript,
                            ns.trace),
            kb_files=[Path(k) for k in ns.kb], speed=speed, seed=ns.seed, trace=ns.trace,
        )
    except SnepsError as err:
        _stderr(err.format())
        return 2
    if inspection is not None:
        inspection.attach(mission)
    if ns.command == "repl":
        if inspection is not None and inspection.hub is not None:
            _repl_web(mission, transcript, speed, inspection, out)
            return _ended(ns, mission, transcript)
        given = scenario.commands if ns.scenario is not None else ()
        _repl(mission, transcript, speed, prompt_to=out, commands=given)
        return _ended(ns, mission, transcript)
    commands = ns.say if getattr(ns, "say", None) else None
    if ns.map:
        _run_with_map(mission, commands, transcript.console)
    else:
        mission.run(commands)
    return _ended(ns, mission, transcript)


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
    if not console.is_terminal:
        console.line()  # the map drawn once, at the end, has no line end of its own


QUIT = ("quit", "exit", "bye")


def _repl(mission: Mission, transcript: Transcript, speed: float | None,
          prompt_to: IO[str] | None = None, commands: Sequence[str] = ()) -> int:
    """The ``: `` prompt, after the scenario's ``commands`` (each when the previous task has
    ended; one written ``@T TEXT`` at simulated time T, if the world gets there).

    With pacing on a terminal, the world goes on while you type: a sentence is taken in the middle
    of a task ("Stop.", "Why are you going to Z3?"). Read from a pipe, or with ``--fast``, each
    sentence is given once the previous task is over. On a terminal the line is edited with
    prompt_toolkit (history, completion of the lexicon's words, the world's lines printed above
    the prompt); off one, lines are read plainly.
    """
    interactive = sys.stdin.isatty()
    terminal = interactive and sys.stdout.isatty() and prompt_to is None
    warned = set(mission.scenario.warnings())
    if interactive:
        transcript.console.print(
            'Type English ("Clear the field.", "Where are you?"); "quit" or Ctrl-D to leave.'
            + (" The scenario's commands come first." if commands else "")
        )
    if interactive and not terminal:
        with contextlib.suppress(ImportError):  # line editing where prompt_toolkit cannot be
            import readline  # noqa: F401
    given, timed = _given_commands(mission, commands)
    with _terminal(transcript) if terminal else contextlib.nullcontext():
        read = _terminal_prompt(_lexicon_words(mission)) if terminal else None
        if interactive and speed is not None:
            _repl_live(mission, speed, prompt_to, read=read, given=given, timed=timed,
                           warned=warned)
        else:
            _give_all(mission, given, timed)
            while True:
                try:
                    text = (read() if read is not None
                            else _input(": " if interactive else "", prompt_to)).strip()
                except EOFError:
                    break
                except KeyboardInterrupt:
                    if read is None:
                        raise
                    continue  # Ctrl-C at the terminal prompt: the line typed is dropped
                if text.lower().rstrip(".") in QUIT:
                    break
                if text:
                    _warn_for(mission, text, warned)
                    mission.tell(text, echo=not interactive)
                    mission.run_until_quiet()
    mission.finish()
    return 0


def _repl_web(mission: Mission, transcript: Transcript, speed: float | None,
              inspection: Inspection, prompt_to: IO[str] | None) -> int:
    """``uxo repl --web``: the prompt and the page's box both tell the agent."""
    from uxo.report.live import repl_web

    assert inspection.hub is not None
    interactive = sys.stdin.isatty()
    if interactive:
        transcript.console.print('Type English here or in the page; "quit" to leave.')
    repl_web(mission, inspection.hub, speed, interactive=interactive,
             prompt=lambda: _input(": " if interactive else "", prompt_to),
             live_clock=None if speed is None else LiveClock(mission.env.now, speed))
    mission.finish()
    inspection.hub.over = True
    if inspection.page is not None:
        inspection.page.close()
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
               read: Callable[[], str] | None = None, given: list[str] | None = None,
               timed: list[int] | None = None, warned: set[str] | None = None) -> None:
    """The live prompt: the world advances with the clock while ``read`` (default: a plain
    ``input``) waits for a line in a thread of its own. The ``given`` commands are told first,
    each when the world is quiet; while ``timed`` ones are still to come, the clock runs on
    even when the agent is idle. The scenario's warnings for a line typed are given once
    (``warned``: those said already)."""
    warned = set(mission.scenario.warnings()) if warned is None else warned
    lines: queue.Queue[str | None] = queue.Queue()
    live = LiveClock(mission.env.now, speed)
    pending = given if given is not None else []
    waiting = timed if timed is not None else [0]

    def restart() -> None:
        live.restart(mission.env.now)
        sync = getattr(mission.env, "sync", None)  # the real-time environment's own clock
        if sync is not None:
            sync()

    def reader() -> None:
        while True:
            try:
                text = read() if read is not None else _input(": ", prompt_to)
            except KeyboardInterrupt:  # Ctrl-C at the prompt: the line typed is dropped
                continue
            except (EOFError, OSError):
                lines.put(None)
                return
            lines.put(text)
            if text.strip().lower().rstrip(".") in QUIT:
                return  # no prompt left open on the terminal as the command ends

    threading.Thread(target=reader, daemon=True).start()
    restart()
    while True:
        if mission.quiet() and pending:
            mission.tell(pending.pop(0))
            restart()  # understanding it took time the world did not take
            continue
        if mission.quiet() and not waiting[0]:
            text = lines.get()
            restart()
        else:
            try:
                text = lines.get(timeout=TICK)
            except queue.Empty:
                _advance(mission, live.target(), waiting)
                continue
        if text is None or text.strip().lower().rstrip(".") in QUIT:
            return
        if text.strip():
            _warn_for(mission, text.strip(), warned)
            mission.tell(text.strip(), echo=False)
            _advance(mission, live.target(), waiting)


# ---------------------------------------------------------------------- issue 18: the commands
# (kept apart from the rest to ease merging: the outcome summary and --check, what --trace,
# --seed and --map do, builtin scenarios by name, the REPL's scenario commands and its
# terminal line editing)

EPILOG = """\
commands:
  uxo demo gather|blowup      Appendix A's two demonstrations
  uxo run SCENARIO            a scenario (a .toml file or a builtin's name) and its commands
  uxo repl [SCENARIO]         type English at the ": " prompt ("Where are you?", "Stop.")
  uxo scenarios               the builtin scenarios, a line each

A run ends with a one-line summary (== STATUS: where the UXOs are, the lowest battery, the
simulated time); --check makes the exit status say the outcome: 0 done, 3 aborted,
4 incomplete. "uxo COMMAND --help" tells each command's options."""

REPL_HELP = """Type English at the ": " prompt: commands ("Clear the field.", "Go to Z3."),
knowledge ("Recharging the battery has higher priority than searching.") and questions
("Where are you?", "Why are you going to Z3?"); "Help." says what the agent can do, "quit" or
end of input leave. On a terminal the world goes on while you type (unless --fast), the line
is edited with history (up and down arrows) and completion of the agent's words (Tab), and
the agent's reports are printed above the prompt. Off a terminal (a pipe, a file) each line
is given once the previous task is over; to say something in the middle of a task from a
script, use uxo run --say "@T TEXT". A SCENARIO's commands are given first, as uxo run gives
them."""

CHECK_EXIT = {"done": 0, "aborted": 3, "incomplete": 4}


def version() -> str:
    """The installed version of ``sneps-uxo`` (its package metadata)."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as installed

    try:
        return installed("sneps-uxo")
    except PackageNotFoundError:  # pragma: no cover - a source tree not installed
        return "unknown (not installed)"


def _more_options(q: argparse.ArgumentParser) -> None:
    """The options of every command that runs the agent, beyond pacing and logging."""
    q.add_argument("--check", action="store_true",
                   help="make the exit status say the outcome: 0 done (every command's task "
                        "finished), 3 aborted, 4 incomplete")
    q.add_argument("--search-order", choices=SEARCH_ORDERS, default=None,
                   help="override the scenario's robot.search_order: nearest, sweep (from the "
                        "field's south edge) or random (drawn with the seed)")


def _scenarios_parser(sub: Any) -> None:
    sub.add_parser("scenarios", help="list the builtin scenarios, a line each",
                   description="The builtin scenarios, a line each: its name (for uxo run "
                               "NAME, uxo repl NAME) and what it shows.")


def builtin_scenarios() -> dict[str, str]:
    """The builtin scenarios: name -> what it shows (the first sentence of the file's leading
    comment), read as package data (so after a wheel install too)."""
    folder = resources.files("uxo").joinpath("scenarios")
    found: dict[str, str] = {}
    for entry in sorted(folder.iterdir(), key=lambda e: e.name):
        if entry.name.endswith(".toml") and entry.is_file():
            found[entry.name[: -len(".toml")]] = _first_sentence(entry.read_text("utf-8"))
    return found


def _first_sentence(text: str) -> str:
    """The first sentence of the comment that opens a TOML file ("" when there is none)."""
    words: list[str] = []
    for line in text.splitlines():
        if not line.startswith("#") or not line.strip("# \t"):
            break
        words.extend(line.lstrip("#").split())
    said = " ".join(words)
    end = said.find(". ")
    return said if end < 0 else said[: end + 1]


def _list_scenarios() -> int:
    found = builtin_scenarios()
    width = max(map(len, found), default=0)
    for name, what in found.items():
        sys.stdout.write(f"{name:<{width}}  {what}\n")
    return 0


def _scenario_file(given: str) -> str | None:
    """The file of a SCENARIO argument: the file itself, else the builtin of that name;
    ``None`` (said on stderr) for a name that is neither."""
    if os.path.exists(given) or os.sep in given or given.endswith(".toml"):
        return given
    entry = resources.files("uxo").joinpath("scenarios").joinpath(f"{given}.toml")
    if entry.is_file():
        return str(entry)
    _stderr(f"{given}: error: no such scenario file, nor a builtin scenario of that name: "
            f"`uxo scenarios` lists them ({', '.join(builtin_scenarios())})")
    return None


def _records(events: IO[str] | Sink | None, transcript: Transcript,
             trace: bool) -> IO[str] | Sink | None:
    """Where the run's records go: the event log; with ``--trace`` the executive's reasoning
    is printed on the transcript too (as ``; `` lines), whether or not there is a log."""
    if not trace:
        return events
    log = events if callable(events) else JsonLines(events) if events is not None else None

    def sink(record: dict[str, Any]) -> None:
        if log is not None:
            log(record)
        if record.get("type") == "trace":
            transcript("trace", f"; {record.get('text', '')}")

    return sink


def _say_what_options_do(ns: argparse.Namespace, scenario: Scenario,
                         transcript: Transcript) -> None:
    """Say, on standard error, when an option given can do nothing visible here."""
    if ns.map and not transcript.console.is_terminal:
        _stderr("uxo: --map draws the world live only on a terminal: the output is not one, so "
                "the map is drawn once, at the end")
    if ns.seed is not None and scenario.robot.search_order != "random":
        _stderr(f"uxo: note: this scenario searches in a fixed order "
                f"(search_order = \"{scenario.robot.search_order}\"): --seed drives only the "
                f"agent's choices among equal acts; --search-order random draws the order too")


def summary(status: str, world: Mapping[str, Any], capacity: float) -> str:
    """The one-line summary that ends a run's transcript: its status, where the UXOs are, the
    lowest battery level and the simulated time (``world``: :meth:`World.snapshot`)."""
    u = world["uxo"]
    flat = " (it ran flat)" if world["battery_dead"] else ""
    return (f"== {status}: of {u['total']} UXO{'s' if u['total'] != 1 else ''}, "
            f"{u['in_dropoff']} in the drop-off zone, {u['destroyed']} destroyed, "
            f"{u['in_field']} in the field, {u['held']} held; lowest battery "
            f"{world['battery_min']:.1f} of {capacity:g}{flat}; {world['t']:.1f} s simulated")


def _ended(ns: argparse.Namespace, mission: Mission, transcript: Transcript) -> int:
    """End the transcript with the summary; the exit status (by the outcome with --check)."""
    transcript("summary", summary(mission.status, mission.world.snapshot(),
                                  mission.scenario.robot.battery))
    return CHECK_EXIT.get(mission.status, 4) if ns.check else 0


def _given_commands(mission: Mission, commands: Sequence[str]) -> tuple[list[str], list[int]]:
    """The scenario's commands for the prompt: those given in turn, and a count of the timed
    ones (``@T TEXT``) still to come, each scheduled at its time."""
    given: list[str] = []
    timed = [0]

    def at(when: float, text: str) -> Generator[Any, Any, None]:
        yield mission.env.timeout(max(when - mission.env.now, 0.0))
        timed[0] -= 1
        mission.tell(text)

    for command in commands:
        when, text = timed_command(command)
        if when is None:
            given.append(text)
        else:
            timed[0] += 1
            mission.env.process(at(when, text))
    return given, timed


def _give_all(mission: Mission, given: list[str], timed: list[int]) -> None:
    """Give the scenario's commands at the plain prompt, as ``uxo run`` would."""
    for text in given:
        mission.tell(text)
        mission.run_until_quiet()
    while timed[0] and mission.env.peek() < math.inf:
        mission.step()
        mission.run_until_quiet()


def _advance(mission: Mission, until: float, timed: list[int]) -> None:
    """Run the live world up to ``until``; while timed commands are to come, through the
    instants where the agent is idle too."""
    mission.advance(until)
    while timed[0] and mission.quiet() and mission.env.peek() <= until:
        mission.step()
        mission.advance(until)


@contextlib.contextmanager
def _terminal(transcript: Transcript) -> Iterator[None]:
    """While the prompt is on the terminal, what is printed goes above it."""
    from prompt_toolkit.patch_stdout import patch_stdout

    before = transcript.console.file
    try:
        import termios

        mode: list[Any] | None = termios.tcgetattr(sys.stdin.fileno())
    except (ImportError, OSError, ValueError):  # pragma: no cover - not a POSIX terminal
        mode = None
    with patch_stdout(raw=True):
        transcript.console.file = sys.stdout
        try:
            yield
        finally:
            transcript.console.file = before
            if mode is not None:  # a prompt still open in its thread leaves the terminal raw
                with contextlib.suppress(OSError, ValueError):
                    termios.tcsetattr(sys.stdin.fileno(), termios.TCSADRAIN, mode)


def _lexicon_words(mission: Mission) -> list[str]:
    """The words the agent understands: its acts' verbs and phrases, its questions, the names
    and phrases of the run (for completion at the prompt)."""
    lexicon = mission.lexicon
    found: dict[str, None] = {}

    def add(words: Iterable[object]) -> None:
        for w in words:
            if isinstance(w, str):
                for part in w.replace(",", " ").split():
                    found.setdefault(part, None)

    for act in lexicon.acts:
        add([act.verb, *act.rest])
        for command in act.commands:
            add(command)
    for question in lexicon.questions.values():
        for ask in question.ask:
            add(ask)
    for phrase in lexicon.phrases():
        add(phrase.words)
    add(lexicon.names)
    return sorted(found, key=str.lower)


def word_completer(words: Iterable[str]) -> Completer:
    """A prompt_toolkit completer of the word being typed from ``words`` (in any case); the
    first word of the line is completed with a capital letter, as a sentence begins."""
    from prompt_toolkit.completion import Completer, Completion

    known = list(dict.fromkeys(words))

    class Words(Completer):
        def get_completions(self, document: Document,
                            complete_event: CompleteEvent) -> Iterator[Completion]:
            typed = document.get_word_before_cursor(WORD=True)
            if not typed:
                return
            first = not document.text_before_cursor[: -len(typed)].strip()
            for w in known:
                if w.lower().startswith(typed.lower()) and w.lower() != typed.lower():
                    said = w[:1].upper() + w[1:] if first else w
                    yield Completion(said, start_position=-len(typed))

    return Words()


def _terminal_prompt(words: Iterable[str], input: Any = None,
                     output: Any = None) -> Callable[[], str]:
    """A reader of lines at the ``: `` prompt with prompt_toolkit: editing, history (up and
    down arrows), completion of ``words`` (Tab). Raises EOFError at Ctrl-D, KeyboardInterrupt
    at Ctrl-C (the line is dropped)."""
    from prompt_toolkit import PromptSession
    from prompt_toolkit.history import InMemoryHistory

    session: PromptSession[str] = PromptSession(
        history=InMemoryHistory(), completer=word_completer(words), input=input, output=output,
        complete_while_typing=False,
    )

    def read() -> str:
        return session.prompt(": ")

    return read
