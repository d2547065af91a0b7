"""Running a demo through a session and collecting what it printed, command by command."""

from __future__ import annotations

import io
import signal
from collections.abc import Sequence
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING, Any

from .demo import DemoCommand
from .transcript import _NOISE, Printed, Wff, parse_wff_line

if TYPE_CHECKING:
    from ..session import Session


class _Timeout(Exception):
    pass


def _on_alarm(signum: int, frame: FrameType | None) -> None:
    raise _Timeout()


def run_sneps(
    path: Path, text: str, seconds: float = 60.0, commands: Sequence[DemoCommand] | None = None,
    unparsed: dict[int, str] | None = None,
) -> tuple[dict[int, Printed], str]:
    """Run a demo through a :class:`~sneps.session.Session`.

    What it printed for the command beginning on each line, and the error that stopped it (``""`` if
    none).

    With ``commands`` (the lenient measure), each command is parsed and run alone, and one
    that ``sneps`` cannot parse is passed over (its line and error go in ``unparsed``).
    """
    from ..cli import printer
    from ..errors import SnepsError
    from ..session import Record, Session

    printed: dict[int, Printed] = {}

    def emit(r: Record) -> None:
        if r.type in ("trace", "decision", "warning") or r.line is None:
            return
        out, err = io.StringIO(), io.StringIO()
        printer(False, out=out, err=err)(r)
        _collect(printed.setdefault(r.line, Printed()), out.getvalue(),
                 r.type in ("answer", "listing"))

    session = Session(emit)
    use_alarm = hasattr(signal, "setitimer") and _main_thread()
    old: Any = None
    if use_alarm:
        old = signal.signal(signal.SIGALRM, _on_alarm)
        signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        if commands is None:
            try:
                parsed = session.parse(text, str(path))
            except SnepsError as exc:
                return {}, exc.located(str(path)).format().splitlines()[0]
            session.run(parsed, str(path))
        else:
            _run_one_by_one(session, path, commands, unparsed)
    except _Timeout:
        return printed, f"stopped after {seconds:g} s"
    except RecursionError:
        return printed, "too deeply nested for Python's stack"
    except Exception as exc:
        return printed, f"internal error: {type(exc).__name__}: {exc}"
    finally:
        if use_alarm:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, old)
    return printed, ""


def _collect(p: Printed, text: str, is_terms: bool) -> None:
    """Sort what ``sneps`` printed for one command into wffs, plain lines and contradictions."""
    for line in text.splitlines():
        if not line.strip() or any(n.match(line) for n in _NOISE):
            continue
        w = parse_wff_line(line)
        if w is not None:
            p.wffs.append(w)
        elif is_terms:
            p.wffs.append(Wff(line.strip()))
        elif "contradiction" in line.lower():
            p.contradiction = True
        else:
            p.lines.append(" ".join(line.split()))


def _run_one_by_one(session: Session, path: Path, commands: Sequence[DemoCommand],
                    unparsed: dict[int, str] | None) -> None:
    """The lenient measure: each command parsed and run alone.

    One that does not parse is passed over (its line and error go in ``unparsed``).
    """
    from ..errors import SnepsError

    for c in commands:
        try:
            one = session.parse("\n" * (c.line - 1) + c.text + "\n", str(path))
        except SnepsError as exc:
            if unparsed is not None:
                unparsed[c.line] = exc.message
            continue
        session.run(one, str(path))


def _main_thread() -> bool:
    import threading

    return threading.current_thread() is threading.main_thread()
