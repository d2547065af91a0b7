"""The ``sneps`` command: run SNePSLOG scripts, or talk to the engine at the ``: `` prompt."""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Callable, Sequence
from typing import TextIO

from .acting.checks import find_mistakes
from .collector import release
from .errors import SnepsError, internal_error, read_source
from .session import Record, Session, entry_point_acts
from .snepslog import Command
from .snepslog.common import line_ends

__all__ = ["main", "printer", "repl"]

USAGE = """\
sneps run FILE.snepslog [FILE ...] [--jsonl] [--trace] [--acts MODULE.py] [--max-steps N]
                 [--case-sensitive]             run SNePSLOG scripts
       sneps [repl] [--jsonl] [--trace] [--case-sensitive]
                                                the interactive prompt ": "
       sneps --version | --help
"""


def printer(
    jsonl: bool, with_file: bool = False, out: TextIO | None = None, err: TextIO | None = None
) -> Callable[[Record], None]:
    """A record sink printing as CONTRACT section 2 says: plain text, or JSON Lines."""

    def emit(r: Record) -> None:
        o = out if out is not None else sys.stdout
        e = err if err is not None else sys.stderr
        if jsonl:
            o.write(json.dumps(r.to_json(with_file), ensure_ascii=False) + "\n")
        else:
            for line in _text_of(r):
                o.write(line + "\n")
            said = _said_apart(r)
            if said is not None:
                e.write(said + "\n")
        o.flush()

    return emit


def _world_printer(emit: Callable[[Record], None], jsonl: bool) -> Callable[[Record], None]:
    """``emit``, and print a simulated body's lines as plain text.

    The ``world`` lines go between asterisks and a mistake's warning at its
    ``FILE:LINE:COL`` (sneps.simrun, checks).
    """
    if jsonl:
        return emit

    def text(r: Record) -> None:
        if r.type == "world":
            sys.stdout.write(f"**{r.text}**\n")
        elif r.type == "warning" and "column" in r.extra and r.file:
            sys.stderr.write(f"{r.file}:{r.line}:{r.extra['column']}: warning: {r.message}\n")
        else:
            emit(r)

    return text


def _text_of(r: Record) -> list[str]:
    """The lines a record prints on standard output as plain text."""
    if r.lines is not None:  # issue 15: as SNePS 2.8 prints it (wff names, supports)
        return list(r.lines)
    if r.type in ("message", "say"):
        return [r.text or ""]
    if r.type == "answer":
        return list(r.answers or ())
    if r.type == "listing":
        return list(r.wffs or ())
    if r.type in ("contradiction", "culprit"):  # SNeBR
        return [r.text] if r.text else []
    if r.type in ("trace", "decision"):
        return [f"; {r.text}"]
    return []


def _said_apart(r: Record) -> str | None:
    """What a record prints on standard error as plain text (warnings, SNeBR's reports)."""
    if r.lines is not None:
        return None
    if r.type in ("contradiction", "culprit") and r.message:
        where = f"{r.file}:{r.line}: " if r.file and r.line else ""
        return f"{where}{r.message}"
    if r.type == "warning":
        where = f"{r.file}:{r.line}: " if r.file and r.line else (f"{r.line}: " if r.line else "")
        return f"{where}warning: {r.message}"
    return None


def run_files(
    paths: Sequence[str], jsonl: bool, trace: bool, acts: Sequence[str] = (),
    max_steps: int | None = None, case_sensitive: bool = False,
) -> int:
    """``sneps run``: parse every file first (all or nothing), then run them in order.

    ``acts`` are Python module files registering primitive acts (with those of the installed
    ``sneps.acts`` entry points); ``max_steps`` bounds the acts performed in one instant;
    ``case_sensitive`` keeps ``socrates`` and ``Socrates`` apart (SNePS 2.8 reads them as
    one symbol, and so does ``sneps`` by default).
    """
    from .simrun import load_acts_module, simulate  # issue 16: a simulated body, if given

    body = None
    try:
        table = entry_point_acts()
        for module in acts:
            loaded = load_acts_module(module)
            table.update(loaded.acts)
            body = loaded.body or body
    except SnepsError as exc:
        sys.stderr.write(f"error: {exc.message}\n")
        return 2
    except (OSError, ImportError, SyntaxError) as exc:
        sys.stderr.write(f"error: --acts: cannot load {exc}\n")
        return 2
    session = Session(
        _world_printer(printer(jsonl, with_file=len(paths) > 1), jsonl),
        trace=trace,
        acts=table,
        max_steps=max_steps,
        fold_case=not case_sensitive,
    )
    parsed = []
    for path in paths:
        try:
            text = read_source(path)
            parsed.append((path, session.parse(text, path)))
        except SnepsError as exc:
            sys.stderr.write(exc.located(path).format() + "\n")
            return 2
    # ---- issue 16 (agent-checks): mistakes seen before anything runs; a simulated body
    for path, commands in parsed:
        for m in find_mistakes(path, commands):
            session.emit(
                Record("warning", m.line, path, message=m.message, extra={"column": m.column})
            )
    if body is not None:
        try:
            simulate(session, body)
        except SnepsError as exc:
            sys.stderr.write(f"error: {exc.message}\n")
            return 2
    # ---- end issue 16
    release()  # the collector (sneps.collector): the set-up is over, the run begins
    for path, commands in parsed:
        session.run(commands, path)
    return 0


