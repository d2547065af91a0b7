"""The cyclic garbage collector while a command starts: off for its imports and set-up.

Importing the engine (and an agent) makes some hundred thousand objects that live as long as
the process, and a run's set-up (its parsers, its knowledge) more; the collector, which runs
every few hundred allocations, would only scan them again and again while they are made (a
tenth of a short run's CPU or more). :func:`run_command` imports a command's module and runs
its ``main()`` with the collector off; the imports' objects are moved to its permanent
generation at once (:func:`gc.freeze`: never scanned again), and the command calls
:func:`release` when its set-up is over and its run begins: the set-up's garbage is collected,
the rest frozen, and the collector is on for the run. Outside :func:`run_command`,
:func:`release` does nothing: a ``main()`` called by other code leaves the collector as it
finds it.
"""

from __future__ import annotations

import gc
import importlib

__all__ = ["hold", "release", "run_command"]

_held = [False]


def run_command(module: str) -> int:
    """Import ``module`` and return what its ``main()`` returns, as described above."""
    collecting = gc.isenabled()
    gc.disable()
    try:
        command = importlib.import_module(module).main
        gc.freeze()
        if collecting:
            hold()
        status: int = command()
        return status
    finally:
        _held[0] = False
        if collecting:
            gc.enable()


def hold() -> None:
    """Keep the collector off (its caller has turned it off) until :func:`release`."""
    _held[0] = True


def release() -> None:
    """The command's set-up is over: the collector is back on, if :func:`run_command` held it."""
    if _held[0]:
        _held[0] = False
        gc.collect()
        gc.freeze()
        gc.enable()
