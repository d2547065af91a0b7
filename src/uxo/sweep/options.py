"""The options of ``uxo sweep``, apart from the command (:mod:`uxo.sweep.command`).

So the ``uxo`` command line is made without importing what a sweep runs on (its processes,
its statistics, its worlds): a run that sweeps nothing does not pay for them.
"""

from __future__ import annotations

import argparse
from typing import Any

__all__ = ["add_parser"]


def _positive(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, not {text!r}") from None
    from uxo.sweep.spec import MAX_WORLDS

    if not 1 <= n <= MAX_WORLDS:
        raise argparse.ArgumentTypeError(f"must be from 1 to {MAX_WORLDS}, not {n}")
    return n


def add_parser(sub: Any, options: bool = True) -> argparse.ArgumentParser:
    """Add ``sweep`` to the ``uxo`` command's sub-commands (``sub``: its subparsers).

    With ``options`` false, only its name and help (a command line that does not sweep).
    """
    p: argparse.ArgumentParser = sub.add_parser(
        "sweep", help="the agent over many generated worlds: results, summary, reproducers")
    if not options:
        return p
    p.add_argument("--worlds", type=_positive, help="how many worlds (default: the spec's, 100)")
    p.add_argument("--seed", type=int, help="the seed the worlds are drawn from (default: the "
                                            "spec's, 1)")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_positive, default=1,
                       help="local worker processes (default 1: in this process)")
    where.add_argument("--ray", metavar="ADDRESS",
                       help="run on the Ray cluster at ADDRESS ('auto': the one this machine is "
                            "in; 'local': a Ray of its own here); pip install 'sneps-uxo[ray]'")
    p.add_argument("--batch", type=_positive, default=8,
                   help="runs per Ray task (default 8)")
    p.add_argument("--spec", metavar="FILE.toml", help="the ranges the worlds are drawn from")
    p.add_argument("--kb", metavar="FILE", action="append", default=[],
                   help="more SNePSLOG knowledge; each --kb is one arm, run on the same worlds "
                        "(two: an A/B comparison)")
    p.add_argument("--out", metavar="DIR", default="sweep-results",
                   help="where the results go (default sweep-results)")
    p.add_argument("--resume", action="store_true",
                   help="go on with DIR's results: skip the runs already there")
    p.add_argument("--no-plot", action="store_true", help="do not draw sweep.png")
    return p
