"""The ``: `` prompt of ``uxo repl``.

Plain, live (the world runs while you type), or with prompt_toolkit on a terminal (history,
completion of the agent's words).

``uxo.cli`` parses the options and builds the mission; this module reads the sentences and
gives them to it, each when the previous task is over or, live, at once.
"""

from __future__ import annotations

import contextlib
import math
import queue
import sys
import threading
import time
from collections.abc import Callable, Generator, Iterable, Iterator, Sequence
from typing import IO, TYPE_CHECKING, Any

from uxo.mission import Mission
from uxo.mission import timed as timed_command
from uxo.world.errors import printable

if TYPE_CHECKING:
    from prompt_toolkit.completion import CompleteEvent, Completer, Completion
    from prompt_toolkit.document import Document

    from uxo.cli import Transcript
    from uxo.report.commands import Inspection

__all__ = ["QUIT", "LiveClock", "repl", "repl_web", "word_completer"]


def _stderr(text: str) -> None:
    """Write a line (or lines) to standard error, control characters escaped."""
    sys.stderr.write(printable(text, keep="\n\t") + "\n")


QUIT = ("quit", "exit", "bye")


def repl(mission: Mission, transcript: Transcript, speed: float | None,
          prompt_to: IO[str] | None = None, commands: Sequence[str] = ()) -> int:
    """The ``: `` prompt, after the scenario's ``commands``.

    Each when the previous task has ended; one written ``@T TEXT`` at simulated time T, if
    the world gets there.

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


def repl_web(mission: Mission, transcript: Transcript, speed: float | None,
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
    """The scenario's warnings for a sentence typed at the prompt, each once.

    They are those ``uxo run`` gives for its commands (a charge delay too short to hide in,
    for "Blow up the UXOs."); ``given`` are those said already (as the run began, or for an
    earlier sentence).
    """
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
    """The live prompt.

    The world advances with the clock while ``read`` (default: a plain ``input``) waits for
    a line in a thread of its own. The ``given`` commands are told first, each when the
    world is quiet; while ``timed`` ones are still to come, the clock runs on even when the
    agent is idle. The scenario's warnings for a line typed are given once (``warned``:
    those said already).
    """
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


def _given_commands(mission: Mission, commands: Sequence[str]) -> tuple[list[str], list[int]]:
    """The scenario's commands for the prompt.

    Those given in turn, and a count of the timed ones (``@T TEXT``) still to come, each
    scheduled at its time.
    """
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
    """Run the live world up to ``until``.

    While timed commands are to come, through the instants where the agent is idle too.
    """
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
    """The words the agent understands.

    Its acts' verbs and phrases, its questions, the names and phrases of the run (for
    completion at the prompt).
    """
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
    """A prompt_toolkit completer of the word being typed from ``words`` (in any case).

    The first word of the line is completed with a capital letter, as a sentence begins.
    """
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
    """A reader of lines at the ``: `` prompt with prompt_toolkit.

    Editing, history (up and down arrows), completion of ``words`` (Tab). Raises EOFError at
    Ctrl-D, KeyboardInterrupt at Ctrl-C (the line is dropped).
    """
    from prompt_toolkit import PromptSession
    from prompt_toolkit.history import InMemoryHistory

    session: PromptSession[str] = PromptSession(
        history=InMemoryHistory(), completer=word_completer(words), input=input, output=output,
        complete_while_typing=False,
    )

    def read() -> str:
        return session.prompt(": ")

    return read
