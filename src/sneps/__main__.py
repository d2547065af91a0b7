"""``python -m sneps``: the same as the ``sneps`` command (whose entry point is :func:`main`)."""

import gc


def main() -> int:
    """Import the command with the cyclic garbage collector off, then run it.

    The imports make tens of thousands of objects that live as long as the process; the
    collector would scan them again and again as they are made. They are moved to its
    permanent generation (:func:`gc.freeze`), and it is back on for the run.
    """
    collecting = gc.isenabled()
    gc.disable()
    try:
        from sneps.cli import main as command
    finally:
        gc.freeze()
        if collecting:
            gc.enable()
    return command()


if __name__ == "__main__":
    raise SystemExit(main())
