"""``python -m uxo``: the same as the ``uxo`` command (whose entry point is :func:`main`)."""

import gc


def main() -> int:
    """Import and set up the command with the cyclic garbage collector off, then run it.

    The imports make some hundred thousand objects that live as long as the process, and the
    run's set-up (its parsers, its knowledge, its world) more: the collector would scan them
    again and again as they are made (a tenth of the start-up's CPU or more). The imports'
    objects are moved to its permanent generation (:func:`gc.freeze`) at once, the set-up's
    when it is over (:func:`uxo.cli.hold_collector`); the collector is on for the run.
    """
    collecting = gc.isenabled()
    gc.disable()
    try:
        from uxo import cli

        gc.freeze()
        if collecting:
            cli.hold_collector()
        return cli.main()
    finally:
        if collecting:
            gc.enable()


if __name__ == "__main__":
    raise SystemExit(main())
