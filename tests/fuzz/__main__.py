"""The long fuzz profile: ``python -m tests.fuzz --minutes 30 [--out DIR]``.

Runs every property of :mod:`tests.fuzz.suite` in turn, each round with a random seed and
the long profile's larger inputs (numbers of thousands of digits, names of thousands of
letters, deeply nested arrays), until the time is up. Each failure hypothesis finds is
shrunk, and saved as a reproducer directory ``DIR/NNN-PROPERTY-KIND/`` holding the input
files (``input.snepslog`` or ``scenario.toml``, ``kb.snepslog``), ``command`` (the command
line, run in that directory) and ``failure.txt`` (what went wrong). A summary groups the
failures by kind and first line of the message.

The runner limits its own address space (``--memory-mib``, default 3072) so that a run that
eats memory fails with a MemoryError instead of taking the machine.
"""

from __future__ import annotations

import argparse
import random
import re
import resource
import sys
import time
import warnings
from collections import Counter
from pathlib import Path
from typing import Any

from hypothesis import given, settings
from hypothesis import seed as hseed
from hypothesis.errors import HypothesisException

from . import suite
from .properties import Case, PropertyFailed


def _signature(exc: BaseException) -> str:
    lines = [ln for ln in str(exc).splitlines() if ln.strip()]
    # "exit 1 after 0.3 s; stderr:" then the message: the message tells failures apart.
    first = lines[1] if len(lines) > 1 and lines[0].startswith("exit ") else (lines or [""])[0]
    first = re.sub(r"/tmp/fuzz-\w+/?", "", first)
    first = re.sub(r"\d+(\.\d+)?", "N", first)
    return f"{type(exc).__name__}: {first[:140]}"


def _save(out: Path, n: int, prop: str, case: Case, exc: BaseException) -> Path:
    d = out / f"{n:03d}-{prop}-{type(exc).__name__}"
    d.mkdir(parents=True, exist_ok=True)
    for name, data in case.files.items():
        (d / name).write_bytes(data)
    (d / "command").write_text(case.command() + "\n", encoding="utf-8")
    (d / "failure.txt").write_text(
        f"property: {prop} ({suite.PROPERTIES[prop].doc})\n"
        f"command (in this directory): {case.command()}\n\n"
        f"{type(exc).__name__}: {exc}\n", encoding="utf-8")
    return d


class _ShrunkEnough(BaseException):
    """Raised once a failure has been shrunk for long enough.

    A BaseException, which hypothesis does not take for a failure of the test, so the round ends at
    once.
    """


def _round(prop: suite.Property, seed: int, examples: int, shrink_seconds: float,
           limits: suite.Limits) -> dict[str, tuple[Case, BaseException]]:
    """One hypothesis run of ``prop``: the failures found, the most shrunk case of each kind."""
    found: dict[str, tuple[Case, BaseException]] = {}
    first_failure: list[float] = []

    @settings(settings.get_profile("long"), max_examples=examples)
    @given(prop.strategy(True))
    def run(value: Any) -> None:
        if first_failure and time.monotonic() - first_failure[0] > shrink_seconds:
            raise _ShrunkEnough
        try:
            prop.check(value, limits)
        except PropertyFailed as exc:
            if not first_failure:
                first_failure.append(time.monotonic())
            if exc.case is not None:
                found[type(exc).__name__] = (exc.case, exc)
            raise

    try:
        hseed(seed)(run)()
    except (PropertyFailed, _ShrunkEnough):
        pass
    except HypothesisException:  # flaky (a timeout that did not repeat), or shrinking cut short
        pass
    except Exception as exc:
        print(f"  the fuzzer failed: {type(exc).__name__}: {exc}", flush=True)
    return found


