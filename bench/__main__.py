"""``python -m bench [NAME ...]``: run the benchmarks (all of them by default)."""

from __future__ import annotations

import sys

from bench import acting, inference

BENCHES = {"inference": inference.main, "acting": acting.main}


def main(argv: list[str]) -> int:
    names = argv or list(BENCHES)
    for name in names:
        if name not in BENCHES:
            sys.stderr.write(f"unknown benchmark {name!r}; known: {', '.join(BENCHES)}\n")
            return 2
    for name in names:
        BENCHES[name]()
    return 0


raise SystemExit(main(sys.argv[1:]))
