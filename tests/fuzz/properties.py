"""Running ``sneps run`` and ``uxo run`` on generated input, and what every run must satisfy.

A :class:`Case` is a command line and the files it names; :func:`run_in_process` runs it by
calling ``sneps.cli.main`` or ``uxo.cli.main`` with stdout and stderr captured (fast), and
:func:`run_in_subprocess` in a child Python with a memory limit (for the memory and hang
properties, where a runaway must not take the test process with it).

The checks raise a :class:`PropertyFailed` subclass, one class per kind of failure, so that
hypothesis shrinks each kind of failure on its own.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType

# A message the user can act on: ``FILE:LINE[:COL]: error: ...`` or ``FILE: error: ...`` (for
# a usage error, argparse's ``PROG: error: ...``).
LOCATED = re.compile(r"^(?:[^\n:]+|<[^\n>]+>)(?::\d+(?::\d+)?)?: error: \S", re.MULTILINE)
TRACEBACK = "Traceback (most recent call last)"
ROOT = Path(__file__).resolve().parents[2]


class PropertyFailed(AssertionError):
    """A run broke one of the contract's promises; ``case`` is the run."""

    case: Case | None = None


@contextlib.contextmanager
def about(case: Case) -> Iterator[None]:
    """A ``PropertyFailed`` raised inside is marked as a failure of ``case``."""
    try:
        yield
    except PropertyFailed as exc:
        exc.case = case
        raise


class InternalError(PropertyFailed):
    """Exit status 1, or ``internal error`` on stderr: input of the user reached a bug."""


class TracebackShown(PropertyFailed):
    """A Python traceback reached the user, or an exception escaped ``main``."""


class UnlocatedError(PropertyFailed):
    """Exit status 2 with no ``FILE[:LINE[:COL]]: error:`` line on stderr."""


class BadExit(PropertyFailed):
    """An exit status other than 0 and 2."""


class TooSlow(PropertyFailed):
    """The run took longer than its wall-clock limit."""


class TooBig(PropertyFailed):
    """The run used more memory than its limit."""


class EventLogBroken(PropertyFailed):
    """The event log breaks one of its invariants."""


class NotReplayable(PropertyFailed):
    """Running the same scenario with the same seed again gave another event log."""


class Refused(PropertyFailed):
    """A scenario the schema allows was refused."""


class Unprintable(PropertyFailed):
    """A control character of the input reached the transcript raw."""


@dataclass
class Case:
    """A command line (``program`` and ``args``) run in a directory holding ``files``."""

    program: str  # "sneps" or "uxo"
    args: list[str]
    files: dict[str, bytes] = field(default_factory=dict)
    note: str = ""

    def command(self) -> str:
        """The command line, quoted for a POSIX shell."""
        import shlex

        return shlex.join([self.program, *self.args])


@dataclass
class Outcome:
    """How one run of a command went: its exit code, its output and its time."""

    code: int
    out: str
    err: str
    seconds: float
    timed_out: bool = False
    escaped: str | None = None  # an exception that escaped main(), formatted
    max_rss_mib: float | None = None
    events: bytes | None = None


class _Timeout(BaseException):
    """Raised by the wall-clock alarm.

    A BaseException, so that ``except Exception`` in the commands does not take it for a bug of
    theirs.
    """


@contextlib.contextmanager
def _alarm(seconds: float) -> Iterator[list[bool]]:
    """Stop the run after ``seconds`` of CPU time, or four times as long by the wall clock.

    A runaway computes; a loaded machine does not make a slow run of it. The wall clock catches a
    run that waits forever.
    """
    fired = [False]

    def ring(signum: int, frame: FrameType | None) -> None:
        fired[0] = True
        raise _Timeout

    old = {sig: signal.signal(sig, ring) for sig in (signal.SIGALRM, signal.SIGPROF)}
    signal.setitimer(signal.ITIMER_PROF, seconds)
    signal.setitimer(signal.ITIMER_REAL, 4 * seconds)
    try:
        yield fired
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.setitimer(signal.ITIMER_REAL, 0)
        for sig, handler in old.items():
            signal.signal(sig, handler)


