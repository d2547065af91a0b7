"""``python -m sneps``: the same as the ``sneps`` command (whose entry point is :func:`main`)."""

from sneps.collector import run_command


def main() -> int:
    """Import and set up the command with the cyclic garbage collector off, then run it.

    See :mod:`sneps.collector`: the command turns the collector on when its run begins.
    """
    return run_command("sneps.cli")


if __name__ == "__main__":
    raise SystemExit(main())
