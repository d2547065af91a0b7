"""Primitive acts written in Python: loading them from ``--acts`` modules and entry points."""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Callable
from importlib import metadata
from types import ModuleType
from typing import Any

from ..acting.executive import Executive
from ..acting.policies import POLICIES
from ..contexts import DEFAULT_CONTEXT
from ..errors import SnepsError
from ..terms import Term

__all__ = ["BUILTIN_ACTS", "BUILTIN_NAMES", "PrimitiveAct", "builtin_symbols",
           "entry_point_acts", "load_acts"]

PrimitiveAct = Callable[[Term, Executive], None]
"""A primitive act implemented in Python: called with the act and the executive."""

BUILTIN_ACTS = frozenset(
    """believe disbelieve adopt unadopt achieve do-one do-all snsequence snif sniterate
    withsome withall say cascade p-do-all""".split()
)


#: The symbols the engine gives a meaning to, spelled as it knows them: SNeRE's frames and
#: acts, SNeBR's relations, the default context's name (not ``NOW``: a SNePS 2.8 file's
#: ``now`` is its own symbol, printed as written).
BUILTIN_NAMES = BUILTIN_ACTS | POLICIES | frozenset(
    """ActPlan GoalPlan Precondition Effect Goal if else Holds p-higher IsLessEntrenched
    HasSource IsBetterSource""".split()
) | {DEFAULT_CONTEXT}


def builtin_symbols(acts: dict[str, PrimitiveAct] | None = None) -> dict[str, str]:
    """A table of symbols read without regard to case (:func:`sneps.snepslog.common.spelled`).

    The engine's own names and the primitive acts ``acts`` are in it first, so that a SNePS
    2.8 file's ``actplan`` or ``SNSEQUENCE`` is the engine's ``ActPlan`` and ``snsequence``.
    """
    table: dict[str, str] = {}
    for name in sorted(BUILTIN_NAMES) + sorted(acts or ()):
        table.setdefault(name.upper(), name)
    return table


def load_acts(path: str) -> dict[str, PrimitiveAct]:
    """The primitive acts a Python module file registers.

    Its ``ACTS`` dictionary (function name to function), or what its ``register()`` returns.
    The module is the user's own code, named on the command line.
    """
    return _acts_of(import_acts_module(path), path)


def import_acts_module(path: str) -> ModuleType:
    """Import the Python module file ``path`` given with ``--acts``, under a name of its own.

    The user's own code, named on the command line.
    """
    name = "sneps_user_acts_" + os.path.splitext(os.path.basename(path))[0].replace("-", "_")
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise SnepsError(f"--acts {path}: not a Python module")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def entry_point_acts(group: str = "sneps.acts") -> dict[str, PrimitiveAct]:
    """The primitive acts registered by installed packages under the entry point group."""
    acts: dict[str, PrimitiveAct] = {}
    for ep in metadata.entry_points(group=group):
        obj = ep.load()
        if callable(obj) and not isinstance(obj, dict):
            try:
                got = obj()
            except TypeError:
                acts[ep.name] = obj
                continue
            acts.update(got if isinstance(got, dict) else {ep.name: obj})
        elif isinstance(obj, dict):
            acts.update(obj)
    return acts


def _acts_of(module: Any, where: str) -> dict[str, PrimitiveAct]:
    table = getattr(module, "ACTS", None)
    if table is None and callable(getattr(module, "register", None)):
        table = module.register()
    if not isinstance(table, dict) or not all(callable(f) for f in table.values()):
        raise SnepsError(f"--acts {where}: the module must define ACTS, a dict of name to function")
    return {str(k): v for k, v in table.items()}
