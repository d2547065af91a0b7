"""The ``uxo`` command (the disposal agent and its world are still to come)."""

from __future__ import annotations

import sys
from collections.abc import Sequence

USAGE = """\
usage:
  uxo demo gather [--events FILE] [--fast]     Appendix A, "Clear the field."
  uxo demo blowup [--events FILE] [--fast]     Appendix A, "Blow up the UXOs."
  uxo run SCENARIO.toml [--say "TEXT"]... [--events FILE] [--kb FILE] [--fast] [--seed N]
  uxo repl [SCENARIO.toml]                     type English at the ": " prompt

The agent and its world are not built yet (issues 4 and 5); only this usage is.
"""


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``uxo`` console script: prints its usage for now."""
    args = list(sys.argv[1:] if argv is None else argv)
    if args and args[0] in ("-h", "--help", "help"):
        sys.stdout.write(USAGE)
        return 0
    sys.stderr.write(USAGE)
    return 2