def replay(out: Path, seconds: float) -> int:
    """Run each saved reproducer's command again and say how it ends now.

    Each runs in a copy of its directory; this is for checking what a fix changed.
    """
    import shlex
    import shutil
    import subprocess
    import tempfile

    bad = 0
    for d in sorted(p for p in out.iterdir() if (p / "command").is_file()):
        with tempfile.TemporaryDirectory(prefix="fuzz-replay-") as tmp:
            work = Path(tmp) / d.name
            shutil.copytree(d, work)
            argv = shlex.split((d / "command").read_text(encoding="utf-8"))
            argv = [sys.executable, "-m", argv[0], *argv[1:]]
            try:
                r = subprocess.run(argv, cwd=work, capture_output=True, text=True,
                                   timeout=seconds, errors="replace")
                code, err = str(r.returncode), r.stderr
            except subprocess.TimeoutExpired:
                code, err = "timeout", ""
        first = next((ln for ln in err.splitlines() if "error" in ln), "")[:150]
        ok = code in ("0", "2") and "internal error" not in err and "Traceback" not in err
        bad += not ok
        print(f"{'ok ' if ok else 'BAD'} exit {code:>7}  {d.name}  {first}")
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m tests.fuzz", description=__doc__.split("\n")[0])
    p.add_argument("--minutes", type=float, default=30.0, help="how long to run (default 30)")
    p.add_argument("--out", type=Path, default=Path("fuzz-failures"),
                   help="where to save reproducers (default fuzz-failures/)")
    p.add_argument("--only", action="append", choices=sorted(suite.PROPERTIES),
                   help="run only this property (repeatable)")
    p.add_argument("--seed", type=int, help="the seed of the rounds' seeds (default: random)")
    p.add_argument("--examples", type=int, default=50, help="examples a round (default 50)")
    p.add_argument("--shrink-seconds", type=float, default=60.0,
                   help="how long to shrink a failure (default 60)")
    p.add_argument("--memory-mib", type=int, default=3072,
                   help="this process's address-space limit, MiB (default 3072)")
    p.add_argument("--replay", action="store_true",
                   help="run the reproducers saved in --out again and say how each ends now "
                        "(exit and message only; the property's other checks are in failure.txt)")
    ns = p.parse_args(argv)
    if ns.replay:
        return replay(ns.out, 60.0)
    warnings.simplefilter("ignore")
    limit = ns.memory_mib << 20
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    rng = random.Random(ns.seed)
    names = ns.only or list(suite.PROPERTIES)
    # Rounds of each property in proportion to its CI weight (the cheap ones run more).
    weights = [max(1, suite.PROPERTIES[n].ci_examples // 10) for n in names]
    limits = suite.LIMITS["long"]
    deadline = time.monotonic() + ns.minutes * 60
    ns.out.mkdir(parents=True, exist_ok=True)
    saved = len(list(ns.out.iterdir()))
    rounds: Counter[str] = Counter()
    kinds: Counter[str] = Counter()
    where: dict[str, list[str]] = {}
    while time.monotonic() < deadline:
        name = rng.choices(names, weights)[0]
        prop = suite.PROPERTIES[name]
        seed = rng.getrandbits(32)
        examples = ns.examples if prop.ci_examples >= 10 else max(2, ns.examples // 10)
        rounds[name] += 1
        print(f"[{time.strftime('%H:%M:%S')}] {name} seed={seed} examples={examples}",
              flush=True)
        for kind, (case, exc) in _round(prop, seed, examples, ns.shrink_seconds, limits).items():
            saved += 1
            d = _save(ns.out, saved, name, case, exc)
            sig = f"{name}: {_signature(exc)}"
            kinds[sig] += 1
            where.setdefault(sig, []).append(str(d))
            print(f"  FAILURE {kind}: saved {d}", flush=True)
    print("\nsummary")
    print("rounds: " + ", ".join(f"{n} {c}" for n, c in sorted(rounds.items())))
    if not kinds:
        print("no failures")
        return 0
    for sig, count in kinds.most_common():
        print(f"{count:4d}  {sig}")
        for d in where[sig][:3]:
            print(f"        {d}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
