"""Shared fixtures: a SNePSLOG session, the test helpers, and the hypothesis profiles.

Hypothesis has three profiles: ``dev`` (the default: random examples, as many as each test
asks for), ``ci`` (the same examples on every run, no deadline), chosen by ``CI=true``
in the environment or by ``pytest --hypothesis-profile ci``, and ``deep`` (random, ten
times as many examples where a test does not fix its own number), asked for by name: CI's
fixed examples cannot find a failure that one example in a thousand shows.
"""

from __future__ import annotations

import io
import os
import subprocess
import sys
from collections.abc import Callable, Sequence

import pytest
from hypothesis import HealthCheck, settings

from english_helpers import uxo_lexicon
from sneps.english import Lexicon
from sneps.inference import Reasoner
from sneps.session import Record, Session
from sneps.snepslog import parse

# Both from hypothesis's plain default, not from whatever profile it chose at import (it
# loads its own ci profile when it sees a CI variable).
_PLAIN = settings.get_profile("default")
settings.register_profile("dev", parent=_PLAIN, deadline=None, derandomize=False)
settings.register_profile(
    "ci", parent=_PLAIN, deadline=None, derandomize=True, database=None, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile(
    "deep", parent=_PLAIN, deadline=None, derandomize=False, max_examples=1000,
    suppress_health_check=[HealthCheck.too_slow],
)


def pytest_configure(config: pytest.Config) -> None:
    """Load the profile ``CI`` asks for, unless ``--hypothesis-profile`` names one."""
    if not config.getoption("--hypothesis-profile", None):
        ci = os.environ.get("CI", "").strip().lower() in ("1", "true", "yes")
        settings.load_profile("ci" if ci else "dev")


class Runner:
    """A session whose records are kept; ``ask`` returns the answers of one query."""

    def __init__(self, revision: bool = True) -> None:
        self.records: list[Record] = []
        self.session = Session(self.records.append, revision=revision)

    def __call__(self, text: str) -> list[Record]:
        """Run SNePSLOG ``text``; returns the records it made."""
        start = len(self.records)
        self.session.run_text(text, "<test>")
        return self.records[start:]

    def ask(self, query: str) -> list[str]:
        """The answers of the one question ``query``."""
        out = [r for r in self(query) if r.type == "answer"]
        assert len(out) == 1, out
        return out[0].answers or []

    def warnings(self) -> list[str]:
        """Every warning's message so far, in order."""
        return [r.message or "" for r in self.records if r.type == "warning"]


def in_process(
    main: Callable[[Sequence[str]], int], *args: str, stdin: str | None = None
) -> subprocess.CompletedProcess[str]:
    """Run a command's ``main(argv)`` here as its console script would, output captured.

    What ``subprocess.run([sys.executable, "-m", ...], capture_output=True, text=True)``
    gives, without starting Python and loading the agent again: ``main`` reads ``stdin``
    (nothing when None) and writes to pipes that are no terminal; an exit by ``SystemExit``
    (argparse's usage errors) is its code. What a process alone shows (signals, a fresh
    interpreter, the hash seed) is left to the tests that start one.
    """
    out, err = io.StringIO(), io.StringIO()
    saved = sys.stdin, sys.stdout, sys.stderr
    sys.stdin, sys.stdout, sys.stderr = io.StringIO(stdin or ""), out, err
    try:
        code = main(list(args))
    except SystemExit as exit_:
        code = exit_.code if isinstance(exit_.code, int) else int(exit_.code is not None)
    finally:
        sys.stdin, sys.stdout, sys.stderr = saved
    return subprocess.CompletedProcess(list(args), code, out.getvalue(), err.getvalue())


def tell_all(text: str, r: Reasoner | None = None) -> Reasoner:
    """Tell ``r`` (a new reasoner when None) every wff of the SNePSLOG ``text``; return it."""
    r = Reasoner() if r is None else r
    for c in parse(text):
        assert c.term is not None
        r.tell(c.term)
    return r


def calls_of(monkeypatch: pytest.MonkeyPatch, owner: object, name: str) -> list[object]:
    """The calls of ``owner.<name>`` from now on, each its arguments (a method's self first)."""
    calls: list[object] = []
    original = getattr(owner, name)

    def counted(*args: object) -> object:
        calls.append(args)
        return original(*args)

    monkeypatch.setattr(owner, name, counted)
    return calls


def says(kb: Runner, text: str) -> list[str]:
    """What ``text`` makes the agent say (its ``say`` records)."""
    return [r.text or "" for r in kb(text) if r.type == "say"]


@pytest.fixture
def sneps() -> Callable[[], Runner]:
    return Runner


@pytest.fixture
def kb() -> Runner:
    return Runner()


@pytest.fixture
def paraconsistent() -> Runner:
    """A session that keeps both sides of a contradiction (SNeBR off: the agent's way)."""
    return Runner(revision=False)


@pytest.fixture(scope="session")
def lex() -> Lexicon:
    """The agent's lexicon with the zones of Appendix A (one grammar for the whole run)."""
    return uxo_lexicon()


@pytest.fixture(scope="session")
def demo_modules() -> tuple[str, frozenset[str]]:
    """What ``uxo demo gather --fast`` prints, and the modules it loaded, in a process of its own.

    (One process for every test of what the demo does not load: a process costs about 0.4 s.)
    """
    code = (
        "import runpy, sys\n"
        "sys.argv = ['uxo', 'demo', 'gather', '--fast']\n"
        "try:\n"
        "    runpy.run_module('uxo', run_name='__main__')\n"
        "except SystemExit:\n"
        "    pass\n"
        "sys.stderr.write('\\n' + ' '.join(sorted(sys.modules)))\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, check=True)
    return done.stdout, frozenset(done.stderr.rsplit("\n", 1)[-1].split())