@contextlib.contextmanager
def _workdir(case: Case) -> Iterator[Path]:
    with tempfile.TemporaryDirectory(prefix="fuzz-") as d:
        where = Path(d)
        for name, data in case.files.items():
            (where / name).write_bytes(data)
        old = os.getcwd()
        os.chdir(where)
        try:
            yield where
        finally:
            os.chdir(old)


def _main(program: str):  # type: ignore[no-untyped-def]
    if program == "sneps":
        from sneps.cli import main
    else:
        from uxo.cli import main
    return main


def run_in_process(case: Case, limit: float, events: str | None = None) -> Outcome:
    """Run ``case`` by calling the command's ``main`` here, within ``limit`` s of CPU time.

    And within four times that of wall clock. ``events`` names the event-log file of the case, read
    back into the outcome.
    """
    main = _main(case.program)
    out, err = io.StringIO(), io.StringIO()
    escaped = None
    code = 0
    start = time.monotonic()
    with _workdir(case) as where:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), \
                _alarm(limit) as fired:
            try:
                code = main(list(case.args))
            except SystemExit as exc:  # argparse's usage errors and --help
                code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
            except _Timeout:
                pass
            except BaseException as exc:
                escaped = "".join(traceback.format_exception(exc))
        log = where / events if events else None
        data = log.read_bytes() if log is not None and log.is_file() else None
    return Outcome(code, out.getvalue(), err.getvalue(), time.monotonic() - start,
                   timed_out=fired[0], escaped=escaped, events=data)


_CHILD = """\
import resource, sys
limit = int(sys.argv[1])
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
if sys.argv[2] == "sneps":
    from sneps.cli import main
else:
    from uxo.cli import main
try:
    code = main(sys.argv[3:])
finally:
    sys.stdout.flush()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    sys.stderr.write(f"\\n@@fuzz-maxrss-kib {peak}\\n")
sys.exit(code)
"""
_RSS = re.compile(r"\n@@fuzz-maxrss-kib (\d+)\n\Z")


def run_in_subprocess(case: Case, limit: float, memory_mib: int) -> Outcome:
    """Run ``case`` in a child Python killed after ``limit`` seconds, its memory limited.

    The address space is limited to twice ``memory_mib`` MiB and 512 MiB more, for the interpreter's
    own mappings: a runaway gets a MemoryError instead of the machine's memory. The outcome says the
    child's peak resident memory, which :func:`check_memory` holds to ``memory_mib``.
    """
    start = time.monotonic()
    env = dict(os.environ)
    env.pop("SNEPS_DEBUG", None)
    env.pop("UXO_DEBUG", None)
    with _workdir(case) as where:
        proc = subprocess.Popen(
            [sys.executable, "-c", _CHILD, str((2 * memory_mib + 512) << 20), case.program,
             *case.args],
            cwd=where, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env,
            start_new_session=True,
        )
        timed_out = False
        try:
            out, err = proc.communicate(timeout=limit)
        except subprocess.TimeoutExpired:
            timed_out = True
            os.killpg(proc.pid, signal.SIGKILL)
            out, err = proc.communicate()
    text = err.decode("utf-8", "replace")
    m = _RSS.search(text)
    rss = int(m.group(1)) / 1024 if m else None  # the child's own peak, when it got to say it
    if m:
        text = text[: m.start()]
    return Outcome(proc.returncode, out.decode("utf-8", "replace"), text,
                   time.monotonic() - start, timed_out=timed_out, max_rss_mib=rss)


# ------------------------------------------------------------------ the checks


def _show(o: Outcome) -> str:
    err = o.err if len(o.err) < 1500 else o.err[:700] + "\n[...]\n" + o.err[-700:]
    return f"exit {o.code} after {o.seconds:.1f} s; stderr:\n{err}"


def located(case: Case, err: str) -> bool:
    """Whether ``err`` says where the problem is.

    A line ``FILE[:LINE[:COL]]: error: ...`` naming a file of the case's command line, or a usage
    error of the command line itself (argparse's ``usage: ...`` then ``PROG: error: ...``).
    """
    if err.startswith("usage: ") and LOCATED.search(err):
        return True
    names = [a for a in case.args if not a.startswith("-")] + list(case.files)
    names += [a.split("=", 1)[1] for a in case.args if a.startswith("--") and "=" in a]
    for m in LOCATED.finditer(err):
        where = err[m.start():err.index(": error:", m.start())]
        if re.sub(r"(?::\d+){1,2}\Z", "", where) in names:
            return True
    return False


