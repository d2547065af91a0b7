"""``python -m bench [NAME ...]``: run the benchmarks (all of them by default).

``compare`` (last) measures us side by side with py-trees, python-agentspeak, pyDatalog and
the scripted controller, prints the table of ratios and writes ``bench/out/benchmarks.png``;
``python -m bench.report --help`` for its options.
"""

from __future__ import annotations

import sys
from collections.abc import Callable

from bench import acting, inference, latency, report, revision, snepslog, startup, sweep, world

BENCHES: dict[str, Callable[[], object]] = {
    "inference": inference.main,
    "revision": revision.main,
    "acting": acting.main,
    "latency": lambda: latency.main([]),
    "world": lambda: world.main([]),
    "sweep": lambda: sweep.main([]),
    "startup": lambda: startup.main([]),
    "snepslog": lambda: snepslog.main([]),
    "compare": lambda: report.main([]),
}


def main(argv: list[str]) -> int:
    """Run the benchmarks named in ``argv`` (all of them when it is empty); 2 for a bad name."""
    names = argv or list(BENCHES)
    for name in names:
        if name not in BENCHES:
            sys.stderr.write(f"unknown benchmark {name!r}; known: {', '.join(BENCHES)}\n")
            return 2
    for name in names:
        BENCHES[name]()
    return 0


raise SystemExit(main(sys.argv[1:]))
