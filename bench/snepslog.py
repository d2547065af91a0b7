"""Reading SNePSLOG: the hand-written parser beside the grammar's LALR parser (lark).

``python -m bench snepslog``, or ``python bench/snepslog.py [--runs N]``. Measured side by
side, alternating, CPU seconds (``time.process_time``), medians of ``--runs``:

- **a file of 10,000 rules**: ``all(x)(Pi(x) => Pi+1(x)).`` chained, with ``P1(a).`` and one
  question, parsed by ``sneps.snepslog.parse`` and by the LALR parser it falls back on for
  the words of an error (``sneps.snepslog.lalr.parse_lalr``, the parser before issue 17),
  its ``Lark`` object built beforehand;
- **the UXO agent's knowledge** (``src/uxo/agent.snepslog``), the same way;
- **a first parse in a new process**: importing the parser and reading the agent's
  knowledge, with lark's cache of its grammar analysis warm and empty (the fast parser has
  no analysis to cache).
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

__all__ = ["chain_text", "main", "measure"]

AGENT = Path(__file__).resolve().parents[1] / "src" / "uxo" / "agent.snepslog"

_FIRST = """import sys, time
t = time.process_time()
if sys.argv[1] == "fast":
    from sneps.snepslog import parse
else:
    from sneps.snepslog.lalr import parse_lalr as parse
parse(open(sys.argv[2], encoding="utf-8").read())
print(time.process_time() - t)
"""


def chain_text(n: int) -> str:
    """``n`` chained rules, ``P1(a).`` and the question of the chain's end."""
    rules = "\n".join(f"all(x)(P{i}(x) => P{i + 1}(x))." for i in range(1, n + 1))
    return f"{rules}\nP1(a).\nP{n + 1}(a)?\n"


def _side_by_side(text: str, runs: int) -> tuple[float, float]:
    from sneps.snepslog import parse
    from sneps.snepslog.lalr import parse_lalr

    parse_lalr("warm(up).")  # the Lark object, built once per process
    fast: list[float] = []
    lalr: list[float] = []
    for _ in range(runs):
        for fn, out in ((parse, fast), (parse_lalr, lalr)):
            t0 = time.process_time()
            fn(text)
            out.append(time.process_time() - t0)
    return statistics.median(fast), statistics.median(lalr)


def _first(which: str, env: dict[str, str]) -> float:
    done = subprocess.run([sys.executable, "-c", _FIRST, which, str(AGENT)],
                          capture_output=True, text=True, env=env, check=True)
    return float(done.stdout)


def measure(rules: int = 10_000, runs: int = 5) -> dict[str, tuple[float, float]]:
    """The (fast, LALR) CPU seconds of each workload (see the module's doc)."""
    out = {
        f"{rules:,} rules": _side_by_side(chain_text(rules), runs),
        "agent.snepslog": _side_by_side(AGENT.read_text("utf-8"), runs),
    }
    warm = dict(os.environ)
    first: dict[str, list[float]] = {"fast": [], "warm": [], "cold": []}
    for _ in range(runs):
        first["fast"].append(_first("fast", warm))
        first["warm"].append(_first("lalr", warm))
        with tempfile.TemporaryDirectory() as empty:
            first["cold"].append(_first("lalr", {**warm, "XDG_CACHE_HOME": empty}))
    fast = statistics.median(first["fast"])
    out["new process, cache warm"] = (fast, statistics.median(first["warm"]))
    out["new process, cache empty"] = (fast, statistics.median(first["cold"]))
    return out


def main(argv: list[str] | None = None, print_: Callable[[str], object] = print) -> None:
    """Print the table: each workload's CPU seconds, fast and LALR, and their ratio."""
    args = sys.argv[1:] if argv is None else argv
    runs = int(args[args.index("--runs") + 1]) if "--runs" in args else 5
    print_("Reading SNePSLOG: the hand-written parser vs the grammar's LALR parser (lark), "
           f"CPU seconds, medians of {runs}")
    print_(f"{'workload':<28} {'fast':>9} {'LALR':>9} {'LALR/fast':>10}")
    for name, (fast, lalr) in measure(runs=runs).items():
        print_(f"{name:<28} {fast:>9.4f} {lalr:>9.4f} {lalr / max(fast, 1e-9):>9.1f}x")


if __name__ == "__main__":
    main()