def _line_editing() -> None:
    """Line editing and history at an interactive prompt, where Python has them."""
    try:
        import readline  # noqa: F401
    except ImportError:  # pragma: no cover
        pass


def _say_error(parse_buffer: Callable[[], object]) -> None:
    """Parse what is left at the end of the input, saying what is wrong with it."""
    try:
        parse_buffer()
    except SnepsError as exc:
        sys.stderr.write(exc.format() + "\n")


class _Input:
    """The prompt's input.

    Its lines, counted (errors and records say where), echoed when it is not a terminal.
    """

    def __init__(self, inp: TextIO, out: TextIO) -> None:
        self.inp, self.out = inp, out
        self.interactive = inp.isatty()
        self.lineno = 0

    def readline(self) -> str:
        line = self.inp.readline()
        if line:
            self.lineno += 1
            if not self.interactive:
                self.out.write(line if line.endswith("\n") else line + "\n")
        return line

    def ask(self, question: str) -> str | None:
        """SNeBR's question to the user (manual belief revision), answered on the next line.

        ``None`` at the end of the input (SNeBR then revises automatically).
        """
        self.out.write(question + "\n=><= ")
        self.out.flush()
        answer = self.readline()
        if not answer:
            self.out.write("\n")
            return None
        return answer.strip() or None


def _complete(
    parse_buffer: Callable[[], list[Command]], buffer: str, first: int
) -> list[Command] | None:
    """The prompt's commands, or None while they go on.

    They go on when the input ends in the middle of a command, or when its last line ends
    with a backslash.
    """
    try:
        commands = parse_buffer()
    except SnepsError as exc:
        if "end of input" in exc.message:
            return None
        raise
    return None if _continued(buffer, commands, first) else commands


def _continued(buffer: str, commands: list[Command], first: int) -> bool:
    """Whether the last line of ``buffer`` ends with a backslash that continues it.

    ``buffer`` holds the input's lines from ``first`` on, and ``commands`` are parsed from
    it: a command may go on on the next line.
    """
    if not buffer.endswith("\n") or not buffer.rstrip("\r\n").rstrip(" \t").endswith("\\"):
        return False
    end = 0
    if commands:  # the end of the last command: a backslash after it, not in a comment
        last = commands[-1]
        lines = buffer.split("\n")
        end = sum(len(x) + 1 for x in lines[: last.line - first]) + last.column - 1
        end += len(last.text)
    last_line = buffer.rfind("\n", 0, len(buffer.rstrip("\r\n"))) + 1
    return not line_ends(buffer, max(end, last_line), len(buffer))


