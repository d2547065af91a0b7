"""Where lark keeps the analysis of a grammar between processes.

A grammar's LALR tables take a quarter of a second to compute and a twentieth to load:
lark saves them (``cache=``) to a file named by the grammar's digest and lark's version, in
the user's own cache directory (``$XDG_CACHE_HOME/sneps-uxo``, by default
``~/.cache/sneps-uxo``), not the shared temporary directory, since lark loads it with
pickle. Where that directory cannot be made, nothing is cached.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

__all__ = ["cache_dir", "lark_cache"]


def cache_dir() -> Path | None:
    """The user's cache directory of the project (made, private), or None."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    path = Path(base) / "sneps-uxo"
    try:
        path.mkdir(mode=0o700, parents=True, exist_ok=True)
    except OSError:
        return None
    return path if os.access(path, os.W_OK) else None


def lark_cache(name: str, grammar: str) -> str | bool:
    """The ``cache=`` argument of :class:`lark.Lark` for ``grammar`` (False: no cache)."""
    import lark

    where = cache_dir()
    if where is None:
        return False
    digest = hashlib.sha256(grammar.encode("utf-8")).hexdigest()[:20]
    return str(where / f"{name}-{digest}-lark{lark.__version__}.pickle")