def check_exit(o: Outcome, limit: float, case: Case | None = None) -> None:
    """Exit 0, or 2 with a located message (naming a file of ``case``).

    Never 1, an internal error or a traceback; and within the wall-clock limit.
    """
    if o.timed_out:
        raise TooSlow(f"still running after {limit:g} s of CPU time (or {4 * limit:g} s of "
                      "wall clock)")
    if o.escaped is not None:
        raise TracebackShown(f"an exception escaped main():\n{o.escaped[-2000:]}")
    if TRACEBACK in o.err:
        raise TracebackShown(f"a traceback reached stderr: {_show(o)}")
    if "internal error" in o.err or o.code == 1:
        raise InternalError(_show(o))
    if o.code == 2:
        if not (LOCATED.search(o.err) if case is None else located(case, o.err)):
            raise UnlocatedError(f"exit 2 without FILE[:LINE[:COL]]: error: {_show(o)}")
        return
    if o.code != 0:
        raise BadExit(_show(o))


def check_memory(o: Outcome, memory_mib: int) -> None:
    """Within ``memory_mib`` MiB: the child was neither killed nor out of memory."""
    if "MemoryError" in o.err or (o.max_rss_mib or 0) > memory_mib or o.code in (-9, 137):
        raise TooBig(f"peak {o.max_rss_mib or 0:.0f} MiB (limit {memory_mib} MiB); {_show(o)}")


def check_events(log: bytes | None, uxos: int) -> list[dict[str, object]]:
    """The event log's invariants.

    JSON Lines, every record with ``t`` and ``type``; ``t`` never goes back; exactly one ``end``
    record, the last; its UXO counts add up to the total, which is the scenario's number of UXOs
    (``uxos``, when known: not negative).
    """
    if log is None:
        raise EventLogBroken("the run exited 0 but wrote no event log")
    try:
        text = log.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise EventLogBroken(f"the log is not UTF-8: {exc}") from None
    if not text.endswith("\n"):
        raise EventLogBroken("the log does not end with a newline")
    records: list[dict[str, object]] = []
    last_t = float("-inf")
    for n, line in enumerate(text.split("\n")[:-1], 1):
        try:
            r = json.loads(line)
        except ValueError as exc:
            raise EventLogBroken(f"line {n} is not JSON ({exc}): {line[:200]!r}") from None
        if not isinstance(r, dict) or "t" not in r or "type" not in r:
            raise EventLogBroken(f"line {n} lacks t or type: {line[:200]!r}")
        t = r["t"]
        if not isinstance(t, (int, float)) or t != t:
            raise EventLogBroken(f"line {n}: t is not a number: {line[:200]!r}")
        if t < last_t:
            raise EventLogBroken(f"line {n}: t goes back from {last_t} to {t}")
        last_t = t
        records.append(r)
    ends = [i for i, r in enumerate(records) if r["type"] == "end"]
    if len(ends) != 1 or ends[0] != len(records) - 1:
        raise EventLogBroken(f"{len(ends)} end records, at lines {[i + 1 for i in ends]} "
                             f"of {len(records)}: there must be one, the last")
    end = records[-1]
    u = end.get("uxo")
    if not isinstance(u, dict):
        raise EventLogBroken(f"the end record has no uxo counts: {end}")
    parts = sum(int(u.get(k, 0)) for k in ("in_dropoff", "destroyed", "in_field", "held"))
    if parts != u.get("total") or (uxos >= 0 and u.get("total") != uxos):
        raise EventLogBroken(f"UXOs not conserved: the scenario has {uxos}, the end record "
                             f"says {u}")
    if end.get("status") not in ("done", "aborted", "incomplete"):
        raise EventLogBroken(f"the end record's status is {end.get('status')!r}")
    return records


def check_replay(first: bytes | None, second: bytes | None) -> None:
    """The same scenario and seed give a byte-identical log."""
    if first != second:
        a = (first or b"").split(b"\n")
        b = (second or b"").split(b"\n")
        i = next(
            (k for k, (x, y) in enumerate(zip(a, b, strict=False)) if x != y), min(len(a), len(b))
        )
        raise NotReplayable(f"the replay differs from line {i + 1}: "
                            f"{a[i][:200] if i < len(a) else b'<end>'!r} vs "
                            f"{b[i][:200] if i < len(b) else b'<end>'!r}")