def repl(
    session: Session | None = None, stdin: TextIO | None = None, out: TextIO | None = None,
    jsonl: bool = False, trace: bool = False, case_sensitive: bool = False,
) -> int:
    """The ``: `` prompt.

    A command may span lines; ``exit``, ``quit`` or end of input leave. Manual belief
    revision asks its questions here. ``case_sensitive`` as for :func:`run_files`.
    """
    release()  # the collector (sneps.collector): the prompt's work begins
    o = out if out is not None else sys.stdout
    src = _Input(stdin if stdin is not None else sys.stdin, o)
    if session is None:
        session = Session(printer(jsonl, out=o), trace=trace, fold_case=not case_sensitive)
    if src.interactive:
        _line_editing()
    if session.ask_user is None:
        session.ask_user = src.ask
    buffer = ""

    def first_line() -> int:
        return src.lineno - buffer.count("\n") + (1 if buffer.endswith("\n") else 0)

    def parse_buffer() -> list[Command]:
        # Parsed at its own lines of the input, so that errors and records say where.
        return session.parse("\n" * (first_line() - 1) + buffer, "<stdin>")


    while True:
        o.write(("*: " if session.inconsistent() else ": ") if not buffer else "  ")
        o.flush()
        try:
            line = src.readline()
        except KeyboardInterrupt:
            o.write("\n")
            buffer = ""
            continue
        if not line:
            o.write("\n")
            if buffer.strip():  # the input ended in the middle of a command: say so
                _say_error(parse_buffer)
            return 0
        if not buffer and line.strip() in ("exit", "quit", "lisp", "exit.", "quit."):
            return 0
        buffer += line
        if not buffer.strip():
            buffer = ""
            continue
        try:
            commands = _complete(parse_buffer, buffer, first_line())
        except SnepsError as exc:
            sys.stderr.write(exc.format() + "\n")
            buffer = ""
            continue
        if commands is None:
            continue
        buffer = ""
        try:
            session.run(commands, "<stdin>")  # named as its errors are: <stdin>:LINE:
        except KeyboardInterrupt:
            o.write("interrupted\n")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``sneps`` console script."""
    try:
        return _main(argv)
    except BrokenPipeError:  # the reader went away (``sneps run f | head``)
        try:
            sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - silence the final flush
        except OSError:  # pragma: no cover
            pass
        return 0
    except KeyboardInterrupt:
        sys.stderr.write("interrupted\n")
        return 130
    except RecursionError:
        sys.stderr.write("error: a term, rule or plan is nested too deeply to be carried out\n")
        return 2
    except Exception as exc:  # a bug of ours: said in one line, no traceback
        return internal_error("sneps", exc)


_PROMPT_FLAGS = ("--jsonl", "--trace", "--case-sensitive")


def _main(argv: Sequence[str] | None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if not args:
        return repl()
    if all(a in _PROMPT_FLAGS for a in args):  # the prompt, with run's options
        return repl(jsonl="--jsonl" in args, trace="--trace" in args,
                    case_sensitive="--case-sensitive" in args)
    parser, run = _parser()
    ns = parser.parse_args(args)
    if ns.command != "run":
        release()
    if ns.command == "repl":
        return repl(jsonl=ns.jsonl, trace=ns.trace, case_sensitive=ns.case_sensitive)
    if ns.max_steps is not None and ns.max_steps < 1:
        run.error("--max-steps takes a positive number")
    return run_files(ns.files, ns.jsonl, ns.trace, ns.acts, ns.max_steps, ns.case_sensitive)


def version() -> str:
    """The installed version of the ``sneps-uxo`` distribution (its package metadata)."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as installed

    try:
        return installed("sneps-uxo")
    except PackageNotFoundError:  # pragma: no cover - run from a source tree not installed
        return "unknown (not installed)"


def _parser() -> tuple[argparse.ArgumentParser, argparse.ArgumentParser]:
    """The ``sneps`` command line, and its ``run`` subcommand (issue 18: clean usage texts)."""
    parser = argparse.ArgumentParser(
        prog="sneps", usage=USAGE.rstrip(),
        description="SNePS in Python: run SNePSLOG scripts, or type SNePSLOG at the \": \" "
                    "prompt (the default, with no command).",
        epilog="At the prompt a command may span lines; \"exit\", \"quit\" or end of input "
               "(Ctrl-D) leave. \"sneps COMMAND --help\" tells more of each command.",
    )
    parser.add_argument("--version", action="version", version=f"sneps {version()}")
    sub = parser.add_subparsers(dest="command", required=True, prog="sneps", metavar="COMMAND")
    run = sub.add_parser(
        "run", help="run SNePSLOG scripts", description="Run SNePSLOG scripts: every file is "
        "parsed first (a malformed one is refused whole: FILE:LINE:COL: error:, exit 2), then "
        "they run in order, printing what SNePS 2.8 prints for each command.")
    run.add_argument("files", nargs="+", metavar="FILE", help="a SNePSLOG script (.snepslog)")
    run.add_argument("--acts", action="append", default=[], metavar="MODULE.py",
                     help="a Python module file that registers primitive acts (ACTS)")
    run.add_argument("--max-steps", type=int, default=None, metavar="N",
                     help="the most acts performed in one instant")
    prompt = sub.add_parser(
        "repl", help="the interactive prompt (the same as sneps with no command)",
        description="Type SNePSLOG at the \": \" prompt; a command may span lines; \"exit\", "
                    "\"quit\" or end of input leave.")
    for q in (run, prompt):
        q.add_argument("--jsonl", action="store_true", help="one JSON object a line")
        q.add_argument("--trace", action="store_true", help="show what is told and derived")
        q.add_argument("--case-sensitive", action="store_true",
                       help="keep socrates and Socrates apart (SNePS 2.8 reads them as one)")
    return parser, run


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
