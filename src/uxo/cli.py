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
import math
import os
import re
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import replace
from importlib import resources
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, cast

from sneps.agent import JsonLines, Sink, voiced
from sneps.collector import release
from sneps.errors import SnepsError, internal_error, read_source
from uxo.eventlog import EventLog, open_log, same_file
from uxo.mission import Mission
from uxo.report.commands import Inspection, add_report_parser, add_run_options, report
from uxo.world import Scenario, builtin_scenario, builtin_scenario_path, load_scenario
from uxo.world.errors import printable
from uxo.world.scenario import SEARCH_ORDERS, timed_command_error

if TYPE_CHECKING:
    from rich.console import Console

__all__ = ["main"]

DEMOS = {"gather": "appendix-a-gather", "blowup": "appendix-a-blowup"}
REPL_WORLD = DEMOS["blowup"]
"""The world of ``uxo repl`` with no scenario: Appendix A's map, with a charge delay the robot
can hide in (in the gathering demonstration's, a blow-up catches it in its own blast)."""
DEFAULT_SPEED = 25.0

STYLES = {"world": "cyan", "input": "bold", "warning": "yellow", "agent": "", "trace": "dim",
          "summary": "bold"}


# Text that rich's console would print otherwise than as it is: markup or an escape, or
# what may be an emoji's code (``:smile:``; rich's own pattern matches only within these).
_NOT_PLAIN = re.compile(r"[\[\\]|:[^\s:]+:")


class Transcript:
    """Prints the transcript: plain text, with colours on a terminal.

    Off a terminal, a line that rich would print as it is is written without rich's console,
    which is made (and imported) only when a line needs it, or its user does
    (:attr:`console`): what is printed is the same either way.
    """

    def __init__(self, out: IO[str] | None = None) -> None:
        self._stream = out if out is not None else sys.stdout
        self._console: Console | None = None
        self._plain = _plainly_written(self._stream)
        self.color = not self._plain and self.console.is_terminal

    @property
    def console(self) -> Console:
        """The rich console of the transcript; once it is made, every line goes through it."""
        if self._console is None:
            from rich.console import Console

            self._console = Console(file=self._stream, highlight=False, soft_wrap=True)
        return self._console

    def __call__(self, kind: str, text: str) -> None:
        text = printable(voiced(kind, text))
        if self._console is None and self._plain and not _NOT_PLAIN.search(text):
            self._write(text + "\n")
            return
        from rich.markup import escape

        if self.color and STYLES.get(kind):
            self.console.print(f"[{STYLES[kind]}]{escape(text)}[/]")
        else:
            self.console.print(escape(text))

    def _write(self, text: str) -> None:
        """Write and flush as rich's console does (a closed pipe ends the process alike)."""
        try:
            try:
                self._stream.write(text)
            except UnicodeEncodeError as error:
                error.reason = (f"{error.reason}\n*** You may need to add PYTHONIOENCODING=utf-8 "
                                f"to your environment ***")
                raise
            self._stream.flush()
        except BrokenPipeError:
            self.console.on_broken_pipe()


def _plainly_written(stream: IO[str]) -> bool:
    """Whether rich's console would surely take ``stream`` for no terminal.

    Not a terminal, and nothing in the environment that makes rich decide otherwise
    (``TTY_COMPATIBLE``, ``FORCE_COLOR``, a notebook); when in doubt, ``False``: rich decides.
    """
    if "TTY_COMPATIBLE" in os.environ or "FORCE_COLOR" in os.environ or "IPython" in sys.modules:
        return False
    isatty = getattr(stream, "isatty", None)
    try:
        return isatty is not None and not isatty()
    except ValueError:
        return False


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


def _parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The ``uxo`` command line.

    With ``argv``, the options of only the commands it names are added (each command's
    parser is used alone, and the top level's help and errors name the commands only):
    a run does not pay for building the options of every other command.
    """
    named = None if argv is None else set(argv)

    def wanted(command: str) -> bool:
        return named is None or command in named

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
    if wanted("demo"):
        demo.add_argument("which", choices=sorted(DEMOS))
        pacing(demo)
    run = sub.add_parser("run", help="run a scenario",
                         description="Run a scenario: give the agent its commands (or --say's), "
                                     "each when the previous task has ended, and end with a "
                                     "summary of the outcome.")
    if wanted("run"):
        run.add_argument("scenario", metavar="SCENARIO",
                         help="a scenario file (.toml), or the name of a builtin scenario "
                              "(uxo scenarios lists them)")
        run.add_argument("--say", metavar="TEXT", action="append", type=_sentence,
                         help="an English command (repeatable; replaces the scenario's "
                              "commands); \"@T TEXT\" is said at simulated time T; a TEXT that "
                              "begins with '-' is written --say=-TEXT")
        pacing(run)
    repl = sub.add_parser("repl", help='type English at the ": " prompt',
                          description=REPL_HELP)
    if wanted("repl"):
        repl.add_argument("scenario", metavar="SCENARIO", nargs="?",
                          help="a scenario file or a builtin's name, whose commands are given "
                               "first (default: the world of Appendix A, with no command)")
        pacing(repl)
    from uxo.sweep.options import add_parser as add_sweep

    add_sweep(sub, options=wanted("sweep"))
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
    ns = _parser(argv).parse_args(argv)
    if ns.command not in ("demo", "run", "repl"):
        release()  # the collector (sneps.collector): no run to set up, the work begins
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
    events: EventLog | None = None
    if ns.events:
        try:
            events = open_log(ns.events)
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
            if same_file(ns.events, path):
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


def _close_log(events: EventLog, status: int) -> int:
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
    release()  # the collector (sneps.collector): the run begins
    if ns.command == "repl":
        from uxo.repl import repl, repl_web  # not imported by a run that does not use it

        if inspection is not None and inspection.hub is not None:
            repl_web(mission, transcript, speed, inspection, out)
            return _ended(ns, mission, transcript)
        given = scenario.commands if ns.scenario is not None else ()
        repl(mission, transcript, speed, prompt_to=out, commands=given)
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
    """The builtin scenarios.

    Name -> what it shows (the first sentence of the file's leading comment), read as
    package data (so after a wheel install too).
    """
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
    """The file of a SCENARIO argument.

    The file itself, else the builtin of that name; ``None`` (said on stderr) for a name
    that is neither.
    """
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
    """Where the run's records go.

    The event log; with ``--trace`` the executive's reasoning is printed on the transcript
    too (as ``; `` lines), whether or not there is a log.
    """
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
    """The one-line summary that ends a run's transcript.

    Its status, where the UXOs are, the lowest battery level and the simulated time
    (``world``: :meth:`World.snapshot`).
    """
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