_RAW_CONTROL = re.compile(r"[\x00-\x08\x0b-\x1f\x7f\x9b]")


def check_printable(o: Outcome) -> None:
    """No control character (an escape sequence: clear-screen, a title) reaches the transcript raw.

    What the input said is printed escaped.
    """
    m = _RAW_CONTROL.search(o.out) or _RAW_CONTROL.search(o.err)
    if m:
        where = o.out if _RAW_CONTROL.search(o.out) else o.err
        line = where[where.rfind("\n", 0, m.start()) + 1:where.find("\n", m.start())]
        raise Unprintable(f"raw {m.group()!r} in the output: {line[:200]!r}")


# ------------------------------------------------------------------ whole properties

@dataclass(frozen=True)
class Limits:
    """The time and memory limits of a run.

    Seconds per in-process run (CPU time; four times that of wall clock), wall-clock seconds per
    subprocess run, and MiB per subprocess.
    """

    seconds: float = 20.0
    subprocess_seconds: float = 60.0
    memory_mib: int = 600


def sneps_case(script: bytes | str, jsonl: bool = False, trace: bool = False) -> Case:
    """``sneps run input.snepslog`` on ``script``."""
    data = script.encode("utf-8") if isinstance(script, str) else script
    args = (
        ["run", "input.snepslog"] + (["--jsonl"] if jsonl else []) + (["--trace"] if trace else [])
    )
    return Case("sneps", args, {"input.snepslog": data})


def uxo_case(scenario: bytes | str, say: Sequence[str] = (), kb: bytes | None = None,
             seed: int | None = None, events: bool = True) -> Case:
    """The case ``uxo run scenario.toml --fast``, with its options.

    The options: ``[--events events.jsonl] [--say=TEXT]... [--kb kb.snepslog]``.
    """
    data = scenario.encode("utf-8") if isinstance(scenario, str) else scenario
    args = ["run", "scenario.toml", "--fast"]
    files = {"scenario.toml": data}
    if events:
        args += ["--events", "events.jsonl"]
    args += [f"--say={s}" for s in say]
    if kb is not None:
        files["kb.snepslog"] = kb
        args += ["--kb", "kb.snepslog"]
    if seed is not None:
        args += ["--seed", str(seed)]
    return Case("uxo", args, files)


def exits_cleanly(case: Case, limits: Limits) -> Outcome:
    """The run exits 0, or 2 with a located message, in time."""
    with about(case):
        o = run_in_process(
            case, limits.seconds, "events.jsonl" if "--events" in case.args else None
        )
        check_exit(o, limits.seconds, case)
        return o


def stays_bounded(case: Case, limits: Limits) -> Outcome:
    """In a child process: in time, within memory, and exit 0 or a located 2."""
    with about(case):
        o = run_in_subprocess(case, limits.subprocess_seconds, limits.memory_mib)
        if o.timed_out:
            raise TooSlow(f"killed after {limits.subprocess_seconds:g} s (wall clock)")
        check_memory(o, limits.memory_mib)
        check_exit(o, limits.subprocess_seconds, case)
        return o


def keeps_its_log(case: Case, uxos: int, limits: Limits, replay: bool = True) -> Outcome:
    """The run exits cleanly.

    When it ran (exit 0) its event log keeps its invariants, and the same run again gives the same
    log byte for byte.
    """
    with about(case):
        o = exits_cleanly(case, limits)
        if o.code == 0:
            check_events(o.events, uxos)
            if replay:
                again = run_in_process(case, limits.seconds, "events.jsonl")
                check_exit(again, limits.seconds, case)
                check_replay(o.events, again.events)
        return o


def runs(case: Case, uxos: int, limits: Limits) -> Outcome:
    """A scenario the schema allows is run (exit 0), and keeps its log."""
    with about(case):
        o = keeps_its_log(case, uxos, limits)
        if o.code != 0:
            raise Refused(f"a scenario the schema allows was refused: {_show(o)}")
        return o

